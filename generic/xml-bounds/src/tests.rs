use super::*;

const SMALL: Bounds = Bounds {
    bytes: 1000,
    elements: 5,
    attributes: 6,
    attributes_per_element: 3,
    depth: 3,
};

#[test]
fn a_plain_document_is_counted() {
    let counts = check(
        "<?xml version=\"1.0\"?>\n<a x=\"1\"><b y=\"&lt;&#65;\"/><c>t &amp; u</c></a>",
        &SMALL,
    )
    .unwrap();
    assert_eq!(
        counts,
        Counts {
            elements: 3,
            attributes: 2,
            depth: 2
        }
    );
}

#[test]
fn a_dtd_is_refused_with_its_line() {
    let e = check(
        "<?xml version=\"1.0\"?>\n<!DOCTYPE a [<!ENTITY e \"xxxxxxxx\">]>\n<a>&e;</a>",
        &UNTRUSTED,
    )
    .unwrap_err();
    assert_eq!(e.line, 2, "{e}");
    assert!(e.reason.starts_with("has a DTD"), "{e}");
}

#[test]
fn an_entity_reference_without_a_dtd_is_refused() {
    let e = check("<a>\n&e;</a>", &UNTRUSTED).unwrap_err();
    assert_eq!(e.to_string().split(':').next(), Some("line 2"), "{e}");
    assert!(e.reason.contains("&e;"), "{e}");
}

#[test]
fn each_bound_is_enforced_one_past_it() {
    let refused = |text: &str, what: &str| {
        let e = check(text, &SMALL).unwrap_err();
        assert!(e.reason.contains(what), "{text}: {e}");
    };
    // Five elements pass, six do not.
    check("<a><b/><b/><b/><b/></a>", &SMALL).unwrap();
    refused("<a><b/><b/><b/><b/><b/></a>", "more than 5 elements");
    check(
        "<a><b x='1' y='2' z='3'/><c u='1' v='2' w='3'/></a>",
        &SMALL,
    )
    .unwrap();
    refused(
        "<a><b x='1' y='2' z='3'/><c u='1' v='2' w='3'/><d s='1'/></a>",
        "more than 6 attributes",
    );
    refused("<a p='1' q='2' r='3' s='4'/>", "has 4 attributes");
    check("<a><b><c/></b></a>", &SMALL).unwrap();
    refused("<a><b><c><d/></c></b></a>", "nested more than 3 deep");
    refused(
        &format!("<a>{}</a>", " ".repeat(1000)),
        "more than the 1000",
    );
}

#[test]
fn malformed_xml_is_refused() {
    let e = check("<a><b></a>", &UNTRUSTED).unwrap_err();
    assert!(e.reason.starts_with("not well-formed XML"), "{e}");
}

proptest::proptest! {
    /// Any text, mangled XML included: an answer, never a panic; whatever is accepted
    /// is within the bounds.
    #[test]
    fn any_text_is_answered_within_the_bounds(text in "(<[abc]( x='1')?>|</[abc]>|<[abc]/>|&[a-z#0-9]{0,4};|<!DOCTYPE a>|[ a-z<>&;'=/!]){0,60}") {
        if let Ok(c) = check(&text, &SMALL) {
            proptest::prop_assert!(c.elements <= SMALL.elements);
            proptest::prop_assert!(c.attributes <= SMALL.attributes);
            proptest::prop_assert!(c.depth <= SMALL.depth);
        }
    }
}

#[test]
fn a_dtd_in_content_or_after_the_root_is_refused() {
    let dtd = "<!DOCTYPE a [<!ENTITY e \"xxxxxxxx\">]>";
    for doc in [
        format!("<a>{dtd}</a>"),
        format!("<a><b/>{dtd}<c/></a>"),
        format!("<a/>{dtd}"),
    ] {
        assert!(check(&doc, &UNTRUSTED).is_err(), "{doc}");
    }
}
