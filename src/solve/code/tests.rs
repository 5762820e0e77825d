//! The design-code load models against the guides' published numbers, closed forms and the
//! identities of the frameworks.

use super::harmonic::{self, Piece};
use super::*;
use crate::model::{
    AddedMass, CodeCase, CodeModel, DeckLine, Group, Path, SetraClass, TrafficClass, UknaClass,
};
use crate::solve::sdof::Oscillator;
use crate::solve::testing::{analysis, sine_mode, uniform_deck};

/// The deck and mode of `scenarios/setra-warren.fbs` (Sétra A.5.1.1: 38.85 m simply supported,
/// 1456 kg/m inferred, walkway 2.50 m, ξ = 0.6 %, V1 a sine at 2.16 Hz), analysed at midspan
/// at A, G, C with all three methods, with these code cases. `tests/code_cases.rs` holds the
/// example file itself to the same numbers.
fn warren_with(cases: Vec<CodeCase>) -> Scenario {
    let mut deck = uniform_deck(38.85, 41, 1456.0, 1456.0, (-1.45, 1.45));
    deck.walkway_width = Some(2.5);
    let mode = sine_mode(&deck, 2.16, 0.006, 0.0);
    let mut s = crate::solve::testing::scenario(
        deck,
        vec![mode],
        vec![],
        analysis(20, &[("A", -1.45), ("G", 0.0), ("C", 1.45)], 0.005),
    )
    .into_inner();
    s.cases = cases.into_iter().map(LoadCase::Code).collect();
    s
}

/// The Warren example as written: classes III, II and I with the class crowd as added mass.
fn warren_example() -> Scenario {
    warren_with(
        [SetraClass::III, SetraClass::II, SetraClass::I]
            .map(|c| setra(c, AddedMass::Class))
            .to_vec(),
    )
}

/// The Warren deck without code cases.
fn warren() -> Scenario {
    warren_with(vec![])
}

/// The Warren example at another empty-deck frequency (the stiffened variant of A.5.1.1).
fn warren_at(frequency: f64) -> Scenario {
    let mut s = warren();
    s.modes[0].frequency = frequency;
    s
}

fn setra(class: SetraClass, added_mass: AddedMass) -> CodeCase {
    CodeCase {
        name: "setra".into(),
        model: CodeModel::Setra { class, added_mass },
    }
}

fn only(s: &Scenario, code: CodeCase) -> Sheet {
    sheet(s, Some(0), &code).expect("solves")
}

/// The governing value of `method` at point `p` of the first response.
fn governing(sheet: &Sheet, method: Method, p: &str) -> f64 {
    let g = sheet
        .governing
        .iter()
        .find(|g| g.method == method && g.response == 0)
        .expect("the method ran");
    let point = g.points.iter().find(|x| x.name == p).expect("the point");
    point.peak_accel.expect("a required line")
}

/// The line of `mode` 0 in `framework` with this hypothesis and load case.
fn line(sheet: &Sheet, framework: Framework, mass: Mass, case: Option<u8>) -> &LoadLine {
    sheet
        .lines
        .iter()
        .find(|l| l.framework == framework && l.mass == mass && l.load_case == case)
        .expect("the line")
}

fn accel(line: &LoadLine, method: Method, p: &str) -> Accel {
    let r = line
        .results
        .iter()
        .find(|r| r.method == method)
        .expect("method");
    r.points
        .iter()
        .find(|x| x.name == p)
        .expect("point")
        .peak_accel
}

fn relative(x: f64, reference: f64) -> f64 {
    (x - reference) / reference
}

#[test]
fn warren_accelerations_with_the_class_crowd_as_added_mass() {
    // Sétra A.5.1.1 publishes 2.91 / 3.53 / 8.55 m/s² for classes III / II / I; the deck
    // mass 1456 kg/m is inferred (code-load-models.md).
    let s = warren_example();
    let sheets = sheets(&s).unwrap();
    let published = [(2.91, 16.8), (3.53, 21.3), (8.55, 52.6)];
    for (sheet, (a, p)) in sheets.iter().zip(published) {
        for method in Method::ALL {
            let g = governing(sheet, method, "G");
            assert!(relative(g, a).abs() < 0.01, "{}: {g} vs {a}", sheet.name);
        }
        // The governing line is the loaded deck, on ψ's plateau, and its load is published.
        let g = &sheet.governing[0].points[1];
        let l = &sheet.lines[g.line.unwrap()];
        assert_eq!((l.mass, l.required), (Mass::Loaded, true));
        let Terms::Setra(t) = l.terms else { panic!() };
        assert_eq!((t.psi, t.range), (1.0, 1));
        assert!(
            (l.load_amplitude - p).abs() < 0.05,
            "{} vs {p}",
            l.load_amplitude
        );
        // No torsion: every point and method agree.
        assert_eq!(
            governing(sheet, Method::Coupled, "C"),
            governing(sheet, Method::Bending, "G")
        );
    }
}

