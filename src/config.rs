//! `fbs.toml`: project defaults found by walking up from the scenario's folder (like ruff's
//! configuration): report formats, output folder and rule selection.
//!
//! ```toml
//! [report]
//! formats = ["text", "json", "markdown"]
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
//! ```
//!
//! Precedence: command line > scenario > `fbs.toml`. Every unknown key or value is an error at
//! its location; all errors of the file are reported together.

use std::ops::Range;
use std::path::{Path, PathBuf};

use miette::{Diagnostic, NamedSource, SourceSpan};
use toml::Spanned;
use toml::de::{DeTable, DeValue};

use crate::assess::rules::registry;
use crate::assess::rules::selection::Layer;
use crate::report::Format;

/// The file name looked for.
pub const FILE_NAME: &str = "fbs.toml";

/// A loaded `fbs.toml`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Config {
    /// Default report formats, when given.
    pub formats: Option<Vec<Format>>,
    /// Default output folder, resolved against the folder of `fbs.toml`.
    pub out: Option<PathBuf>,
    /// Rule selection, the lowest-precedence layer.
    pub rules: Layer,
}

/// A mistake in `fbs.toml`, at its location.
#[derive(Debug, Clone, thiserror::Error, Diagnostic)]
#[error("{message}")]
#[diagnostic(code(fbs::config))]
pub struct ConfigError {
    message: String,
    #[source_code]
    source_code: NamedSource<String>,
    #[label("{label}")]
    span: SourceSpan,
    label: String,
    #[help]
    help: Option<String>,
}

/// Every error of one `fbs.toml`.
#[derive(Debug, Clone, thiserror::Error, Diagnostic)]
#[error("invalid {}", path.display())]
pub struct ConfigErrors {
    path: PathBuf,
    #[related]
    pub errors: Vec<ConfigError>,
}

/// The nearest `fbs.toml` in `dir` or one of its ancestors.
pub fn find(dir: &Path) -> Option<PathBuf> {
    dir.ancestors()
        .map(|d| d.join(FILE_NAME))
        .find(|candidate| candidate.is_file())
}

/// Reads and validates an `fbs.toml`; `display_name` is how errors name the file.
pub fn load(path: &Path, display_name: &str) -> Result<Config, ConfigErrors> {
    let fail = |errors| ConfigErrors {
        path: path.to_owned(),
        errors,
    };
    let text = std::fs::read_to_string(path).map_err(|e| {
        let source = NamedSource::new(display_name, String::new());
        fail(vec![error(
            &source,
            0..0,
            format!("cannot read the file: {e}"),
            "",
            None,
        )])
    })?;
    let base = path.parent().unwrap_or(Path::new("."));
    parse(&text, display_name, base).map_err(fail)
}

/// Validates the text of an `fbs.toml` whose folder is `base`.
pub fn parse(text: &str, display_name: &str, base: &Path) -> Result<Config, Vec<ConfigError>> {
    let source = NamedSource::new(display_name, text.to_owned());
    let root = DeTable::parse(text).map_err(|e| {
        let span = e.span().unwrap_or(0..0);
        vec![error(&source, span, e.message().to_owned(), "here", None)]
    })?;
    let mut reader = Reader {
        source: &source,
        errors: Vec::new(),
    };
    let mut config = Config::default();
    for (key, value) in root.get_ref() {
        match key.get_ref().as_ref() {
            "report" => reader.report(value, base, &mut config),
            "rules" => reader.rules(value, &mut config.rules),
            other => reader.unknown_key(key, other, &["report", "rules"]),
        }
    }
    if reader.errors.is_empty() {
        Ok(config)
    } else {
        // TOML tables iterate in key order; report in reading order.
        reader.errors.sort_by_key(|e| e.span.offset());
        Err(reader.errors)
    }
}

fn error(
    source: &NamedSource<String>,
    span: Range<usize>,
    message: String,
    label: &str,
    help: Option<String>,
) -> ConfigError {
    ConfigError {
        message,
        source_code: source.clone(),
        span: span.into(),
        label: label.to_owned(),
        help,
    }
}

/// Walks the spanned TOML tree, collecting every error.
struct Reader<'a> {
    source: &'a NamedSource<String>,
    errors: Vec<ConfigError>,
}

type Value<'i> = Spanned<DeValue<'i>>;

