//! Time grids for the modal integration: runs of equal steps.
//!
//! A single walker's force has corners at every heel strike and toe-off, and its peaks often
//! sit on one, so [`TimeGrid::with_corners`] puts those instants on the grid and splits every
//! interval between them into equal sub-steps no longer than the largest step allowed. A crowd
//! has too many corners for that to pay, and uses [`TimeGrid::uniform`] instead.

use serde::Serialize;

use crate::solve::load::Footfall;
use crate::solve::load::footfall::contact_time;

/// Corners closer than this are one corner, s.
const CORNER_TOLERANCE: f64 = 1e-9;

/// On a corner grid, step lengths are rounded to a multiple of the largest step over this
/// (2⁴⁰), so that intervals of the same nominal length split into bit-identical steps and
/// share one set of step coefficients; a relative change of 1e-12 in a step is far below
/// anything the integration can resolve.
const STEP_RESOLUTION: f64 = (1u64 << 40) as f64;

/// A run of equal steps: nodes `first` … `first + steps`, each `h` apart.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Run {
    /// Index of the node the run starts at.
    pub first: usize,
    /// Number of steps in the run (≥ 1).
    pub steps: usize,
    /// The step length, s (on a corner grid rounded as `STEP_RESOLUTION` says).
    pub h: f64,
}

/// Node times of a record and the runs of equal steps between them.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TimeGrid {
    /// Node times, s, strictly increasing, from the start of the record to its end.
    pub times: Vec<f64>,
    /// The runs, in time order, covering every step exactly once.
    pub runs: Vec<Run>,
}

impl TimeGrid {
    /// A grid from `start` to `end` with every corner in between on a node, and each interval
    /// between consecutive corners split into the fewest equal steps no longer than `max_step`.
    pub fn with_corners(
        start: f64,
        end: f64,
        corners: impl IntoIterator<Item = f64>,
        max_step: f64,
    ) -> TimeGrid {
        let mut cuts: Vec<f64> = corners
            .into_iter()
            .filter(|&t| t > start + CORNER_TOLERANCE && t < end - CORNER_TOLERANCE)
            .collect();
        cuts.sort_by(f64::total_cmp);
        cuts.dedup_by(|b, a| *b - *a < CORNER_TOLERANCE);
        cuts.insert(0, start);
        cuts.push(end);

        let mut grid = TimeGrid {
            times: Vec::with_capacity(((end - start) / max_step) as usize + 2 * cuts.len()),
            runs: Vec::with_capacity(cuts.len()),
        };
        grid.times.push(start);
        for pair in cuts.windows(2) {
            let (a, b) = (pair[0], pair[1]);
            let steps = (((b - a) / max_step) * (1.0 - 1e-12)).ceil().max(1.0) as usize;
            let h = (b - a) / steps as f64;
            let quantum = max_step / STEP_RESOLUTION;
            let canonical = (h / quantum).round() * quantum;
            grid.push_run(steps, canonical, |m| a + m as f64 * h);
            *grid.times.last_mut().expect("a run has a node") = b;
        }
        grid
    }

    /// A grid of equal steps `step` from `start`, extended to the first node at or after `end`.
    pub fn uniform(start: f64, end: f64, step: f64) -> TimeGrid {
        let steps = (((end - start) / step) * (1.0 - 1e-12)).ceil().max(1.0) as usize;
        let mut grid = TimeGrid {
            times: Vec::with_capacity(steps + 1),
            runs: Vec::with_capacity(1),
        };
        grid.times.push(start);
        grid.push_run(steps, step, |m| start + m as f64 * step);
        grid
    }

    /// The corner grid of a list of footfalls: each heel strike (`time`) and toe-off
    /// (`time` + T_c of its own pacing) inside the record is a node.
    pub fn for_footfalls(footfalls: &[Footfall], start: f64, end: f64, max_step: f64) -> Self {
        TimeGrid::with_corners(start, end, footfall_corners(footfalls), max_step)
    }

    /// Appends `steps` steps of length `h`, node m (1 … steps) at `time(m)`.
    fn push_run(&mut self, steps: usize, h: f64, time: impl Fn(usize) -> f64) {
        self.runs.push(Run {
            first: self.times.len() - 1,
            steps,
            h,
        });
        // A half-open range: its exact length lets the extension run without a check per node.
        self.times.extend((1..steps + 1).map(time));
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.times.len()
    }

    /// Whether the grid has no node (never, for a grid built by this module).
    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }

    /// The largest step length, s.
    pub fn max_step(&self) -> f64 {
        self.runs.iter().map(|r| r.h).fold(0.0, f64::max)
    }

    /// Index of the run containing step `n` (from node n to n + 1).
    pub fn run_of_step(&self, n: usize) -> usize {
        self.runs.partition_point(|r| r.first + r.steps <= n)
    }
}

/// The corners of the footfalls' forces: each heel strike and toe-off.
pub fn footfall_corners(footfalls: &[Footfall]) -> impl Iterator<Item = f64> + '_ {
    footfalls
        .iter()
        .flat_map(|f| [f.time, f.time + contact_time(f.pacing)])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn corners_are_nodes_and_steps_never_exceed_the_maximum() {
        let g = TimeGrid::with_corners(0.0, 1.0, [0.3, 0.3 + 1e-12, 0.55, 2.0, -1.0], 0.1);
        for c in [0.0, 0.3, 0.55, 1.0] {
            assert!(g.times.contains(&c), "corner {c} on the grid");
        }
        // 0–0.3 in 3 steps, 0.3–0.55 in 3, 0.55–1 in 5.
        let steps: Vec<usize> = g.runs.iter().map(|r| r.steps).collect();
        assert_eq!(steps, vec![3, 3, 5]);
        assert_eq!(g.len(), 12);
        assert!(g.runs.iter().all(|r| r.h <= 0.1 * (1.0 + 1e-12)));
        assert!(g.times.windows(2).all(|w| w[1] > w[0]));
        assert_eq!(g.run_of_step(0), 0);
        assert_eq!(g.run_of_step(3), 1);
        assert_eq!(g.run_of_step(10), 2);
    }

    #[test]
    fn intervals_of_equal_length_share_one_step() {
        // The same nominal interval at different absolute times, with rounding noise.
        let corners: Vec<f64> = (1..200).map(|i| i as f64 * 0.5237).collect();
        let g = TimeGrid::with_corners(0.0, 200.0 * 0.5237, corners, 0.005);
        let mut distinct: Vec<f64> = g.runs.iter().map(|r| r.h).collect();
        distinct.sort_by(f64::total_cmp);
        distinct.dedup();
        assert!(distinct.len() <= 2, "{distinct:?}");
    }

    #[test]
    fn uniform_grids_reach_the_end() {
        let g = TimeGrid::uniform(1.0, 2.0, 0.3);
        assert_eq!(g.times.len(), 5);
        assert!((g.times[4] - 2.2).abs() < 1e-15);
        assert_eq!(g.runs.len(), 1);
    }
}
