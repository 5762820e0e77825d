//! The modes of one framework and the oscillators fixed to the deck as one linear system
//! ẋ = A x + B g(t), its exact transition over a step, its eigenvalues and its frequency
//! response.
//!
//! The degrees of freedom are d = (q_1 … q_m, z_1 … z_f): the modal coordinates of the modes
//! the framework sees and the absolute displacements of the fixed oscillators, positive in the
//! direction of the footfall force. With mode j (modal mass M_j, ω_j, ξ_j; Eq. 3 or 12) and
//! oscillator i (mass m_i, stiffness k_i = m_i ω_i², dashpot c_i = 2ξ_i ω_i m_i) at a point
//! whose mode shape is ψ_ij (see [`Framework::shape`]):
//!
//! M_j (q̈_j + 2ξ_j ω_j q̇_j + ω_j² q_j) = M_j g_j(t) + Σ_i ψ_ij F_i,
//! m_i z̈_i = −F_i,  F_i = k_i (z_i − Σ_l ψ_il q_l) + c_i (ż_i − Σ_l ψ_il q̇_l),
//!
//! F_i being the force the oscillator's spring and dashpot put on the deck and g_j the rest of
//! the modal force per unit modal mass (footfalls, walkers' bodies). In first-order form
//! x = (d, ḋ), A = [[0, I], [−M⁻¹K, −M⁻¹C]] and B puts g_j on q̈_j.
//!
//! The integration carries the strokes instead of the absolute displacements:
//! x' = T x = (q, r, q̇, ṙ) with r_i = z_i − Σ_l ψ_il q_l, the quantity reported, so that
//! A' = T A T⁻¹ and B' = T B (also for the exact transition below).
//!
//! For g linear within a step of length h the state advances exactly, as in
//! [`crate::solve::sdof`], by x_{n+1} = Φ x_n + Γ₀ g_n + Γ₁ g_{n+1} with Φ = e^{Ah},
//! Γ₀ + Γ₁ = h φ₁(Ah) B and Γ₁ = h φ₂(Ah) B. All three come from one matrix exponential
//! (Van Loan 1978, "Computing integrals involving the matrix exponential", IEEE Trans.
//! Automatic Control 23(3)): exp [[Ah, Bh, 0], [0, 0, I], [0, 0, 0]] holds Φ, Γ₀ + Γ₁ and Γ₁
//! in its first block row. nalgebra's `Matrix::exp` computes it (Padé approximants with
//! scaling and squaring, after Al-Mohy & Higham 2009).

use nalgebra::linalg::balancing::{balance_parlett_reinsch, unbalance};
use nalgebra::{Complex, DMatrix, DVector};
use serde::Serialize;

use super::{Fixed, Occupant, Place, SpringMass};
use crate::model::{Between, Deck, Mode};
use crate::solve::sdof;

/// Which modal equation the system is built on (Section 2 of the reference paper).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Framework {
    /// Eq. (3): modal mass M_j = φ_wᵀ M_w φ_w, and a point at station s moves by φ_w,j(s) q_j.
    /// A mode with φ_w ≡ 0 (pure torsion) is not in it.
    Bending,
    /// Eq. (12)–(13): modal mass M*_j, and a point at lateral offset y from G moves by
    /// (φ_w,j(s) + y φ_θ,j(s)) Q_j (Eq. 16–17).
    Coupled,
}

impl Framework {
    /// M_j (Eq. 3) or M*_j (Eq. 13), kg.
    pub fn modal_mass(self, deck: &Deck, mode: &Mode) -> f64 {
        match self {
            Framework::Bending => mode.modal_mass(deck),
            Framework::Coupled => mode.coupled_modal_mass(deck),
        }
    }

    /// The mode shape at a point of the deck: φ_w,j(s), or φ_w,j(s) + y φ_θ,j(s), the shapes
    /// interpolated linearly between sections as for footfalls (Eq. 15).
    pub fn shape(self, deck: &Deck, mode: &Mode, at: Place) -> f64 {
        self.shape_between(mode, deck.locate(at.station), at.lateral)
    }

    fn shape_between(self, mode: &Mode, between: Between, lateral: f64) -> f64 {
        let w = between.of(&mode.phi_w);
        match self {
            Framework::Bending => w,
            Framework::Coupled => w + lateral * between.of(&mode.phi_theta),
        }
    }

