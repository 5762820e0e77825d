//! No input makes the front end panic: arbitrary bytes, soups of the language's own tokens,
//! and valid scenarios with tokens cut out or inserted. Whenever such an input parses, the
//! formatter keeps its meaning: the formatted text parses, checks to the same result, and
//! formats to itself.

use proptest::prelude::*;

use fbs::source::Sources;
use fbs::syntax::fmt::format_source;

const BUMERANG: &str = include_str!("../scenarios/bumerang-synthetic.fbs");
const SIMPLE: &str = include_str!("../scenarios/simply-supported.fbs");
/// Design-code cases and a walkway.
const WARREN: &str = include_str!("../scenarios/setra-warren.fbs");

#[path = "support/tokens.rs"]
mod tokens;
use tokens::TOKENS;

/// Byte offsets of the spaces and newlines between tokens (outside strings and comments),
/// where a comment or blank line may be inserted without changing the tokens.
fn gaps(text: &str) -> Vec<usize> {
    let comments = fbs::syntax::lex::comments(text);
    let mut in_string = false;
    let mut out = Vec::new();
    for (i, c) in text.char_indices() {
        let in_comment = comments.iter().any(|k| k.span.range().contains(&i));
        match c {
            '"' if !in_comment => in_string = !in_string,
            ' ' | '\n' if !in_string && !in_comment => out.push(i),
            _ => {}
        }
    }
    out
}

/// What checking gives, comparable across texts: the scenario, or the error codes.
fn outcome(text: &str) -> Result<fbs::model::Scenario, Vec<fbs::diag::Code>> {
    fbs::check(Sources::in_memory("soup.fbs", text))
        .map(|l| l.output.scenario.into_inner())
        .map_err(|f| {
            let mut codes: Vec<_> = f.diagnostics.iter().map(|d| d.code).collect();
            codes.sort();
            codes
        })
}

fn exercise(text: &str) {
    let checked = outcome(text);
    let Ok(formatted) = format_source(text) else {
        return;
    };
    let reformatted = format_source(&formatted).expect("formatted text parses");
    assert_eq!(reformatted, formatted, "idempotent");
    assert_eq!(
        outcome(&formatted),
        checked,
        "formatting changed the meaning"
    );
    // Rendering must not panic either.
    if let Err(f) = fbs::check(Sources::in_memory("soup.fbs", text)) {
        let _ = f.render(fbs::diag::Style::Plain);
    }
}

fn soup() -> impl Strategy<Value = String> {
    prop::collection::vec(prop::sample::select(TOKENS), 0..80).prop_map(|t| t.join(" "))
}

