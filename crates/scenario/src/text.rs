//! User text made safe to print: terminal control characters escaped.
//!
//! A scenario's strings (its `name`, a value echoed back in an error message) reach terminals,
//! Markdown and CSV header lines. A control character in them (ESC starting a terminal escape
//! sequence, a newline that would end a CSV comment line, a carriage return that overwrites
//! what was printed) is replaced by its Rust escape (`\u{1b}`, `\n`, `\r`), so what the user
//! sees is what the file holds and nothing can rewrite the terminal.

use std::borrow::Cow;

/// `s` with every control character (Unicode category Cc: C0, DEL and C1) escaped; borrowed
/// when there is none.
pub fn escape_control(s: &str) -> Cow<'_, str> {
    if !s.chars().any(char::is_control) {
        return Cow::Borrowed(s);
    }
    let mut out = String::with_capacity(s.len() + 8);
    for c in s.chars() {
        if c.is_control() {
            out.extend(c.escape_default());
        } else {
            out.push(c);
        }
    }
    Cow::Owned(out)
}

/// [`escape_control`] keeping line breaks and tabs: for multi-line messages whose own layout
/// uses them. Carriage returns and every other control character are escaped.
pub fn escape_control_keep_lines(s: &str) -> Cow<'_, str> {
    if !s.chars().any(|c| c.is_control() && c != '\n' && c != '\t') {
        return Cow::Borrowed(s);
    }
    let mut out = String::with_capacity(s.len() + 8);
    for line in s.split('\n') {
        if !out.is_empty() || s.starts_with('\n') {
            out.push('\n');
        }
        for c in line.chars() {
            if c.is_control() && c != '\t' {
                out.extend(c.escape_default());
            } else {
                out.push(c);
            }
        }
    }
    Cow::Owned(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn control_characters_are_escaped_and_other_text_is_kept() {
        assert!(matches!(
            escape_control("Palapa B2R ±0.047°"),
            Cow::Borrowed(_)
        ));
        assert_eq!(
            escape_control("a\u{1b}[31mred\r\n\u{7f}\u{9b}"),
            "a\\u{1b}[31mred\\r\\n\\u{7f}\\u{9b}"
        );
        assert_eq!(
            escape_control_keep_lines("x\u{1b}]0;t\u{7}\n\ty\r"),
            "x\\u{1b}]0;t\\u{7}\n\ty\\r"
        );
        assert_eq!(escape_control_keep_lines("one\ntwo"), "one\ntwo");
    }
}
