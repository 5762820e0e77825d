//! The pest parser and one conversion function per grammar rule, from pairs to [`ast`] nodes.
//!
//! `unreachable!` marks only what the grammar rules out (a rule's children are fixed by
//! `grammar/fbs.pest`).

use pest::Parser as _;
use pest::iterators::Pair;

use super::ast::*;
use super::lex;
use crate::diag::{Code, Diagnostic, Problem};
use crate::source::{SourceId, Span};
use crate::vocab::{Metric, Op, Stat};

#[derive(pest_derive::Parser)]
#[grammar = "../grammar/fbs.pest"]
struct FbsParser;

type P<'i> = Pair<'i, Rule>;

/// Parses a scenario text into its syntax tree, or the syntax error that stops it.
pub fn parse(source: &str) -> Result<File, Vec<Diagnostic>> {
    let mut pairs =
        FbsParser::parse(Rule::file, source).map_err(|e| vec![syntax_error(source, e)])?;
    let root = pairs.next().expect("the file rule always matches once");
    let controls = control_characters(root.clone());
    if !controls.is_empty() {
        return Err(controls);
    }
    // Table rows are read by hand (see `rows` in the grammar), in source order; conversion
    // takes them in the same order.
    let mut tables = Vec::new();
    for p in root
        .clone()
        .into_inner()
        .flatten()
        .filter(|p| p.as_rule() == Rule::rows)
    {
        tables.push(lex::rows(p.as_str(), p.as_span().start()).map_err(|d| vec![d])?);
    }
    let mut tables = tables.into_iter();
    Ok(file(root, &mut tables))
}

/// What the grammar would read where `text` stops: the offset pest reached and the names (as in
/// `grammar/fbs.pest`) of the rules it tried there. Editors complete the text before the cursor
/// with this; an offset before the end of `text` means the text is broken earlier.
pub fn expected(text: &str) -> (usize, Vec<String>) {
    // A control character no rule accepts makes pest stop and say what it wanted at the end.
    let probe = format!("{text}\u{1}");
    match FbsParser::parse(Rule::file, &probe) {
        Ok(_) => (text.len(), Vec::new()),
        Err(e) => {
            let at = match e.location {
                pest::error::InputLocation::Pos(p) => p,
                pest::error::InputLocation::Span((s, _)) => s,
            };
            let rules = match e.variant {
                pest::error::ErrorVariant::ParsingError { positives, .. } => {
                    positives.iter().map(|r| format!("{r:?}")).collect()
                }
                pest::error::ErrorVariant::CustomError { .. } => Vec::new(),
            };
            (at.min(text.len()), rules)
        }
    }
}

/// The rows of each inline table, in source order.
type Rows<'a> = std::vec::IntoIter<Vec<Row>>;

fn span(p: &P) -> Span {
    Span::new(p.as_span().start(), p.as_span().end())
}

fn file(p: P, rows: &mut Rows) -> File {
    let items = p
        .into_inner()
        .filter(|p| p.as_rule() != Rule::EOI)
        .map(|p| item(p, rows))
        .collect();
    File { items }
}

fn item(p: P, rows: &mut Rows) -> Item {
    let s = span(&p);
    let rule = p.as_rule();
    let mut inner = p.into_inner();
    inner.next(); // the item's keyword
    let kind = match rule {
        Rule::footbridge => ItemKind::Footbridge(name(inner.next().unwrap())),
        Rule::deck => ItemKind::Deck(block(inner, |p| deck_stmt(p, rows))),
        Rule::mode => {
            let n = name(inner.next().unwrap());
            ItemKind::Mode {
                name: n,
                body: block(inner, |p| mode_stmt(p, rows)),
            }
        }
        Rule::damper => {
            let n = name(inner.next().unwrap());
            ItemKind::Damper {
                name: n,
                body: block(inner, damper_stmt),
            }
        }
        Rule::pedestrian => {
            let n = name(inner.next().unwrap());
            ItemKind::Pedestrian {
                name: n,
                body: block(inner, pedestrian_stmt),
            }
        }
        Rule::crowd => {
            let n = name(inner.next().unwrap());
            ItemKind::Crowd {
                name: n,
                body: block(inner, crowd_stmt),
            }
        }
        Rule::code => {
            let n = name(inner.next().unwrap());
            ItemKind::Code {
                name: n,
                body: block(inner, code_stmt),
            }
        }
        Rule::analysis => ItemKind::Analysis(block(inner, analysis_stmt)),
        Rule::check => ItemKind::Check(Box::new(check(s, inner))),
        Rule::rules => ItemKind::Rules(rules(inner)),
        r => unreachable!("not an item: {r:?}"),
    };
    Item { kind, span: s }
}

