//! The walker and crowd jobs with oscillators attached: the scenario's dampers and, where a
//! case asks for `interaction`, its walkers' bodies. Each such job runs twice, with and
//! without them, so the report can put the two side by side; with `comparison off` in the
//! analysis it runs once, with them.

use std::sync::atomic::{AtomicBool, Ordering};

use super::human::WalkingHuman;
use super::{Attachments, Fixed, Framework, Moving, Place, SpringMass, Track, TrackPoint};
use super::{System, analyse, dominant};
use crate::model::Scenario;
use crate::solve::SolveError;
use crate::solve::crowd_study::footsteps::HeelStrike;
use crate::solve::frameworks::{self, Input, Solved, Start};
use crate::solve::grid::TimeGrid;
use crate::solve::load::Footfall;
use crate::solve::results::{AttachedResult, DamperPeaks, EffectiveMode, FrequencyResponse, Peaks};
use crate::vocab::Method;

/// The scenario's dampers as oscillators fixed to the deck, in declaration order.
pub fn dampers(scenario: &Scenario) -> Vec<Fixed> {
    (scenario.dampers.iter())
        .map(|d| Fixed {
            name: d.name.clone(),
            at: Place {
                station: scenario.deck.sections[d.section].station,
                lateral: d.offset,
            },
            oscillator: SpringMass {
                mass: d.mass,
                frequency: d.frequency,
                damping: d.damping,
            },
        })
        .collect()
}

/// One excitation: the footfalls from `start`, the grid without the attachments and, when
/// it differs, the grid with them (whose nodes may include the bodies' exits; `None` is a
/// copy of `without`, made only if anything is attached); `cancel` stops the integration
/// with walkers' bodies on the deck at its next step.
pub struct Excitation<'a> {
    pub start: Start,
    pub footfalls: &'a [Footfall],
    pub with: Option<TimeGrid>,
    pub without: TimeGrid,
    pub cancel: Option<&'a AtomicBool>,
}

/// The frameworks' results with `attachments` on the deck, and, when anything of mass is
/// attached, what it did and (unless the analysis says `comparison off`) the comparison with
/// the bare structure. Without attachments it is exactly [`frameworks::analyse_from`] on
/// `excitation.without`.
pub fn with_and_without(
    scenario: &Scenario,
    excitation: Excitation,
    arm: impl Fn(usize) -> f64,
    attachments: &Attachments,
) -> Result<(Solved, Option<AttachedResult<f64>>), SolveError> {
    let (deck, modes) = (&scenario.deck, &scenario.modes);
    let input = Input {
        start: excitation.start,
        deck,
        modes,
        analysis: &scenario.analysis,
        footfalls: excitation.footfalls,
        cancel: excitation.cancel,
    };
    if !attachments.any() {
        let bare = frameworks::analyse_from(input, excitation.without, &arm)?;
        return Ok((bare, None));
    }
    // The grid with the attachments, and the bare one when the comparison runs: a copy of
    // the bare grid only when both run on it.
    let (with, bare_grid) = match (excitation.with, scenario.analysis.comparison) {
        (Some(with), comparison) => (with, comparison.then_some(excitation.without)),
        (None, true) => (excitation.without.clone(), Some(excitation.without)),
        (None, false) => (excitation.without, None),
    };
    let without = if let Some(grid) = bare_grid {
        let bare = frameworks::analyse_from(input, grid, &arm)?;
        if excitation.cancel.is_some_and(|c| c.load(Ordering::Relaxed)) {
            return Err(SolveError::Cancelled);
        }
        Some(bare.analysed.results)
    } else {
        None
    };
    let out = analyse(input, with, &arm, attachments)?;
    let mut result = AttachedResult {
        without,
        factors_dropped: out.factors_dropped.map(String::from),
        dampers: Vec::new(),
        bodies: Vec::new(),
        effective: Vec::new(),
    };
    let frameworks = [
        (Method::Bending, Framework::Bending, &out.bending),
        (Method::Coupled, Framework::Coupled, &out.coupled),
    ];
    for (method, framework, oscillators) in frameworks {
        let Some(osc) = oscillators else { continue };
        let peaks = |stroke, force| Peaks {
            method,
            stroke,
            force,
        };
        for (damper, f) in osc.fixed.iter().enumerate() {
            result.dampers.push(DamperPeaks {
                damper,
                peaks: peaks(f.peak_stroke, f.peak_force),
            });
        }
        if !osc.moving.is_empty() {
            let largest =
                |f: fn(&super::MovingPeaks) -> f64| osc.moving.iter().map(f).fold(0.0, f64::max);
            result
                .bodies
                .push(peaks(largest(|m| m.peak_stroke), largest(|m| m.peak_force)));
        }
        let system = System::new(framework, deck, modes, &attachments.fixed);
        let vibration = system.vibration_modes(&osc.occupants);
        for mode in 0..modes.len() {
            if let Some(m) = dominant(&vibration, mode) {
                result.effective.push(EffectiveMode {
                    mode,
                    method,
                    frequency: m.frequency,
                    damping: m.damping,
                });
            }
        }
    }
    Ok((out.solved, Some(result)))
}

