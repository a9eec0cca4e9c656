use super::*;
use crate::names::{SSC_NAMESPACE, SSM_NAMESPACE};

fn mapping() -> ParameterMapping {
    ParameterMapping::from_xml(
        "m.ssm",
        &format!(
            "<ssm:ParameterMapping xmlns:ssm=\"{SSM_NAMESPACE}\" xmlns:ssc=\"{SSC_NAMESPACE}\" version=\"1.0\">\n\
             <ssm:MappingEntry source=\"stiffness_kN\" target=\"wall.k\">\
             <ssc:LinearTransformation factor=\"1000\" offset=\"0\"/></ssm:MappingEntry>\n\
             <ssm:MappingEntry source=\"on\" target=\"wall.on\"/>\
             </ssm:ParameterMapping>"
        ),
    )
    .unwrap()
}

fn parameter(name: &str, value: Value) -> Parameter {
    Parameter {
        name: name.into(),
        value: value.into(),
        unit: None,
        at: Origin::new("p.ssv", 7, "Parameter"),
    }
}

fn set(parameters: Vec<Parameter>) -> ParameterSet {
    ParameterSet {
        name: "s".into(),
        description: None,
        parameters,
        units: Vec::new(),
        at: Origin::default(),
    }
}

#[test]
fn a_mapping_renames_and_transforms() {
    let mapped = mapping()
        .apply(set(vec![
            parameter("stiffness_kN", Value::Real(2.5)),
            parameter("wall.d", Value::Real(10.0)),
            parameter("on", Value::Boolean(true)),
        ]))
        .unwrap();
    let read: Vec<_> = mapped
        .parameters
        .iter()
        .map(|p| (p.name.as_str(), p.value.scalar().expect("a number")))
        .collect();
    assert_eq!(
        read,
        [
            ("wall.k", Value::Real(2500.0)),
            ("wall.d", Value::Real(10.0)),
            ("wall.on", Value::Boolean(true))
        ]
    );
    assert_eq!(
        mapped.parameters[0].at.to_string(),
        "p.ssv line 7 (mapped at m.ssm line 2)"
    );
}

#[test]
fn a_transformation_of_a_value_that_is_not_real_is_refused() {
    let e = mapping()
        .apply(set(vec![parameter("stiffness_kN", Value::Integer(2))]))
        .unwrap_err()
        .0;
    assert!(
        e.starts_with(
            "m.ssm line 2: mapping entry 'stiffness_kN' -> 'wall.k' has a linear transformation"
        ),
        "{e}"
    );
    assert!(e.contains("p.ssv line 7"), "{e}");
}

#[test]
fn a_mapping_transformation_other_than_linear_is_refused() {
    let e = ParameterMapping::from_xml(
        "m.ssm",
        &format!(
            "<ssm:ParameterMapping xmlns:ssm=\"{SSM_NAMESPACE}\" xmlns:ssc=\"{SSC_NAMESPACE}\" version=\"1.0\">\
             <ssm:MappingEntry source=\"a\" target=\"b\"><ssc:BooleanMappingTransformation/></ssm:MappingEntry>\
             </ssm:ParameterMapping>"
        ),
    )
    .unwrap_err()
    .0;
    assert!(
        e.contains(
            "m.ssm line 1: <BooleanMappingTransformation> is not supported in a parameter mapping"
        ),
        "{e}"
    );
}
