//! Parameter sets (`.ssv`, or inline in a binding as `ssv:ParameterSet`): named values of
//! Real, Integer, Boolean and String parameters, with the units a set defines.

mod read;
mod write;

pub(crate) use read::read_set;
pub(crate) use write::set_node;

use crate::schema::{Tag, ssv};
use crate::ssc::Unit;
use crate::{Document, Origin, SspError, xml};
use fmi_values::{AnyType, AnyValue, Type};

/// The types a parameter's value can have.
pub(crate) const VALUE_TYPES: [AnyType; 4] = [
    AnyType::Scalar(Type::Real),
    AnyType::Scalar(Type::Integer),
    AnyType::Scalar(Type::Boolean),
    AnyType::String,
];

/// The element of a parameter's value of type `ty`.
pub(crate) fn value_tag(ty: AnyType) -> Tag {
    match ty {
        AnyType::Scalar(Type::Real) => ssv::REAL,
        AnyType::Scalar(Type::Integer) => ssv::INTEGER,
        AnyType::Scalar(Type::Boolean) => ssv::BOOLEAN,
        AnyType::String => ssv::STRING,
    }
}

/// `ssv:ParameterSet`.
#[derive(Clone, Debug, PartialEq)]
pub struct ParameterSet {
    pub name: String,
    pub description: Option<String>,
    pub parameters: Vec<Parameter>,
    /// The set's own unit definitions (`ssv:Units`).
    pub units: Vec<Unit>,
    pub at: Origin,
}

/// `ssv:Parameter`: a name of the set and its value.
#[derive(Clone, Debug, PartialEq)]
pub struct Parameter {
    pub name: String,
    pub value: AnyValue,
    /// The unit of a Real value as the set gives it (`ssv:Real/@unit`); None for the
    /// other types.
    pub unit: Option<String>,
    pub at: Origin,
}

impl ParameterSet {
    /// Each parameter the set names again after an earlier one: (the first, the later),
    /// in document order. A later value overrides the earlier (the last one wins, as the
    /// parameters are applied in order), which is rarely what the author meant.
    pub fn repeated(&self) -> Vec<(&Parameter, &Parameter)> {
        let mut repeated = Vec::new();
        for (i, later) in self.parameters.iter().enumerate() {
            if let Some(first) = self.parameters[..i].iter().find(|p| p.name == later.name) {
                repeated.push((first, later));
            }
        }
        repeated
    }
}

impl Document for ParameterSet {
    fn from_xml(file: &str, text: &str) -> Result<ParameterSet, SspError> {
        xml::read_root(file, text, read_set)
    }

    fn to_xml(&self) -> String {
        xml::document(&set_node(self, true))
    }
}

#[cfg(test)]
mod tests;
