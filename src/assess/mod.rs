//! User checks and built-in design-code rules: findings and a verdict with its reasons.
//!
//! Assessment reads only the flat [`observations`] table built from the solver results, so
//! it never touches solver internals.

pub mod checks;
pub mod observations;
pub mod outcome;
pub mod rules;
pub mod variants;

use checks::CheckResult;
use observations::Observation;
use outcome::Outcome;
use rules::Finding;

use crate::catalogue::selection::Selection;
use crate::model::Scenario;
use crate::solve::results::Sheet;

/// Everything assessment concludes.
#[derive(Debug, Clone, PartialEq)]
pub struct Assessment {
    pub checks: Vec<CheckResult>,
    pub findings: Vec<Finding>,
    pub verdict: Verdict,
}

/// The overall verdict and what decided it.
#[derive(Debug, Clone, PartialEq)]
pub struct Verdict {
    /// `Pass`, `Fail` or `Inconclusive` (never `Info`).
    pub outcome: Outcome,
    /// The checks (by name) and rule codes that decided it: those that failed, or, when none
    /// failed, those that could not be evaluated. Empty for a pass.
    pub reasons: Vec<String>,
    /// The checks (by name) and rules (by code) whose limit lies inside the 95 % interval of a
    /// crowd statistic: the verdict could turn with another random sample.
    pub marginal: Vec<String>,
}

/// Holds the scenario's checks and the selected rules against the computed values; `sheets`
/// are the design-code sheets (declared cases and the rule sets' own) the guides' rules read.
pub fn assess(
    scenario: &Scenario,
    observations: &[Observation],
    sheets: &[&Sheet],
    selection: &Selection,
) -> Assessment {
    let checks = checks::evaluate(scenario, observations);
    let findings = rules::evaluate(scenario, observations, sheets, selection);
    let verdict = verdict(scenario, &checks, &findings);
    Assessment {
        checks,
        findings,
        verdict,
    }
}

/// Fail if anything fails; otherwise inconclusive if anything could not be evaluated;
/// otherwise pass. Informational findings never decide.
fn verdict(scenario: &Scenario, checks: &[CheckResult], findings: &[Finding]) -> Verdict {
    let decided_by = |outcome: Outcome| -> Vec<String> {
        let mut reasons: Vec<String> = checks
            .iter()
            .filter(|c| c.outcome == outcome)
            .map(|c| scenario.checks[c.check].name.clone())
            .collect();
        for f in findings.iter().filter(|f| f.outcome == outcome) {
            if !reasons.iter().any(|r| r == f.code) {
                reasons.push(f.code.to_owned());
            }
        }
        reasons
    };
    let mut marginal: Vec<String> = checks
        .iter()
        .filter(|c| c.marginal.is_some())
        .map(|c| scenario.checks[c.check].name.clone())
        .collect();
    for f in findings.iter().filter(|f| f.marginal.is_some()) {
        if !marginal.iter().any(|m| m == f.code) {
            marginal.push(f.code.to_owned());
        }
    }
    for outcome in [Outcome::Fail, Outcome::Inconclusive] {
        let reasons = decided_by(outcome);
        if !reasons.is_empty() {
            return Verdict {
                outcome,
                reasons,
                marginal,
            };
        }
    }
    Verdict {
        outcome: Outcome::Pass,
        reasons: Vec::new(),
        marginal,
    }
}

#[cfg(test)]
mod testing;

#[cfg(test)]
mod tests {
    use super::observations::Value;
    use super::testing::*;
    use super::*;
    use crate::catalogue::selection::Layer;
    use crate::model::{Method, Op, Stat};

    fn select(selectors: &[&str], options: &[(&str, &str, &str)]) -> Selection {
        let mut layer = Layer {
            select: Some(selectors.iter().map(|s| s.to_string()).collect()),
            ..Layer::default()
        };
        for (set, k, v) in options {
            layer
                .options
                .push((set.to_string(), vec![(k.to_string(), v.to_string())]));
        }
        Selection::resolve(&[layer])
    }

    fn observations() -> Vec<Observation> {
        vec![
            walker(Method::Coupled, 2, 0.0609),
            walker(Method::Bending, 2, 0.0274),
            crowd(Method::Coupled, 0, 2, 0.62),
            crowd(Method::Coupled, 1, 2, 1.21),
            crowd(Method::Bending, 1, 2, 0.80),
        ]
    }

