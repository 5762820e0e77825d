//! Completion: the keywords the grammar accepts at the cursor (asked of the grammar itself with
//! [`crate::syntax::expected`] on the text before it), units of the dimension the slot takes,
//! the section, mode, case and point names of the scenario, rule sets, codes and options.

use lsp_types::{CompletionItem, CompletionItemKind, CompletionTextEdit, TextEdit};

use super::analysis::Analysis;
use super::context::Context;
use super::import_paths;
use super::index::Kind as Name;
use super::tokens::Token;
use super::vocabulary::{self, Start};
use crate::catalogue;
use crate::model::{SetraClass, TrafficClass, UknaClass, units};
use crate::syntax;

/// The completions at a byte offset of the document.
pub fn complete(analysis: &Analysis, offset: usize) -> Vec<CompletionItem> {
    let text = analysis.text();
    let offset = crate::source::floor_char_boundary(text, offset);
    // Strings are titles, names and paths: only an import's path is completed.
    let string = super::tokens::at(&analysis.tokens, offset).filter(|t| {
        let quoted = t.text(text);
        let closed = quoted.len() > 1 && quoted.ends_with('"');
        t.kind == super::tokens::Kind::Str
            && offset > t.span.start as usize
            && (offset < t.span.end as usize || !closed)
    });
    if let Some(string) = string {
        return import_path(analysis, string, offset);
    }
    let start = word_start(text, offset);
    let cx = Context::new(analysis, start);
    let item_start = analysis
        .item_at(start)
        .map_or(0, |(span, _)| span.start as usize);
    let prefix = &text[item_start..start];
    let (at, rules) = syntax::expected(prefix);
    let mut out = Completions {
        analysis,
        cx: &cx,
        items: Vec::new(),
        replace: (start, offset),
    };
    if at < prefix.trim_end().len() {
        // Broken before the cursor: the statements of the block it is in.
        if let Some(item) = cx.item {
            for w in vocabulary::in_place(item) {
                out.keyword(&w.word);
            }
        }
        return out.items;
    }
    let value_expected = rules.iter().any(|rule| {
        vocabulary::starts(rule)
            .iter()
            .any(|s| *s == Start::Token("option_value".into()))
    });
    if value_expected && out.after_option_key() {
        // `class ‸`, `traffic ‸`: only a class may follow, never a keyword.
        out.option_values();
        return out.items;
    }
    for rule in &rules {
        for s in vocabulary::starts(rule) {
            match s {
                Start::Keyword(k) => out.keyword(k),
                Start::Token(t) => out.token(t),
            }
        }
    }
    if cx.in_shape_rows() && out.at_row_start() {
        out.sections_not_in_table();
    }
    let mut seen = std::collections::HashSet::new();
    out.items.retain(|i| seen.insert(i.label.clone()));
    out.items
}

/// The folders and CSV files that may follow the path typed in an import's string.
fn import_path(analysis: &Analysis, string: Token, offset: usize) -> Vec<CompletionItem> {
    let Some(scenario) = &analysis.snapshot.path else {
        return Vec::new();
    };
    let text = analysis.text();
    let Some((name_at, entries)) =
        import_paths::complete(text, &analysis.tokens, string, offset, scenario)
    else {
        return Vec::new();
    };
    let cx = Context::new(analysis, name_at);
    let mut out = Completions {
        analysis,
        cx: &cx,
        items: Vec::new(),
        replace: (name_at, offset),
    };
    for e in entries {
        let kind = if e.folder {
            CompletionItemKind::FOLDER
        } else {
            CompletionItemKind::FILE
        };
        out.push(&e.label, kind, None);
    }
    out.items
}

/// Where the word being typed starts: letters, digits, `_` and `-` (rule codes), without a
/// number written before a unit (`3.38H`).
fn word_start(text: &str, offset: usize) -> usize {
    let before = &text[..offset];
    let run = before
        .char_indices()
        .rev()
        .take_while(|(_, c)| c.is_ascii_alphanumeric() || *c == '_' || *c == '-')
        .last()
        .map_or(offset, |(i, _)| i);
    let word = &text[run..offset];
    run + (word.len()
        - word
            .trim_start_matches(|c: char| c.is_ascii_digit() || c == '-' || c == '.')
            .len())
}

/// Where a unit being typed starts (`m/s^`), after its number.
fn unit_start(text: &str, offset: usize) -> usize {
    let before = &text[..offset];
    let run = before
        .char_indices()
        .rev()
        .take_while(|(_, c)| c.is_alphanumeric() || "/*^·²³%".contains(*c))
        .last()
        .map_or(offset, |(i, _)| i);
    let word = &text[run..offset];
    let unit = word.trim_start_matches(|c: char| c.is_ascii_digit() || c == '.');
    // `1/m` starts with its digit.
    let back = usize::from(unit.starts_with('/') && word.len() > unit.len());
    offset - unit.len() - back
}

