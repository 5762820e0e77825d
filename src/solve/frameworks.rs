//! The three frameworks of the reference paper, from footfalls to metrics at response points:
//!
//! - **bending** (Section 2.1): each mode's q_j from P_j / M_j (Eq. 3, 7); a_H = Σ_j φ_w,j(z) q̈_j,
//!   the same at every point H of section z. A mode with φ_w ≡ 0 (pure torsion) contributes
//!   nothing here.
//! - **coupled** (Section 2.2): Q_j from R_j / M*_j (Eq. 12–15);
//!   a_H = Σ_j (φ_w,j(z) + φ_θ,j(z) e_H) Q̈_j (Eq. 16–17).
//! - **factors** (Section 5): a_H = Σ_j α_tors,j · α_pos,j(H) · φ_w,j(z) q̈_j with α_tors
//!   (Eq. 18, d the walker's moment arm at the section) and α_pos (Eq. 19). For one mode its
//!   metrics are α_tors · |α_pos(H)| times the bending ones at G; with several modes each
//!   mode's bending history is scaled by its own factors and the histories are summed. Where
//!   φ_w,j(z) = 0 the factors of mode j are undefined and the mode is left out, with the reason.
//!
//! Modes superpose in time: histories are summed, never peaks.
//!
//! Accuracy: the oscillators are exact for a force linear between nodes, and peaks are found
//! between nodes (see [`crate::solve::metrics`]). What remains is the linear interpolation of
//! the footfall force, which attenuates a response component at ω by about (ωh)²/12;
//! [`max_step`] caps the step so that this stays below [`FORCE_INTERPOLATION_TOLERANCE`]
//! for the highest mode: the default 5 ms is kept up to 3.49 Hz, and a 5 Hz mode gets 3.5 ms. The
//! estimate is for a response at resonance; the measured error at 5 ms on the Bumerang-like
//! example (3.38 Hz) is 0.06 %, so the spec's 0.2 % holds with a margin of two or more.

use std::sync::atomic::AtomicBool;

use serde::Serialize;

use crate::model::{Analysis, Deck, Method, Mode, Response};
use crate::solve::grid::TimeGrid;
use crate::solve::load::Footfall;
use crate::solve::metrics;
use crate::solve::modal::{Frameworks, ModalForces, modal_forces};
use crate::solve::results::{
    Analysed, Exclusion, Factor, Histories, MethodResult, Metrics, ModeFactors, PointHistory,
    PointResult, Profile, SectionFactors, Undefined,
};
use crate::solve::sdof::{ModalResponse, Oscillator, StepCache, integrate_all};
use crate::solve::{SolveError, check_cancel};

pub use crate::model::FORCE_INTERPOLATION_TOLERANCE;

/// |φ_w,j(z)| at or below this fraction of max |φ_w,j| is a node of the mode: its factors are
/// undefined there.
pub const NODE_FRACTION: f64 = 1e-9;

/// The largest integration step ([`Analysis::max_step`]): the analysis time step, shortened
/// when needed so that (ω_max h)²/12 ≤ [`FORCE_INTERPOLATION_TOLERANCE`].
pub fn max_step(analysis: &Analysis, modes: &[Mode]) -> f64 {
    analysis.max_step(modes)
}

/// Modal acceleration histories on the solver grid, from which every point's history follows
/// by [`Solved::weights`] (see [`Solved::accel_history`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModalHistories {
    /// Node times, s.
    pub times: Vec<f64>,
    /// q̈_j per mode (`None` for pure torsion modes or when no method needs them), m/s² per unit q.
    pub bending: Vec<Option<Vec<f64>>>,
    /// Q̈_j per mode (`None` when the coupled method did not run).
    pub coupled: Vec<Option<Vec<f64>>>,
}

