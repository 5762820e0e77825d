//! Plausibility: values that pass every rule of the language but that no footbridge has, the
//! typical unit slips (stations in mm, kg under a `t/m` header, 6 % for 0.6 %, ω for f, km/h
//! for m/s, φ_w in mm beside φ_θ in rad/m). Each is a located warning (W100–W111): the run
//! still runs, and says so in every report.
//!
//! This module reads the checked scenario and, for the place of each value, the syntax tree it
//! came from; it runs once the whole scenario is valid, so every item of the tree has its
//! checked counterpart in the same order. The hard bounds (errors) stay in the checks of each
//! part; these are the soft ones.

use crate::diag::{Code, Problem};
use crate::model::deck::tributary_lengths;
use crate::model::table;
use crate::model::units::{Dim, Slot};
use crate::model::{
    Crowd, Ctx, Deck, GRAVITY, Interaction, LoadCase, Mode, Pacing, Scenario, WalkingModel,
};
use crate::source::SourceId;
use crate::syntax::ast::{
    self, AnalysisStmt, CrowdStmt, DeckStmt, InteractionStmt, ItemKind, ModeStmt, PedestrianStmt,
};

/// Deck lengths of footbridges, m: a short culvert crossing to the longest suspension spans.
pub const DECK_LENGTH: (f64, f64) = (5.0, 2000.0);
/// Masses per length of deck, kg/m: a light timber or aluminium walkway to a heavy concrete box.
pub const MASS_PER_LENGTH: (f64, f64) = (50.0, 50_000.0);
/// Structural damping ratios of footbridges: the Sétra guide's design values run from 0.4 %
/// (steel) to 1.3 % (reinforced concrete), measured ones rarely exceed a few percent.
pub const DAMPING: (f64, f64) = (0.001, 0.05);
/// Above this a mode is not excited by the first harmonic of walking, Hz (EN 1990 A2.4.3.2).
pub const HIGH_FREQUENCY: f64 = 5.0;
/// Walking speeds, m/s: a stroll to a run (Bruno & Venuti's law is fitted for walking).
pub const SPEED: (f64, f64) = (0.5, 3.0);
/// Step lengths of walking, m.
pub const STEP_LENGTH: (f64, f64) = (0.4, 1.2);
/// Pacing frequencies of walking, Hz (Li et al.'s data cover 1.6–2.4 Hz).
pub const PACING: (f64, f64) = (1.2, 2.8);
/// A mode's torsion or bending counts as absent below this share of the other, at the edges.
pub const NEGLIGIBLE: f64 = 1e-3;
/// G is off the centreline when it lies farther from it than this share of the deck width.
pub const ECCENTRIC: f64 = 0.01;
/// The densest crowd the Social Force model is calibrated for, ped/m² (Weidmann's law over
/// 0.2 … 1.5 ped/m²); denser crowds up to [`crate::model::MAX_CROWD_DENSITY`] are accepted.
pub const CALIBRATED_DENSITY: f64 = 1.5;

/// Warns about every implausible value of a valid `scenario` read from `file`.
pub fn check(cx: &mut Ctx, file: &ast::File, scenario: &Scenario) {
    let mut modes = scenario.modes.iter();
    let mut cases = scenario.cases.iter();
    for item in &file.items {
        match &item.kind {
            ItemKind::Deck(body) => deck(cx, body, &scenario.deck),
            ItemKind::Mode { name, body } => {
                if let Some(m) = modes.next() {
                    mode(cx, name, body, m, &scenario.deck);
                }
            }
            ItemKind::Pedestrian { body, .. } => {
                if let Some(LoadCase::Pedestrian(p)) = cases.next() {
                    walker(cx, body, p.speed, p.pacing);
                    walker_body(cx, body, p.weight / GRAVITY, p.interaction.as_ref());
                }
            }
            ItemKind::Crowd { name, body } => {
                if let Some(LoadCase::Crowd(c)) = cases.next() {
                    crowd(cx, name, body, c);
                    crowd_bodies(cx, body, c);
                }
            }
            ItemKind::Analysis(body) => {
                for stmt in &body.stmts {
                    match &stmt.kind {
                        AnalysisStmt::Interaction(i) => interaction_overrides(cx, i),
                        AnalysisStmt::Comparison(_) => nothing_to_compare(cx, stmt.span, scenario),
                        _ => {}
                    }
                }
            }
            // Keeps the cases in step with the items; the guides' own classes bound them.
            ItemKind::Code { .. } => {
                cases.next();
            }
            _ => {}
        }
    }
}

