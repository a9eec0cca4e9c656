//! The paper's system as one in-process loop (no FMI), configured by exactly the code that
//! configures the FMUs: a scenario's settings go through the export layer's
//! `fmi_export::configure`, the declared bounds and then each model's own `configure`.

use contact_physics::plant::PlantState;
use contact_physics::system::{Monolithic, SystemParams};
use cosim_engine::MasterError;
use cosim_engine::system::{Assignment, convert};
use fmi_export::{Model, Values, Variable};
use fmi_values::Value;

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
        match convert(
            v.var_type,
            &a.value,
            &format!("`{component}.{}`", a.variable),
        )? {
            Value::Real(x) => values.reals[slot] = x,
            Value::Integer(x) => values.integers[slot] = x,
            Value::Boolean(x) => values.booleans[slot] = x,
        }
    }
    Ok(values)
}

/// The closed loop the assignments describe, at its initial state.
pub fn system(assignments: &[Assignment]) -> Result<Monolithic, MasterError> {
    let err = |e: fmi_export::ModelError| MasterError(e.0);
    let robot_values = values_for::<fmu_robot::Robot>("robot", assignments)?;
    let robot = fmi_export::configure::<fmu_robot::Robot>(&robot_values).map_err(err)?;
    let controller =
        fmi_export::configure::<fmu_controller::Controller>(&values_for::<
            fmu_controller::Controller,
        >("controller", assignments)?)
        .map_err(err)?;
    let environment = fmi_export::configure::<fmu_environment::Environment>(&values_for::<
        fmu_environment::Environment,
    >(
        "environment",
        assignments,
    )?)
    .map_err(err)?;
    // The one-ODE loop is continuous: what samples a signal is the FMUs' alone.
    if robot.has_sampled_sensor() {
        return Err(MasterError(
            "the reference loop does not model a sampled force sensor (robot.sensor.noise.std, sensor.filter.tau or sensor.delay set): run the FMUs instead".into(),
        ));
    }
    if controller.is_sampled() {
        return Err(MasterError(
            "the reference loop does not model a digital controller (controller.sample.period > 0): run the FMUs instead".into(),
        ));
    }
    let params = SystemParams {
        plant: *robot.params(),
        controller: *controller.params(),
        reference: *controller.reference(),
        environment: *environment.params(),
        max_substep: robot.max_substep(),
        tolerance: robot.tolerance(),
        min_dwell: robot.min_dwell(),
    };
    let initial: PlantState = fmu_robot::Robot::initial_state(&robot_values);
    Ok(Monolithic::new(params, initial))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The monolithic loop reads `--set` texts with the master's own parser: what the FMUs
    /// refuse, it refuses with the same message.
    #[test]
    fn set_texts_are_read_as_the_fmus_read_them() {
        let set = |text: &str| system(&[Assignment::parse(text).unwrap()]).err();
        assert_eq!(
            set("environment.disturbance.enabled=yes").map(|e| e.0),
            Some(
                "`environment.disturbance.enabled` is Boolean: 'yes' is not true, false, 1 or 0"
                    .to_owned()
            )
        );
        assert_eq!(
            set("robot.tool.k=nan").map(|e| e.0),
            Some("`robot.tool.k` is Real: 'nan' is not a finite number".to_owned())
        );
        assert_eq!(set("environment.disturbance.enabled=1"), None);
        assert_eq!(set("robot.tool.k=2e4"), None);
    }

    /// What the loop does not model is refused, never ignored; the actuator lag it models.
    #[test]
    fn sampled_signals_are_refused_and_the_actuator_lag_is_modelled() {
        let set = |text: &str| system(&[Assignment::parse(text).unwrap()]);
        for (text, names) in [
            ("robot.sensor.noise.std=0.1", "sampled force sensor"),
            ("robot.sensor.delay=1e-3", "sampled force sensor"),
            ("controller.sample.period=1e-3", "digital controller"),
        ] {
            let e = set(text).err().map(|e| e.0).unwrap_or_default();
            assert!(e.contains(names), "{text}: {e}");
        }
        let lagged = set("robot.actuator.lag=5e-3").unwrap();
        assert!(lagged.params.plant.has_actuator_lag());
        // It starts settled on the first command.
        let tau = lagged.signals().control.tau;
        assert_eq!(lagged.state.tau, lagged.params.plant.applied_torque(tau));
    }
}
