//! The lexical layer beside the grammar: comments (which the grammar skips but `fbs fmt`
//! keeps), unterminated strings, string escapes and the token shown in a syntax error.

use crate::diag::{Code, Diagnostic, Problem};
use crate::source::{SourceId, Span};
use crate::syntax::ast::{Name, Number, Row};

/// A `# …` comment: its span runs from `#` to the end of the line (newline excluded).
#[derive(Debug, Clone, PartialEq)]
pub struct Comment {
    pub span: Span,
}

/// Scans strings and comments the way the grammar does: `#` outside a string starts a
/// comment, a string ends at an unescaped `"` and may not cross a line.
struct Scan<'a> {
    text: &'a str,
    comments: Vec<Comment>,
    unterminated: Option<usize>,
}

fn scan(text: &str) -> Scan<'_> {
    let mut s = Scan {
        text,
        comments: Vec::new(),
        unterminated: None,
    };
    let bytes = text.as_bytes();
    let mut i = 0;
    while i < bytes.len() {
        match bytes[i] {
            b'#' => {
                let end = text[i..].find('\n').map_or(text.len(), |n| i + n);
                s.comments.push(Comment {
                    span: Span::new(i, end),
                });
                i = end;
            }
            b'"' => {
                let open = i;
                i += 1;
                loop {
                    match bytes.get(i) {
                        None | Some(b'\n') => {
                            s.unterminated.get_or_insert(open);
                            break;
                        }
                        Some(b'\\') if matches!(bytes.get(i + 1), Some(b'"' | b'\\')) => i += 2,
                        Some(b'"') => {
                            i += 1;
                            break;
                        }
                        Some(_) => i += 1,
                    }
                }
            }
            _ => i += 1,
        }
    }
    s
}

/// Every comment of a text, in order.
pub fn comments(text: &str) -> Vec<Comment> {
    scan(text).comments
}

/// The byte offset of the first string that is not closed on its line.
pub fn unterminated_string(text: &str) -> Option<usize> {
    let s = scan(text);
    debug_assert!(s.text.len() == text.len());
    s.unterminated
}

/// E101 for the string opened at byte `open`.
pub fn unterminated(open: usize) -> Diagnostic {
    Problem::new(
        Code::UnterminatedString,
        "unterminated string",
        "this string is not closed on its line",
        "close the string with `\"` before the end of the line (write `\\\"` for a quote inside it)",
    )
    .at(SourceId::SCENARIO, Span::new(open, open + 1))
}

/// Reads the rows of an inline table: each a name (identifier or string) and bare numbers,
/// with the token rules of `grammar/fbs.pest`. `text` is the table body and `offset` its
/// position in the scenario.
pub fn rows(text: &str, offset: usize) -> Result<Vec<Row>, Diagnostic> {
    let b = text.as_bytes();
    let mut rows: Vec<Row> = Vec::new();
    let mut i = 0;
    let ident_start = |c: u8| c.is_ascii_alphabetic() || c == b'_';
    let ident_char = |c: u8| c.is_ascii_alphanumeric() || c == b'_';
    while i < b.len() {
        let c = b[i];
        let start = i;
        match c {
            b' ' | b'\t' | b'\r' | b'\n' => i += 1,
            b'#' => i = text[i..].find('\n').map_or(b.len(), |n| i + n),
            _ if text[i..].starts_with('\u{FEFF}') => i += 3,
            b'"' => {
                i += 1;
                loop {
                    match b.get(i) {
                        None | Some(b'\n') => return Err(unterminated(offset + start)),
                        Some(b'\\') if matches!(b.get(i + 1), Some(b'"' | b'\\')) => i += 2,
                        Some(b'"') => break,
                        Some(_) => i += 1,
                    }
                }
                i += 1;
                rows.push(row(Name {
                    text: unescape(&text[start + 1..i - 1]),
                    quoted: true,
                    span: Span::new(offset + start, offset + i),
                }));
            }
            _ if ident_start(c) => {
                while i < b.len() && ident_char(b[i]) {
                    i += 1;
                }
                rows.push(row(Name {
                    text: text[start..i].to_owned(),
                    quoted: false,
                    span: Span::new(offset + start, offset + i),
                }));
            }
            _ => {
                let end = number_end(b, i);
                let Some(row) = rows.last_mut().filter(|_| end > i) else {
                    return Err(unexpected_in_row(text, offset, i, rows.is_empty()));
                };
                let span = Span::new(offset + i, offset + end);
                row.cells.push(Number {
                    value: text[i..end].parse().unwrap_or(f64::NAN),
                    span,
                });
                row.span = row.span.to(span);
                i = end;
            }
        }
    }
    Ok(rows)
}

fn row(name: Name) -> Row {
    Row {
        span: name.span,
        name,
        cells: Vec::new(),
    }
}

