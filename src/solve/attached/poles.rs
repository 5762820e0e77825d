//! A system with fixed oscillators only, integrated in the coordinates of its poles: each
//! complex-conjugate pair of eigenvalues of A' is a scalar complex equation of its own,
//! advanced exactly for forces linear between nodes as [`crate::solve::sdof`] advances a
//! mode, and the state is a fixed linear combination of those coordinates.
//!
//! With A' = V Λ V⁻¹ (right eigenvectors v_k, left l_k, l_k v_k = 1), the coordinate
//! η_k = l_k x' of the pole λ_k = −σ_k + iω_d,k obeys η̇_k = λ_k η_k + u_k(t), with
//! u_k = Σ_j c_kj g_j and c_kj = l_k B'_j, and for a real state x' = Σ_k 2 Re(v_k η_k), one
//! pole per pair (its conjugate's coordinate is the conjugate). For u linear over a step of
//! length h it advances exactly, with z = λh (the scalar form of the oscillator's transition,
//! φ₁ and φ₂ as there), by
//!
//! η_{n+1} = e^z η_n + a₀ u_n + a₁ u_{n+1},  a₀ = h (φ₁(z) − φ₂(z)),  a₁ = h φ₂(z),
//!
//! carried, as the oscillator is, on the shifted ξ_n = η_n − a₁ u_n two steps at a time:
//! ξ_{n+1} = e^z ξ_n + κ u_n and ξ_{n+2} = e^{2z} ξ_n + e^z κ u_n + κ u_{n+1}, κ = e^z a₁ + a₀.
//! The state components are x'_i = Σ_k Re(2 v_k,i η_k), and the modal accelerations
//! q̈_j = (A' x')_{q̇_j} + g_j = Σ_k Re(2 λ_k v_k,q̇_j η_k) + g_j (A' v_k = λ_k v_k, and B'
//! puts g_j on q̈_j). Each coordinate being exact for forces linear between nodes, so is the
//! whole, as the transition of [`super::system`]: the two differ by rounding, amplified by
//! the poles' condition numbers.
//!
//! A step then costs one complex multiply-add per pole — (m + f) poles where the modes alone
//! are m oscillators — and each recorded row a combination of the poles' coordinates, instead
//! of a dense product with the 2(m + f)-square transition, and no matrix exponential is
//! needed. Systems where this does not hold well (a real eigenvalue, nearly coinciding poles
//! whose eigenvectors are ill-conditioned) are left to the transition ([`Poles::new`] gives
//! `None`).

use nalgebra::Complex;

use super::System;
use super::integrate::cached;
use super::system::null_vector;
use crate::solve::grid::TimeGrid;
use crate::solve::sdof::phi_functions;

/// Largest condition number 1 / |l_k v_k| (unit eigenvectors) of a pole: rounding in the
/// state grows by it, so 1e4 keeps the results within about 1e-12 of the transition's.
pub const CONDITION_LIMIT: f64 = 1e4;

type C = Complex<f64>;

/// The poles of a system and how its state follows from their coordinates.
#[derive(Debug, Clone)]
pub struct Poles {
    poles: Vec<Pole>,
}

/// One pole of the upper half-plane, with the weights that drive its coordinate and those
/// that give the recorded rows from it.
#[derive(Debug, Clone)]
struct Pole {
    lambda: C,
    /// c_j = l B'_j (with l v = 1), per included mode.
    drive: Vec<C>,
    /// 2 v_i, per state component.
    state: Vec<C>,
    /// 2 λ v_{q̇_j}, per included mode.
    rate: Vec<C>,
}

/// The state components x' (q, r, q̇, ṙ) and the modal accelerations q̈ at every node.
pub struct Histories {
    pub states: Vec<Vec<f64>>,
    pub accelerations: Vec<Vec<f64>>,
}

