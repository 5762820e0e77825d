//! The whole pipeline for one loaded scenario: plan → solve → assess → report. This is what
//! `fbs run` does after loading, and what tests and other front ends call.

use crate::assess::observations::Observation;
use crate::assess::{self, Assessment, observations};
use crate::catalogue::selection::{Layer, Selection};
use crate::diag::{Severity, Warned};
use crate::load::Loaded;
use crate::model::{Checked, CodeCase, LoadCase, RuleSelection, Scenario};
use crate::plan;
use crate::report::{self, InputFile, Inputs, Report, WarningReport};
use crate::solve::crowd::SfmParams;
use crate::solve::results::Sheet;
use crate::solve::{self, Control, JobOutput, JobResult, SolveError, frameworks};
use crate::source::digest::sha256_hex;

/// The rule-selection layer a scenario's `rules` item gives (between `fbs.toml` and the
/// command line in precedence).
pub fn scenario_layer(rules: &RuleSelection) -> Layer {
    Layer {
        select: (!rules.select.is_empty()).then(|| rules.select.clone()),
        extend_select: Vec::new(),
        ignore: rules.ignore.clone(),
        options: rules.options.clone(),
    }
}

/// How a scenario is run beyond what it says itself.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Options {
    /// At most this many Monte Carlo runs per crowd density (`fbs run --runs`), if given.
    pub max_runs: Option<u32>,
}

/// Runs every job of `loaded` and assesses it with the rules that `layers` (lowest
/// precedence first) select; `name` names the report (the scenario's file stem).
pub fn run(
    name: &str,
    loaded: &Warned<Loaded>,
    layers: &[Layer],
    options: Options,
) -> Result<Report, SolveError> {
    run_with(name, loaded, layers, options, Control::default())
}

/// [`run`] with progress reports and cancellation ([`solve::run_with`]): a cancelled run
/// returns [`SolveError::Cancelled`] and no report.
pub fn run_with(
    name: &str,
    loaded: &Warned<Loaded>,
    layers: &[Layer],
    options: Options,
    control: Control,
) -> Result<Report, SolveError> {
    let scenario = as_run(loaded, options);
    let jobs = plan::plan(&scenario);
    let outputs = solve::outputs(&scenario, &jobs, control)?;
    finish(name, loaded, layers, options, outputs)
}

/// The scenario as it runs: with every crowd cut to `options.max_runs` when given.
pub fn as_run(loaded: &Warned<Loaded>, options: Options) -> Checked<Scenario> {
    match options.max_runs {
        Some(runs) => loaded.scenario.clone().with_crowd_runs(runs),
        None => loaded.scenario.clone(),
    }
}

