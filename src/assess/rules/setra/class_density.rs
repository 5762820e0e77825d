//! `SETRA-DENSITY`: the crowd density of the footbridge class must be analysed.

use super::{calls_for_calculation, class_density, vertical_range};
use crate::assess::outcome::Outcome;
use crate::assess::rules::registry::{RuleInfo, Status};
use crate::assess::rules::shared::density_finding;
use crate::assess::rules::{Context, Finding};

pub const RULE: RuleInfo = RuleInfo {
    code: "SETRA-DENSITY",
    set: "setra",
    summary: "crowd density of the footbridge class not analysed",
    status: Status::Stable,
    clause: "Sétra/AFGC (2006), §2.1 (footbridge classes) and Table 2.5 (load cases to run)",
    limits: "class I: 1.0 ped/m²; class II: 0.8 ped/m²; class III: 0.5 ped/m²; class IV: no calculation",
    source: "design-codes.md §2.1 and §2.4, SCIA tutorial S1 [S], with S4/S5 [C]",
    explanation: include_str!("class_density.md"),
    evaluate,
};

fn evaluate(ctx: &Context) -> Vec<Finding> {
    let Some(class) = ctx.option("class") else {
        return vec![Finding::note(
            RULE.code,
            Outcome::Info,
            "no footbridge class given (`rules setra { class II }`): the class density is not checked"
                .into(),
        )];
    };
    let Some(density) = class_density(class) else {
        return vec![Finding::note(
            RULE.code,
            Outcome::Info,
            format!("class {class}: the guide requires no dynamic calculation"),
        )];
    };
    let needing: Vec<String> = ctx
        .scenario
        .modes
        .iter()
        .filter(|m| calls_for_calculation(class, vertical_range(m.frequency)))
        .map(|m| format!("{} in range {}", m.name, vertical_range(m.frequency)))
        .collect();
    vec![density_finding(
        ctx,
        RULE.code,
        &format!("class {class}"),
        density,
        &needing,
    )]
}
