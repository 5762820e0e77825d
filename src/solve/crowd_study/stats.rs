//! Statistics over the Monte Carlo realisations of one density, each with its sampling
//! uncertainty: a signed calculation says how much a figure could move with another sample.
//!
//! - mean: standard error s/√n and Student's t-interval, mean ± t(0.975, n − 1) s/√n;
//! - sd: standard error s/√(2(n − 1)) and the χ² interval
//!   [s √((n − 1)/χ²(0.975)), s √((n − 1)/χ²(0.025))], both for normally distributed runs;
//! - p95 and max: a seeded percentile bootstrap ([`BOOTSTRAP_RESAMPLES`] resamples of the n
//!   runs, ChaCha8 from [`BOOTSTRAP_SEED`]), its standard deviation as the standard error.
//!   The bootstrap cannot reach beyond the largest run, so for the max (and for p95 with
//!   few runs) the upper end is the sample's largest value: a lower bound of the truth.

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use statrs::distribution::{ChiSquared, ContinuousCDF, StudentsT};

use crate::vocab::Stat;

/// Resamples of the bootstrap intervals of p95 and max.
pub const BOOTSTRAP_RESAMPLES: usize = 1000;
/// The bootstrap's seed: fixed, so that the same runs give the same interval.
pub const BOOTSTRAP_SEED: u64 = 0x5eed_b007;
/// The confidence level of every interval.
pub const CONFIDENCE: f64 = 0.95;

/// Mean, standard deviation, 95th percentile and maximum of a sample, and their intervals.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Stats {
    pub mean: f64,
    /// Sample standard deviation (n − 1 in the denominator); 0 for a single value.
    pub sd: f64,
    /// 95th percentile, linearly interpolated between order statistics (Hyndman & Fan's
    /// type 7, the default of R and NumPy): the value at rank 0.95 (n − 1) from 0.
    pub p95: f64,
    pub max: f64,
    /// The statistics' standard errors and 95 % intervals; `None` for a single run.
    #[serde(rename = "uncertainty", skip_serializing_if = "Option::is_none")]
    pub ci: Option<Uncertainty>,
}

/// A statistic's standard error and 95 % confidence interval.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Interval {
    pub se: f64,
    pub low: f64,
    pub high: f64,
}

impl Interval {
    /// Whether `limit` lies inside the interval: another sample could fall on its other side.
    pub fn straddles(&self, limit: f64) -> bool {
        self.low < limit && limit < self.high
    }

    /// Runs that would shrink the interval to clear `limit` from `value` at the spread seen
    /// over `runs` runs: the half-width falls as 1/√n. `None` when `value` is the limit.
    pub fn runs_to_resolve(&self, value: f64, limit: f64, runs: usize) -> Option<usize> {
        let distance = (limit - value).abs();
        let half = if limit > value {
            self.high - value
        } else {
            value - self.low
        };
        (distance > 0.0).then(|| (runs as f64 * (half / distance).powi(2)).ceil() as usize + 1)
    }

    fn map(self, f: impl Fn(f64) -> f64) -> Interval {
        Interval {
            se: f(self.se),
            low: f(self.low),
            high: f(self.high),
        }
    }
}

/// The intervals of every statistic of one sample.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Uncertainty {
    /// The number of runs n.
    pub runs: usize,
    pub mean: Interval,
    pub sd: Interval,
    pub p95: Interval,
    pub max: Interval,
}

impl Uncertainty {
    /// The interval of the statistic a check names.
    pub fn get(&self, stat: Stat) -> Interval {
        match stat {
            Stat::Mean => self.mean,
            Stat::Sd => self.sd,
            Stat::P95 => self.p95,
            Stat::Max => self.max,
        }
    }

    /// The intervals of `sorted` (ascending, n ≥ 2) with mean `mean` and sd `sd`.
    fn of(sorted: &[f64], mean: f64, sd: f64) -> Uncertainty {
        let n = sorted.len();
        let dof = (n - 1) as f64;
        let tail = (1.0 - CONFIDENCE) / 2.0;
        let t = StudentsT::new(0.0, 1.0, dof)
            .expect("n − 1 ≥ 1 degrees of freedom")
            .inverse_cdf(1.0 - tail);
        let se_mean = sd / (n as f64).sqrt();
        let chi = ChiSquared::new(dof).expect("n − 1 ≥ 1 degrees of freedom");
        let (p95, max) = bootstrap(sorted);
        Uncertainty {
            runs: n,
            mean: Interval {
                se: se_mean,
                low: mean - t * se_mean,
                high: mean + t * se_mean,
            },
            sd: Interval {
                se: sd / (2.0 * dof).sqrt(),
                low: sd * (dof / chi.inverse_cdf(1.0 - tail)).sqrt(),
                high: sd * (dof / chi.inverse_cdf(tail)).sqrt(),
            },
            p95,
            max,
        }
    }
}

