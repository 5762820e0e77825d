//! Diagnostics: every mistake in a scenario, with its stable code, the file and span it points
//! into, a label under the span and a hint, rendered with miette. An error stops the run; a
//! warning (input that is valid but implausible) and a note (a default fbs applied) travel
//! beside a successful result in a [`Warned`], as typst's `Warned<T>` does.
//!
//! Messages are lowercase without a trailing period and put user input in backticks; the
//! `help` always says what to write instead. Small helpers (unit lookup, range expansion)
//! return a [`Problem`] without a location and the caller attaches one with [`Problem::at`],
//! the way typst's `.at(span)` does. The codes are listed in `grammar/LANGUAGE.md`.

use std::fmt::{self, Write as _};

use miette::{GraphicalReportHandler, GraphicalTheme, LabeledSpan, MietteSpanContents, SourceCode};

use crate::source::{
    ImportError, MAX_FILE_SIZE, Source, SourceId, Sources, Span, floor_char_boundary,
};

/// The stable codes of errors (`E…`), warnings (`W…`) and notes (`N…`). A code never changes
/// meaning; `grammar/LANGUAGE.md` explains each.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Code {
    /// E100: the text does not follow the grammar.
    Syntax,
    /// E101: a string is not closed on its line.
    UnterminatedString,
    /// E102: a file cannot be read.
    Unreadable,
    /// E103: a file is not UTF-8 text.
    NotText,
    /// E104: a control character (an escape sequence, a NUL, a tab) in a string.
    ControlCharacter,
    /// E110: a unit `fbs` does not know.
    UnknownUnit,
    /// E111: a quantity of the wrong dimension for its place.
    WrongDimension,
    /// E112: a bare number where a unit is required.
    BareNumber,
    /// E113: a unit on a dimensionless value.
    UnexpectedUnit,
    /// E120: a name declared twice within its kind.
    DuplicateName,
    /// E121: a section that the deck does not declare.
    UnknownSection,
    /// E122: a load case that is not declared.
    UnknownCase,
    /// E123: a method that does not exist.
    UnknownMethod,
    /// E124: a response point that is not defined.
    UnknownPoint,
    /// E125: a rule set, code or prefix the registry does not know.
    UnknownRule,
    /// E126: a rule-set option or option value the registry does not know.
    UnknownOption,
    /// E127: a table column that does not belong in that table.
    UnknownColumn,
    /// E128: an unknown keyword value (deck line, distribution).
    UnknownKeyword,
    /// E129: a design-code load model, variant or class that the guide does not define.
    CodeModel,
    /// E130: a required item is missing from the file.
    MissingItem,
    /// E131: an item or statement that may appear once appears twice.
    Repeated,
    /// E132: a required statement or column is missing.
    MissingStatement,
    /// E133: two statements or columns that exclude each other.
    Conflict,
    /// E134: a statement or option that is not meaningful where it is written.
    NotAllowedHere,
    /// E140: a number that is not finite.
    NotFinite,
    /// E141: a value outside its allowed range.
    OutOfRange,
    /// E142: stations that do not increase strictly.
    StationOrder,
    /// E143: deck edges that do not satisfy A < 0 < C.
    EdgeOrder,
    /// E144: a range that is empty, backwards or too long.
    BadRange,
    /// E145: a count or seed that is not a whole number.
    NotInteger,
    /// E146: a table row whose cell count differs from the header.
    RowLength,
    /// E147: a mode shape without a row for some deck section.
    MissingRow,
    /// E148: a deck with fewer than two sections.
    TooFewSections,
    /// E149: a mode shape that is zero everywhere.
    ZeroShape,
    /// E150: a check whose method is not run.
    MethodNotRun,
    /// E151: a check on a point that no response section has.
    PointNotResponse,
    /// E152: a crowd statistic on a check that only matches walkers.
    StatWithoutCrowd,
    /// E153: a check that matches no load case.
    NoCase,
    /// E160: an import path that is absolute or leaves the scenario's folder.
    PathEscapes,
    /// E161: a CSV header that cannot be read.
    CsvHeader,
    /// E162: a CSV cell that is not a number.
    CsvCell,
    /// E170: a key that `fbs.toml` does not know.
    ConfigKey,
    /// E171: a value in `fbs.toml` of the wrong type, or not one of the accepted values.
    ConfigValue,
    /// W100: a deck shorter than 5 m or longer than 2 km (stations in the wrong unit?).
    DeckLength,
    /// W101: a mass per length of deck outside 50 kg/m … 50 t/m (kg under a `t` header?).
    MassPerLength,
    /// W102: a damping ratio outside 0.1 … 5 % (6 % for 0.6 %?).
    Damping,
    /// W103: a mode above 5 Hz whose f / 2π is a walking frequency (ω typed as f?).
    CircularFrequency,
    /// W104: a walking speed outside 0.5 … 3 m/s (km/h typed as m/s?).
    WalkingSpeed,
    /// W105: a step length outside 0.4 … 1.2 m from the speed and pacing given.
    StepLength,
    /// W106: a pacing frequency outside 1.2 … 2.8 Hz.
    Pacing,
    /// W107: a mode without torsion on a deck whose centre of mass is off the centreline.
    NoTorsion,
    /// W108: φ_θ at the edges 10³ times φ_w or more (the two columns in different scales?).
    ShapeScales,
    /// W109: a crowd denser than the crowd model's calibration (1.5 ped/m²).
    Uncalibrated,
    /// W110: a walking body's frequency, damping or mass outside its model's range of validity.
    BodyModel,
    /// W111: `comparison off` in a scenario with no damper of mass and no `interaction`:
    /// there is nothing to compare.
    NothingToCompare,
    /// E180: a scenario whose estimated work or memory exceeds the budget.
    OverBudget,
    /// E181: `fbs run --trace` names a density or run that the scenario's crowds do not have.
    NoTrace,
    /// N100: no `method`: every method runs.
    DefaultMethods,
    /// N101: no `response`: the section where the first mode's |φ_w| is largest, points A, G, C.
    DefaultResponse,
    /// N102: a `response` line without points: A, G, C.
    DefaultPoints,
    /// N103: no `time step`: the default 5 ms.
    DefaultTimeStep,
    /// N104: a crowd without `seed`: seed 0.
    DefaultSeed,
    /// N105: a `vary` line without the scenario's own value: the nominal value is added.
    NominalAdded,
}

