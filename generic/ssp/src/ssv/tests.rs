use super::*;
use crate::names::{SSC_NAMESPACE, SSV_NAMESPACE};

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
        .map(|p| (p.name.as_str(), p.value, p.unit.as_deref()))
        .collect();
    assert_eq!(
        values,
        [
            ("a.k", Value::Real(1e4), Some("N/m")),
            ("a.n", Value::Integer(2), None),
            ("a.on", Value::Boolean(true), None)
        ]
    );
    assert_eq!(s.units.len(), 1);
    assert_eq!(s.units[0].exponents, [1, 0, -2, 0, 0, 0, 0, 0]);
    assert_eq!(s.parameters[1].at.to_string(), "p.ssv line 1");
}

#[test]
fn a_string_value_is_refused_with_its_line() {
    let err = set("\n<ssv:Parameters>\n\
         <ssv:Parameter name=\"a.s\"><ssv:String value=\"x\"/></ssv:Parameter>\
         </ssv:Parameters>")
    .unwrap_err()
    .0;
    assert!(err.contains("p.ssv line 3: <String>"), "{err}");
    assert!(err.contains("String values are not supported"), "{err}");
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
