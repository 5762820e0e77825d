//! # fbs — footbridge serviceability from one scenario file
//!
//! `fbs` reads a `.fbs` scenario (deck sections, vertical modes, pedestrian load cases, the
//! analysis wanted and the checks to satisfy) and tells whether the footbridge vibrates too
//! much, with the bending-only, coupled bending–torsion and multiplication-factor frameworks
//! of the reference paper (`shared/reference`).
//!
//! # Steps
//!
//! The code is a pipeline; each stage is a module whose output is the next one's input, and
//! each imports only the stages before it (`tests/architecture.rs` checks the table):
//!
//! 1. [`syntax::parse`]: text → [`syntax::ast::File`], every node with its byte span.
//! 2. [`model::check`]: syntax tree → [`model::Checked`]`<`[`model::Scenario`]`>` in SI units,
//!    [`diag::Warned`] with the warnings and the notes on the defaults applied, or every
//!    [`diag::Diagnostic`] of the file. [`load`] runs steps 1 and 2 on a file.
//! 3. [`plan::plan`]: load cases → independent [`plan::Job`]s (walk paths, sweep offsets,
//!    crowd realisations), each with its own seed.
//! 4. [`solve::run`]: jobs → [`solve::results::JobResult`]s, in job order whatever the thread
//!    count: load models, modal integration, the bending / coupled / factor frameworks, the
//!    pedestrian simulator ([`solve::crowd`]) and the bridge–crowd study
//!    ([`solve::crowd_study`]). The typed [`solve::results`] are all later stages see.
//! 5. [`assess::assess`]: user checks and design-code rules → [`assess::Assessment`], a
//!    verdict with its reasons.
//! 6. [`report::build`] → [`report::Report`], rendered by [`report::render`] as text, JSON,
//!    Markdown or HTML, computing nothing.
//!
//! Below every stage: [`source`] (texts and spans), [`vocab`] (methods, metrics, statistics,
//! operators), [`diag`] (diagnostics and their severities) and [`catalogue`] (the rule codes,
//! sets, options and their one parser). Above them: [`pipeline::run`] (steps 3–6),
//! [`shard`] (a study split over machines and merged, `fbs run --shard`, `fbs merge`),
//! [`summary`] (`fbs check`), [`config`] (`fbs.toml`), [`syntax::fmt::format`] (`fbs fmt`),
//! [`lsp`] (steps 1 and 2, the formatter and the scenario's names for editors, `fbs lsp`) and
//! [`cli`], the only module that knows the command-line parser.

pub mod assess;
pub mod budget;
pub mod catalogue;
pub mod cli;
pub mod config;
pub mod diag;
pub mod export;
mod load;
pub mod lsp;
pub mod model;
pub mod pipeline;
pub mod plan;
pub mod report;
pub mod shard;
pub mod solve;
pub mod source;
pub mod summary;
pub mod syntax;
pub mod vocab;

pub use load::{Failure, Loaded, check, load, read};
