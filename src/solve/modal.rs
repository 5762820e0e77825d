//! Modal forces from a list of footfalls, on a time grid: the bending force P_j (Eq. 7) and
//! the coupled force R_j (Eq. 15), each per unit modal mass (M_j, Eq. 3; M*_j, Eq. 13) so that
//! they drive the oscillators of [`crate::solve::sdof`] directly.
//!
//! Each footfall i weighs its Li et al. force P_i(t) (Eq. 4) by the mode shape at its own
//! station, interpolated linearly between sections: φ_w,j,i for P_j, and φ_w,j,i + φ_θ,j,i d_i
//! for R_j, d_i being its moment arm about G. The work is footfall by footfall over the nodes
//! of its contact only, so it costs O(footfalls × contact nodes), never O(footfalls × nodes).

use std::sync::atomic::AtomicBool;

use crate::model::{Deck, Mode};
use crate::solve::grid::TimeGrid;
use crate::solve::load::Footfall;
use crate::solve::load::footfall::Gait;
use crate::solve::{SolveError, check_cancel};

/// Footfalls assembled between two looks at the cancel flag: a few milliseconds of work in
/// a debug build even with many modes and a fine grid.
const FOOTFALLS_PER_CHECK: usize = 64;

/// The modal forces per unit modal mass at every node of a grid, one array per mode.
#[derive(Debug, Clone, PartialEq)]
pub struct ModalForces {
    /// P_j / M_j (Eq. 3 and 7); `None` for a mode with φ_w ≡ 0 (pure torsion, M_j = 0), which
    /// the bending framework cannot see, or when the bending forces were not asked for.
    pub bending: Vec<Option<Vec<f64>>>,
    /// R_j / M*_j (Eq. 13 and 15); `None` when the coupled forces were not asked for.
    pub coupled: Vec<Option<Vec<f64>>>,
}

/// Which of the two modal forces to assemble.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Frameworks {
    pub bending: bool,
    pub coupled: bool,
}

/// Assembles the modal forces of `footfalls` on `grid`. Footfalls may start before the grid
/// (only the part of their contact inside it counts) and may come in any order. `cancel`,
/// looked at every 64 footfalls, stops it with [`SolveError::Cancelled`].
pub fn modal_forces(
    deck: &Deck,
    modes: &[Mode],
    footfalls: &[Footfall],
    grid: &TimeGrid,
    which: Frameworks,
    cancel: Option<&AtomicBool>,
) -> Result<ModalForces, SolveError> {
    let nodes = grid.len();
    let mut bending: Vec<Option<Vec<f64>>> = modes
        .iter()
        .map(|m| (which.bending && m.modal_mass(deck) > 0.0).then(|| vec![0.0; nodes]))
        .collect();
    let mut coupled: Vec<Option<Vec<f64>>> = modes
        .iter()
        .map(|_| which.coupled.then(|| vec![0.0; nodes]))
        .collect();
    let inverse_mass: Vec<(f64, f64)> = modes
        .iter()
        .map(|m| (1.0 / m.modal_mass(deck), 1.0 / m.coupled_modal_mass(deck)))
        .collect();

    let mut sampler = Sampler::default();
    for (i, footfall) in footfalls.iter().enumerate() {
        if i % FOOTFALLS_PER_CHECK == 0 {
            check_cancel(cancel)?;
        }
        let Some((first, samples)) = sampler.sample(footfall, grid) else {
            continue;
        };
        let at = deck.locate(footfall.station);
        for (j, mode) in modes.iter().enumerate() {
            let phi_w = at.of(&mode.phi_w);
            if let Some(force) = &mut bending[j] {
                add_scaled(&mut force[first..], samples, phi_w * inverse_mass[j].0);
            }
            if let Some(force) = &mut coupled[j] {
                let weight = phi_w + at.of(&mode.phi_theta) * footfall.arm;
                add_scaled(&mut force[first..], samples, weight * inverse_mass[j].1);
            }
        }
    }
    Ok(ModalForces { bending, coupled })
}

/// `out[k] += scale · samples[k]`.
fn add_scaled(out: &mut [f64], samples: &[f64], scale: f64) {
    for (o, s) in out.iter_mut().zip(samples) {
        *o += scale * s;
    }
}

/// Samples one footfall's force on the nodes of its contact, reusing the previous footfall's
/// samples when it has the same gait and weight and its nodes fall at the same instants of its
/// contact (every interior footfall of a steady walker on its corner grid).
#[derive(Debug, Default)]
struct Sampler {
    gait: Option<Gait>,
    weight: f64,
    /// The runs of equal steps that the last sampled contact spans.
    segments: Vec<Segment>,
    scratch: Vec<Segment>,
    samples: Vec<f64>,
    /// The run of the first contact node of the last footfall: where the next search starts.
    run: usize,
}