#[test]
fn warren_accelerations_with_the_full_70_kg_per_square_metre() {
    // code-load-models.md: 2.73 / 3.46 / 8.55 m/s² with the default added mass.
    let s = warren();
    for (class, a) in [
        (SetraClass::III, 2.73),
        (SetraClass::II, 3.46),
        (SetraClass::I, 8.55),
    ] {
        let sheet = only(&s, setra(class, AddedMass::PerArea(70.0)));
        let g = governing(&sheet, Method::Coupled, "G");
        assert!(relative(g, a).abs() < 0.01, "class {class:?}: {g} vs {a}");
    }
}

#[test]
fn the_stiffened_variant_scales_with_psi() {
    // Sétra Fig. A.5.3: 0.55 m/s² (class II, ψ = 0.16) and 1.78 m/s² (class I, ψ = 0.21),
    // which follow from the ψ = 1 values as 3.53 × 0.16 and 8.55 × 0.21. Put the loaded
    // frequency where ψ has these values: f = 2.6 − 0.5 ψ on the falling limb of Fig. 2.3.
    for (class, psi, published) in [(SetraClass::II, 0.16, 0.55), (SetraClass::I, 0.21, 1.78)] {
        let flat = only(&warren(), setra(class, AddedMass::Class));
        let at_one = line(
            &flat,
            Framework::Coupled,
            Mass::Loaded,
            Some(setra::cases(class)[0]),
        );
        let ratio = at_one.frequency_hz / flat.lines[0].frequency_hz;
        let s = warren_at((2.6 - 0.5 * psi) / ratio);
        let sheet = only(&s, setra(class, AddedMass::Class));
        let l = line(
            &sheet,
            Framework::Coupled,
            Mass::Loaded,
            Some(setra::cases(class)[0]),
        );
        let Terms::Setra(t) = l.terms else { panic!() };
        assert!((t.psi - psi).abs() < 1e-9, "ψ = {}", t.psi);
        // The acceleration is ψ times that on the plateau, exactly (same mass, same shape).
        let a = accel(l, Method::Coupled, "G").value().unwrap();
        let flat_a = accel(at_one, Method::Coupled, "G").value().unwrap();
        assert!(relative(a, psi * flat_a).abs() < 1e-12);
        assert!(relative(a, published).abs() < 0.03, "{a} vs {published}");
        // The line is required (range 2 on the loaded deck) and governs.
        assert!(l.required);
        assert!((governing(&sheet, Method::Coupled, "G") - a).abs() < 1e-12 * a);
    }
}

#[test]
fn simply_supported_closed_form_on_a_fine_mesh() {
    // Uniform deck m, sine mode, walkway b: F* = p b 2L/π, M = mL/2, so the resonant peak at
    // midspan is a = 2 p b/(π ξ m).
    let (m, b, xi) = (1456.0, 2.5, 0.006);
    let mut deck = uniform_deck(38.85, 401, m, m * 1.0, (-1.45, 1.45));
    deck.walkway_width = Some(b);
    let mode = sine_mode(&deck, 2.0, xi, 0.0);
    let mut s = crate::solve::testing::scenario(
        deck,
        vec![mode],
        vec![],
        analysis(200, &[("G", 0.0)], 0.005),
    )
    .into_inner();
    s.cases
        .push(LoadCase::Code(setra(SetraClass::II, AddedMass::None)));
    let sheet = only(&s, setra(SetraClass::II, AddedMass::None));
    let l = line(&sheet, Framework::Bending, Mass::Empty, Some(1));
    let closed = 2.0 * l.load_amplitude * b / (std::f64::consts::PI * xi * m);
    let a = accel(l, Method::Bending, "G").value().unwrap();
    assert!(
        relative(a, closed).abs() < 1e-3,
        "{a} vs {closed}: {}",
        relative(a, closed)
    );
}

#[test]
fn the_steady_state_is_the_limit_of_the_time_domain_response() {
    // Integrating the modal oscillator under F* cos(2πf t)/M from rest gives F*/(2ξM) once
    // the free vibration has died out (e^{−ξωt} < 1e-12 after 360 s here).
    let s = warren_example();
    let sheets = sheets(&s).unwrap();
    let l = line(&sheets[2], Framework::Coupled, Mass::Loaded, Some(2));
    let damping = s.modes[0].damping;
    let osc = Oscillator {
        omega: std::f64::consts::TAU * l.frequency_hz,
        damping,
    };
    let peak = harmonic::peak_acceleration(
        osc,
        osc.omega,
        &[Piece {
            duration: 360.0,
            amplitude: [l.modal_force / l.modal_mass_kg, 0.0, 0.0],
        }],
    );
    assert!(
        relative(peak, l.modal_accel).abs() < 1e-6,
        "{peak} vs {}",
        l.modal_accel
    );
}

