//! One step of the Social Force Model on the developed deck.
//!
//! Per unit mass, pedestrian i feels (Helbing & Molnár 1995; Helbing, Farkas & Vicsek 2000;
//! Helbing et al. 2005):
//!
//! ```text
//! dv_i/dt = (v⁰_i u_i − v_i)/τ                                               driving
//!   + Σ_j A [e^((2r + τ_a s_i − d_ij)/B) − e^((2r + τ_a s_i − d_c)/B)] w(φ_ij) n_ij   social
//!   + Σ_j (k/m_i) g(2r − d_ij) n_ij + (κ/m_i) g(2r − d_ij) Δv^t_ji t_ij            body, friction
//!   + Σ_W A_w [e^((r − d_iW)/B_w) − e^−10] n_iW + (k/m_i) g(r − d_iW) n_iW
//!         − (κ/m_i) g(r − d_iW) (v_i · t_iW) t_iW                                 edges A and C
//! w(φ) = λ + (1 − λ)(1 + cos φ)/2,   s_i = min(|v_i|, v⁰_i),   g(z) = max(z, 0)
//! ```
//!
//! n_ij is the unit vector from j to i and t_ij ⟂ n_ij; φ_ij is the bearing of j seen from
//! i's walking direction along the deck: w = 1 dead ahead and λ dead behind. This anisotropy
//! is what makes a crowd slow down at all (`crowd-model.md` §3.1). The social force acts
//! within the cutoff d_c and is shifted to vanish there; the edge force is cut off where it
//! has fallen to e⁻¹⁰ of its contact value, and d_iW is the perpendicular distance to an
//! edge, which is piecewise linear in station.
//!
//! The term τ_a s_i is a speed-dependent extent. A pedestrian needs more room ahead the faster
//! it walks, as in the GCFM's a = a_min + τ_a v (Chraibi, Seyfried & Schadschneider 2010) and
//! Seyfried et al.'s (2005) headway of 0.36 m + 1.06 s × v. In a dense crowd people walk
//! slowly and keep closer, which flattens the high-density end of the speed–density curve the
//! way Weidmann's law does. Without the term, the plain exponential is several times too
//! steep there (`crowd-model.md` §3.2: B would have to be ≈ 0.7 m).
//!
//! **Overtaking.** The desired velocity v⁰_i u_i is v⁰_i along the walking axis unless a
//! slower pedestrian is in the way. That pedestrian j is the nearest one ahead, within
//! `lookahead` of body contact, laterally nearer than 2r + `clearance` (its lane), and slower
//! than v⁰_i − `pass_margin`. Then i weighs four passing lanes: y_j ∓ (2r + `clearance` +
//! 5 cm) beside j, and one body further out. A lane must lie inside the deck edges, and nobody
//! may be alongside i in it (for the outer lanes, in the inner lane on that side either). Each
//! lane allows the speed of its slowest pedestrian ahead within the look-ahead, capped at v⁰_i.
//! i takes the lane that allows the most, if that beats following j by the margin; ties go to
//! the near lane, then to the side chosen last time, then to the nearer lane. i keeps v⁰_i along
//! the deck and adds the lateral velocity that reaches the lane by the time it draws level with
//! j, at most v⁰_i tan(`max_steer`). With no better lane, it follows j. This is the lane-change
//! incentive of MOBIL (Kesting, Treiber & Helbing 2007) applied to the desired-direction
//! choice of Moussaïd, Helbing & Theraulaz (2011). It is what lets fast walkers overtake slow
//! ones at low density instead of queueing behind them (issue 5, item 2).
//!
//! **Integration.** All pedestrians' forces are evaluated from the state at the start of the
//! step, each pedestrian's sums running over its neighbours in the cell list's fixed order. The
//! update is then sequential: v⁺ from the linearly implicit Euler step of
//! [`Kernel::velocity`], then x⁺ = x + Δt v⁺. The body, friction and near-contact social forces
//! are stiff (k/m ≈ 1600 s⁻²). Taken explicitly they made a 50 ms step blow up within a second;
//! taken implicitly they are stable at any step.
//!
//! **Neighbour search.** One pass over the cells around a pedestrian collects its neighbours
//! within the cutoff and everyone from a body behind to the end of the look-ahead who may be
//! in a passing lane; the nearest pedestrian ahead in its lane is then found in that second,
//! short list. The box is as wide as the passing lanes reach, so a pedestrian whose way is
//! blocked by a slower one weighs the lanes from the short list, without a second search of
//! the cells. The cells' contiguous runs ([`cells`](super::cells)) come with the shift across
//! the ring's seam, so the separations need no wrapping.

use super::agents::Agents;
use super::cells::{CellList, Run};
use super::geometry::{Walls, WallsAt};
use super::params::SfmParams;

