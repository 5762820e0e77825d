//! Oscillators attached to the deck (issue 13) at crowd scale, on the Bumerang-like deck with
//! its mode V2 (both frameworks, response at S22).
//!
//! - `crowd structure/1.0 ped/m², footfalls only`: the structural part of one crowd job at
//!   1.0 ped/m² (the footfalls of one realisation, 120 s window), as the crowd study runs it.
//! - `crowd structure/1.0 ped/m², with interaction`: the same with every pedestrian's body
//!   attached (human–structure interaction). Here the bodies walk straight tracks at speeds
//!   drawn like the crowd's, one track per pass over the deck, so their number and their moves
//!   are those of the crowd; the whole job with the bodies following the simulated heel
//!   strikes is `crowd`'s `crowd_job/bumerang_1.0, interaction`.
//! - `bodies/N`: 10 s of the structure with N moving bodies and no footfalls: the cost per
//!   step of N moving oscillators (per body-step: median / (N × steps)).
//!
//! The realisation itself (the Social Force simulation) is `crowd`'s `realisation/bumerang_1.0`:
//! a crowd job is that plus the structural part.

// The binary's allocator (src/main.rs), so that the benches time what `fbs` runs.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use fbs::model::{Checked, LoadCase, Scenario};
use fbs::plan::crowd_size;
use fbs::solve::attached::human::WalkingHuman;
use fbs::solve::attached::{self, Attachments, Moving, Track, TrackPoint};
use fbs::solve::crowd::{Population, SfmParams, Walls};
use fbs::solve::crowd_study::{JobId, Record, Window, realise};
use fbs::solve::frameworks::{self, Input, Start};
use fbs::solve::grid::TimeGrid;
use fbs::solve::load::Footfall;
use fbs::source::Sources;
use rand::RngExt;

const WINDOW: Window = Window {
    warmup: 20.0,
    duration: 120.0,
};

fn bumerang() -> Checked<Scenario> {
    let text = include_str!("../scenarios/bumerang-synthetic.fbs");
    match fbs::check(Sources::in_memory("bench.fbs", text.to_string())) {
        Ok(loaded) => loaded.output.scenario,
        Err(failure) => panic!("{}", failure.render(fbs::diag::Style::Plain)),
    }
}

/// The footfalls of one realisation at `density`.
fn footfalls(scenario: &Scenario, density: f64) -> Vec<Footfall> {
    let crowd = scenario
        .cases
        .iter()
        .find_map(|c| match c {
            LoadCase::Crowd(crowd) => Some(crowd),
            _ => None,
        })
        .expect("a crowd case");
    let walls = Walls::from_deck(&scenario.deck);
    let params = SfmParams::default();
    let mut rng = JobId::default().rng(1);
    let population = Population::from(crowd);
    realise(
        &walls,
        &population,
        density,
        WINDOW,
        &params,
        &mut rng,
        Record::FOOTFALLS,
    )
    .expect("realises")
    .footfalls
}

/// `n` walkers' bodies on straight tracks over `duration` s: each starts at a random station
/// and offset, walks forwards at 1.34 ± 0.26 m/s and, at the end of the deck, starts a new pass
/// at its start.
fn bodies(scenario: &Scenario, n: usize, duration: f64) -> Vec<Moving> {
    let deck = &scenario.deck;
    let (start, length) = (deck.start(), deck.length());
    let mut rng = JobId::default().rng(2);
    let human = WalkingHuman::default();
    let mut out = Vec::new();
    for _ in 0..n {
        // Uniform with the crowd's mean and standard deviation: √12 × 0.26 m/s wide.
        let speed = (1.34 + 0.26 * 12f64.sqrt() * (rng.random::<f64>() - 0.5)).clamp(0.6, 2.2);
        let mass = 60.0 + 30.0 * rng.random::<f64>();
        let section = &deck.sections[deck.locate(start + length * rng.random::<f64>()).section];
        let lateral = section.a + 0.3 + (section.c - section.a - 0.6) * rng.random::<f64>();
        let (mut t, mut station) = (0.0, start + length * rng.random::<f64>());
        while t < duration {
            let end = t + (start + length - station) / speed;
            let point = |time, station| TrackPoint {
                time,
                station,
                lateral,
            };
            out.push(Moving {
                track: Track::new(vec![point(t, station), point(end, start + length)]),
                body: human.body(mass),
            });
            (t, station) = (end, start);
        }
    }
    out
}

fn crowd_structure(c: &mut Criterion) {
    let scenario = bumerang();
    let deck = &scenario.deck;
    let footfalls = footfalls(&scenario, 1.0);
    let n = crowd_size(1.0, deck.area());
    let attachments = Attachments {
        fixed: vec![],
        moving: bodies(&scenario, n, WINDOW.duration),
    };
    let step = frameworks::max_step(&scenario.analysis, &scenario.modes);
    let grid = || TimeGrid::uniform(0.0, WINDOW.duration, step);
    let centreline = |z: usize| 0.5 * (deck.sections[z].a + deck.sections[z].c);
    let mut group = c.benchmark_group("crowd structure");
    group.sample_size(10);
    let input = Input {
        start: Start::Equilibrium,
        deck,
        modes: &scenario.modes,
        analysis: &scenario.analysis,
        footfalls: &footfalls,
        cancel: None,
    };
    group.bench_function("1.0 ped/m², footfalls only", |b| {
        b.iter(|| frameworks::analyse_from(input, grid(), centreline).expect("solves"))
    });
    group.bench_function(format!("1.0 ped/m², with interaction ({n} bodies)"), |b| {
        b.iter(|| attached::analyse(input, grid(), centreline, &attachments).expect("solves"))
    });
    group.finish();
}

fn per_body_step(c: &mut Criterion) {
    let scenario = bumerang();
    let deck = &scenario.deck;
    let system = attached::System::new(attached::Framework::Coupled, deck, &scenario.modes, &[]);
    let grid = TimeGrid::uniform(0.0, 10.0, 0.005);
    let mut group = c.benchmark_group("bodies");
    group.sample_size(10);
    for n in [100usize, 300, 1000] {
        let moving = bodies(&scenario, n, 10.0);
        group.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
            b.iter(|| {
                let forces = vec![Some(vec![0.0; grid.len()])];
                attached::integrate(&system, &moving, forces, &grid, None).expect("solves")
            })
        });
    }
    group.finish();
}

criterion_group!(benches, crowd_structure, per_body_step);
criterion_main!(benches);
