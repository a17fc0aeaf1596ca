//! Seeded Monte Carlo propagation of the Table 3.6 standard deviations.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::{
    AnalyticError, Fekete2013Parameters, Fekete2013Squat, FlexionAngle, Force, ForceBand,
    MonteCarloResult, MonteCarloSettings, Parameter, SquatGeometry,
};

/// Propagates the standard deviations of Fekete 2013 thesis Table 3.6 through the
/// analytical-kinetical model by Monte Carlo.
///
/// **Uncertainty model.** The SD column of Table 3.6 is the between-subject scatter of each
/// quantity about its fit. Each sample is one "subject": seven independent standard normal
/// numbers `z_i`, and the quantity `i` at every angle is `C1 + C2·α + s·SD_i·z_i` (a per-subject
/// offset of the fitted line; β offset in degrees; `s` = [`MonteCarloSettings::sd_scale`],
/// 1 by default). The same draws are reused at every angle
/// (common random numbers), so a band over a sweep is smooth and each sample is a coherent
/// curve. Correlations between the quantities are not given in the thesis and are taken as
/// zero. Normal deviates come from the Box–Muller transform of a ChaCha8 stream seeded with
/// [`MonteCarloSettings::seed`]: the result is deterministic for a seed.
///
/// Samples that are inadmissible or singular at an angle are rejected there (see
/// [`MonteCarloResult`]). The band reported is the `[lower_quantile, upper_quantile]`
/// interval (5 %–95 % by default) of the accepted samples.
#[derive(Debug, Clone)]
pub struct MonteCarlo {
    settings: MonteCarloSettings,
    parameters: Fekete2013Parameters,
    draws: Vec<[f64; 7]>,
}

impl MonteCarlo {
    /// Draws `settings.samples` standard-normal 7-vectors from the seeded generator.
    ///
    /// # Errors
    /// [`AnalyticError::InvalidSettings`] from [`MonteCarloSettings::validate`];
    /// [`AnalyticError::InvalidParameter`] from [`Fekete2013Parameters::validate`].
    pub fn new(
        parameters: &Fekete2013Parameters,
        settings: MonteCarloSettings,
    ) -> Result<Self, AnalyticError> {
        settings.validate()?;
        parameters.validate()?;
        let mut rng = ChaCha8Rng::seed_from_u64(settings.seed);
        let mut normals = NormalStream::default();
        let draws = (0..settings.samples)
            .map(|_| std::array::from_fn(|_| normals.next(&mut rng)))
            .collect();
        Ok(Self {
            settings,
            parameters: *parameters,
            draws,
        })
    }

    /// The settings used.
    #[must_use]
    pub fn settings(&self) -> &MonteCarloSettings {
        &self.settings
    }

    /// The geometry of sample `index` at `flexion` (nominal + SD·z for each quantity), or
    /// `None` if there is no such sample.
    #[must_use]
    pub fn sample_geometry(&self, index: usize, flexion: FlexionAngle) -> Option<SquatGeometry> {
        let z = self.draws.get(index)?;
        let nominal = SquatGeometry::nominal(&self.parameters, flexion);
        Some(Parameter::ALL.iter().zip(z).fold(nominal, |g, (p, z)| {
            p.shifted(&g, self.settings.sd_scale * p.fit(&self.parameters).sd * z)
        }))
    }

    /// The bands of the four forces at `flexion_deg` (°).
    ///
    /// # Errors
    /// Range errors; model errors of the nominal geometry; [`AnalyticError::Singular`] if every
    /// sample is rejected.
    pub fn at(&self, flexion_deg: f64) -> Result<MonteCarloResult, AnalyticError> {
        let flexion = FlexionAngle::from_degrees(flexion_deg)?;
        let nominal = Fekete2013Squat::forces_with_geometry(
            flexion,
            &SquatGeometry::nominal(&self.parameters, flexion),
        )?;
        let mut values: [Vec<f64>; 4] = Default::default();
        for i in 0..self.draws.len() {
            let Some(g) = self.sample_geometry(i, flexion) else {
                continue;
            };
            if !g.is_admissible() {
                continue;
            }
            let Ok(f) = Fekete2013Squat::forces_with_geometry(flexion, &g) else {
                continue;
            };
            let v = f.values();
            for (slot, force) in values.iter_mut().zip(Force::ALL) {
                slot.push(v.get(force));
            }
        }
        let accepted = values[0].len();
        if accepted == 0 {
            return Err(AnalyticError::Singular {
                quantity: "Monte Carlo band",
                flexion_deg,
                reason: "every sample was inadmissible or singular",
            });
        }
        let (lo, hi) = (self.settings.lower_quantile, self.settings.upper_quantile);
        let nv = nominal.values();
        let [mut fq, mut fpt, mut fpf, mut ftf] = values;
        Ok(MonteCarloResult {
            flexion_deg: flexion.degrees(),
            samples: self.draws.len(),
            accepted,
            lower_quantile: lo,
            upper_quantile: hi,
            nominal,
            fq: ForceBand::from_samples(nv.fq, &mut fq, lo, hi),
            fpt: ForceBand::from_samples(nv.fpt, &mut fpt, lo, hi),
            fpf: ForceBand::from_samples(nv.fpf, &mut fpf, lo, hi),
            ftf: ForceBand::from_samples(nv.ftf, &mut ftf, lo, hi),
        })
    }
}

