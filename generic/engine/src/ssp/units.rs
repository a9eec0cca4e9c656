//! A parameter value of a `.ssv` given in a unit, converted to the unit its FMU variable
//! has (SSP 1.0's unit conversion): through the set's `ssv:Units` definition of the
//! given unit and the FMU's `UnitDefinitions` entry of the variable's (or one of that
//! unit's `DisplayUnit`s, such as `mm` of `m`), refused when the two are not of the same
//! base units. A value whose unit or variable's unit is not defined is set as it is.

use crate::MasterError;
use crate::fmu::Fmu;
use fmi_rs::model_description::Unit as FmiUnit;
use fmi_values::{AnyValue, Value};
use ssp_format::ssc::Unit;
use ssp_format::ssv::Parameter;

/// The FMU's definition of its unit `name`, as an SSP unit.
fn defined(fmu: &Fmu, name: &str) -> Option<Unit> {
    let unit: &FmiUnit = fmu
        .model_description
        .unitDefintions
        .iter()
        .find(|u| u.name == name)?;
    let b = unit.baseUnit.as_ref()?;
    Some(Unit {
        factor: b.factor,
        offset: b.offset,
        ..Unit::si(name, [b.kg, b.m, b.s, b.A, b.K, b.mol, b.cd, b.rad])
    })
}

/// The value `p` sets on `variable` of `fmu`, in the variable's unit; `units` are the
/// set's own unit definitions. Only a Real with a unit is converted.
pub fn in_variable_unit(
    fmu: &Fmu,
    variable: &str,
    p: &Parameter,
    units: &[Unit],
) -> Result<AnyValue, MasterError> {
    let (Some(given), AnyValue::Scalar(Value::Real(x))) = (p.unit.as_deref(), &p.value) else {
        return Ok(p.value.clone());
    };
    let x = *x;
    let Some(declared) = fmu
        .model_description
        .modelVariables
        .iter()
        .find(|v| v.name == variable)
        .and_then(|v| fmu.model_description.get_unit(v))
    else {
        return Ok(p.value.clone());
    };
    if given == declared {
        return Ok(p.value.clone());
    }
    let Some(to) = defined(fmu, declared) else {
        return Ok(p.value.clone());
    };
    // A display unit of the variable's unit: display = factor · value + offset.
    let display = fmu
        .model_description
        .unitDefintions
        .iter()
        .find(|u| u.name == declared)
        .and_then(|u| u.displayUnits.iter().find(|d| d.name == given));
    let from = match (units.iter().find(|u| u.name == given), display) {
        (Some(from), _) => from.clone(),
        (None, Some(d)) if !d.inverse && d.factor != 0.0 => {
            return Ok(AnyValue::Scalar(Value::Real((x - d.offset) / d.factor)));
        }
        _ => return Ok(p.value.clone()),
    };
    let converted = from.conversion_to(&to).map_err(|e| {
        MasterError(format!(
            "{}: parameter '{}' = {x} {given}: {e}, the unit of {}'s variable '{variable}' \
             (refused: a value of another quantity)",
            p.at, p.name, fmu.name
        ))
    })?;
    Ok(AnyValue::Scalar(Value::Real(converted.apply(x))))
}