impl Code {
    pub const ALL: [Code; 63] = [
        Code::Syntax,
        Code::UnterminatedString,
        Code::Unreadable,
        Code::NotText,
        Code::ControlCharacter,
        Code::UnknownUnit,
        Code::WrongDimension,
        Code::BareNumber,
        Code::UnexpectedUnit,
        Code::DuplicateName,
        Code::UnknownSection,
        Code::UnknownCase,
        Code::UnknownMethod,
        Code::UnknownPoint,
        Code::UnknownRule,
        Code::UnknownOption,
        Code::UnknownColumn,
        Code::UnknownKeyword,
        Code::CodeModel,
        Code::MissingItem,
        Code::Repeated,
        Code::MissingStatement,
        Code::Conflict,
        Code::NotAllowedHere,
        Code::NotFinite,
        Code::OutOfRange,
        Code::StationOrder,
        Code::EdgeOrder,
        Code::BadRange,
        Code::NotInteger,
        Code::RowLength,
        Code::MissingRow,
        Code::TooFewSections,
        Code::ZeroShape,
        Code::MethodNotRun,
        Code::PointNotResponse,
        Code::StatWithoutCrowd,
        Code::NoCase,
        Code::PathEscapes,
        Code::CsvHeader,
        Code::CsvCell,
        Code::ConfigKey,
        Code::ConfigValue,
        Code::DeckLength,
        Code::MassPerLength,
        Code::Damping,
        Code::CircularFrequency,
        Code::WalkingSpeed,
        Code::StepLength,
        Code::Pacing,
        Code::NoTorsion,
        Code::ShapeScales,
        Code::Uncalibrated,
        Code::BodyModel,
        Code::NothingToCompare,
        Code::OverBudget,
        Code::NoTrace,
        Code::DefaultMethods,
        Code::DefaultResponse,
        Code::DefaultPoints,
        Code::DefaultTimeStep,
        Code::DefaultSeed,
        Code::NominalAdded,
    ];

