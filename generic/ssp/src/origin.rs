//! Where an item of a model was read: its file, its line and its element, for messages.

use crate::SspError;
use std::fmt;

/// Where an item was read (file, line, element), or nowhere for an item built in code.
///
/// Not part of an item's value: two origins always compare equal, so that a model written
/// and read back equals the model it was written from, and a model read from two files
/// that say the same thing compares equal.
#[derive(Clone, Debug, Default)]
pub struct Origin {
    /// The file, as the reader was told it (an archive entry, a path); empty for an item
    /// built in code.
    pub file: String,
    /// 1-based.
    pub line: u32,
    /// The element's local name.
    pub element: String,
    /// For a parameter renamed by a parameter mapping: where the mapping entry is.
    pub mapped_at: Option<Box<Origin>>,
}

impl Origin {
    /// The origin of `element` at `line` of `file`.
    pub fn new(file: &str, line: u32, element: &str) -> Origin {
        Origin {
            file: file.to_owned(),
            line,
            element: element.to_owned(),
            mapped_at: None,
        }
    }

    /// An error about the item here: `file line N: <element> message`.
    pub fn error(&self, message: impl fmt::Display) -> SspError {
        SspError(format!("{self}: <{}> {message}", self.element))
    }
}

impl PartialEq for Origin {
    fn eq(&self, _: &Origin) -> bool {
        true
    }
}

/// `file line N`, with `(mapped at file line M)` for a mapped parameter.
impl fmt::Display for Origin {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.file.is_empty() {
            f.write_str("(built in code)")?;
        } else {
            write!(f, "{} line {}", self.file, self.line)?;
        }
        match &self.mapped_at {
            Some(mapping) => write!(f, " (mapped at {mapping})"),
            None => Ok(()),
        }
    }
}
