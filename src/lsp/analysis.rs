//! One run of the front end on one version of a document: the diagnostics `fbs check` gives
//! (for the scenario, the CSV files it imports and its `fbs.toml`), and what hover,
//! completion and navigation read — the syntax tree (recovered item by item while the file
//! does not parse), the checked scenario and the tokens.

use std::path::{Path, PathBuf};
use std::time::SystemTime;

use lsp_types::Uri;

use super::diagnostics::{self, Target};
use super::documents::Snapshot;
use super::index::Index;
use super::lines::Lines;
use super::tokens::{self, Kind, Token};
use super::uri;
use super::vocabulary::{self, Start};
use crate::diag::{Code, Diagnostic, Severity, Warned};
use crate::model::{self, Checked, Scenario};
use crate::source::{ImportError, MAX_FILE_SIZE, SourceId, Sources, Span};
use crate::syntax::ast::{self, ItemKind, Name};
use crate::{Failure, Loaded, budget, config, syntax};

/// What the server knows about one version of a document.
#[derive(Debug)]
pub struct Analysis {
    pub snapshot: Snapshot,
    pub lines: Lines,
    pub tokens: Vec<Token>,
    /// The span of each top-level item, found from the tokens (so also in a broken file).
    pub items: Vec<Span>,
    /// The syntax tree; while the file does not parse, that of the file without the items that
    /// do not (so the rest can still be hovered and navigated).
    pub file: Option<ast::File>,
    /// Whether the whole text parses (then `file` is its tree, and it can be formatted).
    pub parsed: bool,
    /// Where each name is declared and used.
    pub index: Index,
    /// The checked scenario, or, while it has errors, its deck and modes alone when those
    /// check (for hovering sections and modes); `complete` tells which.
    pub scenario: Option<Checked<Scenario>>,
    pub complete: bool,
    /// The scenario and the files it imported.
    pub sources: Sources,
    /// The diagnostics to publish, per file: this document first, then the files it reads.
    pub diagnostics: Vec<(Uri, Vec<lsp_types::Diagnostic>)>,
    /// The files this version read (or tried to), with their modification times when read:
    /// a change on disk means checking again.
    pub watched: Vec<(PathBuf, Option<SystemTime>)>,
}

impl Analysis {
    pub fn text(&self) -> &str {
        &self.snapshot.text
    }

    /// The item keyword (`mode`, `check`, …) of the top-level item holding `offset`.
    pub fn item_at(&self, offset: usize) -> Option<(Span, &str)> {
        let i = self
            .items
            .partition_point(|s| (s.start as usize) <= offset)
            .checked_sub(1)?;
        let span = self.items[i];
        let keyword = self.tokens.iter().find(|t| t.span.start == span.start)?;
        Some((span, keyword.text(self.text())))
    }
}

/// Runs the front end on a snapshot.
pub fn analyse(snapshot: Snapshot) -> Analysis {
    let text = &*snapshot.text;
    let lines = Lines::new(text);
    let tokens = tokens::tokens(text);
    let items = items(text, &tokens);
    let name = snapshot.path.as_ref().map_or_else(
        || snapshot.uri.as_str().to_owned(),
        |p| p.display().to_string(),
    );
    let mut analysis = Analysis {
        lines,
        tokens,
        items,
        file: None,
        parsed: false,
        index: Index::default(),
        scenario: None,
        complete: false,
        sources: Sources::in_memory(name.clone(), String::new()),
        diagnostics: Vec::new(),
        watched: Vec::new(),
        snapshot: snapshot.clone(),
    };
    if text.len() as u64 > MAX_FILE_SIZE {
        let too_large = ImportError::TooLarge(text.len() as u64).problem(&name, false);
        analysis.sources = Sources::in_memory(name, text);
        let d = too_large.at(SourceId::SCENARIO, Span::at(0));
        analysis.diagnostics = vec![(
            snapshot.uri.clone(),
            vec![diagnostics::convert(&d, &analysis.target())],
        )];
        return analysis;
    }
    let sources = snapshot
        .path
        .as_deref()
        .and_then(|p| Sources::on_disk(p, text.to_owned()).ok())
        .unwrap_or_else(|| Sources::in_memory(name, text));
    let mut errors = match crate::check(sources) {
        Ok(checked) => {
            let over_budget = over_budget(&checked, snapshot.path.as_deref());
            let Warned {
                output:
                    Loaded {
                        sources,
                        file,
                        scenario,
                    },
                warnings,
            } = checked;
            analysis.file = Some(file);
            analysis.parsed = true;
            analysis.scenario = Some(scenario);
            analysis.complete = true;
            analysis.sources = sources;
            // Notes on applied defaults are for `fbs check`'s summary, not squiggles.
            warnings
                .into_iter()
                .filter(|w| w.severity == Severity::Warning)
                .chain(over_budget)
                .collect()
        }
        Err(Failure {
            sources,
            diagnostics,
        }) => {
            analysis.sources = sources;
            match syntax::parse(text) {
                Ok(file) => {
                    analysis.file = Some(file);
                    analysis.parsed = true;
                }
                Err(_) => analysis.file = recover(text, &analysis.items),
            }
            analysis.scenario = analysis
                .file
                .as_ref()
                .and_then(|f| deck_and_modes(f, &analysis.sources));
            diagnostics
        }
    };
    errors.sort_by_key(|d| (d.source, d.span.start));
    if let Some(file) = &analysis.file {
        analysis.index = Index::new(file, analysis.folder());
    }
    analysis.watched = watched(&analysis);
    analysis.diagnostics = publish(&analysis, &errors);
    analysis
}

