//! Dampers and human–structure interaction in every format: the response with and without
//! them side by side per case and point, the dampers' strokes and forces, the walkers'
//! bodies', and the occupied structure's effective frequency and damping. One table of
//! strings serves the text, Markdown and HTML reports.

use super::contents::*;
use super::numbers::{percent, sig};
use crate::vocab::Method;

const DIGITS: i32 = 3;

/// A comparison table: its header and rows of cells (the first two columns are text).
pub struct Comparison {
    pub title: String,
    pub header: Vec<String>,
    pub rows: Vec<Vec<String>>,
    /// The columns of numbers, aligned right.
    pub numeric: std::ops::Range<usize>,
}

/// Where the table's "without" and "change" columns are: left out when the bare structure
/// did not run (`comparison off`).
const WITHOUT: usize = 3;
const CHANGE: usize = 5;

/// The table of `rows` under the columns `first` (what a row is), method, point, without,
/// with, change and then `extra`, titled `with_and_without` when the bare structure ran
/// (`compared`: some row has a value without), else `alone` without the "without" and
/// "change" columns.
fn table(
    compared: bool,
    (with_and_without, alone): (String, String),
    (first, extra): (&str, &[&str]),
    mut rows: Vec<Vec<String>>,
) -> Option<Comparison> {
    if rows.is_empty() {
        return None;
    }
    let mut header: Vec<String> = [first, "method", "point", "without", "with", "change"]
        .iter()
        .chain(extra)
        .map(|h| h.to_string())
        .collect();
    if compared {
        return Some(Comparison {
            title: with_and_without,
            header,
            rows,
            numeric: WITHOUT..CHANGE + 1,
        });
    }
    for row in std::iter::once(&mut header).chain(&mut rows) {
        row.remove(CHANGE);
        row.remove(WITHOUT);
    }
    Some(Comparison {
        title: alone,
        header,
        rows,
        numeric: WITHOUT..WITHOUT + 1,
    })
}

/// Whether the design-code cases' results carry the dampers: some damper has mass (every
/// guide's load is then solved with them).
fn carries_dampers(report: &Report) -> bool {
    report.dampers.iter().any(|d| d.mass_kg > 0.0)
}

