//! The reader's refusals, each naming the element and its line, and the connections a
//! co-simulation runs, on a made-up system of two masses on a spring.

use super::*;
use crate::names::{SSC_NAMESPACE, SSD_NAMESPACE, SSV_NAMESPACE};

/// Two FMU components: `left` (position out in m, force in) and `right` (position in in
/// mm, force out, an Integer mode), with `extra` inside the system after the elements.
fn ssd_with(elements: &str, extra: &str) -> String {
    format!(
        "<?xml version=\"1.0\"?>\n\
<ssd:SystemStructureDescription xmlns:ssd=\"{SSD_NAMESPACE}\" xmlns:ssc=\"{SSC_NAMESPACE}\" xmlns:ssv=\"{SSV_NAMESPACE}\" version=\"1.0\" name=\"masses\">\n\
  <ssd:System name=\"masses\">\n\
    <ssd:Elements>\n\
      <ssd:Component name=\"left\" source=\"./resources/left.fmu\">\n\
        <ssd:Connectors>\n\
          <ssd:Connector name=\"x\" kind=\"output\"><ssc:Real unit=\"m\"/></ssd:Connector>\n\
          <ssd:Connector name=\"f\" kind=\"input\"><ssc:Real unit=\"N\"/></ssd:Connector>\n\
          <ssd:Connector name=\"mode\" kind=\"output\"><ssc:Integer/></ssd:Connector>\n\
        </ssd:Connectors>\n\
      </ssd:Component>\n\
      <ssd:Component name=\"right\" source=\"resources/right.fmu\">\n\
        <ssd:Connectors>\n\
          <ssd:Connector name=\"x\" kind=\"input\"><ssc:Real unit=\"mm\"/></ssd:Connector>\n\
          <ssd:Connector name=\"f\" kind=\"output\"><ssc:Real unit=\"N\"/></ssd:Connector>\n\
          <ssd:Connector name=\"mode\" kind=\"input\"><ssc:Real/></ssd:Connector>\n\
          <ssd:Connector name=\"seconds\" kind=\"input\"><ssc:Real unit=\"s\"/></ssd:Connector>\n\
        </ssd:Connectors>\n\
      </ssd:Component>\n\
{elements}\
    </ssd:Elements>\n\
{extra}\
  </ssd:System>\n\
  <ssd:Units>\n\
    <ssc:Unit name=\"m\"><ssc:BaseUnit m=\"1\"/></ssc:Unit>\n\
    <ssc:Unit name=\"mm\"><ssc:BaseUnit m=\"1\" factor=\"0.001\"/></ssc:Unit>\n\
    <ssc:Unit name=\"N\"><ssc:BaseUnit kg=\"1\" m=\"1\" s=\"-2\"/></ssc:Unit>\n\
    <ssc:Unit name=\"s\"><ssc:BaseUnit s=\"1\"/></ssc:Unit>\n\
  </ssd:Units>\n\
</ssd:SystemStructureDescription>\n"
    )
}

fn ssd(extra: &str) -> String {
    ssd_with("", extra)
}

fn read(text: &str) -> Result<SystemStructure, SspError> {
    SystemStructure::from_xml("SystemStructure.ssd", text)
}

fn refusal(text: &str) -> String {
    match read(text) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e.0,
    }
}

/// The refusal of the connections of a system that reads.
fn connection_refusal(connections: &str) -> String {
    let structure = read(&ssd(&format!(
        "    <ssd:Connections>\n{connections}\n    </ssd:Connections>\n"
    )))
    .unwrap();
    match structure.connections() {
        Ok(c) => panic!("accepted: {c:?}"),
        Err(e) => e.0,
    }
}

/// The line of the first occurrence of `needle` in `text` (1-based).
fn line_of(text: &str, needle: &str) -> usize {
    text[..text.find(needle).unwrap()].matches('\n').count() + 1
}

