//! The guides' harmonic area loads (Sétra, HIVOSS, UK NA crowd) on the structure with its
//! tuned mass dampers, in the frequency domain.
//!
//! A guide's line loads one mode j with the modal force F* cos(ωt) (code-load-models.md,
//! "Common modal model": the area load follows the sign of φ_j, F* = p ∫∫|φ_j| dA) and reads
//! the resonant steady state F*/(2ξM) of that mode alone. With dampers fixed to the deck the
//! steady state of the same load is that of the structure (every mode the framework sees) and
//! the dampers together. Per unit modal force on mode j the modal amplitudes u solve the
//! complex m × m system
//!
//! Z(ω) u = e_j,  Z = diag(M_k (ω_k² − ω² + 2iξ_k ω_k ω)) + Σ_i d_i(ω) ψ_i ψ_iᵀ,
//! d_i(ω) = −ω² m_i (k_i + iωc_i) / (k_i + iωc_i − ω² m_i),
//!
//! d_i being damper i (mass m_i, spring k_i, dashpot c_i) condensed onto its place, where the
//! modes move by ψ_ik (φ_w in the bending framework, φ_w + y φ_θ in the coupled one, as
//! [`attached::Framework::shape`]). The acceleration amplitude at a point P is
//! ω² |Σ_k φ_k(P) u_k|, the damper's stroke (z_i − ψ_iᵀu) is ω² m_i ψ_iᵀu / (k_i + iωc_i −
//! ω² m_i) and its force on the deck (k_i + iωc_i) times that. This is exact: no time step,
//! no truncation. Without dampers Z is diagonal, only mode j moves, and at ω = ω_j the
//! amplitude is exactly F*/(2ξ_j M_j) |φ_j(P)|, the guide's formula.
//!
//! **The load stays the guide's**: only mode j is loaded (the guides treat each mode
//! separately and do not superpose modes, code-load-models.md), with the coefficients ψ, N_eq,
//! n′, k, γ, λ of the line. The other modes respond only through the dampers, so the
//! difference with the bare structure is the dampers' alone.
//!
//! **Mass hypotheses.** The loaded deck adds the pedestrians' ΔM_k = ρ_p ∫∫φ_k² dA to every
//! mode the framework sees, each with its own Rayleigh frequency f_k √(M_k/(M_k + ΔM_k)),
//! exactly as the guide does for mode j (§1.4 of Sétra; HIVOSS's 70 kg per pedestrian).
//!
//! **The forcing frequency.** The guides place the load at the mode's natural frequency,
//! where the bare structure resonates. A damper splits that resonance into two peaks, and the
//! frequency of the bare mode becomes a trough, so the guide's frequency is no longer the
//! worst. The load is taken at the worst frequency of the band in which the guide's
//! coefficient of that load case is positive (the pacing band the guide loads at all):
//! Sétra Fig. 2.3 (1.0–2.6 Hz, cases 1, 2) or Fig. 2.4 (2.6–5.0 Hz, case 3), the piece of
//! HIVOSS's ψ that holds the mode (1.25–2.30 or 2.50–4.60 Hz), UK NA Fig. NA.8's k(f) > 0
//! around the mode. The load amplitude stays the line's (ψ or k read at the mode's
//! frequency, as the guide reads it), so that with no damper the only difference from the
//! guide is the search itself: the bare peak of ω²|H| is 1/√(1 − ξ²) times the guide's
//! 1/(2ξ) (1.25·10⁻⁵ at ξ = 0.5 %). Each point (and each damper's stroke and force) takes its
//! own worst frequency; the report says which.
//!
//! **The search.** The peaks of |H| lie near the system's poles λ (the eigenvalues of its
//! first-order matrix, modes and dampers together). Around each pole in the band the
//! response is sampled at Im λ + t |Re λ|, t ∈ {0, ±½, ±1, ±2, ±4}, with the band's ends and
//! the guide's frequency; every sampled local maximum within half the largest is refined by
//! golden-section search to 10⁻¹⁰ of the frequency (a relative error of the peak below
//! 10⁻¹³ for a half-power width above 10⁻³ of it).

use nalgebra::Complex;

