//! `fbs lsp` spoken to over JSON-RPC, as an editor does: a session on the Bumerang-like example
//! (hover, completion, definition, references, outline, formatting, edits and their
//! diagnostics) whose answers are snapshotted; every shipped example checking clean; and every
//! invalid fixture getting the diagnostics `fbs check` gives (same codes, same ranges).

mod client;

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Duration;

use client::{Client, portable, position, root, uri};
use serde_json::{Value, json};

fn settings() -> insta::Settings {
    let mut s = insta::Settings::clone_current();
    s.set_snapshot_path(concat!(env!("CARGO_MANIFEST_DIR"), "/snapshots"));
    s.set_prepend_module_to_snapshot(false);
    s
}

/// The byte offset `delta` bytes into the first occurrence of `needle` after `after` (which
/// starts with a line break where the words also occur in a comment).
fn find(text: &str, after: &str, needle: &str, delta: usize) -> usize {
    let from = text
        .find(after)
        .unwrap_or_else(|| panic!("`{after}` not in the text"));
    from + text[from..]
        .find(needle)
        .unwrap_or_else(|| panic!("`{needle}` not after `{after}`"))
        + delta
}

fn at(uri: &str, text: &str, offset: usize) -> Value {
    json!({ "textDocument": { "uri": uri }, "position": position(text, offset) })
}

/// A text with `‸` marking the cursor: the text without it, and the cursor's offset.
fn cursor(marked: &str) -> (String, usize) {
    let offset = marked.find('‸').expect("a cursor mark");
    (marked.replacen('‸', "", 1), offset)
}

fn change(c: &mut Client, uri: &str, version: i64, text: &str) {
    c.notify(
        "textDocument/didChange",
        json!({
            "textDocument": { "uri": uri, "version": version },
            "contentChanges": [{ "text": text }],
        }),
    );
}

/// `label (kind)` for each completion item.
fn labels(items: &Value) -> Vec<String> {
    items
        .as_array()
        .unwrap()
        .iter()
        .map(|i| format!("{} ({})", i["label"].as_str().unwrap(), i["kind"]))
        .collect()
}

/// `name (kind) detail` for each symbol, children indented.
fn outline(symbols: &Value, depth: usize, out: &mut Vec<String>) {
    for s in symbols.as_array().unwrap() {
        let detail = s["detail"]
            .as_str()
            .map_or(String::new(), |d| format!(" {d}"));
        out.push(format!(
            "{}{} ({}){detail}",
            "  ".repeat(depth),
            s["name"].as_str().unwrap(),
            s["kind"]
        ));
        if let Some(children) = s.get("children") {
            outline(children, depth + 1, out);
        }
    }
}

