//! What a checked scenario will cost, estimated before anything runs, and the budget it must
//! stay within (E180): a unit slip (`C km` instead of `C m` puts tens of thousands of
//! pedestrians on the deck), a mode far above the walking frequencies (it shortens the step of
//! every job) or a study of a hundred million realisations is refused in a moment, with the
//! estimate, instead of running for days or aborting out of memory.
//!
//! The estimate counts what the solver does, case by case, from the same quantities the
//! planner and the solver use ([`crate::model::crowd_size`], [`walk::walk`], the time grid's step
//! [`crate::model::Analysis::max_step`], the crowd model's [`SfmParams::dt`]):
//!
//! - **time**, in instructions: agent-steps of every crowd realisation (about 1 200 + 1 850 ρ
//!   each, README "Performance"), integration nodes × modes (each mode's oscillators and force)
//!   and × modes × point histories (each point's history and metrics), and footfall-force
//!   samples × modes;
//! - **memory**, in bytes: what stays until the report is written (every job and its result,
//!   a crowd realisation's peak metrics, and the acceleration histories the run records, see
//!   [`Record`]: none, one job's per pedestrian case for the HTML report, or every job's)
//!   and what the jobs running at once hold (footfalls, modal forces and responses, and the
//!   histories of a job that records them).
//!
//! A sharded run (`--shard K/N`) is estimated for its own share of the jobs.
//!
//! The rates are this machine's measurements rounded up, so the estimate is an upper bound to
//! within a factor of about two; the budget is set far above the paper's full study (about
//! 5·10¹² instructions, 80 MB), far below what would take a day or more memory than a laptop
//! has. `grammar/LANGUAGE.md` documents it.

use crate::diag::Warned;
use crate::diag::{Code, Diagnostic, Problem};
use crate::load::{Failure, Loaded};
use crate::model::{LoadCase, Method, Path, Scenario, crowd_size, pacing_from_speed};
use crate::plan::{Shard, WalkPath};
use crate::solve::Record;
use crate::solve::crowd::SfmParams;
use crate::solve::load::footfall::contact_time;
use crate::solve::walk;
use crate::source::{SourceId, Span};
use crate::syntax::ast::{ItemKind, ModeStmt};

/// Instructions the time budget allows: about three hours of one core at the 9·10⁹
/// instructions per second this machine's crowd kernel runs at, twenty times the paper's study.
pub const INSTRUCTIONS: f64 = 1e14;

/// Bytes the memory budget allows: 2 GiB, so that with the allocator's overhead a run stays
/// within 4 GB.
pub const BYTES: f64 = 2.0 * 1024.0 * 1024.0 * 1024.0;

/// Instructions per agent-step of a crowd at ρ ped/m²: a + b ρ (README "Performance": each
/// pedestrian feels more neighbours in a denser crowd).
const AGENT_STEP: (f64, f64) = (1_200.0, 1_850.0);

/// Instructions per integration node and mode, for each framework run (the exact oscillator's
/// step and the modal force array).
const NODE_MODE: f64 = 50.0;

/// Instructions per integration node, mode and point history (the weighted sum of the modal
/// histories and the metrics of it).
const NODE_MODE_POINT: f64 = 60.0;

/// Instructions per sample of a footfall's force on the grid: the harmonic sum, and per mode
/// its weighted addition to the modal forces.
const SAMPLE: (f64, f64) = (20.0, 4.0);

/// Instructions per job beyond its steps: drawing a crowd, setting up the grid, merging.
const JOB: f64 = 1e5;

/// Bytes held per job until the end: the job, its result in the list of results, and its
/// peak metrics (per point history; for a walker also the d–e profiles).
const JOB_BYTES: f64 = 400.0;
const POINT_BYTES: f64 = 200.0;

/// Bytes per footfall held while a job runs.
const FOOTFALL_BYTES: f64 = 40.0;

/// Bytes per pedestrian of a crowd realisation (its state, cell list and last snapshot).
const AGENT_BYTES: f64 = 200.0;

/// A budget: at most this many instructions and bytes (see [`INSTRUCTIONS`], [`BYTES`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Budget {
    pub instructions: f64,
    pub bytes: f64,
}

impl Default for Budget {
    fn default() -> Self {
        Budget {
            instructions: INSTRUCTIONS,
            bytes: BYTES,
        }
    }
}

/// How a scenario is run, as far as its cost depends on it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Run {
    /// At most this many realisations per crowd density (`fbs run --runs`), if given.
    pub runs: Option<u32>,
    /// Jobs that run at once.
    pub threads: usize,
    /// The acceleration histories kept until the report is written.
    pub record: Record,
    /// Only this shard's share of the jobs runs here (`fbs run --shard K/N`).
    pub shard: Option<Shard>,
}