/// `open stmt* close`, each statement converted by `convert`.
fn block<'i, S>(
    mut inner: pest::iterators::Pairs<'i, Rule>,
    mut convert: impl FnMut(P<'i>) -> S,
) -> Block<S> {
    let open = span(&inner.next().unwrap());
    let mut stmts = Vec::new();
    let mut close = open;
    for p in inner {
        if p.as_rule() == Rule::close {
            close = span(&p);
        } else {
            let s = span(&p);
            stmts.push(Stmt {
                kind: convert(p),
                span: s,
            });
        }
    }
    Block { open, stmts, close }
}

/// The children of a statement after its keyword(s).
fn args(p: P) -> pest::iterators::Pairs<Rule> {
    let mut inner = p.into_inner();
    inner.next();
    inner
}

fn deck_stmt(p: P, rows: &mut Rows) -> DeckStmt {
    match p.as_rule() {
        Rule::sections => DeckStmt::Sections(table(args(p).next().unwrap(), rows)),
        Rule::walkway => {
            let mut inner = args(p);
            inner.next(); // `width`
            DeckStmt::WalkwayWidth(quantity(inner.next().unwrap()))
        }
        r => unreachable!("not a deck statement: {r:?}"),
    }
}

fn mode_stmt(p: P, rows: &mut Rows) -> ModeStmt {
    match p.as_rule() {
        Rule::frequency => ModeStmt::Frequency(quantity(args(p).next().unwrap())),
        Rule::damping => ModeStmt::Damping(quantity(args(p).next().unwrap())),
        Rule::shape => ModeStmt::Shape(table(args(p).next().unwrap(), rows)),
        r => unreachable!("not a mode statement: {r:?}"),
    }
}

fn damper_stmt(p: P) -> DamperStmt {
    match p.as_rule() {
        Rule::damper_at => {
            let mut inner = args(p);
            let section = name(inner.next().unwrap());
            inner.next(); // `offset`
            DamperStmt::At {
                section,
                offset: inner.next().map(quantity),
            }
        }
        Rule::mass => DamperStmt::Mass(quantity(args(p).next().unwrap())),
        Rule::frequency => DamperStmt::Frequency(quantity(args(p).next().unwrap())),
        Rule::damping => DamperStmt::Damping(quantity(args(p).next().unwrap())),
        Rule::tuning => {
            let mut inner = args(p);
            let rule = name(inner.next().unwrap());
            let mut mode = None;
            let mut ratio = None;
            for q in inner {
                match q.as_rule() {
                    Rule::string | Rule::ident => mode = Some(name(q)),
                    Rule::quantity => ratio = Some(quantity(q)),
                    _ => {} // `for`, `mass`, `ratio`
                }
            }
            DamperStmt::Tuning(Tuning {
                rule,
                mode,
                ratio: ratio.expect("the grammar requires a mass ratio"),
            })
        }
        r => unreachable!("not a damper statement: {r:?}"),
    }
}

/// `interaction { … }`.
fn interaction(p: P) -> Interaction {
    let mut inner = p.into_inner();
    inner.next(); // `interaction`
    block(inner, |s| match s.as_rule() {
        Rule::human_model => InteractionStmt::Model(name(args(s).next().unwrap())),
        Rule::frequency => InteractionStmt::Frequency(quantity(args(s).next().unwrap())),
        Rule::damping => InteractionStmt::Damping(quantity(args(s).next().unwrap())),
        r => unreachable!("not an interaction statement: {r:?}"),
    })
}