#[test]
fn hivoss_tc3_and_tc4_are_setra_iii_case_1_and_i_case_2_on_the_plateau() {
    // Same densities (0.5 and 1.0 ped/m²), same N_eq formulas, same 280 N, ψ = 1 in both, and
    // the 70 kg per pedestrian of both (above HIVOSS's 5 % here).
    let s = warren_at(2.0);
    for (traffic, class, case) in [
        (TrafficClass::TC3, SetraClass::III, 1),
        (TrafficClass::TC4, SetraClass::I, 2),
    ] {
        let h = only(
            &s,
            CodeCase {
                name: "h".into(),
                model: CodeModel::Hivoss { traffic },
            },
        );
        let se = only(&s, setra(class, AddedMass::Class));
        for framework in [Framework::Bending, Framework::Coupled] {
            let a = line(&h, framework, Mass::Loaded, None);
            let b = line(&se, framework, Mass::Loaded, Some(case));
            assert_eq!(a.frequency_hz, b.frequency_hz);
            let Terms::Hivoss(t) = a.terms else { panic!() };
            assert_eq!(t.psi, 1.0);
            assert!(relative(a.load_amplitude, b.load_amplitude).abs() < 1e-12);
            assert!(relative(a.modal_accel, b.modal_accel).abs() < 1e-12);
            for (x, y) in a.results.iter().zip(&b.results) {
                for (p, q) in x.points.iter().zip(&y.points) {
                    assert_eq!(p.peak_accel, q.peak_accel);
                }
            }
        }
    }
}

/// A 30 m span, walkway 2.4 m on a 3 m deck (G on the centreline), with `mode` given by
/// (φ_w, φ_θ) as functions of ξ = x/L, analysed at midspan at A, G, C.
fn span(frequency: f64, shape: impl Fn(f64) -> (f64, f64)) -> Scenario {
    span_with_edges((-1.5, 1.5), frequency, shape)
}

fn span_with_edges(
    (a, c): (f64, f64),
    frequency: f64,
    shape: impl Fn(f64) -> (f64, f64),
) -> Scenario {
    let mut deck = uniform_deck(30.0, 61, 2000.0, 2000.0 * 0.8, (a, c));
    deck.walkway_width = Some(2.4);
    let mut mode = sine_mode(&deck, frequency, 0.01, 0.0);
    for (k, s) in deck.sections.iter().enumerate() {
        (mode.phi_w[k], mode.phi_theta[k]) = shape(s.station / 30.0);
    }
    crate::solve::testing::scenario(
        deck,
        vec![mode],
        vec![],
        analysis(30, &[("A", a), ("G", 0.0), ("C", c)], 0.005),
    )
    .into_inner()
}

#[test]
fn a_pure_torsion_mode_is_loaded_and_seen_only_by_the_coupled_method() {
    let s = span(1.9, |x| (0.0, 0.4 * (std::f64::consts::PI * x).sin()));
    let sheet = only(&s, setra(SetraClass::II, AddedMass::PerArea(70.0)));
    let coupled = line(&sheet, Framework::Coupled, Mass::Empty, Some(1));
    let points = &coupled.results[0].points;
    let (a, g, c) = (&points[0], &points[1], &points[2]);
    assert_eq!(g.peak_accel, Accel::Value(0.0));
    assert_eq!(a.ordinate, -c.ordinate);
    assert_eq!(a.peak_accel, c.peak_accel);
    assert!(a.peak_accel.value().unwrap() > 0.1);
    // The sign follows φ across the width: F* = p ∫∫|y φ_θ| = p (b²/4) ∫ φ_θ dx.
    let integral: f64 = s.modes[0]
        .phi_theta
        .windows(2)
        .map(|w| 0.25 * (w[0] + w[1]))
        .sum();
    let expected = coupled.load_amplitude * 2.4 * 2.4 / 4.0 * integral;
    assert!(relative(coupled.modal_force, expected).abs() < 1e-12);
    // Bending reports zero; factors are undefined, and say why.
    let bending = line(&sheet, Framework::Bending, Mass::Empty, Some(1));
    for p in ["A", "G", "C"] {
        assert_eq!(accel(bending, Method::Bending, p), Accel::Value(0.0));
        assert_eq!(
            accel(bending, Method::Factors, p),
            Accel::Undefined {
                undefined: Undefined::PureTorsion
            }
        );
    }
    assert_eq!(governing(&sheet, Method::Bending, "C"), 0.0);
    let factors = sheet
        .governing
        .iter()
        .find(|g| g.method == Method::Factors)
        .unwrap();
    assert!(factors.points[2].peak_accel.is_none() && !factors.points[2].undefined.is_empty());
}