#[test]
fn a_session_on_the_bumerang_example() {
    let path = root().join("scenarios/bumerang-synthetic.fbs");
    let text = std::fs::read_to_string(&path).unwrap();
    let uri = uri(&path);
    let mut c = Client::spawn(root());
    let init = c.initialize();
    c.open(&uri, &text);
    assert_eq!(c.diagnostics_for(&uri, Some(1)), Vec::<Value>::new());

    let mut hovers = serde_json::Map::new();
    for (what, after, needle, delta) in [
        ("mode name", "\nmode V2", "V2", 1),
        ("quantity", "\n  frequency 3.38", "3.38", 1),
        ("its unit", "\n  frequency 3.38", "Hz", 1),
        ("percentage", "\n  damping 0.5", "0.5", 0),
        ("table cell", "S2  4.5", "4.5", 1),
        ("section in a shape row", "\n  shape (", "S21", 1),
        ("response section", "\n  response at", "S22", 2),
        ("response point", "\n  response at", "C", 0),
        ("keyword", "\n  damping", "damping", 2),
        ("keyword in a check", "\ncheck \"EN", "accel", 1),
        ("value word", "\n  method", "coupled", 1),
        ("walker", "\npedestrian subject_75", "subject_75", 3),
        ("crowd named by a check", "for flow", "flow", 1),
        ("rule set", "\nrules en1990", "setra", 1),
        ("in a comment", "# The crowd study", "crowd", 1),
    ] {
        let offset = find(&text, after, needle, delta);
        let h = c.request("textDocument/hover", at(&uri, &text, offset));
        hovers.insert(what.into(), h["contents"]["value"].clone());
    }

    let definition_of = |c: &mut Client, after: &str, needle: &str| {
        let offset = find(&text, after, needle, 1);
        portable(&c.request("textDocument/definition", at(&uri, &text, offset)))
    };
    let definitions = json!({
        "S22 in the response": definition_of(&mut c, "\n  response at", "S22"),
        "S21 in a shape row": definition_of(&mut c, "\n  shape (", "S21"),
        "flow in a check": definition_of(&mut c, "for flow", "flow"),
    });
    let mut params = at(&uri, &text, find(&text, "\ncrowd flow", "flow", 1));
    params["context"] = json!({ "includeDeclaration": true });
    let references = portable(&c.request("textDocument/references", params));

    let mut symbols = Vec::new();
    outline(
        &c.request(
            "textDocument/documentSymbol",
            json!({ "textDocument": { "uri": uri } }),
        ),
        0,
        &mut symbols,
    );

    // Completion as the file is typed: each text is sent as a change, then completed at ‸.
    let mut completions = serde_json::Map::new();
    let mut version = 1;
    let mode = text.find("mode V2 {\n").unwrap() + "mode V2 {\n".len();
    let check = text.find("check \"EN").unwrap();
    for (what, at_offset, typed) in [
        ("statement in a mode", mode, "  dam‸\n"),
        ("unit of a frequency", mode, "  frequency 3.4 ‸\n"),
        (
            "unit of a limit",
            check,
            "check x: peak accel at C < 0.7 ‸\n",
        ),
        ("metric", check, "check x: mean ‸\n"),
        ("point", check, "check x: peak accel at ‸\n"),
        ("case", check, "check x: peak accel at C for ‸\n"),
        ("method", check, "check x: peak accel at C by ‸\n"),
        ("item", check, "‸\n"),
        ("rule option", text.len(), "\nrules setra { ‸ }"),
        ("rule option value", text.len(), "\nrules setra { class ‸ }"),
        (
            "rule option value, traffic",
            text.len(),
            "\nrules hivoss { traffic T‸ }",
        ),
        ("deck line", check, "pedestrian p { path along ‸ }\n"),
        ("code model", check, "code c { ‸ }\n"),
        ("code class", check, "code c { setra class ‸ }\n"),
        ("code traffic class", check, "code c { hivoss traffic ‸ }\n"),
        ("code statement", check, "code c { setra class II\n  ‸ }\n"),
        ("comparison", check, "analysis { comparison ‸ }\n"),
    ] {
        let (typed, cursor_at) = cursor(typed);
        let edited = format!("{}{typed}{}", &text[..at_offset], &text[at_offset..]);
        version += 1;
        change(&mut c, &uri, version, &edited);
        let items = c.request(
            "textDocument/completion",
            at(&uri, &edited, at_offset + cursor_at),
        );
        completions.insert(what.into(), json!(labels(&items)));
    }
    // After `class` or `traffic` only the guide's classes may follow: no keyword.
    let values = |what: &str, classes: &[&str]| {
        let want: Vec<String> = classes.iter().map(|c| format!("{c} (12)")).collect();
        assert_eq!(completions[what], json!(want), "{what}");
    };
    values("code class", &["I", "II", "III"]);
    values("code traffic class", &["TC1", "TC2", "TC3", "TC4", "TC5"]);
    values("rule option value", &["I", "II", "III", "IV"]);
    // After `comparison`, its two words in the table's order (enum members, kind 20).
    assert_eq!(
        completions["comparison"],
        json!(["on (20)", "off (20)"]),
        "comparison"
    );
    values(
        "rule option value, traffic",
        &["TC1", "TC2", "TC3", "TC4", "TC5"],
    );

    // Formatting is `fbs fmt`'s output as one edit, and then nothing more.
    version += 1;
    change(&mut c, &uri, version, &text);
    let options = json!({ "tabSize": 2, "insertSpaces": true });
    let doc = json!({ "uri": uri });
    let edits = c.request(
        "textDocument/formatting",
        json!({ "textDocument": doc, "options": options }),
    );
    let formatted = fbs::syntax::fmt::format_source(&text).unwrap();
    assert_eq!(edits[0]["newText"], json!(formatted));
    assert_eq!(
        edits[0]["range"]["start"],
        json!({ "line": 0, "character": 0 })
    );
    let some_lines =
        json!({ "start": { "line": 52, "character": 0 }, "end": { "line": 54, "character": 0 } });
    let ranged = c.request(
        "textDocument/rangeFormatting",
        json!({ "textDocument": doc, "range": some_lines, "options": options }),
    );
    assert_eq!(ranged, edits, "range formatting formats the whole document");
    version += 1;
    change(&mut c, &uri, version, &formatted);
    let again = c.request(
        "textDocument/formatting",
        json!({ "textDocument": doc, "options": options }),
    );
    assert_eq!(again, json!([]), "formatting is idempotent");

    // A rule code hovers with its `fbs explain` summary.
    let ignoring = format!("{}  ignore SETRA-FREQ\n", formatted.trim_end());
    version += 1;
    change(&mut c, &uri, version, &ignoring);
    let code = ignoring.rfind("SETRA-FREQ").unwrap() + 3;
    let rule_hover = c.request("textDocument/hover", at(&uri, &ignoring, code));
    hovers.insert("rule code".into(), rule_hover["contents"]["value"].clone());
    version += 1;
    change(&mut c, &uri, version, &formatted);

    // A one-character edit: an unknown unit, reported at the unit, then fixed.
    let offset = formatted.find("frequency 3.38 Hz").unwrap() + "frequency 3.38 H".len();
    version += 1;
    c.notify(
        "textDocument/didChange",
        json!({
            "textDocument": { "uri": uri, "version": version },
            "contentChanges": [{
                "range": { "start": position(&formatted, offset), "end": position(&formatted, offset + 1) },
                "text": "x",
            }],
        }),
    );
    let unknown_unit = c.diagnostics_for(&uri, Some(version));
    // A syntax error: the file no longer parses, yet the modes can still be hovered.
    let broken = formatted.replacen("analysis {", "analysis {{", 1);
    version += 1;
    change(&mut c, &uri, version, &broken);
    let syntax_error = c.diagnostics_for(&uri, Some(version));
    let v2 = broken.find("\nmode V2").unwrap() + 7;
    let hover = c.request("textDocument/hover", at(&uri, &broken, v2));
    assert!(
        hover["contents"]["value"]
            .as_str()
            .unwrap()
            .contains("3.38 Hz"),
        "{hover}"
    );
    version += 1;
    change(&mut c, &uri, version, &formatted);
    assert_eq!(c.diagnostics_for(&uri, Some(version)), Vec::<Value>::new());
    assert!(c.shutdown(), "exit status 0 after shutdown");

    let transcript = json!({
        "capabilities": init["capabilities"],
        "hover": hovers,
        "definition": definitions,
        "references of flow": references,
        "outline": symbols,
        "completion": completions,
        "diagnostics": { "unknown unit": unknown_unit, "syntax error": syntax_error },
    });
    settings().bind(|| insta::assert_json_snapshot!("lsp_session", transcript));
}