impl Run {
    /// A whole run on `threads` threads keeping what the HTML report draws.
    pub fn on(threads: usize) -> Run {
        Run {
            runs: None,
            threads,
            record: Record::Drawn,
            shard: None,
        }
    }

    /// A whole run on `threads` threads that writes the HTML report (which draws histories)
    /// if `html`, else only reports that need none.
    pub fn for_report(threads: usize, html: bool) -> Run {
        Run {
            record: if html { Record::Drawn } else { Record::None },
            ..Run::on(threads)
        }
    }
}

/// The estimated cost of one load case.
#[derive(Debug, Clone, PartialEq)]
pub struct CaseCost {
    /// Index into `Scenario::cases`.
    pub case: usize,
    pub jobs: f64,
    pub instructions: f64,
    /// Bytes kept until the report is written.
    pub retained: f64,
    /// Bytes one of its jobs holds while it runs.
    pub working: f64,
    /// What the cost is made of, in the scenario's terms, e.g. `14 densities × 150 runs of up
    /// to 395 pedestrians × 2,800 steps`.
    pub breakdown: String,
}

/// The estimated cost of a whole scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct Estimate {
    pub cases: Vec<CaseCost>,
    /// Jobs that run at once.
    pub threads: usize,
    /// The largest integration step, s, and the mode that shortens it below the analysis time
    /// step (if one does).
    pub step: f64,
    pub shortened_by: Option<usize>,
}

impl Estimate {
    /// The cost of `scenario` run on `threads` threads, keeping what the HTML report draws.
    pub fn of(scenario: &Scenario, threads: usize) -> Estimate {
        Estimate::for_run(scenario, Run::on(threads))
    }

    /// The cost of `scenario` run as `run` says (its `runs` cut is the caller's to apply): of
    /// every variant of its parameter study, each at its own values (a higher frequency
    /// shortens the integration step).
    pub fn for_run(scenario: &Scenario, run: Run) -> Estimate {
        let variants = scenario.variant_count();
        if variants == 1 {
            return Estimate::of_one(scenario, run);
        }
        let mut total = Estimate::of_one(&scenario.varied(0), run);
        for v in 1..variants {
            let one = Estimate::of_one(&scenario.varied(v), run);
            if one.step < total.step {
                (total.step, total.shortened_by) = (one.step, one.shortened_by);
            }
            for (sum, case) in total.cases.iter_mut().zip(one.cases) {
                sum.jobs += case.jobs;
                sum.instructions += case.instructions;
                sum.retained += case.retained;
                sum.working = sum.working.max(case.working);
            }
        }
        for case in &mut total.cases {
            case.breakdown = format!("{}, in each of {variants} variants", case.breakdown);
        }
        total
    }

    /// The cost of one variant.
    fn of_one(scenario: &Scenario, run: Run) -> Estimate {
        let threads = run.threads;
        let step = scenario.analysis.max_step(&scenario.modes);
        let shortened_by = (step < scenario.analysis.time_step).then(|| {
            (0..scenario.modes.len())
                .max_by(|&i, &j| {
                    let f = |k: usize| scenario.modes[k].frequency;
                    f(i).total_cmp(&f(j))
                })
                .unwrap_or(0)
        });
        let shape = Shape::of(scenario, step);
        let mut cases: Vec<CaseCost> = (scenario.cases.iter().enumerate())
            .map(|(case, load)| match load {
                LoadCase::Pedestrian(_) => walker_cost(scenario, case, &shape, run.record),
                LoadCase::Crowd(_) => crowd_cost(scenario, case, &shape),
                // A guide's load case is a closed-form sheet per mode, not a time history.
                LoadCase::Code(_) => CaseCost {
                    case,
                    jobs: 0.0,
                    instructions: JOB,
                    retained: JOB_BYTES,
                    working: 0.0,
                    breakdown: format!("code case `{}`: a closed-form sheet", load.name()),
                },
            })
            .collect();
        if let Some(shard) = run.shard {
            shard_share(&mut cases, shard);
        }
        Estimate {
            cases,
            threads: threads.max(1),
            step,
            shortened_by,
        }
    }

    /// Instructions of the whole run.
    pub fn instructions(&self) -> f64 {
        self.cases.iter().map(|c| c.instructions).sum()
    }

