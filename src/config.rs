//! `fbs.toml`: project defaults found by walking up from the scenario's folder (like ruff's
//! configuration): whether warnings fail, report formats, output folder and rule selection.
//!
//! ```toml
//! deny-warnings = true       # a warning stops `fbs check` and `fbs run` (exit 2), for CI
//!
//! [report]
//! formats = ["text", "json", "markdown", "html"]
//! out = "reports"            # relative to this file
//!
//! [rules]
//! select = ["en1990", "setra"]
//! extend-select = ["HIVOSS-FREQ"]
//! ignore = ["SETRA-FREQ"]
//!
//! [rules.setra]              # options of a rule set
//! class = "II"
//! comfort = "mean"
//!
//! [run]
//! allow-large = true         # lift the work budget (E180), as `--allow-large` does
//! ```
//!
//! Precedence: command line > scenario > `fbs.toml`. Every unknown key or value is an error at
//! its location; all errors of the file are reported together.

use std::ops::Range;
use std::path::{Path, PathBuf};

use toml::Spanned;
use toml::de::{DeTable, DeValue};

use crate::Failure;
use crate::catalogue::selection::Layer;
use crate::catalogue::{self, OptionProblem, SetInfo};
use crate::diag::{Code, Diagnostic, Problem, did_you_mean};
use crate::report::Format;
use crate::source::{SourceId, Sources, Span, read_text};

/// The file name looked for.
pub const FILE_NAME: &str = "fbs.toml";

/// A loaded `fbs.toml`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Config {
    /// `deny-warnings = true`: warnings are errors (`--deny warnings` on the command line).
    pub deny_warnings: bool,
    /// Default report formats, when given.
    pub formats: Option<Vec<Format>>,
    /// Default output folder, resolved against the folder of `fbs.toml`.
    pub out: Option<PathBuf>,
    /// Rule selection, the lowest-precedence layer.
    pub rules: Layer,
    /// `[run] allow-large = true`: the scenarios may exceed the work budget.
    pub allow_large: bool,
}

impl Config {
    /// Whether `fbs run` without `--format` writes the HTML report, which draws histories.
    pub fn draws_html(&self) -> bool {
        self.formats
            .as_ref()
            .is_some_and(|f| f.contains(&Format::Html))
    }
}

/// The nearest `fbs.toml` in `dir` or one of its ancestors up to the project's root (give a
/// canonical `dir` to walk past the current folder). The search stops at the first folder
/// that is a repository's root (`.git`, `.hg`, `.jj`) or the user's home, and skips files
/// that another user owns: an `fbs.toml` in a shared parent such as `/tmp` must not redirect
/// everyone's reports.
pub fn find(dir: &Path) -> Option<PathBuf> {
    let home = std::env::var_os("HOME").map(PathBuf::from);
    for d in dir.ancestors() {
        let candidate = d.join(FILE_NAME);
        if candidate.is_file() && owned_by_us(&candidate) {
            return Some(candidate);
        }
        let root = [".git", ".hg", ".jj"]
            .iter()
            .any(|vcs| d.join(vcs).exists());
        if root || home.as_deref() == Some(d) {
            return None;
        }
    }
    None
}

/// Whether the current user owns `path` (always true where ownership is not known).
fn owned_by_us(path: &Path) -> bool {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        // A new file is the user's own: its owner is the effective user, with no libc call.
        let me = tempfile::tempfile()
            .and_then(|f| f.metadata())
            .map(|m| m.uid());
        match (std::fs::metadata(path), me) {
            (Ok(file), Ok(me)) => file.uid() == me,
            _ => true,
        }
    }
    #[cfg(not(unix))]
    {
        let _ = path;
        true
    }
}

