//! The paper's scenarios (docs/model.md §7), each built from named blocks: the wall law, the
//! disturbance, the gain set and the tool. A scenario's parameter settings are derived from
//! its blocks, so each fact (the tool kind above all) is stated once; the gains, the tool
//! kinds, the wall laws and the disturbance's gating are the models' own types.

pub use contact_physics::controller::Gains;
use contact_physics::environment::{DisturbanceGating, WallModel};
pub use contact_physics::plant::ToolKind;
use fmi_values::{Choice, Value};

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

/// The wall law of the environment (docs/model.md §3).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Wall {
    /// Kelvin-Voigt spring-damper wall ([`WallModel::KelvinVoigt`]).
    KelvinVoigt { k: f64, d: f64 },
}

/// Where the wall is, and where the controller believes it is (its `wall.x`, the desired
/// normal position): the two differ in a study of a mis-estimated wall.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WallPosition {
    /// The environment's `wall.x` (m).
    pub x: f64,
    /// The controller's `wall.x` (m).
    pub estimate: f64,
}

impl WallPosition {
    /// The controller's error: estimate − actual (m).
    pub fn error(&self) -> f64 {
        self.estimate - self.x
    }
}

/// The moving wall of the variable family (docs/model.md §3).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Disturbance {
    pub a: f64,
    pub b: f64,
    pub t: f64,
    pub phi: f64,
    pub gating: DisturbanceGating,
}

/// The robot's passive tool (docs/model.md §2.2).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Tool {
    Rigid,
    /// A spring without damper: its `tool.d` is set to 0 rather than left at the FMU's
    /// default.
    Spring {
        k: f64,
    },
    SpringDamper {
        k: f64,
        d: f64,
    },
}

impl Tool {
    pub const fn kind(self) -> ToolKind {
        match self {
            Tool::Rigid => ToolKind::Rigid,
            Tool::Spring { .. } => ToolKind::Spring,
            Tool::SpringDamper { .. } => ToolKind::SpringDamper,
        }
    }
}

/// One of the paper's runs (docs/model.md §7).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scenario {
    pub name: &'static str,
    pub family: Family,
    pub stop_time: f64,
    pub wall: Wall,
    pub wall_position: WallPosition,
    /// None: the wall stands still (`disturbance.enabled` false).
    pub disturbance: Option<Disturbance>,
    pub gains: Gains,
    pub tool: Tool,
}

/// The most settings a scenario has (wall 3, its position 2, disturbance 6, gains 4, tool 3).
const MAX_SETTINGS: usize = 18;

/// A scenario's settings, held in place: readers of a scenario in an allocation-free loop
/// (benchmarks/tests/no_allocation.rs) get them without touching the heap.
#[derive(Clone, Copy, Debug)]
pub struct Settings {
    items: [Setting; MAX_SETTINGS],
    len: usize,
}

impl Settings {
    fn push(&mut self, s: Setting) {
        self.items[self.len] = s;
        self.len += 1;
    }
}

impl std::ops::Deref for Settings {
    type Target = [Setting];
    fn deref(&self) -> &[Setting] {
        &self.items[..self.len]
    }
}

impl IntoIterator for Settings {
    type Item = Setting;
    type IntoIter = std::iter::Take<std::array::IntoIter<Setting, MAX_SETTINGS>>;
    fn into_iter(self) -> Self::IntoIter {
        self.items.into_iter().take(self.len)
    }
}

impl<'a> IntoIterator for &'a Settings {
    type Item = &'a Setting;
    type IntoIter = std::slice::Iter<'a, Setting>;
    fn into_iter(self) -> Self::IntoIter {
        self.iter()
    }
}

impl Scenario {
    /// The value of the robot's `tool.kind` in this scenario.
    pub const fn tool_kind(&self) -> i32 {
        self.tool.kind() as i32
    }

    /// The parameter settings the scenario's blocks make, in the order the parameter sets
    /// (`.ssv`) list them: wall, its position, disturbance, gains, tool.
    pub fn settings(&self) -> Settings {
        let mut s = Settings {
            items: [boolean("", "", false); MAX_SETTINGS],
            len: 0,
        };
        match self.wall {
            Wall::KelvinVoigt { k, d } => {
                s.push(integer(
                    "environment",
                    "wall.model",
                    WallModel::KelvinVoigt.value(),
                ));
                s.push(real("environment", "wall.k", k));
                s.push(real("environment", "wall.d", d));
            }
        }
        s.push(real("environment", "wall.x", self.wall_position.x));
        s.push(real("controller", "wall.x", self.wall_position.estimate));
        match self.disturbance {
            None => s.push(boolean("environment", "disturbance.enabled", false)),
            Some(d) => {
                s.push(boolean("environment", "disturbance.enabled", true));
                s.push(real("environment", "disturbance.A", d.a));
                s.push(real("environment", "disturbance.B", d.b));
                s.push(real("environment", "disturbance.T", d.t));
                s.push(real("environment", "disturbance.phi", d.phi));
                s.push(integer(
                    "environment",
                    "disturbance.gating",
                    d.gating.value(),
                ));
            }
        }
        let g = self.gains;
        s.push(real("controller", "gain.kTP", g.k_tp));
        s.push(real("controller", "gain.kTV", g.k_tv));
        s.push(real("controller", "gain.kNP", g.k_np));
        s.push(real("controller", "gain.kNV", g.k_nv));
        s.push(integer("robot", "tool.kind", self.tool_kind()));
        match self.tool {
            Tool::Rigid => {}
            Tool::Spring { k } => {
                s.push(real("robot", "tool.k", k));
                s.push(real("robot", "tool.d", 0.0));
            }
            Tool::SpringDamper { k, d } => {
                s.push(real("robot", "tool.k", k));
                s.push(real("robot", "tool.d", d));
            }
        }
        s
    }
}

