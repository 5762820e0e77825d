//! The report of a parameter study: its variants, every response per variant beside the
//! checks' limits, and every check per variant with its governing variant.

use super::contents::*;
use super::ordered::round;
use crate::assess::Assessment;
use crate::assess::observations::{Observation, Value};
use crate::assess::variants::Governed;
use crate::model::{Metric, Parameter, Scenario, Stat};

/// The variants' values in words, in variant order: `frequency of V2 3.042 Hz (−10 %),
/// damping of V2 1 %`.
pub fn labels(study: &Scenario) -> Vec<String> {
    (0..study.variant_count())
        .map(|v| {
            let steps = study.variant_steps(v);
            (study.analysis.variation.iter().zip(steps))
                .map(|(axis, step)| {
                    format!(
                        "{} {}",
                        axis.parameter.describe(&study.modes),
                        axis.label(step)
                    )
                })
                .collect::<Vec<_>>()
                .join(", ")
        })
        .collect()
}

/// The study's section of the report, from each variant's observations and assessment (in
/// variant order) and their combination.
pub fn build(
    study: &Scenario,
    variants: &[(Vec<Observation>, Assessment)],
    governed: &Governed,
) -> VariationReport {
    let labels = labels(study);
    let nominal = study.nominal_variant();
    let parameters = (study.analysis.variation.iter())
        .map(|axis| ParameterReport {
            parameter: axis.parameter.describe(&study.modes),
            unit: match axis.parameter {
                Parameter::Frequency(_) => "Hz",
                Parameter::Damping(_) => "ratio",
                Parameter::DeckMass => "factor",
            },
            nominal: round(axis.values[axis.nominal]),
            values: axis.values.iter().map(|&v| round(v)).collect(),
        })
        .collect();
    let variant_reports = (0..study.variant_count())
        .map(|v| {
            let steps = study.variant_steps(v);
            VariantReport {
                index: v,
                values: (study.analysis.variation.iter().zip(steps))
                    .map(|(axis, step)| round(axis.values[step]))
                    .collect(),
                label: labels[v].clone(),
                nominal: v == nominal,
                verdict: variants[v].1.verdict.outcome,
            }
        })
        .collect();
    VariationReport {
        parameters,
        nominal,
        variants: variant_reports,
        responses: responses(study, variants),
        checks: checks(study, variants, governed),
    }
}

/// The peak acceleration of every case, method and point, per variant, in the nominal
/// variant's order of observations.
fn responses(study: &Scenario, variants: &[(Vec<Observation>, Assessment)]) -> Vec<VariedResponse> {
    let nominal = &variants[study.nominal_variant()].0;
    let mut keys: Vec<(usize, crate::model::Method, usize, usize)> = Vec::new();
    for o in nominal.iter().filter(|o| o.metric == Metric::PeakAccel) {
        let key = (o.case, o.method, o.response, o.point);
        if !keys.contains(&key) {
            keys.push(key);
        }
    }
    keys.into_iter()
        .map(|(case, method, response, point)| {
            let crowd = matches!(study.cases[case], crate::model::LoadCase::Crowd(_));
            let values: Vec<Option<f64>> = variants
                .iter()
                .map(|(rows, _)| {
                    rows.iter()
                        .filter(|o| {
                            (o.case, o.method, o.response, o.point)
                                == (case, method, response, point)
                                && o.metric == Metric::PeakAccel
                        })
                        .map(|o| match &o.value {
                            Value::Undefined { .. } => None,
                            v => v.pick(Stat::Mean).ok(),
                        })
                        .collect::<Option<Vec<f64>>>()
                        .and_then(|v| v.into_iter().reduce(f64::max))
                })
                .collect();
            let governing = (0..values.len())
                .filter(|&v| values[v].is_some())
                .max_by(|&a, &b| {
                    values[a]
                        .unwrap()
                        .total_cmp(&values[b].unwrap())
                        .then(b.cmp(&a))
                });
            let r = &study.analysis.responses[response];
            let point_name = &r.points[point].name;
            let limits = study
                .checks
                .iter()
                .filter(|c| {
                    c.metric == Metric::PeakAccel
                        && c.method == method
                        && &c.point == point_name
                        && c.cases.contains(&case)
                        && c.responses.contains(&response)
                })
                .map(|c| LimitReport {
                    check: c.name.clone(),
                    stat: c.stat,
                    op: c.op,
                    limit: round(c.limit),
                })
                .collect();
            VariedResponse {
                case: study.cases[case].name().to_owned(),
                method,
                section: study.deck.sections[r.section].name.clone(),
                point: point_name.clone(),
                metric: Metric::PeakAccel,
                stat: crowd.then_some(Stat::Mean),
                values: values.into_iter().map(|v| v.map(round)).collect(),
                governing,
                limits,
            }
        })
        .collect()
}

fn checks(
    study: &Scenario,
    variants: &[(Vec<Observation>, Assessment)],
    governed: &Governed,
) -> Vec<VariedCheck> {
    (study.checks.iter().enumerate())
        .map(|(i, check)| VariedCheck {
            check: check.name.clone(),
            op: check.op,
            limit: round(check.limit),
            unit: check.metric.unit(),
            values: variants
                .iter()
                .map(|(_, a)| a.checks[i].value.map(round))
                .collect(),
            margins_percent: (variants.iter())
                .map(|(_, a)| a.checks[i].margin_percent.map(round))
                .collect(),
            outcomes: variants.iter().map(|(_, a)| a.checks[i].outcome).collect(),
            governing: governed.checks[i],
        })
        .collect()
}