use super::{Context, Framework};
use crate::solve::attached::{self, Fixed};

type C = Complex<f64>;

/// One mode of the structure in a framework and mass hypothesis.
#[derive(Debug, Clone, Copy, PartialEq)]
struct ModalDof {
    /// M_k (+ ΔM_k), kg.
    mass: f64,
    /// ω_k of the hypothesis, rad/s.
    omega: f64,
    damping: f64,
}

/// A damper: its mass, spring and dashpot and its place's shape per included mode.
#[derive(Debug, Clone, PartialEq)]
struct Damper {
    mass: f64,
    stiffness: f64,
    dashpot: f64,
    shape: Vec<f64>,
}

/// What the search maximises: a point's acceleration, or a damper's stroke or force.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Output {
    /// The shape of the point per scenario mode (φ_w or φ_w + e φ_θ at its section).
    Point(Vec<f64>),
    /// Damper `i`'s stroke.
    Stroke(usize),
    /// Damper `i`'s force on the deck.
    Force(usize),
}

/// The largest amplitude of an output over the band, per unit modal force, and where.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Peak {
    pub value: f64,
    pub frequency_hz: f64,
}

/// The structure of one framework and mass hypothesis with the dampers.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Structure {
    /// Indices into the scenario's modes of the modes the framework sees.
    included: Vec<usize>,
    modes: Vec<ModalDof>,
    dampers: Vec<Damper>,
    /// (Im λ, |Re λ|) of each pole with Im λ > 0, rad/s.
    poles: Vec<(f64, f64)>,
}

/// Sample offsets around a pole, in half-power half-widths |Re λ|.
const AROUND_POLE: [f64; 9] = [-4.0, -2.0, -1.0, -0.5, 0.0, 0.5, 1.0, 2.0, 4.0];

/// Golden-section tolerance, relative to the frequency.
const TOLERANCE: f64 = 1e-10;

impl Structure {
    /// The modes of `framework` seen with `added_per_area` kg/m² of pedestrians over the
    /// walkway (0 on the empty deck), and `dampers` (those of zero mass left out).
    pub fn new(cx: &Context, framework: Framework, added_per_area: f64, dampers: &[Fixed]) -> Self {
        let scenario = cx.scenario;
        let mut included = Vec::new();
        let mut modes = Vec::new();
        for (k, mode) in scenario.modes.iter().enumerate() {
            let m = cx.field(k, framework);
            if m.modal_mass <= 0.0 {
                continue;
            }
            let added = added_per_area * m.field.square;
            let f = super::loaded_frequency(mode.frequency, m.modal_mass, added);
            included.push(k);
            modes.push(ModalDof {
                mass: m.modal_mass + added,
                omega: std::f64::consts::TAU * f,
                damping: mode.damping,
            });
        }
        let seen = match framework {
            Framework::Bending => attached::Framework::Bending,
            Framework::Coupled => attached::Framework::Coupled,
        };
        let dampers: Vec<Damper> = (dampers.iter())
            .filter(|d| d.oscillator.mass > 0.0)
            .map(|d| Damper {
                mass: d.oscillator.mass,
                stiffness: d.oscillator.stiffness(),
                dashpot: d.oscillator.dashpot(),
                shape: (included.iter())
                    .map(|&k| seen.shape(&scenario.deck, &scenario.modes[k], d.at))
                    .collect(),
            })
            .collect();
        let mut structure = Structure {
            included,
            modes,
            dampers,
            poles: Vec::new(),
        };
        structure.poles = structure.poles();
        structure
    }

    /// The poles of the first-order system [[0, I], [−M⁻¹K, −M⁻¹C]] with Im λ > 0.
    fn poles(&self) -> Vec<(f64, f64)> {
        let modes: Vec<(f64, f64, f64)> = (self.modes.iter())
            .map(|dof| (dof.mass, dof.omega, dof.damping))
            .collect();
        let dampers: Vec<(f64, f64, f64, &[f64])> = (self.dampers.iter())
            .map(|d| (d.mass, d.stiffness, d.dashpot, &d.shape[..]))
            .collect();
        let a = attached::first_order(&modes, &dampers);
        (a.complex_eigenvalues().iter())
            .filter(|l| l.im > 0.0)
            .map(|l| (l.im, l.re.abs().max(1e-9 * l.im)))
            .collect()
    }

