//! The catalogue of built-in design-code rules: stable codes, sets, options, status and the
//! documentation `fbs rules` and `fbs explain` print, and the one parser of rule selectors
//! and set options that the scenario's `rules` item, `fbs.toml` and the command line share.
//!
//! It sits below the model and knows nothing of how a rule is evaluated: the assessment's
//! registry ([`crate::assess::rules::registry`]) maps each code here to its evaluation.
//!
//! Codes never change meaning once released; a retired code would redirect here. Selection
//! follows ruff: a selector is a set name (`setra`), a full code (`SETRA-COMFORT`) or a code
//! prefix ending at a dash boundary (`SETRA`, `EN1990-A2`).

pub mod docs;
pub mod en1990;
pub mod hivoss;
pub mod references;
pub mod selection;
pub mod setra;
pub mod unimplemented;

use crate::diag::{Code, Problem, did_you_mean, name_list};

/// Whether a rule's numbers are confirmed by the sources in `design-codes.md`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Status {
    /// Numbers from primary, secondary or code sources (\[P\], \[S\], \[C\]); selected with its
    /// set.
    Stable,
    /// Numbers recalled but not seen in any source (\[U\]); runs only when selected by its
    /// full code, and its findings say so.
    Unverified,
}

impl Status {
    /// `stable` or `unverified`, as `fbs rules` prints it.
    pub fn word(self) -> &'static str {
        match self {
            Status::Stable => "stable",
            Status::Unverified => "unverified",
        }
    }
}

/// A rule's catalogue entry, defined in its set's file beside its explanation. It serialises
/// as `fbs rules --format json` and `fbs explain --format json` give it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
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
    en1990::FREQUENCY_SCREENING,
    en1990::VERTICAL_COMFORT,
    setra::FREQUENCY_RANGES,
    setra::CLASS_DENSITY,
    setra::COMFORT,
    hivoss::CRITICAL_FREQUENCY,
    hivoss::TRAFFIC_DENSITY,
    hivoss::COMFORT,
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

/// Every selector the catalogue knows, for "did you mean" hints: set names, then codes.
pub fn selectors() -> impl Iterator<Item = &'static str> + Clone {
    SETS.iter()
        .map(|s| s.name)
        .chain(RULES.iter().map(|r| r.code))
}

fn is_code_prefix(prefix: &str, code: &str) -> bool {
    code.strip_prefix(prefix)
        .is_some_and(|rest| rest.is_empty() || rest.starts_with('-'))
        && !prefix.is_empty()
}

/// Reads one selector, wherever it is written (a scenario's `rules` item, `fbs.toml`, the
/// command line): the rules it names, or the problem (E125) for the caller to place.
pub fn parse_selector(selector: &str) -> Result<Vec<&'static RuleInfo>, Problem> {
    let rules = select(selector);
    if !rules.is_empty() {
        return Ok(rules);
    }
    Err(Problem::new(
        Code::UnknownRule,
        format!("unknown rule set or code `{selector}`"),
        "the rule registry has no such set, code or prefix",
        format!(
            "{} (prefixes end at a dash boundary, e.g. `SETRA` or `EN1990-A2`)",
            did_you_mean(selector, "rule sets and codes", selectors())
        ),
    ))
}

/// The set that options written after `selector` belong to, or the problem (E134): options
/// follow a set name, not a code or a prefix.
pub fn options_owner(selector: &str) -> Result<&'static SetInfo, Problem> {
    set(selector).ok_or_else(|| {
        Problem::new(
            Code::NotAllowedHere,
            format!("options belong to a rule set, not to `{selector}`"),
            "not a rule set",
            format!(
                "write the options after a set name, e.g. `setra {{ class II }}`; sets are {}",
                name_list(SETS.iter().map(|s| s.name))
            ),
        )
    })
}

/// What is wrong with a set option: its key or its value (E126), to be placed at that part.
#[derive(Debug, Clone, PartialEq)]
pub enum OptionProblem {
    Key(Problem),
    Value(Problem),
}

/// Reads one option `key value` of `set`: the key and the value in the catalogue's spelling
/// (values match case-insensitively), or what is wrong with it.
pub fn parse_option(
    set: &SetInfo,
    key: &str,
    value: &str,
) -> Result<(&'static str, &'static str), OptionProblem> {
    let Some(spec) = set.options.iter().find(|s| s.key == key) else {
        let help = if set.options.is_empty() {
            format!("`{}` takes no options", set.name)
        } else {
            did_you_mean(key, "its options", set.options.iter().map(|s| s.key))
        };
        return Err(OptionProblem::Key(Problem::new(
            Code::UnknownOption,
            format!("unknown option `{key}` of rule set `{}`", set.name),
            "not an option of this set",
            help,
        )));
    };
    match spec.values.iter().find(|v| v.eq_ignore_ascii_case(value)) {
        Some(canonical) => Ok((spec.key, canonical)),
        None => Err(OptionProblem::Value(Problem::new(
            Code::UnknownOption,
            format!(
                "`{value}` is not a value of `{}` for rule set `{}`",
                spec.key, set.name
            ),
            "not an accepted value",
            format!(
                "`{}` is one of {}",
                spec.key,
                name_list(spec.values.iter().copied())
            ),
        ))),
    }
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

    #[test]
    fn an_unknown_selector_or_option_says_what_would_do() {
        let p = parse_selector("setar").unwrap_err();
        assert_eq!(p.code, Code::UnknownRule);
        assert!(p.help.starts_with("did you mean `setra`?"), "{}", p.help);
        let setra = set("setra").unwrap();
        assert_eq!(parse_option(setra, "class", "ii"), Ok(("class", "II")));
        assert!(matches!(
            parse_option(setra, "klass", "II"),
            Err(OptionProblem::Key(_))
        ));
        assert!(matches!(
            parse_option(setra, "class", "V"),
            Err(OptionProblem::Value(_))
        ));
        assert_eq!(
            options_owner("SETRA-FREQ").unwrap_err().code,
            Code::NotAllowedHere
        );
    }
}
