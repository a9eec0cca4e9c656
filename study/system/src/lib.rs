//! The co-simulated system of docs/model.md §6–7: its three components, the connections
//! between them and the paper's scenarios as parameter sets.
//!
//! The master, the SSP package and the documentation all read these tables; a test checks
//! every name against the FMUs' own variable declarations. Beside them: the registry of the
//! project's FMUs ([`FMUS`]).

mod fmus;
mod scenarios;

use fmu_interface::{normal_law, torque_model};
use ssp_format::Connection;

pub use fmus::{FMUS, FmuEntry, Role, fmu, paper_fmus};
pub use scenarios::{
    Disturbance, Family, Gains, SCENARIOS, Scenario, Setting, Settings, Tool, ToolKind, Wall,
    WallPosition, scenario,
};

/// One FMU instance of the system.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Component {
    /// Instance name in the system (and prefix of its columns in result files).
    pub name: &'static str,
    /// The FMU's modelIdentifier (`<id>.fmu`).
    pub model_identifier: &'static str,
}

/// The components, in the order of docs/model.md §6's evaluation sequence.
pub const COMPONENTS: &[Component] = &[
    Component {
        name: "robot",
        model_identifier: "robot",
    },
    Component {
        name: "environment",
        model_identifier: "environment",
    },
    Component {
        name: "controller",
        model_identifier: "controller",
    },
];

/// The signals of docs/model.md §6: what every master connects.
pub static SIGNALS: &[Connection] = &[
    wire("robot", "tip.x", "environment", "tip.x"),
    wire("robot", "tip.y", "environment", "tip.y"),
    wire("robot", "tip.vx", "environment", "tip.vx"),
    wire("robot", "tip.vy", "environment", "tip.vy"),
    wire("environment", "force.fx", "robot", "contact.fx"),
    wire("environment", "force.fy", "robot", "contact.fy"),
    wire("robot", "q1", "controller", "q1"),
    wire("robot", "q2", "controller", "q2"),
    wire("robot", "qd1", "controller", "qd1"),
    wire("robot", "qd2", "controller", "qd2"),
    wire("robot", "sensor.fx", "controller", "force.fx"),
    wire("robot", "sensor.fy", "controller", "force.fy"),
    wire("controller", "tau1", "robot", "tau1"),
    wire("controller", "tau2", "robot", "tau2"),
];

/// The interface models of docs/model.md §11, from the models' port tables (same names on both
/// sides): the environment's normal law, then the controller's torque model, each to the
/// robot. A master that leaves these out runs the FMUs with held inputs.
pub static INTERFACE_MODELS: &[Connection] = &interface_models();

const INTERFACE_PORTS: usize = normal_law::PORTS.len() + torque_model::PORTS.len();

const fn interface_models() -> [Connection; INTERFACE_PORTS] {
    let mut out = [const { wire("", "", "", "") }; INTERFACE_PORTS];
    let mut i = 0;
    while i < INTERFACE_PORTS {
        let connection = if i < normal_law::PORTS.len() {
            model("environment", normal_law::PORTS[i])
        } else {
            model(
                "controller",
                torque_model::PORTS[i - normal_law::PORTS.len()],
            )
        };
        // `mem::replace`, not an assignment: a const fn cannot drop the placeholder (nothing
        // to drop: its names are borrowed), so it is forgotten.
        std::mem::forget(std::mem::replace(&mut out[i], connection));
        i += 1;
    }
    out
}

/// Every connection of the paper's system: [`SIGNALS`], then [`INTERFACE_MODELS`].
pub fn connections() -> impl Iterator<Item = &'static Connection> + Clone {
    SIGNALS.iter().chain(INTERFACE_MODELS)
}

const fn wire(
    from: &'static str,
    output: &'static str,
    to: &'static str,
    input: &'static str,
) -> Connection {
    Connection::fixed((from, output), (to, input))
}

/// An interface model signal of docs/model.md §11 from `from` to the robot input of the same
/// name.
const fn model(from: &'static str, signal: &'static str) -> Connection {
    wire(from, signal, "robot", signal)
}

/// The communication step of every scenario and of a run without one (s). The interface
/// models of docs/model.md §11 make the answer independent of it down to the statistics'
/// tolerance (the report's step study halves it); with held inputs the fixed runs need
/// steps of about 1e-6 s.
pub const COMMUNICATION_STEP: f64 = fmu_interface::DEFAULT_STEP_SIZE;

/// The grid the result files and the statistics are sampled on (s): docs/model.md §8's 1 ms,
/// whatever the communication step (the step study halves the step, not the grid).
pub const SAMPLE_INTERVAL: f64 = 1e-3;
