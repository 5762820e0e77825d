//! Closed forms and limits of the attached oscillators (issue 13, item 4).

use std::f64::consts::TAU;

use nalgebra::DMatrix;

use super::human::WalkingHuman;
use super::tuning::{self, den_hartog, den_hartog_damper, effective_mass};
use super::*;
use crate::model::{Deck, Mode, Path};
use crate::plan::WalkPath;
use crate::solve::frameworks::{Input, Start, analyse_from};
use crate::solve::sdof::{self, ModalResponse, StepCache};
use crate::solve::testing::{analysis, sine_mode, uniform_deck, walker};
use crate::solve::walk::walk;

/// A 40 m span at 3.38 Hz (φ_w = 1 at mid-span, station 20 m), edges A = −1.8 m, C = +2.2 m.
fn span(damping: f64, torsion: f64) -> (Deck, Mode) {
    let deck = uniform_deck(40.0, 21, 1000.0, 1500.0, (-1.8, 2.2));
    let mode = sine_mode(&deck, 3.38, damping, torsion);
    (deck, mode)
}

const MID: Place = Place {
    station: 20.0,
    lateral: 0.0,
};

fn fixed(at: Place, mass: f64, frequency: f64, damping: f64) -> Fixed {
    Fixed {
        name: "d".into(),
        at,
        oscillator: SpringMass {
            mass,
            frequency,
            damping,
        },
    }
}

/// The system of `framework` with `fixed` on the deck, and those as attachments.
fn with_fixed<'a>(
    framework: Framework,
    deck: &'a Deck,
    modes: &'a [Mode],
    fixed: Vec<Fixed>,
) -> (System<'a>, Attachments) {
    let system = System::new(framework, deck, modes, &fixed);
    let attachments = Attachments {
        fixed,
        moving: vec![],
    };
    (system, attachments)
}

/// A body standing still at `at` for the whole record.
fn standing(at: Place, body: SpringMass, end: f64) -> Moving {
    let point = |time| TrackPoint {
        time,
        station: at.station,
        lateral: at.lateral,
    };
    Moving {
        track: Track::new(vec![point(0.0), point(end)]),
        body,
    }
}

/// The modal force per unit modal mass of a force `force(t)` N at `at`, on the grid.
fn modal_force(
    system: &System,
    at: Place,
    grid: &TimeGrid,
    force: impl Fn(f64) -> f64,
) -> Vec<f64> {
    let psi = system.shape_at(at)[0];
    let mass = system.masses[0];
    grid.times.iter().map(|&t| psi * force(t) / mass).collect()
}

/// The one mode's response of `system` with `attachments` under `force` at `at`.
fn respond(
    system: &System,
    attachments: &Attachments,
    at: Place,
    grid: &TimeGrid,
    force: impl Fn(f64) -> f64,
) -> (ModalResponse, Oscillators) {
    let f = modal_force(system, at, grid, force);
    let (mut modes, osc) =
        integrate(system, &attachments.moving, vec![Some(f)], grid, None).unwrap();
    (modes.remove(0).unwrap(), osc)
}

fn max_abs(x: &[f64]) -> f64 {
    x.iter().fold(0.0, |m, v| m.max(v.abs()))
}

/// max |a − b| / max |b|.
fn relative_error(a: &[f64], b: &[f64]) -> f64 {
    let diff = a
        .iter()
        .zip(b)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    diff / max_abs(b)
}

/// A triangular force pulse of peak `peak` N over 0.1 s, then nothing.
fn pulse(peak: f64) -> impl Fn(f64) -> f64 {
    move |t: f64| peak * (1.0 - (t - 0.05).abs() / 0.05).max(0.0)
}

#[test]
fn den_hartog_tuning_follows_its_closed_form() {
    let t = den_hartog(3.38, 0.05);
    assert!((t.frequency - 3.38 / 1.05).abs() < 1e-12);
    assert!((t.damping - (0.15f64 / (8.0 * 1.05f64.powi(3))).sqrt()).abs() < 1e-12);
    assert!((t.damping - 0.127_267).abs() < 1e-6, "{}", t.damping);
    // The effective mass at a place is M / ψ²: at a quarter span of a sine mode ψ = sin(π/4).
    let (deck, mode) = span(0.005, 0.1);
    let quarter = Place {
        station: 10.0,
        lateral: 2.0,
    };
    let m = mode.coupled_modal_mass(&deck);
    let psi = (std::f64::consts::PI / 4.0).sin() * (1.0 + 0.1 * 2.0);
    let e = effective_mass(Framework::Coupled, &deck, &mode, quarter).unwrap();
    assert!((e - m / (psi * psi)).abs() < 1e-9 * e);
    let support = Place {
        station: 0.0,
        lateral: 0.0,
    };
    assert_eq!(
        effective_mass(Framework::Bending, &deck, &mode, support),
        None
    );
}

