//! A mutation fuzzer over the example scenarios (issue 15): character flips, token splices and
//! numeric extremes, each mutant through `check`, `fmt` and — when it is valid and small — a
//! run with every crowd cut to one realisation. Nothing may panic, the formatter must keep
//! its fixed point, and no verdict may rest on a number that is not finite.
//!
//! Why not cargo-fuzz: libFuzzer needs a nightly toolchain and CI has stable Rust only; and
//! proptest's shrinking buys little where an input is a whole scenario. This is a plain loop
//! over a seeded ChaCha stream, so a failure names the seed that reproduces it.
//!
//! - `cargo test --test fuzz` runs [`SMOKE_CASES`] mutants (about half a minute on 2 cores), and every
//!   saved crash in `tests/fuzz-crashes/` as a regression.
//! - `FBS_FUZZ_SECONDS=1800 cargo test --release --test fuzz -- --ignored --nocapture` is a
//!   campaign of that many seconds from a seed of the clock (or `FBS_FUZZ_SEED`); it prints
//!   how many mutants it tried and ran, and saves every crashing input in
//!   `tests/fuzz-crashes/` for the smoke test to keep.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use rand::{Rng, RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use fbs::budget::{Budget, Estimate};
use fbs::source::Sources;
use fbs::syntax::fmt::format_source;

/// The tokens spliced into scenarios.
#[path = "support/tokens.rs"]
mod tokens;
use tokens::TOKENS;

const CORPUS: &[&str] = &[
    include_str!("../scenarios/simply-supported.fbs"),
    include_str!("../scenarios/crowd-quick.fbs"),
    include_str!("../scenarios/bumerang-synthetic.fbs"),
    include_str!("../scenarios/two-modes.fbs"),
];

/// Mutants of the smoke test under `cargo test`.
const SMOKE_CASES: usize = 10_000;

/// At most one mutant in this many is run (checking is cheap, running is not).
const RUN_EVERY: usize = 10;

/// The work a fuzzed run may take: a few hundred milliseconds.
const RUN_BUDGET: Budget = Budget {
    instructions: 2e9,
    bytes: 2e8,
};

/// Numbers that broke fbs once, or sit at the edges of a float.
const EXTREMES: &[&str] = &[
    "0", "-0", "1", "-1", "5e-324", "1e-308", "1e-300", "1e-160", "1e-6", "0.004", "2.5", "100000",
    "1e6", "1e100", "1e160", "1e300", "1e301", "1e308", "1e309", "-1e300",
];

fn mutate(text: &str, rng: &mut impl Rng) -> String {
    let mut chars: Vec<char> = text.chars().collect();
    for _ in 0..rng.random_range(1..=4) {
        match rng.random_range(0..5) {
            // A character flipped to another printable one, or deleted.
            0 if !chars.is_empty() => {
                let at = rng.random_range(0..chars.len());
                if rng.random_bool(0.3) {
                    chars.remove(at);
                } else {
                    chars[at] = char::from(rng.random_range(b' '..=b'~'));
                }
            }
            // A token spliced in.
            1 => {
                let at = rng.random_range(0..=chars.len());
                let token = format!(" {} ", TOKENS[rng.random_range(0..TOKENS.len())]);
                chars.splice(at..at, token.chars());
            }
            // A line repeated or cut out.
            2 => {
                let text: String = chars.iter().collect();
                let mut lines: Vec<&str> = text.lines().collect();
                let at = rng.random_range(0..lines.len().max(1));
                if rng.random_bool(0.5) && at < lines.len() {
                    lines.insert(at, lines[at]);
                } else if at < lines.len() {
                    lines.remove(at);
                }
                chars = lines.join("\n").chars().collect();
            }
            // A number replaced by an extreme, or scaled.
            _ => {
                let text: String = chars.iter().collect();
                let numbers: Vec<(usize, usize)> = number_spans(&text);
                if numbers.is_empty() {
                    continue;
                }
                let (start, end) = numbers[rng.random_range(0..numbers.len())];
                let with = if rng.random_bool(0.8) {
                    EXTREMES[rng.random_range(0..EXTREMES.len())].to_owned()
                } else {
                    format!("{}e{}", &text[start..end], rng.random_range(-320..320))
                };
                chars = format!("{}{with}{}", &text[..start], &text[end..])
                    .chars()
                    .collect();
            }
        }
    }
    chars.into_iter().collect()
}

/// Byte ranges of the numbers in `text` (digits after a space, a sign or a bracket).
fn number_spans(text: &str) -> Vec<(usize, usize)> {
    let bytes = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        let starts = bytes[i].is_ascii_digit()
            && (i == 0 || matches!(bytes[i - 1], b' ' | b'-' | b'(' | b',' | b'\n'));
        if starts {
            let start = i;
            while i < bytes.len() && (bytes[i].is_ascii_digit() || matches!(bytes[i], b'.' | b'e'))
            {
                i += 1;
            }
            out.push((start, i));
        }
        i += 1;
    }
    out
}

/// What one mutant did.
#[derive(Debug, Default, Clone, Copy)]
struct Tally {
    tried: usize,
    valid: usize,
    ran: usize,
}

