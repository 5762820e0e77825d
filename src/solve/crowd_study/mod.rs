//! The bridge–crowd study (Section 4.2 of the reference paper): crowd load cases through the
//! solver. Each realisation is one job: the pedestrian simulator of [`crate::solve::crowd`]
//! walks the crowd, [`footsteps`] turns its trajectories into heel strikes and
//! [`realisation`] into footfalls, and the structure responds to them; the jobs of a case are
//! then merged into its Monte Carlo [`stats`] per density, per method, per point, per metric.
//! [`seed`] gives every realisation its own random stream and [`calibration`] checks the
//! simulated walking speed against Weidmann's law.
//!
//! A realisation's footfalls go through the same modal forces (Eq. 7, 15), exact oscillators
//! and frameworks as a walker's, on a uniform grid of the analysis time step (a crowd has too
//! many force corners for the walker's corner grid). The record is the analysed window. The
//! structure starts it at rest in its static equilibrium under the crowd on it then
//! ([`Start::Equilibrium`]), because the crowd was walking on it before. The factor method
//! takes as d, at each response section, the offset of the deck centreline from G there: the
//! paper's equivalent moment arm of a crowd spread evenly across the deck (Section 5).

pub mod calibration;
pub mod footsteps;
pub mod realisation;
pub mod seed;
pub mod stats;

pub use realisation::{Realisation, Record, Tracks, Window, realise};
pub use seed::JobId;

use std::sync::atomic::AtomicBool;

use serde::{Deserialize, Serialize};

use crate::model::{LoadCase, Scenario};
use crate::plan::CrowdJob;
use crate::solve::SolveError;
use crate::solve::attached::human::WalkingHuman;
use crate::solve::attached::{Attachments, jobs};
use crate::solve::crowd::{CrowdError, Population, SfmParams, Walls};
use crate::solve::frameworks::{self, Solved, Start, compare_factors_with_coupled};
use crate::solve::grid::TimeGrid;
use crate::solve::results::{
    AttachedResult, CrowdResult, DamperPeaks, DensityResult, EffectiveMode, MethodResult, Metrics,
    Peaks, PointResult, SectionFactors, SpeedAtDensity,
};
use calibration::weidmann;
use stats::Stats;

/// A failed realisation and which one it was.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("crowd realisation ({job}) failed: {error}")]
pub struct JobError {
    pub job: JobId,
    pub error: CrowdError,
}

/// One realisation's averages and peak metrics: the result of one [`CrowdJob`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CrowdRun {
    /// Index into `Scenario::cases`.
    pub case: usize,
    /// Index into the case's densities.
    pub density: usize,
    pub run: u32,
    pub n_pedestrians: usize,
    /// Steady mean walking speed of the realisation, m/s ([`Realisation::mean_speed`]).
    pub mean_speed: f64,
    /// Mean pacing frequency of its heel strikes in the window, Hz.
    pub mean_pacing: f64,
    /// Footfalls whose contact overlaps the window.
    pub footfalls: usize,
    /// The factors at each response section, with the centreline's arm (as [`frameworks`]).
    pub factors: Vec<SectionFactors>,
    /// One per method and response section, in the frameworks' order; empty if diverged.
    pub results: Vec<MethodResult<f64>>,
    /// With dampers or interaction: the same realisation without them, and what they did.
    pub attached: Option<AttachedResult<f64>>,
    /// Why the realisation diverged (a pedestrian's state or a modal response turned
    /// non-finite), if it did: the study leaves it out of its statistics and counts it, so
    /// that one diverged realisation does not discard the other runs.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub diverged: Option<String>,
}

/// Simulates one realisation of a crowd case and its structural response; `cancel`, checked
/// at every step of the simulation, stops it with [`SolveError::Cancelled`].
pub fn run(
    scenario: &Scenario,
    job: &CrowdJob,
    params: &SfmParams,
    cancel: Option<&AtomicBool>,
) -> Result<CrowdRun, SolveError> {
    let record = Record {
        footfalls: true,
        tracks: false,
        cancel,
    };
    Ok(respond(scenario, job, params, record)?.run)
}

