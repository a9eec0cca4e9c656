//! The co-simulated system of MODEL.md §6–7: its three components, the connections
//! between them and the paper's scenarios as parameter sets.
//!
//! The master, the SSP package and the documentation all read these tables; a test checks
//! every name against the FMUs' own variable declarations.

/// One FMU instance of the system.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Component {
    /// Instance name in the system (and prefix of its columns in result files).
    pub name: &'static str,
    /// The FMU's modelIdentifier (`<id>.fmu`).
    pub model_identifier: &'static str,
}

/// The components, in the order of MODEL.md §6's evaluation sequence.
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

/// One connection: an output of one component feeds an input of another.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Connection {
    pub from: (&'static str, &'static str),
    pub to: (&'static str, &'static str),
    /// Whether it carries an interface model (MODEL.md §11) rather than a value of §6:
    /// a master that leaves these out runs the FMUs with held inputs.
    pub interface_model: bool,
}

const fn wire(
    from: &'static str,
    output: &'static str,
    to: &'static str,
    input: &'static str,
) -> Connection {
    Connection {
        from: (from, output),
        to: (to, input),
        interface_model: false,
    }
}

/// MODEL.md §6, then the interface models of §11 (same names on both sides).
pub const CONNECTIONS: &[Connection] = &[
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
    model("environment", "law.valid"),
    model("environment", "law.x"),
    model("environment", "law.c0"),
    model("environment", "law.k"),
    model("environment", "law.d"),
    model("environment", "law.offset"),
    model("environment", "law.offsetRate"),
    model("environment", "law.offsetGated"),
    model("environment", "law.mu"),
    model("environment", "law.vEps"),
    model("controller", "torqueModel.valid"),
    model("controller", "tau1.c0"),
    model("controller", "dtau1.dq1"),
    model("controller", "dtau1.dq2"),
    model("controller", "dtau1.dqd1"),
    model("controller", "dtau1.dqd2"),
    model("controller", "dtau1.dfx"),
    model("controller", "dtau1.dfy"),
    model("controller", "dtau1.dt"),
    model("controller", "tau2.c0"),
    model("controller", "dtau2.dq1"),
    model("controller", "dtau2.dq2"),
    model("controller", "dtau2.dqd1"),
    model("controller", "dtau2.dqd2"),
    model("controller", "dtau2.dfx"),
    model("controller", "dtau2.dfy"),
    model("controller", "dtau2.dt"),
];

/// An interface model signal of MODEL.md §11 from `from` to the robot input of the same
/// name.
const fn model(from: &'static str, signal: &'static str) -> Connection {
    Connection {
        interface_model: true,
        ..wire(from, signal, "robot", signal)
    }
}

/// The communication step of every scenario and of a run without one (s). The interface
/// models of MODEL.md §11 make the answer independent of it down to the statistics'
/// tolerance (the report's step study halves it); with held inputs the fixed runs need
/// steps of about 1e-6 s.
pub const COMMUNICATION_STEP: f64 = 1e-3;

/// A parameter value as given to an FMU.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Value {
    Real(f64),
    Integer(i32),
    Boolean(bool),
}

/// One parameter assignment of a scenario.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Setting {
    pub component: &'static str,
    pub name: &'static str,
    pub value: Value,
}

const fn real(component: &'static str, name: &'static str, x: f64) -> Setting {
    Setting {
        component,
        name,
        value: Value::Real(x),
    }
}

const fn integer(component: &'static str, name: &'static str, x: i32) -> Setting {
    Setting {
        component,
        name,
        value: Value::Integer(x),
    }
}

const fn boolean(component: &'static str, name: &'static str, x: bool) -> Setting {
    Setting {
        component,
        name,
        value: Value::Boolean(x),
    }
}

/// The environment family of a scenario (the paper's fixed and variable cases).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Family {
    Fixed,
    Variable,
    VariablePublishedGains,
}