    /// The modal amplitudes u at ω per unit modal force on included mode `j`, into `u`
    /// (`scratch` holds Z).
    fn solve(&self, omega: f64, j: usize, u: &mut [C], scratch: &mut Vec<C>) {
        let m = self.modes.len();
        scratch.clear();
        scratch.resize(m * m, C::new(0.0, 0.0));
        for (k, dof) in self.modes.iter().enumerate() {
            scratch[k * m + k] = dof.mass
                * C::new(
                    dof.omega * dof.omega - omega * omega,
                    2.0 * dof.damping * dof.omega * omega,
                );
        }
        for d in &self.dampers {
            let spring = C::new(d.stiffness, omega * d.dashpot);
            let condensed = spring * (-omega * omega * d.mass) / (spring - omega * omega * d.mass);
            for k in 0..m {
                for l in 0..m {
                    scratch[k * m + l] += condensed * (d.shape[k] * d.shape[l]);
                }
            }
        }
        for (k, x) in u.iter_mut().enumerate() {
            *x = C::new(if k == j { 1.0 } else { 0.0 }, 0.0);
        }
        gauss(scratch, u);
    }

    /// The amplitude of `output` at ω given the modal amplitudes `u`.
    fn amplitude(&self, output: &Output, omega: f64, u: &[C]) -> f64 {
        let w2 = omega * omega;
        let stroke = |i: usize| {
            let d = &self.dampers[i];
            let spring = C::new(d.stiffness, omega * d.dashpot);
            let deck: C = d.shape.iter().zip(u).map(|(s, x)| x * *s).sum();
            (spring, deck * (w2 * d.mass) / (spring - w2 * d.mass))
        };
        match output {
            Output::Point(shape) => {
                let sum: C = (self.included.iter().zip(u))
                    .map(|(&k, x)| x * shape[k])
                    .sum();
                w2 * sum.norm()
            }
            Output::Stroke(i) => stroke(*i).1.norm(),
            Output::Force(i) => {
                let (spring, r) = stroke(*i);
                (spring * r).norm()
            }
        }
    }

    /// The amplitude of each output at `frequency_hz` per unit modal force on scenario mode
    /// `mode` (0 where the framework does not see the mode).
    #[cfg(test)]
    pub fn at(&self, mode: usize, frequency_hz: f64, outputs: &[Output]) -> Vec<f64> {
        let Some(j) = self.included.iter().position(|&k| k == mode) else {
            return vec![0.0; outputs.len()];
        };
        let omega = std::f64::consts::TAU * frequency_hz;
        let mut u = vec![C::new(0.0, 0.0); self.modes.len()];
        self.solve(omega, j, &mut u, &mut Vec::new());
        outputs
            .iter()
            .map(|o| self.amplitude(o, omega, &u))
            .collect()
    }