/// The configuration that applies to a scenario: the nearest `fbs.toml` above its folder,
/// named in diagnostics relative to the current folder; the defaults when there is none.
pub fn for_scenario(scenario: &Path) -> Result<Config, Failure> {
    let folder = scenario
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let Some(found) = std::fs::canonicalize(folder).ok().and_then(|f| find(&f)) else {
        return Ok(Config::default());
    };
    let shown = std::env::current_dir()
        .ok()
        .and_then(|cwd| found.strip_prefix(cwd).ok().map(Path::to_path_buf))
        .unwrap_or_else(|| found.clone());
    load(&found, &shown.display().to_string())
}

/// Whether a relative `path` stays inside its folder: no root, no prefix, and never more `..`
/// than folders before them.
fn inside(path: &Path) -> bool {
    use std::path::Component;
    let mut depth = 0i32;
    for c in path.components() {
        match c {
            Component::Normal(_) => depth += 1,
            Component::CurDir => {}
            Component::ParentDir => depth -= 1,
            Component::RootDir | Component::Prefix(_) => return false,
        }
        if depth < 0 {
            return false;
        }
    }
    true
}

/// Reads and validates an `fbs.toml`; `shown` is how diagnostics name the file.
pub fn load(path: &Path, shown: &str) -> Result<Config, Failure> {
    let text = read_text(path).map_err(|e| Failure {
        sources: Sources::in_memory(shown, String::new()),
        diagnostics: vec![e.problem(shown, false).at(SourceId::SCENARIO, Span::at(0))],
    })?;
    let base = path.parent().unwrap_or(Path::new("."));
    parse(&text, base).map_err(|diagnostics| Failure {
        sources: Sources::in_memory(shown, text),
        diagnostics,
    })
}

/// Validates the text of an `fbs.toml` whose folder is `base`: every error, in reading order.
pub fn parse(text: &str, base: &Path) -> Result<Config, Vec<Diagnostic>> {
    let root = DeTable::parse(text).map_err(|e| {
        let span = e.span().unwrap_or(0..0);
        let problem = Problem::new(
            Code::Syntax,
            format!("fbs.toml is not valid TOML: {}", e.message()),
            "here",
            "see https://toml.io for the syntax; fbs.toml holds [report] and [rules] tables",
        );
        vec![at(problem, span)]
    })?;
    let mut reader = Reader { errors: Vec::new() };
    let mut config = Config::default();
    for (key, value) in root.get_ref() {
        match key.get_ref().as_ref() {
            "deny-warnings" => {
                config.deny_warnings = reader.boolean(value, "deny-warnings").unwrap_or(false)
            }
            "report" => reader.report(value, base, &mut config),
            "rules" => reader.rules(value, &mut config.rules),
            "run" => reader.run(value, &mut config),
            other => reader.unknown_key(key, other, &["deny-warnings", "report", "rules", "run"]),
        }
    }
    if reader.errors.is_empty() {
        Ok(config)
    } else {
        // TOML tables iterate in key order; report in reading order.
        reader.errors.sort_by_key(|e| e.span.range().start);
        Err(reader.errors)
    }
}

fn at(problem: Problem, span: Range<usize>) -> Diagnostic {
    problem.at(SourceId::SCENARIO, Span::new(span.start, span.end))
}

/// Walks the spanned TOML tree, collecting every error.
struct Reader {
    errors: Vec<Diagnostic>,
}

type Value<'i> = Spanned<DeValue<'i>>;

impl Reader {
    fn push(&mut self, span: Range<usize>, problem: Problem) {
        self.errors.push(at(problem, span));
    }

    fn unknown_key(&mut self, key: &Spanned<std::borrow::Cow<str>>, name: &str, known: &[&str]) {
        let help = did_you_mean(name, "the keys here", known.iter().copied());
        let problem = Problem::new(
            Code::ConfigKey,
            format!("unknown key `{name}`"),
            "not a setting of fbs",
            help,
        );
        self.push(key.span(), problem);
    }