/// An undamped SDOF structure with Den Hartog's damper at mid-span, mass ratio μ.
fn tuned_sdof(mu: f64) -> (Deck, Mode, Fixed) {
    let (deck, mode) = span(0.0, 0.0);
    let damper = den_hartog_damper("tmd", Framework::Bending, &deck, &mode, MID, mu).unwrap();
    (deck, mode, damper)
}

#[test]
fn den_hartog_fixed_points_have_height_root_one_plus_two_over_mu() {
    for mu in [0.01, 0.02, 0.05] {
        let (deck, mode, damper) = tuned_sdof(mu);
        let modes = [mode.clone()];
        let system = System::new(Framework::Bending, &deck, &modes, &[damper]);
        let (omega, mass) = (mode.omega(), mode.modal_mass(&deck));
        // Displacement per unit force over the static one, from the accelerance.
        let amplification = |f: f64| {
            let h = system.frf(MID, MID, &[f])[0];
            h.norm() / (TAU * f).powi(2) * mass * omega * omega
        };
        let expected = tuning::fixed_point_amplification(mu);
        let (low, high) = tuning::fixed_point_frequencies(mu);
        for r in [low, high] {
            let got = amplification(r * mode.frequency);
            assert!(
                (got - expected).abs() < 1e-9 * expected,
                "μ {mu}: {got} vs {expected}"
            );
        }
        // Den Hartog's damping makes the curve nearly flat between them: its peak is within 1 %.
        let sweep: Vec<f64> = (0..4001)
            .map(|k| mode.frequency * (0.8 + 0.4 * k as f64 / 4000.0))
            .collect();
        let peak = sweep.iter().map(|&f| amplification(f)).fold(0.0, f64::max);
        assert!(
            peak >= expected && peak < 1.01 * expected,
            "μ {mu}: peak {peak} vs {expected}"
        );
    }
}

#[test]
fn harmonic_force_at_the_optimum_reproduces_the_fixed_point_amplification() {
    let mu = 0.02;
    let (deck, mode, damper) = tuned_sdof(mu);
    let modes = [mode.clone()];
    let (system, attachments) = with_fixed(Framework::Bending, &deck, &modes, vec![damper]);
    let expected = tuning::fixed_point_amplification(mu);
    let static_ = 1.0 / (mode.modal_mass(&deck) * mode.omega().powi(2));
    // At a fixed point (exact for any damping) and at the frequency of the curve's peak.
    let sweep: Vec<f64> = (0..2001)
        .map(|k| mode.frequency * (0.85 + 0.3 * k as f64 / 2000.0))
        .collect();
    let frf = system.frf(MID, MID, &sweep);
    let (k_peak, _) = (frf.iter().enumerate())
        .map(|(k, h)| (k, h.norm() / (TAU * sweep[k]).powi(2)))
        .fold((0, 0.0), |best, x| if x.1 > best.1 { x } else { best });
    let fixed_point = tuning::fixed_point_frequencies(mu).0 * mode.frequency;
    for (f, tolerance) in [(fixed_point, 2e-3), (sweep[k_peak], 1e-2)] {
        let grid = TimeGrid::uniform(0.0, 40.0, 5e-4);
        let omega = TAU * f;
        let (r, osc) = respond(&system, &attachments, MID, &grid, |t| (omega * t).sin());
        // Steady state over the last 5 s: the transients decay as e^(−ξωt), ξ ≈ 4 %.
        let tail = grid.times.iter().position(|&t| t >= 35.0).unwrap();
        let amplitude = max_abs(&r.q[tail..]) / static_;
        assert!(
            (amplitude - expected).abs() < tolerance * expected,
            "{f} Hz: {amplitude} vs √(1 + 2/μ) = {expected}"
        );
        // The damper's stroke: its relative motion amplitude is that of the structure times
        // |H_rel / H| = |ω² / (ω_d² − ω² + 2iξ_d ω_d ω)|.
        let (wd, xi) = (
            osc_omega(&attachments),
            attachments.fixed[0].oscillator.damping,
        );
        let ratio = omega * omega
            / nalgebra::Complex::new(wd * wd - omega * omega, 2.0 * xi * wd * omega).norm();
        let stroke = max_abs(&osc.fixed[0].stroke[tail..]);
        let deck_motion = max_abs(&r.q[tail..]);
        assert!(
            (stroke - ratio * deck_motion).abs() < 2e-3 * stroke,
            "stroke {stroke} vs {}",
            ratio * deck_motion
        );
    }
}

fn osc_omega(a: &Attachments) -> f64 {
    a.fixed[0].oscillator.omega()
}

#[test]
fn a_damper_of_zero_mass_changes_nothing_bit_for_bit() {
    let c = Crossing::new(0.005);
    let massless = Attachments {
        fixed: vec![fixed(MID, 0.0, 3.3, 0.08)],
        moving: vec![c.body(0.0)],
    };
    let plain = analyse_from(c.input(), c.grid(&massless), |_| 2.2).unwrap();
    let out = c.analyse(&massless);
    assert_eq!(out.solved, plain);
    assert_eq!(out.factors_dropped, None);
}

