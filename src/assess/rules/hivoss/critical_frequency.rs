//! `HIVOSS-FREQ`: modes in the critical frequency range for vertical walking loads.

use super::psi_vertical;
use crate::assess::rules::registry::{RuleInfo, Status};
use crate::assess::rules::shared::per_mode;
use crate::assess::rules::{Context, Finding};

pub const RULE: RuleInfo = RuleInfo {
    code: "HIVOSS-FREQ",
    set: "hivoss",
    summary: "mode in the HIVOSS critical frequency range for vertical walking loads",
    status: Status::Stable,
    clause: "HIVOSS Design of Footbridges Guideline (2008), Step 2 (critical range) and Table 4-6 (ψ)",
    limits: "vertical: 1.25–2.3 Hz (first harmonic, ψ up to 1), 2.5–4.6 Hz (second harmonic, ψ up to 0.25)",
    source: "design-codes.md §3.3, implementations S2 and S8 (which agree), [C]",
    explanation: include_str!("critical_frequency.md"),
    evaluate,
};

fn evaluate(ctx: &Context) -> Vec<Finding> {
    per_mode(ctx, RULE.code, |mode| {
        let f = mode.frequency;
        let psi = psi_vertical(f);
        if psi > 0.0 {
            let harmonic = if f < 2.4 { "first" } else { "second" };
            format!(
                "{} at {f:.2} Hz is in the critical range of the {harmonic} walking harmonic (ψ = {psi:.2})",
                mode.name
            )
        } else {
            format!(
                "{} at {f:.2} Hz is outside the critical ranges (ψ = 0)",
                mode.name
            )
        }
    })
}
