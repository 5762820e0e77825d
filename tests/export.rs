//! `fbs run --export`: the exported files reproduce the report's numbers, independently of
//! fbs's solver, and are the same bytes on any number of threads.

use std::path::Path;
use std::process::Command;

use fbs::export::{self, File, TraceSpec};
use fbs::model::{Checked, LoadCase, Scenario};
use fbs::pipeline::{self, Options};
use fbs::solve::load::footfall::TABLE_1_LOW;
use fbs::solve::results::JobResult;
use fbs::vocab::Method;

fn scenario(file: &str, max_runs: Option<u32>) -> (fbs::Loaded, Checked<Scenario>) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenarios")
        .join(file);
    let loaded =
        fbs::load(&path).unwrap_or_else(|f| panic!("{}", f.render(fbs::diag::Style::Plain)));
    let scenario = pipeline::as_run(&loaded, Options { max_runs });
    (loaded.output, scenario)
}

fn exported(
    loaded: &fbs::Loaded,
    scenario: &Checked<Scenario>,
    spec: Option<TraceSpec>,
) -> Vec<File> {
    let jobs = export::jobs(loaded, scenario, spec).unwrap();
    export::files("s", loaded, scenario, &jobs, None).unwrap()
}

fn file<'a>(files: &'a [File], path: &str) -> &'a str {
    &files
        .iter()
        .find(|f| f.path == path)
        .unwrap_or_else(|| panic!("no {path}"))
        .text
}

/// The numeric rows of a CSV file, after its `#` lines and its header.
fn rows(text: &str) -> Vec<Vec<f64>> {
    text.lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect()
}

fn max_abs(history: &[Vec<f64>]) -> f64 {
    history.iter().fold(0.0_f64, |m, r| m.max(r[1].abs()))
}

/// Linear interpolation of a per-section column at `station`.
fn at(stations: &[f64], values: &[f64], station: f64) -> f64 {
    let k = stations
        .windows(2)
        .position(|w| station <= w[1])
        .unwrap_or(stations.len() - 2);
    let t = (station - stations[k]) / (stations[k + 1] - stations[k]);
    values[k] + t * (values[k + 1] - values[k])
}

/// The walker `edge` of the simply supported span crosses on resonance near edge C: its
/// coupled peak at C, integrated here from the exported footsteps alone (Eq. 4 for each
/// footfall, Eq. 13 and 15 for the modal mass and force, a classical Runge–Kutta of the modal
/// oscillator at a twentieth of fbs's step, Eq. 16–17 at C), is fbs's to 0.1 % (0.056 %
/// measured): what is left is fbs's linear interpolation of the force between its 5 ms nodes,
/// which attenuates the response by (ωh)²/12 = 0.033 % at the mode and more in the harmonics,
/// so fbs's peak is the lower one.
#[test]
fn a_walkers_peak_follows_from_its_exported_footsteps() {
    let (loaded, scenario) = scenario("simply-supported.fbs", None);
    let files = exported(&loaded, &scenario, None);
    let footsteps = rows(file(&files, "s/edge/footsteps.csv"));
    assert_eq!(footsteps.len(), 41, "30 m at 0.75 m steps");

    let deck = &scenario.deck;
    let mode = &scenario.modes[0];
    let stations: Vec<f64> = deck.sections.iter().map(|s| s.station).collect();
    // Eq. (13): M* = Σ m_i φ_w,i² + I_i φ_θ,i².
    let coupled_mass: f64 = (deck.sections.iter())
        .zip(mode.phi_w.iter().zip(&mode.phi_theta))
        .map(|(s, (w, t))| s.mass * w * w + s.inertia * t * t)
        .sum();
    assert!((coupled_mass - 30_300.0).abs() < 1e-6 * 30_300.0);
    let (omega, xi) = (2.0 * std::f64::consts::PI * mode.frequency, mode.damping);

    // R(t) = Σ_i P_i(t − t_i) (φ_w(x_i) + φ_θ(x_i) d_i) (Eq. 15), P_i from Eq. (4) and
    // Table 1's DLF_k = a_k f_s + b_k.
    let force = |t: f64| -> f64 {
        let mut sum = 0.0;
        for r in &footsteps {
            let (t0, station, weight, arm, pacing, contact) = (r[0], r[2], r[4], r[5], r[6], r[7]);
            let tau = t - t0;
            if !(0.0..=contact).contains(&tau) {
                continue;
            }
            let p: f64 = (TABLE_1_LOW.iter().enumerate())
                .map(|(k, (a, b))| {
                    (a * pacing + b) * ((k + 1) as f64 * std::f64::consts::PI * tau / contact).sin()
                })
                .sum::<f64>()
                * weight;
            let shape =
                at(&stations, &mode.phi_w, station) + at(&stations, &mode.phi_theta, station) * arm;
            sum += p * shape;
        }
        sum / coupled_mass
    };
    let accel = |t: f64, q: f64, v: f64| force(t) - 2.0 * xi * omega * v - omega * omega * q;

    let history = rows(file(&files, "s/edge/accel-coupled-S10-C.csv"));
    let end = history.last().unwrap()[0];
    let section = deck.sections.iter().position(|s| s.name == "S10").unwrap();
    let e_c = deck.sections[section].c;
    let shape_c = mode.phi_w[section] + mode.phi_theta[section] * e_c;
    let h = 0.25e-3;
    let (mut t, mut q, mut v, mut peak) = (0.0, 0.0, 0.0, 0.0_f64);
    while t < end {
        let (k1q, k1v) = (v, accel(t, q, v));
        let (k2q, k2v) = (
            v + 0.5 * h * k1v,
            accel(t + 0.5 * h, q + 0.5 * h * k1q, v + 0.5 * h * k1v),
        );
        let (k3q, k3v) = (
            v + 0.5 * h * k2v,
            accel(t + 0.5 * h, q + 0.5 * h * k2q, v + 0.5 * h * k2v),
        );
        let (k4q, k4v) = (v + h * k3v, accel(t + h, q + h * k3q, v + h * k3v));
        q += h / 6.0 * (k1q + 2.0 * k2q + 2.0 * k3q + k4q);
        v += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        t += h;
        peak = peak.max((shape_c * accel(t, q, v)).abs());
    }

    let results = fbs::solve::run(&scenario, &fbs::plan::plan(&scenario)).unwrap();
    let reported = walker_peak(&results, "edge", None, Method::Coupled, "C");
    assert!(
        reported < peak && peak - reported < 1e-3 * reported,
        "integrated {peak} vs reported {reported}"
    );
}