    /// The modes this framework sees: all of them in the coupled one, those with bending in
    /// the bending one (as [`crate::solve::modal::modal_forces`] assembles forces for).
    pub fn included(self, deck: &Deck, modes: &[Mode]) -> Vec<usize> {
        (0..modes.len())
            .filter(|&j| self.modal_mass(deck, &modes[j]) > 0.0)
            .collect()
    }
}

/// The structure of one framework with its fixed oscillators.
#[derive(Debug, Clone)]
pub struct System<'a> {
    pub framework: Framework,
    deck: &'a Deck,
    modes: &'a [Mode],
    /// Indices into the scenario's modes of the modes in the system, in order.
    pub included: Vec<usize>,
    /// Modal mass per included mode, kg.
    pub masses: Vec<f64>,
    /// The fixed oscillators of mass, in the order given.
    pub fixed: Vec<FixedAt>,
    /// How many fixed oscillators were given, those of zero mass included.
    pub given: usize,
    /// The first-order system matrix A.
    a: DMatrix<f64>,
    /// Section stations, and per section and included mode (φ_w, φ_θ) — φ_θ zero in the
    /// bending framework — for the shapes under moving bodies.
    stations: Vec<f64>,
    shapes: Vec<[f64; 2]>,
}

impl<'a> System<'a> {
    /// The system of `framework` with the oscillators `fixed`; oscillators of zero mass have no
    /// effect and are left out.
    pub fn new(framework: Framework, deck: &'a Deck, modes: &'a [Mode], fixed: &[Fixed]) -> Self {
        let included = framework.included(deck, modes);
        let masses: Vec<f64> = (included.iter())
            .map(|&j| framework.modal_mass(deck, &modes[j]))
            .collect();
        let mut system = System {
            framework,
            deck,
            modes,
            included,
            masses,
            fixed: Vec::new(),
            given: fixed.len(),
            a: DMatrix::zeros(0, 0),
            stations: deck.column(|s| s.station),
            shapes: Vec::new(),
        };
        let torsion = framework == Framework::Coupled;
        system.shapes = (0..deck.sections.len())
            .flat_map(|k| {
                (system.included.iter()).map(move |&j| {
                    let theta = if torsion { modes[j].phi_theta[k] } else { 0.0 };
                    [modes[j].phi_w[k], theta]
                })
            })
            .collect();
        system.fixed = (fixed.iter().enumerate())
            .filter(|(_, f)| f.oscillator.mass > 0.0)
            .map(|(index, f)| FixedAt {
                index,
                oscillator: f.oscillator,
                shape: system.shape_at(f.at),
            })
            .collect();
        system.a = system.first_order();
        system
    }

    /// Number of modes of the scenario.
    pub fn mode_count(&self) -> usize {
        self.modes.len()
    }

    /// Number of modes m in the system.
    pub fn m(&self) -> usize {
        self.included.len()
    }

    /// Number of degrees of freedom n = m + f.
    pub fn dofs(&self) -> usize {
        self.m() + self.fixed.len()
    }

    /// Size of the state, 2n.
    pub fn size(&self) -> usize {
        2 * self.dofs()
    }

    /// ψ_j at a point, per included mode.
    pub fn shape_at(&self, at: Place) -> Vec<f64> {
        let mut out = vec![0.0; self.m()];
        self.shape_between(self.deck.locate(at.station), at.lateral, &mut out);
        out
    }

    /// Where `station` falls between sections (as [`Deck::locate`]), the search starting from
    /// segment `hint` (updated): a body moves a fraction of a segment per step, so this is
    /// O(1) where [`Deck::locate`] is a binary search.
    #[inline]
    pub fn segment_near(&self, station: f64, hint: &mut usize) -> Between {
        let stations = &self.stations;
        let last = stations.len() - 1;
        if last == 0 || station <= stations[0] {
            Between { section: 0, t: 0.0 }
        } else if station >= stations[last] {
            Between {
                section: last,
                t: 0.0,
            }
        } else {
            let mut k = (*hint).min(last - 1);
            while k > 0 && stations[k] > station {
                k -= 1;
            }
            while stations[k + 1] <= station {
                k += 1;
            }
            *hint = k;
            let t = (station - stations[k]) / (stations[k + 1] - stations[k]);
            Between { section: k, t }
        }
    }

    /// [`Self::shape_at`] into `out`, the segment found from `hint` ([`Self::segment_near`]).
    pub fn shape_near(&self, at: Place, hint: &mut usize, out: &mut [f64]) {
        self.shape_between(self.segment_near(at.station, hint), at.lateral, out);
    }

