//! Spans and positions in `dataset.toml`.

use std::ops::Range;
use std::path::{Path, PathBuf};

use toml::de::{DeTable, DeValue};
use toml::Spanned;

use super::MeasureError;

/// 1-based (line, column) of a byte offset in `text`; the column counts characters.
pub(crate) fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let mut off = offset.min(text.len());
    while off > 0 && !text.is_char_boundary(off) {
        off -= 1;
    }
    let before = &text[..off];
    let line = before.bytes().filter(|&b| b == b'\n').count() + 1;
    let line_start = before.rfind('\n').map(|i| i + 1).unwrap_or(0);
    let col = before[line_start..].chars().count() + 1;
    (line, col)
}

/// Decode UTF-8, or give the 1-based (line, column) of the first invalid byte.
pub(crate) fn decode_utf8(bytes: &[u8]) -> Result<&str, (usize, usize)> {
    match std::str::from_utf8(bytes) {
        Ok(s) => Ok(s),
        Err(e) => {
            let valid = &bytes[..e.valid_up_to()];
            // The prefix is valid UTF-8 by construction.
            let prefix = std::str::from_utf8(valid).unwrap_or("");
            Err(line_col(prefix, prefix.len()))
        }
    }
}

/// Where a value sits: at the top level or in the n-th `[[run]]` table (0-based).
#[derive(Debug, Clone, Copy)]
pub(crate) enum Ctx {
    /// Top-level key.
    Top,
    /// Key of `[[run]]` number `i` (0-based).
    Run(usize),
}

impl Ctx {
    /// Dotted key path, with 1-based run index: `run[2].file`.
    pub(crate) fn key_path(self, key: &str) -> String {
        match self {
            Ctx::Top => key.to_string(),
            Ctx::Run(i) => format!("run[{}].{key}", i + 1),
        }
    }

    /// Human prefix for messages: "" or "[[run]] #2: ".
    pub(crate) fn prefix(self) -> String {
        match self {
            Ctx::Top => String::new(),
            Ctx::Run(i) => format!("[[run]] #{}: ", i + 1),
        }
    }
}

/// The parsed `dataset.toml` with the spans of its keys and values.
pub(crate) struct TomlDoc<'a> {
    pub(crate) file: PathBuf,
    pub(crate) text: &'a str,
    pub(crate) table: toml::Table,
    spans: Option<Spanned<DeTable<'a>>>,
}

impl<'a> TomlDoc<'a> {
    /// Parse `text` (BOM already removed).
    pub(crate) fn parse(file: &Path, text: &'a str) -> Result<Self, MeasureError> {
        let table: toml::Table = match toml::from_str(text) {
            Ok(t) => t,
            Err(e) => {
                let (line, column) = match e.span() {
                    Some(span) => {
                        let (l, c) = line_col(text, span.start);
                        (Some(l), Some(c))
                    }
                    None => (None, None),
                };
                return Err(MeasureError::Toml {
                    file: file.to_path_buf(),
                    line,
                    column,
                    key: None,
                    message: format!("invalid TOML: {}", e.message().trim()),
                });
            }
        };
        let spans = DeTable::parse(text).ok();
        Ok(TomlDoc { file: file.to_path_buf(), text, table, spans })
    }

    /// An error at a span (or without position).
    pub(crate) fn error(&self, span: Option<Range<usize>>, key: Option<String>, message: String) -> MeasureError {
        let (line, column) = match span {
            Some(s) => {
                let (l, c) = line_col(self.text, s.start);
                (Some(l), Some(c))
            }
            None => (None, None),
        };
        MeasureError::Toml { file: self.file.clone(), line, column, key, message }
    }

    /// 1-based line of a span.
    pub(crate) fn line_of(&self, span: &Option<Range<usize>>) -> Option<usize> {
        span.as_ref().map(|s| line_col(self.text, s.start).0)
    }

    /// The spanned table of a context (top level or one run).
    fn de_table(&self, ctx: Ctx) -> Option<&DeTable<'a>> {
        let top = self.spans.as_ref()?.get_ref();
        match ctx {
            Ctx::Top => Some(top),
            Ctx::Run(i) => match top.get("run")?.get_ref() {
                DeValue::Array(arr) => match arr.get(i)?.get_ref() {
                    DeValue::Table(t) => Some(t),
                    _ => None,
                },
                _ => None,
            },
        }
    }

    /// Span of the value of `key` in a context.
    pub(crate) fn value_span(&self, ctx: Ctx, key: &str) -> Option<Range<usize>> {
        self.de_table(ctx)?.get(key).map(|v| v.span())
    }

    /// Span of the key `key` itself in a context.
    pub(crate) fn key_span(&self, ctx: Ctx, key: &str) -> Option<Range<usize>> {
        self.de_table(ctx)?.iter().find(|(k, _)| k.get_ref().as_ref() == key).map(|(k, _)| k.span())
    }

    /// Span of the n-th `[[run]]` entry (its header for an array of tables).
    pub(crate) fn run_span(&self, i: usize) -> Option<Range<usize>> {
        match self.spans.as_ref()?.get_ref().get("run")?.get_ref() {
            DeValue::Array(arr) => arr.get(i).map(|v| v.span()),
            _ => None,
        }
    }
}

/// Short description of a TOML value for messages: `integer 3`, `string "x"`.
pub(crate) fn describe(v: &toml::Value) -> String {
    let shown = match v {
        toml::Value::Table(_) => return "a table".to_string(),
        toml::Value::Array(_) => return "an array".to_string(),
        other => other.to_string(),
    };
    let shown = truncate(&shown, 60);
    format!("{} {shown}", v.type_str())
}

/// Truncate a string for display in a message.
pub(crate) fn truncate(s: &str, max_chars: usize) -> String {
    if s.chars().count() <= max_chars {
        s.to_string()
    } else {
        let mut t: String = s.chars().take(max_chars).collect();
        t.push('…');
        t
    }
}
