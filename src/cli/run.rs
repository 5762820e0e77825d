//! `fbs run`: load every scenario first (nothing runs if one is invalid), then plan, solve,
//! assess and report each; reports are printed, or written atomically into a folder.

use std::io::{IsTerminal, Write};
use std::num::{NonZeroU32, NonZeroUsize};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};

use super::shard::ShardSpec;
use super::{Exit, default_threads, report, style, write_atomically};
use crate::assess::outcome::Outcome;
use crate::catalogue::{self, selection::Layer};
use crate::config::{self, Config};
use crate::diag::{self, Warned};
use crate::export::{self, TraceSpec};
use crate::model::LoadCase;
use crate::plan::{Job, Shard};
use crate::report::{self as reports, Format, Report};
use crate::shard::{self as shards, Study};
use crate::solve::{Control, Progress, Record, SolveError};
use crate::source::SourceId;
use crate::{Loaded, budget, pipeline};

#[derive(Debug, Args)]
pub struct RunArgs {
    /// Scenario files (`*.fbs`)
    #[arg(required = true, value_name = "FILE")]
    files: Vec<PathBuf>,
    /// Report formats, repeated or comma-separated [default: from fbs.toml, else text]
    #[arg(long, value_enum, value_delimiter = ',', value_name = "FORMAT")]
    format: Vec<Format>,
    /// Write each report as DIR/NAME.txt, .json, .md, .html (NAME: the scenario's file name
    /// without `.fbs`); the text report is still printed
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Rules to run, replacing the selection of fbs.toml and the scenario: rule sets, codes
    /// or code prefixes, comma-separated (`--select en1990,SETRA-COMFORT`)
    #[arg(long, value_delimiter = ',', value_name = "SELECTOR")]
    select: Option<Vec<String>>,
    /// Rules to add to the selection
    #[arg(long, value_delimiter = ',', value_name = "SELECTOR")]
    extend_select: Vec<String>,
    /// Rules to leave out
    #[arg(long, value_delimiter = ',', value_name = "SELECTOR")]
    ignore: Vec<String>,
    /// Do not read fbs.toml
    #[arg(long)]
    no_config: bool,
    /// Worker threads [default: one per core]; reports are identical for any number
    #[arg(long, value_name = "N")]
    threads: Option<NonZeroUsize>,
    /// At most N Monte Carlo runs per crowd density: a quick look before the full study
    /// (the report says how many ran)
    #[arg(long, value_name = "N")]
    runs: Option<NonZeroU32>,
    #[command(flatten)]
    deny: super::Deny,
    /// Compute one shard of the jobs and write its partial result, NAME.part-K-of-N.json (in
    /// the output folder, else here), instead of reports; `fbs merge` makes the reports of all
    /// the parts. `K/N`: shard K of N, from 0; `auto`: this Slurm array task's place in its
    /// array; `auto/N`: that, or this pod's `JOB_COMPLETION_INDEX` in a Kubernetes Indexed Job
    /// of N completions
    #[arg(long, value_name = "K/N|auto|auto/N", conflicts_with = "format")]
    shard: Option<ShardSpec>,
    /// Also write the time histories behind each report as CSV files in DIR/NAME/, one folder
    /// per load case and job (each offset of a sweep, the traced crowd realisation):
    /// `accel-METHOD-SECTION-POINT.csv` (time_s, accel_m_s2) per method and response point,
    /// `footsteps.csv` (time_s, pedestrian, station_m, offset_m, force_amplitude_n, arm_m,
    /// pacing_hz, contact_s) and, for crowds, `trajectories.csv` (time_s, pedestrian,
    /// station_m, offset_m, speed_m_s); offsets are from the centreline, arms from G. Each file
    /// opens with `#` lines: fbs version, scenario SHA-256, case, method, point, units
    #[arg(long, value_name = "DIR", conflicts_with = "shard")]
    export: Option<PathBuf>,
    /// With `--export`: the crowd realisation to export, run K (from 1) at density D ped/m²
    /// of every crowd that studies it; without it, crowds export nothing
    #[arg(long, value_name = "density=D,run=K", requires = "export")]
    trace: Option<TraceSpec>,
    /// Run scenarios whose estimated work or memory exceeds the budget (E180) anyway; also
    /// `allow-large = true` under `[run]` in fbs.toml
    #[arg(long)]
    allow_large: bool,
}

