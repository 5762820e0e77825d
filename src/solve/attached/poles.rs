//! A system with fixed oscillators only, integrated in the coordinates of its poles: each
//! complex-conjugate pair of eigenvalues of A' is a modal oscillator of its own, integrated by
//! [`crate::solve::sdof`] exactly as a mode without oscillators, and the state is a fixed
//! linear combination of those oscillators' responses.
//!
//! With A' = V Λ V⁻¹ (right eigenvectors v_k, left l_k, l_k v_k = 1), the coordinate
//! η_k = l_k x' of the pole λ_k = −σ_k + iω_d,k obeys η̇_k = λ_k η_k + u_k(t), with
//! u_k = Σ_j c_kj g_j and c_kj = l_k B'_j, and for a real state x' = Σ_k 2 Re(v_k η_k), one
//! pole per pair. An oscillator q̈ + 2σ q̇ + |λ|² q = f(t) from rest gives exactly such a
//! coordinate: ζ = q̇ − λ̄ q obeys ζ̇ = λ ζ + f (as λ + λ̄ = −2σ and λ λ̄ = |λ|²). So
//! η_k = Σ_ℓ w_ℓ ζ_ℓ over the pole's lanes ℓ, each an oscillator of frequency |λ_k| and
//! damping σ_k / |λ_k| driven by a real force f_ℓ with Σ_ℓ w_ℓ f_ℓ = u_k: with one mode,
//! one lane (f = g₁, w = c_k1); with several, two (f = Re u_k with w = 1, f = Im u_k with
//! w = i). Every component of the state is then x'_i = Σ_ℓ (P_iℓ q_ℓ + Q_iℓ q̇_ℓ) with
//! Q_iℓ = 2 Re(v_k,i w_ℓ), P_iℓ = −2 Re(v_k,i w_ℓ λ̄_k), and its rate
//! ẋ'_i = Σ_ℓ (P_iℓ q̇_ℓ + Q_iℓ q̈_ℓ) (the modal accelerations). Each lane being exact for
//! forces linear between nodes, so is the whole, as the transition of [`super::system`]: the
//! two differ by rounding, amplified by the poles' condition numbers.
//!
//! A step then costs one oscillator step per lane — (m + f) oscillators where the modes alone
//! take m, with one mode — instead of a dense product with the 2(m + f)-square transition, and
//! no matrix exponential is needed. Systems where this does not hold well (a real eigenvalue,
//! an overdamped pole, nearly coinciding poles whose eigenvectors are ill-conditioned) are left
//! to the transition ([`Poles::new`] gives `None`).

use nalgebra::Complex;

use super::System;
use super::system::null_vector;
use crate::solve::grid::TimeGrid;
use crate::solve::sdof::{self, Oscillator, StepCache};

/// Largest condition number 1 / |l_k v_k| (unit eigenvectors) of a pole: rounding in the
/// state grows by it, so 1e4 keeps the results within about 1e-12 of the transition's.
pub const CONDITION_LIMIT: f64 = 1e4;

/// Largest damping ratio of a pole: the oscillator's exact step divides by its damped
/// frequency (Sylvester's formula, [`sdof::Step::new`]), which vanishes at critical damping.
pub const DAMPING_LIMIT: f64 = 0.9;

/// Nodes per block when the state is formed from the lanes.
const BLOCK: usize = 512;

/// The lanes of a system's poles and how its state follows from them.
#[derive(Debug, Clone)]
pub struct Poles {
    lanes: Vec<Lane>,
    /// P and Q, one row per state component, one column per lane (row-major).
    p: Vec<f64>,
    q: Vec<f64>,
}

/// One oscillator of a pole, and the weights of the included modes' forces that drive it.
#[derive(Debug, Clone)]
struct Lane {
    osc: Oscillator,
    drive: Vec<f64>,
}

/// The state components x' (q, r, q̇, ṙ) and the modal accelerations q̈ at every node.
pub struct Histories {
    pub states: Vec<Vec<f64>>,
    pub accelerations: Vec<Vec<f64>>,
}

