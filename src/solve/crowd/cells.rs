//! The broad phase: a cell list over the developed deck, rebuilt every step by a counting
//! sort, periodic along the ring.
//!
//! Cells are `column` long along the ring (a fraction of the cutoff, so that a query box
//! takes in little beyond its ends) and `row` high across the deck (as high as the query
//! boxes are, so that they cover two or three rows). Agents are sorted by cell with the
//! lateral row as the major key and the station column as the minor key, so the columns of
//! one row that a query box covers are one contiguous run of the sorted arrays up to the
//! ring's seam: a box is a few runs whatever its length. Each run comes with the shift that
//! carries its stations into the box's stretch of the ring, so that no separation needs to be
//! wrapped. The sort is stable (agents keep their index order within a cell), so the
//! neighbour order, and with it every floating-point sum, is fixed.

use std::ops::Range;

use super::geometry::Walls;

/// Cell lists and cell-ordered copies of the hot per-agent state.
#[derive(Debug, Clone, Default)]
pub struct CellList {
    nx: usize,
    ny: usize,
    x0: f64,
    y0: f64,
    /// Length of the ring, m.
    len: f64,
    /// Cell width along the ring, `length / nx` (≥ column, divides the ring exactly).
    wx: f64,
    /// 1/wx and 1/(cell height), for the queries.
    inv_wx: f64,
    inv_wy: f64,
    /// `start[c]..start[c + 1]` are the sorted positions of cell `c = iy·nx + ix`.
    start: Vec<u32>,
    /// Scratch of the counting sort: the next free sorted position of each cell.
    fill: Vec<u32>,
    /// Agent index at each sorted position.
    pub order: Vec<u32>,
    cell_of: Vec<u32>,
    /// Station, lateral offset and velocity of the agent at each sorted position.
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub vx: Vec<f64>,
    pub vy: Vec<f64>,
}

/// A run of sorted positions of a query box, and the shift, m, that carries their stations
/// into the box's stretch of the ring (0, or ± the ring's length beyond its seam).
#[derive(Debug, Clone, PartialEq)]
pub struct Run {
    pub range: Range<usize>,
    pub shift: f64,
}

/// The runs of the cells that a box covers: per row, its columns up to the seam, then those
/// beyond it.
pub struct Cover<'a> {
    cells: &'a CellList,
    /// The row being listed and the end of the box's rows.
    row: usize,
    rows_end: usize,
    /// The box's first column on the ring, how many columns it covers, and the shift of the
    /// first column's stations.
    col: usize,
    count: usize,
    shift: f64,
    /// Whether the part beyond the seam of the current row is next.
    beyond: bool,
}

impl Iterator for Cover<'_> {
    type Item = Run;

    fn next(&mut self) -> Option<Run> {
        let g = self.cells;
        if self.row >= self.rows_end {
            return None;
        }
        let base = self.row * g.nx;
        if self.beyond {
            self.beyond = false;
            self.row += 1;
            let end = self.col + self.count - g.nx;
            return Some(Run {
                range: g.start[base] as usize..g.start[base + end] as usize,
                shift: self.shift + g.len,
            });
        }
        let end = (self.col + self.count).min(g.nx);
        self.beyond = self.col + self.count > g.nx;
        if !self.beyond {
            self.row += 1;
        }
        Some(Run {
            range: g.start[base + self.col] as usize..g.start[base + end] as usize,
            shift: self.shift,
        })
    }
}

impl CellList {
    /// A cell list over `walls` whose cells are at least `column` long along the ring and
    /// `row` high across it.
    pub fn new(walls: &Walls, column: f64, row: f64) -> Self {
        assert!(column > 0.0 && row > 0.0);
        let (lo, hi) = walls.lateral_bounds();
        let nx = ((walls.length() / column).floor() as usize).max(1);
        let ny = (((hi - lo) / row).ceil() as usize).max(1);
        CellList {
            nx,
            ny,
            x0: walls.start(),
            y0: lo,
            len: walls.length(),
            wx: walls.length() / nx as f64,
            inv_wx: nx as f64 / walls.length(),
            inv_wy: 1.0 / row,
            start: vec![0; nx * ny + 1],
            ..CellList::default()
        }
    }

    /// The row of a lateral offset; offsets beside the deck go to the nearest row.
    fn row(&self, y: f64) -> usize {
        let fy = (y - self.y0) * self.inv_wy;
        if fy <= 0.0 {
            0
        } else {
            (fy as usize).min(self.ny - 1)
        }
    }

    /// Sorts the agents into their cells and copies their state in cell order.
    pub fn rebuild(&mut self, x: &[f64], y: &[f64], vx: &[f64], vy: &[f64]) {
        let n = x.len();
        self.cell_of.clear();
        self.start.iter_mut().for_each(|s| *s = 0);
        for (&xi, &yi) in x.iter().zip(y) {
            let ix = (((xi - self.x0) / self.wx) as usize).min(self.nx - 1);
            let c = self.row(yi) * self.nx + ix;
            self.cell_of.push(c as u32);
            self.start[c + 1] += 1;
        }
        for c in 0..self.nx * self.ny {
            self.start[c + 1] += self.start[c];
        }
        self.order.resize(n, 0);
        self.fill.clear();
        self.fill.extend_from_slice(&self.start);
        for (i, &c) in self.cell_of.iter().enumerate() {
            let slot = &mut self.fill[c as usize];
            self.order[*slot as usize] = i as u32;
            *slot += 1;
        }
        for dst in [&mut self.x, &mut self.y, &mut self.vx, &mut self.vy] {
            dst.resize(n, 0.0);
        }
        let dst = self.x.iter_mut().zip(&mut self.y);
        let dst = dst.zip(self.vx.iter_mut().zip(&mut self.vy));
        for (&i, ((xs, ys), (vxs, vys))) in self.order.iter().zip(dst) {
            let i = i as usize;
            (*xs, *ys, *vxs, *vys) = (x[i], y[i], vx[i], vy[i]);
        }
    }

