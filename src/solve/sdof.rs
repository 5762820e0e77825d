//! One mode as a single-degree-of-freedom oscillator, Eq. (3) / Eq. (12):
//! q̈ + 2ξω q̇ + ω² q = f(t), with f the modal force per unit modal mass.
//!
//! The oscillator is integrated from rest with the exact discrete-time solution for a force
//! that is linear within each step (state-transition form): with x = (q, q̇),
//!
//! x_{n+1} = Φ(h) x_n + Γ₀(h) f_n + Γ₁(h) f_{n+1},
//! Φ = e^{Ah}, Γ₁ = h φ₂(Ah) b, Γ₀ = h (φ₁(Ah) − φ₂(Ah)) b,
//!
//! where A = [[0, 1], [−ω², −2ξω]], b = (0, 1), φ₁(z) = (e^z − 1)/z and
//! φ₂(z) = (e^z − 1 − z)/z². There is no period error and no stability limit; the only
//! approximation is the linear interpolation of the force between nodes, whose error on a
//! response at frequency ω is about (ωh)²/12 (see [`crate::solve::frameworks`]).

use nalgebra::{Complex, Matrix2, Vector2};
use serde::Serialize;

use crate::solve::grid::TimeGrid;

/// A modal oscillator: natural circular frequency ω (rad/s) and damping ratio ξ (0 < ξ < 1).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Oscillator {
    pub omega: f64,
    pub damping: f64,
}

impl Oscillator {
    /// σ = ξω, the decay rate, 1/s.
    fn decay(self) -> f64 {
        self.damping * self.omega
    }

    /// Damped circular frequency ω_d = ω √(1 − ξ²), rad/s.
    fn damped(self) -> f64 {
        self.omega * (1.0 - self.damping * self.damping).sqrt()
    }

    /// The acceleration q̈ = f − 2ξω q̇ − ω² q from the equation of motion.
    pub fn acceleration(self, force: f64, q: f64, v: f64) -> f64 {
        Accel::of(self).at(force, q, v)
    }

    /// The jerk d q̈/dt = ḟ − 2ξω q̈ − ω² q̇, given the force slope `slope` on that side.
    pub fn jerk(self, slope: f64, a: f64, v: f64) -> f64 {
        slope - 2.0 * self.decay() * a - self.omega * self.omega * v
    }
}

/// The exact transition of one step of length h for a force linear within it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Step {
    phi: Matrix2<f64>,
    g0: Vector2<f64>,
    g1: Vector2<f64>,
}

impl Step {
    /// The coefficients Φ(h), Γ₀(h), Γ₁(h) for `osc` and step `h` > 0.
    ///
    /// A's eigenvalues are λ = −σ ± iω_d, so any analytic function of Ah follows from its
    /// value at z = λh (Sylvester's formula for conjugate eigenvalues):
    /// F(Ah) = (Im F(z) / Im z) Ah + (Re F(z) − Im F(z) Re z / Im z) I.
    pub fn new(osc: Oscillator, h: f64) -> Step {
        let (sigma, omega) = (osc.decay(), osc.omega);
        let z = Complex::new(-sigma * h, osc.damped() * h);
        let ah = Matrix2::new(0.0, h, -omega * omega * h, -2.0 * sigma * h);
        let of = |value: Complex<f64>| {
            let ratio = value.im / z.im;
            ah * ratio + Matrix2::identity() * (value.re - ratio * z.re)
        };
        let (phi1, phi2) = phi_functions(z);
        let b = Vector2::new(0.0, 1.0);
        let g1 = of(phi2) * b * h;
        Step {
            phi: of(z.exp()),
            g0: of(phi1) * b * h - g1,
            g1,
        }
    }

    /// The state transition Φ(h) = e^{Ah} of the free oscillator: the exact step of any
    /// force whose particular solution is known in closed form (see `solve::code::harmonic`).
    pub fn transition(&self) -> Matrix2<f64> {
        self.phi
    }
}