/// Most worker threads `--threads` takes: beyond the cores of any machine fbs runs on, each
/// thread only adds its stack.
const MAX_THREADS: usize = 1024;

/// Set by Ctrl-C: the running scenario stops (walkers between jobs, crowd realisations within
/// a simulation step) and nothing more is written.
static INTERRUPTED: AtomicBool = AtomicBool::new(false);

/// One scenario ready to run, with where its reports go.
struct Planned {
    loaded: Warned<Loaded>,
    /// The report's name: the scenario's file stem.
    name: String,
    layers: Vec<Layer>,
    formats: Vec<Format>,
    out: Option<PathBuf>,
    /// With `--export`: its folder and the jobs to trace.
    export: Option<(PathBuf, Vec<Job>)>,
}

pub fn run(args: &RunArgs) -> Exit {
    let Some(cli_layer) = cli_layer(args) else {
        return Exit::Invalid;
    };
    if let Some(n) = args.threads {
        if n.get() > MAX_THREADS {
            eprintln!(
                "error: `--threads {n}` is more than {MAX_THREADS}\n  help: give at most one thread per core ({} here); reports are the same for any number",
                default_threads()
            );
            return Exit::Invalid;
        }
        // The pool exists already only when fbs runs inside another program (tests).
        if let Err(e) = rayon::ThreadPoolBuilder::new()
            .num_threads(n.get())
            .build_global()
            && rayon::current_num_threads() != n.get()
        {
            eprintln!("error: cannot start {n} worker threads: {e}");
            return Exit::Invalid;
        }
    }
    let shard = match args
        .shard
        .map(|spec| spec.resolve(|name| std::env::var(name).ok()))
    {
        None => None,
        Some(Ok(shard)) => Some(shard),
        Some(Err(e)) => {
            eprintln!("error: invalid value for '--shard': {e}");
            return Exit::Invalid;
        }
    };
    let Some(planned) = prepare(args, &cli_layer, shard) else {
        return Exit::Invalid;
    };
    // Without a handler (another one is installed), Ctrl-C still kills the process before
    // any report is renamed into place: the files are written atomically.
    // The first Ctrl-C stops every running realisation within a simulation step and writes
    // nothing; a second one, for a user who will not wait even that long, exits at once.
    let _ = ctrlc::set_handler(|| {
        if INTERRUPTED.swap(true, Ordering::Relaxed) {
            eprintln!("fbs: interrupted twice; exiting at once");
            std::process::exit(Exit::Interrupted as i32);
        }
    });
    let mut exit = Exit::Ok;
    for p in &planned {
        let bar = progress_bar(&p.name);
        // The bar advances by work (body-seconds simulated), so that its time left holds when
        // the densest crowds come last; the message counts jobs.
        let tick = |progress: Progress| {
            bar.set_length(progress.work.round() as u64);
            bar.set_position(progress.work_done.round() as u64);
            let rate = progress.done as f64 / bar.elapsed().as_secs_f64().max(1e-3);
            bar.set_message(format!(
                "{}/{} jobs, {rate:.0} per second",
                progress.done, progress.jobs
            ));
        };
        let control = Control {
            progress: Some(&tick),
            cancel: Some(&INTERRUPTED),
            record: record(&p.formats, shard.is_some()),
        };
        let options = pipeline::Options {
            max_runs: args.runs.map(NonZeroU32::get),
        };
        if let Some(shard) = shard {
            let scenario = &pipeline::as_run(&p.loaded, options);
            let study = Study::new(
                p.loaded.sources.scenario().name.clone(),
                p.loaded.sources.digest(),
                scenario,
                options.max_runs,
                p.layers.clone(),
            );
            let outcome = shards::run(scenario, study, shard, control);
            bar.finish_and_clear();
            match outcome
                .map_err(|e| failed(p, e, "partial result"))
                .and_then(|part| write_part(p, &part))
            {
                Ok(()) => {}
                Err(Exit::Interrupted) => return Exit::Interrupted,
                Err(e) => exit = exit.max(e),
            }
            continue;
        }
        let outcome = pipeline::run_with(&p.name, &p.loaded, &p.layers, options, control);
        bar.finish_and_clear();
        let report = match outcome {
            Ok(report) => report,
            Err(e) => match failed(p, e, "report") {
                Exit::Interrupted => return Exit::Interrupted,
                e => {
                    exit = exit.max(e);
                    continue;
                }
            },
        };
        if let Err(e) = emit(&p.name, &p.formats, p.out.as_deref(), &report) {
            if e.kind() == std::io::ErrorKind::BrokenPipe {
                // The reader of standard output wanted no more (`| head`).
                return exit.max(verdict_exit(&report));
            }
            eprintln!("error: {e}");
            exit = exit.max(Exit::Internal);
            continue;
        }
        if let Some((dir, jobs)) = &p.export {
            let scenario = pipeline::as_run(&p.loaded, options);
            let written = export::files(
                &p.name,
                &p.loaded,
                &scenario,
                jobs,
                pipeline::commit().as_deref(),
            )
            .map_err(|e| failed(p, e, "export"))
            .and_then(|files| write_export(dir, &files));
            match written {
                Ok(()) => {}
                Err(Exit::Interrupted) => return Exit::Interrupted,
                Err(e) => {
                    exit = exit.max(e);
                    continue;
                }
            }
        }
        exit = exit.max(verdict_exit(&report));
    }
    exit
}

