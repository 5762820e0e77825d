//! Vertical modes: frequency, damping ratio and the shape at every deck section, with the
//! `phi_A, phi_C` edge form converted to `phi_w, phi_theta` (the paper's geometric derivation).

use std::collections::HashMap;

use crate::diag::{Code, Problem, did_you_mean};
use crate::model::table::{self, Table};
use crate::model::units::{Dim, Slot, finite, unit_for};
use crate::model::{Bounds, Ctx, Deck, Mode, Once, duplicate};
use crate::source::Span;
use crate::syntax::ast::{Block, ModeStmt, Name, Table as AstTable};

/// Natural frequencies, Hz. Footbridge modes that pedestrians excite lie below 15 Hz or so (the
/// fifth harmonic of a fast pace); a stiffer mode only follows the load statically. The upper
/// limit also bounds the integration step (see [`crate::model::Analysis::max_step`]) at 0.17 ms.
pub(crate) const FREQUENCY: Bounds = Bounds {
    min: 0.05,
    max: 100.0,
    min_included: true,
    shown: "0.05 … 100 Hz",
    why: "pedestrians excite vertical modes up to about 15 Hz; leave stiffer modes out",
};

/// Damping ratios: structural damping of a footbridge is a few percent at most.
pub(crate) const DAMPING: Bounds = Bounds {
    min: 1e-4,
    max: 0.2,
    min_included: true,
    shown: "0.01 % … 20 %",
    why: "footbridge damping ratios are a few percent at most, e.g. `damping 0.5 %`",
};

/// Below this fraction of the shape's largest amplitude, a mode's φ_w is rounding noise: the mode
/// is a pure torsion mode. Far below any real bending part, it keeps the bending modal mass
/// φ_wᵀM_wφ_w of an accepted scenario a normal, invertible number.
const BENDING_NOISE: f64 = 1e-100;

pub fn check(
    cx: &mut Ctx,
    modes: &[(&Name, &Block<ModeStmt>)],
    deck: Option<&Deck>,
) -> Option<Vec<Mode>> {
    let mut out = Vec::with_capacity(modes.len());
    let mut names: HashMap<&str, Span> = HashMap::new();
    let mut ok = true;
    for (name, body) in modes {
        if let Some(first) = names.insert(&name.text, name.span) {
            cx.errors.push(duplicate(
                "mode",
                name,
                first,
                crate::source::SourceId::SCENARIO,
            ));
            names.insert(&name.text, first);
        }
        match mode(cx, name, body, deck) {
            Some(m) => out.push(m),
            None => ok = false,
        }
    }
    (ok && !out.is_empty()).then_some(out)
}

fn mode(cx: &mut Ctx, name: &Name, body: &Block<ModeStmt>, deck: Option<&Deck>) -> Option<Mode> {
    let mut frequency = Once::new("frequency");
    let mut damping = Once::new("damping");
    let mut shape = Once::new("shape");
    for stmt in &body.stmts {
        match &stmt.kind {
            ModeStmt::Frequency(q) => frequency.set(cx, q, stmt.span),
            ModeStmt::Damping(q) => damping.set(cx, q, stmt.span),
            ModeStmt::Shape(t) => shape.set(cx, t, stmt.span),
        }
    }
    let block = name.span.to(body.close);
    let in_mode = format!("mode `{}`", name.text);
    let f = frequency
        .required(cx, &in_mode, "frequency 2.1 Hz", block)
        .and_then(|q| cx.si_within(q, Slot::new("frequency", Dim::Frequency), &FREQUENCY));
    let xi = damping
        .required(cx, &in_mode, "damping 0.5 %", block)
        .and_then(|q| cx.si_within(q, Slot::new("damping", Dim::Percent), &DAMPING));
    let shape = shape
        .required(cx, &in_mode, "shape (phi_w, phi_theta 1/m) { … }", block)
        .and_then(|t| deck.and_then(|d| shape_of(cx, t, d)));
    let (phi_w, phi_theta) = shape?;
    if phi_w.iter().chain(&phi_theta).all(|v| *v == 0.0) {
        let span = shape_span(body);
        cx.error(
            Problem::new(
                Code::ZeroShape,
                format!("the shape of mode `{}` is zero at every section", name.text),
                "all amplitudes are 0",
                "give the mode's amplitudes as computed by the structural model (any normalisation)",
            ),
            span,
        );
        return None;
    }
    let (phi_w, phi_theta) = normalised(phi_w, phi_theta);
    Some(Mode {
        name: name.text.clone(),
        frequency: f?,
        damping: xi?,
        phi_w,
        phi_theta,
    })
}