#[test]
fn every_guide_sees_a_pure_torsion_mode_only_by_the_coupled_method() {
    // φ_w = 0: in every guide's load model, zero at G, equal and opposite at edges
    // symmetric about G (φ = e φ_θ), and the bending-only method reporting zero.
    let s = span(1.9, |x| (0.0, 0.4 * (std::f64::consts::PI * x).sin()));
    for code in every_model() {
        let sheet = only(&s, code);
        let mut loaded = false;
        for l in &sheet.lines {
            for r in &l.results {
                let [a, g, c] = &r.points[..] else {
                    panic!("A, G, C")
                };
                let values = [a, g, c].map(|p| p.peak_accel.value());
                match r.method {
                    Method::Coupled => {
                        assert_eq!(values[1], Some(0.0), "{} G", sheet.model);
                        assert_eq!(a.ordinate, -c.ordinate, "{}", sheet.model);
                        assert!(a.ordinate != 0.0);
                        assert_eq!(values[0], values[2], "{}", sheet.model);
                        loaded |= l.required && values[0].is_some_and(|v| v > 0.01);
                    }
                    Method::Bending => {
                        assert_eq!(values, [Some(0.0); 3], "{} bending", sheet.model)
                    }
                    // Undefined under a load; with no load every method gives 0.
                    Method::Factors if l.load_amplitude == 0.0 => {
                        assert_eq!(values, [Some(0.0); 3], "{} factors", sheet.model)
                    }
                    Method::Factors => {
                        assert!(
                            values.iter().all(Option::is_none),
                            "{} factors",
                            sheet.model
                        )
                    }
                }
            }
        }
        assert!(
            loaded,
            "{}: a required coupled line moves the edges",
            sheet.model
        );
        assert_eq!(
            governing(&sheet, Method::Bending, "A"),
            0.0,
            "{}",
            sheet.model
        );
        assert_eq!(
            governing(&sheet, Method::Bending, "C"),
            0.0,
            "{}",
            sheet.model
        );
    }
}

/// Every case a sheet can be made of, on `s`.
fn every_model() -> Vec<CodeCase> {
    let model = |model| CodeCase {
        name: "c".into(),
        model,
    };
    vec![
        model(CodeModel::Setra {
            class: SetraClass::I,
            added_mass: AddedMass::PerArea(70.0),
        }),
        model(CodeModel::Hivoss {
            traffic: TrafficClass::TC2,
        }),
        model(CodeModel::UknaGroup {
            group: Group::Walkers,
            class: UknaClass::C,
            path: None,
        }),
        model(CodeModel::UknaGroup {
            group: Group::Joggers,
            class: UknaClass::D,
            path: Some(Path::Along {
                line: DeckLine::C,
                inset: 0.2,
            }),
        }),
        model(CodeModel::UknaCrowd {
            class: UknaClass::D,
        }),
    ]
}

#[test]
fn accelerations_do_not_depend_on_the_normalisation_of_the_mode() {
    // A coupled mode that changes sign along the span and across the width.
    let shape = |x: f64| {
        let w = (2.0 * std::f64::consts::PI * x).sin() + 0.3 * (std::f64::consts::PI * x).sin();
        (w, 0.5 * (std::f64::consts::PI * x).sin() - 0.2)
    };
    let s = span(2.05, shape);
    let mut scaled = s.clone();
    let mode = &mut scaled.modes[0];
    for p in mode.phi_w.iter_mut().chain(&mut mode.phi_theta) {
        *p *= -3.7;
    }
    for code in every_model() {
        let (a, b) = (only(&s, code.clone()), only(&scaled, code));
        for (x, y) in a.lines.iter().zip(&b.lines) {
            assert!(relative(y.modal_mass_kg, 3.7 * 3.7 * x.modal_mass_kg).abs() < 1e-12);
            for (p, q) in x
                .results
                .iter()
                .flat_map(|r| &r.points)
                .zip(y.results.iter().flat_map(|r| &r.points))
            {
                let (p, q) = (p.peak_accel.value().unwrap(), q.peak_accel.value().unwrap());
                assert!(
                    (p - q).abs() <= 1e-12 * p.max(1e-300),
                    "{} {p} vs {q}",
                    a.model
                );
            }
        }
    }
}