/// Writes the export's files into `dir`, each atomically, and says where they went.
fn write_export(dir: &Path, files: &[export::File]) -> Result<(), Exit> {
    for file in files {
        let target = dir.join(&file.path);
        let written = target
            .parent()
            .map_or(Ok(()), std::fs::create_dir_all)
            .and_then(|()| write_atomically(&target, &file.text))
            .map_err(|e| annotate(e, &target));
        if let Err(e) = written {
            eprintln!("error: {e}");
            return Err(Exit::Internal);
        }
    }
    if let Some(first) = files.first() {
        let folder = first.path.split('/').next().unwrap_or_default();
        eprintln!(
            "exported {} files into {}",
            files.len(),
            dir.join(folder).display()
        );
    }
    Ok(())
}

/// 0 for a pass, 1 for a fail or an inconclusive verdict.
pub(super) fn verdict_exit(report: &Report) -> Exit {
    if report.verdict.outcome == Outcome::Pass {
        Exit::Ok
    } else {
        Exit::Fail
    }
}

/// Says why a scenario's run stopped: Ctrl-C, or a job that failed (a bug, or a scenario far
/// outside engineering ranges).
fn failed(p: &Planned, e: SolveError, what: &str) -> Exit {
    if e == SolveError::Cancelled {
        eprintln!("fbs: interrupted; no {what} was written for `{}`", p.name);
        return Exit::Interrupted;
    }
    eprintln!(
        "fbs: internal error in `{}`: {e}\nthis is a bug in fbs or a scenario far outside \
         engineering ranges; nothing was written for it",
        p.loaded.sources.scenario().name
    );
    Exit::Internal
}

/// Writes a shard's part as OUT/NAME.part-K-of-N.json (K padded so that the parts sort), or
/// in the current folder without an output folder.
fn write_part(p: &Planned, part: &shards::Part) -> Result<(), Exit> {
    let dir = p.out.as_deref().unwrap_or(Path::new("."));
    let Shard { index, count } = part.shard;
    let width = (count - 1).to_string().len();
    let target = dir.join(format!("{}.part-{index:0width$}-of-{count}.json", p.name));
    let written = std::fs::create_dir_all(dir)
        .map_err(|e| annotate(e, dir))
        .and_then(|()| {
            write_atomically(&target, &shards::to_json(part)).map_err(|e| annotate(e, &target))
        });
    match written {
        Ok(()) => {
            eprintln!(
                "wrote {} (shard {}, {} of {} jobs)",
                target.display(),
                part.shard,
                part.outputs.len(),
                part.study.jobs
            );
            Ok(())
        }
        Err(e) => {
            eprintln!("error: {e}");
            Err(Exit::Internal)
        }
    }
}

/// A progress bar over a scenario's jobs on stderr when it is a terminal; hidden otherwise,
/// so that logs and pipes stay clean.
fn progress_bar(name: &str) -> ProgressBar {
    if !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(0).with_prefix(name.to_owned());
    let style =
        ProgressStyle::with_template("{prefix} [{bar:30}] {percent:>3} % ({msg}), {eta} left")
            .expect("a valid template")
            .progress_chars("=> ");
    bar.set_style(style);
    bar
}