/// The step pipeline: scratch buffers only; the state is passed in.
#[derive(Debug, Clone)]
pub struct Sfm {
    cells: CellList,
    /// New velocities and overtaking sides, in the cell list's sorted order.
    vx: Vec<f64>,
    vy: Vec<f64>,
    side: Vec<i8>,
    /// The neighbours within the cutoff of the pedestrian being evaluated.
    near: Vec<Near>,
    /// Who may be in its passing lanes.
    passing: Vec<Passing>,
}

/// A pedestrian whose state turned non-finite (the NaN guard).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct NonFinite {
    pub agent: usize,
}

/// How far beyond the edge of the slower pedestrian's lane one aims, m, so that the steering
/// ends once one is out of its way.
const LANE_MARGIN: f64 = 0.05;

/// A speed no pedestrian reaches, m/s: beyond it the integration has diverged.
const DIVERGED_SPEED: f64 = 20.0;

/// The edge repulsion is cut off this many ranges B_w beyond contact.
const WALL_REACH: f64 = 10.0;

/// The cell list's columns are this many to the cutoff: a neighbour search's box then takes
/// in about a quarter of a cutoff beyond its ends, where cells a cutoff long took in one.
const COLUMNS_PER_CUTOFF: f64 = 4.0;

/// Lateral half-width of the neighbour search: the cutoff, or as far as a passing lane
/// reaches (one's lane, then the far lane and a body), whichever is more, m. It is also the
/// cell list's row height, so that a search covers two or three rows.
fn search_side(p: &SfmParams) -> f64 {
    let two_r = 2.0 * p.radius;
    let lane = two_r + p.clearance;
    p.cutoff.max(lane + (lane + LANE_MARGIN + two_r) + two_r)
}

impl Sfm {
    pub fn new(walls: &Walls, params: &SfmParams) -> Self {
        Sfm {
            cells: CellList::new(
                walls,
                params.cutoff / COLUMNS_PER_CUTOFF,
                search_side(params),
            ),
            vx: Vec::new(),
            vy: Vec::new(),
            side: Vec::new(),
            near: Vec::new(),
            passing: Vec::new(),
        }
    }

    /// Advances the agents by one time step `params.dt`. Fails if any state turns non-finite.
    pub fn step(
        &mut self,
        agents: &mut Agents,
        walls: &Walls,
        params: &SfmParams,
    ) -> Result<(), NonFinite> {
        let n = agents.len();
        self.cells
            .rebuild(&agents.x, &agents.y, &agents.vx, &agents.vy);
        self.vx.resize(n, 0.0);
        self.vy.resize(n, 0.0);
        self.side.resize(n, 0);
        // Room for everyone as a neighbour, so that the search never checks for space.
        self.near.resize(n, Near::default());
        self.passing.resize(n, Passing::default());
        let kernel = Kernel::new(&self.cells, agents, walls, params);
        for p in 0..n {
            (self.vx[p], self.vy[p], self.side[p]) =
                kernel.velocity(p, &mut self.near, &mut self.passing);
        }
        let dt = params.dt;
        let (start, end) = (walls.start(), walls.end());
        let new = self.vx.iter().zip(&self.vy).zip(&self.side);
        for (&i, ((&vx, &vy), &side)) in self.cells.order.iter().zip(new) {
            let i = i as usize;
            let (x, y) = (agents.x[i] + vx * dt, agents.y[i] + vy * dt);
            agents.vx[i] = vx;
            agents.vy[i] = vy;
            agents.side[i] = side;
            agents.x[i] = x;
            agents.y[i] = y;
            // Non-finite, or faster than anyone walks or is pushed: the integration diverged.
            if !(x.is_finite()
                && y.is_finite()
                && vx * vx + vy * vy <= DIVERGED_SPEED * DIVERGED_SPEED)
            {
                return Err(NonFinite { agent: i });
            }
            if x < start || x >= end {
                agents.x[i] = walls.wrap(agents.x[i]);
                reenter(agents, i, walls, params.radius);
            }
        }
        Ok(())
    }
}

/// A pedestrian who has just left one end of the deck enters at the other. Its lateral offset
/// is kept when that place is inside the edges there and free; otherwise it takes the nearest
/// free offset (in 5 cm steps), or the nearest one inside the edges if none is free.
fn reenter(agents: &mut Agents, i: usize, walls: &Walls, r: f64) {
    let w = walls.at(agents.x[i]);
    let (lo, hi) = (w.a + r, w.c - r);
    let y = agents.y[i].clamp(lo, hi.max(lo));
    let free = |y: f64| {
        (0..agents.len()).all(|j| {
            let dx = walls.separation(agents.x[i], agents.x[j]);
            let dy = agents.y[j] - y;
            j == i || dx * dx + dy * dy >= 4.0 * r * r
        })
    };
    let step = 0.05;
    let found = (0..)
        .map(|k| k as f64 * step)
        .take_while(|&off| y - off >= lo || y + off <= hi)
        .flat_map(|off| [y - off, y + off])
        .find(|&c| (lo..=hi).contains(&c) && free(c));
    agents.y[i] = found.unwrap_or(y);
}

