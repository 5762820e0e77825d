//! UK National Annex to BS EN 1991-2 (NA.2.44.4/5, seen as images in DynSys, S2 of
//! `design-codes.md` §9) with PD 6688-2:2011 Fig. 2: groups of walkers or joggers as one
//! pulsating force crossing the span, integrated in time, and the steady-state crowd load.
//! The digitised curves are those of DynSys `dynsys/ped_dyn.py` (MEMAndersen/DynSys on
//! GitHub), as tabulated in code-load-models.md.

use std::f64::consts::TAU;
use std::sync::OnceLock;

use serde::Serialize;

use super::field::{self, Stretch};
use super::harmonic::{self, Piece};
use super::spline::Spline;
use super::{AreaLoad, Context, Curve, Framework, LoadLine, Mass, WalkingLine};
use crate::model::{Group, Path, UknaClass};
use crate::plan::WalkPath;
use crate::solve::SolveError;
use crate::solve::sdof::Oscillator;

/// Group size N of Table NA.7: walkers A 2, B 4, C 8, D 16; joggers A 0, B 1, C 2, D 4.
pub fn group_size(group: Group, class: UknaClass) -> f64 {
    match (group, class) {
        (Group::Walkers, UknaClass::A) => 2.0,
        (Group::Walkers, UknaClass::B) => 4.0,
        (Group::Walkers, UknaClass::C) => 8.0,
        (Group::Walkers, UknaClass::D) => 16.0,
        (Group::Joggers, UknaClass::A) => 0.0,
        (Group::Joggers, UknaClass::B) => 1.0,
        (Group::Joggers, UknaClass::C) => 2.0,
        (Group::Joggers, UknaClass::D) => 4.0,
    }
}

/// Crowd density ρ of Table NA.7, ped/m²: B 0.4, C 0.8, D 1.5 (class A has none).
pub fn crowd_density(class: UknaClass) -> f64 {
    match class {
        UknaClass::A => 0.0,
        UknaClass::B => 0.4,
        UknaClass::C => 0.8,
        UknaClass::D => 1.5,
    }
}

/// NA.2.44.5: the crowd density is capped at 1.0 ped/m² (denser crowds walk slower and
/// excite less; S2 omits the cap, a defect).
pub const CROWD_DENSITY_CAP: f64 = 1.0;

/// Force amplitude F₀ of Table NA.8, N: walkers (and the crowd) 280 N, joggers 910 N.
pub fn force(group: Group) -> f64 {
    match group {
        Group::Walkers => 280.0,
        Group::Joggers => 910.0,
    }
}

/// Crossing speed v of Table NA.8, m/s: walkers 1.7, joggers 3.0.
pub fn speed(group: Group) -> f64 {
    match group {
        Group::Walkers => 1.7,
        Group::Joggers => 3.0,
    }
}

/// The record runs this long after the force leaves the span, s (code-load-models.md).
pub const RECORD_TAIL: f64 = 10.0;

/// Fig. NA.7: S_eff = ∫|φ| dx/(0.634 max|φ|).
pub const SEFF_FACTOR: f64 = 0.634;

/// Fig. NA.8 as digitised by DynSys: f (Hz), k for walkers, k for joggers.
const K_POINTS: [(f64, f64, f64); 31] = [
    (0.0, 0.0, 0.0),
    (0.2, 0.0, 0.0),
    (0.4, 0.01, 0.0),
    (0.6, 0.03, 0.0),
    (0.8, 0.08, 0.0),
    (1.0, 0.24, 0.01),
    (1.2, 0.44, 0.04),
    (1.4, 0.72, 0.15),
    (1.6, 0.93, 0.3),
    (1.7, 0.98, 0.45),
    (1.8, 1.0, 0.55),
    (2.0, 0.997, 0.87),
    (2.1, 0.97, 1.01),
    (2.2, 0.9, 1.11),
    (2.4, 0.65, 1.16),
    (2.6, 0.4, 1.12),
    (2.8, 0.25, 0.93),
    (3.0, 0.28, 0.64),
    (3.2, 0.32, 0.36),
    (3.4, 0.34, 0.16),
    (3.6, 0.36, 0.1),
    (3.8, 0.36, 0.13),
    (4.0, 0.35, 0.16),
    (4.5, 0.28, 0.21),
    (5.0, 0.18, 0.22),
    (5.5, 0.13, 0.18),
    (6.0, 0.115, 0.11),
    (6.5, 0.098, 0.04),
    (7.0, 0.08, 0.03),
    (8.0, 0.02, 0.02),
    (9.0, 0.0, 0.0),
];

