//! Test support: small checked scenarios built directly, without the front end.

use crate::model::{
    Analysis, Checked, Deck, LoadCase, Method, Mode, Pacing, Path, Pedestrian, Point, Response,
    RuleSelection, Scenario, Section,
};

/// A uniform deck of `sections` equally spaced sections over `length` m with lumped tributary
/// masses (`mass_per_length` kg/m) and inertias (`inertia_per_length` kg·m²/m), edges at `a`, `c`.
pub fn uniform_deck(
    length: f64,
    sections: usize,
    mass_per_length: f64,
    inertia_per_length: f64,
    (a, c): (f64, f64),
) -> Deck {
    let spacing = length / (sections - 1) as f64;
    Deck {
        sections: (0..sections)
            .map(|k| {
                let tributary = if k == 0 || k == sections - 1 {
                    0.5 * spacing
                } else {
                    spacing
                };
                Section {
                    name: format!("S{k}"),
                    station: k as f64 * spacing,
                    mass: mass_per_length * tributary,
                    inertia: inertia_per_length * tributary,
                    a,
                    c,
                    offsets: vec![],
                }
            })
            .collect(),
        offset_names: vec![],
        walkway_width: None,
    }
}

/// The first mode of a simply supported span: φ_w = sin(πx/L), φ_θ = `torsion` · φ_w (1/m).
pub fn sine_mode(deck: &Deck, frequency: f64, damping: f64, torsion: f64) -> Mode {
    let (start, length) = (deck.start(), deck.length());
    let phi_w: Vec<f64> = deck
        .sections
        .iter()
        .map(|s| (std::f64::consts::PI * (s.station - start) / length).sin())
        .collect();
    Mode {
        name: "V1".into(),
        frequency,
        damping,
        phi_theta: phi_w.iter().map(|p| torsion * p).collect(),
        phi_w,
    }
}

/// A walker of `mass` kg at `speed` m/s on `path`, crossing the whole deck forwards.
pub fn walker(deck: &Deck, name: &str, mass: f64, speed: f64, path: Path) -> Pedestrian {
    Pedestrian {
        name: name.into(),
        weight: mass * 9.81,
        speed,
        pacing: Pacing::FromSpeed,
        path,
        step_width: 0.0,
        start: 0,
        end: deck.sections.len() - 1,
        interaction: None,
    }
}

/// An analysis at one section with the named points (name, e), all three methods.
pub fn analysis(section: usize, points: &[(&str, f64)], time_step: f64) -> Analysis {
    Analysis {
        methods: Method::ALL.to_vec(),
        responses: vec![Response {
            section,
            points: points
                .iter()
                .map(|&(name, e)| Point {
                    name: name.into(),
                    e,
                })
                .collect(),
        }],
        time_step,
        variation: Vec::new(),
        comparison: true,
    }
}

/// A checked scenario of walkers.
pub fn scenario(
    deck: Deck,
    modes: Vec<Mode>,
    walkers: Vec<Pedestrian>,
    analysis: Analysis,
) -> Checked<Scenario> {
    Checked::new(Scenario {
        title: "test".into(),
        deck,
        modes,
        dampers: vec![],
        cases: walkers.into_iter().map(LoadCase::Pedestrian).collect(),
        analysis,
        checks: vec![],
        rules: RuleSelection::default(),
    })
}
