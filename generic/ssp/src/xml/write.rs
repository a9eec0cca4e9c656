//! The element tree a model is written as, and its text: quick-xml's writer, indented by
//! two spaces, attribute values escaped (also the white space that attribute-value
//! normalization would turn into spaces), an element without children written empty.

use crate::schema::{Namespace, Tag};
use quick_xml::Writer;
use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, Event};
use std::fmt::Display;

/// An element to write: its prefixed name, its attributes in order, its children.
pub(crate) struct Node {
    name: String,
    attributes: Vec<(String, String)>,
    children: Vec<Node>,
}

impl Node {
    pub fn new(tag: Tag) -> Node {
        Node {
            name: format!("{}:{}", tag.namespace.prefix, tag.name),
            attributes: Vec::new(),
            children: Vec::new(),
        }
    }

    /// With `xmlns:prefix="uri"` declared.
    pub fn declaring(self, namespace: Namespace) -> Node {
        let name = format!("xmlns:{}", namespace.prefix);
        self.attribute(&name, namespace.uri)
    }

    /// With the attribute `name="value"` (`value` written by its `Display`, which for an
    /// `f64` is the shortest text that reads back as the same number).
    pub fn attribute(mut self, name: &str, value: impl Display) -> Node {
        self.attributes.push((name.to_owned(), value.to_string()));
        self
    }

    /// With the attribute if there is a value.
    pub fn optional(self, name: &str, value: Option<impl Display>) -> Node {
        match value {
            Some(value) => self.attribute(name, value),
            None => self,
        }
    }

    pub fn child(mut self, child: Node) -> Node {
        self.children.push(child);
        self
    }

    pub fn children(mut self, children: impl IntoIterator<Item = Node>) -> Node {
        self.children.extend(children);
        self
    }

    /// With `wrapper` holding `children`, unless there are none.
    pub fn wrapped(self, wrapper: Tag, children: impl IntoIterator<Item = Node>) -> Node {
        let wrapper = Node::new(wrapper).children(children);
        if wrapper.children.is_empty() {
            self
        } else {
            self.child(wrapper)
        }
    }

    fn write(&self, writer: &mut Writer<Vec<u8>>) -> std::io::Result<()> {
        let mut start = BytesStart::new(self.name.as_str());
        for (name, value) in &self.attributes {
            start.push_attribute((name.as_str(), value.as_str()));
        }
        if self.children.is_empty() {
            return writer.write_event(Event::Empty(start));
        }
        writer.write_event(Event::Start(start))?;
        for child in &self.children {
            child.write(writer)?;
        }
        writer.write_event(Event::End(BytesEnd::new(self.name.as_str())))
    }
}

/// The text of a document whose root is `root`: the XML declaration, the tree, a final
/// newline.
pub(crate) fn document(root: &Node) -> String {
    let mut writer = Writer::new_with_indent(Vec::new(), b' ', 2);
    // Writing into a Vec cannot fail, and every name and value is a Rust string.
    writer
        .write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))
        .and_then(|()| root.write(&mut writer))
        .expect("writing into memory does not fail");
    let mut text = String::from_utf8(writer.into_inner()).expect("written from UTF-8 strings");
    text.push('\n');
    text
}