/// k(f_v) of Fig. NA.8: the not-a-knot cubic spline through the digitised points (as
/// DynSys), 0 outside [0, 9] Hz. The spline dips slightly below 0 near 0.1 Hz and 8.5 Hz
/// (by at most 0.002); it is used as it is, a negative k being a force in antiphase.
pub fn k(group: Group, f: f64) -> f64 {
    static SPLINES: OnceLock<[Spline; 2]> = OnceLock::new();
    let [walkers, joggers] = SPLINES.get_or_init(|| {
        let x: Vec<f64> = K_POINTS.iter().map(|p| p.0).collect();
        let y = |pick: fn(&(f64, f64, f64)) -> f64| K_POINTS.iter().map(pick).collect::<Vec<_>>();
        [
            Spline::not_a_knot(&x, &y(|p| p.1)),
            Spline::not_a_knot(&x, &y(|p| p.2)),
        ]
    });
    if !(0.0..=9.0).contains(&f) {
        return 0.0;
    }
    match group {
        Group::Walkers => walkers.at(f),
        Group::Joggers => joggers.at(f),
    }
}

/// The columns S_eff (m) and rows δ of PD 6688-2:2011 Fig. 2 as digitised by DynSys.
const GAMMA_SEFF: [f64; 10] = [
    10.0, 12.0, 15.0, 20.0, 30.0, 40.0, 60.0, 100.0, 200.0, 300.0,
];
const GAMMA_DELTA_STEP: f64 = 0.02;
const GAMMA: [[f64; 10]; 11] = [
    [
        0.685, 0.615, 0.534, 0.432, 0.312, 0.242, 0.167, 0.100, 0.048, 0.030,
    ],
    [
        0.700, 0.632, 0.550, 0.455, 0.343, 0.280, 0.213, 0.155, 0.108, 0.093,
    ],
    [
        0.712, 0.646, 0.568, 0.476, 0.372, 0.315, 0.255, 0.205, 0.167, 0.155,
    ],
    [
        0.725, 0.658, 0.584, 0.499, 0.401, 0.350, 0.298, 0.255, 0.224, 0.215,
    ],
    [
        0.736, 0.673, 0.599, 0.518, 0.428, 0.385, 0.338, 0.302, 0.274, 0.268,
    ],
    [
        0.746, 0.685, 0.613, 0.537, 0.455, 0.415, 0.376, 0.347, 0.323, 0.320,
    ],
    [
        0.756, 0.696, 0.626, 0.554, 0.480, 0.447, 0.413, 0.386, 0.368, 0.366,
    ],
    [
        0.765, 0.705, 0.639, 0.570, 0.505, 0.477, 0.448, 0.428, 0.410, 0.408,
    ],
    [
        0.773, 0.715, 0.651, 0.588, 0.528, 0.506, 0.483, 0.465, 0.449, 0.445,
    ],
    [
        0.780, 0.724, 0.662, 0.602, 0.552, 0.535, 0.515, 0.500, 0.486, 0.480,
    ],
    [
        0.785, 0.730, 0.671, 0.615, 0.575, 0.560, 0.545, 0.532, 0.520, 0.513,
    ],
];