/// The peak of `method` at `point` of walker case `case` (at sweep offset `offset`).
fn walker_peak(
    results: &[JobResult],
    case: &str,
    offset: Option<f64>,
    method: Method,
    point: &str,
) -> f64 {
    results
        .iter()
        .find_map(|r| match r {
            JobResult::Walker(w) if w.name == case && w.offset == offset => Some(w),
            _ => None,
        })
        .unwrap()
        .analysed
        .results
        .iter()
        .find(|r| r.method == method)
        .unwrap()
        .points
        .iter()
        .find(|p| p.name == point)
        .unwrap()
        .metrics
        .unwrap()
        .peak_accel
}

/// Every exported history's max |a| on its nodes is the reported peak, which fbs finds
/// between the nodes too: equal, or above by less than (ωh)²/8 = 0.05 % at 2 Hz and 5 ms.
#[test]
fn every_exported_history_peaks_at_the_reported_peak() {
    let (loaded, scenario) = scenario("simply-supported.fbs", None);
    let files = exported(&loaded, &scenario, None);
    let results = fbs::solve::run(&scenario, &fbs::plan::plan(&scenario)).unwrap();
    let mut checked = 0;
    for case in ["centre", "edge"] {
        for method in [Method::Bending, Method::Coupled, Method::Factors] {
            for point in ["A", "G", "C"] {
                let path = format!("s/{case}/accel-{}-S10-{point}.csv", method.keyword());
                let history = max_abs(&rows(file(&files, &path)));
                let peak = walker_peak(&results, case, None, method, point);
                assert!(
                    history <= peak * (1.0 + 1e-12) && history > peak * (1.0 - 5e-4),
                    "{path}: {history} vs {peak}"
                );
                checked += 1;
            }
        }
    }
    // The sweep: one folder per offset.
    let history = max_abs(&rows(file(
        &files,
        "s/sweep/offset=-0.900m/accel-coupled-S10-C.csv",
    )));
    let peak = walker_peak(&results, "sweep", Some(-0.9), Method::Coupled, "C");
    assert!(history <= peak && history > peak * (1.0 - 5e-4));
    assert_eq!(checked, 18);
}