#[test]
fn ukna_walkers_on_a_long_span_approach_the_steady_state() {
    // Crossing a long span at 1.7 m/s, the force's envelope |φ| changes slowly against the
    // decay time 1/(ξω), so the peak tends to the steady state at the crest,
    // F max|φ|/(2ξM); the gap closes as (v/(ξωL))², a quarter per doubling of L.
    let gap = |length: f64| {
        let deck = uniform_deck(length, 201, 2000.0, 1600.0, (-1.5, 1.5));
        let mode = sine_mode(&deck, 2.0, 0.01, 0.0);
        let mut s = crate::solve::testing::scenario(
            deck,
            vec![mode],
            vec![],
            analysis(100, &[("G", 0.0)], 0.005),
        )
        .into_inner();
        s.analysis.methods = vec![Method::Coupled];
        let sheet = only(
            &s,
            CodeCase {
                name: "w".into(),
                model: CodeModel::UknaGroup {
                    group: Group::Walkers,
                    class: UknaClass::B,
                    path: Some(Path::Along {
                        line: DeckLine::G,
                        inset: 0.0,
                    }),
                },
            },
        );
        let l = &sheet.lines[0];
        let limit = steady_state(l.modal_force, 0.01, l.modal_mass_kg);
        assert!(l.modal_accel < limit);
        relative(l.modal_accel, limit)
    };
    let (short, long) = (gap(500.0), gap(1000.0));
    assert!(long.abs() < 2e-3, "{long}");
    assert!((short / long - 4.0).abs() < 0.2, "{short} / {long}");
}

#[test]
fn factors_are_exact_where_the_rotation_is_proportional_to_the_bending() {
    // With φ_θ = c φ_w and the field of one sign across the walkway, the coupled modal force
    // is the bending one × (1 + c d) (d the walkway centreline's or the walking line's
    // offset), the same in time, so Eq. (18)–(19) give the coupled response exactly: on the
    // empty deck of an area load, and for the UK NA group on a line of constant offset.
    let pi = std::f64::consts::PI;
    let s = span_with_edges((-1.2, 1.8), 2.3, |x| {
        ((pi * x).sin(), 0.12 * (pi * x).sin())
    });
    let walkers = CodeCase {
        name: "w".into(),
        model: CodeModel::UknaGroup {
            group: Group::Walkers,
            class: UknaClass::D,
            path: Some(Path::Offset(0.8)),
        },
    };
    for (code, mass) in [
        (setra(SetraClass::II, AddedMass::PerArea(70.0)), Mass::Empty),
        (walkers, Mass::Empty),
    ] {
        let sheet = only(&s, code);
        let case = sheet.lines[0].load_case;
        let bending = line(&sheet, Framework::Bending, mass, case);
        let coupled = line(&sheet, Framework::Coupled, mass, case);
        for p in ["A", "G", "C"] {
            let f = accel(bending, Method::Factors, p).value().unwrap();
            let c = accel(coupled, Method::Coupled, p).value().unwrap();
            assert!(
                relative(f, c).abs() < 1e-9,
                "{} at {p}: {f} vs {c}",
                sheet.model
            );
        }
    }
}

/// A damper at section `section` and `offset` from G: `mass` kg, or Den Hartog's optimum for
/// mode 0 with mass ratio `mu` on its coupled effective mass there when `mass` is `None`.
fn with_damper(mut s: Scenario, section: usize, offset: f64, mu: f64) -> Scenario {
    use crate::solve::attached::{Framework as Seen, Place, tuning};
    let at = Place {
        station: s.deck.sections[section].station,
        lateral: offset,
    };
    let effective =
        tuning::effective_mass(Seen::Coupled, &s.deck, &s.modes[0], at).expect("not a node");
    let (frequency, damping) = crate::model::den_hartog(s.modes[0].frequency, mu);
    s.dampers.push(crate::model::Damper {
        name: "tmd".into(),
        section,
        offset,
        mass: mu * effective,
        frequency,
        damping,
        tuning: None,
    });
    s
}

/// The point `p` of `method` in `results`.
fn point<'r>(results: &'r [MethodResult], method: Method, p: &str) -> &'r PointAccel {
    let r = results.iter().find(|r| r.method == method).expect("method");
    r.points.iter().find(|x| x.name == p).expect("point")
}

