//! HIVOSS 2008, *Design of Footbridges Guideline*, §4.5.1, the harmonic load model (as
//! implemented by S2, S7 and S8 of `design-codes.md` §9): traffic classes TC1–TC5, the
//! equivalent pedestrians per m² n′, ψ with the second harmonic built in, and the pedestrian
//! mass added when it exceeds 5 % of the modal mass.

use serde::Serialize;

use super::{AreaLoad, Context, Curve, Framework, LoadLine, Mass};
use crate::model::{PEDESTRIAN_MASS, TrafficClass};

/// Vertical force amplitude of one pedestrian, N (HIVOSS Table 4-7 via S2).
pub const FORCE: f64 = 280.0;

/// The pedestrian mass is added when ΔM/M exceeds this (S7).
pub const MASS_RULE: f64 = 0.05;

/// Pedestrians of TC1: a group of 15 on the walkway (S7: d = 15/S).
const TC1_GROUP: f64 = 15.0;

/// Density d of a traffic class on a walkway of area S, ped/m² (S7): TC1 15/S, TC2 0.2,
/// TC3 0.5, TC4 1.0, TC5 1.5.
pub fn density(traffic: TrafficClass, area: f64) -> f64 {
    match traffic {
        TrafficClass::TC1 => TC1_GROUP / area,
        TrafficClass::TC2 => 0.2,
        TrafficClass::TC3 => 0.5,
        TrafficClass::TC4 => 1.0,
        TrafficClass::TC5 => 1.5,
    }
}

/// n′, equivalent pedestrians per m² (S2, S8): with n = d S, 10.8 √(ξn)/S below 1 ped/m²
/// and 1.85 √n/S from 1 ped/m² up.
pub fn equivalent_per_area(density: f64, damping: f64, area: f64) -> f64 {
    let n = density * area;
    if density < 1.0 {
        10.8 * (damping * n).sqrt() / area
    } else {
        1.85 * n.sqrt() / area
    }
}

/// ψ (HIVOSS "Table 4-6" via S2 and S8): piecewise linear through (1.25, 0), (1.70, 1),
/// (2.10, 1), (2.30, 0), (2.50, 0), (3.40, 0.25), (4.20, 0.25), (4.60, 0); 0 outside
/// [1.25, 4.60]. Read at the frequency of the line (S2 reads it at a fixed 3.05 Hz, a defect).
pub fn psi(f: f64) -> f64 {
    const POINTS: [(f64, f64); 8] = [
        (1.25, 0.0),
        (1.70, 1.0),
        (2.10, 1.0),
        (2.30, 0.0),
        (2.50, 0.0),
        (3.40, 0.25),
        (4.20, 0.25),
        (4.60, 0.0),
    ];
    POINTS
        .windows(2)
        .find(|w| f >= w[0].0 && f <= w[1].0)
        .map_or(0.0, |w| {
            let ((f0, p0), (f1, p1)) = (w[0], w[1]);
            p0 + (p1 - p0) * (f - f0) / (f1 - f0)
        })
}

/// What holds for every line of a HIVOSS case.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Inputs {
    /// d, ped/m².
    pub density: f64,
    /// The walkway area S, m².
    pub walkway_area: f64,
    /// n = d S.
    pub pedestrians: f64,
}

/// The coefficients of a HIVOSS line.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Terms {
    /// ψ (Table 4-6, see [`psi`]) at this line's frequency.
    pub psi: f64,
    /// n′ of §4.5.1, equivalent pedestrians per m² (see [`equivalent_per_area`]).
    pub n_prime: f64,
    /// ΔM/M of the pedestrians (70 kg each): above 5 % the line is `loaded` (S7).
    pub added_mass_ratio: f64,
}

/// One line per mode and framework: p = P n′ ψ on the deck, loaded with the pedestrians'
/// mass when it exceeds 5 % of the modal mass.
pub(crate) fn lines(cx: &Context, traffic: TrafficClass) -> (Inputs, Vec<LoadLine>) {
    let d = density(traffic, cx.area);
    let inputs = Inputs {
        density: d,
        walkway_area: cx.area,
        pedestrians: d * cx.area,
    };
    let added_per_area = d * PEDESTRIAN_MASS;
    let mut out = Vec::new();
    for (j, mode) in cx.scenario.modes.iter().enumerate() {
        let n_prime = equivalent_per_area(d, mode.damping, cx.area);
        let hypothesis = |framework: Framework| {
            let m = cx.field(j, framework);
            let dm = added_per_area * m.field.square;
            let ratio = if m.modal_mass > 0.0 {
                dm / m.modal_mass
            } else {
                0.0
            };
            if ratio > MASS_RULE {
                (Mass::Loaded, dm, ratio)
            } else {
                (Mass::Empty, 0.0, ratio)
            }
        };
        let coupled = cx.field(j, Framework::Coupled);
        let coupled_mass = |mass| match mass {
            Mass::Empty => coupled.modal_mass,
            Mass::Loaded => coupled.modal_mass + added_per_area * coupled.field.square,
        };
        for framework in cx.frameworks() {
            let m = cx.field(j, framework);
            let (mass, dm, ratio) = hypothesis(framework);
            let f = super::loaded_frequency(mode.frequency, m.modal_mass, dm);
            let psi = psi(f);
            out.push(cx.area_line(AreaLoad {
                mode: j,
                framework,
                mass,
                load_case: None,
                required: psi > 0.0,
                frequency_hz: f,
                terms: super::Terms::Hivoss(Terms {
                    psi,
                    n_prime,
                    added_mass_ratio: ratio,
                }),
                load_amplitude: FORCE * n_prime * psi,
                added_modal_mass_kg: dm,
                coupled_mass_kg: coupled_mass(mass),
                added_per_area: match mass {
                    Mass::Empty => 0.0,
                    Mass::Loaded => added_per_area,
                },
                curve: Curve::Hivoss,
            }));
        }
    }
    (inputs, out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn psi_has_its_second_harmonic_plateau() {
        assert_eq!(
            [1.25, 1.7, 2.1, 2.3, 2.4, 2.5].map(psi),
            [0.0, 1.0, 1.0, 0.0, 0.0, 0.0]
        );
        assert!((psi(1.475) - 0.5).abs() < 1e-12);
        assert!((psi(3.8) - 0.25).abs() < 1e-12 && (psi(2.95) - 0.125).abs() < 1e-12);
        assert_eq!([1.0, 4.6, 5.0].map(psi), [0.0, 0.0, 0.0]);
    }

    #[test]
    fn n_prime_switches_formula_at_one_pedestrian_per_square_metre() {
        let s = 100.0;
        assert!((equivalent_per_area(0.5, 0.01, s) - 10.8 * 0.5f64.sqrt() / s).abs() < 1e-15);
        assert!((equivalent_per_area(1.0, 0.01, s) - 1.85 * 10.0 / s).abs() < 1e-15);
        assert!((density(TrafficClass::TC1, 60.0) - 0.25).abs() < 1e-15);
    }
}
