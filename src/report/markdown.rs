//! The Markdown report: a verdict line and summary tables fit for a CI job summary or a
//! pull-request comment.

use std::fmt::Write;

use super::contents::*;
use super::numbers::{mean_sd, sig};
use crate::assess::outcome::Outcome;

const DIGITS: i32 = 3;

fn emoji(outcome: Outcome) -> &'static str {
    match outcome {
        Outcome::Pass => "✅",
        Outcome::Fail => "❌",
        Outcome::Inconclusive => "❓",
        Outcome::Info => "ℹ️",
    }
}

/// Escapes the characters that would break a table cell, and those a Markdown renderer would
/// take for HTML (`<img onerror=…>` in a check's name) or for an entity: `<` before what
/// starts a tag, `&` before what starts an entity. A `<` before a space, as in
/// `peak accel < 5 mm`, stays readable.
fn cell(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    let mut chars = s.chars().peekable();
    while let Some(c) = chars.next() {
        let next = chars.peek().copied().unwrap_or(' ');
        match c {
            '<' if next.is_alphanumeric() || matches!(next, '/' | '!' | '?') => {
                out.push_str("&lt;")
            }
            '>' => out.push_str("&gt;"),
            '&' if next.is_alphanumeric() || next == '#' => out.push_str("&amp;"),
            '|' => out.push_str("\\|"),
            '\n' => out.push(' '),
            c => out.push(c),
        }
    }
    out
}

/// `s` as a code span: HTML is not interpreted there, only a backtick would end it early.
fn code(s: &str) -> String {
    format!("`{}`", s.replace('`', "'").replace('\n', " "))
}

pub fn render(report: &Report) -> String {
    let mut out = String::new();
    let verdict = &report.verdict;
    let word = match verdict.outcome {
        Outcome::Pass => "pass",
        Outcome::Fail => "fail",
        Outcome::Inconclusive | Outcome::Info => "inconclusive",
    };
    let _ = writeln!(
        out,
        "## {} {}: **{word}**\n",
        emoji(verdict.outcome),
        cell(&report.title)
    );
    if !verdict.reasons.is_empty() {
        let reasons: Vec<String> = verdict.reasons.iter().map(|r| code(r)).collect();
        let _ = writeln!(out, "Decided by {}.\n", reasons.join(", "));
    }
    if !verdict.marginal.is_empty() {
        let names: Vec<String> = verdict
            .marginal
            .iter()
            .map(|n| format!("`{}`", cell(n)))
            .collect();
        let _ = writeln!(
            out,
            "⚠️ **Marginal**: {} could turn with another random sample (the limit lies inside its \
             95 % confidence interval).\n",
            names.join(", ")
        );
    }
    if !report.warnings.is_empty() {
        out.push_str("**Warnings about the input** (the run ran regardless):\n\n");
        for w in &report.warnings {
            let _ = writeln!(
                out,
                "- ⚠️ `{}` `{}`: {}. {}",
                w.code,
                w.place(),
                cell(&w.message),
                cell(&w.help)
            );
        }
        out.push('\n');
    }
    if !report.checks.is_empty() {
        out.push_str(
            "| | check | value | limit | governing | margin |\n|---|---|---:|---:|---|---:|\n",
        );
        for c in &report.checks {
            let value = c
                .value
                .map_or("—".into(), |v| format!("{} {}", sig(v, DIGITS), c.unit));
            let at = c.place();
            let mut margin = c
                .margin_percent
                .map_or(String::new(), |m| format!("{m:.0} %"));
            if let Some(m) = &c.marginal {
                margin.push_str(&format!(" ⚠️ {}", cell(&m.describe(c.unit))));
            }
            let _ = writeln!(
                out,
                "| {} | {} | {value} | {} {} {} | {} | {margin} |",
                emoji(c.outcome),
                cell(&c.name),
                c.op.symbol(),
                sig(c.limit, DIGITS),
                c.unit,
                cell(&at)
            );
        }
        out.push('\n');
    }
    if !report.findings.is_empty() {
        out.push_str("| | rule | finding |\n|---|---|---|\n");
        for f in &report.findings {
            let mut at = cell(&f.place_suffix());
            if let Some(m) = &f.marginal {
                at.push_str(&format!(" ⚠️ {}", cell(&m.describe("m/s²"))));
            }
            let _ = writeln!(
                out,
                "| {} | `{}` | {}{at} |",
                emoji(f.outcome),
                f.code,
                cell(&f.message),
            );
        }
        out.push('\n');
    }
    if let Some(v) = &report.variation {
        out.push_str(&variation(v));
    }
    out.push_str(&walkers(report));
    out.push_str(&crowds(report));
    out.push_str(&attached(report));
    for case in &report.cases {
        if let CaseReport::Code(code) = case {
            out.push_str(&code_sheet(code));
        }
    }
    out.push_str(&provenance(&report.provenance));
    out
}

