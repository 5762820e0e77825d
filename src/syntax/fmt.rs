//! `fbs fmt`: prints a syntax tree in the canonical layout — one statement per line, two-space
//! indents, table columns aligned on the decimal point — keeping every comment.
//!
//! Every token is printed exactly as written (numbers keep their lexeme, strings their
//! escapes), so formatting only ever changes whitespace and never the meaning. Comments stay
//! where they were: a comment on its own line stays on its own line before the next
//! statement, a comment after code on the same line stays at the end of that line.

use crate::diag::Diagnostic;
use crate::syntax::ast::*;
use crate::syntax::lex;

/// Parses and formats a scenario text; fails only on a syntax error.
pub fn format_source(source: &str) -> Result<String, Vec<Diagnostic>> {
    let file = crate::syntax::parse(source)?;
    Ok(format(source, &file))
}

/// The canonical text of a parsed file (`source` is the text it was parsed from).
pub fn format(source: &str, file: &File) -> String {
    let mut p = Printer {
        src: source,
        units: Vec::new(),
        tables: 0,
    };
    let mut previous_block = false;
    for (i, item) in file.items.iter().enumerate() {
        let block = is_block(&item.kind);
        let first = p.units.len();
        p.item(item);
        p.units[first].item_start = Some(i > 0 && (block || previous_block));
        previous_block = block;
    }
    let lines = merge_comments(source, p.units);
    render(&lines)
}

fn is_block(kind: &ItemKind) -> bool {
    !matches!(
        kind,
        ItemKind::Footbridge(_) | ItemKind::Check(_) | ItemKind::Rules(_)
    )
}

/// One printed line before comments are merged in, with the source range it stands for.
struct Unit {
    indent: usize,
    content: Content,
    start: usize,
    end: usize,
    /// `Some(forced)` on the first line of a top-level item: `forced` puts a blank line before
    /// it (items that are blocks are always separated by one).
    item_start: Option<bool>,
    /// A line right after a `{` line: never preceded by a blank line.
    after_open: bool,
    /// A `}` line: its leading comments are indented like the block's statements.
    closing: bool,
}

enum Content {
    Text(String),
    /// A table row, aligned with the other rows of table `table`.
    Row {
        table: usize,
        name: String,
        cells: Vec<String>,
    },
    Comment(String),
}

struct Printer<'a> {
    src: &'a str,
    units: Vec<Unit>,
    tables: usize,
}