/// γ for groups (PD 6688-2:2011 Fig. 2, which supersedes NA Fig. NA.9), bilinear in the
/// log decrement δ and S_eff on the digitised grid; outside it, clamped to its edge, and the
/// second value says so.
pub fn gamma_group(delta: f64, s_eff: f64) -> (f64, bool) {
    let last_delta = GAMMA_DELTA_STEP * (GAMMA.len() - 1) as f64;
    let clamped = !(0.0..=last_delta).contains(&delta)
        || !(GAMMA_SEFF[0]..=GAMMA_SEFF[GAMMA_SEFF.len() - 1]).contains(&s_eff);
    let d = delta.clamp(0.0, last_delta) / GAMMA_DELTA_STEP;
    let i = (d.floor() as usize).min(GAMMA.len() - 2);
    let u = d - i as f64;
    let s = s_eff.clamp(GAMMA_SEFF[0], GAMMA_SEFF[GAMMA_SEFF.len() - 1]);
    let j = GAMMA_SEFF
        .partition_point(|&x| x <= s)
        .clamp(1, GAMMA_SEFF.len() - 1)
        - 1;
    let v = (s - GAMMA_SEFF[j]) / (GAMMA_SEFF[j + 1] - GAMMA_SEFF[j]);
    let row = |r: &[f64; 10]| r[j] + v * (r[j + 1] - r[j]);
    let (low, high) = (row(&GAMMA[i]), row(&GAMMA[i + 1]));
    (low + u * (high - low), clamped)
}

/// γ for crowds: the straight line 0.23 δ/0.20 (DynSys, for NA Fig. NA.9's crowd line).
pub fn gamma_crowd(delta: f64) -> f64 {
    0.23 * delta / 0.20
}

/// The logarithmic decrement δ = 2πξ.
pub fn log_decrement(damping: f64) -> f64 {
    TAU * damping
}

/// What holds for every line of a walkers or joggers case.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GroupInputs {
    /// N of Table NA.7.
    pub group_size: f64,
    /// F₀ of Table NA.8, N.
    pub force: f64,
    /// v of Table NA.8, m/s.
    pub speed: f64,
    /// Time on the span, L/v, s.
    pub crossing_time: f64,
    /// Record length: the crossing and [`RECORD_TAIL`], s.
    pub duration: f64,
    /// The walking lines, in line order.
    pub lines: Vec<WalkingLine>,
}

/// The coefficients of a walkers or joggers line.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct GroupTerms {
    /// k(f_v) of Fig. NA.8.
    pub k: f64,
    /// The log decrement δ = 2πξ.
    pub log_decrement: f64,
    /// S_eff along this line, m (Fig. NA.7).
    pub s_eff: f64,
    /// γ of PD 6688-2 Fig. 2.
    pub gamma: f64,
    /// Whether (δ, S_eff) lies outside the digitised grid, so that γ was clamped to its edge.
    pub gamma_clamped: bool,
}

/// What holds for every line of a crowd case.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CrowdInputs {
    /// ρ of Table NA.7 before the cap, ped/m².
    pub class_density: f64,
    /// ρ as used, capped at 1.0 ped/m².
    pub density: f64,
    /// The walkway area A, m².
    pub walkway_area: f64,
    /// N = ρ A.
    pub pedestrians: f64,
    /// F₀, N.
    pub force: f64,
}

/// The coefficients of a crowd line.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CrowdTerms {
    /// k(f_v) of Fig. NA.8 (walkers).
    pub k: f64,
    /// The log decrement δ = 2πξ.
    pub log_decrement: f64,
    /// γ = 0.23 δ/0.20 (NA Fig. NA.9's crowd line, as DynSys).
    pub gamma: f64,
    /// λ = ∫∫|φ| dA/(A max|φ|), NA.2.44.5's 0.634 S_eff/S in its deck-area form.
    pub lambda: f64,
}