/// A `code` item: half of them valid, the others assembled from valid and invalid parts
/// (models, variants, classes and options).
fn code_case() -> impl Strategy<Value = String> {
    let valid = prop::sample::select(vec![
        "setra class I",
        "setra class II  added mass class",
        "setra class III  added mass none",
        "setra class ii  added mass 35 kg/m^2",
        "hivoss traffic TC1",
        "hivoss traffic TC3",
        "hivoss traffic TC5",
        "ukna walkers class A",
        "ukna walkers class D  path along A inset 0.2 m",
        "ukna joggers class B  path offset -1 m to 1 m step 0.5 m",
        "ukna joggers class C",
        "ukna crowd class B",
        "ukna crowd class D",
    ]);
    let model = prop::sample::select(vec!["setra", "hivoss", "ukna", "setr", "class"]);
    let variant = prop::sample::select(vec!["", "walkers", "joggers", "crowd", "runners"]);
    let key = prop::sample::select(vec!["", "class", "traffic"]);
    let value = prop::sample::select(vec![
        "I", "II", "III", "IV", "ii", "TC1", "TC3", "TC5", "tc9", "A", "B", "C", "D", "E",
    ]);
    let option = prop::sample::select(vec![
        "added mass 70 kg/m^2",
        "added mass class",
        "added mass none",
        "added mass -5 kg/m^2",
        "added mass 70 kg",
        "added mass lots",
        "path along C",
        "path along G inset 0.3 m",
        "path offset 0.5 m",
        "path offset 9 m",
    ]);
    let assembled = (
        model,
        variant,
        key,
        value,
        prop::collection::vec(option, 0..3),
    )
        .prop_map(|(model, variant, key, value, options)| {
            let class = if key.is_empty() {
                String::new()
            } else {
                format!("{key} {value}")
            };
            format!("{model} {variant} {class} {}", options.join("  "))
        });
    prop_oneof![valid.prop_map(str::to_owned), assembled].prop_map(|body| format!("{{ {body} }}"))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

    /// Comments and blank lines anywhere between tokens: formatting keeps every comment, in
    /// order, and the scenario's meaning, and is idempotent.
    #[test]
    fn comments_anywhere_survive_formatting(
        picks in prop::collection::vec((any::<prop::sample::Index>(), 0..3u8), 1..12),
        which in 0..3usize,
    ) {
        let text = [SIMPLE, BUMERANG, WARREN][which];
        let gaps = gaps(text);
        let mut at: Vec<(usize, u8)> = picks.iter().map(|(i, k)| (gaps[i.index(gaps.len())], *k)).collect();
        at.sort();
        at.dedup_by_key(|x| x.0);
        let mut damaged = String::new();
        let mut last = 0;
        for (n, (i, kind)) in at.iter().enumerate() {
            damaged.push_str(&text[last..*i]);
            damaged.push_str(match kind {
                0 => " # inserted\n",
                1 => "\n\n# inserted\n",
                _ => "\n\n\n",
            });
            let _ = n;
            last = *i;
        }
        damaged.push_str(&text[last..]);
        let formatted = format_source(&damaged).expect("still parses");
        prop_assert_eq!(outcome(&formatted), outcome(text));
        prop_assert_eq!(format_source(&formatted).unwrap(), formatted.clone());
        let comments = |t: &str| {
            fbs::syntax::lex::comments(t).iter().map(|c| t[c.span.range()].trim_end().to_owned()).collect::<Vec<_>>().join(" ")
        };
        prop_assert_eq!(comments(&formatted), comments(&damaged));
    }

    #[test]
    fn arbitrary_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..400)) {
        exercise(&String::from_utf8_lossy(&bytes));
    }

    #[test]
    fn token_soups_never_panic(text in soup()) {
        exercise(&text);
    }

    /// Random design-code cases, valid or not, on a walkway of random width: checking,
    /// formatting and, when the scenario is valid, computing their sheets never panic.
    #[test]
    fn random_code_cases_never_panic(
        cases in prop::collection::vec(code_case(), 1..4),
        walkway in prop::sample::select(vec!["", "walkway width 2.5 m", "walkway width 3 m", "walkway width 0 m", "walkway width 9 m", "walkway width 2 s"]),
        torsion in prop::sample::select(vec![0.0, 0.3, -2.0]),
    ) {
        let deck_end = SIMPLE.find("\n}\n\nmode").expect("layout");
        let mut text = format!("{}\n  {walkway}{}", &SIMPLE[..deck_end], &SIMPLE[deck_end..]);
        for (i, c) in cases.iter().enumerate() {
            text.push_str(&format!("\ncode c{i} {c}\n"));
        }
        exercise(&text);
        if let Ok(loaded) = fbs::check(Sources::in_memory("soup.fbs", text)) {
            let mut scenario = loaded.output.scenario.into_inner();
            // A mode with torsion, and one whose rotation changes sign across the deck.
            let mode = &mut scenario.modes[0];
            for (p, w) in mode.phi_theta.iter_mut().zip(&mode.phi_w) {
                *p = torsion * w;
            }
            let sheets = fbs::solve::code::sheets(&scenario).expect("finite inputs solve");
            prop_assert_eq!(sheets.len(), cases.len());
        }
    }

    #[test]
    fn damaged_scenarios_never_panic(cut in 0..BUMERANG.len(), len in 0usize..40, insert in prop::sample::select(TOKENS)) {
        let at = (0..=cut).rev().find(|&i| BUMERANG.is_char_boundary(i)).unwrap();
        let end = (at + len..=BUMERANG.len()).find(|&i| BUMERANG.is_char_boundary(i)).unwrap_or(BUMERANG.len());
        let text = format!("{} {insert} {}", &BUMERANG[..at], &BUMERANG[end..]);
        exercise(&text);
    }
}

#[test]
fn hostile_inputs_are_rejected_without_panicking() {
    let long_line = "x".repeat(200_000);
    let deep = "deck { ".repeat(10_000);
    let rows = format!(
        "deck {{ sections (station m) {{ {} }} }}",
        "S 1 ".repeat(50_000)
    );
    let many_errors = format!(
        "footbridge \"x\"\ndeck {{ sections (station m, mass kg, inertia kg*m^2, A m, C m) {{ {} }} }}",
        (0..5000)
            .map(|i| format!("S{i} 0 -1 -1 1 -1\n"))
            .collect::<String>()
    );
    for text in [&long_line, &deep, &rows, &many_errors, &"\0".repeat(1000)] {
        exercise(text);
    }
    let f = fbs::check(Sources::in_memory("x.fbs", long_line.clone())).unwrap_err();
    assert!(
        f.render(fbs::diag::Style::Plain).len() < 2_000,
        "long lines are shown as a window"
    );
    let f = fbs::check(Sources::in_memory("x.fbs", many_errors)).unwrap_err();
    assert!(f.diagnostics.len() > 5000);
    assert!(
        f.render(fbs::diag::Style::Plain).contains("more"),
        "long error lists are cut"
    );
}
