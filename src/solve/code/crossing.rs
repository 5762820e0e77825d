//! UK NA walkers and joggers (NA.2.44.4) on the structure with its tuned mass dampers, in the
//! time domain.
//!
//! NA.2.44.4(1) loads mode j with the modal force F(t)·|φ_j(x(t), y)|, F(t) = F₀ k(f_j)
//! √(1 + γ(N − 1)) sin(Ωt), a force entering the span at t = 0 and crossing it at v, and
//! reads the peak of the transient over the crossing and [`ukna::RECORD_TAIL`]
//! (code-load-models.md). On the bare structure [`ukna`] integrates it exactly on mode j
//! alone at Ω = ω_j. With dampers fixed to the deck the same modal force drives the
//! structure of the framework (every mode it sees) and the dampers together,
//! [`attached::System`], integrated by [`attached::integrate()`] on a uniform grid of
//! [`STEPS_PER_PERIOD`] steps per period of the forcing: the integration is exact for a force
//! linear between nodes, so the only error is the linear interpolation of F(t)|φ_j|, about
//! (Ωh)²/12 of the peak (8·10⁻⁴ at 64 steps), second order in the step.
//!
//! **The load stays the guide's**, as for the area loads ([`damped`]): only mode j is loaded,
//! with the line's amplitude F₀ k √(1 + γ(N − 1)) (k read at f_j, γ from the bare mode's δ and
//! the line's S_eff), so that the difference with the bare structure is the dampers' alone.
//! Each point's acceleration is Σ_k ψ_k(P) q̈_k(t), its peak between nodes included
//! ([`metrics::peak`]); each damper's peak stroke and force are those of its
//! [`attached::FixedResponse`].
//!
//! **The forcing frequency.** A damper splits the resonance of mode j, and f_j becomes a
//! trough of the steady state. The walkers are taken at f_j and at the (at most
//! [`FORCINGS`]) distinct frequencies where the structure's steady-state response at the
//! line's points peaks inside the band where k(f) > 0 around f_j ([`damped::Structure::peaks`],
//! the search of the area loads); each point, stroke and force takes the largest of these
//! crossings, and says at which frequency.

use std::f64::consts::TAU;

use super::field::Stretch;
use super::{Accel, Context, Curve, DamperLoad, Framework, LoadLine, damped, ukna};
use crate::model::Group;
use crate::solve::SolveError;
use crate::solve::attached::{self, System};
use crate::solve::grid::TimeGrid;
use crate::solve::metrics;

/// Steps of the uniform grid per period of the forcing.
pub const STEPS_PER_PERIOD: f64 = 64.0;

/// At most this many forcing frequencies from the steady-state search, besides f_j.
pub const FORCINGS: usize = 2;

/// Two forcing frequencies closer than this, relative, are one crossing.
const SAME_FREQUENCY: f64 = 1e-3;

/// The peaks of one crossing: per result and point, the acceleration, m/s²; per damper, its
/// stroke (m) and force (N).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Peaks {
    pub points: Vec<Vec<f64>>,
    pub dampers: Vec<(f64, f64)>,
}

/// |φ| at station `x` along the line's stretches; 0 beyond them.
fn envelope(stretches: &[Stretch], x: f64) -> f64 {
    let i = stretches.partition_point(|s| s.start <= x);
    let Some(s) = i.checked_sub(1).map(|i| &stretches[i]) else {
        return 0.0;
    };
    let xi = x - s.start;
    if xi > s.length {
        return 0.0;
    }
    s.abs[0] + xi * (s.abs[1] + xi * s.abs[2])
}

/// The force per unit modal mass at the nodes `times`: `amplitude` sin(Ωt) |φ(x₀ + vt)|, the
/// force entering the line's first station x₀ at t = 0.
fn modal_force(
    stretches: &[Stretch],
    speed: f64,
    omega: f64,
    amplitude: f64,
    times: &[f64],
) -> Vec<f64> {
    let start = stretches.first().map_or(0.0, |s| s.start);
    (times.iter())
        .map(|&t| amplitude * (omega * t).sin() * envelope(stretches, start + speed * t))
        .collect()
}

/// The force of a line: amplitude `amplitude` (N) on scenario mode `mode`, along
/// `stretches` (|φ_j| along the walking line) at `speed` (m/s).
pub(crate) struct Walk<'a> {
    pub mode: usize,
    pub stretches: &'a [Stretch],
    pub speed: f64,
    pub amplitude: f64,
}

