//! The robot plant FMU (MODEL.md §2): a 2-link planar arm carrying a tool with an optional
//! passive prismatic degree of freedom, integrated with RK4 substeps inside each
//! communication step.
#![deny(unsafe_op_in_unsafe_fn)]

use contact_physics::arm::ArmParams;
use contact_physics::plant::{
    FrictionParams, PlantInputs, PlantObservation, PlantParams, PlantState, SensorLocation,
    ToolKind, ToolParams, substep_count,
};
use fmi_export::{
    Causality::*, Log, Model, ModelError, ModelInfo, Values, Variability::*, Variable,
};
use nalgebra::Vector2;

/// Largest number of RK4 substeps one communication step may take: a bigger step is
/// refused instead of computing for minutes inside the importer.
const MAX_SUBSTEPS_PER_STEP: f64 = 1e7;

fmi_export::declare_variables! {
    real {
        TAU1 = Variable::real("tau1", Input, Continuous, 0.0).unit("N.m")
            .describe("Commanded torque of joint 1"),
        TAU2 = Variable::real("tau2", Input, Continuous, 0.0).unit("N.m")
            .describe("Commanded torque of joint 2"),
        CONTACT_FX = Variable::real("contact.fx", Input, Continuous, 0.0).unit("N")
            .describe("Contact force F on the tool tip, x (from the environment; negative when the wall pushes back)"),
        CONTACT_FY = Variable::real("contact.fy", Input, Continuous, 0.0).unit("N")
            .describe("Contact force F on the tool tip, y"),
        DIST_TAU1 = Variable::real("disturbance.tau1", Input, Continuous, 0.0).unit("N.m")
            .describe("Joint disturbance torque tau_d of joint 1 (the paper's Eq. 1)"),
        DIST_TAU2 = Variable::real("disturbance.tau2", Input, Continuous, 0.0).unit("N.m")
            .describe("Joint disturbance torque tau_d of joint 2"),
        Q1 = Variable::real("q1", Output, Continuous, 0.0).unit("rad").display_unit("deg")
            .describe("Joint 1 angle, from +x").depends_on(&[]),
        Q2 = Variable::real("q2", Output, Continuous, 0.0).unit("rad").display_unit("deg")
            .describe("Joint 2 angle, relative to link 1").depends_on(&[]),
        QD1 = Variable::real("qd1", Output, Continuous, 0.0).unit("rad/s").display_unit("deg/s")
            .describe("Joint 1 velocity"),
        QD2 = Variable::real("qd2", Output, Continuous, 0.0).unit("rad/s").display_unit("deg/s")
            .describe("Joint 2 velocity"),
        TIP_X = Variable::real("tip.x", Output, Continuous, 0.0).unit("m")
            .describe("Tool tip position x (wall normal): T = W(q) - (s, 0)"),
        TIP_Y = Variable::real("tip.y", Output, Continuous, 0.0).unit("m")
            .describe("Tool tip position y (along the wall)"),
        TIP_VX = Variable::real("tip.vx", Output, Continuous, 0.0).unit("m/s")
            .describe("Tool tip velocity x"),
        TIP_VY = Variable::real("tip.vy", Output, Continuous, 0.0).unit("m/s")
            .describe("Tool tip velocity y"),
        SENSOR_FX = Variable::real("sensor.fx", Output, Continuous, 0.0).unit("N")
            .describe("Measured interaction force f on the environment, x (pushing the wall gives fx > 0)")
            .depends_on(&["contact.fx"]),
        SENSOR_FY = Variable::real("sensor.fy", Output, Continuous, 0.0).unit("N")
            .describe("Measured interaction force f on the environment, y")
            .depends_on(&["contact.fy"]),
        PASSIVE_S = Variable::real("passive.s", Output, Continuous, 0.0).unit("m").display_unit("mm")
            .describe("Compression s of the passive element (0 for the rigid tool)"),
        PASSIVE_SD = Variable::real("passive.sd", Output, Continuous, 0.0).unit("m/s")
            .describe("Compression rate of the passive element"),
        APPLIED_TAU1 = Variable::real("applied.tau1", Output, Continuous, 0.0).unit("N.m")
            .describe("Torque applied at joint 1 after the actuator limit")
            .depends_on(&["tau1"]),
        APPLIED_TAU2 = Variable::real("applied.tau2", Output, Continuous, 0.0).unit("N.m")
            .describe("Torque applied at joint 2 after the actuator limit")
            .depends_on(&["tau2"]),
        ENERGY_KINETIC = Variable::real("energy.kinetic", Output, Continuous, 0.0).unit("J")
            .describe("Kinetic energy of arm and tool"),
        ENERGY_POTENTIAL = Variable::real("energy.potential", Output, Continuous, 0.0).unit("J")
            .describe("Potential energy: gravity of links and tool, the passive spring and end stops"),
        L1 = Variable::real("L1", Parameter, Fixed, 0.4).unit("m").min(0.0).describe("Length of link 1 (> 0)"),
        L2 = Variable::real("L2", Parameter, Fixed, 0.3).unit("m").min(0.0).describe("Length of link 2 (> 0)"),
        M1 = Variable::real("m1", Parameter, Fixed, 1.0).unit("kg").min(0.0).describe("Mass of link 1 (> 0)"),
        M2 = Variable::real("m2", Parameter, Fixed, 0.5).unit("kg").min(0.0).describe("Mass of link 2 (> 0)"),
        LC1 = Variable::real("lc1", Parameter, Fixed, 0.2).unit("m").min(0.0)
            .describe("Distance of link 1's centre of mass from joint 1 (uniform rod: L1/2)"),
        LC2 = Variable::real("lc2", Parameter, Fixed, 0.15).unit("m").min(0.0)
            .describe("Distance of link 2's centre of mass from joint 2 (uniform rod: L2/2)"),
        I1 = Variable::real("I1", Parameter, Fixed, 1.0 * 0.4 * 0.4 / 12.0).unit("kg.m2").min(0.0)
            .describe("Inertia of link 1 about its centre of mass (uniform rod: m1 L1^2/12)"),
        I2 = Variable::real("I2", Parameter, Fixed, 0.5 * 0.3 * 0.3 / 12.0).unit("kg.m2").min(0.0)
            .describe("Inertia of link 2 about its centre of mass (uniform rod: m2 L2^2/12)"),
        G = Variable::real("g", Parameter, Fixed, 9.81).unit("m/s2").describe("Gravity, acting along -y"),
        FRICTION_B1 = Variable::real("friction.b1", Parameter, Fixed, 0.0).unit("N.m.s/rad").min(0.0)
            .describe("Viscous friction of joint 1"),
        FRICTION_B2 = Variable::real("friction.b2", Parameter, Fixed, 0.0).unit("N.m.s/rad").min(0.0)
            .describe("Viscous friction of joint 2"),
        FRICTION_FC1 = Variable::real("friction.fc1", Parameter, Fixed, 0.0).unit("N.m").min(0.0)
            .describe("Coulomb friction of joint 1 (smoothed by tanh(qd / friction.vEps))"),
        FRICTION_FC2 = Variable::real("friction.fc2", Parameter, Fixed, 0.0).unit("N.m").min(0.0)
            .describe("Coulomb friction of joint 2"),
        FRICTION_V_EPS = Variable::real("friction.vEps", Parameter, Fixed, 1e-3).unit("rad/s").min(0.0)
            .describe("Velocity scale of the smoothed Coulomb friction (> 0)"),
        TOOL_MASS = Variable::real("tool.mass", Parameter, Fixed, 0.1).unit("kg").min(0.0)
            .describe("Tool mass m_t carried at the tip (> 0 for a compliant tool)"),
        TOOL_K = Variable::real("tool.k", Parameter, Fixed, 1e3).unit("N/m").min(0.0)
            .describe("Passive spring stiffness K_p (fixed scenarios 1e3, variable 1e4)"),
        TOOL_D = Variable::real("tool.d", Parameter, Fixed, 75.0).unit("N.s/m").min(0.0)
            .describe("Passive damper B_p, used by tool.kind = 2 only (fixed scenarios 75, variable 1e3)"),
        TOOL_S_MIN = Variable::real("tool.sMin", Parameter, Fixed, -1e3).unit("m")
            .describe("Lower stroke limit of the passive element (stiff end stop beyond it; the default is effectively unlimited)"),
        TOOL_S_MAX = Variable::real("tool.sMax", Parameter, Fixed, 1e3).unit("m")
            .describe("Upper stroke limit of the passive element"),
        INIT_Q1 = Variable::real("init.q1", Parameter, Fixed, 0.109190).unit("rad").display_unit("deg")
            .describe("Initial joint 1 angle (tip 0.1351 m from the wall)"),
        INIT_Q2 = Variable::real("init.q2", Parameter, Fixed, 1.570883).unit("rad").display_unit("deg")
            .describe("Initial joint 2 angle"),
        INIT_QD1 = Variable::real("init.qd1", Parameter, Fixed, 0.0).unit("rad/s").describe("Initial joint 1 velocity"),
        INIT_QD2 = Variable::real("init.qd2", Parameter, Fixed, 0.0).unit("rad/s").describe("Initial joint 2 velocity"),
        LIMITS_TAU1 = Variable::real("limits.tau1", Parameter, Fixed, 0.0).unit("N.m").min(0.0)
            .describe("Actuator limit |tau1| (0 = no limit)"),
        LIMITS_TAU2 = Variable::real("limits.tau2", Parameter, Fixed, 0.0).unit("N.m").min(0.0)
            .describe("Actuator limit |tau2| (0 = no limit)"),
        SOLVER_MAX_STEP = Variable::real("solver.maxStep", Parameter, Fixed, 1e-5).unit("s").min(0.0)
            .describe("Longest RK4 substep inside a communication step (> 0)"),
    }
    integer {
        TOOL_KIND = Variable::integer("tool.kind", Parameter, Fixed, 0).min(0.0).max(2.0)
            .describe("End-effector")
            .choices(&[(0, "rigid"), (1, "spring"), (2, "spring-damper")]),
        SENSOR_LOCATION = Variable::integer("sensor.location", Parameter, Fixed, 0).min(0.0).max(1.0)
            .describe("Force sensor location")
            .choices(&[(0, "tool tip"), (1, "wrist, between flange and passive module")]),
    }
    boolean {
        SATURATED = Variable::boolean("applied.saturated", Output, Discrete, false)
            .describe("True while an actuator limit clips the commanded torque")
            .depends_on(&["tau1", "tau2"]),
    }
}

