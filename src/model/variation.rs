//! Parameter studies: the `vary` lines of `analysis`, each checked against the modes it names
//! and the physical bounds (E141) of every value it gives, the nominal value always included.

use crate::diag::{Code, Problem, did_you_mean};
use crate::model::loads::{MAX_VALUES, expand};
use crate::model::modes::{DAMPING, FREQUENCY};
use crate::model::units::{self, Dim, Slot};
use crate::model::{Bounds, Ctx, Deck, Mode, Parameter, Vary, plausibility, repeated};
use crate::source::Span;
use crate::syntax::ast::{self, Quantity, Values};

/// The most variants a study may have: each runs every load case, and the work budget
/// (`budget`) refuses most studies long before this.
pub const MAX_VARIANTS: usize = 1000;

/// Factors on the deck's mass: positive, and within an order of magnitude of the deck given.
const MASS_FACTOR: Bounds = Bounds {
    min: 0.0,
    max: 10.0,
    min_included: false,
    shown: "0 … 10",
    why: "the factor multiplies every section's mass and rotational inertia; 1 is the deck as given, e.g. `vary mass of deck 0.9 to 1.1 step 0.1`",
};

/// The axes of the study, or `None` with the problems recorded.
pub fn check(
    cx: &mut Ctx,
    lines: &[(&ast::Vary, Span)],
    deck: Option<&Deck>,
    modes: Option<&[Mode]>,
) -> Option<Vec<Vary>> {
    let mut out: Vec<(Vary, Span)> = Vec::new();
    let mut ok = true;
    for &(line, span) in lines {
        let Some(modes) = modes else {
            ok = false;
            continue;
        };
        let Some(axis) = axis(cx, line, span, deck, modes) else {
            ok = false;
            continue;
        };
        if let Some((_, first)) = out.iter().find(|(a, _)| a.parameter == axis.parameter) {
            let keyword = format!("vary {}", axis.parameter.describe(modes));
            cx.errors.push(repeated(&keyword, span, *first));
            ok = false;
            continue;
        }
        out.push((axis, span));
    }
    let variants = out
        .iter()
        .try_fold(1_usize, |n, (a, _)| n.checked_mul(a.values.len()))
        .unwrap_or(usize::MAX);
    if variants > MAX_VARIANTS {
        let lengths: Vec<String> = out
            .iter()
            .map(|(a, _)| a.values.len().to_string())
            .collect();
        let at = out[0].1.to(out[out.len() - 1].1);
        cx.error(
            Problem::new(
                Code::BadRange,
                format!("the parameter study has {} variants, more than {MAX_VARIANTS}", lengths.join(" × ")),
                "these `vary` lines multiply",
                "every variant runs every load case: use coarser steps, or study one parameter at a time",
            ),
            at,
        );
        ok = false;
    }
    ok.then(|| out.into_iter().map(|(a, _)| a).collect())
}

