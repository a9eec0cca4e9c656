//! Reading a parameter set.

use super::{Parameter, ParameterSet, VALUE_TYPES, value_tag};
use crate::SspError;
use crate::schema::{attr, ssc, ssv};
use crate::ssc::read_units;
use crate::xml::Element;
use fmi_values::{AnyType, AnyValue, Type};

/// Reads an `ssv:ParameterSet` element (the root of a `.ssv`, or inline in a binding).
pub(crate) fn read_set(set: &Element) -> Result<ParameterSet, SspError> {
    set.check_root(ssv::PARAMETER_SET)?;
    let mut read = ParameterSet {
        name: set.required(attr::NAME)?.to_owned(),
        description: set.attribute(attr::DESCRIPTION).map(str::to_owned),
        parameters: Vec::new(),
        units: Vec::new(),
        at: set.origin(),
    };
    for child in set.children_among(&[
        ssv::PARAMETERS,
        ssv::ENUMERATIONS,
        ssv::UNITS,
        ssv::ANNOTATIONS,
        ssc::ANNOTATIONS,
    ])? {
        if child.is(ssv::UNITS) {
            read.units = read_units(&child)?;
        } else if child.is(ssv::PARAMETERS) {
            for parameter in child.children_among(&[ssv::PARAMETER])? {
                read.parameters.push(read_parameter(&parameter)?);
            }
        }
    }
    Ok(read)
}

fn read_parameter(parameter: &Element) -> Result<Parameter, SspError> {
    let name = parameter.required(attr::NAME)?.to_owned();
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
    let ty = VALUE_TYPES
        .into_iter()
        .find(|ty| value.name() == value_tag(*ty).name)
        .ok_or_else(|| {
            value.error(format!(
                "parameter '{name}': {} values are not supported (Real, Integer, Boolean and String are)",
                value.name()
            ))
        })?;
    let unit = match ty {
        AnyType::Scalar(Type::Real) => value.attribute(attr::UNIT).map(str::to_owned),
        _ => None,
    };
    let missing = || value.error(format!("has no attribute '{}'", attr::VALUE));
    Ok(Parameter {
        value: match ty {
            // A String's text is its value, white space and all.
            AnyType::String => {
                AnyValue::String(value.attribute(attr::VALUE).ok_or_else(missing)?.to_owned())
            }
            AnyType::Scalar(ty) => value.value(attr::VALUE, ty)?.ok_or_else(missing)?.into(),
        },
        name,
        unit,
        at: parameter.origin(),
    })
}
