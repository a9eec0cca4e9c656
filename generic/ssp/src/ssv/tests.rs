use super::*;
use crate::names::{SSC_NAMESPACE, SSV_NAMESPACE};
use fmi_values::{AnyValue, Value};

fn set(text: &str) -> Result<ParameterSet, SspError> {
    ParameterSet::from_xml(
        "p.ssv",
        &format!(
            "<ssv:ParameterSet xmlns:ssv=\"{SSV_NAMESPACE}\" xmlns:ssc=\"{SSC_NAMESPACE}\" version=\"1.0\" name=\"s\">{text}</ssv:ParameterSet>"
        ),
    )
}

#[test]
fn a_set_reads_its_typed_values_and_units() {
    let s = set("<ssv:Parameters>\
         <ssv:Parameter name=\"a.k\"><ssv:Real value=\"1e4\" unit=\"N/m\"/></ssv:Parameter>\
         <ssv:Parameter name=\"a.n\"><ssv:Integer value=\"2\"/></ssv:Parameter>\
         <ssv:Parameter name=\"a.on\"><ssv:Boolean value=\"true\"/></ssv:Parameter>\
         </ssv:Parameters>\
         <ssv:Units><ssc:Unit name=\"N/m\"><ssc:BaseUnit kg=\"1\" s=\"-2\"/></ssc:Unit></ssv:Units>")
    .unwrap();
    let values: Vec<_> = s
        .parameters
        .iter()
        .map(|p| (p.name.as_str(), p.value.clone(), p.unit.as_deref()))
        .collect();
    assert_eq!(
        values,
        [
            ("a.k", Value::Real(1e4).into(), Some("N/m")),
            ("a.n", Value::Integer(2).into(), None),
            ("a.on", Value::Boolean(true).into(), None)
        ]
    );
    assert_eq!(s.units.len(), 1);
    assert_eq!(s.units[0].exponents, [1, 0, -2, 0, 0, 0, 0, 0]);
    assert_eq!(s.parameters[1].at.to_string(), "p.ssv line 1");
}

#[test]
fn a_string_value_reads_as_its_text_and_writes_back() {
    let s = set("<ssv:Parameters>\
         <ssv:Parameter name=\"a.s\"><ssv:String value=\" two words, &quot;quoted&quot; \"/></ssv:Parameter>\
         </ssv:Parameters>")
    .unwrap();
    assert_eq!(
        s.parameters[0].value,
        AnyValue::String(" two words, \"quoted\" ".to_owned())
    );
    assert_eq!(s.parameters[0].unit, None);
    let again = ParameterSet::from_xml("again.ssv", &s.to_xml()).unwrap();
    assert_eq!(again.parameters[0].value, s.parameters[0].value);
}

#[test]
fn an_enumeration_value_is_refused_with_its_line() {
    let err = set("\n<ssv:Parameters>\n\
         <ssv:Parameter name=\"a.e\"><ssv:Enumeration value=\"x\"/></ssv:Parameter>\
         </ssv:Parameters>")
    .unwrap_err()
    .0;
    assert!(err.contains("p.ssv line 3: <Enumeration>"), "{err}");
    assert!(
        err.contains("Enumeration values are not supported"),
        "{err}"
    );
}

#[test]
fn a_parameter_named_twice_is_found_with_both_lines() {
    let s = set("<ssv:Parameters>\n\
         <ssv:Parameter name=\"a.k\"><ssv:Real value=\"1\"/></ssv:Parameter>\n\
         <ssv:Parameter name=\"a.n\"><ssv:Integer value=\"1\"/></ssv:Parameter>\n\
         <ssv:Parameter name=\"a.k\"><ssv:Real value=\"2\"/></ssv:Parameter>\n\
         </ssv:Parameters>")
    .unwrap();
    let repeated = s.repeated();
    assert_eq!(repeated.len(), 1);
    let (first, later) = repeated[0];
    assert_eq!(first.at.to_string(), "p.ssv line 2");
    assert_eq!(later.at.to_string(), "p.ssv line 4");
    assert_eq!(later.value, Value::Real(2.0).into());
}

#[test]
fn a_parameter_needs_exactly_one_value() {
    let err = set("<ssv:Parameters><ssv:Parameter name=\"a\"/></ssv:Parameters>")
        .unwrap_err()
        .0;
    assert!(err.contains("parameter 'a' has 0 values"), "{err}");
    let err = set(
        "<ssv:Parameters><ssv:Parameter name=\"a\"><ssv:Real/></ssv:Parameter></ssv:Parameters>",
    )
    .unwrap_err()
    .0;
    assert!(err.contains("<Real> has no attribute 'value'"), "{err}");
}
