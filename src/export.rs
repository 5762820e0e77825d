//! `fbs run --export DIR`: the time histories behind a report, as CSV, so that a result can be
//! checked in another tool.
//!
//! Per scenario, per load case, per job (a walker's crossing, each offset of a sweep, and the
//! crowd realisation that `--trace density=…,run=…` chooses) a folder of files:
//!
//! - `accel-METHOD-SECTION-POINT.csv`: the acceleration history `time_s,accel_m_s2` of one
//!   method at one response point, on the solver's grid;
//! - `footsteps.csv`: every footfall, `time_s,pedestrian,station_m,offset_m,
//!   force_amplitude_n,arm_m,pacing_hz,contact_s` — with them and the modes, Eq. (4), (7) and
//!   (15) give the modal forces anew;
//! - `trajectories.csv` (crowds): `time_s,pedestrian,station_m,offset_m,speed_m_s` of every
//!   pedestrian at the end of every simulation step of the analysed window.
//!
//! Each file opens with `#` lines naming fbs's version, the scenario's SHA-256, the case, the
//! job, the method and point, and the columns with their units. The jobs are run again through
//! [`trace::trace`], which keeps what results do not; they are pure and seeded, so the files
//! are byte-identical for the same input on any number of threads, and their peaks are the
//! report's.

use std::fmt::Write as _;
use std::str::FromStr;

use rayon::prelude::*;

use crate::diag::{Code, Problem};
use crate::load::Loaded;
use crate::model::{Checked, DeckLine, LoadCase, Scenario};
use crate::plan::{self, CrowdJob, Job, WalkPath};
use crate::solve::SolveError;
use crate::solve::load::footfall::contact_time;
use crate::solve::trace::{self, Trace};
use crate::source::Span;
use crate::source::digest::sha256_hex;
use crate::syntax::ast::{CrowdStmt, ItemKind};

/// `--trace density=ρ,run=k`: the crowd realisation to export, run k counted from 1 at
/// density ρ ped/m² of every crowd case that studies it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TraceSpec {
    pub density: f64,
    pub run: u32,
}

impl FromStr for TraceSpec {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        let (mut density, mut run) = (None, None);
        for part in s.split(',') {
            let (key, value) = part
                .split_once('=')
                .ok_or_else(|| format!("`{part}` is not KEY=VALUE"))?;
            match key.trim() {
                "density" => {
                    density = Some(
                        (value.trim().parse::<f64>().ok())
                            .filter(|d| d.is_finite() && *d > 0.0)
                            .ok_or_else(|| {
                                format!("density `{value}` is not a positive number of ped/m²")
                            })?,
                    )
                }
                "run" => {
                    run = Some(
                        (value.trim().parse::<u32>().ok())
                            .filter(|&r| r >= 1)
                            .ok_or_else(|| format!("run `{value}` is not a whole number from 1"))?,
                    )
                }
                other => return Err(format!("unknown key `{other}`: give density and run")),
            }
        }
        match (density, run) {
            (Some(density), Some(run)) => Ok(TraceSpec { density, run }),
            _ => Err("give both, as `density=1.0,run=3`".into()),
        }
    }
}

/// A `--trace` that the scenario cannot honour (E181), and where in it to point.
#[derive(Debug, Clone, PartialEq)]
pub struct TraceError {
    pub problem: Problem,
    /// The crowd's `density` or `runs` line, or its name; `None` without any crowd.
    pub span: Option<Span>,
}

/// A file to write, its path relative to the export folder.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct File {
    pub path: String,
    pub text: String,
}

