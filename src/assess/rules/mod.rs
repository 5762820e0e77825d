//! Built-in design-code rules (EN 1990, Sétra, HIVOSS).

pub mod registry;
