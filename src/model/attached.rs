//! Oscillators attached to the deck: tuned mass dampers (`damper`) and the walkers' bodies of
//! human–structure interaction (`interaction { … }`), checked and resolved to SI values.
//!
//! A damper's `tuning den-hartog` is resolved here, so that every later stage (and `fbs
//! check`'s summary) sees the mass, frequency and damping it stands for: Den Hartog's optimum
//! for harmonic forcing (Den Hartog, *Mechanical Vibrations*, 4th ed. 1956, §3.3),
//! f_d / f = 1 / (1 + μ) and ξ_d = √(3μ / (8 (1 + μ)³)), with μ on the mode's effective mass at
//! the damper's place, M*/ψ², in the coupled framework (M* of Eq. 13, ψ = φ_w + y φ_θ): the
//! framework the checks use by default, and the one that sees a damper off the G axis as it is.

use crate::diag::{Code, Problem, did_you_mean};
use crate::model::loads::section;
use crate::model::units::{Dim, Slot};
use crate::model::{Bounds, Ctx, Deck, Mode, Once, duplicate};
use crate::source::{SourceId, Span};
use crate::syntax::ast::{self, DamperStmt, InteractionStmt, Name};

/// The largest mass ratio `tuning den-hartog` accepts: Den Hartog's rule is derived for small
/// dampers, and at 25 % the damper would weigh a quarter of the moving structure.
pub const MAX_MASS_RATIO: f64 = 0.25;

/// A damper's mass (E141): positive; a damper weighs a few percent of a mode's moving mass.
const DAMPER_MASS: Bounds = Bounds {
    min: 0.0,
    max: 1e6,
    min_included: false,
    shown: "0 … 1000 t",
    why: "a tuned mass damper weighs a few percent of the mode's moving mass, e.g. `mass 300 kg`",
};

/// A damper's natural frequency (E141): the modes' range.
const DAMPER_FREQUENCY: Bounds = Bounds {
    min: 0.05,
    max: 100.0,
    min_included: true,
    shown: "0.05 … 100 Hz",
    why: "a damper is tuned near the mode it damps, e.g. `frequency 3.30 Hz`",
};

/// A damper's damping ratio (E141).
const DAMPER_DAMPING: Bounds = Bounds {
    min: 0.0,
    max: 1.0,
    min_included: false,
    shown: "0 … 100 %",
    why: "tuned mass dampers have a few percent to 20 %, e.g. `damping 8 %`",
};

/// A walking body's natural frequency (E141), wide around the identified ranges (W110 warns
/// outside those).
const BODY_FREQUENCY: Bounds = Bounds {
    min: 0.05,
    max: 100.0,
    min_included: true,
    shown: "0.05 … 100 Hz",
    why: "the body's natural frequency, e.g. `frequency 2.9 Hz`",
};

/// A walking body's damping ratio (E141).
const BODY_DAMPING: Bounds = Bounds {
    min: 0.0,
    max: 1.0,
    min_included: false,
    shown: "0 … 100 %",
    why: "a walking body is heavily damped, e.g. `damping 28 %`",
};

/// A tuned mass damper: a mass on a spring and a dashpot fixed to the deck.
#[derive(Debug, Clone, PartialEq)]
pub struct Damper {
    pub name: String,
    /// Index into `Deck::sections`.
    pub section: usize,
    /// Lateral offset from G, m, positive towards C (0 when not given).
    pub offset: f64,
    /// kg.
    pub mass: f64,
    /// Natural frequency, Hz.
    pub frequency: f64,
    /// Damping ratio.
    pub damping: f64,
    /// How mass, frequency and damping were obtained, when derived.
    pub tuning: Option<DenHartog>,
}

/// A damper derived by `tuning den-hartog for MODE mass ratio μ`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DenHartog {
    /// Index into `Scenario::modes`.
    pub mode: usize,
    /// μ.
    pub mass_ratio: f64,
    /// The mode's effective mass at the damper, M*/ψ², kg.
    pub effective_mass: f64,
}

/// Den Hartog's optimum tuning for a mode of `frequency` Hz and mass ratio μ > 0: the damper's
/// frequency f / (1 + μ), Hz, and damping ratio √(3μ / (8 (1 + μ)³)).
pub fn den_hartog(frequency: f64, mass_ratio: f64) -> (f64, f64) {
    let mu = mass_ratio;
    (
        frequency / (1.0 + mu),
        (3.0 * mu / (8.0 * (1.0 + mu).powi(3))).sqrt(),
    )
}