/// The lateral position of each walking line at every section, m from G.
fn walking_lines(cx: &Context, path: Option<&Path>) -> Vec<(WalkingLine, Vec<f64>)> {
    let deck = cx.deck();
    let along = |p: WalkPath| {
        let y = deck
            .sections
            .iter()
            .map(|s| p.lateral(deck, s.station))
            .collect();
        (WalkingLine::Path(p), y)
    };
    match path {
        None => vec![
            (WalkingLine::G, vec![0.0; deck.sections.len()]),
            (WalkingLine::Centreline, cx.walkway.centreline()),
            (WalkingLine::WalkwayEdgeA, cx.walkway.left.clone()),
            (WalkingLine::WalkwayEdgeC, cx.walkway.right.clone()),
        ],
        Some(Path::Along { line, inset }) => vec![along(WalkPath::Along {
            line: *line,
            inset: *inset,
        })],
        Some(Path::Offset(d)) => vec![along(WalkPath::Offset(*d))],
        Some(Path::Sweep(ds)) => ds.iter().map(|&d| along(WalkPath::Offset(d))).collect(),
    }
}

/// The modal response to the force crossing one line (NA.2.44.4(1)).
struct Crossing {
    s_eff: f64,
    gamma: f64,
    clamped: bool,
    amplitude: f64,
    modal_force: f64,
    modal_accel: f64,
}

/// F(t) = F₀ k √(1 + γ(N − 1)) sin(2π f_v t) entering at the first station at t = 0 and
/// crossing at v, weighted by |φ| along the line (always adverse), on the modal oscillator at
/// resonance, from rest, for the crossing and [`RECORD_TAIL`]. The response is linear in the
/// force, so `unit_peak` is the peak per newton and kilogram of modal mass.
fn crossing(
    stretches: &[Stretch],
    unit_peak: f64,
    damping: f64,
    modal_mass: f64,
    amplitude_per_gamma: impl Fn(f64) -> f64,
) -> Crossing {
    let (integral, max) = field::line_integrals(stretches);
    let s_eff = if max > 0.0 {
        integral / (SEFF_FACTOR * max)
    } else {
        0.0
    };
    let (gamma, clamped) = gamma_group(log_decrement(damping), s_eff);
    let amplitude = amplitude_per_gamma(gamma);
    // The sign of the amplitude is a phase: the peak is that of |amplitude|.
    let modal_accel = if modal_mass > 0.0 {
        amplitude.abs() / modal_mass * unit_peak
    } else {
        0.0
    };
    Crossing {
        s_eff,
        gamma,
        clamped,
        amplitude,
        modal_force: amplitude.abs() * max,
        modal_accel,
    }
}

/// The peak modal acceleration under sin(ωt)·|φ(vt)| from rest per unit force and modal
/// mass, for the crossing and [`RECORD_TAIL`] (see [`harmonic`]).
pub(super) fn unit_crossing(stretches: &[Stretch], osc: Oscillator, speed: f64) -> f64 {
    let mut pieces: Vec<Piece> = stretches
        .iter()
        .map(|s| Piece {
            duration: s.length / speed,
            amplitude: [s.abs[0], s.abs[1] * speed, s.abs[2] * speed * speed],
        })
        .collect();
    pieces.push(Piece {
        duration: RECORD_TAIL,
        amplitude: [0.0; 3],
    });
    harmonic::peak_acceleration(osc, osc.omega, &pieces)
}

