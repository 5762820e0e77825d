//! Sétra/AFGC 2006, *Footbridges: assessment of vibrational behaviour under pedestrian
//! loading* (as quoted by the SCIA Engineer tutorial S1 and the implementations S4/S5 of
//! `design-codes.md` §9): the footbridge classes, the frequency ranges, Table 2.5 of the load
//! cases to run, the cases 1–3 with N_eq in-phase pedestrians and ψ (Figs 2.3, 2.4), on the
//! empty and the loaded deck (§1.4).

use serde::Serialize;

use super::{AreaLoad, Context, Curve, Framework, LoadLine, Mass};
use crate::model::{AddedMass, SetraClass};

/// Vertical force amplitude of one pedestrian, N: 280 N for the first harmonic (cases 1 and
/// 2), 70 N for the second (case 3) (Sétra Table 2.x via S1).
pub fn force(case: u8) -> f64 {
    if case == 3 { 70.0 } else { 280.0 }
}

/// The load cases a class has, in order (Sétra §2.5 via S1): I: cases 2 and 3; II: cases 1
/// and 3; III: case 1. Case 3 exists only for classes I and II.
pub fn cases(class: SetraClass) -> &'static [u8] {
    match class {
        SetraClass::I => &[2, 3],
        SetraClass::II => &[1, 3],
        SetraClass::III => &[1],
    }
}

/// The vertical frequency range of f (Sétra Table 2.x via S5's tests): 1 for 1.7 ≤ f ≤ 2.1
/// (maximum risk of resonance), 2 for 1.0 ≤ f < 1.7 or 2.1 < f ≤ 2.6, 3 for 2.6 < f ≤ 5.0,
/// 4 otherwise (negligible).
pub fn range(f: f64) -> u8 {
    if (1.7..=2.1).contains(&f) {
        1
    } else if (1.0..1.7).contains(&f) || (f > 2.1 && f <= 2.6) {
        2
    } else if f > 2.6 && f <= 5.0 {
        3
    } else {
        4
    }
}

/// Whether Table 2.5 requires `case` for a class at a frequency range: I: ranges 1, 2 → case
/// 2, range 3 → case 3; II: ranges 1, 2 → case 1, range 3 → case 3; III: ranges 1, 2 → case 1;
/// range 4: none.
pub fn requires(class: SetraClass, range: u8, case: u8) -> bool {
    let first = if class == SetraClass::I { 2 } else { 1 };
    match range {
        1 | 2 => case == first,
        3 => case == 3 && class != SetraClass::III,
        _ => false,
    }
}

/// ψ of Fig. 2.3 (first harmonic, cases 1 and 2): 0 below 1.0 Hz, rising linearly to 1 at
/// 1.7 Hz, 1 on [1.7, 2.1], falling linearly to 0 at 2.6 Hz, 0 above.
pub fn psi_first(f: f64) -> f64 {
    trapezoid(f, [1.0, 1.7, 2.1, 2.6])
}

/// ψ of Fig. 2.4 (second harmonic, case 3): 0 below 2.6 Hz, rising to 1 at 3.4 Hz, 1 on
/// [3.4, 4.2], falling to 0 at 5.0 Hz, 0 above.
pub fn psi_second(f: f64) -> f64 {
    trapezoid(f, [2.6, 3.4, 4.2, 5.0])
}

/// 0 outside [a, d], 1 on [b, c], linear in between.
fn trapezoid(f: f64, [a, b, c, d]: [f64; 4]) -> f64 {
    if f <= a || f >= d {
        0.0
    } else if f < b {
        (f - a) / (b - a)
    } else if f <= c {
        1.0
    } else {
        (d - f) / (d - c)
    }
}

/// N_eq, the equivalent number of in-phase pedestrians (Sétra §2.5 via S1): 10.8 √(ξN) for
/// case 1 and for case 3 of class II (sparse and dense crowds, random frequency and phase),
/// 1.85 √N for case 2 and for case 3 of class I (very dense, random phase). N is not rounded.
pub fn equivalent_pedestrians(class: SetraClass, damping: f64, pedestrians: f64) -> f64 {
    if class == SetraClass::I {
        1.85 * pedestrians.sqrt()
    } else {
        10.8 * (damping * pedestrians).sqrt()
    }
}

/// The area load amplitude p = d F (N_eq/N) ψ = F N_eq ψ / S, N/m² (Sétra §2.5 via S1).
pub fn area_load(force: f64, equivalent: f64, psi: f64, area: f64) -> f64 {
    force * equivalent * psi / area
}

/// What holds for every line of a Sétra case.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Inputs {
    /// The class crowd density d, ped/m².
    pub density: f64,
    /// The walkway area S, m².
    pub walkway_area: f64,
    /// N = d S, not rounded.
    pub pedestrians: f64,
    /// The mass of the loaded hypothesis per walkway area, kg/m² (§1.4: 70 kg/m²).
    pub added_mass_per_area: f64,
}

/// The coefficients of a Sétra line.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Terms {
    /// The vertical frequency range (1–4) of this line's frequency, see [`range`].
    pub range: u8,
    /// ψ of Fig. 2.3 (cases 1, 2) or Fig. 2.4 (case 3) at this line's frequency.
    pub psi: f64,
    /// N_eq of §2.5: 10.8 √(ξN) (case 1; case 3 of class II) or 1.85 √N (case 2; case 3 of
    /// class I).
    pub n_equivalent: f64,
    /// The force of one pedestrian, N: 280 (cases 1, 2) or 70 (case 3).
    pub force_per_pedestrian: f64,
}

