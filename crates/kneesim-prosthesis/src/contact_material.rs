//! [`ContactMaterial`]: the elastic layer of the articular contact (the manifest's `[contact]`).

use serde::{Deserialize, Serialize};

/// The compliant layer of an articular contact — in a total knee, the UHMWPE of the tibial
/// insert and of the patellar button on a much stiffer CoCr femoral component — as an elastic
/// foundation (Bei & Fregly 2004, *Med Eng Phys* 26:777; OpenSim-JAM's
/// `Smith2018ArticularContactForce`).
///
/// A layer of thickness `h` on a rigid backing, pressed by `δ`, carries the pressure
/// `p = −(1−ν)·E / ((1+ν)(1−2ν)) · ln(1 − δ/h)` (nonlinear), or `p = K·δ` with
/// `K = (1−ν)·E / ((1+ν)(1−2ν)·h)` (linear, its small-δ limit).
///
/// Defaults: UHMWPE, `E` = 463 MPa and `ν` = 0.46 (Bei & Fregly 2004; Fregly, Bei & Sylvester
/// 2003, *J Biomech* 36:1659), `h` = 5 mm — a typical insert thickness under the dwell points
/// (OpenSim-JAM's CAMS model uses 3–5 mm).
///
/// ```toml
/// [contact]
/// elastic_modulus_pa = 463.0e6
/// poissons_ratio = 0.46
/// thickness_m = 0.005
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ContactMaterial {
    /// Young's modulus of the layer `E` (Pa). (default: 463e6 Pa)
    pub elastic_modulus_pa: f64,
    /// Poisson's ratio of the layer `ν` (dimensionless, 0 ≤ ν < 0.5). (default: 0.46)
    pub poissons_ratio: f64,
    /// Thickness of the layer `h` (m). (default: 5e-3 m)
    pub thickness_m: f64,
}

impl Default for ContactMaterial {
    fn default() -> Self {
        Self {
            elastic_modulus_pa: 463.0e6,
            poissons_ratio: 0.46,
            thickness_m: 5e-3,
        }
    }
}

impl ContactMaterial {
    /// The layer's confined (oedometric) modulus `(1−ν)·E / ((1+ν)(1−2ν))` (Pa).
    pub fn confined_modulus_pa(&self) -> f64 {
        let nu = self.poissons_ratio;
        (1.0 - nu) * self.elastic_modulus_pa / ((1.0 + nu) * (1.0 - 2.0 * nu))
    }

    /// The linear foundation stiffness `K` = confined modulus / `h` (Pa/m).
    pub fn linear_stiffness_pa_per_m(&self) -> f64 {
        self.confined_modulus_pa() / self.thickness_m
    }

    /// The range of Young's modulus accepted (Pa): from soft cartilage-like layers (articular
    /// cartilage is 5–15 MPa) to above any implant material (CoCr ≈ 230 GPa; diamond 1.2 TPa).
    pub const ELASTIC_MODULUS_RANGE_PA: (f64, f64) = (1e5, 1.5e12);

    /// The largest Poisson's ratio accepted: the confined modulus grows as `1/(1 − 2ν)`, 26×
    /// `E` at 0.49 and 250 000× at 0.499999, where a layer is a rigid body the solver cannot
    /// step (forces of hundreds of body weights before any check stops it).
    pub const MAX_POISSONS_RATIO: f64 = 0.49;

    /// Why the material is not physical, if it is not: `E` in
    /// [`ELASTIC_MODULUS_RANGE_PA`](Self::ELASTIC_MODULUS_RANGE_PA), 0 ≤ ν ≤
    /// [`MAX_POISSONS_RATIO`](Self::MAX_POISSONS_RATIO), 0 < `h` < 0.1 m, all finite.
    pub fn problem(&self) -> Option<String> {
        let e = self.elastic_modulus_pa;
        let nu = self.poissons_ratio;
        let h = self.thickness_m;
        let (e_min, e_max) = Self::ELASTIC_MODULUS_RANGE_PA;
        if !(e.is_finite() && (e_min..=e_max).contains(&e)) {
            Some(format!(
                "[contact] elastic_modulus_pa must be a Young's modulus in pascals from {e_min:e} to {e_max:e} (UHMWPE: 463.0e6), got {e}"
            ))
        } else if !(nu.is_finite() && (0.0..=Self::MAX_POISSONS_RATIO).contains(&nu)) {
            Some(format!(
                "[contact] poissons_ratio must be in [0, {}] (UHMWPE: 0.46), got {nu}",
                Self::MAX_POISSONS_RATIO
            ))
        } else if !(h.is_finite() && h > 0.0 && h < 0.1) {
            Some(format!(
                "[contact] thickness_m must be a positive thickness in metres below 0.1 (a typical insert: 0.005), got {h}"
            ))
        } else {
            None
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uhmwpe_stiffness_by_hand() {
        let m = ContactMaterial::default();
        // (1 − 0.46)·463e6 / (1.46 · 0.08) = 2.1406e9 Pa; / 5 mm = 4.2812e11 Pa/m.
        assert!((m.confined_modulus_pa() - 2.140_582e9).abs() < 1e4);
        assert!((m.linear_stiffness_pa_per_m() - 4.281_164e11).abs() < 1e6);
        assert!(m.problem().is_none());
    }

    #[test]
    fn unphysical_materials_are_named() {
        let bad = |f: fn(&mut ContactMaterial)| {
            let mut m = ContactMaterial::default();
            f(&mut m);
            m.problem()
        };
        assert!(
            bad(|m| m.poissons_ratio = 0.5)
                .unwrap()
                .contains("poissons_ratio")
        );
        assert!(
            bad(|m| m.elastic_modulus_pa = -1.0)
                .unwrap()
                .contains("elastic_modulus_pa")
        );
        // Beyond any material, and a practically incompressible layer (issue 25: they ran
        // with peak forces of 299 and 118 BW before a check stopped them).
        assert!(
            bad(|m| m.elastic_modulus_pa = 1e13)
                .unwrap()
                .contains("elastic_modulus_pa")
        );
        assert!(
            bad(|m| m.poissons_ratio = 0.499_999)
                .unwrap()
                .contains("poissons_ratio")
        );
        assert!(bad(|m| m.poissons_ratio = 0.49).is_none());
        assert!(bad(|m| m.elastic_modulus_pa = 1e6).is_none());
        assert!(
            bad(|m| m.thickness_m = f64::NAN)
                .unwrap()
                .contains("thickness_m")
        );
    }

    #[test]
    fn toml_table_parses_and_rejects_typos() {
        let m: ContactMaterial = toml::from_str("thickness_m = 0.003").unwrap();
        assert_eq!(m.thickness_m, 0.003);
        assert_eq!(m.elastic_modulus_pa, 463.0e6);
        assert!(toml::from_str::<ContactMaterial>("thickness = 0.003").is_err());
    }
}