    #[test]
    fn a_check_is_governed_by_its_worst_matching_value() {
        let mut s = scenario(3.38);
        s.checks = vec![check("crowd mean", Stat::Mean, Op::Lt, 1.0)];
        let a = assess(&s, &observations(), &[], &Selection::default());
        let c = &a.checks[0];
        assert_eq!(c.outcome, Outcome::Fail);
        assert_eq!(c.value, Some(1.21));
        let g = c.governing.as_ref().unwrap();
        assert_eq!(
            (g.case.as_str(), g.density_ped_m2, g.method),
            ("flow", Some(0.8), Method::Coupled)
        );
        assert!((c.margin_percent.unwrap() + 21.0).abs() < 1e-9);
        assert_eq!(a.verdict.outcome, Outcome::Fail);
        assert_eq!(a.verdict.reasons, ["crowd mean"]);
    }

    #[test]
    fn the_statistic_picks_from_crowds_and_walkers_keep_their_value() {
        let mut s = scenario(3.38);
        s.checks = vec![check("p95", Stat::P95, Op::Lt, 2.0)];
        s.checks[0].cases = vec![1];
        let c = &assess(&s, &observations(), &[], &Selection::default()).checks[0];
        assert!((c.value.unwrap() - 1.2 * 1.21).abs() < 1e-12);
        s.checks[0].cases = vec![0];
        let c = &assess(&s, &observations(), &[], &Selection::default()).checks[0];
        assert_eq!(c.value, Some(0.0609));
        assert_eq!(c.outcome, Outcome::Pass);
    }

    #[test]
    fn an_undefined_value_makes_the_check_inconclusive_never_a_pass() {
        let mut s = scenario(3.38);
        s.analysis.methods.push(Method::Factors);
        let mut c = check("factors", Stat::Mean, Op::Lt, 0.7);
        c.method = Method::Factors;
        s.checks = vec![c];
        let mut obs = observations();
        obs.push(Observation {
            method: Method::Factors,
            value: Value::Undefined {
                reason: "φ_w = 0 at S1".into(),
            },
            ..walker(Method::Factors, 2, 0.0)
        });
        let a = assess(&s, &obs, &[], &Selection::default());
        assert_eq!(a.checks[0].outcome, Outcome::Inconclusive);
        assert!(
            a.checks[0]
                .reason
                .as_deref()
                .unwrap()
                .contains("φ_w = 0 at S1")
        );
        assert_eq!(a.verdict.outcome, Outcome::Inconclusive);
        assert_eq!(a.verdict.reasons, ["factors"]);
    }

    #[test]
    fn en1990_reads_coupled_and_fails_above_0_7() {
        let s = scenario(3.38);
        let a = assess(&s, &observations(), &[], &select(&["en1990"], &[]));
        let vert: Vec<_> = a
            .findings
            .iter()
            .filter(|f| f.code == "EN1990-A2-VERT")
            .collect();
        assert_eq!(vert.len(), 1);
        assert_eq!(vert[0].outcome, Outcome::Fail);
        assert_eq!(vert[0].value, Some(1.21));
        let freq: Vec<_> = a
            .findings
            .iter()
            .filter(|f| f.code == "EN1990-A2-FREQ")
            .collect();
        assert_eq!(freq[0].outcome, Outcome::Info);
        assert!(
            freq[0].message.contains("below 5 Hz"),
            "{}",
            freq[0].message
        );
        assert_eq!(a.verdict.reasons, ["EN1990-A2-VERT"]);
    }

    /// A crowd at 0.68 m/s² with a 95 % interval of the mean `(low, high)` over 5 runs.
    fn uncertain_crowd(low: f64, high: f64) -> Observation {
        use crate::solve::results::{Interval, Uncertainty};
        let mut o = crowd(Method::Coupled, 0, 2, 0.68);
        let Value::Crowd(stats) = &mut o.value else {
            unreachable!("a crowd row")
        };
        let interval = Interval {
            se: 0.03,
            low,
            high,
        };
        stats.ci = Some(Uncertainty {
            runs: 5,
            mean: interval,
            sd: interval,
            p95: interval,
            max: interval,
        });
        o
    }

