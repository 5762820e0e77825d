//! Reports: one serialisable [`Report`] rendered as text, JSON, Markdown or HTML.

mod attached;
mod build;
mod code_html;
mod code_sheet;
mod code_table;
mod contents;
mod format;
pub mod html;
pub mod markdown;
pub mod numbers;
mod ordered;
mod plot;
mod table;
pub mod text;
pub mod variation;

pub use build::{Inputs, build};
pub use contents::*;
pub use format::Format;
pub use ordered::{Ordered, round};

/// The JSON contract: the report with two-space indentation and a final newline.
pub fn json(report: &Report) -> String {
    let mut s = serde_json::to_string_pretty(report).expect("a report always serialises");
    s.push('\n');
    s
}

/// Renders the report in `format`; `styled` adds terminal colours to text.
pub fn render(report: &Report, format: Format, styled: bool) -> String {
    match format {
        Format::Text => text::render(report, styled),
        Format::Json => json(report),
        Format::Markdown => markdown::render(report),
        Format::Html => html::render(report),
    }
}
