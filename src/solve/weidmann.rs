//! Weidmann's (1993) speed–density law for pedestrian flow, the target the crowd model is
//! calibrated to (the paper's Section 4.2).

use crate::model::JAM_DENSITY;

/// Free walking speed at vanishing density, m/s.
const FREE_SPEED: f64 = 1.34;
/// Weidmann's shape constant γ, ped/m².
const GAMMA: f64 = 1.913;

/// The mean walking speed at `density` ped/m², m/s:
/// v(ρ) = 1.34 (1 − exp(−1.913 (1/ρ − 1/5.4))), zero at the jam density of 5.4 ped/m².
pub fn weidmann(density: f64) -> f64 {
    FREE_SPEED * (1.0 - (-GAMMA * (1.0 / density - 1.0 / JAM_DENSITY)).exp())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn free_flow_at_low_density_and_standstill_at_jam() {
        assert!((weidmann(0.01) - 1.34).abs() < 1e-12);
        assert!(weidmann(JAM_DENSITY).abs() < 1e-12);
        // 1.34 (1 − e^(−1.913 (1 − 1/5.4))) at 1 ped/m².
        assert!((weidmann(1.0) - 1.058_06).abs() < 1e-5, "{}", weidmann(1.0));
        assert!(weidmann(0.5) > weidmann(1.0) && weidmann(1.0) > weidmann(2.0));
    }
}
