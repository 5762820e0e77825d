//! The walker jobs of a scenario, solved: for tests of walkers alone, the crowd study being
//! the crowd tests' business.

use fbs::model::{Checked, Scenario};
use fbs::solve::results::WalkerResult;

/// Every walker of `scenario`, solved, in the plan's order.
pub fn solve(scenario: &Checked<Scenario>) -> Vec<WalkerResult> {
    let jobs: Vec<_> = fbs::plan::plan(scenario)
        .into_iter()
        .filter(|j| matches!(j, fbs::plan::Job::Walker(_)))
        .collect();
    // The run adds the rule sets' own design-code cases: left out.
    let results = fbs::solve::run(scenario, &jobs).expect("solves");
    (results.into_iter())
        .filter_map(|r| match r {
            fbs::solve::JobResult::Walker(w) => Some(w),
            _ => None,
        })
        .collect()
}