/// Everything the frameworks produce for one excitation: the results at the response points,
/// and the modal histories and point weights that every point's history is made of.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Solved {
    pub analysed: Analysed,
    pub modal: ModalHistories,
    /// Per entry of [`Analysed::results`], per point: the point's acceleration history is
    /// Σ_j `weights[j]` × the modal acceleration of mode j (the coupled ones for the coupled
    /// method, the bending ones otherwise).
    pub weights: Vec<Vec<Vec<f64>>>,
}

/// Eccentricities sampled across a section, from edge A to edge C, for the d–e maps.
pub const PROFILE_POINTS: usize = 41;

impl Solved {
    /// The acceleration history, m/s² on [`ModalHistories::times`], of point `point` of
    /// `analysed.results[result]`.
    pub fn accel_history(&self, result: usize, point: usize) -> Vec<f64> {
        let modal = match self.analysed.results[result].method {
            Method::Coupled => &self.modal.coupled,
            Method::Bending | Method::Factors => &self.modal.bending,
        };
        let mut terms = (self.weights[result][point].iter().zip(modal))
            .filter_map(|(&w, history)| Some((w, history.as_ref()?)))
            .filter(|&(w, _)| w != 0.0);
        // The first term initialises the sum (0 + w x, as adding it to zeros would), the
        // others are added to it.
        let Some((w, a)) = terms.next() else {
            return vec![0.0; self.modal.times.len()];
        };
        let mut out: Vec<f64> = a.iter().map(|x| 0.0 + w * x).collect();
        for (w, a) in terms {
            for (o, x) in out.iter_mut().zip(a) {
                *o += w * x;
            }
        }
        out
    }

    /// The acceleration history of every point of every method; the histories keep the
    /// grid's times without copying them.
    pub fn into_histories(self) -> Histories {
        let this = &self;
        let points = this
            .analysed
            .results
            .iter()
            .enumerate()
            .flat_map(|(k, r)| {
                r.points
                    .iter()
                    .enumerate()
                    .map(move |(p, point)| PointHistory {
                        method: r.method,
                        response: r.response,
                        section: r.section,
                        point: point.name.clone(),
                        accel: this.accel_history(k, p),
                    })
            })
            .collect();
        Histories {
            times: self.modal.times,
            points,
        }
    }

    /// Peak |a| at eccentricities `es` of response `response` (deck section `section`):
    /// coupled max_t |Σ_j (φ_w,j + φ_θ,j e) Q̈_j| (Eq. 16–17), bending max_t |Σ_j φ_w,j q̈_j|.
    /// Taken on the nodes, without the refinement between them, so up to (ωh)²/8 low: for plots.
    /// With one mode in a framework the peaks follow from that mode's history without a pass
    /// per eccentricity, to the same bits (see `single_mode_profile`).
    pub fn peak_profile(
        &self,
        modes: &[Mode],
        response: usize,
        section: usize,
        es: &[f64],
    ) -> Profile {
        let n = self.modal.times.len();
        let combine = |histories: &[Option<Vec<f64>>], shape: &dyn Fn(&Mode) -> f64| {
            let mut sum = vec![0.0; n];
            let mut any = false;
            for (mode, history) in modes.iter().zip(histories) {
                if let Some(a) = history {
                    any = true;
                    let w = shape(mode);
                    sum.iter_mut().zip(a).for_each(|(s, x)| *s += w * x);
                }
            }
            any.then_some(sum)
        };
        let bending = match only_history(&self.modal.bending) {
            // |φ_w x| rounds monotonically in |x|: its largest value is at the largest |x|.
            Some((j, a)) => Some((modes[j].phi_w[section] * metrics::max_abs(a)).abs()),
            None => combine(&self.modal.bending, &|m| m.phi_w[section])
                .map(|a| a.iter().fold(0.0_f64, |m, v| m.max(v.abs()))),
        };
        let coupled = match only_history(&self.modal.coupled) {
            Some((j, a)) => {
                let mode = &modes[j];
                let shape = (mode.phi_w[section], mode.phi_theta[section]);
                Some(single_mode_profile(a, shape, es))
            }
            None => {
                let translation = combine(&self.modal.coupled, &|m| m.phi_w[section]);
                let rotation = combine(&self.modal.coupled, &|m| m.phi_theta[section]);
                translation
                    .zip(rotation)
                    .map(|(w, theta)| summed_profile(&w, &theta, es))
            }
        };
        Profile {
            response,
            section,
            e: es.to_vec(),
            bending,
            coupled,
        }
    }

