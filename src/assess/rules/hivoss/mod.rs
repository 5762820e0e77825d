//! HIVOSS *Design of Footbridges Guideline* (2008): critical frequencies, traffic classes and
//! comfort classes.

pub mod comfort;
pub mod critical_frequency;
pub mod traffic_density;

/// The vertical reduction coefficient ψ of the harmonic load model as a function of the
/// natural frequency, Hz: linear between the points of HIVOSS Table 4-6 (as implemented by
/// S2 and S8), zero outside.
pub fn psi_vertical(f: f64) -> f64 {
    const F: [f64; 9] = [0.0, 1.25, 1.70, 2.10, 2.30, 2.50, 3.40, 4.20, 4.60];
    const PSI: [f64; 9] = [0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 0.25, 0.25, 0.0];
    if !(F[0]..=F[8]).contains(&f) {
        return 0.0;
    }
    let k = F.partition_point(|&x| x <= f).clamp(1, F.len() - 1);
    let t = (f - F[k - 1]) / (F[k] - F[k - 1]);
    PSI[k - 1] + t * (PSI[k] - PSI[k - 1])
}

/// The design density of a traffic class, ped/m²; TC1 is a group of 15 on the deck `area`.
pub fn traffic_density(class: &str, area: f64) -> Option<f64> {
    match class {
        "TC1" => Some(15.0 / area),
        "TC2" => Some(0.2),
        "TC3" => Some(0.5),
        "TC4" => Some(1.0),
        "TC5" => Some(1.5),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn psi_interpolates_table_4_6() {
        assert_eq!(psi_vertical(1.0), 0.0);
        assert!((psi_vertical(1.475) - 0.5).abs() < 1e-12);
        assert_eq!(psi_vertical(1.9), 1.0);
        assert!((psi_vertical(2.2) - 0.5).abs() < 1e-12);
        assert_eq!(psi_vertical(2.4), 0.0);
        assert!((psi_vertical(3.38) - 0.25 * 0.88 / 0.9).abs() < 1e-12);
        assert_eq!(psi_vertical(3.8), 0.25);
        assert_eq!(psi_vertical(4.6), 0.0);
        assert_eq!(psi_vertical(7.0), 0.0);
    }

    #[test]
    fn traffic_classes() {
        assert!((traffic_density("TC1", 300.0).unwrap() - 0.05).abs() < 1e-12);
        assert_eq!(traffic_density("TC4", 300.0), Some(1.0));
        assert_eq!(traffic_density("TC9", 300.0), None);
    }
}