/// One of the paper's runs (MODEL.md §7).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scenario {
    pub name: &'static str,
    pub family: Family,
    /// 0 rigid, 1 spring, 2 spring-damper.
    pub tool_kind: i32,
    pub stop_time: f64,
    pub settings: &'static [Setting],
}

/// Settings every scenario shares: Kelvin-Voigt wall of Table III and the fixed gains.
const KELVIN_VOIGT: [Setting; 3] = [
    integer("environment", "wall.model", 2),
    real("environment", "wall.k", 1e6),
    real("environment", "wall.d", 1e2),
];

macro_rules! settings {
    ($($s:expr),* $(,)?) => { &[$($s),*] };
}

const fn fixed_gains() -> [Setting; 4] {
    [
        real("controller", "gain.kTP", 1e3),
        real("controller", "gain.kTV", 1e2),
        real("controller", "gain.kNP", 1e7),
        real("controller", "gain.kNV", 1e3),
    ]
}

const fn published_variable_gains() -> [Setting; 4] {
    [
        real("controller", "gain.kTP", 1e3),
        real("controller", "gain.kTV", 1e2),
        real("controller", "gain.kNP", 1e1),
        real("controller", "gain.kNV", 1e-2),
    ]
}

const DISTURBANCE: [Setting; 6] = [
    boolean("environment", "disturbance.enabled", true),
    real("environment", "disturbance.A", 10.0),
    real("environment", "disturbance.B", 50.0),
    real("environment", "disturbance.T", 22.0),
    real("environment", "disturbance.phi", 0.0),
    integer("environment", "disturbance.gating", 0),
];

const NO_DISTURBANCE: [Setting; 1] = [boolean("environment", "disturbance.enabled", false)];

const FG: [Setting; 4] = fixed_gains();
const PG: [Setting; 4] = published_variable_gains();