/// Runs walked from the hint before [`search`] looks for the run by bisection.
const RUN_WALK: usize = 4;

/// The first node of `grid` at which `before` turns false, like
/// `grid.times.partition_point(before)`, where `before(t)` is `t < x` or `t <= x`. It is
/// looked for from the run `*run` (footfalls mostly come in time order, a few runs apart on a
/// corner grid), which is set to the run found: the first whose last node is not before.
/// Within that run the nodes are equally spaced, so the node is x's place by the step,
/// corrected node by node for rounding; a galloping search over the nodes made a chain of
/// dependent loads out of every look-up.
fn search(grid: &TimeGrid, run: &mut usize, x: f64, before: impl Fn(f64) -> bool) -> usize {
    let (times, runs) = (&grid.times, &grid.runs);
    let after = |r: usize| !before(times[runs[r].first + runs[r].steps]);
    let hint = (*run).min(runs.len() - 1);
    let near = (hint..runs.len().min(hint + RUN_WALK)).find(|&r| after(r));
    let r = match near {
        Some(r) if r == 0 || !after(r - 1) => r,
        _ => runs.partition_point(|run| before(times[run.first + run.steps])),
    };
    if r == runs.len() {
        return times.len();
    }
    *run = r;
    let super::grid::Run { first, steps, h } = runs[r];
    let guess = ((x - times[first]) / h).clamp(0.0, steps as f64) as usize;
    let mut node = first + guess;
    while node > first && !before(times[node - 1]) {
        node -= 1;
    }
    // Ends at the latest at the run's last node, which is not before.
    while before(times[node]) {
        node += 1;
    }
    node
}

/// The nodes of a contact inside one run: `nodes` nodes `h` apart, the first at contact
/// time `tau`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Segment {
    h: f64,
    nodes: usize,
    tau: f64,
}

impl Segment {
    fn same_as(&self, other: &Segment) -> bool {
        self.h == other.h && self.nodes == other.nodes && (self.tau - other.tau).abs() <= 1e-12
    }
}