/// A neighbour within the cutoff: its sorted position and its separation (Δx, Δy) from the
/// pedestrian being evaluated.
#[derive(Debug, Clone, Copy, Default)]
struct Near {
    q: u32,
    dx: f64,
    dy: f64,
}

/// Someone from a body behind to the end of the look-ahead: its sorted position, how far
/// ahead it is along the walking direction of the pedestrian being evaluated, and its
/// lateral separation from that pedestrian.
#[derive(Debug, Clone, Copy, Default)]
struct Passing {
    q: u32,
    ahead: f64,
    dy: f64,
}

/// One pedestrian's sums over its neighbours: the explicit acceleration and the contact
/// Jacobians Σ k n nᵀ/m and Σ κ g t tᵀ/m, each as (xx, xy, yy).
#[derive(Default)]
struct Accum {
    pre: f64,
    shift: f64,
    k_m: f64,
    kappa_m: f64,
    fx: f64,
    fy: f64,
    stiff: [f64; 3],
    damp: [f64; 3],
    /// Σ s n nᵀ v_j over the stiffnesses: the neighbours' own motion during the step.
    pull: [f64; 2],
}

impl Accum {
    /// Adds the social, body and friction forces of the neighbours `near`.
    fn interact(&mut self, k: &Kernel, sigma: f64, vxi: f64, vyi: f64, near: &[Near]) {
        let g = k.cells;
        let lambda = k.p.anisotropy;
        for &Near { q, dx, dy } in near {
            let q = q as usize;
            let d = (dx * dx + dy * dy).sqrt();
            let inv_d = 1.0 / d;
            let (nx, ny) = (-dx * inv_d, -dy * inv_d);
            let w = lambda + (1.0 - lambda) * 0.5 * (1.0 + sigma * dx * inv_d);
            let social = (self.pre * exp(-d * k.inv_b) - self.shift) * w;
            self.fx += social * nx;
            self.fy += social * ny;
            // The repulsion stiffens as 1/B towards contact: its radial part joins J_x.
            let (vjx, vjy) = (g.vx[q], g.vy[q]);
            self.stiffen((social + self.shift * w) * k.inv_b, nx, ny, vjx, vjy);
            if d < k.two_r {
                let overlap = k.two_r - d;
                let (tx, ty) = (-ny, nx);
                let dvt = (vjx - vxi) * tx + (vjy - vyi) * ty;
                self.fx += self.k_m * overlap * nx + self.kappa_m * overlap * dvt * tx;
                self.fy += self.k_m * overlap * ny + self.kappa_m * overlap * dvt * ty;
                self.contact(nx, ny, overlap, vjx, vjy);
            }
        }
    }

    /// Adds a radial stiffness `s` (per unit mass, along n) towards a body moving at `v_j` to
    /// J_x: it acts on the separation, x_i⁺ − x_j⁺ ≈ x_i − x_j + Δt (v_i⁺ − v_j).
    fn stiffen(&mut self, s: f64, nx: f64, ny: f64, vjx: f64, vjy: f64) {
        let (xx, xy, yy) = (s * nx * nx, s * nx * ny, s * ny * ny);
        self.stiff[0] += xx;
        self.stiff[1] += xy;
        self.stiff[2] += yy;
        self.pull[0] += xx * vjx + xy * vjy;
        self.pull[1] += xy * vjx + yy * vjy;
    }

    /// Adds a contact of normal `n` and depth `overlap` with a body moving at `v_j` to the
    /// Jacobians.
    fn contact(&mut self, nx: f64, ny: f64, overlap: f64, vjx: f64, vjy: f64) {
        self.stiffen(self.k_m, nx, ny, vjx, vjy);
        let c = self.kappa_m * overlap;
        // t = (−n_y, n_x): t tᵀ = [[n_y², −n_x n_y], [−n_x n_y, n_x²]].
        self.damp[0] += c * ny * ny;
        self.damp[1] -= c * nx * ny;
        self.damp[2] += c * nx * nx;
    }
}

