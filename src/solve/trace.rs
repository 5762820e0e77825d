//! Traced jobs, for export (`fbs run --export`): a job run as [`super::run_job`] runs it,
//! keeping what its result leaves out — the acceleration history of every method at every
//! response point, the footfalls with their pedestrians and, for a crowd realisation, every
//! pedestrian's trajectory. Results never carry these for the exporter: it asks for them here,
//! one job at a time. A job is pure, so its trace is the very run whose peaks the report shows.

use super::crowd::SfmParams;
use super::crowd_study::{self, JobId, Record, realisation::TrackSample};
use super::load::Footfall;
use super::results::Histories;
use super::{JobOutput, SolveError};
use crate::model::Scenario;
use crate::plan::Job;

/// One job's output and what it recorded besides.
#[derive(Debug, Clone, PartialEq)]
pub struct Trace {
    pub output: JobOutput,
    /// Every method's acceleration history at every response point, on the solver's grid.
    pub histories: Histories,
    /// The footfalls on the structure, in the order the solver took them.
    pub footsteps: Vec<Footstep>,
    /// Crowds only: every pedestrian at the end of every simulation step of the window.
    pub trajectories: Vec<TrackSample>,
}

/// One footfall and whose it is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Footstep {
    /// From 0; a walker is pedestrian 0.
    pub pedestrian: usize,
    pub footfall: Footfall,
}

/// Runs `job` and keeps its [`Trace`]. A crowd realisation that diverges has none: it is
/// [`SolveError::Diverged`].
pub fn trace(scenario: &Scenario, job: &Job) -> Result<Trace, SolveError> {
    match job {
        Job::Walker(job) => {
            let (result, walk, solved) = super::walker_response(scenario, job, None)?;
            Ok(Trace {
                output: JobOutput::Walker(result),
                histories: solved.into_histories(),
                footsteps: (walk.footfalls.iter())
                    .map(|&footfall| Footstep {
                        pedestrian: 0,
                        footfall,
                    })
                    .collect(),
                trajectories: Vec::new(),
            })
        }
        Job::Crowd(job) => {
            let record = Record {
                footfalls: true,
                tracks: true,
                cancel: None,
            };
            let responded = crowd_study::respond(scenario, job, &SfmParams::default(), record)?;
            let Some((realisation, solved)) = responded.solved else {
                return Err(SolveError::Diverged {
                    job: JobId {
                        case: job.case as u32,
                        density: job.density as u32,
                        run: job.run,
                    },
                    why: responded.run.diverged.unwrap_or_default(),
                });
            };
            let footsteps = (realisation.footfalls.iter())
                .zip(&realisation.tracks.walkers)
                .map(|(&footfall, &pedestrian)| Footstep {
                    pedestrian,
                    footfall,
                })
                .collect();
            Ok(Trace {
                output: JobOutput::CrowdRun(responded.run),
                histories: solved.into_histories(),
                footsteps,
                trajectories: realisation.tracks.samples,
            })
        }
    }
}
