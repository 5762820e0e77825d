//! Units, names and values: from the syntax tree to a [`Checked`] [`Scenario`] in SI units.
//!
//! [`check`] reads the whole file and collects every error before it gives up, so an engineer
//! sees all mistakes of a scenario at once; a valid scenario comes with the warnings and the
//! notes (the defaults applied) found on the way. Each part of the scenario has its own
//! module; they share one `Ctx` that holds the sources (for CSV imports) and the
//! diagnostics found so far.

pub mod scenario;

mod analysis;
mod attached;
mod checks;
mod code_cases;
mod deck;
mod loads;
mod modes;
mod plausibility;
mod rules;
mod table;
pub mod units;
mod variation;

pub use loads::{JAM_DENSITY, MAX_CROWD_DENSITY};
pub use scenario::*;
pub use variation::MAX_VARIANTS;

use crate::diag::{Code, Diagnostic, Problem, Severity, Warned};
use crate::source::{SourceId, Sources, Span};
use crate::syntax::ast::{self, ItemKind};

/// Standard gravity, m/s²: a pedestrian's `mass` becomes its weight with it.
pub const GRAVITY: f64 = 9.81;

/// The default integration time step, s.
pub const DEFAULT_TIME_STEP: f64 = 0.005;

/// The default crowd warm-up before the analysed window, s.
pub const DEFAULT_WARMUP: f64 = 20.0;

/// The default crowd seed. Results depend only on the seed, so a scenario without one is as
/// reproducible as one with it; the summary and reports print the seed in use.
pub const DEFAULT_SEED: u64 = 0;

/// Checks a parsed scenario against every rule of the language and converts it to SI units.
///
/// Imported CSV files are read through `sources` (relative to the scenario, inside its
/// folder) and stay there, so diagnostics can point into them. A valid scenario comes with
/// its warnings and notes; an invalid one gives all its errors together, with its warnings
/// among them (notes are left out: they describe a scenario that will not run).
pub fn check(
    file: &ast::File,
    sources: &mut Sources,
) -> Result<Warned<Checked<Scenario>>, Vec<Diagnostic>> {
    let mut cx = Ctx {
        sources,
        errors: Vec::new(),
        warnings: Vec::new(),
    };
    let scenario = scenario(&mut cx, file);
    // The scenario's diagnostics first, then each imported file's, each in reading order.
    let in_order = |mut d: Vec<Diagnostic>| {
        d.sort_by_key(|d| (d.source, d.span.start));
        d
    };
    match scenario {
        Some(s) if cx.errors.is_empty() => Ok(Warned::new(Checked::new(s), in_order(cx.warnings))),
        _ => {
            let warnings = cx
                .warnings
                .into_iter()
                .filter(|w| w.code.severity() != Severity::Note);
            Err(in_order(cx.errors.into_iter().chain(warnings).collect()))
        }
    }
}

/// What the checker has: the sources and the diagnostics collected so far.
pub(crate) struct Ctx<'a> {
    pub sources: &'a mut Sources,
    pub errors: Vec<Diagnostic>,
    /// Warnings and notes.
    pub warnings: Vec<Diagnostic>,
}

impl Ctx<'_> {
    /// Records a problem located in the scenario.
    pub fn error(&mut self, problem: Problem, span: Span) {
        self.errors.push(problem.at(SourceId::SCENARIO, span));
    }

    /// Records a note (an `N…` code) located in the scenario.
    pub fn note(&mut self, note: Problem, span: Span) {
        debug_assert_eq!(note.code.severity(), Severity::Note);
        self.warnings.push(note.at(SourceId::SCENARIO, span));
    }

    /// Records a warning (a `W…` code) located in the scenario.
    pub fn warn(&mut self, warning: Problem, span: Span) {
        self.warned(warning.at(SourceId::SCENARIO, span));
    }

    /// Records a warning already placed, in any source (an imported table's cell), perhaps
    /// with further labelled spans.
    pub fn warned(&mut self, warning: Diagnostic) {
        debug_assert_eq!(warning.code.severity(), Severity::Warning);
        self.warnings.push(warning);
    }

    /// The part of `span` on its first line: where a diagnostic about a whole block points,
    /// so that it does not echo the block.
    pub fn first_line(&self, span: Span) -> Span {
        let range = span.range();
        let text = &self.text()[range.clone()];
        match text.find('\n') {
            Some(i) => Span::new(range.start, range.start + text[..i].trim_end().len()),
            None => span,
        }
    }

    /// The scenario's text.
    pub fn text(&self) -> &str {
        &self.sources.scenario().text
    }

    /// The value of a result, or `None` with the problem recorded at `span`.
    pub fn ok<T>(&mut self, result: Result<T, Problem>, span: Span) -> Option<T> {
        result.map_err(|p| self.error(p, span)).ok()
    }

    /// A quantity in SI units that must also pass `valid`, or `None` with the problem
    /// (the unit's, or `invalid`'s) recorded at it.
    pub fn si_where(
        &mut self,
        q: &ast::Quantity,
        slot: units::Slot,
        valid: impl FnOnce(f64) -> bool,
        invalid: impl FnOnce() -> Problem,
    ) -> Option<f64> {
        let v = self.si(q, slot)?;
        if valid(v) {
            return Some(v);
        }
        self.error(invalid(), q.span);
        None
    }

    /// A quantity in SI units that must lie within its physical `bounds`, or `None` with the
    /// problem (the unit's, or [`Bounds::problem`]) recorded at it.
    pub fn si_within(
        &mut self,
        q: &ast::Quantity,
        slot: units::Slot,
        bounds: &Bounds,
    ) -> Option<f64> {
        let v = self.si(q, slot)?;
        match bounds.check(slot.keyword, v) {
            Ok(v) => Some(v),
            Err(p) => {
                self.error(p, q.span);
                None
            }
        }
    }

    /// A quantity in SI units for its slot, or `None` with the problem recorded.
    pub fn si(&mut self, q: &ast::Quantity, slot: units::Slot) -> Option<f64> {
        let result = units::si(q, slot, None, self.text());
        let span = match &result {
            Err(p) if p.code == Code::UnknownUnit => q.unit.as_ref().map_or(q.span, |u| u.span),
            Err(p) if p.code == Code::BareNumber || p.code == Code::NotFinite => q.number.span,
            _ => q.span,
        };
        self.ok(result, span)
    }
}

