//! Whole-solver tests with real numbers: closed forms, identities of the paper, convergence.

use super::results::{Factor, Metrics, Undefined};
use super::testing::{analysis, scenario, sine_mode, uniform_deck, walker};
use super::walk::walk;
use super::*;
use crate::model::{DeckLine, Method, Mode, Pacing, Path};
use crate::plan::WalkPath;
use crate::plan::plan;

fn walker_results(s: &Checked<Scenario>) -> Vec<WalkerResult> {
    run(s, &plan(s))
        .expect("solves")
        .into_iter()
        .filter_map(|r| match r {
            JobResult::Walker(w) => Some(w),
            JobResult::Crowd(_) | JobResult::Code(_) => None,
        })
        .collect()
}

fn metrics_of(w: &WalkerResult, method: Method, point: &str) -> Metrics {
    let result = w
        .analysed
        .results
        .iter()
        .find(|r| r.method == method)
        .expect("method ran");
    result
        .points
        .iter()
        .find(|p| p.name == point)
        .and_then(|p| p.metrics)
        .expect("point has metrics")
}

fn assert_close(x: f64, y: f64, tol: f64, what: &str) {
    assert!(
        (x - y).abs() <= tol * y.abs().max(x.abs()),
        "{what}: {x} vs {y} (rel {:.3e})",
        (x - y).abs() / y.abs()
    );
}

fn assert_metrics_close(x: Metrics, y: Metrics, tol: f64, what: &str) {
    assert_close(
        x.peak_accel,
        y.peak_accel,
        tol,
        &format!("{what} peak accel"),
    );
    assert_close(x.rms_accel, y.rms_accel, tol, &format!("{what} rms accel"));
    assert_close(
        x.peak_velocity,
        y.peak_velocity,
        tol,
        &format!("{what} peak velocity"),
    );
    assert_close(
        x.peak_displacement,
        y.peak_displacement,
        tol,
        &format!("{what} peak displ."),
    );
}

/// A 40 m span at 3.38 Hz with torsion, edges A = −1.8 m and C = +2.2 m.
fn span(torsion: f64) -> (crate::model::Deck, Mode) {
    let deck = uniform_deck(40.0, 21, 1000.0, 1500.0, (-1.8, 2.2));
    let mode = sine_mode(&deck, 3.38, 0.005, torsion);
    (deck, mode)
}

const POINTS: [(&str, f64); 3] = [("A", -1.8), ("G", 0.0), ("C", 2.2)];

#[test]
fn paper_walker_paces_at_1_91_hz_with_0_70_m_steps() {
    let (deck, _) = span(0.0);
    let w = walker(
        &deck,
        "w",
        65.0,
        1.34,
        Path::Along {
            line: DeckLine::C,
            inset: 0.0,
        },
    );
    let walk = walk(&deck, &w, &WalkPath::Offset(0.0));
    assert_eq!((walk.gait.pacing * 100.0).round() / 100.0, 1.91);
    assert_eq!((walk.step_length * 100.0).round() / 100.0, 0.70);
    assert!(!walk.gait.dlf.extrapolated);
}

#[test]
fn walk_lands_every_step_length_and_period_and_records_two_seconds_after_toe_off() {
    let (deck, _) = span(0.0);
    let mut w = walker(&deck, "w", 70.0, 1.5, Path::Offset(0.4));
    w.pacing = Pacing::Given(2.0); // l_s = 0.75 m: 40 m / 0.75 = 53.3 → 54 footfalls
    let walk = walk(&deck, &w, &WalkPath::Offset(0.4));
    assert_eq!(walk.footfalls.len(), 54);
    for (i, f) in walk.footfalls.iter().enumerate() {
        assert_close(f.time, i as f64 * 0.5, 1e-15, "heel strike time");
        assert_close(
            f.station + 1e-300,
            i as f64 * 0.75 + 1e-300,
            1e-14,
            "station",
        );
        assert_eq!(f.arm, 0.4);
        assert_eq!(f.weight, 70.0 * 9.81);
    }
    assert_close(
        walk.duration,
        53.0 * 0.5 + 0.5 / 0.76 + 2.0,
        1e-15,
        "record",
    );

    // A footfall exactly on the end station still lands: 40 m / 0.8 m = 50 steps, 51 feet.
    w.speed = 1.6;
    assert_eq!(walk_of(&deck, &w).footfalls.len(), 51);
}