fn pedestrian_stmt(p: P) -> PedestrianStmt {
    match p.as_rule() {
        Rule::interaction => PedestrianStmt::Interaction(interaction(p)),
        Rule::mass => PedestrianStmt::Mass(quantity(args(p).next().unwrap())),
        Rule::weight => PedestrianStmt::Weight(quantity(args(p).next().unwrap())),
        Rule::speed => PedestrianStmt::Speed(quantity(args(p).next().unwrap())),
        Rule::pacing => PedestrianStmt::Pacing(quantity(args(p).next().unwrap())),
        Rule::path => PedestrianStmt::Path(path(args(p).next().unwrap())),
        Rule::step_width => {
            let mut inner = args(p);
            inner.next(); // `width`
            PedestrianStmt::StepWidth(quantity(inner.next().unwrap()))
        }
        Rule::route => {
            let mut inner = args(p);
            let from = name(inner.next().unwrap());
            inner.next(); // `to`
            PedestrianStmt::Route {
                from,
                to: name(inner.next().unwrap()),
            }
        }
        r => unreachable!("not a pedestrian statement: {r:?}"),
    }
}

fn path(p: P) -> Path {
    match p.as_rule() {
        Rule::along => {
            let mut inner = args(p);
            let line = name(inner.next().unwrap());
            let inset = inner.next().map(|i| quantity(args(i).next().unwrap()));
            Path::Along { line, inset }
        }
        Rule::offset => Path::Offset(values(args(p).next().unwrap())),
        r => unreachable!("not a path: {r:?}"),
    }
}

fn crowd_stmt(p: P) -> CrowdStmt {
    match p.as_rule() {
        Rule::interaction => CrowdStmt::Interaction(interaction(p)),
        Rule::density => CrowdStmt::Density(values(args(p).next().unwrap())),
        Rule::runs => CrowdStmt::Runs(number(args(p).next().unwrap())),
        Rule::crowd_speed => CrowdStmt::Speed(distribution(args(p).next().unwrap())),
        Rule::crowd_mass => CrowdStmt::Mass(distribution(args(p).next().unwrap())),
        Rule::duration => CrowdStmt::Duration(quantity(args(p).next().unwrap())),
        Rule::warmup => CrowdStmt::Warmup(quantity(args(p).next().unwrap())),
        Rule::seed => CrowdStmt::Seed(number(args(p).next().unwrap())),
        Rule::direction => {
            let d = args(p).next().unwrap();
            match d.as_rule() {
                Rule::k_forward => CrowdStmt::Forward,
                Rule::both => CrowdStmt::Both(quantity(args(d).next().unwrap())),
                r => unreachable!("not a direction: {r:?}"),
            }
        }
        r => unreachable!("not a crowd statement: {r:?}"),
    }
}

fn code_stmt(p: P) -> CodeStmt {
    match p.as_rule() {
        Rule::code_model => {
            let mut inner = p.into_inner();
            let model = name(inner.next().unwrap());
            let (mut variant, mut class) = (None, None);
            for part in inner {
                match part.as_rule() {
                    Rule::code_variant => variant = Some(name(part.into_inner().next().unwrap())),
                    Rule::code_class => {
                        let mut kv = part.into_inner();
                        class = Some(CodeClass {
                            key: name(kv.next().unwrap()),
                            value: name(kv.next().unwrap()),
                        });
                    }
                    r => unreachable!("not part of a code model: {r:?}"),
                }
            }
            CodeStmt::Model {
                model,
                variant,
                class,
            }
        }
        Rule::added_mass => {
            let mut inner = args(p);
            inner.next(); // `mass`
            let value = inner.next().unwrap();
            CodeStmt::AddedMass(match value.as_rule() {
                Rule::quantity => AddedMass::Quantity(quantity(value)),
                _ => AddedMass::Keyword(name(value)),
            })
        }
        Rule::path => CodeStmt::Path(path(args(p).next().unwrap())),
        r => unreachable!("not a code statement: {r:?}"),
    }
}

fn distribution(p: P) -> Distribution {
    let s = span(&p);
    let mut inner = p.into_inner();
    Distribution {
        kind: name(inner.next().unwrap()),
        mean: quantity(inner.next().unwrap()),
        sd: quantity(inner.next().unwrap()),
        span: s,
    }
}

