//! The pipeline's import direction, checked on the source text: each top-level module of
//! `src/` may use only the modules listed before it in [`LAYERS`], and only those it names
//! there. So the syntax tree never sees the model, the planner never sees the solver, the
//! assessment and the report see only the solver's typed results (`solve::results`), and
//! nothing outside `src/cli` knows the command-line parser (clap).
//!
//! How it reads the code: every `.rs` file under `src/` (its `#[cfg(test)]` code included)
//! has its comments, strings and character literals blanked out; then every path that starts
//! with `crate::`, `super::` or `self::` — in `use` items, with their `{…}` groups expanded,
//! and anywhere else in the code — is resolved against the file's own module to an absolute
//! module path, whose first segment names the module used. A new top-level module must be
//! given its place in [`LAYERS`] before the test passes.

use std::path::{Path, PathBuf};

/// The top-level modules in pipeline order, each with the modules it may use; a module may
/// name only modules listed before it, so the table has no cycle. `solve::results` stands
/// for that one submodule of `solve`: the typed results, and nothing else of the solver.
const LAYERS: &[(&str, &[&str])] = &[
    ("source", &[]),
    ("vocab", &[]),
    ("diag", &["source"]),
    ("catalogue", &["diag"]),
    ("syntax", &["source", "diag", "vocab"]),
    ("model", &["source", "diag", "vocab", "catalogue", "syntax"]),
    ("load", &["source", "diag", "syntax", "model"]),
    ("plan", &["vocab", "model"]),
    ("solve", &["vocab", "model", "plan"]),
    (
        "budget",
        &["source", "diag", "syntax", "model", "load", "plan", "solve"],
    ),
    ("assess", &["vocab", "catalogue", "model", "solve::results"]),
    (
        "report",
        &["vocab", "catalogue", "model", "solve::results", "assess"],
    ),
    (
        "summary",
        &["source", "diag", "catalogue", "model", "load", "report"],
    ),
    ("config", &["source", "diag", "catalogue", "load", "report"]),
    (
        "lsp",
        &[
            "source",
            "diag",
            "vocab",
            "catalogue",
            "syntax",
            "model",
            "load",
            "budget",
            "config",
        ],
    ),
    (
        "pipeline",
        &[
            "source",
            "diag",
            "catalogue",
            "model",
            "load",
            "plan",
            "solve",
            "assess",
            "report",
        ],
    ),
    ("shard", &["vocab", "catalogue", "model", "plan", "solve"]),
    (
        "export",
        &["source", "diag", "syntax", "model", "load", "plan", "solve"],
    ),
    (
        "cli",
        &[
            "source",
            "vocab",
            "diag",
            "catalogue",
            "syntax",
            "model",
            "load",
            "plan",
            "solve",
            "assess",
            "report",
            "summary",
            "config",
            "lsp",
            "pipeline",
            "budget",
            "shard",
            "export",
        ],
    ),
];

/// Names the crate root re-exports from a module (`crate::load(…)` is `load::load`).
const ROOT_REEXPORTS: &[(&str, &str)] = &[
    ("Failure", "load"),
    ("Loaded", "load"),
    ("check", "load"),
    ("load", "load"),
    ("read", "load"),
];

/// One use of a module of the crate: where, and the absolute path used.
#[derive(Debug)]
struct Use {
    file: PathBuf,
    line: usize,
    path: Vec<String>,
}

#[test]
fn the_layer_table_lists_only_earlier_modules() {
    for (i, (name, allowed)) in LAYERS.iter().enumerate() {
        for a in *allowed {
            let module = a.split("::").next().unwrap();
            assert!(
                LAYERS[..i].iter().any(|(n, _)| *n == module),
                "`{name}` may use `{a}`, which is not listed before it"
            );
        }
    }
}