    /// The shapes under a body at `at` moving at `rate` (d station/dt, d lateral/dt, m/s), as
    /// quadratics in the time τ from now: ψ_j(τ) = c₀ + c₁ τ + c₂ τ² in `out`, c₀ being
    /// [`Self::shape_near`]'s value. Returns how long they hold, s: until the body reaches
    /// the next section, between which φ_w and φ_θ are linear in station (so ψ = φ_w + y φ_θ
    /// is quadratic in time). `hint` is [`Self::segment_near`]'s.
    pub fn moving_shape(
        &self,
        at: Place,
        rate: [f64; 2],
        hint: &mut usize,
        out: &mut [[f64; 3]],
    ) -> f64 {
        let here = self.segment_near(at.station, hint);
        let (s, [v, vy]) = (at.station, rate);
        let stations = &self.stations;
        let last = stations.len() - 1;
        // The segment the body moves through from here, and the time until it leaves it;
        // off the deck's ends the shapes are held at the end section's.
        let (ahead, lasts) = if v > 0.0 {
            if s < stations[0] {
                (None, (stations[0] - s) / v)
            } else if here.section < last {
                let k = here.section;
                (Some(k), (stations[k + 1] - s) / v)
            } else {
                (None, f64::INFINITY)
            }
        } else if v < 0.0 {
            if s > stations[last] {
                (None, (s - stations[last]) / -v)
            } else if s <= stations[0] {
                (None, f64::INFINITY)
            } else {
                let k = if here.t == 0.0 {
                    here.section - 1
                } else {
                    here.section
                };
                (Some(k), (s - stations[k]) / -v)
            }
        } else {
            (None, f64::INFINITY)
        };
        let m = self.m();
        for (j, c) in out.iter_mut().enumerate() {
            let [w0, t0] = self.shapes[here.section * m + j];
            let (w, theta) = if here.t == 0.0 {
                (w0, t0)
            } else {
                let [w1, t1] = self.shapes[(here.section + 1) * m + j];
                (w0 + here.t * (w1 - w0), t0 + here.t * (t1 - t0))
            };
            // d/dt of φ_w and φ_θ along the segment ahead.
            let [dw, dtheta] = ahead.map_or([0.0; 2], |k| {
                let ([w0, t0], [w1, t1]) = (self.shapes[k * m + j], self.shapes[(k + 1) * m + j]);
                let length = stations[k + 1] - stations[k];
                [v * (w1 - w0) / length, v * (t1 - t0) / length]
            });
            let y = at.lateral;
            *c = [w + y * theta, dw + y * dtheta + vy * theta, vy * dtheta];
        }
        lasts
    }

    /// ψ of included mode `j` at weight `t` between section `section` and the next, `lateral`
    /// from G.
    #[inline]
    pub fn shape_of(&self, j: usize, section: usize, t: f64, lateral: f64) -> f64 {
        let m = self.m();
        let [w0, t0] = self.shapes[section * m + j];
        if t == 0.0 {
            return w0 + lateral * t0;
        }
        let [w1, t1] = self.shapes[(section + 1) * m + j];
        (w0 + t * (w1 - w0)) + lateral * (t0 + t * (t1 - t0))
    }

    /// ψ_j at a point between sections and at `lateral` from G, per included mode.
    fn shape_between(&self, at: Between, lateral: f64, out: &mut [f64]) {
        for (j, o) in out.iter_mut().enumerate() {
            *o = self.shape_of(j, at.section, at.t, lateral);
        }
    }