    /// The peak profile of every response section at [`PROFILE_POINTS`] eccentricities from
    /// edge A to edge C.
    pub fn profiles(&self, deck: &Deck, modes: &[Mode], analysis: &Analysis) -> Vec<Profile> {
        analysis
            .responses
            .iter()
            .enumerate()
            .map(|(r, response)| {
                let s = &deck.sections[response.section];
                let es: Vec<f64> = (0..PROFILE_POINTS)
                    .map(|i| s.a + (s.c - s.a) * i as f64 / (PROFILE_POINTS - 1) as f64)
                    .collect();
                self.peak_profile(modes, r, response.section, &es)
            })
            .collect()
    }
}

/// The mode and history of the only mode with a history, if exactly one has.
fn only_history(histories: &[Option<Vec<f64>>]) -> Option<(usize, &[f64])> {
    let mut with = histories
        .iter()
        .enumerate()
        .filter_map(|(j, h)| Some((j, h.as_deref()?)));
    match (with.next(), with.next()) {
        (Some(only), None) => Some(only),
        _ => None,
    }
}

/// max_t |w_t + e θ_t| at each eccentricity e, in one pass over the histories: the inner loop
/// over the eccentricities is branch-free and vectorises, where one pass per eccentricity read
/// the two histories 41 times.
fn summed_profile(w: &[f64], theta: &[f64], es: &[f64]) -> Vec<f64> {
    let mut peak = vec![0.0_f64; es.len()];
    for (&w, &t) in w.iter().zip(theta) {
        for (p, &e) in peak.iter_mut().zip(es) {
            *p = p.max((w + e * t).abs());
        }
    }
    peak
}

/// [`summed_profile`] of one mode's history `a` with shape `(φ_w, φ_θ)` at the section, to
/// the same bits: w_t = φ_w a_t and θ_t = φ_θ a_t, each rounded, then w_t + e θ_t.
///
/// Where φ_w and e φ_θ have the same sign, every rounding is monotone in a_t, and odd, so
/// the peak is at the largest |a_t|. Where they cancel, the rounded value stays within
/// 4 ε (|φ_w| + |e φ_θ|) |a_t| of (φ_w + e φ_θ) a_t, so only the blocks of nodes whose
/// largest |a_t| could beat the peak at the largest |a_t| are looked at, node by node: those
/// around it, and for an e near the torsional node of the section, more.
fn single_mode_profile(a: &[f64], (phi_w, phi_theta): (f64, f64), es: &[f64]) -> Vec<f64> {
    let value = |x: f64, e: f64| (phi_w * x + e * (phi_theta * x)).abs();
    let blocks: Vec<f64> = a.chunks(metrics::BLOCK).map(metrics::max_abs).collect();
    let largest = metrics::max_abs(&blocks);
    es.iter()
        .map(|&e| {
            let mut peak = value(largest, e);
            let (along, twist) = (phi_w, e * phi_theta);
            if along * twist >= 0.0 {
                return peak;
            }
            let bound = (along + twist).abs() + 4.0 * f64::EPSILON * (along.abs() + twist.abs());
            for (block, &block_max) in a.chunks(metrics::BLOCK).zip(&blocks) {
                if block_max * bound >= peak {
                    peak = block.iter().fold(peak, |p, &x| p.max(value(x, e)));
                }
            }
            peak
        })
        .collect()
}

