//! Building the [`Report`] from the scenario, the solver's typed results and the
//! assessment: names instead of indices, SI units, numbers rounded once here so every format
//! agrees. Every number shown was computed by an earlier stage; nothing here does physics.

use super::contents::*;
use super::ordered::round;
use crate::assess::Assessment;
use crate::assess::outcome::Marginal;
use crate::catalogue::{self, references};
use crate::model::{CodeModel, Interaction, LoadCase, Method, Metric, Pacing, Scenario};
use crate::solve::results::{
    AttachedResult, CrowdResult, Exclusion, Factor, FrequencyResponse, Histories, JobResult,
    MethodResult, Metrics, Peaks, Profile, SectionFactors, SpeedAtDensity, Stats,
};

/// What a report says about its input beside the results, gathered where the sources are
/// known (`pipeline`).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Inputs {
    /// The scenario's warnings, located.
    pub warnings: Vec<WarningReport>,
    /// The files read with their hashes, the scenario first.
    pub files: Vec<InputFile>,
    /// fbs's version and, when built from git, its commit.
    pub version: String,
    pub commit: Option<String>,
    /// The integration time step used, s.
    pub time_step: f64,
    /// The Social Force Model's time step, s.
    pub sfm_step: f64,
    /// Runs per density before `--runs` cut them, per case (crowds only; `None` for walkers).
    pub runs_requested: Vec<Option<u32>>,
}

/// The report of one scenario, named `name` (its file stem). It takes the results over, so
/// that their histories move into the report instead of being copied; `frf` are the
/// structure's frequency-response functions with and without its dampers.
pub fn build(
    name: &str,
    scenario: &Scenario,
    results: Vec<JobResult>,
    frf: Vec<FrequencyResponse>,
    assessment: &Assessment,
    inputs: Inputs,
) -> Report {
    let weidmann_curve = weidmann_curve(&results);
    Report {
        schema: SCHEMA,
        scenario: name.to_owned(),
        title: scenario.title.clone(),
        warnings: inputs.warnings.clone(),
        modes: scenario
            .modes
            .iter()
            .map(|m| ModeReport {
                name: m.name.clone(),
                frequency_hz: round(m.frequency),
                damping_ratio: round(m.damping),
                modal_mass_kg: round(m.modal_mass(&scenario.deck)),
                modal_mass_coupled_kg: round(m.coupled_modal_mass(&scenario.deck)),
                phi_w: m.phi_w.clone(),
                phi_theta: m.phi_theta.clone(),
            })
            .collect(),
        dampers: dampers(scenario),
        comparison_not_run: (!scenario.analysis.comparison && scenario.attaches())
            .then(|| COMPARISON_NOT_RUN.to_owned()),
        cases: results.into_iter().map(|r| case(scenario, r)).collect(),
        checks: checks(scenario, assessment),
        findings: findings(assessment),
        verdict: VerdictReport {
            outcome: assessment.verdict.outcome,
            reasons: assessment.verdict.reasons.clone(),
            marginal: assessment.verdict.marginal.clone(),
        },
        variation: None,
        provenance: provenance(scenario, inputs, assessment),
        deck: geometry(scenario),
        weidmann_curve,
        frf,
    }
}

/// The scenario's dampers with their derivation.
fn dampers(scenario: &Scenario) -> Vec<DamperSpec> {
    (scenario.dampers.iter())
        .map(|d| DamperSpec {
            name: d.name.clone(),
            section: scenario.deck.sections[d.section].name.clone(),
            offset_m: round(d.offset),
            mass_kg: round(d.mass),
            frequency_hz: round(d.frequency),
            damping_ratio: round(d.damping),
            tuning: d.tuning.map(|t| TuningReport {
                rule: "den-hartog",
                mode: scenario.modes[t.mode].name.clone(),
                mass_ratio: round(t.mass_ratio),
                effective_mass_kg: round(t.effective_mass),
            }),
        })
        .collect()
}

