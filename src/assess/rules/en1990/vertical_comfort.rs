//! `EN1990-A2-VERT`: the recommended maximum vertical deck acceleration, 0.7 m/s².

use crate::assess::rules::registry::{RuleInfo, Status};
use crate::assess::rules::shared::{peak_accels, upper_limit};
use crate::assess::rules::{Context, Finding};

/// A2.4.3.2(1): recommended maximum vertical acceleration of any part of the deck.
pub const LIMIT: f64 = 0.7;

pub const RULE: RuleInfo = RuleInfo {
    code: "EN1990-A2-VERT",
    set: "en1990",
    summary: "vertical deck acceleration above the recommended 0.7 m/s²",
    status: Status::Stable,
    clause: "EN 1990:2002/A1:2005, Annex A2, A2.4.3.2(1)",
    limits: "0.7 m/s² vertical, at every response point (a nationally determined parameter)",
    source: "design-codes.md §1, sources S10 (NBN EN 1990 ANB:2021) and S11 (NBN EN 1990/A1), both [S]",
    explanation: include_str!("vertical_comfort.md"),
    evaluate,
};

fn evaluate(ctx: &Context) -> Vec<Finding> {
    let all = peak_accels(ctx, |_| true);
    vec![upper_limit(ctx, RULE.code, &all, LIMIT, |value, holds| {
        if holds {
            format!("peak vertical acceleration {value:.4} m/s² is within 0.7 m/s²")
        } else {
            format!("vertical acceleration {value:.4} m/s² is above 0.7 m/s²")
        }
    })]
}