/// The state of the structure at the first node of the record.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Start {
    /// At rest and undeformed: a walker steps onto a bridge at rest.
    Rest,
    /// At rest in its static equilibrium under the load on it at the first node: a crowd
    /// already walking on the bridge when the analysed window opens. Integrating from rest
    /// under f(t) − f(0) gives exactly the same velocities and accelerations (q is then counted
    /// from that equilibrium, so displacements are the dynamic part). Switching the crowd's
    /// weight on at once would instead add a free vibration of amplitude f(0)/ω², comparable to
    /// the crowd's own response and decaying over 1/(ξω) ≈ 10 s at 0.5 % and 3.4 Hz.
    Equilibrium,
}

impl Start {
    /// Makes the modal forces those that drive the structure from rest: unchanged from
    /// [`Start::Rest`], less their value at the first node from [`Start::Equilibrium`].
    pub fn shift(self, forces: &mut ModalForces) {
        if self == Start::Equilibrium {
            for force in forces
                .bending
                .iter_mut()
                .chain(&mut forces.coupled)
                .flatten()
            {
                let initial = force[0];
                force.iter_mut().for_each(|f| *f -= initial);
            }
        }
    }
}

/// What one excitation of the structure asks: the deck and its modes, the analysis wanted,
/// the footfalls, and how the structure starts. [`analyse_from`] solves it on the modal
/// oscillators, [`crate::solve::attached::analyse`] with oscillators attached to the deck.
#[derive(Debug, Clone, Copy)]
pub struct Input<'a> {
    pub start: Start,
    pub deck: &'a Deck,
    pub modes: &'a [Mode],
    pub analysis: &'a Analysis,
    pub footfalls: &'a [Footfall],
    /// Ctrl-C: once set, the solve stops within a chunk of its work (a few dozen footfalls of
    /// the modal forces, one mode's oscillator, one point's metrics) with
    /// [`SolveError::Cancelled`] and no result.
    pub cancel: Option<&'a AtomicBool>,
}

/// Runs the methods of `analysis` for the footfalls on `grid` (which the histories keep),
/// from rest. `arm(section)` is the moment arm d of Eq. (18) at a response section (a
/// walker's path position there; for crowds the centreline's offset from G).
pub fn analyse(
    deck: &Deck,
    modes: &[Mode],
    analysis: &Analysis,
    footfalls: &[Footfall],
    grid: TimeGrid,
    arm: impl Fn(usize) -> f64,
) -> Result<Solved, SolveError> {
    let input = Input {
        start: Start::Rest,
        deck,
        modes,
        analysis,
        footfalls,
        cancel: None,
    };
    analyse_from(input, grid, arm)
}

/// [`analyse`] of `input`, the structure starting as `input.start` says.
pub fn analyse_from(
    input: Input,
    grid: TimeGrid,
    arm: impl Fn(usize) -> f64,
) -> Result<Solved, SolveError> {
    let Input {
        start,
        deck,
        modes,
        analysis,
        footfalls,
        cancel,
    } = input;
    let runs = |m: Method| analysis.methods.contains(&m);
    let which = Frameworks {
        bending: runs(Method::Bending) || runs(Method::Factors),
        coupled: runs(Method::Coupled),
    };
    let mut forces = modal_forces(deck, modes, footfalls, &grid, which, cancel)?;
    start.shift(&mut forces);
    let (bending, coupled) = integrate_modes(modes, &grid, forces, cancel)?;
    let responses = Responses { bending, coupled };
    analyse_responses(deck, modes, analysis, grid, responses, arm, cancel)
}

/// Modal responses per mode in the two frameworks, `None` where a framework did not run or
/// cannot see the mode (see [`analyse_responses`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Responses {
    pub bending: Vec<Option<ModalResponse>>,
    pub coupled: Vec<Option<ModalResponse>>,
}