    /// Included mode `k`.
    pub fn mode(&self, k: usize) -> &'a Mode {
        &self.modes[self.included[k]]
    }

    /// Included mode `k` as a modal oscillator (ω_j, ξ_j).
    pub fn oscillator(&self, k: usize) -> sdof::Oscillator {
        let mode = self.mode(k);
        sdof::Oscillator {
            omega: mode.omega(),
            damping: mode.damping,
        }
    }

    /// A = [[0, I], [−M⁻¹K, −M⁻¹C]].
    fn first_order(&self) -> DMatrix<f64> {
        let modes: Vec<(f64, f64, f64)> = (0..self.m())
            .map(|j| (self.masses[j], self.mode(j).omega(), self.mode(j).damping))
            .collect();
        let fixed: Vec<(f64, f64, f64, &[f64])> = (self.fixed.iter())
            .map(|f| {
                let osc = &f.oscillator;
                (osc.mass, osc.stiffness(), osc.dashpot(), &f.shape[..])
            })
            .collect();
        first_order(&modes, &fixed)
    }

    /// The exact transition over a step of length `h` in the relative coordinates x' = T x
    /// (see the module documentation).
    pub fn transition(&self, h: f64) -> Transition {
        let (a, b) = self.relative();
        let (m, n) = (self.m(), self.dofs());
        let (phi, g0, g1) = exact_step(&a, &b, h);
        let d = a.rows(n, m) * &g1 + DMatrix::identity(m, m);
        Transition { phi, g0, g1, d }
    }

    /// A' = T A T⁻¹ and B' = T B, T taking (q, z, q̇, ż) to (q, r, q̇, ṙ).
    pub(super) fn relative(&self) -> (DMatrix<f64>, DMatrix<f64>) {
        let (m, n, s) = (self.m(), self.dofs(), self.size());
        let mut t = DMatrix::identity(s, s);
        let mut inverse = DMatrix::identity(s, s);
        for (i, fixed) in self.fixed.iter().enumerate() {
            for (j, &psi) in fixed.shape.iter().enumerate() {
                for offset in [0, n] {
                    t[(offset + m + i, offset + j)] = -psi;
                    inverse[(offset + m + i, offset + j)] = psi;
                }
            }
        }
        let mut b = DMatrix::zeros(s, m);
        for j in 0..m {
            b[(n + j, j)] = 1.0;
        }
        (&t * &self.a * inverse, t * b)
    }

    /// E', the rows of A' for the modal velocities: q̈ = E' x' + g in the relative
    /// coordinates the integration carries.
    pub fn accelerations(&self) -> DMatrix<f64> {
        self.relative().0.rows(self.dofs(), self.m()).into_owned()
    }

    /// The vibration modes of the system, with `occupants` (groups of bodies at frozen places)
    /// attached. Each group of bodies of one natural frequency and damping reduces exactly to
    /// one filtered copy Z of the modal coordinates with the group's modal mass matrix
    /// M_g = Σ_k m_k ψ_k ψ_kᵀ: each body obeys z̈_k = −ω²(z_k − ψ_kᵀq) − 2ξω(ż_k − ψ_kᵀq̇),
    /// so z_k = ψ_kᵀ Z with Z̈ = −ω²(Z − q) − 2ξω(Ż − q̇), and the bodies put
    /// M_g [ω²(Z − q) + 2ξω(Ż − q̇)] on the modes. The motions of the bodies that leave the
    /// modes still (z_k not of that form) are the lone body's, −ξω ± iω√(1 − ξ²), and are not
    /// in the result unless M_g is singular.
    ///
    /// One mode per complex-conjugate pair (and per real eigenvalue), in increasing frequency.
    pub fn vibration_modes(&self, occupants: &[Occupant]) -> Vec<SystemMode> {
        let a = self.occupied(occupants);
        let size = a.nrows();
        let eigenvalues = a.complex_eigenvalues();
        let mut out: Vec<SystemMode> = eigenvalues
            .iter()
            .filter(|l| l.im >= 0.0)
            .map(|&lambda| {
                let v = null_vector(&a, lambda);
                let share = self.participation(&v, occupants);
                let magnitude = lambda.norm();
                let mut participation = vec![0.0; self.modes.len()];
                for (k, &j) in self.included.iter().enumerate() {
                    participation[j] = share[k];
                }
                SystemMode {
                    frequency: magnitude / std::f64::consts::TAU,
                    damping: if magnitude > 0.0 {
                        -lambda.re / magnitude
                    } else {
                        0.0
                    },
                    participation,
                }
            })
            .collect();
        debug_assert!(size == 0 || !out.is_empty());
        out.sort_by(|x, y| x.frequency.total_cmp(&y.frequency));
        out
    }

    /// A with the occupant groups' filtered coordinates appended, (Z_g, Ż_g) per group.
    fn occupied(&self, occupants: &[Occupant]) -> DMatrix<f64> {
        let (m, n, s) = (self.m(), self.dofs(), self.size());
        let size = s + 2 * m * occupants.len();
        let mut a = DMatrix::zeros(size, size);
        a.view_mut((0, 0), (s, s)).copy_from(&self.a);
        for (g, group) in occupants.iter().enumerate() {
            let z = s + 2 * m * g;
            let (omega, xi) = (group.omega(), group.damping);
            let (k, c) = (omega * omega, 2.0 * xi * omega);
            for j in 0..m {
                a[(z + j, z + m + j)] = 1.0;
                a[(z + m + j, z + j)] = -k;
                a[(z + m + j, j)] = k;
                a[(z + m + j, z + m + j)] = -c;
                a[(z + m + j, n + j)] = c;
                for l in 0..m {
                    let mass = group.mass[(j, l)] / self.masses[j];
                    a[(n + j, z + l)] += k * mass;
                    a[(n + j, l)] -= k * mass;
                    a[(n + j, z + m + l)] += c * mass;
                    a[(n + j, n + l)] -= c * mass;
                }
            }
        }
        a
    }

    /// Each included mode's share of the kinetic energy of the mode shape `v`:
    /// M_j |v_j|² over M_j |v_j|² summed, plus m_i |v_i|² of the fixed oscillators, plus
    /// v_Zᴴ M_g v_Z of the occupant groups.
    fn participation(&self, v: &DVector<Complex<f64>>, occupants: &[Occupant]) -> Vec<f64> {
        let (m, s) = (self.m(), self.size());
        let modal: Vec<f64> = (0..m).map(|j| self.masses[j] * v[j].norm_sqr()).collect();
        let fixed: f64 = (self.fixed.iter().enumerate())
            .map(|(i, f)| f.oscillator.mass * v[m + i].norm_sqr())
            .sum();
        let groups: f64 = (occupants.iter().enumerate())
            .map(|(g, group)| {
                let z = s + 2 * m * g;
                let mut e = Complex::new(0.0, 0.0);
                for j in 0..m {
                    for l in 0..m {
                        e += v[z + j].conj() * group.mass[(j, l)] * v[z + l];
                    }
                }
                e.re
            })
            .sum();
        let total = modal.iter().sum::<f64>() + fixed + groups;
        modal.iter().map(|e| e / total).collect()
    }

    /// The accelerance at `to` per unit force at `from`, m/s² per N, at each frequency (Hz):
    /// −ω² Σ_j ψ_j(to) q_j(ω) for the force e^{iωt} at `from`, from (iωI − A) x = B g with
    /// g_j = ψ_j(from) / M_j.
    pub fn frf(&self, from: Place, to: Place, frequencies: &[f64]) -> Vec<Complex<f64>> {
        let (m, n, s) = (self.m(), self.dofs(), self.size());
        let (input, output) = (self.shape_at(from), self.shape_at(to));
        let a = self.a.map(|x| Complex::new(x, 0.0));
        let mut b = DVector::zeros(s);
        for j in 0..m {
            b[n + j] = Complex::new(input[j] / self.masses[j], 0.0);
        }
        frequencies
            .iter()
            .map(|&f| {
                let omega = std::f64::consts::TAU * f;
                let lhs = DMatrix::from_diagonal_element(s, s, Complex::new(0.0, omega)) - &a;
                let x = lhs.lu().solve(&b).unwrap_or_else(|| DVector::zeros(s));
                let w: Complex<f64> = (0..m).map(|j| x[j] * output[j]).sum();
                w * (-omega * omega)
            })
            .collect()
    }
}