fn analysis_stmt(p: P) -> AnalysisStmt {
    match p.as_rule() {
        Rule::interaction => AnalysisStmt::Interaction(interaction(p)),
        Rule::method => AnalysisStmt::Method(args(p).map(name).collect()),
        Rule::comparison => AnalysisStmt::Comparison(name(args(p).next().unwrap())),
        Rule::response => {
            let mut inner = args(p);
            inner.next(); // `at`
            let section = name(inner.next().unwrap());
            let points = inner
                .filter(|p| p.as_rule() == Rule::point_ref)
                .map(point_ref)
                .collect();
            AnalysisStmt::Response { section, points }
        }
        Rule::time_step => {
            let mut inner = args(p);
            inner.next(); // `step`
            AnalysisStmt::TimeStep(quantity(inner.next().unwrap()))
        }
        Rule::vary => {
            let mut inner = args(p);
            let parameter = name(inner.next().unwrap().into_inner().next().unwrap());
            inner.next(); // `of`
            let target = name(inner.next().unwrap());
            let v = inner.next().unwrap();
            let bracketed = v.as_rule() == Rule::bracketed;
            let values = if bracketed {
                let list = v.into_inner().next().unwrap();
                Values::List(list.into_inner().map(quantity).collect())
            } else {
                values(v)
            };
            AnalysisStmt::Vary(Box::new(Vary {
                parameter,
                target,
                values,
                bracketed,
            }))
        }
        r => unreachable!("not an analysis statement: {r:?}"),
    }
}

fn point_ref(p: P) -> PointRef {
    let s = span(&p);
    let mut inner = p.into_inner();
    let first = inner.next().unwrap();
    if first.as_rule() == Rule::k_point {
        PointRef::Explicit {
            name: name(inner.next().unwrap()),
            offset: quantity(inner.next().unwrap()),
            span: s,
        }
    } else {
        PointRef::Named(name(first))
    }
}

fn check(whole: Span, inner: pest::iterators::Pairs<Rule>) -> Check {
    let mut name_ = None;
    let mut stat_ = None;
    let mut metric_ = None;
    let mut point = None;
    let mut section = None;
    let mut cases = Vec::new();
    let mut method = None;
    let mut op_ = None;
    let mut limit = None;
    let mut body_start = whole.start as usize;
    for p in inner {
        match p.as_rule() {
            Rule::string | Rule::ident if metric_.is_none() => {
                name_ = Some(name(p));
            }
            Rule::stat => {
                body_start = p.as_span().start();
                stat_ = Some(stat(p));
            }
            Rule::metric => {
                if stat_.is_none() {
                    body_start = p.as_span().start();
                }
                metric_ = Some(metric(p));
            }
            Rule::k_at => {}
            Rule::string | Rule::ident => point = Some(name(p)),
            Rule::check_at => section = Some(name(args(p).next().unwrap())),
            Rule::check_for => cases = args(p).map(name).collect(),
            Rule::check_by => method = Some(name(args(p).next().unwrap())),
            Rule::op => op_ = Some(op(p)),
            Rule::quantity => limit = Some(quantity(p)),
            r => unreachable!("not part of a check: {r:?}"),
        }
    }
    Check {
        name: name_,
        body: Span::new(body_start, whole.end as usize),
        stat: stat_,
        metric: metric_.unwrap(),
        point: point.unwrap(),
        section,
        cases,
        method,
        op: op_.unwrap(),
        limit: limit.unwrap(),
    }
}

fn stat(p: P) -> Keyword<Stat> {
    let value = Stat::from_keyword(p.as_str())
        .unwrap_or_else(|| unreachable!("not a statistic: {}", p.as_str()));
    Keyword {
        value,
        span: span(&p),
    }
}

fn metric(p: P) -> Keyword<Metric> {
    let s = span(&p);
    let value = match p.into_inner().next().unwrap().as_rule() {
        Rule::peak_accel => Metric::PeakAccel,
        Rule::rms_accel => Metric::RmsAccel,
        Rule::peak_velocity => Metric::PeakVelocity,
        Rule::peak_displacement => Metric::PeakDisplacement,
        r => unreachable!("not a metric: {r:?}"),
    };
    Keyword { value, span: s }
}