struct Completions<'a> {
    analysis: &'a Analysis,
    cx: &'a Context<'a>,
    items: Vec<CompletionItem>,
    /// The byte range the chosen item replaces.
    replace: (usize, usize),
}

impl Completions<'_> {
    fn push(&mut self, label: &str, kind: CompletionItemKind, detail: Option<String>) {
        let text = self.analysis.text();
        let range = self.analysis.lines.range(
            text,
            crate::source::Span::new(self.replace.0, self.replace.1),
        );
        self.items.push(CompletionItem {
            label: label.to_owned(),
            kind: Some(kind),
            detail,
            // Keep this order (units of the slot before the keywords that may also follow).
            sort_text: Some(format!("{:04}", self.items.len())),
            text_edit: Some(CompletionTextEdit::Edit(TextEdit::new(
                range,
                label.to_owned(),
            ))),
            ..CompletionItem::default()
        });
    }

    fn keyword(&mut self, word: &str) {
        let detail = self.cx.place_of(word).map(|w| w.meaning.clone());
        self.push(word, CompletionItemKind::KEYWORD, detail);
    }

    fn words_of(&mut self, place: &str, kind: CompletionItemKind) {
        for w in vocabulary::in_place(place) {
            self.push(&w.word, kind, Some(w.meaning.clone()));
        }
    }

    fn names(&mut self, kind: Name, what: &str, item_kind: CompletionItemKind) {
        let names: Vec<String> = self
            .analysis
            .index
            .declared(kind)
            .into_iter()
            .map(str::to_owned)
            .collect();
        for n in names {
            self.push(&n, item_kind, Some(what.to_owned()));
        }
    }

    /// Values for a token the grammar expects here.
    fn token(&mut self, token: &str) {
        match token {
            "ident" => self.name_here(),
            "unit" => self.units(),
            "selector" => self.selectors(),
            "option_value" => self.option_values(),
            _ => {}
        }
    }

    /// A name: which kind depends on the words before it.
    fn name_here(&mut self) {
        if let Some(slot) = self.cx.header() {
            let written: Vec<&str> = self.cx.words().collect();
            for w in vocabulary::in_place(slot) {
                if !written.contains(&w.word.as_str()) {
                    self.push(&w.word, CompletionItemKind::FIELD, Some(w.meaning.clone()));
                }
            }
            return;
        }
        let Some(item) = self.cx.item else {
            return;
        };
        if item == "rules" {
            self.option_keys();
            return;
        }
        // The nearest word that belongs to this item: `at`, `points`, `for`, `along`, …
        let keyword = self
            .cx
            .before
            .iter()
            .rev()
            .filter(|t| t.kind == super::tokens::Kind::Word)
            .map(|t| t.text(self.cx.text))
            .find(|w| vocabulary::lookup(w, item).is_some());
        let ats = self.cx.words().filter(|w| *w == "at").count();
        match (item, keyword) {
            ("check", Some("at")) if ats == 1 => self.points(),
            ("check" | "analysis", Some("at")) | ("pedestrian", Some("from" | "to")) => {
                self.names(Name::Section, "section", CompletionItemKind::FIELD)
            }
            ("analysis", Some("points")) => self.points(),
            ("check", Some("for")) => {
                self.names(Name::Case, "load case", CompletionItemKind::EVENT)
            }
            ("check", Some("by")) | ("analysis", Some("method")) => {
                self.words_of("method", CompletionItemKind::ENUM_MEMBER)
            }
            ("analysis", Some("comparison")) => {
                self.words_of("comparison", CompletionItemKind::ENUM_MEMBER)
            }
            ("pedestrian" | "code", Some("along")) => {
                self.words_of("along", CompletionItemKind::ENUM_MEMBER)
            }
            ("code", None) => self.words_of("code model", CompletionItemKind::ENUM_MEMBER),
            ("crowd", Some("speed" | "mass")) => {
                self.words_of("distribution", CompletionItemKind::FUNCTION)
            }
            _ => {}
        }
    }

    fn points(&mut self) {
        self.words_of("point", CompletionItemKind::ENUM_MEMBER);
        self.names(
            Name::Point,
            "response point",
            CompletionItemKind::ENUM_MEMBER,
        );
    }

    /// The units of the slot's dimension (every unit when it is not known).
    fn units(&mut self) {
        let text = self.analysis.text();
        self.replace.0 = unit_start(text, self.replace.1);
        let dim = self.cx.unit().and_then(units::lookup).map(|u| u.dim);
        for u in units::UNITS {
            if dim.is_none_or(|d| d == u.dim) {
                let detail = format!(
                    "{} ({} × {})",
                    u.dim.noun(),
                    super::hover::sig(u.to_si),
                    u.dim.si()
                );
                self.push(u.symbol, CompletionItemKind::UNIT, Some(detail));
            }
        }
    }

    fn selectors(&mut self) {
        for s in catalogue::SETS {
            self.push(
                s.name,
                CompletionItemKind::MODULE,
                Some(s.document.to_owned()),
            );
        }
        for r in catalogue::RULES {
            self.push(
                r.code,
                CompletionItemKind::CONSTANT,
                Some(r.summary.to_owned()),
            );
        }
    }

    /// The rule set whose options block the cursor is in.
    fn option_set(&self) -> Option<&'static catalogue::SetInfo> {
        let before = self.cx.before;
        let open = before.iter().rposition(|t| t.text(self.cx.text) == "{")?;
        let set = before[..open].last()?.text(self.cx.text);
        catalogue::SETS
            .iter()
            .find(|s| s.name.eq_ignore_ascii_case(set))
    }

    fn option_keys(&mut self) {
        let Some(set) = self.option_set() else {
            return;
        };
        for o in set.options {
            let values = o.values.join(", ");
            self.push(o.key, CompletionItemKind::PROPERTY, Some(values));
        }
    }

    /// Whether the word before the cursor is an option's key, so that its value comes next:
    /// `class` or `traffic` in a code case, a key of the rule set in a `rules` block.
    fn after_option_key(&self) -> bool {
        let Some(key) = self.cx.previous_word() else {
            return false;
        };
        match self.cx.item {
            Some("code") => matches!(key, "class" | "traffic"),
            Some("rules") => self
                .option_set()
                .is_some_and(|set| set.options.iter().any(|o| o.key == key)),
            _ => false,
        }
    }

    fn option_values(&mut self) {
        if self.cx.item == Some("code") {
            self.code_classes();
            return;
        }
        let (Some(set), Some(key)) = (self.option_set(), self.cx.previous_word()) else {
            return;
        };
        if let Some(o) = set.options.iter().find(|o| o.key == key) {
            for v in o.values {
                self.push(
                    v,
                    CompletionItemKind::VALUE,
                    Some(format!("{} {key}", set.name)),
                );
            }
        }
    }

    /// The classes of the code model written before the cursor: Sétra `I`–`III`, HIVOSS
    /// `TC1`–`TC5`, UK NA `A`–`D`.
    fn code_classes(&mut self) {
        let words: Vec<&str> = self.cx.words().collect();
        let (guide, classes): (&str, Vec<&str>) = if words.contains(&"setra") {
            (
                "Sétra class",
                SetraClass::ALL.iter().map(|c| c.name()).collect(),
            )
        } else if words.contains(&"hivoss") {
            (
                "HIVOSS traffic class",
                TrafficClass::ALL.iter().map(|c| c.name()).collect(),
            )
        } else if words.contains(&"ukna") {
            (
                "UK NA class",
                UknaClass::ALL.iter().map(|c| c.name()).collect(),
            )
        } else {
            return;
        };
        for c in classes {
            self.push(c, CompletionItemKind::VALUE, Some(guide.to_owned()));
        }
    }

    /// Whether the cursor is where a shape row's section name goes: after the header's `{` or
    /// after a complete row.
    fn at_row_start(&self) -> bool {
        let before = self.cx.before;
        let text = self.cx.text;
        let Some(open) = before.iter().rposition(|t| t.text(text) == "{") else {
            return false;
        };
        let header = before[..open].iter().rposition(|t| t.text(text) == "(");
        let columns = header.map_or(0, |c| {
            1 + before[c..open]
                .iter()
                .filter(|t| t.text(text) == ",")
                .count()
        });
        columns > 0 && (before.len() - open - 1).is_multiple_of(columns + 1)
    }

    fn sections_not_in_table(&mut self) {
        let text = self.cx.text;
        let before = self.cx.before;
        let open = before
            .iter()
            .rposition(|t| t.text(text) == "{")
            .unwrap_or(0);
        let listed: Vec<&str> = before[open..].iter().map(|t| t.text(text)).collect();
        let all: Vec<String> = self
            .analysis
            .index
            .declared(Name::Section)
            .into_iter()
            .filter(|n| !listed.contains(n))
            .map(str::to_owned)
            .collect();
        for n in all {
            self.push(&n, CompletionItemKind::FIELD, Some("section".into()));
        }
    }
}