#[test]
fn the_exact_system_reduces_to_the_sdof_when_nothing_couples() {
    // A damper of mass at a node of the mode (the support, ψ = 0) takes the exact-system
    // path, matrix exponential and all, and must reproduce the modal oscillator.
    let (deck, mode) = span(0.005, 0.0);
    let modes = [mode.clone()];
    let at_support = Place {
        station: 0.0,
        lateral: 0.0,
    };
    let damper = fixed(at_support, 500.0, 3.3, 0.08);
    let (system, attachments) = with_fixed(Framework::Bending, &deck, &modes, vec![damper]);
    let grid = TimeGrid::with_corners(0.0, 30.0, [0.37, 1.91, 7.0], 0.005);
    let force = |t: f64| 700.0 * (TAU * 1.69 * t).sin().max(0.0);
    let (r, _) = respond(&system, &attachments, MID, &grid, force);
    let f = modal_force(&system, MID, &grid, force);
    let osc = sdof::Oscillator {
        omega: mode.omega(),
        damping: mode.damping,
    };
    let reference = integrate_one(osc, &grid, f);
    for (x, y) in [
        (&r.q, &reference.q),
        (&r.v, &reference.v),
        (&r.a, &reference.a),
    ] {
        let e = relative_error(x, y);
        assert!(e < 1e-12, "{e:e}");
    }
}

/// The undamped two-degree-of-freedom frequencies of a structure (ω_s) carrying a mass ratio
/// μ on a spring (ω_h): ω⁴ − ω²(ω_s² + (1 + μ) ω_h²) + ω_s² ω_h² = 0.
fn two_dof(omega_s: f64, omega_h: f64, mu: f64) -> (f64, f64) {
    let b = omega_s * omega_s + (1.0 + mu) * omega_h * omega_h;
    let d = (b * b - 4.0 * omega_s * omega_s * omega_h * omega_h).sqrt();
    ((0.5 * (b - d)).sqrt(), (0.5 * (b + d)).sqrt())
}

#[test]
fn a_standing_person_at_mid_span_gives_the_two_dof_frequencies() {
    let (deck, mode) = span(0.0, 0.0);
    let modes = [mode.clone()];
    let person = fixed(MID, 80.0, 2.875, 0.0);
    let mu = 80.0 / mode.modal_mass(&deck);
    let (w1, w2) = two_dof(mode.omega(), person.oscillator.omega(), mu);
    let system = System::new(
        Framework::Bending,
        &deck,
        &modes,
        std::slice::from_ref(&person),
    );
    let found = system.vibration_modes(&[]);
    assert_eq!(found.len(), 2);
    for (m, w) in found.iter().zip([w1, w2]) {
        assert!(
            (m.frequency * TAU - w).abs() < 1e-9 * w,
            "{} vs {w}",
            m.frequency * TAU
        );
        assert!(m.damping.abs() < 1e-9);
    }
    // The upper mode is the structure's (stiffened), the lower the person's.
    assert!(found[1].participation[0] > 0.5 && found[0].participation[0] < 0.5);
    assert!(dominant(&found, 0).unwrap().frequency == found[1].frequency);

    // Damped: each eigenvalue is a root of det(λ²M + λC + K) = 0.
    let person = fixed(MID, 80.0, 2.875, 0.2875);
    let mode = Mode {
        damping: 0.005,
        ..mode
    };
    let modes = [mode.clone()];
    let system = System::new(
        Framework::Bending,
        &deck,
        &modes,
        std::slice::from_ref(&person),
    );
    let (big_m, m) = (mode.modal_mass(&deck), 80.0);
    let (k, c) = (person.oscillator.stiffness(), person.oscillator.dashpot());
    let (ks, cs) = (
        big_m * mode.omega().powi(2),
        2.0 * 0.005 * mode.omega() * big_m,
    );
    for found in system.vibration_modes(&[]) {
        let w = found.frequency * TAU;
        let l =
            nalgebra::Complex::new(-found.damping * w, w * (1.0 - found.damping.powi(2)).sqrt());
        let p = (l * l * big_m + l * (cs + c) + ks + k) * (l * l * m + l * c + k)
            - (l * c + k) * (l * c + k);
        let scale = (big_m * m) * w.powi(4);
        assert!(p.norm() < 1e-10 * scale, "residual {:e}", p.norm() / scale);
    }

    // And in time: the undamped pair under a step force F from rest follows the modal
    // superposition Σ_r φ_r (φ_rᵀ F / (ω_r² φ_rᵀ M φ_r)) (1 − cos ω_r t) exactly.
    let person = fixed(MID, 80.0, 2.875, 0.0);
    let (deck, mode) = span(0.0, 0.0);
    let modes = [mode.clone()];
    let (system, attachments) = with_fixed(Framework::Bending, &deck, &modes, vec![person]);
    let grid = TimeGrid::uniform(0.0, 10.0, 0.01);
    let (r, _) = respond(&system, &attachments, MID, &grid, |_| 1000.0);
    let big_m = mode.modal_mass(&deck);
    let ks = big_m * mode.omega().powi(2);
    let kh = attachments.fixed[0].oscillator.stiffness();
    let exact = |t: f64| {
        [w1, w2]
            .iter()
            .map(|&w| {
                // Mode shape (1, z): (ks + kh − M w²) − kh z = 0.
                let z = (ks + kh - big_m * w * w) / kh;
                let modal_mass = big_m + 80.0 * z * z;
                1000.0 / (w * w * modal_mass) * (1.0 - (w * t).cos())
            })
            .sum::<f64>()
    };
    let reference: Vec<f64> = grid.times.iter().map(|&t| exact(t)).collect();
    let e = relative_error(&r.q, &reference);
    assert!(e < 1e-9, "{e:e}");
}

