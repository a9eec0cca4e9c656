//! The controller's handles of the shared tables point at the variables those tables name.

use super::*;
use fmi_export::Causality;
use fmu_interface::declared_names;

/// Every port of the torque model is an output of the controller, written through the
/// handle of its own name.
#[test]
fn the_torque_model_is_published_under_its_port_names() {
    let declared = variables();
    assert_eq!(
        declared_names(&declared, &TORQUE_MODEL.handles()),
        torque_model::PORTS
    );
    for port in torque_model::PORTS {
        let v = declared.iter().find(|v| v.name == port).expect(port);
        assert_eq!(v.causality, Causality::Output, "{port}");
    }
}

#[test]
fn the_model_of_the_arm_is_read_from_its_nine_parameters() {
    let prefixed: Vec<String> = arm::NAMES.iter().map(|n| format!("model.{n}")).collect();
    assert_eq!(declared_names(&variables(), &ARM.handles()), prefixed);
}
