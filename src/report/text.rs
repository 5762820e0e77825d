//! The terminal report: aligned tables a person reads at a glance, the checks and rules with
//! ✓ / ✗ / ? / ℹ, and the verdict with its reasons.

use std::fmt::Write;

use anstyle::{AnsiColor, Style};

use super::contents::*;
use super::numbers::{Minus, mean_sd, percent, sig, signed};
use super::table::{Align, Table};
use crate::assess::outcome::Outcome;
use crate::vocab::{Method, Op};

/// Significant digits of the response values in tables.
const DIGITS: i32 = 3;

/// Renders the report; `styled` adds terminal colours (the caller decides from the terminal
/// and `NO_COLOR`).
pub fn render(report: &Report, styled: bool) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "{} — {}", report.title, case_summary(report));
    out.push_str(&warnings(report));
    for section in walker_sections(report) {
        if walkers(report).any(|w| w.offset_m.is_none()) {
            out.push('\n');
            out.push_str(&walker_table(report, &section));
        }
        for sweep in sweeps(report) {
            out.push('\n');
            out.push_str(&sweep_table(&sweep, &section));
        }
    }
    for case in &report.cases {
        if let CaseReport::Crowd(crowd) = case {
            out.push_str(&crowd_tables(crowd));
        }
    }
    out.push_str(&attached(report));
    for case in &report.cases {
        if let CaseReport::Code(code) = case {
            out.push_str(&code_sheet(code));
        }
    }
    if let Some(v) = &report.variation {
        out.push_str(&variation(v));
    }
    out.push_str(&outcomes(report, styled));
    out.push_str(&provenance(&report.provenance));
    out
}

/// The parameter study's tables, before the checks (which name their governing variants).
fn variation(v: &VariationReport) -> String {
    let mut out = String::from(
        "
parameter study
",
    );
    for (caption, sheet) in super::variation::tables(v) {
        let mut table = Table::new(sheet.columns);
        for row in sheet.rows {
            table.row(row);
        }
        let _ = writeln!(out, "  {caption}");
        out.push_str(&table.render(2));
    }
    out
}

/// What the calculation rests on, after the verdict.
fn provenance(p: &Provenance) -> String {
    let mut out = format!("\nprovenance\n  {}; {}\n", p.built(), p.steps());
    for f in &p.inputs {
        let _ = writeln!(out, "  {}  sha256 {}", f.file, f.sha256);
    }
    for c in &p.crowds {
        let _ = writeln!(out, "  {}", c.describe());
    }
    for m in &p.load_models {
        let _ = writeln!(out, "  {}: {}", m.model, m.source);
    }
    out.push_str(
        "  references: docs/references.md, in full in the JSON, Markdown and HTML reports\n",
    );
    out
}

/// The warnings about the input, each with its place: read before any number.
fn warnings(report: &Report) -> String {
    let mut out = String::new();
    if report.warnings.is_empty() {
        return out;
    }
    out.push_str("\nwarnings\n");
    for w in &report.warnings {
        let _ = writeln!(out, "  ⚠ {} {}: {}", w.code, w.place(), w.message);
    }
    out
}

/// `3 walkers, 1 crowd`, counting a sweep once with its offsets.
fn case_summary(report: &Report) -> String {
    let mut walkers: Vec<(&str, usize)> = Vec::new();
    let mut crowds = 0;
    let mut codes = 0;
    for case in &report.cases {
        match case {
            CaseReport::Pedestrian(w) => match walkers.iter_mut().find(|(n, _)| *n == w.case) {
                Some((_, k)) => *k += 1,
                None => walkers.push((&w.case, 1)),
            },
            CaseReport::Crowd(_) => crowds += 1,
            CaseReport::Code(c) if c.declared => codes += 1,
            CaseReport::Code(_) => {}
        }
    }
    let plural =
        |n: usize, one: &str, many: &str| format!("{n} {}", if n == 1 { one } else { many });
    let mut parts = Vec::new();
    if !walkers.is_empty() {
        let offsets: usize = walkers.iter().map(|(_, k)| k).sum();
        let mut s = plural(walkers.len(), "walker", "walkers");
        if offsets > walkers.len() {
            let _ = write!(s, " ({offsets} paths)");
        }
        parts.push(s);
    }
    if crowds > 0 {
        parts.push(plural(crowds, "crowd", "crowds"));
    }
    if codes > 0 {
        parts.push(plural(codes, "code case", "code cases"));
    }
    if parts.is_empty() {
        "no load cases".into()
    } else {
        parts.join(", ")
    }
}

