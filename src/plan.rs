//! From load cases to independent solver jobs.
//!
//! A job is pure: the checked scenario and the job in, one result out, no shared state. So
//! jobs run in any order, on any number of threads (see [`crate::solve::run`]), and a large
//! study can be split across machines by job index and merged.

use serde::Serialize;

use crate::model::{Checked, LoadCase, Path, Scenario};
use crate::solve::walk::WalkPath;

/// One unit of solver work.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Job {
    /// One walker crossing on one path line.
    Walker(WalkerJob),
}

/// One walker crossing: a `pedestrian` case, or one offset of its sweep.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WalkerJob {
    /// Index into `Scenario::cases` (a [`LoadCase::Pedestrian`]).
    pub case: usize,
    pub path: WalkPath,
    /// The offset when the case is a sweep (`path offset … to … step …`), m.
    pub offset: Option<f64>,
}

/// The jobs of a scenario in case order: one per `pedestrian` case, one per offset of a sweep.
/// Crowd cases are planned by the crowd simulator.
pub fn plan(scenario: &Checked<Scenario>) -> Vec<Job> {
    let mut jobs = Vec::new();
    for (case, load) in scenario.cases.iter().enumerate() {
        let LoadCase::Pedestrian(walker) = load else {
            continue;
        };
        let walker_job = |path, offset| Job::Walker(WalkerJob { case, path, offset });
        match &walker.path {
            Path::Along { line, inset } => jobs.push(walker_job(
                WalkPath::Along {
                    line: *line,
                    inset: *inset,
                },
                None,
            )),
            Path::Offset(d) => jobs.push(walker_job(WalkPath::Offset(*d), None)),
            Path::Sweep(offsets) => jobs.extend(
                offsets
                    .iter()
                    .map(|&d| walker_job(WalkPath::Offset(d), Some(d))),
            ),
        }
    }
    jobs
}
