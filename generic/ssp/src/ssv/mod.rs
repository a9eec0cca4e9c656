//! Parameter sets (`.ssv`, or inline in a binding as `ssv:ParameterSet`): named values of
//! Real, Integer and Boolean parameters, with the units a set defines.

mod read;
mod write;

pub(crate) use read::read_set;
pub(crate) use write::set_node;

use crate::schema::{Tag, ssv};
use crate::ssc::Unit;
use crate::{Document, Origin, SspError, xml};
use fmi_values::{Type, Value};

/// The types a parameter's value can have.
pub(crate) const VALUE_TYPES: [Type; 3] = [Type::Real, Type::Integer, Type::Boolean];

/// The element of a parameter's value of type `ty`.
pub(crate) fn value_tag(ty: Type) -> Tag {
    match ty {
        Type::Real => ssv::REAL,
        Type::Integer => ssv::INTEGER,
        Type::Boolean => ssv::BOOLEAN,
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
    pub value: Value,
    /// The unit of a Real value as the set gives it (`ssv:Real/@unit`); None for the
    /// other types.
    pub unit: Option<String>,
    pub at: Origin,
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
