//! The walkers' bodies on the deck during an integration (steps 2–4 of
//! [`super::integrate`]), kept as structure-of-arrays: every loop of a step runs over the
//! bodies, whatever the number of modes, so that a crowd of hundreds costs tens of
//! nanoseconds a body and a step.

use nalgebra::{DMatrix, DVector};

use super::kernel::{Kernel, Vector, axpy, dot};
use super::system::exact_step;
use super::{Moving, MovingPeaks, Occupant, SpringMass, System};

/// A body joins or leaves the deck at nodes within this of its track's ends, s.
const TIME_TOLERANCE: f64 = 1e-9;

/// The exact transition of a body's stroke r̈ + 2ξω ṙ + ω² r = u over a step, for u linear.
#[derive(Debug, Clone, Copy)]
struct BodyStep {
    phi: [f64; 4],
    g0: [f64; 2],
    g1: [f64; 2],
}

impl BodyStep {
    fn new(body: &SpringMass, h: f64) -> BodyStep {
        let omega = body.omega();
        let a = DMatrix::from_row_slice(
            2,
            2,
            &[0.0, 1.0, -omega * omega, -2.0 * body.damping * omega],
        );
        let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
        let (phi, g0, g1) = exact_step(&a, &b, h);
        BodyStep {
            phi: [phi[(0, 0)], phi[(0, 1)], phi[(1, 0)], phi[(1, 1)]],
            g0: [g0[0], g0[1]],
            g1: [g1[0], g1[1]],
        }
    }
}

/// w = (ω², 2ξω): F = m w·(r, ṙ).
fn weights(body: &SpringMass) -> [f64; 2] {
    let omega = body.omega();
    [omega * omega, 2.0 * body.damping * omega]
}

/// A body on the deck.
#[derive(Debug, Clone, Copy)]
struct Body {
    /// Index into the moving bodies.
    id: usize,
    /// Its track's segment and the deck segment it is on (search hints).
    cursor: usize,
    section: usize,
    group: usize,
    mass: f64,
    /// w = (ω², 2ξω).
    w: [f64; 2],
    /// Its group's transition for the current step length.
    step: BodyStep,
    /// Its track's end, s.
    end: f64,
    /// The shapes under it are quadratics in the time since `anchor` (in
    /// [`Bodies::coefficients`]) until `until`, s: until it reaches a track point or a section.
    anchor: f64,
    until: f64,
    /// (r, ṙ) at the current node, and ŷ of the step being taken.
    y: [f64; 2],
    predicted: [f64; 2],
    /// Its largest stroke and force so far.
    peaks: MovingPeaks,
}

impl Body {
    /// F = m w·(r, ṙ), the force the body's spring and dashpot put on the deck.
    fn force(&self) -> f64 {
        self.mass * (self.w[0] * self.y[0] + self.w[1] * self.y[1])
    }
}

/// The bodies on the deck and those still to come.
pub struct Bodies<'a> {
    system: &'a System<'a>,
    moving: &'a [&'a Moving],
    /// Moving bodies by increasing start time, and the next of them to join.
    order: Vec<usize>,
    next: usize,
    /// The groups of one frequency and damping, and each moving body's.
    groups: Vec<SpringMass>,
    group_of: Vec<usize>,
    /// Each group's body transitions per step length, and the entry of the current one.
    steps: Vec<(u64, Vec<BodyStep>)>,
    current: usize,
    /// The bodies on the deck, and per mode j the ψ_j of each of them at the current node
    /// and at the end of the step, and the coefficients of ψ_j as a quadratic in time (see
    /// [`System::moving_shape`]), in the same order.
    on: Vec<Body>,
    psi: Vec<Vec<f64>>,
    psi_next: Vec<Vec<f64>>,
    coefficients: Vec<Vec<[f64; 3]>>,
    /// Scratch for one body's coefficients.
    shape: Vec<[f64; 3]>,
    /// ü = ψᵀq̈ of each body at the current node, and a = m w·ŷ for the step being taken.
    udd: Vec<f64>,
    a: Vec<f64>,
    /// ∫ M_g dt over the record so far, and M_g = Σ m ψψᵀ of each group's bodies at the start
    /// and the end of the current step (row-major, per group).
    occupancy: Vec<Vec<f64>>,
    mass_at_start: Vec<Vec<f64>>,
    mass_at_end: Vec<Vec<f64>>,
    /// The earliest track end of the bodies on the deck.
    earliest_end: f64,
    /// 1 / M_j per included mode.
    inverse: Vec<f64>,
    peaks: Vec<MovingPeaks>,
    // Scratch for the step's linear system.
    rhs: Vec<f64>,
    coupling: Vec<f64>,
    zeros: Vec<f64>,
    solution: Vec<f64>,
}

