//! The front end's speed: parse + check of a large generated scenario (target ≤ 2 ms for
//! 1,000 sections and 3 modes), formatting it, and hostile inputs whose parse time must grow
//! linearly with their size (doubling the input doubles the time, no backtracking blow-up).

// The binary's allocator (src/main.rs), so that the benches time what `fbs` runs.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

use std::fmt::Write as _;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use fbs::source::Sources;

/// A deck of `n` sections over 2 m each with `modes` sinusoidal modes, two walkers, a crowd,
/// an analysis and checks: the shape of a real project, at 1,000 sections.
fn scenario(n: usize, modes: usize) -> String {
    let mut s = String::from(
        "footbridge \"Generated deck\"\n\ndeck {\n  sections (station m, mass kg, inertia kg*m^2, A m, C m) {\n",
    );
    for i in 0..n {
        let x = 2.0 * i as f64;
        let _ = writeln!(
            s,
            "    S{i}  {x:.2}  {:.3}  {:.3}  -1.{:02}  1.{:02}",
            2500.0 + (i % 7) as f64,
            2400.0 + (i % 5) as f64,
            40 + i % 13,
            60 + i % 11
        );
    }
    s.push_str("  }\n}\n");
    let length = 2.0 * (n - 1) as f64;
    for m in 1..=modes {
        let _ = write!(
            s,
            "\nmode V{m} {{\n  frequency {:.2} Hz\n  damping 0.5 %\n  shape (phi_w, phi_theta 1/m) {{\n",
            1.5 * m as f64
        );
        for i in 0..n {
            let phi = (std::f64::consts::PI * m as f64 * 2.0 * i as f64 / length).sin();
            let _ = writeln!(s, "    S{i}  {phi:.6}  {:.6}", 0.12 * phi);
        }
        s.push_str("  }\n}\n");
    }
    s.push_str(
        "
pedestrian walker { mass 75 kg  speed 1.34 m/s  path along C }
pedestrian sweep { mass 75 kg  speed 1.34 m/s  path offset -1.4 m to 1.6 m step 0.25 m }
crowd flow {
  density 0.2 to 1.5 step 0.1 ped/m^2
  runs 150
  speed normal(1.34 m/s, 0.26 m/s)
  mass lognormal(73.85 kg, 15.68 kg)
  duration 120 s
  seed 1
}
analysis { method bending, coupled, factors  response at S500 points A, G, C }
check \"comfort\": peak accel at C < 0.7 m/s^2
check \"crowd\": mean peak accel at C for flow < 1.0 m/s^2
rules en1990, setra { class II  comfort mean }
",
    );
    s
}

fn parse_and_check(c: &mut Criterion) {
    let text = scenario(1000, 3);
    fbs::check(Sources::in_memory("bench.fbs", text.clone()))
        .expect("the generated scenario is valid");
    let mut g = c.benchmark_group("front");
    g.throughput(Throughput::Bytes(text.len() as u64));
    g.bench_function("parse+check 1000 sections 3 modes", |b| {
        b.iter(|| fbs::check(Sources::in_memory("bench.fbs", text.clone())).unwrap())
    });
    g.bench_function("parse 1000 sections 3 modes", |b| {
        b.iter(|| fbs::syntax::parse(&text).unwrap())
    });
    g.bench_function("fmt 1000 sections 3 modes", |b| {
        b.iter(|| fbs::syntax::fmt::format_source(&text).unwrap())
    });
    g.finish();
}

/// Builds a hostile input of `n` repetitions.
type Generator = fn(usize) -> String;

/// Inputs built to make a backtracking parser slow: long runs of almost-valid repetitions
/// that fail only at the very end. Time per byte must stay flat as the size doubles.
fn hostile(c: &mut Criterion) {
    let cases: [(&str, Generator); 4] = [
        ("unclosed blocks", |n| "deck { ".repeat(n)),
        ("row that never ends", |n| {
            format!("deck {{ sections (station m) {{ S0 {}", "1 ".repeat(n))
        }),
        ("list missing its last unit", |n| {
            format!("crowd c {{ density {} 1 ,", "0.5 ped/m^2, ".repeat(n))
        }),
        ("range-like list", |n| {
            format!("pedestrian p {{ path offset {}", "1 m to 2 m, ".repeat(n))
        }),
    ];
    for (name, make) in cases {
        let mut g = c.benchmark_group(format!("hostile/{name}"));
        for n in [1_000, 2_000, 4_000, 8_000] {
            let text = make(n);
            g.throughput(Throughput::Bytes(text.len() as u64));
            g.bench_with_input(BenchmarkId::from_parameter(n), &text, |b, t| {
                b.iter(|| fbs::syntax::parse(t).unwrap_err())
            });
        }
        g.finish();
    }
}

criterion_group!(benches, parse_and_check, hostile);
criterion_main!(benches);
