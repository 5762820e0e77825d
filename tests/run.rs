//! `fbs run`, `fbs rules` and `fbs explain` as a user meets them: exit statuses, what is
//! printed and written, `fbs.toml` and its precedence, and the same report on any number of
//! threads.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const SIMPLE: &str = include_str!("../scenarios/simply-supported.fbs");

fn fbs(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_fbs"))
        .args(args)
        .current_dir(dir)
        .env_remove("NO_COLOR")
        .output()
        .unwrap()
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8(bytes.to_vec()).unwrap()
}

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// A folder holding `bridge.fbs`: the simply supported example with its checks and rules
/// replaced by `tail`.
fn project(tail: &str) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let body = &SIMPLE[..SIMPLE.find("check \"EN 1990").unwrap()];
    std::fs::write(dir.path().join("bridge.fbs"), format!("{body}{tail}\n")).unwrap();
    let path = dir.path().to_path_buf();
    (dir, path)
}

fn files_in(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .map(|d| {
            d.map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
                .collect()
        })
        .unwrap_or_default();
    names.sort();
    names
}

#[test]
fn a_passing_scenario_exits_0_with_its_verdict() {
    let out = fbs(root(), &["run", "scenarios/simply-supported.fbs"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    assert!(stdout.contains("verdict: PASS"), "{stdout}");
    assert!(
        !stdout.contains('\u{1b}'),
        "no colour when stdout is not a terminal"
    );
}

#[test]
fn a_failing_check_exits_1_and_says_which_and_why() {
    let (_keep, dir) = project("check \"tight\": peak accel at C < 0.3 m/s^2");
    let out = fbs(&dir, &["run", "bridge.fbs"]);
    assert_eq!(out.status.code(), Some(1));
    let stdout = text(&out.stdout);
    assert!(stdout.contains("✗ tight"), "{stdout}");
    assert!(
        stdout.contains("0.480 ≥ 0.300 m/s²   sweep @ +1.50 m, coupled, S10 C   over by 60 %"),
        "{stdout}"
    );
    assert!(stdout.contains("verdict: FAIL (tight)"), "{stdout}");
}

#[test]
fn a_check_that_cannot_be_evaluated_is_inconclusive_and_exits_1() {
    // The guides' load models give peak accelerations only: an RMS check on a code case has
    // no value, and never passes.
    let (_keep, dir) = project(
        "code guide { setra class I }\ncheck \"guide rms\": rms accel at C for guide < 1.0 m/s^2",
    );
    let out = fbs(&dir, &["run", "bridge.fbs", "--format", "json"]);
    assert_eq!(out.status.code(), Some(1));
    let json: serde_json::Value = serde_json::from_str(&text(&out.stdout)).unwrap();
    assert_eq!(json["verdict"]["outcome"], "inconclusive");
    assert_eq!(json["verdict"]["reasons"], serde_json::json!(["guide rms"]));
    assert!(
        json["checks"][0]["reason"]
            .as_str()
            .unwrap()
            .contains("peak acceleration only")
    );
}

#[test]
fn an_invalid_scenario_exits_2_and_writes_nothing() {
    let (_keep, dir) = project("check: peak accel at Q < 0.7 m/s^2");
    let out = fbs(&dir, &["run", "bridge.fbs", "--out", "reports"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("nothing was run"));
    assert!(out.stdout.is_empty());
    assert!(!dir.join("reports").exists());
}

#[test]
fn out_writes_every_format_and_nothing_else() {
    let (_keep, dir) = project("check: peak accel at C < 0.7 m/s^2");
    let out = fbs(
        &dir,
        &[
            "run",
            "bridge.fbs",
            "--out",
            "reports",
            "--format",
            "text,json,markdown",
        ],
    );
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert_eq!(
        files_in(&dir.join("reports")),
        ["bridge.json", "bridge.md", "bridge.txt"]
    );
    let written = std::fs::read_to_string(dir.join("reports/bridge.txt")).unwrap();
    assert_eq!(
        written,
        text(&out.stdout),
        "the printed and the written text report agree"
    );
    assert!(text(&out.stderr).starts_with("wrote "));
    // Reports are files like any other (0o666 less the umask), not owner-only temporaries.
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let mode = |p: &Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o777;
        let reference = dir.join("reference");
        std::fs::write(&reference, "").unwrap();
        assert_eq!(mode(&dir.join("reports/bridge.json")), mode(&reference));
    }
}

#[test]
fn html_is_a_format_of_the_command_line_and_of_fbs_toml() {
    let (_keep, dir) = project("check: peak accel at C < 0.7 m/s^2");
    let out = fbs(
        &dir,
        &["run", "bridge.fbs", "--format", "html", "--out", "cli"],
    );
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert_eq!(files_in(&dir.join("cli")), ["bridge.html"]);
    let html = std::fs::read_to_string(dir.join("cli/bridge.html")).unwrap();
    assert!(html.starts_with("<!DOCTYPE html>") && html.trim_end().ends_with("</html>"));
    // Without `--out` the page goes to stdout, ready for a redirect.
    let printed = fbs(&dir, &["run", "bridge.fbs", "--format", "html"]);
    assert_eq!(text(&printed.stdout), html);
    std::fs::write(
        dir.join("fbs.toml"),
        "[report]\nformats = [\"html\"]\nout = \"toml\"\n",
    )
    .unwrap();
    let out = fbs(&dir, &["run", "bridge.fbs"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert_eq!(files_in(&dir.join("toml")), ["bridge.html"]);
}

#[test]
fn fbs_toml_sets_defaults_that_the_scenario_and_command_line_override() {
    let (_keep, dir) = project("rules en1990");
    std::fs::write(
        dir.join("fbs.toml"),
        "[report]\nformats = [\"json\"]\nout = \"ci\"\n[rules]\nselect = [\"setra\"]\nextend-select = [\"HIVOSS-FREQ\"]\n",
    )
    .unwrap();
    let out = fbs(&dir, &["run", "bridge.fbs"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert_eq!(files_in(&dir.join("ci")), ["bridge.json"]);
    let codes = |path: &Path| -> Vec<String> {
        let json: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
        let findings = json["findings"].as_array().unwrap();
        let mut codes: Vec<String> = findings
            .iter()
            .map(|f| f["code"].as_str().unwrap().to_owned())
            .collect();
        codes.dedup();
        codes
    };
    // The scenario's `rules en1990` is a select: it starts afresh, dropping fbs.toml's select
    // and extend-select alike (ruff's resolution).
    assert_eq!(
        codes(&dir.join("ci/bridge.json")),
        ["EN1990-A2-FREQ", "EN1990-A2-VERT"]
    );
    let cli = [
        "--select",
        "setra,HIVOSS-FREQ",
        "--ignore",
        "SETRA-DENSITY,SETRA-COMFORT",
    ];
    let out = fbs(
        &dir,
        &[&["run", "bridge.fbs", "--out", "cli"][..], &cli].concat(),
    );
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert_eq!(
        codes(&dir.join("cli/bridge.json")),
        ["SETRA-FREQ", "HIVOSS-FREQ"]
    );
    // Without a higher select, a lower extend-select survives: a scenario without `rules`.
    std::fs::write(
        dir.join("fbs.toml"),
        "[rules]\nselect = [\"en1990\"]\nextend-select = [\"HIVOSS-FREQ\"]\n",
    )
    .unwrap();
    let body = std::fs::read_to_string(dir.join("bridge.fbs")).unwrap();
    std::fs::write(dir.join("plain.fbs"), body.replace("rules en1990", "")).unwrap();
    let out = fbs(
        &dir,
        &["run", "plain.fbs", "--out", "toml", "--format", "json"],
    );
    assert_eq!(
        codes(&dir.join("toml/plain.json")),
        ["EN1990-A2-FREQ", "EN1990-A2-VERT", "HIVOSS-FREQ"],
        "{}",
        text(&out.stderr)
    );
    let out = fbs(
        &dir,
        &["run", "bridge.fbs", "--no-config", "--format", "markdown"],
    );
    assert!(
        text(&out.stdout).starts_with("## ✅"),
        "{}",
        text(&out.stdout)
    );
}

#[test]
fn a_mistake_in_fbs_toml_is_reported_at_its_place_and_nothing_runs() {
    let (_keep, dir) = project("");
    std::fs::write(dir.join("fbs.toml"), "[report]\nformat = [\"json\"]\n").unwrap();
    let out = fbs(&dir, &["run", "bridge.fbs"]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = text(&out.stderr);
    assert!(
        stderr.contains("error[E170]: unknown key `format`"),
        "{stderr}"
    );
    assert!(stderr.contains("fbs.toml:2:1"), "{stderr}");
    assert!(stderr.contains("did you mean `formats`?"), "{stderr}");
    assert!(out.stdout.is_empty());
}

#[test]
fn an_unknown_selector_on_the_command_line_exits_2_with_a_hint() {
    let out = fbs(
        root(),
        &["run", "scenarios/simply-supported.fbs", "--select", "setar"],
    );
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("did you mean `setra`?"));
    assert!(out.stdout.is_empty());
}

#[test]
fn reports_are_identical_on_one_two_and_three_threads() {
    // Walkers, and a crowd whose realisations finish in a different order on every run.
    let run = |threads: &str| {
        let out = fbs(
            root(),
            &[
                "run",
                "scenarios/simply-supported.fbs",
                "scenarios/two-modes.fbs",
                "--runs",
                "6",
                "--format",
                "json",
                "--threads",
                threads,
            ],
        );
        assert_eq!(out.status.code(), Some(1), "{}", text(&out.stderr));
        out.stdout
    };
    let one = run("1");
    assert_eq!(one, run("2"));
    assert_eq!(one, run("3"));
}

#[test]
fn runs_cuts_every_crowd_to_a_quick_look_and_says_so() {
    let out = fbs(root(), &["run", "scenarios/two-modes.fbs", "--runs", "3"]);
    assert_eq!(out.status.code(), Some(1), "{}", text(&out.stderr));
    let report = text(&out.stdout);
    assert!(report.contains("over 3 runs"), "{report}");
    assert!(!report.contains("over 20 runs"));
    assert!(
        report.contains("× 3 runs (cut from 20 by --runs)"),
        "the provenance says the study was cut: {report}"
    );
    let zero = fbs(root(), &["run", "scenarios/two-modes.fbs", "--runs", "0"]);
    assert_eq!(zero.status.code(), Some(2));
}

/// Ctrl-C in the middle of the Bumerang-like study (2,100 crowd realisations): exit 130,
/// and no report, not even a partial one; promptly, since the running realisations stop
/// within a simulation step instead of finishing (tens of seconds each in a debug build).
#[cfg(unix)]
#[test]
fn an_interrupted_run_writes_no_report() {
    let out_dir = tempfile::tempdir().unwrap();
    let args = [
        "run".as_ref(),
        "scenarios/bumerang-synthetic.fbs".as_ref(),
        "--out".as_ref(),
        out_dir.path().as_os_str(),
    ];
    let (out, waited) = interrupted(&args, std::time::Duration::from_millis(1500));
    assert_eq!(out.status.code(), Some(130), "{}", text(&out.stderr));
    // Measured 0.03–0.13 s in a debug build on two cores shared with five other builds; the
    // bound leaves a factor of fifteen for a slower CI machine (the issue asks for one second).
    assert!(waited.as_secs_f64() < 2.0, "exited {waited:?} after Ctrl-C");
    assert!(text(&out.stderr).contains("interrupted; no report was written"));
    assert!(files_in(out_dir.path()).is_empty());
}

/// Sends Ctrl-C to `fbs ARGS` (run in the repository) after `after`, and returns its output
/// and how long it took to exit once interrupted.
#[cfg(unix)]
fn interrupted(
    args: &[&std::ffi::OsStr],
    after: std::time::Duration,
) -> (Output, std::time::Duration) {
    let child = Command::new(env!("CARGO_BIN_EXE_fbs"))
        .args(args)
        .current_dir(root())
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(after);
    let kill = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(kill.success());
    let interrupted = std::time::Instant::now();
    let out = child.wait_with_output().unwrap();
    (out, interrupted.elapsed())
}

/// Ctrl-C during a crowd study with interaction, in a realisation's structural solve: the
/// Bumerang-like deck with eight modes, so that after the crowd simulation (about 5 s in a
/// debug build here) the modal forces and oscillators without the bodies, then the forces
/// with them, take about 9 s before the integration with the bodies starts. Before the
/// forces, the oscillators and the metrics looked at the flag, Ctrl-C at 7 s or 8 s waited
/// 1–3 s for them here (18–20 s for the Bumerang-like example's study); now 0.02 s. The
/// issue asks for one second. On a machine twice as fast or as slow the interrupt lands in
/// the crowd simulation or the integration with the bodies instead, which stop at once.
#[cfg(unix)]
#[test]
fn an_interrupted_crowd_study_with_interaction_exits_promptly() {
    let tmd = include_str!("../scenarios/bumerang-tmd.fbs");
    let deck_and_mode = &tmd[..tmd.find("# A tuned mass damper").unwrap()];
    let v2 = &tmd[tmd.find("mode V2 {").unwrap()..];
    let v2 = &v2[..v2.find("\n}\n").unwrap() + 3];
    let copies: String = (1..8)
        .map(|k| {
            v2.replace("mode V2", &format!("mode V2_{k}")).replace(
                "frequency 3.38 Hz",
                &format!("frequency {:.2} Hz", 3.38 - 0.05 * k as f64),
            )
        })
        .collect();
    let crowd = "crowd flow {
  density 0.7 ped/m^2
  runs 40
  speed normal(1.34 m/s, 0.26 m/s)
  mass lognormal(73.85 kg, 15.68 kg)
  duration 120 s
  warmup 5 s
  seed 1
  interaction { model shahabpoor-2016 }
}
analysis { response at S22 points A, G, C }
";
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("bridge.fbs");
    std::fs::write(&file, format!("{deck_and_mode}{copies}{crowd}")).unwrap();
    let out_dir = dir.path().join("out");
    let args = [
        "run".as_ref(),
        file.as_os_str(),
        "--threads".as_ref(),
        "1".as_ref(),
        "--out".as_ref(),
        out_dir.as_os_str(),
    ];
    let (out, waited) = interrupted(&args, std::time::Duration::from_secs(7));
    assert_eq!(out.status.code(), Some(130), "{}", text(&out.stderr));
    assert!(waited.as_secs_f64() < 1.0, "exited {waited:?} after Ctrl-C");
    assert!(text(&out.stderr).contains("interrupted; no report was written"));
    assert!(files_in(&out_dir).is_empty());
}

/// Issue 15: two runs writing report sets of the same name into one folder at once leave one
/// whole set, never some files of each: each holds the folder's lock while it writes.
#[test]
fn concurrent_runs_into_one_folder_do_not_mix_their_report_sets() {
    let shared = tempfile::tempdir().unwrap();
    let bridge = |name: &str| {
        let dir = tempfile::tempdir().unwrap();
        let text = SIMPLE.replacen("footbridge \"", &format!("footbridge \"{name} "), 1);
        assert!(text.contains(name));
        std::fs::write(dir.path().join("bridge.fbs"), text).unwrap();
        dir
    };
    let (alpha, beta) = (bridge("Alpha"), bridge("Beta"));
    for round in 0..4 {
        let children: Vec<_> = [&alpha, &beta]
            .into_iter()
            .map(|dir| {
                Command::new(env!("CARGO_BIN_EXE_fbs"))
                    .args([
                        "run",
                        "bridge.fbs",
                        "--format",
                        "text,json,markdown,html",
                        "--out",
                    ])
                    .arg(shared.path())
                    .current_dir(dir.path())
                    .stdout(std::process::Stdio::null())
                    .stderr(std::process::Stdio::piped())
                    .spawn()
                    .unwrap()
            })
            .collect();
        for child in children {
            let out = child.wait_with_output().unwrap();
            assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
        }
        let files = files_in(shared.path());
        assert_eq!(
            files,
            ["bridge.html", "bridge.json", "bridge.md", "bridge.txt"],
            "round {round}"
        );
        let whose = |file: &String| {
            let body = std::fs::read_to_string(shared.path().join(file)).unwrap();
            match (body.contains("Alpha"), body.contains("Beta")) {
                (true, false) => "Alpha",
                (false, true) => "Beta",
                _ => panic!("{file} names both bridges or neither"),
            }
        };
        let owners: Vec<&str> = files.iter().map(whose).collect();
        assert!(
            owners.iter().all(|o| *o == owners[0]),
            "round {round}: a mixed set {files:?} {owners:?}"
        );
    }
}

#[test]
fn rules_lists_every_rule_and_explain_gives_clause_and_source() {
    let out = fbs(root(), &["rules"]);
    assert_eq!(out.status.code(), Some(0));
    let listing = text(&out.stdout);
    for code in fbs::assess::rules::registry::RULES.iter().map(|r| r.code) {
        assert!(listing.contains(code), "{code} missing from `fbs rules`");
    }
    let out = fbs(root(), &["explain", "en1990-a2-vert"]);
    assert_eq!(out.status.code(), Some(0));
    let explained = text(&out.stdout);
    assert!(explained.starts_with("EN1990-A2-VERT — "), "{explained}");
    assert!(explained.contains("clause:  EN 1990:2002/A1:2005, Annex A2, A2.4.3.2(1)"));
    assert!(explained.contains("## Source"));
    let out = fbs(root(), &["explain", "SETRA-COMFROT", "--format", "json"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("did you mean `SETRA-COMFORT`?"));
    let out = fbs(root(), &["explain", "HIVOSS-COMFORT", "--format", "json"]);
    let json: serde_json::Value = serde_json::from_str(&text(&out.stdout)).unwrap();
    assert_eq!(json["status"], "unverified");
}

#[test]
fn explain_says_which_models_are_not_implemented_and_why() {
    // Issue 10: ISO 10137, the UK NA acceleration limits and lateral vibration have no source
    // in the references; `fbs explain` says so by name instead of "no rule has the code".
    for (asked, name, why) in [
        ("ISO-10137", "ISO 10137", "base curves"),
        ("NA.2.44.6", "UK NA acceleration limits", "k1–k4"),
        ("uk na", "UK NA acceleration limits", "ukna walkers class C"),
        ("lateral", "lateral vibration", "vertical modes"),
    ] {
        let out = fbs(root(), &["explain", asked]);
        assert_eq!(out.status.code(), Some(0), "{asked}");
        let explained = text(&out.stdout);
        assert!(
            explained.starts_with(&format!("{name} — not implemented\n")),
            "{explained}"
        );
        assert!(explained.contains(why), "{asked}: {explained}");
    }
    let out = fbs(root(), &["explain", "iso 10137", "--format", "json"]);
    let json: serde_json::Value = serde_json::from_str(&text(&out.stdout)).unwrap();
    assert_eq!(json["implemented"], false);
    let listing = text(&fbs(root(), &["rules"]).stdout);
    assert!(listing.contains(
        "not implemented (no source gives their numbers): ISO 10137, UK NA acceleration limits, \
         lateral vibration, HIVOSS response-spectrum method"
    ));
}

#[test]
fn calibrate_measures_the_crowd_against_weidmann_on_the_scenarios_deck() {
    let out = fbs(
        root(),
        &["calibrate", "scenarios/crowd-quick.fbs", "--runs", "2"],
    );
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let table = text(&out.stdout);
    assert!(
        table.starts_with(
            "crowd `commuters` on the deck of scenarios/crowd-quick.fbs, 2 runs of 20 s + 60 s"
        ),
        "{table}"
    );
    // One row per density of the crowd: ρ, N = round(ρ × 120 m²), …, Weidmann's speed.
    let rows: Vec<&str> = table.lines().filter(|l| l.contains(" %  ")).collect();
    assert_eq!(rows.len(), 2, "{table}");
    assert!(rows[0].trim_start().starts_with("0.5    60") && rows[0].contains("1.298"));
    assert!(rows[1].trim_start().starts_with("0.8    96") && rows[1].contains("1.165"));
    assert!(table.contains("worst |error|"));
    let invalid = fbs(
        root(),
        &[
            "calibrate",
            "scenarios/invalid/density-beyond-crowd-model.fbs",
        ],
    );
    assert_eq!(invalid.status.code(), Some(2));
}

/// The slip of the issue: 0.6 % damping typed as 6 %.
fn damped_six_percent() -> (tempfile::TempDir, PathBuf) {
    let (dir, path) = project("check: peak accel at C < 0.7 m/s^2");
    let file = path.join("bridge.fbs");
    let text = std::fs::read_to_string(&file).unwrap();
    let slipped = text.replacen("damping 1 %", "damping 6 %", 1);
    assert_ne!(slipped, text, "the example's damping is 1 %");
    std::fs::write(&file, slipped).unwrap();
    (dir, path)
}

#[test]
fn a_warning_is_printed_and_listed_in_every_report_and_the_run_still_runs() {
    let (_dir, path) = damped_six_percent();
    let out = fbs(
        &path,
        &[
            "run",
            "bridge.fbs",
            "--format",
            "text,json,markdown,html",
            "--out",
            "r",
        ],
    );
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let stderr = text(&out.stderr);
    assert!(
        stderr.contains("warning[W102]: mode `V1` has 6 % damping"),
        "{stderr}"
    );
    assert!(stderr.contains("bridge.fbs:"), "{stderr}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path.join("r/bridge.json")).unwrap())
            .unwrap();
    let warnings = json["warnings"].as_array().unwrap();
    assert_eq!(warnings.len(), 1);
    assert_eq!(warnings[0]["code"], "W102");
    assert_eq!(warnings[0]["file"], "bridge.fbs");
    let line = SIMPLE[..SIMPLE.find("damping 1 %").unwrap()]
        .matches('\n')
        .count()
        + 1;
    assert_eq!(warnings[0]["line"], line);
    assert_eq!(warnings[0]["column"], 11);
    let place = format!("W102 bridge.fbs:{line}:11");
    assert!(text(&out.stdout).contains(&format!("⚠ {place}: mode `V1` has 6 % damping")));
    let md = std::fs::read_to_string(path.join("r/bridge.md")).unwrap();
    assert!(
        md.contains(&format!("`W102` `bridge.fbs:{line}:11`")),
        "{md}"
    );
    let html = std::fs::read_to_string(path.join("r/bridge.html")).unwrap();
    assert!(html.contains("<h2>Warnings about the input</h2>"));
}

#[test]
fn deny_warnings_on_the_command_line_or_in_fbs_toml_exits_2_and_runs_nothing() {
    let (_dir, path) = damped_six_percent();
    for args in [
        &["run", "bridge.fbs", "--deny", "warnings", "--out", "r"][..],
        &["check", "bridge.fbs", "--deny", "warnings"][..],
    ] {
        let out = fbs(&path, args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let stderr = text(&out.stderr);
        assert!(stderr.contains("warning[W102]"), "{stderr}");
        assert!(
            stderr.contains("the warning of `bridge.fbs` denied by `--deny warnings`"),
            "{stderr}"
        );
        assert!(out.stdout.is_empty(), "{args:?}: {}", text(&out.stdout));
    }
    assert!(!path.join("r").exists());
    std::fs::write(path.join("fbs.toml"), "deny-warnings = true\n").unwrap();
    let out = fbs(&path, &["run", "bridge.fbs"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("denied by `deny-warnings = true` in fbs.toml"));
    let out = fbs(&path, &["run", "bridge.fbs", "--no-config"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
}

#[test]
fn every_report_names_its_build_inputs_with_their_sha256_steps_and_load_models() {
    let (_dir, path) = project("check: peak accel at C < 0.7 m/s^2");
    let out = fbs(&path, &["run", "bridge.fbs", "--format", "json"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let p = &json["provenance"];
    assert_eq!(p["fbs_version"], env!("CARGO_PKG_VERSION"));
    // The scenario's hash, as `sha256sum` computes it from the file.
    let sum = Command::new("sha256sum")
        .arg(path.join("bridge.fbs"))
        .output()
        .map(|o| text(&o.stdout));
    let bytes = std::fs::read(path.join("bridge.fbs")).unwrap();
    assert_eq!(p["inputs"][0]["file"], "bridge.fbs");
    let hash = p["inputs"][0]["sha256"].as_str().unwrap();
    assert_eq!(hash, fbs::source::digest::sha256_hex(&bytes));
    if let Ok(sum) = sum {
        assert!(sum.starts_with(hash), "{sum}");
    }
    assert_eq!(p["time_step_s"], 0.005);
    assert!(p["sfm_step_s"].is_null(), "no crowd, no Social Force step");
    let sources: Vec<&str> = p["load_models"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["source"].as_str().unwrap())
        .collect();
    assert_eq!(
        sources,
        [
            "Li et al. (2010)",
            "Bruno & Venuti (2008)",
            "the reference paper"
        ]
    );
    let references = p["references"].as_array().unwrap();
    assert!(
        references[1]["full"]
            .as_str()
            .unwrap()
            .contains("Journal of Sound and Vibration")
    );
    // Two runs, the same bytes: nothing in the report depends on the clock.
    let again = fbs(&path, &["run", "bridge.fbs", "--format", "json"]);
    assert_eq!(again.stdout, out.stdout);
}

#[test]
fn an_imported_table_is_hashed_beside_the_scenario() {
    let dir = tempfile::tempdir().unwrap();
    let csv = "section,station[m],mass[kg],inertia[kg*m^2],A[m],C[m]\n\
               S0,0,1000,900,-1.5,1.5\nS1,10,2000,1800,-1.5,1.5\nS2,20,1000,900,-1.5,1.5\n";
    std::fs::write(dir.path().join("deck.csv"), csv).unwrap();
    let scenario = "footbridge \"imported\"\ndeck {\n  sections from \"deck.csv\"\n}\n\
         mode V1 {\n  frequency 2.0 Hz\n  damping 1 %\n  shape (phi_w, phi_theta 1/m) {\n    \
         S0 0 0\n    S1 1 0.1\n    S2 0 0\n  }\n}\n\
         pedestrian walker {\n  mass 75 kg\n  speed 1.34 m/s\n  path along C\n}\n";
    std::fs::write(dir.path().join("bridge.fbs"), scenario).unwrap();
    let out = fbs(dir.path(), &["run", "bridge.fbs", "--format", "json"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let inputs = json["provenance"]["inputs"].as_array().unwrap();
    assert_eq!(inputs.len(), 2);
    assert_eq!(inputs[1]["file"], "deck.csv");
    assert_eq!(
        inputs[1]["sha256"],
        fbs::source::digest::sha256_hex(csv.as_bytes())
    );
}