fn walk_of(deck: &crate::model::Deck, w: &crate::model::Pedestrian) -> walk::Walk {
    walk(deck, w, &WalkPath::Offset(0.0))
}

#[test]
fn walk_arms_follow_interpolated_edges_inset_and_alternating_step_width() {
    let mut deck = uniform_deck(10.0, 3, 1000.0, 1000.0, (-1.5, 1.5));
    deck.sections[1].c = 2.5; // C widens to 2.5 m at 5 m
    deck.sections[1].a = -1.0;
    let mut w = walker(&deck, "w", 60.0, 1.0, Path::Offset(0.0));
    w.pacing = Pacing::Given(2.0); // l_s = 0.5 m
    w.step_width = 0.3;
    let along_c = WalkPath::Along {
        line: DeckLine::C,
        inset: 0.2,
    };
    let walk = walk(&deck, &w, &along_c);
    // Footfall 3 at 1.5 m: C = 1.5 + 0.3 · 1.0 = 1.8, inset 0.2, second foot side… i = 3 is
    // odd, so −0.15.
    let f3 = walk.footfalls[3];
    assert_close(f3.station, 1.5, 1e-15, "station");
    assert_close(f3.arm, 1.8 - 0.2 - 0.15, 1e-14, "arm");
    // The first foot lands towards C.
    assert_close(walk.footfalls[0].arm, 1.5 - 0.2 + 0.15, 1e-14, "first foot");
    // Along the centreline: midway between the interpolated edges.
    let centre = WalkPath::Along {
        line: DeckLine::Centreline,
        inset: 0.0,
    };
    assert_close(
        centre.lateral(&deck, 7.5),
        0.5 * (-1.25 + 2.0),
        1e-15,
        "centreline",
    );
    // Along A, an inset larger than the half width stops at the centreline.
    let a = WalkPath::Along {
        line: DeckLine::A,
        inset: 5.0,
    };
    assert_close(
        a.lateral(&deck, 5.0),
        0.75,
        1e-15,
        "inset stops at centreline",
    );

    // Backwards, from the last section to the first.
    w.start = 2;
    w.end = 0;
    let back = walk_of(&deck, &w);
    assert_eq!(back.footfalls.len(), 21);
    assert_close(back.footfalls[1].station, 9.5, 1e-15, "backwards");
    assert_eq!(back.footfalls[20].station, 0.0);
}

#[test]
fn the_corner_grid_of_a_steady_walker_has_few_distinct_steps() {
    let (deck, mode) = span(0.1);
    let w = walker(&deck, "w", 65.0, 1.34, Path::Offset(1.0));
    let walk = walk(&deck, &w, &WalkPath::Offset(1.0));
    let an = analysis(10, &POINTS, 0.005);
    let grid = grid::TimeGrid::for_footfalls(
        &walk.footfalls,
        0.0,
        walk.duration,
        frameworks::max_step(&an, &[mode]),
    );
    let mut steps: Vec<f64> = grid.runs.iter().map(|r| r.h).collect();
    steps.sort_by(f64::total_cmp);
    steps.dedup();
    // First single support, overlap, single support, last single support, free vibration.
    assert!(steps.len() <= 6, "{steps:?}");
    assert!(steps.iter().all(|&h| h <= 0.005));
    // Every heel strike and toe-off is a node.
    for f in &walk.footfalls {
        for t in [f.time, f.time + walk.gait.contact] {
            let nearest = grid.times[grid.times.partition_point(|&x| x < t - 1e-9)];
            assert!((nearest - t).abs() < 1e-9, "corner {t} on the grid");
        }
    }
}