fn op(p: P) -> Keyword<Op> {
    let value = Op::from_symbol(p.as_str())
        .unwrap_or_else(|| unreachable!("not an operator: {}", p.as_str()));
    Keyword {
        value,
        span: span(&p),
    }
}

fn rules(inner: pest::iterators::Pairs<Rule>) -> Rules {
    let mut select = Vec::new();
    let mut ignore = Vec::new();
    for p in inner {
        match p.as_rule() {
            Rule::selection => select.push(selection(p)),
            Rule::ignore => ignore = args(p).map(name).collect(),
            r => unreachable!("not part of rules: {r:?}"),
        }
    }
    Rules { select, ignore }
}

fn selection(p: P) -> Selection {
    let s = span(&p);
    let mut inner = p.into_inner();
    let selector = name(inner.next().unwrap());
    let options = inner.next().map(|o| block(o.into_inner(), rule_option));
    Selection {
        selector,
        options,
        span: s,
    }
}

fn rule_option(p: P) -> RuleOption {
    let mut inner = p.into_inner();
    RuleOption {
        key: name(inner.next().unwrap()),
        value: name(inner.next().unwrap()),
    }
}

fn table(p: P, rows: &mut Rows) -> Table {
    match p.as_rule() {
        Rule::import => Table::Import(name(args(p).next().unwrap())),
        Rule::inline => {
            let mut inner = p.into_inner();
            let header = inner.next().unwrap();
            let header_span = span(&header);
            let columns = header.into_inner().map(column).collect();
            let open = span(&inner.next().unwrap());
            inner.next(); // the rows, read by `lex::rows` before conversion
            let close = span(&inner.next().unwrap());
            Table::Inline(InlineTable {
                header: header_span,
                columns,
                open,
                rows: rows.next().expect("one row list per inline table"),
                close,
            })
        }
        r => unreachable!("not a table: {r:?}"),
    }
}

fn column(p: P) -> Column {
    let s = span(&p);
    let mut inner = p.into_inner();
    Column {
        name: name(inner.next().unwrap()),
        unit: inner.next().map(name),
        span: s,
    }
}

fn values(p: P) -> Values {
    match p.into_inner().next() {
        Some(r) if r.as_rule() == Rule::range => {
            let s = span(&r);
            let mut q = r.into_inner().filter(|p| p.as_rule() == Rule::quantity);
            Values::Range(Range {
                start: quantity(q.next().unwrap()),
                end: quantity(q.next().unwrap()),
                step: quantity(q.next().unwrap()),
                span: s,
            })
        }
        Some(l) => Values::List(l.into_inner().map(quantity).collect()),
        None => unreachable!("values always hold a range or a list"),
    }
}

fn quantity(p: P) -> Quantity {
    let s = span(&p);
    let mut inner = p.into_inner();
    Quantity {
        number: number(inner.next().unwrap()),
        unit: inner.next().map(name),
        span: s,
    }
}

fn number(p: P) -> Number {
    // Every lexeme of the `number` rule is valid for Rust's float parser; an overflow reads
    // as infinity, which the model stage rejects.
    Number {
        value: p.as_str().parse().unwrap_or(f64::NAN),
        span: span(&p),
    }
}

/// E104 at every string holding a control character (an escape sequence, a NUL, a tab): a
/// name is printed in terminals and reports, where `ESC[2J` would clear the screen.
fn control_characters(root: P) -> Vec<Diagnostic> {
    root.into_inner()
        .flatten()
        .filter(|p| p.as_rule() == Rule::string && p.as_str().chars().any(char::is_control))
        .map(|p| {
            let c = p.as_str().chars().find(|c| c.is_control()).unwrap_or_default();
            Problem::new(
                Code::ControlCharacter,
                format!("a string holds the control character U+{:04X}", c as u32),
                "a control character in this string",
                "names and titles are printed in terminals and reports: write them with visible characters only",
            )
            .at(SourceId::SCENARIO, span(&p))
        })
        .collect()
}

/// An identifier, string, unit, selector or option value.
fn name(p: P) -> Name {
    let text = p.as_str();
    let quoted = p.as_rule() == Rule::string;
    let text = if quoted {
        lex::unescape(&text[1..text.len() - 1])
    } else {
        text.to_owned()
    };
    Name {
        text,
        quoted,
        span: span(&p),
    }
}