/// φ₁(z) = (e^z − 1)/z and φ₂(z) = (e^z − 1 − z)/z², by their Taylor series near 0, where the
/// closed forms cancel catastrophically.
pub(crate) fn phi_functions(z: Complex<f64>) -> (Complex<f64>, Complex<f64>) {
    if z.norm() < 0.5 {
        // φ₁ = Σ z^k/(k+1)!, φ₂ = Σ z^k/(k+2)!; 0.5^18/19! < 1e-21.
        let (mut phi1, mut phi2) = (Complex::new(0.0, 0.0), Complex::new(0.0, 0.0));
        let mut term = Complex::new(1.0, 0.0); // z^k / (k+1)!
        for k in 0..18 {
            phi1 += term;
            let next = term / (k + 2) as f64;
            phi2 += next;
            term = next * z;
        }
        (phi1, phi2)
    } else {
        let e = z.exp();
        ((e - 1.0) / z, (e - 1.0 - z) / (z * z))
    }
}

/// Coefficients per oscillator and distinct step length. A grid has few step lengths (a single
/// walker's has four or five) and a job few oscillators, so a linear scan beats hashing.
#[derive(Debug, Default)]
pub struct StepCache {
    entries: Vec<([u64; 3], Step)>,
}

impl StepCache {
    /// The step for `osc` and `h`.
    pub fn get(&mut self, osc: Oscillator, h: f64) -> Step {
        let key = [h.to_bits(), osc.omega.to_bits(), osc.damping.to_bits()];
        if let Some((_, step)) = self.entries.iter().find(|(k, _)| *k == key) {
            return *step;
        }
        let step = Step::new(osc, h);
        self.entries.push((key, step));
        step
    }

    pub fn clear(&mut self) {
        self.entries.clear();
    }
}

/// One mode's response history on a grid, from rest.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModalResponse {
    pub osc: Oscillator,
    /// Modal coordinate q(t_n).
    pub q: Vec<f64>,
    /// Modal velocity q̇(t_n).
    pub v: Vec<f64>,
    /// Modal acceleration q̈(t_n).
    pub a: Vec<f64>,
}

impl ModalResponse {
    /// The force per unit modal mass at node n, from the equation of motion:
    /// f = q̈ + 2ξω q̇ + ω² q.
    fn force(&self, n: usize) -> f64 {
        self.a[n] + 2.0 * self.osc.decay() * self.v[n] + self.osc.omega * self.osc.omega * self.q[n]
    }

    /// Slope of the (piecewise linear) force over step n, from node n to n + 1.
    pub fn force_slope(&self, times: &[f64], n: usize) -> f64 {
        (self.force(n + 1) - self.force(n)) / (times[n + 1] - times[n])
    }

    /// The jerk at the start of step n (just after node n).
    pub fn jerk_after(&self, times: &[f64], n: usize) -> f64 {
        let slope = self.force_slope(times, n);
        self.osc.jerk(slope, self.a[n], self.v[n])
    }

    /// The jerk at the end of step n (just before node n + 1).
    pub fn jerk_before(&self, times: &[f64], n: usize) -> f64 {
        let slope = self.force_slope(times, n);
        self.osc.jerk(slope, self.a[n + 1], self.v[n + 1])
    }

    /// Whether the response stayed finite (a guard against absurd inputs): a NaN or an
    /// infinity anywhere in the force or the state propagates to the final state.
    pub fn is_finite(&self) -> bool {
        let last = self.q.len() - 1;
        self.q[last].is_finite() && self.v[last].is_finite() && self.a[last].is_finite()
    }
}

/// Integrates `osc` from rest under each of `forces` (e.g. a mode's bending and coupled
/// forces), two at a time: both share the step coefficients and one dependency chain.
pub fn integrate_all(
    osc: Oscillator,
    grid: &TimeGrid,
    forces: Vec<Vec<f64>>,
    cache: &mut StepCache,
) -> Vec<ModalResponse> {
    cache.clear();
    integrate_each(forces.into_iter().map(|f| (osc, f)).collect(), grid, cache)
}

/// Integrates each oscillator of `lanes` from rest under its force, two at a time in one
/// dependency chain (see [`integrate_all`]; the oscillators need not be the same).
///
/// Within a run of equal steps the recurrence is carried on the shifted state
/// y_n = x_n − Γ₁ f_n, for which y_{n+1} = Φ y_n + (ΦΓ₁ + Γ₀) f_n, two steps at a time
/// (y_{n+2} = Φ² y_n + …): the same exact solution with half the dependency chain per step.
pub fn integrate_each(
    lanes: Vec<(Oscillator, Vec<f64>)>,
    grid: &TimeGrid,
    cache: &mut StepCache,
) -> Vec<ModalResponse> {
    let n = grid.len();
    let mut out = Vec::with_capacity(lanes.len());
    let mut lanes = lanes.into_iter();
    loop {
        match (lanes.next(), lanes.next()) {
            (Some((o0, f0)), Some((o1, f1))) => {
                out.extend(integrate_lanes([o0, o1], grid, [f0, f1], cache))
            }
            (Some((o0, f0)), None) => out.extend(integrate_lanes([o0], grid, [f0], cache)),
            _ => break,
        }
    }
    debug_assert!(out.iter().all(|r| r.q.len() == n));
    out
}