/// Lines that say what is attached: each damper, each case's walking-human model, and why
/// the factor method does not apply, once.
pub fn notes(report: &Report) -> Vec<String> {
    let mut out: Vec<String> = (report.dampers.iter())
        .map(|d| {
            let tuned = d.tuning.as_ref().map_or(String::new(), |t| {
                format!(
                    " (den-hartog for {}, μ = {} of M*/ψ² = {} kg)",
                    t.mode,
                    pct(100.0 * t.mass_ratio),
                    sig(t.effective_mass_kg, 4)
                )
            });
            format!(
                "damper {} at {} offset {} m: {} kg, {} Hz, ξ {}{tuned}",
                d.name,
                d.section,
                sig(d.offset_m, 3),
                sig(d.mass_kg, 4),
                sig(d.frequency_hz, 4),
                pct(100.0 * d.damping_ratio)
            )
        })
        .collect();
    let mut models: Vec<(&str, &InteractionReport)> = Vec::new();
    for case in &report.cases {
        let (name, i) = match case {
            CaseReport::Pedestrian(w) => (w.case.as_str(), w.interaction.as_ref()),
            CaseReport::Crowd(c) => (c.case.as_str(), c.interaction.as_ref()),
            CaseReport::Code(_) => continue,
        };
        if let Some(i) = i
            && !models.iter().any(|(n, _)| *n == name)
        {
            models.push((name, i));
        }
    }
    for (name, i) in models {
        out.push(format!(
            "{name}: each walker is a moving body of its own mass, {} Hz, ξ {} ({}: {}; valid for {}){}",
            sig(i.frequency_hz, 4),
            pct(100.0 * i.damping_ratio),
            i.model,
            i.source,
            i.validity,
            if i.within_identified_range {
                ""
            } else {
                "; these values lie outside the model's identified ranges"
            }
        ));
    }
    let dropped = report.cases.iter().find_map(|c| match c {
        CaseReport::Pedestrian(w) => w.attached.as_ref()?.factors_not_applicable.as_deref(),
        CaseReport::Crowd(c) => c
            .densities
            .iter()
            .find_map(|d| d.attached.as_ref()?.factors_not_applicable.as_deref()),
        CaseReport::Code(_) => None,
    });
    let in_codes = report.cases.iter().find_map(|c| match c {
        CaseReport::Code(c) => c.factors_not_applicable.as_deref(),
        _ => None,
    });
    let dropped = dropped.or(in_codes);
    if let Some(why) = dropped {
        out.push(format!(
            "the factor method does not apply with oscillators on the deck: {why}"
        ));
    }
    let carried = carries_dampers(report);
    let codes = (report.cases.iter()).filter_map(|c| match c {
        CaseReport::Code(c) if carried => Some(c),
        _ => None,
    });
    let (mut area, mut moving) = (Vec::new(), Vec::new());
    for c in codes {
        match c.model {
            "ukna-walkers" | "ukna-joggers" => moving.push(c.case.as_str()),
            _ => area.push(c.case.as_str()),
        }
    }
    if !area.is_empty() {
        out.push(format!(
            "the design-code cases {} carry the dampers: the guide's load on its mode, solved \
             in the frequency domain with every mode and damper, at the worst forcing frequency \
             of the band where the guide's ψ or k(f) is positive (the guide's frequency, the \
             bare mode's, falls between the two peaks a damper makes)",
            area.join(", ")
        ));
    }
    if !moving.is_empty() {
        out.push(format!(
            "the design-code cases {} carry the dampers: NA.2.44.4's force crossing the span on \
             its mode, integrated in time with every mode and damper, at the mode's frequency \
             and the structure's worst steady-state frequencies of the band where k(f) is \
             positive, the largest of these crossings",
            moving.join(", ")
        ));
    }
    out.extend(report.comparison_not_run.clone());
    out
}

/// Every comparison with and without the dampers / interaction: walkers, crowds, code cases.
pub fn comparisons(report: &Report) -> Vec<Comparison> {
    let crowds = report.cases.iter().filter_map(|c| match c {
        CaseReport::Crowd(c) => crowd(c),
        _ => None,
    });
    walkers(report)
        .into_iter()
        .chain(crowds)
        .chain(codes(report))
        .collect()
}

/// The design-code cases' governing peak accelerations with and without the dampers, per
/// case, method and section at the point of the largest peak without, with the forcing
/// frequency that governs and the dampers' strokes and forces under that line's load.
pub fn codes(report: &Report) -> Option<Comparison> {
    if !carries_dampers(report) {
        return None;
    }
    let mut rows = Vec::new();
    let mut compared = false;
    for case in &report.cases {
        let CaseReport::Code(c) = case else { continue };
        for with in c.results.iter().filter(|r| r.method != Method::Factors) {
            let before = (c.without.iter().flatten())
                .find(|r| r.method == with.method && r.section == with.section);
            compared |= before.is_some();
            let point = (before.unwrap_or(with).points.iter())
                .filter_map(|(name, p)| p.peak_accel.map(|v| (name, v)))
                .max_by(|a, b| a.1.total_cmp(&b.1))
                .map_or_else(String::new, |(name, _)| name.to_owned());
            let after = with.points.get(&point);
            let line = after.and_then(|p| p.load).and_then(|i| c.loads.get(i));
            let forcing = line
                .and_then(|l| {
                    l.results
                        .iter()
                        .find(|r| r.method == with.method && r.section == with.section)
                })
                .and_then(|r| r.points.get(&point))
                .and_then(|p| p.forcing_hz);
            let strokes = line.map_or(String::new(), |l| {
                (l.dampers.iter())
                    .map(|d| stroke_and_force(&d.name, d.stroke_m, d.force_n))
                    .collect::<Vec<_>>()
                    .join("; ")
            });
            let before = before.and_then(|b| b.points.get(&point)?.peak_accel);
            let after = after.and_then(|p| p.peak_accel);
            rows.push(vec![
                c.case.clone(),
                with.method.to_string(),
                format!("{} {point}", with.section),
                before.map_or("—".into(), |v| sig(v, DIGITS)),
                after.map_or("—".into(), |v| sig(v, DIGITS)),
                change(before, after),
                forcing.map_or("—".into(), |f| sig(f, 4)),
                strokes,
            ]);
        }
    }
    let titles = (
        "design-code cases with and without dampers, at the point of the largest peak \
         without: governing peak acceleration [m/s²]; with dampers at the worst forcing \
         frequency of the guide's band"
            .into(),
        "design-code cases with dampers, at the point of the largest peak: governing peak \
         acceleration [m/s²] at the worst forcing frequency of the guide's band"
            .into(),
    );
    let columns = ("case", &["forcing [Hz]", "stroke, force"][..]);
    table(compared, titles, columns, rows)
}