/// A = [[0, I], [−M⁻¹K, −M⁻¹C]] of `modes` (modal mass, ω, ξ) with spring-mass oscillators
/// fixed to them (mass, stiffness, dashpot, and ψ_j of each mode at the oscillator's place):
/// the degrees of freedom are the modal coordinates, then each oscillator's displacement, the
/// spring and the dashpot acting on the relative motion u − Σ ψ_j q_j.
pub fn first_order(
    modes: &[(f64, f64, f64)],
    oscillators: &[(f64, f64, f64, &[f64])],
) -> DMatrix<f64> {
    let (m, n) = (modes.len(), modes.len() + oscillators.len());
    let mut k = DMatrix::zeros(n, n);
    let mut c = DMatrix::zeros(n, n);
    let mut mass = vec![0.0; n];
    for (j, &(modal_mass, omega, xi)) in modes.iter().enumerate() {
        mass[j] = modal_mass;
        k[(j, j)] = modal_mass * omega * omega;
        c[(j, j)] = 2.0 * xi * omega * modal_mass;
    }
    for (i, &(osc_mass, stiffness, dashpot, psi)) in oscillators.iter().enumerate() {
        let d = m + i;
        mass[d] = osc_mass;
        for (matrix, value) in [(&mut k, stiffness), (&mut c, dashpot)] {
            matrix[(d, d)] += value;
            for j in 0..m {
                matrix[(j, d)] -= value * psi[j];
                matrix[(d, j)] -= value * psi[j];
                for l in 0..m {
                    matrix[(j, l)] += value * psi[j] * psi[l];
                }
            }
        }
    }
    let mut a = DMatrix::zeros(2 * n, 2 * n);
    for r in 0..n {
        a[(r, n + r)] = 1.0;
        for col in 0..n {
            a[(n + r, col)] = -k[(r, col)] / mass[r];
            a[(n + r, n + col)] = -c[(r, col)] / mass[r];
        }
    }
    a
}

