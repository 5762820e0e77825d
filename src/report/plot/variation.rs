//! A parameter study's response against one varied parameter (the others at their nominal
//! values): the peak acceleration of every load case at one point by one method, with the
//! checks' limits and the nominal value marked.

use super::style::{BLUE, GREY, INK, Look, PURPLE, VERMILLION};
use super::{Axis, Drawn, Margins, Swatch, WIDTH, axes, chart, legend};
use crate::report::numbers::sig;
use crate::report::{VariationReport, VariedResponse};

const LEGEND: u32 = 34;
const HEIGHT: u32 = 400;
/// Room right of the chart for the limits' values, px.
const RIGHT: u32 = 44;

/// The cases' looks in turn: colour, dash and marker, so that they differ without colour.
fn look(i: usize) -> Look {
    let colours = [BLUE, VERMILLION, PURPLE, INK, GREY];
    let colour = colours[i % colours.len()];
    if (i / colours.len()).is_multiple_of(2) {
        Look::solid(colour)
    } else {
        Look::dashed(colour)
    }
}

/// The variants along parameter `axis`: every other parameter at its nominal value, in the
/// order of the axis's values.
pub fn slice(v: &VariationReport, axis: usize) -> Vec<usize> {
    (v.variants.iter())
        .filter(|variant| {
            (variant.values.iter().enumerate())
                .all(|(k, &x)| k == axis || x == v.parameters[k].nominal)
        })
        .map(|variant| variant.index)
        .collect()
}

/// `series` (one per load case, all at one point by one method) against parameter `axis`.
pub fn responses(v: &VariationReport, axis: usize, series: &[&VariedResponse]) -> Drawn<String> {
    let parameter = &v.parameters[axis];
    let name = format!("response against the {}", parameter.parameter);
    super::svg((WIDTH, HEIGHT), &name, |root| {
        let along = slice(v, axis);
        let (scale, unit) = match parameter.unit {
            "ratio" => (100.0, "%"),
            "factor" => (1.0, "×"),
            other => (1.0, other),
        };
        let xs: Vec<f64> = along
            .iter()
            .map(|&i| scale * v.variants[i].values[axis])
            .collect();
        let (lo, hi) = (
            xs.iter().copied().fold(f64::INFINITY, f64::min),
            xs.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        );
        let pad = 0.04 * (hi - lo).max(1e-9);
        let x = Axis::new(
            format!("{} [{unit}]", parameter.parameter),
            axes::nice_range(lo - pad, hi + pad, 8),
            8,
        );
        let points = |r: &VariedResponse| -> Vec<(f64, f64)> {
            (along.iter().zip(&xs))
                .filter_map(|(&i, &x)| Some((x, r.values[i]?)))
                .collect()
        };
        // Crowds plot their mean: only the checks on the mean are limits of that line.
        let mut limits: Vec<f64> = series
            .iter()
            .flat_map(|r| {
                r.limits
                    .iter()
                    .filter(|l| r.stat.is_none() || l.stat == crate::vocab::Stat::Mean)
            })
            .map(|l| l.limit)
            .collect();
        limits.sort_by(f64::total_cmp);
        limits.dedup();
        let largest = series
            .iter()
            .flat_map(|r| points(r))
            .map(|p| p.1)
            .fold(0.0, f64::max);
        // Limits far above the data are named in the legend, not drawn.
        let (drawn, off): (Vec<f64>, Vec<f64>) =
            limits.iter().partition(|&&l| l <= 4.0 * largest.max(1e-12));
        let top = drawn.iter().copied().fold(largest, f64::max);
        let y = Axis::new(
            "peak a [m/s²]",
            axes::nice_range(0.0, 1.05 * top.max(1e-9), 5),
            5,
        );
        let (strip, body) = root.split_vertically(LEGEND);
        let mut keys: Vec<(Swatch, String)> = (series.iter().enumerate())
            .map(|(i, r)| {
                let what = match r.stat {
                    Some(_) => format!("{} (mean, worst density)", r.case),
                    None => r.case.clone(),
                };
                (Swatch::Line(look(i)), what)
            })
            .collect();
        if !drawn.is_empty() {
            keys.push((Swatch::Limit, "limit".into()));
        }
        if !off.is_empty() {
            let values: Vec<String> = off.iter().map(|l| sig(*l, 3)).collect();
            keys.push((
                Swatch::Note,
                format!("limit {} m/s² off scale", values.join(", ")),
            ));
        }
        legend(&strip, &keys, 78)?;
        let margins = Margins {
            right: RIGHT,
            ..Margins::default()
        };
        let mut c = chart(&body, &x, &y, margins)?;
        // The nominal value, as a thin grey line across the chart.
        let nominal = scale * parameter.nominal;
        super::line(
            &mut c,
            &[(nominal, y.range.0), (nominal, y.range.1)],
            Look::dashed(GREY),
            1,
        )?;
        for (i, r) in series.iter().enumerate() {
            let p = points(r);
            super::line(&mut c, &p, look(i), 2)?;
            super::markers(&c, &p, look(i))?;
        }
        for &l in &drawn {
            super::limit_line(&mut c, l)?;
        }
        let labels: Vec<(f64, String)> = drawn.iter().map(|&l| (l, sig(l, 3))).collect();
        super::right_margin_labels(&body, &c, &labels)?;
        Ok(())
    })
}