/// The walkers' peak accelerations with and without, per case, method and point, with the
/// oscillators' largest strokes and forces in that method.
pub fn walkers(report: &Report) -> Option<Comparison> {
    // Per case (a sweep is one case), its job with the largest peak without oscillators.
    let mut worst: Vec<(&WalkerReport, f64)> = Vec::new();
    for case in &report.cases {
        let CaseReport::Pedestrian(w) = case else {
            continue;
        };
        let Some(a) = &w.attached else { continue };
        let peak = (a.without.as_ref().unwrap_or(&w.results).iter())
            .flat_map(|r| r.points.iter().filter_map(|(_, p)| p.peak_accel))
            .fold(0.0, f64::max);
        match worst.iter_mut().find(|(x, _)| x.case == w.case) {
            Some(entry) if entry.1 < peak => *entry = (w, peak),
            Some(_) => {}
            None => worst.push((w, peak)),
        }
    }
    let mut rows = Vec::new();
    let mut compared = false;
    for (w, _) in worst {
        let a = w.attached.as_ref().expect("kept with oscillators");
        for with in &w.results {
            let Some(without) = bare_of(a.without.as_deref(), with) else {
                continue;
            };
            compared |= without.is_some();
            let point = governing(without.unwrap_or(with), |p| p.peak_accel);
            let before = without.and_then(|b| b.points.get(&point)?.peak_accel);
            let after = with.points.get(&point).and_then(|p| p.peak_accel);
            rows.push(vec![
                w.label(),
                with.method.to_string(),
                format!("{} {point}", with.section),
                before.map_or("—".into(), |v| sig(v, DIGITS)),
                after.map_or("—".into(), |v| sig(v, DIGITS)),
                change(before, after),
                oscillators(&a.dampers, &a.bodies, with.method, |x| *x),
            ]);
        }
    }
    let titles = (
        "walkers with and without dampers / interaction, at the point of the largest peak \
         (a sweep at its worst offset): peak acceleration [m/s²]"
            .into(),
        "walkers with dampers / interaction, at the point of the largest peak (a sweep at its \
         worst offset): peak acceleration [m/s²]"
            .into(),
    );
    table(compared, titles, ("case", &["stroke, force"]), rows)
}

/// The bare structure's result for the row of `with`: `Some(None)` when the bare structure
/// did not run (`comparison off`), `None` when it ran without that method (no row).
fn bare_of<'a, V>(
    without: Option<&'a [MethodReport<V>]>,
    with: &MethodReport<V>,
) -> Option<Option<&'a MethodReport<V>>> {
    match without {
        Some(bare) => same_method(bare, with).map(Some),
        None => Some(None),
    }
}

/// The result of `with`'s method at its section among `results`.
fn same_method<'a, V>(
    results: &'a [MethodReport<V>],
    with: &MethodReport<V>,
) -> Option<&'a MethodReport<V>> {
    results
        .iter()
        .find(|r| r.method == with.method && r.section == with.section)
}

