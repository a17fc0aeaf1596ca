//! The cross-prosthesis figures: thesis Figs. 4.17 (medial χ cubics), 4.18 (their average
//! ± SD beside Eq. 4.3), 4.19 (with the literature) and 4.21–4.23 (with and without the
//! collateral ligaments).

use kneesim_plot::{Band, LineChart, Rgb, Series, SeriesStyle};

use crate::cubic_least_squares::evaluate;
use crate::{ChiDefinition, DefinitionAverage, FEKETE2013_EQ_4_3, LITERATURE_RANGES, RunRecord};

/// χ beyond this range (a bin with almost no travel) is clipped in the bin-level figures.
const CHI_CLIP: (f64, f64) = (-1.0, 2.0);

fn style(i: usize, dashed: bool) -> SeriesStyle {
    let s = if dashed {
        SeriesStyle::dashed()
    } else {
        SeriesStyle::solid()
    };
    s.with_color(Rgb::palette(i))
}

/// Points of a cubic at every whole degree of `range` (and its ends).
fn cubic_points(c: &kneesim_analytic::CubicFit, range: [f64; 2]) -> Vec<(f64, f64)> {
    let mut xs = vec![range[0]];
    let mut a = range[0].floor() + 1.0;
    while a < range[1] {
        xs.push(a);
        a += 1.0;
    }
    if range[1] > range[0] {
        xs.push(range[1]);
    }
    xs.into_iter().map(|a| (a, evaluate(c, a))).collect()
}

fn title_suffix(group: &str) -> String {
    if group.is_empty() {
        String::new()
    } else {
        format!(" ({group})")
    }
}

/// Fig. 4.17: the medial cubic of every run of a group, each over the range it was fitted
/// on; runs left out of the average are dashed and say so.
pub fn medial_cubics_chart(
    records: &[&RunRecord],
    def: ChiDefinition,
    avg: &DefinitionAverage,
    group: &str,
) -> LineChart {
    let mut chart = LineChart::new(
        format!(
            "Medial {} cubics of the prostheses{}",
            def.label(),
            title_suffix(group)
        ),
        "flexion (°)",
        "χ (0 rolling, 1 sliding)",
    )
    .with_ranges(Some((20.0, 120.0)), None);
    for (i, r) in records.iter().enumerate() {
        let Some(side) = r.medial.as_ref() else {
            continue;
        };
        let (Some(c), Some(range)) = (def.cubic(side), def.fit_range(side)) else {
            continue;
        };
        let excluded = !avg.included.contains(&r.id);
        let name = if excluded {
            format!("{} (not averaged)", r.prosthesis)
        } else {
            r.prosthesis.clone()
        };
        chart = chart
            .with_series(Series::new(name, cubic_points(c, range)).with_style(style(i, excluded)));
    }
    chart
}

fn average_series(avg: &DefinitionAverage) -> Option<Series> {
    let cubic = avg.cubic.as_ref()?;
    let range = avg.valid_range_deg?;
    let band: Vec<(f64, f64, f64)> = avg
        .band
        .iter()
        .filter_map(|b| b.sd.map(|sd| (b.flexion_deg, b.mean - sd, b.mean + sd)))
        .collect();
    let mut s = style(0, false);
    if !band.is_empty() {
        s = s.with_band(Band::new(band).with_label("± 1 SD"));
    }
    Some(
        Series::new(
            format!("average of {} (this batch)", avg.included.len()),
            cubic_points(cubic, range),
        )
        .with_style(s),
    )
}

fn eq_4_3_series() -> Series {
    Series::new(
        "Fekete 2013 Eq. 4.3",
        cubic_points(&FEKETE2013_EQ_4_3, [20.0, 120.0]),
    )
    .with_style(style(1, true))
}

/// Fig. 4.18: the average ± SD with thesis Eq. 4.3 beside it; `None` without an average.
pub fn average_chart(avg: &DefinitionAverage, group: &str) -> Option<LineChart> {
    let s = average_series(avg)?;
    Some(
        LineChart::new(
            format!(
                "Average medial {}{}",
                avg.definition.label(),
                title_suffix(group)
            ),
            "flexion (°)",
            "χ (0 rolling, 1 sliding)",
        )
        .with_series(s)
        .with_series(eq_4_3_series())
        .with_ranges(Some((20.0, 120.0)), None),
    )
}

