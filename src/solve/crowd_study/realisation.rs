//! One realisation of a crowd on the deck (Section 4.2 of the reference paper), turned
//! footstep by footstep into [`Footfall`]s:
//!
//! 1. [`Agents::populate`]: N = round(ρ × deck area) pedestrians with desired speeds, masses
//!    and walking directions drawn from the [`Population`], placed at random without overlap.
//! 2. [`Sfm::step`]: the Social Force Model on the developed deck ([`Walls`]).
//! 3. [`Cadence::advance`]: heel strikes from the trajectories, Eq. (5) at each preceding step.
//! 4. The footfalls of the analysed window, the mean walking speed and the mean pacing.

use std::sync::atomic::{AtomicBool, Ordering};

use rand::Rng;

use super::footsteps::{Cadence, HeelStrike, Snapshot};
use crate::model::GRAVITY;
use crate::plan::crowd_size;
use crate::solve::crowd::{Agents, CrowdError, Population, Sfm, SfmParams, Walls};
use crate::solve::load::Footfall;
use crate::solve::load::footfall::contact_time;

/// The simulated time: a warm-up, then the analysed window, s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Window {
    pub warmup: f64,
    pub duration: f64,
}

/// What one realisation gives the structural solver and the report.
#[derive(Debug, Clone, PartialEq)]
pub struct Realisation {
    /// N = round(ρ × deck area).
    pub n_pedestrians: usize,
    /// Steady mean walking speed, m/s: the mean over the analysed window (every SFM step
    /// ending in it) and over all pedestrians of the speed along the deck in one's own walking
    /// direction.
    pub mean_speed: f64,
    /// Mean pacing frequency of the heel strikes in the analysed window, Hz (0 if none).
    pub mean_pacing: f64,
    /// The footfalls whose contact overlaps the analysed window, with times from its start
    /// (see [`realise`]); empty unless footfalls were asked for.
    pub footfalls: Vec<Footfall>,
    /// Per pedestrian, its heel strikes from a second before the window to its end, times
    /// from the window's start: where its body is (human–structure interaction); empty
    /// unless footfalls were asked for.
    pub walks: Vec<Vec<HeelStrike>>,
    /// Per pedestrian, its mass, kg.
    pub masses: Vec<f64>,
    /// The trajectories and whose footfalls they are; empty unless traced.
    pub tracks: Tracks,
}

/// What a traced realisation keeps for export (`fbs run --export --trace`): every
/// pedestrian's state at the end of every simulation step in the analysed window, and the
/// pedestrian of each footfall.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Tracks {
    /// In time order, pedestrians in index order at each instant.
    pub samples: Vec<TrackSample>,
    /// The pedestrian of each of [`Realisation::footfalls`], in their order.
    pub walkers: Vec<usize>,
}

/// One pedestrian's place and speed at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackSample {
    /// s from the analysed window's start.
    pub time: f64,
    /// Index of the pedestrian, from 0.
    pub pedestrian: usize,
    /// Station, m.
    pub station: f64,
    /// Lateral offset from G, m, positive towards C.
    pub offset: f64,
    /// |v|, m/s.
    pub speed: f64,
}

/// How long before the analysed window a pedestrian's heel strikes are kept in
/// [`Realisation::walks`], s: a step or so, so that every body is on the deck from the
/// window's start.
const WALKS_BEFORE: f64 = 1.0;

/// What [`realise`] keeps and obeys besides the simulation itself.
#[derive(Debug, Clone, Copy, Default)]
pub struct Record<'a> {
    /// Whether to keep the footfalls (the structural solver needs them, calibration not).
    pub footfalls: bool,
    /// Whether to keep the [`Tracks`] too (with the footfalls).
    pub tracks: bool,
    /// Checked at every step of the simulation: once set, the realisation stops with
    /// [`CrowdError::Cancelled`] (Ctrl-C within a fraction of a second, not at its end).
    pub cancel: Option<&'a AtomicBool>,
}

impl Record<'static> {
    /// The footfalls and the averages, never cancelled: what the structural solver needs.
    pub const FOOTFALLS: Record<'static> = Record {
        footfalls: true,
        tracks: false,
        cancel: None,
    };
    /// Only the averages (size, speed, pacing), never cancelled: what calibration needs.
    pub const AVERAGES: Record<'static> = Record {
        footfalls: false,
        tracks: false,
        cancel: None,
    };
}