#[test]
fn every_module_uses_only_the_modules_before_it() {
    let mut violations = Vec::new();
    for (file, module) in modules() {
        let Some((own, allowed)) = LAYERS.iter().find(|(n, _)| *n == module[0]) else {
            violations.push(format!(
                "{}: module `{}` has no place in LAYERS (tests/architecture.rs)",
                file.display(),
                module[0]
            ));
            continue;
        };
        for u in uses(&file, &module) {
            let Some(target) = u.path.first() else {
                continue;
            };
            if target == own || !is_module(target) {
                continue;
            }
            let ok = allowed.iter().any(|a| {
                let a: Vec<&str> = a.split("::").collect();
                a.iter().zip(&u.path).all(|(x, y)| x == y) && u.path.len() >= a.len()
            });
            if !ok {
                violations.push(format!(
                    "{}:{}: `{}` uses `crate::{}`",
                    u.file.display(),
                    u.line,
                    own,
                    u.path.join("::")
                ));
            }
        }
    }
    assert!(
        violations.is_empty(),
        "imports against the pipeline:\n{}",
        violations.join("\n")
    );
}

#[test]
fn the_checks_see_real_imports() {
    // The scanner itself: grouped, nested, relative and inline paths, and none in comments
    // or strings.
    let text = r#"
        use crate::{model::{self, Deck}, solve::results::*};
        use super::ast::Name; // crate::report in a comment
        /// crate::cli in a doc comment
        fn f() { let _ = "crate::config"; let c = '"'; crate::plan::plan(x); self::g(); }
        mod tests { use super::*; use super::super::lex; }
    "#;
    let found: Vec<String> = paths(&strip(text), &["syntax".into(), "parser".into()])
        .into_iter()
        .map(|(_, p)| p.join("::"))
        .collect();
    assert_eq!(
        found,
        [
            "model",
            "model::Deck",
            "solve::results::*",
            "syntax::ast::Name",
            "plan::plan",
            "syntax::parser::g",
            "syntax::parser::*",
            "syntax::lex"
        ]
    );
}

#[test]
fn nothing_outside_the_command_line_uses_clap() {
    let mut found = Vec::new();
    for (file, module) in modules() {
        if module[0] == "cli" {
            continue;
        }
        let text = strip(&std::fs::read_to_string(&file).unwrap());
        for (i, line) in text.lines().enumerate() {
            if words(line).any(|w| w == "clap") {
                found.push(format!("{}:{}", file.display(), i + 1));
            }
        }
    }
    assert!(found.is_empty(), "clap outside src/cli: {found:?}");
}

/// Every module file under `src/` (not the crate root or the binary) and its module path.
fn modules() -> Vec<(PathBuf, Vec<String>)> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut out = Vec::new();
    let mut stack = vec![src.clone()];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
                continue;
            }
            if path.extension().is_none_or(|e| e != "rs") {
                continue;
            }
            let relative = path.strip_prefix(&src).unwrap();
            let mut module: Vec<String> = relative
                .with_extension("")
                .components()
                .map(|c| c.as_os_str().to_string_lossy().into_owned())
                .collect();
            if module.last().is_some_and(|m| m == "mod") {
                module.pop();
            }
            if module == ["lib"] || module == ["main"] {
                continue;
            }
            out.push((relative.to_path_buf(), module));
        }
    }
    out.sort();
    out.into_iter()
        .map(|(relative, module)| (src.join(relative), module))
        .collect()
}

/// Whether a path's first segment is one of the crate's top-level modules.
fn is_module(name: &str) -> bool {
    LAYERS.iter().any(|(n, _)| *n == name)
}

/// Every use of the crate's modules in a file.
fn uses(file: &Path, module: &[String]) -> Vec<Use> {
    let text = strip(&std::fs::read_to_string(file).unwrap());
    paths(&text, module)
        .into_iter()
        .map(|(line, path)| Use {
            file: file.to_path_buf(),
            line,
            path,
        })
        .collect()
}

