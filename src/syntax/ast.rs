//! The syntax tree of a `.fbs` file: what was written, where, with no unit or name interpreted.
//!
//! Every node carries the byte [`Span`] of its text in the scenario. Leaves keep their text as
//! written (numbers keep their lexeme in the source, reachable through the span), so `fbs fmt`
//! can print a file without changing a single token.

use crate::source::Span;
use crate::vocab::{Metric, Op, Stat};

/// A whole file: its items in source order.
#[derive(Debug, Clone, PartialEq)]
pub struct File {
    pub items: Vec<Item>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Item {
    pub kind: ItemKind,
    pub span: Span,
}

#[derive(Debug, Clone, PartialEq)]
pub enum ItemKind {
    /// `footbridge "title"`.
    Footbridge(Name),
    Deck(Block<DeckStmt>),
    Mode {
        name: Name,
        body: Block<ModeStmt>,
    },
    Damper {
        name: Name,
        body: Block<DamperStmt>,
    },
    Pedestrian {
        name: Name,
        body: Block<PedestrianStmt>,
    },
    Crowd {
        name: Name,
        body: Block<CrowdStmt>,
    },
    /// `code NAME { … }`: a design guide's equivalent load case.
    Code {
        name: Name,
        body: Block<CodeStmt>,
    },
    Analysis(Block<AnalysisStmt>),
    Check(Box<Check>),
    Rules(Rules),
}

/// The statements between `{` and `}`, and where the braces are.
#[derive(Debug, Clone, PartialEq)]
pub struct Block<S> {
    pub open: Span,
    pub stmts: Vec<Stmt<S>>,
    pub close: Span,
}

/// One statement of a block and its span (keyword included).
#[derive(Debug, Clone, PartialEq)]
pub struct Stmt<S> {
    pub kind: S,
    pub span: Span,
}

/// An identifier (`S18`) or a string (`"EN 1990 comfort"`, `text` without quotes or escapes).
#[derive(Debug, Clone, PartialEq)]
pub struct Name {
    pub text: String,
    pub quoted: bool,
    pub span: Span,
}

/// A number as written; `value` is what Rust reads from its lexeme (may be infinite).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Number {
    pub value: f64,
    pub span: Span,
}

/// A number with an optional unit (`3.38 Hz`, or a bare `3.38`).
#[derive(Debug, Clone, PartialEq)]
pub struct Quantity {
    pub number: Number,
    pub unit: Option<Name>,
    pub span: Span,
}

/// A quantity, a list of quantities or a range.
#[derive(Debug, Clone, PartialEq)]
pub enum Values {
    List(Vec<Quantity>),
    Range(Range),
}

/// `START to END step STEP`, each with an optional unit.
#[derive(Debug, Clone, PartialEq)]
pub struct Range {
    pub start: Quantity,
    pub end: Quantity,
    pub step: Quantity,
    pub span: Span,
}

/// A table, inline or imported from a CSV file.
#[derive(Debug, Clone, PartialEq)]
pub enum Table {
    Inline(InlineTable),
    /// `from "file.csv"`: the path as written.
    Import(Name),
}

/// `(COLUMNS) { ROWS }`.
#[derive(Debug, Clone, PartialEq)]
pub struct InlineTable {
    /// The `( … )` header.
    pub header: Span,
    pub columns: Vec<Column>,
    pub open: Span,
    pub rows: Vec<Row>,
    pub close: Span,
}

/// A header column: a name and an optional unit (`inertia kg*m^2`, `phi_w`).
#[derive(Debug, Clone, PartialEq)]
pub struct Column {
    pub name: Name,
    pub unit: Option<Name>,
    pub span: Span,
}

/// A table row: a section name and bare-number cells.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    pub name: Name,
    pub cells: Vec<Number>,
    pub span: Span,
}

#[derive(Debug, Clone, PartialEq)]
pub enum DeckStmt {
    Sections(Table),
    /// `walkway width 2.5 m`.
    WalkwayWidth(Quantity),
}

#[derive(Debug, Clone, PartialEq)]
pub enum ModeStmt {
    Frequency(Quantity),
    Damping(Quantity),
    Shape(Table),
}

#[derive(Debug, Clone, PartialEq)]
pub enum DamperStmt {
    /// `at S22 [offset 2.19 m]`.
    At {
        section: Name,
        offset: Option<Quantity>,
    },
    Mass(Quantity),
    Frequency(Quantity),
    Damping(Quantity),
    Tuning(Tuning),
}

/// `tuning den-hartog [for V2] mass ratio 2 %`.
#[derive(Debug, Clone, PartialEq)]
pub struct Tuning {
    pub rule: Name,
    pub mode: Option<Name>,
    pub ratio: Quantity,
}

/// `interaction { model shahabpoor-2016  frequency 2.9 Hz  damping 28 % }`, and where its
/// braces are.
pub type Interaction = Block<InteractionStmt>;

#[derive(Debug, Clone, PartialEq)]
pub enum InteractionStmt {
    Model(Name),
    Frequency(Quantity),
    Damping(Quantity),
}