impl Sampler {
    /// The index of the first node in contact and the force at it and the following nodes
    /// of the contact; `None` when the contact misses the grid.
    fn sample(&mut self, footfall: &Footfall, grid: &TimeGrid) -> Option<(usize, &[f64])> {
        if self.gait.is_none_or(|g| g.pacing != footfall.pacing) {
            self.gait = Some(Gait::new(footfall.pacing));
            self.segments.clear();
        }
        let gait = self.gait.expect("set above");
        let times = &grid.times;
        // Nodes within rounding of heel strike or toe-off belong to the contact (P_i = 0 there).
        let slack = 1e-9;
        let mut run = self.run;
        let first = search(grid, &mut run, footfall.time - slack, |t| {
            t < footfall.time - slack
        });
        self.run = run;
        let contact_end = footfall.time + gait.contact + slack;
        let end = search(grid, &mut run, contact_end, |t| t <= contact_end);
        if first >= end {
            return None;
        }
        // Within a run the nodes are equally spaced.
        self.scratch.clear();
        let mut node = first;
        let mut run_index = self.run;
        while node < end {
            while run_index + 1 < grid.runs.len() && grid.runs[run_index + 1].first <= node {
                run_index += 1;
            }
            let run = grid.runs[run_index];
            let upto = end.min(run.first + run.steps + 1);
            self.scratch.push(Segment {
                h: run.h,
                nodes: upto - node,
                tau: times[node] - footfall.time,
            });
            node = upto;
        }
        let same = self.weight == footfall.weight
            && self.segments.len() == self.scratch.len()
            && self
                .segments
                .iter()
                .zip(&self.scratch)
                .all(|(a, b)| a.same_as(b));
        if !same {
            self.weight = footfall.weight;
            std::mem::swap(&mut self.segments, &mut self.scratch);
            self.samples.resize(end - first, 0.0);
            let mut at = 0;
            for segment in &self.segments {
                let out = &mut self.samples[at..at + segment.nodes];
                gait.sample(footfall.weight, segment.tau, segment.h, out);
                at += segment.nodes;
            }
        }
        Some((first, &self.samples))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solve::testing::{sine_mode, uniform_deck};

    /// Brute force: P_j(t) = Σ_i φ_w(s_i) P_i(t − t_i) and R_j with φ_θ d_i, per unit mass.
    fn direct(deck: &Deck, mode: &Mode, footfalls: &[Footfall], t: f64) -> (f64, f64) {
        let (mut p, mut r) = (0.0, 0.0);
        for f in footfalls {
            let force = Gait::new(f.pacing).force(f.weight, t - f.time);
            let at = deck.locate(f.station);
            p += at.of(&mode.phi_w) * force;
            r += (at.of(&mode.phi_w) + at.of(&mode.phi_theta) * f.arm) * force;
        }
        (p / mode.modal_mass(deck), r / mode.coupled_modal_mass(deck))
    }

    #[test]
    fn crowd_like_footfalls_on_a_uniform_grid_match_the_direct_sum() {
        let deck = uniform_deck(30.0, 11, 900.0, 700.0, (-1.5, 1.5));
        let mode = sine_mode(&deck, 2.5, 0.01, 0.2);
        // Arbitrary times, pacings, weights, arms, out of order, some before the grid.
        let footfalls: Vec<Footfall> = (0..60)
            .map(|i| {
                let x = i as f64;
                Footfall {
                    time: 9.5 + (x * 0.618_034).fract() * 4.0,
                    station: (x * 0.414_214).fract() * 30.0,
                    arm: (x * 0.732_05).fract() * 3.0 - 1.5,
                    pacing: 1.5 + (x * 0.302_775).fract(),
                    weight: 500.0 + 10.0 * x,
                }
            })
            .collect();
        let grid = TimeGrid::uniform(10.0, 14.0, 0.004);
        let both = Frameworks {
            bending: true,
            coupled: true,
        };
        let modes = std::slice::from_ref(&mode);
        let forces = modal_forces(&deck, modes, &footfalls, &grid, both, None).unwrap();
        let (p, r) = (
            forces.bending[0].as_ref().unwrap(),
            forces.coupled[0].as_ref().unwrap(),
        );
        let scale = p.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        for (n, &t) in grid.times.iter().enumerate() {
            let (dp, dr) = direct(&deck, &mode, &footfalls, t);
            assert!(
                (p[n] - dp).abs() < 1e-10 * scale,
                "P at {t}: {} vs {dp}",
                p[n]
            );
            assert!(
                (r[n] - dr).abs() < 1e-10 * scale,
                "R at {t}: {} vs {dr}",
                r[n]
            );
        }
    }

    #[test]
    fn the_run_search_finds_what_partition_point_finds() {
        // A corner grid with runs of unequal steps, and a uniform one; thresholds on nodes,
        // within rounding of them, between them and outside the grid, from every kind of hint.
        let corners: Vec<f64> = (1..40)
            .map(|i| i as f64 * 0.261_8 + 0.07 * (i % 3) as f64)
            .collect();
        let grids = [
            TimeGrid::with_corners(0.0, 11.0, corners, 0.005),
            TimeGrid::uniform(3.0, 9.0, 0.004),
        ];
        for grid in &grids {
            let (start, end) = (grid.times[0], grid.times[grid.len() - 1]);
            let mut xs: Vec<f64> = (0..500)
                .map(|i| start - 0.5 + (end - start + 1.0) * (i as f64 * 0.618_034).fract())
                .collect();
            xs.extend(
                grid.times
                    .iter()
                    .step_by(37)
                    .flat_map(|&t| [t, t - 1e-9, t + 1e-9]),
            );
            for (i, &x) in xs.iter().enumerate() {
                for hint in [0, i % grid.runs.len(), grid.runs.len() - 1, usize::MAX] {
                    let mut run = hint;
                    let strict = search(grid, &mut run, x, |t| t < x);
                    assert_eq!(
                        strict,
                        grid.times.partition_point(|&t| t < x),
                        "{x} < from {hint}"
                    );
                    let mut run = hint;
                    let loose = search(grid, &mut run, x, |t| t <= x);
                    assert_eq!(
                        loose,
                        grid.times.partition_point(|&t| t <= x),
                        "{x} <= from {hint}"
                    );
                }
            }
        }
    }

    #[test]
    fn a_pure_torsion_mode_has_no_bending_force() {
        let deck = uniform_deck(10.0, 3, 900.0, 700.0, (-1.5, 1.5));
        let mut mode = sine_mode(&deck, 2.5, 0.01, 0.0);
        mode.phi_theta = mode.phi_w.clone();
        mode.phi_w = vec![0.0; 3];
        let footfall = Footfall {
            time: 0.0,
            station: 5.0,
            arm: 1.0,
            pacing: 2.0,
            weight: 700.0,
        };
        let grid = TimeGrid::uniform(0.0, 1.0, 0.01);
        let both = Frameworks {
            bending: true,
            coupled: true,
        };
        let forces = modal_forces(&deck, &[mode], &[footfall], &grid, both, None).unwrap();
        assert!(forces.bending[0].is_none());
        assert!(forces.coupled[0].as_ref().unwrap().iter().any(|&r| r > 0.0));
    }
}