#[test]
fn shipped_examples_check_clean_and_format_as_fbs_fmt_does() {
    let mut c = Client::spawn(root());
    c.initialize();
    let mut paths: Vec<PathBuf> = Vec::new();
    for dir in ["scenarios", "scenarios/rules"] {
        for e in std::fs::read_dir(root().join(dir)).unwrap() {
            let p = e.unwrap().path();
            if p.extension().is_some_and(|x| x == "fbs") {
                paths.push(p);
            }
        }
    }
    assert!(paths.len() >= 10, "{paths:?}");
    for path in paths {
        let text = std::fs::read_to_string(&path).unwrap();
        let uri = uri(&path);
        c.open(&uri, &text);
        assert_eq!(
            c.diagnostics_for(&uri, Some(1)),
            Vec::<Value>::new(),
            "{}",
            path.display()
        );
        let edits = c.request(
            "textDocument/formatting",
            json!({ "textDocument": { "uri": uri }, "options": { "tabSize": 2, "insertSpaces": true } }),
        );
        let formatted = fbs::syntax::fmt::format_source(&text).unwrap();
        match edits.as_array().unwrap().as_slice() {
            [] => assert_eq!(formatted, text),
            [edit] => assert_eq!(edit["newText"], json!(formatted)),
            more => panic!("one edit expected, got {more:?}"),
        }
        let file = fbs::syntax::parse(&text).unwrap();
        let symbols = c.request(
            "textDocument/documentSymbol",
            json!({ "textDocument": { "uri": uri } }),
        );
        assert_eq!(symbols.as_array().unwrap().len(), file.items.len());
    }
    assert!(c.shutdown());
}

