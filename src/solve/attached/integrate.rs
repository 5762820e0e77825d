//! Integration of one framework's [`System`] with walkers' bodies moving on the deck, from
//! rest, on a time grid (the scheme is described in [`super`]).
//!
//! Per step of length h from node n, with the exact transition (Φ, Γ₀, Γ₁) of the system and
//! E, the rows of A that give the modal accelerations (q̈ = E x + g):
//!
//! 1. x̂ = Φ x_n + Γ₀ g_n: the end state before the forces at the end of the step.
//! 2. Each body k, at its place at t_{n+1} (shapes ψ_k), advances its stroke exactly for ü
//!    linear over the step: y_{n+1} = ŷ_k − γ_k ü_{k,n+1} with ŷ_k = Φ_h y_n − Γ₀_h ü_{k,n}
//!    and γ_k = Γ₁_h (the body's own transition), so its force is
//!    F_{k,n+1} = a_k − m_k β_k ü_{k,n+1}, a_k = m_k w·ŷ_k, β_k = w·γ_k, w = (ω², 2ξω).
//! 3. The end forces are g_{n+1} = p_{n+1} + Σ_k ψ_k F_{k,n+1} / M = ĝ − W q̈_{n+1}, with
//!    ĝ = p_{n+1} + Σ_k ψ_k a_k / M and W = Σ_k m_k β_k ψ_k ψ_kᵀ / M (row j over M_j), and
//!    q̈_{n+1} = E x̂ + D g_{n+1}, D = E Γ₁ + I; so (I + D W) q̈_{n+1} = E x̂ + D ĝ.
//! 4. x_{n+1} = x̂ + Γ₁ g_{n+1}, ü_{k,n+1} = ψ_kᵀ q̈_{n+1}, and the bodies' strokes follow.
//!
//! Without bodies steps 2–3 vanish and the integration is exact; such a system is integrated
//! in its poles' coordinates instead ([`super::poles`]) unless a pole is real or
//! ill-conditioned. Without anything attached the modes are integrated by
//! [`crate::solve::sdof`] itself, bit for bit as today.

use std::sync::atomic::{AtomicBool, Ordering};

use nalgebra::DMatrix;
use serde::Serialize;

use super::bodies::Bodies;
use super::kernel::{Kernel, Vector};
use super::poles::{Histories as PoleHistories, Poles};
use super::{Moving, Occupant, System};
use crate::solve::SolveError;
use crate::solve::grid::TimeGrid;
use crate::solve::metrics;
use crate::solve::sdof::{self, ModalResponse, StepCache};

/// The oscillators' side of an integration.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Oscillators {
    /// One per fixed oscillator of the attachments, in their order.
    pub fixed: Vec<FixedResponse>,
    /// One per moving body of the attachments, in their order.
    pub moving: Vec<MovingPeaks>,
    /// The bodies' modal mass, time-averaged over the record, one group per natural frequency
    /// and damping (see [`System::vibration_modes`]).
    #[serde(skip)]
    pub occupants: Vec<Occupant>,
}

/// A fixed oscillator's response on the grid.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FixedResponse {
    /// Stroke r = z − u, the mass's displacement relative to the deck under it, m.
    pub stroke: Vec<f64>,
    /// The force F = k r + c ṙ it puts on the deck, N (positive along the footfall force).
    pub force: Vec<f64>,
    /// max |r| and max |F| over the record, between nodes included (see
    /// [`crate::solve::metrics::peak`]), m and N.
    pub peak_stroke: f64,
    pub peak_force: f64,
}

/// A moving body's largest stroke and contact force (beyond its share of the footfall force),
/// on the nodes while it is on the deck, m and N.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct MovingPeaks {
    pub peak_stroke: f64,
    pub peak_force: f64,
}