/// What `comparison off` leaves out, said once in every report.
const COMPARISON_NOT_RUN: &str = "the bare structure was not run (`comparison off` in the \
     analysis): every response is the structure's with what is attached to it (dampers, \
     walkers' bodies), and none is compared without";

fn interaction(i: Option<&Interaction>) -> Option<InteractionReport> {
    i.map(|i| InteractionReport {
        model: i.model.keyword(),
        source: i.model.source(),
        validity: i.model.validity(),
        frequency_hz: round(i.frequency),
        damping_ratio: round(i.damping),
        within_identified_range: i.within_identified_range(),
    })
}

/// What the attached oscillators changed; `methods` reports the results without them,
/// `value` rounds a stroke, force, frequency or damping.
fn attached<V>(
    scenario: &Scenario,
    a: &AttachedResult<V>,
    methods: impl Fn(&MethodResult<V>) -> MethodReport<V>,
    value: impl Fn(&V) -> V,
) -> AttachedReport<V> {
    let oscillator = |name: String, p: &Peaks<V>| OscillatorReport {
        name,
        method: p.method,
        stroke_m: value(&p.stroke),
        force_n: value(&p.force),
    };
    AttachedReport {
        without: (a.without.as_ref()).map(|bare| bare.iter().map(methods).collect()),
        factors_not_applicable: a.factors_dropped.clone(),
        dampers: (a.dampers.iter())
            .map(|d| oscillator(scenario.dampers[d.damper].name.clone(), &d.peaks))
            .collect(),
        bodies: (a.bodies.iter())
            .map(|b| oscillator("bodies".into(), b))
            .collect(),
        effective_modes: (a.effective.iter())
            .map(|e| EffectiveModeReport {
                mode: scenario.modes[e.mode].name.clone(),
                method: e.method,
                frequency_hz: value(&e.frequency),
                damping_ratio: value(&e.damping),
            })
            .collect(),
    }
}

/// The report's provenance: the inputs as given, the crowds' samples from the scenario (as
/// run), the load models its cases use, and the references of those and of the rules run.
fn provenance(scenario: &Scenario, inputs: Inputs, assessment: &Assessment) -> Provenance {
    let crowds: Vec<CrowdProvenance> = scenario
        .cases
        .iter()
        .zip(&inputs.runs_requested)
        .filter_map(|(case, &requested)| match case {
            LoadCase::Crowd(c) => {
                let requested = requested.unwrap_or(c.runs);
                Some(CrowdProvenance {
                    case: c.name.clone(),
                    seed: c.seed,
                    densities: c.densities.len(),
                    runs_requested: requested,
                    runs_run: c.runs,
                    capped_by_runs_option: c.runs < requested,
                })
            }
            LoadCase::Pedestrian(_) | LoadCase::Code(_) => None,
        })
        .collect();
    let load_models = load_models(scenario);
    let mut cited: Vec<&str> = vec![references::PAPER.key];
    cited.extend(load_models.iter().map(|m| m.source));
    // The rules that gave findings, by the sources their catalogue entries name.
    cited.extend(
        assessment
            .findings
            .iter()
            .filter_map(|f| catalogue::rule(f.code).map(|r| r.source)),
    );
    let references = references::ALL
        .iter()
        .filter(|r| cited.iter().any(|c| c.contains(r.key)))
        .map(|r| ReferenceReport {
            key: r.key,
            full: r.full,
        })
        .collect();
    Provenance {
        fbs_version: inputs.version,
        git_commit: inputs.commit,
        inputs: inputs.files,
        time_step_s: round(inputs.time_step),
        sfm_step_s: (!crowds.is_empty()).then(|| round(inputs.sfm_step)),
        crowds,
        load_models,
        references,
    }
}