/// The peaks of one crossing of `walk` at Ω = `omega` through `system`, with `steps` steps
/// per period; `shapes` holds each result's points' shapes per scenario mode.
pub(crate) fn crossing(
    system: &System,
    walk: &Walk,
    omega: f64,
    shapes: &[Vec<Vec<f64>>],
    steps: f64,
) -> Result<Peaks, SolveError> {
    let Walk {
        mode,
        stretches,
        speed,
        amplitude,
    } = *walk;
    let length: f64 = stretches.iter().map(|s| s.length).sum();
    let duration = length / speed + ukna::RECORD_TAIL;
    let grid = TimeGrid::uniform(0.0, duration, TAU / omega / steps);
    let times = &grid.times;
    let position = system.included.iter().position(|&k| k == mode);
    let forces = (0..system.mode_count())
        .map(|k| {
            let i = system.included.iter().position(|&i| i == k)?;
            Some(match position {
                Some(p) if p == i => {
                    modal_force(stretches, speed, omega, amplitude / system.masses[i], times)
                }
                _ => vec![0.0; times.len()],
            })
        })
        .collect();
    let (modal, oscillators) = attached::integrate(system, &[], forces, &grid, None)?;
    let mut a = vec![0.0; times.len()];
    let points = (shapes.iter())
        .map(|points| {
            (points.iter())
                .map(|shape| {
                    let terms: Vec<_> = (modal.iter().zip(shape))
                        .filter_map(|(r, &w)| r.as_ref().map(|r| (w, r)))
                        .collect();
                    a.iter_mut().for_each(|x| *x = 0.0);
                    for (w, r) in &terms {
                        a.iter_mut().zip(&r.a).for_each(|(x, y)| *x += w * y);
                    }
                    let jerk = |after: bool, n: usize| -> f64 {
                        (terms.iter())
                            .map(|(w, r)| {
                                w * if after {
                                    r.jerk_after(times, n)
                                } else {
                                    r.jerk_before(times, n)
                                }
                            })
                            .sum()
                    };
                    metrics::peak(times, &a, |n| jerk(true, n), |n| jerk(false, n))
                })
                .collect()
        })
        .collect();
    let dampers = (oscillators.fixed.iter())
        .map(|f| (f.peak_stroke, f.peak_force))
        .collect();
    Ok(Peaks { points, dampers })
}

/// The line with the dampers on the deck: its results become the structure's with them,
/// each point at its worst forcing frequency of those crossed, the guide's values move to
/// `without` and the factors method is left out, as for the area loads
/// ([`Context::set_bare_aside`]). `stretches` is |φ_j| along the line's walking line.
pub(crate) fn damp(
    cx: &Context,
    mut line: LoadLine,
    stretches: &[Stretch],
    group: Group,
    speed: f64,
) -> Result<LoadLine, SolveError> {
    cx.set_bare_aside(&mut line);
    // No load, no response: every value stays 0, at no particular frequency.
    if line.modal_force == 0.0 {
        return Ok(line);
    }
    let f = line.frequency_hz;
    let band = Curve::Ukna(group).band(f);
    let shapes: Vec<Vec<Vec<f64>>> = (line.results.iter())
        .map(|r| {
            (r.points.iter())
                .map(|p| cx.point_shape(line.framework, p.e, r.section))
                .collect()
        })
        .collect();
    let structure = damped::Structure::new(cx, line.framework, 0.0, &cx.dampers);
    let outputs: Vec<damped::Output> = shapes
        .iter()
        .flatten()
        .map(|s| damped::Output::Point(s.clone()))
        .collect();
    let mut found = structure.peaks(line.mode, band, f, &outputs);
    found.sort_by(|a, b| b.value.total_cmp(&a.value));
    let mut forcings = vec![f];
    for peak in found {
        if forcings.len() > FORCINGS {
            break;
        }
        let hz = peak.frequency_hz;
        if forcings.iter().all(|g| (hz - g).abs() > SAME_FREQUENCY * g) {
            forcings.push(hz);
        }
    }
    let seen = match line.framework {
        Framework::Bending => attached::Framework::Bending,
        Framework::Coupled => attached::Framework::Coupled,
    };
    let scenario = cx.scenario;
    let system = System::new(seen, &scenario.deck, &scenario.modes, &cx.dampers);
    let walk = Walk {
        mode: line.mode,
        stretches,
        speed,
        amplitude: line.load_amplitude.abs(),
    };
    let mut dampers: Vec<DamperLoad> = (0..cx.dampers.len())
        .map(|i| DamperLoad {
            damper: cx.damper_index(i),
            stroke_m: 0.0,
            stroke_frequency_hz: f,
            force_n: 0.0,
            force_frequency_hz: f,
        })
        .collect();
    for (n, &hz) in forcings.iter().enumerate() {
        let peaks = crossing(&system, &walk, TAU * hz, &shapes, STEPS_PER_PERIOD)?;
        for (result, values) in line.results.iter_mut().zip(&peaks.points) {
            for (p, &value) in result.points.iter_mut().zip(values) {
                if n == 0 || p.peak_accel.value().is_some_and(|v| value > v) {
                    p.peak_accel = Accel::Value(value);
                    p.forcing_hz = Some(hz);
                }
            }
        }
        for (d, &(stroke, force)) in dampers.iter_mut().zip(&peaks.dampers) {
            if n == 0 || stroke > d.stroke_m {
                (d.stroke_m, d.stroke_frequency_hz) = (stroke, hz);
            }
            if n == 0 || force > d.force_n {
                (d.force_n, d.force_frequency_hz) = (force, hz);
            }
        }
    }
    line.dampers = dampers;
    line.forcing_band_hz = Some([band.0.min(f), band.1.max(f)]);
    Ok(line)
}