/// The response sections walkers were computed at, in order of appearance.
fn walker_sections(report: &Report) -> Vec<String> {
    let mut sections: Vec<String> = Vec::new();
    for case in &report.cases {
        if let CaseReport::Pedestrian(w) = case {
            for r in &w.results {
                if !sections.contains(&r.section) {
                    sections.push(r.section.clone());
                }
            }
        }
    }
    sections
}

/// The single walkers of the report.
fn walkers(report: &Report) -> impl Iterator<Item = &WalkerReport> + Clone {
    report.cases.iter().filter_map(|c| match c {
        CaseReport::Pedestrian(w) => Some(w),
        CaseReport::Crowd(_) | CaseReport::Code(_) => None,
    })
}

/// A code case's calculation sheet: the load model, its inputs, a row per line, and the
/// governing values.
fn code_sheet(case: &CodeReport) -> String {
    let mut out = String::new();
    let what = if case.declared {
        format!("code {}", case.case)
    } else {
        format!("{} (the rule set's own load cases)", case.case)
    };
    let _ = writeln!(out, "\n{what}: {}", case.load_model);
    let _ = writeln!(out, "  {}", super::code_table::inputs(case));
    let sheet = super::code_table::sheet(case);
    let mut table = Table::new(sheet.columns);
    for row in sheet.rows {
        table.row(row);
    }
    out.push_str(&table.render(2));
    for line in super::code_table::governing(case) {
        let _ = writeln!(out, "  governing {line}");
    }
    out
}

/// The offset sweeps: each case's walkers, one per offset, in order.
fn sweeps(report: &Report) -> Vec<Vec<&WalkerReport>> {
    let mut sweeps: Vec<Vec<&WalkerReport>> = Vec::new();
    for w in walkers(report).filter(|w| w.offset_m.is_some()) {
        match sweeps.iter_mut().find(|s| s[0].case == w.case) {
            Some(sweep) => sweep.push(w),
            None => sweeps.push(vec![w]),
        }
    }
    sweeps
}

/// One row per offset of a sweep: the bending peak (the same at every point), the coupled
/// peak at each point, and how far the factor estimate strays from coupled.
fn sweep_table(sweep: &[&WalkerReport], section: &str) -> String {
    let result = |w: &WalkerReport, method: Method| {
        w.results
            .iter()
            .find(|r| r.section == section && r.method == method)
            .cloned()
    };
    let Some(first) = sweep
        .iter()
        .find_map(|w| w.results.iter().find(|r| r.section == section))
    else {
        return String::new();
    };
    let points: Vec<&str> = first.points.iter().map(|(p, _)| p).collect();
    let mut columns = vec![
        ("d [m]".to_string(), Align::Right),
        (Method::Bending.to_string(), Align::Right),
    ];
    columns.extend(
        points
            .iter()
            .map(|p| (format!("coupled {p}"), Align::Right)),
    );
    columns.push(("factors vs coupled".into(), Align::Right));
    let mut table = Table::new(columns);
    for w in sweep {
        let peak = |r: &Option<MethodReport<f64>>, p: &str| {
            r.as_ref()
                .and_then(|r| r.points.get(p))
                .and_then(|x| x.peak_accel)
        };
        let bending = result(w, Method::Bending);
        let coupled = result(w, Method::Coupled);
        let mut cells = vec![signed(w.offset_m.unwrap_or(0.0), 2, Minus::Hyphen)];
        cells.push(peak(&bending, points[0]).map_or("—".into(), |v| sig(v, DIGITS)));
        cells.extend(
            points
                .iter()
                .map(|p| peak(&coupled, p).map_or("—".into(), |v| sig(v, DIGITS))),
        );
        let factors = result(w, Method::Factors);
        cells.push(
            factors
                .as_ref()
                .and_then(|f| vs_coupled(f, coupled.as_ref()))
                .map_or(String::new(), percent),
        );
        table.row(cells);
    }
    let mut out = format!(
        "{} on {} paths, at {section}: peak acceleration [m/s²] by path offset d from G\n",
        sweep[0].case,
        sweep.len()
    );
    out.push_str(&table.render(0));
    out
}