/// The load models of the scenario's cases and the responses, each with its source's key.
fn load_models(scenario: &Scenario) -> Vec<LoadModelReport> {
    let walkers = scenario
        .cases
        .iter()
        .any(|c| matches!(c, LoadCase::Pedestrian(_)));
    let crowds = scenario
        .cases
        .iter()
        .any(|c| matches!(c, LoadCase::Crowd(_)));
    let paced = scenario.cases.iter().any(|c| match c {
        LoadCase::Pedestrian(p) => matches!(p.pacing, Pacing::FromSpeed),
        LoadCase::Crowd(_) => true,
        LoadCase::Code(_) => false,
    });
    let mut out = Vec::new();
    if walkers || crowds {
        out.push(LoadModelReport {
            model: "footfall force: dynamic load factors and contact time against pacing (Eq. 4)",
            source: references::LI_2010.key,
        });
    }
    if paced {
        out.push(LoadModelReport {
            model: "pacing frequency from walking speed (Eq. 5)",
            source: references::BRUNO_VENUTI_2008.key,
        });
    }
    if crowds {
        out.push(LoadModelReport {
            model: "crowd motion: Social Force Model at constant density (Section 4.2)",
            source: "Helbing & Molnár (1995), Helbing et al. (2005)",
        });
        out.push(LoadModelReport {
            model: "crowd calibration: speed–density law over 0.2–1.5 ped/m²",
            source: references::WEIDMANN_1993.key,
        });
    }
    for case in &scenario.cases {
        let LoadCase::Code(c) = case else { continue };
        let model = match c.model {
            CodeModel::Setra { .. } => LoadModelReport {
                model: "Sétra harmonic area load cases on the empty and loaded deck (§2.5, Table 2.5)",
                source: references::SETRA_2006.key,
            },
            CodeModel::Hivoss { .. } => LoadModelReport {
                model: "HIVOSS harmonic area load of the traffic class (§4.5.1)",
                source: references::HIVOSS_2008.key,
            },
            CodeModel::UknaGroup { .. } => LoadModelReport {
                model: "UK NA group of walkers or joggers as a moving pulsating force (NA.2.44.4)",
                source: references::UK_NA_2008.key,
            },
            CodeModel::UknaCrowd { .. } => LoadModelReport {
                model: "UK NA steady-state crowd load over the walkway (NA.2.44.5)",
                source: references::UK_NA_2008.key,
            },
        };
        if !out.contains(&model) {
            out.push(model);
        }
    }
    out.push(LoadModelReport {
        model: "response: bending-only, coupled bending–torsion and multiplication-factor frameworks",
        source: references::PAPER.key,
    });
    out
}

/// Weidmann's law as the crowd case with the densest crowd of the scenario gives it (each
/// crowd result samples it up to its own densest crowd), for one curve under every crowd.
fn weidmann_curve(results: &[JobResult]) -> Vec<SpeedAtDensity> {
    let densest = |c: &CrowdResult| c.densities.iter().map(|d| d.density).fold(0.0, f64::max);
    let mut crowds = results.iter().filter_map(|r| match r {
        JobResult::Crowd(c) => Some(c),
        JobResult::Walker(_) | JobResult::Code(_) => None,
    });
    let Some(first) = crowds.next() else {
        return Vec::new();
    };
    let widest = crowds.fold(first, |w, c| if densest(c) > densest(w) { c } else { w });
    widest.weidmann.clone()
}

fn geometry(scenario: &Scenario) -> DeckGeometry {
    let deck = &scenario.deck;
    DeckGeometry {
        sections: deck
            .sections
            .iter()
            .map(|s| SectionGeometry {
                name: s.name.clone(),
                station: s.station,
                a: s.a,
                c: s.c,
            })
            .collect(),
        responses: scenario
            .analysis
            .responses
            .iter()
            .map(|r| {
                let s = &deck.sections[r.section];
                ResponseGeometry {
                    section: s.name.clone(),
                    station: s.station,
                    points: r.points.iter().map(|p| (p.name.clone(), p.e)).collect(),
                }
            })
            .collect(),
    }
}

/// The peak accelerations across each response section, as the solver sampled them.
fn profiles(scenario: &Scenario, profiles: Vec<Profile>) -> Vec<ProfileReport> {
    profiles
        .into_iter()
        .map(|p| ProfileReport {
            section: scenario.deck.sections[p.section].name.clone(),
            e: p.e,
            bending: p.bending,
            coupled: p.coupled,
        })
        .collect()
}

