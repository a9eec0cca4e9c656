//! The robot's handles of the shared tables point at the variables those tables name.

use super::*;
use fmi_export::Causality;
use fmu_interface::declared_names;

fn causality_of(name: &str) -> Causality {
    variables()
        .into_iter()
        .find(|v| v.name == name)
        .map(|v| v.causality)
        .unwrap_or_else(|| panic!("`{name}` is not declared"))
}

/// Every port of both interface models is an input of the robot, read through the handle
/// of its own name.
#[test]
fn the_interface_models_are_inputs_under_their_port_names() {
    let declared = variables();
    assert_eq!(declared_names(&declared, &LAW.handles()), normal_law::PORTS);
    assert_eq!(
        declared_names(&declared, &TORQUE_MODEL.handles()),
        torque_model::PORTS
    );
    for port in normal_law::PORTS.iter().chain(&torque_model::PORTS) {
        assert_eq!(causality_of(port), Causality::Input, "{port}");
    }
}

#[test]
fn the_arm_is_read_from_its_nine_parameters() {
    assert_eq!(declared_names(&variables(), &ARM.handles()), arm::NAMES);
}
