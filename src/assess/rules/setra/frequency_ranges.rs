//! `SETRA-FREQ`: each mode's vertical resonance-risk range.

use super::vertical_range;
use crate::assess::rules::registry::{RuleInfo, Status};
use crate::assess::rules::shared::per_mode;
use crate::assess::rules::{Context, Finding};

pub const RULE: RuleInfo = RuleInfo {
    code: "SETRA-FREQ",
    set: "setra",
    summary: "mode in a Sétra resonance-risk frequency range",
    status: Status::Stable,
    clause: "Sétra/AFGC (2006), §2.3 and Table 2.5 (vertical and longitudinal frequency ranges)",
    limits: "range 1: 1.7–2.1 Hz; range 2: 1.0–1.7 and 2.1–2.6 Hz; range 3: 2.6–5.0 Hz; range 4: below 1.0 or above 5.0 Hz",
    source: "design-codes.md §2.3, public implementations S4 and S5 [C], vertical bands also S6",
    explanation: include_str!("frequency_ranges.md"),
    evaluate,
};

fn evaluate(ctx: &Context) -> Vec<Finding> {
    per_mode(ctx, RULE.code, |mode| {
        let range = vertical_range(mode.frequency);
        let risk = match range {
            1 => "maximum risk of resonance",
            2 => "medium risk of resonance",
            3 => "low risk of resonance",
            _ => "negligible risk of resonance",
        };
        format!(
            "{} at {:.2} Hz is in Sétra range {range} ({risk})",
            mode.name, mode.frequency
        )
    })
}
