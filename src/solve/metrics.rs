//! Response metrics of one history (the specification's "Checks"): peak |a|, the largest
//! trailing 1 s RMS of a (full windows only), peak |v| and peak |w|.
//!
//! Peaks are of the continuous response, not just of its samples. Within a step the exact
//! response to a linear force is a damped sinusoid plus a linear term, known at both ends
//! together with its exact one-sided derivative, so a cubic Hermite through the two ends
//! finds the crest between nodes with an error of about (ωh)⁴/384 of the amplitude (3e-7 at
//! 3.38 Hz and 5 ms). Sampling alone would miss up to 1 − cos(ωh/2) ≈ (ωh)²/8 (0.14 % there).

/// Length of the RMS window, s.
pub const RMS_WINDOW: f64 = 1.0;

/// Samples within this fraction of the largest one are refined between nodes. A crest whose
/// samples all fall below it cannot hide a peak above the largest sample while
/// (ωh)²/8 < 5 %, i.e. ωh < 0.63: any mode below 20 Hz at the default 5 ms step.
const REFINE_BAND: f64 = 0.05;

/// Nodes per block in the scans below: a block's largest sample decides whether it is looked
/// at closely.
pub(crate) const BLOCK: usize = 256;

/// max |x(t)| of a history known at the nodes `times` with its exact one-sided derivatives:
/// `slope_after(n)` just after node n and `slope_before(n)` just before node n + 1 (both for
/// step n). The samples give a lower bound; steps near the largest samples are refined with
/// a cubic Hermite.
pub fn peak(
    times: &[f64],
    x: &[f64],
    slope_after: impl Fn(usize) -> f64,
    slope_before: impl Fn(usize) -> f64,
) -> f64 {
    SCRATCH.with_borrow_mut(|scratch| {
        scratch.blocks.clear();
        scratch.blocks.extend(x.chunks(BLOCK).map(max_abs));
        refined_peak(times, x, &scratch.blocks, slope_after, slope_before)
    })
}

/// Reusable buffers, so that the metrics of a job allocate nothing.
#[derive(Default)]
struct Scratch {
    blocks: Vec<f64>,
    prefix: Vec<f64>,
    coarse: Vec<f64>,
}

thread_local! {
    static SCRATCH: std::cell::RefCell<Scratch> = std::cell::RefCell::default();
}

/// [`peak`] given the largest |x| of each [`BLOCK`] of nodes.
fn refined_peak(
    times: &[f64],
    x: &[f64],
    blocks: &[f64],
    slope_after: impl Fn(usize) -> f64,
    slope_before: impl Fn(usize) -> f64,
) -> f64 {
    let sampled = max_abs(blocks);
    let band = sampled * (1.0 - REFINE_BAND);
    let mut best = sampled;
    for (b, &block_max) in blocks.iter().enumerate() {
        // A step touching the band has an end in a block whose largest sample is in the band.
        let next = blocks.get(b + 1).copied().unwrap_or(0.0);
        if block_max < band && next < band {
            continue;
        }
        let last = ((b + 1) * BLOCK).min(x.len() - 1);
        for n in b * BLOCK..last {
            if x[n].abs() < band && x[n + 1].abs() < band {
                continue;
            }
            let h = times[n + 1] - times[n];
            let inside = hermite_extremum(x[n], x[n + 1], h * slope_after(n), h * slope_before(n));
            best = best.max(inside);
        }
    }
    best
}

/// max |x_k|, with independent lanes so that it vectorises.
pub(crate) fn max_abs(x: &[f64]) -> f64 {
    let mut lanes = [0.0f64; 8];
    let mut chunks = x.chunks_exact(8);
    for c in &mut chunks {
        for (lane, v) in lanes.iter_mut().zip(c) {
            let v = v.abs();
            *lane = if v > *lane { v } else { *lane };
        }
    }
    let tail = chunks
        .remainder()
        .iter()
        .fold(0.0f64, |m, v| m.max(v.abs()));
    lanes.iter().fold(tail, |m, &v| m.max(v))
}