    /// The code as shown, e.g. `E111`.
    pub fn id(self) -> &'static str {
        match self {
            Code::Syntax => "E100",
            Code::UnterminatedString => "E101",
            Code::Unreadable => "E102",
            Code::NotText => "E103",
            Code::ControlCharacter => "E104",
            Code::UnknownUnit => "E110",
            Code::WrongDimension => "E111",
            Code::BareNumber => "E112",
            Code::UnexpectedUnit => "E113",
            Code::DuplicateName => "E120",
            Code::UnknownSection => "E121",
            Code::UnknownCase => "E122",
            Code::UnknownMethod => "E123",
            Code::UnknownPoint => "E124",
            Code::UnknownRule => "E125",
            Code::UnknownOption => "E126",
            Code::UnknownColumn => "E127",
            Code::UnknownKeyword => "E128",
            Code::CodeModel => "E129",
            Code::MissingItem => "E130",
            Code::Repeated => "E131",
            Code::MissingStatement => "E132",
            Code::Conflict => "E133",
            Code::NotAllowedHere => "E134",
            Code::NotFinite => "E140",
            Code::OutOfRange => "E141",
            Code::StationOrder => "E142",
            Code::EdgeOrder => "E143",
            Code::BadRange => "E144",
            Code::NotInteger => "E145",
            Code::RowLength => "E146",
            Code::MissingRow => "E147",
            Code::TooFewSections => "E148",
            Code::ZeroShape => "E149",
            Code::MethodNotRun => "E150",
            Code::PointNotResponse => "E151",
            Code::StatWithoutCrowd => "E152",
            Code::NoCase => "E153",
            Code::PathEscapes => "E160",
            Code::CsvHeader => "E161",
            Code::CsvCell => "E162",
            Code::ConfigKey => "E170",
            Code::ConfigValue => "E171",
            Code::DeckLength => "W100",
            Code::MassPerLength => "W101",
            Code::Damping => "W102",
            Code::CircularFrequency => "W103",
            Code::WalkingSpeed => "W104",
            Code::StepLength => "W105",
            Code::Pacing => "W106",
            Code::NoTorsion => "W107",
            Code::ShapeScales => "W108",
            Code::Uncalibrated => "W109",
            Code::BodyModel => "W110",
            Code::NothingToCompare => "W111",
            Code::OverBudget => "E180",
            Code::NoTrace => "E181",
            Code::DefaultMethods => "N100",
            Code::DefaultResponse => "N101",
            Code::DefaultPoints => "N102",
            Code::DefaultTimeStep => "N103",
            Code::DefaultSeed => "N104",
            Code::NominalAdded => "N105",
        }
    }

    /// How serious a diagnostic of this code is, as its letter says: `E` an error, `W` a
    /// warning, `N` a note.
    pub fn severity(self) -> Severity {
        match self.id().as_bytes()[0] {
            b'W' => Severity::Warning,
            b'N' => Severity::Note,
            _ => Severity::Error,
        }
    }
}

/// How serious a diagnostic is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Severity {
    /// The scenario is invalid: nothing runs.
    Error,
    /// Valid but implausible input (a unit slip?): the run goes on, and says so.
    Warning,
    /// What fbs did on the user's behalf, such as a default it applied.
    Note,
}

impl Severity {
    /// `error`, `warning` or `note`, as a rendered diagnostic begins.
    pub fn word(self) -> &'static str {
        match self {
            Severity::Error => "error",
            Severity::Warning => "warning",
            Severity::Note => "note",
        }
    }
}

/// An output alongside the warnings and notes produced while making it (typst's `Warned`).
/// It dereferences to the output, so `loaded.scenario` reads through it.
#[derive(Debug, Clone, PartialEq)]
pub struct Warned<T> {
    pub output: T,
    /// Warnings and notes, in source order; never an error.
    pub warnings: Vec<Diagnostic>,
}

impl<T> Warned<T> {
    pub fn new(output: T, warnings: Vec<Diagnostic>) -> Self {
        debug_assert!(warnings.iter().all(|w| w.severity != Severity::Error));
        Warned { output, warnings }
    }