#[derive(Debug, Clone, PartialEq)]
pub enum PedestrianStmt {
    Mass(Quantity),
    Weight(Quantity),
    Speed(Quantity),
    Pacing(Quantity),
    Path(Path),
    StepWidth(Quantity),
    /// `from S1 to S40`.
    Route {
        from: Name,
        to: Name,
    },
    Interaction(Interaction),
}

#[derive(Debug, Clone, PartialEq)]
pub enum Path {
    /// `along C [inset 0.3 m]`.
    Along { line: Name, inset: Option<Quantity> },
    /// `offset 0.8 m`, a list, or a sweep range.
    Offset(Values),
}

#[derive(Debug, Clone, PartialEq)]
pub enum CrowdStmt {
    Density(Values),
    Runs(Number),
    Speed(Distribution),
    Mass(Distribution),
    Duration(Quantity),
    Warmup(Quantity),
    Seed(Number),
    /// `direction forward`.
    Forward,
    /// `direction both 50 %`.
    Both(Quantity),
    Interaction(Interaction),
}

#[derive(Debug, Clone, PartialEq)]
pub enum CodeStmt {
    /// `setra class II`, `hivoss traffic TC3`, `ukna walkers class C`: the model, an optional
    /// variant and an optional class, each as written (the checker says what is valid).
    Model {
        model: Name,
        variant: Option<Name>,
        class: Option<CodeClass>,
    },
    /// `added mass 70 kg/m^2`, or a keyword: `added mass class`, `added mass none`.
    AddedMass(AddedMass),
    /// `path along C`, as for a pedestrian.
    Path(Path),
}

/// `class II` or `traffic TC3`: the keyword and the value.
#[derive(Debug, Clone, PartialEq)]
pub struct CodeClass {
    /// `class` or `traffic`.
    pub key: Name,
    pub value: Name,
}

/// The value of `added mass`.
#[derive(Debug, Clone, PartialEq)]
pub enum AddedMass {
    Quantity(Quantity),
    Keyword(Name),
}

/// `normal(1.34 m/s, 0.26 m/s)`.
#[derive(Debug, Clone, PartialEq)]
pub struct Distribution {
    pub kind: Name,
    pub mean: Quantity,
    pub sd: Quantity,
    pub span: Span,
}

#[derive(Debug, Clone, PartialEq)]
pub enum AnalysisStmt {
    Method(Vec<Name>),
    Response {
        section: Name,
        points: Vec<PointRef>,
    },
    TimeStep(Quantity),
    Interaction(Interaction),
    Vary(Box<Vary>),
    /// `comparison on|off`, the word as written (the checker reads it).
    Comparison(Name),
}

/// `vary PARAMETER of TARGET VALUES`: one axis of a parameter study.
#[derive(Debug, Clone, PartialEq)]
pub struct Vary {
    /// `frequency`, `damping` or `mass`, as written.
    pub parameter: Name,
    /// The mode's name, or `deck` for the mass.
    pub target: Name,
    pub values: Values,
    /// Whether the list was written in brackets (`[0.5 %, 1 %]`).
    pub bracketed: bool,
}

/// A point of a `response` line: `A`, a named offset, or `point NAME 0.9 m`.
#[derive(Debug, Clone, PartialEq)]
pub enum PointRef {
    Named(Name),
    Explicit {
        name: Name,
        offset: Quantity,
        span: Span,
    },
}

impl PointRef {
    pub fn name(&self) -> &Name {
        match self {
            PointRef::Named(n) | PointRef::Explicit { name: n, .. } => n,
        }
    }

    pub fn span(&self) -> Span {
        match self {
            PointRef::Named(n) => n.span,
            PointRef::Explicit { span, .. } => *span,
        }
    }
}

/// A keyword with the span it was written at.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Keyword<K> {
    pub value: K,
    pub span: Span,
}

/// `check [NAME]: [STAT] METRIC at POINT [at SECTION] [for CASE, …] [by METHOD] OP LIMIT`.
#[derive(Debug, Clone, PartialEq)]
pub struct Check {
    pub name: Option<Name>,
    /// The text after the colon, for naming an unnamed check.
    pub body: Span,
    pub stat: Option<Keyword<Stat>>,
    pub metric: Keyword<Metric>,
    pub point: Name,
    pub section: Option<Name>,
    pub cases: Vec<Name>,
    pub method: Option<Name>,
    pub op: Keyword<Op>,
    pub limit: Quantity,
}

/// `rules SELECTION, … [ignore SELECTOR, …]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Rules {
    pub select: Vec<Selection>,
    pub ignore: Vec<Name>,
}

/// A selector with an optional options block: `setra { class II  comfort mean }`.
#[derive(Debug, Clone, PartialEq)]
pub struct Selection {
    pub selector: Name,
    pub options: Option<Block<RuleOption>>,
    pub span: Span,
}

/// `class II`.
#[derive(Debug, Clone, PartialEq)]
pub struct RuleOption {
    pub key: Name,
    pub value: Name,
}