/// Integrates `system` (with its fixed oscillators) and the bodies `moving` under `forces` (per
/// scenario mode, per unit modal mass, one value per node of `grid`; `None` for modes the
/// framework does not see), from rest. Returns one response per scenario mode (`None` where
/// the framework does not see it) and the oscillators' responses, one per fixed oscillator the
/// system was built from and one per body, in their orders. `cancel`, checked at every step
/// with bodies on the deck (a crowd's are the slowest steps of fbs), stops it with
/// [`SolveError::Cancelled`].
pub fn integrate(
    system: &System,
    moving: &[Moving],
    forces: Vec<Option<Vec<f64>>>,
    grid: &TimeGrid,
    cancel: Option<&AtomicBool>,
) -> Result<(Vec<Option<ModalResponse>>, Oscillators), SolveError> {
    let all = moving;
    let moving: Vec<&Moving> = all.iter().filter(|m| m.body.mass > 0.0).collect();
    let poles = moving.is_empty().then(|| Poles::new(system)).flatten();
    let (modal, fixed, peaks, occupants) = if system.fixed.is_empty() && moving.is_empty() {
        let modal = alone(system, forces, grid);
        Some((modal, Vec::new(), Vec::new(), Vec::new()))
    } else if let Some(poles) = poles {
        let forces = included_forces(system, forces, grid);
        let PoleHistories {
            states,
            accelerations,
        } = poles.integrate(system, &forces, grid);
        let (modal, fixed) = record(system, states, accelerations, &grid.times);
        Some((modal, fixed, Vec::new(), Vec::new()))
    } else {
        // Fixed-size states for the usual sizes, so that the loops over them unroll.
        macro_rules! sized {
            ($($s:literal)*) => {
                match system.size() {
                    $($s => Stepper::<[f64; $s]>::new(system, &moving, forces, grid, cancel)
                        .run(|kernel, x, histories, forces| kernel.advance(x, histories, forces)),)*
                    _ => Stepper::<Vec<f64>>::new(system, &moving, forces, grid, cancel)
                        .run(advance_any),
                }
            };
        }
        sized!(2 4 6 8 10 12 14 16)
    }
    .ok_or(SolveError::Cancelled)?;
    for (k, response) in modal.iter().enumerate() {
        if !response.is_finite() {
            return Err(SolveError::NonFinite {
                mode: system.mode(k).name.clone(),
            });
        }
    }
    let mut out = vec![None; system.mode_count()];
    for (k, response) in modal.into_iter().enumerate() {
        out[system.included[k]] = Some(response);
    }
    // Back to the orders given: oscillators of zero mass were left out, and stay at rest.
    let mut fixed: Vec<Option<FixedResponse>> = (system.fixed.iter().zip(fixed)).fold(
        vec![None; system.given],
        |mut out, (f, response)| {
            out[f.index] = Some(response);
            out
        },
    );
    let nodes = grid.len();
    let fixed_out = (fixed.iter_mut())
        .map(|f| {
            f.take().unwrap_or_else(|| FixedResponse {
                stroke: vec![0.0; nodes],
                force: vec![0.0; nodes],
                peak_stroke: 0.0,
                peak_force: 0.0,
            })
        })
        .collect();
    let mut peaks = peaks.into_iter();
    let moving = (all.iter())
        .map(|m| {
            if m.body.mass > 0.0 {
                peaks.next().expect("peaks per body of mass")
            } else {
                MovingPeaks::default()
            }
        })
        .collect();
    Ok((
        out,
        Oscillators {
            fixed: fixed_out,
            moving,
            occupants,
        },
    ))
}

/// Nothing attached: each mode by its own oscillator, as [`crate::solve::frameworks`] does.
fn alone(system: &System, forces: Vec<Option<Vec<f64>>>, grid: &TimeGrid) -> Vec<ModalResponse> {
    let mut cache = StepCache::default();
    let mut forces = forces;
    (0..system.m())
        .map(|k| {
            let force = forces[system.included[k]]
                .take()
                .expect("a force for every mode the framework sees");
            let mut response =
                sdof::integrate_all(system.oscillator(k), grid, vec![force], &mut cache);
            response.pop().expect("one response per force")
        })
        .collect()
}

/// The forces of the modes `system` includes, in its order, from those per scenario mode.
fn included_forces(
    system: &System,
    mut forces: Vec<Option<Vec<f64>>>,
    grid: &TimeGrid,
) -> Vec<Vec<f64>> {
    (system.included.iter())
        .map(|&j| {
            let f = forces[j]
                .take()
                .expect("a force for every mode the framework sees");
            assert_eq!(f.len(), grid.len(), "one force value per node");
            f
        })
        .collect()
}