/// The methods of `analysis` at its response points, from modal responses already integrated
/// on `grid` (which the histories keep): `bending[j]` and `coupled[j]` per mode, `None` where
/// a framework did not run or cannot see the mode. [`analyse_from`] integrates them with the
/// modal oscillators; [`crate::solve::attached`] with oscillators attached to the deck.
/// `cancel` is looked at before each method's metrics at each section.
pub fn analyse_responses(
    deck: &Deck,
    modes: &[Mode],
    analysis: &Analysis,
    grid: TimeGrid,
    responses: Responses,
    arm: impl Fn(usize) -> f64,
    cancel: Option<&AtomicBool>,
) -> Result<Solved, SolveError> {
    let Responses { bending, coupled } = responses;
    let runs = |m: Method| analysis.methods.contains(&m);
    let mut metrics = ModalMetrics::new(modes.len());
    let mut factors = Vec::new();
    let mut results = Vec::new();
    let mut point_weights = Vec::new();
    for (r, response) in analysis.responses.iter().enumerate() {
        let z = response.section;
        let section_factors = SectionFactors {
            response: r,
            section: z,
            arm: arm(z),
            modes: modes
                .iter()
                .enumerate()
                .map(|(j, mode)| mode_factors(deck, j, mode, z, arm(z), response))
                .collect(),
        };
        let mut section_results: Vec<MethodResult<f64>> = analysis
            .methods
            .iter()
            .map(|&method| {
                check_cancel(cancel)?;
                let (excluded, weights) =
                    method_weights(method, modes, response, &section_factors, &bending);
                let histories = if method == Method::Coupled {
                    &coupled
                } else {
                    &bending
                };
                let undefined = method == Method::Factors && excluded.len() == modes.len();
                let points = point_results(response, &weights, |w| {
                    (!undefined).then(|| metrics.of(&grid.times, method, histories, w))
                });
                point_weights.push(weights);
                Ok(MethodResult {
                    method,
                    response: r,
                    section: z,
                    excluded,
                    points,
                })
            })
            .collect::<Result<_, SolveError>>()?;
        compare_factors_with_coupled(&mut section_results, |m| *m);
        results.extend(section_results);
        if runs(Method::Factors) {
            factors.push(section_factors);
        }
    }

    let keep = |responses: Vec<Option<ModalResponse>>| {
        responses.into_iter().map(|r| r.map(|r| r.a)).collect()
    };
    Ok(Solved {
        analysed: Analysed {
            max_step: grid.max_step(),
            factors,
            results,
        },
        modal: ModalHistories {
            times: grid.times,
            bending: keep(bending),
            coupled: keep(coupled),
        },
        weights: point_weights,
    })
}

/// The modes a method leaves out at a response section, and each point's weights on the
/// modal accelerations (see [`Solved::weights`]).
fn method_weights(
    method: Method,
    modes: &[Mode],
    response: &Response,
    factors: &SectionFactors,
    bending: &[Option<ModalResponse>],
) -> (Vec<Exclusion>, Vec<Vec<f64>>) {
    let z = response.section;
    let per_point = |weight: &dyn Fn(&Mode, f64) -> f64| -> Vec<Vec<f64>> {
        (response.points.iter())
            .map(|point| modes.iter().map(|m| weight(m, point.e)).collect())
            .collect()
    };
    match method {
        // a_H = Σ φ_w,j(z) q̈_j, the same at every point.
        Method::Bending => {
            let excluded = (0..modes.len())
                .filter(|&j| bending[j].is_none())
                .map(|mode| Exclusion {
                    mode,
                    reason: Undefined::PureTorsion,
                })
                .collect();
            (excluded, per_point(&|m, _| m.phi_w[z]))
        }
        // a_H = Σ (φ_w,j(z) + φ_θ,j(z) e_H) Q̈_j (Eq. 16–17).
        Method::Coupled => (
            Vec::new(),
            per_point(&|m, e| m.phi_w[z] + m.phi_theta[z] * e),
        ),
        // a_H = Σ α_tors,j α_pos,j(H) φ_w,j(z) q̈_j, modes with undefined factors left out.
        Method::Factors => {
            let excluded = (factors.modes.iter())
                .filter_map(|f| match f.alpha_tors {
                    Factor::Undefined { undefined } => Some(Exclusion {
                        mode: f.mode,
                        reason: undefined,
                    }),
                    Factor::Value(_) => None,
                })
                .collect();
            let weight = |p: usize, m: &Mode, j: usize| {
                let f = &factors.modes[j];
                match (f.alpha_tors, f.alpha_pos[p]) {
                    (Factor::Value(t), Factor::Value(pos)) => t * pos * m.phi_w[z],
                    _ => 0.0,
                }
            };
            let weights = (0..response.points.len())
                .map(|p| {
                    modes
                        .iter()
                        .enumerate()
                        .map(|(j, m)| weight(p, m, j))
                        .collect()
                })
                .collect();
            (excluded, weights)
        }
    }
}