/// The percentile-bootstrap intervals of p95 and max of `sorted` (ascending). Each resample
/// is drawn as counts over the sorted values, so its order statistics need no sort.
fn bootstrap(sorted: &[f64]) -> (Interval, Interval) {
    let n = sorted.len();
    let mut rng = ChaCha8Rng::seed_from_u64(BOOTSTRAP_SEED);
    let mut counts = vec![0u32; n];
    let mut p95s = Vec::with_capacity(BOOTSTRAP_RESAMPLES);
    let mut maxes = Vec::with_capacity(BOOTSTRAP_RESAMPLES);
    let rank = 0.95 * (n - 1) as f64;
    let lo = rank.floor() as usize;
    for _ in 0..BOOTSTRAP_RESAMPLES {
        counts.fill(0);
        for _ in 0..n {
            counts[rng.random_range(0..n)] += 1;
        }
        // The resample's k-th smallest value (0-based), walking the counts.
        let mut order = counts
            .iter()
            .enumerate()
            .flat_map(|(i, &c)| std::iter::repeat_n(sorted[i], c as usize));
        let below = order.nth(lo).expect("n values");
        let above = order.next().unwrap_or(below);
        p95s.push(below + (rank - lo as f64) * (above - below));
        let top = counts.iter().rposition(|&c| c > 0).expect("n draws");
        maxes.push(sorted[top]);
    }
    (
        percentile_interval(&mut p95s),
        percentile_interval(&mut maxes),
    )
}

/// The central 95 % of bootstrap replicates and their standard deviation.
fn percentile_interval(replicates: &mut [f64]) -> Interval {
    replicates.sort_by(f64::total_cmp);
    let b = replicates.len();
    let mean = replicates.iter().sum::<f64>() / b as f64;
    let se = (replicates.iter().map(|r| (r - mean).powi(2)).sum::<f64>() / (b - 1) as f64).sqrt();
    let tail = (1.0 - CONFIDENCE) / 2.0;
    let at = |q: f64| replicates[((q * b as f64).floor() as usize).min(b - 1)];
    Interval {
        se,
        low: at(tail),
        high: at(1.0 - tail),
    }
}

impl Stats {
    /// The statistic a check names.
    pub fn get(&self, stat: Stat) -> f64 {
        match stat {
            Stat::Mean => self.mean,
            Stat::Sd => self.sd,
            Stat::P95 => self.p95,
            Stat::Max => self.max,
        }
    }

    /// Every statistic and interval through `f` (e.g. rounding for a report).
    pub fn map(self, f: impl Fn(f64) -> f64) -> Stats {
        Stats {
            mean: f(self.mean),
            sd: f(self.sd),
            p95: f(self.p95),
            max: f(self.max),
            ci: self.ci.map(|u| Uncertainty {
                runs: u.runs,
                mean: u.mean.map(&f),
                sd: u.sd.map(&f),
                p95: u.p95.map(&f),
                max: u.max.map(&f),
            }),
        }
    }

    /// The interval of the statistic a check names, if there are two runs or more.
    pub fn interval(&self, stat: Stat) -> Option<Interval> {
        self.ci.map(|u| u.get(stat))
    }

    /// The statistics of `values` (at least one, all finite).
    /// The statistics of the runs `values`; `None` for no run (a density whose realisations
    /// all diverged has none to state).
    pub fn over(values: &[f64]) -> Option<Stats> {
        (!values.is_empty()).then(|| Stats::of(values))
    }