/// The calculation's record: build, inputs with hashes, steps, samples, models, references.
fn provenance(p: &Provenance) -> String {
    let mut out = format!("### Provenance\n\n- {}; {}\n", p.built(), p.steps());
    for f in &p.inputs {
        let _ = writeln!(out, "- `{}` SHA-256 `{}`", f.file, f.sha256);
    }
    for c in &p.crowds {
        let _ = writeln!(out, "- {}", cell(&c.describe()));
    }
    for m in &p.load_models {
        let _ = writeln!(out, "- {}: {}", cell(m.model), m.source);
    }
    out.push_str("\nReferences:\n\n");
    for r in &p.references {
        let _ = writeln!(out, "- {}: {}.", r.key, r.full);
    }
    out
}

/// A code case's calculation sheet, folded: its load model, inputs, lines and governing
/// values.
fn code_sheet(case: &CodeReport) -> String {
    let mut out = String::new();
    let what = if case.declared {
        format!("Code case `{}`", cell(&case.case))
    } else {
        format!("`{}`, the rule set's own load cases", cell(&case.case))
    };
    let _ = writeln!(
        out,
        "<details><summary>{what}: {}</summary>\n",
        cell(&case.load_model)
    );
    let _ = writeln!(out, "{}\n", cell(&super::code_table::inputs(case)));
    out.push_str(&sheet_table(&super::code_table::sheet(case)));
    for line in super::code_table::governing(case) {
        let _ = writeln!(out, "Governing: {}  ", cell(&line));
    }
    out.push_str("\n</details>\n\n");
    out
}

/// One table of peak accelerations per walker, method and point.
fn walkers(report: &Report) -> String {
    let mut out = String::new();
    let rows: Vec<(&WalkerReport, &MethodReport<f64>)> = report
        .cases
        .iter()
        .filter_map(|c| match c {
            CaseReport::Pedestrian(w) => Some(w),
            CaseReport::Crowd(_) | CaseReport::Code(_) => None,
        })
        .flat_map(|w| w.results.iter().map(move |r| (w, r)))
        .collect();
    let Some((_, first)) = rows.first() else {
        return out;
    };
    let points: Vec<&str> = first.points.iter().map(|(p, _)| p).collect();
    let _ = writeln!(
        out,
        "<details><summary>Walkers: peak acceleration [m/s²]</summary>\n"
    );
    let _ = writeln!(out, "| case | method | section | {} |", points.join(" | "));
    let _ = writeln!(out, "|---|---|---|{}", "---:|".repeat(points.len()));
    for (w, r) in rows {
        let label = w.label();
        let values: Vec<String> = points
            .iter()
            .map(|p| {
                r.points
                    .get(p)
                    .and_then(|x| x.peak_accel)
                    .map_or("—".into(), |v| sig(v, DIGITS))
            })
            .collect();
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} |",
            cell(&label),
            r.method,
            cell(&r.section),
            values.join(" | ")
        );
    }
    out.push_str("\n</details>\n\n");
    out
}