impl Poles {
    /// The poles of `system` (in its relative coordinates), or `None` when a pole is real,
    /// damped beyond [`DAMPING_LIMIT`] or conditioned worse than [`CONDITION_LIMIT`], or the
    /// system has no mode.
    pub fn new(system: &System) -> Option<Poles> {
        let (a, b) = system.relative();
        let (m, size) = (system.m(), system.size());
        if m == 0 {
            return None;
        }
        let eigenvalues = a.complex_eigenvalues();
        let upper: Vec<Complex<f64>> = eigenvalues.iter().filter(|l| l.im > 0.0).copied().collect();
        if 2 * upper.len() != size {
            return None;
        }
        let b = b.map(|x| Complex::new(x, 0.0));
        let complex = a.map(|x| Complex::new(x, 0.0));
        let (mut lanes, mut weights) = (Vec::new(), Vec::new());
        let mut columns: Vec<(Complex<f64>, Vec<Complex<f64>>)> = Vec::new();
        for &estimate in &upper {
            let v = null_vector(&a, estimate);
            let l = null_vector(&a.transpose(), estimate);
            let scale = l.dot(&v);
            if scale.norm() * CONDITION_LIMIT < 1.0 {
                return None;
            }
            // The Rayleigh quotient l A v / l v: the eigenvalue to second order in the vectors.
            let lambda = l.dot(&(&complex * &v)) / scale;
            let magnitude = lambda.norm();
            let osc = Oscillator {
                omega: magnitude,
                damping: -lambda.re / magnitude,
            };
            if !osc.damping.is_finite() || osc.damping >= DAMPING_LIMIT {
                return None;
            }
            let v: Vec<Complex<f64>> = v.iter().map(|x| x / scale).collect();
            let c: Vec<Complex<f64>> = (0..m).map(|j| l.dot(&b.column(j))).collect();
            if m == 1 {
                lanes.push(Lane {
                    osc,
                    drive: vec![1.0],
                });
                weights.push(c[0]);
            } else {
                lanes.push(Lane {
                    osc,
                    drive: c.iter().map(|c| c.re).collect(),
                });
                lanes.push(Lane {
                    osc,
                    drive: c.iter().map(|c| c.im).collect(),
                });
                weights.extend([Complex::new(1.0, 0.0), Complex::new(0.0, 1.0)]);
            }
            columns.push((lambda, v));
        }
        // Lane ℓ's pole: one lane per pole with one mode, two with several.
        let per_pole = lanes.len() / columns.len();
        let count = lanes.len();
        let (mut p, mut q) = (vec![0.0; size * count], vec![0.0; size * count]);
        for (lane, &w) in weights.iter().enumerate() {
            let (lambda, v) = &columns[lane / per_pole];
            for i in 0..size {
                let vw = v[i] * w;
                q[i * count + lane] = 2.0 * vw.re;
                p[i * count + lane] = -2.0 * (vw * lambda.conj()).re;
            }
        }
        Some(Poles { lanes, p, q })
    }

    /// The state and the modal accelerations on `grid` from rest under `forces` (per included
    /// mode, per unit modal mass, one value per node).
    pub fn integrate(&self, system: &System, forces: &[Vec<f64>], grid: &TimeGrid) -> Histories {
        let nodes = grid.len();
        let drive = |lane: &Lane| -> Vec<f64> {
            match forces {
                [only] => only.iter().map(|f| lane.drive[0] * f).collect(),
                _ => (0..nodes)
                    .map(|n| (lane.drive.iter().zip(forces)).map(|(w, f)| w * f[n]).sum())
                    .collect(),
            }
        };
        let lanes = (self.lanes.iter())
            .map(|lane| (lane.osc, drive(lane)))
            .collect();
        let responses = sdof::integrate_each(lanes, grid, &mut StepCache::default());
        let count = self.lanes.len();
        // Row `row` of P and Q applied to (x_ℓ, y_ℓ) of each lane: (q, q̇) for the state,
        // (q̇, q̈) for its rate; block by block, so that the lanes' block stays in cache while
        // every row is formed from it.
        let (size, dofs) = (system.size(), system.dofs());
        let rows: Vec<(usize, bool)> = ((0..size).map(|i| (i, false)))
            .chain((0..system.m()).map(|j| (dofs + j, true)))
            .collect();
        let mut out: Vec<Vec<f64>> = rows.iter().map(|_| Vec::with_capacity(nodes)).collect();
        for start in (0..nodes).step_by(BLOCK) {
            let block = start..(start + BLOCK).min(nodes);
            for (out, &(row, rate)) in out.iter_mut().zip(&rows) {
                let of = |lane: usize| {
                    let r = &responses[lane];
                    let (x, y) = if rate { (&r.v, &r.a) } else { (&r.q, &r.v) };
                    let (x, y) = (&x[block.clone()], &y[block.clone()]);
                    (self.p[row * count + lane], self.q[row * count + lane], x, y)
                };
                let (p, q, x, y) = of(0);
                out.extend(x.iter().zip(y).map(|(x, y)| p * x + q * y));
                let out = &mut out[block.clone()];
                for lane in 1..count {
                    let (p, q, x, y) = of(lane);
                    for ((o, x), y) in out.iter_mut().zip(x).zip(y) {
                        *o += p * x + q * y;
                    }
                }
            }
        }
        let accelerations = out.split_off(size);
        let states = out;
        Histories {
            states,
            accelerations,
        }
    }
}