/// The largest |p(s)| over 0 < s < 1 at the interior stationary points of the cubic Hermite
/// p with p(0) = x0, p(1) = x1, p'(0) = d0, p'(1) = d1 (0 when it has none).
fn hermite_extremum(x0: f64, x1: f64, d0: f64, d1: f64) -> f64 {
    // p(s) = x0 + d0 s + c2 s² + c3 s³.
    let c2 = 3.0 * (x1 - x0) - 2.0 * d0 - d1;
    let c3 = 2.0 * (x0 - x1) + d0 + d1;
    let p = |s: f64| x0 + s * (d0 + s * (c2 + s * c3));
    // p'(s) = d0 + 2 c2 s + 3 c3 s².
    let (qa, qb, qc) = (3.0 * c3, 2.0 * c2, d0);
    let mut best = 0.0f64;
    let mut consider = |s: f64| {
        if s > 0.0 && s < 1.0 {
            best = best.max(p(s).abs());
        }
    };
    if qa.abs() <= 1e-12 * (qb.abs() + qc.abs()) {
        if qb != 0.0 {
            consider(-qc / qb);
        }
    } else {
        let disc = qb * qb - 4.0 * qa * qc;
        if disc >= 0.0 {
            // The stable pair of roots of a quadratic.
            let root = -0.5 * (qb + qb.signum() * disc.sqrt());
            if root != 0.0 {
                consider(root / qa);
                consider(qc / root);
            } else {
                consider(0.0);
            }
        }
    }
    best
}

/// The largest trailing [`RMS_WINDOW`] RMS of `a`, over windows that lie wholly inside the
/// record. a² is taken linear between nodes (the trapezoidal rule, exact in the mean for a
/// sampled sinusoid), time-weighted so unequal steps count by their length. A record shorter
/// than one window gives the RMS of the whole record.
///
/// The mean square is evaluated exactly at every window end that could beat the best: first
/// at every [`RMS_STRIDE`]-th node, then at the nodes between two of those whose bound
/// (the earlier value plus all of a² added up to the later node) exceeds the best so found.
pub fn max_trailing_rms(times: &[f64], a: &[f64]) -> f64 {
    let n = a.len();
    let start = times[0];
    if n < 2 || times[n - 1] - start < RMS_WINDOW {
        let (sum, span) = (1..n).fold((0.0, 0.0), |(s, l), k| {
            let h = times[k] - times[k - 1];
            (s + 0.5 * h * (a[k - 1] * a[k - 1] + a[k] * a[k]), l + h)
        });
        return if span > 0.0 {
            (sum / span).sqrt()
        } else {
            a[0].abs()
        };
    }
    SCRATCH.with_borrow_mut(|scratch| {
        let Scratch { prefix, coarse, .. } = scratch;
        square_prefix(times, a, prefix);
        max_window(times, a, prefix, coarse)
    })
}

/// [`max_trailing_rms`] of a record at least one window long, given the prefix integral of a²;
/// `coarse` is scratch.
fn max_window(times: &[f64], a: &[f64], prefix: &[f64], coarse: &mut Vec<f64>) -> f64 {
    let (n, start) = (a.len(), times[0]);
    // ∫ a² over the window ending at node `end`. `lag` is end − k for the step k holding the
    // window start: it barely changes from one end to the next, so it is kept as the guess.
    let window = |end: usize, lag: &mut usize| {
        let s = times[end] - RMS_WINDOW;
        let mut k = end - (*lag).min(end);
        while k > 0 && times[k] > s {
            k -= 1;
        }
        while times[k + 1] <= s {
            k += 1;
        }
        *lag = end - k;
        let k = &k;
        let (g0, g1) = (a[*k] * a[*k], a[*k + 1] * a[*k + 1]);
        let (u, h) = (s - times[*k], times[*k + 1] - times[*k]);
        prefix[end] - prefix[*k] - u * (g0 + 0.5 * u / h * (g1 - g0))
    };
    let first = times.partition_point(|&t| t < start + RMS_WINDOW * (1.0 - 1e-12));
    let (mut lag, mut best) = (first, 0.0f64);
    coarse.clear();
    coarse.extend((first..n).step_by(RMS_STRIDE).map(|end| {
        let w = window(end, &mut lag);
        best = best.max(w);
        w
    }));
    for (c, &w) in coarse.iter().enumerate() {
        let end = first + c * RMS_STRIDE;
        let next = (end + RMS_STRIDE).min(n);
        if w + (prefix[next - 1] - prefix[end]) <= best {
            continue;
        }
        for between in end + 1..next {
            best = best.max(window(between, &mut lag));
        }
    }
    (best / RMS_WINDOW).sqrt()
}