/// The Kelvin-Voigt wall of Table III, shared by every scenario.
const KELVIN_VOIGT: Wall = Wall::KelvinVoigt { k: 1e6, d: 1e2 };

/// The wall of Table III at x = 0.5 m, known to the controller.
const PAPER_WALL_POSITION: WallPosition = WallPosition {
    x: 0.5,
    estimate: 0.5,
};

/// The moving wall of the variable family.
const DISTURBANCE: Disturbance = Disturbance {
    a: 10.0,
    b: 50.0,
    t: 22.0,
    phi: 0.0,
    gating: DisturbanceGating::Contact,
};

const fn fixed(name: &'static str, tool: Tool) -> Scenario {
    Scenario {
        name,
        family: Family::Fixed,
        stop_time: 2.0,
        wall: KELVIN_VOIGT,
        wall_position: PAPER_WALL_POSITION,
        disturbance: None,
        gains: Gains::FIXED,
        tool,
    }
}

const fn variable(name: &'static str, family: Family, gains: Gains, tool: Tool) -> Scenario {
    Scenario {
        name,
        family,
        stop_time: 22.5,
        wall: KELVIN_VOIGT,
        wall_position: PAPER_WALL_POSITION,
        disturbance: Some(DISTURBANCE),
        gains,
        tool,
    }
}

/// The nine scenarios of docs/model.md §7, in the paper's order.
pub const SCENARIOS: &[Scenario] = &[
    fixed("fixed-rigid", Tool::Rigid),
    fixed("fixed-spring", Tool::Spring { k: 1e3 }),
    fixed(
        "fixed-spring-damper",
        Tool::SpringDamper { k: 1e3, d: 75.0 },
    ),
    variable(
        "variable-rigid",
        Family::Variable,
        Gains::FIXED,
        Tool::Rigid,
    ),
    variable(
        "variable-spring",
        Family::Variable,
        Gains::FIXED,
        Tool::Spring { k: 1e4 },
    ),
    variable(
        "variable-spring-damper",
        Family::Variable,
        Gains::FIXED,
        Tool::SpringDamper { k: 1e4, d: 1e3 },
    ),
    variable(
        "variable-published-gains-rigid",
        Family::VariablePublishedGains,
        Gains::PUBLISHED_VARIABLE,
        Tool::Rigid,
    ),
    variable(
        "variable-published-gains-spring",
        Family::VariablePublishedGains,
        Gains::PUBLISHED_VARIABLE,
        Tool::Spring { k: 1e4 },
    ),
    variable(
        "variable-published-gains-spring-damper",
        Family::VariablePublishedGains,
        Gains::PUBLISHED_VARIABLE,
        Tool::SpringDamper { k: 1e4, d: 1e3 },
    ),
];

/// The scenario called `name`.
pub fn scenario(name: &str) -> Option<&'static Scenario> {
    SCENARIOS.iter().find(|s| s.name == name)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every scenario's flattened settings, written out by hand (as the `.ssv` files of
    /// dist/robot-contact.ssp hold them): the blocks give exactly these names, values and
    /// order.
    const EXPECTED: &str = include_str!("scenarios.expected");

    fn listing() -> String {
        let mut out = String::new();
        for s in SCENARIOS {
            out.push_str(&format!(
                "{} {:?} {} {}\n",
                s.name,
                s.family,
                s.tool_kind(),
                s.stop_time
            ));
            for x in &s.settings() {
                out.push_str(&format!("  {}.{} = {:?}\n", x.component, x.name, x.value));
            }
        }
        out
    }

    #[test]
    fn the_settings_are_those_of_the_paper_table() {
        assert_eq!(listing(), EXPECTED);
    }

    #[test]
    fn the_tool_kind_setting_is_the_typed_tool() {
        for s in SCENARIOS {
            let set: Vec<Setting> = s
                .settings()
                .into_iter()
                .filter(|x| x.component == "robot" && x.name == "tool.kind")
                .collect();
            assert_eq!(set.len(), 1, "{}", s.name);
            assert_eq!(set[0].value, Value::Integer(s.tool.kind().value()));
            assert_eq!(s.tool_kind(), s.tool.kind().value());
        }
    }
}