/// The force evaluation of one step: read-only views and the constants it needs.
struct Kernel<'a> {
    cells: &'a CellList,
    agents: &'a Agents,
    walls: &'a Walls,
    p: &'a SfmParams,
    two_r: f64,
    rc2: f64,
    inv_b: f64,
    /// A·exp(2r/B) and A·exp((2r − d_c)/B): the social force is pre · exp(−d/B) − shift.
    pre: f64,
    shift: f64,
    /// Centre-to-centre reach of the look-ahead, m.
    look: f64,
    /// Half-width of one's lane: a pedestrian ahead nearer than this laterally is in the way.
    lane: f64,
    /// Offsets of the near and far passing lanes from the slower pedestrian, m.
    near: f64,
    far: f64,
    /// Lateral half-width of the neighbour search ([`search_side`]), m.
    side: f64,
    tan_steer: f64,
    /// exp(−WALL_REACH), the edge repulsion's shift.
    wall_shift: f64,
}

impl<'a> Kernel<'a> {
    fn new(cells: &'a CellList, agents: &'a Agents, walls: &'a Walls, p: &'a SfmParams) -> Self {
        let inv_b = 1.0 / p.range;
        let two_r = 2.0 * p.radius;
        let lane = two_r + p.clearance;
        Kernel {
            cells,
            agents,
            walls,
            p,
            two_r,
            rc2: p.cutoff * p.cutoff,
            inv_b,
            pre: p.strength * (two_r * inv_b).exp(),
            shift: p.strength * ((two_r - p.cutoff) * inv_b).exp(),
            look: p.lookahead + two_r,
            lane,
            near: lane + LANE_MARGIN,
            far: lane + LANE_MARGIN + two_r,
            side: search_side(p),
            tan_steer: p.max_steer.tan(),
            wall_shift: (-WALL_REACH).exp(),
        }
    }