/// The text with comments, strings and character literals replaced by spaces (line breaks
/// kept, so line numbers stay right).
fn strip(text: &str) -> String {
    let c: Vec<char> = text.chars().collect();
    let mut out = String::with_capacity(text.len());
    let blank = |out: &mut String, ch: char| out.push(if ch == '\n' { '\n' } else { ' ' });
    let mut i = 0;
    while i < c.len() {
        let next = c.get(i + 1).copied();
        if c[i] == '/' && next == Some('/') {
            while i < c.len() && c[i] != '\n' {
                blank(&mut out, c[i]);
                i += 1;
            }
        } else if c[i] == '/' && next == Some('*') {
            let mut depth = 0;
            while i < c.len() {
                if c[i] == '/' && c.get(i + 1) == Some(&'*') {
                    depth += 1;
                    out.push_str("  ");
                    i += 2;
                } else if c[i] == '*' && c.get(i + 1) == Some(&'/') {
                    depth -= 1;
                    out.push_str("  ");
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    blank(&mut out, c[i]);
                    i += 1;
                }
            }
        } else if c[i] == 'r' && matches!(next, Some('"' | '#')) && !ident_before(&c, i) {
            // A raw string r"…" or r#"…"#.
            let mut j = i + 1;
            let mut hashes = 0;
            while c.get(j) == Some(&'#') {
                hashes += 1;
                j += 1;
            }
            if c.get(j) != Some(&'"') {
                out.push(c[i]);
                i += 1;
                continue;
            }
            j += 1;
            loop {
                if j >= c.len() {
                    break;
                }
                if c[j] == '"' && (0..hashes).all(|k| c.get(j + 1 + k) == Some(&'#')) {
                    j += 1 + hashes;
                    break;
                }
                j += 1;
            }
            for &ch in &c[i..j.min(c.len())] {
                blank(&mut out, ch);
            }
            i = j;
        } else if c[i] == '"' {
            blank(&mut out, c[i]);
            i += 1;
            while i < c.len() && c[i] != '"' {
                if c[i] == '\\' {
                    blank(&mut out, c[i]);
                    i += 1;
                }
                if i < c.len() {
                    blank(&mut out, c[i]);
                    i += 1;
                }
            }
            if i < c.len() {
                blank(&mut out, c[i]);
                i += 1;
            }
        } else if c[i] == '\'' {
            // A character literal ('a', '\n', '\u{1F600}'), or a lifetime ('a) left as it is.
            let literal_end = if next == Some('\\') {
                (i + 2..c.len()).find(|&j| c[j] == '\'')
            } else if c.get(i + 2) == Some(&'\'') {
                Some(i + 2)
            } else {
                None
            };
            match literal_end {
                Some(end) => {
                    for &ch in &c[i..=end] {
                        blank(&mut out, ch);
                    }
                    i = end + 1;
                }
                None => {
                    out.push(c[i]);
                    i += 1;
                }
            }
        } else {
            out.push(c[i]);
            i += 1;
        }
    }
    out
}

fn ident_before(c: &[char], i: usize) -> bool {
    i > 0 && (c[i - 1].is_alphanumeric() || c[i - 1] == '_')
}

/// Identifiers and `::`, `{`, `}`, `,`, `*` tokens with their line, in order.
fn tokens(text: &str) -> Vec<(usize, String)> {
    let mut out = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let c: Vec<char> = line.chars().collect();
        let mut i = 0;
        while i < c.len() {
            if c[i].is_alphanumeric() || c[i] == '_' {
                let start = i;
                while i < c.len() && (c[i].is_alphanumeric() || c[i] == '_') {
                    i += 1;
                }
                out.push((n + 1, c[start..i].iter().collect()));
            } else if c[i] == ':' && c.get(i + 1) == Some(&':') {
                out.push((n + 1, "::".into()));
                i += 2;
            } else {
                if matches!(c[i], '{' | '}' | ',' | '*' | ';') {
                    out.push((n + 1, c[i].to_string()));
                }
                i += 1;
            }
        }
    }
    out
}

fn words(line: &str) -> impl Iterator<Item = &str> {
    line.split(|c: char| !(c.is_alphanumeric() || c == '_'))
        .filter(|w| !w.is_empty())
}