/// One realisation as [`run`] gives it, with what the frameworks and the simulator kept.
#[derive(Debug, Clone)]
pub struct Responded {
    pub run: CrowdRun,
    /// `None` when the realisation diverged (see [`CrowdRun::diverged`]).
    pub solved: Option<(Realisation, Solved)>,
}

/// [`run`], keeping what `record` says (the footfalls always, the [`realisation::Tracks`]
/// when asked) and the frameworks' [`Solved`] response, for export.
pub fn respond(
    scenario: &Scenario,
    job: &CrowdJob,
    params: &SfmParams,
    record: Record,
) -> Result<Responded, SolveError> {
    let LoadCase::Crowd(crowd) = &scenario.cases[job.case] else {
        unreachable!("the planner makes crowd jobs of crowd cases only")
    };
    let in_case = |source: SolveError| SolveError::Case {
        case: crowd.name.clone(),
        source: Box::new(source),
    };
    let id = JobId {
        case: job.case as u32,
        density: job.density as u32,
        run: job.run,
    };
    let deck = &scenario.deck;
    let diverged = |why: String| Responded {
        run: CrowdRun {
            case: job.case,
            density: job.density,
            run: job.run,
            n_pedestrians: crate::plan::crowd_size(crowd.densities[job.density], deck.area()),
            // Left out of every mean; finite, so that a shard's part file keeps it.
            mean_speed: 0.0,
            mean_pacing: 0.0,
            footfalls: 0,
            factors: Vec::new(),
            results: Vec::new(),
            attached: None,
            diverged: Some(why),
        },
        solved: None,
    };
    let realisation = match realise(
        &Walls::from_deck(deck),
        &Population::from(crowd),
        crowd.densities[job.density],
        Window {
            warmup: crowd.warmup,
            duration: crowd.duration,
        },
        params,
        &mut id.rng(crowd.seed),
        Record {
            footfalls: true,
            ..record
        },
    ) {
        Ok(r) => r,
        Err(CrowdError::Cancelled) => return Err(SolveError::Cancelled),
        Err(error @ CrowdError::NonFinite { .. }) => return Ok(diverged(error.to_string())),
        Err(error) => return Err(in_case(SolveError::Crowd(JobError { job: id, error }))),
    };
    let step = frameworks::max_step(&scenario.analysis, &scenario.modes);
    let grid = TimeGrid::uniform(0.0, crowd.duration, step);
    let centreline = |z: usize| 0.5 * (deck.sections[z].a + deck.sections[z].c);
    let mut attachments = Attachments {
        fixed: jobs::dampers(scenario),
        moving: Vec::new(),
    };
    if let Some(interaction) = &crowd.interaction {
        attachments.moving = jobs::crowd_bodies(
            &realisation.walks,
            &realisation.masses,
            deck.length(),
            WalkingHuman::from(interaction),
        );
    }
    let excitation = jobs::Excitation {
        start: Start::Equilibrium,
        footfalls: &realisation.footfalls,
        with: None,
        without: grid,
        cancel: record.cancel,
    };
    let (solved, attached) =
        match jobs::with_and_without(scenario, excitation, centreline, &attachments) {
            Ok(pair) => pair,
            Err(error @ SolveError::NonFinite { .. }) => return Ok(diverged(error.to_string())),
            Err(SolveError::Cancelled) => return Err(SolveError::Cancelled),
            Err(error) => return Err(in_case(error)),
        };
    let run = CrowdRun {
        case: job.case,
        density: job.density,
        run: job.run,
        n_pedestrians: realisation.n_pedestrians,
        mean_speed: realisation.mean_speed,
        mean_pacing: realisation.mean_pacing,
        footfalls: realisation.footfalls.len(),
        factors: solved.analysed.factors.clone(),
        results: solved.analysed.results.clone(),
        attached,
        diverged: None,
    };
    Ok(Responded {
        run,
        solved: Some((realisation, solved)),
    })
}