fn walker_table(report: &Report, section: &str) -> String {
    let walkers = walkers(report).filter(|w| w.offset_m.is_none());
    let point_names: Vec<String> = walkers
        .clone()
        .flat_map(|w| w.results.iter().filter(|r| r.section == section))
        .flat_map(|r| r.points.iter().map(|(p, _)| p.to_owned()))
        .fold(Vec::new(), |mut names, p| {
            if !names.contains(&p) {
                names.push(p);
            }
            names
        });
    let mut columns = vec![
        ("case".to_string(), Align::Left),
        ("method".into(), Align::Left),
    ];
    columns.extend(point_names.iter().map(|p| (p.clone(), Align::Right)));
    columns.extend(
        point_names
            .iter()
            .map(|p| (format!("rms {p}"), Align::Right)),
    );
    columns.push(("vs coupled".into(), Align::Right));
    let mut table = Table::new(columns);
    let mut notes = Vec::new();
    for w in walkers {
        let label = w.label();
        if w.dlf_extrapolated {
            notes.push(format!(
                "{label}: pacing {} Hz is outside Li et al.'s 1.6–2.4 Hz; the DLF lines were extrapolated",
                sig(w.pacing_hz, DIGITS)
            ));
        }
        let coupled = w
            .results
            .iter()
            .find(|r| r.section == section && r.method == Method::Coupled);
        for (i, r) in w
            .results
            .iter()
            .filter(|r| r.section == section)
            .enumerate()
        {
            let mut cells = vec![
                if i == 0 { label.clone() } else { String::new() },
                r.method.to_string(),
            ];
            let value = |p: &str, pick: fn(&PointReport<f64>) -> Option<f64>| {
                r.points
                    .get(p)
                    .and_then(pick)
                    .map_or("—".into(), |v| sig(v, DIGITS))
            };
            cells.extend(point_names.iter().map(|p| value(p, |x| x.peak_accel)));
            cells.extend(point_names.iter().map(|p| value(p, |x| x.rms_accel)));
            cells.push(vs_coupled(r, coupled).map_or(String::new(), percent));
            for x in &r.excluded_modes {
                notes.push(format!(
                    "{label}, {} at {section}: {} left out, {}",
                    r.method, x.mode, x.reason
                ));
            }
            table.row(cells);
        }
    }
    let mut out = format!("walkers at {section}: peak and rms acceleration [m/s²]\n");
    out.push_str(&table.render(0));
    for note in notes {
        let _ = writeln!(out, "  note: {note}");
    }
    out
}

/// The factor estimate's difference to coupled at the point where coupled peaks highest, %.
fn vs_coupled(r: &MethodReport<f64>, coupled: Option<&MethodReport<f64>>) -> Option<f64> {
    let coupled = coupled?;
    let (point, _) = coupled
        .points
        .iter()
        .filter_map(|(p, x)| x.peak_accel.map(|v| (p, v)))
        .max_by(|a, b| a.1.total_cmp(&b.1))?;
    r.points
        .get(point)?
        .peak_accel_vs_coupled
        .map(|d| 100.0 * d)
}

fn crowd_tables(crowd: &CrowdReport) -> String {
    let mut out = String::new();
    let Some(first) = crowd.densities.first() else {
        return out;
    };
    let methods: Vec<Method> =
        first
            .results
            .iter()
            .map(|r| r.method)
            .fold(Vec::new(), |mut m, x| {
                if !m.contains(&x) {
                    m.push(x);
                }
                m
            });
    let places: Vec<(String, String)> = first
        .results
        .iter()
        .flat_map(|r| {
            r.points
                .iter()
                .map(|(p, _)| (r.section.clone(), p.to_owned()))
        })
        .fold(Vec::new(), |mut v, x| {
            if !v.contains(&x) {
                v.push(x);
            }
            v
        });
    for (section, point) in places {
        let mut columns = vec![
            ("density".to_string(), Align::Right),
            ("N".into(), Align::Right),
        ];
        columns.extend(methods.iter().map(|m| (m.to_string(), Align::Right)));
        columns.push(("speed (Weidmann)".into(), Align::Right));
        columns.push(("pacing".into(), Align::Right));
        let mut table = Table::new(columns);
        for d in &crowd.densities {
            let mut cells = vec![
                format!("{:.2} ped/m²", d.density_ped_m2),
                d.n_pedestrians.to_string(),
            ];
            for m in &methods {
                let stats = d
                    .results
                    .iter()
                    .find(|r| r.method == *m && r.section == section)
                    .and_then(|r| r.points.get(&point))
                    .and_then(|p| p.peak_accel);
                cells.push(stats.map_or("—".into(), |s| mean_sd(&s)));
            }
            cells.push(format!(
                "{:.2} ({:.2}) m/s",
                d.mean_speed_m_s, d.weidmann_speed_m_s
            ));
            cells.push(format!("{:.2} Hz", d.mean_pacing_hz));
            table.row(cells);
        }
        let _ = writeln!(
            out,
            "\ncrowd {} at {section} {point}: mean peak acceleration ± sd [95 % CI of the mean] (m/s²) over {} runs",
            crowd.case, crowd.runs
        );
        out.push_str(&table.render(0));
    }
    out
}

