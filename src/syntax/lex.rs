//! The lexical layer beside the grammar: comments (which the grammar skips but `fbs fmt`
//! keeps), unterminated strings, string escapes and the token shown in a syntax error.

use crate::source::Span;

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
    fn tokens_are_words_numbers_or_single_characters() {
        assert_eq!(token_at("3.38 m", 0), Some("3.38"));
        assert_eq!(token_at("x { }", 2), Some("{"));
        assert_eq!(token_at("m/s^2)", 0), Some("m/s^2"));
        assert_eq!(token_at("é", 1), Some("é"));
        assert_eq!(token_at("ab", 2), None);
        assert_eq!(unescape(r#"a\"b\\c"#), "a\"b\\c");
    }
}