/// The physical range of a quantity (E141): where the load models, the structural models and
/// the numerics hold. The limits lie far outside what a footbridge plausibly has, so that a
/// value that is only implausible (a unit slip, an unusual design) is accepted; they keep every
/// accepted scenario finite and its work bounded. `grammar/LANGUAGE.md` lists them all.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Bounds {
    /// Smallest and largest value, SI.
    pub min: f64,
    pub max: f64,
    /// Whether `min` itself is allowed (`false`: the range is open at `min`).
    pub min_included: bool,
    /// The range as written in messages, e.g. `0.2 … 10 m/s`.
    pub shown: &'static str,
    /// Why these are the limits: the message's hint.
    pub why: &'static str,
}

impl Bounds {
    pub fn contains(&self, v: f64) -> bool {
        (v > self.min || self.min_included && v == self.min) && v <= self.max
    }

    /// `v` if it lies within the bounds, else the problem with `what` (the keyword or column
    /// it is written for): "must be positive" below a positive range, "outside …" otherwise.
    pub fn check(&self, what: &str, v: f64) -> Result<f64, Problem> {
        if self.contains(v) {
            return Ok(v);
        }
        Err(self.problem(what, v))
    }

    /// The problem with a value `v` of `what` outside the bounds.
    pub fn problem(&self, what: &str, v: f64) -> Problem {
        if v <= 0.0 && self.min >= 0.0 && !(self.min == 0.0 && self.min_included) {
            return Problem::new(
                Code::OutOfRange,
                format!("{what} must be positive"),
                "zero or negative",
                format!("give a {what} within {}: {}", self.shown, self.why),
            );
        }
        let side = if v > self.max { "above" } else { "below" };
        Problem::new(
            Code::OutOfRange,
            format!("{what} outside {}", self.shown),
            format!("{side} the range {}", self.shown),
            self.why,
        )
    }
}

/// A statement that may appear once in its block: remembers the first and reports repeats.
pub(crate) struct Once<'a, T> {
    keyword: &'static str,
    first: Option<(&'a T, Span)>,
}

impl<'a, T> Once<'a, T> {
    pub fn new(keyword: &'static str) -> Self {
        Once {
            keyword,
            first: None,
        }
    }

    pub fn set(&mut self, cx: &mut Ctx, value: &'a T, span: Span) {
        match self.first {
            Some((_, first)) => cx.errors.push(repeated(self.keyword, span, first)),
            None => self.first = Some((value, span)),
        }
    }

    pub fn get(&self) -> Option<&'a T> {
        self.first.map(|(v, _)| v)
    }

    /// The statement's value, or `None` after reporting it missing from `block` (the block
    /// `in_what`, e.g. "mode `V1`"), with `example` as the hint.
    pub fn required(
        &self,
        cx: &mut Ctx,
        in_what: &str,
        example: &str,
        block: Span,
    ) -> Option<&'a T> {
        if self.first.is_none() {
            let at = cx.first_line(block);
            cx.error(missing(self.keyword, in_what, example), at);
        }
        self.get()
    }

    pub fn span(&self) -> Option<Span> {
        self.first.map(|(_, s)| s)
    }
}

/// "`frequency` given twice", pointing at the repeat and the first.
pub(crate) fn repeated(keyword: &str, span: Span, first: Span) -> Diagnostic {
    Problem::new(
        Code::Repeated,
        format!("`{keyword}` given twice"),
        "given again here",
        format!("keep one `{keyword}`"),
    )
    .at(SourceId::SCENARIO, span)
    .note(first, "first given here")
}