/// The nine scenarios of MODEL.md §7, in the paper's order.
pub const SCENARIOS: &[Scenario] = &[
    Scenario {
        name: "fixed-rigid",
        family: Family::Fixed,
        tool_kind: 0,
        stop_time: 2.0,
        settings: settings![
            KELVIN_VOIGT[0],
            KELVIN_VOIGT[1],
            KELVIN_VOIGT[2],
            NO_DISTURBANCE[0],
            FG[0],
            FG[1],
            FG[2],
            FG[3],
            integer("robot", "tool.kind", 0),
        ],
    },
    Scenario {
        name: "fixed-spring",
        family: Family::Fixed,
        tool_kind: 1,
        stop_time: 2.0,
        settings: settings![
            KELVIN_VOIGT[0],
            KELVIN_VOIGT[1],
            KELVIN_VOIGT[2],
            NO_DISTURBANCE[0],
            FG[0],
            FG[1],
            FG[2],
            FG[3],
            integer("robot", "tool.kind", 1),
            real("robot", "tool.k", 1e3),
            real("robot", "tool.d", 0.0),
        ],
    },
    Scenario {
        name: "fixed-spring-damper",
        family: Family::Fixed,
        tool_kind: 2,
        stop_time: 2.0,
        settings: settings![
            KELVIN_VOIGT[0],
            KELVIN_VOIGT[1],
            KELVIN_VOIGT[2],
            NO_DISTURBANCE[0],
            FG[0],
            FG[1],
            FG[2],
            FG[3],
            integer("robot", "tool.kind", 2),
            real("robot", "tool.k", 1e3),
            real("robot", "tool.d", 75.0),
        ],
    },
    Scenario {
        name: "variable-rigid",
        family: Family::Variable,
        tool_kind: 0,
        stop_time: 22.5,
        settings: settings![
            KELVIN_VOIGT[0],
            KELVIN_VOIGT[1],
            KELVIN_VOIGT[2],
            DISTURBANCE[0],
            DISTURBANCE[1],
            DISTURBANCE[2],
            DISTURBANCE[3],
            DISTURBANCE[4],
            DISTURBANCE[5],
            FG[0],
            FG[1],
            FG[2],
            FG[3],
            integer("robot", "tool.kind", 0),
        ],
    },
    Scenario {
        name: "variable-spring",
        family: Family::Variable,
        tool_kind: 1,
        stop_time: 22.5,
        settings: settings![
            KELVIN_VOIGT[0],
            KELVIN_VOIGT[1],
            KELVIN_VOIGT[2],
            DISTURBANCE[0],
            DISTURBANCE[1],
            DISTURBANCE[2],
            DISTURBANCE[3],
            DISTURBANCE[4],
            DISTURBANCE[5],
            FG[0],
            FG[1],
            FG[2],
            FG[3],
            integer("robot", "tool.kind", 1),
            real("robot", "tool.k", 1e4),
            real("robot", "tool.d", 0.0),
        ],
    },
    Scenario {
        name: "variable-spring-damper",
        family: Family::Variable,
        tool_kind: 2,
        stop_time: 22.5,
        settings: settings![
            KELVIN_VOIGT[0],
            KELVIN_VOIGT[1],
            KELVIN_VOIGT[2],
            DISTURBANCE[0],
            DISTURBANCE[1],
            DISTURBANCE[2],
            DISTURBANCE[3],
            DISTURBANCE[4],
            DISTURBANCE[5],
            FG[0],
            FG[1],
            FG[2],
            FG[3],
            integer("robot", "tool.kind", 2),
            real("robot", "tool.k", 1e4),
            real("robot", "tool.d", 1e3),
        ],
    },
    Scenario {
        name: "variable-published-gains-rigid",
        family: Family::VariablePublishedGains,
        tool_kind: 0,
        stop_time: 22.5,
        settings: settings![
            KELVIN_VOIGT[0],
            KELVIN_VOIGT[1],
            KELVIN_VOIGT[2],
            DISTURBANCE[0],
            DISTURBANCE[1],
            DISTURBANCE[2],
            DISTURBANCE[3],
            DISTURBANCE[4],
            DISTURBANCE[5],
            PG[0],
            PG[1],
            PG[2],
            PG[3],
            integer("robot", "tool.kind", 0),
        ],
    },
    Scenario {
        name: "variable-published-gains-spring",
        family: Family::VariablePublishedGains,
        tool_kind: 1,
        stop_time: 22.5,
        settings: settings![
            KELVIN_VOIGT[0],
            KELVIN_VOIGT[1],
            KELVIN_VOIGT[2],
            DISTURBANCE[0],
            DISTURBANCE[1],
            DISTURBANCE[2],
            DISTURBANCE[3],
            DISTURBANCE[4],
            DISTURBANCE[5],
            PG[0],
            PG[1],
            PG[2],
            PG[3],
            integer("robot", "tool.kind", 1),
            real("robot", "tool.k", 1e4),
            real("robot", "tool.d", 0.0),
        ],
    },
    Scenario {
        name: "variable-published-gains-spring-damper",
        family: Family::VariablePublishedGains,
        tool_kind: 2,
        stop_time: 22.5,
        settings: settings![
            KELVIN_VOIGT[0],
            KELVIN_VOIGT[1],
            KELVIN_VOIGT[2],
            DISTURBANCE[0],
            DISTURBANCE[1],
            DISTURBANCE[2],
            DISTURBANCE[3],
            DISTURBANCE[4],
            DISTURBANCE[5],
            PG[0],
            PG[1],
            PG[2],
            PG[3],
            integer("robot", "tool.kind", 2),
            real("robot", "tool.k", 1e4),
            real("robot", "tool.d", 1e3),
        ],
    },
];

/// The scenario called `name`.
pub fn scenario(name: &str) -> Option<&'static Scenario> {
    SCENARIOS.iter().find(|s| s.name == name)
}