impl Poles {
    /// The poles of `system` (in its relative coordinates), or `None` when a pole is real or
    /// conditioned worse than [`CONDITION_LIMIT`], or the system has no mode.
    pub fn new(system: &System) -> Option<Poles> {
        let (a, b) = system.relative();
        let (m, size, dofs) = (system.m(), system.size(), system.dofs());
        if m == 0 {
            return None;
        }
        let eigenvalues = a.complex_eigenvalues();
        let upper: Vec<C> = eigenvalues.iter().filter(|l| l.im > 0.0).copied().collect();
        if 2 * upper.len() != size {
            return None;
        }
        let b = b.map(|x| C::new(x, 0.0));
        let complex = a.map(|x| C::new(x, 0.0));
        let mut poles = Vec::with_capacity(upper.len());
        for &estimate in &upper {
            let v = null_vector(&a, estimate);
            let l = null_vector(&a.transpose(), estimate);
            let scale = l.dot(&v);
            if scale.norm() * CONDITION_LIMIT < 1.0 {
                return None;
            }
            // The Rayleigh quotient l A v / l v: the eigenvalue to second order in the vectors.
            let lambda = l.dot(&(&complex * &v)) / scale;
            if !(lambda.re.is_finite() && lambda.im.is_finite()) {
                return None;
            }
            let state: Vec<C> = v.iter().map(|x| *x * 2.0 / scale).collect();
            poles.push(Pole {
                lambda,
                drive: (0..m).map(|j| l.dot(&b.column(j))).collect(),
                rate: (0..m).map(|j| lambda * state[dofs + j]).collect(),
                state,
            });
        }
        Some(Poles { poles })
    }

    /// The state and the modal accelerations on `grid` from rest under `forces` (per included
    /// mode, per unit modal mass, one value per node).
    pub fn integrate(&self, system: &System, forces: &[Vec<f64>], grid: &TimeGrid) -> Histories {
        // Each pole's steps per distinct step length, and which of them each run takes.
        let mut steps: Vec<(u64, Vec<Step>)> = Vec::new();
        let which: Vec<usize> = (grid.runs.iter())
            .map(|run| {
                cached(&mut steps, run.h, |h| {
                    self.poles.iter().map(|p| Step::new(p, h)).collect()
                })
            })
            .collect();
        // Two poles at a time, as the oscillators of [`crate::solve::sdof`].
        let mut etas: Vec<Coordinate> = Vec::with_capacity(self.poles.len());
        for first in (0..self.poles.len()).step_by(2) {
            let step = |run: usize, l: usize| &steps[which[run]].1[first + l];
            match (forces, self.poles.len() - first) {
                ([only], 1) => etas.extend(coordinates::<1, _>(&One(only), grid, step)),
                ([only], _) => etas.extend(coordinates::<2, _>(&One(only), grid, step)),
                (_, 1) => etas.extend(coordinates::<1, _>(&Many(forces), grid, step)),
                _ => etas.extend(coordinates::<2, _>(&Many(forces), grid, step)),
            }
        }
        let poles = &self.poles;
        Histories {
            states: (0..system.size())
                .map(|i| mix(&etas, |k| poles[k].state[i], None))
                .collect(),
            accelerations: (forces.iter().enumerate())
                .map(|(j, g)| mix(&etas, |k| poles[k].rate[j], Some(g)))
                .collect(),
        }
    }
}

/// A pole's exact step of one length h: e^z and e^{2z} (z = λh), and per included mode the
/// weights κ c_j, e^z κ c_j and a₁ c_j of its force at the nodes (see the module
/// documentation).
#[derive(Debug)]
struct Step {
    e: C,
    e2: C,
    k: Vec<C>,
    ek: Vec<C>,
    a1: Vec<C>,
}

impl Step {
    fn new(pole: &Pole, h: f64) -> Step {
        let z = pole.lambda * h;
        let (phi1, phi2) = phi_functions(z);
        let e = z.exp();
        let (a0, a1) = ((phi1 - phi2) * h, phi2 * h);
        let kappa = e * a1 + a0;
        let weigh = |w: C| pole.drive.iter().map(|c| w * c).collect();
        Step {
            e,
            e2: e * e,
            k: weigh(kappa),
            ek: weigh(e * kappa),
            a1: weigh(a1),
        }
    }
}

/// The modal forces at the nodes, weighed per mode by complex weights (`'s`: the steps').
trait Forces<'s> {
    /// The weights of one step, ready for [`Forces::weigh`].
    type Weights: Copy;
    fn prepare(&self, w: &'s [C]) -> Self::Weights;
    /// Σ_j w_j g_j(t_n).
    fn weigh(&self, w: Self::Weights, n: usize) -> C;
}

/// One mode's forces: the usual case, with no loop over modes.
struct One<'a>(&'a [f64]);

/// Several modes' forces.
struct Many<'a>(&'a [Vec<f64>]);

impl<'s> Forces<'s> for One<'_> {
    type Weights = C;
    fn prepare(&self, w: &'s [C]) -> C {
        w[0]
    }
    #[inline]
    fn weigh(&self, w: C, n: usize) -> C {
        w * self.0[n]
    }
}

