//! The Li et al. (2010) single-footfall force, Eq. (4), with the dynamic load factors of
//! Eq. (6) and Table 1 of the reference paper, and the gait timing of Section 2.1.

use serde::{Deserialize, Serialize};

/// Table 1, `1.6 Hz ≤ f_s ≤ 2.32 Hz`: (a_k, b_k) for k = 1 … 5, exactly as printed.
pub const TABLE_1_LOW: [(f64, f64); 5] = [
    (-0.0698, 1.211),
    (0.1052, -0.1284),
    (0.3002, -0.1534),
    (0.0416, -0.0288),
    (-0.0275, 0.0608),
];

/// Table 1, `2.32 Hz < f_s ≤ 2.4 Hz`: (a_k, b_k) for k = 1 … 5, exactly as printed.
///
/// Note: with the printed b_5 = −0.2132 the fifth DLF jumps from −0.003 to −0.423 across
/// 2.32 Hz, while the other four harmonics are continuous there to 3 decimals; the sign looks
/// like a misprint, but the table is used as printed.
pub const TABLE_1_HIGH: [(f64, f64); 5] = [
    (-0.1784, 1.463),
    (-0.4716, 1.210),
    (-0.0118, 0.5703),
    (-0.2600, 0.6711),
    (-0.0906, -0.2132),
];

/// The pacing frequencies Table 1 covers, Hz; outside them the nearer range is extrapolated.
pub const TABLE_1_RANGE: (f64, f64) = (1.6, 2.4);

/// Where Table 1 switches from its low to its high range, Hz (the low range includes it).
pub const TABLE_1_SPLIT: f64 = 2.32;

/// Ratio T / T_c of step period to contact time (Li et al. 2010): T_c = T / 0.76.
pub const PERIOD_OVER_CONTACT: f64 = 0.76;

/// Foot–ground contact time T_c = T / 0.76 of a step at pacing frequency `pacing` Hz, s.
pub fn contact_time(pacing: f64) -> f64 {
    1.0 / pacing / PERIOD_OVER_CONTACT
}

/// The dynamic load factors DLF_1 … DLF_5 at one pacing frequency (Eq. 6).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Dlf {
    pub values: [f64; 5],
    /// The pacing frequency lies outside Table 1's 1.6–2.4 Hz, so the nearer range's line was
    /// extrapolated; the report flags it.
    pub extrapolated: bool,
}

impl Dlf {
    /// DLF_k = a_k f_s + b_k (Eq. 6) with Table 1's coefficients: the low range up to and
    /// including 2.32 Hz (and, extrapolated, below 1.6 Hz), the high range above it (and,
    /// extrapolated, above 2.4 Hz).
    pub fn at(pacing: f64) -> Dlf {
        let table = if pacing <= TABLE_1_SPLIT {
            &TABLE_1_LOW
        } else {
            &TABLE_1_HIGH
        };
        Dlf {
            values: table.map(|(a, b)| a * pacing + b),
            extrapolated: !(TABLE_1_RANGE.0..=TABLE_1_RANGE.1).contains(&pacing),
        }
    }
}

/// The timing and shape of one walker's footfalls at pacing frequency f_s (Section 2.1):
/// step period T = 1/f_s, contact time T_c = T/0.76 and left–right overlap Δt = 0.24 T_c.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gait {
    /// Pacing frequency f_s, Hz.
    pub pacing: f64,
    /// Step period T, s.
    pub period: f64,
    /// Foot–ground contact time T_c, s.
    pub contact: f64,
    /// Overlap Δt between consecutive footfalls, s.
    pub overlap: f64,
    pub dlf: Dlf,
}

impl Gait {
    /// The gait of pacing frequency `pacing` Hz (> 0).
    pub fn new(pacing: f64) -> Gait {
        let contact = contact_time(pacing);
        Gait {
            pacing,
            period: 1.0 / pacing,
            contact,
            overlap: 0.24 * contact,
            dlf: Dlf::at(pacing),
        }
    }

    /// Step length l_s = v_s / f_s, m.
    pub fn step_length(&self, speed: f64) -> f64 {
        speed / self.pacing
    }

    /// The footfall force P_i of Eq. (4) for a walker of weight G_p = `weight` N, `tau`
    /// seconds after the heel strike: G_p Σ_k DLF_k sin(π k τ / T_c) for 0 ≤ τ ≤ T_c, else 0.
    pub fn force(&self, weight: f64, tau: f64) -> f64 {
        if !(0.0..=self.contact).contains(&tau) {
            return 0.0;
        }
        let (s, c) = (std::f64::consts::PI * tau / self.contact).sin_cos();
        weight * self.harmonic_sum(s, c)
    }