    /// Maps the output, keeping the same warnings.
    pub fn map<U>(self, f: impl FnOnce(T) -> U) -> Warned<U> {
        Warned {
            output: f(self.output),
            warnings: self.warnings,
        }
    }

    /// The diagnostics of one severity.
    pub fn of(&self, severity: Severity) -> impl Iterator<Item = &Diagnostic> {
        self.warnings.iter().filter(move |d| d.severity == severity)
    }
}

impl<T> std::ops::Deref for Warned<T> {
    type Target = T;
    fn deref(&self) -> &T {
        &self.output
    }
}

/// What went wrong, before it is given a place: the code, the message, the text under the
/// span and the hint.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    pub code: Code,
    pub message: String,
    pub label: String,
    pub help: String,
}

impl Problem {
    pub fn new(
        code: Code,
        message: impl Into<String>,
        label: impl Into<String>,
        help: impl Into<String>,
    ) -> Self {
        Problem {
            code,
            message: message.into(),
            label: label.into(),
            help: help.into(),
        }
    }

    /// The problem where there is no text to point at (the command line): its headline and
    /// its hint, `error[E125]: …` and `  help: …`, each on a line.
    pub fn unplaced(&self) -> String {
        format!(
            "{}\n  help: {}\n",
            headline(self.code.severity(), self.code, &self.message),
            self.help
        )
    }

    /// Places the problem at a span of a source.
    pub fn at(self, source: SourceId, span: Span) -> Diagnostic {
        Diagnostic {
            severity: self.code.severity(),
            code: self.code,
            message: self.message,
            source,
            span,
            label: self.label,
            help: self.help,
            notes: Vec::new(),
        }
    }
}

/// How a file that cannot be read is reported.
impl ImportError {
    /// The problem worded for the user: `shown` is the path as written, `imported` whether the
    /// scenario names the file (a CSV import) or the user did (the scenario itself).
    pub fn problem(self, shown: &str, imported: bool) -> Problem {
        let check_path = if imported {
            "the path is relative to the scenario's folder; check its spelling"
        } else {
            "check the path; it is relative to the current folder"
        };
        match self {
            ImportError::Escapes => Problem::new(
                Code::PathEscapes,
                format!("`{shown}` is outside the scenario's folder"),
                "imports are relative to the scenario and stay inside its folder",
                "move the file next to the scenario (e.g. into a `data/` folder beside it) and write the path relative to the scenario",
            ),
            ImportError::NoFolder => Problem::new(
                Code::Unreadable,
                format!("cannot import `{shown}` from a scenario that is not a file"),
                "this scenario was not read from a file",
                "save the scenario to a file and check that file, or write the table inline",
            ),
            ImportError::Unreadable(reason) => Problem::new(
                Code::Unreadable,
                format!("cannot read `{shown}`: {reason}"),
                "this file",
                check_path,
            ),
            ImportError::NotText => Problem::new(
                Code::NotText,
                format!("`{shown}` is not a text file"),
                "this file is not UTF-8 text",
                if imported {
                    "import a CSV file saved as UTF-8 text"
                } else {
                    "a scenario is a UTF-8 text file, usually named `*.fbs`"
                },
            ),
            ImportError::TooLarge(bytes) => Problem::new(
                Code::Unreadable,
                format!("`{shown}` is too large ({bytes} bytes)"),
                "this file",
                format!(
                    "fbs reads files up to {} MiB; check that this is the right file",
                    MAX_FILE_SIZE >> 20
                ),
            ),
        }
    }
}

/// One error, warning or note of a scenario, located in one source.
#[derive(Debug, Clone, PartialEq)]
pub struct Diagnostic {
    /// Its code's severity when it is made.
    pub severity: Severity,
    pub code: Code,
    pub message: String,
    pub source: SourceId,
    pub span: Span,
    /// Shown under the span.
    pub label: String,
    /// What to write instead; never empty.
    pub help: String,
    /// Further labelled spans in the same source, e.g. where a duplicate was first declared.
    pub notes: Vec<(Span, String)>,
}

impl Diagnostic {
    /// Adds a labelled span in the same source.
    pub fn note(mut self, span: Span, label: impl Into<String>) -> Self {
        self.notes.push((span, label.into()));
        self
    }
}

