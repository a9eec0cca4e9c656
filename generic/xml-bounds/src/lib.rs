//! The bounds an XML document from someone else is held to before it is parsed into a
//! tree. A DOM parser keeps every node, attribute and expanded entity in memory: a DTD
//! whose entities expand to gigabytes, or 64 MiB of empty elements, would take the
//! memory of the machine before the parser says a word. One streaming pass over the text
//! (quick-xml's reader, nothing allocated per event) refuses, with the line:
//!
//! - a DTD (`<!DOCTYPE …>`), so that no entity is declared and none is expanded;
//! - an entity reference other than XML's five (`&lt;` …) and character references;
//! - more bytes, elements, attributes (in all, or on one element) or nesting depth than
//!   [`Bounds`] allows.
//!
//! What passes is then parsed by whichever parser the caller uses (roxmltree for SSP
//! documents, fmi-rs's for a modelDescription.xml), which then holds at most the bounded
//! tree.
#![forbid(unsafe_code)]

use quick_xml::Reader;
use quick_xml::events::Event;
use std::fmt;

/// The limits a document is checked against.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Bounds {
    pub bytes: u64,
    pub elements: u64,
    pub attributes: u64,
    /// On one element: a DOM parser checks for duplicate attributes pairwise.
    pub attributes_per_element: u64,
    pub depth: u64,
}

/// The bounds of every document a master reads from a stranger's archive (an SSD, SSV,
/// SSM or modelDescription.xml). A modelDescription of 20 000 variables has about 100 000
/// elements and 300 000 attributes; at these limits a parsed tree stays below 150 MB
/// (measured in `tests::a_document_at_the_bounds_is_parsed_in_bounded_memory`'s note in
/// docs/bad-input.md).
pub const UNTRUSTED: Bounds = Bounds {
    bytes: 64 << 20,
    elements: 500_000,
    attributes: 1_000_000,
    attributes_per_element: 1_000,
    depth: 100,
};

/// What a document holds, as counted.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Counts {
    pub elements: u64,
    pub attributes: u64,
    pub depth: u64,
}

/// Why a document is refused: the rule it breaks and the line where (1-based; 0 for
/// the whole document).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Refusal {
    pub line: u64,
    pub reason: String,
}

impl fmt::Display for Refusal {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.line == 0 {
            f.write_str(&self.reason)
        } else {
            write!(f, "line {}: {}", self.line, self.reason)
        }
    }
}

impl std::error::Error for Refusal {}

/// The five entities XML itself defines.
const XML_ENTITIES: [&str; 5] = ["lt", "gt", "amp", "apos", "quot"];

/// Checks `text` against `bounds`: what it holds, or the first rule it breaks.
pub fn check(text: &str, bounds: &Bounds) -> Result<Counts, Refusal> {
    if text.len() as u64 > bounds.bytes {
        return Err(Refusal {
            line: 0,
            reason: format!(
                "{} bytes, more than the {} an XML document from someone else may have",
                text.len(),
                bounds.bytes
            ),
        });
    }
    let mut reader = Reader::from_str(text);
    let mut counts = Counts::default();
    let mut depth = 0u64;
    loop {
        let at = reader.buffer_position();
        let refuse = |reason: String| Refusal {
            line: line_at(text, at),
            reason,
        };
        let event = reader
            .read_event()
            .map_err(|e| refuse(format!("not well-formed XML: {e}")))?;
        match event {
            Event::Start(ref e) | Event::Empty(ref e) => {
                counts.elements += 1;
                if counts.elements > bounds.elements {
                    return Err(refuse(format!(
                        "more than {} elements (refused before parsing, so that the document's tree stays bounded)",
                        bounds.elements
                    )));
                }
                let n = e.attributes().with_checks(false).count() as u64;
                if n > bounds.attributes_per_element {
                    return Err(refuse(format!(
                        "element <{}> has {n} attributes, more than the {} one element may have",
                        e.name().as_ref(),
                        bounds.attributes_per_element
                    )));
                }
                counts.attributes += n;
                if counts.attributes > bounds.attributes {
                    return Err(refuse(format!(
                        "more than {} attributes (refused before parsing, so that the document's tree stays bounded)",
                        bounds.attributes
                    )));
                }
                // An empty element is as deep as a started one.
                let level = depth + 1;
                counts.depth = counts.depth.max(level);
                if level > bounds.depth {
                    return Err(refuse(format!(
                        "elements nested more than {} deep",
                        bounds.depth
                    )));
                }
                if matches!(event, Event::Start(_)) {
                    depth = level;
                }
            }
            Event::End(_) => depth = depth.saturating_sub(1),
            Event::DocType(_) => {
                return Err(refuse(
                    "has a DTD (<!DOCTYPE …>): refused, so that no entity it declares is expanded"
                        .to_owned(),
                ));
            }
            Event::GeneralRef(ref r) if !r.is_char_ref() && !XML_ENTITIES.contains(&r.as_ref()) => {
                return Err(refuse(format!(
                    "entity reference &{};: only XML's own entities and character references are read (entity expansion is refused)",
                    r.as_ref() as &str
                )));
            }
            Event::Eof => return Ok(counts),
            _ => {}
        }
    }
}

/// The 1-based line of byte `at` of `text`.
fn line_at(text: &str, at: u64) -> u64 {
    let end = (at as usize).min(text.len());
    1 + text.as_bytes()[..end]
        .iter()
        .filter(|&&b| b == b'\n')
        .count() as u64
}

#[cfg(test)]
mod tests;