    /// Bytes at the run's peak: everything retained, and the largest jobs running at once.
    pub fn bytes(&self) -> f64 {
        let retained: f64 = self.cases.iter().map(|c| c.retained).sum();
        let jobs: f64 = self.cases.iter().map(|c| c.jobs).sum();
        let working = self.cases.iter().map(|c| c.working).fold(0.0, f64::max);
        retained + working * jobs.min(self.threads as f64)
    }

    /// Whether the estimate fits `budget`; if not, the error at the load case that costs the
    /// most of what is exceeded (time first), with the mode that shortens the step noted.
    pub fn within(&self, budget: &Budget, loaded: &Loaded) -> Result<(), Diagnostic> {
        let (instructions, bytes) = (self.instructions(), self.bytes());
        let over_time = instructions > budget.instructions;
        if !over_time && bytes <= budget.bytes {
            return Ok(());
        }
        let cost = |c: &CaseCost| {
            if over_time {
                c.instructions
            } else {
                c.retained + c.working
            }
        };
        let worst = self
            .cases
            .iter()
            .max_by(|a, b| cost(a).total_cmp(&cost(b)))
            .expect("a scenario over budget has a load case");
        let name = loaded.scenario.cases[worst.case].name();
        let message = if over_time {
            format!(
                "the scenario needs an estimated {} instructions (about {} on one core), more than the budget of {} (about {})",
                sci(instructions),
                duration(instructions),
                sci(budget.instructions),
                duration(budget.instructions),
            )
        } else {
            format!(
                "the scenario needs an estimated {} of memory, more than the budget of {}",
                size(bytes),
                size(budget.bytes),
            )
        };
        let share = 100.0 * cost(worst) / if over_time { instructions } else { bytes };
        let problem = Problem::new(
            Code::OverBudget,
            message,
            format!("{:.0} % of it: {}", share.min(100.0), worst.breakdown),
            "check the units and sizes of the deck, the modes and the load cases; to run it anyway, pass `--allow-large` or set `allow-large = true` under `[run]` in fbs.toml",
        );
        let mut diagnostic = problem.at(SourceId::SCENARIO, case_span(loaded, name));
        if let (Some(mode), Some(span)) = (
            self.shortened_by,
            self.shortened_by.and_then(|m| frequency_span(loaded, m)),
        ) {
            let label = format!(
                "mode `{}` shortens the time step to {:.3} ms",
                loaded.scenario.modes[mode].name,
                self.step * 1e3
            );
            diagnostic = diagnostic.note(span, label);
        }
        Err(diagnostic)
    }
}

/// `loaded` if its estimate for `run` (every crowd cut to at most `run.runs` realisations,
/// `fbs run --runs`) fits the default [`Budget`] or `allow_large` lifts it; otherwise the
/// E180 failure, with the scenario's sources to render it.
pub fn enforce(
    loaded: Warned<Loaded>,
    run: Run,
    allow_large: bool,
) -> Result<Warned<Loaded>, Failure> {
    let Warned { output, warnings } = loaded;
    enforce_loaded(output, run, allow_large).map(|l| Warned::new(l, warnings))
}

/// [`enforce`] for a scenario whose warnings are already printed.
pub fn enforce_loaded(loaded: Loaded, run: Run, allow_large: bool) -> Result<Loaded, Failure> {
    if allow_large {
        return Ok(loaded);
    }
    match over_budget(&loaded, run) {
        None => Ok(loaded),
        Some(diagnostic) => Err(Failure {
            sources: loaded.sources,
            diagnostics: vec![diagnostic],
        }),
    }
}

/// The E180 error if `loaded` run as `run` says exceeds the default [`Budget`]: an estimate
/// from the scenario alone, cheap enough for every keystroke in the editor.
pub fn over_budget(loaded: &Loaded, run: Run) -> Option<Diagnostic> {
    let estimate = match run.runs {
        Some(runs) => Estimate::for_run(&loaded.scenario.clone().with_crowd_runs(runs), run),
        None => Estimate::for_run(&loaded.scenario, run),
    };
    estimate.within(&Budget::default(), loaded).err()
}

/// What every job of a scenario shares: the modes, frameworks and point histories integrated.
struct Shape {
    step: f64,
    modes: f64,
    /// Frameworks integrated per mode: bending (for bending and factors) and coupled.
    frameworks: f64,
    /// Point histories: points of every response section × methods.
    histories: f64,
}