/// Every line of a walkers or joggers case: per mode, framework and walking line. The
/// bending field does not depend on the line, so its crossing is computed once per mode.
/// With dampers on the deck each line is integrated with them ([`super::crossing`]), which
/// fails only on a response that is not finite.
pub(crate) fn group_lines(
    cx: &Context,
    group: Group,
    class: UknaClass,
    path: Option<&Path>,
) -> Result<(GroupInputs, Vec<LoadLine>), SolveError> {
    let deck = cx.deck();
    let (n, f0, v) = (group_size(group, class), force(group), speed(group));
    let lines = walking_lines(cx, path);
    let crossing_time = deck.length() / v;
    let inputs = GroupInputs {
        group_size: n,
        force: f0,
        speed: v,
        crossing_time,
        duration: crossing_time + RECORD_TAIL,
        lines: lines.iter().map(|l| l.0).collect(),
    };
    let zeros = vec![0.0; deck.sections.len()];
    let mut out = Vec::new();
    for (j, mode) in cx.scenario.modes.iter().enumerate() {
        let osc = Oscillator {
            omega: mode.omega(),
            damping: mode.damping,
        };
        let k = k(group, mode.frequency);
        let amplitude = |gamma: f64| f0 * k * (1.0 + gamma * (n - 1.0)).sqrt();
        let coupled_mass = cx.field(j, Framework::Coupled).modal_mass;
        // One integration per distinct envelope |φ| along a line: the bending one serves
        // every line, and the coupled one along G is the same.
        let mut unit: Vec<(Vec<Stretch>, f64)> = Vec::new();
        let mut response = |stretches: &[Stretch], modal_mass: f64| {
            let peak = match unit.iter().find(|(s, _)| s.as_slice() == stretches) {
                Some((_, peak)) => *peak,
                None => {
                    let peak = unit_crossing(stretches, osc, v);
                    unit.push((stretches.to_vec(), peak));
                    peak
                }
            };
            crossing(stretches, peak, mode.damping, modal_mass, amplitude)
        };
        for framework in cx.frameworks() {
            let m = cx.field(j, framework);
            let bending = (framework == Framework::Bending).then(|| {
                let stretches = field::along(deck, &zeros, &mode.phi_w, &zeros);
                let c = response(&stretches, m.modal_mass);
                (stretches, c)
            });
            for (walking_line, y) in &lines {
                let coupled;
                let (stretches, c) = match &bending {
                    Some((s, b)) => (s, Crossing { ..*b }),
                    None => {
                        coupled = field::along(deck, y, &mode.phi_w, &mode.phi_theta);
                        let c = response(&coupled, m.modal_mass);
                        (&coupled, c)
                    }
                };
                let line = LoadLine {
                    mode: j,
                    framework,
                    mass: Mass::Empty,
                    load_case: None,
                    walking_line: Some(*walking_line),
                    required: k != 0.0,
                    frequency_hz: mode.frequency,
                    terms: super::Terms::UknaGroup(GroupTerms {
                        k,
                        log_decrement: log_decrement(mode.damping),
                        s_eff: c.s_eff,
                        gamma: c.gamma,
                        gamma_clamped: c.clamped,
                    }),
                    load_amplitude: c.amplitude,
                    modal_force: c.modal_force,
                    modal_mass_kg: m.modal_mass,
                    added_modal_mass_kg: 0.0,
                    modal_accel: c.modal_accel,
                    results: Vec::new(),
                    without: None,
                    forcing_band_hz: None,
                    dampers: Vec::new(),
                };
                let line = cx.finish(line, coupled_mass, |z| y[z]);
                out.push(if cx.dampers.is_empty() {
                    line
                } else {
                    super::crossing::damp(cx, line, stretches, group, v)?
                });
            }
        }
    }
    Ok((inputs, out))
}

