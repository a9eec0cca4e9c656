//! The paper's system as one in-process loop (no FMI), configured by exactly the code that
//! configures the FMUs: a scenario's settings go through each model's own `configure`.

use crate::MasterError;
use crate::system::{Assignment, ParamValue};
use contact_physics::plant::PlantState;
use contact_physics::system::{Monolithic, SystemParams};
use fmi_export::{Model, Values, VarType, Variable};
use fmu_packer::system::Value;

fn values_for<M: Model>(
    component: &str,
    assignments: &[Assignment],
) -> Result<Values, MasterError> {
    let variables: Vec<Variable> = M::variables();
    let mut values = Values::from_starts(&variables);
    for a in assignments.iter().filter(|a| a.component == component) {
        let v = variables
            .iter()
            .find(|v| v.name == a.variable)
            .ok_or_else(|| {
                MasterError(format!("unknown parameter `{component}.{}`", a.variable))
            })?;
        let slot = v.value_reference as usize;
        let text = |t: &str| {
            MasterError(format!(
                "`{component}.{}` = '{t}': not a {}",
                a.variable,
                v.var_type.as_str()
            ))
        };
        match (&a.value, v.var_type) {
            (ParamValue::Typed(Value::Real(x)), VarType::Real) => values.reals[slot] = *x,
            (ParamValue::Typed(Value::Integer(x)), VarType::Real) => {
                values.reals[slot] = f64::from(*x)
            }
            (ParamValue::Typed(Value::Integer(x)), VarType::Integer) => values.integers[slot] = *x,
            (ParamValue::Typed(Value::Boolean(x)), VarType::Boolean) => values.booleans[slot] = *x,
            (ParamValue::Text(t), VarType::Real) => {
                values.reals[slot] = t.parse().map_err(|_| text(t))?
            }
            (ParamValue::Text(t), VarType::Integer) => {
                values.integers[slot] = t.parse().map_err(|_| text(t))?
            }
            (ParamValue::Text(t), VarType::Boolean) => {
                values.booleans[slot] = matches!(t.as_str(), "true" | "1")
            }
            (other, _) => {
                return Err(MasterError(format!(
                    "`{component}.{}` is {} but got {other:?}",
                    a.variable,
                    v.var_type.as_str()
                )));
            }
        }
    }
    Ok(values)
}

/// The closed loop the assignments describe, at its initial state.
pub fn system(assignments: &[Assignment]) -> Result<Monolithic, MasterError> {
    let err = |e: fmi_export::ModelError| MasterError(e.0);
    let robot_values = values_for::<robot::Robot>("robot", assignments)?;
    let robot = robot::Robot::configure(&robot_values).map_err(err)?;
    let controller = controller::Controller::configure(&values_for::<controller::Controller>(
        "controller",
        assignments,
    )?)
    .map_err(err)?;
    let environment = environment::Environment::configure(&values_for::<environment::Environment>(
        "environment",
        assignments,
    )?)
    .map_err(err)?;
    let params = SystemParams {
        plant: *robot.params(),
        controller: *controller.params(),
        reference: *controller.reference(),
        environment: *environment.params(),
        max_substep: robot.max_substep(),
        tolerance: robot.tolerance(),
        min_dwell: robot.min_dwell(),
    };
    let initial: PlantState = robot::Robot::initial_state(&robot_values);
    Ok(Monolithic::new(params, initial))
}