/// Window ends evaluated in the first pass of [`max_trailing_rms`].
const RMS_STRIDE: usize = 8;

/// prefix[k] = ∫ a² from the first node to node k, trapezoidal.
fn square_prefix(times: &[f64], a: &[f64], prefix: &mut Vec<f64>) {
    let n = a.len();
    prefix.clear();
    prefix.push(0.0);
    // The trapezoid of each step (a zip of equal slices, so that it vectorises) …
    let (t0, t1, a0, a1) = (&times[..n - 1], &times[1..], &a[..n - 1], &a[1..]);
    prefix.extend(
        t0.iter()
            .zip(t1)
            .zip(a0.iter().zip(a1))
            .map(|((t0, t1), (a0, a1))| 0.5 * (t1 - t0) * (a0 * a0 + a1 * a1)),
    );
    let areas = &mut prefix[1..];
    // … then their running sum, four steps per addition to it so that its dependency chain
    // is not the bottleneck (the partial sums inside a group do not depend on each other).
    let mut sum = 0.0;
    let mut groups = areas.chunks_exact_mut(4);
    for g in &mut groups {
        let (s01, s23) = (g[0] + g[1], g[2] + g[3]);
        let (p0, p1, p2) = (sum + g[0], sum + s01, sum + (s01 + g[2]));
        sum += s01 + s23;
        g.copy_from_slice(&[p0, p1, p2, sum]);
    }
    for x in groups.into_remainder() {
        sum += *x;
        *x = sum;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn refined_peak_of_a_sampled_sinusoid_is_the_true_amplitude() {
        let w = std::f64::consts::TAU * 3.38;
        let h = 0.005;
        let times: Vec<f64> = (0..400).map(|n| 0.0017 + n as f64 * h).collect();
        let x: Vec<f64> = times.iter().map(|t| 0.7 * (w * t).sin()).collect();
        let sampled = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let slope = |n: usize| 0.7 * w * (w * times[n]).cos();
        let refined = peak(&times, &x, slope, |n| slope(n + 1));
        assert!((refined - 0.7).abs() < 1e-6 * 0.7, "{refined}");
        assert!(sampled < refined);
    }

    #[test]
    fn a_corner_peak_is_kept_exactly() {
        // A tent: slopes +1 and −1 on the two sides of the apex node.
        let times = [0.0, 1.0, 2.0];
        let x = [0.0, 1.0, 0.0];
        let p = peak(
            &times,
            &x,
            |n| if n == 0 { 1.0 } else { -1.0 },
            |n| {
                if n == 0 { 1.0 } else { -1.0 }
            },
        );
        assert_eq!(p, 1.0);
    }

    #[test]
    fn rms_of_a_sinusoid_is_amplitude_over_root_two() {
        let w = std::f64::consts::TAU * 2.0;
        // Unequal steps: the RMS must be time-weighted.
        let mut times = vec![0.0];
        while *times.last().unwrap() < 5.0 {
            let t = *times.last().unwrap();
            times.push(t + if times.len() % 3 == 0 { 0.004 } else { 0.001 });
        }
        let a: Vec<f64> = times.iter().map(|t| 2.0 * (w * t).sin()).collect();
        let rms = max_trailing_rms(&times, &a);
        assert!((rms - 2.0 / 2f64.sqrt()).abs() < 1e-4, "{rms}");
    }

    #[test]
    fn rms_counts_only_full_windows() {
        // A 0.5 s burst of amplitude 1 at the start, then silence: the best full window holds
        // the whole burst, mean square 0.5 × 0.5 s / 1 s.
        let times: Vec<f64> = (0..=3000).map(|n| n as f64 * 1e-3).collect();
        let a: Vec<f64> = times
            .iter()
            .map(|&t| {
                if t <= 0.5 {
                    (std::f64::consts::TAU * 10.0 * t).sin()
                } else {
                    0.0
                }
            })
            .collect();
        let rms = max_trailing_rms(&times, &a);
        assert!((rms - 0.5).abs() < 2e-3, "{rms}");
    }
}
