//! A design-code case's calculation sheet in the report's terms: names instead of indices,
//! numbers rounded once, the guide's coefficients under the solver's names (`psi`,
//! `n_equivalent`, `range`, `n_prime`, `k`, `gamma`, …). Nothing here computes.

use super::contents::{
    CodeDamperReport, CodeLoadReport, CodeMethodReport, CodePointReport, CodeReport,
};
use super::ordered::round;
use crate::model::{DeckLine, Scenario};
use crate::solve::results::{
    Accel, CodeGoverning, CodeMethodResult, Curve, Framework, Mass, Sheet, WalkPath, WalkingLine,
};

/// The report of one sheet.
pub fn code_report(scenario: &Scenario, sheet: &Sheet) -> CodeReport {
    CodeReport {
        case: sheet.name.clone(),
        declared: sheet.case.is_some(),
        model: sheet.model,
        class: sheet.class,
        load_model: sheet.load_model.clone(),
        inputs: rounded(&sheet.inputs),
        results: governing(scenario, &sheet.governing),
        without: sheet.without.as_ref().map(|g| governing(scenario, g)),
        factors_not_applicable: sheet.factors_not_applicable.map(String::from),
        curves: sheet
            .curves
            .iter()
            .map(|&c| (c.label().to_owned(), sampled(c)))
            .collect(),
        loads: sheet
            .lines
            .iter()
            .map(|l| CodeLoadReport {
                mode: scenario.modes[l.mode].name.clone(),
                framework: match l.framework {
                    Framework::Bending => "bending",
                    Framework::Coupled => "coupled",
                },
                mass: match l.mass {
                    Mass::Empty => "empty",
                    Mass::Loaded => "loaded",
                },
                load_case: l.load_case,
                walking_line: l.walking_line.map(walking_line),
                required: l.required,
                frequency_hz: round(l.frequency_hz),
                terms: rounded(&l.terms),
                load_amplitude: round(l.load_amplitude),
                modal_force_n: round(l.modal_force),
                modal_mass_kg: round(l.modal_mass_kg),
                added_modal_mass_kg: round(l.added_modal_mass_kg),
                results: l.results.iter().map(|r| method(scenario, r)).collect(),
                without: (l.without.as_ref())
                    .map(|w| w.iter().map(|r| method(scenario, r)).collect()),
                forcing_band_hz: l.forcing_band_hz.map(|b| b.map(round)),
                dampers: (l.dampers.iter())
                    .map(|d| CodeDamperReport {
                        name: scenario.dampers[d.damper].name.clone(),
                        stroke_m: round(d.stroke_m),
                        stroke_frequency_hz: round(d.stroke_frequency_hz),
                        force_n: round(d.force_n),
                        force_frequency_hz: round(d.force_frequency_hz),
                    })
                    .collect(),
            })
            .collect(),
    }
}

/// The governing values per method and section, each point with the line it comes from.
fn governing(scenario: &Scenario, governing: &[CodeGoverning]) -> Vec<CodeMethodReport> {
    governing
        .iter()
        .map(|g| CodeMethodReport {
            method: g.method,
            section: scenario.deck.sections[g.section].name.clone(),
            points: g
                .points
                .iter()
                .map(|p| {
                    let value = crate::assess::observations::code_value(p);
                    let reason = match &value {
                        crate::assess::observations::Value::Undefined { reason } => {
                            Some(reason.clone())
                        }
                        _ => None,
                    };
                    let point = CodePointReport {
                        e_m: round(p.e),
                        peak_accel: reason.is_none().then(|| p.peak_accel.map(round)).flatten(),
                        load: p.line,
                        reason,
                        forcing_hz: None,
                    };
                    (p.name.clone(), point)
                })
                .collect(),
        })
        .collect()
}

fn method(scenario: &Scenario, r: &CodeMethodResult) -> CodeMethodReport {
    CodeMethodReport {
        method: r.method,
        section: scenario.deck.sections[r.section].name.clone(),
        points: r
            .points
            .iter()
            .map(|p| {
                let (peak_accel, reason) = match p.peak_accel {
                    Accel::Value(v) => (Some(round(v)), None),
                    Accel::Undefined { undefined } => (None, Some(undefined.message().to_owned())),
                };
                let point = CodePointReport {
                    e_m: round(p.e),
                    peak_accel,
                    load: None,
                    reason,
                    forcing_hz: p.forcing_hz.map(round),
                };
                (p.name.clone(), point)
            })
            .collect(),
    }
}

/// `G`, `centreline`, `walkway edge A`, `walkway edge C`, or the case's own path.
pub fn walking_line(line: WalkingLine) -> String {
    match line {
        WalkingLine::G => "G".into(),
        WalkingLine::Centreline => "centreline".into(),
        WalkingLine::WalkwayEdgeA => "walkway edge A".into(),
        WalkingLine::WalkwayEdgeC => "walkway edge C".into(),
        WalkingLine::Path(WalkPath::Offset(e)) => format!("offset {e:+.2} m"),
        WalkingLine::Path(WalkPath::Along { line, inset }) => {
            let line = match line {
                DeckLine::A => "A",
                DeckLine::C => "C",
                DeckLine::G => "G",
                DeckLine::Centreline => "centreline",
            };
            if inset == 0.0 {
                format!("along {line}")
            } else {
                format!("along {line} inset {inset} m")
            }
        }
    }
}

/// A solver struct's fields as a JSON object, every number rounded as the report's.
fn rounded(value: &impl serde::Serialize) -> serde_json::Map<String, serde_json::Value> {
    fn round_all(v: serde_json::Value) -> serde_json::Value {
        match v {
            serde_json::Value::Number(n) if n.is_f64() => n
                .as_f64()
                .and_then(|x| serde_json::Number::from_f64(round(x)))
                .map_or(serde_json::Value::Null, serde_json::Value::Number),
            serde_json::Value::Array(a) => a.into_iter().map(round_all).collect(),
            serde_json::Value::Object(o) => {
                serde_json::Value::Object(o.into_iter().map(|(k, v)| (k, round_all(v))).collect())
            }
            other => other,
        }
    }
    match serde_json::to_value(value).map(round_all) {
        Ok(serde_json::Value::Object(o)) => o,
        _ => serde_json::Map::new(),
    }
}

/// A guide's coefficient every 0.05 Hz from 0 to 9 Hz, for the chart: fine enough that the
/// UK NA's spline k(f) looks smooth and Sétra's and HIVOSS's corners (at multiples of
/// 0.05 Hz) are drawn where they are.
fn sampled(curve: Curve) -> Vec<(f64, f64)> {
    (0..=180)
        .map(|i| {
            let f = f64::from(i) * 0.05;
            (f, curve.at(f))
        })
        .collect()
}
