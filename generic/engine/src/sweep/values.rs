//! The values a system runs with, by `component.variable`: the bases of the maps a sweep
//! file writes without `base`, and of a front end's factors relative to a system.

use crate::ssp::load::LoadedSsp;
use crate::system::ParamValue;
use fmi_rs::model_description::fmi2::VariableType;
use fmi_values::Value;
use std::collections::BTreeMap;

/// A typed value as a number (a Boolean as 0 or 1).
pub fn number(v: &Value) -> f64 {
    match *v {
        Value::Real(x) => x,
        Value::Integer(i) => f64::from(i),
        Value::Boolean(b) => f64::from(u8::from(b)),
    }
}

/// The start value of every Real and Integer variable of the loaded FMUs, then the
/// system's parameter bindings over them (what the FMUs are initialized with).
pub fn of_loaded(loaded: &LoadedSsp) -> BTreeMap<String, f64> {
    let mut values = BTreeMap::new();
    for fmu in &loaded.system.fmus {
        for v in &fmu.model_description.modelVariables {
            let start = match &v.variableType {
                VariableType::Real { start, .. } | VariableType::Integer { start, .. } => {
                    start.as_deref().and_then(|s| s.trim().parse::<f64>().ok())
                }
                _ => None,
            };
            if let Some(x) = start {
                values.insert(format!("{}.{}", fmu.name, v.name), x);
            }
        }
    }
    for a in &loaded.assignments {
        let x = match &a.value {
            ParamValue::Typed(v) => Some(number(v)),
            ParamValue::Text(t) => t.parse::<f64>().ok(),
            ParamValue::String(_) => None,
        };
        if let Some(x) = x {
            values.insert(format!("{}.{}", a.component, a.variable), x);
        }
    }
    values
}
