//! Single-walker solver speed: one crossing of the Bumerang-like deck, the same with its mode
//! repeated (1, 2, 4 and 8 modes: the README's scaling table), and the 17-offset d–e sweep of
//! the paper's Section 4.1. Scenarios are built by parsing text, as a user's are.
//!
//! With attached oscillators (issue 13; target ≤ 2× the plain crossing): the same crossing
//! with a Den Hartog damper (μ = 2 % on the coupled effective mass at C of S22), with the
//! walker's body (human–structure interaction), and with both.

// The binary's allocator (src/main.rs), so that the benches time what `fbs` runs.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

use criterion::{Criterion, criterion_group, criterion_main};
use fbs::model::{Checked, LoadCase, Scenario};
use fbs::plan::Job;
use fbs::solve::attached::human::WalkingHuman;
use fbs::solve::attached::tuning::den_hartog_damper;
use fbs::solve::attached::{self, Attachments, Framework, Moving, Place};
use fbs::solve::frameworks::{self, Input, Start};
use fbs::solve::walk;
use fbs::source::Sources;

/// The Bumerang-like example with its load cases and analysis replaced by `cases`.
fn bumerang_with(cases: &str) -> Checked<Scenario> {
    bumerang_with_modes(1, cases)
}

/// The same with `modes` modes: V2 and copies of it 1 % apart in frequency, below it (so that
/// the integration step stays 5 ms).
fn bumerang_with_modes(modes: usize, cases: &str) -> Checked<Scenario> {
    let text = include_str!("../scenarios/bumerang-synthetic.fbs");
    let deck_and_modes = &text[..text
        .find("# The paper's three test subjects")
        .expect("layout")];
    let v2 = &text[text.find("mode V2 {").expect("mode V2")..];
    let v2 = &v2[..v2.find("\n}\n").expect("closed") + 3];
    let copies: String = (1..modes)
        .map(|k| {
            v2.replace("mode V2", &format!("mode V2_{k}")).replace(
                "frequency 3.38 Hz",
                &format!("frequency {:.4} Hz", 3.38 * (1.0 - 0.01 * k as f64)),
            )
        })
        .collect();
    let text = format!("{deck_and_modes}\n{copies}\n{cases}\n");
    match fbs::check(Sources::in_memory("bench.fbs", text)) {
        Ok(loaded) => loaded.output.scenario,
        Err(failure) => panic!("{}", failure.render(fbs::diag::Style::Plain)),
    }
}

fn one_walker(c: &mut Criterion) {
    let scenario = bumerang_with(
        "pedestrian subject_65 { mass 65 kg  speed 1.34 m/s  path along C }
         analysis { response at S22 points A, G, C }",
    );
    let jobs = fbs::plan::plan(&scenario);
    assert_eq!(jobs.len(), 1);
    c.bench_function("walker/bumerang crossing, 1 mode, 5 ms", |b| {
        b.iter(|| fbs::solve::run_job(&scenario, &jobs[0]).expect("solves"))
    });
}

fn modes(c: &mut Criterion) {
    let mut group = c.benchmark_group("walker/modes");
    for modes in [1, 2, 4, 8] {
        let scenario = bumerang_with_modes(
            modes,
            "pedestrian subject_65 { mass 65 kg  speed 1.34 m/s  path along C }
             analysis { response at S22 points A, G, C }",
        );
        assert_eq!(scenario.modes.len(), modes);
        let jobs = fbs::plan::plan(&scenario);
        group.bench_function(modes.to_string(), |b| {
            b.iter(|| fbs::solve::run_job(&scenario, &jobs[0]).expect("solves"))
        });
    }
    group.finish();
}

fn offset_sweep(c: &mut Criterion) {
    let scenario = bumerang_with(
        "pedestrian sweep { mass 65 kg  speed 1.34 m/s  path offset -1.81 m to 2.19 m step 0.25 m }
         analysis { response at S22 points A, point p1 -0.9 m, G, point p2 1.1 m, C }",
    );
    let jobs = fbs::plan::plan(&scenario);
    assert_eq!(jobs.len(), 17);
    c.bench_function("walker/17-offset sweep, 5 points", |b| {
        b.iter(|| fbs::solve::run(&scenario, &jobs).expect("solves"))
    });
}

/// The walker job of `fbs::solve::run_job` with `attachments` on the deck.
fn crossing(
    scenario: &Scenario,
    job: &Job,
    attachments: &Attachments,
) -> attached::AttachedAnalysis {
    let (Job::Walker(job), LoadCase::Pedestrian(walker)) = (job, &scenario.cases[0]) else {
        unreachable!("one walker job")
    };
    let deck = &scenario.deck;
    let walk = walk::walk(deck, walker, &job.path);
    let step = frameworks::max_step(&scenario.analysis, &scenario.modes);
    let grid = attachments.walker_grid(&walk.footfalls, walk.duration, step);
    let arm = |z: usize| job.path.lateral(deck, deck.sections[z].station);
    let input = Input {
        start: Start::Rest,
        deck,
        modes: &scenario.modes,
        analysis: &scenario.analysis,
        footfalls: &walk.footfalls,
        cancel: None,
    };
    attached::analyse(input, grid, arm, attachments).expect("solves")
}

fn with_oscillators(c: &mut Criterion) {
    let scenario = bumerang_with(
        "pedestrian subject_65 { mass 65 kg  speed 1.34 m/s  path along C }
         analysis { response at S22 points A, G, C }",
    );
    let jobs = fbs::plan::plan(&scenario);
    let (Job::Walker(job), LoadCase::Pedestrian(walker)) = (&jobs[0], &scenario.cases[0]) else {
        unreachable!("one walker job")
    };
    let deck = &scenario.deck;
    let s22 = &deck.sections[22];
    let at_c = Place {
        station: s22.station,
        lateral: s22.c,
    };
    let mode = &scenario.modes[0];
    let tmd = den_hartog_damper("tmd", Framework::Coupled, deck, mode, at_c, 0.02).expect("tuned");
    let body = Moving::walker(deck, walker, &job.path, WalkingHuman::default());
    // The first is the baseline the others' cost is compared with (issue 13: ≤ 2× for a TMD).
    let cases = [
        ("nothing attached", vec![], vec![]),
        ("1 TMD", vec![tmd.clone()], vec![]),
        ("walker's body", vec![], vec![body.clone()]),
        ("1 TMD and walker's body", vec![tmd], vec![body]),
    ];
    for (label, fixed, moving) in cases {
        let attachments = Attachments { fixed, moving };
        c.bench_function(&format!("walker/bumerang crossing + {label}"), |b| {
            b.iter(|| crossing(&scenario, &jobs[0], &attachments))
        });
    }
}

criterion_group!(benches, one_walker, modes, offset_sweep, with_oscillators);
criterion_main!(benches);
