//! The three kinds of XML document an SSP holds, each read and written by one type.

use crate::SspError;

/// A document of an SSP: a system structure (`.ssd`), a parameter set (`.ssv`) or a
/// parameter mapping (`.ssm`), read from its text and written back to text.
pub trait Document: Sized {
    /// Reads the document `file` (its name for messages) from `text`: the file, the
    /// element and its line are named in every refusal.
    fn from_xml(file: &str, text: &str) -> Result<Self, SspError>;

    /// The document's text: the XML declaration, the root element with the namespaces it
    /// uses, two spaces of indentation, a final newline.
    fn to_xml(&self) -> String;
}