fn case(scenario: &Scenario, result: JobResult) -> CaseReport {
    match result {
        JobResult::Walker(w) => CaseReport::Pedestrian(WalkerReport {
            case: w.name.clone(),
            offset_m: w.offset.map(round),
            pacing_hz: round(w.pacing),
            step_length_m: round(w.step_length),
            dlf_extrapolated: w.dlf.extrapolated,
            factors: w
                .analysed
                .factors
                .iter()
                .flat_map(|f| factors(scenario, f))
                .collect(),
            results: w
                .analysed
                .results
                .iter()
                .map(|r| method(scenario, r, |m| m.map(|m| m.map(round))))
                .collect(),
            histories: w
                .histories
                .map_or_else(Vec::new, |h| histories(scenario, h)),
            profiles: profiles(scenario, w.profiles),
            interaction: interaction(scenario.cases[w.case].interaction()),
            attached: w.attached.as_ref().map(|a| {
                let methods =
                    |r: &MethodResult<f64>| method(scenario, r, |m| m.map(|m| m.map(round)));
                attached(scenario, a, methods, |v| round(*v))
            }),
        }),
        JobResult::Crowd(c) => CaseReport::Crowd(CrowdReport {
            case: c.name.clone(),
            runs: c.runs,
            factors: c
                .factors
                .iter()
                .flat_map(|f| factors(scenario, f))
                .collect(),
            interaction: interaction(scenario.cases[c.case].interaction()),
            densities: c
                .densities
                .iter()
                .map(|d| DensityReport {
                    density_ped_m2: round(d.density),
                    n_pedestrians: d.n_pedestrians,
                    diverged_runs: d.diverged,
                    mean_speed_m_s: round(d.mean_speed),
                    weidmann_speed_m_s: round(d.weidmann_speed),
                    mean_pacing_hz: round(d.mean_pacing),
                    results: d
                        .results
                        .iter()
                        .map(|r| crowd_method(scenario, r))
                        .collect(),
                    attached: d.attached.as_ref().map(|a| {
                        let methods = |r: &MethodResult<Stats>| crowd_method(scenario, r);
                        attached(scenario, a, methods, |s| s.map(round))
                    }),
                })
                .collect(),
        }),
        JobResult::Code(sheet) => {
            CaseReport::Code(super::code_sheet::code_report(scenario, &sheet))
        }
    }
}

/// A crowd method's points: the statistics of each metric, rounded.
fn crowd_method(scenario: &Scenario, r: &MethodResult<Stats>) -> MethodReport<Stats> {
    let points = r.points.iter().map(|p| {
        let m = p.metrics.map(|m| m.map(|s| s.map(round)));
        let vs = p.vs_coupled.and_then(|d| d.peak_accel);
        (p.name.as_str(), p.e, m, vs)
    });
    method_report(scenario, r.method, r.section, &r.excluded, points)
}

/// One [`FactorReport`] per mode at a response section.
fn factors(scenario: &Scenario, f: &SectionFactors) -> Vec<FactorReport> {
    let points = &scenario.analysis.responses[f.response].points;
    f.modes
        .iter()
        .map(|m| {
            let undefined = match m.alpha_tors {
                Factor::Undefined { undefined } => Some(undefined.message()),
                Factor::Value(_) => None,
            };
            FactorReport {
                section: scenario.deck.sections[f.section].name.clone(),
                mode: scenario.modes[m.mode].name.clone(),
                alpha_tors: m.alpha_tors.value().map(round),
                alpha_pos: points
                    .iter()
                    .zip(&m.alpha_pos)
                    .filter_map(|(p, a)| a.value().map(|v| (p.name.clone(), round(v))))
                    .collect(),
                undefined,
            }
        })
        .collect()
}

