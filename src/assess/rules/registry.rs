//! The one table of built-in design-code rules: stable codes, sets, options and selection.
//!
//! Codes never change meaning once released; a retired code would redirect here. Selection
//! follows ruff: a selector is a set name (`setra`), a full code (`SETRA-COMFORT`) or a code
//! prefix ending at a dash boundary (`SETRA`, `EN1990-A2`).

use super::{Context, Finding, en1990, hivoss, setra};

/// Whether a rule's numbers are confirmed by the sources in `design-codes.md`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Status {
    /// Numbers from primary, secondary or code sources ([P], [S], [C]); selected with its set.
    Stable,
    /// Numbers recalled but not seen in any source ([U]); runs only when selected by its
    /// full code, and its findings say so.
    Unverified,
}

/// A rule's entry in the registry; each rule's own file defines it beside its explanation.
/// It serialises as `fbs rules --format json` and `fbs explain --format json` give it.
#[derive(Debug, Clone, Copy, serde::Serialize)]
pub struct RuleInfo {
    pub code: &'static str,
    /// The rule set it belongs to (`en1990`, `setra`, `hivoss`).
    pub set: &'static str,
    /// One line: what the rule flags.
    pub summary: &'static str,
    pub status: Status,
    /// The clause and document the rule comes from.
    pub clause: &'static str,
    /// The limits it applies, in words.
    pub limits: &'static str,
    /// Where the numbers come from, with the confidence tags of `design-codes.md`.
    pub source: &'static str,
    /// Markdown: what it checks, why, and the source (`fbs explain CODE`).
    pub explanation: &'static str,
    /// Produces the rule's findings.
    #[serde(skip)]
    pub evaluate: fn(&Context) -> Vec<Finding>,
}

/// An option a rule set accepts, e.g. `class` for `setra`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct OptionSpec {
    pub key: &'static str,
    /// The accepted values, in their canonical spelling.
    pub values: &'static [&'static str],
}

/// A rule set: its name, the document it comes from, and its options.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SetInfo {
    pub name: &'static str,
    pub document: &'static str,
    pub options: &'static [OptionSpec],
}

pub const SETS: &[SetInfo] = &[
    SetInfo {
        name: "en1990",
        document: "EN 1990:2002/A1:2005, Annex A2, A2.4.3",
        options: &[],
    },
    SetInfo {
        name: "setra",
        document: "Sétra/AFGC, Footbridges: assessment of vibrational behaviour under pedestrian loading (2006)",
        options: &[
            OptionSpec {
                key: "class",
                values: &["I", "II", "III", "IV"],
            },
            OptionSpec {
                key: "comfort",
                values: &["maximum", "mean", "minimum"],
            },
        ],
    },
    SetInfo {
        name: "hivoss",
        document: "HIVOSS, Design of Footbridges Guideline (RFCS RFS2-CT-2007-00033, 2008)",
        options: &[
            OptionSpec {
                key: "traffic",
                values: &["TC1", "TC2", "TC3", "TC4", "TC5"],
            },
            OptionSpec {
                key: "comfort",
                values: &["CL1", "CL2", "CL3"],
            },
        ],
    },
];

/// Every rule, in report order: by set, screening before limits.
pub const RULES: &[RuleInfo] = &[
    en1990::frequency_screening::RULE,
    en1990::vertical_comfort::RULE,
    setra::frequency_ranges::RULE,
    setra::class_density::RULE,
    setra::comfort::RULE,
    hivoss::critical_frequency::RULE,
    hivoss::traffic_density::RULE,
    hivoss::comfort::RULE,
];

/// The set of that name, if any.
pub fn set(name: &str) -> Option<&'static SetInfo> {
    SETS.iter().find(|s| s.name == name)
}

/// The rule of that code, if any.
pub fn rule(code: &str) -> Option<&'static RuleInfo> {
    RULES.iter().find(|r| r.code == code)
}

/// The rules a selector names: a set, a full code, or a code prefix ending at a dash
/// boundary. Unverified rules are named only by their full code. Empty for an unknown selector.
pub fn select(selector: &str) -> Vec<&'static RuleInfo> {
    if let Some(r) = rule(selector) {
        return vec![r];
    }
    RULES
        .iter()
        .filter(|r| r.status == Status::Stable)
        .filter(|r| r.set == selector || is_code_prefix(selector, r.code))
        .collect()
}

/// Every selector the registry knows, for "did you mean" hints: set names, then codes.
pub fn selectors() -> impl Iterator<Item = &'static str> {
    SETS.iter()
        .map(|s| s.name)
        .chain(RULES.iter().map(|r| r.code))
}

fn is_code_prefix(prefix: &str, code: &str) -> bool {
    code.strip_prefix(prefix)
        .is_some_and(|rest| rest.is_empty() || rest.starts_with('-'))
        && !prefix.is_empty()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_are_unique_and_belong_to_known_sets() {
        for (i, r) in RULES.iter().enumerate() {
            assert!(set(r.set).is_some(), "{} has unknown set {}", r.code, r.set);
            assert!(
                RULES[..i].iter().all(|o| o.code != r.code),
                "duplicate {}",
                r.code
            );
            assert!(
                r.code.starts_with(&r.set.to_uppercase()),
                "{} outside its set",
                r.code
            );
        }
    }

    #[test]
    fn selectors_resolve_by_set_code_and_dash_prefix() {
        assert_eq!(select("en1990").len(), 2);
        assert_eq!(select("EN1990-A2").len(), 2);
        assert_eq!(select("SETRA-COMFORT").len(), 1);
        assert!(select("SETRA-COMF").is_empty(), "prefixes stop at dashes");
        assert!(select("nonsense").is_empty());
        assert!(select("").is_empty());
    }

    #[test]
    fn unverified_rules_need_their_full_code() {
        assert!(select("hivoss").iter().all(|r| r.code != "HIVOSS-COMFORT"));
        assert_eq!(select("HIVOSS-COMFORT").len(), 1);
    }
}