/// Turns pest's error into a diagnostic with human rule names. An unterminated string is
/// reported as such, wherever pest stopped.
fn syntax_error(source: &str, error: pest::error::Error<Rule>) -> Diagnostic {
    if let Some(open) = lex::unterminated_string(source) {
        return lex::unterminated(open);
    }
    let at = match error.location {
        pest::error::InputLocation::Pos(p) => p,
        pest::error::InputLocation::Span((s, _)) => s,
    };
    let expected = match &error.variant {
        pest::error::ErrorVariant::ParsingError { positives, .. } => {
            let mut names: Vec<&str> = positives.iter().map(|r| rule_name(*r)).collect();
            names.sort_unstable();
            names.dedup();
            names
        }
        pest::error::ErrorVariant::CustomError { .. } => Vec::new(),
    };
    let found = lex::token_at(source, at);
    // At the end of the file, point just after the last token rather than past the last line.
    let at = if found.is_none() {
        source.trim_end().len()
    } else {
        at
    };
    let (message, label) = match found {
        Some(t) => (
            format!("unexpected `{t}`"),
            format!("expected {}", or_list(&expected)),
        ),
        None => (
            "unexpected end of file".to_owned(),
            format!("expected {}", or_list(&expected)),
        ),
    };
    let end = at + found.map_or(0, str::len);
    Problem::new(Code::Syntax, message, label, syntax_help(&expected, found))
        .at(SourceId::SCENARIO, Span::new(at, end))
}

fn or_list(names: &[&str]) -> String {
    match names {
        [] => "something else".to_owned(),
        [one] => (*one).to_owned(),
        [init @ .., last] => format!("{} or {last}", init.join(", ")),
    }
}

fn syntax_help(expected: &[&str], found: Option<&str>) -> String {
    let has = |n: &str| expected.contains(&n);
    const ITEMS: [&str; 9] = [
        "footbridge",
        "deck",
        "mode",
        "pedestrian",
        "crowd",
        "code",
        "analysis",
        "check",
        "rules",
    ];
    if found.is_none() && has("`}`") {
        "a block opened with `{` is not closed: add `}` at its end".into()
    } else if has("`}`") && found.is_some_and(|t| ITEMS.contains(&t)) {
        "the block before this item is not closed: add `}` at its end".into()
    } else if has("a unit") && found.is_some_and(|t| t.starts_with(|c: char| !c.is_alphanumeric()))
    {
        "write a quantity as a number and a unit, e.g. `3.38 Hz`".into()
    } else if has("an item") {
        "the file holds `footbridge`, `deck`, `mode`, `pedestrian`, `crowd`, `code`, `analysis`, `check` and `rules` items; see grammar/LANGUAGE.md".into()
    } else {
        "see grammar/LANGUAGE.md for what may be written here".into()
    }
}