/// The exact transition of ẋ = A x + B g over a step `h` for g linear within it:
/// (Φ, Γ₀, Γ₁) with x_{n+1} = Φ x_n + Γ₀ g_n + Γ₁ g_{n+1}, from Van Loan's block exponential
/// exp [[Ah, Bh, 0], [0, 0, I], [0, 0, 0]] = [[Φ, Γ₀ + Γ₁, Γ₁], [0, I, I], [0, 0, I]].
pub fn exact_step(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    h: f64,
) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
    let (s, m) = b.shape();
    let mut w = DMatrix::zeros(s + 2 * m, s + 2 * m);
    w.view_mut((0, 0), (s, s)).copy_from(&(a * h));
    w.view_mut((0, s), (s, m)).copy_from(&(b * h));
    w.view_mut((s, s + m), (m, m)).fill_with_identity();
    // Balanced by powers of two (exact): ω² h beside h would otherwise cost the Padé
    // approximant accuracy in proportion to the norm.
    let scale = balance_parlett_reinsch(&mut w);
    let mut e = w.exp();
    unbalance(&mut e, &scale);
    let phi = e.view((0, 0), (s, s)).into_owned();
    let g1 = e.view((0, s + m), (s, m)).into_owned();
    let g0 = e.view((0, s), (s, m)) - &g1;
    (phi, g0, g1)
}

/// A fixed oscillator in a system.
#[derive(Debug, Clone, PartialEq)]
pub struct FixedAt {
    /// Its index in the list the system was built from.
    pub index: usize,
    pub oscillator: SpringMass,
    /// ψ_j at its place, per included mode.
    pub shape: Vec<f64>,
}

/// A null vector of A − λI by inverse iteration from a fixed start (λ moved off the
/// eigenvalue by a relative 1e-10 so that the factorisation exists).
pub(super) fn null_vector(a: &DMatrix<f64>, lambda: Complex<f64>) -> DVector<Complex<f64>> {
    let size = a.nrows();
    let shift = lambda + Complex::new(1e-10 * lambda.norm().max(1e-300), 0.0);
    let lhs = a.map(|x| Complex::new(x, 0.0)) - DMatrix::from_diagonal_element(size, size, shift);
    let lu = lhs.lu();
    let mut v = DVector::from_fn(size, |k, _| Complex::new(1.0 + 0.1 * k as f64, 0.0));
    for _ in 0..3 {
        v = lu.solve(&v).unwrap_or(v);
        let norm = v.norm();
        if norm > 0.0 && norm.is_finite() {
            v /= Complex::new(norm, 0.0);
        }
    }
    v
}

/// One vibration mode of the system (a conjugate pair of eigenvalues λ of A).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SystemMode {
    /// Undamped natural frequency |λ| / 2π, Hz.
    pub frequency: f64,
    /// Damping ratio −Re λ / |λ|.
    pub damping: f64,
    /// Per scenario mode, its share of the mode's kinetic energy (0 for modes the framework
    /// does not see); the shares of the structure's modes and the oscillators sum to 1.
    pub participation: Vec<f64>,
}

/// The vibration mode in which scenario mode `j` takes the largest share: the occupied
/// structure's version of mode j.
pub fn dominant(modes: &[SystemMode], j: usize) -> Option<&SystemMode> {
    modes
        .iter()
        .filter(|m| m.participation[j] > 0.0)
        .max_by(|x, y| x.participation[j].total_cmp(&y.participation[j]))
}

/// The exact transition of a step.
#[derive(Debug, Clone)]
pub struct Transition {
    /// Φ, size × size.
    pub phi: DMatrix<f64>,
    /// Γ₀ and Γ₁, size × modes.
    pub g0: DMatrix<f64>,
    pub g1: DMatrix<f64>,
    /// D = E Γ₁ + I, modes × modes: q̈_{n+1} = E(Φ x_n + Γ₀ g_n) + D g_{n+1}.
    pub d: DMatrix<f64>,
}
