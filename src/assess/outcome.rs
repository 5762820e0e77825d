//! What assessment concludes: pass, fail, informational or inconclusive, and where it governs.

use super::observations::{Observation, Value, Variant};
use crate::model::{Method, Op, Scenario, Stat};

/// The outcome of one check or rule finding.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Outcome {
    Pass,
    /// A fact worth reporting that neither passes nor fails (e.g. a frequency range).
    Info,
    /// Could not be evaluated: never counts as a pass.
    Inconclusive,
    Fail,
}

/// Where a value was found: the case, variant, method, section and point that govern.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Governing {
    pub case: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub offset_m: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub density_ped_m2: Option<f64>,
    pub method: Method,
    pub section: String,
    pub point: String,
    /// The variant of a parameter study where the value was found (absent without one).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub variant: Option<VariantRef>,
}

/// A variant of a parameter study: its number and its values in words.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct VariantRef {
    pub index: usize,
    /// `frequency of V2 3.042 Hz (−10 %)`, the values of every varied parameter.
    pub label: String,
}

impl VariantRef {
    /// `variant 3 (frequency of V2 3.042 Hz (−10 %))`.
    pub fn describe(&self) -> String {
        format!("variant {} ({})", self.index, self.label)
    }
}

impl Governing {
    /// Names the place of an observation in the scenario's own words.
    pub fn of(scenario: &Scenario, o: &Observation) -> Governing {
        let response = &scenario.analysis.responses[o.response];
        let (offset_m, density_ped_m2) = match o.variant {
            Variant::Walker { offset } => (offset, None),
            Variant::Crowd { density, .. } => (None, Some(density)),
            Variant::Code => (None, None),
        };
        Governing {
            case: scenario.cases[o.case].name().to_owned(),
            offset_m,
            density_ped_m2,
            method: o.method,
            section: scenario.deck.sections[response.section].name.clone(),
            point: response.points[o.point].name.clone(),
            variant: None,
        }
    }

    /// `subject_75, coupled, C` or `flow @ 1.1 ped/m², coupled, S22 C` for one-line reports.
    pub fn describe(&self) -> String {
        let mut s = self.case.clone();
        if let Some(d) = self.offset_m {
            // No sign on what rounds to zero: `@ 0.00 m`, not `@ +0.00 m`.
            let shown = format!("{d:+.2}");
            let shown = shown.trim_start_matches(['+', '-']);
            if shown.chars().all(|c| c == '0' || c == '.') {
                s.push_str(&format!(" @ {shown} m"));
            } else {
                s.push_str(&format!(" @ {d:+.2} m"));
            }
        }
        if let Some(d) = self.density_ped_m2 {
            s.push_str(&format!(" @ {d:.2} ped/m²"));
        }
        let place = format!("{s}, {}, {} {}", self.method, self.section, self.point);
        match &self.variant {
            Some(v) => format!("{place}, {}", v.describe()),
            None => place,
        }
    }
}

/// The value that governs a comparison: the largest for `<`/`<=`, the smallest for `>`/`>=`.
/// Returns the index into `values`; `None` when empty.
pub fn governing_index(values: &[f64], op: Op) -> Option<usize> {
    let worse = |a: f64, b: f64| match op {
        Op::Lt | Op::Le => a > b,
        Op::Gt | Op::Ge => a < b,
    };
    let mut best: Option<usize> = None;
    for (i, &v) in values.iter().enumerate() {
        if best.is_none_or(|b| worse(v, values[b])) {
            best = Some(i);
        }
    }
    best
}

/// Margin of `value` to `limit` in % of the limit: positive when the comparison holds with
/// room to spare, negative when it is exceeded.
pub fn margin_percent(value: f64, limit: f64, op: Op) -> f64 {
    let room = match op {
        Op::Lt | Op::Le => limit - value,
        Op::Gt | Op::Ge => value - limit,
    };
    100.0 * room / limit.abs()
}

/// The method a design-code rule reads: the coupled analysis when it was run (it is the
/// complete model), otherwise bending, otherwise the factor estimate.
pub fn rule_method(scenario: &Scenario) -> Method {
    let run = &scenario.analysis.methods;
    [Method::Coupled, Method::Bending, Method::Factors]
        .into_iter()
        .find(|m| run.contains(m))
        .unwrap_or(Method::Coupled)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_worst_value_governs() {
        let v = [0.3, 0.9, 0.5];
        assert_eq!(governing_index(&v, Op::Lt), Some(1));
        assert_eq!(governing_index(&v, Op::Ge), Some(0));
        assert_eq!(governing_index(&[], Op::Lt), None);
    }

    #[test]
    fn a_zero_offset_is_written_without_a_sign() {
        let mut g = Governing {
            case: "w".into(),
            offset_m: Some(-0.001),
            density_ped_m2: None,
            method: Method::Coupled,
            section: "S1".into(),
            point: "C".into(),
            variant: None,
        };
        assert_eq!(g.describe(), "w @ 0.00 m, coupled, S1 C");
        g.offset_m = Some(0.5);
        assert_eq!(g.describe(), "w @ +0.50 m, coupled, S1 C");
    }

    #[test]
    fn margins_are_signed_percentages_of_the_limit() {
        assert!((margin_percent(0.0609, 0.7, Op::Lt) - 91.3).abs() < 0.05);
        assert!((margin_percent(1.21, 1.0, Op::Lt) + 21.0).abs() < 1e-9);
        assert!((margin_percent(1.2, 1.0, Op::Gt) - 20.0).abs() < 1e-9);
    }
}

/// A check or rule whose outcome hinges on the Monte Carlo sample.
#[derive(Debug, Clone, PartialEq)]
pub struct Marginal {
    /// The statistic's value and 95 % interval there.
    pub value: f64,
    pub low: f64,
    pub high: f64,
    /// Runs the interval rests on.
    pub runs: usize,
    /// Runs per density that would shrink the interval clear of the limit at the spread seen
    /// (`None` when the value is the limit itself).
    pub runs_to_resolve: Option<usize>,
    /// Where, when it is not the governing place (a passing value next to the limit).
    pub at: Option<Governing>,
}

/// Whether an outcome of `stat` against `limit` over `matched` (`worst` governing, `holds`
/// whether it passed) hinges on the sample: the governing value's interval holds the limit,
/// or, for a pass, any matched value's does (another sample could push it over). User checks
/// and design-code rules alike.
pub fn marginal(
    scenario: &Scenario,
    stat: Stat,
    limit: f64,
    matched: &[&Observation],
    worst: usize,
    holds: bool,
) -> Option<Marginal> {
    let straddling = |i: usize| match &matched[i].value {
        Value::Crowd(stats) => stats
            .interval(stat)
            .filter(|ci| ci.straddles(limit))
            .map(|ci| (stats.get(stat), ci, stats.ci.map_or(1, |u| u.runs))),
        _ => None,
    };
    let (i, (value, ci, runs)) = straddling(worst).map(|s| (worst, s)).or_else(|| {
        if !holds {
            return None;
        }
        (0..matched.len()).find_map(|i| straddling(i).map(|s| (i, s)))
    })?;
    Some(Marginal {
        value,
        low: ci.low,
        high: ci.high,
        runs,
        runs_to_resolve: ci.runs_to_resolve(value, limit, runs),
        at: (i != worst).then(|| Governing::of(scenario, matched[i])),
    })
}