/// Merges the realisations of one crowd case, all of them, in job order
/// ([`crate::plan::crowd_jobs`]).
pub fn merge(scenario: &Scenario, runs: &[CrowdRun]) -> CrowdResult {
    let first = &runs[0];
    let LoadCase::Crowd(crowd) = &scenario.cases[first.case] else {
        unreachable!("crowd runs belong to crowd cases")
    };
    let per_density = crowd.runs as usize;
    assert_eq!(
        runs.len(),
        crowd.densities.len() * per_density,
        "every run of the case"
    );
    // The layout of the results (methods, sections, points, left-out modes) is the same for
    // every converged run; a density whose runs all diverged takes it from another.
    let template = runs.iter().find(|r| r.diverged.is_none()).unwrap_or(first);
    let densities = runs
        .chunks(per_density)
        .zip(&crowd.densities)
        .map(|(runs, &density)| density_result(scenario, runs, density, template))
        .collect();
    let densest = crowd.densities.iter().copied().fold(0.0, f64::max);
    CrowdResult {
        case: first.case,
        name: crowd.name.clone(),
        runs: crowd.runs,
        factors: template.factors.clone(),
        densities,
        weidmann: weidmann_curve(densest),
    }
}

/// Samples of Weidmann's law in a [`CrowdResult`].
const WEIDMANN_SAMPLES: usize = 120;

/// Weidmann's law at [`WEIDMANN_SAMPLES`] densities from a hundredth of `densest` up to it.
fn weidmann_curve(densest: f64) -> Vec<SpeedAtDensity> {
    (1..=WEIDMANN_SAMPLES)
        .map(|i| {
            let density = densest * i as f64 / WEIDMANN_SAMPLES as f64;
            SpeedAtDensity {
                density,
                speed: weidmann(density),
            }
        })
        .collect()
}

/// The statistics of one density over its converged runs (`template` gives the layout of
/// the results when none converged: then every value is missing).
fn density_result(
    scenario: &Scenario,
    all: &[CrowdRun],
    density: f64,
    template: &CrowdRun,
) -> DensityResult {
    let runs: Vec<&CrowdRun> = all.iter().filter(|r| r.diverged.is_none()).collect();
    let mean = |f: fn(&CrowdRun) -> f64| {
        let sum = runs.iter().map(|&r| f(r)).sum::<f64>();
        if runs.is_empty() {
            0.0
        } else {
            sum / runs.len() as f64
        }
    };
    // Every run of a case carries oscillators or none does.
    let attached: Option<Vec<&AttachedResult<f64>>> =
        runs.iter().map(|r| r.attached.as_ref()).collect();
    DensityResult {
        density,
        n_pedestrians: all[0].n_pedestrians,
        diverged: all.len() - runs.len(),
        diverged_first: all.iter().find_map(|r| r.diverged.clone()),
        mean_speed: mean(|r| r.mean_speed),
        weidmann_speed: weidmann(density),
        mean_pacing: mean(|r| r.mean_pacing),
        results: method_stats(
            scenario,
            &template.results,
            &runs.iter().map(|r| &r.results[..]).collect::<Vec<_>>(),
        ),
        attached: attached.and_then(|a| attached_stats(scenario, &a)),
    }
}

/// The statistics over the converged runs of each method's results, per point and metric
/// (`runs[i]` is run i's results, laid out as `layout`); every value is missing without runs.
fn method_stats(
    scenario: &Scenario,
    layout: &[MethodResult<f64>],
    runs: &[&[MethodResult<f64>]],
) -> Vec<MethodResult<Stats>> {
    let mut results: Vec<MethodResult<Stats>> = layout
        .iter()
        .enumerate()
        .map(|(k, r)| {
            let points = &scenario.analysis.responses[r.response].points;
            MethodResult {
                method: r.method,
                response: r.response,
                section: r.section,
                excluded: r.excluded.clone(),
                points: points
                    .iter()
                    .enumerate()
                    .map(|(p, point)| PointResult {
                        name: point.name.clone(),
                        e: point.e,
                        metrics: point_stats(runs.iter().map(|run| run[k].points[p].metrics)),
                        vs_coupled: None,
                    })
                    .collect(),
            }
        })
        .collect();
    compare_factors_with_coupled(&mut results, |m| m.map(|s| s.mean));
    results
}

