//! A case error: the file, the line, the field, and what is wrong and what is allowed.

use std::fmt;

/// A case error: where, which field, what is wrong and what is allowed.
#[derive(Clone, Debug, PartialEq)]
pub struct CaseError {
    pub file: String,
    /// 1-based line in the file, when the field is written there.
    pub line: Option<usize>,
    /// Dotted field path, e.g. `particles.spacing`.
    pub field: String,
    pub message: String,
}

impl fmt::Display for CaseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(l) => write!(f, "{}:{}: ", self.file, l)?,
            None => write!(f, "{}: ", self.file)?,
        }
        // The parser's messages quote the value they refuse, whatever its length.
        let message = crate::numbers::excerpt_quoted(&self.message);
        if self.field.is_empty() {
            write!(f, "{message}")
        } else {
            write!(f, "field `{}`: {message}", crate::numbers::excerpt(&self.field))
        }
    }
}

impl std::error::Error for CaseError {}