/// The shape scaled so that its largest amplitude, |φ_w| or |φ_θ| × 1 m, is 1: any
/// normalisation gives the same responses, and this one keeps every modal mass and force of an
/// accepted scenario finite. A φ_w below [`BENDING_NOISE`] is set to 0 (pure torsion).
fn normalised(mut phi_w: Vec<f64>, mut phi_theta: Vec<f64>) -> (Vec<f64>, Vec<f64>) {
    let largest = |v: &[f64]| v.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    let scale = largest(&phi_w).max(largest(&phi_theta));
    for x in phi_w.iter_mut().chain(&mut phi_theta) {
        *x /= scale;
    }
    if largest(&phi_w) < BENDING_NOISE {
        phi_w.iter_mut().for_each(|x| *x = 0.0);
    }
    (phi_w, phi_theta)
}

fn shape_span(body: &Block<ModeStmt>) -> Span {
    body.stmts
        .iter()
        .find(|s| matches!(s.kind, ModeStmt::Shape(_)))
        .map_or(body.open, |s| s.span)
}

/// The two shape forms and what their columns are.
#[derive(Clone, Copy, PartialEq)]
enum Form {
    /// `phi_w, phi_theta 1/m`.
    Centre,
    /// `phi_A, phi_C`: vertical amplitudes at the edges.
    Edges,
}

const SHAPE_HELP: &str =
    "a shape table has the columns `(phi_w, phi_theta 1/m)` or `(phi_A, phi_C)`";

/// φ_w and φ_θ at every deck section, in deck order.
fn shape_of(cx: &mut Ctx, t: &AstTable, deck: &Deck) -> Option<(Vec<f64>, Vec<f64>)> {
    let errors_before = cx.errors.len();
    let table = table::resolve(cx, t)?;
    let (form, theta_si) = columns(cx, &table)?;
    let (first, second) = match form {
        Form::Centre => (table.column("phi_w")?, table.column("phi_theta")?),
        Form::Edges => (table.column("phi_A")?, table.column("phi_C")?),
    };
    let index: HashMap<&str, usize> = deck
        .sections
        .iter()
        .enumerate()
        .map(|(i, s)| (s.name.as_str(), i))
        .collect();
    let n = deck.sections.len();
    let mut values: Vec<Option<(f64, f64)>> = vec![None; n];
    let mut first_seen: Vec<Option<Span>> = vec![None; n];
    for row in table.rows.iter() {
        let Some(&i) = index.get(row.name.text.as_str()) else {
            let known = deck.sections.iter().map(|s| s.name.as_str());
            table.error(
                cx,
                Problem::new(
                    Code::UnknownSection,
                    format!("unknown section `{}`", row.name.text),
                    "not declared in `deck`",
                    did_you_mean(&row.name.text, "sections", known),
                ),
                row.name.span,
            );
            continue;
        };
        if let Some(span) = first_seen[i] {
            cx.errors
                .push(duplicate("shape row", &row.name, span, table.source));
            continue;
        }
        first_seen[i] = Some(row.name.span);
        let mut get = |k: usize| match finite(&row.cells[k]) {
            Ok(v) => Some(v),
            Err(p) => {
                table.error(cx, p, row.cells[k].span);
                None
            }
        };
        if let (Some(x), Some(y)) = (get(first), get(second)) {
            values[i] = Some((x, y * theta_si));
        }
    }
    let missing: Vec<&str> = deck
        .sections
        .iter()
        .zip(&first_seen)
        .filter(|(_, seen)| seen.is_none())
        .map(|(s, _)| s.name.as_str())
        .collect();
    if !missing.is_empty() {
        table.error(
            cx,
            Problem::new(
                Code::MissingRow,
                format!(
                    "no shape row for section{} {}",
                    if missing.len() == 1 { "" } else { "s" },
                    crate::diag::name_list(missing.iter().copied())
                ),
                "no row for these sections in this table",
                "give one row for every deck section (amplitude 0 where the mode does not move)",
            ),
            table.header,
        );
    }
    if cx.errors.len() > errors_before {
        return None;
    }
    // The cells as written may be as large as a float allows: scale them to at most 1 before
    // the edge form's differences, which could overflow otherwise.
    let largest = values
        .iter()
        .flatten()
        .fold(0.0_f64, |m, (x, y)| m.max(x.abs()).max(y.abs()));
    let scale = if largest > 0.0 { largest } else { 1.0 };
    let values: Vec<(f64, f64)> = values
        .into_iter()
        .map(|v| v.map_or((f64::NAN, f64::NAN), |(x, y)| (x / scale, y / scale)))
        .collect();
    Some(match form {
        Form::Centre => values.into_iter().unzip(),
        Form::Edges => deck
            .sections
            .iter()
            .zip(values)
            .map(|(s, (phi_a, phi_c))| {
                // φ_θ = (φ_C − φ_A)/(C − A) and φ_w = φ_A − φ_θ·A (the specification's "Modes").
                let theta = (phi_c - phi_a) / (s.c - s.a);
                (phi_a - theta * s.a, theta)
            })
            .unzip(),
    })
}