/// The steady-state response of a mode with φ_w ≡ 1 to the periodic force of a walker at
/// pacing f_s, by Fourier series: (peak |a|, RMS of a) over one period.
fn steady_state(mode: &Mode, modal_mass: f64, weight: f64, pacing: f64) -> (f64, f64) {
    use nalgebra::Complex;
    let g = load::footfall::Gait::new(pacing);
    let (big_omega, tc) = (std::f64::consts::TAU * pacing, g.contact);
    let (w, xi) = (mode.omega(), mode.damping);
    let i = Complex::new(0.0, 1.0);
    // c_n = (1/T) ∫₀^T_c p(τ) e^{−inΩτ} dτ, with p = G Σ_k D_k sin(kπτ/T_c).
    let integral = |rate: f64| -> Complex<f64> {
        // ∫₀^T_c e^{i·rate·τ} dτ
        if rate.abs() < 1e-12 {
            Complex::new(tc, 0.0)
        } else {
            ((i * rate * tc).exp() - 1.0) / (i * rate)
        }
    };
    let harmonics = 400;
    let coefficients: Vec<Complex<f64>> = (0..=harmonics)
        .map(|n| {
            let beta = n as f64 * big_omega;
            let mut c = Complex::new(0.0, 0.0);
            for k in 1..=5 {
                let alpha = k as f64 * std::f64::consts::PI / tc;
                c += g.dlf.values[k - 1] * (integral(alpha - beta) - integral(-alpha - beta))
                    / (2.0 * i);
            }
            c * weight / g.period / modal_mass
        })
        .collect();
    // a = f − 2ξω q̇ − ω² q, with q and q̇ by series (they converge fast) and f exact.
    let samples = 8000;
    let (mut peak, mut sum) = (0.0f64, 0.0);
    for s in 0..samples {
        let t = s as f64 / samples as f64 * g.period;
        let (mut q, mut v) = (Complex::new(0.0, 0.0), Complex::new(0.0, 0.0));
        for (n, c) in coefficients.iter().enumerate() {
            let nu = n as f64 * big_omega;
            let h = 1.0 / Complex::new(w * w - nu * nu, 2.0 * xi * w * nu);
            let term = c * h * (i * nu * t).exp() * if n == 0 { 1.0 } else { 2.0 };
            q += term;
            v += term * i * nu;
        }
        let f = (g.force(weight, t) + g.force(weight, t + g.period)) / modal_mass;
        let a = f - 2.0 * xi * w * v.re - w * w * q.re;
        peak = peak.max(a.abs());
        sum += a * a;
    }
    (peak, (sum / samples as f64).sqrt())
}

#[test]
fn walker_at_resonance_on_a_long_deck_reaches_the_analytic_steady_state() {
    // A deck whose mode is a rigid translation (φ_w ≡ 1), walked at resonance long enough
    // for the start-up transient to die out (e^{−ξω·150 s} ≈ 7e-9).
    let mut deck = uniform_deck(300.0, 31, 500.0, 400.0, (-1.5, 1.5));
    for s in &mut deck.sections {
        s.mass = 4000.0;
    }
    let mode = Mode {
        name: "rigid".into(),
        frequency: 2.0,
        damping: 0.01,
        phi_w: vec![1.0; 31],
        phi_theta: vec![0.0; 31],
    };
    let modal_mass = mode.modal_mass(&deck);
    let mut w = walker(&deck, "w", 75.0, 1.4, Path::Offset(0.0));
    w.pacing = Pacing::Given(2.0);
    let (peak, rms) = steady_state(&mode, modal_mass, w.weight, 2.0);
    for (step, tol) in [(0.005, 1e-3), (0.00125, 1e-4)] {
        let s = scenario(
            deck.clone(),
            vec![mode.clone()],
            vec![w.clone()],
            analysis(15, &[("G", 0.0)], step),
        );
        let m = metrics_of(&walker_results(&s)[0], Method::Bending, "G");
        assert_close(m.peak_accel, peak, tol, &format!("peak at {step} s"));
        assert_close(m.rms_accel, rms, tol, &format!("rms at {step} s"));
    }
    // Resonance amplifies: far above the quasi-static G/M.
    assert!(peak > 20.0 * w.weight / modal_mass);
}

#[test]
fn response_is_exactly_linear_in_walker_mass() {
    let (deck, mode) = span(0.12);
    let light = walker(&deck, "light", 50.0, 1.34, Path::Offset(1.2));
    let mut heavy = light.clone();
    heavy.name = "heavy".into();
    heavy.weight *= 1.5;
    let s = scenario(
        deck,
        vec![mode],
        vec![light, heavy],
        analysis(10, &POINTS, 0.005),
    );
    let r = walker_results(&s);
    for method in Method::ALL {
        for (p, _) in POINTS {
            let (a, b) = (metrics_of(&r[0], method, p), metrics_of(&r[1], method, p));
            assert_metrics_close(b, a.scaled(1.5), 1e-12, &format!("{method:?} {p}"));
        }
    }
}