    fn wrong_type(&mut self, value: &Value, what: &str, expected: &str) {
        let found = value.get_ref().type_str();
        let problem = Problem::new(
            Code::ConfigValue,
            format!("`{what}` must be {expected}, found {found}"),
            format!("expected {expected}"),
            format!("write `{what}` as {expected}"),
        );
        self.push(value.span(), problem);
    }

    fn table<'v, 'i>(&mut self, value: &'v Value<'i>, what: &str) -> Option<&'v DeTable<'i>> {
        let table = value.get_ref().as_table();
        if table.is_none() {
            self.wrong_type(value, what, "a table");
        }
        table
    }

    fn string<'v>(&mut self, value: &'v Value, what: &str) -> Option<&'v str> {
        let s = value.get_ref().as_str();
        if s.is_none() {
            self.wrong_type(value, what, "a string");
        }
        s
    }

    fn boolean(&mut self, value: &Value, what: &str) -> Option<bool> {
        let b = value.get_ref().as_bool();
        if b.is_none() {
            self.wrong_type(value, what, "`true` or `false`");
        }
        b
    }

    /// A list of strings, each with its span.
    fn strings<'v>(&mut self, value: &'v Value, what: &str) -> Vec<(&'v str, Range<usize>)> {
        let Some(items) = value.get_ref().as_array() else {
            self.wrong_type(value, what, "a list of strings");
            return Vec::new();
        };
        items
            .iter()
            .filter_map(|item| self.string(item, what).map(|s| (s, item.span())))
            .collect()
    }

    fn report(&mut self, value: &Value, base: &Path, config: &mut Config) {
        let Some(table) = self.table(value, "report") else {
            return;
        };
        for (key, value) in table {
            match key.get_ref().as_ref() {
                "formats" => {
                    let mut formats = Vec::new();
                    for (word, span) in self.strings(value, "formats") {
                        match Format::from_keyword(word) {
                            Some(f) if !formats.contains(&f) => formats.push(f),
                            Some(_) => self.push(
                                span,
                                Problem::new(
                                    Code::ConfigValue,
                                    format!("`{word}` is listed twice"),
                                    "again here",
                                    "list each format once",
                                ),
                            ),
                            None => {
                                let known = Format::ALL.map(Format::keyword);
                                let help = did_you_mean(word, "the formats", known);
                                let problem = Problem::new(
                                    Code::ConfigValue,
                                    format!("unknown report format `{word}`"),
                                    "not a format",
                                    help,
                                );
                                self.push(span, problem);
                            }
                        }
                    }
                    if formats.is_empty() && self.errors.is_empty() {
                        let problem = Problem::new(
                            Code::ConfigValue,
                            "`formats` lists no format",
                            "an empty list would run the scenario and print nothing",
                            "list at least one, e.g. `formats = [\"text\", \"html\"]`, or leave the key out for text",
                        );
                        self.push(value.span(), problem);
                    }
                    config.formats = Some(formats);
                }
                "out" => {
                    if let Some(dir) = self.string(value, "out") {
                        if inside(Path::new(dir)) {
                            config.out = Some(base.join(dir));
                        } else {
                            let problem = Problem::new(
                                Code::ConfigValue,
                                format!("`out = \"{dir}\"` leaves the folder of fbs.toml"),
                                "an absolute path or one that climbs out with `..`",
                                "reports go into a folder beside fbs.toml, e.g. `out = \"reports\"`; pass `--out` for any other folder",
                            );
                            self.push(value.span(), problem);
                        }
                    }
                }
                other => self.unknown_key(key, other, &["formats", "out"]),
            }
        }
    }

    /// `[run]`: how scenarios run.
    fn run(&mut self, value: &Value, config: &mut Config) {
        let Some(table) = self.table(value, "run") else {
            return;
        };
        for (key, value) in table {
            match key.get_ref().as_ref() {
                "allow-large" => match value.get_ref() {
                    DeValue::Boolean(b) => config.allow_large = *b,
                    _ => self.wrong_type(value, "allow-large", "true or false"),
                },
                other => self.unknown_key(key, other, &["allow-large"]),
            }
        }
    }

    fn rules(&mut self, value: &Value, layer: &mut Layer) {
        let Some(table) = self.table(value, "rules") else {
            return;
        };
        let sets = catalogue::SETS.iter().map(|s| s.name);
        let known: Vec<&str> = ["select", "extend-select", "ignore"]
            .into_iter()
            .chain(sets)
            .collect();
        for (key, value) in table {
            let name = key.get_ref().as_ref();
            match name {
                "select" => layer.select = Some(self.selectors(value, name)),
                "extend-select" => layer.extend_select = self.selectors(value, name),
                "ignore" => layer.ignore = self.selectors(value, name),
                _ => match catalogue::set(name) {
                    Some(set) => {
                        let options = self.set_options(value, set);
                        layer.options.push((set.name.to_owned(), options));
                    }
                    None => self.unknown_key(key, name, &known),
                },
            }
        }
    }

    fn selectors(&mut self, value: &Value, what: &str) -> Vec<String> {
        let mut out = Vec::new();
        for (selector, span) in self.strings(value, what) {
            match catalogue::parse_selector(selector) {
                Ok(_) => out.push(selector.to_owned()),
                Err(problem) => self.push(span, problem),
            }
        }
        out
    }

    fn set_options(&mut self, value: &Value, set: &SetInfo) -> Vec<(String, String)> {
        let Some(table) = self.table(value, set.name) else {
            return Vec::new();
        };
        let mut out = Vec::new();
        for (key, value) in table {
            let name = key.get_ref().as_ref();
            // An unknown key is the mistake to report, whatever its value.
            let text = value.get_ref().as_str();
            match catalogue::parse_option(set, name, text.unwrap_or_default()) {
                Err(OptionProblem::Key(problem)) => self.push(key.span(), problem),
                _ if text.is_none() => self.wrong_type(value, name, "a string"),
                Ok((key, value)) => out.push((key.to_owned(), value.to_owned())),
                Err(OptionProblem::Value(problem)) => self.push(value.span(), problem),
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse_ok(text: &str) -> Config {
        parse(text, Path::new("/project")).expect("valid")
    }

    fn messages(text: &str) -> Vec<String> {
        parse(text, Path::new("/p"))
            .expect_err("invalid")
            .iter()
            .map(|e| e.message.clone())
            .collect()
    }

    #[test]
    fn a_full_configuration_reads_into_a_layer() {
        let c = parse_ok(
            r#"
            deny-warnings = true
            [report]
            formats = ["json", "markdown"]
            out = "reports"
            [rules]
            select = ["en1990"]
            extend-select = ["SETRA-FREQ"]
            ignore = ["EN1990-A2-FREQ"]
            [rules.setra]
            class = "II"
            "#,
        );
        assert!(c.deny_warnings);
        assert_eq!(c.formats, Some(vec![Format::Json, Format::Markdown]));
        assert_eq!(c.out, Some(PathBuf::from("/project/reports")));
        assert_eq!(c.rules.select, Some(vec!["en1990".to_string()]));
        assert_eq!(c.rules.extend_select, ["SETRA-FREQ"]);
        assert_eq!(c.rules.ignore, ["EN1990-A2-FREQ"]);
        assert_eq!(
            c.rules.options,
            [("setra".to_string(), vec![("class".into(), "II".into())])]
        );
    }

    #[test]
    fn output_stays_beside_the_file_and_some_format_is_asked_for() {
        for out in ["/etc", "../elsewhere", "reports/../../x"] {
            let text = format!("[report]\nout = \"{out}\"\n");
            assert_eq!(
                messages(&text),
                [format!("`out = \"{out}\"` leaves the folder of fbs.toml")]
            );
        }
        let c = parse_ok("[report]\nout = \"site/../reports\"\n[run]\nallow-large = true\n");
        assert_eq!(c.out, Some(PathBuf::from("/project/site/../reports")));
        assert!(c.allow_large);
        assert_eq!(
            messages("[report]\nformats = []\n"),
            ["`formats` lists no format"]
        );
    }

    #[test]
    fn the_search_stops_at_the_project_root() {
        let outer = tempfile::tempdir().unwrap();
        std::fs::write(outer.path().join(FILE_NAME), "[report]\nout = \"x\"\n").unwrap();
        let project = outer.path().join("project");
        std::fs::create_dir_all(project.join(".git")).unwrap();
        std::fs::create_dir_all(project.join("scenarios")).unwrap();
        let from = std::fs::canonicalize(project.join("scenarios")).unwrap();
        assert_eq!(
            find(&from),
            None,
            "the fbs.toml above the repository is not the project's"
        );
        std::fs::write(project.join(FILE_NAME), "").unwrap();
        assert_eq!(find(&from), Some(from.parent().unwrap().join(FILE_NAME)));
    }

    #[test]
    fn an_empty_file_changes_nothing() {
        assert_eq!(parse_ok(""), Config::default());
    }

    #[test]
    fn every_mistake_is_reported_at_its_place() {
        let text = "[report]\nformat = [\"json\"]\n[rules]\nselect = [\"setar\"]\n[rules.setra]\nclass = \"V\"\n[lint]\n";
        let errors = parse(text, Path::new("/p")).unwrap_err();
        let found: Vec<(&str, usize)> = errors
            .iter()
            .map(|e| (e.message.as_str(), e.span.range().start))
            .collect();
        assert_eq!(
            found,
            [
                ("unknown key `format`", text.find("format").unwrap()),
                (
                    "unknown rule set or code `setar`",
                    text.find("\"setar\"").unwrap()
                ),
                (
                    "`V` is not a value of `class` for rule set `setra`",
                    text.find("\"V\"").unwrap()
                ),
                ("unknown key `lint`", text.find("lint").unwrap()),
            ]
        );
        assert_eq!(
            errors[0].help.split('?').next(),
            Some("did you mean `formats`")
        );
        assert!(errors[1].help.contains("`setra`"));
        let codes: Vec<&str> = errors.iter().map(|e| e.code.id()).collect();
        assert_eq!(codes, ["E170", "E125", "E126", "E170"]);
    }

    #[test]
    fn wrong_types_and_toml_syntax_errors_have_locations() {
        assert_eq!(
            messages("[report]\nformats = \"json\"\n"),
            ["`formats` must be a list of strings, found string"]
        );
        assert_eq!(
            messages("deny-warnings = \"yes\"\n"),
            ["`deny-warnings` must be `true` or `false`, found string"]
        );
        assert_eq!(
            messages("rules = 3\n"),
            ["`rules` must be a table, found integer"]
        );
        let syntax = parse("[report\n", Path::new("/p")).unwrap_err();
        assert_eq!(syntax.len(), 1);
        assert_eq!(syntax[0].code, Code::Syntax);
        assert_eq!(
            messages("[rules.en1990]\nx = \"1\"\n"),
            ["unknown option `x` of rule set `en1990`"]
        );
        assert_eq!(
            messages("[report]\nformats = [\"json\", \"json\"]\n"),
            ["`json` is listed twice"]
        );
    }

    #[test]
    fn the_nearest_file_up_the_tree_is_found() {
        let dir = tempfile::tempdir().unwrap();
        let deep = dir.path().join("a/b");
        std::fs::create_dir_all(&deep).unwrap();
        assert_eq!(find(&deep), None);
        std::fs::write(dir.path().join("a/fbs.toml"), "").unwrap();
        assert_eq!(find(&deep), Some(dir.path().join("a/fbs.toml")));
        std::fs::write(deep.join("fbs.toml"), "").unwrap();
        assert_eq!(find(&deep), Some(deep.join("fbs.toml")));
    }
}