/// A traced crowd realisation is the very run of the study: its output is the job's, its
/// exported histories peak at that run's peaks, its footsteps and trajectories are every
/// pedestrian's; and every file is the same bytes on one thread and on three.
#[test]
fn a_traced_crowd_realisation_is_the_studys_own_and_its_files_are_deterministic() {
    let (loaded, scenario) = scenario("crowd-quick.fbs", Some(2));
    let spec = TraceSpec {
        density: 0.5,
        run: 2,
    };
    let on = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| exported(&loaded, &scenario, Some(spec)))
    };
    let files = on(1);
    assert_eq!(files, on(3));

    let job = fbs::plan::Job::Crowd(fbs::plan::CrowdJob {
        case: 0,
        density: 0,
        run: 1,
        variant: 0,
    });
    let trace = fbs::solve::trace::trace(&scenario, &job).unwrap();
    let run = fbs::solve::run_job(&scenario, &job).unwrap();
    assert_eq!(trace.output, run);
    let fbs::solve::JobOutput::CrowdRun(run) = run else {
        panic!("a crowd run")
    };
    let dir = "s/commuters/density=0.5,run=2";
    for result in &run.results {
        for point in &result.points {
            let path = format!(
                "{dir}/accel-{}-S10-{}.csv",
                result.method.keyword(),
                point.name
            );
            let history = max_abs(&rows(file(&files, &path)));
            let peak = point.metrics.unwrap().peak_accel;
            assert!(
                history <= peak * (1.0 + 1e-12) && history > peak * (1.0 - 2e-3),
                "{path}: {history} vs {peak}"
            );
        }
    }
    let LoadCase::Crowd(crowd) = &scenario.cases[0] else {
        panic!("a crowd case")
    };
    let footsteps = rows(file(&files, &format!("{dir}/footsteps.csv")));
    assert_eq!(footsteps.len(), run.footfalls);
    let n = run.n_pedestrians;
    let trajectories = rows(file(&files, &format!("{dir}/trajectories.csv")));
    // Every pedestrian at the end of every 50 ms step of the window, from its start.
    let steps = (crowd.duration / 0.05).round() as usize + 1;
    assert_eq!(trajectories.len(), n * steps);
    assert!(footsteps.iter().all(|r| (r[1] as usize) < n));
    // A pedestrian's speed stays within what people walk; the deck is 3 m wide.
    assert!(trajectories.iter().all(|r| r[4] < 3.0 && r[3].abs() < 1.5));
    // The mean speed of the realisation is the trajectories' (to the standing and the
    // direction: speeds along the deck are at most |v|).
    let mean = trajectories.iter().map(|r| r[4]).sum::<f64>() / trajectories.len() as f64;
    assert!(mean >= run.mean_speed - 1e-9 && mean < run.mean_speed * 1.1);
}

fn fbs(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_fbs"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env("NO_COLOR", "1")
        .output()
        .unwrap()
}

#[test]
fn a_trace_the_scenario_cannot_honour_is_a_located_usage_error_before_anything_runs() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("export");
    let export = out.to_str().unwrap();
    let run = |trace: &str| {
        fbs(&[
            "run",
            "scenarios/crowd-quick.fbs",
            "--runs",
            "2",
            "--export",
            export,
            "--trace",
            trace,
        ])
    };
    let no_density = run("density=0.7,run=1");
    assert_eq!(no_density.status.code(), Some(2));
    let err = String::from_utf8_lossy(&no_density.stderr);
    assert!(err.contains("error[E181]"), "{err}");
    assert!(err.contains("crowd-quick.fbs:62:3"), "{err}");
    assert!(err.contains("`commuters` studies 0.5, 0.8 ped/m²"), "{err}");
    let no_run = run("density=0.8,run=3");
    assert_eq!(no_run.status.code(), Some(2));
    let err = String::from_utf8_lossy(&no_run.stderr);
    assert!(err.contains("crowd-quick.fbs:63:3"), "{err}");
    assert!(err.contains("cut to 2 by `--runs`"), "{err}");
    // Nothing ran, so nothing was exported.
    assert!(std::fs::read_dir(&out).map_or(true, |mut d| d.next().is_none()));

    let bad = fbs(&[
        "run",
        "scenarios/two-modes.fbs",
        "--export",
        export,
        "--trace",
        "run=1",
    ]);
    assert_eq!(bad.status.code(), Some(2));
}

#[test]
fn an_export_folder_that_cannot_be_written_stops_the_run_before_it_starts() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("a-file");
    std::fs::write(&file, "").unwrap();
    let out = fbs(&[
        "run",
        "scenarios/simply-supported.fbs",
        "--export",
        file.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("cannot export into"), "{err}");
    assert!(out.stdout.is_empty(), "no report either");
}

#[test]
fn an_export_writes_its_files_with_units_and_provenance() {
    let dir = tempfile::tempdir().unwrap();
    let out = fbs(&[
        "run",
        "scenarios/simply-supported.fbs",
        "--export",
        dir.path().to_str().unwrap(),
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(
        dir.path()
            .join("simply-supported/centre/accel-bending-S10-G.csv"),
    )
    .unwrap();
    let source =
        std::fs::read(Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/simply-supported.fbs"))
            .unwrap();
    let sha = fbs::source::digest::sha256_hex(&source);
    assert!(text.starts_with(&format!("# fbs {}", env!("CARGO_PKG_VERSION"))));
    assert!(text.contains(&format!("sha256 {sha}")), "{text}");
    assert!(text.contains("# pedestrian `centre`\n# method bending, point G"));
    assert!(text.contains("\ntime_s,accel_m_s2\n0,0\n"));
    let sweeps = std::fs::read_dir(dir.path().join("simply-supported/sweep")).unwrap();
    assert_eq!(sweeps.count(), 11, "one folder per offset");
}
