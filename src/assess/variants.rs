//! A parameter study's assessment: every check and rule held at every variant, the variant
//! that governs each, and the verdict over them all.

use super::outcome::{Outcome, VariantRef};
use super::{Assessment, verdict};
use crate::model::Scenario;

/// The study's assessment and where each part of it was decided.
#[derive(Debug, Clone, PartialEq)]
pub struct Governed {
    /// Each check and finding as at its governing variant (its place names the variant), and
    /// the verdict over every variant.
    pub assessment: Assessment,
    /// The governing variant of each check, in the scenario's order.
    pub checks: Vec<usize>,
    /// The governing variant of each finding.
    pub findings: Vec<usize>,
}

/// How bad a result is, worst first: a failure, then what could not be evaluated, then a pass
/// (informational findings last); within the same outcome the least margin.
fn severity(outcome: Outcome, margin: Option<f64>) -> (u8, f64) {
    let rank = match outcome {
        Outcome::Fail => 0,
        Outcome::Inconclusive => 1,
        Outcome::Pass => 2,
        Outcome::Info => 3,
    };
    (rank, margin.unwrap_or(f64::INFINITY))
}

/// The worst of `count` variants by `key` (smaller is worse), the nominal one on ties, then
/// the first.
fn worst(count: usize, nominal: usize, key: impl Fn(usize) -> (u8, f64)) -> usize {
    let order = std::iter::once(nominal).chain((0..count).filter(|&v| v != nominal));
    let mut best = nominal;
    for v in order {
        let (a, b) = (key(v), key(best));
        if a.0 < b.0 || a.0 == b.0 && a.1 < b.1 {
            best = v;
        }
    }
    best
}

/// Combines the assessments of every variant (in variant order) of `scenario`'s study:
/// `labels` are the variants' values in words.
pub fn governing(
    scenario: &Scenario,
    variants: &[Assessment],
    nominal: usize,
    labels: &[String],
) -> Governed {
    let at = |v: usize| VariantRef {
        index: v,
        label: labels[v].clone(),
    };
    let n = variants.len();
    let mut checks = Vec::new();
    let mut check_variants = Vec::new();
    for i in 0..variants[nominal].checks.len() {
        let v = worst(n, nominal, |v| {
            let c = &variants[v].checks[i];
            severity(c.outcome, c.margin_percent)
        });
        let mut c = variants[v].checks[i].clone();
        if let Some(g) = &mut c.governing {
            g.variant = Some(at(v));
        } else {
            let why = c.reason.take().unwrap_or_default();
            c.reason = Some(format!("{why} ({})", at(v).describe()));
        }
        checks.push(c);
        check_variants.push(v);
    }
    // The rules give the same findings at every variant, code by code; should they not, the
    // nominal variant's stand.
    let same_codes = variants.iter().all(|a| {
        a.findings.len() == variants[nominal].findings.len()
            && a.findings
                .iter()
                .zip(&variants[nominal].findings)
                .all(|(x, y)| x.code == y.code)
    });
    let mut findings = Vec::new();
    let mut finding_variants = Vec::new();
    for i in 0..variants[nominal].findings.len() {
        let v = if same_codes {
            worst(n, nominal, |v| {
                let f = &variants[v].findings[i];
                let margin = f.value.zip(f.limit).map(|(x, l)| (l - x) / l);
                severity(f.outcome, margin)
            })
        } else {
            nominal
        };
        let mut f = variants[v].findings[i].clone();
        match &mut f.governing {
            Some(g) => g.variant = Some(at(v)),
            None => f.message = format!("{} ({})", f.message, at(v).describe()),
        }
        findings.push(f);
        finding_variants.push(v);
    }
    let verdict = verdict(scenario, &checks, &findings);
    Governed {
        assessment: Assessment {
            checks,
            findings,
            verdict,
        },
        checks: check_variants,
        findings: finding_variants,
    }
}