/// How diagnostics are drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Style {
    /// Unicode box drawing without colour: snapshots, pipes and `NO_COLOR`.
    Plain,
    /// With ANSI colours, for a terminal.
    Colour,
}

/// At most this many diagnostics of one file are drawn; the rest are counted.
pub const MAX_SHOWN: usize = 100;

/// Renders every diagnostic of a file and the closing line: "2 errors; nothing was run" when
/// there are errors, "1 warning" when there are only warnings, none for notes alone.
pub fn render(diagnostics: &[Diagnostic], sources: &Sources, style: Style) -> String {
    let theme = match style {
        Style::Plain => GraphicalTheme::unicode_nocolor(),
        Style::Colour => GraphicalTheme::unicode(),
    };
    let handler = GraphicalReportHandler::new_themed(theme)
        .with_width(100)
        .with_links(false)
        .with_context_lines(1);
    let mut out = String::new();
    for (i, d) in diagnostics.iter().take(MAX_SHOWN).enumerate() {
        if i > 0 {
            out.push('\n');
        }
        let original = sources.get(d.source);
        let cleaned = visible_source(original);
        let shown = Shown {
            diagnostic: d,
            source: cleaned.as_ref().unwrap_or(original),
        };
        if handler.render_report(&mut out, &shown).is_err() {
            // Rendering into a String cannot fail; keep the message if it somehow does.
            let _ = writeln!(out, "{shown}");
        }
    }
    if diagnostics.len() > MAX_SHOWN {
        let _ = writeln!(out, "\n… and {} more", diagnostics.len() - MAX_SHOWN);
    }
    let count = |severity| {
        diagnostics
            .iter()
            .filter(|d| d.severity == severity)
            .count()
    };
    let (errors, warnings) = (count(Severity::Error), count(Severity::Warning));
    let plural = |n: usize, what: &str| format!("{n} {what}{}", if n == 1 { "" } else { "s" });
    let closing = match (errors, warnings) {
        (0, 0) => return out,
        (0, w) => plural(w, "warning"),
        (e, 0) => format!("{}; nothing was run", plural(e, "error")),
        (e, w) => format!(
            "{}, {}; nothing was run",
            plural(e, "error"),
            plural(w, "warning")
        ),
    };
    out.push('\n');
    let _ = writeln!(out, "{closing}");
    out
}

/// `source` with every control character but line breaks and tabs shown as `?` (one per byte,
/// so that spans still fit), or `None` if it has none: a diagnostic quotes its line, and an
/// escape sequence in a file must not reach the terminal.
fn visible_source(source: &Source) -> Option<Source> {
    let hidden = |c: char| c.is_control() && !matches!(c, '\n' | '\r' | '\t');
    if !source.text.chars().any(hidden) {
        return None;
    }
    let text = (source.text.chars())
        .map(|c| {
            if hidden(c) {
                "?".repeat(c.len_utf8())
            } else {
                c.to_string()
            }
        })
        .collect();
    Some(Source {
        name: visible(&source.name),
        text,
    })
}

/// `s` with its control characters written as `\u{…}` escapes.
pub fn visible(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_control() {
                c.escape_unicode().to_string()
            } else {
                c.to_string()
            }
        })
        .collect()
}

/// `error[E111]: …`, `warning[W101]: …` or `note: …`: a note's code is for tools, not readers.
fn headline(severity: Severity, code: Code, message: &str) -> String {
    match severity {
        Severity::Note => format!("note: {}", visible(message)),
        _ => format!("{}[{}]: {}", severity.word(), code.id(), visible(message)),
    }
}

/// A diagnostic paired with its source, as miette wants it.
struct Shown<'a> {
    diagnostic: &'a Diagnostic,
    source: &'a Source,
}

impl fmt::Debug for Shown<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Debug::fmt(self.diagnostic, f)
    }
}

/// The headline: `error[E111]: expected a frequency (Hz), found a length (m)`.
impl fmt::Display for Shown<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let d = self.diagnostic;
        f.write_str(&headline(d.severity, d.code, &d.message))
    }
}

impl std::error::Error for Shown<'_> {}