#[test]
fn a_system_reads_with_its_components_connectors_and_units() {
    let text = ssd("");
    let structure = read(&text).unwrap();
    assert_eq!(structure.name, "masses");
    let components: Vec<(&str, &str)> = structure
        .system
        .components
        .iter()
        .map(|c| (c.name.as_str(), c.source.as_str()))
        .collect();
    // A source relative to the SSD loses its "./".
    assert_eq!(
        components,
        [
            ("left", "resources/left.fmu"),
            ("right", "resources/right.fmu")
        ]
    );
    let x = &structure.system.components[1].connectors[0];
    assert_eq!(
        (x.kind, x.connector_type, x.unit.as_deref()),
        (ConnectorKind::Input, Some(ConnectorType::Real), Some("mm"))
    );
    assert_eq!(
        x.at.to_string(),
        format!(
            "SystemStructure.ssd line {}",
            line_of(&text, "<ssd:Connector name=\"x\" kind=\"input\"")
        )
    );
    assert_eq!(structure.units[1].factor, 0.001);
    assert_eq!(structure.step_size(), None);
}

#[test]
fn unsupported_elements_are_refused_naming_the_element_and_its_line() {
    for (what, elements, extra, expected) in [
        (
            "an unknown element",
            "",
            "    <ssd:Mystery/>\n",
            "unsupported element <Mystery> (namespace http://ssp-standard.org/SSP1/SystemStructureDescription) inside <System>",
        ),
        (
            "a nested system",
            "      <ssd:System name=\"inner\"/>\n",
            "",
            "<System> nested system 'inner' is not supported (flatten it into one system of FMUs)",
        ),
        (
            "a signal dictionary reference",
            "      <ssd:SignalDictionaryReference name=\"d\" dictionary=\"d\"/>\n",
            "",
            "<SignalDictionaryReference> signal dictionaries are not supported",
        ),
        (
            "a signal dictionary",
            "",
            "    <ssd:SignalDictionaries><ssd:SignalDictionary name=\"d\"/></ssd:SignalDictionaries>\n",
            "<SignalDictionaries> signal dictionaries are not supported",
        ),
        (
            "a component that is not an FMU",
            "      <ssd:Component name=\"ssp\" type=\"application/x-ssp-package\" source=\"inner.ssp\"/>\n",
            "",
            "<Component> component 'ssp': type 'application/x-ssp-package' is not supported (only FMUs, application/x-fmu-sharedlibrary)",
        ),
        (
            "a Model Exchange component",
            "      <ssd:Component name=\"me\" source=\"me.fmu\" implementation=\"ModelExchange\"/>\n",
            "",
            "<Component> component 'me': implementation 'ModelExchange' is not supported",
        ),
        (
            "a source outside the archive",
            "      <ssd:Component name=\"far\" source=\"https://example.org/far.fmu\"/>\n",
            "",
            "<Component> source=\"https://example.org/far.fmu\": only paths inside the archive are supported",
        ),
        (
            "an absolute source",
            "      <ssd:Component name=\"far\" source=\"/tmp/far.fmu\"/>\n",
            "",
            "source=\"/tmp/far.fmu\": only paths inside the archive are supported",
        ),
        (
            "a component declared twice",
            "      <ssd:Component name=\"left\" source=\"resources/left.fmu\"/>\n",
            "",
            "<Component> component 'left' is declared twice",
        ),
        (
            "a connection to the system's own connector",
            "",
            "    <ssd:Connections><ssd:Connection startConnector=\"in\" endElement=\"right\" endConnector=\"x\"/></ssd:Connections>\n",
            "<Connection> connects the system's own connector 'in', which is not supported (connect components directly)",
        ),
        (
            "a mapping transformation on a connection",
            "",
            "    <ssd:Connections><ssd:Connection startElement=\"left\" startConnector=\"mode\" endElement=\"right\" endConnector=\"mode\"><ssc:IntegerMappingTransformation/></ssd:Connection></ssd:Connections>\n",
            "<IntegerMappingTransformation> left.mode -> right.mode: only linear transformations are supported on a connection",
        ),
    ] {
        let text = ssd_with(elements, extra);
        let e = refusal(&text);
        let needle = if elements.is_empty() { extra } else { elements };
        let line = line_of(&text, needle.trim_start());
        assert!(
            e.starts_with(&format!("SystemStructure.ssd line {line}: ")),
            "{what}: {e}"
        );
        assert!(e.contains(expected), "{what}: {e}");
    }
}

