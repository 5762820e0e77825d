//! Pieces several rules share: the accelerations they read, an upper-limit comparison, which
//! crowds are at a class density, and how much of a mode is bending or torsion.

use super::{Context, Finding};
use crate::assess::observations::{Observation, Variant};
use crate::assess::outcome::{Governing, Outcome, governing_index, marginal, rule_method};
use crate::model::{Metric, Mode, Op, Stat};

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
/// value, makes the finding inconclusive: a rule never passes on missing data. A crowd's mean
/// whose 95 % interval holds the limit makes the finding marginal, as a user check's.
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
        metric: Some(Metric::PeakAccel),
        governing: Some(Governing::of(ctx.scenario, observations[worst])),
        marginal: marginal(ctx.scenario, Stat::Mean, limit, observations, worst, holds),
    }
}

/// The comfort level the set's `comfort` option requires (else `default`, also for a value
/// not in `levels`) and its upper bound, m/s².
pub fn required_level(
    ctx: &Context,
    levels: &[(&'static str, f64)],
    default: &'static str,
) -> (&'static str, f64) {
    let asked = ctx.option("comfort").unwrap_or(default);
    levels
        .iter()
        .find(|(name, _)| *name == asked)
        .or_else(|| levels.iter().find(|(name, _)| *name == default))
        .copied()
        .unwrap_or((default, f64::NAN))
}

/// A comfort rule without the guide's class: every load case of the scenario against
/// `limit`, the finding saying it is not the guide's calculation (`guide` names it).
pub fn every_case(
    ctx: &Context,
    code: &'static str,
    limit: f64,
    guide: &str,
    describe: impl Fn(f64, bool) -> String,
) -> Finding {
    let observations = peak_accels(ctx, |_| true);
    upper_limit(ctx, code, &observations, limit, |value, holds| {
        format!(
            "{} (no {guide} given: every load case of the scenario, not the guide's)",
            describe(value, holds)
        )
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

/// Whether a mode moves the deck vertically at G anywhere (φ_w ≢ 0).
pub fn has_bending(mode: &Mode) -> bool {
    mode.phi_w.iter().any(|&p| p != 0.0)
}

/// Whether a mode rotates the deck anywhere (φ_θ ≢ 0).
pub fn has_torsion(mode: &Mode) -> bool {
    mode.phi_theta.iter().any(|&p| p != 0.0)
}