/// Mechanical energy of one mode and its fixed oscillators at each node, and the power its
/// dashpots dissipate.
fn energy_and_power(system: &System, r: &ModalResponse, osc: &Oscillators) -> (Vec<f64>, Vec<f64>) {
    let mode = system.mode(0);
    let (mass, omega, xi) = (system.masses[0], mode.omega(), mode.damping);
    let n = r.q.len();
    let mut energy: Vec<f64> = (0..n)
        .map(|k| 0.5 * mass * (r.v[k].powi(2) + omega * omega * r.q[k].powi(2)))
        .collect();
    let mut power: Vec<f64> = (0..n)
        .map(|k| 2.0 * xi * omega * mass * r.v[k].powi(2))
        .collect();
    for fixed in &system.fixed {
        let (spring, psi) = (&fixed.oscillator, &fixed.shape);
        let response = &osc.fixed[fixed.index];
        let (k, c) = (spring.stiffness(), spring.dashpot());
        for i in 0..n {
            let stroke = response.stroke[i];
            let rate = (response.force[i] - k * stroke) / c;
            let absolute = rate + psi[0] * r.v[i];
            energy[i] += 0.5 * spring.mass * absolute * absolute + 0.5 * k * stroke * stroke;
            power[i] += c * rate * rate;
        }
    }
    (energy, power)
}

#[test]
fn over_a_free_decay_the_dampers_dissipate_the_energy_lost() {
    let (deck, mode) = span(0.005, 0.0);
    let modes = [mode.clone()];
    let damper = den_hartog_damper("tmd", Framework::Bending, &deck, &mode, MID, 0.03).unwrap();
    let (system, attachments) = with_fixed(Framework::Bending, &deck, &modes, vec![damper]);
    let h = 2.5e-4;
    let grid = TimeGrid::uniform(0.0, 20.0, h);
    let (r, osc) = respond(&system, &attachments, MID, &grid, pulse(5000.0));
    let (energy, power) = energy_and_power(&system, &r, &osc);
    // From the end of the pulse (node 400, 0.1 s) on, free decay: Simpson's rule over the power.
    let first = 400;
    let last = grid.len() - 1;
    assert_eq!((last - first) % 2, 0);
    let dissipated: f64 = (first..last)
        .step_by(2)
        .map(|k| h / 3.0 * (power[k] + 4.0 * power[k + 1] + power[k + 2]))
        .sum();
    let lost = energy[first] - energy[last];
    assert!(lost > 0.9 * energy[first], "the decay is nearly complete");
    assert!(
        (dissipated - lost).abs() < 1e-7 * energy[first],
        "dissipated {dissipated} vs lost {lost}"
    );
}

#[test]
fn an_infinitely_stiff_body_is_an_added_rigid_mass() {
    let (deck, mode) = span(0.005, 0.0);
    let modes = [mode.clone()];
    let body_mass = 300.0;
    let big_m = mode.modal_mass(&deck);
    // The reference: the mode with the mass added, M' = M + m ψ² (ψ = 1 at mid-span).
    let heavier = big_m + body_mass;
    let osc = sdof::Oscillator {
        omega: mode.omega() * (big_m / heavier).sqrt(),
        damping: mode.damping * (big_m / heavier).sqrt(),
    };
    let force = |t: f64| 700.0 * (TAU * 3.3 * t).sin();
    let rigid = |grid: &TimeGrid| {
        let f = grid.times.iter().map(|&t| force(t) / heavier).collect();
        integrate_one(osc, grid, f)
    };
    let grid = TimeGrid::uniform(0.0, 20.0, 0.005);
    let reference = rigid(&grid);
    // Fixed at mid-span, in the exact system: the difference falls as (f_s / f_h)².
    let mut previous = f64::INFINITY;
    for f_h in [1e2, 1e3, 1e4] {
        let body = fixed(MID, body_mass, f_h, 0.3);
        let (system, attachments) = with_fixed(Framework::Bending, &deck, &modes, vec![body]);
        let (r, _) = respond(&system, &attachments, MID, &grid, force);
        let e = relative_error(&r.q, &reference.q);
        assert!(e < 50.0 * (3.38 / f_h).powi(2), "f_h {f_h}: {e:e}");
        assert!(e < previous / 50.0, "f_h {f_h}: {e:e} after {previous:e}");
        previous = e;
    }
    // Moving (standing still), by the step-coupled scheme, stable at ω_h h = 314: the
    // difference is the scheme's O(h²) coupling error.
    let system = System::new(Framework::Bending, &deck, &modes, &[]);
    let mut errors = Vec::new();
    for h in [0.005, 0.0025, 0.00125] {
        let grid = TimeGrid::uniform(0.0, 20.0, h);
        let body = SpringMass {
            mass: body_mass,
            frequency: 1e4,
            damping: 0.3,
        };
        let attachments = Attachments {
            fixed: vec![],
            moving: vec![standing(MID, body, 20.0)],
        };
        let (r, _) = respond(&system, &attachments, MID, &grid, force);
        errors.push(relative_error(&r.q, &rigid(&grid).q));
    }
    assert!(errors[0] < 2e-3, "{errors:?}");
    assert!(
        errors[1] < errors[0] / 3.0 && errors[2] < errors[1] / 3.0,
        "{errors:?}"
    );
}