/// Every line of a Sétra case: per mode and framework, both hypotheses and every case the
/// class has; a case is required if the frequency of either hypothesis falls in a range that
/// requires it (Table 2.5).
pub(crate) fn lines(
    cx: &Context,
    class: SetraClass,
    added_mass: AddedMass,
) -> (Inputs, Vec<LoadLine>) {
    let d = class.density();
    let inputs = Inputs {
        density: d,
        walkway_area: cx.area,
        pedestrians: d * cx.area,
        added_mass_per_area: added_mass.per_area(class),
    };
    let mut out = Vec::new();
    for (j, mode) in cx.scenario.modes.iter().enumerate() {
        let equivalent = equivalent_pedestrians(class, mode.damping, inputs.pedestrians);
        let added =
            |framework: Framework| inputs.added_mass_per_area * cx.field(j, framework).field.square;
        for framework in cx.frameworks() {
            let m = cx.field(j, framework);
            let hypotheses = [(Mass::Empty, 0.0), (Mass::Loaded, added(framework))];
            let frequency = |dm: f64| super::loaded_frequency(mode.frequency, m.modal_mass, dm);
            for &case in cases(class) {
                let required = hypotheses
                    .iter()
                    .any(|&(_, dm)| requires(class, range(frequency(dm)), case));
                for &(mass, dm) in &hypotheses {
                    let f = frequency(dm);
                    let psi = if case == 3 {
                        psi_second(f)
                    } else {
                        psi_first(f)
                    };
                    let coupled = match mass {
                        Mass::Empty => 0.0,
                        Mass::Loaded => added(Framework::Coupled),
                    };
                    out.push(cx.area_line(AreaLoad {
                        mode: j,
                        framework,
                        mass,
                        load_case: Some(case),
                        required,
                        frequency_hz: f,
                        terms: super::Terms::Setra(Terms {
                            range: range(f),
                            psi,
                            n_equivalent: equivalent,
                            force_per_pedestrian: force(case),
                        }),
                        load_amplitude: area_load(force(case), equivalent, psi, cx.area),
                        added_modal_mass_kg: dm,
                        coupled_mass_kg: cx.field(j, Framework::Coupled).modal_mass + coupled,
                        added_per_area: match mass {
                            Mass::Empty => 0.0,
                            Mass::Loaded => inputs.added_mass_per_area,
                        },
                        curve: if case == 3 {
                            Curve::SetraSecond
                        } else {
                            Curve::SetraFirst
                        },
                    }));
                }
            }
        }
    }
    (inputs, out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn psi_curves_and_ranges_follow_figs_2_3_and_2_4() {
        assert_eq!(psi_first(1.0), 0.0);
        assert!((psi_first(1.35) - 0.5).abs() < 1e-12);
        assert_eq!((psi_first(1.7), psi_first(2.1)), (1.0, 1.0));
        assert!((psi_first(2.52) - 0.16).abs() < 1e-12);
        assert_eq!(psi_first(2.6), 0.0);
        assert!((psi_second(3.0) - 0.5).abs() < 1e-12);
        assert_eq!(
            (psi_second(3.4), psi_second(4.2), psi_second(5.0)),
            (1.0, 1.0, 0.0)
        );
        assert_eq!(
            [0.99, 1.0, 1.69, 1.7, 2.1, 2.11, 2.6, 2.61, 5.0, 5.01].map(range),
            [4, 2, 2, 1, 1, 2, 2, 3, 3, 4]
        );
    }

    #[test]
    fn table_2_5() {
        use SetraClass::*;
        for class in [I, II, III] {
            for range in 1..=4 {
                let required: Vec<u8> = (1..=3).filter(|&c| requires(class, range, c)).collect();
                let expected: &[u8] = match (class, range) {
                    (I, 1 | 2) => &[2],
                    (I, 3) => &[3],
                    (II, 1 | 2) => &[1],
                    (II, 3) => &[3],
                    (III, 1 | 2) => &[1],
                    _ => &[],
                };
                assert_eq!(required, expected, "class {class:?} range {range}");
                assert!(required.iter().all(|c| cases(class).contains(c)));
            }
        }
    }

    #[test]
    fn published_loads_of_the_worked_examples() {
        // Sétra A.5.1.1 (Warren truss, S = 38.85 m × 2.50 m) and A.5.1.2 (box girder, S =
        // 280 m²), ξ = 0.6 %, ψ = 1: p = F N_eq / S to three significant figures.
        let p = |class: SetraClass, area: f64| {
            let n = class.density() * area;
            let f = force(if class == SetraClass::I { 2 } else { 1 });
            area_load(f, equivalent_pedestrians(class, 0.006, n), 1.0, area)
        };
        let three = |x: f64| {
            let scale = 10f64.powi(2 - x.abs().log10().floor() as i32);
            (x * scale).round() / scale
        };
        let warren = 38.85 * 2.5;
        assert_eq!(
            [SetraClass::III, SetraClass::II, SetraClass::I].map(|c| three(p(c, warren))),
            [16.8, 21.3, 52.6]
        );
        assert_eq!(
            [SetraClass::III, SetraClass::II, SetraClass::I].map(|c| three(p(c, 280.0))),
            [9.90, 12.5, 31.0]
        );
        // And to the four figures the guide prints for the box girder.
        let four = [SetraClass::III, SetraClass::II, SetraClass::I].map(|c| p(c, 280.0));
        for (got, published) in four.iter().zip([9.90, 12.52, 30.96]) {
            assert!((got - published).abs() < 0.005, "{got} vs {published}");
        }
    }
}