#[test]
fn without_dampers_the_frequency_domain_solve_is_the_guides_formula() {
    // Z(ω) u = e_j on the bare structure (and with a damper of zero mass, which is left
    // out) at the line's own frequency is F*/(2ξM) |φ(P)| to rounding, for every area line
    // of every guide, both frameworks and both hypotheses.
    let mut s = warren_at(1.9);
    s.modes[0] = sine_mode(&s.deck, 1.9, 0.006, 0.08);
    s.cases = vec![
        LoadCase::Code(setra(SetraClass::II, AddedMass::Class)),
        LoadCase::Code(CodeCase {
            name: "tc5".into(),
            model: CodeModel::Hivoss {
                traffic: TrafficClass::TC5,
            },
        }),
        LoadCase::Code(CodeCase {
            name: "uk".into(),
            model: CodeModel::UknaCrowd {
                class: UknaClass::C,
            },
        }),
    ];
    let mut zero = s.clone();
    zero.dampers.push(crate::model::Damper {
        name: "none".into(),
        section: 20,
        offset: 1.0,
        mass: 0.0,
        frequency: 1.9,
        damping: 0.08,
        tuning: None,
    });
    assert_eq!(sheets(&zero).unwrap(), sheets(&s).unwrap());
    let cx = Context::new(&zero);
    assert!(cx.dampers.is_empty());
    let fixed = crate::solve::attached::jobs::dampers(&zero);
    let mut checked = 0;
    for sheet in sheets(&s).unwrap() {
        for l in sheet.lines.iter().filter(|l| l.modal_force > 0.0) {
            let field = cx.field(l.mode, l.framework);
            let per_area = l.added_modal_mass_kg / field.field.square;
            let structure = damped::Structure::new(&cx, l.framework, per_area, &fixed);
            for r in l.results.iter().filter(|r| r.method != Method::Factors) {
                let outputs: Vec<damped::Output> = (r.points.iter())
                    .map(|p| {
                        let m = &s.modes[0];
                        let theta = if l.framework == Framework::Coupled {
                            m.phi_theta[r.section]
                        } else {
                            0.0
                        };
                        damped::Output::Point(vec![m.phi_w[r.section] + p.e * theta])
                    })
                    .collect();
                let unit = structure.at(l.mode, l.frequency_hz, &outputs);
                for (p, u) in r.points.iter().zip(unit) {
                    let guide = p.peak_accel.value().unwrap();
                    assert!(
                        relative(u * l.modal_force, guide).abs() < 1e-12,
                        "{}: {} vs {guide}",
                        sheet.name,
                        u * l.modal_force
                    );
                    checked += 1;
                }
            }
        }
    }
    assert!(checked >= 24, "{checked}");
}

#[test]
fn the_band_maximum_of_the_bare_structure_is_the_accelerance_peak() {
    // max_ω ω²/(M |ω_n² − ω² + 2iξω_nω|) = 1/(2ξM √(1 − ξ²)), at ω_n/√(1 − 2ξ²): at least the
    // guide's value at ω_n, and above it by 1/√(1 − ξ²) only.
    let s = warren_at(1.9);
    let cx = Context::new(&s);
    let xi = s.modes[0].damping;
    let structure = damped::Structure::new(&cx, Framework::Coupled, 0.0, &[]);
    let outputs = [damped::Output::Point(vec![1.0])];
    let band = Curve::SetraFirst.band(1.9);
    assert!(
        (band.0 - 1.0).abs() < 1e-12 && (band.1 - 2.6).abs() < 1e-12,
        "{band:?}"
    );
    let peak = structure.peaks(0, band, 1.9, &outputs)[0];
    let guide = structure.at(0, 1.9, &outputs)[0];
    let mass = cx.field(0, Framework::Coupled).modal_mass;
    assert!(relative(guide, 1.0 / (2.0 * xi * mass)).abs() < 1e-13);
    assert!(peak.value >= guide);
    let expected = 1.0 / (2.0 * xi * mass * (1.0 - xi * xi).sqrt());
    assert!(
        relative(peak.value, expected).abs() < 1e-12,
        "{peak:?} vs {expected}"
    );
    let at = 1.9 / (1.0 - 2.0 * xi * xi).sqrt();
    assert!((peak.frequency_hz - at).abs() < 1e-6, "{peak:?} vs {at}");
}

