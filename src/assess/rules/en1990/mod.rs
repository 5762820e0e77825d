//! EN 1990:2002/A1:2005, Annex A2, A2.4.3: comfort criteria for footbridges.

pub mod frequency_screening;
pub mod vertical_comfort;