    /// The velocity at the end of the step and the overtaking side of the pedestrian at
    /// sorted position `p`; `near` is scratch with room for everyone.
    ///
    /// The stiff terms are taken linearly implicitly in one's own velocity and position. This is
    /// Baraff & Witkin (1998), restricted to the pedestrian's own 2 × 2 block, with the
    /// neighbours moving on at their current velocities. The stiff terms are the relaxation,
    /// the sliding friction (κ g/m up to several hundred s⁻¹), the body force (k/m ≈ 1600 s⁻²)
    /// and the radial stiffness of the social repulsion (its magnitude over B). With
    /// J_v = −I/τ − Σ κ g t tᵀ/m and J_x = −Σ_j K_j, where K_j = (k/m + f_ij/B) n nᵀ:
    /// (I − Δt J_v − Δt² J_x) v⁺ = v + Δt (a − J_v v) + Δt² Σ_j K_j v_j,
    /// where a is the explicit acceleration. Alone on the deck this is the implicit Euler step of
    /// the relaxation, v⁺ = (v + Δt v⁰ u/τ)/(1 + Δt/τ).
    ///
    /// `near` and `passing` are scratch with room for everyone.
    fn velocity(&self, p: usize, near: &mut [Near], passing: &mut [Passing]) -> (f64, f64, i8) {
        let g = self.cells;
        let prm = self.p;
        let i = g.order[p] as usize;
        let (xi, yi, vxi, vyi) = (g.x[p], g.y[p], g.vx[p], g.vy[p]);
        let sigma = self.agents.dir[i];
        let v0 = self.agents.v0[i];
        let inv_m = 1.0 / self.agents.mass[i];
        let (k_m, kappa_m) = (prm.body_stiffness * inv_m, prm.friction * inv_m);
        // The space one needs ahead grows with one's speed (up to the desired speed): the
        // bodies count τ_a·|v| larger in the exponent.
        let speed = (vxi * vxi + vyi * vyi).sqrt();
        let scale = exp(prm.speed_extent * speed.min(v0) * self.inv_b);
        let mut acc = Accum {
            pre: self.pre * scale,
            shift: self.shift * scale,
            k_m,
            kappa_m,
            ..Accum::default()
        };
        // One branch-free pass over the contiguous runs of the cells around i: the neighbours
        // within the cutoff go to `near`, and who may be in a passing lane (from a body behind
        // to the end of the look-ahead) to `passing`.
        let mut m = 0;
        let mut a = 0;
        let reach = prm.cutoff;
        let (back, front) = if sigma > 0.0 {
            (reach, reach.max(self.look))
        } else {
            (reach.max(self.look), reach)
        };
        for Run { range, shift } in g.cover(xi, yi, back, front, self.side) {
            // The run holding i itself is scanned on either side of it, so that the pass needs
            // no test for i.
            let (before, after) = if range.contains(&p) {
                (range.start..p, p + 1..range.end)
            } else {
                (range.clone(), range.end..range.end)
            };
            for part in [before, after] {
                let first = part.start;
                for (k, (&xq, &yq)) in g.x[part.clone()].iter().zip(&g.y[part]).enumerate() {
                    let q = (first + k) as u32;
                    let dx = (xq - xi) + shift;
                    let dy = yq - yi;
                    let ahead = sigma * dx;
                    near[m] = Near { q, dx, dy };
                    m += (dx * dx + dy * dy < self.rc2) as usize;
                    passing[a] = Passing { q, ahead, dy };
                    a += ((ahead >= -self.two_r) & (ahead <= self.look)) as usize;
                }
            }
        }
        // The nearest pedestrian ahead in one's lane within the look-ahead, the first in the
        // pass's order among equals.
        let (mut lead, mut lead_ahead) = (usize::MAX, self.look);
        for &Passing { q, ahead, dy } in &passing[..a] {
            let closer = (ahead > 0.0) & (ahead < lead_ahead) & (dy.abs() < self.lane);
            lead_ahead = if closer { ahead } else { lead_ahead };
            lead = if closer { q as usize } else { lead };
        }
        acc.interact(self, sigma, vxi, vyi, &near[..m]);
        // Deck edges A (below) and C (above), at their perpendicular distances.
        let w = self.walls.at(xi);
        for (d, nx, ny) in [
            ((yi - w.a) * w.norm_a, -w.slope_a * w.norm_a, w.norm_a),
            ((w.c - yi) * w.norm_c, w.slope_c * w.norm_c, -w.norm_c),
        ] {
            // Cut off where it has fallen to e⁻¹⁰ of its contact value, shifted to vanish there.
            let z = (prm.radius - d) / prm.wall_range;
            let mut f = if z > -WALL_REACH {
                prm.wall_strength * (exp(z) - self.wall_shift)
            } else {
                0.0
            };
            let mut ft = 0.0;
            if d < prm.radius {
                let overlap = prm.radius - d;
                f += k_m * overlap;
                ft = -kappa_m * overlap * (vxi * -ny + vyi * nx);
                acc.contact(nx, ny, overlap, 0.0, 0.0);
            }
            acc.fx += f * nx - ft * ny;
            acc.fy += f * ny + ft * nx;
        }
        let (ux, uy, side) = if lead == usize::MAX {
            (sigma, 0.0, 0)
        } else {
            self.overtake(p, i, v0, (lead, lead_ahead), &w, &passing[..a])
        };
        let Accum {
            fx,
            fy,
            stiff,
            damp,
            pull,
            ..
        } = acc;
        let fx = fx + (v0 * ux - vxi) / prm.tau;
        let fy = fy + (v0 * uy - vyi) / prm.tau;
        // (I − Δt J_v − Δt² J_x) v⁺ = v + Δt (a − J_v v), solved by Cramer's rule.
        let dt = prm.dt;
        let relax = dt / prm.tau;
        let m = [
            1.0 + relax + dt * damp[0] + dt * dt * stiff[0],
            dt * damp[1] + dt * dt * stiff[1],
            1.0 + relax + dt * damp[2] + dt * dt * stiff[2],
        ];
        let rx =
            vxi + dt * fx + relax * vxi + dt * (damp[0] * vxi + damp[1] * vyi) + dt * dt * pull[0];
        let ry =
            vyi + dt * fy + relax * vyi + dt * (damp[1] * vxi + damp[2] * vyi) + dt * dt * pull[1];
        let det = m[0] * m[2] - m[1] * m[1];
        (
            (m[2] * rx - m[1] * ry) / det,
            (m[0] * ry - m[1] * rx) / det,
            side,
        )
    }

