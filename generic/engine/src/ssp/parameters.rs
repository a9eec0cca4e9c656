//! Parameter sets (`.ssv`, inline `ssv:ParameterSet`) and parameter mappings (`.ssm`,
//! inline `ssm:ParameterMapping`) of SSP 1.0, read into names and typed values.

use super::units::Affine;
use super::xml::{Element, check_root};
use crate::MasterError;
use fmi_values::{Type, Value};

pub use ssp_format::names::{SSC_NAMESPACE, SSM_NAMESPACE, SSV_NAMESPACE};

/// One parameter of a set, as written: its name in the set, its value, and where it is.
#[derive(Clone, Debug, PartialEq)]
pub struct RawParameter {
    pub name: String,
    pub value: Value,
    /// `file line N`, for messages.
    pub at: String,
}

/// A parameter set as written.
#[derive(Clone, Debug, PartialEq)]
pub struct RawSet {
    pub name: String,
    pub parameters: Vec<RawParameter>,
}

/// Reads an `ssv:ParameterSet` element (the root of a `.ssv` or inline in a binding).
pub fn read_set(set: &Element) -> Result<RawSet, MasterError> {
    check_root(set, SSV_NAMESPACE, "ParameterSet")?;
    let name = set.required("name")?.to_owned();
    let mut parameters = Vec::new();
    for child in set.children_among(&[
        (SSV_NAMESPACE, "Parameters"),
        (SSV_NAMESPACE, "Enumerations"),
        (SSV_NAMESPACE, "Units"),
        (SSV_NAMESPACE, "Annotations"),
        (SSC_NAMESPACE, "Annotations"),
    ])? {
        if !child.is(SSV_NAMESPACE, "Parameters") {
            continue;
        }
        for parameter in child.children_among(&[(SSV_NAMESPACE, "Parameter")])? {
            let name = parameter.required("name")?.to_owned();
            let values: Vec<Element> = parameter
                .children()
                .filter(|c| !c.name().ends_with("Annotations"))
                .collect();
            let [value] = values.as_slice() else {
                return Err(parameter.error(format!(
                    "parameter '{name}' has {} values; exactly one is needed",
                    values.len()
                )));
            };
            let ty = match value.name() {
                "Real" => Type::Real,
                "Integer" => Type::Integer,
                "Boolean" => Type::Boolean,
                other => {
                    return Err(value.error(format!(
                        "parameter '{name}': {other} values are not supported (Real, Integer and Boolean are)"
                    )));
                }
            };
            let value = value
                .value("value", ty)?
                .ok_or_else(|| value.error("has no attribute 'value'"))?;
            parameters.push(RawParameter {
                name,
                value,
                at: format!("{} line {}", parameter.file, parameter.line()),
            });
        }
    }
    Ok(RawSet { name, parameters })
}

/// One entry of a parameter mapping: the set's name `source` sets the parameter
/// `target`, through `transformation` for a Real value.
#[derive(Clone, Debug, PartialEq)]
pub struct MappingEntry {
    pub source: String,
    pub target: String,
    pub transformation: Option<Affine>,
    pub at: String,
}

/// Reads an `ssm:ParameterMapping` element.
pub fn read_mapping(mapping: &Element) -> Result<Vec<MappingEntry>, MasterError> {
    check_root(mapping, SSM_NAMESPACE, "ParameterMapping")?;
    let mut entries = Vec::new();
    for entry in mapping.children_among(&[
        (SSM_NAMESPACE, "MappingEntry"),
        (SSC_NAMESPACE, "Annotations"),
        (SSM_NAMESPACE, "Annotations"),
    ])? {
        if !entry.is(SSM_NAMESPACE, "MappingEntry") {
            continue;
        }
        let mut transformation = None;
        for t in entry.children() {
            match t.name() {
                "LinearTransformation" => transformation = Some(super::units::read_linear(&t)?),
                "Annotations" => {}
                _ => {
                    return Err(t.error(
                        "is not supported in a parameter mapping (only ssc:LinearTransformation is)",
                    ));
                }
            }
        }
        entries.push(MappingEntry {
            source: entry.required("source")?.to_owned(),
            target: entry.required("target")?.to_owned(),
            transformation,
            at: format!("{} line {}", entry.file, entry.line()),
        });
    }
    Ok(entries)
}