#[test]
fn connectors_of_another_kind_or_declared_twice_are_refused() {
    let text = ssd("").replacen("kind=\"output\"", "kind=\"sideways\"", 1);
    let e = refusal(&text);
    assert!(
        e.contains(&format!(
            "line {}: <Connector> connector 'x': kind 'sideways' is not SSP 1.0's",
            line_of(&text, "kind=\"sideways\"")
        )),
        "{e}"
    );
    let text = ssd("").replacen("name=\"f\" kind=\"input\"", "name=\"x\" kind=\"input\"", 1);
    assert!(refusal(&text).contains("<Connector> connector 'x' is declared twice"));
    let text = ssd("").replacen("<ssc:Integer/>", "<ssc:Complex/>", 1);
    assert!(refusal(&text).contains("unsupported element <Complex>"));
}

#[test]
fn a_root_of_another_kind_or_version_is_refused() {
    let e = refusal(&ssd("").replacen("version=\"1.0\" name", "version=\"2.0\" name", 1));
    assert!(
        e.contains("version=\"2.0\" is not supported (SSP 1.x expected)"),
        "{e}"
    );
    let e = refusal(&ssd("").replacen(SSD_NAMESPACE, "urn:not-ssp", 1));
    assert!(e.contains("found namespace urn:not-ssp"), "{e}");
    let e = refusal(&format!(
        "<ssd:SystemStructureDescription xmlns:ssd=\"{SSD_NAMESPACE}\" version=\"1.0\" name=\"x\"/>"
    ));
    assert!(e.contains("has no <System>"), "{e}");
    assert!(
        read(&ssd("").replacen("version=\"1.0\" name", "version=\"1.0-beta2\" name", 1)).is_ok()
    );
}

#[test]
fn bindings_are_read_by_file_or_inline_and_the_unsupported_refused() {
    let bindings = |binding: &str| {
        ssd(&format!(
            "    <ssd:ParameterBindings>\n      {binding}\n    </ssd:ParameterBindings>\n"
        ))
    };
    let structure = read(&bindings(
        "<ssd:ParameterBinding source=\"./resources/a.ssv\" prefix=\"left.\">\
         <ssd:ParameterMapping source=\"resources/a.ssm\"/></ssd:ParameterBinding>",
    ))
    .unwrap();
    let binding = &structure.system.parameter_bindings[0];
    assert!(matches!(&binding.values, Source::File { path, .. } if path == "resources/a.ssv"));
    assert!(
        matches!(&binding.mapping, Some(Source::File { path, .. }) if path == "resources/a.ssm")
    );
    assert_eq!(binding.prefix.as_deref(), Some("left."));
    let structure = read(&bindings(
        "<ssd:ParameterBinding><ssd:ParameterValues>\
         <ssv:ParameterSet version=\"1.0\" name=\"inline\"><ssv:Parameters>\
         <ssv:Parameter name=\"k\"><ssv:Real value=\"3\"/></ssv:Parameter>\
         </ssv:Parameters></ssv:ParameterSet></ssd:ParameterValues></ssd:ParameterBinding>",
    ))
    .unwrap();
    let Source::Inline(set) = &structure.system.parameter_bindings[0].values else {
        panic!("not inline");
    };
    assert_eq!(set.parameters[0].value, fmi_values::Value::Real(3.0).into());
    for (binding, expected) in [
        (
            "<ssd:ParameterBinding type=\"text/csv\" source=\"a.csv\"/>",
            "<ParameterBinding> type 'text/csv' is not supported (only application/x-ssp-parameter-set)",
        ),
        (
            "<ssd:ParameterBinding source=\"a.ssv\" sourceBase=\"component\"/>",
            "sourceBase=\"component\" is not supported (only sources relative to the SSD)",
        ),
        (
            "<ssd:ParameterBinding/>",
            "<ParameterBinding> has neither a source nor inline values",
        ),
        (
            "<ssd:ParameterBinding source=\"a.ssv\"><ssd:ParameterValues><ssv:ParameterSet version=\"1.0\" name=\"s\"><ssv:Parameters/></ssv:ParameterSet></ssd:ParameterValues></ssd:ParameterBinding>",
            "<ParameterBinding> has both a source and inline values",
        ),
        (
            "<ssd:ParameterBinding source=\"a.ssv\"><ssd:ParameterValues/></ssd:ParameterBinding>",
            "<ParameterValues> holds no ssv:ParameterSet",
        ),
        (
            "<ssd:ParameterBinding source=\"a.ssv\"><ssd:ParameterMapping/></ssd:ParameterBinding>",
            "<ParameterMapping> has neither a source nor an inline mapping",
        ),
        (
            "<ssd:ParameterBinding source=\"a.ssv\"><ssd:ParameterMapping type=\"text/csv\" source=\"m.csv\"/></ssd:ParameterBinding>",
            "<ParameterMapping> type 'text/csv' is not supported (only application/x-ssp-parameter-mapping)",
        ),
    ] {
        let e = refusal(&bindings(binding));
        assert!(e.contains(expected), "{binding}: {e}");
    }
}