/// The jobs to export from `scenario` (as it runs: `--runs` applied): every walker job, and
/// with `spec` the chosen realisation of every crowd case that has its density. A density
/// no crowd has, or a run past a crowd's runs, is an E181 error.
pub fn jobs(
    loaded: &Loaded,
    scenario: &Checked<Scenario>,
    spec: Option<TraceSpec>,
) -> Result<Vec<Job>, TraceError> {
    let mut jobs: Vec<Job> = plan::plan(scenario)
        .into_iter()
        .filter(|j| matches!(j, Job::Walker(_)))
        .collect();
    let Some(spec) = spec else {
        return Ok(jobs);
    };
    let crowds: Vec<(usize, &crate::model::Crowd)> = (scenario.cases.iter().enumerate())
        .filter_map(|(i, c)| match c {
            LoadCase::Crowd(crowd) => Some((i, crowd)),
            _ => None,
        })
        .collect();
    let Some(&(_, first)) = crowds.first() else {
        return Err(TraceError {
            problem: Problem::new(
                Code::NoTrace,
                "`--trace` chooses a crowd realisation, but the scenario has no crowd",
                "",
                "leave `--trace` out: `--export` writes every walker's histories and footsteps without it",
            ),
            span: None,
        });
    };
    let same = |d: f64| (d - spec.density).abs() <= 1e-9 * d.max(1.0);
    let with_density: Vec<_> = (crowds.iter())
        .filter_map(|&(case, c)| {
            let density = c.densities.iter().position(|&d| same(d))?;
            Some((case, c, density))
        })
        .collect();
    if with_density.is_empty() {
        let listed: Vec<String> = first.densities.iter().map(|&d| decimal(d)).collect();
        return Err(TraceError {
            problem: Problem::new(
                Code::NoTrace,
                format!(
                    "`--trace density={}`: no crowd of the scenario studies {} ped/m²",
                    decimal(spec.density),
                    decimal(spec.density)
                ),
                format!("`{}` studies {} ped/m²", first.name, listed.join(", ")),
                format!(
                    "give one of the crowd's densities, e.g. `--trace density={},run=1`",
                    listed[0]
                ),
            ),
            span: Some(crowd_span(loaded, &first.name, true)),
        });
    }
    for (case, crowd, density) in with_density {
        if spec.run > crowd.runs {
            let cut = crowd.runs < runs_written(loaded, case);
            return Err(TraceError {
                problem: Problem::new(
                    Code::NoTrace,
                    format!(
                        "`--trace run={}`: crowd `{}` has {} realisation{} per density",
                        spec.run,
                        crowd.name,
                        crowd.runs,
                        if crowd.runs == 1 { "" } else { "s" }
                    ),
                    if cut {
                        format!("cut to {} by `--runs`", crowd.runs)
                    } else {
                        format!("{} realisations per density", crowd.runs)
                    },
                    format!("runs count from 1: give `run=` 1 to {}", crowd.runs),
                ),
                span: Some(crowd_span(loaded, &crowd.name, false)),
            });
        }
        jobs.push(Job::Crowd(CrowdJob {
            case,
            density,
            run: spec.run - 1,
            // A parameter study's crowds are the same in every variant (common random
            // numbers): the nominal one is traced.
            variant: loaded.scenario.nominal_variant(),
        }));
    }
    Ok(jobs)
}

/// The runs per density that the scenario itself gives crowd case `case`.
fn runs_written(loaded: &Loaded, case: usize) -> u32 {
    match &loaded.scenario.cases[case] {
        LoadCase::Crowd(c) => c.runs,
        _ => 0,
    }
}

/// Where crowd `name` gives its densities (`density`) or runs (else), or its name.
fn crowd_span(loaded: &Loaded, name: &str, density: bool) -> Span {
    (loaded.file.items.iter())
        .find_map(|item| match &item.kind {
            ItemKind::Crowd { name: n, body } if n.text == name => Some(
                (body.stmts.iter())
                    .find(|s| match s.kind {
                        CrowdStmt::Density(_) => density,
                        CrowdStmt::Runs(_) => !density,
                        _ => false,
                    })
                    .map_or(n.span, |s| s.span),
            ),
            _ => None,
        })
        .unwrap_or_default()
}

/// Traces `jobs` (in parallel, in job order) and lays out their files, each under `name/`
/// (the report's name). `commit` is the build's, as the reports give it.
pub fn files(
    name: &str,
    loaded: &Loaded,
    scenario: &Scenario,
    jobs: &[Job],
    commit: Option<&str>,
) -> Result<Vec<File>, SolveError> {
    let traces: Vec<Trace> = jobs
        .par_iter()
        .map(|job| trace::trace(scenario, job))
        .collect::<Result<_, _>>()?;
    let source = loaded.sources.scenario();
    let provenance = format!(
        "# fbs {}{}\n# scenario `{}`, sha256 {}\n",
        env!("CARGO_PKG_VERSION"),
        commit.map_or_else(String::new, |c| format!(" ({c})")),
        source.name,
        sha256_hex(source.text.as_bytes()),
    );
    let mut out = Vec::new();
    for (job, trace) in jobs.iter().zip(&traces) {
        let (folder, about) = job_folder(scenario, job);
        let dir = format!("{}/{folder}", component(name));
        let head = format!("{provenance}# {about}\n");
        for h in &trace.histories.points {
            let section = &scenario.deck.sections[h.section];
            let e = scenario.analysis.responses[h.response]
                .points
                .iter()
                .find(|p| p.name == h.point)
                .map_or(0.0, |p| p.e);
            let mut text = format!(
                "{head}# method {}, point {} (e = {} m from G) at section {} (station {} m)\n\
                 # time_s: from the record's start, s; accel_m_s2: vertical acceleration, m/s²\n\
                 time_s,accel_m_s2\n",
                h.method.keyword(),
                h.point,
                e,
                section.name,
                section.station
            );
            for (t, a) in trace.histories.times.iter().zip(&h.accel) {
                let _ = writeln!(text, "{t},{a}");
            }
            out.push(File {
                path: format!(
                    "{dir}/accel-{}-{}-{}.csv",
                    h.method.keyword(),
                    component(&section.name),
                    component(&h.point)
                ),
                text,
            });
        }
        out.push(File {
            path: format!("{dir}/footsteps.csv"),
            text: footsteps(scenario, &head, trace),
        });
        if let Job::Crowd(_) = job {
            out.push(File {
                path: format!("{dir}/trajectories.csv"),
                text: trajectories(scenario, &head, trace),
            });
        }
    }
    Ok(out)
}

