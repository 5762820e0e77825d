//! The `fbs` command line: one function per subcommand, sharing how scenarios are loaded and
//! how diagnostics are printed.
//!
//! Exit status: 0 all well, 1 a check or rule failed or was inconclusive (`run`, `merge`) or
//! `fmt --check` found a file to reformat, 2 an invalid scenario, `fbs.toml` or command line
//! or a refused set of partial results (`merge`), 3 an internal error (a bug).
//!
//! A new subcommand is a variant of `Command` with its own `Args` struct and one function
//! returning an [`Exit`]; it reads scenarios with [`crate::load`] (exactly what `check` does)
//! and prints a [`crate::Failure`] with [`report`].

use std::io::{IsTerminal, Read, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};

mod calibrate;
mod merge;
mod rules;
mod run;
mod shard;

use crate::config::Config;
use crate::diag::{Severity, Style, Warned};
use crate::report::Format;
use crate::source::Sources;
use crate::{Failure, Loaded, syntax};

/// `--format`'s values: each report format by its keyword, with what it is for.
impl clap::ValueEnum for Format {
    fn value_variants<'a>() -> &'a [Self] {
        &Format::ALL
    }

    fn to_possible_value(&self) -> Option<clap::builder::PossibleValue> {
        Some(clap::builder::PossibleValue::new(self.keyword()).help(self.description()))
    }
}

/// Exit statuses of `fbs`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Exit {
    Ok = 0,
    /// A check failed (`run`) or a file would be reformatted (`fmt --check`).
    Fail = 1,
    /// A scenario or the command line is invalid; nothing was run or written.
    Invalid = 2,
    /// A bug in fbs.
    Internal = 3,
    /// Ctrl-C: the run stopped and wrote nothing more (128 + SIGINT, as shells expect).
    Interrupted = 130,
}

impl From<Exit> for ExitCode {
    fn from(e: Exit) -> Self {
        ExitCode::from(e as u8)
    }
}

