//! The system as an SSP 1.0 package (System Structure and Parameterization, Modelica
//! Association): `SystemStructure.ssd` with the three FMU components, their connectors and
//! the connections of docs/model.md §6, the three FMUs under `resources/`, and one `.ssv`
//! parameter set per scenario of docs/model.md §7.
//!
//! Everything written comes from [`contact_system`] (components, connections, scenarios) and
//! from the FMUs' own variable declarations (connector types, units, causalities); the
//! packer refuses a name that the declarations do not have ([`check_system`]). The model
//! of the documents and their XML are `ssp_format`'s.
//!
//! Conventions, chosen so that FMPy (`fmpy.ssp`) and OMSimulator read the file:
//! - One `ssd:ParameterBinding` on the system, whose `.ssv` names parameters hierarchically
//!   as `<component>.<variable>` (SSP 1.0, ParameterBinding: "for systems the names in the
//!   parameter source must match the hierarchical names"), e.g. `robot.tool.kind`.
//! - Component connectors: the connected inputs only (FMPy's `get_connections` cannot
//!   handle an unconnected input connector), every output, and the parameters that some
//!   scenario sets.
//! - The communication step (1e-3 s, the FMUs' default) in the OMSimulator annotation
//!   `oms:FixedStepMaster` of the system: SSP 1.0 itself has no step size.

mod archive;
mod declarations;
mod structure;

pub use archive::write_ssp;
pub use declarations::{check_system, declarations};
pub use structure::{parameter_set, system_structure};

use contact_system::Component;

/// File name of the package `package()` writes.
pub const SSP_FILE: &str = "robot-contact.ssp";
/// Name of the system structure and of its system: a plain identifier, since tools take
/// it as one (OMSimulator refuses a model named `robot-contact`: "not a valid ident").
pub const SYSTEM_NAME: &str = "robot_contact";
/// The scenario the `.ssd` binds unless the caller chooses another.
pub const DEFAULT_SCENARIO: &str = "fixed-spring-damper";

/// Path of the `.ssv` of `scenario` inside the archive.
pub fn parameter_set_path(scenario: &str) -> String {
    format!("resources/{scenario}.ssv")
}

/// Path of the FMU of `component` inside the archive.
pub fn component_source(component: &Component) -> String {
    format!("resources/{}.fmu", component.model_identifier)
}

#[cfg(test)]
mod tests;
