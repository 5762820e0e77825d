//! `fbs lsp`'s work per keystroke: re-checking the Bumerang-like example after a one-character
//! edit — apply the edit, parse, check, index the names, convert the diagnostics, look up
//! `fbs.toml` — with a target of 5 ms.

// The binary's allocator (src/main.rs), so that the benches time what `fbs` runs.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

use std::path::Path;
use std::str::FromStr;

use criterion::{Criterion, criterion_group, criterion_main};
use fbs::lsp::{Snapshot, analyse};
use lsp_types::{Position, Range, TextDocumentContentChangeEvent, Uri};

fn one_char_edit(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/bumerang-synthetic.fbs");
    let text = std::fs::read_to_string(&path).unwrap();
    let uri = Uri::from_str(&format!("file://{}", path.display())).unwrap();
    let base = Snapshot::new(uri, 1, text.as_str());
    // The last digit of S1's mass, `2561.441466`, on line 12: a real change every time.
    let line = text
        .lines()
        .position(|l| l.trim_start().starts_with("S1 "))
        .unwrap() as u32;
    let column = text
        .lines()
        .nth(line as usize)
        .unwrap()
        .find("2561.441466")
        .unwrap() as u32
        + 10;
    let edit = |digit: &str| TextDocumentContentChangeEvent {
        range: Some(Range::new(
            Position::new(line, column),
            Position::new(line, column + 1),
        )),
        range_length: None,
        text: digit.into(),
    };
    let edits = [edit("7"), edit("6")];
    let checked = analyse(base.clone());
    assert!(
        checked.diagnostics[0].1.is_empty(),
        "the example checks clean"
    );
    let mut g = c.benchmark_group("lsp");
    let mut current = base;
    let mut i = 0;
    g.bench_function("re-check bumerang after a one-character edit", |b| {
        b.iter(|| {
            i += 1;
            current = current.changed(i + 1, std::slice::from_ref(&edits[i as usize % 2]));
            analyse(current.clone())
        })
    });
    g.finish();
}

criterion_group!(benches, one_char_edit);
criterion_main!(benches);
