//! `fbs run --shard K/N` and `fbs merge` as a cluster uses them: the merged reports are byte
//! for byte the one-machine reports for any number of shards, and every set of parts that is
//! not exactly the shards of one study is refused (exit 2), naming the parts, with nothing
//! written. The study is `scenarios/crowd-quick.fbs` with a walker added, so that both kinds
//! of job output (a crowd realisation's peaks, a walker's histories) pass through the parts.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const CROWD: &str = include_str!("../scenarios/crowd-quick.fbs");

/// A walker crossing, whose acceleration histories the HTML report draws.
const WALKER: &str = "\npedestrian walker {\n  mass 75 kg\n  speed 1.5 m/s\n  pacing 1.9 Hz\n  \
                      path along C inset 0.25 m\n}\n";

fn fbs(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_fbs"))
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap()
}

fn stderr(out: &Output) -> String {
    String::from_utf8(out.stderr.clone()).unwrap()
}

/// A folder holding `study.fbs`: the quick crowd study and a walker.
fn study() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    write_study(dir.path(), |text| text.to_owned());
    dir
}

fn write_study(dir: &Path, edit: impl Fn(&str) -> String) {
    std::fs::write(dir.join("study.fbs"), edit(&format!("{CROWD}{WALKER}"))).unwrap();
}

/// Runs shard `k` of `n` into `parts/`, with `extra` options; the part's path.
fn shard(dir: &Path, k: usize, n: usize, extra: &[&str]) -> String {
    let spec = format!("{k}/{n}");
    let mut args = vec!["run", "study.fbs", "--shard", &spec, "--out", "parts"];
    args.extend(extra);
    let out = fbs(dir, &args);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let width = (n - 1).to_string().len();
    let part = format!("parts/study.part-{k:0width$}-of-{n}.json");
    assert!(dir.join(&part).is_file(), "{part}: {}", stderr(&out));
    part
}