/// The statistics over the converged runs of what the attached oscillators did (every run has
/// the same oscillators, in the same order); `None` without runs.
fn attached_stats(
    scenario: &Scenario,
    runs: &[&AttachedResult<f64>],
) -> Option<AttachedResult<Stats>> {
    let stats = |f: &dyn Fn(&AttachedResult<f64>) -> f64| {
        Stats::over(&runs.iter().map(|r| f(r)).collect::<Vec<_>>())
    };
    let first = runs.first()?;
    let peaks = |p: &Peaks<f64>, of: &dyn Fn(&AttachedResult<f64>) -> &Peaks<f64>| {
        Some(Peaks {
            method: p.method,
            stroke: stats(&|r| of(r).stroke)?,
            force: stats(&|r| of(r).force)?,
        })
    };
    Some(AttachedResult {
        // Every run has the bare results, or none has (`comparison off`).
        without: (first.without.as_ref()).map(|bare| {
            method_stats(
                scenario,
                bare,
                &runs
                    .iter()
                    .flat_map(|r| r.without.as_deref())
                    .collect::<Vec<_>>(),
            )
        }),
        factors_dropped: first.factors_dropped.clone(),
        dampers: (first.dampers.iter().enumerate())
            .map(|(i, d)| {
                Some(DamperPeaks {
                    damper: d.damper,
                    peaks: peaks(&d.peaks, &|r| &r.dampers[i].peaks)?,
                })
            })
            .collect::<Option<_>>()?,
        bodies: (first.bodies.iter().enumerate())
            .map(|(i, b)| peaks(b, &|r| &r.bodies[i]))
            .collect::<Option<_>>()?,
        effective: (first.effective.iter().enumerate())
            .map(|(i, e)| {
                Some(EffectiveMode {
                    mode: e.mode,
                    method: e.method,
                    frequency: stats(&|r| r.effective[i].frequency)?,
                    damping: stats(&|r| r.effective[i].damping)?,
                })
            })
            .collect::<Option<_>>()?,
    })
}

/// The statistics of each metric over the runs; `None` without runs, or if a run has no
/// estimate (then none has: whether a method is defined does not depend on the crowd).
fn point_stats(values: impl Iterator<Item = Option<Metrics>>) -> Option<Metrics<Stats>> {
    let values: Vec<Metrics> = values.collect::<Option<_>>()?;
    let of = |f: fn(&Metrics) -> f64| Stats::over(&values.iter().map(f).collect::<Vec<_>>());
    Some(Metrics {
        peak_accel: of(|m| m.peak_accel)?,
        rms_accel: of(|m| m.rms_accel)?,
        peak_velocity: of(|m| m.peak_velocity)?,
        peak_displacement: of(|m| m.peak_displacement)?,
    })
}

#[cfg(test)]
mod tests {
    use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

    use super::*;
    use crate::model::{Checked, Crowd, Direction, Method};
    use crate::plan::{Job, plan};
    use crate::solve::testing::{analysis, scenario, sine_mode, uniform_deck};
    use crate::solve::{Control, JobResult, Progress, SolveError, run, run_with};

    /// A 30 m span, 3 m wide with G 0.2 m off the centreline, one mode with torsion, and a
    /// short crowd case at two densities.
    fn crowd_scenario(runs: u32) -> Checked<Scenario> {
        let deck = uniform_deck(30.0, 13, 600.0, 500.0, (-1.3, 1.7));
        let mode = sine_mode(&deck, 2.0, 0.01, 0.1);
        let an = analysis(6, &[("A", -1.3), ("G", 0.0), ("C", 1.7)], 0.005);
        let mut s = scenario(deck, vec![mode], vec![], an).into_inner();
        s.cases.push(LoadCase::Crowd(Crowd {
            name: "flow".into(),
            densities: vec![0.3, 1.0],
            runs,
            speed: Population::paper().speed,
            mass: Population::paper().mass,
            duration: 15.0,
            warmup: 5.0,
            seed: 7,
            direction: Direction::Forward,
            interaction: None,
        }));
        Checked::new(s)
    }

    fn crowd_result(results: &[JobResult]) -> &CrowdResult {
        match &results[0] {
            JobResult::Crowd(c) => c,
            JobResult::Walker(_) | JobResult::Code(_) => panic!("a crowd result"),
        }
    }