/// One `vary` line.
fn axis(
    cx: &mut Ctx,
    line: &ast::Vary,
    span: Span,
    deck: Option<&Deck>,
    modes: &[Mode],
) -> Option<Vary> {
    let target = &line.target;
    let parameter = match line.parameter.text.as_str() {
        "mass" if target.text == "deck" => Parameter::DeckMass,
        "mass" => {
            cx.error(
                Problem::new(
                    Code::NotAllowedHere,
                    format!("the mass is varied for the whole deck, not `{}`", target.text),
                    "not `deck`",
                    "write `vary mass of deck 0.9 to 1.1 step 0.1` (a factor) or `vary mass of deck -10 % to +10 % step 5 %`",
                ),
                target.span,
            );
            return None;
        }
        keyword => {
            let Some(mode) = modes.iter().position(|m| m.name == target.text) else {
                let known = modes.iter().map(|m| m.name.as_str());
                cx.error(
                    Problem::new(
                        Code::UnknownKeyword,
                        format!("unknown mode `{}`", target.text),
                        "not a declared mode",
                        format!(
                            "{}; a mode's {keyword} is varied as `vary {keyword} of {} …`",
                            did_you_mean(&target.text, "modes", known),
                            modes[0].name
                        ),
                    ),
                    target.span,
                );
                return None;
            };
            if keyword == "frequency" {
                Parameter::Frequency(mode)
            } else {
                Parameter::Damping(mode)
            }
        }
    };
    let (nominal, bounds, slot) = match parameter {
        Parameter::Frequency(m) => (
            modes[m].frequency,
            FREQUENCY,
            Slot::new("frequency", Dim::Frequency),
        ),
        Parameter::Damping(m) => (
            modes[m].damping,
            DAMPING,
            Slot::new("damping", Dim::Percent),
        ),
        Parameter::DeckMass => (1.0, MASS_FACTOR, Slot::new("mass factor", Dim::Percent)),
    };
    // `%` on a frequency or the mass is a change of the nominal value; a damping in % is the
    // damping ratio itself, as in `damping 0.5 %`.
    let unit = governing_unit(&line.values, cx.text());
    let relative = unit == Some("%") && !matches!(parameter, Parameter::Damping(_));
    let scale = match parameter {
        _ if relative => Scale::Si(Slot::new("change", Dim::Percent)),
        Parameter::DeckMass if unit.is_none() => Scale::Bare,
        Parameter::DeckMass => {
            let q = first_unit(&line.values).expect("a unit is written");
            cx.error(
                Problem::new(
                    Code::WrongDimension,
                    "the deck mass is varied by a factor or in %",
                    "not a factor or a change in %",
                    "write factors such as `0.9 to 1.1 step 0.1`, or changes such as `-10 % to +10 % step 5 %`",
                ),
                q,
            );
            return None;
        }
        _ => Scale::Si(slot),
    };
    let written = values(cx, &line.values, scale)?;
    let mut values = Vec::with_capacity(written.len() + 1);
    let mut bad = false;
    // The scenario's own value is warned about where it is written; its variants only when
    // they, and not it, look like a slip.
    let nominal_implausible = implausible(parameter, nominal, deck, modes).is_some();
    for (x, at) in written {
        let v = if relative { nominal * (1.0 + x) } else { x };
        // A value within rounding of the nominal one is the nominal one, so that the nominal
        // variant is the scenario itself, bit for bit.
        let v = if (v - nominal).abs() <= 1e-9 * nominal.abs() {
            nominal
        } else {
            v
        };
        let what = format!("varied {}", parameter_word(parameter));
        if let Err(p) = bounds.check(&what, v) {
            cx.error(p, at);
            bad = true;
        } else if v != nominal
            && !nominal_implausible
            && let Some(p) = implausible(parameter, v, deck, modes)
        {
            cx.warn(p, at);
        }
        if values.contains(&v) {
            cx.error(
                Problem::new(
                    Code::BadRange,
                    format!(
                        "`vary {}` gives the same value twice",
                        parameter.describe(modes)
                    ),
                    "a value given before",
                    "give each value once",
                ),
                at,
            );
            bad = true;
        }
        values.push(v);
    }
    if bad {
        return None;
    }
    let nominal_at = match values.iter().position(|&v| v == nominal) {
        Some(i) => i,
        None => {
            let i = if values.windows(2).all(|w| w[0] < w[1]) {
                values.partition_point(|&v| v < nominal)
            } else {
                values.len()
            };
            values.insert(i, nominal);
            cx.note(
                Problem::new(
                    Code::NominalAdded,
                    format!(
                        "`vary {}` leaves out the scenario's own value: the nominal variant is added",
                        parameter.describe(modes)
                    ),
                    "these values do not include the nominal one",
                    "every study compares its variants with the scenario as given; include its value to say so",
                ),
                span,
            );
            i
        }
    };
    Some(Vary {
        parameter,
        values,
        nominal: nominal_at,
    })
}

/// The plausibility warning (W101–W103) that the value `v` of `parameter` would get if the
/// scenario were written with it: a study is as prone to a unit slip as the value it varies.
fn implausible(
    parameter: Parameter,
    v: f64,
    deck: Option<&Deck>,
    modes: &[Mode],
) -> Option<Problem> {
    match parameter {
        Parameter::Frequency(m) => plausibility::circular_frequency(&modes[m].name, v),
        Parameter::Damping(m) => plausibility::damping(&modes[m].name, v),
        Parameter::DeckMass => {
            let deck = deck?;
            let (k, worst) = plausibility::mass_outlier(deck, v)?;
            Some(Problem::new(
                Code::MassPerLength,
                format!(
                    "at mass factor {}, section `{}` has {} of deck",
                    plausibility::shown(v),
                    deck.sections[k].name,
                    plausibility::per_length(worst)
                ),
                "outside the masses of footbridge decks",
                format!(
                    "footbridge decks weigh {} kg/m to {} t/m: the factor multiplies every \
                     section's mass (1 is the deck as given; a change is written in %, \
                     `-10 % to +10 % step 5 %`)",
                    plausibility::MASS_PER_LENGTH.0,
                    plausibility::MASS_PER_LENGTH.1 / 1000.0
                ),
            ))
        }
    }
}

