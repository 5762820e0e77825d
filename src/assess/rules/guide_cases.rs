//! What the guides' rules read from the guides' own load cases: the calculation sheet of the
//! class (`rules setra { class I }` → Sétra Table 2.5's cases for class I; `rules hivoss {
//! traffic TC3 }` → HIVOSS §4.5.1 for TC3), declared as a `code` case or computed for the
//! rule set. A finding names the load model it holds; a Social Force crowd at the class
//! density is reported beside it, named as the SFM crowd, never in its place.

use super::shared::{is_crowd_at, peak_accels};
use super::{Context, Finding};
use crate::assess::observations::{Value, code_value};
use crate::assess::outcome::{Governing, Outcome, rule_method};
use crate::model::{Metric, Op, Stat};
use crate::solve::results::{CodeInputs, Mass, Sheet};

/// The sheet of `model` (`setra`, `hivoss`) in `class`: a declared case first, else the rule
/// set's own.
pub fn sheet<'a>(ctx: &Context<'a>, model: &str, class: &str) -> Option<&'a Sheet> {
    let mut matching = ctx
        .sheets
        .iter()
        .filter(|s| s.model == model && s.class == class);
    let first = matching.clone().find(|s| s.case.is_some());
    first.or_else(|| matching.next()).copied()
}

/// The design crowd density of a Sétra or HIVOSS sheet, ped/m² (0 for the UK NA's, whose
/// crowds no rule reads).
fn design_density(sheet: &Sheet) -> f64 {
    match &sheet.inputs {
        CodeInputs::Setra(i) => i.density,
        CodeInputs::Hivoss(i) => i.density,
        CodeInputs::UknaGroup(_) | CodeInputs::UknaCrowd(_) => 0.0,
    }
}

/// The load model and the case as a reader names them: `the Sétra class I load cases
/// (Table 2.5) of code case `class_I``, `… computed for the rule set`.
fn named(sheet: &Sheet) -> String {
    let model = match sheet.model {
        "setra" => format!(
            "the Sétra class {} load cases (§2.5, Table 2.5)",
            sheet.class
        ),
        "hivoss" => format!("the HIVOSS {} load case (§4.5.1)", sheet.class),
        other => format!("the {other} {} load case", sheet.class),
    };
    match sheet.case {
        Some(_) => format!("{model} of code case `{}`", sheet.name),
        None => format!("{model}, computed for the rule set"),
    }
}

/// The worst governing peak acceleration of the rule's method in `sheet`, held against an
/// upper `limit`; `describe(value, holds)` words the outcome. A required line without a value
/// makes the finding inconclusive; a sheet with no required line passes (the guide asks for
/// no calculation at these frequencies).
pub fn comfort(
    ctx: &Context,
    code: &'static str,
    sheet: &Sheet,
    limit: f64,
    describe: impl Fn(f64, bool) -> String,
) -> Finding {
    let density = design_density(sheet);
    let method = rule_method(ctx.scenario);
    let mut worst: Option<(f64, &str, &str, Option<usize>)> = None;
    let mut any = false;
    for g in sheet.governing.iter().filter(|g| g.method == method) {
        let section = &ctx.scenario.deck.sections[g.section].name;
        for p in &g.points {
            any = true;
            match code_value(p) {
                Value::Code(v) if worst.is_none_or(|w| v > w.0) => {
                    worst = Some((v, section, &p.name, p.line));
                }
                Value::Undefined { reason } if !p.undefined.is_empty() => {
                    return Finding::note(
                        code,
                        Outcome::Inconclusive,
                        format!("{} at {section} {}: {reason}", named(sheet), p.name),
                    );
                }
                _ => {}
            }
        }
    }
    if !any {
        return Finding::note(
            code,
            Outcome::Inconclusive,
            format!(
                "{} has no response point computed by the {method} method",
                named(sheet)
            ),
        );
    }
    let Some((value, section, point, line)) = worst else {
        return Finding::note(
            code,
            Outcome::Pass,
            format!(
                "{}: no mode is in a frequency range for which the guide requires one",
                named(sheet)
            ),
        );
    };
    let holds = Op::Le.holds(value, limit);
    let from = line.map_or(String::new(), |i| {
        let l = &sheet.lines[i];
        let mass = match l.mass {
            Mass::Empty => "empty deck",
            Mass::Loaded => "loaded deck",
        };
        let case = l.load_case.map_or(String::new(), |c| format!(", case {c}"));
        format!(" ({}, {mass}{case})", ctx.scenario.modes[l.mode].name)
    });
    Finding {
        code,
        outcome: if holds { Outcome::Pass } else { Outcome::Fail },
        message: format!(
            "{} under {}{from}{}",
            describe(value, holds),
            named(sheet),
            sfm_beside(ctx, density)
        ),
        value: Some(value),
        limit: Some(limit),
        metric: Some(Metric::PeakAccel),
        governing: Some(Governing {
            case: sheet.name.clone(),
            offset_m: None,
            density_ped_m2: None,
            method,
            section: section.to_owned(),
            point: point.to_owned(),
            variant: None,
        }),
        // A closed-form sheet: no random sample to hinge on.
        marginal: None,
    }
}

