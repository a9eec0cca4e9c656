//! A sweep checked against the system it runs before any run: every parameter it sets is
//! declared and takes its values, every signal it reads (its metrics', its stop's) is
//! recorded.

use super::model::{Factor, Level, Levels, Sweep};
use super::values;
use crate::MasterError;
use crate::ssp::load::LoadedSsp;
use crate::system::System;
use fmi_rs::model_description::fmi2::{Causality, ScalarVariable, VariableType};

/// The declaration of a parameter the sweep sets: the component and the variable exist,
/// and it is a parameter. `what` names the factor (or the repeats) in a refusal.
fn declared<'a>(
    sweep: &Sweep,
    system: &'a System,
    what: &str,
    component: &str,
    variable: &str,
) -> Result<&'a ScalarVariable, MasterError> {
    let bad = |message: String| {
        MasterError(format!(
            "{}: {what} '{component}.{variable}': {message}",
            sweep.file.display()
        ))
    };
    let fmu = system
        .fmus
        .iter()
        .find(|f| f.name == component)
        .ok_or_else(|| {
            let names: Vec<&str> = system.fmus.iter().map(|f| f.name.as_str()).collect();
            bad(format!(
                "the system has no component '{component}' (components: {})",
                names.join(", ")
            ))
        })?;
    let v = fmu
        .model_description
        .modelVariables
        .iter()
        .find(|v| v.name == variable)
        .ok_or_else(|| bad(format!("the {component} FMU has no variable '{variable}'")))?;
    if v.causality != Causality::Parameter {
        return Err(bad(format!(
            "it is a variable of causality {:?}; a sweep sets parameters",
            v.causality
        )));
    }
    Ok(v)
}

/// Checks the values a sweep gives a declared parameter, each `(level, value)`: every value
/// has its type and lies within its declared bounds.
fn check_values(
    sweep: &Sweep,
    what: &str,
    name: &str,
    v: &ScalarVariable,
    values: &[(Level, Level)],
    range: bool,
) -> Result<(), MasterError> {
    let bad = |message: String| {
        MasterError(format!(
            "{}: {what} '{name}': {message}",
            sweep.file.display()
        ))
    };
    // A mapped value is named with the level it comes from.
    let shown = |l: Level| match l {
        Level::Number(x) => x.to_string(),
        Level::Boolean(b) => b.to_string(),
    };
    let value = |level: Level, value: Level| {
        if level == value {
            format!("level {}", shown(level))
        } else {
            format!("value {} (of level {})", shown(value), shown(level))
        }
    };
    let bound = |b: &Option<String>| b.as_deref().and_then(|s| s.trim().parse::<f64>().ok());
    let (integer, min, max) = match &v.variableType {
        VariableType::Real { min, max, .. } => (false, bound(min), bound(max)),
        VariableType::Integer { min, max, .. } => (true, bound(min), bound(max)),
        VariableType::Boolean { .. } => {
            return match values.iter().find(|(_, x)| !matches!(x, Level::Boolean(_))) {
                Some(&(l, x)) => Err(bad(format!(
                    "{} is not a boolean (it is a Boolean parameter)",
                    value(l, x)
                ))),
                None => Ok(()),
            };
        }
        other => return Err(bad(format!("a {} parameter cannot be swept", other.name()))),
    };
    if integer && range {
        return Err(bad(
            "an Integer parameter takes 'levels', not a 'range'".into()
        ));
    }
    for &(level, x) in values {
        let Level::Number(n) = x else {
            return Err(bad(format!(
                "{} is a boolean; it is a number parameter",
                value(level, x)
            )));
        };
        if integer && n.fract() != 0.0 {
            return Err(bad(format!(
                "{} is not an integer (it is an Integer parameter)",
                value(level, x)
            )));
        }
        if integer && !(f64::from(i32::MIN)..=f64::from(i32::MAX)).contains(&n) {
            return Err(bad(format!(
                "{} is outside the Int32 range (-2147483648 to 2147483647) of an Integer \
                 parameter",
                value(level, x)
            )));
        }
        if let Some(min) = min
            && n < min
        {
            return Err(bad(format!(
                "{} is below its declared min {min}",
                value(level, x)
            )));
        }
        if let Some(max) = max
            && n > max
        {
            return Err(bad(format!(
                "{} is above its declared max {max}",
                value(level, x)
            )));
        }
    }
    Ok(())
}

