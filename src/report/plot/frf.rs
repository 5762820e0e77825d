//! The structure's frequency-response function at a response point with and without its
//! dampers: |accelerance| against frequency.

use super::style::{BLUE, INK, Look};
use super::{Axis, Drawn, Margins, Swatch, axes, chart, legend};
use crate::solve::results::FrequencyResponse;

/// |a / F| against frequency for `frf`, without the dampers (when the comparison ran) and
/// with them.
pub fn accelerance(frf: &FrequencyResponse, section: &str) -> Drawn<String> {
    let width = 600;
    let name = format!("frequency response {section} {}", frf.point);
    super::svg((width, 380), &name, |root| {
        let first = frf.frequencies.first().copied().unwrap_or(0.0);
        let last = frf.frequencies.last().copied().unwrap_or(1.0);
        let x = Axis::new("frequency [Hz]", axes::nice_range(first, last, 6), 6);
        let top = (frf.without.iter().flatten())
            .chain(&frf.with)
            .fold(0.0, |a: f64, &b| a.max(b));
        let y = Axis::new(
            "|accelerance| [m/s² per kN]",
            axes::nice_range(0.0, 1.05e3 * top, 5),
            5,
        );
        let without = Look::solid(INK);
        let with = Look::solid(BLUE);
        let (strip, body) = root.split_vertically(34);
        let mut keys = Vec::new();
        if frf.without.is_some() {
            keys.push((Swatch::Plain(without), "without dampers".into()));
        }
        keys.push((Swatch::Plain(with), "with dampers".into()));
        legend(&strip, &keys, 78)?;
        let mut c = chart(&body, &x, &y, Margins::default())?;
        let curves = (frf.without.iter().map(|w| (w, without))).chain([(&frf.with, with)]);
        for (values, look) in curves {
            let curve: Vec<(f64, f64)> = (frf.frequencies.iter())
                .zip(values)
                .map(|(&f, &h)| (f, 1e3 * h))
                .collect();
            super::line(&mut c, &curve, look, 2)?;
        }
        Ok(())
    })
}