/// Fig. 4.19: the average, Eq. 4.3 and the literature numbers of [`LITERATURE_RANGES`] on
/// 0°–120°; `None` without an average.
pub fn literature_chart(avg: &DefinitionAverage, group: &str) -> Option<LineChart> {
    let mut chart = LineChart::new(
        format!(
            "Average medial {} and the literature{}",
            avg.definition.label(),
            title_suffix(group)
        ),
        "flexion (°)",
        "χ (0 rolling, 1 sliding)",
    )
    .with_series(average_series(avg)?)
    .with_series(eq_4_3_series())
    .with_ranges(Some((0.0, 120.0)), None);
    for (i, l) in LITERATURE_RANGES.iter().enumerate() {
        let s = if l.chi[0] == l.chi[1] {
            Series::new(
                l.label,
                vec![(l.flexion_deg[0], l.chi[0]), (l.flexion_deg[1], l.chi[0])],
            )
            .with_style(style(i + 2, false))
        } else {
            Series::new(l.label, vec![]).with_style(
                style(i + 2, false).with_band(
                    Band::new(vec![
                        (l.flexion_deg[0], l.chi[0], l.chi[1]),
                        (l.flexion_deg[1], l.chi[0], l.chi[1]),
                    ])
                    .with_label(l.label),
                ),
            )
        };
        chart = chart.with_series(s);
    }
    Some(chart)
}

fn bins(r: &RunRecord, def: ChiDefinition, medial: bool) -> Vec<(f64, f64)> {
    r.curve
        .iter()
        .filter_map(|p| def.value(p, medial).map(|v| (p.flexion_deg, v)))
        .collect()
}

/// Figs. 4.21–4.23: χ per bin, medial and lateral, without and with the collateral
/// ligaments.
pub fn ligament_chart(without: &RunRecord, with: &RunRecord, def: ChiDefinition) -> LineChart {
    LineChart::new(
        format!(
            "{}: {} with and without collateral ligaments",
            without.prosthesis,
            def.label()
        ),
        "flexion (°)",
        "χ (0 rolling, 1 sliding)",
    )
    .with_series(Series::new("medial", bins(without, def, true)).with_style(style(0, false)))
    .with_series(
        Series::new("medial with ligaments", bins(with, def, true)).with_style(style(0, true)),
    )
    .with_series(Series::new("lateral", bins(without, def, false)).with_style(style(1, false)))
    .with_series(
        Series::new("lateral with ligaments", bins(with, def, false)).with_style(style(1, true)),
    )
    .with_ranges(Some((20.0, 120.0)), Some(CHI_CLIP))
}

/// χ with ligaments minus χ without, per bin present in both runs.
pub fn ligament_difference(
    without: &RunRecord,
    with: &RunRecord,
    def: ChiDefinition,
    medial: bool,
) -> Vec<(f64, f64)> {
    let a = bins(without, def, medial);
    let b = bins(with, def, medial);
    a.iter()
        .filter_map(|&(x, va)| b.iter().find(|p| p.0 == x).map(|&(_, vb)| (x, vb - va)))
        .collect()
}

/// The difference figure beside [`ligament_chart`].
pub fn ligament_difference_chart(
    without: &RunRecord,
    with: &RunRecord,
    def: ChiDefinition,
) -> LineChart {
    LineChart::new(
        format!(
            "{}: {} with minus without ligaments",
            without.prosthesis,
            def.label()
        ),
        "flexion (°)",
        "Δχ (with − without)",
    )
    .with_series(
        Series::new("medial", ligament_difference(without, with, def, true))
            .with_style(style(0, false)),
    )
    .with_series(
        Series::new("lateral", ligament_difference(without, with, def, false))
            .with_style(style(1, false)),
    )
    .with_ranges(Some((20.0, 120.0)), Some((-1.0, 1.0)))
}
