//! User checks and built-in design-code rules: findings and a verdict with its reasons.

pub mod rules;