    #[test]
    fn a_crowd_is_one_job_per_density_and_run_merged_into_statistics() {
        let s = crowd_scenario(3);
        let jobs = plan(&s);
        assert_eq!(jobs.len(), 6);
        assert!(matches!(
            jobs[4],
            Job::Crowd(CrowdJob {
                density: 1,
                run: 1,
                ..
            })
        ));
        let results = run(&s, &jobs).unwrap();
        assert_eq!(results.len(), 1);
        let c = crowd_result(&results);
        assert_eq!((c.name.as_str(), c.runs, c.densities.len()), ("flow", 3, 2));
        // The equivalent arm: the centreline is 0.2 m from G.
        assert!((c.factors[0].arm - 0.2).abs() < 1e-12);
        let dense = &c.densities[1];
        assert_eq!(dense.n_pedestrians, 90);
        assert!((dense.weidmann_speed - weidmann(1.0)).abs() < 1e-12);
        assert!(dense.mean_speed < c.densities[0].mean_speed);
        let coupled = dense
            .results
            .iter()
            .find(|r| r.method == Method::Coupled)
            .unwrap();
        let peak = coupled.points[2].metrics.unwrap().peak_accel;
        assert!(peak.mean > 0.0 && peak.sd >= 0.0 && peak.max >= peak.p95);
        // Tables 4–6: the factor estimate against the coupled mean.
        let factors = dense
            .results
            .iter()
            .find(|r| r.method == Method::Factors)
            .unwrap();
        let f = factors.points[2].metrics.unwrap().peak_accel.mean;
        let rel = factors.points[2].vs_coupled.unwrap().peak_accel.unwrap();
        assert!((rel - (f - peak.mean) / peak.mean).abs() < 1e-12);
    }

    #[test]
    fn the_statistics_are_those_of_the_runs() {
        let s = crowd_scenario(3);
        let jobs = plan(&s);
        let runs: Vec<CrowdRun> = jobs
            .iter()
            .map(|j| match j {
                Job::Crowd(j) => super::run(&s, j, &SfmParams::default(), None).unwrap(),
                Job::Walker(_) => unreachable!(),
            })
            .collect();
        let merged = merge(&s, &runs);
        let g: Vec<f64> = runs[3..6]
            .iter()
            .map(|r| r.results[0].points[1].metrics.unwrap().peak_accel)
            .collect();
        let stats = merged.densities[1].results[0].points[1]
            .metrics
            .unwrap()
            .peak_accel;
        assert_eq!(stats, Stats::of(&g));
        let speed = runs[3..6].iter().map(|r| r.mean_speed).sum::<f64>() / 3.0;
        assert!((merged.densities[1].mean_speed - speed).abs() < 1e-15);
    }

    #[test]
    fn a_diverged_realisation_is_counted_and_left_out_not_the_whole_study() {
        let s = crowd_scenario(3);
        let jobs: Vec<CrowdJob> = plan(&s)
            .into_iter()
            .map(|j| match j {
                Job::Crowd(j) => j,
                Job::Walker(_) => unreachable!(),
            })
            .collect();
        // A social force of infinite strength sends the pedestrians to infinity.
        let exploding = SfmParams {
            strength: f64::INFINITY,
            ..SfmParams::default()
        };
        let bad = super::run(&s, &jobs[4], &exploding, None).expect("a diverged run, no error");
        let why = bad.diverged.clone().expect("it diverged");
        assert!(why.contains("non-finite"), "{why}");
        let mut runs: Vec<CrowdRun> = (jobs.iter())
            .map(|j| super::run(&s, j, &SfmParams::default(), None).unwrap())
            .collect();
        let good: Vec<f64> = [3, 5]
            .map(|k| runs[k].results[0].points[1].metrics.unwrap().peak_accel)
            .to_vec();
        runs[4] = bad;
        let merged = merge(&s, &runs);
        assert_eq!(merged.densities[0].diverged, 0);
        assert_eq!(merged.densities[1].diverged, 1);
        let stats = merged.densities[1].results[0].points[1].metrics.unwrap();
        assert_eq!(stats.peak_accel, Stats::of(&good));
    }

