//! Reading the XML files of an SSP with the line of every element at hand, so that a
//! refusal names the file, the element and its line (roxmltree keeps the positions).

use crate::MasterError;
use fmi_values::{Type, Value};
use roxmltree::{Document, Node, ParsingOptions};

/// The largest XML file of an SSP the master parses: a system of a few hundred FMUs and
/// thousands of connections is a few MB; beyond this the file is refused unread.
pub const MAX_XML_BYTES: u64 = 64 << 20;

/// One parsed XML file of the archive, with its name for messages.
pub struct XmlFile {
    pub file: String,
    text: String,
}

impl XmlFile {
    pub fn new(file: &str, text: String) -> XmlFile {
        XmlFile {
            file: file.to_owned(),
            text,
        }
    }

    /// Parses the text; a DTD (and with it entity expansion) is refused by roxmltree's
    /// default options, which is what an archive from someone else needs.
    pub fn parse(&self) -> Result<Document<'_>, MasterError> {
        Document::parse_with_options(&self.text, ParsingOptions::default())
            .map_err(|e| MasterError(format!("{}: not well-formed XML: {e}", self.file)))
    }
}

/// An element of a parsed file, for reading attributes and children with messages that
/// name where the problem is.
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

    /// `file line N: <name>`: where this element is, for a message.
    pub fn at(&self) -> String {
        format!(
            "{} line {}: <{}>",
            self.file,
            self.line(),
            self.node.tag_name().name()
        )
    }

    /// An error about this element.
    pub fn error(&self, message: impl std::fmt::Display) -> MasterError {
        MasterError(format!("{} {message}", self.at()))
    }

    pub fn name(&self) -> &'a str {
        self.node.tag_name().name()
    }

    pub fn namespace(&self) -> Option<&'a str> {
        self.node.tag_name().namespace()
    }

    /// Whether the element is `name` in namespace `namespace`.
    pub fn is(&self, namespace: &str, name: &str) -> bool {
        self.name() == name && self.namespace() == Some(namespace)
    }

    pub fn attribute(&self, name: &str) -> Option<&'a str> {
        self.node.attribute(name)
    }

    /// A required attribute.
    pub fn required(&self, name: &str) -> Result<&'a str, MasterError> {
        self.attribute(name)
            .ok_or_else(|| self.error(format!("has no attribute '{name}'")))
    }

    /// An optional attribute read as a value of type `ty` by the project's one parser of
    /// values ([`Value::parse`]: a finite Real, a 32-bit Integer, an `xs:boolean`).
    pub fn value(&self, name: &str, ty: Type) -> Result<Option<Value>, MasterError> {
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
    pub fn real(&self, name: &str) -> Result<Option<f64>, MasterError> {
        Ok(self.value(name, Type::Real)?.and_then(Value::as_real))
    }

    /// An optional attribute read as a 32-bit integer.
    pub fn integer(&self, name: &str) -> Result<Option<i32>, MasterError> {
        Ok(self.value(name, Type::Integer)?.and_then(Value::as_integer))
    }

    /// An optional attribute read as an XML Schema boolean.
    pub fn boolean(&self, name: &str) -> Result<Option<bool>, MasterError> {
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

    /// The child elements, each of which must be one of `allowed` (namespace, name);
    /// anything else is refused as unsupported, naming it and its line.
    pub fn children_among(
        &self,
        allowed: &[(&str, &str)],
    ) -> Result<Vec<Element<'a, 'input>>, MasterError> {
        self.children()
            .map(|child| {
                if allowed.iter().any(|(ns, name)| child.is(ns, name)) {
                    Ok(child)
                } else {
                    Err(child.unsupported())
                }
            })
            .collect()
    }

    /// The refusal of an element the master does not support.
    pub fn unsupported(&self) -> MasterError {
        MasterError(format!(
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
}

/// Checks the root element and the `version` attribute (SSP 1.x).
pub fn check_root(root: &Element, namespace: &str, name: &str) -> Result<(), MasterError> {
    if !root.is(namespace, name) {
        return Err(root.error(format!(
            "is not the root an SSP file of this kind needs: expected <{name}> in namespace {namespace}, found namespace {}",
            root.namespace().unwrap_or("(none)")
        )));
    }
    let version = root.required("version")?;
    let minor = version.strip_prefix("1.").unwrap_or("");
    let digits = minor.split('-').next().unwrap_or("");
    if digits.is_empty() || !digits.bytes().all(|b| b.is_ascii_digit()) {
        return Err(root.error(format!(
            "version=\"{version}\" is not supported (SSP 1.x expected)"
        )));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_unsupported_child_is_named_with_its_line() {
        let file = XmlFile::new(
            "x.ssd",
            "<a xmlns=\"urn:a\">\n  <b/>\n  <c/>\n</a>".to_owned(),
        );
        let doc = file.parse().unwrap();
        let root = Element::root(&doc, &file.file);
        let Err(MasterError(err)) = root.children_among(&[("urn:a", "b")]) else {
            panic!("<c> was accepted");
        };
        assert!(
            err.contains("x.ssd line 3: unsupported element <c>"),
            "{err}"
        );
    }

    #[test]
    fn a_dtd_is_refused() {
        let file = XmlFile::new(
            "x.ssd",
            "<!DOCTYPE a [<!ENTITY e \"x\">]><a>&e;</a>".to_owned(),
        );
        assert!(file.parse().is_err());
    }

    #[test]
    fn numbers_are_checked() {
        let file = XmlFile::new("x.ssd", "<a f=\"nan\" i=\"1.5\" b=\"yes\"/>".to_owned());
        let doc = file.parse().unwrap();
        let root = Element::root(&doc, &file.file);
        assert!(root.real("f").unwrap_err().0.contains("f=\"nan\""));
        assert!(root.integer("i").unwrap_err().0.contains("i=\"1.5\""));
        assert!(root.boolean("b").unwrap_err().0.contains("b=\"yes\""));
        assert_eq!(root.real("missing").unwrap(), None);
    }
}