/// W111 for `comparison off` where no damper has mass and no case has `interaction`: every
/// job runs once anyway, so the line changes nothing (a damper meant to be declared?).
fn nothing_to_compare(cx: &mut Ctx, at: crate::source::Span, scenario: &Scenario) {
    if scenario.analysis.comparison || scenario.attaches() {
        return;
    }
    cx.warn(
        Problem::new(
            Code::NothingToCompare,
            "`comparison off` but nothing is attached to the deck: there is nothing to compare",
            "no damper of mass and no `interaction` in this scenario",
            "leave `comparison off` out, or declare the `damper` or `interaction` it was meant for",
        ),
        at,
    );
}

/// `x` with three significant digits and no trailing zeros, as a reader takes in a value at
/// a glance: `0.04`, `12.2`, `3055`.
pub(crate) fn shown(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let decimals = (2 - x.abs().log10().floor() as i32).max(0) as usize;
    let s = format!("{x:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        s
    }
}

fn outside((lo, hi): (f64, f64), x: f64) -> bool {
    x < lo || x > hi
}

fn deck(cx: &mut Ctx, body: &ast::Block<DeckStmt>, deck: &Deck) {
    let Some(DeckStmt::Sections(t)) = body.stmts.first().map(|s| &s.kind) else {
        return;
    };
    // The table again, as the model read it (an import is read once and kept).
    let Some(table) = table::resolve(cx, t) else {
        return;
    };
    let column = |name: &str| table.column(name);
    let unit = |i: usize| {
        let c = &table.columns[i];
        (c.unit.as_ref().map_or("", |u| u.text.as_str()), c.span)
    };
    let length = deck.length();
    if let Some(i) = column("station")
        && outside(DECK_LENGTH, length)
    {
        let (written, header) = unit(i);
        let last = table.rows[table.rows.len() - 1].cells[i].span;
        let p = Problem::new(
            Code::DeckLength,
            format!("the deck is {} m long", shown(length)),
            format!("stations read in `{written}`"),
            format!(
                "footbridges are {} m to {} km long: write the stations in the unit of the header \
                 (`station m` for metres), or change the header to the unit of the numbers",
                DECK_LENGTH.0,
                DECK_LENGTH.1 / 1000.0
            ),
        );
        cx.warned(
            p.at(table.source, header)
                .note(last, format!("the last station, {} m", shown(deck.end()))),
        );
    }
    let Some(i) = column("mass").or_else(|| column("mass_per_length")) else {
        return;
    };
    let Some((k, worst)) = mass_outlier(deck, 1.0) else {
        return;
    };
    let (written, header) = unit(i);
    let p = Problem::new(
        Code::MassPerLength,
        format!(
            "section `{}` has {} of deck",
            deck.sections[k].name,
            per_length(worst)
        ),
        format!("read in `{written}`"),
        format!(
            "footbridge decks weigh {} kg/m to {} t/m: are the numbers in the unit of the header \
             (kg under a `t` header reads 1000 times too heavy)?",
            MASS_PER_LENGTH.0,
            MASS_PER_LENGTH.1 / 1000.0
        ),
    );
    cx.warned(
        p.at(table.source, table.rows[k].cells[i].span)
            .note(header, "the column's unit"),
    );
}

/// The section whose mass per length of deck, with every mass times `factor`, lies farthest
/// outside [`MASS_PER_LENGTH`] (by ratio), and that mass per length (W101).
pub(crate) fn mass_outlier(deck: &Deck, factor: f64) -> Option<(usize, f64)> {
    let distance = |x: f64| (x / MASS_PER_LENGTH.0).min(MASS_PER_LENGTH.1 / x);
    (deck.sections.iter())
        .zip(tributary_lengths(&deck.sections))
        .map(|(s, l)| factor * s.mass / l)
        .enumerate()
        .filter(|&(_, x)| outside(MASS_PER_LENGTH, x))
        .min_by(|a, b| distance(a.1).total_cmp(&distance(b.1)))
}

