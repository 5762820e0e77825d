//! Units, names and values: from the syntax tree to a [`Checked`] [`Scenario`] in SI units.

pub mod scenario;

pub use scenario::*;