impl miette::Diagnostic for Shown<'_> {
    fn severity(&self) -> Option<miette::Severity> {
        Some(match self.diagnostic.severity {
            Severity::Error => miette::Severity::Error,
            Severity::Warning => miette::Severity::Warning,
            Severity::Note => miette::Severity::Advice,
        })
    }

    fn help<'a>(&'a self) -> Option<Box<dyn fmt::Display + 'a>> {
        Some(Box::new(&self.diagnostic.help))
    }

    // A file that could not be read has no text to show: its diagnostic is the message (which
    // names the file) and the hint.
    fn source_code(&self) -> Option<&dyn SourceCode> {
        (!self.unread()).then_some(self as &dyn SourceCode)
    }

    fn labels(&self) -> Option<Box<dyn Iterator<Item = LabeledSpan> + '_>> {
        if self.unread() {
            return None;
        }
        let d = self.diagnostic;
        let text = &self.source.text;
        let clip = |s: Span| {
            let start = floor_char_boundary(text, s.start as usize);
            let end = floor_char_boundary(text, s.end as usize).max(start);
            (start, end - start)
        };
        let primary = std::iter::once(LabeledSpan::new_primary_with_span(
            Some(d.label.clone()),
            clip(d.span),
        ));
        let notes = d
            .notes
            .iter()
            .map(move |(s, label)| LabeledSpan::new_with_span(Some(label.clone()), clip(*s)));
        Some(Box::new(primary.chain(notes)))
    }
}

impl Shown<'_> {
    fn unread(&self) -> bool {
        self.source.text.is_empty()
            && matches!(self.diagnostic.code, Code::Unreadable | Code::NotText)
    }
}

/// Lines longer than this are shown as a window around the span (minified or binary-like
/// input would otherwise print megabytes).
const LONG_LINE: usize = 400;

impl SourceCode for Shown<'_> {
    fn read_span<'a>(
        &'a self,
        span: &miette::SourceSpan,
        before: usize,
        after: usize,
    ) -> Result<Box<dyn miette::SpanContents<'a> + 'a>, miette::MietteError> {
        let text = self.source.text.as_str();
        let start = span.offset().min(text.len());
        let line_start = text[..start].rfind('\n').map_or(0, |i| i + 1);
        let line_end = text[start..].find('\n').map_or(text.len(), |i| start + i);
        let name = self.source.name.clone();
        if line_end - line_start <= LONG_LINE {
            let inner = text.read_span(span, before, after)?;
            return Ok(Box::new(MietteSpanContents::new_named(
                name,
                inner.data(),
                *inner.span(),
                inner.line(),
                inner.column(),
                inner.line_count(),
            )));
        }
        let from = floor_char_boundary(text, start.saturating_sub(60).max(line_start));
        let to = floor_char_boundary(text, (start + span.len() + 60).min(line_end));
        let line = text[..from].matches('\n').count();
        let column = text[line_start..from].chars().count();
        Ok(Box::new(MietteSpanContents::new_named(
            name,
            &text.as_bytes()[from..to],
            (from, to - from).into(),
            line,
            column,
            1,
        )))
    }
}

/// "did you mean `S21`?": the known name closest to `given`, if any is close enough. Closest
/// is fewest edits (ignoring case); among equals, the nearest number for numbered names
/// (`S23` suggests `S22`, not `S20`), then the first declared.
pub fn suggest<'a>(given: &str, known: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let lower = given.to_lowercase();
    let allowed = (lower.chars().count() / 3).max(1);
    known
        .into_iter()
        .enumerate()
        .filter_map(|(i, k)| {
            let other = k.to_lowercase();
            let edits = strsim::levenshtein(&lower, &other);
            let close = edits <= allowed || strsim::jaro_winkler(&lower, &other) >= 0.85;
            close.then(|| ((edits, number_gap(&lower, &other), i), k))
        })
        .min_by_key(|(key, _)| *key)
        .map(|(_, k)| k)
}

/// How far apart the numbers of two names with the same prefix are (`S23`, `S22` → 1).
fn number_gap(a: &str, b: &str) -> u64 {
    let split = |s: &str| {
        let at = s.trim_end_matches(|c: char| c.is_ascii_digit()).len();
        (s[..at].to_owned(), s[at..].parse::<u64>().ok())
    };
    match (split(a), split(b)) {
        ((pa, Some(na)), (pb, Some(nb))) if pa == pb => na.abs_diff(nb),
        _ => u64::MAX,
    }
}

