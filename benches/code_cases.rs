//! Design-code load cases (issue 10): every sheet of the Bumerang-like example's code cases
//! (Sétra classes II and I, HIVOSS TC3, UK NA walkers, joggers and crowd; 38 sections, one
//! mode, three methods at three points). The UK NA walkers and joggers are integrated in time
//! on five lines each, so they dominate. Then the same with one tuned mass damper.

// The binary's allocator (src/main.rs), so that the benches time what `fbs` runs.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

use criterion::{Criterion, criterion_group, criterion_main};

#[path = "../tests/support/bumerang_code_cases.rs"]
mod bumerang_code_cases;

fn all_code_cases(c: &mut Criterion) {
    let scenario = bumerang_code_cases::scenario();
    assert_eq!(fbs::solve::code::sheets(&scenario).unwrap().len(), 6);
    c.bench_function("code/bumerang, all 6 code cases", |b| {
        b.iter(|| fbs::solve::code::sheets(&scenario).expect("solves"))
    });
    // The same with the TMD of `bumerang-tmd.fbs`: the area loads solved in the frequency
    // domain with the damper, each point at its worst forcing frequency.
    let damped = bumerang_code_cases::with_tmd();
    assert!(
        fbs::solve::code::sheets(&damped).unwrap()[0]
            .without
            .is_some()
    );
    c.bench_function("code/bumerang, all 6 code cases, one TMD", |b| {
        b.iter(|| fbs::solve::code::sheets(&damped).expect("solves"))
    });
}

criterion_group!(benches, all_code_cases);
criterion_main!(benches);
