//! The one error of the crate: a message that says where (file, element, line) and what.

use std::fmt;

/// Why a document cannot be read or a model cannot be used, with the file, the element and
/// its line where there is one.
#[derive(Clone, Debug, PartialEq)]
pub struct SspError(pub String);

impl fmt::Display for SspError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for SspError {}