/// The point results of one method at one section; points with the same weights (every point
/// of the bending method) share one metrics computation.
fn point_results(
    response: &Response,
    weights: &[Vec<f64>],
    mut metrics: impl FnMut(&[f64]) -> Option<Metrics>,
) -> Vec<PointResult<f64>> {
    let mut last: Option<(&[f64], Option<Metrics>)> = None;
    response
        .points
        .iter()
        .zip(weights)
        .map(|(point, weights)| {
            let metrics = match last {
                Some((w, m)) if w == weights.as_slice() => m,
                _ => {
                    let m = metrics(weights);
                    last = Some((weights, m));
                    m
                }
            };
            PointResult {
                name: point.name.clone(),
                e: point.e,
                metrics,
                vs_coupled: None,
            }
        })
        .collect()
}

/// Sets the factor method's difference to the coupled one at each point of each response
/// section where both ran, as in the paper's Tables 4–6: (factors − coupled) / coupled of
/// `estimate` (the metrics themselves for a walker, their means over a crowd's runs).
pub fn compare_factors_with_coupled<V>(
    results: &mut [MethodResult<V>],
    estimate: impl Fn(&Metrics<V>) -> Metrics,
) {
    let coupled: Vec<(usize, Vec<Option<Metrics>>)> = results
        .iter()
        .filter(|r| r.method == Method::Coupled)
        .map(|r| {
            let values = r.points.iter().map(|p| p.metrics.as_ref().map(&estimate));
            (r.response, values.collect())
        })
        .collect();
    for result in results.iter_mut().filter(|r| r.method == Method::Factors) {
        let Some((_, reference)) = coupled.iter().find(|(z, _)| *z == result.response) else {
            continue;
        };
        for (point, reference) in result.points.iter_mut().zip(reference) {
            let value = point.metrics.as_ref().map(&estimate);
            point.vs_coupled = value.zip(*reference).map(|(m, r)| m.relative_to(r));
        }
    }
}

/// Modal responses per mode: (bending, coupled), each `None` where its force is. A mode's two
/// forces go through its oscillator together; `cancel` is looked at before each mode.
type PerMode = Vec<Option<ModalResponse>>;
fn integrate_modes(
    modes: &[Mode],
    grid: &TimeGrid,
    forces: ModalForces,
    cancel: Option<&AtomicBool>,
) -> Result<(PerMode, PerMode), SolveError> {
    let mut cache = StepCache::default();
    let (mut bending, mut coupled) = (Vec::new(), Vec::new());
    for ((mode, b), c) in modes.iter().zip(forces.bending).zip(forces.coupled) {
        check_cancel(cancel)?;
        let osc = Oscillator {
            omega: mode.omega(),
            damping: mode.damping,
        };
        let (has_b, has_c) = (b.is_some(), c.is_some());
        let mut out =
            integrate_all(osc, grid, b.into_iter().chain(c).collect(), &mut cache).into_iter();
        let (rb, rc) = (
            has_b.then(|| out.next()).flatten(),
            has_c.then(|| out.next()).flatten(),
        );
        if rb.iter().chain(&rc).any(|r| !r.is_finite()) {
            return Err(SolveError::NonFinite {
                mode: mode.name.clone(),
            });
        }
        bending.push(rb);
        coupled.push(rc);
    }
    Ok((bending, coupled))
}