fn parameter_word(p: Parameter) -> &'static str {
    match p {
        Parameter::Frequency(_) => "frequency",
        Parameter::Damping(_) => "damping",
        Parameter::DeckMass => "mass factor",
    }
}

/// How the numbers of a `vary` line read.
#[derive(Clone, Copy)]
enum Scale {
    /// With a unit of the slot's dimension (a bare number borrows the last unit).
    Si(Slot),
    /// Bare factors.
    Bare,
}

/// The unit the values are read in: the last one written in a list, the step's in a range.
fn governing_unit<'a>(v: &Values, text: &'a str) -> Option<&'a str> {
    let q = match v {
        Values::List(l) => &l[l.len() - 1],
        Values::Range(r) => &r.step,
    };
    q.unit.as_ref().map(|u| &text[u.span.range()])
}

/// The span of the first unit written, if any.
fn first_unit(v: &Values) -> Option<Span> {
    let all: Vec<&Quantity> = match v {
        Values::List(l) => l.iter().collect(),
        Values::Range(r) => vec![&r.start, &r.end, &r.step],
    };
    all.into_iter()
        .find_map(|q| q.unit.as_ref().map(|u| u.span))
}

/// The values as written, converted, each with where it is written (a range's values point
/// at the range). A range's step must divide it: the end is a value of the study.
fn values(cx: &mut Ctx, v: &Values, scale: Scale) -> Option<Vec<(f64, Span)>> {
    let text = cx.text().to_owned();
    let convert = |cx: &mut Ctx, q: &Quantity, last: &Quantity| -> Option<f64> {
        match scale {
            Scale::Bare => cx.ok(units::finite(&q.number), q.number.span),
            Scale::Si(slot) => {
                let r = units::si(q, slot, last.unit.as_ref(), &text);
                cx.ok(r, q.span)
            }
        }
    };
    match v {
        Values::List(list) => {
            let last = &list[list.len() - 1];
            let out: Vec<Option<(f64, Span)>> = list
                .iter()
                .map(|q| convert(cx, q, last).map(|x| (x, q.span)))
                .collect();
            if out.len() > MAX_VALUES {
                let at = list[0].span.to(last.span);
                cx.error(
                    Problem::new(
                        Code::BadRange,
                        format!("{} values are too many", out.len()),
                        format!("more than {MAX_VALUES} values"),
                        "use a coarser step: every value is a separate analysis",
                    ),
                    at,
                );
                return None;
            }
            out.into_iter().collect()
        }
        Values::Range(r) => {
            let start = convert(cx, &r.start, &r.step);
            let end = convert(cx, &r.end, &r.step);
            let step = convert(cx, &r.step, &r.step);
            let (start, end, step) = (start?, end?, step?);
            let values = cx.ok(expand(start, end, step), r.span)?;
            let last = values[values.len() - 1];
            if (last - end).abs() > 1e-9 * step {
                // In the step's own unit, as written.
                let per_si = r.step.number.value / step;
                let shown = |s: f64| {
                    let s = format!("{:.6}", s * per_si);
                    let s = s.trim_end_matches('0').trim_end_matches('.').to_owned();
                    match &r.step.unit {
                        Some(u) => format!("{s} {}", &text[u.span.range()]),
                        None => s,
                    }
                };
                // The steps that divide the range into whole parts with at most two decimals
                // as written, nearest the one given first.
                let n = ((end - start) / step).round().max(1.0) as usize;
                let mut divisors: Vec<f64> = (1..=4 * n + 4)
                    .map(|k| (end - start) / k as f64)
                    .filter(|d| {
                        let written = d * per_si * 100.0;
                        (written - written.round()).abs() < 1e-6
                    })
                    .collect();
                divisors.sort_by(|a, b| (a - step).abs().total_cmp(&(b - step).abs()));
                let divisors: Vec<String> = divisors
                    .iter()
                    .take(2)
                    .map(|&d| format!("`step {}`", shown(d)))
                    .collect();
                cx.error(
                    Problem::new(
                        Code::BadRange,
                        "the step does not divide the range of the study",
                        "the end is not a value of this range",
                        if divisors.is_empty() {
                            "a study reaches both ends of its range: choose a step that divides it"
                                .to_owned()
                        } else {
                            format!(
                                "a study reaches both ends of its range: write e.g. {}",
                                divisors.join(" or ")
                            )
                        },
                    ),
                    r.step.span,
                );
                return None;
            }
            Some(values.into_iter().map(|x| (x, r.span)).collect())
        }
    }
}
