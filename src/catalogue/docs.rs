//! What `fbs rules` and `fbs explain CODE` print: the catalogue as a table, one rule's
//! explanation with its clause, limits and source, and both as JSON.

use std::fmt::Write;

use super::unimplemented::{UNIMPLEMENTED, Unimplemented};
use super::{RULES, RuleInfo, SETS};

/// Every rule: code, set, status, summary; then the sets with their options.
pub fn table() -> String {
    let code_w = RULES.iter().map(|r| r.code.len()).max().unwrap_or(4);
    let mut out = format!(
        "{:code_w$}  {:7}  {:10}  summary\n",
        "code", "set", "status"
    );
    for r in RULES {
        let _ = writeln!(
            out,
            "{:code_w$}  {:7}  {:10}  {}",
            r.code,
            r.set,
            r.status.word(),
            r.summary
        );
    }
    out.push_str("\nsets\n");
    for s in SETS {
        let options: Vec<String> = s
            .options
            .iter()
            .map(|o| format!("{} {}", o.key, o.values.join("|")))
            .collect();
        let options = if options.is_empty() {
            String::new()
        } else {
            format!(" {{ {} }}", options.join("  "))
        };
        let _ = writeln!(out, "  {}{options}: {}", s.name, s.document);
    }
    let missing: Vec<&str> = UNIMPLEMENTED.iter().map(|u| u.name).collect();
    let _ = writeln!(
        out,
        "\nnot implemented (no source gives their numbers): {}",
        missing.join(", ")
    );
    out.push_str("\nunverified rules run only when selected by their full code; `fbs explain CODE` tells more, and why a model is not implemented\n");
    out
}

/// Why a model is not implemented, for a terminal.
pub fn explain_unimplemented(model: &Unimplemented) -> String {
    format!(
        "{} — not implemented

{}
",
        model.name, model.why
    )
}

/// Why a model is not implemented, as JSON: `{"name", "implemented": false, "why"}`.
pub fn explain_unimplemented_json(model: &Unimplemented) -> String {
    let value = serde_json::json!({
        "name": model.name,
        "implemented": false,
        "why": model.why,
    });
    let mut s = serde_json::to_string_pretty(&value).expect("serialises");
    s.push('\n');
    s
}

/// The catalogue as JSON.
pub fn table_json() -> String {
    let mut s = serde_json::to_string_pretty(RULES).expect("rule docs serialise");
    s.push('\n');
    s
}

/// One rule explained for a terminal.
pub fn explain(rule: &RuleInfo) -> String {
    let mut out = format!("{} — {}\n", rule.code, rule.summary);
    let _ = writeln!(out, "set:     {} ({})", rule.set, rule.status.word());
    let _ = writeln!(out, "clause:  {}", rule.clause);
    let _ = writeln!(out, "limits:  {}", rule.limits);
    let _ = writeln!(out, "source:  {}\n", rule.source);
    out.push_str(rule.explanation.trim_end());
    out.push('\n');
    out
}

/// One rule as JSON.
pub fn explain_json(rule: &RuleInfo) -> String {
    let mut s = serde_json::to_string_pretty(rule).expect("rule docs serialise");
    s.push('\n');
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::catalogue::Status;

    #[test]
    fn every_rule_has_an_explanation_with_its_source() {
        for r in RULES {
            let text = explain(r);
            assert!(text.starts_with(r.code), "{text}");
            assert!(
                r.explanation.contains("## Source"),
                "{} explains no source",
                r.code
            );
            assert!(!r.clause.is_empty() && !r.limits.is_empty() && !r.source.is_empty());
            if r.status == Status::Unverified {
                assert!(
                    r.explanation.contains("nverified"),
                    "{} must say it is unverified",
                    r.code
                );
            }
        }
    }

    #[test]
    fn the_table_lists_every_rule_and_set() {
        let t = table();
        for r in RULES {
            assert!(t.contains(r.code));
        }
        for s in SETS {
            assert!(t.contains(s.name));
        }
        let json: serde_json::Value = serde_json::from_str(&table_json()).unwrap();
        assert_eq!(json.as_array().unwrap().len(), RULES.len());
    }
}