/// α_tors (Eq. 18) and α_pos per point (Eq. 19) of `mode` at section `z`.
fn mode_factors(
    deck: &Deck,
    j: usize,
    mode: &Mode,
    z: usize,
    arm: f64,
    response: &Response,
) -> ModeFactors {
    let scale = mode.phi_w.iter().fold(0.0f64, |m, p| m.max(p.abs()));
    let undefined = if scale == 0.0 {
        Some(Undefined::PureTorsion)
    } else if mode.phi_w[z].abs() <= NODE_FRACTION * scale {
        Some(Undefined::NodeAtSection)
    } else {
        None
    };
    if let Some(undefined) = undefined {
        let factor = Factor::Undefined { undefined };
        return ModeFactors {
            mode: j,
            alpha_tors: factor,
            alpha_pos: vec![factor; response.points.len()],
        };
    }
    let ratio = mode.phi_theta[z] / mode.phi_w[z];
    let mass_ratio = mode.rotational_modal_mass(deck) / mode.modal_mass(deck);
    ModeFactors {
        mode: j,
        alpha_tors: Factor::Value((1.0 + ratio * arm) / (1.0 + mass_ratio)),
        alpha_pos: response
            .points
            .iter()
            .map(|p| Factor::Value(1.0 + ratio * p.e))
            .collect(),
    }
}

/// A history's values at the nodes and its exact one-sided derivatives (see [`metrics::peak`]).
trait History {
    fn q(&self) -> &[f64];
    fn v(&self) -> &[f64];
    fn a(&self) -> &[f64];
    fn jerk_after(&self, times: &[f64], n: usize) -> f64;
    fn jerk_before(&self, times: &[f64], n: usize) -> f64;

    fn metrics(&self, times: &[f64]) -> Metrics {
        let (q, v, a) = (self.q(), self.v(), self.a());
        Metrics {
            peak_accel: metrics::peak(
                times,
                a,
                |n| self.jerk_after(times, n),
                |n| self.jerk_before(times, n),
            ),
            rms_accel: metrics::max_trailing_rms(times, a),
            peak_velocity: metrics::peak(times, v, |n| a[n], |n| a[n + 1]),
            peak_displacement: metrics::peak(times, q, |n| v[n], |n| v[n + 1]),
        }
    }
}

impl History for ModalResponse {
    fn q(&self) -> &[f64] {
        &self.q
    }
    fn v(&self) -> &[f64] {
        &self.v
    }
    fn a(&self) -> &[f64] {
        &self.a
    }
    fn jerk_after(&self, times: &[f64], n: usize) -> f64 {
        ModalResponse::jerk_after(self, times, n)
    }
    fn jerk_before(&self, times: &[f64], n: usize) -> f64 {
        ModalResponse::jerk_before(self, times, n)
    }
}

/// A weighted sum of modal responses, materialised in reusable buffers.
#[derive(Debug, Default)]
struct Combined {
    q: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
}

/// [`Combined`] together with the terms it sums, for the derivatives.
struct Sum<'a> {
    buffers: &'a Combined,
    terms: &'a [(f64, &'a ModalResponse)],
}

impl History for Sum<'_> {
    fn q(&self) -> &[f64] {
        &self.buffers.q
    }
    fn v(&self) -> &[f64] {
        &self.buffers.v
    }
    fn a(&self) -> &[f64] {
        &self.buffers.a
    }
    fn jerk_after(&self, times: &[f64], n: usize) -> f64 {
        self.terms
            .iter()
            .map(|(w, r)| w * r.jerk_after(times, n))
            .sum()
    }
    fn jerk_before(&self, times: &[f64], n: usize) -> f64 {
        self.terms
            .iter()
            .map(|(w, r)| w * r.jerk_before(times, n))
            .sum()
    }
}