    #[test]
    fn a_cancelled_realisation_stops_at_once() {
        let s = crowd_scenario(1);
        let Job::Crowd(job) = &plan(&s)[0] else {
            unreachable!()
        };
        let cancel = AtomicBool::new(true);
        let stopped = super::run(&s, job, &SfmParams::default(), Some(&cancel));
        assert_eq!(stopped, Err(SolveError::Cancelled));
    }

    #[test]
    fn results_do_not_depend_on_the_number_of_threads() {
        let s = crowd_scenario(2);
        let jobs = plan(&s);
        let on = |threads| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| run(&s, &jobs).unwrap())
        };
        assert_eq!(on(1), on(3));
    }

    #[test]
    fn progress_counts_every_job_and_cancelling_returns_no_result() {
        let s = crowd_scenario(2);
        let jobs = plan(&s);
        let seen = AtomicUsize::new(0);
        let work = jobs.iter().map(|j| j.work(&s)).sum::<f64>();
        let progress = |p: Progress| {
            assert_eq!(p.jobs, 4);
            assert_eq!(p.work, work);
            assert!(p.work_done > 0.0 && p.work_done <= work * (1.0 + 1e-12));
            seen.fetch_max(p.done, Ordering::Relaxed);
        };
        let control = Control {
            progress: Some(&progress),
            ..Control::default()
        };
        run_with(&s, &jobs, control).unwrap();
        assert_eq!(seen.load(Ordering::Relaxed), 4);
        let cancel = AtomicBool::new(true);
        let control = Control {
            cancel: Some(&cancel),
            ..Control::default()
        };
        assert_eq!(run_with(&s, &jobs, control), Err(SolveError::Cancelled));
    }

    #[test]
    fn starting_in_equilibrium_removes_exactly_the_free_vibration_of_the_initial_load() {
        // Linearity: from rest, f(t) = [f(t) − f(0)] + f(0); the step f(0) from rest adds
        // q̈(t) = f(0) e^(−σt) (cos ω_d t − σ/ω_d sin ω_d t) to the equilibrium start.
        let s = crowd_scenario(1);
        let LoadCase::Crowd(crowd) = &s.cases[0] else {
            unreachable!()
        };
        let r = realise(
            &Walls::from_deck(&s.deck),
            &Population::from(crowd),
            1.0,
            Window {
                warmup: 5.0,
                duration: 10.0,
            },
            &SfmParams::default(),
            &mut JobId::default().rng(1),
            Record::FOOTFALLS,
        )
        .unwrap();
        assert!(
            r.footfalls.iter().any(|f| f.time < 0.0),
            "steps in contact at the start"
        );
        let history = |start| {
            let grid = TimeGrid::uniform(0.0, 10.0, 0.005);
            let input = frameworks::Input {
                start,
                deck: &s.deck,
                modes: &s.modes,
                analysis: &s.analysis,
                footfalls: &r.footfalls,
                cancel: None,
            };
            let a = frameworks::analyse_from(input, grid, |_| 0.2).unwrap();
            (a.modal.times, a.modal.bending[0].clone().unwrap())
        };
        let (times, rest) = history(Start::Rest);
        let (_, equilibrium) = history(Start::Equilibrium);
        let mode = &s.modes[0];
        let forces = crate::solve::modal::modal_forces(
            &s.deck,
            &s.modes,
            &r.footfalls,
            &TimeGrid::uniform(0.0, 10.0, 0.005),
            crate::solve::modal::Frameworks {
                bending: true,
                coupled: false,
            },
            None,
        )
        .unwrap();
        let f0 = forces.bending[0].as_ref().unwrap()[0];
        assert!(f0 > 0.0);
        let (omega, xi) = (mode.omega(), mode.damping);
        let (sigma, wd) = (xi * omega, omega * (1.0 - xi * xi).sqrt());
        for (k, &t) in times.iter().enumerate() {
            let step = f0 * (-sigma * t).exp() * ((wd * t).cos() - sigma / wd * (wd * t).sin());
            assert!(
                (rest[k] - equilibrium[k] - step).abs() < 1e-9 * f0,
                "t = {t}"
            );
        }
        // In equilibrium the acceleration starts at zero.
        assert_eq!(equilibrium[0], 0.0);
    }
}