#[derive(Debug, Parser)]
#[command(
    name = "fbs",
    version,
    about = "Footbridge vibration serviceability from one scenario file",
    long_about = "Footbridge vibration serviceability from one scenario file.\n\n\
        A `.fbs` scenario describes the deck's cross-sections, its vertical modes (with their\n\
        torsional part), pedestrian load cases, the analysis wanted and the checks the\n\
        footbridge must satisfy. `fbs run` computes the responses with the bending-only,\n\
        coupled bending-torsion and multiplication-factor methods and reports pass or fail;\n\
        `fbs check` validates every unit, name and value and shows what fbs understood;\n\
        `fbs run --shard` and `fbs merge` split a study over the machines of a cluster;\n\
        `fbs fmt` keeps scenarios in one tidy layout; `fbs rules` and `fbs explain` document\n\
        the built-in design-code rules.",
    after_help = "Exit status: 0 all well, 1 a check or rule failed or could not be evaluated\n\
        (run, merge) or a file would be reformatted (fmt --check), 2 an invalid scenario,\n\
        fbs.toml or command line or a refused set of parts (merge; nothing was run or\n\
        written), 3 an internal error (a bug in fbs).\n\
        The language is described in grammar/LANGUAGE.md."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Run scenarios and report pass or fail
    ///
    /// Computes every load case with the methods of the scenario's `analysis`, holds the
    /// responses against its checks and the selected design-code rules, and reports each
    /// value, limit, margin and the case, method and point that govern. The verdict is pass
    /// (exit 0), fail or inconclusive (exit 1); an invalid scenario writes nothing (exit 2).
    /// Defaults for formats, output folder and rules come from the nearest `fbs.toml` above
    /// the scenario; the scenario's `rules` item overrides it and the command line both.
    Run(run::RunArgs),
    /// Check scenarios without running them and summarise what fbs understood
    ///
    /// Reads each scenario and the `fbs.toml` that applies to it, checks every unit, name and
    /// value, and prints a short summary:
    /// sections, deck length and area, modes with their bending and coupled modal masses,
    /// load cases, analysis and checks. Every mistake of a file is reported at once, with
    /// its line, column and a hint.
    Check(CheckArgs),
    /// Rewrite scenarios in the canonical layout
    ///
    /// One statement per line, two-space indents, table columns aligned on the decimal
    /// point; every comment is kept and no token changes, so the scenario means exactly
    /// what it meant. Files with unit or name mistakes are formatted too; files that do not
    /// parse are left alone.
    Fmt(FmtArgs),
    /// Merge the partial results of a sharded run into its reports
    ///
    /// Reads the parts that `fbs run FILE --shard K/N` wrote on each machine and checks that
    /// they are every shard of one study, each once: the same scenario and imports (SHA-256),
    /// fbs version, crowd seeds, `--runs`, rule selection and shard count. The scenario is read
    /// again from the path the shards recorded and must hash the same. The reports are then
    /// byte for byte those of `fbs run` on one machine, and the exit status is run's: 0 pass,
    /// 1 fail or inconclusive; a refused set of parts writes nothing (exit 2) and names them.
    Merge(merge::MergeArgs),
    /// List the built-in design-code rules: code, set, status and summary
    Rules(rules::RulesArgs),
    /// Explain one rule: what it checks, its clause, limits and source
    Explain(rules::ExplainArgs),
    /// Measure the crowd model's walking speed against Weidmann's law on a scenario's deck
    ///
    /// Simulates each crowd case of the scenario (its population, densities, warm-up and
    /// duration; without one, the paper's crowd at 0.2 … 1.5 ped/m²) on the scenario's deck
    /// and prints the mean walking speed per density beside Weidmann's
    /// v(ρ) = 1.34 (1 − exp(−1.913 (1/ρ − 1/5.4))) m/s. The model was calibrated to within
    /// ±5 % on an 83 m × 3.5 m corridor; this shows whether that holds on your deck.
    Calibrate(calibrate::CalibrateArgs),
    /// Run the language server for editors, over standard input and output
    ///
    /// Speaks the Language Server Protocol: diagnostics as you type (the same as `fbs check`),
    /// formatting (`fbs fmt`), hover (values in SI units, sections, modes, rules, keywords),
    /// completion, go to definition, find references and the outline. Editors start it
    /// themselves; see the README for VS Code, Neovim and Helix.
    Lsp,
}

#[derive(Debug, Args)]
struct CheckArgs {
    /// Scenario files (`*.fbs`)
    #[arg(required = true, value_name = "FILE")]
    files: Vec<PathBuf>,
    /// Accept scenarios whose estimated work or memory exceeds the budget (E180), as
    /// `fbs run --allow-large` runs them
    #[arg(long)]
    allow_large: bool,
    #[command(flatten)]
    deny: Deny,
}

/// `--deny warnings`, shared by `check` and `run`.
#[derive(Debug, Args)]
pub struct Deny {
    /// Make warnings errors (exit status 2, nothing run), for CI; also `deny-warnings = true`
    /// in fbs.toml
    #[arg(long = "deny", value_enum, value_name = "WHAT")]
    what: Option<Denied>,
}

/// What `--deny` can make an error.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum Denied {
    /// Every warning (W1xx): implausible input, most often a unit slip
    Warnings,
}

impl Deny {
    /// Whether `loaded`'s warnings stop it, with `fbs.toml`'s `deny-warnings`; says so on
    /// stderr after the warnings, which the caller has printed.
    pub fn stops(&self, loaded: &Warned<Loaded>, config: &Config) -> bool {
        let denied = self.what == Some(Denied::Warnings) || config.deny_warnings;
        let count = loaded.of(Severity::Warning).count();
        if !denied || count == 0 {
            return false;
        }
        let by = if self.what.is_some() {
            "`--deny warnings`"
        } else {
            "`deny-warnings = true` in fbs.toml"
        };
        eprintln!(
            "error: {} of `{}` denied by {by}",
            if count == 1 {
                "the warning".to_owned()
            } else {
                format!("{count} warnings")
            },
            loaded.sources.scenario().name
        );
        true
    }
}