/// The plant with its checked parameters; its state lives in the FMU's values.
#[derive(Clone, Debug)]
pub struct Robot {
    params: PlantParams,
    max_substep: f64,
    /// The state-only outputs of the last state they were computed for: a master reads
    /// the tip before and the sensor after setting the contact force, and only the second
    /// read depends on the new input.
    observed: Option<(PlantState, PlantObservation)>,
}

impl Robot {
    /// The plant parameters this configuration checked.
    pub fn params(&self) -> &PlantParams {
        &self.params
    }

    /// The RK4 substep bound (`solver.maxStep`).
    pub fn max_substep(&self) -> f64 {
        self.max_substep
    }

    /// The initial state the parameters give (MODEL.md §2.4).
    pub fn initial_state(v: &Values) -> PlantState {
        PlantState {
            q: Vector2::new(v[INIT_Q1], v[INIT_Q2]),
            qd: Vector2::new(v[INIT_QD1], v[INIT_QD2]),
            s: 0.0,
            sd: 0.0,
        }
    }
}

fn state_of(v: &Values) -> PlantState {
    PlantState {
        q: Vector2::new(v[Q1], v[Q2]),
        qd: Vector2::new(v[QD1], v[QD2]),
        s: v[PASSIVE_S],
        sd: v[PASSIVE_SD],
    }
}