/// The bodies of a crowd realisation's walkers: one per pedestrian and pass over the deck,
/// through the places of its heel strikes (`strikes`, per pedestrian in time order, times
/// from the window's start) with the pedestrian's mass (`masses`). A pedestrian who walks
/// off one end of the deck and comes back at the other (the crowd walks on a ring) starts a
/// new body there: between its last heel strike before the end and its first after the start,
/// within a step of the supports, it is on neither pass.
pub fn crowd_bodies(
    strikes: &[Vec<HeelStrike>],
    masses: &[f64],
    length: f64,
    human: WalkingHuman,
) -> Vec<Moving> {
    let mut out = Vec::new();
    for (walk, &mass) in strikes.iter().zip(masses) {
        let mut pass: Vec<TrackPoint> = Vec::new();
        let mut finish = |pass: &mut Vec<TrackPoint>| {
            if pass.len() >= 2 {
                out.push(Moving {
                    track: Track::new(std::mem::take(pass)),
                    body: human.body(mass),
                });
            }
            pass.clear();
        };
        for s in walk {
            if pass
                .last()
                .is_some_and(|p| (s.station - p.station).abs() > 0.5 * length)
            {
                finish(&mut pass);
            }
            pass.push(TrackPoint {
                time: s.time,
                station: s.station,
                lateral: s.offset,
            });
        }
        finish(&mut pass);
    }
    out
}

/// Frequencies of a [`frequency_responses`] sweep.
const FRF_SAMPLES: usize = 400;

/// The structure's frequency-response function at every response point, with and (unless
/// `comparison off`) without the scenario's dampers, from half the lowest mode's frequency
/// to 1.5 times the highest's, in the coupled framework when it runs (else bending); empty
/// without dampers.
pub fn frequency_responses(scenario: &Scenario) -> Vec<FrequencyResponse> {
    let fixed = dampers(scenario);
    if fixed.is_empty() {
        return Vec::new();
    }
    let (deck, modes) = (&scenario.deck, &scenario.modes);
    let (method, framework) = if scenario.analysis.methods.contains(&Method::Coupled) {
        (Method::Coupled, Framework::Coupled)
    } else {
        (Method::Bending, Framework::Bending)
    };
    let low = 0.5
        * modes
            .iter()
            .map(|m| m.frequency)
            .fold(f64::INFINITY, f64::min);
    let high = 1.5 * modes.iter().map(|m| m.frequency).fold(0.0, f64::max);
    let frequencies: Vec<f64> = (0..FRF_SAMPLES)
        .map(|i| low + (high - low) * i as f64 / (FRF_SAMPLES - 1) as f64)
        .collect();
    let bare = (scenario.analysis.comparison).then(|| System::new(framework, deck, modes, &[]));
    let damped = System::new(framework, deck, modes, &fixed);
    let magnitude = |system: &System, at: Place| -> Vec<f64> {
        (system.frf(at, at, &frequencies).iter())
            .map(|h| h.norm())
            .collect()
    };
    let mut out = Vec::new();
    for (r, response) in scenario.analysis.responses.iter().enumerate() {
        let station = deck.sections[response.section].station;
        for point in &response.points {
            let at = Place {
                station,
                lateral: point.e,
            };
            out.push(FrequencyResponse {
                response: r,
                section: response.section,
                point: point.name.clone(),
                method,
                frequencies: frequencies.clone(),
                without: bare.as_ref().map(|bare| magnitude(bare, at)),
                with: magnitude(&damped, at),
            });
        }
    }
    out
}
