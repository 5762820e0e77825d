//! The report formats and their file extensions.

/// A report format (`--format`, `formats` in `fbs.toml`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, clap::ValueEnum)]
pub enum Format {
    /// Aligned tables for a person at a terminal.
    Text,
    /// The machine-readable contract (`"schema": 1`), documented in the README.
    Json,
    /// A summary table for a CI job summary or a pull-request comment.
    Markdown,
}

impl Format {
    pub const ALL: [Format; 3] = [Format::Text, Format::Json, Format::Markdown];

    /// The keyword used on the command line and in `fbs.toml`.
    pub fn keyword(self) -> &'static str {
        match self {
            Format::Text => "text",
            Format::Json => "json",
            Format::Markdown => "markdown",
        }
    }

    /// The extension of the file `--out DIR` writes.
    pub fn extension(self) -> &'static str {
        match self {
            Format::Text => "txt",
            Format::Json => "json",
            Format::Markdown => "md",
        }
    }

    pub fn from_keyword(word: &str) -> Option<Format> {
        Format::ALL.into_iter().find(|f| f.keyword() == word)
    }
}