/// The footsteps file of a trace.
fn footsteps(scenario: &Scenario, head: &str, trace: &Trace) -> String {
    let mut text = format!(
        "{head}# time_s: heel strike, s from the record's start; pedestrian: from 0\n\
         # station_m: along the deck, m; offset_m: from the deck's centreline, m, positive towards C\n\
         # force_amplitude_n: body weight G_p, N, of P(τ) = G_p Σ_k DLF_k(f_s) sin(kπτ/T_c), 0 ≤ τ ≤ T_c (Eq. 4)\n\
         # arm_m: moment arm about G, m, positive towards C (Eq. 15); pacing_hz: f_s, Hz; contact_s: T_c = 1/(0.76 f_s), s\n\
         time_s,pedestrian,station_m,offset_m,force_amplitude_n,arm_m,pacing_hz,contact_s\n"
    );
    for step in &trace.footsteps {
        let f = step.footfall;
        let _ = writeln!(
            text,
            "{},{},{},{},{},{},{},{}",
            f.time,
            step.pedestrian,
            f.station,
            f.arm - centreline(scenario, f.station),
            f.weight,
            f.arm,
            f.pacing,
            contact_time(f.pacing)
        );
    }
    text
}

/// The trajectories file of a crowd's trace.
fn trajectories(scenario: &Scenario, head: &str, trace: &Trace) -> String {
    let mut text = format!(
        "{head}# time_s: end of a simulation step, s from the analysed window's start; pedestrian: from 0\n\
         # station_m: along the deck, m; offset_m: from the deck's centreline, m, positive towards C; speed_m_s: |v|, m/s\n\
         time_s,pedestrian,station_m,offset_m,speed_m_s\n"
    );
    for s in &trace.trajectories {
        let _ = writeln!(
            text,
            "{},{},{},{},{}",
            // The end of step k is (k + 1)·dt − warm-up, off by rounding errors of 1e-15 s.
            (s.time * 1e9).round() / 1e9,
            s.pedestrian,
            s.station,
            s.offset - centreline(scenario, s.station),
            s.speed
        );
    }
    text
}

/// The lateral position of the deck's centreline from G at `station`, m.
fn centreline(scenario: &Scenario, station: f64) -> f64 {
    WalkPath::Along {
        line: DeckLine::Centreline,
        inset: 0.0,
    }
    .lateral(&scenario.deck, station)
}

/// A job's folder within its scenario's, and the line that says which job it is.
fn job_folder(scenario: &Scenario, job: &Job) -> (String, String) {
    match job {
        Job::Walker(w) => {
            let name = scenario.cases[w.case].name();
            match w.offset {
                None => (component(name), format!("pedestrian `{name}`")),
                Some(offset) => (
                    format!("{}/offset={offset:+.3}m", component(name)),
                    format!("pedestrian `{name}`, sweep offset {offset:+.3} m from G"),
                ),
            }
        }
        Job::Crowd(c) => {
            let LoadCase::Crowd(crowd) = &scenario.cases[c.case] else {
                unreachable!("crowd jobs belong to crowd cases")
            };
            let density = decimal(crowd.densities[c.density]);
            (
                format!(
                    "{}/density={density},run={}",
                    component(&crowd.name),
                    c.run + 1
                ),
                format!(
                    "crowd `{}`, density {density} ped/m², run {} of {} (seed {})",
                    crowd.name,
                    c.run + 1,
                    crowd.runs,
                    crowd.seed
                ),
            )
        }
    }
}

/// A number as a short decimal: at most 6 decimals, without trailing zeros.
fn decimal(x: f64) -> String {
    let s = format!("{x:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    s.to_owned()
}

/// A name made safe as one path component: anything but letters, digits and `._-+=,` becomes
/// `_`.
fn component(name: &str) -> String {
    let safe: String = name
        .chars()
        .map(|c| {
            if c.is_alphanumeric() || "._-+=,".contains(c) {
                c
            } else {
                '_'
            }
        })
        .collect();
    if safe.starts_with('.') {
        format!("_{safe}")
    } else {
        safe
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_trace_spec_reads_density_and_run_in_any_order() {
        let spec: TraceSpec = "run=3, density=1.0".parse().unwrap();
        assert_eq!(
            spec,
            TraceSpec {
                density: 1.0,
                run: 3
            }
        );
        assert!("density=1.0".parse::<TraceSpec>().is_err());
        assert!("density=1.0,run=0".parse::<TraceSpec>().is_err());
        assert!("density=-1,run=1".parse::<TraceSpec>().is_err());
        assert!("speed=1,run=1".parse::<TraceSpec>().is_err());
    }

    #[test]
    fn names_become_safe_path_components() {
        assert_eq!(component("EN 1990 / C"), "EN_1990___C");
        assert_eq!(component(".."), "_..");
        assert_eq!(decimal(0.5), "0.5");
        assert_eq!(decimal(1.0), "1");
        assert_eq!(decimal(0.30000000000000004), "0.3");
    }
}
