//! The solvers: load models, walk geometry, modal forces and integration, the bending /
//! coupled / factor frameworks, the pedestrian simulator and the bridge–crowd study. [`run`]
//! executes the jobs of [`crate::plan::plan`] and returns the typed [`results`] that the
//! later stages read.
//!
//! The path from footfalls to results is public so that other excitations (crowds) reuse it:
//! a `Vec<`[`load::Footfall`]`>` → [`grid::TimeGrid`] → [`frameworks::analyse`].

pub mod attached;
pub mod code;
pub mod crowd;
pub mod crowd_study;
pub mod frameworks;
pub mod grid;
pub mod load;
// Its documentation points readers of the code at private constants.
#[allow(rustdoc::private_intra_doc_links)]
pub mod metrics;
pub mod modal;
pub mod results;
pub mod sdof;
pub mod trace;
pub mod walk;

#[cfg(test)]
mod testing;
#[cfg(test)]
mod tests;

use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, Ordering};

use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::model::{Checked, LoadCase, Scenario};
use crate::plan::{Job, WalkerJob};
use crowd_study::CrowdRun;
use grid::TimeGrid;
pub use results::{JobResult, WalkerResult};

/// A job that could not produce a trustworthy result.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SolveError {
    /// A modal response overflowed or became NaN (only absurd inputs can do that).
    #[error("the response of mode `{mode}` is not finite")]
    NonFinite { mode: String },
    /// An error in the job of a load case.
    #[error("load case `{case}`: {source}")]
    Case {
        case: String,
        #[source]
        source: Box<SolveError>,
    },
    /// A crowd realisation failed (a diverging simulation names its job).
    #[error(transparent)]
    Crowd(#[from] crowd_study::JobError),
    /// A crowd realisation asked for by [`trace::trace`] diverged, so it has no trace.
    #[error("crowd realisation ({job}) diverged: {why}")]
    Diverged {
        job: crowd_study::JobId,
        why: String,
    },
    /// The run was cancelled (Ctrl-C) before every job was done.
    #[error("cancelled")]
    Cancelled,
}

/// What one job produced: a walker's result, or one realisation of a crowd.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum JobOutput {
    #[serde(rename = "pedestrian")]
    Walker(WalkerResult),
    #[serde(rename = "crowd_run")]
    CrowdRun(CrowdRun),
}

/// How far a run has got, as reported after each finished job.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Progress {
    /// Jobs finished and in all.
    pub done: usize,
    pub jobs: usize,
    /// The [`Job::work`] of the finished jobs, and of all: crowd realisations at high density
    /// cost several times those at low density, so time left is estimated from these.
    pub work_done: f64,
    pub work: f64,
}

/// What a long run reports and obeys: `progress` after each finished job (from any thread),
/// and `cancel`, checked before each job starts.
#[derive(Clone, Copy, Default)]
pub struct Control<'a> {
    pub progress: Option<&'a (dyn Fn(Progress) + Sync)>,
    pub cancel: Option<&'a AtomicBool>,
}

/// Executes `jobs` in parallel (rayon) and returns their results in job order, which are
/// byte-identical whatever the number of threads: each job is pure and sequential inside.
/// The first failing job, in job order, gives the error.
pub fn run(scenario: &Checked<Scenario>, jobs: &[Job]) -> Result<Vec<JobResult>, SolveError> {
    run_with(scenario, jobs, Control::default())
}

/// [`run`] with progress reports and cancellation. A cancelled run returns
/// [`SolveError::Cancelled`] and no result at all.
pub fn run_with(
    scenario: &Checked<Scenario>,
    jobs: &[Job],
    control: Control,
) -> Result<Vec<JobResult>, SolveError> {
    results_of(scenario, outputs(scenario, jobs, control)?)
}

/// The results of a scenario from its jobs' outputs in job order: [`merge`]d, then the sheet
/// of every declared design-code case (computed from the scenario alone, needing no job).
pub fn results_of(
    scenario: &Checked<Scenario>,
    outputs: Vec<JobOutput>,
) -> Result<Vec<JobResult>, SolveError> {
    let mut results = merge(scenario, outputs);
    results.extend(code::sheets(scenario)?.into_iter().map(JobResult::Code));
    Ok(results)
}

