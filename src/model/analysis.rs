//! The analysis wanted: methods, response sections with their points (Eq. 17's
//! eccentricities e), and the time step, with the documented defaults, each applied with a
//! note (N100–N103).

use crate::diag::{Code, Problem, did_you_mean};
use crate::model::loads::section;
use crate::model::units::{Dim, Slot};
use crate::model::variation;
use crate::model::{
    Analysis, Ctx, DEFAULT_TIME_STEP, Deck, Method, Mode, Once, Point, Response, duplicate,
};
use crate::source::{SourceId, Span};
use crate::syntax::ast::{AnalysisStmt, Block, Name, PointRef};

/// Allowed integration time steps, s: below 0.1 ms a crossing needs millions of steps, above
/// 50 ms the footfall force (contact ≈ 0.7 s, five harmonics) is not resolved.
const TIME_STEP: (f64, f64) = (1e-4, 0.05);

/// The analysis of `body` (absent without an `analysis` item); `at` is where notes about
/// its defaults point.
pub fn check(
    cx: &mut Ctx,
    body: Option<&Block<AnalysisStmt>>,
    at: Span,
    deck: Option<&Deck>,
    modes: Option<&[Mode]>,
) -> Option<Analysis> {
    let mut method = Once::new("method");
    let mut time_step = Once::new("time step");
    let mut responses = Vec::new();
    let mut vary = Vec::new();
    let mut comparison = Once::new("comparison");
    for stmt in body.map_or(&[][..], |b| &b.stmts) {
        match &stmt.kind {
            AnalysisStmt::Method(m) => method.set(cx, m, stmt.span),
            AnalysisStmt::TimeStep(q) => time_step.set(cx, q, stmt.span),
            AnalysisStmt::Response { section, points } => {
                responses.push((section, points, stmt.span))
            }
            // Checked with the load cases it applies to (`model::scenario`).
            AnalysisStmt::Interaction(_) => {}
            AnalysisStmt::Vary(v) => vary.push((v.as_ref(), stmt.span)),
            AnalysisStmt::Comparison(word) => comparison.set(cx, word, stmt.span),
        }
    }
    let comparison = match comparison.get() {
        None => Some(true),
        Some(word) => switch(cx, word),
    };
    let methods = match method.get() {
        Some(names) => methods(cx, names),
        None => {
            cx.note(
                Problem::new(
                    Code::DefaultMethods,
                    "no `method`: running bending, coupled and factors",
                    "this analysis names no `method`",
                    "write e.g. `method coupled` to run fewer",
                ),
                at,
            );
            Some(Method::ALL.to_vec())
        }
    };
    let time_step = match time_step.get() {
        None => {
            cx.note(
                Problem::new(
                    Code::DefaultTimeStep,
                    format!(
                        "no `time step`: integrating at {} ms",
                        DEFAULT_TIME_STEP * 1000.0
                    ),
                    "this analysis gives no `time step`",
                    "the default resolves peaks within 0.2 %; write e.g. `time step 2.5 ms` to study convergence",
                ),
                at,
            );
            Some(DEFAULT_TIME_STEP)
        }
        Some(q) => cx.si_where(q, Slot::new("time step", Dim::Time), |dt| (TIME_STEP.0..=TIME_STEP.1).contains(&dt), || Problem::new(
                    Code::OutOfRange,
                    "the time step must be between 0.1 ms and 50 ms",
                    "outside 0.1 … 50 ms",
                    "the default `time step 5 ms` resolves peaks within 0.2 %; leave it out unless you study convergence",
                )),
    };
    let variation = variation::check(cx, &vary, deck, modes);
    let deck = deck?;
    let responses = if responses.is_empty() {
        let modes = modes?;
        let response = default_response(deck, modes);
        cx.note(
            Problem::new(
                Code::DefaultResponse,
                format!(
                    "no `response`: {} has the largest |φ_w| of mode {}; points A, G, C",
                    deck.sections[response[0].section].name, modes[0].name
                ),
                "this analysis names no `response` section",
                format!(
                    "write e.g. `response at {} points A, G, C` to choose the section and its points",
                    deck.sections[response[0].section].name
                ),
            ),
            at,
        );
        response
    } else {
        let mut out = Vec::new();
        let mut seen: Vec<(usize, Span)> = Vec::new();
        let mut ok = true;
        for (name, points, stmt) in responses {
            let Some(s) = section(cx, deck, name) else {
                ok = false;
                continue;
            };
            if let Some((_, first)) = seen.iter().find(|(i, _)| *i == s) {
                cx.errors.push(duplicate(
                    "response section",
                    name,
                    *first,
                    SourceId::SCENARIO,
                ));
                ok = false;
                continue;
            }
            seen.push((s, name.span));
            if points.is_empty() {
                cx.note(
                    Problem::new(
                        Code::DefaultPoints,
                        format!("`response at {}` names no points: A, G, C", name.text),
                        "no `points` here",
                        format!(
                            "write e.g. `response at {} points A, G, C, point bench 0.9 m` for others",
                            name.text
                        ),
                    ),
                    stmt,
                );
            }
            match response(cx, deck, s, points) {
                Some(points) => out.push(Response { section: s, points }),
                None => ok = false,
            }
        }
        if !ok {
            return None;
        }
        out
    };
    Some(Analysis {
        methods: methods?,
        responses,
        time_step: time_step?,
        variation: variation?,
        comparison: comparison?,
    })
}

