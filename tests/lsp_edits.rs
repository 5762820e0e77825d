//! `fbs lsp` under an editor's worst behaviour, in process: random edit sequences sent without
//! waiting, with requests in between, never crash it; every request gets an answer (or
//! "content modified" when its document changed under it), and the diagnostics it settles on
//! are those of `fbs check` for the final text. Every request at every token of every invalid
//! fixture is answered, and so are requests on huge documents.

mod client;

use std::time::Duration;

use client::{Client, position, root};
use proptest::prelude::*;
use serde_json::{Value, json};

/// A folder that does not exist: the document is checked from memory, as `fbs check -` would.
const URI: &str = "file:///nonexistent-fbs-test/edit.fbs";

const CONTENT_MODIFIED: i32 = -32801;

const REQUESTS: [&str; 6] = [
    "textDocument/hover",
    "textDocument/completion",
    "textDocument/definition",
    "textDocument/references",
    "textDocument/formatting",
    "textDocument/documentSymbol",
];

#[derive(Debug, Clone)]
enum Step {
    /// Replace `len` bytes at a fraction of the text with `insert`.
    Edit { at: f64, len: usize, insert: String },
    /// Send request `which` at a fraction of the text, without waiting for it.
    Ask { which: usize, at: f64 },
}

fn step() -> impl Strategy<Value = Step> {
    let fragment = prop_oneof![
        prop::sample::select(vec![
            "",
            "{",
            "}",
            "(",
            ")",
            ",",
            ":",
            "\"",
            "#",
            "\n",
            "\r\n",
            "\r",
            "  ",
            "\t",
            "mode",
            "mode V9 { frequency 2 Hz damping 1 % shape (phi_w) { S0 1 } }\n",
            "frequency 3.38 Hz",
            "3.38",
            "Hz",
            "m/s^2",
            "1e999",
            "-",
            "S22",
            "ξ",
            "𝄞",
            "é",
            "check x: peak accel at C < 0.7 m/s^2\n",
            "from \"data/x.csv\"",
            "rules setra {",
            "pedestrian p { mass 75 kg speed 1.34 m/s path along C }\n",
            "at",
            "to",
            "step",
        ])
        .prop_map(str::to_owned),
        "\\PC{0,6}",
    ];
    prop_oneof![
        3 => (0.0..1.0f64, 0usize..40, fragment).prop_map(|(at, len, insert)| Step::Edit { at, len, insert }),
        2 => (0..REQUESTS.len(), 0.0..1.0f64).prop_map(|(which, at)| Step::Ask { which, at }),
    ]
}

/// The char boundary nearest below a fraction of the text.
fn offset(text: &str, at: f64) -> usize {
    let mut i = ((text.len() as f64) * at) as usize;
    while !text.is_char_boundary(i) {
        i -= 1;
    }
    i
}

fn request(text: &str, which: usize, at: usize) -> Value {
    let mut p = json!({ "textDocument": { "uri": URI }, "position": position(text, at) });
    match REQUESTS[which] {
        "textDocument/references" => p["context"] = json!({ "includeDeclaration": true }),
        "textDocument/formatting" => p["options"] = json!({ "tabSize": 2, "insertSpaces": true }),
        _ => {}
    }
    p
}

/// `code@start-end` of each diagnostic `fbs check` gives a text held in memory: its errors,
/// or, for a valid text, its warnings (an edit can make a valid file implausible, `0.1` → `01`
/// in a φ_θ column); notes are `fbs check`'s, not the editor's.
fn expected(text: &str) -> Vec<String> {
    let shown = |d: &fbs::diag::Diagnostic| {
        let p = |o: u32| {
            let v = position(text, o as usize);
            format!("{}:{}", v["line"], v["character"])
        };
        format!("{}@{}-{}", d.code.id(), p(d.span.start), p(d.span.end))
    };
    match fbs::check(fbs::source::Sources::in_memory("edit.fbs", text)) {
        Ok(checked) => (checked.warnings.iter())
            .filter(|d| d.severity == fbs::diag::Severity::Warning)
            .map(shown)
            .collect(),
        Err(f) => f.diagnostics.iter().map(shown).collect(),
    }
}

