//! `HIVOSS-DENSITY`: the crowd density of the traffic class must be analysed.

use super::{psi_vertical, traffic_density};
use crate::assess::outcome::Outcome;
use crate::assess::rules::registry::{RuleInfo, Status};
use crate::assess::rules::shared::density_finding;
use crate::assess::rules::{Context, Finding};

pub const RULE: RuleInfo = RuleInfo {
    code: "HIVOSS-DENSITY",
    set: "hivoss",
    summary: "crowd density of the traffic class not analysed",
    status: Status::Stable,
    clause: "HIVOSS Design of Footbridges Guideline (2008), Step 3a (traffic classes)",
    limits: "TC1: 15 persons on the deck; TC2: 0.2; TC3: 0.5; TC4: 1.0; TC5: 1.5 ped/m²",
    source: "design-codes.md §3.1, S7 [C] and the OCR'd article S24; TC5 also S9",
    explanation: include_str!("traffic_density.md"),
    evaluate,
};

fn evaluate(ctx: &Context) -> Vec<Finding> {
    let Some(class) = ctx.option("traffic") else {
        return vec![Finding::note(
            RULE.code,
            Outcome::Info,
            "no traffic class given (`rules hivoss { traffic TC3 }`): the class density is not checked"
                .into(),
        )];
    };
    let area = ctx.scenario.deck.area();
    let Some(density) = traffic_density(class, area) else {
        return vec![Finding::note(
            RULE.code,
            Outcome::Inconclusive,
            format!("unknown traffic class `{class}`"),
        )];
    };
    let needing: Vec<String> = ctx
        .scenario
        .modes
        .iter()
        .filter(|m| psi_vertical(m.frequency) > 0.0)
        .map(|m| format!("{} in the critical range", m.name))
        .collect();
    vec![density_finding(
        ctx,
        RULE.code,
        &format!("traffic class {class}"),
        density,
        &needing,
    )]
}