/// Merges the outputs of every job of `scenario`'s plan, in job order (from one machine, or
/// gathered from the shards of a cluster run), computes the design-code sheets (the declared
/// cases and the rule sets' own: they need no job), assesses them and builds the report: the
/// one path from job outputs to a report, so that a merged study reports byte for byte what a
/// one-machine run does.
pub fn finish(
    name: &str,
    loaded: &Warned<Loaded>,
    layers: &[Layer],
    options: Options,
    outputs: Vec<JobOutput>,
) -> Result<Report, SolveError> {
    let study = &as_run(loaded, options);
    let selection = Selection::resolve(layers);
    // Each variant's outputs are consecutive in the plan (the variant is its outermost loop).
    let mut per_variant: Vec<Vec<JobOutput>> = vec![Vec::new(); study.variant_count()];
    for (job, output) in plan::plan(study).iter().zip(outputs) {
        per_variant[job.variant()].push(output);
    }
    let mut assessed = Vec::with_capacity(per_variant.len());
    for (v, outputs) in per_variant.into_iter().enumerate() {
        assessed.push(assess_variant(&study.variant(v), outputs, &selection)?);
    }
    let nominal = study.nominal_variant();
    let scenario = &study.variant(nominal);
    let rows: Vec<(Vec<Observation>, Assessment)> = (assessed.iter_mut())
        .map(|(_, rows, a)| (std::mem::take(rows), a.clone()))
        .collect();
    let governed = (study.variant_count() > 1).then(|| {
        let labels = report::variation::labels(study);
        assess::variants::governing(
            study,
            &rows.iter().map(|r| r.1.clone()).collect::<Vec<_>>(),
            nominal,
            &labels,
        )
    });
    let (results, _, nominal_assessment) = assessed.swap_remove(nominal);
    let assessment = governed
        .as_ref()
        .map_or(&nominal_assessment, |g| &g.assessment);
    let frf = solve::attached::jobs::frequency_responses(scenario);
    let inputs = Inputs {
        warnings: warnings(loaded),
        files: loaded
            .sources
            .iter()
            .map(|source| InputFile {
                file: source.name.clone(),
                sha256: sha256_hex(source.text.as_bytes()),
            })
            .collect(),
        version: env!("CARGO_PKG_VERSION").to_owned(),
        commit: commit(),
        time_step: frameworks::max_step(&scenario.analysis, &scenario.modes),
        sfm_step: SfmParams::default().dt,
        runs_requested: loaded
            .scenario
            .cases
            .iter()
            .map(|c| match c {
                LoadCase::Crowd(c) => Some(c.runs),
                LoadCase::Pedestrian(_) | LoadCase::Code(_) => None,
            })
            .collect(),
    };
    let mut report = report::build(name, scenario, results, frf, assessment, inputs);
    if let Some(governed) = &governed {
        report.variation = Some(report::variation::build(study, &rows, governed));
    }
    Ok(report)
}

/// One variant's results (the jobs' outputs merged, the design-code sheets, declared and the
/// rule sets' own), their observations, and their assessment.
fn assess_variant(
    scenario: &Checked<Scenario>,
    outputs: Vec<JobOutput>,
    selection: &Selection,
) -> Result<(Vec<JobResult>, Vec<Observation>, Assessment), SolveError> {
    let mut results: Vec<JobResult> = solve::results_of(scenario, outputs)?;
    for case in rule_cases(scenario, selection) {
        results.push(JobResult::Code(solve::code::sheet(scenario, None, &case)?));
    }
    let rows = observations::collect(scenario, &results);
    let sheets: Vec<&Sheet> = results
        .iter()
        .filter_map(|r| match r {
            JobResult::Code(s) => Some(s),
            _ => None,
        })
        .collect();
    let assessment = assess::assess(scenario, &rows, &sheets, selection);
    Ok((results, rows, assessment))
}

/// The commit fbs was built from, as `git describe` gave it at compile time; `None` for a
/// build from a source archive.
pub fn commit() -> Option<String> {
    let described: &str = git_version::git_version!(
        args = ["--always", "--dirty=-modified", "--abbrev=12"],
        fallback = ""
    );
    (!described.is_empty()).then(|| described.to_owned())
}

/// The scenario's warnings as the report lists them, each at its file, line and column.
fn warnings(loaded: &Warned<Loaded>) -> Vec<WarningReport> {
    loaded
        .of(Severity::Warning)
        .map(|w| {
            let source = loaded.sources.get(w.source);
            let (line, column) = source.line_column(w.span.range().start);
            WarningReport {
                code: w.code.id().to_owned(),
                message: w.message.clone(),
                file: source.name.clone(),
                line,
                column,
                help: w.help.clone(),
            }
        })
        .collect()
}

/// The guides' own load cases that the selected rule sets' classes ask for (`rules setra {
/// class I }`, `rules hivoss { traffic TC3 }`), where the scenario declares no `code` case of
/// that guide and class: the guides' rules hold them, computed even when none is declared.
fn rule_cases(scenario: &Scenario, selection: &Selection) -> Vec<CodeCase> {
    ["setra", "hivoss"]
        .into_iter()
        .filter(|set| selection.rules.iter().any(|r| r.set == *set))
        .filter_map(|set| CodeCase::of_rule_set(set, selection.options_of(set)))
        .filter(|own| {
            !scenario.cases.iter().any(|c| match c {
                LoadCase::Code(declared) => declared.model.same_class(&own.model),
                _ => false,
            })
        })
        .collect()
}