/// The words `comparison` accepts: `on` (the default) runs the bare structure as well. `off`
/// comes first so that a slip as close to both (`of`) is offered the word one writes.
const COMPARISON: [(&str, bool); 2] = [("off", false), ("on", true)];

/// `comparison on` or `comparison off`; E128 with a suggestion for another word.
fn switch(cx: &mut Ctx, word: &Name) -> Option<bool> {
    let found = COMPARISON.iter().find(|(w, _)| *w == word.text);
    if found.is_none() {
        cx.error(
            Problem::new(
                Code::UnknownKeyword,
                format!("`comparison` is `on` or `off`, not `{}`", word.text),
                "not `on` or `off`",
                format!(
                    "{}; `comparison off` runs only the structure with its dampers and walkers' bodies, not also the bare one (the default `on`)",
                    did_you_mean(&word.text, "values", COMPARISON.map(|(w, _)| w))
                ),
            ),
            word.span,
        );
    }
    found.map(|(_, on)| *on)
}

fn methods(cx: &mut Ctx, names: &[Name]) -> Option<Vec<Method>> {
    let mut out: Vec<(Method, Span)> = Vec::new();
    let mut ok = true;
    for n in names {
        let Some(m) = Method::from_keyword(&n.text) else {
            cx.error(unknown_method(n), n.span);
            ok = false;
            continue;
        };
        if let Some((_, first)) = out.iter().find(|(x, _)| *x == m) {
            cx.errors
                .push(duplicate("method", n, *first, SourceId::SCENARIO));
            ok = false;
            continue;
        }
        out.push((m, n.span));
    }
    let mut methods: Vec<Method> = out.into_iter().map(|(m, _)| m).collect();
    methods.sort();
    ok.then_some(methods)
}

pub fn unknown_method(n: &Name) -> Problem {
    Problem::new(
        Code::UnknownMethod,
        format!("unknown method `{}`", n.text),
        "not an analysis method",
        did_you_mean(&n.text, "methods", Method::ALL.map(Method::keyword)),
    )
}

/// No `response` line: the section where the first mode's |φ_w| is largest (the first such
/// section on ties), points A, G, C.
fn default_response(deck: &Deck, modes: &[Mode]) -> Vec<Response> {
    let phi = &modes[0].phi_w;
    let mut best = 0;
    for (i, p) in phi.iter().enumerate() {
        if p.abs() > phi[best].abs() {
            best = i;
        }
    }
    vec![Response {
        section: best,
        points: edge_points(deck, best),
    }]
}

fn edge_points(deck: &Deck, section: usize) -> Vec<Point> {
    let s = &deck.sections[section];
    vec![
        Point {
            name: "A".into(),
            e: s.a,
        },
        Point {
            name: "G".into(),
            e: 0.0,
        },
        Point {
            name: "C".into(),
            e: s.c,
        },
    ]
}

fn response(cx: &mut Ctx, deck: &Deck, s: usize, points: &[PointRef]) -> Option<Vec<Point>> {
    if points.is_empty() {
        return Some(edge_points(deck, s));
    }
    let sec = &deck.sections[s];
    let mut out: Vec<Point> = Vec::new();
    let mut spans: Vec<Span> = Vec::new();
    let mut ok = true;
    for p in points {
        let name = p.name();
        let e = match p {
            PointRef::Named(n) => match n.text.as_str() {
                "A" => Some(sec.a),
                "G" => Some(0.0),
                "C" => Some(sec.c),
                other => match deck.offset_names.iter().position(|o| o == other) {
                    Some(k) => Some(sec.offsets[k]),
                    None => {
                        let known = ["A", "G", "C"]
                            .into_iter()
                            .chain(deck.offset_names.iter().map(String::as_str));
                        let hint = did_you_mean(other, "points", known);
                        cx.error(
                            Problem::new(
                                Code::UnknownPoint,
                                format!("unknown point `{other}`"),
                                "not a point of the section",
                                format!("{hint}; for another position write `point {other} 0.9 m` (offset from G)"),
                            ),
                            n.span,
                        );
                        None
                    }
                },
            },
            PointRef::Explicit { name, offset, .. } => {
                if ["A", "G", "C"].contains(&name.text.as_str())
                    || deck.offset_names.contains(&name.text)
                {
                    cx.error(
                        Problem::new(
                            Code::DuplicateName,
                            format!("`{}` is already a point of the section", name.text),
                            "a point of this name exists",
                            format!(
                                "write `{}` alone, or give this point another name",
                                name.text
                            ),
                        ),
                        name.span,
                    );
                    None
                } else {
                    cx.si_where(offset, Slot::new("point", Dim::Length), |e| (sec.a..=sec.c).contains(&e), || Problem::new(
                                Code::OutOfRange,
                                format!("point `{}` is off the deck at section `{}`", name.text, sec.name),
                                format!("outside A … C = {} … {} m", sec.a, sec.c),
                                "a point's offset is measured from G, positive towards C, and lies between A and C",
                            ))
                }
            }
        };
        let Some(e) = e else {
            ok = false;
            continue;
        };
        if let Some(k) = out.iter().position(|q| q.name == name.text) {
            cx.errors
                .push(duplicate("point", name, spans[k], SourceId::SCENARIO));
            ok = false;
            continue;
        }
        out.push(Point {
            name: name.text.clone(),
            e,
        });
        spans.push(p.span());
    }
    ok.then_some(out)
}