/// The point where `value` is largest.
fn governing<V>(r: &MethodReport<V>, value: impl Fn(&PointReport<V>) -> Option<f64>) -> String {
    (r.points.iter())
        .filter_map(|(name, p)| value(p).map(|v| (name, v)))
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .map_or_else(String::new, |(name, _)| name.to_owned())
}

/// A crowd's mean peak accelerations with and without, per density, method and point, with
/// the occupied structure's effective frequency and damping of its first mode.
pub fn crowd(crowd: &CrowdReport) -> Option<Comparison> {
    let mut rows = Vec::new();
    let mut compared = false;
    for d in &crowd.densities {
        let Some(a) = &d.attached else { continue };
        for with in &d.results {
            let Some(without) = bare_of(a.without.as_deref(), with) else {
                continue;
            };
            compared |= without.is_some();
            let effective = (a.effective_modes.iter())
                .filter(|e| e.method == with.method)
                .map(|e| {
                    format!(
                        "{} {} ± {} Hz, ξ {} ± {}",
                        e.mode,
                        sig(e.frequency_hz.mean, 4),
                        sig(e.frequency_hz.sd, 2),
                        pct(100.0 * e.damping_ratio.mean),
                        pct(100.0 * e.damping_ratio.sd),
                    )
                })
                .collect::<Vec<_>>()
                .join("; ");
            let oscillators = oscillators(&a.dampers, &a.bodies, with.method, |s| s.mean);
            let point = governing(without.unwrap_or(with), |p| p.peak_accel.map(|s| s.mean));
            {
                let before = without.and_then(|b| b.points.get(&point)?.peak_accel);
                let after = with.points.get(&point).and_then(|p| p.peak_accel);
                let stats = |s: Option<crate::solve::results::Stats>| {
                    s.map_or("—".into(), |s| {
                        format!("{} ± {}", sig(s.mean, DIGITS), sig(s.sd, 2))
                    })
                };
                rows.push(vec![
                    format!("{:.2} ped/m²", d.density_ped_m2),
                    with.method.to_string(),
                    format!("{} {point}", with.section),
                    stats(before),
                    stats(after),
                    change(before.map(|s| s.mean), after.map(|s| s.mean)),
                    effective,
                    oscillators,
                ]);
            }
        }
    }
    let titles = (
        format!(
            "crowd {} with and without dampers / interaction, at the point of the largest mean \
             peak: mean peak acceleration ± sd [m/s²] over {} runs",
            crowd.case, crowd.runs
        ),
        format!(
            "crowd {} with dampers / interaction, at the point of the largest mean peak: mean \
             peak acceleration ± sd [m/s²] over {} runs",
            crowd.case, crowd.runs
        ),
    );
    let columns = (
        "density",
        &["effective mode ± sd", "mean stroke, force"][..],
    );
    table(compared, titles, columns, rows)
}

/// A ratio as a percentage, `8.41 %`.
fn pct(x: f64) -> String {
    format!("{} %", sig(x, DIGITS))
}

/// (with − without) / without, as a percentage.
fn change(without: Option<f64>, with: Option<f64>) -> String {
    match (without, with) {
        (Some(a), Some(b)) if a > 0.0 => percent(100.0 * (b - a) / a),
        _ => String::new(),
    }
}

/// `tmd 4.1 mm, 52 N; bodies 1.2 mm, 8 N` for `method`.
fn oscillators<V>(
    dampers: &[OscillatorReport<V>],
    bodies: &[OscillatorReport<V>],
    method: Method,
    value: impl Fn(&V) -> f64,
) -> String {
    (dampers.iter().chain(bodies))
        .filter(|o| o.method == method)
        .map(|o| stroke_and_force(&o.name, value(&o.stroke_m), value(&o.force_n)))
        .collect::<Vec<_>>()
        .join("; ")
}

/// `tmd 4.1 mm, 52 N`: an oscillator's stroke (m, shown in mm) and force.
fn stroke_and_force(name: &str, stroke_m: f64, force_n: f64) -> String {
    format!(
        "{name} {} mm, {} N",
        sig(1000.0 * stroke_m, DIGITS),
        sig(force_n, DIGITS)
    )
}