#[derive(Debug, Args)]
struct FmtArgs {
    /// Only report files that would change, without writing them (exit status 1 if any)
    #[arg(long)]
    check: bool,
    /// Scenario files, or `-` to format standard input to standard output
    #[arg(required = true, value_name = "FILE")]
    files: Vec<PathBuf>,
}

/// Runs `fbs` with the process's arguments.
pub fn main() -> ExitCode {
    install_panic_hook();
    dispatch(std::env::args_os()).into()
}

/// Runs `fbs` with the given arguments (the first is the program name).
pub fn dispatch<I, T>(args: I) -> Exit
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    let cli = match Cli::try_parse_from(args) {
        Ok(cli) => cli,
        Err(e) => {
            let _ = e.print();
            return if e.use_stderr() {
                Exit::Invalid
            } else {
                Exit::Ok
            };
        }
    };
    match cli.command {
        Command::Run(args) => run::run(&args),
        Command::Merge(args) => merge::merge(&args),
        Command::Check(args) => check(&args),
        Command::Fmt(args) => fmt(&args),
        Command::Rules(args) => rules::rules(&args),
        Command::Explain(args) => rules::explain(&args),
        Command::Calibrate(args) => calibrate::calibrate(&args),
        Command::Lsp => lsp(),
    }
}

/// A panic is a bug: say so, and exit with status 3 instead of a bare backtrace.
pub fn install_panic_hook() {
    std::panic::set_hook(Box::new(|info| {
        eprintln!(
            "fbs: internal error: {info}\n\
             this is a bug in fbs, not a mistake in your scenario; please report it together \
             with the scenario that caused it"
        );
        std::process::exit(Exit::Internal as i32);
    }));
}

/// How diagnostics are drawn on stderr: colour on a terminal unless `NO_COLOR` is set.
pub fn style() -> Style {
    let no_color = std::env::var_os("NO_COLOR").is_some_and(|v| !v.is_empty());
    if std::io::stderr().is_terminal() && !no_color {
        Style::Colour
    } else {
        Style::Plain
    }
}

/// A failed write to standard output: a reader that closed the pipe (`fbs run … | head`)
/// wanted no more, so fbs stops quietly; any other failure (`/dev/full`) is an error.
pub fn stdout_error(e: &std::io::Error) -> Exit {
    if e.kind() == std::io::ErrorKind::BrokenPipe {
        return Exit::Ok;
    }
    eprintln!("error: cannot write to standard output: {e}");
    Exit::Invalid
}

/// The worker threads a run uses without `--threads`: one per core.
pub fn default_threads() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// Prints a failed file's diagnostics to stderr.
pub fn report(failure: &Failure) {
    let mut err = std::io::stderr().lock();
    let _ = write!(err, "{}", failure.render(style()));
}

/// How `fbs check` estimates the run it checks: `fbs run`'s, with the formats of fbs.toml.
fn check_run(config: &crate::config::Config) -> crate::budget::Run {
    crate::budget::Run::for_report(default_threads(), config.draws_html())
}

fn check(args: &CheckArgs) -> Exit {
    let mut exit = Exit::Ok;
    let mut out = std::io::stdout().lock();
    for path in &args.files {
        match crate::load(path).and_then(|loaded| {
            let config = crate::config::for_scenario(path)?;
            let allow = args.allow_large || config.allow_large;
            Ok((
                crate::budget::enforce(loaded, check_run(&config), allow)?,
                config,
            ))
        }) {
            Ok((loaded, config)) => {
                let _ = out.flush();
                eprint!("{}", loaded.render_warnings(style()));
                if args.deny.stops(&loaded, &config) {
                    exit = exit.max(Exit::Invalid);
                    continue;
                }
                let _ = write!(out, "{}", crate::summary::summary(&loaded));
            }
            Err(failure) => {
                let _ = out.flush();
                report(&failure);
                exit = exit.max(Exit::Invalid);
            }
        }
    }
    exit
}