#[test]
fn the_moving_scheme_converges_at_second_order_to_the_exact_standing_body() {
    // A standing walker's body (2.875 Hz, 28.75 %) at mid-span under a force near resonance:
    // the step-coupled scheme against the exact system with the same body fixed there.
    let (deck, mode) = span(0.005, 0.0);
    let modes = [mode.clone()];
    let body = WalkingHuman::default().body(80.0);
    let force = |t: f64| 700.0 * (TAU * 3.3 * t).sin();
    let with_body = [Fixed {
        name: "person".into(),
        at: MID,
        oscillator: body,
    }];
    let exact_system = System::new(Framework::Bending, &deck, &modes, &with_body);
    let bare = System::new(Framework::Bending, &deck, &modes, &[]);
    let mut errors = Vec::new();
    for h in [0.01, 0.005, 0.0025, 0.00125] {
        let grid = TimeGrid::uniform(0.0, 20.0, h);
        let exact = Attachments {
            fixed: with_body.to_vec(),
            moving: vec![],
        };
        let (reference, _) = respond(&exact_system, &exact, MID, &grid, force);
        let moving = Attachments {
            fixed: vec![],
            moving: vec![standing(MID, body, 20.0)],
        };
        let (r, _) = respond(&bare, &moving, MID, &grid, force);
        errors.push(relative_error(&r.q, &reference.q));
    }
    // Each halving divides the error by about 4.
    for pair in errors.windows(2) {
        let ratio = pair[0] / pair[1];
        assert!((3.5..4.5).contains(&ratio), "{errors:?}");
    }
    assert!(errors[1] < 1e-3, "at 5 ms: {errors:?}");
}

#[test]
fn a_body_that_leaves_takes_its_force_with_it() {
    let (deck, mode) = span(0.005, 0.0);
    let modes = [mode.clone()];
    let system = System::new(Framework::Bending, &deck, &modes, &[]);
    let body = WalkingHuman::default().body(80.0);
    let grid = TimeGrid::uniform(0.0, 10.0, 0.005);
    let attachments = Attachments {
        fixed: vec![],
        moving: vec![standing(MID, body, 4.0)],
    };
    let force = |t: f64| 700.0 * (TAU * 3.3 * t).sin();
    let (r, osc) = respond(&system, &attachments, MID, &grid, force);
    let f = modal_force(&system, MID, &grid, force);
    let (omega, xi) = (mode.omega(), mode.damping);
    // The residual of the bare modal equation is the body's force per unit modal mass while it
    // stands there, and nothing once it has left.
    let residual = |k: usize| r.a[k] + 2.0 * xi * omega * r.v[k] + omega * omega * r.q[k] - f[k];
    let leave = grid.times.iter().position(|&t| t >= 4.0).unwrap();
    let during = (1..leave).map(|k| residual(k).abs()).fold(0.0, f64::max);
    let after = (leave + 1..grid.len())
        .map(|k| residual(k).abs())
        .fold(0.0, f64::max);
    assert!(during > 1e-3 * max_abs(&f), "{during}");
    assert!(after < 1e-12 * max_abs(&f), "{after}");
    assert!(osc.moving[0].peak_stroke > 0.0 && osc.moving[0].peak_force > 0.0);
}