/// A model of the walking human as a single-degree-of-freedom body (`interaction { model … }`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WalkingModel {
    /// Shahabpoor, Pavic & Racic (2016).
    Shahabpoor2016,
}

impl WalkingModel {
    pub const ALL: [WalkingModel; 1] = [WalkingModel::Shahabpoor2016];

    /// The name written after `model`.
    pub fn keyword(self) -> &'static str {
        match self {
            WalkingModel::Shahabpoor2016 => "shahabpoor-2016",
        }
    }

    /// The publication the model comes from.
    pub fn source(self) -> &'static str {
        match self {
            WalkingModel::Shahabpoor2016 => {
                "E. Shahabpoor, A. Pavic, V. Racic (2016), Identification of mass-spring-damper \
                 model of walking humans, Structures 5, 233-246"
            }
        }
    }

    /// The identified natural frequency range, Hz.
    pub fn frequency_range(self) -> (f64, f64) {
        match self {
            WalkingModel::Shahabpoor2016 => (2.75, 3.00),
        }
    }

    /// The identified damping ratio range.
    pub fn damping_range(self) -> (f64, f64) {
        match self {
            WalkingModel::Shahabpoor2016 => (0.275, 0.30),
        }
    }

    /// The body masses the model holds for, kg: it was identified for a body of constant
    /// 70 kg, and fbs gives each walker its own mass with the same frequency and damping
    /// (stiffness and dashpot in proportion to the mass), which holds for adults of usual
    /// build, 40 … 120 kg, not for a child or for a group lumped into one walker.
    pub fn mass_range(self) -> (f64, f64) {
        match self {
            WalkingModel::Shahabpoor2016 => (40.0, 120.0),
        }
    }

    /// What the model was identified for.
    pub fn validity(self) -> &'static str {
        match self {
            WalkingModel::Shahabpoor2016 => {
                "vertical vibration under people walking normally, alone or in groups \
                 (23 frequency-response tests of one occupied test structure); not standing, \
                 running or jumping people"
            }
        }
    }
}

/// Each walker of a case as a moving body: its own mass on a spring and a dashpot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interaction {
    pub model: WalkingModel,
    /// Natural frequency of the body, Hz: the model's mid-range value unless overridden.
    pub frequency: f64,
    /// Damping ratio of the body: the model's mid-range value unless overridden.
    pub damping: f64,
}

impl Interaction {
    /// Whether frequency and damping lie in the model's identified ranges.
    pub fn within_identified_range(&self) -> bool {
        let (f, d) = (self.model.frequency_range(), self.model.damping_range());
        (f.0..=f.1).contains(&self.frequency) && (d.0..=d.1).contains(&self.damping)
    }
}

/// The `damper` items, in declaration order.
pub fn dampers(
    cx: &mut Ctx,
    items: &[(&Name, &ast::Block<DamperStmt>)],
    deck: Option<&Deck>,
    modes: Option<&[Mode]>,
) -> Option<Vec<Damper>> {
    let mut out = Vec::new();
    let mut ok = true;
    let mut names = std::collections::HashMap::new();
    for (name, body) in items {
        if let Some(first) = names.insert(name.text.as_str(), name.span) {
            cx.errors
                .push(duplicate("damper", name, first, SourceId::SCENARIO));
        }
        match damper(cx, name, body, deck, modes) {
            Some(d) => out.push(d),
            None => ok = false,
        }
    }
    ok.then_some(out)
}

