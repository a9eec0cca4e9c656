//! The environment's handles of the shared table point at the variables it names.

use super::*;
use fmi_export::Causality;
use fmu_interface::declared_names;

/// Every port of the normal law is an output of the environment, written through the
/// handle of its own name.
#[test]
fn the_normal_law_is_published_under_its_port_names() {
    let declared = variables();
    assert_eq!(declared_names(&declared, &LAW.handles()), normal_law::PORTS);
    for port in normal_law::PORTS {
        let v = declared.iter().find(|v| v.name == port).expect(port);
        assert_eq!(v.causality, Causality::Output, "{port}");
    }
}