#[test]
fn in_the_coupled_framework_an_oscillator_couples_through_phi_w_plus_y_phi_theta() {
    // A pure torsion mode: φ_w ≡ 0, φ_θ = 0.25 sin(πx/L) 1/m.
    let (deck, mut mode) = span(0.005, 0.0);
    mode.phi_theta = mode.phi_w.iter().map(|p| 0.25 * p).collect();
    mode.phi_w = vec![0.0; mode.phi_w.len()];
    let modes = [mode.clone()];
    let edge = Place {
        station: 20.0,
        lateral: 2.2,
    };
    // The bending framework does not see the mode at all.
    assert!(
        System::new(Framework::Bending, &deck, &modes, &[])
            .included
            .is_empty()
    );
    let force = |t: f64| 700.0 * (TAU * 3.38 * t).sin();
    let grid = TimeGrid::uniform(0.0, 30.0, 0.0025);
    let response = |dampers: Vec<Fixed>| {
        let (system, attachments) = with_fixed(Framework::Coupled, &deck, &modes, dampers);
        respond(&system, &attachments, edge, &grid, force).0
    };
    let bare = response(vec![]);
    // On G the damper sits on the torsion axis (ψ = φ_w + 0·φ_θ = 0): nothing changes.
    let on_axis = response(vec![fixed(MID, 400.0, 3.3, 0.08)]);
    let e = relative_error(&on_axis.q, &bare.q);
    assert!(e < 1e-12, "{e:e}");
    // At the edge, tuned on the effective mass M* / (2.2 φ_θ)², it takes the resonance down
    // from 1/(2ξ) = 100 towards √(1 + 2/μ) ≈ 10.
    let tuned = den_hartog_damper("tmd", Framework::Coupled, &deck, &mode, edge, 0.02).unwrap();
    let psi = 2.2 * 0.25;
    let expected_mass = 0.02 * mode.coupled_modal_mass(&deck) / (psi * psi);
    assert!((tuned.oscillator.mass - expected_mass).abs() < 1e-9 * expected_mass);
    let damped = response(vec![tuned]);
    let reduction = max_abs(&bare.q) / max_abs(&damped.q);
    assert!(reduction > 4.0, "reduction {reduction}");
}

#[test]
fn bodies_of_one_kind_reduce_to_one_filtered_copy_of_the_modes() {
    // Two modes and five bodies of one frequency and damping at different places: the
    // eigenvalues of the explicit system (each body a degree of freedom) are those of the
    // reduced one (the group's modal mass matrix), plus the lone body's for the rest.
    let (deck, first) = span(0.01, 0.1);
    let second = Mode {
        name: "V2".into(),
        frequency: 7.9,
        damping: 0.01,
        phi_w: (deck.sections.iter())
            .map(|s| (TAU * s.station / 40.0).sin())
            .collect(),
        phi_theta: (deck.sections.iter())
            .map(|s| -0.2 * (TAU * s.station / 40.0).sin())
            .collect(),
    };
    let modes = [first, second];
    let human = WalkingHuman::default();
    let people: Vec<Fixed> = [
        (6.0, -1.0, 60.0),
        (13.0, 0.5, 85.0),
        (20.0, 2.0, 70.0),
        (27.0, 0.0, 95.0),
        (33.0, -1.5, 75.0),
    ]
    .iter()
    .map(|&(station, lateral, mass)| Fixed {
        name: "p".into(),
        at: Place { station, lateral },
        oscillator: human.body(mass),
    })
    .collect();
    let explicit = System::new(Framework::Coupled, &deck, &modes, &people);
    let bare = System::new(Framework::Coupled, &deck, &modes, &[]);
    let mut mass = DMatrix::zeros(2, 2);
    for p in &people {
        let psi = bare.shape_at(p.at);
        mass += p.oscillator.mass * DMatrix::from_fn(2, 2, |j, l| psi[j] * psi[l]);
    }
    let group = Occupant {
        frequency: human.frequency,
        damping: human.damping,
        mass,
    };
    let full = explicit.vibration_modes(&[]);
    let reduced = bare.vibration_modes(&[group]);
    assert_eq!((full.len(), reduced.len()), (7, 4));
    let close = |a: &SystemMode, b: &SystemMode| {
        (a.frequency - b.frequency).abs() < 1e-8 * a.frequency
            && (a.damping - b.damping).abs() < 1e-8
    };
    for r in &reduced {
        assert!(full.iter().any(|f| close(f, r)), "{r:?} in {full:?}");
    }
    let lone = SystemMode {
        frequency: human.frequency,
        damping: human.damping,
        participation: vec![],
    };
    let extra = full.iter().filter(|f| close(f, &lone)).count();
    assert_eq!(extra, 3, "{full:?}");
    // The structure's modes, occupied: little moved in frequency and more damped, the mode near
    // the bodies' 2.875 Hz twice as much, the one at 7.9 Hz (isolated by the bodies' springs)
    // a little.
    for (j, gain) in [(0, 2.0), (1, 1.1)] {
        let occupied = dominant(&full, j).unwrap();
        let shift = occupied.frequency / modes[j].frequency - 1.0;
        assert!(shift.abs() < 0.02, "{occupied:?}");
        assert!(occupied.damping > gain * modes[j].damping, "{occupied:?}");
        let participation: f64 = occupied.participation.iter().sum();
        assert!(participation > 0.5 && participation <= 1.0 + 1e-12);
    }
}