/// The command line's rule layer; unknown selectors are reported.
fn cli_layer(args: &RunArgs) -> Option<Layer> {
    let all = args
        .select
        .iter()
        .flatten()
        .chain(&args.extend_select)
        .chain(&args.ignore);
    let mut ok = true;
    for selector in all {
        if let Err(problem) = catalogue::parse_selector(selector) {
            eprint!("{}", problem.unplaced());
            ok = false;
        }
    }
    ok.then(|| Layer {
        select: args.select.clone(),
        extend_select: args.extend_select.clone(),
        ignore: args.ignore.clone(),
        options: Vec::new(),
    })
}

/// The acceleration histories a run keeps: those the HTML report draws when it is written
/// here or, for a shard, may be written by `fbs merge`; none for the other formats.
fn record(formats: &[Format], sharded: bool) -> Record {
    if sharded || formats.contains(&Format::Html) {
        Record::Drawn
    } else {
        Record::None
    }
}

/// Loads every scenario and its `fbs.toml`, reporting every failure; `None` if any failed,
/// so that nothing runs and nothing is written.
fn prepare(args: &RunArgs, cli_layer: &Layer, shard: Option<Shard>) -> Option<Vec<Planned>> {
    let mut planned = Vec::new();
    let mut failed = false;
    for path in &args.files {
        let Some((loaded, config)) = load_with_config(path, args.no_config) else {
            failed = true;
            continue;
        };
        if args.deny.stops(&loaded, &config) {
            failed = true;
            continue;
        }
        let formats = if !args.format.is_empty() {
            dedup(&args.format)
        } else {
            config.formats.clone().unwrap_or_else(|| vec![Format::Text])
        };
        let run = budget::Run {
            runs: args.runs.map(NonZeroU32::get),
            threads: args.threads.map_or_else(default_threads, NonZeroUsize::get),
            record: record(&formats, shard.is_some()),
            shard,
        };
        let loaded = match budget::enforce(loaded, run, args.allow_large || config.allow_large) {
            Ok(loaded) => loaded,
            Err(failure) => {
                report(&failure);
                failed = true;
                continue;
            }
        };
        let name = path
            .file_stem()
            .map_or_else(|| "report".into(), |s| s.to_string_lossy().into_owned());
        let layers = vec![
            config.rules.clone(),
            pipeline::scenario_layer(&loaded.scenario.rules),
            cli_layer.clone(),
        ];
        let out = args.out.clone().or(config.out);
        let export = match &args.export {
            None => None,
            Some(dir) => {
                let options = pipeline::Options {
                    max_runs: args.runs.map(NonZeroU32::get),
                };
                match export::jobs(&loaded, &pipeline::as_run(&loaded, options), args.trace) {
                    Ok(jobs) => {
                        if args.trace.is_none() {
                            for case in &loaded.scenario.cases {
                                if let LoadCase::Crowd(crowd) = case {
                                    eprintln!(
                                        "note: crowd `{}` exports nothing without `--trace density=…,run=…`",
                                        crowd.name
                                    );
                                }
                            }
                        }
                        Some((dir.clone(), jobs))
                    }
                    Err(e) => {
                        let text = match e.span {
                            Some(span) => diag::render(
                                &[e.problem.at(SourceId::SCENARIO, span)],
                                &loaded.sources,
                                style(),
                            ),
                            None => e.problem.unplaced(),
                        };
                        eprint!("{text}");
                        failed = true;
                        continue;
                    }
                }
            }
        };
        planned.push(Planned {
            loaded,
            name,
            layers,
            formats,
            out,
            export,
        });
    }
    if failed {
        return None;
    }
    // Every output folder is made and tried before anything runs: a run of hours must not end
    // in a folder it cannot write. Canonical paths then find two scenarios writing one file
    // even through different spellings or links of the folder.
    for p in &mut planned {
        if let Some(dir) = &p.out {
            match usable_folder(dir) {
                Ok(canonical) => p.out = Some(canonical),
                Err(e) => {
                    eprintln!(
                        "error: cannot write reports into `{}`: {e}\n  help: give `--out` (or `out` in fbs.toml) a folder you can write, or one that does not exist yet",
                        dir.display()
                    );
                    failed = true;
                }
            }
        }
        if let Some((dir, _)) = &mut p.export {
            match usable_folder(dir) {
                Ok(canonical) => *dir = canonical,
                Err(e) => {
                    eprintln!(
                        "error: cannot export into `{}`: {e}\n  help: give `--export` a folder you can write, or one that does not exist yet",
                        dir.display()
                    );
                    failed = true;
                }
            }
        }
    }
    failed |= clashing_outputs(&planned, |p| p.out.as_deref(), "reports");
    failed |= clashing_outputs(
        &planned,
        |p| p.export.as_ref().map(|e| e.0.as_path()),
        "exports",
    );
    (!failed).then_some(planned)
}