fn fmt(args: &FmtArgs) -> Exit {
    let mut exit = Exit::Ok;
    for path in &args.files {
        let result = if path.as_os_str() == "-" {
            fmt_stdin(args.check)
        } else {
            fmt_file(path, args.check)
        };
        exit = exit.max(result);
    }
    exit
}

fn fmt_stdin(check: bool) -> Exit {
    let mut bytes = Vec::new();
    let text = match std::io::stdin()
        .read_to_end(&mut bytes)
        .map(|_| String::from_utf8(bytes))
    {
        Ok(Ok(text)) => text,
        _ => {
            eprintln!("error: standard input is not UTF-8 text");
            return Exit::Invalid;
        }
    };
    match format(Sources::in_memory("<stdin>", text)) {
        Ok((original, formatted)) => {
            if check {
                if original == formatted {
                    return Exit::Ok;
                }
                eprintln!("<stdin> would be reformatted");
                return Exit::Fail;
            }
            let mut out = std::io::stdout().lock();
            match out
                .write_all(formatted.as_bytes())
                .and_then(|()| out.flush())
            {
                Ok(()) => Exit::Ok,
                Err(e) => stdout_error(&e),
            }
        }
        Err(failure) => {
            report(&failure);
            Exit::Invalid
        }
    }
}

fn fmt_file(path: &Path, check: bool) -> Exit {
    let sources = match crate::read(path) {
        Ok(s) => s,
        Err(failure) => {
            report(&failure);
            return Exit::Invalid;
        }
    };
    let name = sources.scenario().name.clone();
    match format(sources) {
        Ok((original, formatted)) if original == formatted => Exit::Ok,
        Ok(_) if check => {
            println!("would reformat {name}");
            Exit::Fail
        }
        // Through a symbolic link to the file it names: replacing the link by a file would
        // leave its target unformatted.
        Ok((_, formatted)) => match write_atomically(
            &std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf()),
            &formatted,
        ) {
            Ok(()) => {
                eprintln!("reformatted {name}");
                Exit::Ok
            }
            Err(e) => {
                eprintln!("error: cannot write `{name}`: {e}");
                Exit::Invalid
            }
        },
        Err(failure) => {
            report(&failure);
            Exit::Invalid
        }
    }
}

/// The original and formatted texts, or the syntax error.
fn format(sources: Sources) -> Result<(String, String), Failure> {
    let text = sources.scenario().text.clone();
    match syntax::fmt::format_source(&text) {
        Ok(formatted) => Ok((text, formatted)),
        Err(diagnostics) => Err(Failure {
            sources,
            diagnostics,
        }),
    }
}

/// Writes through a temporary file in the same folder, so a failure never leaves half a file.
pub(crate) fn write_atomically(path: &Path, text: &str) -> std::io::Result<()> {
    let folder = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    // A new report gets the permissions of any new file (0o666 less the umask), not the
    // owner-only 0o600 of a temporary file: CI jobs and web servers read it as another user.
    let mut builder = tempfile::Builder::new();
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        builder.permissions(std::fs::Permissions::from_mode(0o666));
    }
    let mut tmp = builder.tempfile_in(folder)?;
    tmp.write_all(text.as_bytes())?;
    if let Ok(meta) = std::fs::metadata(path) {
        let _ = std::fs::set_permissions(tmp.path(), meta.permissions());
    }
    tmp.persist(path).map_err(|e| e.error)?;
    Ok(())
}

/// Serves one editor on standard input and output (`fbs lsp`).
fn lsp() -> Exit {
    // A bug while answering one request must not end the session: report it on stderr (the
    // client's log) and go on; the request gets an internal-error answer.
    std::panic::set_hook(Box::new(|info| {
        eprintln!("fbs lsp: internal error: {info}; this is a bug in fbs, please report it");
    }));
    let (connection, io) = lsp_server::Connection::stdio();
    let result = crate::lsp::serve(&connection);
    drop(connection);
    let _ = io.join();
    match result {
        Ok(true) => Exit::Ok,
        Ok(false) => Exit::Fail,
        Err(e) => {
            eprintln!("fbs lsp: {e}");
            Exit::Invalid
        }
    }
}
