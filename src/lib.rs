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
//! 1. [`syntax::parse`]: text → [`syntax::ast::File`], every node with its byte span.
//! 2. [`model::check`]: syntax tree → [`model::Checked`]`<`[`model::Scenario`]`>` in SI units,
//!    or every [`diag::Diagnostic`] of the file. [`load`] runs steps 1 and 2 on a file.
//! 3. [`solve`]: load models, modal integration and the frameworks.
//! 4. [`assess`]: user checks and design-code rules.
//!
//! [`syntax::fmt::format`] prints a syntax tree back in the canonical layout (`fbs fmt`).

pub mod assess;
pub mod cli;
pub mod diag;
mod load;
pub mod model;
pub mod solve;
pub mod source;
pub mod summary;
pub mod syntax;

pub use load::{Failure, Loaded, check, load, read};