impl<'s> Forces<'s> for Many<'_> {
    type Weights = &'s [C];
    fn prepare(&self, w: &'s [C]) -> &'s [C] {
        w
    }
    #[inline]
    fn weigh(&self, w: &'s [C], n: usize) -> C {
        w.iter().zip(self.0).map(|(w, g)| w * g[n]).sum()
    }
}

/// Nodes a coordinate's values are gathered in, on the stack, before they are appended to its
/// history (a push onto the history itself would keep its length in memory).
const CHUNK: usize = 64;

/// A pole's coordinate at every node, real and imaginary parts apart (so that the rows
/// formed from it are vectorised loops).
struct Coordinate {
    re: Vec<f64>,
    im: Vec<f64>,
}

/// The coordinates η of `L` poles at every node of `grid` from rest, in one pass (their
/// recurrences interleaved, as [`crate::solve::sdof`] interleaves two oscillators), `step(r, l)`
/// being pole l's step for run r.
fn coordinates<'s, const L: usize, F: Forces<'s>>(
    forces: &F,
    grid: &TimeGrid,
    step: impl Fn(usize, usize) -> &'s Step,
) -> [Coordinate; L] {
    let nodes = grid.len();
    let mut out: [Coordinate; L] = std::array::from_fn(|_| Coordinate {
        re: Vec::with_capacity(nodes),
        im: Vec::with_capacity(nodes),
    });
    // The chunk being filled, per pole its real and imaginary parts, and how far: flushed
    // whenever a pair of nodes would not fit, so that its length stays in a register.
    // From rest: η = 0 at the first node, already in the chunk.
    let mut chunk = [[[0.0; CHUNK]; 2]; L];
    let mut len = 1;
    let mut last = [C::new(0.0, 0.0); L];
    for (r, run) in grid.runs.iter().enumerate() {
        let steps: [&Step; L] = std::array::from_fn(|l| step(r, l));
        let e = steps.map(|s| s.e);
        let e2 = steps.map(|s| s.e2);
        let k = steps.map(|s| forces.prepare(&s.k));
        let ek = steps.map(|s| forces.prepare(&s.ek));
        let a1 = steps.map(|s| forces.prepare(&s.a1));
        let (mut n, end) = (run.first, run.first + run.steps);
        let mut xi: [C; L] = std::array::from_fn(|l| last[l] - forces.weigh(a1[l], n));
        while n + 2 <= end {
            if len + 2 > CHUNK {
                flush(&chunk, len, &mut out);
                len = 0;
            }
            for l in 0..L {
                let next = forces.weigh(k[l], n + 1);
                let once = e[l] * xi[l] + forces.weigh(k[l], n) + forces.weigh(a1[l], n + 1);
                xi[l] = e2[l] * xi[l] + (forces.weigh(ek[l], n) + next);
                last[l] = xi[l] + forces.weigh(a1[l], n + 2);
                let [re, im] = &mut chunk[l];
                (re[len], im[len]) = (once.re, once.im);
                (re[len + 1], im[len + 1]) = (last[l].re, last[l].im);
            }
            len += 2;
            n += 2;
        }
        if n < end {
            if len + 1 > CHUNK {
                flush(&chunk, len, &mut out);
                len = 0;
            }
            for l in 0..L {
                last[l] = e[l] * xi[l] + forces.weigh(k[l], n) + forces.weigh(a1[l], n + 1);
                (chunk[l][0][len], chunk[l][1][len]) = (last[l].re, last[l].im);
            }
            len += 1;
        }
    }
    flush(&chunk, len, &mut out);
    out
}

/// Appends the first `len` nodes of `chunk` to the coordinates `out`.
fn flush<const L: usize>(chunk: &[[[f64; CHUNK]; 2]; L], len: usize, out: &mut [Coordinate; L]) {
    for (c, o) in chunk.iter().zip(out.iter_mut()) {
        o.re.extend_from_slice(&c[0][..len]);
        o.im.extend_from_slice(&c[1][..len]);
    }
}