/// Simulates one realisation at `density` ped/m² and returns its averages, and its footfalls
/// when `record` asks for them.
///
/// Footfalls are kept when their contact, from the heel strike to T_c = 1/(0.76 f_s) later
/// ([`contact_time`], Li et al. 2010, Section 2.1), overlaps the analysed window; their `time` counts from the
/// window's start, so a step already in contact there has a negative time. The load at the
/// window's start is thus the crowd's actual load at that instant, not a load switched on.
pub fn realise(
    walls: &Walls,
    population: &Population,
    density: f64,
    window: Window,
    params: &SfmParams,
    rng: &mut impl Rng,
    record: Record,
) -> Result<Realisation, CrowdError> {
    let with_footfalls = record.footfalls || record.tracks;
    let area = walls.area();
    let n = crowd_size(density, area);
    if n == 0 {
        return Err(CrowdError::Empty { density, area });
    }
    let mut agents = Agents::populate(walls, n, population, params, rng)?;
    let mut cadence = Cadence::start(&agents, 0.0, params, rng);
    let mut sfm = Sfm::new(walls, params);
    let mut before = Snapshot::default();
    let dt = params.dt;
    let end = window.warmup + window.duration;
    let steps = ((end / dt) - 1e-9).ceil() as usize;
    let mut speed_sum = 0.0;
    let mut samples = 0usize;
    let mut pacing_sum = 0.0;
    let mut strikes = 0usize;
    let mut footfalls = Vec::new();
    let mut walks = vec![Vec::new(); if with_footfalls { n } else { 0 }];
    let mut tracks = Tracks::default();
    for k in 0..steps {
        let t0 = k as f64 * dt;
        if record.cancel.is_some_and(|c| c.load(Ordering::Relaxed)) {
            return Err(CrowdError::Cancelled);
        }
        before.take(&agents);
        sfm.step(&mut agents, walls, params)
            .map_err(|e| CrowdError::NonFinite {
                agent: e.agent,
                time: t0 + dt,
            })?;
        cadence.advance(t0, &before, &agents, walls, params, |s| {
            let contact = contact_time(s.pacing);
            if s.time >= window.warmup && s.time < end {
                pacing_sum += s.pacing;
                strikes += 1;
            }
            if with_footfalls && s.time >= window.warmup - WALKS_BEFORE && s.time < end {
                walks[s.agent].push(HeelStrike {
                    time: s.time - window.warmup,
                    ..s
                });
            }
            if with_footfalls && s.time + contact > window.warmup && s.time < end {
                footfalls.push(Footfall {
                    time: s.time - window.warmup,
                    station: s.station,
                    arm: s.offset,
                    pacing: s.pacing,
                    weight: agents.mass[s.agent] * GRAVITY,
                });
                if record.tracks {
                    tracks.walkers.push(s.agent);
                }
            }
        });
        if record.tracks && t0 + dt > window.warmup - 1e-9 {
            let time = t0 + dt - window.warmup;
            tracks.samples.extend((0..n).map(|i| TrackSample {
                time,
                pedestrian: i,
                station: agents.x[i],
                offset: agents.y[i],
                speed: agents.vx[i].hypot(agents.vy[i]),
            }));
        }
        if t0 + dt > window.warmup + 1e-9 {
            speed_sum += agents
                .vx
                .iter()
                .zip(&agents.dir)
                .map(|(v, d)| v * d)
                .sum::<f64>();
            samples += 1;
        }
    }
    Ok(Realisation {
        n_pedestrians: n,
        mean_speed: speed_sum / (samples.max(1) * n) as f64,
        mean_pacing: if strikes > 0 {
            pacing_sum / strikes as f64
        } else {
            0.0
        },
        footfalls,
        walks,
        masses: agents.mass.clone(),
        tracks,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solve::crowd_study::JobId;
    use crate::solve::load::pacing::pacing_from_speed;

    fn window() -> Window {
        Window {
            warmup: 5.0,
            duration: 20.0,
        }
    }

    fn run(job: JobId, density: f64) -> Realisation {
        let walls = Walls::new(
            vec![0.0, 20.0, 30.0, 50.0],
            vec![-1.5, -1.5, -2.0, -1.5],
            vec![1.5, 1.5, 2.0, 1.5],
        );
        realise(
            &walls,
            &Population::paper(),
            density,
            window(),
            &SfmParams::default(),
            &mut job.rng(11),
            Record::FOOTFALLS,
        )
        .unwrap()
    }

    #[test]
    fn a_realisation_is_fixed_by_its_job_and_differs_between_jobs() {
        let job = JobId {
            case: 0,
            density: 1,
            run: 2,
        };
        let a = run(job, 0.8);
        assert_eq!(a, run(job, 0.8));
        assert_ne!(a.footfalls, run(JobId { run: 3, ..job }, 0.8).footfalls);
    }

    #[test]
    fn footfalls_lie_on_the_deck_in_the_window_with_plausible_loads() {
        let r = run(JobId::default(), 1.0);
        // 1.0 ped/m² on 20 × 3 + 10 × 3.5 + 20 × 3.5 m² = 165 m².
        assert_eq!(r.n_pedestrians, 165);
        let walls = Walls::new(
            vec![0.0, 20.0, 30.0, 50.0],
            vec![-1.5, -1.5, -2.0, -1.5],
            vec![1.5, 1.5, 2.0, 1.5],
        );
        let mut weights = vec![];
        for f in &r.footfalls {
            let contact = contact_time(f.pacing);
            assert!(f.time > -contact && f.time < window().duration);
            assert!((0.0..50.0).contains(&f.station));
            let w = walls.at(f.station);
            assert!(f.arm > w.a && f.arm < w.c, "{f:?}");
            assert!(f.pacing >= pacing_from_speed(SfmParams::default().standing_speed) - 1e-12);
            weights.push(f.weight);
        }
        // About one heel strike per pedestrian per step period over the window.
        let per_ped = r.footfalls.len() as f64 / r.n_pedestrians as f64 / window().duration;
        assert!(
            (per_ped - r.mean_pacing).abs() < 0.1 * r.mean_pacing,
            "{per_ped}"
        );
        // The pacing of the mean speed is close to the mean pacing (Eq. 5 is nearly linear).
        assert!((pacing_from_speed(r.mean_speed) - r.mean_pacing).abs() < 0.1);
        let mean_weight = weights.iter().sum::<f64>() / weights.len() as f64;
        assert!((mean_weight / GRAVITY - 73.85).abs() < 5.0, "{mean_weight}");
        assert!(r.footfalls.iter().any(|f| f.time < 0.0));
    }

    #[test]
    fn no_pedestrian_at_all_is_an_error() {
        let walls = Walls::rectangle(10.0, 3.0);
        let err = realise(
            &walls,
            &Population::paper(),
            0.01,
            window(),
            &SfmParams::default(),
            &mut JobId::default().rng(1),
            Record::AVERAGES,
        );
        assert!(matches!(err, Err(CrowdError::Empty { .. })));
    }
}