impl Reader<'_> {
    fn push(&mut self, span: Range<usize>, message: String, label: &str, help: Option<String>) {
        self.errors
            .push(error(self.source, span, message, label, help));
    }

    fn unknown_key(&mut self, key: &Spanned<std::borrow::Cow<str>>, name: &str, known: &[&str]) {
        let help = match did_you_mean(name, known.iter().copied()) {
            Some(s) => format!("did you mean `{s}`? Known keys here: {}", known.join(", ")),
            None => format!("known keys here: {}", known.join(", ")),
        };
        self.push(
            key.span(),
            format!("unknown key `{name}`"),
            "not a setting of fbs",
            Some(help),
        );
    }

    fn table<'v, 'i>(&mut self, value: &'v Value<'i>, what: &str) -> Option<&'v DeTable<'i>> {
        let table = value.get_ref().as_table();
        if table.is_none() {
            self.push(
                value.span(),
                format!("`{what}` must be a table"),
                "expected a table",
                None,
            );
        }
        table
    }

    fn string<'v>(&mut self, value: &'v Value, what: &str) -> Option<&'v str> {
        let s = value.get_ref().as_str();
        if s.is_none() {
            let found = value.get_ref().type_str();
            self.push(
                value.span(),
                format!("`{what}` must be a string, found {found}"),
                "expected a string",
                None,
            );
        }
        s
    }

    /// A list of strings, each with its span.
    fn strings<'v>(&mut self, value: &'v Value, what: &str) -> Vec<(&'v str, Range<usize>)> {
        let Some(items) = value.get_ref().as_array() else {
            self.push(
                value.span(),
                format!("`{what}` must be a list of strings"),
                "expected a list",
                None,
            );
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
                                format!("`{word}` is listed twice"),
                                "again here",
                                None,
                            ),
                            None => {
                                let known: Vec<&str> =
                                    Format::ALL.iter().map(|f| f.keyword()).collect();
                                self.push(
                                    span,
                                    format!("unknown report format `{word}`"),
                                    "not a format",
                                    Some(format!("formats are {}", known.join(", "))),
                                );
                            }
                        }
                    }
                    config.formats = Some(formats);
                }
                "out" => {
                    if let Some(dir) = self.string(value, "out") {
                        config.out = Some(base.join(dir));
                    }
                }
                other => self.unknown_key(key, other, &["formats", "out"]),
            }
        }
    }

    fn rules(&mut self, value: &Value, layer: &mut Layer) {
        let Some(table) = self.table(value, "rules") else {
            return;
        };
        let sets: Vec<&str> = registry::SETS.iter().map(|s| s.name).collect();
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
                _ => match registry::set(name) {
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
            if registry::select(selector).is_empty() {
                let help = match did_you_mean(selector, registry::selectors()) {
                    Some(s) => format!("did you mean `{s}`? `fbs rules` lists every rule"),
                    None => "a selector is a rule set, a rule code or a code prefix; `fbs rules` lists them".into(),
                };
                self.push(
                    span,
                    format!("unknown rule selector `{selector}`"),
                    "no rule matches",
                    Some(help),
                );
            } else {
                out.push(selector.to_owned());
            }
        }
        out
    }

    fn set_options(&mut self, value: &Value, set: &registry::SetInfo) -> Vec<(String, String)> {
        let Some(table) = self.table(value, set.name) else {
            return Vec::new();
        };
        let keys: Vec<&str> = set.options.iter().map(|o| o.key).collect();
        let mut out = Vec::new();
        for (key, value) in table {
            let name = key.get_ref().as_ref();
            let Some(spec) = set.options.iter().find(|o| o.key == name) else {
                if keys.is_empty() {
                    self.push(
                        key.span(),
                        format!("`{}` takes no options", set.name),
                        "unknown option",
                        None,
                    );
                } else {
                    self.unknown_key(key, name, &keys);
                }
                continue;
            };
            let Some(v) = self.string(value, name) else {
                continue;
            };
            if spec.values.contains(&v) {
                out.push((name.to_owned(), v.to_owned()));
            } else {
                self.push(
                    value.span(),
                    format!("`{v}` is not a {} {name}", set.name),
                    "unknown value",
                    Some(format!("write one of {}", spec.values.join(", "))),
                );
            }
        }
        out
    }
}

/// The closest known word, if it is close enough to be a plausible typo.
fn did_you_mean<'a>(word: &str, known: impl Iterator<Item = &'a str>) -> Option<&'a str> {
    known
        .map(|k| {
            (
                strsim::jaro_winkler(&word.to_lowercase(), &k.to_lowercase()),
                k,
            )
        })
        .filter(|(score, _)| *score > 0.8)
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, k)| k)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse_ok(text: &str) -> Config {
        parse(text, "fbs.toml", Path::new("/project")).expect("valid")
    }

    fn messages(text: &str) -> Vec<String> {
        parse(text, "fbs.toml", Path::new("/p"))
            .expect_err("invalid")
            .iter()
            .map(|e| e.message.clone())
            .collect()
    }

    #[test]
    fn a_full_configuration_reads_into_a_layer() {
        let c = parse_ok(
            r#"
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
    fn an_empty_file_changes_nothing() {
        assert_eq!(parse_ok(""), Config::default());
    }

    #[test]
    fn every_mistake_is_reported_at_its_place() {
        let text = "[report]\nformat = [\"json\"]\n[rules]\nselect = [\"setar\"]\n[rules.setra]\nclass = \"V\"\n[lint]\n";
        let errors = parse(text, "fbs.toml", Path::new("/p")).unwrap_err();
        let found: Vec<(&str, usize)> = errors
            .iter()
            .map(|e| (e.message.as_str(), e.span.offset()))
            .collect();
        assert_eq!(
            found,
            [
                ("unknown key `format`", text.find("format").unwrap()),
                (
                    "unknown rule selector `setar`",
                    text.find("\"setar\"").unwrap()
                ),
                ("`V` is not a setra class", text.find("\"V\"").unwrap()),
                ("unknown key `lint`", text.find("lint").unwrap()),
            ]
        );
        assert_eq!(
            errors[0].help.as_deref().unwrap().split('?').next(),
            Some("did you mean `formats`")
        );
        assert!(errors[1].help.as_deref().unwrap().contains("`setra`"));
    }

    #[test]
    fn wrong_types_and_toml_syntax_errors_have_locations() {
        assert_eq!(
            messages("[report]\nformats = \"json\"\n"),
            ["`formats` must be a list of strings"]
        );
        assert_eq!(messages("rules = 3\n"), ["`rules` must be a table"]);
        let syntax = parse("[report\n", "fbs.toml", Path::new("/p")).unwrap_err();
        assert_eq!(syntax.len(), 1);
        assert_eq!(
            messages("[rules.en1990]\nx = \"1\"\n"),
            ["`en1990` takes no options"]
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
