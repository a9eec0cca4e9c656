//! The one place an SSP's XML is parsed, so that what a stranger's archive may hold is
//! bounded here for every document alike.

use super::Element;
use crate::SspError;
use roxmltree::{Document, ParsingOptions};

/// The largest XML document read: a system of a few hundred FMUs and thousands of
/// connections is a few MB; beyond this a document is refused unparsed (an archive reader
/// should stop reading an entry at this size).
pub const MAX_DOCUMENT_BYTES: u64 = 64 << 20;

/// Parses `text`, the document `file`. A DTD, and with it entity expansion, is refused
/// (roxmltree's default options), which is what an archive from someone else needs.
pub fn parse<'input>(file: &str, text: &'input str) -> Result<Document<'input>, SspError> {
    if text.len() as u64 > MAX_DOCUMENT_BYTES {
        return Err(SspError(format!(
            "{file}: {} bytes, more than the {MAX_DOCUMENT_BYTES} an SSP document may have",
            text.len()
        )));
    }
    Document::parse_with_options(text, ParsingOptions::default())
        .map_err(|e| SspError(format!("{file}: not well-formed XML: {e}")))
}

/// Parses `text`, the document `file`, and reads its root element with `read`.
pub(crate) fn read_root<T>(
    file: &str,
    text: &str,
    read: impl FnOnce(&Element) -> Result<T, SspError>,
) -> Result<T, SspError> {
    let document = parse(file, text)?;
    read(&Element::root(&document, file))
}
