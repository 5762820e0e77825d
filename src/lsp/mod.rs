//! `fbs lsp`: a language server over standard input and output, on the same front end as
//! `fbs check` (no second parser): [`crate::check`] gives the diagnostics, [`crate::syntax::fmt`]
//! the formatting, the syntax tree and the checked scenario the hovers and the names.
//!
//! It offers diagnostics as the file is typed (code, severity, range, related locations and the
//! hint; errors in imported CSV files and `fbs.toml` in those files and at the import),
//! formatting, hover, completion, go to definition, find references and the document outline.
//!
//! - [`server`]: the loop and the debounce; [`worker`]: the checking thread;
//! - [`documents`], [`lines`]: open documents, their edits and UTF-16 positions;
//! - [`analysis`], [`diagnostics`]: one run of the front end and its diagnostics;
//! - [`tokens`], [`context`], [`vocabulary`]: the words at and before the cursor, and what the
//!   grammar and `grammar/LANGUAGE.md` say about them;
//! - [`hover`], [`completion`] (with [`import_paths`]), [`index`], [`definition`],
//!   [`symbols`]: the answers.

// `lsp_types::Uri` keeps parsing data in a `Cell`, but hashes and compares by its text, which
// never changes: it is a sound map key.
#![allow(clippy::mutable_key_type)]
// The map above is for readers of the code (`cargo doc --document-private-items`).
#![allow(rustdoc::private_intra_doc_links)]

pub mod analysis;
mod completion;
mod context;
mod definition;
mod diagnostics;
pub mod documents;
mod hover;
mod import_paths;
mod index;
mod lines;
pub mod server;
mod symbols;
mod tokens;
mod uri;
mod vocabulary;
mod worker;

pub use analysis::{Analysis, analyse};
pub use documents::Snapshot;
pub use server::serve;
