//! Text for people: numbers for messages, and names from files and plugins checked and shown safely.
//!
//! The bottom of the library: it uses nothing of the crate, and every layer above words its messages with it.

/// Formats a number for a message: short and exact enough, never 300 digits (1e300 prints as `1e300`).
pub fn num(v: f64) -> String {
    if v == 0.0 || !v.is_finite() || (1e-4..1e9).contains(&v.abs()) {
        let s = format!("{v:.6}");
        let s = if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.').to_string() } else { s };
        if s == "-0" { "0".into() } else { s }
    } else {
        format!("{v:e}")
    }
}

/// The most characters a text from a file or a plugin (a name, a maker, a source note) may have.
pub const MAX_TEXT_CHARS: usize = 200;

/// What is wrong with a text from a file or a plugin (a name, a maker, a source note): its details as data,
/// its words (what is wrong, and what is expected instead) made once by `Display`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TextProblem {
    /// A control character, which would be printed raw to a terminal.
    Control(char),
    /// A bidirectional control, which reorders the text around it on a terminal.
    Bidi(char),
    /// Longer than `MAX_TEXT_CHARS` (200) characters.
    TooLong {
        /// How many characters it has.
        chars: usize,
    },
}

impl std::fmt::Display for TextProblem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            TextProblem::Control(c) => {
                write!(f, "contains the control character U+{:04X}; names are printable text", *c as u32)
            }
            TextProblem::Bidi(c) => write!(
                f,
                "contains the bidirectional control U+{:04X}, which reorders the text around it on a terminal; names \
                    are printable text",
                *c as u32
            ),
            TextProblem::TooLong { chars } => write!(f, "is {chars} characters long; at most {MAX_TEXT_CHARS}"),
        }
    }
}

/// What is wrong with a text from a file or a plugin (a name, a maker), if anything: control characters, which
/// would be printed raw to a terminal, or a length no screen can show.
pub fn text_problem(s: &str) -> Option<TextProblem> {
    if let Some(c) = s.chars().find(|c| c.is_control()) {
        return Some(TextProblem::Control(c));
    }
    if let Some(c) = s.chars().find(|&c| is_bidi_control(c)) {
        return Some(TextProblem::Bidi(c));
    }
    let chars = s.chars().count();
    if chars > MAX_TEXT_CHARS {
        return Some(TextProblem::TooLong { chars });
    }
    None
}

/// The 1-based line of a byte offset in a text: the one line locator of every file message (the TOML
/// parser's spans, a field's `toml::Spanned` span).
pub fn line_of(text: &str, offset: usize) -> usize {
    text.as_bytes()[..offset.min(text.len())].iter().filter(|&&b| b == b'\n').count() + 1
}

/// Text made safe to print on a terminal or draw: control characters (ESC, newlines inside a name, ...)
/// become `\u{1b}`-style escapes; everything else is kept.
pub fn printable(s: &str) -> std::borrow::Cow<'_, str> {
    let escaped = |c: char| (c.is_control() && c != '\n' && c != '\t') || is_bidi_control(c);
    if !s.chars().any(escaped) {
        return std::borrow::Cow::Borrowed(s);
    }
    std::borrow::Cow::Owned(
        s.chars().map(|c| if escaped(c) { c.escape_unicode().to_string() } else { c.to_string() }).collect(),
    )
}

/// The characters that change the direction of the text around them (Unicode's explicit bidirectional
/// formatting characters and marks): printed raw, `Apollo U+202E gnp.exe` shows as `Apollo exe.png`.
pub fn is_bidi_control(c: char) -> bool {
    matches!(c, '\u{061C}' | '\u{200E}' | '\u{200F}' | '\u{202A}'..='\u{202E}' | '\u{2066}'..='\u{2069}')
}

/// An error as its words in JSON (null when there is none).
pub fn display_or_null<S: serde::Serializer, E: std::fmt::Display>(e: &Option<E>, s: S) -> Result<S::Ok, S::Error> {
    match e {
        Some(e) => s.collect_str(e),
        None => s.serialize_none(),
    }
}