fn read(path: PathBuf) -> Vec<u8> {
    std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn merged_shards_report_byte_for_byte_what_one_machine_does() {
    let dir = study();
    // 2 densities × 3 runs and the walker: 7 jobs, so 7 shards hold one each.
    merges_to_the_one_machine_reports(dir.path(), &[1, 2, 3, 7]);
}

#[test]
fn a_parameter_study_merges_byte_for_byte_for_any_shard_count() {
    // Three frequencies × (2 densities × 3 runs and the walker): 21 jobs, grouped by variant
    // and case in the parts and in the merge.
    let dir = tempfile::tempdir().unwrap();
    write_study(dir.path(), |text| {
        text.replace(
            "  response at S10 points A, G, C\n",
            "  response at S10 points A, G, C\n  vary frequency of V1 -5 % to +5 % step 5 %\n",
        )
    });
    merges_to_the_one_machine_reports(dir.path(), &[1, 3, 7]);
    let json = String::from_utf8(read(dir.path().join("whole/study.json"))).unwrap();
    assert!(
        json.contains("\"variation\""),
        "the study reports its variants"
    );
}

/// `study.fbs` in `dir` run on one machine and as `counts` shards merged: the same bytes.
fn merges_to_the_one_machine_reports(dir: &Path, counts: &[usize]) {
    let formats = "json,html,markdown,text";
    let whole = fbs(
        dir,
        &[
            "run",
            "study.fbs",
            "--runs",
            "3",
            "--format",
            formats,
            "--out",
            "whole",
        ],
    );
    let status = whole.status.code();
    assert!(matches!(status, Some(0 | 1)), "{}", stderr(&whole));
    // The shards of three run on one thread each, the others on two: no difference either.
    for &n in counts {
        let parts_dir = format!("parts-{n}");
        let threads = if n == 3 { "1" } else { "2" };
        let mut parts = Vec::new();
        for k in 0..n {
            let spec = format!("{k}/{n}");
            let out = fbs(
                dir,
                &[
                    "run",
                    "--threads",
                    threads,
                    "study.fbs",
                    "--runs",
                    "3",
                    "--shard",
                    &spec,
                    "--out",
                    &parts_dir,
                ],
            );
            assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
            assert!(out.stdout.is_empty(), "a shard prints no report");
            let width = (n - 1).to_string().len();
            parts.push(format!("{parts_dir}/study.part-{k:0width$}-of-{n}.json"));
        }
        // In reverse order: the order the parts are given in does not matter.
        parts.reverse();
        let out_dir = format!("merged-{n}");
        let mut args = vec!["merge", "--format", formats, "--out", &out_dir];
        args.extend(parts.iter().map(String::as_str));
        let merged = fbs(dir, &args);
        assert_eq!(
            merged.status.code(),
            status,
            "{n} shards: {}",
            stderr(&merged)
        );
        assert_eq!(
            merged.stdout, whole.stdout,
            "{n} shards: the printed text report"
        );
        for ext in ["json", "html", "md", "txt"] {
            let name = format!("study.{ext}");
            assert!(
                read(dir.join("whole").join(&name)) == read(dir.join(&out_dir).join(&name)),
                "{n} shards: {name} differs from the one-machine report"
            );
        }
    }
}

#[test]
fn shards_balance_their_share_of_the_work() {
    let dir = study();
    let dir = dir.path();
    // 2 densities × 4 runs and a walker into 3 shards: the walker is light and the denser
    // crowd's realisations heavier, so the shards hold different numbers of jobs.
    let counts: Vec<usize> = (0..3)
        .map(|k| {
            let part = shard(dir, k, 3, &["--runs", "4"]);
            let json: serde_json::Value = serde_json::from_slice(&read(dir.join(part))).unwrap();
            assert_eq!(json["study"]["jobs"], 9);
            json["outputs"].as_array().unwrap().len()
        })
        .collect();
    assert_eq!(counts.iter().sum::<usize>(), 9);
    assert!(counts.iter().all(|&c| c >= 2), "{counts:?}");
}

/// Merges `parts` in `dir` and returns the refusal printed, with the SHA-256 prefixes and
/// this fbs's version replaced so that the snapshot holds only the message.
fn refused(dir: &Path, parts: &[&str]) -> String {
    let mut args = vec!["merge", "--out", "reports"];
    args.extend(parts);
    let out = fbs(dir, &args);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(
        !dir.join("reports").exists(),
        "a refused merge writes nothing"
    );
    redact(&stderr(&out))
}

fn redact(text: &str) -> String {
    let text = text.replace(env!("CARGO_PKG_VERSION"), "[version]");
    let mut out = String::new();
    let mut rest = text.as_str();
    while let Some(i) = rest.find('…') {
        let (before, after) = rest.split_at(i);
        let hex = before.len()
            - before
                .trim_end_matches(|c: char| c.is_ascii_hexdigit())
                .len();
        if hex == 12 {
            out.push_str(&before[..before.len() - 12]);
            out.push_str("[sha256]");
        } else {
            out.push_str(before);
        }
        out.push('…');
        rest = &after['…'.len_utf8()..];
    }
    out.push_str(rest);
    out
}

fn snapshot(name: &str, text: &str) {
    let mut settings = insta::Settings::clone_current();
    settings.set_snapshot_path(concat!(env!("CARGO_MANIFEST_DIR"), "/snapshots"));
    settings.set_prepend_module_to_snapshot(false);
    settings.bind(|| insta::assert_snapshot!(format!("merge@{name}"), text));
}

#[test]
fn a_missing_shard_is_refused() {
    let dir = study();
    let dir = dir.path();
    let parts = [
        shard(dir, 0, 4, &["--runs", "1"]),
        shard(dir, 2, 4, &["--runs", "1"]),
    ];
    let text = refused(dir, &[&parts[0], &parts[1]]);
    assert!(text.contains("shards 1/4, 3/4 are missing"), "{text}");
    snapshot("missing", &text);
}

#[test]
fn a_shard_given_twice_is_refused() {
    let dir = study();
    let dir = dir.path();
    let parts = [
        shard(dir, 0, 2, &["--runs", "1"]),
        shard(dir, 1, 2, &["--runs", "1"]),
    ];
    std::fs::copy(dir.join(&parts[1]), dir.join("copy.json")).unwrap();
    let text = refused(dir, &[&parts[0], &parts[1], "copy.json"]);
    assert!(text.contains("shard 1/2 is given more than once"), "{text}");
    snapshot("duplicate", &text);
}

#[test]
fn parts_of_another_shard_count_are_refused() {
    let dir = study();
    let dir = dir.path();
    let halves = [
        shard(dir, 0, 2, &["--runs", "1"]),
        shard(dir, 1, 2, &["--runs", "1"]),
    ];
    let third = shard(dir, 2, 3, &["--runs", "1"]);
    let text = refused(dir, &[&halves[0], &halves[1], &third]);
    assert!(text.contains("is shard 2/3, but"), "{text}");
    snapshot("shard-count", &text);
}

#[test]
fn parts_of_another_scenario_are_refused() {
    let dir = study();
    let dir = dir.path();
    let first = shard(dir, 0, 2, &["--runs", "1"]);
    write_study(dir, |text| text.replace("damping 0.5 %", "damping 0.6 %"));
    let second = shard(dir, 1, 2, &["--runs", "1"]);
    let text = refused(dir, &[&first, &second]);
    assert!(text.contains("other scenario or import files"), "{text}");
    snapshot("scenario", &text);
}

#[test]
fn parts_of_another_seed_are_refused() {
    let dir = study();
    let dir = dir.path();
    let first = shard(dir, 0, 2, &["--runs", "1"]);
    write_study(dir, |text| text.replace("seed 3", "seed 4"));
    let second = shard(dir, 1, 2, &["--runs", "1"]);
    let text = refused(dir, &[&first, &second]);
    assert!(
        text.contains(
            "ran crowd `commuters` with seed 4, `parts/study.part-0-of-2.json` with seed 3"
        ),
        "{text}"
    );
    snapshot("seed", &text);
}

#[test]
fn parts_of_another_run_count_or_rule_selection_are_refused() {
    let dir = study();
    let dir = dir.path();
    let first = shard(dir, 0, 2, &["--runs", "1"]);
    let second = shard(dir, 1, 2, &["--runs", "2", "--ignore", "setra"]);
    let text = refused(dir, &[&first, &second]);
    assert!(
        text.contains("ran `--runs 2`, `parts/study.part-0-of-2.json` `--runs 1`"),
        "{text}"
    );
    assert!(text.contains("another rule selection"), "{text}");
    snapshot("runs-and-rules", &text);
}

#[test]
fn parts_of_another_fbs_version_are_refused() {
    let dir = study();
    let dir = dir.path();
    let first = shard(dir, 0, 2, &["--runs", "1"]);
    let second = shard(dir, 1, 2, &["--runs", "1"]);
    let path = dir.join(&second);
    let text = std::fs::read_to_string(&path).unwrap();
    let version = format!("\"fbs_version\":\"{}\"", env!("CARGO_PKG_VERSION"));
    assert!(text.contains(&version));
    std::fs::write(&path, text.replace(&version, "\"fbs_version\":\"0.0.1\"")).unwrap();
    let text = refused(dir, &[&first, &second]);
    assert!(text.contains("was computed by fbs 0.0.1"), "{text}");
    snapshot("version", &text);
}

#[test]
fn a_scenario_edited_since_the_shards_ran_is_refused() {
    let dir = study();
    let dir = dir.path();
    let parts = [
        shard(dir, 0, 2, &["--runs", "1"]),
        shard(dir, 1, 2, &["--runs", "1"]),
    ];
    write_study(dir, |text| {
        text.replace("frequency 1.9 Hz", "frequency 2.0 Hz")
    });
    let text = refused(dir, &[&parts[0], &parts[1]]);
    assert!(text.contains("has changed since the shards ran"), "{text}");
    snapshot("scenario-changed", &text);
}

#[test]
fn files_that_are_not_parts_are_refused() {
    let dir = study();
    let dir = dir.path();
    let part = shard(dir, 0, 1, &["--runs", "1"]);
    std::fs::write(dir.join("report.json"), "{\"schema\": 1}").unwrap();
    std::fs::write(dir.join("cut.json"), &read(dir.join(&part))[..200]).unwrap();
    let text = refused(dir, &[&part, "report.json", "cut.json", "absent.json"]);
    assert!(
        text.contains("`report.json` is not a partial result"),
        "{text}"
    );
    assert!(text.contains("cannot read `absent.json`"), "{text}");
    snapshot("not-parts", &text);
}

#[test]
fn shard_auto_reads_a_slurm_array_task_or_refuses_without_one() {
    let dir = study();
    let dir = dir.path();
    let run = |vars: &[(&str, &str)], spec: &str| {
        let mut command = Command::new(env!("CARGO_BIN_EXE_fbs"));
        command
            .args([
                "run",
                "study.fbs",
                "--runs",
                "1",
                "--shard",
                spec,
                "--out",
                "auto",
            ])
            .current_dir(dir);
        for name in [
            "SLURM_ARRAY_TASK_ID",
            "SLURM_ARRAY_TASK_MIN",
            "SLURM_ARRAY_TASK_STEP",
            "SLURM_ARRAY_TASK_COUNT",
            "JOB_COMPLETION_INDEX",
        ] {
            command.env_remove(name);
        }
        command.envs(vars.iter().copied()).output().unwrap()
    };
    let slurm = run(
        &[
            ("SLURM_ARRAY_TASK_ID", "2"),
            ("SLURM_ARRAY_TASK_MIN", "1"),
            ("SLURM_ARRAY_TASK_COUNT", "2"),
        ],
        "auto",
    );
    assert_eq!(slurm.status.code(), Some(0), "{}", stderr(&slurm));
    assert!(dir.join("auto/study.part-1-of-2.json").is_file());
    let pod = run(&[("JOB_COMPLETION_INDEX", "0")], "auto/3");
    assert_eq!(pod.status.code(), Some(0), "{}", stderr(&pod));
    assert!(dir.join("auto/study.part-0-of-3.json").is_file());
    let nowhere = run(&[], "auto");
    assert_eq!(nowhere.status.code(), Some(2));
    assert!(
        stderr(&nowhere).contains("found neither"),
        "{}",
        stderr(&nowhere)
    );
}

#[test]
fn an_imported_file_edited_since_the_shards_ran_is_refused() {
    // `two-modes.fbs` reads its deck and first mode from CSV files: the parts' SHA-256 covers
    // them, so an edited mode shape is caught although the scenario's own text is unchanged.
    let dir = tempfile::tempdir().unwrap();
    let dir = dir.path();
    let scenarios = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    std::fs::create_dir(dir.join("data")).unwrap();
    std::fs::copy(scenarios.join("two-modes.fbs"), dir.join("study.fbs")).unwrap();
    for csv in ["two-modes-sections.csv", "two-modes-v1.csv"] {
        std::fs::copy(scenarios.join("data").join(csv), dir.join("data").join(csv)).unwrap();
    }
    let parts = [
        shard(dir, 0, 2, &["--runs", "1"]),
        shard(dir, 1, 2, &["--runs", "1"]),
    ];
    let merged = fbs(
        dir,
        &[
            "merge", &parts[0], &parts[1], "--format", "json", "--out", "ok",
        ],
    );
    assert!(
        matches!(merged.status.code(), Some(0 | 1)),
        "{}",
        stderr(&merged)
    );
    let shape = dir.join("data/two-modes-v1.csv");
    let text = std::fs::read_to_string(&shape).unwrap();
    std::fs::write(&shape, format!("{text}# edited\n")).unwrap();
    let text = refused(dir, &[&parts[0], &parts[1]]);
    assert!(
        text.contains("`study.fbs` or a file it imports has changed"),
        "{text}"
    );
}