/// Checks, formats and maybe runs `text`; `Err` with what went wrong.
fn exercise(text: &str, run: bool, tally: &mut Tally) -> Result<(), String> {
    tally.tried += 1;
    if let Ok(formatted) = format_source(text) {
        let again = format_source(&formatted).map_err(|_| "formatted text does not parse")?;
        if again != formatted {
            return Err("fmt is not idempotent".into());
        }
    }
    let loaded = match fbs::check(Sources::in_memory("fuzz.fbs", text)) {
        Ok(loaded) => loaded,
        Err(failure) => {
            let _ = failure.render(fbs::diag::Style::Plain);
            return Ok(());
        }
    };
    tally.valid += 1;
    let _ = fbs::summary::summary(&loaded);
    if !run {
        return Ok(());
    }
    let scenario = loaded.scenario.clone().with_crowd_runs(1);
    if Estimate::of(&scenario, 1)
        .within(&RUN_BUDGET, &loaded)
        .is_err()
    {
        return Ok(());
    }
    tally.ran += 1;
    let one_run = fbs::pipeline::Options { max_runs: Some(1) };
    let report = fbs::pipeline::run("fuzz", &loaded, &[], one_run)
        .map_err(|e| format!("a valid scenario failed to run: {e}"))?;
    for check in &report.checks {
        if check.value.is_some_and(|v| !v.is_finite()) {
            return Err(format!("check `{}` has a non-finite value", check.name));
        }
    }
    for check in &report.checks {
        let pass = check.outcome == fbs::assess::outcome::Outcome::Pass;
        if pass && check.value.is_none() {
            return Err(format!("check `{}` passes without a value", check.name));
        }
    }
    for format in fbs::report::Format::ALL {
        let _ = fbs::report::render(&report, format, false);
    }
    Ok(())
}

/// One mutant from `seed`, exercised with panics caught: the input and what failed.
fn case(seed: u64, tally: &mut Tally) -> Result<(), (String, String)> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let base = CORPUS[rng.random_range(0..CORPUS.len())];
    let text = mutate(base, &mut rng);
    let run = rng.random_range(0..RUN_EVERY) == 0;
    match catch_unwind(AssertUnwindSafe(|| exercise(&text, run, tally))) {
        Ok(Ok(())) => Ok(()),
        Ok(Err(why)) => Err((text, why)),
        Err(panic) => {
            let why = panic
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_default();
            Err((text, format!("panic: {why}")))
        }
    }
}

fn crashes() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fuzz-crashes")
}

#[test]
fn mutated_scenarios_never_panic_nor_reach_a_non_finite_verdict() {
    let mut tally = Tally::default();
    let mut failures = Vec::new();
    for seed in 0..SMOKE_CASES as u64 {
        if let Err((text, why)) = case(seed, &mut tally) {
            failures.push(format!("seed {seed}: {why}\n{text}"));
        }
    }
    // Inputs a campaign once found stay fixed.
    for entry in std::fs::read_dir(crashes()).into_iter().flatten().flatten() {
        let text = std::fs::read_to_string(entry.path()).unwrap();
        let result = catch_unwind(AssertUnwindSafe(|| exercise(&text, true, &mut tally)));
        if !matches!(result, Ok(Ok(()))) {
            failures.push(format!("{} fails again", entry.path().display()));
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} mutants failed:\n{}",
        failures.len(),
        tally.tried,
        failures.join("\n---\n")
    );
    // The mutants reach every stage: most are refused, enough are valid, some run.
    assert!(tally.valid > SMOKE_CASES / 20, "{tally:?}");
    assert!(tally.ran > SMOKE_CASES / RUN_EVERY / 20, "{tally:?}");
}

#[test]
#[ignore = "a campaign: FBS_FUZZ_SECONDS=1800 cargo test --release --test fuzz -- --ignored"]
fn campaign() {
    let seconds = std::env::var("FBS_FUZZ_SECONDS").map_or(60, |s| s.parse().unwrap_or(60));
    let start_seed = std::env::var("FBS_FUZZ_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| {
            std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map_or(0, |d| d.as_secs())
                << 20
        });
    // The panics are caught and saved: keep their messages off the terminal.
    std::panic::set_hook(Box::new(|_| {}));
    let deadline = Instant::now() + Duration::from_secs(seconds);
    let mut tally = Tally::default();
    let mut saved = Vec::new();
    let mut seed = start_seed;
    while Instant::now() < deadline {
        if let Err((text, why)) = case(seed, &mut tally) {
            std::fs::create_dir_all(crashes()).unwrap();
            let path = crashes().join(format!("seed-{seed}.fbs"));
            std::fs::write(&path, format!("# {}\n{text}", why.replace('\n', " "))).unwrap();
            saved.push(format!("{}: {why}", path.display()));
        }
        seed += 1;
    }
    let _ = std::panic::take_hook();
    println!(
        "fuzz campaign: {seconds} s from seed {start_seed}: {} mutants, {} valid, {} run, {} failing",
        tally.tried,
        tally.valid,
        tally.ran,
        saved.len()
    );
    assert!(saved.is_empty(), "saved:\n{}", saved.join("\n"));
}