#[test]
fn factors_equal_coupled_for_a_constant_offset_and_constant_torsion_ratio() {
    let (deck, mode) = span(0.15);
    let s = scenario(
        deck,
        vec![mode],
        vec![walker(&span(0.0).0, "w", 65.0, 1.34, Path::Offset(1.7))],
        analysis(8, &POINTS, 0.005),
    );
    let r = &walker_results(&s)[0];
    for (p, e) in POINTS {
        let (f, c) = (
            metrics_of(r, Method::Factors, p),
            metrics_of(r, Method::Coupled, p),
        );
        assert_metrics_close(f, c, 1e-9, p);
        // And factors = α_tors · |α_pos| · bending at G, with Eq. (18) and (19) by hand.
        let factors = &r.analysed.factors[0].modes[0];
        let point = POINTS.iter().position(|q| q.0 == p).unwrap();
        let mode = &s.modes[0];
        let mass_ratio = mode.rotational_modal_mass(&s.deck) / mode.modal_mass(&s.deck);
        let alpha_tors = (1.0 + 0.15 * 1.7) / (1.0 + mass_ratio);
        let alpha_pos = 1.0 + 0.15 * e;
        assert_close(
            factors.alpha_tors.value().unwrap(),
            alpha_tors,
            1e-14,
            "α_tors",
        );
        assert_close(
            factors.alpha_pos[point].value().unwrap(),
            alpha_pos,
            1e-14,
            "α_pos",
        );
        let bending = metrics_of(r, Method::Bending, "G");
        assert_metrics_close(f, bending.scaled(alpha_tors * alpha_pos.abs()), 1e-12, p);
        let rel = r.analysed.results[2].points[point].vs_coupled.unwrap();
        assert!(rel.peak_accel.unwrap().abs() < 1e-9);
    }
    // The bending result is the same at every point.
    assert_eq!(
        metrics_of(r, Method::Bending, "A"),
        metrics_of(r, Method::Bending, "C")
    );
}

#[test]
fn peaks_at_the_default_step_are_within_0_2_percent_of_the_converged_value() {
    let (deck, mode) = span(0.12);
    let w = walker(&deck, "w", 65.0, 1.34, Path::Offset(2.0));
    let at = |step: f64| {
        let s = scenario(
            deck.clone(),
            vec![mode.clone()],
            vec![w.clone()],
            analysis(10, &POINTS, step),
        );
        let r = walker_results(&s);
        [
            metrics_of(&r[0], Method::Bending, "G"),
            metrics_of(&r[0], Method::Coupled, "C"),
            metrics_of(&r[0], Method::Coupled, "A"),
        ]
    };
    let steps = [0.005, 0.0025, 0.00125, 0.000625, 0.005 / 64.0];
    let results: Vec<_> = steps.iter().map(|&h| at(h)).collect();
    let converged = results.last().unwrap();
    for (k, name) in ["bending G", "coupled C", "coupled A"].iter().enumerate() {
        let errors: Vec<f64> = results
            .iter()
            .map(|r| (r[k].peak_accel - converged[k].peak_accel).abs() / converged[k].peak_accel)
            .collect();
        assert!(errors[0] < 2e-3, "{name}: {errors:?}");
        // Second order: each halving divides the error by about four.
        for pair in errors[..4].windows(2) {
            let ratio = pair[0] / pair[1];
            assert!((3.0..5.5).contains(&ratio), "{name}: {errors:?}");
        }
        let v = (results[0][k].peak_velocity - converged[k].peak_velocity).abs();
        assert!(v < 2e-3 * converged[k].peak_velocity, "{name} velocity");
        let r = (results[0][k].rms_accel - converged[k].rms_accel).abs();
        assert!(r < 2e-3 * converged[k].rms_accel, "{name} rms");
    }
}

/// The deck seen from the other side: A ↔ C negated, φ_θ negated.
fn mirrored(deck: &crate::model::Deck, mode: &Mode) -> (crate::model::Deck, Mode) {
    let mut deck = deck.clone();
    for s in &mut deck.sections {
        (s.a, s.c) = (-s.c, -s.a);
    }
    let mut mode = mode.clone();
    mode.phi_theta.iter_mut().for_each(|p| *p = -*p);
    (deck, mode)
}

