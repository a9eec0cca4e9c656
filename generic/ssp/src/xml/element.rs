//! An element of a parsed document, read with messages that name where a problem is.

use crate::schema::Tag;
use crate::{Origin, SspError};
use fmi_values::{Type, Value};
use roxmltree::{Document, Node};

/// An element of a parsed file.
#[derive(Clone, Copy)]
pub struct Element<'a, 'input> {
    pub node: Node<'a, 'input>,
    pub file: &'a str,
}

impl<'a, 'input> Element<'a, 'input> {
    pub fn root(document: &'a Document<'input>, file: &'a str) -> Element<'a, 'input> {
        Element {
            node: document.root_element(),
            file,
        }
    }

    /// The element's line in its file (1-based).
    pub fn line(&self) -> u32 {
        self.node
            .document()
            .text_pos_at(self.node.range().start)
            .row
    }

    /// Where the element is, for the item read from it.
    pub fn origin(&self) -> Origin {
        Origin::new(self.file, self.line(), self.name())
    }

    /// An error about this element: `file line N: <name> message`.
    pub fn error(&self, message: impl std::fmt::Display) -> SspError {
        self.origin().error(message)
    }

    pub fn name(&self) -> &'a str {
        self.node.tag_name().name()
    }

    pub fn namespace(&self) -> Option<&'a str> {
        self.node.tag_name().namespace()
    }

    /// Whether the element is `tag` (its namespace and local name).
    pub fn is(&self, tag: Tag) -> bool {
        self.name() == tag.name && self.namespace() == Some(tag.namespace.uri)
    }

    pub fn attribute(&self, name: &str) -> Option<&'a str> {
        self.node.attribute(name)
    }

    /// A required attribute.
    pub fn required(&self, name: &str) -> Result<&'a str, SspError> {
        self.attribute(name)
            .ok_or_else(|| self.error(format!("has no attribute '{name}'")))
    }

    /// An optional attribute read as a value of type `ty` by the project's one parser of
    /// values ([`Value::parse`]: a finite Real, a 32-bit Integer, an `xs:boolean`).
    pub fn value(&self, name: &str, ty: Type) -> Result<Option<Value>, SspError> {
        self.attribute(name)
            .map(|text| {
                Value::parse(text, ty)
                    .map_err(|e| self.error(format!("{name}=\"{text}\" {}", e.reason())))
            })
            .transpose()
    }

    // The three typed readers below unwrap what `value` read: `Value::parse` gives a value
    // of the type asked for, so `as_*` never turns a present attribute into None.

    /// An optional attribute read as a finite number.
    pub fn real(&self, name: &str) -> Result<Option<f64>, SspError> {
        Ok(self.value(name, Type::Real)?.and_then(Value::as_real))
    }

    /// An optional attribute read as a 32-bit integer.
    pub fn integer(&self, name: &str) -> Result<Option<i32>, SspError> {
        Ok(self.value(name, Type::Integer)?.and_then(Value::as_integer))
    }

    /// An optional attribute read as an XML Schema boolean.
    pub fn boolean(&self, name: &str) -> Result<Option<bool>, SspError> {
        Ok(self.value(name, Type::Boolean)?.and_then(Value::as_boolean))
    }

    /// The child elements, in document order.
    pub fn children(&self) -> impl Iterator<Item = Element<'a, 'input>> + use<'a, 'input> {
        let file = self.file;
        self.node
            .children()
            .filter(|n| n.is_element())
            .map(move |node| Element { node, file })
    }

    /// The child elements, each of which must be one of `allowed`; anything else is
    /// refused as unsupported, naming it and its line.
    pub fn children_among(&self, allowed: &[Tag]) -> Result<Vec<Element<'a, 'input>>, SspError> {
        self.children()
            .map(|child| {
                if allowed.iter().any(|tag| child.is(*tag)) {
                    Ok(child)
                } else {
                    Err(child.unsupported())
                }
            })
            .collect()
    }

    /// The first element named `name` (any namespace) inside this one, at any depth.
    pub fn descendant(&self, name: &str) -> Option<Element<'a, 'input>> {
        self.node
            .descendants()
            .find(|n| n.is_element() && n.tag_name().name() == name)
            .map(|node| Element {
                node,
                file: self.file,
            })
    }

    /// The refusal of an element the reader does not support.
    pub fn unsupported(&self) -> SspError {
        SspError(format!(
            "{} line {}: unsupported element <{}>{} inside <{}>",
            self.file,
            self.line(),
            self.name(),
            self.namespace()
                .map(|ns| format!(" (namespace {ns})"))
                .unwrap_or_default(),
            self.node
                .parent_element()
                .map_or("", |p| p.tag_name().name())
        ))
    }

    /// Checks that this is the root `tag` of a document of SSP 1.x (its `version`).
    pub fn check_root(&self, tag: Tag) -> Result<(), SspError> {
        if !self.is(tag) {
            return Err(self.error(format!(
                "is not the root an SSP file of this kind needs: expected <{}> in namespace {}, found namespace {}",
                tag.name,
                tag.namespace.uri,
                self.namespace().unwrap_or("(none)")
            )));
        }
        let version = self.required(crate::schema::attr::VERSION)?;
        let minor = version.strip_prefix("1.").unwrap_or("");
        let digits = minor.split('-').next().unwrap_or("");
        if digits.is_empty() || !digits.bytes().all(|b| b.is_ascii_digit()) {
            return Err(self.error(format!(
                "version=\"{version}\" is not supported (SSP 1.x expected)"
            )));
        }
        Ok(())
    }
}