    #[test]
    fn a_rule_whose_limit_lies_inside_the_interval_is_marginal_as_a_check_is() {
        let s = scenario(3.38);
        let rule = select(&["EN1990-A2-VERT"], &[]);
        let a = assess(&s, &[uncertain_crowd(0.60, 0.76)], &[], &rule);
        let m = a.findings[0]
            .marginal
            .as_ref()
            .expect("0.7 lies in [0.60, 0.76]");
        assert_eq!(a.findings[0].outcome, Outcome::Pass);
        assert_eq!((m.value, m.low, m.high, m.runs), (0.68, 0.60, 0.76, 5));
        // Half-width 0.08 against a distance of 0.02: 5 × 4² = 80 runs, and one more (82 when
        // the rounding of 0.76 − 0.68 tips the ceiling).
        assert!(matches!(m.runs_to_resolve, Some(81 | 82)), "{m:?}");
        assert_eq!(a.verdict.marginal, ["EN1990-A2-VERT"]);
        let clear = assess(&s, &[uncertain_crowd(0.65, 0.69)], &[], &rule);
        assert_eq!(clear.findings[0].marginal, None);
        assert!(clear.verdict.marginal.is_empty());
    }

    #[test]
    fn a_rule_without_values_is_inconclusive() {
        let s = scenario(3.38);
        let a = assess(&s, &[], &[], &select(&["EN1990-A2-VERT"], &[]));
        assert_eq!(a.findings[0].outcome, Outcome::Inconclusive);
        assert_eq!(a.verdict.outcome, Outcome::Inconclusive);
    }

    #[test]
    fn a_setra_class_is_never_held_by_an_sfm_crowd_in_place_of_the_guides_cases() {
        // The 0.8 ped/m² crowd exists, but without the class II sheet (declared or the rule
        // set's own) nothing can pass: tests/rules.rs runs the guide's cases end to end.
        let s = scenario(3.38);
        let sel = select(&["setra"], &[("setra", "class", "II")]);
        let a = assess(&s, &observations(), &[], &sel);
        let by_code = |code: &str| a.findings.iter().find(|f| f.code == code).unwrap();
        assert!(by_code("SETRA-FREQ").message.contains("range 3"));
        for code in ["SETRA-DENSITY", "SETRA-COMFORT"] {
            let f = by_code(code);
            assert_eq!(f.outcome, Outcome::Inconclusive, "{code}: {}", f.message);
            assert!(f.message.contains("class II load cases were not computed"));
        }
        assert_eq!(a.verdict.reasons, ["SETRA-DENSITY", "SETRA-COMFORT"]);
    }

    #[test]
    fn without_a_class_setra_comfort_holds_every_load_case() {
        let s = scenario(3.38);
        let a = assess(&s, &observations(), &[], &select(&["SETRA-COMFORT"], &[]));
        let f = &a.findings[0];
        assert_eq!(f.outcome, Outcome::Fail);
        assert!(f.message.contains("not the guide's"), "{}", f.message);
    }

    #[test]
    fn hivoss_traffic_class_and_critical_range() {
        let s = scenario(3.38);
        let a = assess(
            &s,
            &observations(),
            &[],
            &select(&["hivoss"], &[("hivoss", "traffic", "TC3")]),
        );
        assert_eq!(
            a.findings.len(),
            2,
            "HIVOSS-COMFORT is unverified: not in the set"
        );
        assert!(a.findings[0].message.contains("second walking harmonic"));
        assert_eq!(a.findings[1].outcome, Outcome::Inconclusive);
        let a = assess(
            &s,
            &observations(),
            &[],
            &select(&["HIVOSS-COMFORT"], &[("hivoss", "comfort", "CL1")]),
        );
        assert_eq!(a.findings[0].outcome, Outcome::Fail);
        assert!(a.findings[0].message.contains("unverified"));
    }

    #[test]
    fn everything_passing_gives_a_pass_with_no_reasons() {
        let mut s = scenario(6.0);
        s.checks = vec![check("walkers", Stat::Mean, Op::Lt, 0.7)];
        s.checks[0].cases = vec![0];
        let a = assess(&s, &observations()[..2], &[], &select(&["en1990"], &[]));
        assert_eq!(
            a.verdict,
            Verdict {
                outcome: Outcome::Pass,
                reasons: vec![],
                marginal: vec![],
            }
        );
    }
}