/// The E180 error `fbs run` would give before running (its estimate, not a run), on this
/// machine's threads with the formats of the scenario's `fbs.toml`; none when that file lifts
/// the budget.
fn over_budget(checked: &Warned<Loaded>, path: Option<&Path>) -> Option<Diagnostic> {
    let config = path
        .and_then(|p| config::for_scenario(p).ok())
        .unwrap_or_default();
    if config.allow_large {
        return None;
    }
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    budget::over_budget(
        checked,
        budget::Run::for_report(threads, config.draws_html()),
    )
}

impl Analysis {
    fn target(&self) -> Target<'_> {
        Target {
            uri: &self.snapshot.uri,
            text: self.text(),
            lines: &self.lines,
        }
    }

    /// The scenario's folder on disk, for imports.
    pub fn folder(&self) -> Option<&Path> {
        self.snapshot.path.as_deref()?.parent()
    }
}

/// The diagnostics of the scenario and of each file it reads, per URI; errors in another file
/// are also pointed to from the scenario (at the import that read it, or at the top for
/// `fbs.toml`), since that is the file being edited.
fn publish(analysis: &Analysis, errors: &[Diagnostic]) -> Vec<(Uri, Vec<lsp_types::Diagnostic>)> {
    let own = analysis.target();
    let mut scenario: Vec<lsp_types::Diagnostic> = Vec::new();
    let mut others = Vec::new();
    let mut by_source: Vec<(SourceId, Vec<Diagnostic>)> = Vec::new();
    for d in errors {
        match by_source.last_mut() {
            Some((id, list)) if *id == d.source => list.push(d.clone()),
            _ => by_source.push((d.source, vec![d.clone()])),
        }
    }
    for (id, list) in &by_source {
        if *id == SourceId::SCENARIO {
            scenario.extend(list.iter().map(|d| diagnostics::convert(d, &own)));
            continue;
        }
        let source = analysis.sources.get(*id);
        let Some(file_uri) = uri::from_path(Path::new(&source.name)) else {
            continue;
        };
        let lines = Lines::new(&source.text);
        let target = Target {
            uri: &file_uri,
            text: &source.text,
            lines: &lines,
        };
        let at = import_span(analysis, Path::new(&source.name)).unwrap_or_default();
        scenario.push(diagnostics::elsewhere(
            &relative(analysis, &source.name),
            list,
            &own,
            at,
            &target,
        ));
        let converted = list.iter().map(|d| diagnostics::convert(d, &target));
        others.push((file_uri.clone(), converted.collect()));
    }
    if let Some((path, text, list)) = configuration(analysis)
        && let Some(file_uri) = uri::from_path(&path)
    {
        let lines = Lines::new(&text);
        let target = Target {
            uri: &file_uri,
            text: &text,
            lines: &lines,
        };
        let shown = relative(analysis, &path.display().to_string());
        scenario.push(diagnostics::elsewhere(
            &shown,
            &list,
            &own,
            Span::at(0),
            &target,
        ));
        let converted = list.iter().map(|d| diagnostics::convert(d, &target));
        others.push((file_uri.clone(), converted.collect()));
    }
    let mut out = vec![(analysis.snapshot.uri.clone(), scenario)];
    out.extend(others);
    out
}

/// A path as the scenario would write it: relative to its folder when inside it.
fn relative(analysis: &Analysis, path: &str) -> String {
    analysis
        .folder()
        .and_then(|f| Path::new(path).strip_prefix(f).ok())
        .map_or_else(|| path.to_owned(), |p| p.display().to_string())
}

/// The errors of the `fbs.toml` that applies to the scenario: its path, text and diagnostics.
fn configuration(analysis: &Analysis) -> Option<(PathBuf, String, Vec<Diagnostic>)> {
    let found = config::find(&std::fs::canonicalize(analysis.folder()?).ok()?)?;
    let failure = config::load(&found, &found.display().to_string()).err()?;
    let text = failure.sources.scenario().text.clone();
    Some((found, text, failure.diagnostics))
}

/// The span of the `from "…"` string that imported `path`.
fn import_span(analysis: &Analysis, path: &Path) -> Option<Span> {
    let wanted = std::fs::canonicalize(path).ok()?;
    imports(analysis.file.as_ref()?)
        .into_iter()
        .find(|name| {
            analysis
                .folder()
                .and_then(|f| std::fs::canonicalize(f.join(&name.text)).ok())
                .is_some_and(|p| p == wanted)
        })
        .map(|name| name.span)
}

