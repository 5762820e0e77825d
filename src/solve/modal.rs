//! Modal forces from a list of footfalls, on a time grid: the bending force P_j (Eq. 7) and
//! the coupled force R_j (Eq. 15), each per unit modal mass (M_j, Eq. 3; M*_j, Eq. 13) so that
//! they drive the oscillators of [`crate::solve::sdof`] directly.
//!
//! Each footfall i weighs its Li et al. force P_i(t) (Eq. 4) by the mode shape at its own
//! station, interpolated linearly between sections: φ_w,j,i for P_j, and φ_w,j,i + φ_θ,j,i d_i
//! for R_j, d_i being its moment arm about G. The work is footfall by footfall over the nodes
//! of its contact only, so it costs O(footfalls × contact nodes), never O(footfalls × nodes).

use crate::model::{Deck, Mode};
use crate::solve::grid::TimeGrid;
use crate::solve::load::Footfall;
use crate::solve::load::footfall::Gait;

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
/// (only the part of their contact inside it counts) and may come in any order.
pub fn modal_forces(
    deck: &Deck,
    modes: &[Mode],
    footfalls: &[Footfall],
    grid: &TimeGrid,
    which: Frameworks,
) -> ModalForces {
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
    for footfall in footfalls {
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
    ModalForces { bending, coupled }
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
    /// The first contact node of the last footfall: where the next search starts.
    first: usize,
}

/// The first index at which `before` turns false in the sorted `values`, like
/// `partition_point`, found by galloping from `hint` (footfalls mostly come in time order).
fn search(values: &[f64], hint: usize, before: impl Fn(f64) -> bool) -> usize {
    let hint = hint.min(values.len());
    if hint > 0 && !before(values[hint - 1]) {
        return values[..hint].partition_point(|&v| before(v));
    }
    let mut width = 1;
    let mut low = hint;
    while low + width < values.len() && before(values[low + width]) {
        low += width;
        width *= 2;
    }
    let high = (low + width).min(values.len());
    low + values[low..high].partition_point(|&v| before(v))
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
        let first = search(times, self.first, |t| t < footfall.time - slack);
        let end = search(times, first, |t| t <= footfall.time + gait.contact + slack);
        self.first = first;
        if first >= end {
            return None;
        }
        // Within a run the nodes are equally spaced.
        self.scratch.clear();
        let mut node = first;
        let mut run_index = grid.run_of_step(first).min(grid.runs.len() - 1);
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