#[test]
fn a_den_hartog_damper_brings_the_peak_to_the_fixed_points() {
    // An SDOF (one sine mode) under Sétra's case 1 on ψ's plateau, with a TMD
    // at midspan tuned by Den Hartog's rule: the bare resonance F*/(2ξM) falls to the height
    // of the fixed points, √(1 + 2/μ) times the static response, in acceleration ω² times it
    // at the upper fixed point: (ω₂/ω)² √(1 + 2/μ) F*/M (within 1 %).
    use crate::solve::attached::tuning;
    // Brock's damping flattens the *displacement* curve at the fixed points; the acceleration
    // ω²|X| still rises through the upper one, so its maximum lies a little beyond it, by
    // −0.12, +0.26, +0.97 % at μ = 0.5, 1, 2 % and +3.3 % at μ = 5 % (kept within 5 %).
    for mu in [0.005, 0.01, 0.02, 0.05] {
        let mut s = warren_at(1.9);
        s.modes[0].damping = 0.0001;
        // ξ = 0.01 %, small beside the damper's: the fixed points are those of an undamped
        // structure.
        let s = with_damper(s, 20, 0.0, mu);
        let sheet = only(&s, setra(SetraClass::II, AddedMass::None));
        for framework in [Framework::Bending, Framework::Coupled] {
            let l = line(&sheet, framework, Mass::Empty, Some(1));
            let method = match framework {
                Framework::Bending => Method::Bending,
                Framework::Coupled => Method::Coupled,
            };
            let with = point(&l.results, method, "G");
            let without = point(l.without.as_ref().unwrap(), method, "G");
            let mass = l.modal_mass_kg;
            let bare = without.peak_accel.value().unwrap();
            assert!(relative(bare, l.modal_force / (2.0 * 0.0001 * mass)).abs() < 1e-12);
            let (_, upper) = tuning::fixed_point_frequencies(mu);
            let expected =
                upper * upper * tuning::fixed_point_amplification(mu) * l.modal_force / mass;
            let got = with.peak_accel.value().unwrap();
            assert!(
                relative(got, expected).abs() < if mu <= 0.02 { 0.01 } else { 0.05 },
                "μ {mu}: {got} vs {expected}"
            );
            // It governs near the upper fixed point, inside the band of Fig. 2.3.
            let f = with.forcing_hz.unwrap();
            assert!(relative(f, 1.9 * upper).abs() < 0.02, "{f}");
            let [lo, hi] = l.forcing_band_hz.unwrap();
            assert!((lo - 1.0).abs() < 1e-12 && (hi - 2.6).abs() < 1e-12);
            // At the guide's frequency, the bare mode's, the damped structure is lower still.
            assert!(got < 0.1 * bare);
            // The damper's stroke and force: the force on the deck is its mass times its
            // acceleration, m ω² |z|; in any case positive and finite.
            let d = &l.dampers[0];
            assert!(d.stroke_m > 0.0 && d.force_n > 0.0 && d.force_n.is_finite());
        }
        // The factors do not apply with a damper: no line gives them, nothing governs for
        // them, and the bare sheet keeps them.
        assert!(
            sheet
                .lines
                .iter()
                .flat_map(|l| &l.results)
                .all(|r| r.method != Method::Factors)
        );
        assert_eq!(
            sheet.governing.iter().map(|g| g.method).collect::<Vec<_>>(),
            [Method::Bending, Method::Coupled]
        );
        assert!(
            sheet
                .governing
                .iter()
                .flat_map(|g| &g.points)
                .all(|p| p.peak_accel.is_some())
        );
        let without = sheet.without.as_ref().unwrap();
        assert_eq!(without.len(), 3);
        assert!(
            without
                .iter()
                .flat_map(|g| &g.points)
                .all(|p| p.peak_accel.is_some())
        );
    }
}

#[test]
fn the_damped_response_matches_the_time_domain_systems_frequency_response() {
    // One coupled mode with torsion and a damper off G: the accelerance of
    // `attached::System::frf` (first-order state space, point force at the damper) is ψ(from)
    // times the response per unit modal force here, at every frequency.
    use crate::solve::attached::{Framework as Seen, Place, System};
    let mut s = warren_at(1.9);
    s.modes[0] = sine_mode(&s.deck, 1.9, 0.006, 0.1);
    let s = with_damper(s, 20, 1.2, 0.03);
    let cx = Context::new(&s);
    let fixed = crate::solve::attached::jobs::dampers(&s);
    let structure = damped::Structure::new(&cx, Framework::Coupled, 0.0, &fixed);
    let system = System::new(Seen::Coupled, &s.deck, &s.modes, &fixed);
    let at = |lateral| Place {
        station: s.deck.sections[20].station,
        lateral,
    };
    let from = Seen::Coupled.shape(&s.deck, &s.modes[0], at(1.2));
    let to = Seen::Coupled.shape(&s.deck, &s.modes[0], at(-1.45));
    let frequencies = [1.2, 1.7, 1.8, 1.9, 2.0, 2.3];
    let reference = system.frf(at(1.2), at(-1.45), &frequencies);
    for (f, h) in frequencies.iter().zip(reference) {
        let here = structure.at(0, *f, &[damped::Output::Point(vec![to])])[0] * from.abs();
        assert!(
            relative(here, h.norm()).abs() < 1e-9,
            "{f}: {here} vs {}",
            h.norm()
        );
    }
}

/// The UK NA walkers of class C along G.
fn ukna_walkers_along_g() -> CodeCase {
    CodeCase {
        name: "walkers".into(),
        model: CodeModel::UknaGroup {
            group: Group::Walkers,
            class: UknaClass::C,
            path: Some(Path::Along {
                line: DeckLine::G,
                inset: 0.0,
            }),
        },
    }
}