/// One line per mode and framework: w = 1.8 (F₀/A) k √(γN/λ) over the walkway with the sign
/// of φ, at resonance in the steady state (NA.2.44.5).
pub(crate) fn crowd_lines(cx: &Context, class: UknaClass) -> (CrowdInputs, Vec<LoadLine>) {
    let class_density = crowd_density(class);
    let density = class_density.min(CROWD_DENSITY_CAP);
    let area = cx.area;
    let inputs = CrowdInputs {
        class_density,
        density,
        walkway_area: area,
        pedestrians: density * area,
        force: force(Group::Walkers),
    };
    let mut out = Vec::new();
    for (j, mode) in cx.scenario.modes.iter().enumerate() {
        let k = k(Group::Walkers, mode.frequency);
        let delta = log_decrement(mode.damping);
        let gamma = gamma_crowd(delta);
        let coupled_mass = cx.field(j, Framework::Coupled).modal_mass;
        for framework in cx.frameworks() {
            let m = cx.field(j, framework);
            let field = &m.field;
            let lambda = if field.max_abs > 0.0 {
                field.abs / (area * field.max_abs)
            } else {
                0.0
            };
            let w = if lambda > 0.0 {
                1.8 * (inputs.force / area) * k * (gamma * inputs.pedestrians / lambda).sqrt()
            } else {
                0.0
            };
            out.push(cx.area_line(AreaLoad {
                mode: j,
                framework,
                mass: Mass::Empty,
                load_case: None,
                required: k != 0.0,
                frequency_hz: mode.frequency,
                terms: super::Terms::UknaCrowd(CrowdTerms {
                    k,
                    log_decrement: delta,
                    gamma,
                    lambda,
                }),
                load_amplitude: w,
                added_modal_mass_kg: 0.0,
                coupled_mass_kg: coupled_mass,
                added_per_area: 0.0,
                curve: Curve::Ukna(Group::Walkers),
            }));
        }
    }
    (inputs, out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_na_7_and_na_8() {
        let sizes = |g| UknaClass::ALL.map(|c| group_size(g, c));
        assert_eq!(sizes(Group::Walkers), [2.0, 4.0, 8.0, 16.0]);
        assert_eq!(sizes(Group::Joggers), [0.0, 1.0, 2.0, 4.0]);
        assert_eq!(UknaClass::ALL.map(crowd_density), [0.0, 0.4, 0.8, 1.5]);
        assert_eq!((force(Group::Joggers), speed(Group::Joggers)), (910.0, 3.0));
    }

    #[test]
    fn k_reproduces_its_knots_and_vanishes_outside() {
        for &(f, walkers, joggers) in &K_POINTS {
            assert!((k(Group::Walkers, f) - walkers).abs() < 1e-12, "{f}");
            assert!((k(Group::Joggers, f) - joggers).abs() < 1e-12, "{f}");
        }
        assert_eq!(
            (k(Group::Walkers, -0.1), k(Group::Walkers, 9.01)),
            (0.0, 0.0)
        );
    }

    #[test]
    fn k_between_knots_matches_scipy() {
        // scipy.interpolate.CubicSpline(f, k, bc_type="not-a-knot") (SciPy 1.17.1) on the
        // points above, as DynSys interpolates them.
        for (f, walkers, joggers) in SCIPY {
            assert!((k(Group::Walkers, f) - walkers).abs() < 1e-12, "{f}");
            assert!((k(Group::Joggers, f) - joggers).abs() < 1e-12, "{f}");
        }
    }

    /// (f, k walkers, k joggers) from SciPy, see `k_between_knots_matches_scipy`.
    const SCIPY: [(f64, f64, f64); 12] = [
        (0.1, -0.0010824255945244884, 7.834576630925009e-05),
        (0.95, 0.19445263581696703, 0.007323200990004032),
        (1.65, 0.9595635997885636, 0.3764008082971759),
        (1.9, 1.0047955125225683, 0.697629140409531),
        (2.05, 0.9873906996208018, 0.9448836920379619),
        (2.3, 0.7854613317593471, 1.1532146842522035),
        (2.7, 0.3038147890421765, 1.0438184994006965),
        (3.38, 0.33797659981117867, 0.17404469019349214),
        (4.25, 0.3226239688449999, 0.18865389308901406),
        (5.75, 0.1210637228728277, 0.1477350075574067),
        (7.5, 0.05158325569061412, 0.028209285234450363),
        (8.5, -0.0015832556906141123, 0.009290714765549631),
    ];

    #[test]
    fn gamma_interpolates_the_grid_and_clamps_outside() {
        assert_eq!(gamma_group(0.04, 30.0), (0.372, false));
        let (g, clamped) = gamma_group(0.05, 25.0);
        let expected = 0.5 * (0.5 * (0.476 + 0.372) + 0.5 * (0.499 + 0.401));
        assert!((g - expected).abs() < 1e-12 && !clamped);
        assert_eq!(gamma_group(0.3, 400.0), (0.513, true));
        assert_eq!(gamma_group(0.0, 5.0), (0.685, true));
        assert!((gamma_crowd(0.2) - 0.23).abs() < 1e-15);
    }
}