#[test]
fn occupants_average_the_bodies_modal_mass_over_the_record() {
    let (deck, mode) = span(0.005, 0.0);
    let modes = [mode];
    let system = System::new(Framework::Bending, &deck, &modes, &[]);
    let body = WalkingHuman::default().body(80.0);
    let quarter = Place {
        station: 10.0,
        lateral: 0.0,
    };
    // One standing at mid-span the whole time, one at the quarter for the first half.
    let attachments = Attachments {
        fixed: vec![],
        moving: vec![standing(MID, body, 10.0), standing(quarter, body, 5.0)],
    };
    let grid = TimeGrid::uniform(0.0, 10.0, 0.005);
    let (_, osc) = respond(&system, &attachments, MID, &grid, pulse(1000.0));
    assert_eq!(osc.occupants.len(), 1);
    let psi = 0.5f64.sqrt();
    let expected = 80.0 + 0.5 * 80.0 * psi * psi;
    let got = osc.occupants[0].mass[(0, 0)];
    assert!(
        (got - expected).abs() < 1e-12 * expected,
        "{got} vs {expected}"
    );
}

#[test]
fn a_walker_track_follows_its_path_section_by_section() {
    let mut deck = uniform_deck(40.0, 5, 1000.0, 1500.0, (-1.5, 1.5));
    deck.sections[2].c = 2.5;
    let path = WalkPath::Along {
        line: crate::model::DeckLine::C,
        inset: 0.5,
    };
    let track = Track::walking(&deck, &path, 40.0, 0.0, 2.0);
    assert_eq!((track.start(), track.end()), (0.0, 20.0));
    let mut cursor = 0;
    // Walking backwards: at 5 s the body is at station 30 m, at 10 s on the widened section.
    let at = track.at(5.0, &mut cursor);
    assert!((at.station - 30.0).abs() < 1e-12 && (at.lateral - 1.0).abs() < 1e-12);
    let at = track.at(10.0, &mut cursor);
    assert!((at.station - 20.0).abs() < 1e-12 && (at.lateral - 2.0).abs() < 1e-12);
    let at = track.at(12.5, &mut cursor);
    assert!((at.station - 15.0).abs() < 1e-12);
    assert!((at.lateral - path.lateral(&deck, 15.0)).abs() < 1e-12);
}

#[test]
fn the_walking_human_is_shahabpoor_et_al_s_and_overridable() {
    let h = WalkingHuman::default();
    assert_eq!((h.frequency, h.damping), (2.875, 0.2875));
    let user = crate::model::Interaction {
        model: crate::model::WalkingModel::Shahabpoor2016,
        frequency: 2.2,
        damping: 0.2875,
    };
    assert_eq!(
        WalkingHuman::from(&user),
        WalkingHuman {
            frequency: 2.2,
            ..h
        }
    );
    assert!(!user.within_identified_range());
    let body = h.body(70.0);
    assert!((body.stiffness() - 70.0 * (TAU * 2.875f64).powi(2)).abs() < 1e-9);
}

/// A 70 kg walker along C of the span at 1.34 m/s, analysed with the largest step `step`
/// at mid-span (points A, G, C) by every method.
struct Crossing {
    deck: Deck,
    modes: Vec<Mode>,
    analysis: crate::model::Analysis,
    path: WalkPath,
    walker: crate::model::Pedestrian,
    walk: crate::solve::walk::Walk,
    step: f64,
}

impl Crossing {
    fn new(step: f64) -> Crossing {
        let (deck, mode) = span(0.005, 0.1);
        let line = crate::model::DeckLine::C;
        let walker = walker(&deck, "w", 70.0, 1.34, Path::Along { line, inset: 0.0 });
        let path = WalkPath::Along { line, inset: 0.0 };
        let walk = walk(&deck, &walker, &path);
        Crossing {
            analysis: analysis(10, &[("A", -1.8), ("G", 0.0), ("C", 2.2)], step),
            modes: vec![mode],
            deck,
            path,
            walker,
            walk,
            step,
        }
    }

    /// The walker's body, of `mass` kg.
    fn body(&self, mass: f64) -> Moving {
        let walker = crate::model::Pedestrian {
            weight: mass * crate::model::GRAVITY,
            ..self.walker.clone()
        };
        Moving::walker(&self.deck, &walker, &self.path, WalkingHuman::default())
    }

    /// The corner grid of the footfalls and of the bodies leaving the deck.
    fn grid(&self, attachments: &Attachments) -> TimeGrid {
        attachments.walker_grid(&self.walk.footfalls, self.walk.duration, self.step)
    }

    /// The crossing from rest.
    fn input(&self) -> Input<'_> {
        Input {
            start: Start::Rest,
            deck: &self.deck,
            modes: &self.modes,
            analysis: &self.analysis,
            footfalls: &self.walk.footfalls,
            cancel: None,
        }
    }

    fn analyse(&self, attachments: &Attachments) -> AttachedAnalysis {
        super::analyse(self.input(), self.grid(attachments), |_| 2.2, attachments).unwrap()
    }
}

/// The crossing with a damper set and, if `body`, the walker's body attached.
fn walker_with_interaction(step: f64, dampers: Vec<Fixed>, body: bool) -> AttachedAnalysis {
    let c = Crossing::new(step);
    let moving = if body {
        vec![c.body(c.walker.weight / crate::model::GRAVITY)]
    } else {
        vec![]
    };
    c.analyse(&Attachments {
        fixed: dampers,
        moving,
    })
}