/// The dampers and walkers' bodies, and the responses with and without them.
fn attached(report: &Report) -> String {
    let mut out = String::new();
    let notes = super::attached::notes(report);
    if notes.is_empty() {
        return out;
    }
    out.push_str("\nattached to the deck\n");
    for note in notes {
        let _ = writeln!(out, "  {note}");
    }
    for comparison in super::attached::comparisons(report) {
        let columns = (comparison.header.iter().enumerate()).map(|(i, h)| {
            let align = if comparison.numeric.contains(&i) {
                Align::Right
            } else {
                Align::Left
            };
            (h.clone(), align)
        });
        let mut table = Table::new(columns);
        for row in comparison.rows {
            table.row(row);
        }
        let _ = writeln!(out, "\n{}", comparison.title);
        out.push_str(&table.render(0));
    }
    out
}

fn symbol(outcome: Outcome, styled: bool) -> String {
    let (mark, colour) = match outcome {
        Outcome::Pass => ("✓", AnsiColor::Green),
        Outcome::Fail => ("✗", AnsiColor::Red),
        Outcome::Inconclusive => ("?", AnsiColor::Yellow),
        Outcome::Info => ("ℹ", AnsiColor::Blue),
    };
    if styled {
        let style = Style::new().fg_color(Some(colour.into())).bold();
        format!("{style}{mark}{style:#}")
    } else {
        mark.to_owned()
    }
}

/// The checks, the rule findings and the verdict.
fn outcomes(report: &Report, styled: bool) -> String {
    let mut out = String::new();
    if !report.checks.is_empty() {
        out.push_str("\nchecks\n");
        let width = report
            .checks
            .iter()
            .map(|c| c.name.chars().count())
            .max()
            .unwrap_or(0);
        for c in &report.checks {
            let name = format!("{:width$}", c.name);
            let detail = match (c.value, &c.governing) {
                (Some(v), Some(g)) => {
                    let holds = c.outcome == Outcome::Pass;
                    let op = shown_op(c.op, holds);
                    let margin = c.margin_percent.map_or(String::new(), |m| {
                        if m >= 0.0 {
                            format!("margin {m:.0} %")
                        } else {
                            format!("over by {:.0} %", -m)
                        }
                    });
                    format!(
                        "{} {op} {} {}   {}   {margin}",
                        sig(v, DIGITS),
                        sig(c.limit, DIGITS),
                        c.unit,
                        g.describe()
                    )
                }
                _ => c.reason.clone().unwrap_or_default(),
            };
            let _ = writeln!(
                out,
                "  {} {name}   {}",
                symbol(c.outcome, styled),
                detail.trim_end()
            );
            if let Some(m) = &c.marginal {
                let _ = writeln!(out, "    ⚠ {}", m.describe(c.unit));
            }
        }
    }
    if !report.findings.is_empty() {
        out.push_str("\nrules\n");
        let width = report
            .findings
            .iter()
            .map(|f| f.code.len())
            .max()
            .unwrap_or(0);
        for f in &report.findings {
            let at = f.place_suffix();
            let _ = writeln!(
                out,
                "  {} {:width$}   {}{at}",
                symbol(f.outcome, styled),
                f.code,
                f.message
            );
            if let Some(m) = &f.marginal {
                let _ = writeln!(out, "    ⚠ {}", m.describe("m/s²"));
            }
        }
    }
    let verdict = &report.verdict;
    let word = match verdict.outcome {
        Outcome::Pass => "PASS",
        Outcome::Fail => "FAIL",
        Outcome::Inconclusive | Outcome::Info => "INCONCLUSIVE",
    };
    let word = if styled {
        let colour = match verdict.outcome {
            Outcome::Pass => AnsiColor::Green,
            Outcome::Fail => AnsiColor::Red,
            _ => AnsiColor::Yellow,
        };
        let style = Style::new().fg_color(Some(colour.into())).bold();
        format!("{style}{word}{style:#}")
    } else {
        word.to_owned()
    };
    let marginal = if verdict.marginal.is_empty() {
        String::new()
    } else {
        format!(
            ", marginal: {} could turn with another random sample",
            verdict.marginal.join("; ")
        )
    };
    if verdict.reasons.is_empty() {
        let _ = writeln!(out, "\nverdict: {word}{marginal}");
    } else {
        let _ = writeln!(
            out,
            "\nverdict: {word} ({}){marginal}",
            verdict.reasons.join("; ")
        );
    }
    out
}

/// The comparison as it turned out: `<` when `value < limit` held, `≥` when it did not.
fn shown_op(op: Op, holds: bool) -> &'static str {
    match (op, holds) {
        (Op::Lt, true) | (Op::Ge, false) => "<",
        (Op::Le, true) | (Op::Gt, false) => "≤",
        (Op::Gt, true) | (Op::Le, false) => ">",
        (Op::Ge, true) | (Op::Lt, false) => "≥",
    }
}