    /// The desired velocity per unit desired speed, and the overtaking side, of pedestrian
    /// `i` (sorted position `p`) whose nearest pedestrian ahead in its lane is `j`, `ahead`
    /// metres ahead; `passing` holds everyone from a body behind to the end of the look-ahead
    /// within the reach of the passing lanes.
    fn overtake(
        &self,
        p: usize,
        i: usize,
        v0: f64,
        (j, ahead): (usize, f64),
        w: &WallsAt,
        passing: &[Passing],
    ) -> (f64, f64, i8) {
        let g = self.cells;
        let prm = self.p;
        let sigma = self.agents.dir[i];
        let memory = self.agents.side[i];
        let u_lead = sigma * g.vx[j];
        if u_lead >= v0 - prm.pass_margin {
            return (sigma, 0.0, memory);
        }
        let yi = g.y[p];
        let two_r = self.two_r;
        // Passing lanes: beside the slower pedestrian towards A and C, then one body further
        // out; each allows the speed of its slowest pedestrian ahead, or one's own desired
        // speed, and someone alongside closes it. (The slower pedestrian itself is never in
        // them: they are more than a body away from it.)
        let yj = g.y[j];
        let lanes = [yj - self.near, yj + self.near, yj - self.far, yj + self.far];
        let mut speed = lanes.map(|y| {
            if y - prm.radius >= w.a && y + prm.radius <= w.c {
                v0
            } else {
                f64::NEG_INFINITY
            }
        });
        // Who is in a lane, from a body behind to the end of the look-ahead: the slowest
        // speed along one's walking direction ahead, −∞ (closed) for someone alongside.
        for &Passing { q, ahead, .. } in passing {
            let q = q as usize;
            let u = if ahead <= two_r {
                f64::NEG_INFINITY
            } else {
                sigma * g.vx[q]
            };
            let yq = g.y[q];
            // The slower of the lane's speed so far and u if q is in the lane: a minimum,
            // which the compiler takes two lanes at a time.
            for (s, y) in speed.iter_mut().zip(lanes) {
                let c = if (yq - y).abs() < two_r {
                    u
                } else {
                    f64::INFINITY
                };
                *s = if c < *s { c } else { *s };
            }
        }
        // A far lane is reached through the near one on its side: no one may be alongside there.
        for k in 0..2 {
            if speed[k] == f64::NEG_INFINITY {
                speed[k + 2] = f64::NEG_INFINITY;
            }
        }
        // The fastest lane that beats following by the margin; among equals the near lane,
        // then the side chosen last time, then the nearer lane. Someone coming the other way
        // is passed keeping to the right (towards A when walking up the stations, towards C
        // walking down) whenever a lane there beats following: the convention that sorts a
        // counter-flow into lanes (Helbing & Molnár 1995).
        let oncoming = self.agents.dir[g.order[j] as usize] != sigma;
        let right = if sigma > 0.0 { 0 } else { 1 };
        let key = |k: usize| {
            let toward = if k.is_multiple_of(2) { -1 } else { 1 };
            let keep_right = oncoming && k % 2 == right;
            (
                keep_right,
                speed[k],
                k < 2,
                toward == memory,
                -(lanes[k] - yi).abs(),
            )
        };
        let Some(best) = (0..4)
            .filter(|&k| speed[k] > u_lead + prm.pass_margin)
            .max_by(|&a, &b| {
                key(a)
                    .partial_cmp(&key(b))
                    .unwrap_or(std::cmp::Ordering::Equal)
            })
        else {
            return (sigma, 0.0, memory);
        };
        // Keep one's desired speed along the deck and add the lateral velocity that reaches
        // the lane when drawing level with the slower pedestrian, at most tan(max_steer) v⁰.
        let dy = lanes[best] - yi;
        let slope = (dy.abs() / (ahead - two_r).max(prm.radius)).min(self.tan_steer);
        (
            sigma,
            slope * dy.signum(),
            if best.is_multiple_of(2) { -1 } else { 1 },
        )
    }
}

