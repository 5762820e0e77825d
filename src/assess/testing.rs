//! Test support: a small scenario and hand-made observations for check and rule tests.

use super::observations::{Observation, Stats, Value, Variant};
use crate::model::*;

/// Three sections, mode V1 at `frequency`, walker `w` and crowd `flow` at 0.5 and 0.8 ped/m²,
/// coupled and bending at S1 points A, G, C.
pub fn scenario(frequency: f64) -> Scenario {
    let section = |name: &str, station: f64| Section {
        name: name.into(),
        station,
        mass: 1000.0,
        inertia: 500.0,
        a: -1.5,
        c: 1.5,
        offsets: vec![],
    };
    Scenario {
        title: "test".into(),
        deck: Deck {
            sections: vec![section("S0", 0.0), section("S1", 10.0), section("S2", 20.0)],
            offset_names: vec![],
            walkway_width: None,
        },
        dampers: vec![],
        modes: vec![Mode {
            name: "V1".into(),
            frequency,
            damping: 0.005,
            phi_w: vec![0.0, 1.0, 0.0],
            phi_theta: vec![0.0, 0.1, 0.0],
        }],
        cases: vec![
            LoadCase::Pedestrian(Pedestrian {
                name: "w".into(),
                weight: 700.0,
                speed: 1.34,
                pacing: Pacing::FromSpeed,
                path: Path::Along {
                    line: DeckLine::C,
                    inset: 0.0,
                },
                step_width: 0.0,
                start: 0,
                end: 2,
                interaction: None,
            }),
            LoadCase::Crowd(Crowd {
                name: "flow".into(),
                densities: vec![0.5, 0.8],
                runs: 10,
                speed: Normal {
                    mean: 1.34,
                    sd: 0.26,
                },
                mass: LogNormal {
                    mean: 73.85,
                    sd: 15.68,
                },
                duration: 60.0,
                warmup: 20.0,
                seed: 1,
                direction: Direction::Forward,
                interaction: None,
            }),
        ],
        analysis: Analysis {
            methods: vec![Method::Bending, Method::Coupled],
            responses: vec![Response {
                section: 1,
                points: ["A", "G", "C"]
                    .iter()
                    .zip([-1.5, 0.0, 1.5])
                    .map(|(n, e)| Point {
                        name: (*n).into(),
                        e,
                    })
                    .collect(),
            }],
            time_step: 0.005,
            variation: Vec::new(),
            comparison: true,
        },
        checks: vec![],
        rules: RuleSelection::default(),
    }
}

/// A peak-acceleration row at S1 for point index `point` (0 A, 1 G, 2 C).
pub fn walker(method: Method, point: usize, value: f64) -> Observation {
    Observation {
        case: 0,
        variant: Variant::Walker { offset: None },
        method,
        response: 0,
        point,
        metric: Metric::PeakAccel,
        value: Value::Walker(value),
    }
}

/// A crowd peak-acceleration row with the given mean (sd 10 % of it, p95 and max above).
pub fn crowd(method: Method, index: usize, point: usize, mean: f64) -> Observation {
    let density = [0.5, 0.8][index];
    Observation {
        case: 1,
        variant: Variant::Crowd { index, density },
        method,
        response: 0,
        point,
        metric: Metric::PeakAccel,
        value: Value::Crowd(Stats {
            mean,
            sd: 0.1 * mean,
            p95: 1.2 * mean,
            max: 1.3 * mean,
            ci: None,
        }),
    }
}

/// A check on C by coupled over all cases.
pub fn check(name: &str, stat: Stat, op: Op, limit: f64) -> Check {
    Check {
        name: name.into(),
        stat,
        metric: Metric::PeakAccel,
        point: "C".into(),
        responses: vec![0],
        cases: vec![0, 1],
        method: Method::Coupled,
        op,
        limit,
    }
}