    /// Eq. (4) at evenly spaced instants: `out[m]` = P_i(`tau0` + m·`h`) for one walker of
    /// weight `weight`, with instants outside the contact 0 ≤ τ ≤ T_c giving 0.
    ///
    /// Each harmonic G_p DLF_k sin(kθ), θ = πτ/T_c, advances by the same angle kπh/T_c per
    /// sample, so it follows the three-term recurrence x_{m+1} = 2 cos(kπh/T_c) x_m − x_{m−1}
    /// (two flops per harmonic and sample). Only the first two instants of the contact are
    /// evaluated directly, with two `sin_cos` calls. The recurrence's rounding error grows at
    /// most linearly with the samples, like samples · ε / sin(πh/T_c): about 1e-12 G_p at the
    /// solver's steps of a few milliseconds, 2e-11 G_p at 1 ms (tested).
    pub fn sample(&self, weight: f64, tau0: f64, h: f64, out: &mut [f64]) {
        // Instants within a rounding error of heel strike or toe-off are the force's zeros;
        // τ grows with m, so the instants in contact are one run.
        let eps = 1e-9 * self.contact;
        let tau = |m: usize| tau0 + m as f64 * h;
        let inside = |m: usize| tau(m) > eps && tau(m) < self.contact - eps;
        let first = (0..out.len()).find(|&m| inside(m)).unwrap_or(out.len());
        let end = (first..out.len())
            .rev()
            .find(|&m| inside(m))
            .map_or(first, |m| m + 1);
        out[..first].fill(0.0);
        out[end..].fill(0.0);
        let contact = &mut out[first..end];
        if contact.is_empty() {
            return;
        }
        let scale = std::f64::consts::PI / self.contact;
        // G_p DLF_k sin(kθ) for k = 1 … 5, in pairs (k = 1, 2), (3, 4), (5, −) so that the
        // recurrence runs two harmonics per vector operation.
        let harmonics = |theta: f64| {
            let (s, c) = theta.sin_cos();
            let mut sines = [s, 2.0 * s * c, 0.0, 0.0, 0.0];
            for k in 2..5 {
                sines[k] = 2.0 * c * sines[k - 1] - sines[k - 2];
            }
            let d = &self.dlf.values;
            let x = |k: usize| if k < 5 { weight * d[k] * sines[k] } else { 0.0 };
            [[x(0), x(1)], [x(2), x(3)], [x(4), x(5)]]
        };
        let first_tau = tau(first);
        let mut x_prev = harmonics(scale * (first_tau - h));
        let mut x = harmonics(scale * first_tau);
        // 2 cos(kπh/T_c), by rotating through the multiples of the step angle.
        let (sd, cd) = (scale * h).sin_cos();
        let mut twice_cos = [0.0; 6];
        let (mut sk, mut ck) = (sd, cd);
        for c in &mut twice_cos {
            *c = 2.0 * ck;
            (sk, ck) = (sk * cd + ck * sd, ck * cd - sk * sd);
        }
        let step = [
            [twice_cos[0], twice_cos[1]],
            [twice_cos[2], twice_cos[3]],
            [twice_cos[4], 0.0],
        ];
        let sum = |x: &[[f64; 2]; 3]| {
            let lanes: [f64; 2] = std::array::from_fn(|l| x[0][l] + x[1][l] + x[2][l]);
            lanes[0] + lanes[1]
        };
        // x_{m+1} = 2 cos(kπh/T_c) x_m − x_{m−1}, two samples per turn so that the two states
        // trade places instead of being copied.
        let advance = |x: &[[f64; 2]; 3], prev: &mut [[f64; 2]; 3]| {
            for ((p, x), c) in prev.iter_mut().zip(x).zip(&step) {
                *p = [c[0] * x[0] - p[0], c[1] * x[1] - p[1]];
            }
        };
        let mut pairs = contact.chunks_exact_mut(2);
        for pair in &mut pairs {
            pair[0] = sum(&x);
            advance(&x, &mut x_prev);
            pair[1] = sum(&x_prev);
            advance(&x_prev, &mut x);
        }
        if let [last] = pairs.into_remainder() {
            *last = sum(&x);
        }
    }

