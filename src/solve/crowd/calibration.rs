//! Calibration of the Social Force Model to Weidmann's speed–density law.

use rayon::prelude::*;

use super::{JobError, JobId, Population, SfmParams, Walls, Window, realise};

/// Weidmann's (1993) speed–density law, m/s: v(ρ) = 1.34 (1 − exp(−1.913 (1/ρ − 1/5.4))).
pub fn weidmann(density: f64) -> f64 {
    1.34 * (1.0 - (-1.913 * (1.0 / density - 1.0 / 5.4)).exp())
}

/// One density of a speed–density table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Row {
    /// ρ, ped/m².
    pub density: f64,
    pub n_pedestrians: usize,
    /// Steady mean walking speed ([`super::Realisation::mean_speed`]) averaged over the runs, m/s.
    pub measured: f64,
    /// Standard deviation of the per-run mean speeds, m/s.
    pub sd: f64,
    /// Weidmann's v(ρ), m/s.
    pub weidmann: f64,
    /// measured / weidmann − 1.
    pub error: f64,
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

/// The paper's densities 0.2, 0.3 … 1.5 ped/m².
pub fn paper_densities() -> Vec<f64> {
    (2..=15).map(|k| k as f64 / 10.0).collect()
}

/// Measures the steady mean walking speed at every density, `runs` realisations each, in
/// parallel (realisation `r` of density `k` uses [`JobId`] `{ case: 0, density: k, run: r }`
/// with `seed`), and compares it with Weidmann.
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
    let speeds: Vec<(usize, f64)> = jobs
        .par_iter()
        .map(|&job| {
            let rho = setup.densities[job.density as usize];
            realise(
                &setup.walls,
                &setup.population,
                rho,
                setup.window,
                params,
                &mut job.rng(setup.seed),
                false,
            )
            .map(|r| (r.n_pedestrians, r.mean_speed))
            .map_err(|error| JobError { job, error })
        })
        .collect::<Result<_, _>>()?;
    let runs = setup.runs as usize;
    Ok(setup
        .densities
        .iter()
        .zip(speeds.chunks(runs))
        .map(|(&density, chunk)| {
            let mean = chunk.iter().map(|c| c.1).sum::<f64>() / runs as f64;
            let var =
                chunk.iter().map(|c| (c.1 - mean).powi(2)).sum::<f64>() / (runs.max(2) - 1) as f64;
            let weidmann = weidmann(density);
            Row {
                density,
                n_pedestrians: chunk[0].0,
                measured: mean,
                sd: var.sqrt(),
                weidmann,
                error: mean / weidmann - 1.0,
            }
        })
        .collect())
}
