//! Whole crowd studies, timed once (a criterion bench would repeat them for an hour).
//!
//! - `cargo bench --bench crowd_study` (or `-- study [runs]`): the paper's study on the
//!   Bumerang-like deck, 14 densities × 150 runs × (20 s warm-up + 120 s), every realisation
//!   simulated with its footsteps, in parallel over realisations; prints the wall time.
//! - `cargo bench --bench crowd_study -- calibrate [runs]`: the speed–density tables on the
//!   calibration corridor and on the Bumerang-like deck (default 16 runs per density).
//! - `cargo bench --bench crowd_study -- timestep [runs]`: the same table at the default SFM
//!   time step and at half of it, with the mean pacing, on the corridor (default 16 runs).
//! - `cargo bench --bench crowd_study -- scaling`: the README's scaling table: a realisation's
//!   cost against the deck's length and the density, and a study's wall time against its runs
//!   (5 s warm-up + 15 s, the fastest of three timings each).

// The binary's allocator (src/main.rs), so that the benches time what `fbs` runs.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

use std::time::Instant;

use fbs::solve::crowd::{Population, SfmParams, Walls};
use fbs::solve::crowd_study::calibration::{Setup, paper_densities, speed_density_table, table};
use fbs::solve::crowd_study::{JobId, Record, Window, realise};
use rayon::prelude::*;

#[path = "../tests/support/bumerang.rs"]
mod bumerang;

fn main() {
    let args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with('-'))
        .collect();
    let mode = args.first().map(String::as_str).unwrap_or("study");
    let runs = |default: u32| args.get(1).and_then(|r| r.parse().ok()).unwrap_or(default);
    match mode {
        "study" => study(runs(150)),
        "calibrate" => calibrate(runs(16)),
        "timestep" => timestep(runs(16)),
        "scaling" => scaling(),
        other => eprintln!("unknown mode `{other}`: study, calibrate, timestep or scaling"),
    }
}

fn study(runs: u32) {
    let params = SfmParams::default();
    let walls = Walls::from_deck(&bumerang::deck());
    let window = Window {
        warmup: 20.0,
        duration: 120.0,
    };
    let densities = paper_densities();
    let jobs: Vec<JobId> = (0..densities.len() as u32)
        .flat_map(|density| {
            (0..runs).map(move |run| JobId {
                case: 0,
                density,
                run,
            })
        })
        .collect();
    let start = Instant::now();
    let out: Vec<(usize, usize)> = jobs
        .par_iter()
        .map(|job| {
            let r = realise(
                &walls,
                &Population::paper(),
                densities[job.density as usize],
                window,
                &params,
                &mut job.rng(1),
                Record::FOOTFALLS,
            )
            .expect("realisation");
            (r.n_pedestrians, r.footfalls.len())
        })
        .collect();
    let wall = start.elapsed().as_secs_f64();
    let steps = ((window.warmup + window.duration) / params.dt).round();
    let agent_steps: f64 = out.iter().map(|o| o.0 as f64 * steps).sum();
    let footfalls: usize = out.iter().map(|o| o.1).sum();
    println!(
        "{} realisations ({} densities × {runs} runs) on the Bumerang-like deck, {:.0} s each: \
         {wall:.1} s wall on {} threads",
        jobs.len(),
        densities.len(),
        window.warmup + window.duration,
        rayon::current_num_threads()
    );
    println!(
        "{:.3e} agent-steps ({:.2} M/s), {footfalls} footfalls",
        agent_steps,
        agent_steps / wall / 1e6
    );
}

/// The fastest of three timings of `f`, s.
fn fastest(mut f: impl FnMut()) -> f64 {
    (0..3)
        .map(|_| {
            let start = Instant::now();
            f();
            start.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min)
}

/// One realisation with its footsteps, on one thread.
fn one(walls: &Walls, density: f64, window: Window, params: &SfmParams) -> usize {
    let r = realise(
        walls,
        &Population::paper(),
        density,
        window,
        params,
        &mut JobId::default().rng(1),
        Record::FOOTFALLS,
    )
    .expect("realisation");
    r.n_pedestrians
}

fn scaling() {
    let params = SfmParams::default();
    let window = Window {
        warmup: 5.0,
        duration: 15.0,
    };
    let steps = ((window.warmup + window.duration) / params.dt).round();
    let row = |what: String, n: usize, secs: f64| {
        println!(
            "| {what} | {n} | {:.1} ms | {:.0} ns |",
            1e3 * secs,
            1e9 * secs / (n as f64 * steps)
        );
    };
    println!(
        "| one realisation, 20 s, one thread | N | time | per agent-step |\n|---|---|---|---|"
    );
    for length in [40.0, 80.0, 160.0, 320.0] {
        let walls = Walls::rectangle(length, 3.5);
        let mut n = 0;
        let secs = fastest(|| n = one(&walls, 1.0, window, &params));
        row(format!("corridor {length} m × 3.5 m, 1.0 ped/m²"), n, secs);
    }
    let bumerang = Walls::from_deck(&bumerang::deck());
    for density in [0.25, 0.5, 1.0, 1.5] {
        let mut n = 0;
        let secs = fastest(|| n = one(&bumerang, density, window, &params));
        row(format!("Bumerang-like deck, {density} ped/m²"), n, secs);
    }
    println!(
        "\n| study, 14 densities × runs, 20 s each, {} threads | wall time | per run |\n|---|---|---|",
        rayon::current_num_threads()
    );
    let densities = paper_densities();
    for runs in [1u32, 2, 4, 8] {
        let secs = fastest(|| {
            let jobs: Vec<(u32, u32)> = (0..densities.len() as u32)
                .flat_map(|d| (0..runs).map(move |r| (d, r)))
                .collect();
            jobs.par_iter().for_each(|&(density, run)| {
                let job = JobId {
                    case: 0,
                    density,
                    run,
                };
                realise(
                    &bumerang,
                    &Population::paper(),
                    densities[density as usize],
                    window,
                    &params,
                    &mut job.rng(1),
                    Record::FOOTFALLS,
                )
                .expect("realisation");
            });
        });
        println!(
            "| {runs} runs | {secs:.2} s | {:.3} s |",
            secs / runs as f64
        );
    }
}

fn calibrate(runs: u32) {
    let params = SfmParams::default();
    for (title, setup) in [
        ("83 m × 3.5 m corridor", Setup::corridor(runs)),
        (
            "Bumerang-like deck",
            Setup::on(Walls::from_deck(&bumerang::deck()), runs),
        ),
    ] {
        let start = Instant::now();
        let rows = speed_density_table(&params, &setup).expect("calibration");
        let title = format!(
            "{title}, {runs} runs ({:.0} s)",
            start.elapsed().as_secs_f64()
        );
        print!("{}", table(&title, &rows));
    }
}

fn timestep(runs: u32) {
    let base = SfmParams::default();
    let setup = Setup::corridor(runs);
    for dt in [base.dt, base.dt / 2.0] {
        let params = SfmParams { dt, ..base };
        let rows = speed_density_table(&params, &setup).expect("calibration");
        print!(
            "{}",
            table(&format!("corridor, Δt = {dt} s, {runs} runs"), &rows)
        );
    }
}