fn damper(
    cx: &mut Ctx,
    name: &Name,
    body: &ast::Block<DamperStmt>,
    deck: Option<&Deck>,
    modes: Option<&[Mode]>,
) -> Option<Damper> {
    let mut at = Once::new("at");
    let mut mass = Once::new("mass");
    let mut frequency = Once::new("frequency");
    let mut damping = Once::new("damping");
    let mut tuning = Once::new("tuning");
    for stmt in &body.stmts {
        match &stmt.kind {
            DamperStmt::At { .. } => at.set(cx, &stmt.kind, stmt.span),
            DamperStmt::Mass(q) => mass.set(cx, q, stmt.span),
            DamperStmt::Frequency(q) => frequency.set(cx, q, stmt.span),
            DamperStmt::Damping(q) => damping.set(cx, q, stmt.span),
            DamperStmt::Tuning(t) => tuning.set(cx, t, stmt.span),
        }
    }
    let block = name.span.to(body.close);
    let what = format!("damper `{}`", name.text);
    let place = at
        .required(cx, &what, "at S22 offset 2.19 m", block)
        .and_then(|stmt| {
            let DamperStmt::At { section: s, offset } = stmt else {
                unreachable!("`at` statements only")
            };
            let offset_q = offset.as_ref();
            let deck = deck?;
            let z = section(cx, deck, s)?;
            let offset = match offset {
                None => Some(0.0),
                Some(q) => {
                    let sec = &deck.sections[z];
                    cx.si_where(
                        q,
                        Slot::new("offset", Dim::Length),
                        |y| y >= sec.a && y <= sec.c,
                        || {
                            Problem::new(
                                Code::OutOfRange,
                                format!(
                                    "the offset is off the deck at {}: A = {} m, C = {} m",
                                    sec.name, sec.a, sec.c
                                ),
                                "not between A and C",
                                "give the damper's offset from G towards C, between A and C",
                            )
                        },
                    )
                }
            }?;
            let written = offset_q.map_or(s.span, |q| s.span.to(q.span));
            Some((z, offset, written))
        });
    let tuned = tuning.get();
    let given = [mass.span(), frequency.span(), damping.span()];
    if let (Some(_), Some(t)) = (given.iter().flatten().next(), tuning.span()) {
        let p = Problem::new(
            Code::Conflict,
            format!("{what} gives both `tuning` and its own mass, frequency or damping"),
            "tuning given here as well",
            "`tuning den-hartog` derives mass, frequency and damping: give it or them, not both",
        );
        cx.errors.push(p.at(SourceId::SCENARIO, t).note(
            given.iter().flatten().next().copied().unwrap(),
            "given here",
        ));
        return None;
    }
    let (z, offset, written) = place?;
    if let Some(t) = tuned {
        let (modes, deck) = (modes?, deck?);
        return den_hartog_damper(cx, name, t, block, deck, modes, (z, offset, written));
    }
    let example = |k| match k {
        "mass" => "mass 300 kg",
        "frequency" => "frequency 3.30 Hz",
        _ => "damping 8 %",
    };
    let tuning_hint = "or `tuning den-hartog for V2 mass ratio 2 %` for all three";
    let mut value = |once: &Once<ast::Quantity>, key: &'static str, dim: Dim, bounds: &Bounds| {
        let q = once.get();
        if q.is_none() {
            cx.error(
                Problem::new(
                    Code::MissingStatement,
                    format!("missing `{key}` in {what}"),
                    format!("this {what} has no `{key}`"),
                    format!("add e.g. `{}`, {tuning_hint}", example(key)),
                ),
                block,
            );
        }
        q.and_then(|q| cx.si_within(q, Slot::new(key, dim), bounds))
    };
    let mass = value(&mass, "mass", Dim::Mass, &DAMPER_MASS);
    let frequency = value(&frequency, "frequency", Dim::Frequency, &DAMPER_FREQUENCY);
    let damping = value(&damping, "damping", Dim::Percent, &DAMPER_DAMPING);
    Some(Damper {
        name: name.text.clone(),
        section: z,
        offset,
        mass: mass?,
        frequency: frequency?,
        damping: damping?,
        tuning: None,
    })
}