    pub fn of(values: &[f64]) -> Stats {
        assert!(!values.is_empty(), "statistics of no value");
        let n = values.len();
        let mean = values.iter().sum::<f64>() / n as f64;
        let sd = if n > 1 {
            (values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt()
        } else {
            0.0
        };
        let mut sorted = values.to_vec();
        sorted.sort_by(f64::total_cmp);
        let rank = 0.95 * (n - 1) as f64;
        let lo = rank.floor() as usize;
        let hi = (lo + 1).min(n - 1);
        let p95 = sorted[lo] + (rank - lo as f64) * (sorted[hi] - sorted[lo]);
        Stats {
            mean,
            sd,
            p95,
            max: sorted[n - 1],
            ci: (n > 1).then(|| Uncertainty::of(&sorted, mean, sd)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn statistics_of_a_known_sample() {
        let v: Vec<f64> = (1..=21).map(f64::from).collect();
        let s = Stats::of(&v);
        assert_eq!(s.mean, 11.0);
        // Σ (k − 11)² for k = 1..21 is 770; 770 / 20 = 38.5.
        assert!((s.sd - 38.5f64.sqrt()).abs() < 1e-12);
        // Rank 0.95 × 20 = 19: exactly the 20th value.
        assert_eq!(s.p95, 20.0);
        assert_eq!(s.max, 21.0);
        let s = Stats::of(&[3.0, 1.0]);
        assert!((s.p95 - 2.9).abs() < 1e-12);
        assert_eq!(Stats::of(&[4.0]).sd, 0.0);
        assert_eq!(Stats::of(&[4.0]).ci, None);
    }

    #[test]
    fn the_mean_s_interval_is_student_s_t_interval() {
        // 1 … 21: s = √38.5, SE = √(38.5 / 21) = 1.35401, t(0.975, 20) = 2.085963.
        let v: Vec<f64> = (1..=21).map(f64::from).collect();
        let u = Stats::of(&v).ci.unwrap();
        assert_eq!(u.runs, 21);
        assert!((u.mean.se - (38.5f64 / 21.0).sqrt()).abs() < 1e-12);
        let half = 2.085963 * (38.5f64 / 21.0).sqrt();
        assert!((u.mean.low - (11.0 - half)).abs() < 1e-5, "{}", u.mean.low);
        assert!((u.mean.high - (11.0 + half)).abs() < 1e-5);
        // Two runs, 1 and 3: mean 2, s = √2, SE = 1, t(0.975, 1) = 12.7062.
        let u = Stats::of(&[1.0, 3.0]).ci.unwrap();
        assert!((u.mean.se - 1.0).abs() < 1e-12);
        assert!((u.mean.high - (2.0 + 12.7062)).abs() < 1e-3);
        // The sd's χ² interval for n = 21: χ²(0.025, 20) = 9.59078, χ²(0.975, 20) = 34.1696.
        let s = 38.5f64.sqrt();
        let u = Stats::of(&v).ci.unwrap();
        assert!((u.sd.low - s * (20.0f64 / 34.1696).sqrt()).abs() < 1e-4);
        assert!((u.sd.high - s * (20.0f64 / 9.59078).sqrt()).abs() < 1e-4);
    }

    #[test]
    fn the_bootstrap_is_seeded_and_brackets_p95_and_max() {
        let v: Vec<f64> = (0..150).map(|i| ((i * 37) % 150) as f64 / 100.0).collect();
        let a = Stats::of(&v);
        assert_eq!(a, Stats::of(&v), "the same runs give the same interval");
        let u = a.ci.unwrap();
        assert!(u.p95.low <= a.p95 && a.p95 <= u.p95.high);
        assert!(u.p95.se > 0.0);
        // The bootstrap never exceeds the largest run.
        assert_eq!(u.max.high, a.max);
        assert!(u.max.low < a.max);
    }

    /// Intervals from 95 % procedures cover the true mean about 95 % of the time: 2000
    /// seeded samples of 10 runs from N(1, 0.2²).
    #[test]
    fn the_mean_s_interval_covers_the_true_mean_95_percent_of_the_time() {
        use rand_distr::{Distribution, Normal};
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let normal = Normal::new(1.0, 0.2).unwrap();
        let trials = 2000;
        let covered = (0..trials)
            .filter(|_| {
                let v: Vec<f64> = (0..10).map(|_| normal.sample(&mut rng)).collect();
                let mean = Stats::of(&v).ci.unwrap().mean;
                mean.low < 1.0 && 1.0 < mean.high
            })
            .count();
        let share = covered as f64 / trials as f64;
        // Binomial sd at 95 %: √(0.95 × 0.05 / 2000) = 0.5 %; allow four.
        assert!((share - 0.95).abs() < 0.02, "{share}");
    }

    #[test]
    fn a_limit_inside_the_interval_needs_more_runs_at_the_observed_spread() {
        let ci = Interval {
            se: 0.07,
            low: 0.96,
            high: 1.24,
        };
        assert!(ci.straddles(1.0));
        assert!(!ci.straddles(1.3));
        // Half-width 0.14 at 5 runs, 0.1 from the limit: 5 × 1.4² = 9.8, so 11 runs.
        assert_eq!(ci.runs_to_resolve(1.1, 1.0, 5), Some(11));
        assert_eq!(ci.runs_to_resolve(1.0, 1.0, 5), None);
    }
}