#[test]
fn the_crossing_in_time_converges_to_the_exact_single_mode_value() {
    // One mode, nothing attached: the crossing integrated on the uniform grid against
    // `ukna::unit_crossing`, exact for the quadratic |φ| pieces. The only error is the linear
    // interpolation of sin(ωt)|φ|, second order: a quarter per halving of the step.
    use crate::solve::attached::{Framework as Seen, System};
    let s = warren_at(1.9);
    let (deck, mode) = (&s.deck, &s.modes[0]);
    let zeros = vec![0.0; deck.sections.len()];
    let stretches = field::along(deck, &zeros, &mode.phi_w, &zeros);
    let speed = ukna::speed(Group::Walkers);
    let osc = Oscillator {
        omega: mode.omega(),
        damping: mode.damping,
    };
    let exact = ukna::unit_crossing(&stretches, osc, speed);
    let system = System::new(Seen::Bending, deck, &s.modes, &[]);
    // Amplitude M: a unit force per unit modal mass, read at a point of unit shape.
    let shapes = [vec![vec![1.0]]];
    let error = |steps: f64| {
        let walk = crossing::Walk {
            mode: 0,
            stretches: &stretches,
            speed,
            amplitude: system.masses[0],
        };
        let peaks =
            crossing::crossing(&system, &walk, mode.omega(), &shapes, steps).expect("finite");
        relative(peaks.points[0][0], exact)
    };
    let (e16, e32, e64) = (error(16.0), error(32.0), error(64.0));
    assert!((e16 / e32 - 4.0).abs() < 0.3, "{e16} / {e32}");
    assert!((e32 / e64 - 4.0).abs() < 0.3, "{e32} / {e64}");
    assert!(e64.abs() < 1e-3, "{e64}");
}

/// The peak at G of the line of `framework` with the dampers, and without.
fn with_and_without_at_g(sheet: &Sheet, framework: Framework) -> (f64, f64) {
    let l = line(sheet, framework, Mass::Empty, None);
    let method = match framework {
        Framework::Bending => Method::Bending,
        Framework::Coupled => Method::Coupled,
    };
    let value = |results: &[MethodResult]| point(results, method, "G").peak_accel.value().unwrap();
    (value(&l.results), value(l.without.as_ref().unwrap()))
}

#[test]
fn a_light_damper_leaves_the_crossing_as_on_the_bare_structure() {
    // A Den Hartog damper of vanishing mass ratio: the crossing with it tends to the bare
    // mode's exact value, but for the grid's interpolation error −(2π/64)²/12 (see the test
    // above), the gap shrinking with μ (−9.6, −1.4, −0.22, −0.09 % at μ = 10⁻⁴ … 10⁻⁷).
    let interpolation = -(std::f64::consts::TAU / crossing::STEPS_PER_PERIOD).powi(2) / 12.0;
    let mut last = [f64::INFINITY; 2];
    for mu in [1e-4, 1e-5, 1e-6, 1e-7] {
        let s = with_damper(warren_at(1.9), 20, 0.0, mu);
        let sheet = only(&s, ukna_walkers_along_g());
        for (i, framework) in [Framework::Bending, Framework::Coupled]
            .into_iter()
            .enumerate()
        {
            let (with, without) = with_and_without_at_g(&sheet, framework);
            let gap = relative(with, without);
            assert!(gap < 0.0 && gap.abs() < last[i], "μ {mu}: {gap}");
            last[i] = gap.abs();
        }
    }
    assert!(
        last.iter().all(|g| (g + interpolation).abs() < 2e-4),
        "{last:?} vs {interpolation}"
    );
}

#[test]
fn a_den_hartog_damper_cuts_the_crossing_below_the_fixed_points() {
    // ξ = 0.5 %, a Den Hartog damper at midspan: the bare crossing peaks at 0.90 m/s² at G
    // (the steady state F*/(2ξM) would be 1.76). With the damper, the structure's
    // steady state is at most the fixed points' height (ω₂/ω)² √(1 + 2/μ) F*/M (see
    // `a_den_hartog_damper_brings_the_peak_to_the_fixed_points`); the 23 s crossing, long
    // against the damped structure's decay, comes within 20 % of it (85, 90, 97 % at μ = 1,
    // 2, 5 %), a quarter of the bare value or less.
    use crate::solve::attached::tuning;
    for mu in [0.01, 0.02, 0.05] {
        let mut s = warren_at(1.9);
        s.modes[0].damping = 0.005;
        let s = with_damper(s, 20, 0.0, mu);
        let sheet = only(&s, ukna_walkers_along_g());
        let l = line(&sheet, Framework::Coupled, Mass::Empty, None);
        let (with, without) = with_and_without_at_g(&sheet, Framework::Coupled);
        let (_, upper) = tuning::fixed_point_frequencies(mu);
        let bound =
            upper * upper * tuning::fixed_point_amplification(mu) * l.modal_force / l.modal_mass_kg;
        assert!(
            with < bound && with > 0.8 * bound,
            "μ {mu}: {with} vs {bound}"
        );
        assert!(with < 0.26 * without, "μ {mu}: {with} vs {without}");
        // Not at the bare mode's frequency, a trough of the damped structure.
        let f = point(&l.results, Method::Coupled, "G").forcing_hz.unwrap();
        assert!(f > 1.9 * 1.01, "{f}");
        let d = &l.dampers[0];
        assert!(d.stroke_m > 0.0 && d.force_n > 0.0 && d.force_n.is_finite());
    }
}