/// Standard normal deviates by the Box–Muller transform, both of each pair used.
#[derive(Debug, Default)]
struct NormalStream {
    spare: Option<f64>,
}

impl NormalStream {
    fn next(&mut self, rng: &mut impl Rng) -> f64 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        // u1 in (0, 1] so that ln(u1) is finite.
        let u1 = 1.0 - rng.random::<f64>();
        let u2: f64 = rng.random();
        let r = (-2.0 * u1.ln()).sqrt();
        let (s, c) = (std::f64::consts::TAU * u2).sin_cos();
        self.spare = Some(r * s);
        r * c
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mc(seed: u64, samples: usize) -> MonteCarlo {
        MonteCarlo::new(
            &Fekete2013Parameters::default(),
            MonteCarloSettings {
                samples,
                seed,
                ..MonteCarloSettings::default()
            },
        )
        .unwrap()
    }

    #[test]
    fn deterministic_for_a_seed() {
        let a = mc(7, 2000).at(90.0).unwrap();
        let b = mc(7, 2000).at(90.0).unwrap();
        assert_eq!(a, b);
        let c = mc(8, 2000).at(90.0).unwrap();
        assert_ne!(a.fpt, c.fpt);
    }

    #[test]
    fn band_contains_nominal() {
        let m = mc(2013, 4000);
        for deg in [10.0, 30.0, 60.0, 90.0, 120.0] {
            let r = m.at(deg).unwrap();
            for force in Force::ALL {
                let b = r.band(force);
                assert!(b.contains(b.nominal), "{force} at {deg}: {b:?}");
                assert!(b.lower <= b.median && b.median <= b.upper);
            }
            assert!(r.accepted > r.samples / 2);
        }
    }

    #[test]
    fn normals_have_unit_variance() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let mut s = NormalStream::default();
        let n = 200_000;
        let xs: Vec<f64> = (0..n).map(|_| s.next(&mut rng)).collect();
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        assert!(mean.abs() < 0.01, "{mean}");
        assert!((var - 1.0).abs() < 0.01, "{var}");
    }

    #[test]
    fn zero_sd_collapses_band() {
        let mut p = Fekete2013Parameters::default();
        for fit in [
            &mut p.lambda1,
            &mut p.lambda3,
            &mut p.beta_deg,
            &mut p.phi,
            &mut p.lambda_t,
            &mut p.lambda_p,
            &mut p.lambda_f,
        ] {
            fit.sd = 0.0;
        }
        let r = MonteCarlo::new(&p, MonteCarloSettings::default())
            .unwrap()
            .at(75.0)
            .unwrap();
        assert_eq!(r.accepted, r.samples);
        assert!((r.fpf.upper - r.fpf.lower).abs() < 1e-12);
        assert!((r.fpf.mean - r.fpf.nominal).abs() < 1e-12);
    }

    #[test]
    fn sd_scale_narrows_band() {
        let p = Fekete2013Parameters::default();
        let wide = MonteCarlo::new(&p, MonteCarloSettings::default()).unwrap();
        let narrow = MonteCarlo::new(
            &p,
            MonteCarloSettings {
                sd_scale: 0.25,
                ..MonteCarloSettings::default()
            },
        )
        .unwrap();
        let (w, n) = (wide.at(90.0).unwrap(), narrow.at(90.0).unwrap());
        for force in Force::ALL {
            let (bw, bn) = (w.band(force), n.band(force));
            assert!(bn.upper - bn.lower < bw.upper - bw.lower, "{force}");
            assert!(bn.contains(bn.nominal));
        }
        assert!(
            MonteCarlo::new(
                &p,
                MonteCarloSettings {
                    sd_scale: -1.0,
                    ..MonteCarloSettings::default()
                }
            )
            .is_err()
        );
    }

    #[test]
    fn invalid_settings() {
        let p = Fekete2013Parameters::default();
        let bad = MonteCarloSettings {
            samples: 1,
            ..MonteCarloSettings::default()
        };
        assert!(MonteCarlo::new(&p, bad).is_err());
        let bad = MonteCarloSettings {
            lower_quantile: 0.9,
            upper_quantile: 0.1,
            ..MonteCarloSettings::default()
        };
        assert!(MonteCarlo::new(&p, bad).is_err());
        assert!(mc(1, 10).at(130.0).is_err());
    }
}