impl Printer<'_> {
    fn s(&self, span: crate::source::Span) -> &str {
        &self.src[span.range()]
    }

    fn line(&mut self, indent: usize, text: String, start: usize, end: usize) {
        let after_open = self
            .units
            .last()
            .is_some_and(|u| matches!(&u.content, Content::Text(t) if t.ends_with('{')));
        self.units.push(Unit {
            indent,
            content: Content::Text(text),
            start,
            end,
            item_start: None,
            after_open,
            closing: false,
        });
    }

    fn close(&mut self, indent: usize, span: crate::source::Span) {
        self.line(indent, "}".into(), span.start as usize, span.end as usize);
        let u = self.units.last_mut().unwrap();
        u.closing = true;
        u.after_open = false;
    }

    fn item(&mut self, item: &Item) {
        let start = item.span.start as usize;
        match &item.kind {
            ItemKind::Footbridge(n) => {
                let t = format!("footbridge {}", self.s(n.span));
                self.line(0, t, start, item.span.end as usize);
            }
            ItemKind::Deck(body) => {
                self.line(0, "deck {".into(), start, body.open.end as usize);
                for stmt in &body.stmts {
                    match &stmt.kind {
                        DeckStmt::Sections(t) => self.table(1, "sections", t, stmt.span),
                        DeckStmt::WalkwayWidth(q) => {
                            self.stmt(format!("walkway width {}", self.q(q)), stmt.span)
                        }
                    }
                }
                self.close(0, body.close);
            }
            ItemKind::Mode { name, body } => {
                let t = format!("mode {} {{", self.s(name.span));
                self.line(0, t, start, body.open.end as usize);
                for stmt in &body.stmts {
                    match &stmt.kind {
                        ModeStmt::Frequency(q) => {
                            self.stmt(format!("frequency {}", self.q(q)), stmt.span)
                        }
                        ModeStmt::Damping(q) => {
                            self.stmt(format!("damping {}", self.q(q)), stmt.span)
                        }
                        ModeStmt::Shape(t) => self.table(1, "shape", t, stmt.span),
                    }
                }
                self.close(0, body.close);
            }
            ItemKind::Damper { name, body } => {
                let t = format!("damper {} {{", self.s(name.span));
                self.line(0, t, start, body.open.end as usize);
                for stmt in &body.stmts {
                    let text = match &stmt.kind {
                        DamperStmt::At { section, offset } => match offset {
                            Some(q) => format!("at {} offset {}", self.s(section.span), self.q(q)),
                            None => format!("at {}", self.s(section.span)),
                        },
                        DamperStmt::Mass(q) => format!("mass {}", self.q(q)),
                        DamperStmt::Frequency(q) => format!("frequency {}", self.q(q)),
                        DamperStmt::Damping(q) => format!("damping {}", self.q(q)),
                        DamperStmt::Tuning(t) => {
                            let mode = t
                                .mode
                                .as_ref()
                                .map_or(String::new(), |m| format!(" for {}", self.s(m.span)));
                            let rule = self.s(t.rule.span);
                            format!("tuning {rule}{mode} mass ratio {}", self.q(&t.ratio))
                        }
                    };
                    self.stmt(text, stmt.span);
                }
                self.close(0, body.close);
            }
            ItemKind::Pedestrian { name, body } => {
                let t = format!("pedestrian {} {{", self.s(name.span));
                self.line(0, t, start, body.open.end as usize);
                for stmt in &body.stmts {
                    let text = match &stmt.kind {
                        PedestrianStmt::Mass(q) => format!("mass {}", self.q(q)),
                        PedestrianStmt::Weight(q) => format!("weight {}", self.q(q)),
                        PedestrianStmt::Speed(q) => format!("speed {}", self.q(q)),
                        PedestrianStmt::Pacing(q) => format!("pacing {}", self.q(q)),
                        PedestrianStmt::StepWidth(q) => format!("step width {}", self.q(q)),
                        PedestrianStmt::Route { from, to } => {
                            format!("from {} to {}", self.s(from.span), self.s(to.span))
                        }
                        PedestrianStmt::Path(p) => self.path(p),
                        PedestrianStmt::Interaction(i) => self.interaction(i),
                    };
                    self.stmt(text, stmt.span);
                }
                self.close(0, body.close);
            }
            ItemKind::Crowd { name, body } => {
                let t = format!("crowd {} {{", self.s(name.span));
                self.line(0, t, start, body.open.end as usize);
                for stmt in &body.stmts {
                    let text = match &stmt.kind {
                        CrowdStmt::Density(v) => format!("density {}", self.values(v)),
                        CrowdStmt::Runs(n) => format!("runs {}", self.s(n.span)),
                        CrowdStmt::Speed(d) => format!("speed {}", self.distribution(d)),
                        CrowdStmt::Mass(d) => format!("mass {}", self.distribution(d)),
                        CrowdStmt::Duration(q) => format!("duration {}", self.q(q)),
                        CrowdStmt::Warmup(q) => format!("warmup {}", self.q(q)),
                        CrowdStmt::Seed(n) => format!("seed {}", self.s(n.span)),
                        CrowdStmt::Forward => "direction forward".into(),
                        CrowdStmt::Both(q) => format!("direction both {}", self.q(q)),
                        CrowdStmt::Interaction(i) => self.interaction(i),
                    };
                    self.stmt(text, stmt.span);
                }
                self.close(0, body.close);
            }
            ItemKind::Code { name, body } => {
                let t = format!("code {} {{", self.s(name.span));
                self.line(0, t, start, body.open.end as usize);
                for stmt in &body.stmts {
                    let text = match &stmt.kind {
                        CodeStmt::Model {
                            model,
                            variant,
                            class,
                        } => {
                            let mut t = self.s(model.span).to_owned();
                            if let Some(v) = variant {
                                t.push(' ');
                                t.push_str(self.s(v.span));
                            }
                            if let Some(c) = class {
                                t.push_str(&format!(
                                    " {} {}",
                                    self.s(c.key.span),
                                    self.s(c.value.span)
                                ));
                            }
                            t
                        }
                        CodeStmt::AddedMass(AddedMass::Quantity(q)) => {
                            format!("added mass {}", self.q(q))
                        }
                        CodeStmt::AddedMass(AddedMass::Keyword(k)) => {
                            format!("added mass {}", self.s(k.span))
                        }
                        CodeStmt::Path(p) => self.path(p),
                    };
                    self.stmt(text, stmt.span);
                }
                self.close(0, body.close);
            }
            ItemKind::Analysis(body) => {
                self.line(0, "analysis {".into(), start, body.open.end as usize);
                for stmt in &body.stmts {
                    let text = match &stmt.kind {
                        AnalysisStmt::Method(m) => format!("method {}", self.names(m)),
                        AnalysisStmt::TimeStep(q) => format!("time step {}", self.q(q)),
                        AnalysisStmt::Vary(v) => {
                            let values = self.values(&v.values);
                            let values = if v.bracketed {
                                format!("[{values}]")
                            } else {
                                values
                            };
                            format!(
                                "vary {} of {} {values}",
                                self.s(v.parameter.span),
                                self.s(v.target.span)
                            )
                        }
                        AnalysisStmt::Interaction(i) => self.interaction(i),
                        AnalysisStmt::Comparison(n) => format!("comparison {}", self.s(n.span)),
                        AnalysisStmt::Response { section, points } => {
                            let mut t = format!("response at {}", self.s(section.span));
                            if !points.is_empty() {
                                let list: Vec<String> = points
                                    .iter()
                                    .map(|p| match p {
                                        PointRef::Named(n) => self.s(n.span).to_owned(),
                                        PointRef::Explicit { name, offset, .. } => {
                                            format!(
                                                "point {} {}",
                                                self.s(name.span),
                                                self.q(offset)
                                            )
                                        }
                                    })
                                    .collect();
                                t.push_str(" points ");
                                t.push_str(&list.join(", "));
                            }
                            t
                        }
                    };
                    self.stmt(text, stmt.span);
                }
                self.close(0, body.close);
            }
            ItemKind::Check(c) => {
                let t = self.check(c);
                self.line(0, t, start, item.span.end as usize);
            }
            ItemKind::Rules(r) => {
                let mut parts = Vec::new();
                for sel in &r.select {
                    let mut t = self.s(sel.selector.span).to_owned();
                    if let Some(block) = &sel.options {
                        let opts: Vec<String> = block
                            .stmts
                            .iter()
                            .map(|o| {
                                format!("{} {}", self.s(o.kind.key.span), self.s(o.kind.value.span))
                            })
                            .collect();
                        if opts.is_empty() {
                            t.push_str(" {}");
                        } else {
                            t.push_str(&format!(" {{ {} }}", opts.join("  ")));
                        }
                    }
                    parts.push(t);
                }
                let mut t = format!("rules {}", parts.join(", "));
                if !r.ignore.is_empty() {
                    t.push_str(" ignore ");
                    t.push_str(&self.names(&r.ignore));
                }
                self.line(0, t, start, item.span.end as usize);
            }
        }
    }

    fn stmt(&mut self, text: String, span: crate::source::Span) {
        self.line(1, text, span.start as usize, span.end as usize);
    }

    fn check(&self, c: &Check) -> String {
        match &c.name {
            Some(n) => format!("check {}: {}", self.s(n.span), check_body(self.src, c)),
            None => format!("check: {}", check_body(self.src, c)),
        }
    }

    fn table(&mut self, indent: usize, keyword: &str, t: &Table, span: crate::source::Span) {
        let start = span.start as usize;
        match t {
            Table::Import(path) => {
                let text = format!("{keyword} from {}", self.s(path.span));
                self.line(indent, text, start, span.end as usize);
            }
            Table::Inline(t) => {
                let columns: Vec<String> = t
                    .columns
                    .iter()
                    .map(|c| match &c.unit {
                        Some(u) => format!("{} {}", self.s(c.name.span), self.s(u.span)),
                        None => self.s(c.name.span).to_owned(),
                    })
                    .collect();
                let header = format!("{keyword} ({}) {{", columns.join(", "));
                self.line(indent, header, start, t.open.end as usize);
                let table = self.tables;
                self.tables += 1;
                for row in &t.rows {
                    let content = Content::Row {
                        table,
                        name: self.s(row.name.span).to_owned(),
                        cells: row
                            .cells
                            .iter()
                            .map(|c| self.s(c.span).to_owned())
                            .collect(),
                    };
                    self.line(
                        indent + 1,
                        String::new(),
                        row.span.start as usize,
                        row.span.end as usize,
                    );
                    self.units.last_mut().unwrap().content = content;
                }
                self.close(indent, t.close);
            }
        }
    }

    /// `path along C inset 0.3 m`, `path offset …`.
    fn path(&self, p: &Path) -> String {
        match p {
            Path::Along {
                line,
                inset: Some(q),
            } => format!("path along {} inset {}", self.s(line.span), self.q(q)),
            Path::Along { line, inset: None } => format!("path along {}", self.s(line.span)),
            Path::Offset(v) => format!("path offset {}", self.values(v)),
        }
    }

    fn q(&self, q: &Quantity) -> String {
        match &q.unit {
            Some(u) => format!("{} {}", self.s(q.number.span), self.s(u.span)),
            None => self.s(q.number.span).to_owned(),
        }
    }

    fn values(&self, v: &Values) -> String {
        match v {
            Values::List(l) => l.iter().map(|q| self.q(q)).collect::<Vec<_>>().join(", "),
            Values::Range(r) => format!(
                "{} to {} step {}",
                self.q(&r.start),
                self.q(&r.end),
                self.q(&r.step)
            ),
        }
    }

    fn distribution(&self, d: &Distribution) -> String {
        format!(
            "{}({}, {})",
            self.s(d.kind.span),
            self.q(&d.mean),
            self.q(&d.sd)
        )
    }

    /// An `interaction { … }` block, on one line: it is a statement of its case.
    fn interaction(&self, block: &Interaction) -> String {
        let stmts: Vec<String> = (block.stmts.iter())
            .map(|stmt| match &stmt.kind {
                InteractionStmt::Model(m) => format!("model {}", self.s(m.span)),
                InteractionStmt::Frequency(q) => format!("frequency {}", self.q(q)),
                InteractionStmt::Damping(q) => format!("damping {}", self.q(q)),
            })
            .collect();
        if stmts.is_empty() {
            "interaction {}".into()
        } else {
            format!("interaction {{ {} }}", stmts.join("  "))
        }
    }

    fn names(&self, names: &[Name]) -> String {
        names
            .iter()
            .map(|n| self.s(n.span))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// A check's text after the colon, token by token with single spaces and without comments:
/// `mean peak accel at C for flow < 1.0 m/s^2`. It also names a check that has no name.
pub fn check_body(src: &str, c: &Check) -> String {
    let s = |span: crate::source::Span| &src[span.range()];
    let q = |q: &Quantity| match &q.unit {
        Some(u) => format!("{} {}", s(q.number.span), s(u.span)),
        None => s(q.number.span).to_owned(),
    };
    let mut t = String::new();
    if let Some(stat) = &c.stat {
        t.push_str(s(stat.span));
        t.push(' ');
    }
    t.push_str(c.metric.value.phrase());
    t.push_str(" at ");
    t.push_str(s(c.point.span));
    if let Some(section) = &c.section {
        t.push_str(" at ");
        t.push_str(s(section.span));
    }
    if !c.cases.is_empty() {
        let cases: Vec<&str> = c.cases.iter().map(|n| s(n.span)).collect();
        t.push_str(" for ");
        t.push_str(&cases.join(", "));
    }
    if let Some(m) = &c.method {
        t.push_str(" by ");
        t.push_str(s(m.span));
    }
    t.push(' ');
    t.push_str(s(c.op.span));
    t.push(' ');
    t.push_str(&q(&c.limit));
    t
}

/// A printed line with its comments.
struct Line {
    indent: usize,
    content: Content,
    trailing: Vec<String>,
    blank_before: bool,
}

/// Puts every comment on its own line before the next unit, or at the end of the line of the
/// code it follows, and decides where blank lines go.
fn merge_comments(src: &str, units: Vec<Unit>) -> Vec<Line> {
    let comments = lex::comments(src);
    let mut next = 0;
    let mut lines: Vec<Line> = Vec::with_capacity(units.len() + comments.len());
    // Source end of the last line emitted, and whether a unit (not a comment) was last.
    let mut last_end: Option<usize> = None;
    let blank_between = |from: Option<usize>, to: usize| {
        from.is_some_and(|f| src[f.min(to)..to].matches('\n').count() >= 2)
    };
    let text = |c: &lex::Comment| src[c.span.range()].trim_end().to_owned();
    for unit in units {
        let mut leading = Vec::new();
        while next < comments.len() && (comments[next].span.start as usize) < unit.start {
            let c = &comments[next];
            let start = c.span.start as usize;
            let same_line = last_end.is_some_and(|e| !src[e.min(start)..start].contains('\n'));
            if same_line
                && leading.is_empty()
                && let Some(l) = lines.last_mut()
            {
                l.trailing.push(text(c));
                next += 1;
                continue;
            }
            leading.push(Line {
                indent: unit.indent + unit.closing as usize,
                content: Content::Comment(text(c)),
                trailing: Vec::new(),
                blank_before: blank_between(last_end, start),
            });
            last_end = Some(c.span.end as usize);
            next += 1;
        }
        let mut line = Line {
            indent: unit.indent,
            blank_before: blank_between(last_end, unit.start),
            content: unit.content,
            trailing: Vec::new(),
        };
        while next < comments.len() && (comments[next].span.start as usize) < unit.end {
            line.trailing.push(text(&comments[next]));
            next += 1;
        }
        let first = leading.first_mut().unwrap_or(&mut line);
        if unit.after_open {
            first.blank_before = false;
        }
        if let Some(forced) = unit.item_start {
            first.blank_before |= forced;
        }
        if unit.closing && leading.is_empty() {
            line.blank_before = false;
        }
        lines.append(&mut leading);
        lines.push(line);
        last_end = Some(unit.end);
    }
    for c in &comments[next..] {
        let start = c.span.start as usize;
        let same_line = last_end.is_some_and(|e| !src[e.min(start)..start].contains('\n'));
        match lines.last_mut() {
            Some(l) if same_line => l.trailing.push(text(c)),
            _ => {
                lines.push(Line {
                    indent: 0,
                    content: Content::Comment(text(c)),
                    trailing: Vec::new(),
                    blank_before: blank_between(last_end, start),
                });
                last_end = Some(c.span.end as usize);
            }
        }
    }
    if let Some(l) = lines.first_mut() {
        l.blank_before = false;
    }
    lines
}

/// Widths of a table's columns: the name, then for each cell the parts before and after the
/// decimal point (or exponent).
#[derive(Default, Clone)]
struct Widths {
    name: usize,
    cells: Vec<(usize, usize)>,
}

fn split_decimal(cell: &str) -> (&str, &str) {
    let at = cell.find(['.', 'e', 'E']).unwrap_or(cell.len());
    cell.split_at(at)
}

fn render(lines: &[Line]) -> String {
    let tables = lines
        .iter()
        .filter_map(|l| match &l.content {
            Content::Row { table, .. } => Some(table + 1),
            _ => None,
        })
        .max()
        .unwrap_or(0);
    let mut widths = vec![Widths::default(); tables];
    for l in lines {
        if let Content::Row { table, name, cells } = &l.content {
            let w = &mut widths[*table];
            w.name = w.name.max(name.chars().count());
            if w.cells.len() < cells.len() {
                w.cells.resize(cells.len(), (0, 0));
            }
            for (k, c) in cells.iter().enumerate() {
                let (int, frac) = split_decimal(c);
                w.cells[k].0 = w.cells[k].0.max(int.len());
                w.cells[k].1 = w.cells[k].1.max(frac.len());
            }
        }
    }
    let mut out = String::new();
    for l in lines {
        if l.blank_before {
            out.push('\n');
        }
        let mut text = "  ".repeat(l.indent);
        match &l.content {
            Content::Text(t) | Content::Comment(t) => text.push_str(t),
            Content::Row { table, name, cells } => {
                let w = &widths[*table];
                text.push_str(name);
                if !cells.is_empty() {
                    text.push_str(&" ".repeat(w.name - name.chars().count() + 2));
                }
                let formatted: Vec<String> = cells
                    .iter()
                    .enumerate()
                    .map(|(k, c)| {
                        let (int, frac) = split_decimal(c);
                        // Padded by hand: `format!`'s width stops at 65,535 and a number may
                        // be written with more digits than that.
                        let (a, b) = w.cells[k];
                        let pad =
                            |n: usize, s: &str| " ".repeat(n.saturating_sub(s.chars().count()));
                        format!("{}{int}{frac}{}", pad(a, int), pad(b, frac))
                    })
                    .collect();
                text.push_str(&formatted.join("  "));
            }
        }
        let mut text = text.trim_end().to_owned();
        if !l.trailing.is_empty() {
            text.push_str("  ");
            text.push_str(&l.trailing.join(" "));
        }
        out.push_str(&text);
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_number_wider_than_a_format_width_is_aligned_without_panicking() {
        let huge = format!("1{}", "0".repeat(70_004));
        let src =
            format!("deck {{ sections (station m, mass kg) {{ S0 0 {huge}\nS1 1.5 10 }} }}\n");
        let out = format_source(&src).expect("it parses");
        assert!(out.contains(&huge));
        assert_eq!(format_source(&out).unwrap(), out, "idempotent");
    }

    #[test]
    fn comments_stay_where_they_were_and_rows_align() {
        let src = "# head\nfootbridge \"x\" # title\ndeck{sections(station m,mass kg)\n{ # rows\nS0 0 10.5\n# between\nS10 12.25 9\n}}\n# tail\n";
        let out = format_source(src).unwrap();
        assert_eq!(
            out,
            "# head\nfootbridge \"x\"  # title\n\ndeck {\n  sections (station m, mass kg) {  # rows\n    S0    0     10.5\n    # between\n    S10  12.25   9\n  }\n}\n# tail\n"
        );
        assert_eq!(format_source(&out).unwrap(), out, "idempotent");
    }

    #[test]
    fn code_cases_and_the_walkway_print_one_statement_per_line() {
        let src = "deck{sections(station m)\n{S0 0\nS1 1}walkway   width 2.5m}\ncode  sparse{setra class II added mass class}code r { ukna joggers class C path along C inset 0.3 m # edge\n}\ncode h{hivoss traffic tc3}code e{}";
        let out = format_source(src).unwrap();
        assert_eq!(
            out,
            "deck {\n  sections (station m) {\n    S0  0\n    S1  1\n  }\n  walkway width 2.5 m\n}\n\ncode sparse {\n  setra class II\n  added mass class\n}\n\ncode r {\n  ukna joggers class C\n  path along C inset 0.3 m  # edge\n}\n\ncode h {\n  hivoss traffic tc3\n}\n\ncode e {\n}\n"
        );
        assert_eq!(format_source(&out).unwrap(), out, "idempotent");
    }

    #[test]
    fn blank_lines_are_kept_once_and_blocks_are_separated() {
        let src = "check: peak accel at C < 1 m/s^2\n\n\n\ncheck b: peak accel at C < 2 m/s^2\ncheck c: peak accel at C < 3 m/s^2\nanalysis { time step 5 ms }";
        let out = format_source(src).unwrap();
        assert_eq!(
            out,
            "check: peak accel at C < 1 m/s^2\n\ncheck b: peak accel at C < 2 m/s^2\ncheck c: peak accel at C < 3 m/s^2\n\nanalysis {\n  time step 5 ms\n}\n"
        );
    }
}
