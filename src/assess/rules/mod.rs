//! Built-in design-code rules (EN 1990, Sétra, HIVOSS), in ruff's shape: one rule's
//! evaluation per file, one [`registry`] from code to evaluation. Codes, sets, options and
//! explanations are the [`crate::catalogue`]'s, and so is the [`Selection`] of rules to run.

pub mod en1990;
mod guide_cases;
pub mod hivoss;
pub mod registry;
pub mod setra;
mod shared;

use super::observations::Observation;
use super::outcome::{Governing, Marginal, Outcome};
use crate::catalogue::selection::Selection;
use crate::model::{Metric, Scenario};
use crate::solve::results::Sheet;

/// What a rule sees: the scenario, every computed value, and its set's options.
pub struct Context<'a> {
    pub scenario: &'a Scenario,
    pub observations: &'a [Observation],
    /// Every design-code sheet: the declared `code` cases and the rule sets' own.
    pub sheets: &'a [&'a Sheet],
    /// Options of the rule's set, e.g. `[("class", "II")]`, already validated.
    pub options: &'a [(String, String)],
}

impl Context<'_> {
    /// The value of an option of the rule's set, if given.
    pub fn option(&self, key: &str) -> Option<&str> {
        self.options
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v.as_str())
    }
}

/// One finding of a rule.
#[derive(Debug, Clone, PartialEq)]
pub struct Finding {
    pub code: &'static str,
    pub outcome: Outcome,
    /// One line in the reader's terms, e.g. "V2 at 3.38 Hz is in Sétra range 3 (low risk)".
    pub message: String,
    /// The governing value and the limit it was held against, SI units, when there are any.
    pub value: Option<f64>,
    pub limit: Option<f64>,
    /// What `value` and `limit` measure, when there are any.
    pub metric: Option<Metric>,
    pub governing: Option<Governing>,
    /// Set when the limit lies inside the 95 % confidence interval of a crowd's mean peak
    /// the rule holds against it, as for user checks.
    pub marginal: Option<Marginal>,
}

impl Finding {
    /// A finding with a message only (informational, or inconclusive with its reason).
    pub fn note(code: &'static str, outcome: Outcome, message: String) -> Finding {
        Finding {
            code,
            outcome,
            message,
            value: None,
            limit: None,
            metric: None,
            governing: None,
            marginal: None,
        }
    }
}

/// Runs every selected rule, in registry order.
pub fn evaluate(
    scenario: &Scenario,
    observations: &[Observation],
    sheets: &[&Sheet],
    selection: &Selection,
) -> Vec<Finding> {
    selection
        .rules
        .iter()
        .flat_map(|rule| {
            let ctx = Context {
                scenario,
                observations,
                sheets,
                options: selection.options_of(rule.set),
            };
            (registry::evaluation(rule).evaluate)(&ctx)
        })
        .collect()
}