/// Per crowd case: mean ± sd of the peak acceleration per density, method and point.
fn crowds(report: &Report) -> String {
    let mut out = String::new();
    for case in &report.cases {
        let CaseReport::Crowd(crowd) = case else {
            continue;
        };
        let Some(first) = crowd.densities.first() else {
            continue;
        };
        let columns = first.columns();
        let _ = writeln!(
            out,
            "<details><summary>Crowd {}: mean peak acceleration ± sd [95 % CI of the mean] (m/s²), {} runs per density</summary>\n",
            cell(&crowd.case),
            crowd.runs
        );
        let heads: Vec<String> = columns
            .iter()
            .map(|c| format!("{} {} {}", c.method, c.section, c.point))
            .collect();
        let _ = writeln!(
            out,
            "| density [ped/m²] | N | speed (Weidmann) [m/s] | {} |",
            heads.join(" | ")
        );
        let _ = writeln!(out, "|---:|---:|---:|{}", "---:|".repeat(columns.len()));
        for d in &crowd.densities {
            let values: Vec<String> = columns
                .iter()
                .map(|c| {
                    d.results
                        .iter()
                        .find(|r| r.method == c.method && r.section == c.section)
                        .and_then(|r| r.points.get(c.point))
                        .and_then(|x| x.peak_accel)
                        .map_or("—".into(), |st| mean_sd(&st))
                })
                .collect();
            let _ = writeln!(
                out,
                "| {:.2} | {} | {:.2} ({:.2}) | {} |",
                d.density_ped_m2,
                d.n_pedestrians,
                d.mean_speed_m_s,
                d.weidmann_speed_m_s,
                values.join(" | ")
            );
        }
        out.push_str("\n</details>\n\n");
    }
    out
}

/// Dampers and walkers' bodies, and the responses with and without them.
fn attached(report: &Report) -> String {
    let mut out = String::new();
    let notes = super::attached::notes(report);
    if notes.is_empty() {
        return out;
    }
    out.push_str("<details><summary>Dampers and human–structure interaction</summary>\n\n");
    for note in notes {
        let _ = writeln!(out, "- {}", cell(&note));
    }
    for comparison in super::attached::comparisons(report) {
        let _ = writeln!(out, "\n{}\n", cell(&comparison.title));
        let header: Vec<String> = comparison.header.iter().map(|h| cell(h)).collect();
        let _ = writeln!(out, "| {} |", header.join(" | "));
        let align: Vec<&str> = (0..header.len())
            .map(|i| {
                if comparison.numeric.contains(&i) {
                    "---:"
                } else {
                    "---"
                }
            })
            .collect();
        let _ = writeln!(out, "|{}|", align.join("|"));
        for row in &comparison.rows {
            let cells: Vec<String> = row.iter().map(|c| cell(c)).collect();
            let _ = writeln!(out, "| {} |", cells.join(" | "));
        }
    }
    out.push_str("\n</details>\n\n");
    out
}

/// A table of cells as a Markdown table, followed by a blank line.
fn sheet_table(sheet: &super::code_table::SheetTable) -> String {
    let mut out = String::new();
    let heads: Vec<String> = sheet.columns.iter().map(|(h, _)| cell(h)).collect();
    let aligns: Vec<&str> = sheet
        .columns
        .iter()
        .map(|(_, a)| match a {
            super::table::Align::Left => "---",
            super::table::Align::Right => "---:",
        })
        .collect();
    let _ = writeln!(out, "| {} |", heads.join(" | "));
    let _ = writeln!(out, "|{}|", aligns.join("|"));
    for row in &sheet.rows {
        let cells: Vec<String> = row.iter().map(|c| cell(c)).collect();
        let _ = writeln!(out, "| {} |", cells.join(" | "));
    }
    out.push('\n');
    out
}

/// The parameter study's tables.
fn variation(v: &VariationReport) -> String {
    let mut out = String::from("### Parameter study\n\n");
    for (caption, sheet) in super::variation::tables(v) {
        let _ = writeln!(out, "{}:\n", cell(&caption));
        out.push_str(&sheet_table(&sheet));
    }
    out
}