type Run = (
    Vec<ModalResponse>,
    Vec<FixedResponse>,
    Vec<MovingPeaks>,
    Vec<Occupant>,
);

/// The state of an integration with oscillators, its states being `X`s.
struct Stepper<'a, X> {
    system: &'a System<'a>,
    moving: &'a [&'a Moving],
    /// The modal forces per included mode, per unit modal mass, node after node (m values
    /// per node).
    forces: Vec<f64>,
    grid: &'a TimeGrid,
    /// E, the rows of A for the modal accelerations.
    accel: DMatrix<f64>,
    /// Kernels per distinct step length (as bits).
    kernels: Vec<(u64, Kernel<X>)>,
    bodies: Bodies<'a>,
    cancel: Option<&'a AtomicBool>,
}

impl<'a, X: Vector> Stepper<'a, X> {
    fn new(
        system: &'a System<'a>,
        moving: &'a [&'a Moving],
        forces: Vec<Option<Vec<f64>>>,
        grid: &'a TimeGrid,
        cancel: Option<&'a AtomicBool>,
    ) -> Self {
        let forces = included_forces(system, forces, grid);
        let forces = (0..grid.len())
            .flat_map(|n| forces.iter().map(move |f| f[n]))
            .collect();
        Stepper {
            system,
            moving,
            forces,
            grid,
            accel: system.accelerations(),
            kernels: Vec::new(),
            bodies: Bodies::new(system, moving),
            cancel,
        }
    }

    /// The integration, or `None` once `cancel` is set.
    fn run(mut self, advance: impl Fn(&Kernel<X>, &mut X, Histories, &[f64])) -> Option<Run> {
        let system = self.system;
        let (m, s) = (system.m(), system.size());
        let times = &self.grid.times;
        let nodes = times.len();
        // The state and the modal accelerations at every node, node after node: everything
        // recorded follows from them.
        let (mut states, mut accelerations) = (vec![0.0; nodes * s], vec![0.0; nodes * m]);
        let forces = &self.forces;
        let at = |n: usize| &forces[n * m..(n + 1) * m];
        let mut x = X::zeros(s);
        // The forces just after the current node and at the end of the step, and the
        // accelerations just after the current node.
        let mut g: Vec<f64> = at(0).to_vec();
        let mut g1 = vec![0.0; m];
        let mut qdd = vec![0.0; m];
        let with_bodies = !self.moving.is_empty();
        for run in &self.grid.runs {
            let accel = &self.accel;
            let k = cached(&mut self.kernels, run.h, |h| {
                Kernel::new(&system.transition(h), accel)
            });
            let kernel = &self.kernels[k].1;
            self.bodies.prepare(run.h);
            if run.first == 0 {
                kernel.accelerations(&x, &g, &mut qdd);
                accelerations[..m].copy_from_slice(&qdd);
                self.bodies.join(0, times, &qdd);
            }
            if !with_bodies {
                let (first, last) = (run.first, run.first + run.steps);
                let histories = (
                    &mut states[(first + 1) * s..(last + 1) * s],
                    &mut accelerations[(first + 1) * m..(last + 1) * m],
                );
                advance(
                    kernel,
                    &mut x,
                    histories,
                    &forces[first * m..(last + 1) * m],
                );
                continue;
            }
            for n in run.first..run.first + run.steps {
                if self.cancel.is_some_and(|c| c.load(Ordering::Relaxed)) {
                    return None;
                }
                let mut next = kernel.base(&x, &g);
                g1.copy_from_slice(at(n + 1));
                if !self.bodies.is_empty() {
                    (self.bodies).step((times[n + 1], run.h), kernel, &next, &mut g1);
                }
                kernel.finish(&g1, &mut next);
                kernel.accelerations(&next, &g1, &mut qdd);
                states[(n + 1) * s..(n + 2) * s].copy_from_slice(next.slice());
                accelerations[(n + 1) * m..(n + 2) * m].copy_from_slice(&qdd);
                x = next;
                g.copy_from_slice(&g1);
                if self.bodies.leave(n + 1, times, &mut g) {
                    kernel.accelerations(&x, &g, &mut qdd);
                    self.bodies.refresh(&qdd);
                }
                self.bodies.join(n + 1, times, &qdd);
            }
        }
        let occupants = self.bodies.occupants(times);
        // One history per state component and per mode.
        let histories = |flat: &[f64], count: usize| -> Vec<Vec<f64>> {
            let mut out = vec![vec![0.0; nodes]; count];
            for (n, values) in flat.chunks_exact(count).enumerate() {
                for (history, &value) in out.iter_mut().zip(values) {
                    history[n] = value;
                }
            }
            out
        };
        let (states, accelerations) = (histories(&states, s), histories(&accelerations, m));
        let (modal, fixed) = record(system, states, accelerations, times);
        Some((modal, fixed, self.bodies.into_peaks(), occupants))
    }
}