/// The name of a grammar rule in "expected …" messages.
pub fn rule_name(rule: Rule) -> &'static str {
    match rule {
        Rule::EOI => "the end of the file",
        Rule::file => "a scenario",
        Rule::ident => "a name",
        Rule::string => "a quoted string",
        Rule::number => "a number",
        Rule::unit => "a unit",
        Rule::quantity => "a quantity",
        Rule::values | Rule::list => "a value or a list",
        Rule::range => "a range",
        Rule::k_footbridge | Rule::footbridge => "an item",
        Rule::k_deck | Rule::deck => "an item",
        Rule::k_mode | Rule::mode => "an item",
        Rule::k_pedestrian | Rule::pedestrian => "an item",
        Rule::k_damper | Rule::damper => "an item",
        Rule::damper_at => "`at`",
        Rule::k_tuning | Rule::tuning => "`tuning`",
        Rule::tuning_rule => "a tuning rule such as `den-hartog`",
        Rule::k_ratio => "`ratio`",
        Rule::k_interaction | Rule::interaction => "`interaction`",
        Rule::k_model | Rule::human_model => "`model`",
        Rule::model_name => "a walking-human model such as `shahabpoor-2016`",
        Rule::k_crowd | Rule::crowd => "an item",
        Rule::k_code | Rule::code => "an item",
        Rule::k_analysis | Rule::analysis => "an item",
        Rule::k_check | Rule::check => "an item",
        Rule::k_rules | Rule::rules => "an item",
        Rule::k_sections | Rule::sections => "`sections`",
        Rule::k_walkway | Rule::walkway => "`walkway`",
        Rule::code_model => "a load model such as `setra class II`",
        Rule::code_variant => "a load model variant such as `walkers`",
        Rule::code_class | Rule::k_class | Rule::k_traffic => "`class` or `traffic`",
        Rule::k_added | Rule::added_mass => "`added mass`",
        Rule::k_from => "`from`",
        Rule::import => "`from`",
        Rule::k_frequency | Rule::frequency => "`frequency`",
        Rule::k_damping | Rule::damping => "`damping`",
        Rule::k_shape | Rule::shape => "`shape`",
        Rule::k_mass | Rule::mass | Rule::crowd_mass => "`mass`",
        Rule::k_weight | Rule::weight => "`weight`",
        Rule::k_speed | Rule::speed | Rule::crowd_speed => "`speed`",
        Rule::k_pacing | Rule::pacing => "`pacing`",
        Rule::k_path | Rule::path => "`path`",
        Rule::k_along | Rule::along => "`along`",
        Rule::k_inset | Rule::inset => "`inset`",
        Rule::k_offset | Rule::offset => "`offset`",
        Rule::k_step | Rule::step_width => "`step`",
        Rule::k_width => "`width`",
        Rule::k_to => "`to`",
        Rule::route => "`from`",
        Rule::k_density | Rule::density => "`density`",
        Rule::k_runs | Rule::runs => "`runs`",
        Rule::k_duration | Rule::duration => "`duration`",
        Rule::k_warmup | Rule::warmup => "`warmup`",
        Rule::k_seed | Rule::seed => "`seed`",
        Rule::k_direction | Rule::direction => "`direction`",
        Rule::k_forward => "`forward`",
        Rule::k_both | Rule::both => "`both`",
        Rule::distribution => "a distribution such as `normal(1.34 m/s, 0.26 m/s)`",
        Rule::k_method | Rule::method => "`method`",
        Rule::k_response | Rule::response => "`response`",
        Rule::k_at | Rule::check_at => "`at`",
        Rule::k_points => "`points`",
        Rule::k_point | Rule::point_ref => "a point",
        Rule::k_time | Rule::time_step => "`time step`",
        Rule::k_vary | Rule::vary => "`vary`",
        Rule::k_of => "`of`",
        Rule::k_comparison | Rule::comparison => "`comparison`",
        Rule::vary_param => "`frequency`, `damping` or `mass`",
        Rule::bracketed => "a list `[…, …]`",
        Rule::k_for | Rule::check_for => "`for`",
        Rule::k_by | Rule::check_by => "`by`",
        Rule::stat => "a statistic (`mean`, `sd`, `p95`, `max`)",
        Rule::metric | Rule::peak_accel | Rule::rms_accel | Rule::peak_velocity => "a metric",
        Rule::peak_displacement => "a metric",
        Rule::k_peak | Rule::k_rms => {
            "a metric (`peak accel`, `rms accel`, `peak velocity`, `peak displacement`)"
        }
        Rule::k_accel | Rule::k_velocity | Rule::k_displacement => {
            "`accel`, `velocity` or `displacement`"
        }
        Rule::op => "a comparison (`<`, `<=`, `>`, `>=`)",
        Rule::k_ignore | Rule::ignore => "`ignore`",
        Rule::selection | Rule::selector => "a rule set or code",
        Rule::options => "`{`",
        Rule::rule_option => "a rule option",
        Rule::option_value => "an option value",
        Rule::open => "`{`",
        Rule::close => "`}`",
        Rule::inline | Rule::header => "a table `(…) { … }`",
        Rule::column => "a column",
        Rule::rows => "a table row",
        Rule::WHITESPACE | Rule::COMMENT => "a space or comment",
        Rule::item => "an item",
        Rule::ident_char | Rule::name => "a name",
        Rule::unit_head | Rule::unit_term => "a unit",
        Rule::keyword => "a keyword",
        Rule::table => "a table `(…) { … }` or `from \"file.csv\"`",
    }
}
