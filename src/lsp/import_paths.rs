//! Completion inside the string of an import, `sections from "data/‸"` or `shape from "‸"`:
//! the folders and CSV files beside the scenario, as `fbs check` would find them (relative to
//! the scenario's folder, never outside it: E160).

use std::path::{Component, Path};

use super::tokens::{Kind, Token};

/// The most entries offered for one folder: enough for any project's data, bounded for a
/// scenario opened in a large folder.
const MAX_ENTRIES: usize = 500;

/// One folder or CSV file that may follow what is typed.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Entry {
    /// The name, with a `/` after a folder.
    pub label: String,
    pub folder: bool,
}

/// What an import string at `offset` may go on with: the byte offset where the name being
/// typed starts (after the last `/`) and the entries of its folder, folders first, each group
/// sorted; `None` when the string is not an import's, the scenario is not on disk, or the
/// typed folder leaves the scenario's.
pub fn complete(
    text: &str,
    tokens: &[Token],
    string: Token,
    offset: usize,
    scenario: &Path,
) -> Option<(usize, Vec<Entry>)> {
    let i = tokens.iter().position(|t| *t == string)?;
    let before = tokens.get(i.checked_sub(1)?)?;
    if before.kind != Kind::Word || before.text(text) != "from" {
        return None;
    }
    let opened = string.span.start as usize + 1;
    let typed = text.get(opened..offset)?;
    let (folder, name_at) = match typed.rfind('/') {
        Some(slash) => (&typed[..slash + 1], opened + slash + 1),
        None => ("", opened),
    };
    let inside = Path::new(folder)
        .components()
        .all(|c| matches!(c, Component::Normal(_) | Component::CurDir));
    if !inside {
        return None;
    }
    let dir = scenario.parent()?.join(folder);
    let mut entries: Vec<Entry> = std::fs::read_dir(dir)
        .ok()?
        .filter_map(Result::ok)
        .filter_map(|e| {
            let name = e.file_name().into_string().ok()?;
            // A name the string cannot hold as written, or a hidden file.
            if name.starts_with('.') || name.contains(['"', '\\']) {
                return None;
            }
            // A link to a folder is a folder (the import reads through it).
            let folder = e.path().is_dir();
            let csv = Path::new(&name)
                .extension()
                .is_some_and(|x| x.eq_ignore_ascii_case("csv"));
            match (folder, csv) {
                (true, _) => Some(Entry {
                    label: format!("{name}/"),
                    folder: true,
                }),
                (false, true) => Some(Entry {
                    label: name,
                    folder: false,
                }),
                (false, false) => None,
            }
        })
        .take(MAX_ENTRIES)
        .collect();
    entries.sort_by(|a, b| b.folder.cmp(&a.folder).then_with(|| a.label.cmp(&b.label)));
    Some((name_at, entries))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lsp::tokens::tokens;

    fn complete_at(text: &str, scenario: &Path) -> Option<(usize, Vec<Entry>)> {
        let offset = text.find('‸').unwrap();
        let text = text.replacen('‸', "", 1);
        let tokens = tokens(&text);
        let string = *tokens.iter().find(|t| t.kind == Kind::Str)?;
        complete(&text, &tokens, string, offset, scenario)
    }

    fn labels(found: Option<(usize, Vec<Entry>)>) -> Vec<String> {
        found.map_or(vec![], |(_, e)| e.into_iter().map(|e| e.label).collect())
    }

    fn project() -> tempfile::TempDir {
        let dir = tempfile::tempdir().unwrap();
        std::fs::create_dir_all(dir.path().join("data/old")).unwrap();
        for f in [
            "data/deck.csv",
            "data/V1.CSV",
            "data/notes.txt",
            "data/.hidden.csv",
            "top.csv",
        ] {
            std::fs::write(dir.path().join(f), "").unwrap();
        }
        dir
    }

    #[test]
    fn offers_the_folders_and_csv_files_beside_the_scenario() {
        let dir = project();
        let scenario = dir.path().join("bridge.fbs");
        let top = complete_at("deck { sections from \"‸\" }", &scenario);
        assert_eq!(labels(top), ["data/", "top.csv"]);
        let text = "deck { sections from \"data/de‸";
        let (name_at, entries) = complete_at(text, &scenario).unwrap();
        assert_eq!(name_at, text.find("de‸").unwrap());
        let labels: Vec<&str> = entries.iter().map(|e| e.label.as_str()).collect();
        assert_eq!(labels, ["old/", "V1.CSV", "deck.csv"]);
    }

    #[test]
    fn offers_nothing_outside_the_folder_or_in_other_strings() {
        let dir = project();
        let scenario = dir.path().join("data/bridge.fbs");
        assert_eq!(
            complete_at("deck { sections from \"../‸\" }", &scenario),
            None
        );
        assert_eq!(
            complete_at("deck { sections from \"/etc/‸\" }", &scenario),
            None
        );
        assert_eq!(complete_at("footbridge \"‸\"", &scenario), None);
        let missing = complete_at("deck { sections from \"nowhere/‸\" }", &scenario);
        assert_eq!(missing, None);
    }
}