/// "duplicate section `S3`", pointing at the repeat and the first.
pub(crate) fn duplicate(kind: &str, name: &ast::Name, first: Span, source: SourceId) -> Diagnostic {
    Problem::new(
        Code::DuplicateName,
        format!("duplicate {kind} `{}`", name.text),
        format!("a second {kind} named `{}`", name.text),
        format!("{kind} names are unique: rename or remove one of them"),
    )
    .at(source, name.span)
    .note(first, "first declared here")
}

/// "missing `speed`" at a block.
pub(crate) fn missing(what: &str, in_what: &str, example: &str) -> Problem {
    Problem::new(
        Code::MissingStatement,
        format!("missing `{what}` in {in_what}"),
        format!("this {in_what} has no `{what}`"),
        format!("add e.g. `{example}`"),
    )
}

fn scenario(cx: &mut Ctx, file: &ast::File) -> Option<Scenario> {
    let mut footbridge = Once::new("footbridge");
    let mut deck = Once::new("deck");
    let mut analysis = Once::new("analysis");
    let mut rules = Once::new("rules");
    let mut modes = Vec::new();
    let mut dampers = Vec::new();
    let mut cases = Vec::new();
    let mut checks = Vec::new();
    for item in &file.items {
        match &item.kind {
            ItemKind::Footbridge(name) => footbridge.set(cx, name, item.span),
            ItemKind::Deck(body) => deck.set(cx, body, item.span),
            ItemKind::Mode { name, body } => modes.push((name, body)),
            ItemKind::Damper { name, body } => dampers.push((name, body)),
            ItemKind::Pedestrian { .. } | ItemKind::Crowd { .. } | ItemKind::Code { .. } => {
                cases.push(item)
            }
            ItemKind::Analysis(body) => analysis.set(cx, body, item.span),
            ItemKind::Check(c) => checks.push((c.as_ref(), item.span)),
            ItemKind::Rules(r) => rules.set(cx, r, item.span),
        }
    }
    let end = Span::at(cx.text().trim_end().len());
    let title = match footbridge.get() {
        Some(name) => Some(name.text.clone()),
        None => {
            cx.error(
                missing_item("footbridge", "footbridge \"Footbridge over the river\""),
                end,
            );
            None
        }
    };
    let deck = match deck.get() {
        Some(body) => deck::check(cx, body),
        None => {
            cx.error(missing_item("deck", "deck { sections (…) { … } }"), end);
            None
        }
    };
    if modes.is_empty() {
        cx.error(
            missing_item("mode", "mode V1 { frequency … Hz  damping … %  shape … }"),
            end,
        );
    }
    let modes = modes::check(cx, &modes, deck.as_ref());
    let dampers = attached::dampers(cx, &dampers, deck.as_ref(), modes.as_deref());
    // An `interaction` in `analysis` is every case's that has none of its own.
    let mut interaction = Once::new("interaction");
    for stmt in analysis.get().map_or(&[][..], |b| &b.stmts) {
        if let ast::AnalysisStmt::Interaction(i) = &stmt.kind {
            interaction.set(cx, i, stmt.span);
        }
    }
    let interaction = match (interaction.get(), interaction.span()) {
        (Some(block), Some(at)) => attached::interaction(cx, block, at).map(Some),
        _ => Some(None),
    };
    let mut cases = loads::check(cx, &cases, deck.as_ref());
    if let (Some(cases), Some(Some(default))) = (&mut cases, interaction) {
        for case in cases {
            match case {
                LoadCase::Pedestrian(p) => p.interaction.get_or_insert(default),
                LoadCase::Crowd(c) => c.interaction.get_or_insert(default),
                LoadCase::Code(_) => continue,
            };
        }
    }
    // Notes about the analysis point at its head (`analysis {`), or the end without one.
    let analysis_at = match (analysis.get(), analysis.span()) {
        (Some(body), Some(item)) => item.to(body.open),
        _ => end,
    };
    let analysis = analysis::check(
        cx,
        analysis.get(),
        analysis_at,
        deck.as_ref(),
        modes.as_deref(),
    );
    let checks = checks::check(
        cx,
        &checks,
        cases.as_deref(),
        analysis.as_ref(),
        deck.as_ref(),
    );
    let rules = match rules.get() {
        Some(r) => rules::check(cx, r),
        None => Some(RuleSelection::default()),
    };
    let scenario = Scenario {
        title: title?,
        deck: deck?,
        modes: modes?,
        dampers: dampers?,
        cases: cases?,
        analysis: analysis?,
        checks: checks?,
        rules: rules?,
    };
    interaction.as_ref()?;
    plausibility::check(cx, file, &scenario);
    Some(scenario)
}

fn missing_item(keyword: &str, example: &str) -> Problem {
    Problem::new(
        Code::MissingItem,
        format!("missing `{keyword}`"),
        format!("the file ends without a `{keyword}` item"),
        format!("add `{example}`"),
    )
}
