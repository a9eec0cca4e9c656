//! The one place an SSP's XML is parsed, so that what a stranger's archive may hold is
//! bounded here for every document alike: the bounds of `xml-bounds` (no DTD, no entity
//! but XML's own; bytes, elements, attributes and depth) checked before the tree is built.

use super::Element;
use crate::SspError;
use roxmltree::{Document, ParsingOptions};

/// The largest XML document read: a system of a few hundred FMUs and thousands of
/// connections is a few MB; beyond this a document is refused unparsed (an archive reader
/// should stop reading an entry at this size).
pub const MAX_DOCUMENT_BYTES: u64 = xml_bounds::UNTRUSTED.bytes;

/// Parses `text`, the document `file`, once it is within the bounds of a document from
/// someone else ([`xml_bounds::UNTRUSTED`]). A DTD, and with it entity expansion, is
/// refused there and again by roxmltree's default options.
pub fn parse<'input>(file: &str, text: &'input str) -> Result<Document<'input>, SspError> {
    xml_bounds::check(text, &xml_bounds::UNTRUSTED)
        .map_err(|e| SspError(format!("{file}: {e}")))?;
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
