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

/// [`SolveError::Cancelled`] once `cancel` is set: what the solvers' loops look at between
/// chunks of their work.
pub(crate) fn check_cancel(cancel: Option<&AtomicBool>) -> Result<(), SolveError> {
    match cancel {
        Some(flag) if flag.load(Ordering::Relaxed) => Err(SolveError::Cancelled),
        _ => Ok(()),
    }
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
/// `cancel`, checked before each job starts and inside every job's loops, and which
/// acceleration histories to `record`.
#[derive(Clone, Copy, Default)]
pub struct Control<'a> {
    pub progress: Option<&'a (dyn Fn(Progress) + Sync)>,
    pub cancel: Option<&'a AtomicBool>,
    pub record: Record,
}

/// Which acceleration histories a run keeps in its results ([`WalkerResult::histories`]).
///
/// Every metric, check and table is computed from the job's own modal responses while the
/// job runs, whatever is recorded: recording changes no number, only what memory holds until
/// the report is written. A point's history is as long as the crossing (a 4 km deck at 5 ms:
/// 640,000 samples, 5 MB), so sweeps of hundreds of paths or hundreds of points keep only
/// what is drawn.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum Record {
    /// None: the text, JSON and Markdown reports and the checks need only the metrics.
    None,
    /// What the HTML report draws: of each pedestrian case, every point's history of its
    /// job with the largest peak acceleration (the only job of a single walker, the
    /// governing path of a sweep). The other jobs of a sweep drop theirs as they finish, so
    /// a run holds one job's histories per case and per running thread.
    #[default]
    Drawn,
    /// Every point's history of every walker job, for a caller that writes them all out
    /// (`fbs run --export`); memory then grows with jobs × points × steps.
    All,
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
/// For a parameter study, call it per variant with that variant's scenario and outputs
/// (`pipeline::finish` does).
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
    // Each variant of a parameter study as a scenario of its own, made once.
    let variants: Vec<Checked<Scenario>> = (0..scenario.variant_count())
        .map(|v| scenario.variant(v))
        .collect();
    let work: Vec<f64> = jobs.iter().map(|job| job.work(scenario)).collect();
    let total = work.iter().sum();
    // Jobs and work finished so far, updated together.
    let finished = Mutex::new((0, 0.0));
    let drawn = Mutex::new(Drawn::new(scenario.cases.len()));
    let nominal = scenario.nominal_variant();
    let mut outputs: Vec<Result<JobOutput, SolveError>> = jobs
        .par_iter()
        .enumerate()
        .zip(&work)
        .map(|((index, job), &cost)| {
            if cancelled() {
                return Err(SolveError::Cancelled);
            }
            let out = match job {
                Job::Walker(walker) => {
                    run_walker_recording(
                        &variants[walker.variant],
                        walker,
                        control.cancel,
                        |peak| {
                            match control.record {
                                Record::None => Keep::No,
                                Record::All => Keep::Yes,
                                // The report draws the nominal variant's histories only.
                                Record::Drawn if walker.variant != nominal => Keep::No,
                                Record::Drawn => lock(&drawn).offer(walker.case, peak, index),
                            }
                        },
                    )
                    .map(|(mut result, kept)| {
                        match (control.record, kept) {
                            (Record::Drawn, Some(histories)) => {
                                let peak = peak_of(&result);
                                lock(&drawn).hold(walker.case, peak, index, histories);
                            }
                            (_, kept) => result.histories = kept,
                        }
                        JobOutput::Walker(result)
                    })
                }
                Job::Crowd(_) => run_job_with(&variants[job.variant()], job, control.cancel),
            };
            if let Some(progress) = control.progress {
                let mut f = lock(&finished);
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
    let drawn = drawn.into_inner().unwrap_or_else(|p| p.into_inner());
    for (index, histories) in drawn
        .held
        .into_iter()
        .flatten()
        .map(|h| (h.job, h.histories))
    {
        if let Ok(JobOutput::Walker(w)) = &mut outputs[index] {
            w.histories = Some(histories);
        }
    }
    outputs.into_iter().collect()
}

/// A mutex's contents, also after a panic elsewhere (the data are counters and histories).
fn lock<T>(mutex: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    mutex
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner())
}

/// Whether a finished walker job materialises its points' histories.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Keep {
    Yes,
    No,
}

/// The largest peak acceleration of a walker job over every method and point: what picks
/// the path of a sweep that the HTML report draws (`report::html`'s governing path).
pub fn peak_of(result: &WalkerResult) -> f64 {
    peak_of_analysed(&result.analysed)
}

fn peak_of_analysed(analysed: &results::Analysed) -> f64 {
    (analysed.results.iter())
        .flat_map(|r| r.points.iter().filter_map(|p| p.metrics))
        .map(|m| m.peak_accel)
        .fold(0.0, f64::max)
}

/// [`Record::Drawn`] while jobs finish in any order: per pedestrian case, the histories of
/// the job with the largest (peak, job index) so far, so that the pick is the same on any
/// number of threads — the last of equal peaks in job order, as the report picks it.
struct Drawn {
    held: Vec<Option<Held>>,
}

struct Held {
    peak: f64,
    job: usize,
    histories: results::Histories,
}

