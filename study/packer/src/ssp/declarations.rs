//! The FMUs' declarations, and the check of the study's tables against them.

use crate::PackError;
use contact_system::{COMPONENTS, Component, SCENARIOS, connections};
use fmi_export::{Causality, Variable};
use fmi_values::Value;

/// The variable declarations of the FMU whose modelIdentifier is `model_identifier`: any
/// FMU of the registry, test-only ones included (a system may put one in a component's
/// place).
pub fn declarations(model_identifier: &str) -> Result<Vec<Variable>, PackError> {
    crate::model(model_identifier)
        .map(|m| (m.variables)())
        .ok_or_else(|| {
            PackError(format!(
                "no FMU has the modelIdentifier '{model_identifier}'"
            ))
        })
}

/// The component of the system named `name`.
pub(super) fn component(name: &str) -> Result<&'static Component, PackError> {
    COMPONENTS
        .iter()
        .find(|c| c.name == name)
        .ok_or_else(|| PackError(format!("no component of the system is named '{name}'")))
}

/// The declaration of `name` among `component`'s.
pub(super) fn find<'v>(
    declarations: &'v [Variable],
    component: &str,
    name: &str,
) -> Result<&'v Variable, PackError> {
    declarations
        .iter()
        .find(|v| v.name == name)
        .ok_or_else(|| PackError(format!("{component} declares no variable '{name}'")))
}

/// Checks the system's tables against the FMUs' declarations: every connection goes from an
/// output to an input of the same type, every scenario setting names a parameter of its
/// value's type, and every value is finite.
pub fn check_system() -> Result<(), PackError> {
    for connection in connections() {
        let (from, output) = (&*connection.from.0, &*connection.from.1);
        let (to, input) = (&*connection.to.0, &*connection.to.1);
        let from_declarations = declarations(component(from)?.model_identifier)?;
        let to_declarations = declarations(component(to)?.model_identifier)?;
        let source = find(&from_declarations, from, output)?;
        let target = find(&to_declarations, to, input)?;
        if source.causality != Causality::Output || target.causality != Causality::Input {
            return Err(PackError(format!(
                "connection {from}.{output} -> {to}.{input}: goes from a {} to a {} \
                 (must be output -> input)",
                source.causality.as_str(),
                target.causality.as_str()
            )));
        }
        if source.var_type != target.var_type {
            return Err(PackError(format!(
                "connection {from}.{output} -> {to}.{input}: connects a {} to a {}",
                source.var_type.as_str(),
                target.var_type.as_str()
            )));
        }
    }
    for scenario in SCENARIOS {
        for setting in &scenario.settings() {
            let declarations = declarations(component(setting.component)?.model_identifier)?;
            let variable = find(&declarations, setting.component, setting.name)?;
            let at = || {
                format!(
                    "scenario {}: {}.{}",
                    scenario.name, setting.component, setting.name
                )
            };
            if variable.causality != Causality::Parameter {
                return Err(PackError(format!(
                    "{}: is a {}, not a parameter",
                    at(),
                    variable.causality.as_str()
                )));
            }
            if variable.var_type != setting.value.ty() {
                return Err(PackError(format!(
                    "{}: is a {}, the scenario gives a {}",
                    at(),
                    variable.var_type.as_str(),
                    setting.value.ty().as_str()
                )));
            }
            if let Value::Real(x) = setting.value
                && !x.is_finite()
            {
                return Err(PackError(format!("{}: value {x} is not finite", at())));
            }
        }
    }
    Ok(())
}