/// A mass per length of deck as it reads best: `850 kg/m`, `12.5 t/m`.
pub(crate) fn per_length(x: f64) -> String {
    if x >= 1000.0 {
        format!("{} t/m", shown(x / 1000.0))
    } else {
        format!("{} kg/m", shown(x))
    }
}

fn mode(cx: &mut Ctx, name: &ast::Name, body: &ast::Block<ModeStmt>, m: &Mode, deck: &Deck) {
    for stmt in &body.stmts {
        let problem = match &stmt.kind {
            ModeStmt::Damping(q) => damping(&name.text, m.damping).map(|p| (p, q.span)),
            ModeStmt::Frequency(q) => {
                circular_frequency(&name.text, m.frequency).map(|p| (p, q.span))
            }
            ModeStmt::Shape(t) => {
                shape(cx, name, t, m, deck);
                None
            }
        };
        if let Some((p, at)) = problem {
            cx.warn(p, at);
        }
    }
}

/// W102 for mode `name` with the damping ratio `xi`, if outside that of footbridges.
pub(crate) fn damping(name: &str, xi: f64) -> Option<Problem> {
    outside(DAMPING, xi).then(|| {
        Problem::new(
            Code::Damping,
            format!("mode `{name}` has {} % damping", shown(100.0 * xi)),
            "outside the 0.1 … 5 % of footbridges",
            "structural damping of footbridges is 0.4 % (steel) to 1.3 % (reinforced \
             concrete) in the Sétra guide's design values: check the value (0.6 % typed as 6 %?)",
        )
    })
}

/// W103 for mode `name` at `f` Hz, if f is above the walking frequencies and f / 2π is one.
pub(crate) fn circular_frequency(name: &str, f: f64) -> Option<Problem> {
    let over = f / std::f64::consts::TAU;
    (f > HIGH_FREQUENCY && !outside(PACING, over)).then(|| {
        Problem::new(
            Code::CircularFrequency,
            format!(
                "mode `{name}` at {} Hz would be {} Hz if this is ω in rad/s",
                shown(f),
                shown(over)
            ),
            "above the walking frequencies, but f / 2π is one of them",
            format!(
                "a natural frequency is f = ω / 2π: write `frequency {} Hz` if {} is the \
                 circular frequency ω",
                shown(over),
                shown(f)
            ),
        )
    })
}

/// W107 and W108: how the edge motion of torsion, |φ_θ| × half the width, compares with φ_w.
fn shape(cx: &mut Ctx, name: &ast::Name, t: &ast::Table, m: &Mode, deck: &Deck) {
    let bending = m.phi_w.iter().fold(0.0, |a: f64, p| a.max(p.abs()));
    let torsion = deck
        .sections
        .iter()
        .zip(&m.phi_theta)
        .map(|(s, p)| p.abs() * 0.5 * (s.c - s.a))
        .fold(0.0, f64::max);
    let eccentric = deck
        .sections
        .iter()
        .any(|s| (0.5 * (s.a + s.c)).abs() > ECCENTRIC * (s.c - s.a));
    // The table again, as the model read it (an import is read once and kept).
    let Some(table) = table::resolve(cx, t) else {
        return;
    };
    let at = table
        .column("phi_theta")
        .map_or(table.header, |i| table.columns[i].span);
    let ratio = |x: f64, y: f64| shown(x / y);
    let problem = if eccentric && torsion < NEGLIGIBLE * bending {
        Problem::new(
            Code::NoTorsion,
            format!(
                "mode `{}` barely twists: |φ_θ| × half the width is {} of |φ_w|",
                name.text,
                ratio(torsion, bending)
            ),
            "torsion too small to matter",
            "the deck's centre of mass G is off its centreline, so its modes twist: give φ_w and \
             φ_θ from the same structural model and in one scale (φ_w in mm beside φ_θ in rad/m \
             drops the torsion; divide φ_w by 1000)",
        )
    } else if bending > 0.0 && torsion > bending / NEGLIGIBLE {
        Problem::new(
            Code::ShapeScales,
            format!(
                "the edges of mode `{}` move {} times as much by torsion as by bending",
                name.text,
                ratio(torsion, bending)
            ),
            "φ_θ in another scale than φ_w?",
            "give φ_w and φ_θ in one scale (φ_θ per metre of the same modal coordinate as φ_w, \
             e.g. both from one mass-normalised shape): a pure torsion mode has φ_w = 0",
        )
    } else {
        return;
    };
    cx.warned(problem.at(table.source, at));
}

