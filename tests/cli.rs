//! The `fbs` binary: exit statuses, what goes to stdout and stderr, `fmt` in place, `--check`
//! and on standard input.

use std::io::Write;
use std::path::Path;
use std::process::{Command, Output, Stdio};

fn fbs(args: &[&str]) -> Output {
    fbs_in(Path::new(env!("CARGO_MANIFEST_DIR")), args, None)
}

fn fbs_in(dir: &Path, args: &[&str], stdin: Option<&str>) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_fbs"))
        .args(args)
        .current_dir(dir)
        .env_remove("NO_COLOR")
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut input = child.stdin.take().unwrap();
    input.write_all(stdin.unwrap_or("").as_bytes()).unwrap();
    drop(input);
    child.wait_with_output().unwrap()
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8(bytes.to_vec()).unwrap()
}

fn settings() -> insta::Settings {
    let mut s = insta::Settings::clone_current();
    s.set_snapshot_path(concat!(env!("CARGO_MANIFEST_DIR"), "/snapshots"));
    s.set_prepend_module_to_snapshot(false);
    s
}

#[test]
fn check_prints_a_summary_and_exits_0() {
    let out = fbs(&[
        "check",
        "scenarios/bumerang-synthetic.fbs",
        "scenarios/simply-supported.fbs",
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert!(out.stderr.is_empty());
    settings().bind(|| insta::assert_snapshot!("cli_check_ok", text(&out.stdout)));
}

#[test]
fn check_reports_every_error_and_exits_2() {
    let out = fbs(&[
        "check",
        "scenarios/simply-supported.fbs",
        "scenarios/invalid/wrong-dimension.fbs",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        text(&out.stdout).contains("simply-supported.fbs: "),
        "valid files are still summarised"
    );
    let err = text(&out.stderr);
    assert!(err.contains("error[E111]"));
    assert!(
        err.contains("scenarios/invalid/wrong-dimension.fbs:12:13"),
        "{err}"
    );
    assert!(err.ends_with("1 error; nothing was run\n"));
    assert!(
        !err.contains('\u{1b}'),
        "no colour when stderr is not a terminal"
    );
}

#[test]
fn a_missing_file_is_an_invalid_scenario() {
    let out = fbs(&["check", "scenarios/no-such.fbs"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("cannot read `scenarios/no-such.fbs`"));
}

#[test]
fn command_line_mistakes_exit_2_and_help_exits_0() {
    assert_eq!(fbs(&["check"]).status.code(), Some(2));
    assert_eq!(fbs(&["explode"]).status.code(), Some(2));
    let help = fbs(&["--help"]);
    assert_eq!(help.status.code(), Some(0));
    settings().bind(|| {
        insta::assert_snapshot!("cli_help", text(&help.stdout));
        insta::assert_snapshot!("cli_check_help", text(&fbs(&["check", "--help"]).stdout));
        insta::assert_snapshot!("cli_fmt_help", text(&fbs(&["fmt", "--help"]).stdout));
    });
}

#[test]
fn fmt_check_reports_and_fmt_rewrites_in_place() {
    let dir = tempfile::tempdir().unwrap();
    let messy = "footbridge   \"x\"\ncheck:peak accel at C<0.7 m/s^2 # limit\n";
    let canonical = "footbridge \"x\"\ncheck: peak accel at C < 0.7 m/s^2  # limit\n";
    std::fs::write(dir.path().join("a.fbs"), messy).unwrap();
    std::fs::write(dir.path().join("b.fbs"), canonical).unwrap();

    let check = fbs_in(dir.path(), &["fmt", "--check", "a.fbs", "b.fbs"], None);
    assert_eq!(check.status.code(), Some(1));
    assert_eq!(text(&check.stdout), "would reformat a.fbs\n");
    assert_eq!(
        std::fs::read_to_string(dir.path().join("a.fbs")).unwrap(),
        messy,
        "--check writes nothing"
    );

    let write = fbs_in(dir.path(), &["fmt", "a.fbs", "b.fbs"], None);
    assert_eq!(write.status.code(), Some(0));
    assert_eq!(
        std::fs::read_to_string(dir.path().join("a.fbs")).unwrap(),
        canonical
    );
    assert_eq!(
        fbs_in(dir.path(), &["fmt", "--check", "a.fbs"], None)
            .status
            .code(),
        Some(0)
    );
}

#[test]
fn fmt_filters_standard_input() {
    let dir = tempfile::tempdir().unwrap();
    let out = fbs_in(
        dir.path(),
        &["fmt", "-"],
        Some("rules   en1990,setra{class II comfort mean}"),
    );
    assert_eq!(out.status.code(), Some(0));
    assert_eq!(
        text(&out.stdout),
        "rules en1990, setra { class II  comfort mean }\n"
    );
    let check = fbs_in(dir.path(), &["fmt", "--check", "-"], Some("rules en1990\n"));
    assert_eq!(check.status.code(), Some(0));
}

#[test]
fn fmt_leaves_unparsable_files_alone_and_exits_2() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("bad.fbs"), "deck {").unwrap();
    let out = fbs_in(dir.path(), &["fmt", "bad.fbs"], None);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("error[E100]"));
    assert_eq!(
        std::fs::read_to_string(dir.path().join("bad.fbs")).unwrap(),
        "deck {"
    );
}

#[test]
fn fmt_formats_files_with_semantic_errors() {
    let out = fbs(&["fmt", "--check", "scenarios/invalid/unknown-unit.fbs"]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "fixtures are in canonical layout"
    );
}

/// Issue 15: where reports cannot go is found before anything runs (exit 2, no report).
#[cfg(unix)]
#[test]
fn an_unusable_out_folder_is_refused_before_the_run() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("a-file");
    std::fs::write(&file, "").unwrap();
    let dangling = dir.path().join("dangling");
    std::os::unix::fs::symlink(dir.path().join("nowhere"), &dangling).unwrap();
    for (out, why) in [
        (&file, "it is a file, not a folder"),
        (&dangling, "it is a symbolic link to nothing"),
    ] {
        let out = fbs(&[
            "run",
            "scenarios/simply-supported.fbs",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(out.status.code(), Some(2));
        assert!(text(&out.stderr).contains(why), "{}", text(&out.stderr));
        assert!(out.stdout.is_empty(), "nothing ran");
    }
    // Folders that even root cannot write (the tests may run as root, for whom permission
    // bits are no obstacle): one below a regular file, and folders of /proc, existing or not.
    let below_a_file = file.join("reports");
    for out in [
        below_a_file.as_path(),
        Path::new("/proc/self"),
        Path::new("/proc/fbs-reports"),
    ] {
        let run = fbs(&[
            "run",
            "scenarios/simply-supported.fbs",
            "--format",
            "json,html",
            "--out",
            out.to_str().unwrap(),
        ]);
        let stderr = text(&run.stderr);
        assert_eq!(run.status.code(), Some(2), "{}: {stderr}", out.display());
        assert!(stderr.contains("cannot write reports into"), "{stderr}");
        assert!(
            run.stdout.is_empty() && !stderr.contains("wrote"),
            "nothing ran"
        );
    }
    assert!(!below_a_file.exists() && !Path::new("/proc/fbs-reports").exists());
}

#[test]
fn threads_beyond_any_machine_are_a_usage_error() {
    let out = fbs(&["run", "scenarios/simply-supported.fbs", "--threads", "2000"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("`--threads 2000` is more than 1024"));
}

#[cfg(unix)]
#[test]
fn devices_and_fifos_are_refused_not_read() {
    let out = fbs(&["check", "/dev/zero"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("not a regular file"));
}

/// `fbs fmt` formats the file a symbolic link names and keeps the link.
#[cfg(unix)]
#[test]
fn fmt_writes_through_a_symbolic_link() {
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join("real.fbs");
    std::fs::write(&target, "footbridge   \"x\"\n").unwrap();
    let link = dir.path().join("link.fbs");
    std::os::unix::fs::symlink(&target, &link).unwrap();
    let out = fbs_in(dir.path(), &["fmt", "link.fbs"], None);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert!(
        std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink()
    );
    assert_eq!(
        std::fs::read_to_string(&target).unwrap(),
        "footbridge \"x\"\n"
    );
}

/// A full standard output is an error; a closed pipe is a reader that wanted no more.
#[cfg(unix)]
#[test]
fn write_errors_on_stdout_are_errors_and_a_closed_pipe_is_quiet() {
    let full = Command::new(env!("CARGO_BIN_EXE_fbs"))
        .args(["fmt", "-"])
        .stdin(Stdio::piped())
        .stdout(std::fs::File::create("/dev/full").unwrap())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut full = full;
    full.stdin
        .take()
        .unwrap()
        .write_all(b"footbridge \"x\"\n")
        .unwrap();
    let out = full.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("cannot write to standard output"));

    let (reader, writer) = std::io::pipe().unwrap();
    drop(reader);
    let out = Command::new(env!("CARGO_BIN_EXE_fbs"))
        .args(["run", "scenarios/simply-supported.fbs"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdout(writer)
        .stderr(Stdio::piped())
        .output()
        .unwrap();
    assert!(
        matches!(out.status.code(), Some(0 | 1)),
        "{:?}: {}",
        out.status,
        text(&out.stderr)
    );
    assert!(
        !text(&out.stderr).contains("error"),
        "{}",
        text(&out.stderr)
    );
}