/// The SFM crowd at the class density, named as what it is, beside the guide's value: `; the
/// SFM crowd `flow` at 1.00 ped/m² gives 0.83 m/s² (mean peak)`, or nothing.
fn sfm_beside(ctx: &Context, density: f64) -> String {
    let crowd = peak_accels(ctx, |o| is_crowd_at(o, density));
    let worst = crowd
        .iter()
        .filter_map(|o| o.value.pick(Stat::Mean).ok().map(|v| (v, o.case)))
        .fold(None, |w: Option<(f64, usize)>, x| match w {
            Some(w) if w.0 >= x.0 => Some(w),
            _ => Some(x),
        });
    worst.map_or(String::new(), |(v, case)| {
        format!(
            "; the SFM crowd `{}` at {density:.2} ped/m² gives {v:.3} m/s² (mean peak), not a load case of the guide",
            ctx.scenario.cases[case].name()
        )
    })
}

/// The class density rule read from the guide's own cases: which modes require which load
/// case at the class density (N, N_eq), passing once they are computed; inconclusive where a
/// required line has no value.
pub fn density(ctx: &Context, code: &'static str, sheet: &Sheet) -> Finding {
    let density = design_density(sheet);
    let mut needing: Vec<String> = Vec::new();
    for l in sheet.lines.iter().filter(|l| l.required) {
        let mode = &ctx.scenario.modes[l.mode].name;
        let what = match l.load_case {
            Some(c) => format!("{mode} case {c}"),
            None => mode.clone(),
        };
        if !needing.contains(&what) {
            needing.push(what);
        }
    }
    let undefined = sheet
        .governing
        .iter()
        .flat_map(|g| &g.points)
        .any(|p| !p.undefined.is_empty());
    let crowd = if peak_accels(ctx, |o| is_crowd_at(o, density)).is_empty() {
        "; no SFM crowd analyses this density (the guide does not ask for one)"
    } else {
        "; an SFM crowd also analyses this density, reported beside the guide's value"
    };
    if needing.is_empty() {
        return Finding::note(
            code,
            Outcome::Pass,
            format!(
                "{}: no mode is in a frequency range that requires a load case at {density:.2} ped/m²",
                named(sheet)
            ),
        );
    }
    let (outcome, verb) = if undefined {
        (Outcome::Inconclusive, "required but not all evaluated")
    } else {
        (Outcome::Pass, "evaluated")
    };
    Finding::note(
        code,
        outcome,
        format!(
            "the guide's load cases at {density:.2} ped/m² ({}) {verb} by {}{crowd}",
            needing.join(", "),
            named(sheet)
        ),
    )
}