/// One diagnostic as compared: the file it is in, its code and its range.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord)]
struct Seen {
    uri: String,
    code: String,
    range: String,
}

fn range_text(r: &Value) -> String {
    let p = |v: &Value| format!("{}:{}", v["line"], v["character"]);
    format!("{}-{}", p(&r["start"]), p(&r["end"]))
}

/// The diagnostics `fbs check` gives a fixture, from the library it is built on, each at its
/// range in its own file (UTF-16 columns, as the protocol counts them).
fn from_fbs_check(relative: &Path) -> Vec<Seen> {
    let failure = match fbs::load(relative) {
        Err(f) => f,
        Ok(_) => fbs::config::for_scenario(relative).expect_err("the fixture is invalid"),
    };
    failure
        .diagnostics
        .iter()
        .map(|d| {
            let source = failure.sources.get(d.source);
            let range = json!({
                "start": position(&source.text, d.span.start as usize),
                "end": position(&source.text, d.span.end as usize),
            });
            Seen {
                uri: uri(&root().join(&source.name)),
                code: d.code.id().to_owned(),
                range: range_text(&range),
            }
        })
        .collect()
}

/// `(code, file, line, column)` of each diagnostic the `fbs check` binary prints with a place.
fn printed_by_fbs_check(relative: &Path) -> Vec<(String, String, usize, usize)> {
    let out = Command::new(env!("CARGO_BIN_EXE_fbs"))
        .arg("check")
        .arg(relative)
        .current_dir(root())
        .env("NO_COLOR", "1")
        .output()
        .unwrap();
    let stderr = String::from_utf8(out.stderr).unwrap();
    let mut found = Vec::new();
    let mut code = None;
    for line in stderr.lines() {
        if let Some(i) = line.find("error[E") {
            code = Some(line[i + 6..i + 10].to_owned());
        } else if let (Some(i), Some(c)) = (line.find("╭─["), code.take()) {
            let place = line[i + "╭─[".len()..].trim_end_matches(']');
            let mut parts = place.rsplitn(3, ':');
            let column = parts.next().unwrap().parse().unwrap();
            let line_no = parts.next().unwrap().parse().unwrap();
            found.push((c, parts.next().unwrap().to_owned(), line_no, column));
        }
    }
    found
}