/// Every path into the crate in `text` (stripped), resolved to an absolute module path, with
/// its line. `module` is the file's own module path; inline modules (`mod tests { … }`) are
/// followed, so that `super::` in them means what it means to rustc.
fn paths(text: &str, module: &[String]) -> Vec<(usize, Vec<String>)> {
    let t = tokens(text);
    let mut out = Vec::new();
    // Inline modules open around the current token, with the brace depth each opened at.
    let mut inline: Vec<(String, usize)> = Vec::new();
    let mut depth = 0;
    let mut i = 0;
    while i < t.len() {
        let word = t[i].1.as_str();
        match word {
            "{" => depth += 1,
            "}" => {
                depth -= 1;
                if inline.last().is_some_and(|(_, d)| *d > depth) {
                    inline.pop();
                }
            }
            "mod" if t.get(i + 2).is_some_and(|x| x.1 == "{") => {
                inline.push((t[i + 1].1.clone(), depth + 1));
            }
            _ => {}
        }
        let here: Vec<String> = module
            .iter()
            .cloned()
            .chain(inline.iter().map(|(name, _)| name.clone()))
            .collect();
        let starts = matches!(word, "crate" | "super" | "self")
            && t.get(i + 1).is_some_and(|x| x.1 == "::")
            && !(i > 0 && t[i - 1].1 == "::");
        if !starts {
            i += 1;
            continue;
        }
        // The prefix the path is relative to.
        let mut base: Vec<String> = match word {
            "crate" => Vec::new(),
            _ => here,
        };
        let mut j = i;
        if word == "super" {
            // `super::super::x`: one level up per `super`.
            while t.get(j).is_some_and(|x| x.1 == "super")
                && t.get(j + 1).is_some_and(|x| x.1 == "::")
            {
                base.pop();
                j += 2;
            }
        } else {
            j += 2;
        }
        let line = t[i].0;
        let mut found = Vec::new();
        let end = tree(&t, j, base, &mut found);
        for p in found {
            out.push((line, root_alias(p)));
        }
        i = end.max(i + 1);
    }
    out
}

/// Reads a path or a `{…}` group of paths from token `i`, each prefixed with `prefix`, into
/// `out`; returns the index after it.
fn tree(
    t: &[(usize, String)],
    mut i: usize,
    mut prefix: Vec<String>,
    out: &mut Vec<Vec<String>>,
) -> usize {
    loop {
        match t.get(i).map(|x| x.1.as_str()) {
            Some("{") => {
                i += 1;
                loop {
                    match t.get(i).map(|x| x.1.as_str()) {
                        Some("}") => return i + 1,
                        Some(",") => i += 1,
                        None => return i,
                        _ => i = tree(t, i, prefix.clone(), out),
                    }
                }
            }
            Some("*") => {
                prefix.push("*".into());
                out.push(prefix);
                return i + 1;
            }
            Some("self") if t.get(i + 1).is_none_or(|x| x.1 != "::") => {
                // `use crate::model::{self, …}` names the module itself.
                out.push(prefix);
                return i + 1;
            }
            Some(w) if w.chars().all(|c| c.is_alphanumeric() || c == '_') => {
                prefix.push(w.to_owned());
                if t.get(i + 1).is_some_and(|x| x.1 == "::") {
                    i += 2;
                } else {
                    out.push(prefix);
                    return i + 1;
                }
            }
            _ => {
                if !prefix.is_empty() {
                    out.push(prefix);
                }
                return i;
            }
        }
    }
}

/// `crate::load(…)`, `crate::Failure`: the root's re-exports, named by their module.
fn root_alias(mut path: Vec<String>) -> Vec<String> {
    let first = path.first().cloned().unwrap_or_default();
    if let Some((_, module)) = ROOT_REEXPORTS.iter().find(|(name, _)| *name == first)
        && first != *module
    {
        path.insert(0, (*module).to_owned());
    }
    path
}