fn peak_at(out: &AttachedAnalysis, method: crate::model::Method, point: &str) -> f64 {
    let result = (out.solved.analysed.results.iter())
        .find(|r| r.method == method)
        .expect("method ran");
    let p = result.points.iter().find(|p| p.name == point).unwrap();
    p.metrics.unwrap().peak_accel
}

#[test]
fn a_walker_with_its_body_converges_under_step_halving() {
    use crate::model::Method;
    let peaks: Vec<[f64; 2]> = [0.01, 0.005, 0.0025, 0.00125, 0.000625]
        .iter()
        .map(|&h| {
            let out = walker_with_interaction(h, vec![], true);
            [
                peak_at(&out, Method::Bending, "C"),
                peak_at(&out, Method::Coupled, "C"),
            ]
        })
        .collect();
    for k in 0..2 {
        let steps: Vec<f64> = peaks
            .windows(2)
            .map(|w| (w[0][k] - w[1][k]).abs())
            .collect();
        for pair in steps.windows(2) {
            assert!(pair[1] < pair[0] / 3.0, "{steps:?}");
        }
        // At the default 5 ms the peak is within 0.1 % of the extrapolated limit.
        let limit = peaks[4][k] + steps[3] / 3.0;
        assert!((peaks[1][k] - limit).abs() < 1e-3 * limit, "{peaks:?}");
    }
    // The body lowers the peak at C.
    let without = walker_with_interaction(0.005, vec![], false);
    assert!(peak_at(&without, Method::Coupled, "C") > peaks[1][1]);
}

#[test]
fn with_oscillators_the_factor_method_is_left_out_and_says_why() {
    let damper = fixed(MID, 400.0, 3.3, 0.08);
    let out = walker_with_interaction(0.005, vec![damper], false);
    assert_eq!(out.factors_dropped, Some(FACTORS_DO_NOT_APPLY));
    let methods: Vec<_> = out
        .solved
        .analysed
        .results
        .iter()
        .map(|r| r.method)
        .collect();
    assert!(!methods.contains(&crate::model::Method::Factors));
    let coupled = out.coupled.as_ref().unwrap();
    assert!(coupled.fixed[0].peak_stroke > 0.0 && coupled.fixed[0].peak_force > 0.0);
    // The damper's stroke peak is at least the largest sampled stroke.
    assert!(coupled.fixed[0].peak_stroke >= max_abs(&coupled.fixed[0].stroke));
}

/// One mode's response to one force, as the frameworks integrate it.
fn integrate_one(osc: sdof::Oscillator, grid: &TimeGrid, force: Vec<f64>) -> sdof::ModalResponse {
    let mut responses = sdof::integrate_all(osc, grid, vec![force], &mut StepCache::default());
    responses.pop().expect("one response per force")
}

/// A moving body's shapes as quadratics in time are the shapes at the places it passes, up to
/// the segment's end that `moving_shape` says they hold until, forwards, backwards, across
/// the deck and off its ends.
#[test]
fn a_moving_body_s_quadratic_shapes_are_the_shapes_where_it_walks() {
    let (deck, m1) = span(0.005, 0.1);
    let mut m2 = sine_mode(&deck, 7.1, 0.01, -0.2);
    // A second, antisymmetric mode, so the shapes are not all alike.
    for (k, s) in deck.sections.iter().enumerate() {
        let x = s.station / 40.0;
        m2.phi_w[k] = (TAU * x).sin();
        m2.phi_theta[k] = 0.05 * (TAU * x).cos();
    }
    let modes = [m1, m2];
    let system = System::new(Framework::Coupled, &deck, &modes, &[]);
    for (start, rate) in [
        (
            Place {
                station: 3.3,
                lateral: -0.4,
            },
            [1.31, 0.02],
        ),
        (
            Place {
                station: 20.0,
                lateral: 1.1,
            },
            [-1.2, -0.05],
        ),
        (
            Place {
                station: 38.7,
                lateral: 0.0,
            },
            [1.5, 0.0],
        ),
        (
            Place {
                station: -0.8,
                lateral: 0.3,
            },
            [1.0, 0.0],
        ),
        (
            Place {
                station: 40.0,
                lateral: 0.3,
            },
            [0.0, 0.1],
        ),
    ] {
        let mut hint = 0;
        let mut quadratic = vec![[0.0; 3]; modes.len()];
        let holds = system.moving_shape(start, rate, &mut hint, &mut quadratic);
        assert!(holds > 0.0, "{start:?}");
        let span = holds.min(5.0);
        for i in 0..=16 {
            let tau = span * i as f64 / 16.0;
            let place = Place {
                station: start.station + rate[0] * tau,
                lateral: start.lateral + rate[1] * tau,
            };
            let want = system.shape_at(place);
            for (j, c) in quadratic.iter().enumerate() {
                let got = c[0] + c[1] * tau + c[2] * tau * tau;
                assert!(
                    (got - want[j]).abs() <= 1e-12 * (1.0 + want[j].abs()),
                    "from {start:?} at τ = {tau}: mode {j} {got} against {}",
                    want[j]
                );
            }
        }
    }
}
