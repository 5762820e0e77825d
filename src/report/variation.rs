//! The report of a parameter study: its variants, every response per variant beside the
//! checks' limits, and every check per variant with its governing variant.

use super::code_table::SheetTable;
use super::contents::*;
use super::numbers::sig;
use super::ordered::round;
use super::table::Align;
use crate::assess::Assessment;
use crate::assess::observations::{Observation, Value};
use crate::assess::outcome::Outcome;
use crate::assess::variants::Governed;
use crate::model::{Metric, Op, Parameter, Scenario, Stat};

/// Significant digits of the tables' numbers.
const DIGITS: i32 = 4;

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
                shown: (study.analysis.variation.iter().zip(study.variant_steps(v)))
                    .map(|(axis, step)| axis.label(step))
                    .collect(),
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

/// The study as tables of cells, which the text, Markdown and HTML reports lay out each in
/// their own way: the variants, each check per variant, and each response per variant.
pub fn tables(v: &VariationReport) -> Vec<(String, SheetTable)> {
    let mark = |i: usize| {
        if i == v.nominal {
            format!("{i} (nominal)")
        } else {
            i.to_string()
        }
    };
    let word = |o: Outcome| match o {
        Outcome::Pass => "pass",
        Outcome::Fail => "fail",
        Outcome::Inconclusive | Outcome::Info => "inconclusive",
    };
    let mut variants = SheetTable {
        columns: std::iter::once(("variant".to_owned(), Align::Left))
            .chain(
                v.parameters
                    .iter()
                    .map(|p| (p.parameter.clone(), Align::Left)),
            )
            .chain([("verdict".to_owned(), Align::Left)])
            .collect(),
        rows: Vec::new(),
    };
    for variant in &v.variants {
        let mut row = vec![mark(variant.index)];
        row.extend(variant.shown.iter().cloned());
        row.push(word(variant.verdict).to_owned());
        variants.rows.push(row);
    }
    let mut checks = SheetTable {
        columns: vec![
            ("check".into(), Align::Left),
            ("variant".into(), Align::Left),
            ("value".into(), Align::Right),
            ("limit".into(), Align::Right),
            ("margin".into(), Align::Right),
            ("outcome".into(), Align::Left),
        ],
        rows: Vec::new(),
    };
    for c in &v.checks {
        for i in 0..v.variants.len() {
            checks.rows.push(vec![
                if i == 0 {
                    c.check.clone()
                } else {
                    String::new()
                },
                mark(i),
                c.values[i].map_or("—".into(), |x| sig(x, DIGITS)),
                format!("{} {} {}", op(c.op), sig(c.limit, DIGITS), c.unit),
                c.margins_percent[i].map_or("—".into(), |m| format!("{m:.0} %")),
                if i == c.governing {
                    format!("{} ◀ governing", word(c.outcomes[i]))
                } else {
                    word(c.outcomes[i]).to_owned()
                },
            ]);
        }
    }
    let mut responses = SheetTable {
        columns: [
            ("case".to_owned(), Align::Left),
            ("method".into(), Align::Left),
            ("point".into(), Align::Left),
        ]
        .into_iter()
        .chain((0..v.variants.len()).map(|i| {
            let head = if i == v.nominal {
                format!("{i}*")
            } else {
                i.to_string()
            };
            (head, Align::Right)
        }))
        .chain([
            ("governing".to_owned(), Align::Right),
            ("limits".to_owned(), Align::Left),
        ])
        .collect(),
        rows: Vec::new(),
    };
    for r in &v.responses {
        let case = match r.stat {
            Some(stat) => format!("{} ({} of the worst density)", r.case, stat.keyword()),
            None => r.case.clone(),
        };
        let mut row = vec![
            case,
            r.method.to_string(),
            format!("{} {}", r.section, r.point),
        ];
        row.extend(
            r.values
                .iter()
                .map(|x| x.map_or("—".into(), |x| sig(x, DIGITS))),
        );
        row.push(r.governing.map_or("—".into(), |g| g.to_string()));
        let limits: Vec<String> = (r.limits.iter())
            .map(|l| match r.stat {
                Some(_) => format!("{} {} {}", l.stat.keyword(), op(l.op), sig(l.limit, DIGITS)),
                None => format!("{} {}", op(l.op), sig(l.limit, DIGITS)),
            })
            .collect();
        row.push(limits.join(", "));
        responses.rows.push(row);
    }
    vec![
        ("variants: every load case runs on each (* the nominal one)".into(), variants),
        ("each check at every variant: its result is the governing variant's".into(), checks),
        (
            "peak acceleration, m/s², per variant (columns): a sweep's largest over its offsets, a crowd's largest mean over its densities".into(),
            responses,
        ),
    ]
}

fn op(op: Op) -> &'static str {
    match op {
        Op::Lt => "<",
        Op::Le => "≤",
        Op::Gt => ">",
        Op::Ge => "≥",
    }
}