/// [`integrate_each`] for `L` oscillators at once; each force array becomes its
/// acceleration, q̈ = f − 2ξω q̇ − ω² q, node by node as the recurrence reaches it (one pass
/// over the grid).
fn integrate_lanes<const L: usize>(
    osc: [Oscillator; L],
    grid: &TimeGrid,
    mut forces: [Vec<f64>; L],
    cache: &mut StepCache,
) -> [ModalResponse; L] {
    let n = grid.len();
    for f in &forces {
        assert_eq!(f.len(), n, "one force value per node");
    }
    let accel = osc.map(Accel::of);
    // A mode's bending and coupled forces drive the same oscillator.
    let shared = osc.iter().all(|&o| o == osc[0]);
    // From rest: q = q̇ = 0 at the first node; each run fills in its other nodes.
    let mut q: [Vec<f64>; L] = std::array::from_fn(|_| vec![0.0; n]);
    let mut v: [Vec<f64>; L] = std::array::from_fn(|_| vec![0.0; n]);
    let mut x = [[0.0; 2]; L];
    // The force at the first node of the next run (its array slot holds q̈ once reached).
    let mut f0: [f64; L] = std::array::from_fn(|l| forces[l][0]);
    for ((f, &f0), accel) in forces.iter_mut().zip(&f0).zip(accel) {
        f[0] = accel.at(f0, 0.0, 0.0);
    }
    for run in &grid.runs {
        let kernel = Kernel::new(osc.map(|osc| cache.get(osc, run.h)), accel);
        let nodes = run.first..run.first + run.steps + 1;
        let lanes = Lanes {
            f: forces.each_mut().map(|f| &mut f[nodes.clone()]),
            q: q.each_mut().map(|q| &mut q[nodes.clone()]),
            v: v.each_mut().map(|v| &mut v[nodes.clone()]),
        };
        (x, f0) = if shared {
            kernel.run::<true>(x, f0, lanes)
        } else {
            kernel.run::<false>(x, f0, lanes)
        };
    }
    let mut lanes = q.into_iter().zip(v).zip(forces).zip(osc);
    std::array::from_fn(|_| {
        let (((q, v), a), osc) = lanes.next().expect("L lanes");
        ModalResponse { osc, q, v, a }
    })
}

/// [`Oscillator::acceleration`] with its two coefficients computed once, to the same bits.
#[derive(Debug, Clone, Copy)]
struct Accel {
    /// 2ξω.
    c: f64,
    /// ω².
    k: f64,
}

impl Accel {
    fn of(osc: Oscillator) -> Accel {
        Accel {
            c: 2.0 * osc.decay(),
            k: osc.omega * osc.omega,
        }
    }

    fn at(self, force: f64, q: f64, v: f64) -> f64 {
        force - self.c * v - self.k * q
    }
}

