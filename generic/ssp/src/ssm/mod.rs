//! Parameter mappings (`.ssm`, or inline in a binding as `ssm:ParameterMapping`): which
//! name of a parameter set sets which parameter, through which linear transformation.

mod read;
mod write;

pub(crate) use read::read_mapping;
pub(crate) use write::mapping_node;

use crate::ssv::{Parameter, ParameterSet};
use crate::{Affine, Document, Origin, SspError, xml};
use fmi_values::{AnyValue, Value};

/// `ssm:ParameterMapping`.
#[derive(Clone, Debug, PartialEq)]
pub struct ParameterMapping {
    pub entries: Vec<MappingEntry>,
    pub at: Origin,
}

/// `ssm:MappingEntry`: the set's name `source` sets the parameter `target`, a Real value
/// through `transformation`.
#[derive(Clone, Debug, PartialEq)]
pub struct MappingEntry {
    pub source: String,
    pub target: String,
    pub transformation: Option<Affine>,
    pub at: Origin,
}

impl ParameterMapping {
    /// `set` with the mapping applied: a mapped name takes its target name (and a Real its
    /// transformation); a name the mapping does not mention is kept, as SSP 1.0 prescribes.
    pub fn apply(&self, set: ParameterSet) -> Result<ParameterSet, SspError> {
        let mut parameters = Vec::new();
        for p in set.parameters {
            let Some(m) = self.entries.iter().find(|m| m.source == p.name) else {
                parameters.push(p);
                continue;
            };
            let value = match (m.transformation, p.value) {
                (None, v) => v,
                (Some(t), AnyValue::Scalar(Value::Real(x))) => Value::Real(t.apply(x)).into(),
                (Some(_), other) => {
                    return Err(SspError(format!(
                        "{}: mapping entry '{}' -> '{}' has a linear transformation, but the value ({}: {other:?}) is not Real",
                        m.at, m.source, m.target, p.at
                    )));
                }
            };
            parameters.push(Parameter {
                name: m.target.clone(),
                value,
                at: Origin {
                    mapped_at: Some(Box::new(m.at.clone())),
                    ..p.at
                },
                ..p
            });
        }
        Ok(ParameterSet { parameters, ..set })
    }
}

impl Document for ParameterMapping {
    fn from_xml(file: &str, text: &str) -> Result<ParameterMapping, SspError> {
        xml::read_root(file, text, read_mapping)
    }

    fn to_xml(&self) -> String {
        xml::document(&mapping_node(self, true))
    }
}

#[cfg(test)]
mod tests;
