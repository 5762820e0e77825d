//! The HTML report's design-code section: per code case its load model, inputs, the
//! calculation sheet as a table, the governing values, and the chart of the guide's
//! coefficient against frequency with every mode's frequencies marked.

use std::fmt::Write;

use super::code_table;
use super::contents::{CaseReport, CodeReport, Report};
use super::html::escape;
use super::table::Align;

/// The code cases of the report, in order.
pub fn cases(report: &Report) -> Vec<&CodeReport> {
    report
        .cases
        .iter()
        .filter_map(|c| match c {
            CaseReport::Code(c) => Some(c),
            _ => None,
        })
        .collect()
}

/// A case's heading, load model, inputs, sheet and governing values.
pub fn sheet(case: &CodeReport) -> String {
    let mut out = String::new();
    let name = if case.declared {
        format!("code <code>{}</code>", escape(&case.case))
    } else {
        format!(
            "<code>{}</code>, the rule set's own load cases",
            escape(&case.case)
        )
    };
    let _ = writeln!(
        out,
        "<h3>{name}</h3>\n<p>{}.</p>\n<p>{}</p>",
        escape(&case.load_model),
        escape(&code_table::inputs(case))
    );
    out.push_str(&table(
        "calculation sheet: accelerations in m/s²",
        &code_table::sheet(case),
    ));
    out.push_str("<ul class=\"governing\">\n");
    for line in code_table::governing(case) {
        let _ = writeln!(out, "<li>governing {}</li>", escape(&line));
    }
    out.push_str("</ul>\n");
    out
}

/// The caption of a case's coefficient chart.
pub fn caption(case: &CodeReport) -> String {
    format!(
        "The guide's coefficient against frequency for <code>{}</code>, with each mode's \
         frequency on the empty deck (dashed) and the loaded deck (solid): every line of the \
         sheet reads the curve at its own frequency.",
        escape(&case.case)
    )
}

/// A table of cells as an HTML results table under `caption`.
pub fn table(caption: &str, sheet: &code_table::SheetTable) -> String {
    let mut out = format!(
        "<div class=\"tables\">\n<table class=\"results\">\n<caption>{}</caption>\n<thead><tr>",
        escape(caption)
    );
    let class = |a: &Align| match a {
        Align::Left => "",
        Align::Right => " class=\"num\"",
    };
    for (head, align) in &sheet.columns {
        let _ = write!(out, "<th{}>{}</th>", class(align), escape(head));
    }
    out.push_str("</tr></thead>\n<tbody>\n");
    for row in &sheet.rows {
        out.push_str("<tr>");
        for (cell, (_, align)) in row.iter().zip(&sheet.columns) {
            let _ = write!(out, "<td{}>{}</td>", class(align), escape(cell));
        }
        out.push_str("</tr>\n");
    }
    out.push_str("</tbody>\n</table>\n</div>\n");
    out
}