fn inputs_of(v: &Values) -> PlantInputs {
    PlantInputs {
        tau: Vector2::new(v[TAU1], v[TAU2]),
        contact: Vector2::new(v[CONTACT_FX], v[CONTACT_FY]),
        tau_dist: Vector2::new(v[DIST_TAU1], v[DIST_TAU2]),
    }
}

impl Model for Robot {
    const INFO: ModelInfo = ModelInfo {
        model_identifier: "robot",
        model_name: "Two-link robot arm with passive compliant tool",
        description: "A 2-DOF planar arm in a vertical plane carrying a tool that is rigid, spring-mounted or spring-damper-mounted along the wall normal; outputs joint states, tip motion and the measured interaction force.",
        default_stop_time: 2.0,
        default_step_size: 1e-5,
    };

    fn variables() -> Vec<Variable> {
        variables()
    }

    fn configure(v: &Values) -> Result<Self, ModelError> {
        let kind: ToolKind = fmi_export::choice(
            v[TOOL_KIND],
            "tool.kind",
            "must be 0 (rigid), 1 (spring) or 2 (spring-damper)",
        )?;
        let sensor_location: SensorLocation = fmi_export::choice(
            v[SENSOR_LOCATION],
            "sensor.location",
            "must be 0 (tool tip) or 1 (wrist)",
        )?;
        let params = PlantParams {
            arm: ArmParams {
                l1: v[L1],
                l2: v[L2],
                m1: v[M1],
                m2: v[M2],
                lc1: v[LC1],
                lc2: v[LC2],
                i1: v[I1],
                i2: v[I2],
                g: v[G],
            },
            tool: ToolParams {
                kind,
                mass: v[TOOL_MASS],
                k: v[TOOL_K],
                d: v[TOOL_D],
                s_min: v[TOOL_S_MIN],
                s_max: v[TOOL_S_MAX],
            },
            friction: FrictionParams {
                viscous: Vector2::new(v[FRICTION_B1], v[FRICTION_B2]),
                coulomb: Vector2::new(v[FRICTION_FC1], v[FRICTION_FC2]),
                v_eps: v[FRICTION_V_EPS],
            },
            torque_limits: Vector2::new(v[LIMITS_TAU1], v[LIMITS_TAU2]),
            sensor_location,
        };
        params.validate().map_err(|e| ModelError(e.to_string()))?;
        let max_substep = v[SOLVER_MAX_STEP];
        if !(max_substep.is_finite() && max_substep > 0.0) {
            return Err(ModelError(format!(
                "parameter `solver.maxStep` = {max_substep}: must be finite and > 0"
            )));
        }
        for (name, x) in [
            ("init.q1", v[INIT_Q1]),
            ("init.q2", v[INIT_Q2]),
            ("init.qd1", v[INIT_QD1]),
            ("init.qd2", v[INIT_QD2]),
        ] {
            if !x.is_finite() {
                return Err(ModelError(format!(
                    "parameter `{name}` = {x}: must be finite"
                )));
            }
        }
        Ok(Robot {
            params,
            max_substep,
            observed: None,
        })
    }