    /// Σ_k DLF_k sin(kθ) from sin θ and cos θ (Clenshaw's recurrence).
    fn harmonic_sum(&self, sin: f64, cos: f64) -> f64 {
        let two_cos = 2.0 * cos;
        let (mut b1, mut b2) = (0.0, 0.0);
        for &d in self.dlf.values.iter().rev() {
            (b1, b2) = (d + two_cos * b1 - b2, b1);
        }
        b1 * sin
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dlfs_follow_table_1_in_both_ranges() {
        let low = Dlf::at(2.0);
        for (k, (a, b)) in TABLE_1_LOW.iter().enumerate() {
            assert!((low.values[k] - (a * 2.0 + b)).abs() < 1e-15);
        }
        assert!(!low.extrapolated);
        // 1.91 Hz (the paper's 1.34 m/s walker): DLF_1 = −0.0698·1.91 + 1.211.
        assert!((Dlf::at(1.91).values[0] - 1.077_682).abs() < 1e-12);
        assert!((Dlf::at(1.91).values[2] - 0.419_982).abs() < 1e-12);
        let high = Dlf::at(2.36);
        assert!((high.values[0] - (-0.1784 * 2.36 + 1.463)).abs() < 1e-15);
        assert!((high.values[4] - (-0.0906 * 2.36 - 0.2132)).abs() < 1e-15);
        assert!(!high.extrapolated);
        // 2.32 Hz itself is in the low range.
        assert_eq!(Dlf::at(2.32).values[4], -0.0275 * 2.32 + 0.0608);
    }

    #[test]
    fn outside_1_6_to_2_4_hz_the_nearer_line_is_extrapolated_and_flagged() {
        let slow = Dlf::at(1.5);
        assert!(slow.extrapolated);
        assert_eq!(slow.values[1], 0.1052 * 1.5 - 0.1284);
        let fast = Dlf::at(2.5);
        assert!(fast.extrapolated);
        assert_eq!(fast.values[1], -0.4716 * 2.5 + 1.210);
        assert!(!Dlf::at(1.6).extrapolated && !Dlf::at(2.4).extrapolated);
    }

    #[test]
    fn gait_timing_follows_li_et_al() {
        let g = Gait::new(2.0);
        assert_eq!(g.period, 0.5);
        assert!((g.contact - 0.5 / 0.76).abs() < 1e-15);
        assert!(
            (g.overlap - (g.contact - g.period)).abs() < 1e-15,
            "Δt = T_c − T"
        );
        assert!((g.step_length(1.4) - 0.7).abs() < 1e-15);
    }

    #[test]
    fn footfall_force_is_the_fourier_sum_of_eq_4() {
        let g = Gait::new(1.91);
        let weight = 650.0;
        for &tau in &[0.01, 0.1, 0.2345, 0.4, 0.6] {
            let direct: f64 = (1..=5)
                .map(|k| {
                    let arg = std::f64::consts::PI * k as f64 * tau / g.contact;
                    g.dlf.values[k - 1] * arg.sin()
                })
                .sum::<f64>()
                * weight;
            assert!((g.force(weight, tau) - direct).abs() < 1e-10, "τ = {tau}");
        }
        assert_eq!(g.force(weight, -1e-3), 0.0);
        assert_eq!(g.force(weight, g.contact + 1e-3), 0.0);
        // Peak near mid-contact of about 1.2 G_p at 1.91 Hz.
        let mid = g.force(weight, 0.5 * g.contact);
        assert!((mid / weight - (1.077_682 - 0.419_982 + 0.008_275)).abs() < 1e-9);
    }

    #[test]
    fn sampling_by_recurrence_matches_direct_evaluation() {
        let g = Gait::new(2.1);
        let mut out = vec![0.0; 200];
        let (tau0, h) = (-0.0123, 0.004);
        g.sample(700.0, tau0, h, &mut out);
        for (m, &p) in out.iter().enumerate() {
            let direct = g.force(700.0, tau0 + m as f64 * h);
            assert!(
                (p - direct).abs() < 1e-12 * 700.0,
                "m = {m}: {p} vs {direct}"
            );
        }
        assert!(out.iter().any(|&p| p > 700.0));
        // Before the heel strike and after toe-off: exact zeros.
        assert_eq!(out[0], 0.0);
        assert_eq!(out[199], 0.0);
    }

    #[test]
    fn the_recurrences_rounding_error_stays_below_its_bound_at_fine_steps() {
        // Error ~ samples · ε / sin(πh/T_c): largest for slow pacing (long contact) and short
        // steps. At 1 ms, 1.6 Hz (822 samples): below 2e-11 G_p; at 5 ms below 1e-12 G_p.
        for (h, bound) in [(0.001, 2e-11), (0.005, 1e-12)] {
            for pacing in [1.6, 1.91, 2.3, 2.36] {
                let g = Gait::new(pacing);
                let n = (g.contact / h) as usize + 3;
                let mut out = vec![0.0; n];
                let tau0 = -0.3 * h;
                g.sample(1.0, tau0, h, &mut out);
                let worst = out
                    .iter()
                    .enumerate()
                    .map(|(m, &p)| (p - g.force(1.0, tau0 + m as f64 * h)).abs())
                    .fold(0.0, f64::max);
                assert!(worst < bound, "{pacing} Hz, h = {h}: {worst:e}");
            }
        }
    }
}