/// A method's points; `values` turns the solver's metrics into the report's values.
fn method<V: Copy>(
    scenario: &Scenario,
    r: &MethodResult<f64>,
    values: impl Fn(Option<Metrics>) -> Option<Metrics<V>>,
) -> MethodReport<V> {
    let points = r.points.iter().map(|p| {
        let vs = p.vs_coupled.and_then(|d| d.peak_accel);
        (p.name.as_str(), p.e, values(p.metrics), vs)
    });
    method_report(scenario, r.method, r.section, &r.excluded, points)
}

/// One method's report at a section from its points (name, e, metrics, factors vs coupled).
fn method_report<'a, V: Copy>(
    scenario: &Scenario,
    method: Method,
    section: usize,
    excluded: &[Exclusion],
    points: impl Iterator<Item = (&'a str, f64, Option<Metrics<V>>, Option<f64>)>,
) -> MethodReport<V> {
    MethodReport {
        method,
        section: scenario.deck.sections[section].name.clone(),
        points: points
            .map(|(name, e, m, vs)| {
                let pick = |metric| m.as_ref().map(|m| m.get(metric));
                let point = PointReport {
                    e_m: round(e),
                    peak_accel: pick(Metric::PeakAccel),
                    rms_accel: pick(Metric::RmsAccel),
                    peak_velocity: pick(Metric::PeakVelocity),
                    peak_displacement: pick(Metric::PeakDisplacement),
                    peak_accel_vs_coupled: vs.map(round),
                };
                (name.to_owned(), point)
            })
            .collect(),
        excluded_modes: excluded
            .iter()
            .map(|x| ExcludedMode {
                mode: scenario.modes[x.mode].name.clone(),
                reason: x.reason.message(),
            })
            .collect(),
    }
}

/// Every point's acceleration history, for plots.
fn histories(scenario: &Scenario, histories: Histories) -> Vec<History> {
    let times = histories.times;
    histories
        .points
        .into_iter()
        .map(|h| History {
            method: h.method,
            section: scenario.deck.sections[h.section].name.clone(),
            point: h.point,
            time: times.clone(),
            accel: h.accel,
        })
        .collect()
}

fn checks(scenario: &Scenario, assessment: &Assessment) -> Vec<CheckReport> {
    assessment
        .checks
        .iter()
        .map(|c| {
            let check = &scenario.checks[c.check];
            CheckReport {
                name: check.name.clone(),
                outcome: c.outcome,
                stat: check.stat,
                metric: check.metric,
                op: check.op,
                value: c.value.map(round),
                limit: round(check.limit),
                unit: check.metric.unit(),
                margin_percent: c.margin_percent.map(round),
                governing: c.governing.clone(),
                reason: c.reason.clone(),
                marginal: c.marginal.as_ref().map(marginal),
                scope: CheckScope {
                    point: check.point.clone(),
                    sections: check
                        .responses
                        .iter()
                        .map(|&r| {
                            let section = scenario.analysis.responses[r].section;
                            scenario.deck.sections[section].name.clone()
                        })
                        .collect(),
                    cases: check
                        .cases
                        .iter()
                        .map(|&c| scenario.cases[c].name().to_owned())
                        .collect(),
                    method: check.method,
                },
            }
        })
        .collect()
}

fn findings(assessment: &Assessment) -> Vec<FindingReport> {
    assessment
        .findings
        .iter()
        .map(|f| FindingReport {
            code: f.code,
            set: catalogue::rule(f.code).map_or("", |r| r.set),
            outcome: f.outcome,
            message: f.message.clone(),
            value: f.value.map(round),
            limit: f.limit.map(round),
            metric: f.metric,
            governing: f.governing.clone(),
            marginal: f.marginal.as_ref().map(marginal),
        })
        .collect()
}

/// A check's or rule's [`Marginal`] as the reports give it.
fn marginal(m: &Marginal) -> MarginalReport {
    MarginalReport {
        value: round(m.value),
        ci_low: round(m.low),
        ci_high: round(m.high),
        runs: m.runs,
        runs_to_resolve: m.runs_to_resolve,
        at: m.at.clone(),
    }
}