/// One run's nodes of each lane, the first included: the forces (overwritten with the
/// accelerations from the second node on), and q and q̇ to fill in.
struct Lanes<'a, const L: usize> {
    f: [&'a mut [f64]; L],
    q: [&'a mut [f64]; L],
    v: [&'a mut [f64]; L],
}

/// One run's recurrence on the shifted state y_n = x_n − Γ₁ f_n, in plain scalars, per lane:
/// y_{n+1} = Φ y_n + k f_n and y_{n+2} = Φ² y_n + Φk f_n + k f_{n+1}, k = ΦΓ₁ + Γ₀.
struct Kernel<const L: usize> {
    phi: [[f64; 4]; L],
    phi2: [[f64; 4]; L],
    k: [[f64; 2]; L],
    phik: [[f64; 2]; L],
    g1: [[f64; 2]; L],
    accel: [Accel; L],
}

impl<const L: usize> Kernel<L> {
    fn new(steps: [Step; L], accel: [Accel; L]) -> Self {
        let m = |a: Matrix2<f64>| [a[(0, 0)], a[(0, 1)], a[(1, 0)], a[(1, 1)]];
        let k = steps.map(|step| step.phi * step.g1 + step.g0);
        Kernel {
            phi: steps.map(|step| m(step.phi)),
            phi2: steps.map(|step| m(step.phi * step.phi)),
            k: k.map(|k| [k[0], k[1]]),
            phik: std::array::from_fn(|l| {
                let phik = steps[l].phi * k[l];
                [phik[0], phik[1]]
            }),
            g1: steps.map(|step| [step.g1[0], step.g1[1]]),
            accel,
        }
    }

    /// Carries the states `x` of each lane at the first node of the run, under the forces
    /// `f0` there, through its other nodes, filling in q, q̇ and q̈ (over the force), and
    /// returns the states and forces at the last node. `SHARED` says that every lane has the
    /// same oscillator: the lanes then read the first lane's coefficients, one set in registers
    /// instead of one per lane spilled to memory and reloaded every step (the same values,
    /// so the same bits).
    fn run<const SHARED: bool>(
        &self,
        x: [[f64; 2]; L],
        mut f0: [f64; L],
        lanes: Lanes<L>,
    ) -> ([[f64; 2]; L], [f64; L]) {
        let Kernel {
            phi,
            phi2,
            k,
            phik,
            g1,
            accel,
        } = self;
        let Lanes { f, q, v } = lanes;
        let nodes = f[0].len();
        for l in 0..L {
            assert!(f[l].len() == nodes && q[l].len() == nodes && v[l].len() == nodes);
        }
        let mut y: [[f64; 2]; L] = std::array::from_fn(|l| {
            let g1 = g1[l];
            [x[l][0] - g1[0] * f0[l], x[l][1] - g1[1] * f0[l]]
        });
        let steps = nodes - 1;
        let mut m = 0;
        while m + 2 <= steps {
            for l in 0..L {
                let c = if SHARED { 0 } else { l };
                let (p, r, k, phik, g1, accel) = (phi[c], phi2[c], k[c], phik[c], g1[c], accel[c]);
                let (f1, f2) = (f[l][m + 1], f[l][m + 2]);
                let [a, b] = y[l];
                let once = [
                    p[0] * a + p[1] * b + k[0] * f0[l],
                    p[2] * a + p[3] * b + k[1] * f0[l],
                ];
                let twice = [
                    r[0] * a + r[1] * b + (phik[0] * f0[l] + k[0] * f1),
                    r[2] * a + r[3] * b + (phik[1] * f0[l] + k[1] * f1),
                ];
                let (q1, q2) = (once[0] + g1[0] * f1, twice[0] + g1[0] * f2);
                let (v1, v2) = (once[1] + g1[1] * f1, twice[1] + g1[1] * f2);
                (q[l][m + 1], q[l][m + 2]) = (q1, q2);
                (v[l][m + 1], v[l][m + 2]) = (v1, v2);
                (f[l][m + 1], f[l][m + 2]) = (accel.at(f1, q1, v1), accel.at(f2, q2, v2));
                y[l] = twice;
                f0[l] = f2;
            }
            m += 2;
        }
        if m < steps {
            for l in 0..L {
                let c = if SHARED { 0 } else { l };
                let (p, k, g1) = (phi[c], k[c], g1[c]);
                let f1 = f[l][m + 1];
                let [a, b] = y[l];
                let q1 = p[0] * a + p[1] * b + k[0] * f0[l] + g1[0] * f1;
                let v1 = p[2] * a + p[3] * b + k[1] * f0[l] + g1[1] * f1;
                (q[l][m + 1], v[l][m + 1]) = (q1, v1);
                f[l][m + 1] = accel[c].at(f1, q1, v1);
                f0[l] = f1;
            }
        }
        (std::array::from_fn(|l| [q[l][steps], v[l][steps]]), f0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The closed-form response from rest to f(t) = F sin(Ωt): (q, q̇, q̈) at t.
    fn harmonic_from_rest(osc: Oscillator, force: f64, big_omega: f64, t: f64) -> (f64, f64, f64) {
        let (w, s, wd) = (osc.omega, osc.decay(), osc.damped());
        let (k, c) = (w * w - big_omega * big_omega, 2.0 * s * big_omega);
        let det = k * k + c * c;
        // Particular solution A_s sin Ωt + A_c cos Ωt.
        let (a_s, a_c) = (force * k / det, -force * c / det);
        let c1 = -a_c;
        let c2 = (s * c1 - big_omega * a_s) / wd;
        let (sin, cos) = (big_omega * t).sin_cos();
        let (sd, cd) = (wd * t).sin_cos();
        let e = (-s * t).exp();
        let q = a_s * sin + a_c * cos + e * (c1 * cd + c2 * sd);
        let v = big_omega * (a_s * cos - a_c * sin)
            + e * ((-s * c1 + wd * c2) * cd + (-s * c2 - wd * c1) * sd);
        (q, v, osc.acceleration(force * sin, q, v))
    }

    fn run(osc: Oscillator, grid: &TimeGrid, f: impl Fn(f64) -> f64) -> ModalResponse {
        let force = grid.times.iter().map(|&t| f(t)).collect();
        let mut out = integrate_all(osc, grid, vec![force], &mut StepCache::default());
        out.pop().expect("one response per force")
    }

    #[test]
    fn harmonic_force_from_rest_matches_the_closed_form() {
        let osc = Oscillator {
            omega: std::f64::consts::TAU * 3.38,
            damping: 0.005,
        };
        let big_omega = std::f64::consts::TAU * 3.2;
        let grid = TimeGrid::uniform(0.0, 20.0, 1e-4);
        let r = run(osc, &grid, |t| 0.01 * (big_omega * t).sin());
        let (mut q_max, mut a_max, mut q_err, mut a_err) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
        for (n, &t) in grid.times.iter().enumerate() {
            let (q, _, a) = harmonic_from_rest(osc, 0.01, big_omega, t);
            q_max = q_max.max(q.abs());
            a_max = a_max.max(a.abs());
            q_err = q_err.max((r.q[n] - q).abs());
            a_err = a_err.max((r.a[n] - a).abs());
        }
        assert!(q_err / q_max < 1e-6, "displacement error {}", q_err / q_max);
        assert!(a_err / a_max < 1e-6, "acceleration error {}", a_err / a_max);
    }

    #[test]
    fn piecewise_linear_force_is_integrated_exactly_at_any_step() {
        // A ramp then a constant: q = F/ω² (1 − …) is known in closed form only piecewise, so
        // compare a coarse step with a 64× finer one: both are exact for this force.
        let osc = Oscillator {
            omega: 12.0,
            damping: 0.02,
        };
        let f = |t: f64| if t < 1.0 { 3.0 * t } else { 3.0 };
        let coarse = TimeGrid::with_corners(0.0, 4.0, [1.0], 0.1);
        let fine = TimeGrid::with_corners(0.0, 4.0, [1.0], 0.1 / 64.0);
        let (rc, rf) = (run(osc, &coarse, f), run(osc, &fine, f));
        let last = (rc.q[coarse.len() - 1], rf.q[fine.len() - 1]);
        assert!((last.0 - last.1).abs() < 1e-11 * last.1, "{last:?}");
        // And the static limit under the constant part: q → 3/ω².
        let long = TimeGrid::with_corners(0.0, 400.0, [1.0], 0.5);
        let rl = run(osc, &long, f);
        assert!((rl.q[long.len() - 1] - 3.0 / 144.0).abs() < 1e-12);
    }

    #[test]
    fn free_vibration_decays_at_the_damped_frequency() {
        // Step response overshoot: 1 + exp(−ξπ/√(1−ξ²)) of the static value.
        let osc = Oscillator {
            omega: 20.0,
            damping: 0.05,
        };
        let grid = TimeGrid::uniform(0.0, 2.0, 1e-3);
        let r = run(osc, &grid, |_| 400.0);
        let peak = r.q.iter().copied().fold(0.0, f64::max);
        let expected = 1.0 + (-0.05 * std::f64::consts::PI / (1.0f64 - 0.0025).sqrt()).exp();
        assert!((peak - expected).abs() < 1e-4, "{peak} vs {expected}");
    }

    #[test]
    fn series_and_closed_form_phi_functions_agree_at_the_switch() {
        let z = Complex::new(-0.01, 0.49999);
        let (s1, s2) = phi_functions(z);
        let e = z.exp();
        let (c1, c2) = ((e - 1.0) / z, (e - 1.0 - z) / (z * z));
        assert!((s1 - c1).norm() < 1e-14 && (s2 - c2).norm() < 1e-13);
    }
}
