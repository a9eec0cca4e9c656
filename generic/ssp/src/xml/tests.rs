use super::parse::parse;
use super::*;
use crate::schema::{Namespace, Tag};

const A: Namespace = Namespace {
    prefix: "a",
    uri: "urn:a",
};

#[test]
fn an_unsupported_child_is_named_with_its_line() {
    let text = "<a xmlns=\"urn:a\">\n  <b/>\n  <c/>\n</a>";
    let doc = parse("x.ssd", text).unwrap();
    let root = Element::root(&doc, "x.ssd");
    let err = match root.children_among(&[Tag {
        namespace: A,
        name: "b",
    }]) {
        Ok(_) => panic!("<c> was accepted"),
        Err(e) => e.0,
    };
    assert_eq!(
        err,
        "x.ssd line 3: unsupported element <c> (namespace urn:a) inside <a>"
    );
}

#[test]
fn a_dtd_is_refused() {
    let e = parse("x.ssd", "<!DOCTYPE a [<!ENTITY e \"x\">]><a>&e;</a>").unwrap_err();
    assert!(e.0.starts_with("x.ssd: line 1: has a DTD"), "{e}");
}

#[test]
fn a_document_past_the_bound_is_refused_unparsed() {
    let text = format!("<a>{}</a>", " ".repeat(MAX_DOCUMENT_BYTES as usize));
    let e = parse("big.ssv", &text).unwrap_err();
    assert!(e.0.contains("more than the"), "{e}");
}

#[test]
fn a_document_of_too_many_elements_is_refused_before_its_tree_is_built() {
    let text = format!(
        "<a>{}</a>",
        "<b/>".repeat(xml_bounds::UNTRUSTED.elements as usize)
    );
    let e = parse("many.ssd", &text).unwrap_err();
    assert!(
        e.0.starts_with("many.ssd: line 1: more than 500000 elements"),
        "{e}"
    );
}

#[test]
fn numbers_are_checked() {
    let doc = parse("x.ssd", "<a f=\"nan\" i=\"1.5\" b=\"yes\"/>").unwrap();
    let root = Element::root(&doc, "x.ssd");
    assert!(root.real("f").unwrap_err().0.contains("f=\"nan\""));
    assert!(root.integer("i").unwrap_err().0.contains("i=\"1.5\""));
    assert!(root.boolean("b").unwrap_err().0.contains("b=\"yes\""));
    assert_eq!(root.real("missing").unwrap(), None);
}

#[test]
fn attribute_values_are_escaped_so_they_read_back_unchanged() {
    let value = "a<b>&\"c'\td\ne\r";
    let text = document(
        &Node::new(Tag {
            namespace: A,
            name: "x",
        })
        .declaring(A)
        .attribute("v", value),
    );
    let doc = parse("x.xml", &text).unwrap();
    assert_eq!(Element::root(&doc, "x.xml").attribute("v"), Some(value));
}