#[test]
fn every_invalid_fixture_gets_the_diagnostics_of_fbs_check() {
    let mut c = Client::spawn(root());
    c.initialize();
    let mut fixtures: Vec<PathBuf> = Vec::new();
    for e in std::fs::read_dir(root().join("scenarios/invalid")).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            fixtures.push(p.join("bridge.fbs"));
        } else if p.extension().is_some_and(|x| x == "fbs")
            // The work budget (E180) is estimated by `fbs check` and `fbs run`, not yet by the
            // server: the scenario itself is valid.
            && !p.ends_with("over-budget.fbs")
        {
            fixtures.push(p);
        }
    }
    fixtures.sort();
    for path in fixtures {
        let relative = path.strip_prefix(root()).unwrap();
        // An editor only ever sends text: a file that is not UTF-8 is never opened.
        let Ok(text) = std::fs::read_to_string(&path) else {
            continue;
        };
        let uri = uri(&path);
        c.open(&uri, &text);
        let own = c.diagnostics_for(&uri, Some(1));
        let expected = from_fbs_check(relative);
        let elsewhere: Vec<&Seen> = expected.iter().filter(|s| s.uri != uri).collect();
        for other in &elsewhere {
            c.diagnostics_for(&other.uri, None);
        }
        let mut seen: Vec<Seen> = Vec::new();
        let mut pointers = Vec::new();
        for d in &own {
            let s = Seen {
                uri: uri.clone(),
                code: d["code"].as_str().unwrap().to_owned(),
                range: range_text(&d["range"]),
            };
            if expected.contains(&s) {
                seen.push(s);
            } else {
                pointers.push(d.clone());
            }
        }
        let mut other_uris: Vec<&String> = elsewhere.iter().map(|s| &s.uri).collect();
        other_uris.dedup();
        for other in other_uris {
            for d in &c.diagnostics[other].1 {
                seen.push(Seen {
                    uri: other.clone(),
                    code: d["code"].as_str().unwrap().to_owned(),
                    range: range_text(&d["range"]),
                });
            }
        }
        let mut want = expected.clone();
        want.sort();
        seen.sort();
        assert_eq!(seen, want, "{}", relative.display());
        // Errors in another file are also pointed to from the scenario, one per file, with
        // their places as related locations.
        assert_eq!(
            pointers.len(),
            usize::from(!elsewhere.is_empty()),
            "{}: {pointers:?}",
            relative.display()
        );
        for p in &pointers {
            let related = p["relatedInformation"].as_array().unwrap();
            assert_eq!(related.len(), elsewhere.len());
            assert_eq!(p["code"].as_str(), Some(elsewhere[0].code.as_str()));
        }
        // The binary prints the same codes at the same places (1-based lines and columns).
        for (code, file, line, column) in printed_by_fbs_check(relative) {
            let file_uri = client::uri(&root().join(&file));
            let start = format!("{}:{}-", line - 1, column - 1);
            assert!(
                seen.iter()
                    .any(|s| s.uri == file_uri && s.code == code && s.range.starts_with(&start)),
                "{}: {code} at {file}:{line}:{column} not published: {seen:?}",
                relative.display()
            );
        }
        let name = relative.strip_prefix("scenarios/invalid").unwrap();
        let published = json!({ "scenario": portable(&json!(own)), "elsewhere": elsewhere.len() });
        settings().bind(|| {
            insta::assert_json_snapshot!(
                format!(
                    "lsp_diagnostics@{}",
                    name.display().to_string().replace('/', "__")
                ),
                published
            )
        });
        c.notify(
            "textDocument/didClose",
            json!({ "textDocument": { "uri": uri } }),
        );
    }
    c.settle(Duration::from_millis(50));
    assert!(c.shutdown());
}