fn walker(cx: &mut Ctx, body: &ast::Block<PedestrianStmt>, speed: f64, pacing: Pacing) {
    let find = |want: fn(&PedestrianStmt) -> Option<&ast::Quantity>| {
        body.stmts.iter().find_map(|s| want(&s.kind))
    };
    let speed_at = find(|s| match s {
        PedestrianStmt::Speed(q) => Some(q),
        _ => None,
    });
    if let Some(q) = speed_at {
        walking_speed(cx, speed, q);
    }
    let (Pacing::Given(f), Some(pacing_q)) = (
        pacing,
        find(|s| match s {
            PedestrianStmt::Pacing(q) => Some(q),
            _ => None,
        }),
    ) else {
        return;
    };
    let pacing_at = pacing_q.span;
    if outside(PACING, f) {
        cx.warn(
            Problem::new(
                Code::Pacing,
                format!("pacing {} Hz is not a walking pace", shown(f)),
                "outside 1.2 … 2.8 Hz",
                "people walk at 1.2 to 2.8 Hz (1.9 Hz on average); leave `pacing` out to take it \
                 from the speed (Bruno & Venuti)",
            ),
            pacing_at,
        );
        return;
    }
    let step = speed / f;
    if outside(STEP_LENGTH, step) {
        let p = Problem::new(
            Code::StepLength,
            format!(
                "{} m/s at {} Hz is a step of {} m",
                shown(speed),
                shown(f),
                shown(step)
            ),
            "with this pacing",
            format!(
                "walking steps are {} to {} m: check the unit of the speed (km/h for m/s?) or leave \
                 `pacing` out to take it from the speed",
                STEP_LENGTH.0, STEP_LENGTH.1
            ),
        );
        let at = p.at(SourceId::SCENARIO, pacing_at);
        cx.warned(match speed_at {
            Some(q) => at.note(q.span, "this speed"),
            None => at,
        });
    }
}

/// W104 for the speed `q`, `speed` m/s once checked.
fn walking_speed(cx: &mut Ctx, speed: f64, q: &ast::Quantity) {
    if !outside(SPEED, speed) {
        return;
    }
    let number = &cx.text()[q.number.span.range()];
    let unit = q.unit.as_ref().map_or("", |u| u.text.as_str());
    let other = match (speed < SPEED.0, unit) {
        (true, "km/h") => Some("m/s"),
        (false, "m/s") => Some("km/h"),
        _ => None,
    };
    let hint = match other {
        Some(other) => format!("did you mean `{number} {other}`?"),
        None => "check the number and its unit".into(),
    };
    cx.warn(
        Problem::new(
            Code::WalkingSpeed,
            format!("{} m/s is not a walking speed", shown(speed)),
            format!("{} m/s = {} km/h", shown(speed), shown(3.6 * speed)),
            format!("people walk at 0.5 to 3 m/s (1.34 m/s on average): {hint}"),
        ),
        q.span,
    );
}

fn crowd(cx: &mut Ctx, name: &ast::Name, body: &ast::Block<CrowdStmt>, crowd: &Crowd) {
    for stmt in &body.stmts {
        match &stmt.kind {
            CrowdStmt::Speed(d) => walking_speed(cx, crowd.speed.mean, &d.mean),
            CrowdStmt::Density(v) => {
                let over: Vec<String> = crowd
                    .densities
                    .iter()
                    .filter(|&&d| d > CALIBRATED_DENSITY)
                    .map(|&d| shown(d))
                    .collect();
                if over.is_empty() {
                    continue;
                }
                let span = match v {
                    ast::Values::Range(r) => r.span,
                    ast::Values::List(l) => l[0].span.to(l[l.len() - 1].span),
                };
                cx.warn(
                    Problem::new(
                        Code::Uncalibrated,
                        format!(
                            "crowd `{}` at {} ped/m² is denser than the crowd model's calibration",
                            name.text,
                            over.join(", ")
                        ),
                        format!("above {CALIBRATED_DENSITY} ped/m²"),
                        "the Social Force crowd follows Weidmann's law over 0.2 … 1.5 ped/m²; denser \
                         crowds queue more than the law says: read the report's walking speed beside \
                         Weidmann's there",
                    ),
                    span,
                );
            }
            _ => {}
        }
    }
}