impl Drawn {
    fn new(cases: usize) -> Drawn {
        Drawn {
            held: (0..cases).map(|_| None).collect(),
        }
    }

    fn beats(&self, case: usize, peak: f64, job: usize) -> bool {
        self.held[case].as_ref().is_none_or(|h| {
            (peak, job)
                .partial_cmp(&(h.peak, h.job))
                .is_some_and(|o| o.is_gt())
        })
    }

    /// Whether a job of `case` with this peak would be drawn, as far as is known yet.
    fn offer(&self, case: usize, peak: f64, job: usize) -> Keep {
        if self.beats(case, peak, job) {
            Keep::Yes
        } else {
            Keep::No
        }
    }

    /// Keeps `histories` if the job still beats the one held (another may have won since).
    fn hold(&mut self, case: usize, peak: f64, job: usize, histories: results::Histories) {
        if self.beats(case, peak, job) {
            self.held[case] = Some(Held {
                peak,
                job,
                histories,
            });
        }
    }
}

/// Of the walker outputs that carry histories, keeps per pedestrian case only those of the
/// job that [`Record::Drawn`] would keep, unless every job of the case carries them
/// ([`Record::All`]): shards each keep their own governing path, and the merge keeps the
/// study's.
fn keep_drawn(outputs: &mut [JobOutput]) {
    // Per case: (jobs, jobs with histories, the best of them as (peak, index)).
    let mut cases: Vec<(usize, usize, usize, f64, usize)> = Vec::new();
    for (index, output) in outputs.iter().enumerate() {
        let JobOutput::Walker(w) = output else {
            continue;
        };
        let at = match cases.iter().position(|c| c.0 == w.case) {
            Some(at) => at,
            None => {
                cases.push((w.case, 0, 0, f64::NEG_INFINITY, usize::MAX));
                cases.len() - 1
            }
        };
        let c = &mut cases[at];
        c.1 += 1;
        if w.histories.is_some() {
            c.2 += 1;
            let peak = peak_of(w);
            if peak >= c.3 {
                (c.3, c.4) = (peak, index);
            }
        }
    }
    for (index, output) in outputs.iter_mut().enumerate() {
        if let JobOutput::Walker(w) = output
            && let Some(&(_, jobs, carrying, _, best)) = cases.iter().find(|c| c.0 == w.case)
            && carrying < jobs
            && index != best
        {
            w.histories = None;
        }
    }
}

/// Executes one job on `scenario` as it is (for a job of a parameter study's variant, pass
/// that variant's scenario, [`Checked::variant`]).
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
        Job::Walker(job) => run_walker(scenario, job, cancel).map(JobOutput::Walker),
        Job::Crowd(job) => crowd_study::run(scenario, job, &crowd::SfmParams::default(), cancel)
            .map(JobOutput::CrowdRun),
    }
}

/// Merges job outputs, in job order (possibly gathered from several machines), into results:
/// walkers as they are, and the realisations of each crowd case, which are consecutive, into
/// its statistics.
pub fn merge(scenario: &Scenario, mut outputs: Vec<JobOutput>) -> Vec<JobResult> {
    keep_drawn(&mut outputs);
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

fn run_walker(
    scenario: &Scenario,
    job: &WalkerJob,
    cancel: Option<&AtomicBool>,
) -> Result<WalkerResult, SolveError> {
    run_walker_recording(scenario, job, cancel, |_| Keep::Yes).map(|(mut result, histories)| {
        result.histories = histories;
        result
    })
}

/// A walker job's result without histories, and its points' histories if `keep`, asked
/// with the job's largest peak once the metrics are known, says so.
fn run_walker_recording(
    scenario: &Scenario,
    job: &WalkerJob,
    cancel: Option<&AtomicBool>,
    keep: impl FnOnce(f64) -> Keep,
) -> Result<(WalkerResult, Option<results::Histories>), SolveError> {
    let (result, _, solved) = walker_response(scenario, job, cancel)?;
    let histories =
        (keep(peak_of_analysed(&solved.analysed)) == Keep::Yes).then(|| solved.into_histories());
    Ok((result, histories))
}

/// A walker's result (without histories), with its footfalls and the frameworks' [`Solved`]
/// response that [`trace`] exports.
fn walker_response(
    scenario: &Scenario,
    job: &WalkerJob,
    cancel: Option<&AtomicBool>,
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
    let without = TimeGrid::for_footfalls(&walk.footfalls, 0.0, walk.duration, step);
    // Only bodies leaving the deck add nodes to the grid with the attachments.
    let with = (!attachments.moving.is_empty())
        .then(|| attachments.walker_grid(&walk.footfalls, walk.duration, step));
    let excitation = attached::jobs::Excitation {
        start: frameworks::Start::Rest,
        footfalls: &walk.footfalls,
        with,
        without,
        cancel,
    };
    let (solved, attached) =
        attached::jobs::with_and_without(scenario, excitation, arm, &attachments).map_err(|e| {
            match e {
                SolveError::Cancelled => e,
                e => SolveError::Case {
                    case: walker.name.clone(),
                    source: Box::new(e),
                },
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
        histories: None,
        profiles: solved.profiles(deck, &scenario.modes, &scenario.analysis),
        analysed: solved.analysed.clone(),
        attached: attached.map(Box::new),
    };
    Ok((result, walk, solved))
}