#[test]
fn connections_resolve_with_unit_conversions_and_transformations() {
    let text = ssd("    <ssd:Connections>\n\
      <ssd:Connection startElement=\"left\" startConnector=\"x\" endElement=\"right\" endConnector=\"x\"/>\n\
      <ssd:Connection startElement=\"right\" startConnector=\"f\" endElement=\"left\" endConnector=\"f\"><ssc:LinearTransformation factor=\"-1\"/></ssd:Connection>\n\
      <ssd:Connection startElement=\"left\" startConnector=\"x\" endElement=\"right\" endConnector=\"x\" suppressUnitConversion=\"true\"><ssc:LinearTransformation offset=\"2\"/></ssd:Connection>\n\
    </ssd:Connections>\n");
    let structure = read(&text).unwrap();
    let resolved = structure.connections().unwrap();
    let conversions: Vec<(f64, f64)> = resolved
        .iter()
        .map(|c| (c.conversion.factor, c.conversion.offset))
        .collect();
    // m to mm multiplies by 1000.
    assert_eq!(conversions, [(1000.0, 0.0), (-1.0, 0.0), (1.0, 2.0)]);
    assert!(resolved[0].is_from("left", "x") && resolved[0].is_to("right", "x"));
    assert_eq!(
        resolved[1].origin,
        Some(format!(
            "SystemStructure.ssd line {}",
            line_of(&text, "startElement=\"right\"")
        ))
    );
}

#[test]
fn connections_that_cannot_run_are_refused() {
    let connection = |start: &str, end: &str, extra: &str| {
        let (a, b) = start.split_once('.').unwrap();
        let (c, d) = end.split_once('.').unwrap();
        format!(
            "<ssd:Connection startElement=\"{a}\" startConnector=\"{b}\" endElement=\"{c}\" endConnector=\"{d}\"{extra}"
        )
    };
    for (connection, expected) in [
        (
            connection("wall.x", "right.x", "/>"),
            "<Connection> startElement=\"wall\": no component of that name",
        ),
        (
            connection("left.x", "right.z", "/>"),
            "<Connection> endConnector=\"z\": component 'right' declares no connector of that name",
        ),
        (
            connection("left.mode", "right.mode", "/>"),
            "left.mode -> right.mode: type mismatch (Integer to Real)",
        ),
        (
            connection("left.x", "right.seconds", "/>"),
            "left.x -> right.seconds: unit 'm' cannot be converted to 's' (different base units)",
        ),
        (
            connection(
                "left.x",
                "right.x",
                "><ssc:LinearTransformation factor=\"2\"/></ssd:Connection>",
            ),
            "left.x -> right.x: a linear transformation between connectors of different units ('m' and 'mm')",
        ),
    ] {
        let e = connection_refusal(&connection);
        assert!(e.starts_with("SystemStructure.ssd line "), "{e}");
        assert!(e.contains(expected), "{connection}: {e}");
    }
    // A unit no Units element declares.
    let text = ssd("    <ssd:Connections><ssd:Connection startElement=\"left\" startConnector=\"x\" endElement=\"right\" endConnector=\"x\"/></ssd:Connections>\n")
        .replacen("<ssc:Real unit=\"mm\"/>", "<ssc:Real unit=\"inch\"/>", 1);
    let e = read(&text).unwrap().connections().unwrap_err().0;
    assert!(
        e.contains(&format!(
            "unit 'inch' (of the connector at SystemStructure.ssd line {}) is not declared in the SSD's Units",
            line_of(&text, "unit=\"inch\"")
        )),
        "{e}"
    );
}