    /// Every agent in the box from station `x − back` to `x + front` (around the ring) and
    /// lateral offsets `y ± side` is in one of the runs returned, each agent once, in the
    /// order of the rows and, within a row, of the columns from `x − back`; its station plus
    /// the run's shift lies within a column of the box's stretch.
    ///
    /// The box is widened by `SLACK` so that the rounding of the products that find its cells
    /// never leaves out a cell it touches; what the slack adds lies outside the box.
    pub fn cover(&self, x: f64, y: f64, back: f64, front: f64, side: f64) -> Cover<'_> {
        let first = floor((x - back - SLACK - self.x0) * self.inv_wx);
        let last = floor((x + front + SLACK - self.x0) * self.inv_wx);
        let n = self.nx as i64;
        // The box's first column on the ring and how many rings round it is.
        let wraps = if (0..n).contains(&first) {
            0
        } else {
            first.div_euclid(n)
        };
        Cover {
            cells: self,
            row: self.row(y - side - SLACK),
            rows_end: self.row(y + side + SLACK) + 1,
            col: (first - wraps * n) as usize,
            count: ((last - first + 1) as usize).min(self.nx),
            shift: wraps as f64 * self.len,
            beyond: false,
        }
    }
}

/// How far a query box is widened beyond what it must hold, m.
const SLACK: f64 = 1e-9;

/// ⌊v⌋ without a libm call (the baseline x86-64 target has no rounding instruction).
fn floor(v: f64) -> i64 {
    let t = v as i64;
    if (t as f64) > v { t - 1 } else { t }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scatter(n: usize) -> (Vec<f64>, Vec<f64>) {
        let x: Vec<f64> = (0..n).map(|i| (i as f64 * 7.31) % 20.0).collect();
        let y: Vec<f64> = (0..n).map(|i| (i as f64 * 0.377) % 4.0 - 2.0).collect();
        (x, y)
    }

    #[test]
    fn a_cover_holds_everyone_in_its_box_once_across_the_seam_shifted_into_it() {
        let walls = Walls::rectangle(20.0, 4.0);
        let n = 300;
        let (x, y) = scatter(n);
        let zero = vec![0.0; n];
        for (column, row) in [(1.2, 1.2), (0.3, 2.25), (0.7, 0.5)] {
            let mut cells = CellList::new(&walls, column, row);
            cells.rebuild(&x, &y, &zero, &zero);
            for (back, front, side) in [
                (1.2, 1.2, 1.2),
                (0.4, 2.4, 2.3),
                (1.2, 0.0, 0.5),
                (1.2, 2.4, 4.0),
            ] {
                for i in 0..n {
                    let mut seen = vec![];
                    for Run { range, shift } in cells.cover(x[i], y[i], back, front, side) {
                        for s in range {
                            // Shifted, the station is within a column of the box's stretch.
                            let dx = cells.x[s] + shift - x[i];
                            assert!(dx >= -back - cells.wx && dx <= front + cells.wx, "{dx}");
                            seen.push(cells.order[s]);
                        }
                    }
                    let count = seen.len();
                    seen.sort_unstable();
                    seen.dedup();
                    assert_eq!(seen.len(), count, "an agent listed twice");
                    for j in 0..n {
                        let dx = walls.separation(x[i], x[j]);
                        if dx >= -back && dx <= front && (y[j] - y[i]).abs() <= side {
                            assert!(seen.binary_search(&(j as u32)).is_ok(), "{j} missed by {i}");
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn a_box_is_one_run_per_row_and_side_of_the_seam() {
        let walls = Walls::rectangle(20.0, 3.0);
        let (x, y) = scatter(100);
        let zero = vec![0.0; 100];
        let mut cells = CellList::new(&walls, 0.3, 2.25);
        cells.rebuild(&x, &y, &zero, &zero);
        // Two rows of 2.25 m (1.5 m of the second on the deck), both in the box.
        assert_eq!(cells.cover(10.0, 0.0, 1.2, 2.4, 2.25).count(), 2);
        assert_eq!(cells.cover(0.5, 0.0, 1.2, 2.4, 2.25).count(), 4);
        let shifts: Vec<f64> = cells
            .cover(0.5, 0.0, 1.2, 2.4, 2.25)
            .map(|r| r.shift)
            .collect();
        assert_eq!(shifts, [-20.0, 0.0, -20.0, 0.0]);
        let shifts: Vec<f64> = cells
            .cover(19.5, 0.0, 1.2, 2.4, 2.25)
            .map(|r| r.shift)
            .collect();
        assert_eq!(shifts, [0.0, 20.0, 0.0, 20.0]);
        // Only the lower row.
        assert_eq!(cells.cover(10.0, -1.4, 1.2, 2.4, 0.3).count(), 1);
    }

    #[test]
    fn a_box_longer_than_the_ring_lists_each_column_once() {
        let walls = Walls::rectangle(2.5, 1.0);
        let x = [0.1, 1.3, 2.4];
        let y = [0.0, 0.2, -0.3];
        let mut cells = CellList::new(&walls, 0.3, 1.0);
        cells.rebuild(&x, &y, &[0.0; 3], &[0.0; 3]);
        let total: usize = cells
            .cover(0.1, 0.0, 3.0, 3.0, 1.0)
            .map(|r| r.range.len())
            .sum();
        assert_eq!(total, 3);
    }
}
