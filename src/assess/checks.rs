//! User checks (`check …` items, the specification's "Checks"): each against every value it
//! matches, the worst one governing.

use super::observations::Observation;
pub use super::outcome::Marginal;
use super::outcome::{Governing, Outcome, governing_index, margin_percent, marginal};
use crate::model::{Check, Scenario};

/// The result of one user check.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckResult {
    /// Index into `Scenario::checks`.
    pub check: usize,
    pub outcome: Outcome,
    /// The governing value, SI; `None` when inconclusive.
    pub value: Option<f64>,
    /// Margin to the limit in % of the limit (negative: exceeded).
    pub margin_percent: Option<f64>,
    pub governing: Option<Governing>,
    /// Why the check is inconclusive, if it is.
    pub reason: Option<String>,
    /// Set when the limit lies inside the 95 % confidence interval of a crowd statistic the
    /// check holds against it: another random sample could turn the outcome.
    pub marginal: Option<Marginal>,
}

/// Evaluates every user check of the scenario.
pub fn evaluate(scenario: &Scenario, observations: &[Observation]) -> Vec<CheckResult> {
    scenario
        .checks
        .iter()
        .enumerate()
        .map(|(i, check)| evaluate_one(scenario, i, check, observations))
        .collect()
}

/// Whether a check looks at an observation: its metric, method, cases, sections and point.
fn matches(scenario: &Scenario, check: &Check, o: &Observation) -> bool {
    o.metric == check.metric
        && o.method == check.method
        && check.cases.contains(&o.case)
        && check.responses.contains(&o.response)
        && scenario.analysis.responses[o.response].points[o.point].name == check.point
}

fn evaluate_one(
    scenario: &Scenario,
    index: usize,
    check: &Check,
    observations: &[Observation],
) -> CheckResult {
    let matched: Vec<&Observation> = observations
        .iter()
        .filter(|o| matches(scenario, check, o))
        .collect();
    let inconclusive = |reason: String| CheckResult {
        check: index,
        outcome: Outcome::Inconclusive,
        value: None,
        margin_percent: None,
        governing: None,
        reason: Some(reason),
        marginal: None,
    };
    let mut values = Vec::with_capacity(matched.len());
    for o in &matched {
        match o.value.pick(check.stat) {
            Ok(v) => values.push(v),
            Err(why) => {
                let at = Governing::of(scenario, o).describe();
                return inconclusive(format!("no value at {at}: {why}"));
            }
        }
    }
    let Some(worst) = governing_index(&values, check.op) else {
        return inconclusive("no computed value matches this check".into());
    };
    let value = values[worst];
    let holds = check.op.holds(value, check.limit);
    CheckResult {
        check: index,
        outcome: if holds { Outcome::Pass } else { Outcome::Fail },
        value: Some(value),
        margin_percent: Some(margin_percent(value, check.limit, check.op)),
        governing: Some(Governing::of(scenario, matched[worst])),
        reason: None,
        marginal: marginal(scenario, check.stat, check.limit, &matched, worst, holds),
    }
}
