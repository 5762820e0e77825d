//! One contour level of a gridded field by marching squares, to mark where a map crosses a
//! value (zero on the relative-difference map of the paper's Figure 9(b)).

/// A line segment between two points of the plane.
pub type Segment = ((f64, f64), (f64, f64));

/// The segments of the `level` contour of `z`, sampled at `z[i][j]` = z(`xs[i]`, `ys[j]`),
/// interpolated linearly along the grid edges. Saddle cells are split by their centre value.
pub fn contour(xs: &[f64], ys: &[f64], z: &[Vec<f64>], level: f64) -> Vec<Segment> {
    let mut out = Vec::new();
    for i in 0..xs.len().saturating_sub(1) {
        for j in 0..ys.len().saturating_sub(1) {
            // Corners counter-clockwise from (i, j).
            let corners = [
                (xs[i], ys[j], z[i][j]),
                (xs[i + 1], ys[j], z[i + 1][j]),
                (xs[i + 1], ys[j + 1], z[i + 1][j + 1]),
                (xs[i], ys[j + 1], z[i][j + 1]),
            ];
            if corners.iter().any(|c| !c.2.is_finite()) {
                continue;
            }
            // Where the level crosses each edge k (from corner k to corner k + 1).
            let crossing = |k: usize| {
                let (a, b) = (corners[k], corners[(k + 1) % 4]);
                if (a.2 >= level) == (b.2 >= level) {
                    return None;
                }
                let f = (level - a.2) / (b.2 - a.2);
                Some((a.0 + f * (b.0 - a.0), a.1 + f * (b.1 - a.1)))
            };
            let cuts: Vec<(usize, (f64, f64))> =
                (0..4).filter_map(|k| crossing(k).map(|p| (k, p))).collect();
            match cuts.as_slice() {
                [(_, p), (_, q)] => out.push((*p, *q)),
                [a, b, c, d] => {
                    // A saddle: the centre decides which corners connect.
                    let centre = corners.iter().map(|c| c.2).sum::<f64>() / 4.0;
                    let first_high = corners[0].2 >= level;
                    if (centre >= level) == first_high {
                        out.push((a.1, b.1));
                        out.push((c.1, d.1));
                    } else {
                        out.push((a.1, d.1));
                        out.push((b.1, c.1));
                    }
                }
                _ => {}
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(n: usize, f: impl Fn(f64, f64) -> f64) -> (Vec<f64>, Vec<f64>, Vec<Vec<f64>>) {
        let xs: Vec<f64> = (0..n)
            .map(|i| -1.0 + 2.0 * i as f64 / (n - 1) as f64)
            .collect();
        let ys = xs.clone();
        let z = xs
            .iter()
            .map(|&x| ys.iter().map(|&y| f(x, y)).collect())
            .collect();
        (xs, ys, z)
    }

    #[test]
    fn a_plane_crosses_zero_on_its_diagonal() {
        let (xs, ys, z) = grid(11, |x, y| x - 0.5 * y);
        let segments = contour(&xs, &ys, &z, 0.0);
        assert!(segments.len() >= 10);
        for (p, q) in segments {
            for (x, y) in [p, q] {
                assert!((x - 0.5 * y).abs() < 1e-12, "({x}, {y}) is off x = y/2");
            }
        }
    }

    #[test]
    fn a_circle_is_traced_within_a_cell_of_its_radius() {
        let (xs, ys, z) = grid(41, |x, y| x * x + y * y);
        let segments = contour(&xs, &ys, &z, 0.25);
        // Linear interpolation of r² along a 0.05 grid edge: within 1 % of r = 0.5.
        for (p, q) in &segments {
            for (x, y) in [p, q] {
                assert!(((x * x + y * y).sqrt() - 0.5).abs() < 0.005);
            }
        }
        let length: f64 = segments
            .iter()
            .map(|(p, q)| ((p.0 - q.0).powi(2) + (p.1 - q.1).powi(2)).sqrt())
            .sum();
        assert!(
            (length / std::f64::consts::PI - 1.0).abs() < 0.01,
            "{length}"
        );
    }

    #[test]
    fn a_field_that_never_reaches_the_level_has_no_contour() {
        let (xs, ys, z) = grid(5, |x, y| 2.0 + x + y);
        assert!(contour(&xs, &ys, &z, -1.0).is_empty());
        assert!(contour(&xs[..1], &ys, &z[..1], 2.0).is_empty());
    }
}