    /// Each output's largest amplitude over `band` (Hz) per unit modal force on scenario mode
    /// `mode`, and the frequency where it is; `guide_hz` (the guide's frequency) is always
    /// sampled. A mode the framework does not see gives 0 at the guide's frequency.
    pub fn peaks(
        &self,
        mode: usize,
        band: (f64, f64),
        guide_hz: f64,
        outputs: &[Output],
    ) -> Vec<Peak> {
        let none = Peak {
            value: 0.0,
            frequency_hz: guide_hz,
        };
        let Some(j) = self.included.iter().position(|&k| k == mode) else {
            return vec![none; outputs.len()];
        };
        let tau = std::f64::consts::TAU;
        let (lo, hi) = (tau * band.0.min(guide_hz), tau * band.1.max(guide_hz));
        let mut samples = vec![lo, hi, tau * guide_hz];
        for &(centre, width) in &self.poles {
            samples.extend(
                AROUND_POLE
                    .iter()
                    .map(|t| centre + t * width)
                    .filter(|w| (lo..=hi).contains(w)),
            );
        }
        samples.sort_by(f64::total_cmp);
        samples.dedup();
        let mut u = vec![C::new(0.0, 0.0); self.modes.len()];
        let mut scratch = Vec::new();
        let mut values = vec![vec![0.0; samples.len()]; outputs.len()];
        for (s, &omega) in samples.iter().enumerate() {
            self.solve(omega, j, &mut u, &mut scratch);
            for (o, output) in outputs.iter().enumerate() {
                values[o][s] = self.amplitude(output, omega, &u);
            }
        }
        let mut evaluate = |output: &Output, omega: f64| {
            self.solve(omega, j, &mut u, &mut scratch);
            self.amplitude(output, omega, &u)
        };
        outputs
            .iter()
            .zip(&values)
            .map(|(output, v)| {
                let largest = v.iter().copied().fold(0.0, f64::max);
                let mut best = (largest, samples[argmax(v)]);
                for i in 0..v.len() {
                    let before = if i > 0 { v[i - 1] } else { f64::NEG_INFINITY };
                    let after = v.get(i + 1).copied().unwrap_or(f64::NEG_INFINITY);
                    if v[i] < before || v[i] < after || v[i] < 0.5 * largest {
                        continue;
                    }
                    let a = samples[i.saturating_sub(1)];
                    let b = samples[(i + 1).min(v.len() - 1)];
                    let found = golden(|w| evaluate(output, w), a, b);
                    if found.1 > best.0 {
                        best = (found.1, found.0);
                    }
                }
                Peak {
                    value: best.0,
                    frequency_hz: best.1 / tau,
                }
            })
            .collect()
    }
}

fn argmax(v: &[f64]) -> usize {
    (0..v.len()).fold(0, |b, i| if v[i] > v[b] { i } else { b })
}

/// The maximum of `f` on [a, b] by golden-section search, (x, f(x)), to [`TOLERANCE`] of b;
/// the ends are candidates too, so a monotone stretch gives its larger end.
fn golden(mut f: impl FnMut(f64) -> f64, a: f64, b: f64) -> (f64, f64) {
    let ends = [(a, f(a)), (b, f(b))];
    let ratio = 0.5 * (5f64.sqrt() - 1.0);
    let (mut a, mut b) = (a, b);
    let mut x1 = b - ratio * (b - a);
    let mut x2 = a + ratio * (b - a);
    let (mut f1, mut f2) = (f(x1), f(x2));
    while b - a > TOLERANCE * b {
        if f1 < f2 {
            a = x1;
            (x1, f1) = (x2, f2);
            x2 = a + ratio * (b - a);
            f2 = f(x2);
        } else {
            b = x2;
            (x2, f2) = (x1, f1);
            x1 = b - ratio * (b - a);
            f1 = f(x1);
        }
    }
    [(x1, f1), (x2, f2), ends[0], ends[1]]
        .into_iter()
        .fold(
            (a, f64::NEG_INFINITY),
            |best, p| if p.1 > best.1 { p } else { best },
        )
}

/// Solves Z x = rhs in place (Z row-major n × n, overwritten) by Gaussian elimination with
/// partial pivoting; a singular Z (a frequency on an undamped pole) leaves x infinite.
fn gauss(z: &mut [C], x: &mut [C]) {
    let n = x.len();
    for col in 0..n {
        let pivot = (col..n)
            .max_by(|&p, &q| z[p * n + col].norm().total_cmp(&z[q * n + col].norm()))
            .unwrap_or(col);
        if pivot != col {
            for k in 0..n {
                z.swap(col * n + k, pivot * n + k);
            }
            x.swap(col, pivot);
        }
        let d = z[col * n + col];
        for row in col + 1..n {
            let factor = z[row * n + col] / d;
            if factor == C::new(0.0, 0.0) {
                continue;
            }
            for k in col..n {
                let v = z[col * n + k];
                z[row * n + k] -= factor * v;
            }
            let v = x[col];
            x[row] -= factor * v;
        }
    }
    for row in (0..n).rev() {
        let mut s = x[row];
        for k in row + 1..n {
            s -= z[row * n + k] * x[k];
        }
        x[row] = s / z[row * n + row];
    }
}