impl Shape {
    fn of(scenario: &Scenario, step: f64) -> Shape {
        let a = &scenario.analysis;
        let runs = |m: Method| a.methods.contains(&m);
        let frameworks =
            (runs(Method::Bending) || runs(Method::Factors)) as u8 + runs(Method::Coupled) as u8;
        let points: usize = a.responses.iter().map(|r| r.points.len()).sum();
        Shape {
            step,
            modes: scenario.modes.len() as f64,
            frameworks: f64::from(frameworks),
            histories: (points * a.methods.len()) as f64,
        }
    }

    /// Instructions to integrate `nodes` nodes with `samples` footfall-force samples.
    fn instructions(&self, nodes: f64, samples: f64) -> f64 {
        nodes * self.modes * (NODE_MODE * self.frameworks + NODE_MODE_POINT * self.histories)
            + samples * (SAMPLE.0 + SAMPLE.1 * self.modes)
    }

    /// Bytes a job holds on `nodes` nodes besides its footfalls: the grid, and per mode and
    /// framework the force and the response q, v, a.
    fn working(&self, nodes: f64) -> f64 {
        8.0 * nodes * (1.0 + 4.0 * self.modes * self.frameworks)
    }
}

fn walker_cost(scenario: &Scenario, case: usize, shape: &Shape, record: Record) -> CaseCost {
    let LoadCase::Pedestrian(walker) = &scenario.cases[case] else {
        unreachable!("walker cases only")
    };
    let paths = match &walker.path {
        Path::Sweep(offsets) => offsets.len(),
        _ => 1,
    } as f64;
    // The record's length does not depend on the path line, only on the gait and the route.
    let walk = walk::walk(&scenario.deck, walker, &WalkPath::Offset(0.0));
    let footfalls = walk.footfalls.len() as f64;
    // The corner grid: equal steps, and a node at every heel strike and toe-off.
    let nodes = walk.duration / shape.step + 2.0 * footfalls + 1.0;
    let samples = footfalls * (walk.gait.contact / shape.step + 1.0);
    let per_job = shape.instructions(nodes, samples) + JOB;
    // One job's histories: the times and every point's accelerations.
    let histories = 8.0 * nodes * (1.0 + shape.histories);
    let (recorded, materialised) = match record {
        Record::None => (0.0, 0.0),
        Record::Drawn => (1.0, histories),
        Record::All => (paths, histories),
    };
    CaseCost {
        case,
        jobs: paths,
        instructions: paths * per_job,
        retained: paths * (JOB_BYTES + POINT_BYTES * shape.histories) + recorded * histories,
        working: shape.working(nodes) + FOOTFALL_BYTES * footfalls + materialised,
        breakdown: format!(
            "walker `{}`: {} × {} time steps × {} × {}",
            walker.name,
            count(paths, "path", "paths"),
            thousands(nodes),
            count(shape.modes, "mode", "modes"),
            count(shape.histories, "point history", "point histories"),
        ),
    }
}

fn crowd_cost(scenario: &Scenario, case: usize, shape: &Shape) -> CaseCost {
    let LoadCase::Crowd(crowd) = &scenario.cases[case] else {
        unreachable!("crowd cases only")
    };
    let params = SfmParams::default();
    let area = scenario.deck.area();
    let runs = f64::from(crowd.runs);
    let agent_steps = ((crowd.warmup + crowd.duration) / params.dt).ceil();
    let nodes = (crowd.duration / shape.step).ceil() + 1.0;
    // Footfalls at the pacing of the mean desired speed (within the speeds the model allows).
    let (lo, hi) = params.speed_range;
    let pacing = pacing_from_speed(crowd.speed.mean.clamp(lo, hi));
    let contact = contact_time(pacing);
    let (mut instructions, mut working, mut densest) = (0.0, 0.0_f64, 0.0_f64);
    for &density in &crowd.densities {
        let n = crowd_size(density, area) as f64;
        densest = densest.max(n);
        let footfalls = n * pacing * (crowd.duration + contact);
        let samples = footfalls * (contact / shape.step + 1.0);
        instructions += runs
            * (n * agent_steps * (AGENT_STEP.0 + AGENT_STEP.1 * density)
                + shape.instructions(nodes, samples)
                + JOB);
        working = working.max(shape.working(nodes) + FOOTFALL_BYTES * footfalls + AGENT_BYTES * n);
    }
    let jobs = runs * crowd.densities.len() as f64;
    CaseCost {
        case,
        jobs,
        instructions,
        retained: jobs * (JOB_BYTES + POINT_BYTES * shape.histories),
        working,
        breakdown: format!(
            "crowd `{}`: {} × {} of up to {} × {} steps",
            crowd.name,
            count(crowd.densities.len() as f64, "density", "densities"),
            count(runs, "run", "runs"),
            count(densest, "pedestrian", "pedestrians"),
            thousands(agent_steps),
        ),
    }
}