/// `dir`, made if needed, as a canonical path, once a file could be created in it: not a file,
/// a dangling link or a read-only folder.
fn usable_folder(dir: &Path) -> std::io::Result<PathBuf> {
    let meta = std::fs::symlink_metadata(dir);
    if meta.as_ref().is_ok_and(|m| m.file_type().is_symlink()) && !dir.exists() {
        return Err(std::io::Error::other("it is a symbolic link to nothing"));
    }
    if meta.is_ok() && !dir.is_dir() {
        return Err(std::io::Error::other("it is a file, not a folder"));
    }
    std::fs::create_dir_all(dir)?;
    tempfile::tempfile_in(dir)?;
    std::fs::canonicalize(dir)
}

/// Loads a scenario, printing its warnings, and the `fbs.toml` that applies to it (the
/// defaults with `no_config`); `None` once the failure is printed.
pub(super) fn load_with_config(path: &Path, no_config: bool) -> Option<(Warned<Loaded>, Config)> {
    let loaded = match crate::load(path) {
        Ok(loaded) => {
            eprint!("{}", loaded.render_warnings(style()));
            loaded
        }
        Err(failure) => {
            report(&failure);
            return None;
        }
    };
    if no_config {
        return Some((loaded, Config::default()));
    }
    match config::for_scenario(path) {
        Ok(config) => Some((loaded, config)),
        Err(failure) => {
            report(&failure);
            None
        }
    }
}

pub(super) fn dedup(formats: &[Format]) -> Vec<Format> {
    let mut out = Vec::new();
    for f in formats {
        if !out.contains(f) {
            out.push(*f);
        }
    }
    out
}

/// Two scenarios that would write the same report file or export folder (`what`, in the
/// folder `dir` gives): an error before anything runs.
fn clashing_outputs(
    planned: &[Planned],
    dir: impl Fn(&Planned) -> Option<&Path>,
    what: &str,
) -> bool {
    let mut seen: Vec<(PathBuf, &str)> = Vec::new();
    let mut clash = false;
    for p in planned {
        let Some(dir) = dir(p) else { continue };
        let target = dir.join(&p.name);
        let scenario = p.loaded.sources.scenario().name.as_str();
        if let Some((_, first)) = seen.iter().find(|(t, _)| *t == target) {
            eprintln!(
                "error: `{first}` and `{scenario}` would both write their {what} as `{}`\n  \
                 help: rename one of the scenarios, or run them with different output folders",
                target.display()
            );
            clash = true;
        }
        seen.push((target, scenario));
    }
    clash
}

/// Prints the report in `formats`, or writes its files as `out`/`name`.EXT and prints the text
/// report and where they went.
pub(super) fn emit(
    name: &str,
    formats: &[Format],
    out: Option<&Path>,
    report: &Report,
) -> std::io::Result<()> {
    let mut stdout = anstream::stdout().lock();
    match out {
        None => {
            for &format in formats {
                stdout.write_all(reports::render(report, format, true).as_bytes())?;
            }
        }
        Some(dir) => {
            std::fs::create_dir_all(dir).map_err(|e| annotate(e, dir))?;
            // Two runs into one folder write their sets one after the other, never mixed: each
            // holds a lock on the folder itself (no lock file is left among the reports; where
            // a folder cannot be opened as a file, as on Windows, sets are written unlocked).
            let lock = std::fs::File::open(dir).and_then(|f| f.lock().map(|()| f));
            let mut written = Vec::new();
            for &format in formats {
                let target = dir.join(format!("{name}.{}", format.extension()));
                let text = reports::render(report, format, false);
                write_atomically(&target, &text).map_err(|e| annotate(e, &target))?;
                written.push(target.display().to_string());
            }
            if formats.contains(&Format::Text) {
                stdout.write_all(reports::render(report, Format::Text, true).as_bytes())?;
            }
            drop(lock);
            eprintln!("wrote {}", written.join(", "));
        }
    }
    stdout.flush()
}

pub(super) fn annotate(e: std::io::Error, path: &Path) -> std::io::Error {
    std::io::Error::new(e.kind(), format!("cannot write `{}`: {e}", path.display()))
}
