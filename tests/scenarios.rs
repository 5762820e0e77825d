//! Every scenario in `scenarios/` checks clean, without a warning, and its summary is
//! snapshotted; every fixture in `scenarios/invalid/` fails with one kind of error, and every
//! fixture in `scenarios/suspicious/` is valid with the warnings its first line names, each
//! with a location and a hint; their rendered diagnostics are snapshotted.

use std::path::{Path, PathBuf};

use fbs::diag::{Severity, Style};

fn settings() -> insta::Settings {
    let mut s = insta::Settings::clone_current();
    s.set_snapshot_path(concat!(env!("CARGO_MANIFEST_DIR"), "/snapshots"));
    s.set_prepend_module_to_snapshot(false);
    s
}

/// What `fbs check` does: load, then hold the estimate to the work budget (on two threads, so
/// that the memory estimate does not depend on the machine).
fn check(path: &Path) -> Result<fbs::diag::Warned<fbs::Loaded>, fbs::Failure> {
    fbs::load(path).and_then(|loaded| fbs::budget::enforce(loaded, fbs::budget::Run::on(2), false))
}

/// The path as a user would type it from the repository root, so snapshots hold no machine paths.
fn relative(path: &Path) -> PathBuf {
    path.strip_prefix(env!("CARGO_MANIFEST_DIR"))
        .unwrap()
        .to_path_buf()
}

#[test]
fn valid_scenarios_check_clean() {
    settings().bind(|| {
        insta::glob!("../scenarios", "*.fbs", |path| {
            let loaded = match check(&relative(path)) {
                Ok(l) => l,
                Err(f) => panic!("{} is invalid:\n{}", path.display(), f.render(Style::Plain)),
            };
            assert_eq!(
                loaded.render_warnings(Style::Plain),
                "",
                "{}: a shipped example warns",
                path.display()
            );
            insta::assert_snapshot!("summary", fbs::summary::summary(&loaded));
        });
    });
}

#[test]
fn invalid_fixtures_fail_with_one_kind_of_error() {
    settings().bind(|| {
        insta::glob!("../scenarios/invalid", "*.fbs", |path| {
            let failure = check(&relative(path)).expect_err("fixture must be invalid");
            let d = &failure.diagnostics;
            assert!(!d.is_empty());
            assert!(
                d.iter().all(|x| x.code == d[0].code),
                "{}: one error kind per fixture, found {:?}",
                path.display(),
                d.iter().map(|x| x.code).collect::<Vec<_>>()
            );
            assert!(
                d.iter()
                    .all(|x| !x.help.is_empty() && !x.label.is_empty() && !x.message.is_empty())
            );
            for x in d {
                let first = x.message.chars().next().unwrap();
                assert!(
                    !first.is_uppercase() && !x.message.ends_with('.'),
                    "{}",
                    x.message
                );
            }
            insta::assert_snapshot!("diagnostics", failure.render(Style::Plain));
        });
    });
}

#[test]
fn the_rule_fixtures_give_no_warning() {
    insta::glob!("../scenarios/rules", "*.fbs", |path| {
        let loaded = fbs::load(&relative(path)).expect("a valid rule fixture");
        assert_eq!(
            loaded.render_warnings(Style::Plain),
            "",
            "{}",
            path.display()
        );
    });
}

#[test]
fn suspicious_fixtures_run_with_their_located_warnings() {
    settings().bind(|| {
        insta::glob!("../scenarios/suspicious", "*.fbs", |path| {
            let loaded = match fbs::load(&relative(path)) {
                Ok(l) => l,
                Err(f) => panic!("{} is invalid:\n{}", path.display(), f.render(Style::Plain)),
            };
            let text = std::fs::read_to_string(path).unwrap();
            let expected: Vec<&str> = text
                .lines()
                .next()
                .and_then(|l| l.strip_prefix("# warns "))
                .expect("the first line names the warnings: `# warns W100`")
                .split(", ")
                .collect();
            let warnings: Vec<_> = loaded.of(Severity::Warning).collect();
            let codes: Vec<&str> = warnings.iter().map(|w| w.code.id()).collect();
            assert_eq!(codes, expected, "{}", path.display());
            for w in &warnings {
                assert!(!w.help.is_empty() && !w.label.is_empty() && w.span.end > w.span.start);
                let first = w.message.chars().next().unwrap();
                assert!(!first.is_uppercase() && !w.message.ends_with('.'));
            }
            insta::assert_snapshot!("warnings", loaded.render_warnings(Style::Plain));
        });
    });
}

#[test]
fn invalid_configurations_fail_at_their_place() {
    settings().bind(|| {
        insta::glob!("../scenarios/invalid", "*/fbs.toml", |path| {
            let scenario = relative(&path.with_file_name("bridge.fbs"));
            fbs::load(&scenario).expect("the scenario next to a broken fbs.toml is valid");
            let failure =
                fbs::config::for_scenario(&scenario).expect_err("fbs.toml must be invalid");
            let d = &failure.diagnostics;
            assert!(d.iter().all(|x| x.code == d[0].code && !x.help.is_empty()));
            insta::assert_snapshot!("config", failure.render(Style::Plain));
        });
    });
}

#[test]
fn checking_twice_gives_the_same_scenario() {
    let a = fbs::load(Path::new("scenarios/two-modes.fbs")).unwrap();
    let b = fbs::load(Path::new("scenarios/two-modes.fbs")).unwrap();
    assert_eq!(*a.scenario, *b.scenario);
}

#[test]
fn the_readme_tour_is_a_valid_scenario() {
    let readme = include_str!("../README.md");
    let start = readme.find("```fbs\n").expect("the README has a tour") + 7;
    let end = start + readme[start..].find("```").unwrap();
    let sources = fbs::source::Sources::in_memory("README.md", &readme[start..end]);
    if let Err(f) = fbs::check(sources) {
        panic!("{}", f.render(Style::Plain));
    }
}
