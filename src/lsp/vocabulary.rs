//! The words of the language, from the two files that define them: `grammar/fbs.pest` says which
//! keywords may start each rule (so completion offers exactly what the grammar accepts at the
//! cursor), and the keyword table of `grammar/LANGUAGE.md` says where each word is written, the
//! unit of the quantity it takes and what it means (hover and completion details).
//!
//! A keyword added to the grammar is completed at once; the test below fails until it has its
//! row in `LANGUAGE.md`.

use std::collections::HashMap;
use std::sync::OnceLock;

use pest_meta::ast::{Expr, Rule as GrammarRule, RuleType};

const GRAMMAR: &str = include_str!("../../grammar/fbs.pest");
const LANGUAGE: &str = include_str!("../../grammar/LANGUAGE.md");

/// One row of the keyword table.
#[derive(Debug, Clone, PartialEq)]
pub struct Word {
    pub word: String,
    /// Where it is written: `file`, a block keyword (`mode`, `check`, …) or a value slot
    /// (`deck column`, `along`, `method`, …).
    pub places: Vec<String>,
    /// The SI unit of the quantity the word takes, e.g. `Hz` after `frequency`.
    pub unit: Option<String>,
    pub meaning: String,
}

/// Every row of the keyword table, in its order.
pub fn words() -> &'static [Word] {
    static WORDS: OnceLock<Vec<Word>> = OnceLock::new();
    WORDS.get_or_init(|| keyword_table(LANGUAGE))
}

/// The row for `word` written in `place`.
pub fn lookup(word: &str, place: &str) -> Option<&'static Word> {
    words()
        .iter()
        .find(|w| w.word == word && w.places.iter().any(|p| p == place))
}

/// The words that fill a place, e.g. the methods for `method`.
pub fn in_place(place: &str) -> impl Iterator<Item = &'static Word> + '_ {
    words()
        .iter()
        .filter(move |w| w.places.iter().any(|p| p == place))
}

/// The rows of the table under `## Keywords`: `| word | in | unit | meaning |`.
fn keyword_table(markdown: &str) -> Vec<Word> {
    let Some(start) = markdown.find("\n## Keywords") else {
        return Vec::new();
    };
    let section = &markdown[start + 1..];
    let section = &section[..section[1..].find("\n## ").map_or(section.len(), |i| i + 1)];
    section
        .lines()
        .filter(|l| l.starts_with("| `"))
        .filter_map(|line| {
            let cells = cells(line);
            let [word, places, unit, meaning] = cells.as_slice() else {
                return None;
            };
            Some(Word {
                word: word.trim_matches('`').to_owned(),
                places: places.split(',').map(|p| p.trim().to_owned()).collect(),
                unit: (!unit.is_empty()).then(|| unit.clone()),
                meaning: meaning.clone(),
            })
        })
        .collect()
}

/// The cells of a Markdown table row, trimmed, with `\|` read as `|`.
fn cells(line: &str) -> Vec<String> {
    let mut cells = vec![String::new()];
    let mut chars = line.trim().trim_matches('|').chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '\\' if chars.peek() == Some(&'|') => {
                cells.last_mut().unwrap().push('|');
                chars.next();
            }
            '|' => cells.push(String::new()),
            c => cells.last_mut().unwrap().push(c),
        }
    }
    cells.iter().map(|c| c.trim().to_owned()).collect()
}

/// What may come first in a grammar rule.
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Start {
    /// A keyword, written as is: `frequency`, `mean`.
    Keyword(String),
    /// A value token, by its rule's name: `ident`, `unit`, `number`, `selector`, `rows`, …
    Token(String),
}

/// What may start the rule named `rule` (as pest names it in an error), in grammar order.
pub fn starts(rule: &str) -> &'static [Start] {
    static STARTS: OnceLock<HashMap<String, Vec<Start>>> = OnceLock::new();
    STARTS
        .get_or_init(|| first_sets(GRAMMAR))
        .get(rule)
        .map_or(&[], Vec::as_slice)
}