/// W110 for a body frequency or damping written in `block` outside its model's identified
/// ranges (the values left out are the model's own, inside them).
fn interaction_overrides(cx: &mut Ctx, block: &ast::Interaction) {
    let model = block.stmts.iter().find_map(|s| match &s.kind {
        InteractionStmt::Model(m) => WalkingModel::ALL
            .into_iter()
            .find(|w| w.keyword() == m.text),
        _ => None,
    });
    let Some(model) = model else { return };
    for stmt in &block.stmts {
        let (q, what, dim, range, scale, unit) = match &stmt.kind {
            InteractionStmt::Frequency(q) => (
                q,
                "frequency",
                Dim::Frequency,
                model.frequency_range(),
                1.0,
                "Hz",
            ),
            InteractionStmt::Damping(q) => (
                q,
                "damping",
                Dim::Percent,
                model.damping_range(),
                100.0,
                "%",
            ),
            InteractionStmt::Model(_) => continue,
        };
        let Some(value) = cx.si(q, Slot::new(what, dim)) else {
            continue;
        };
        if !outside(range, value) {
            continue;
        }
        let (lo, hi, middle) = (
            shown(range.0 * scale),
            shown(range.1 * scale),
            shown(0.5 * (range.0 + range.1) * scale),
        );
        cx.warn(
            Problem::new(
                Code::BodyModel,
                format!(
                    "a body {what} of {} {unit} is outside what `{}` was identified for",
                    shown(value * scale),
                    model.keyword()
                ),
                format!("outside {lo} … {hi} {unit}"),
                format!(
                    "{} identified {lo} … {hi} {unit} for walking people, and the interaction's \
                     results extrapolate the model beyond it: leave `{what}` out for the model's \
                     {middle} {unit}, or cite the source of this value in the project",
                    model.source()
                ),
            ),
            q.span,
        );
    }
}

/// W110 for a body mass outside the range `interaction`'s model holds for.
fn body_mass(cx: &mut Ctx, interaction: &Interaction, mass: f64, q: &ast::Quantity, whose: &str) {
    let range = interaction.model.mass_range();
    if !outside(range, mass) {
        return;
    }
    cx.warn(
        Problem::new(
            Code::BodyModel,
            format!(
                "{whose} of {} kg is outside what `{}` holds for",
                shown(mass),
                interaction.model.keyword()
            ),
            format!("outside {} … {} kg", range.0, range.1),
            format!(
                "the walking body of {} was identified at 70 kg, and fbs gives each walker its \
                 own mass with the same frequency and damping, which holds for adults of {} … \
                 {} kg: check the mass and its unit, or model a group as several walkers",
                interaction.model.source(),
                range.0,
                range.1
            ),
        ),
        q.span,
    );
}

/// W110 for a pedestrian with `interaction` (its own or the analysis's): its own overrides
/// and its mass (`mass` kg, from `mass` or `weight`).
fn walker_body(
    cx: &mut Ctx,
    body: &ast::Block<PedestrianStmt>,
    mass: f64,
    interaction: Option<&Interaction>,
) {
    let Some(interaction) = interaction else {
        return;
    };
    for stmt in &body.stmts {
        match &stmt.kind {
            PedestrianStmt::Interaction(i) => interaction_overrides(cx, i),
            PedestrianStmt::Mass(q) | PedestrianStmt::Weight(q) => {
                body_mass(cx, interaction, mass, q, "a walker's mass")
            }
            _ => {}
        }
    }
}

/// W110 for a crowd with `interaction`: its own overrides and its mean body mass.
fn crowd_bodies(cx: &mut Ctx, body: &ast::Block<CrowdStmt>, crowd: &Crowd) {
    let Some(interaction) = &crowd.interaction else {
        return;
    };
    for stmt in &body.stmts {
        match &stmt.kind {
            CrowdStmt::Interaction(i) => interaction_overrides(cx, i),
            CrowdStmt::Mass(d) => body_mass(
                cx,
                interaction,
                crowd.mass.mean,
                &d.mean,
                "the crowd's mean body mass",
            ),
            _ => {}
        }
    }
}
