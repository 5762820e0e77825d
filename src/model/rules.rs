//! The `rules` item: rule sets, codes and code prefixes of the registry, set options and
//! `ignore`, checked against [`crate::assess::rules::registry`].

use crate::assess::rules::registry;
use crate::diag::{Code, Problem, did_you_mean, name_list};
use crate::model::{Ctx, RuleSelection, duplicate, repeated};
use crate::source::{SourceId, Span};
use crate::syntax::ast::{self, Name};

pub fn check(cx: &mut Ctx, rules: &ast::Rules) -> Option<RuleSelection> {
    let mut out = RuleSelection::default();
    let mut seen: Vec<(String, Span)> = Vec::new();
    let mut ok = true;
    for sel in &rules.select {
        ok &= selector(cx, &sel.selector, &mut seen);
        if let Some(block) = &sel.options {
            match options(cx, &sel.selector, block) {
                Some(o) => out.options.push((sel.selector.text.clone(), o)),
                None => ok = false,
            }
        }
        out.select.push(sel.selector.text.clone());
    }
    for n in &rules.ignore {
        ok &= selector(cx, n, &mut seen);
        out.ignore.push(n.text.clone());
    }
    ok.then_some(out)
}

/// A selector the registry knows, not given before.
fn selector(cx: &mut Ctx, n: &Name, seen: &mut Vec<(String, Span)>) -> bool {
    if registry::select(&n.text).is_empty() {
        let unverified = registry::rule(&n.text).is_some();
        let help = if unverified {
            "this rule is unverified and is selected only by its full code".to_owned()
        } else {
            did_you_mean(
                &n.text,
                "rule sets and codes",
                registry::selectors().collect::<Vec<_>>(),
            )
        };
        cx.error(
            Problem::new(
                Code::UnknownRule,
                format!("unknown rule set or code `{}`", n.text),
                "the rule registry has no such set, code or prefix",
                format!("{help} (prefixes end at a dash boundary, e.g. `SETRA` or `EN1990-A2`)"),
            ),
            n.span,
        );
        return false;
    }
    if let Some((_, first)) = seen.iter().find(|(s, _)| *s == n.text) {
        cx.errors
            .push(duplicate("rule selector", n, *first, SourceId::SCENARIO));
        return false;
    }
    seen.push((n.text.clone(), n.span));
    true
}

/// `setra { class II  comfort mean }`: keys and values in the registry's canonical spelling.
fn options(
    cx: &mut Ctx,
    set_name: &Name,
    block: &ast::Block<ast::RuleOption>,
) -> Option<Vec<(String, String)>> {
    let Some(set) = registry::set(&set_name.text) else {
        cx.error(
            Problem::new(
                Code::NotAllowedHere,
                format!("options belong to a rule set, not to `{}`", set_name.text),
                "not a rule set",
                format!(
                    "write the options after a set name, e.g. `setra {{ class II }}`; sets are {}",
                    name_list(registry::SETS.iter().map(|s| s.name))
                ),
            ),
            block.open.to(block.close),
        );
        return None;
    };
    let mut out: Vec<(String, String)> = Vec::new();
    let mut spans: Vec<Span> = Vec::new();
    let mut ok = true;
    for stmt in &block.stmts {
        let o = &stmt.kind;
        let Some(spec) = set.options.iter().find(|s| s.key == o.key.text) else {
            let help = if set.options.is_empty() {
                format!("`{}` takes no options", set.name)
            } else {
                did_you_mean(
                    &o.key.text,
                    "its options",
                    set.options.iter().map(|s| s.key),
                )
            };
            cx.error(
                Problem::new(
                    Code::UnknownOption,
                    format!("unknown option `{}` of rule set `{}`", o.key.text, set.name),
                    "not an option of this set",
                    help,
                ),
                o.key.span,
            );
            ok = false;
            continue;
        };
        let Some(value) = spec
            .values
            .iter()
            .find(|v| v.eq_ignore_ascii_case(&o.value.text))
        else {
            cx.error(
                Problem::new(
                    Code::UnknownOption,
                    format!(
                        "`{}` is not a value of `{}` for rule set `{}`",
                        o.value.text, spec.key, set.name
                    ),
                    "not an accepted value",
                    format!(
                        "`{}` is one of {}",
                        spec.key,
                        name_list(spec.values.iter().copied())
                    ),
                ),
                o.value.span,
            );
            ok = false;
            continue;
        };
        if let Some(k) = out.iter().position(|(key, _)| key == spec.key) {
            cx.errors.push(repeated(spec.key, stmt.span, spans[k]));
            ok = false;
            continue;
        }
        out.push((spec.key.to_owned(), (*value).to_owned()));
        spans.push(stmt.span);
    }
    ok.then_some(out)
}