/// A hint for an unknown name: "did you mean `X`? known: a, b, c" (long lists are shortened).
pub fn did_you_mean<'a>(
    given: &str,
    kind: &str,
    known: impl IntoIterator<Item = &'a str> + Clone,
) -> String {
    let list = name_list(known.clone());
    match suggest(given, known) {
        Some(k) => format!("did you mean `{k}`? {kind} are {list}"),
        None if list.is_empty() => format!("no {kind} are declared"),
        None => format!("{kind} are {list}"),
    }
}

/// `` `a`, `b`, `c` ``, or `` `a`, `b`, `c` … `x`, `y`, `z` (26 in all) `` for a long list.
pub fn name_list<'a>(names: impl IntoIterator<Item = &'a str>) -> String {
    let names: Vec<String> = names.into_iter().map(|n| format!("`{n}`")).collect();
    if names.len() <= 8 {
        return names.join(", ");
    }
    format!(
        "{} … {} ({} in all)",
        names[..3].join(", "),
        names[names.len() - 3..].join(", "),
        names.len()
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_are_unique_and_listed_in_the_language_reference() {
        let reference = include_str!("../grammar/LANGUAGE.md");
        for (i, c) in Code::ALL.iter().enumerate() {
            assert!(Code::ALL[..i].iter().all(|o| o.id() != c.id()), "{c:?}");
            assert!(
                reference.contains(&format!("| {} |", c.id())),
                "{} missing from LANGUAGE.md",
                c.id()
            );
        }
    }

    #[test]
    fn severities_follow_the_code_and_render_with_their_own_headline_and_count() {
        for c in Code::ALL {
            let expected = match &c.id()[..1] {
                "E" => Severity::Error,
                "W" => Severity::Warning,
                "N" => Severity::Note,
                other => panic!("{c:?} has the unknown prefix {other}"),
            };
            assert_eq!(c.severity(), expected, "{c:?}");
        }
        let sources = Sources::in_memory("s.fbs", "analysis {\n}\n");
        let note = Problem::new(
            Code::DefaultMethods,
            "no `method`: running bending, coupled and factors",
            "this analysis names no `method`",
            "write e.g. `method coupled` to run fewer",
        )
        .at(SourceId::SCENARIO, Span::new(0, 10));
        let text = render(std::slice::from_ref(&note), &sources, Style::Plain);
        assert!(text.contains("note: no `method`"), "{text}");
        assert!(
            !text.contains("N100") && !text.contains("nothing was run"),
            "{text}"
        );
        let warning = Diagnostic {
            severity: Severity::Warning,
            ..note.clone()
        };
        let text = render(&[warning.clone(), note], &sources, Style::Plain);
        assert!(text.contains("warning[N100]: no `method`"), "{text}");
        assert!(text.ends_with("\n1 warning\n"), "{text}");
        let error = Problem::new(Code::Syntax, "broken", "here", "mend it")
            .at(SourceId::SCENARIO, Span::new(0, 1));
        let text = render(&[error, warning], &sources, Style::Plain);
        assert!(
            text.ends_with("\n1 error, 1 warning; nothing was run\n"),
            "{text}"
        );
    }

    #[test]
    fn suggestions_pick_the_closest_known_name() {
        assert_eq!(
            suggest("S23", ["S20", "S21", "S22", "S24", "V1"]),
            Some("S22")
        );
        assert_eq!(suggest("S3", ["S0", "S1", "S2"]), Some("S2"));
        assert_eq!(suggest("torsion", ["bending", "coupled", "factors"]), None);
        assert_eq!(
            suggest("setrra", ["en1990", "setra", "hivoss"]),
            Some("setra")
        );
        assert_eq!(suggest("hz", ["Hz", "kg"]), Some("Hz"));
        assert_eq!(suggest("zzzz", ["S21"]), None);
        assert_eq!(
            name_list(["a", "b", "c", "d", "e", "f", "g", "h", "i"]),
            "`a`, `b`, `c` … `g`, `h`, `i` (9 in all)"
        );
    }
}