fn published(list: &[Value]) -> Vec<String> {
    list.iter()
        .map(|d| {
            let r = &d["range"];
            format!(
                "{}@{}:{}-{}:{}",
                d["code"].as_str().unwrap(),
                r["start"]["line"],
                r["start"]["character"],
                r["end"]["line"],
                r["end"]["character"]
            )
        })
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn random_edits_never_break_the_server(steps in prop::collection::vec(step(), 1..30)) {
        let mut text = std::fs::read_to_string(root().join("scenarios/bumerang-synthetic.fbs")).unwrap();
        let mut c = Client::in_process();
        c.initialize();
        c.open(URI, &text);
        let mut version = 1;
        let mut asked = Vec::new();
        for s in steps {
            match s {
                Step::Edit { at, len, insert } => {
                    let start = offset(&text, at);
                    let mut end = (start + len).min(text.len());
                    while !text.is_char_boundary(end) {
                        end += 1;
                    }
                    let range = json!({ "start": position(&text, start), "end": position(&text, end) });
                    text.replace_range(start..end, &insert);
                    version += 1;
                    c.notify("textDocument/didChange", json!({
                        "textDocument": { "uri": URI, "version": version },
                        "contentChanges": [{ "range": range, "text": insert }],
                    }));
                }
                Step::Ask { which, at } => {
                    let id = c.send_request(REQUESTS[which], request(&text, which, offset(&text, at)));
                    asked.push((id, version));
                }
            }
        }
        for (id, v) in asked {
            let r = c.response(&id);
            match r.response_result {
                Ok(_) => {}
                // Only a request overtaken by an edit may be turned away.
                Err(e) => prop_assert!(e.code == CONTENT_MODIFIED && v < version, "{v}/{version}: {e:?}"),
            }
        }
        let final_diagnostics = c.diagnostics_for(URI, Some(version));
        prop_assert_eq!(published(&final_diagnostics), expected(&text));
        prop_assert!(c.shutdown());
    }
}

#[test]
fn every_request_at_every_token_of_every_invalid_fixture_is_answered() {
    let mut c = Client::in_process();
    c.initialize();
    let mut asked = 0;
    for e in std::fs::read_dir(root().join("scenarios/invalid")).unwrap() {
        let path = e.unwrap().path();
        let Ok(text) = std::fs::read_to_string(&path) else {
            continue;
        };
        let uri = client::uri(&path);
        c.open(&uri, &text);
        let starts = text
            .char_indices()
            .filter(|(i, c)| {
                !c.is_whitespace() && (*i == 0 || text[..*i].ends_with(char::is_whitespace))
            })
            .map(|(i, _)| i);
        for at in starts {
            for (which, method) in REQUESTS.iter().enumerate() {
                let mut p = request(&text, which, at);
                p["textDocument"]["uri"] = json!(uri);
                c.request(method, p);
                asked += 1;
            }
        }
    }
    assert!(asked > 1000, "{asked} requests");
    assert!(c.shutdown());
}

#[test]
fn huge_documents_are_checked_and_answered() {
    let mut c = Client::in_process();
    c.initialize();
    // 200 000 sections: about 6 MB, still checked in full.
    let mut big = String::from(
        "footbridge \"big\"\ndeck {\n  sections (station m, mass kg, inertia kg*m^2, A m, C m) {\n",
    );
    // 5 cm apart, so that the deck (10 km) stays within the longest one fbs accepts.
    for i in 0..200_000 {
        let station = f64::from(i) * 0.05;
        big.push_str(&format!("    S{i} {station:.2} 1000 900 -1.5 1.5\n"));
    }
    big.push_str("  }\n}\n");
    c.open("file:///nonexistent-fbs-test/big.fbs", &big);
    let d = c.diagnostics_for("file:///nonexistent-fbs-test/big.fbs", Some(1));
    assert_eq!(published(&d).len(), 1, "only the missing mode: {d:?}");
    assert_eq!(d[0]["code"], "E130");
    let hover = c.request(
        "textDocument/hover",
        json!({ "textDocument": { "uri": "file:///nonexistent-fbs-test/big.fbs" }, "position": { "line": 150_003, "character": 5 } }),
    );
    assert!(
        hover["contents"]["value"]
            .as_str()
            .unwrap()
            .contains("S150000"),
        "{hover}"
    );
    // Past the largest file fbs reads: one diagnostic at the top, nothing parsed.
    let huge = "#".repeat(64 * 1024 * 1024 + 1);
    c.open("file:///nonexistent-fbs-test/huge.fbs", &huge);
    let d = c.diagnostics_for("file:///nonexistent-fbs-test/huge.fbs", Some(1));
    assert_eq!(published(&d), ["E102@0:0-0:0"]);
    c.settle(Duration::from_millis(20));
    assert!(c.shutdown());
}