/// The end of the number starting at `i` (`i` itself if there is none): the grammar's
/// `[+-]? digits (. digits)? ([eE] [+-]? digits)?`.
fn number_end(b: &[u8], mut i: usize) -> usize {
    let start = i;
    let digits = |i: &mut usize| {
        let s = *i;
        while *i < b.len() && b[*i].is_ascii_digit() {
            *i += 1;
        }
        *i > s
    };
    if matches!(b.get(i), Some(b'+' | b'-')) {
        i += 1;
    }
    if !digits(&mut i) {
        return start;
    }
    let mut j = i;
    if b.get(j) == Some(&b'.') {
        j += 1;
        if digits(&mut j) {
            i = j;
        }
    }
    let mut j = i;
    if matches!(b.get(j), Some(b'e' | b'E')) {
        j += 1;
        if matches!(b.get(j), Some(b'+' | b'-')) {
            j += 1;
        }
        if digits(&mut j) {
            i = j;
        }
    }
    i
}

fn unexpected_in_row(text: &str, offset: usize, at: usize, first: bool) -> Diagnostic {
    let token = token_at(text, at).unwrap_or("");
    let number = number_end(text.as_bytes(), at) > at;
    let (label, help) = if first && number {
        (
            "expected a section name or `}`",
            "each table row starts with the section's name, then one bare number per column",
        )
    } else {
        (
            "expected a number, a section name or `}`",
            "table cells are bare numbers (the unit of each column goes in the header); each row starts with the section's name",
        )
    };
    Problem::new(Code::Syntax, format!("unexpected `{token}`"), label, help).at(
        SourceId::SCENARIO,
        Span::new(offset + at, offset + at + token.len()),
    )
}

/// The string's content with `\"` and `\\` resolved.
pub fn unescape(inner: &str) -> String {
    let mut out = String::with_capacity(inner.len());
    let mut chars = inner.chars();
    while let Some(c) = chars.next() {
        if c == '\\' {
            if let Some(n) = chars.next() {
                out.push(n);
            }
        } else {
            out.push(c);
        }
    }
    out
}

/// The token starting at `at`, for "unexpected `…`": a word, a number, or one character.
/// `None` at the end of the text.
pub fn token_at(text: &str, at: usize) -> Option<&str> {
    let at = crate::source::floor_char_boundary(text, at);
    let rest = &text[at..];
    let first = rest.chars().next()?;
    let word = |c: char| c.is_alphanumeric() || matches!(c, '_' | '.' | '^' | '/' | '²' | '·');
    let len = if word(first) || matches!(first, '+' | '-') {
        rest.char_indices()
            .skip(1)
            .find(|(_, c)| !word(*c))
            .map_or(rest.len(), |(i, _)| i)
    } else {
        first.len_utf8()
    };
    Some(&rest[..crate::source::floor_char_boundary(rest, len.min(40))])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn comments_skip_strings_and_strings_stop_at_newlines() {
        let text = "a \"x # y\" # real\n\"open\n";
        let c = comments(text);
        assert_eq!(c.len(), 1);
        assert_eq!(&text[c[0].span.range()], "# real");
        assert_eq!(unterminated_string(text), Some(17));
        assert_eq!(unterminated_string("\"a\\\"b\""), None);
    }

    #[test]
    fn rows_are_names_followed_by_numbers() {
        let rows = rows(" S0 1 -2.5e3 # c\n \"S 1\" +3.25 4\n", 10).unwrap();
        assert_eq!(rows.len(), 2);
        assert_eq!(
            rows[0].cells.iter().map(|c| c.value).collect::<Vec<_>>(),
            vec![1.0, -2500.0]
        );
        assert_eq!(rows[0].span, Span::new(11, 22));
        assert_eq!(
            (rows[1].name.text.as_str(), rows[1].name.quoted),
            ("S 1", true)
        );
        assert_eq!(rows[1].cells[0].value, 3.25);
        for bad in ["1 S0", "S0 1.", "S0 =", "S0 \"x", "S0 +"] {
            assert!(super::rows(bad, 0).is_err(), "{bad}");
        }
        assert_eq!(
            super::rows("S0 \"x", 0).unwrap_err().code,
            Code::UnterminatedString
        );
    }

    #[test]
    fn tokens_are_words_numbers_or_single_characters() {
        assert_eq!(token_at("3.38 m", 0), Some("3.38"));
        assert_eq!(token_at("x { }", 2), Some("{"));
        assert_eq!(token_at("m/s^2)", 0), Some("m/s^2"));
        assert_eq!(token_at("é", 1), Some("é"));
        assert_eq!(token_at("ab", 2), None);
        assert_eq!(unescape(r#"a\"b\\c"#), "a\"b\\c");
    }
}