/// Cuts `cases` to what one of `shard.count` shards runs. The shards are dealt by the
/// longest-processing-time rule ([`crate::plan::shard`]), which leaves no shard more than
/// the mean share plus the largest job: each case is scaled by that bound's fraction of the
/// whole (job work measured here in instructions), never above the whole.
fn shard_share(cases: &mut [CaseCost], shard: Shard) {
    let total: f64 = cases.iter().map(|c| c.instructions).sum();
    let largest = (cases.iter())
        .filter(|c| c.jobs >= 1.0)
        .map(|c| c.instructions / c.jobs)
        .fold(0.0, f64::max);
    if total <= 0.0 {
        return;
    }
    let fraction = ((total / shard.count as f64 + largest) / total).min(1.0);
    for c in cases {
        c.jobs *= fraction;
        c.instructions *= fraction;
        c.retained *= fraction;
        c.breakdown = format!(
            "{} (shard {shard}: {:.0} % of it)",
            c.breakdown,
            100.0 * fraction
        );
    }
}

/// Where a load case is declared: its name.
fn case_span(loaded: &Loaded, name: &str) -> Span {
    (loaded.file.items.iter())
        .find_map(|item| match &item.kind {
            ItemKind::Pedestrian { name: n, .. } | ItemKind::Crowd { name: n, .. }
                if n.text == name =>
            {
                Some(n.span)
            }
            _ => None,
        })
        .unwrap_or_default()
}

/// Where mode number `mode` gives its frequency.
fn frequency_span(loaded: &Loaded, mode: usize) -> Option<Span> {
    let body = (loaded.file.items.iter())
        .filter_map(|item| match &item.kind {
            ItemKind::Mode { body, .. } => Some(body),
            _ => None,
        })
        .nth(mode)?;
    body.stmts.iter().find_map(|s| match &s.kind {
        ModeStmt::Frequency(q) => Some(q.span),
        _ => None,
    })
}

/// `3.4·10¹¹`.
fn sci(x: f64) -> String {
    const SUPERSCRIPT: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    if !(x.is_finite() && x >= 1e4) {
        return thousands(x);
    }
    let exponent = x.log10().floor();
    let mantissa = x / 10f64.powf(exponent);
    let digits: String = (exponent as i64)
        .to_string()
        .chars()
        .map(|d| SUPERSCRIPT[d.to_digit(10).unwrap_or(0) as usize])
        .collect();
    if mantissa < 1.05 {
        format!("10{digits}")
    } else {
        format!("{mantissa:.1}·10{digits}")
    }
}

/// `57,638`: a count with thousands separators.
fn thousands(x: f64) -> String {
    if !x.is_finite() || x >= 1e15 {
        return format!("{x:.3e}");
    }
    let digits = format!("{:.0}", x.max(0.0));
    let mut out = String::new();
    for (i, d) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i) % 3 == 0 {
            out.push(',');
        }
        out.push(d);
    }
    out
}

fn count(n: f64, one: &str, many: &str) -> String {
    format!("{} {}", thousands(n), if n == 1.0 { one } else { many })
}

/// Roughly how long `instructions` take on one core of this machine.
fn duration(instructions: f64) -> String {
    let seconds = instructions / 9e9;
    match seconds {
        s if s < 120.0 => format!("{s:.0} s"),
        s if s < 2.0 * 3600.0 => format!("{:.0} minutes", s / 60.0),
        s if s < 3.0 * 86_400.0 => format!("{:.0} hours", s / 3600.0),
        s => format!("{} days", thousands(s / 86_400.0)),
    }
}

/// `2.0 GiB`.
fn size(bytes: f64) -> String {
    const GIB: f64 = 1024.0 * 1024.0 * 1024.0;
    if bytes >= 1024.0 * GIB {
        format!("{} GiB", thousands(bytes / GIB))
    } else if bytes >= GIB {
        format!("{:.1} GiB", bytes / GIB)
    } else {
        format!("{:.0} MiB", bytes / (1024.0 * 1024.0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_read_as_written() {
        assert_eq!(sci(3.4e11), "3.4·10¹¹");
        assert_eq!(sci(1e14), "10¹⁴");
        assert_eq!(sci(812.0), "812");
        assert_eq!(thousands(57_638.0), "57,638");
        assert_eq!(thousands(2_800.0), "2,800");
        assert_eq!(size(BYTES), "2.0 GiB");
        assert_eq!(duration(INSTRUCTIONS), "3 hours");
    }
}