/// Every keyword the grammar accepts anywhere.
#[cfg(test)]
fn grammar_keywords() -> Vec<String> {
    let mut all: Vec<String> = first_sets(GRAMMAR)
        .into_values()
        .flatten()
        .filter_map(|s| match s {
            Start::Keyword(k) => Some(k),
            Start::Token(_) => None,
        })
        .collect();
    all.sort();
    all.dedup();
    all
}

/// The start set of every rule of the grammar.
fn first_sets(grammar: &str) -> HashMap<String, Vec<Start>> {
    let rules = pest_meta::parser::parse(pest_meta::parser::Rule::grammar_rules, grammar)
        .ok()
        .and_then(|pairs| pest_meta::parser::consume_rules(pairs).ok())
        .unwrap_or_default();
    let by_name: HashMap<&str, &GrammarRule> = rules.iter().map(|r| (r.name.as_str(), r)).collect();
    rules
        .iter()
        .map(|r| {
            let mut out = Vec::new();
            First { rules: &by_name }.rule(r, &mut out);
            let mut seen = std::collections::HashSet::new();
            out.retain(|s| seen.insert(s.clone()));
            (r.name.clone(), out)
        })
        .collect()
}

struct First<'a> {
    rules: &'a HashMap<&'a str, &'a GrammarRule>,
}