/// Which shape form the header uses and the SI factor of φ_θ.
fn columns(cx: &mut Ctx, table: &Table) -> Option<(Form, f64)> {
    let names: Vec<&str> = table.columns.iter().map(|c| c.name.text.as_str()).collect();
    let form = if names.contains(&"phi_w") || names.contains(&"phi_theta") {
        Form::Centre
    } else {
        Form::Edges
    };
    let wanted: &[&str] = match form {
        Form::Centre => &["phi_w", "phi_theta"],
        Form::Edges => &["phi_A", "phi_C"],
    };
    let mut ok = true;
    let mut theta_si = 1.0;
    for c in table.columns.iter() {
        if !wanted.contains(&c.name.text.as_str()) {
            let all = ["phi_w", "phi_theta", "phi_A", "phi_C"];
            let hint = did_you_mean(&c.name.text, "shape columns", all);
            table.error(
                cx,
                Problem::new(
                    Code::UnknownColumn,
                    format!("unknown shape column `{}`", c.name.text),
                    "not a shape column",
                    format!("{hint}; {SHAPE_HELP}"),
                ),
                c.name.span,
            );
            ok = false;
            continue;
        }
        match (c.name.text.as_str(), &c.unit) {
            ("phi_theta", Some(u)) => {
                match unit_for(u, Slot::new("phi_theta", Dim::PerLength), None) {
                    Ok(unit) => theta_si = unit.to_si,
                    Err(p) => {
                        table.error(cx, p, u.span);
                        ok = false;
                    }
                }
            }
            ("phi_theta", None) => {
                table.error(
                    cx,
                    Problem::new(
                        Code::BareNumber,
                        "missing unit for column `phi_theta`: expected a rotation per length (1/m)",
                        "this column has no unit",
                        format!(
                            "the rotational amplitude is per metre: write `{}` (or `rad/m`)",
                            table.column_example("phi_theta", "1/m")
                        ),
                    ),
                    c.span,
                );
                ok = false;
            }
            (_, Some(u)) => {
                table.error(
                    cx,
                    Problem::new(
                        Code::UnexpectedUnit,
                        format!("column `{}` takes no unit", c.name.text),
                        "mode-shape amplitudes are dimensionless",
                        format!("write `{}` without a unit", c.name.text),
                    ),
                    u.span,
                );
                ok = false;
            }
            (_, None) => {}
        }
    }
    for w in wanted {
        if !names.contains(w) && ok {
            table.error(
                cx,
                Problem::new(
                    Code::MissingStatement,
                    format!("missing shape column `{w}`"),
                    "this header",
                    SHAPE_HELP,
                ),
                table.header,
            );
            ok = false;
        }
    }
    ok.then_some((form, theta_si))
}
