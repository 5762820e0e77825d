//! Crowd simulator benchmarks (issue 5, item 8).
//!
//! `cargo bench --bench crowd` runs:
//! - `sfm_step/N`: one Social Force step of N = 100, 400 and 1,000 pedestrians at
//!   1.0 ped/m² on a 3.5 m wide ring (length N / 3.5 m). Agent-steps per second = N / median.
//! - `realisation/bumerang_1.0`: one whole realisation (20 s warm-up + 120 s, SFM and
//!   footsteps) on the Bumerang-like deck at 1.0 ped/m².
//! - `crowd_job/bumerang_1.0`: the same realisation as the solver runs it, through the
//!   structure too (modal forces, oscillators and metrics of all three methods at S22), with
//!   its throughput in agent-steps (pedestrians × SFM steps) per second.
//! - `crowd_job/bumerang_1.0, interaction`: the same job with `interaction { model
//!   shahabpoor-2016 }` in the crowd case (issue 13: ≤ 3× the job without): every pedestrian's
//!   body follows its simulated heel strikes over the deck, and the structure also runs
//!   without them for the report's comparison.

// The binary's allocator (src/main.rs), so that the benches time what `fbs` runs.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use fbs::model::{Checked, Scenario};
use fbs::plan::crowd_size;
use fbs::solve::crowd::{Agents, Population, Sfm, SfmParams, Walls};
use fbs::solve::crowd_study::{JobId, Record, Window, realise};
use fbs::source::Sources;

#[path = "../tests/support/bumerang.rs"]
mod bumerang;

fn sfm_step(c: &mut Criterion) {
    let params = SfmParams::default();
    let mut group = c.benchmark_group("sfm_step");
    for n in [100usize, 400, 1000] {
        let walls = Walls::rectangle(n as f64 / 3.5, 3.5);
        let mut agents = Agents::populate(
            &walls,
            n,
            &Population::paper(),
            &params,
            &mut JobId::default().rng(1),
        )
        .unwrap();
        let mut sfm = Sfm::new(&walls, &params);
        // Let the crowd settle into its walking state first.
        for _ in 0..200 {
            sfm.step(&mut agents, &walls, &params).unwrap();
        }
        group.throughput(Throughput::Elements(n as u64));
        group.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
            b.iter(|| sfm.step(&mut agents, &walls, &params).unwrap())
        });
    }
    group.finish();
}

fn realisation(c: &mut Criterion) {
    let params = SfmParams::default();
    let walls = Walls::from_deck(&bumerang::deck());
    let window = Window {
        warmup: 20.0,
        duration: 120.0,
    };
    let mut group = c.benchmark_group("realisation");
    group.sample_size(10);
    group.bench_function("bumerang_1.0", |b| {
        b.iter(|| {
            realise(
                &walls,
                &Population::paper(),
                1.0,
                window,
                &params,
                &mut JobId::default().rng(1),
                Record::FOOTFALLS,
            )
            .unwrap()
        })
    });
    group.finish();
}

/// The Bumerang-like deck with one crowd case at 1.0 ped/m², `extra` written in the crowd block.
fn crowd_scenario(extra: &str) -> Checked<Scenario> {
    let text = include_str!("../scenarios/bumerang-synthetic.fbs");
    let deck_and_modes = &text[..text
        .find("# The paper's three test subjects")
        .expect("layout")];
    let text = format!(
        "{deck_and_modes}
         crowd flow {{ density 1.0 ped/m^2  runs 1  speed normal(1.34 m/s, 0.26 m/s)
           mass lognormal(73.85 kg, 15.68 kg)  duration 120 s  warmup 20 s  seed 1 {extra} }}
         analysis {{ method bending, coupled, factors  response at S22 points A, G, C }}"
    );
    match fbs::check(Sources::in_memory("bench.fbs", text)) {
        Ok(loaded) => loaded.output.scenario,
        Err(failure) => panic!("{}", failure.render(fbs::diag::Style::Plain)),
    }
}

fn crowd_job(c: &mut Criterion) {
    let params = SfmParams::default();
    let steps = (140.0 / params.dt).round() as u64;
    let mut group = c.benchmark_group("crowd_job");
    group.sample_size(10);
    // The same realisation without and with the walkers' bodies (issue 13: ≤ 3× for
    // interaction); the second runs the structure twice, with the bodies following the
    // simulated trajectories and without them for the report's comparison.
    for (label, extra) in [
        ("bumerang_1.0", ""),
        (
            "bumerang_1.0, interaction",
            "interaction { model shahabpoor-2016 }",
        ),
    ] {
        let scenario = crowd_scenario(extra);
        let jobs = fbs::plan::plan(&scenario);
        assert_eq!(jobs.len(), 1);
        let n = crowd_size(1.0, scenario.deck.area()) as u64;
        group.throughput(Throughput::Elements(n * steps));
        group.bench_function(label, |b| {
            b.iter(|| fbs::solve::run_job(&scenario, &jobs[0]).expect("solves"))
        });
    }
    group.finish();
}

criterion_group!(benches, sfm_step, realisation, crowd_job);
criterion_main!(benches);