/// e^x to 1e-15 relative, by pure arithmetic: faster than the C library's `exp` and the same
/// on every platform, so the forces are reproducible bit for bit across machines.
///
/// x = (16 k + j) ln 2 / 16 + r with |r| ≤ ln 2 / 32; e^x = 2^k · 2^(j/16) · e^r, e^r by its
/// Taylor series to r⁶/6! (truncation below 5e-16 relative) evaluated in Estrin's scheme.
/// Arguments are clamped to [−700, 700], beyond which no force of the model reaches.
#[inline]
fn exp(x: f64) -> f64 {
    const ROUND: f64 = 6_755_399_441_055_744.0; // 1.5 · 2⁵², rounds to the nearest integer
    // ln 2 / 16 split (fdlibm's ln 2 halves over 16) so that n · HI is exact for |n| < 2²¹.
    const LN2_16_HI: f64 = 6.931_471_803_691_238e-1 / 16.0;
    const LN2_16_LO: f64 = 1.908_214_929_270_587_7e-10 / 16.0;
    const TWO_J16: [f64; 16] = [
        1.0,
        1.044_273_782_427_413_8,
        1.090_507_732_665_257_7,
        1.138_788_634_756_691_6,
        1.189_207_115_002_721,
        1.241_857_812_073_484,
        1.296_839_554_651_009_6,
        1.354_255_546_936_892_7,
        std::f64::consts::SQRT_2,
        1.476_826_145_939_499_3,
        1.542_210_825_407_940_7,
        1.610_490_331_949_254_3,
        1.681_792_830_507_429,
        1.756_252_160_373_299_5,
        1.834_008_086_409_342_4,
        1.915_206_561_397_147_4,
    ];
    let x = x.clamp(-700.0, 700.0);
    let rounded = x * (16.0 * std::f64::consts::LOG2_E) + ROUND;
    let n = rounded - ROUND;
    let r = (x - n * LN2_16_HI) - n * LN2_16_LO;
    // ROUND + n has ROUND's exponent (|n| < 2¹⁵ ≪ 2⁵¹), so n is the difference of their bits:
    // no saturating float-to-integer conversion.
    let n = rounded.to_bits() as i64 - ROUND.to_bits() as i64;
    let (k, j) = (n >> 4, (n & 15) as usize);
    let r2 = r * r;
    const C3: f64 = 1.0 / 6.0;
    const C4: f64 = 1.0 / 24.0;
    const C5: f64 = 1.0 / 120.0;
    const C6: f64 = 1.0 / 720.0;
    let p = (1.0 + r) + r2 * ((0.5 + r * C3) + r2 * ((C4 + r * C5) + r2 * C6));
    p * TWO_J16[j] * f64::from_bits(((k + 1023) as u64) << 52)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solve::crowd::Population;
    use crate::solve::crowd_study::JobId;

    #[test]
    fn the_arithmetic_exponential_matches_the_library_one() {
        for k in -70_000..=10_000 {
            let x = k as f64 * 1e-2 + 0.003_7;
            let rel = (exp(x) - x.exp()).abs() / x.exp();
            assert!(rel < 4e-15, "exp({x}): {rel:e}");
        }
        assert_eq!(exp(0.0), 1.0);
        assert_eq!(exp(-1e9), (-700f64).exp());
    }

    fn walker(x: f64, y: f64, v0: f64) -> Agents {
        Agents {
            x: vec![x],
            y: vec![y],
            vx: vec![0.0],
            vy: vec![0.0],
            v0: vec![v0],
            dir: vec![1.0],
            mass: vec![75.0],
            side: vec![0],
        }
    }

    fn push(a: &mut Agents, x: f64, y: f64, v0: f64) {
        a.x.push(x);
        a.y.push(y);
        a.vx.push(v0);
        a.vy.push(0.0);
        a.v0.push(v0);
        a.dir.push(1.0);
        a.mass.push(75.0);
        a.side.push(0);
    }

    #[test]
    fn a_lone_walker_relaxes_to_its_desired_speed_with_time_constant_tau() {
        // On the centreline of a wide deck the edge forces are below 1e-30 m/s²: the motion is
        // dv/dt = (v⁰ − v)/τ, whose implicit Euler solution is v_n = v⁰ (1 − (1 + Δt/τ)^−n).
        let walls = Walls::rectangle(100.0, 20.0);
        let params = SfmParams::default();
        let mut a = walker(0.0, 0.0, 1.3);
        let mut sfm = Sfm::new(&walls, &params);
        let n = 20;
        for _ in 0..n {
            sfm.step(&mut a, &walls, &params).unwrap();
        }
        let discrete = 1.3 * (1.0 - (1.0 + params.dt / params.tau).powi(-n));
        assert!(
            (a.vx[0] - discrete).abs() < 1e-12,
            "{} vs {discrete}",
            a.vx[0]
        );
        assert_eq!(a.vy[0], 0.0);
        // And it converges to the continuous solution at first order in Δt.
        let t = n as f64 * params.dt;
        let exact = 1.3 * (1.0 - (-t / params.tau).exp());
        let mut errors = vec![];
        for halvings in 0..3 {
            let p = SfmParams {
                dt: params.dt / f64::from(1 << halvings),
                ..params
            };
            let mut a = walker(0.0, 0.0, 1.3);
            let mut sfm = Sfm::new(&walls, &p);
            for _ in 0..(n << halvings) {
                sfm.step(&mut a, &walls, &p).unwrap();
            }
            errors.push((a.vx[0] - exact).abs());
        }
        for e in errors.windows(2) {
            let ratio = e[0] / e[1];
            assert!((ratio - 2.0).abs() < 0.1, "error ratio {ratio}");
        }
    }

    #[test]
    fn an_edge_pushes_a_walker_away_and_the_centreline_is_an_equilibrium() {
        let walls = Walls::rectangle(100.0, 3.0);
        let params = SfmParams::default();
        let mut sfm = Sfm::new(&walls, &params);
        let mut a = walker(0.0, 0.0, 1.3);
        push(&mut a, 50.0, 1.25, 1.3);
        for _ in 0..200 {
            sfm.step(&mut a, &walls, &params).unwrap();
        }
        assert!(a.y[0].abs() < 1e-12);
        // 5 cm from edge C the walker is pushed in, and settles where the repulsion has died
        // away: A_w exp((r − d)/B_w) < 1e-3 m/s² beyond d = r + B_w ln(5000).
        assert!(a.y[1] < 1.25);
        let d = 1.5 - a.y[1];
        assert!(d > params.radius && d < 1.0, "{d}");
    }

    #[test]
    fn a_faster_walker_overtakes_a_slower_one_without_losing_speed() {
        let walls = Walls::rectangle(200.0, 3.5);
        let params = SfmParams::default();
        let mut sfm = Sfm::new(&walls, &params);
        let mut a = walker(10.0, 0.0, 1.6);
        a.vx[0] = 1.6;
        push(&mut a, 15.0, 0.0, 1.1);
        let steps = (30.0 / params.dt) as usize;
        let mut travelled = 0.0;
        for _ in 0..steps {
            sfm.step(&mut a, &walls, &params).unwrap();
            travelled += a.vx[0] * params.dt;
        }
        let mean = travelled / (steps as f64 * params.dt);
        assert!(a.x[0] > a.x[1] + 5.0, "the fast walker is still behind");
        assert!(mean > 0.98 * 1.6, "mean speed {mean}");
        assert!((a.vx[1] - 1.1).abs() < 0.01);
    }

    #[test]
    fn without_anisotropy_or_steering_the_crowd_walks_at_its_mean_desired_speed() {
        // With λ = 1 and no speed-dependent extent the pair forces are reciprocal.
        // crowd-model.md §3.1: reciprocal pair forces cancel, so with walls parallel to the
        // flow and a ring, d⟨v⟩/dt = (⟨v⁰⟩ − ⟨v⟩)/τ (up to the rare contact forces, which are
        // reciprocal as forces but not as accelerations).
        let walls = Walls::rectangle(83.0, 3.5);
        let params = SfmParams {
            anisotropy: 1.0,
            speed_extent: 0.0,
            max_steer: 0.0,
            ..SfmParams::default()
        };
        let job = JobId {
            case: 0,
            density: 0,
            run: 0,
        };
        let n = (1.0 * walls.area()).round() as usize;
        let mut a =
            Agents::populate(&walls, n, &Population::paper(), &params, &mut job.rng(3)).unwrap();
        let mut sfm = Sfm::new(&walls, &params);
        let mut sum = 0.0;
        let steps = (40.0 / params.dt) as usize;
        for k in 0..steps {
            sfm.step(&mut a, &walls, &params).unwrap();
            if k >= steps / 2 {
                sum += a.vx.iter().sum::<f64>();
            }
        }
        let mean = sum / (n * (steps - steps / 2)) as f64;
        let mean_v0 = a.v0.iter().sum::<f64>() / n as f64;
        assert!((mean / mean_v0 - 1.0).abs() < 0.005, "{mean} vs {mean_v0}");
    }

    #[test]
    fn leavers_reenter_at_the_start_keeping_their_offset() {
        let walls = Walls::rectangle(20.0, 3.0);
        let params = SfmParams::default();
        let mut sfm = Sfm::new(&walls, &params);
        let mut a = walker(19.99, 0.7, 1.3);
        a.vx[0] = 1.3;
        sfm.step(&mut a, &walls, &params).unwrap();
        assert!(a.x[0] < 0.1 && a.x[0] >= 0.0, "{}", a.x[0]);
        assert!((a.y[0] - 0.7).abs() < 1e-3);
    }

    #[test]
    fn a_leaver_finding_its_place_taken_moves_to_the_nearest_free_offset() {
        // The deck is narrower at its start than at its end, so the leaver's offset is taken.
        let walls = Walls::new(vec![0.0, 20.0], vec![-1.0, -2.0], vec![1.0, 2.0]);
        let params = SfmParams::default();
        let mut a = walker(19.99, 1.7, 1.3);
        a.vx[0] = 1.3;
        push(&mut a, 0.05, 0.8, 0.0);
        reenter_after_step(&mut a, &walls, &params);
        let dx = walls.separation(a.x[0], a.x[1]);
        let d = dx.hypot(a.y[0] - a.y[1]);
        assert!(d >= 2.0 * params.radius, "overlap: {d}");
        assert!(a.y[0] + params.radius <= 1.0 + 1e-12);
    }

    fn reenter_after_step(a: &mut Agents, walls: &Walls, params: &SfmParams) {
        a.x[0] = walls.wrap(a.x[0] + a.vx[0] * params.dt);
        reenter(a, 0, walls, params.radius);
    }

    #[test]
    fn a_diverging_state_is_reported_with_its_pedestrian() {
        let walls = Walls::rectangle(20.0, 3.0);
        let params = SfmParams::default();
        let mut sfm = Sfm::new(&walls, &params);
        let mut a = walker(1.0, 0.0, 1.3);
        push(&mut a, 5.0, 0.0, 1.3);
        a.vy[1] = f64::NAN;
        assert_eq!(
            sfm.step(&mut a, &walls, &params),
            Err(NonFinite { agent: 1 })
        );
    }
}
