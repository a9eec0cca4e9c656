//! Parameter assignments `component.variable = value`: read from the command line or a
//! parameter set, checked against the FMUs, set before initialization.

use crate::MasterError;
use crate::fmu::AnyType;
use crate::fmu::{Fmu, Kind};
use fmi_rs::fmi2::types::fmi2Status;
use fmi_rs::model_description::fmi2::Causality;
use fmi_values::{AnyValue, Value};

/// A parameter value before it meets the variable's declared type. Not a second value
/// type: a `--set` text cannot be read until the FMU says the variable's type, so it is
/// kept as text until [`convert`] reads it with the one parser, [`Value::parse`].
#[derive(Clone, Debug, PartialEq)]
pub enum ParamValue {
    /// From the command line: parsed according to the variable's type.
    Text(String),
    Typed(Value),
    /// A String value from a file (an `.ssv`'s `ssv:String`), set as it is.
    String(String),
}

/// One parameter assignment `component.variable = value`.
#[derive(Clone, Debug, PartialEq)]
pub struct Assignment {
    pub component: String,
    pub variable: String,
    pub value: ParamValue,
}

impl Assignment {
    /// Parses `component.variable=value` (the variable itself may contain dots).
    pub fn parse(text: &str) -> Result<Assignment, MasterError> {
        let bad = || {
            MasterError(format!(
                "--set '{text}': expected COMPONENT.VARIABLE=VALUE, e.g. mass.m=2.5"
            ))
        };
        let (name, value) = text.split_once('=').ok_or_else(bad)?;
        let (component, variable) = name.trim().split_once('.').ok_or_else(bad)?;
        if component.is_empty() || variable.is_empty() {
            return Err(bad());
        }
        // The text as given: a String variable takes it whole (spaces, nothing at all),
        // and the reader of numbers ignores the spaces around one.
        Ok(Assignment {
            component: component.to_owned(),
            variable: variable.to_owned(),
            value: ParamValue::Text(value.to_owned()),
        })
    }
}

/// `value` as a value of the variable `what` of type `kind`: the one place where a
/// `--set` text is read (the FMUs through [`apply`], an in-process model of a system
/// through its own configuration), so both accept and refuse the same texts.
pub fn convert(kind: Kind, value: &ParamValue, what: &str) -> Result<Value, MasterError> {
    let mismatch = |v: &dyn std::fmt::Debug| {
        MasterError(format!(
            "{what} is {} but the value {v:?} is not",
            kind.as_str()
        ))
    };
    Ok(match (kind, value) {
        (Kind::Real, ParamValue::Typed(Value::Real(x))) => Value::Real(*x),
        (Kind::Real, ParamValue::Typed(Value::Integer(x))) => Value::Real(f64::from(*x)),
        (Kind::Integer, ParamValue::Typed(Value::Integer(x))) => Value::Integer(*x),
        (Kind::Boolean, ParamValue::Typed(Value::Boolean(x))) => Value::Boolean(*x),
        (_, ParamValue::Typed(v)) => return Err(mismatch(v)),
        (_, ParamValue::String(s)) => return Err(mismatch(s)),
        (_, ParamValue::Text(t)) => Value::parse(t, kind)
            .map_err(|e| MasterError(format!("{what} is {}: {e}", kind.as_str())))?,
    })
}

/// [`convert`] for a variable of any type: a String variable takes a text as it is (a
/// `--set`'s or an `.ssv`'s), and no number.
fn convert_any(kind: AnyType, value: &ParamValue, what: &str) -> Result<AnyValue, MasterError> {
    match (kind, value) {
        (AnyType::Scalar(kind), _) => convert(kind, value, what).map(AnyValue::Scalar),
        (AnyType::String, ParamValue::Text(t) | ParamValue::String(t)) => {
            Ok(AnyValue::String(t.clone()))
        }
        (AnyType::String, ParamValue::Typed(v)) => Err(MasterError(format!(
            "{what} is String but the value {v:?} is not"
        ))),
    }
}

/// Sets the assignments on the loaded FMUs (before initialization), checking each name,
/// causality and type first so that a bad one changes nothing.
pub fn apply(fmus: &[Fmu], assignments: &[Assignment]) -> Result<(), MasterError> {
    let mut resolved = Vec::new();
    for a in assignments {
        let what = format!("`{}.{}`", a.component, a.variable);
        let fmu = fmus.iter().find(|f| f.name == a.component).ok_or_else(|| {
            let names: Vec<&str> = fmus.iter().map(|f| f.name.as_str()).collect();
            MasterError(format!(
                "unknown component '{}' in {what} (components: {})",
                a.component,
                names.join(", ")
            ))
        })?;
        let var = fmu.variable(&a.variable).map_err(|_| {
            MasterError(format!(
                "unknown parameter {what}: {} has no such variable",
                a.component
            ))
        })?;
        if !matches!(var.causality, Causality::Parameter | Causality::Input) {
            return Err(MasterError(format!(
                "{what} has causality {:?}: only parameters and inputs can be set",
                var.causality
            )));
        }
        if var.variability == fmi_rs::model_description::fmi2::Variability::Constant {
            return Err(MasterError(format!(
                "{what} is a constant: its value cannot be set"
            )));
        }
        resolved.push((
            fmu,
            var.value_reference,
            convert_any(var.kind, &a.value, &what)?,
            what,
        ));
    }
    for (fmu, vr, value, what) in resolved {
        let status = match &value {
            AnyValue::Scalar(Value::Real(x)) => fmu.instance.setReal(&[vr], &[*x]),
            AnyValue::Scalar(Value::Integer(x)) => fmu.instance.setInteger(&[vr], &[*x]),
            AnyValue::Scalar(Value::Boolean(x)) => fmu.instance.setBoolean(&[vr], &[i32::from(*x)]),
            // fmi-rs refuses a text with a NUL byte (C strings end there) with fmi2Error.
            AnyValue::String(text) => fmu.instance.setString(&[vr], &[text.as_str()]),
        };
        if status != fmi2Status::Ok {
            return Err(MasterError(format!(
                "setting {what} = {} failed ({status:?}); {} said: {}",
                match &value {
                    AnyValue::Scalar(v) => format!("{v:?}"),
                    AnyValue::String(s) => format!("{s:?}"),
                },
                fmu.name,
                fmu.messages().join(" | ")
            )));
        }
    }
    Ok(())
}
