//! Pieces several rules share: the accelerations they read, an upper-limit comparison, the
//! crowd densities a class calls for, and how much of a mode is bending or torsion.

use super::{Context, Finding};
use crate::assess::observations::{Observation, Variant};
use crate::assess::outcome::{Governing, Outcome, governing_index, rule_method};
use crate::model::{LoadCase, Metric, Mode, Op, Stat};

/// Relative tolerance when matching an analysed crowd density to a class's design density.
const DENSITY_TOLERANCE: f64 = 0.005;

/// The peak vertical accelerations a rule reads: the method of [`rule_method`], walkers'
/// peaks and crowds' mean peaks (the paper's "mean maximum"), where `keep` says so.
pub fn peak_accels<'a>(
    ctx: &Context<'a>,
    keep: impl Fn(&Observation) -> bool,
) -> Vec<&'a Observation> {
    let method = rule_method(ctx.scenario);
    ctx.observations
        .iter()
        .filter(|o| o.metric == Metric::PeakAccel && o.method == method && keep(o))
        .collect()
}

/// Holds the worst of `observations` against an upper `limit` (value ≤ limit passes).
/// `describe` words the outcome from the governing value. No observation, or one without a
/// value, makes the finding inconclusive: a rule never passes on missing data.
pub fn upper_limit(
    ctx: &Context,
    code: &'static str,
    observations: &[&Observation],
    limit: f64,
    describe: impl Fn(f64, bool) -> String,
) -> Finding {
    let mut values = Vec::with_capacity(observations.len());
    for o in observations {
        match o.value.pick(Stat::Mean) {
            Ok(v) => values.push(v),
            Err(why) => {
                let at = Governing::of(ctx.scenario, o).describe();
                return Finding::note(
                    code,
                    Outcome::Inconclusive,
                    format!("no value at {at}: {why}"),
                );
            }
        }
    }
    let Some(worst) = governing_index(&values, Op::Le) else {
        return Finding::note(
            code,
            Outcome::Inconclusive,
            "no load case computes a vertical acceleration to hold against the limit".into(),
        );
    };
    let value = values[worst];
    let holds = Op::Le.holds(value, limit);
    Finding {
        code,
        outcome: if holds { Outcome::Pass } else { Outcome::Fail },
        message: describe(value, holds),
        value: Some(value),
        limit: Some(limit),
        governing: Some(Governing::of(ctx.scenario, observations[worst])),
    }
}

/// A comfort-level rule: the level required by the set's `comfort` option (else `default`)
/// sets the upper limit from `levels`, held against the crowd at `density` when a class gives
/// one, else against every load case. `describe(value, holds, required, limit)` words it.
pub fn comfort_level(
    ctx: &Context,
    code: &'static str,
    levels: &[(&str, f64)],
    default: &str,
    density: Option<f64>,
    describe: impl Fn(f64, bool, &str, f64) -> String,
) -> Finding {
    let required = ctx.option("comfort").unwrap_or(default);
    let limit = levels
        .iter()
        .find(|(name, _)| *name == required)
        .or_else(|| levels.iter().find(|(name, _)| *name == default))
        .map_or(f64::NAN, |(_, bound)| *bound);
    let observations = peak_accels(ctx, |o| density.is_none_or(|d| is_crowd_at(o, d)));
    upper_limit(ctx, code, &observations, limit, |value, holds| {
        describe(value, holds, required, limit)
    })
}

/// One informational finding per mode, worded by `message`.
pub fn per_mode(
    ctx: &Context,
    code: &'static str,
    message: impl Fn(&Mode) -> String,
) -> Vec<Finding> {
    ctx.scenario
        .modes
        .iter()
        .map(|mode| Finding::note(code, Outcome::Info, message(mode)))
        .collect()
}

/// Whether an observation is a crowd at (within 0.5 % of) `density`.
pub fn is_crowd_at(o: &Observation, density: f64) -> bool {
    matches!(o.variant, Variant::Crowd { density: d, .. } if same_density(d, density))
}

fn same_density(a: f64, b: f64) -> bool {
    (a - b).abs() <= DENSITY_TOLERANCE * b.abs()
}

/// The crowd cases that analyse `density`, by name.
pub fn crowds_at(ctx: &Context, density: f64) -> Vec<String> {
    ctx.scenario
        .cases
        .iter()
        .filter_map(|c| match c {
            LoadCase::Crowd(crowd) if crowd.densities.iter().any(|&d| same_density(d, density)) => {
                Some(format!("`{}`", crowd.name))
            }
            _ => None,
        })
        .collect()
}

/// The outcome of a class-density rule: the class calls for a crowd at `density` because of
/// the modes in `needing` (by name); pass when some crowd case analyses it.
pub fn density_finding(
    ctx: &Context,
    code: &'static str,
    class: &str,
    density: f64,
    needing: &[String],
) -> Finding {
    if needing.is_empty() {
        return Finding::note(
            code,
            Outcome::Pass,
            format!("{class}: no mode is in a frequency range that calls for a crowd calculation"),
        );
    }
    let modes = needing.join(", ");
    let crowds = crowds_at(ctx, density);
    if crowds.is_empty() {
        Finding::note(
            code,
            Outcome::Inconclusive,
            format!(
                "{class} calls for a crowd at {density:.2} ped/m² ({modes}), and no crowd case \
                 analyses that density"
            ),
        )
    } else {
        Finding::note(
            code,
            Outcome::Pass,
            format!(
                "{class} crowd at {density:.2} ped/m² ({modes}) analysed by {}",
                crowds.join(", ")
            ),
        )
    }
}

/// Whether a mode moves the deck vertically at G anywhere (φ_w ≢ 0).
pub fn has_bending(mode: &Mode) -> bool {
    mode.phi_w.iter().any(|&p| p != 0.0)
}

/// Whether a mode rotates the deck anywhere (φ_θ ≢ 0).
pub fn has_torsion(mode: &Mode) -> bool {
    mode.phi_theta.iter().any(|&p| p != 0.0)
}
