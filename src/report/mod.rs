//! Reports: one serialisable [`Report`] rendered as text, JSON or Markdown.

mod format;

pub use format::Format;