/// The `from "…"` paths of the file's tables.
pub fn imports(file: &ast::File) -> Vec<&Name> {
    let mut out = Vec::new();
    for item in &file.items {
        match &item.kind {
            ItemKind::Deck(body) => {
                for s in &body.stmts {
                    let ast::DeckStmt::Sections(ast::Table::Import(name)) = &s.kind else {
                        continue;
                    };
                    out.push(name);
                }
            }
            ItemKind::Mode { body, .. } => {
                for s in &body.stmts {
                    if let ast::ModeStmt::Shape(ast::Table::Import(name)) = &s.kind {
                        out.push(name);
                    }
                }
            }
            _ => {}
        }
    }
    out
}

/// Every file the analysis depends on: the imports as written (read or not: a missing file
/// that appears is news) and the `fbs.toml` in force.
fn watched(analysis: &Analysis) -> Vec<(PathBuf, Option<SystemTime>)> {
    let Some(folder) = analysis.folder() else {
        return Vec::new();
    };
    let mut paths: Vec<PathBuf> = analysis
        .file
        .as_ref()
        .map(|f| imports(f).iter().map(|n| folder.join(&n.text)).collect())
        .unwrap_or_default();
    if let Some(found) = std::fs::canonicalize(folder)
        .ok()
        .and_then(|f| config::find(&f))
    {
        paths.push(found);
    }
    paths
        .into_iter()
        .map(|p| {
            let modified = modified(&p);
            (p, modified)
        })
        .collect()
}

/// When a file was last modified, `None` if it cannot be read.
pub fn modified(path: &Path) -> Option<SystemTime> {
    std::fs::metadata(path).and_then(|m| m.modified()).ok()
}

/// The spans of the top-level items: from an item keyword at the top level (or at the start of
/// a line, which is where a new item starts when the one before it is not closed) to the next.
pub fn items(text: &str, tokens: &[Token]) -> Vec<Span> {
    let keywords: Vec<&str> = vocabulary::starts("item")
        .iter()
        .filter_map(|s| match s {
            Start::Keyword(k) => Some(k.as_str()),
            Start::Token(_) => None,
        })
        .collect();
    let mut starts = Vec::new();
    let mut depth = 0usize;
    for t in tokens {
        let start = t.span.start as usize;
        let line_start = start == 0 || text.as_bytes()[start - 1] == b'\n';
        if t.kind == Kind::Word && (depth == 0 || line_start) && keywords.contains(&t.text(text)) {
            depth = 0;
            starts.push(start);
        }
        match t.text(text) {
            "{" => depth += 1,
            "}" => depth = depth.saturating_sub(1),
            _ => {}
        }
    }
    let ends = starts.iter().skip(1).copied().chain([text.len()]);
    starts
        .iter()
        .zip(ends)
        .map(|(&s, e)| Span::new(s, e))
        .collect()
}

/// At most this many broken items are set aside to read the rest of a file.
const MAX_RECOVERIES: usize = 8;

/// The syntax tree of the file with each item that does not parse blanked out (spaces keep
/// every offset), or `None` if even that fails.
fn recover(text: &str, items: &[Span]) -> Option<ast::File> {
    let mut blanked = text.as_bytes().to_vec();
    for _ in 0..MAX_RECOVERIES {
        let current = std::str::from_utf8(&blanked).ok()?;
        let error = match syntax::parse(current) {
            Ok(file) => return Some(file),
            Err(errors) => errors.into_iter().next()?,
        };
        if !matches!(error.code, Code::Syntax | Code::UnterminatedString) {
            return None;
        }
        let at = error.span.start as usize;
        let broken = items
            .iter()
            .find(|s| (s.start as usize) <= at && at < s.end as usize)
            .copied()
            .unwrap_or_else(|| {
                let next = items.iter().find(|s| s.start as usize > at);
                Span::new(at, next.map_or(text.len(), |s| s.start as usize))
            });
        if broken.start == broken.end {
            return None;
        }
        for b in &mut blanked[broken.range()] {
            if *b != b'\n' {
                *b = b' ';
            }
        }
    }
    None
}

/// The deck and the modes of a file whose other items have errors, checked on their own (with
/// a stand-in title when the file has none), for hovering sections and modes.
fn deck_and_modes(file: &ast::File, sources: &Sources) -> Option<Checked<Scenario>> {
    let mut items: Vec<ast::Item> = file
        .items
        .iter()
        .filter(|i| {
            matches!(
                i.kind,
                ItemKind::Footbridge(_) | ItemKind::Deck(_) | ItemKind::Mode { .. }
            )
        })
        .cloned()
        .collect();
    if !items
        .iter()
        .any(|i| matches!(i.kind, ItemKind::Footbridge(_)))
    {
        items.push(ast::Item {
            kind: ItemKind::Footbridge(Name {
                text: String::new(),
                quoted: true,
                span: Span::default(),
            }),
            span: Span::default(),
        });
    }
    model::check(&ast::File { items }, &mut sources.clone())
        .ok()
        .map(|w| w.output)
}