/// Metrics of weighted sums of modal responses. A sum of one mode is that mode's metrics
/// scaled by |weight|, computed once per mode and framework: with one mode, every point of
/// every method costs nothing beyond the two modal histories.
struct ModalMetrics {
    /// Per framework (bending, coupled), per mode.
    single: [Vec<Option<Metrics>>; 2],
    scratch: Combined,
}

impl ModalMetrics {
    fn new(modes: usize) -> Self {
        ModalMetrics {
            single: [vec![None; modes], vec![None; modes]],
            scratch: Combined::default(),
        }
    }

    /// The metrics of Σ_j `weights[j]` × `responses[j]`, the responses being `method`'s.
    fn of(
        &mut self,
        times: &[f64],
        method: Method,
        responses: &[Option<ModalResponse>],
        weights: &[f64],
    ) -> Metrics {
        let framework = usize::from(method == Method::Coupled);
        let scratch = &mut self.scratch;
        let terms: Vec<(usize, f64)> = weights
            .iter()
            .enumerate()
            .filter(|&(j, &w)| w != 0.0 && responses[j].is_some())
            .map(|(j, &w)| (j, w))
            .collect();
        let response = |j: usize| responses[j].as_ref().expect("terms have responses");
        match terms.as_slice() {
            [] => Metrics::default(),
            &[(j, w)] => self.single[framework][j]
                .get_or_insert_with(|| response(j).metrics(times))
                .scaled(w.abs()),
            terms => {
                let terms: Vec<(f64, &ModalResponse)> =
                    terms.iter().map(|&(j, w)| (w, response(j))).collect();
                let n = times.len();
                for buffer in [&mut scratch.q, &mut scratch.v, &mut scratch.a] {
                    buffer.clear();
                    buffer.resize(n, 0.0);
                }
                for (w, r) in &terms {
                    for k in 0..n {
                        scratch.q[k] += w * r.q[k];
                        scratch.v[k] += w * r.v[k];
                        scratch.a[k] += w * r.a[k];
                    }
                }
                Sum {
                    buffers: scratch,
                    terms: &terms,
                }
                .metrics(times)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A decaying beat of two frequencies, as a modal acceleration history looks, with a
    /// rounding-level wobble so that neighbouring samples are not in simple ratios.
    fn history(n: usize) -> Vec<f64> {
        (0..n)
            .map(|k| {
                let t = k as f64 * 0.005;
                let beat = (21.2 * t).sin() + 0.3 * (19.7 * t + 0.4).sin();
                beat * (-0.02 * t).exp() * (1.0 + 1e-3 * (k as f64 * 0.618).fract())
            })
            .collect()
    }

    #[test]
    fn the_one_mode_profile_has_the_bits_of_the_pass_over_every_node() {
        let a = history(13_000);
        let (phi_w, phi_theta) = (0.83, -0.41);
        // Across a section, through the torsional node e = φ_w / −φ_θ where the two terms
        // cancel, and at it exactly.
        let mut es: Vec<f64> = (0..=40).map(|i| -1.81 + 4.0 * i as f64 / 40.0).collect();
        es.extend([phi_w / -phi_theta, 2.02439, 2.0244, 0.0]);
        let w: Vec<f64> = a.iter().map(|x| 0.0 + phi_w * x).collect();
        let theta: Vec<f64> = a.iter().map(|x| 0.0 + phi_theta * x).collect();
        let full = summed_profile(&w, &theta, &es);
        let one = single_mode_profile(&a, (phi_w, phi_theta), &es);
        for ((e, f), o) in es.iter().zip(&full).zip(&one) {
            assert_eq!(f.to_bits(), o.to_bits(), "e = {e}: {f} vs {o}");
        }
        // At the node the peak is the rounding of two cancelling terms, far below the others.
        assert!(one[41] < 1e-14 * one[0], "{}", one[41]);
        // The bending peak: the largest |φ_w a| is φ_w times the largest |a|.
        let bending = w.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        assert_eq!(bending, (phi_w * metrics::max_abs(&a)).abs());
    }
}