    fn start(&mut self, v: &mut Values, _time: f64) {
        v[Q1] = v[INIT_Q1];
        v[Q2] = v[INIT_Q2];
        v[QD1] = v[INIT_QD1];
        v[QD2] = v[INIT_QD2];
        v[PASSIVE_S] = 0.0;
        v[PASSIVE_SD] = 0.0;
    }

    fn update_outputs(&mut self, v: &mut Values, _time: f64, _log: &mut Log) {
        let state = state_of(v);
        let inputs = inputs_of(v);
        let p = &self.params;
        let observation = match self.observed {
            Some((seen, observation)) if seen == state => observation,
            _ => {
                let observation = p.observe(&state);
                self.observed = Some((state, observation));
                observation
            }
        };
        let sensor = p.sensor_force(&state, inputs.contact);
        let applied = p.applied_torque(inputs.tau);
        v[TIP_X] = observation.tip.x;
        v[TIP_Y] = observation.tip.y;
        v[TIP_VX] = observation.tip_velocity.x;
        v[TIP_VY] = observation.tip_velocity.y;
        v[SENSOR_FX] = sensor.x;
        v[SENSOR_FY] = sensor.y;
        v[APPLIED_TAU1] = applied.x;
        v[APPLIED_TAU2] = applied.y;
        v[SATURATED] = applied != inputs.tau;
        v[ENERGY_KINETIC] = observation.kinetic_energy;
        v[ENERGY_POTENTIAL] = observation.potential_energy;
    }

    fn do_step(
        &mut self,
        v: &mut Values,
        _time: f64,
        step: f64,
        _log: &mut Log,
    ) -> Result<(), ModelError> {
        let mut state = state_of(v);
        let inputs = inputs_of(v);
        // The outputs read before this step were computed at this very state: their sines
        // and cosines serve the first RK4 stage.
        let trig = match self.observed {
            Some((seen, observation)) if seen == state => Some(observation.trig),
            _ => None,
        };
        self.params
            .advance_from(&mut state, &inputs, step, self.max_substep, trig);
        let finite = state.q.iter().chain(state.qd.iter()).all(|x| x.is_finite())
            && state.s.is_finite()
            && state.sd.is_finite();
        if !finite {
            return Err(ModelError(format!(
                "the plant state became non-finite within the step ({} RK4 substeps of at most solver.maxStep = {} s); the inputs were tau = ({}, {}) N.m, contact = ({}, {}) N",
                substep_count(step, self.max_substep),
                self.max_substep,
                inputs.tau.x,
                inputs.tau.y,
                inputs.contact.x,
                inputs.contact.y
            )));
        }
        v[Q1] = state.q.x;
        v[Q2] = state.q.y;
        v[QD1] = state.qd.x;
        v[QD2] = state.qd.y;
        v[PASSIVE_S] = state.s;
        v[PASSIVE_SD] = state.sd;
        Ok(())
    }

    fn max_step_size(&self) -> f64 {
        self.max_substep * MAX_SUBSTEPS_PER_STEP
    }

    fn equations_html() -> &'static str {
        include_str!("equations.html")
    }
}

#[cfg(feature = "export")]
fmi_export::export_fmu!(Robot);