#[test]
fn mirroring_the_deck_the_path_and_the_points_changes_nothing() {
    let (mut deck, mut mode) = span(0.1);
    for (k, s) in deck.sections.iter_mut().enumerate() {
        s.c += 0.05 * k as f64; // a widening, so the edges vary
    }
    mode.phi_theta[7] *= 1.3; // and a varying torsion ratio
    let paths = [
        (
            Path::Along {
                line: DeckLine::C,
                inset: 0.3,
            },
            Path::Along {
                line: DeckLine::A,
                inset: 0.3,
            },
        ),
        (Path::Offset(0.9), Path::Offset(-0.9)),
    ];
    let points = [("A", -1.8), ("G", 0.0), ("C", 2.2), ("X", 0.7)];
    let mirror_points: Vec<(&str, f64)> = points.iter().map(|&(n, e)| (n, -e)).collect();
    for (path, mirror_path) in paths {
        let w = walker(&deck, "w", 65.0, 1.34, path);
        let mut mw = w.clone();
        mw.path = mirror_path;
        let (mdeck, mmode) = mirrored(&deck, &mode);
        let s = scenario(
            deck.clone(),
            vec![mode.clone()],
            vec![w],
            analysis(10, &points, 0.005),
        );
        let m = scenario(
            mdeck,
            vec![mmode],
            vec![mw],
            analysis(10, &mirror_points, 0.005),
        );
        let (r, mr) = (&walker_results(&s)[0], &walker_results(&m)[0]);
        for method in Method::ALL {
            for (p, _) in points {
                assert_eq!(
                    metrics_of(r, method, p),
                    metrics_of(mr, method, p),
                    "{method:?} {p}"
                );
            }
        }
        let (f, mf) = (&r.analysed.factors[0], &mr.analysed.factors[0]);
        assert_eq!(f.modes, mf.modes);
        assert_eq!(f.arm, -mf.arm);
    }
}

#[test]
fn walking_backwards_on_a_symmetric_span_gives_the_same_response() {
    let (deck, mode) = span(0.1);
    let w = walker(&deck, "w", 65.0, 1.34, Path::Offset(1.0));
    let mut back = w.clone();
    (back.start, back.end) = (w.end, w.start);
    let s = scenario(
        deck,
        vec![mode],
        vec![w, back],
        analysis(10, &POINTS, 0.005),
    );
    let r = walker_results(&s);
    for (p, _) in POINTS {
        let (f, b) = (
            metrics_of(&r[0], Method::Coupled, p),
            metrics_of(&r[1], Method::Coupled, p),
        );
        assert_metrics_close(f, b, 1e-9, p);
    }
}

