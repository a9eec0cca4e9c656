//! XML in and out: the one parser every document of an SSP goes through (`parse`), the
//! element reader that names the file, element and line of every refusal ([`Element`]),
//! and the element tree the writer turns into text ([`Node`]).

mod element;
mod parse;
mod write;

pub use element::Element;
pub use parse::MAX_DOCUMENT_BYTES;
pub(crate) use parse::read_root;
pub(crate) use write::{Node, document};

#[cfg(test)]
mod tests;