impl<'a> Bodies<'a> {
    pub fn new(system: &'a System<'a>, moving: &'a [&'a Moving]) -> Self {
        let mut order: Vec<usize> = (0..moving.len()).collect();
        order.sort_by(|&a, &b| moving[a].track.start().total_cmp(&moving[b].track.start()));
        let mut groups: Vec<SpringMass> = Vec::new();
        let group_of = (moving.iter())
            .map(|m| {
                let key = SpringMass {
                    mass: 0.0,
                    ..m.body
                };
                groups.iter().position(|g| *g == key).unwrap_or_else(|| {
                    groups.push(key);
                    groups.len() - 1
                })
            })
            .collect();
        let m = system.m();
        let square = || vec![vec![0.0; m * m]; groups.len()];
        Bodies {
            system,
            moving,
            order,
            next: 0,
            group_of,
            steps: Vec::new(),
            current: 0,
            on: Vec::new(),
            psi: vec![Vec::new(); m],
            psi_next: vec![Vec::new(); m],
            coefficients: vec![Vec::new(); m],
            shape: vec![[0.0; 3]; m],
            udd: Vec::new(),
            a: Vec::new(),
            occupancy: square(),
            mass_at_start: square(),
            mass_at_end: square(),
            groups,
            earliest_end: f64::INFINITY,
            inverse: system.masses.iter().map(|m| 1.0 / m).collect(),
            peaks: vec![MovingPeaks::default(); moving.len()],
            rhs: vec![0.0; m],
            coupling: vec![0.0; m * m],
            zeros: vec![0.0; m],
            solution: vec![0.0; m],
        }
    }

    /// Whether no body is on the deck.
    pub fn is_empty(&self) -> bool {
        self.on.is_empty()
    }

    /// The bodies' transitions for steps of length `h`, before the bodies join at a run's
    /// first node.
    pub fn prepare(&mut self, h: f64) {
        let groups = &self.groups;
        self.current = super::integrate::cached(&mut self.steps, h, |h| {
            groups.iter().map(|g| BodyStep::new(g, h)).collect()
        });
        let steps = &self.steps[self.current].1;
        for body in &mut self.on {
            body.step = steps[body.group];
        }
    }

    /// Where body `b` is at `time`: the coefficients of its shapes from then, and until when
    /// they hold.
    fn follow(&mut self, b: usize, time: f64) {
        let body = &mut self.on[b];
        let track = &self.moving[body.id].track;
        let (at, rate, next_point) = track.motion(time, &mut body.cursor);
        let lasts = (self.system).moving_shape(at, rate, &mut body.section, &mut self.shape);
        body.anchor = time;
        body.until = next_point.min(time + lasts);
        for (column, &c) in self.coefficients.iter_mut().zip(&self.shape) {
            column[b] = c;
        }
    }

    /// A body leaves the deck: its peaks are kept.
    fn retire(&mut self, body: &Body) {
        self.peaks[body.id] = body.peaks;
    }

    /// The bodies' largest strokes and forces, in the order of the moving bodies.
    pub fn into_peaks(mut self) -> Vec<MovingPeaks> {
        for body in std::mem::take(&mut self.on) {
            self.retire(&body);
        }
        self.peaks
    }

    /// Bodies whose track starts by node `n` (and lasts at least until the next node) step
    /// onto the deck there, at rest relative to it (r = ṙ = 0, so no force yet); `qdd` is q̈
    /// just after the node.
    pub fn join(&mut self, n: usize, times: &[f64], qdd: &[f64]) {
        let t = times[n];
        let next = times.get(n + 1).copied().unwrap_or(f64::INFINITY);
        while self.next < self.order.len() {
            let body = self.order[self.next];
            let spec = self.moving[body];
            if spec.track.start() > t + TIME_TOLERANCE {
                break;
            }
            self.next += 1;
            if spec.track.end() < next - TIME_TOLERANCE {
                continue;
            }
            let group = self.group_of[body];
            self.earliest_end = self.earliest_end.min(spec.track.end());
            self.on.push(Body {
                id: body,
                cursor: 0,
                section: 0,
                group,
                mass: spec.body.mass,
                w: weights(&spec.body),
                step: self.steps[self.current].1[group],
                end: spec.track.end(),
                anchor: t,
                until: t,
                y: [0.0; 2],
                predicted: [0.0; 2],
                peaks: MovingPeaks::default(),
            });
            for column in &mut self.coefficients {
                column.push([0.0; 3]);
            }
            let b = self.on.len() - 1;
            self.follow(b, t);
            let psi: Vec<f64> = self.coefficients.iter().map(|c| c[b][0]).collect();
            add_mass(spec.body.mass, &psi, &mut self.mass_at_start[group]);
            self.udd.push(dot(&psi, qdd));
            self.a.push(0.0);
            for ((column, next), &p) in self.psi.iter_mut().zip(&mut self.psi_next).zip(&psi) {
                column.push(p);
                next.push(p);
            }
        }
    }

    /// Bodies whose track ends before node `n + 1` leave at node `n`: their force leaves the
    /// forces `g` from there on. Whether any left.
    pub fn leave(&mut self, n: usize, times: &[f64], g: &mut [f64]) -> bool {
        let Some(&next) = times.get(n + 1) else {
            return false;
        };
        if self.earliest_end >= next - TIME_TOLERANCE {
            return false;
        }
        // From the back, so that the bodies swapped into a removed body's place are checked.
        let before = self.on.len();
        for b in (0..before).rev() {
            let body = self.on[b];
            if body.end >= next - TIME_TOLERANCE {
                continue;
            }
            let force = body.force();
            let psi: Vec<f64> = self.psi.iter().map(|column| column[b]).collect();
            for ((g, &p), &inverse) in g.iter_mut().zip(&psi).zip(&self.inverse) {
                *g -= p * force * inverse;
            }
            add_mass(-body.mass, &psi, &mut self.mass_at_start[body.group]);
            self.retire(&body);
            // The last body takes its place.
            self.on.swap_remove(b);
            self.udd.swap_remove(b);
            self.a.swap_remove(b);
            for column in self.psi.iter_mut().chain(&mut self.psi_next) {
                column.swap_remove(b);
            }
            for column in &mut self.coefficients {
                column.swap_remove(b);
            }
        }
        self.earliest_end = (self.on.iter()).fold(f64::INFINITY, |e, body| e.min(body.end));
        before != self.on.len()
    }

    /// ü = ψᵀq̈ of every body, after the accelerations changed at a node.
    pub fn refresh(&mut self, qdd: &[f64]) {
        self.udd.iter_mut().for_each(|u| *u = 0.0);
        for (column, &q) in self.psi.iter().zip(qdd) {
            axpy(q, column, &mut self.udd);
        }
    }

    /// The groups' modal mass averaged over the record.
    pub fn occupants(&self, times: &[f64]) -> Vec<Occupant> {
        let (m, duration) = (self.system.m(), times[times.len() - 1] - times[0]);
        (self.groups.iter().zip(&self.occupancy))
            .map(|(g, mass)| Occupant {
                frequency: g.frequency,
                damping: g.damping,
                mass: DMatrix::from_row_slice(m, m, mass) / duration,
            })
            .collect()
    }

    /// Steps 2–4 of [`super::integrate`] for the step of length `h` ending at `t1`: `g1`
    /// holds p_{n+1} on entry and g_{n+1} on return, `base` is x̂; the bodies' strokes are then
    /// those at t_{n+1}.
    pub fn step<X: Vector>(
        &mut self,
        (t1, h): (f64, f64),
        kernel: &Kernel<X>,
        base: &X,
        g1: &mut [f64],
    ) {
        let m = self.system.m();
        // ŷ = Φ_h y − Γ₀_h ü and a = m w·ŷ.
        for ((body, a), &udd) in self.on.iter_mut().zip(&mut self.a).zip(&self.udd) {
            let ([r, rd], w, step) = (body.y, body.w, &body.step);
            let p = [
                step.phi[0] * r + step.phi[1] * rd - step.g0[0] * udd,
                step.phi[2] * r + step.phi[3] * rd - step.g0[1] * udd,
            ];
            body.predicted = p;
            *a = body.mass * (w[0] * p[0] + w[1] * p[1]);
        }
        // The shapes at t1 (a body that reached a track point or a section since its anchor
        // takes its new quadratics there), and ĝ += ψ a / M.
        for b in 0..self.on.len() {
            if t1 >= self.on[b].until {
                self.follow(b, t1);
            }
        }
        for (next, coefficients) in self.psi_next.iter_mut().zip(&self.coefficients) {
            for ((p, c), body) in next.iter_mut().zip(coefficients).zip(&self.on) {
                let tau = t1 - body.anchor;
                *p = c[0] + tau * (c[1] + tau * c[2]);
            }
        }
        for ((g, next), &inverse) in g1.iter_mut().zip(&self.psi_next).zip(&self.inverse) {
            *g += dot(next, &self.a) * inverse;
        }
        // M_g at the end of the step; W = Σ_g β_g M_g / M (row j over M_j) with β_g = w·Γ₁ of
        // the group; and the trapezoidal rule for ∫ M_g dt.
        for sum in &mut self.mass_at_end {
            sum.iter_mut().for_each(|c| *c = 0.0);
        }
        for j in 0..m {
            for l in j..m {
                let (pj, pl) = (&self.psi_next[j], &self.psi_next[l]);
                if self.groups.len() == 1 {
                    let sum: f64 = (self.on.iter().zip(pj).zip(pl))
                        .map(|((body, a), b)| body.mass * a * b)
                        .sum();
                    self.mass_at_end[0][j * m + l] = sum;
                } else {
                    for ((body, a), b) in self.on.iter().zip(pj).zip(pl) {
                        self.mass_at_end[body.group][j * m + l] += body.mass * a * b;
                    }
                }
            }
        }
        self.coupling.iter_mut().for_each(|c| *c = 0.0);
        let steps = &self.steps[self.current].1;
        for (g, group) in self.groups.iter().enumerate() {
            let (w, step) = (weights(group), &steps[g]);
            let beta = w[0] * step.g1[0] + w[1] * step.g1[1];
            let end = &mut self.mass_at_end[g];
            for j in 0..m {
                for l in 0..j {
                    end[j * m + l] = end[l * m + j];
                }
            }
            let start = &mut self.mass_at_start[g];
            for (((c, e), s), o) in (self.coupling.iter_mut().zip(end.iter()))
                .zip(start.iter_mut())
                .zip(&mut self.occupancy[g])
            {
                *o += 0.5 * h * (*s + e);
                *s = *e;
                *c += beta * e;
            }
        }
        for (row, inverse) in self.coupling.chunks_exact_mut(m).zip(&self.inverse) {
            row.iter_mut().for_each(|c| *c *= inverse);
        }
        // (I + D W) q̈ = E x̂ + D ĝ.
        let (d, w) = (&kernel.d, &self.coupling);
        kernel.accelerations(base, &self.zeros, &mut self.rhs);
        for (rhs, d) in self.rhs.iter_mut().zip(d.chunks_exact(m)) {
            *rhs += dot(d, g1);
        }
        let lhs = |j: usize, l: usize| -> f64 {
            let dw: f64 = (0..m).map(|k| d[j * m + k] * w[k * m + l]).sum();
            dw + if j == l { 1.0 } else { 0.0 }
        };
        if m == 1 {
            self.solution[0] = self.rhs[0] / lhs(0, 0);
        } else {
            let rhs = DVector::from_column_slice(&self.rhs);
            let x = (DMatrix::from_fn(m, m, lhs).lu().solve(&rhs)).expect("I + DW is regular");
            self.solution.copy_from_slice(x.as_slice());
        }
        let qdd = &self.solution;
        for (g, w) in g1.iter_mut().zip(w.chunks_exact(m)) {
            *g -= dot(w, qdd);
        }
        // The strokes at t1: y = ŷ − Γ₁_h ü with ü = ψᵀq̈ there.
        std::mem::swap(&mut self.psi, &mut self.psi_next);
        self.udd.iter_mut().for_each(|u| *u = 0.0);
        for (column, &q) in self.psi.iter().zip(qdd) {
            axpy(q, column, &mut self.udd);
        }
        for (body, &udd) in self.on.iter_mut().zip(&self.udd) {
            let (step, p) = (&body.step, body.predicted);
            body.y = [p[0] - step.g1[0] * udd, p[1] - step.g1[1] * udd];
            let force = body.force();
            let peaks = &mut body.peaks;
            peaks.peak_stroke = peaks.peak_stroke.max(body.y[0].abs());
            peaks.peak_force = peaks.peak_force.max(force.abs());
        }
    }
}

/// sum += mass ψψᵀ (row-major).
fn add_mass(mass: f64, psi: &[f64], sum: &mut [f64]) {
    for (row, &pj) in sum.chunks_exact_mut(psi.len()).zip(psi) {
        axpy(mass * pj, psi, row);
    }
}