/// Σ_k Re(w_k η_k) at every node, w_k = `weight(k)`, plus `base` where given.
fn mix(etas: &[Coordinate], weight: impl Fn(usize) -> C, base: Option<&[f64]>) -> Vec<f64> {
    let (w, eta) = (weight(0), &etas[0]);
    let first = (eta.re.iter())
        .zip(&eta.im)
        .map(|(re, im)| w.re * re - w.im * im);
    let mut out: Vec<f64> = match base {
        Some(g) => first.zip(g).map(|(x, g)| g + x).collect(),
        None => first.collect(),
    };
    for (k, eta) in etas.iter().enumerate().skip(1) {
        let w = weight(k);
        for ((o, re), im) in out.iter_mut().zip(&eta.re).zip(&eta.im) {
            *o += w.re * re - w.im * im;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use nalgebra::DVector;

    use super::*;
    use crate::solve::attached::{Fixed, Framework, Place, SpringMass};
    use crate::solve::testing::{sine_mode, uniform_deck};

    /// The state and accelerations by the exact transition of [`System::transition`], step by
    /// step: x_{n+1} = Φ x_n + Γ₀ g_n + Γ₁ g_{n+1}, q̈ = E' x + g.
    fn by_transition(system: &System, forces: &[Vec<f64>], grid: &TimeGrid) -> Histories {
        let (m, size) = (system.m(), system.size());
        let e = system.accelerations();
        let g = |n: usize| DVector::from_fn(m, |j, _| forces[j][n]);
        let mut x = DVector::zeros(size);
        let (mut states, mut accelerations) = (vec![vec![]; size], vec![vec![]; m]);
        let mut record = |x: &DVector<f64>, n: usize| {
            let a = &e * x + g(n);
            (states.iter_mut().zip(x.iter())).for_each(|(s, x)| s.push(*x));
            (accelerations.iter_mut().zip(a.iter())).for_each(|(s, a)| s.push(*a));
        };
        record(&x, 0);
        for run in &grid.runs {
            let t = system.transition(run.h);
            for n in run.first..run.first + run.steps {
                x = &t.phi * &x + &t.g0 * g(n) + &t.g1 * g(n + 1);
                record(&x, n + 1);
            }
        }
        Histories {
            states,
            accelerations,
        }
    }

    /// max |a − b| / max |b| over a history.
    fn relative_error(a: &[f64], b: &[f64]) -> f64 {
        let scale = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let diff = (a.iter().zip(b)).fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        diff / scale
    }

    #[test]
    fn the_poles_reproduce_the_exact_transition_with_one_or_several_modes_and_dampers() {
        let deck = uniform_deck(40.0, 21, 1000.0, 1500.0, (-1.8, 2.2));
        let mut second = sine_mode(&deck, 4.1, 0.01, 0.05);
        second.name = "V2".into();
        let modes = [sine_mode(&deck, 3.38, 0.005, 0.02), second];
        let damper = |station: f64, mass: f64, frequency: f64| Fixed {
            name: "d".into(),
            at: Place {
                station,
                lateral: 1.5,
            },
            oscillator: SpringMass {
                mass,
                frequency,
                damping: 0.08,
            },
        };
        let dampers = [damper(20.0, 600.0, 3.25), damper(14.0, 300.0, 3.9)];
        // Corners off the 5 ms step: runs of several lengths, odd and even step counts.
        let grid = TimeGrid::with_corners(0.0, 6.0, [0.37, 1.911, 2.0, 4.3], 0.005);
        // (modes, dampers): one pole, pairs of poles and a pair and a single; one mode's forces
        // and several.
        for (m, f) in [(1, 0), (1, 1), (1, 2), (2, 1), (2, 2)] {
            let system = System::new(Framework::Coupled, &deck, &modes[..m], &dampers[..f]);
            let poles = Poles::new(&system).expect("well-conditioned complex poles");
            let forces: Vec<Vec<f64>> = (0..m)
                .map(|j| {
                    let f = |t: f64| (0.02 + 0.01 * j as f64) * (6.3 * t + j as f64).sin();
                    grid.times
                        .iter()
                        .map(|&t| f(t) * (-0.2 * t).exp())
                        .collect()
                })
                .collect();
            let got = poles.integrate(&system, &forces, &grid);
            let want = by_transition(&system, &forces, &grid);
            let rows = (got.states.iter().zip(&want.states))
                .chain(got.accelerations.iter().zip(&want.accelerations));
            // (At most 2.5e-14 of each history's largest value here: rounding, amplified by the
            // poles' condition numbers.)
            for (row, (got, want)) in rows.enumerate() {
                let e = relative_error(got, want);
                assert!(e < 1e-12, "{m} modes, {f} dampers, row {row}: {e:e}");
            }
        }
    }
}