/// The set with the mapping applied: a mapped name takes its target name (and a Real its
/// transformation); a name the mapping does not mention is kept, as SSP 1.0 prescribes.
pub fn apply_mapping(set: RawSet, mapping: &[MappingEntry]) -> Result<RawSet, MasterError> {
    let mut parameters = Vec::new();
    for p in set.parameters {
        match mapping.iter().find(|m| m.source == p.name) {
            None => parameters.push(p),
            Some(m) => {
                let value = match (m.transformation, p.value) {
                    (None, v) => v,
                    (Some(t), Value::Real(x)) => Value::Real(t.apply(x)),
                    (Some(_), other) => {
                        return Err(MasterError(format!(
                            "{}: mapping entry '{}' -> '{}' has a linear transformation, but the value ({}: {other:?}) is not Real",
                            m.at, m.source, m.target, p.at
                        )));
                    }
                };
                parameters.push(RawParameter {
                    name: m.target.clone(),
                    value,
                    at: format!("{} (mapped at {})", p.at, m.at),
                });
            }
        }
    }
    Ok(RawSet {
        name: set.name,
        parameters,
    })
}

#[cfg(test)]
mod tests {
    use super::super::xml::XmlFile;
    use super::*;

    fn set(text: &str) -> Result<RawSet, MasterError> {
        let file = XmlFile::new("p.ssv", text.to_owned());
        let doc = file.parse()?;
        read_set(&Element::root(&doc, &file.file))
    }

    const SSV: &str = "xmlns:ssv=\"http://ssp-standard.org/SSP1/SystemStructureParameterValues\"";

    #[test]
    fn a_set_reads_its_typed_values() {
        let s = set(&format!(
            "<ssv:ParameterSet {SSV} version=\"1.0\" name=\"s\"><ssv:Parameters>\
             <ssv:Parameter name=\"a.k\"><ssv:Real value=\"1e4\"/></ssv:Parameter>\
             <ssv:Parameter name=\"a.n\"><ssv:Integer value=\"2\"/></ssv:Parameter>\
             <ssv:Parameter name=\"a.on\"><ssv:Boolean value=\"true\"/></ssv:Parameter>\
             </ssv:Parameters></ssv:ParameterSet>"
        ))
        .unwrap();
        let values: Vec<_> = s
            .parameters
            .iter()
            .map(|p| (p.name.as_str(), p.value))
            .collect();
        assert_eq!(
            values,
            [
                ("a.k", Value::Real(1e4)),
                ("a.n", Value::Integer(2)),
                ("a.on", Value::Boolean(true))
            ]
        );
    }

    #[test]
    fn a_string_value_is_refused_with_its_line() {
        let err = set(&format!(
            "<ssv:ParameterSet {SSV} version=\"1.0\" name=\"s\">\n<ssv:Parameters>\n\
             <ssv:Parameter name=\"a.s\"><ssv:String value=\"x\"/></ssv:Parameter>\
             </ssv:Parameters></ssv:ParameterSet>"
        ))
        .unwrap_err()
        .0;
        assert!(err.contains("p.ssv line 3: <String>"), "{err}");
        assert!(err.contains("String values are not supported"), "{err}");
    }

    #[test]
    fn a_mapping_renames_and_transforms() {
        let file = XmlFile::new(
            "m.ssm",
            "<ssm:ParameterMapping xmlns:ssm=\"http://ssp-standard.org/SSP1/SystemStructureParameterMapping\" \
             xmlns:ssc=\"http://ssp-standard.org/SSP1/SystemStructureCommon\" version=\"1.0\">\
             <ssm:MappingEntry source=\"stiffness_kN\" target=\"wall.k\">\
             <ssc:LinearTransformation factor=\"1000\" offset=\"0\"/></ssm:MappingEntry>\
             </ssm:ParameterMapping>"
                .to_owned(),
        );
        let doc = file.parse().unwrap();
        let mapping = read_mapping(&Element::root(&doc, &file.file)).unwrap();
        let raw = RawSet {
            name: "s".into(),
            parameters: vec![
                RawParameter {
                    name: "stiffness_kN".into(),
                    value: Value::Real(2.5),
                    at: String::new(),
                },
                RawParameter {
                    name: "wall.d".into(),
                    value: Value::Real(10.0),
                    at: String::new(),
                },
            ],
        };
        let mapped = apply_mapping(raw, &mapping).unwrap();
        assert_eq!(mapped.parameters[0].name, "wall.k");
        assert_eq!(mapped.parameters[0].value, Value::Real(2500.0));
        assert_eq!(mapped.parameters[1].name, "wall.d");
    }
}