/// The state and acceleration histories of a run's nodes after its first, node after node.
type Histories<'h> = (&'h mut [f64], &'h mut [f64]);

/// [`Kernel::advance`] for states of any size.
fn advance_any(
    kernel: &Kernel<Vec<f64>>,
    x: &mut Vec<f64>,
    (states, accelerations): Histories,
    forces: &[f64],
) {
    let (m, s) = (kernel.modes(), x.len());
    let nodes = (states.chunks_exact_mut(s))
        .zip(accelerations.chunks_exact_mut(m))
        // (With no modes, m = 0, there are no forces and the state stays at rest.)
        .zip(forces.windows(2 * m.max(1)).step_by(m.max(1)));
    for ((state, acceleration), pair) in nodes {
        let (now, then) = pair.split_at(m);
        let mut next = kernel.base(x, now);
        kernel.finish(then, &mut next);
        kernel.accelerations(&next, then, acceleration);
        state.copy_from_slice(&next);
        *x = next;
    }
}

/// The index of the entry for `h` in a cache of per-step-length values, made by `make` if
/// missing. A grid has few step lengths, so a linear scan beats hashing.
pub(super) fn cached<T>(cache: &mut Vec<(u64, T)>, h: f64, make: impl FnOnce(f64) -> T) -> usize {
    let key = h.to_bits();
    cache
        .iter()
        .position(|(k, _)| *k == key)
        .unwrap_or_else(|| {
            cache.push((key, make(h)));
            cache.len() - 1
        })
}

/// The modal responses and the fixed oscillators' from the histories of the state components
/// and of the modal accelerations, by passes over them.
fn record(
    system: &System,
    mut x: Vec<Vec<f64>>,
    accelerations: Vec<Vec<f64>>,
    times: &[f64],
) -> (Vec<ModalResponse>, Vec<FixedResponse>) {
    let (m, dofs) = (system.m(), system.dofs());
    let fixed = (system.fixed.iter().enumerate())
        .map(|(i, fixed)| {
            let (osc, psi) = (&fixed.oscillator, &fixed.shape);
            let (k, c) = (osc.stiffness(), osc.dashpot());
            // The state holds the stroke r and its rate ṙ; the force is F = k r + c ṙ.
            let r = std::mem::take(&mut x[m + i]);
            let rd = std::mem::take(&mut x[dofs + m + i]);
            let f: Vec<f64> = r.iter().zip(&rd).map(|(r, rd)| k * r + c * rd).collect();
            // Ḟ = k ṙ + c r̈ with r̈ = z̈ − ü and z̈ = −F/m, near the peaks only.
            let force_rate = |n: usize| {
                let udd: f64 = psi.iter().zip(&accelerations).map(|(p, a)| p * a[n]).sum();
                k * rd[n] - c * (f[n] / osc.mass + udd)
            };
            FixedResponse {
                peak_stroke: metrics::peak(times, &r, |n| rd[n], |n| rd[n + 1]),
                peak_force: metrics::peak(times, &f, force_rate, |n| force_rate(n + 1)),
                stroke: r,
                force: f,
            }
        })
        .collect();
    let modal = (accelerations.into_iter().enumerate())
        .map(|(k, a)| ModalResponse {
            osc: system.oscillator(k),
            q: std::mem::take(&mut x[k]),
            v: std::mem::take(&mut x[dofs + k]),
            a,
        })
        .collect();
    (modal, fixed)
}