#[test]
fn pure_torsion_modes_are_invisible_to_bending_and_have_no_factors() {
    let (deck, bending_mode) = span(0.1);
    let torsion = Mode {
        name: "T1".into(),
        // Below 3.38 Hz, so the step stays at 5 ms and the grids of both scenarios agree.
        frequency: 3.1,
        damping: 0.01,
        phi_w: vec![0.0; deck.sections.len()],
        phi_theta: bending_mode.phi_w.iter().map(|p| 0.4 * p).collect(),
    };
    let w = walker(&deck, "w", 65.0, 1.34, Path::Offset(1.5));
    let both = scenario(
        deck.clone(),
        vec![bending_mode.clone(), torsion.clone()],
        vec![w.clone()],
        analysis(10, &POINTS, 0.005),
    );
    let alone = scenario(
        deck.clone(),
        vec![bending_mode],
        vec![w.clone()],
        analysis(10, &POINTS, 0.005),
    );
    let (rb, ra) = (&walker_results(&both)[0], &walker_results(&alone)[0]);
    // Bending ignores the torsion mode entirely, and says so.
    assert_eq!(
        metrics_of(rb, Method::Bending, "C"),
        metrics_of(ra, Method::Bending, "C")
    );
    assert_eq!(rb.analysed.results[0].excluded[0].mode, 1);
    assert_eq!(
        rb.analysed.results[0].excluded[0].reason,
        Undefined::PureTorsion
    );
    // Its factors are undefined; the factor estimate sums the other mode only.
    let f = &rb.analysed.factors[0].modes[1];
    assert_eq!(
        f.alpha_tors,
        Factor::Undefined {
            undefined: Undefined::PureTorsion
        }
    );
    assert_eq!(
        metrics_of(rb, Method::Factors, "C"),
        metrics_of(ra, Method::Factors, "C")
    );
    // The coupled response sees it: more at C, where it adds.
    assert!(
        metrics_of(rb, Method::Coupled, "C").peak_accel
            != metrics_of(ra, Method::Coupled, "C").peak_accel
    );

    // A scenario with only the torsion mode: bending is zero, factors have no estimate.
    let only = scenario(deck, vec![torsion], vec![w], analysis(10, &POINTS, 0.005));
    let r = &walker_results(&only)[0];
    assert_eq!(metrics_of(r, Method::Bending, "C"), Metrics::default());
    let factors = r
        .analysed
        .results
        .iter()
        .find(|x| x.method == Method::Factors)
        .unwrap();
    assert!(factors.points.iter().all(|p| p.metrics.is_none()));
    assert!(metrics_of(r, Method::Coupled, "C").peak_accel > 0.0);
    assert!(metrics_of(r, Method::Coupled, "G").peak_accel == 0.0);
    let json = serde_json::to_string(&r.analysed.factors).unwrap();
    assert!(json.contains(r#"{"undefined":"pure_torsion"}"#), "{json}");
}

#[test]
fn factors_are_undefined_at_a_node_of_the_mode() {
    let (deck, mode) = span(0.1);
    let w = walker(&deck, "w", 65.0, 1.34, Path::Offset(1.5));
    // Section 0 is a support: φ_w = 0 there.
    let s = scenario(deck, vec![mode], vec![w], analysis(0, &POINTS, 0.005));
    let r = &walker_results(&s)[0];
    assert_eq!(
        r.analysed.factors[0].modes[0].alpha_pos[2],
        Factor::Undefined {
            undefined: Undefined::NodeAtSection
        }
    );
    let json = serde_json::to_string(r).unwrap();
    assert!(!json.contains("NaN") && !json.contains("inf"));
}

#[test]
fn several_modes_superpose_in_time() {
    let (deck, first) = span(0.1);
    let mut second = first.clone();
    second.name = "V2".into();
    second.frequency = 4.6;
    let n = deck.sections.len();
    second.phi_w = (0..n)
        .map(|k| (2.0 * std::f64::consts::PI * k as f64 / (n - 1) as f64).sin())
        .collect();
    second.phi_theta = second.phi_w.iter().map(|p| -0.2 * p).collect();
    let w = walker(&deck, "w", 65.0, 1.34, Path::Offset(1.5));
    let s = scenario(
        deck,
        vec![first, second],
        vec![w.clone()],
        analysis(7, &POINTS, 0.005),
    );
    let r = &walker_results(&s)[0];
    let recorded = r
        .histories
        .as_ref()
        .expect("a single walker's histories are drawn");
    let mut histories = recorded.points.iter();
    for result in &r.analysed.results {
        for point in &result.points {
            let history = &histories.next().expect("one history per point").accel;
            let sampled = history.iter().fold(0.0f64, |m, a| m.max(a.abs()));
            let peak = point.metrics.unwrap().peak_accel;
            // The refined peak is at or just above the largest sample.
            assert!(
                peak >= sampled && peak < sampled * 1.002,
                "{:?} {}",
                result.method,
                point.name
            );
        }
    }
    // Sum of histories, not of peaks: below the sum of the modal peaks.
    let c = metrics_of(r, Method::Coupled, "C").peak_accel;
    let walk = walk(&s.deck, &w, &WalkPath::Offset(1.5));
    let step = frameworks::max_step(&s.analysis, &s.modes);
    let grid = grid::TimeGrid::for_footfalls(&walk.footfalls, 0.0, walk.duration, step);
    let solved = frameworks::analyse(
        &s.deck,
        &s.modes,
        &s.analysis,
        &walk.footfalls,
        grid,
        |_| 1.5,
    )
    .unwrap();
    assert_eq!(solved.analysed, r.analysed);
    let modal: f64 = (0..2)
        .map(|j| {
            let a = solved.modal.coupled[j].as_ref().unwrap();
            let weight = solved.weights[1][2][j];
            weight.abs() * a.iter().fold(0.0f64, |m, x| m.max(x.abs()))
        })
        .sum();
    assert!(c < modal);
}

#[test]
fn a_sweep_is_one_job_per_offset_and_results_do_not_depend_on_threads() {
    let (deck, mode) = span(0.1);
    let w = walker(
        &deck,
        "sweep",
        65.0,
        1.34,
        Path::Sweep(vec![-1.5, -0.5, 0.5, 1.5]),
    );
    let s = scenario(deck, vec![mode], vec![w], analysis(10, &POINTS, 0.005));
    let jobs = plan(&s);
    assert_eq!(jobs.len(), 4);
    let on = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        serde_json::to_string(&pool.install(|| run(&s, &jobs)).unwrap()).unwrap()
    };
    assert_eq!(on(1), on(2));
    let r = walker_results(&s);
    let offsets: Vec<_> = r.iter().map(|w| w.offset).collect();
    assert_eq!(offsets, vec![Some(-1.5), Some(-0.5), Some(0.5), Some(1.5)]);
    // More eccentric towards C, more response at C.
    let at_c: Vec<f64> = r
        .iter()
        .map(|w| metrics_of(w, Method::Coupled, "C").peak_accel)
        .collect();
    assert!(at_c.windows(2).all(|p| p[1] > p[0]), "{at_c:?}");
}

#[test]
fn recording_histories_changes_no_number_and_a_sweep_keeps_only_its_governing_path() {
    let (deck, mode) = span(0.1);
    let sweep = walker(
        &deck,
        "sweep",
        65.0,
        1.34,
        Path::Sweep(vec![-1.5, -0.5, 0.5, 1.5, 0.0]),
    );
    let single = walker(&deck, "single", 65.0, 1.34, Path::Offset(0.3));
    let s = scenario(
        deck,
        vec![mode],
        vec![sweep, single],
        analysis(10, &POINTS, 0.005),
    );
    let jobs = plan(&s);
    let with = |record: Record, threads: usize| -> Vec<WalkerResult> {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let control = Control {
            record,
            ..Control::default()
        };
        let outputs = pool.install(|| outputs(&s, &jobs, control)).unwrap();
        (outputs.into_iter())
            .map(|o| match o {
                JobOutput::Walker(w) => w,
                JobOutput::CrowdRun(_) => unreachable!("walkers only"),
            })
            .collect()
    };
    let all = with(Record::All, 2);
    let drawn = with(Record::Drawn, 2);
    let none = with(Record::None, 1);
    assert!(all.iter().all(|w| w.histories.is_some()));
    assert!(none.iter().all(|w| w.histories.is_none()));
    // The metrics do not depend on what is recorded.
    let numbers = |results: &[WalkerResult]| -> Vec<String> {
        (results.iter())
            .map(|w| serde_json::to_string(&(&w.analysed, &w.profiles)).unwrap())
            .collect()
    };
    assert_eq!(numbers(&all), numbers(&none));
    assert_eq!(numbers(&drawn), numbers(&none));
    // Drawn: the single walker, and of the sweep the path at +1.5 m (most eccentric towards C).
    let kept: Vec<Option<f64>> = (drawn.iter())
        .filter(|w| w.histories.is_some())
        .map(|w| w.offset)
        .collect();
    assert_eq!(kept, vec![Some(1.5), None]);
    assert_eq!(drawn[3].histories, all[3].histories);
    let governing = peak_of(&drawn[3]);
    assert!(drawn[..5].iter().all(|w| peak_of(w) <= governing));
    // The same pick on one thread, and when a merge of shards (each keeping its own
    // governing path) reduces it.
    assert_eq!(with(Record::Drawn, 1), drawn);
    let merged_all = merge(&s, all.into_iter().map(JobOutput::Walker).collect());
    let recorded = |r: &[JobResult]| {
        (r.iter())
            .filter(|r| matches!(r, JobResult::Walker(w) if w.histories.is_some()))
            .count()
    };
    assert_eq!(
        recorded(&merged_all),
        6,
        "every history is kept when all were recorded"
    );
    let merged_drawn = merge(&s, drawn.into_iter().map(JobOutput::Walker).collect());
    assert_eq!(recorded(&merged_drawn), 2);
    let mut shards = with(Record::All, 1);
    shards[0].histories = None;
    let reduced = merge(&s, shards.into_iter().map(JobOutput::Walker).collect());
    assert_eq!(reduced, merged_drawn);
}

#[test]
fn the_uniform_grid_path_for_crowds_agrees_with_the_corner_grid() {
    // The same footfalls through the crowd path (force sampled on a uniform grid, corners off
    // the grid) converge to the corner-grid result.
    let (deck, mode) = span(0.12);
    let w = walker(&deck, "w", 65.0, 1.34, Path::Offset(1.2));
    let walk = walk(&deck, &w, &WalkPath::Offset(1.2));
    let an = analysis(10, &POINTS, 0.005);
    let modes = [mode];
    let run_on = |grid| {
        let a = frameworks::analyse(&deck, &modes, &an, &walk.footfalls, grid, |_| 1.2).unwrap();
        a.analysed.results[1].points[2].metrics.unwrap()
    };
    let corner = run_on(grid::TimeGrid::for_footfalls(
        &walk.footfalls,
        0.0,
        walk.duration,
        0.005,
    ));
    let uniform = run_on(grid::TimeGrid::uniform(0.0, walk.duration, 0.001));
    assert_metrics_close(uniform, corner, 2e-3, "uniform 1 ms vs corners 5 ms");
}

#[test]
fn the_peak_profile_across_the_section_matches_the_point_results() {
    let (deck, mode) = span(0.12);
    let w = walker(&deck, "w", 70.0, 1.34, Path::Offset(1.0));
    let s = scenario(deck, vec![mode], vec![w], analysis(10, &POINTS, 0.005));
    let result = &walker_results(&s)[0];
    // The profile the solver emits samples A … C, the three points among them.
    let profile = &result.profiles[0];
    let at = |e: f64| {
        profile
            .e
            .iter()
            .position(|x| (x - e).abs() < 1e-12)
            .unwrap()
    };
    // Node samples lie at most (ωh)²/8 = 0.14 % below the refined peaks, never above.
    let below = |node: f64, refined: f64, what: &str| {
        assert!(
            node <= refined * (1.0 + 1e-12),
            "{what}: {node} above {refined}"
        );
        assert_close(node, refined, 2e-3, what);
    };
    for (name, e) in POINTS {
        below(
            profile.coupled.as_ref().unwrap()[at(e)],
            metrics_of(result, Method::Coupled, name).peak_accel,
            name,
        );
    }
    let bending = metrics_of(result, Method::Bending, "G").peak_accel;
    below(profile.bending.unwrap(), bending, "bending");
}

#[test]
fn a_set_cancel_flag_stops_the_structural_solve_at_once() {
    // Issue 15: Ctrl-C inside a job's structural solve (the modal forces, the oscillators, the
    // metrics), not only between jobs or inside a crowd simulation or an integration with
    // bodies.
    let (deck, mode) = span(0.12);
    let w = walker(&deck, "w", 65.0, 1.34, Path::Offset(1.2));
    let walk = walk(&deck, &w, &WalkPath::Offset(1.2));
    let an = analysis(10, &POINTS, 0.005);
    let modes = [mode];
    let grid = grid::TimeGrid::for_footfalls(&walk.footfalls, 0.0, walk.duration, 0.005);
    let cancel = AtomicBool::new(true);
    let input = frameworks::Input {
        start: frameworks::Start::Rest,
        deck: &deck,
        modes: &modes,
        analysis: &an,
        footfalls: &walk.footfalls,
        cancel: Some(&cancel),
    };
    let stopped = frameworks::analyse_from(input, grid.clone(), |_| 1.2);
    assert!(matches!(stopped, Err(SolveError::Cancelled)), "{stopped:?}");
    let attachments = attached::Attachments::default();
    let stopped = attached::analyse(input, grid.clone(), |_| 1.2, &attachments);
    assert!(matches!(stopped, Err(SolveError::Cancelled)), "{stopped:?}");
    // The forces on their own.
    let which = modal::Frameworks {
        bending: true,
        coupled: true,
    };
    let forces = modal::modal_forces(&deck, &modes, &walk.footfalls, &grid, which, Some(&cancel));
    assert!(matches!(forces, Err(SolveError::Cancelled)));
    // The whole walker job, as `fbs run` calls it.
    let s = scenario(deck.clone(), modes.to_vec(), vec![w], an.clone());
    let jobs = plan(&s);
    let stopped = run_job_with(&s, &jobs[0], Some(&cancel));
    assert!(matches!(stopped, Err(SolveError::Cancelled)), "{stopped:?}");
    // A clear flag changes nothing.
    cancel.store(false, Ordering::Relaxed);
    let solved = frameworks::analyse_from(input, grid.clone(), |_| 1.2).unwrap();
    let plain = frameworks::analyse(&deck, &modes, &an, &walk.footfalls, grid, |_| 1.2).unwrap();
    assert_eq!(solved, plain);
}