/// Executes `jobs` as [`run_with`] does and returns each job's own output, in job order, not
/// yet merged: one machine's share of a sharded study, merged later with the others'.
pub fn outputs(
    scenario: &Checked<Scenario>,
    jobs: &[Job],
    control: Control,
) -> Result<Vec<JobOutput>, SolveError> {
    let cancelled = || control.cancel.is_some_and(|c| c.load(Ordering::Relaxed));
    let work: Vec<f64> = jobs.iter().map(|job| job.work(scenario)).collect();
    let total = work.iter().sum();
    // Jobs and work finished so far, updated together.
    let finished = Mutex::new((0, 0.0));
    let outputs: Vec<Result<JobOutput, SolveError>> = jobs
        .par_iter()
        .zip(&work)
        .map(|(job, &cost)| {
            if cancelled() {
                return Err(SolveError::Cancelled);
            }
            let out = run_job_with(scenario, job, control.cancel);
            if let Some(progress) = control.progress {
                let mut f = finished
                    .lock()
                    .unwrap_or_else(|poisoned| poisoned.into_inner());
                *f = (f.0 + 1, f.1 + cost);
                progress(Progress {
                    done: f.0,
                    jobs: jobs.len(),
                    work_done: f.1,
                    work: total,
                });
            }
            out
        })
        .collect();
    if cancelled() {
        return Err(SolveError::Cancelled);
    }
    outputs.into_iter().collect()
}

/// Executes one job.
pub fn run_job(scenario: &Checked<Scenario>, job: &Job) -> Result<JobOutput, SolveError> {
    run_job_with(scenario, job, None)
}

/// [`run_job`], stopping a crowd realisation within one simulation step once `cancel` is set.
pub fn run_job_with(
    scenario: &Checked<Scenario>,
    job: &Job,
    cancel: Option<&AtomicBool>,
) -> Result<JobOutput, SolveError> {
    match job {
        Job::Walker(job) => run_walker(scenario, job).map(JobOutput::Walker),
        Job::Crowd(job) => crowd_study::run(scenario, job, &crowd::SfmParams::default(), cancel)
            .map(JobOutput::CrowdRun),
    }
}

/// Merges job outputs, in job order (possibly gathered from several machines), into results:
/// walkers as they are, and the realisations of each crowd case, which are consecutive, into
/// its statistics.
pub fn merge(scenario: &Scenario, outputs: Vec<JobOutput>) -> Vec<JobResult> {
    let mut results = Vec::new();
    let mut runs: Vec<CrowdRun> = Vec::new();
    let flush = |runs: &mut Vec<CrowdRun>, results: &mut Vec<JobResult>| {
        if !runs.is_empty() {
            results.push(JobResult::Crowd(crowd_study::merge(scenario, runs)));
            runs.clear();
        }
    };
    for output in outputs {
        match output {
            JobOutput::Walker(w) => {
                flush(&mut runs, &mut results);
                results.push(JobResult::Walker(w));
            }
            JobOutput::CrowdRun(r) => {
                if runs.last().is_some_and(|last| last.case != r.case) {
                    flush(&mut runs, &mut results);
                }
                runs.push(r);
            }
        }
    }
    flush(&mut runs, &mut results);
    results
}

fn run_walker(scenario: &Scenario, job: &WalkerJob) -> Result<WalkerResult, SolveError> {
    Ok(walker_response(scenario, job)?.0)
}

/// A walker's result, with its footfalls and the frameworks' [`Solved`] response that
/// [`trace`] exports.
fn walker_response(
    scenario: &Scenario,
    job: &WalkerJob,
) -> Result<(WalkerResult, walk::Walk, frameworks::Solved), SolveError> {
    let LoadCase::Pedestrian(walker) = &scenario.cases[job.case] else {
        unreachable!("the planner makes walker jobs of pedestrian cases only")
    };
    let deck = &scenario.deck;
    let walk = walk::walk(deck, walker, &job.path);
    let step = frameworks::max_step(&scenario.analysis, &scenario.modes);
    let arm = |section: usize| job.path.lateral(deck, deck.sections[section].station);
    let mut attachments = attached::Attachments {
        fixed: attached::jobs::dampers(scenario),
        moving: Vec::new(),
    };
    if let Some(interaction) = &walker.interaction {
        let human = attached::human::WalkingHuman::from(interaction);
        (attachments.moving).push(attached::Moving::walker(deck, walker, &job.path, human));
    }
    let excitation = attached::jobs::Excitation {
        start: frameworks::Start::Rest,
        footfalls: &walk.footfalls,
        with: attachments.walker_grid(&walk.footfalls, walk.duration, step),
        without: TimeGrid::for_footfalls(&walk.footfalls, 0.0, walk.duration, step),
    };
    let (solved, attached) =
        attached::jobs::with_and_without(scenario, excitation, arm, &attachments).map_err(|e| {
            SolveError::Case {
                case: walker.name.clone(),
                source: Box::new(e),
            }
        })?;
    let result = WalkerResult {
        case: job.case,
        name: walker.name.clone(),
        offset: job.offset,
        path: job.path,
        pacing: walk.gait.pacing,
        step_length: walk.step_length,
        period: walk.gait.period,
        contact: walk.gait.contact,
        dlf: walk.gait.dlf,
        footfalls: walk.footfalls.len(),
        duration: walk.duration,
        histories: solved.histories(),
        profiles: solved.profiles(deck, &scenario.modes, &scenario.analysis),
        analysed: solved.analysed.clone(),
        attached: attached.map(Box::new),
    };
    Ok((result, walk, solved))
}