/// The damper of `tuning den-hartog` at section `z`, `offset` from G (written at `at`).
fn den_hartog_damper(
    cx: &mut Ctx,
    name: &Name,
    t: &ast::Tuning,
    block: Span,
    deck: &Deck,
    modes: &[Mode],
    (z, offset, at): (usize, f64, Span),
) -> Option<Damper> {
    if t.rule.text != "den-hartog" {
        cx.error(
            Problem::new(
                Code::UnknownKeyword,
                format!("unknown tuning rule `{}`", t.rule.text),
                "not a tuning rule",
                did_you_mean(&t.rule.text, "tuning rules", ["den-hartog"]),
            ),
            t.rule.span,
        );
        return None;
    }
    let mode = match &t.mode {
        Some(m) => {
            let found = modes.iter().position(|mode| mode.name == m.text);
            if found.is_none() {
                let known = modes.iter().map(|m| m.name.as_str());
                cx.error(
                    Problem::new(
                        Code::UnknownKeyword,
                        format!("unknown mode `{}`", m.text),
                        "not a declared mode",
                        did_you_mean(&m.text, "modes", known),
                    ),
                    m.span,
                );
            }
            found?
        }
        None if modes.len() == 1 => 0,
        None => {
            cx.error(
                Problem::new(
                    Code::MissingStatement,
                    format!("`tuning` of damper `{}` names no mode", name.text),
                    "which mode is the damper tuned to?",
                    format!("the scenario has {} modes: write e.g. `tuning den-hartog for {} mass ratio 2 %`", modes.len(), modes[0].name),
                ),
                block,
            );
            return None;
        }
    };
    let mass_ratio = cx.si_where(
        &t.ratio,
        Slot::new("mass ratio", Dim::Percent),
        |mu| mu > 0.0 && mu <= MAX_MASS_RATIO,
        || {
            Problem::new(
                Code::OutOfRange,
                "the mass ratio must lie between 0 and 25 %",
                "outside 0 … 25 %",
                "footbridge dampers weigh 1–5 % of the mode's effective mass, e.g. `mass ratio 2 %`",
            )
        },
    )?;
    let m = &modes[mode];
    let psi = m.phi_w[z] + offset * m.phi_theta[z];
    let modal_mass = m.coupled_modal_mass(deck);
    if psi == 0.0 {
        cx.error(
            Problem::new(
                Code::OutOfRange,
                format!(
                    "mode `{}` does not move at {} offset {offset} m: no damper there can be tuned to it",
                    m.name, deck.sections[z].name
                ),
                "a node of the mode",
                "put the damper where the mode moves most, e.g. at its largest |φ_w + y·φ_θ|",
            ),
            at,
        );
        return None;
    }
    let effective_mass = modal_mass / (psi * psi);
    let (frequency, damping) = den_hartog(m.frequency, mass_ratio);
    Some(Damper {
        name: name.text.clone(),
        section: z,
        offset,
        mass: mass_ratio * effective_mass,
        frequency,
        damping,
        tuning: Some(DenHartog {
            mode,
            mass_ratio,
            effective_mass,
        }),
    })
}

/// An `interaction { … }` block.
pub fn interaction(cx: &mut Ctx, block: &ast::Interaction, at: Span) -> Option<Interaction> {
    let mut model = Once::new("model");
    let mut frequency = Once::new("frequency");
    let mut damping = Once::new("damping");
    for stmt in &block.stmts {
        match &stmt.kind {
            InteractionStmt::Model(m) => model.set(cx, m, stmt.span),
            InteractionStmt::Frequency(q) => frequency.set(cx, q, stmt.span),
            InteractionStmt::Damping(q) => damping.set(cx, q, stmt.span),
        }
    }
    let what = "`interaction`";
    let model = model
        .required(cx, what, "model shahabpoor-2016", at.to(block.close))
        .and_then(|m| {
            let found = WalkingModel::ALL
                .into_iter()
                .find(|w| w.keyword() == m.text);
            if found.is_none() {
                let known = WalkingModel::ALL.map(|w| w.keyword());
                cx.error(
                    Problem::new(
                        Code::UnknownKeyword,
                        format!("unknown walking-human model `{}`", m.text),
                        "not a model fbs knows",
                        did_you_mean(&m.text, "models", known),
                    ),
                    m.span,
                );
            }
            found
        })?;
    let (f, d) = (model.frequency_range(), model.damping_range());
    let frequency = match frequency.get() {
        None => Some(0.5 * (f.0 + f.1)),
        Some(q) => cx.si_within(q, Slot::new("frequency", Dim::Frequency), &BODY_FREQUENCY),
    };
    let damping = match damping.get() {
        None => Some(0.5 * (d.0 + d.1)),
        Some(q) => cx.si_within(q, Slot::new("damping", Dim::Percent), &BODY_DAMPING),
    };
    Some(Interaction {
        model,
        frequency: frequency?,
        damping: damping?,
    })
}