/// How a refusal names a factor's parameter: the factor's own name for a factor of one
/// parameter set to the level, else the factor and its `set`.
fn what(factor: &Factor) -> String {
    if factor.is_plain() {
        "factor".to_owned()
    } else {
        format!("factor '{}': set", factor.name)
    }
}

/// Checks that every parameter `factor` sets is declared, and that a factor of several
/// parameters is not also named as one of the system's parameters.
fn check_declared(sweep: &Sweep, system: &System, factor: &Factor) -> Result<(), MasterError> {
    for target in &factor.targets {
        declared(
            sweep,
            system,
            &what(factor),
            &target.component,
            &target.variable,
        )?;
    }
    if !factor.is_plain()
        && let Some((c, v)) = factor.name.split_once('.')
        && system.fmus.iter().any(|f| {
            f.name == c
                && f.model_description
                    .modelVariables
                    .iter()
                    .any(|x| x.name == v)
        })
    {
        return Err(MasterError(format!(
            "{}: factor '{}': 'name' is a variable of the system and the factor has 'set': \
             with 'set', 'name' is the column of the level only; give the factor another \
             name, and the parameter a [[factor.set]]",
            sweep.file.display(),
            factor.name
        )));
    }
    Ok(())
}

/// Checks every value `factor` gives its parameters (its bases put in).
fn check_factor(sweep: &Sweep, system: &System, factor: &Factor) -> Result<(), MasterError> {
    let (levels, range) = match &factor.levels {
        Levels::List(levels) => (levels.clone(), false),
        Levels::Range { low, high, .. } => (vec![Level::Number(*low), Level::Number(*high)], true),
    };
    for target in &factor.targets {
        let what = what(factor);
        let v = declared(sweep, system, &what, &target.component, &target.variable)?;
        let values = levels
            .iter()
            .map(|&l| Ok((l, target.map.value(l)?)))
            .collect::<Result<Vec<(Level, Level)>, MasterError>>()?;
        check_values(sweep, &what, &target.name(), v, &values, range)?;
    }
    Ok(())
}

/// Refuses a signal that the system does not record, naming what reads it (`what`: "metric
/// 'x'", "stop_after") and listing what the component records.
fn recorded(sweep: &Sweep, system: &System, what: &str, signal: &str) -> Result<(), MasterError> {
    if system.headers().iter().any(|h| h == signal) {
        return Ok(());
    }
    let component = signal.split_once('.').map_or(signal, |(c, _)| c);
    let prefix = format!("{component}.");
    let of_component: Vec<&str> = system
        .headers()
        .iter()
        .filter(|h| h.starts_with(&prefix))
        .map(String::as_str)
        .collect();
    let known = if of_component.is_empty() {
        let names: Vec<&str> = system.fmus.iter().map(|f| f.name.as_str()).collect();
        format!(
            "the system has no component '{component}' (components: {})",
            names.join(", ")
        )
    } else {
        format!("{component} records {}", of_component.join(", "))
    };
    Err(MasterError(format!(
        "{}: {what}: signal '{signal}' is not a recorded output of the system: {known}",
        sweep.file.display()
    )))
}

/// Checks `sweep` against its loaded system and gives it back with its maps' bases put in
/// ([`Sweep::with_bases`]): the sweep that runs.
pub(crate) fn check_loaded(sweep: &Sweep, first: &LoadedSsp) -> Result<Sweep, MasterError> {
    for factor in &sweep.factors {
        check_declared(sweep, &first.system, factor)?;
    }
    let sweep = sweep.with_bases(&values::of_loaded(first))?;
    for factor in &sweep.factors {
        check_factor(&sweep, &first.system, factor)?;
    }
    if let Some(rep) = &sweep.repeats {
        let seeds: Vec<(Level, Level)> = rep
            .seeds
            .iter()
            .map(|&s| (Level::Number(s as f64), Level::Number(s as f64)))
            .collect();
        let what = "repeats.parameter";
        let v = declared(&sweep, &first.system, what, &rep.component, &rep.variable)?;
        let name = format!("{}.{}", rep.component, rep.variable);
        check_values(&sweep, what, &name, v, &seeds, false)?;
    }
    for metric in &sweep.metrics {
        for signal in metric.signals() {
            recorded(
                &sweep,
                &first.system,
                &format!("metric '{}'", metric.name),
                signal,
            )?;
        }
    }
    if let Some(stop) = &sweep.stop_after {
        recorded(&sweep, &first.system, "stop_after", &stop.signal)?;
    }
    Ok(sweep)
}
