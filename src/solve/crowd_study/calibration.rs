//! Calibration of the Social Force Model to Weidmann's speed–density law.
//!
//! **Target.** With desired speeds N(1.34, 0.26) m/s, the steady mean walking speed at every
//! density 0.2, 0.3 … 1.5 ped/m² within ±5 % of Weidmann's (1993)
//! v(ρ) = 1.34 (1 − exp(−1.913 (1/ρ − 1/5.4))) m/s (issue 5, item 2).
//!
//! **Steady mean walking speed** (the `mean_speed` of a [`super::Realisation`]): the mean,
//! over every SFM step that ends in the analysed window and over every pedestrian on the deck,
//! of the velocity component along the deck in the pedestrian's own walking direction; the
//! window is the study's, a 20 s warm-up then 120 s. Per density the table averages it over
//! the runs. (On a ring every pedestrian is counted at every instant, so this is the
//! space-mean speed, the one in q = ρ v.)
//!
//! **How to rerun.** [`speed_density_table`] with [`Setup::corridor`] (the 83 m × 3.5 m
//! corridor the parameters were fitted on) or with [`Setup::on`] a scenario's deck. The
//! `crowd_study` bench prints both tables:
//! `cargo bench --bench crowd_study -- calibrate [runs]`.

use rayon::prelude::*;

use super::{JobError, JobId, Record, Window, realise};
use crate::solve::crowd::{Population, SfmParams, Walls};

/// Weidmann's (1993) speed–density law, m/s: v(ρ) = 1.34 (1 − exp(−1.913 (1/ρ − 1/5.4))),
/// zero at the jam density of 5.4 ped/m².
pub fn weidmann(density: f64) -> f64 {
    1.34 * (1.0 - (-1.913 * (1.0 / density - 1.0 / crate::model::JAM_DENSITY)).exp())
}

/// The paper's densities 0.2, 0.3 … 1.5 ped/m² (Section 4.2).
pub fn paper_densities() -> Vec<f64> {
    (2..=15).map(|k| f64::from(k) / 10.0).collect()
}

/// One density of a speed–density table.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Row {
    /// ρ, ped/m².
    pub density: f64,
    pub n_pedestrians: usize,
    /// Steady mean walking speed averaged over the runs, m/s.
    pub measured: f64,
    /// Standard deviation of the per-run mean speeds, m/s.
    pub sd: f64,
    /// Weidmann's v(ρ), m/s.
    pub weidmann: f64,
    /// measured / weidmann − 1.
    pub error: f64,
    /// Mean pacing frequency of the heel strikes in the window, averaged over the runs, Hz.
    pub mean_pacing: f64,
}

/// What a speed–density table is measured on.
#[derive(Debug, Clone, PartialEq)]
pub struct Setup {
    pub walls: Walls,
    pub population: Population,
    pub window: Window,
    pub densities: Vec<f64>,
    pub runs: u32,
    pub seed: u64,
}

impl Setup {
    /// The calibration corridor: 83 m × 3.5 m, the paper's crowd and densities, the study's
    /// 20 s + 120 s window, seed 1.
    pub fn corridor(runs: u32) -> Self {
        Setup::on(Walls::rectangle(83.0, 3.5), runs)
    }

    /// The same on other walls (a scenario's deck: [`Walls::from_deck`]).
    pub fn on(walls: Walls, runs: u32) -> Self {
        Setup {
            walls,
            population: Population::paper(),
            window: Window {
                warmup: 20.0,
                duration: 120.0,
            },
            densities: paper_densities(),
            runs,
            seed: 1,
        }
    }
}

/// Measures the steady mean walking speed at every density, `runs` realisations each, in
/// parallel (realisation `r` of density `k` uses [`JobId`] `{ case: 0, density: k, run: r }`
/// with `setup.seed`), and compares it with Weidmann.
pub fn speed_density_table(params: &SfmParams, setup: &Setup) -> Result<Vec<Row>, JobError> {
    let jobs: Vec<JobId> = (0..setup.densities.len() as u32)
        .flat_map(|density| {
            (0..setup.runs).map(move |run| JobId {
                case: 0,
                density,
                run,
            })
        })
        .collect();
    let runs: Vec<(usize, f64, f64)> = jobs
        .par_iter()
        .map(|&job| {
            realise(
                &setup.walls,
                &setup.population,
                setup.densities[job.density as usize],
                setup.window,
                params,
                &mut job.rng(setup.seed),
                Record::AVERAGES,
            )
            .map(|r| (r.n_pedestrians, r.mean_speed, r.mean_pacing))
            .map_err(|error| JobError { job, error })
        })
        .collect::<Result<_, _>>()?;
    let n = setup.runs.max(1) as usize;
    Ok(setup
        .densities
        .iter()
        .zip(runs.chunks(n))
        .map(|(&density, chunk)| {
            let speeds: Vec<f64> = chunk.iter().map(|c| c.1).collect();
            let stats = super::stats::Stats::of(&speeds);
            let weidmann = weidmann(density);
            Row {
                density,
                n_pedestrians: chunk[0].0,
                measured: stats.mean,
                sd: stats.sd,
                weidmann,
                error: stats.mean / weidmann - 1.0,
                mean_pacing: chunk.iter().map(|c| c.2).sum::<f64>() / chunk.len() as f64,
            }
        })
        .collect())
}

/// A speed–density table as aligned text under `title`, with the worst error last.
pub fn table(title: &str, rows: &[Row]) -> String {
    let mut out = format!(
        "{title}\n  ρ (ped/m²)    N   measured (m/s)  sd    Weidmann  error   pacing (Hz)\n"
    );
    for r in rows {
        out.push_str(&format!(
            "  {:>9.1} {:>5} {:>10.3} {:>9.3} {:>9.3} {:>+6.1} % {:>9.3}\n",
            r.density,
            r.n_pedestrians,
            r.measured,
            r.sd,
            r.weidmann,
            100.0 * r.error,
            r.mean_pacing
        ));
    }
    out.push_str(&format!(
        "  worst |error| {:.1} %\n",
        100.0 * worst_error(rows)
    ));
    out
}

/// The largest |measured / Weidmann − 1| of a table.
pub fn worst_error(rows: &[Row]) -> f64 {
    rows.iter().map(|r| r.error.abs()).fold(0.0, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weidmann_reference_values() {
        // crowd-model.md §4, derived from the formula.
        let table = [
            (0.2, 1.340),
            (0.5, 1.298),
            (1.0, 1.058),
            (1.2, 0.952),
            (1.5, 0.807),
        ];
        for (rho, v) in table {
            assert!((weidmann(rho) - v).abs() < 5e-4, "{rho}: {}", weidmann(rho));
        }
        assert!(weidmann(5.4).abs() < 1e-12);
        assert_eq!(paper_densities().len(), 14);
        assert!((paper_densities()[13] - 1.5).abs() < 1e-15);
    }
}