impl First<'_> {
    /// Adds what may start `rule` to `out`; returns whether it may match nothing.
    fn rule(&self, rule: &GrammarRule, out: &mut Vec<Start>) -> bool {
        if !matches!(rule.ty, RuleType::Atomic | RuleType::CompoundAtomic) {
            return self.expr(&rule.expr, &rule.name, out);
        }
        // An atomic rule is a keyword if it starts with words (`k_mass`, `stat`), and otherwise
        // a value token (`ident`, `number`, `unit`).
        let mut inner = Vec::new();
        let empty = self.expr(&rule.expr, &rule.name, &mut inner);
        let keywords: Vec<Start> = inner
            .into_iter()
            .filter(|s| matches!(s, Start::Keyword(_)))
            .collect();
        if keywords.is_empty() {
            out.push(Start::Token(rule.name.clone()));
        } else {
            out.extend(keywords);
        }
        empty
    }

    fn expr(&self, expr: &Expr, owner: &str, out: &mut Vec<Start>) -> bool {
        match expr {
            Expr::Str(s) | Expr::Insens(s) => {
                if s.starts_with(|c: char| c.is_ascii_alphabetic()) {
                    out.push(Start::Keyword(s.clone()));
                } else if !s.is_empty() {
                    out.push(Start::Token(owner.to_owned()));
                }
                s.is_empty()
            }
            Expr::Ident(name) => match self.rules.get(name.as_str()) {
                Some(rule) => self.rule(rule, out),
                // SOI and EOI match no text; ASCII_ALPHA, ANY, … are characters.
                None if matches!(name.as_str(), "SOI" | "EOI") => true,
                None => {
                    out.push(Start::Token(owner.to_owned()));
                    false
                }
            },
            Expr::Seq(a, b) => self.expr(a, owner, out) && self.expr(b, owner, out),
            Expr::Choice(a, b) => {
                let first = self.expr(a, owner, out);
                self.expr(b, owner, out) || first
            }
            Expr::Opt(e) | Expr::Rep(e) | Expr::RepMax(e, _) => {
                self.expr(e, owner, out);
                true
            }
            Expr::RepOnce(e) | Expr::Push(e) => self.expr(e, owner, out),
            Expr::RepExact(e, n) | Expr::RepMin(e, n) | Expr::RepMinMax(e, n, _) => {
                self.expr(e, owner, out) || *n == 0
            }
            Expr::Range(..) => {
                out.push(Start::Token(owner.to_owned()));
                false
            }
            // Lookaheads read nothing; other forms are not used by the grammar.
            _ => true,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_keyword_of_the_grammar_has_a_row_in_the_language_reference() {
        let missing: Vec<String> = grammar_keywords()
            .into_iter()
            .filter(|k| !words().iter().any(|w| &w.word == k))
            .collect();
        assert!(
            missing.is_empty(),
            "add these keywords to the table under `## Keywords` in grammar/LANGUAGE.md: {missing:?}"
        );
    }

    #[test]
    fn rows_name_known_places_and_units() {
        let items: Vec<String> = starts("item")
            .iter()
            .filter_map(|s| match s {
                Start::Keyword(k) => Some(k.clone()),
                Start::Token(_) => None,
            })
            .collect();
        let slots = [
            "file",
            "deck column",
            "shape column",
            "along",
            "point",
            "method",
            "distribution",
            "code model",
            "tuning",
            "interaction",
            "model",
            "vary",
            "comparison",
        ];
        for w in words() {
            for p in &w.places {
                assert!(
                    items.contains(p) || slots.contains(&p.as_str()),
                    "`{}`: unknown place `{p}`",
                    w.word
                );
            }
            if let Some(u) = &w.unit {
                assert!(
                    crate::model::units::lookup(u).is_some(),
                    "`{}`: {u}",
                    w.word
                );
            }
        }
        let methods: Vec<&str> = in_place("method").map(|w| w.word.as_str()).collect();
        let known: Vec<&str> = crate::model::Method::ALL.map(|m| m.keyword()).to_vec();
        assert_eq!(methods, known);
        assert_eq!(
            lookup("frequency", "mode").unwrap().unit.as_deref(),
            Some("Hz")
        );
        assert!(
            lookup("factors", "method")
                .unwrap()
                .meaning
                .contains("|α_pos|")
        );
    }

    #[test]
    fn the_vscode_grammar_highlights_every_keyword_and_never_takes_one_for_a_unit() {
        let grammar: serde_json::Value = serde_json::from_str(include_str!(
            "../../editors/vscode/syntaxes/fbs.tmLanguage.json"
        ))
        .unwrap();
        let pattern = |name: &str| grammar["repository"][name]["match"].as_str().unwrap();
        let has = |pattern: &str, word: &str| {
            pattern
                .split(|c: char| !c.is_alphanumeric() && c != '_')
                .any(|w| w == word)
        };
        let keywords = [pattern("item"), pattern("keyword"), pattern("metric")].join("|");
        for k in grammar_keywords() {
            assert!(
                has(&keywords, &k),
                "`{k}` is not highlighted by editors/vscode/syntaxes/fbs.tmLanguage.json"
            );
            assert!(
                has(pattern("quantity"), &k),
                "`{k}` is missing from the look-ahead that keeps keywords from being read as units"
            );
        }
        for place in ["method", "distribution", "along"] {
            for w in in_place(place).filter(|w| w.word.chars().all(|c| c.is_lowercase())) {
                assert!(
                    has(pattern("value"), &w.word),
                    "`{}` is not highlighted",
                    w.word
                );
            }
        }
        // A code model names a guide (`setra`, `hivoss`: the rule sets' words) or a UK NA
        // load model (`crowd` reads as the item it also is).
        let models = [pattern("value"), pattern("rule-set"), pattern("item")].join("|");
        for w in in_place("code model") {
            assert!(has(&models, &w.word), "`{}` is not highlighted", w.word);
        }
    }

    #[test]
    fn start_sets_come_from_the_grammar() {
        let kw = |k: &str| Start::Keyword(k.into());
        let token = |t: &str| Start::Token(t.into());
        assert_eq!(
            starts("k_frequency"),
            [kw("frequency")],
            "a keyword rule starts with its word"
        );
        assert_eq!(starts("stat"), [kw("mean"), kw("sd"), kw("p95"), kw("max")]);
        assert_eq!(starts("metric"), [kw("peak"), kw("rms")]);
        assert_eq!(
            starts("point_ref"),
            [kw("point"), token("string"), token("ident")]
        );
        assert_eq!(starts("unit"), [token("unit")]);
        assert!(starts("file").contains(&kw("footbridge")));
        assert!(starts("file").contains(&kw("rules")));
    }
}
