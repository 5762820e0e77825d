//! # fbs — footbridge serviceability from one scenario file
//!
//! `fbs` reads a `.fbs` scenario (deck sections, vertical modes, pedestrian load cases, the
//! analysis wanted and the checks to satisfy) and tells whether the footbridge vibrates too
//! much, with the bending-only, coupled bending–torsion and multiplication-factor frameworks
//! of the reference paper (`shared/reference`).
//!
//! # Steps
//!
//! The code is a pipeline; each stage is a module whose output is the next one's input:
//!
//! 1. [`model`]: the checked scenario in SI units, [`model::Checked`]`<`[`model::Scenario`]`>`.
//! 2. [`plan::plan`]: load cases → independent [`plan::Job`]s.
//! 3. [`solve::run`]: jobs → [`solve::JobResult`]s (load models, modal integration, the
//!    bending / coupled / factor frameworks).
//! 4. [`assess`]: user checks and design-code rules.

pub mod assess;
pub mod config;
pub mod model;
pub mod plan;
pub mod report;
pub mod solve;
