//! The solvers: load models, modal integration, the bending / coupled / factor frameworks.

pub mod crowd;
pub mod load;