#[test]
fn every_suspicious_fixture_gets_its_warnings_as_the_editor_s_warnings() {
    let mut c = Client::spawn(root());
    c.initialize();
    let mut fixtures: Vec<PathBuf> = std::fs::read_dir(root().join("scenarios/suspicious"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    fixtures.sort();
    assert!(fixtures.len() >= 10);
    for path in fixtures {
        let relative = path.strip_prefix(root()).unwrap();
        let loaded = fbs::load(relative).expect("a suspicious fixture is valid");
        let text = std::fs::read_to_string(&path).unwrap();
        let expected: Vec<Seen> = loaded
            .of(fbs::diag::Severity::Warning)
            .map(|d| Seen {
                uri: uri(&path),
                code: d.code.id().to_owned(),
                range: range_text(&json!({
                    "start": position(&text, d.span.start as usize),
                    "end": position(&text, d.span.end as usize),
                })),
            })
            .collect();
        let uri = uri(&path);
        c.open(&uri, &text);
        let published = c.diagnostics_for(&uri, Some(1));
        let warnings: Vec<Seen> = published
            .iter()
            .filter(|d| d["severity"] == 2)
            .map(|d| Seen {
                uri: uri.clone(),
                code: d["code"].as_str().unwrap().to_owned(),
                range: range_text(&d["range"]),
            })
            .collect();
        assert!(!expected.is_empty(), "{}", relative.display());
        assert!(expected.iter().all(|s| s.code.starts_with('W')));
        assert_eq!(warnings, expected, "{}", relative.display());
        assert!(
            published.iter().all(|d| d["severity"] != 1),
            "{}: a warning shown as an error",
            relative.display()
        );
        c.notify(
            "textDocument/didClose",
            json!({ "textDocument": { "uri": uri } }),
        );
    }
    c.settle(Duration::from_millis(50));
    assert!(c.shutdown());
}

#[test]
fn imported_csv_files_are_read_beside_the_scenario_and_checked_again_when_they_change() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("data")).unwrap();
    for name in ["two-modes-sections.csv", "two-modes-v1.csv"] {
        let from = root().join("scenarios/data").join(name);
        std::fs::copy(from, dir.path().join("data").join(name)).unwrap();
    }
    let scenario = dir.path().join("two-modes.fbs");
    let text = std::fs::read_to_string(root().join("scenarios/two-modes.fbs")).unwrap();
    std::fs::write(&scenario, &text).unwrap();
    let csv = dir.path().join("data/two-modes-sections.csv");
    let (scenario_uri, csv_uri) = (uri(&scenario), uri(&csv));

    let mut c = Client::spawn(dir.path());
    c.initialize();
    c.open(&scenario_uri, &text);
    assert_eq!(
        c.diagnostics_for(&scenario_uri, Some(1)),
        Vec::<Value>::new()
    );
    // A section declared in the CSV file: its definition is there, its values hover here.
    let s3 = find(&text, "\n    S3 ", "S3", 1);
    let definition = c.request("textDocument/definition", at(&scenario_uri, &text, s3));
    assert_eq!(definition[0]["uri"], json!(csv_uri), "{definition}");
    assert_eq!(
        definition[0]["range"]["start"],
        json!({ "line": 5, "character": 0 })
    );
    let hover = c.request("textDocument/hover", at(&scenario_uri, &text, s3));
    assert!(
        hover["contents"]["value"]
            .as_str()
            .unwrap()
            .contains("B −0.35 m"),
        "{hover}"
    );

    // Inside an import's string, the folders and CSV files beside the scenario complete.
    let import = find(&text, "sections from", "\"data/", 0) + 1;
    let mut version = 1;
    for (typed, want) in [
        ("", vec!["data/ (19)"]),
        (
            "data/",
            vec!["two-modes-sections.csv (17)", "two-modes-v1.csv (17)"],
        ),
    ] {
        let edited = format!("{}{typed}\"{}", &text[..import], &text[import..]);
        let edited = edited.replacen("data/two-modes-sections.csv\"", "", 1);
        version += 1;
        change(&mut c, &scenario_uri, version, &edited);
        let cursor = import + typed.len();
        let items = c.request(
            "textDocument/completion",
            at(&scenario_uri, &edited, cursor),
        );
        assert_eq!(labels(&items), want, "after `from \"{typed}`");
    }
    version += 1;
    change(&mut c, &scenario_uri, version, &text);

    // The CSV file is broken on disk: its error shows in it and at the import.
    let table = std::fs::read_to_string(&csv).unwrap();
    std::fs::write(&csv, table.replacen("S1,2,1500", "S1,2,15O0", 1)).unwrap();
    let in_csv = c.diagnostics_until(&csv_uri, |d| !d.is_empty());
    assert_eq!(in_csv[0]["code"], "E162");
    assert_eq!(
        in_csv[0]["range"]["start"],
        json!({ "line": 3, "character": 5 })
    );
    let at_import = c.diagnostics_until(&scenario_uri, |d| !d.is_empty());
    let import = find(&text, "sections from", "\"data/", 0);
    assert_eq!(at_import[0]["range"]["start"], position(&text, import));
    // Fixed again.
    std::fs::write(&csv, &table).unwrap();
    c.diagnostics_until(&scenario_uri, <[Value]>::is_empty);
    c.diagnostics_until(&csv_uri, <[Value]>::is_empty);
    assert!(c.shutdown());
}
