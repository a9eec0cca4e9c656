//! The robot plant FMU (docs/model.md §2): a 2-link planar arm carrying a tool with an optional
//! passive prismatic degree of freedom, integrated inside each communication step: with
//! error-controlled Dormand–Prince 5(4) steps while an interface model or an input
//! derivative drives it, with fixed RK4 substeps while every input is held.
#![forbid(unsafe_code)]

use contact_physics::contact::ContactMode;
use contact_physics::contact::NormalLaw;
use contact_physics::coupled::{ContactEvents, Drive};
use contact_physics::dopri5::{Counters, Memory, Settings};
use contact_physics::plant::{
    FrictionParams, PlantInputs, PlantObservation, PlantParams, PlantState, SensorLocation,
    ToolKind, ToolParams, substep_count,
};
use contact_physics::resting::ContactPhase;
use contact_physics::signal::lag::FirstOrderLag;
use contact_physics::signal::sensor::{SampledSensor, SensorChain};
use fmi_export::{
    Causality::*, Log, Model, ModelError, ModelInfo, Values, Variability::*, Variable,
};
use fmu_interface::{arm, normal_law, torque_model};
use nalgebra::Vector2;

/// Largest number of RK4 substeps one communication step may take: a bigger step is
/// refused instead of computing for minutes inside the importer.
const MAX_SUBSTEPS_PER_STEP: f64 = 1e7;

/// Largest number of force-sensor samples one communication step may take.
const MAX_SENSOR_SAMPLES_PER_STEP: f64 = 1e6;

/// What `sensor.fx` reads: the held contact force or the law (friction does not enter).
const SENSOR_FX_DEPENDS: [&str; 9] = fmu_interface::concat(&[&["contact.fx"], &normal_law::NORMAL]);
/// What `sensor.fy` reads: as fx, and the friction law.
const SENSOR_FY_DEPENDS: [&str; 11] =
    fmu_interface::concat(&[&["contact.fy"], &normal_law::NORMAL, &normal_law::FRICTION]);
/// What the applied torques read: the held command or the torque model, which depends
/// on the measured force and so on whatever that reads.
const APPLIED_DEPENDS: [&str; 31] = fmu_interface::concat(&[
    &["tau1", "tau2", "contact.fx", "contact.fy"],
    &normal_law::PORTS,
    &torque_model::PORTS,
]);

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
        LAW_X = Variable::real(normal_law::X, Input, Continuous, 0.5).unit("m")
            .describe("Normal-law model (docs/model.md §11.1, from environment.law.x): the surface x_s"),
        LAW_C0 = Variable::real(normal_law::C0, Input, Continuous, 0.0).unit("N")
            .describe("Normal-law model: Fn = max(0, c0 + k delta + d delta_dot) while delta = tip.x - law.x > 0"),
        LAW_K = Variable::real(normal_law::K, Input, Continuous, 0.0).unit("N/m").min(0.0)
            .describe("Normal-law model: stiffness k (>= 0)"),
        LAW_D = Variable::real(normal_law::D, Input, Continuous, 0.0).unit("N.s/m").min(0.0)
            .describe("Normal-law model: damping d (>= 0)"),
        LAW_OFFSET = Variable::real(normal_law::OFFSET, Input, Continuous, 0.0).unit("N")
            .describe("Normal-law model: disturbance offset + offsetRate * t added to Fn"),
        LAW_OFFSET_RATE = Variable::real(normal_law::OFFSET_RATE, Input, Continuous, 0.0).unit("N/s")
            .describe("Normal-law model: disturbance rate"),
        LAW_MU = Variable::real(normal_law::MU, Input, Continuous, 0.0).min(0.0)
            .describe("Normal-law model: friction coefficient (>= 0)"),
        LAW_V_EPS = Variable::real(normal_law::V_EPS, Input, Continuous, 1e-3).unit("m/s").min(0.0)
            .describe("Normal-law model: velocity scale of the friction tanh (> 0)"),
        TAU1_C0 = Variable::real(torque_model::ROWS[0][0], Input, Continuous, 0.0).unit("N.m")
            .describe("Torque model (docs/model.md §11.2, from the controller): tau1 = c0 + sum_j dtau1/dy_j y_j + dtau1/dt t at this FMU's own q, qd, sensor force and time"),
        DTAU1_DQ1 = Variable::real(torque_model::ROWS[0][1], Input, Continuous, 0.0).unit("N.m/rad").describe("Torque model: d tau1 / d q1"),
        DTAU1_DQ2 = Variable::real(torque_model::ROWS[0][2], Input, Continuous, 0.0).unit("N.m/rad").describe("Torque model: d tau1 / d q2"),
        DTAU1_DQD1 = Variable::real(torque_model::ROWS[0][3], Input, Continuous, 0.0).unit("N.m.s/rad").describe("Torque model: d tau1 / d qd1"),
        DTAU1_DQD2 = Variable::real(torque_model::ROWS[0][4], Input, Continuous, 0.0).unit("N.m.s/rad").describe("Torque model: d tau1 / d qd2"),
        DTAU1_DFX = Variable::real(torque_model::ROWS[0][5], Input, Continuous, 0.0).unit("m").describe("Torque model: d tau1 / d fx"),
        DTAU1_DFY = Variable::real(torque_model::ROWS[0][6], Input, Continuous, 0.0).unit("m").describe("Torque model: d tau1 / d fy"),
        DTAU1_DT = Variable::real(torque_model::ROWS[0][7], Input, Continuous, 0.0).unit("N.m/s").describe("Torque model: d tau1 / d t"),
        TAU2_C0 = Variable::real(torque_model::ROWS[1][0], Input, Continuous, 0.0).unit("N.m").describe("Torque model: tau2 = c0 + ..."),
        DTAU2_DQ1 = Variable::real(torque_model::ROWS[1][1], Input, Continuous, 0.0).unit("N.m/rad").describe("Torque model: d tau2 / d q1"),
        DTAU2_DQ2 = Variable::real(torque_model::ROWS[1][2], Input, Continuous, 0.0).unit("N.m/rad").describe("Torque model: d tau2 / d q2"),
        DTAU2_DQD1 = Variable::real(torque_model::ROWS[1][3], Input, Continuous, 0.0).unit("N.m.s/rad").describe("Torque model: d tau2 / d qd1"),
        DTAU2_DQD2 = Variable::real(torque_model::ROWS[1][4], Input, Continuous, 0.0).unit("N.m.s/rad").describe("Torque model: d tau2 / d qd2"),
        DTAU2_DFX = Variable::real(torque_model::ROWS[1][5], Input, Continuous, 0.0).unit("m").describe("Torque model: d tau2 / d fx"),
        DTAU2_DFY = Variable::real(torque_model::ROWS[1][6], Input, Continuous, 0.0).unit("m").describe("Torque model: d tau2 / d fy"),
        DTAU2_DT = Variable::real(torque_model::ROWS[1][7], Input, Continuous, 0.0).unit("N.m/s").describe("Torque model: d tau2 / d t"),
        Q1 = Variable::real("q1", Output, Continuous, 0.0).unit("rad").display_unit("deg")
            .describe("Joint 1 angle, from +x").depends_on_nothing(),
        Q2 = Variable::real("q2", Output, Continuous, 0.0).unit("rad").display_unit("deg")
            .describe("Joint 2 angle, relative to link 1").depends_on_nothing(),
        QD1 = Variable::real("qd1", Output, Continuous, 0.0).unit("rad/s").display_unit("deg/s")
            .describe("Joint 1 velocity").depends_on_nothing(),
        QD2 = Variable::real("qd2", Output, Continuous, 0.0).unit("rad/s").display_unit("deg/s")
            .describe("Joint 2 velocity").depends_on_nothing(),
        TIP_X = Variable::real("tip.x", Output, Continuous, 0.0).unit("m")
            .describe("Tool tip position x (wall normal): T = W(q) - (s, 0)").depends_on_nothing(),
        TIP_Y = Variable::real("tip.y", Output, Continuous, 0.0).unit("m")
            .describe("Tool tip position y (along the wall)").depends_on_nothing(),
        TIP_VX = Variable::real("tip.vx", Output, Continuous, 0.0).unit("m/s")
            .describe("Tool tip velocity x").depends_on_nothing(),
        TIP_VY = Variable::real("tip.vy", Output, Continuous, 0.0).unit("m/s")
            .describe("Tool tip velocity y").depends_on_nothing(),
        SENSOR_FX = Variable::real("sensor.fx", Output, Continuous, 0.0).unit("N")
            .describe("Measured interaction force f on the environment, x (pushing the wall gives fx > 0); from the normal-law model at this FMU's own state while law.valid")
            .depends_on(&SENSOR_FX_DEPENDS),
        SENSOR_FY = Variable::real("sensor.fy", Output, Continuous, 0.0).unit("N")
            .describe("Measured interaction force f on the environment, y")
            .depends_on(&SENSOR_FY_DEPENDS),
        PASSIVE_S = Variable::real("passive.s", Output, Continuous, 0.0).unit("m").display_unit("mm")
            .describe("Compression s of the passive element (0 for the rigid tool)").depends_on_nothing(),
        PASSIVE_SD = Variable::real("passive.sd", Output, Continuous, 0.0).unit("m/s")
            .describe("Compression rate of the passive element").depends_on_nothing(),
        APPLIED_TAU1 = Variable::real("applied.tau1", Output, Continuous, 0.0).unit("N.m")
            .describe("Torque applied at joint 1 after the actuator limit and lag (from the torque model at this FMU's own state while torqueModel.valid and there is no lag)")
            .depends_on(&APPLIED_DEPENDS),
        APPLIED_TAU2 = Variable::real("applied.tau2", Output, Continuous, 0.0).unit("N.m")
            .describe("Torque applied at joint 2 after the actuator limit and lag")
            .depends_on(&APPLIED_DEPENDS),
        ENERGY_KINETIC = Variable::real("energy.kinetic", Output, Continuous, 0.0).unit("J")
            .describe("Kinetic energy of arm and tool").depends_on_nothing(),
        ENERGY_POTENTIAL = Variable::real("energy.potential", Output, Continuous, 0.0).unit("J")
            .describe("Potential energy: gravity of links and tool, the passive spring and end stops").depends_on_nothing(),
        EVENT_FIRST_ONSET = Variable::real("event.firstOnset", Output, Continuous, 0.0).unit("s")
            .describe("Time of the first contact onset (delta rising through 0) located inside a step with law.valid (the start time while event.onsets = 0)")
            .depends_on_nothing(),
        EVENT_LAST_ONSET = Variable::real("event.lastOnset", Output, Continuous, 0.0).unit("s")
            .describe("Time of the latest located contact onset (the start time while event.onsets = 0)")
            .depends_on_nothing(),
        EVENT_LAST_LIFT_OFF = Variable::real("event.lastLiftOff", Output, Continuous, 0.0).unit("s")
            .describe("Time of the latest located lift-off (delta falling through 0; the start time while event.liftOffs = 0)")
            .depends_on_nothing(),
        SOLVER_STEP = Variable::real("solver.step", Local, Continuous, 0.0).unit("s")
            .describe("The error control's proposal for its next internal step (carried from one communication step to the next)"),
        SOLVER_ERROR = Variable::real("solver.error", Local, Continuous, 0.0)
            .describe("The error estimate of the last accepted internal step, relative to the tolerance (the step control's memory)"),
        SOLVER_HOLD_UNTIL = Variable::real("solver.holdUntil", Local, Continuous, 0.0).unit("s")
            .describe("Until when the contact mode is held after its last switch (solver.minDwell)"),
        L1 = Variable::real("L1", Parameter, Fixed, 0.4).unit("m").positive().describe("Length of link 1"),
        L2 = Variable::real("L2", Parameter, Fixed, 0.3).unit("m").positive().describe("Length of link 2"),
        M1 = Variable::real("m1", Parameter, Fixed, 1.0).unit("kg").positive().describe("Mass of link 1"),
        M2 = Variable::real("m2", Parameter, Fixed, 0.5).unit("kg").positive().describe("Mass of link 2"),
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
        FRICTION_V_EPS = Variable::real("friction.vEps", Parameter, Fixed, 1e-3).unit("rad/s").positive()
            .describe("Velocity scale of the smoothed Coulomb friction"),
        TOOL_MASS = Variable::real("tool.mass", Parameter, Fixed, 0.1).unit("kg").min(0.0)
            .describe("Tool mass m_t carried at the tip (> 0 for a compliant tool)"),
        TOOL_K = Variable::real("tool.k", Parameter, Fixed, 1e3).unit("N/m").min(0.0)
            .describe("Passive spring stiffness K_p (fixed scenarios 1e3, variable 1e4)"),
        TOOL_D = Variable::real("tool.d", Parameter, Fixed, 75.0).unit("N.s/m").min(0.0)
            .describe("Passive damper B_p, used by tool.kind = 2 only (fixed scenarios 75, variable 1e3)"),
        TOOL_S_MIN = Variable::real("tool.sMin", Parameter, Fixed, -1e3).unit("m").infinite_allowed()
            .describe("Lower stroke limit of the passive element (stiff end stop beyond it; the default is effectively unlimited)"),
        TOOL_S_MAX = Variable::real("tool.sMax", Parameter, Fixed, 1e3).unit("m").infinite_allowed()
            .describe("Upper stroke limit of the passive element"),
        INIT_Q1 = Variable::real("init.q1", Parameter, Fixed, 0.109190).unit("rad").display_unit("deg")
            .describe("Initial joint 1 angle (tip 0.1351 m from the wall)"),
        INIT_Q2 = Variable::real("init.q2", Parameter, Fixed, 1.570883).unit("rad").display_unit("deg")
            .describe("Initial joint 2 angle"),
        INIT_QD1 = Variable::real("init.qd1", Parameter, Fixed, 0.0).unit("rad/s").describe("Initial joint 1 velocity"),
        INIT_QD2 = Variable::real("init.qd2", Parameter, Fixed, 0.0).unit("rad/s").describe("Initial joint 2 velocity"),
        LIMITS_TAU1 = Variable::real("limits.tau1", Parameter, Fixed, 0.0).unit("N.m").min(0.0).infinite_allowed()
            .describe("Actuator limit |tau1| (0 = no limit)"),
        LIMITS_TAU2 = Variable::real("limits.tau2", Parameter, Fixed, 0.0).unit("N.m").min(0.0).infinite_allowed()
            .describe("Actuator limit |tau2| (0 = no limit)"),
        SENSOR_BIAS_FX = Variable::real("sensor.bias.fx", Parameter, Fixed, 0.0).unit("N")
            .describe("Force sensor: constant offset added to sensor.fx"),
        SENSOR_BIAS_FY = Variable::real("sensor.bias.fy", Parameter, Fixed, 0.0).unit("N")
            .describe("Force sensor: constant offset added to sensor.fy"),
        SENSOR_PERIOD = Variable::real("sensor.period", Parameter, Fixed, 1e-4).unit("s").positive()
            .describe("Force sensor: sample period of a sampled sensor (used while sensor.noise.std, sensor.filter.tau or sensor.delay is set; the ideal sensor reads continuously)"),
        SENSOR_NOISE_STD = Variable::real("sensor.noise.std", Parameter, Fixed, 0.0).unit("N").min(0.0)
            .describe("Force sensor: standard deviation of the white noise added to each sample of each axis (seeded by sensor.noise.seed; a pure function of the seed and the sample's instant)"),
        SENSOR_FILTER_TAU = Variable::real("sensor.filter.tau", Parameter, Fixed, 0.0).unit("s").min(0.0)
            .describe("Force sensor: time constant of its first-order low-pass filter (0 = none), exact for the samples joined by straight lines"),
        SENSOR_DELAY = Variable::real("sensor.delay", Parameter, Fixed, 0.0).unit("s").min(0.0)
            .describe("Force sensor: transport delay (0 = none); a fraction of sensor.period interpolates linearly between the samples around it"),
        SOLVER_MAX_STEP = Variable::real("solver.maxStep", Parameter, Fixed, 1e-5).unit("s").positive()
            .describe("Longest RK4 substep inside a communication step with every input held"),
        SOLVER_MIN_DWELL = Variable::real("solver.minDwell", Parameter, Fixed, DEFAULT_MIN_DWELL).unit("s").min(0.0)
            .describe("Least time a contact phase is held after a located switch while law.valid (>= 0): a safeguard against switches accumulating without end (a crossing within it switches when it is over)"),
        CONTACT_REST_TIME = Variable::real("contact.restTime", Parameter, Fixed, DEFAULT_REST_TIME).unit("s").min(0.0)
            .describe("An impact whose contact would last less than this comes to rest on the surface where the free and the contact dynamics both press the tip on (the contact-gated disturbance against the force loop): the Filippov sliding contact, whose measured force is the mix of the two (>= 0; 0 never rests). Longer bounces are located one by one"),
        SOLVER_TOLERANCE = Variable::real("solver.tolerance", Parameter, Fixed, DEFAULT_TOLERANCE).positive()
            .describe("Error tolerance of the Dormand-Prince 5(4) steps taken while an interface model is valid or an input derivative is set: the local error of each state is held below tolerance * (1 + |state|)"),
        ACTUATOR_LAG = Variable::real("actuator.lag", Parameter, Fixed, 0.0).unit("s").min(0.0)
            .describe("Time constant T of the actuators' first-order torque lag (0 = none): the applied torque follows T d(applied.tau)/dt = limited command - applied.tau, starting settled on the first step's command; 0 or >= solver.maxStep"),
        ACTUATOR_TAU1 = Variable::real("actuator.tau1", Local, Continuous, 0.0).unit("N.m")
            .describe("The lagging actuator's state: the torque it applies at joint 1 (while actuator.lag > 0 and actuator.started)"),
        ACTUATOR_TAU2 = Variable::real("actuator.tau2", Local, Continuous, 0.0).unit("N.m")
            .describe("The lagging actuator's state at joint 2"),
    }
    integer {
        TOOL_KIND = Variable::integer("tool.kind", Parameter, Fixed, 0).choice::<ToolKind>()
            .describe("End-effector"),
        SENSOR_LOCATION = Variable::integer("sensor.location", Parameter, Fixed, 0).choice::<SensorLocation>()
            .describe("Force sensor location"),
        SENSOR_NOISE_SEED = Variable::integer("sensor.noise.seed", Parameter, Fixed, 1).min(0.0)
            .describe("Force sensor: seed of the noise (same seed, same numbers)"),
        EVENT_ONSETS = Variable::integer("event.onsets", Output, Discrete, 0)
            .describe("Contact onsets located so far (delta rising through 0 inside a step with law.valid)")
            .depends_on_nothing(),
        EVENT_LIFT_OFFS = Variable::integer("event.liftOffs", Output, Discrete, 0)
            .describe("Lift-offs located so far (delta falling through 0)")
            .depends_on_nothing(),
        SOLVER_MODE = Variable::integer("solver.mode", Local, Discrete, -1)
            .describe("The contact phase the steps hold: 0 free, 1 pushing, 2 clipped, 3 resting on the surface (-1 before the first driven step)"),
        SOLVER_MAX_STEPS_PER_CALL = Variable::integer("solver.maxSteps", Parameter, Fixed, 100_000).min(1.0)
            .describe("The most Dormand-Prince steps one communication step may take; more discard the step (a diverging run then fails in a fraction of a second instead of minutes)"),
        SOLVER_STEPS = Variable::integer("solver.steps", Output, Discrete, 0)
            .describe("Internal Dormand-Prince steps taken so far (0 while every input is held and RK4 substeps are taken)")
            .depends_on_nothing(),
    }
    boolean {
        SATURATED = Variable::boolean("applied.saturated", Output, Discrete, false)
            .describe("True while an actuator limit clips the commanded torque")
            .depends_on(&APPLIED_DEPENDS),
        EVENT_IN_CONTACT = Variable::boolean("event.inContact", Output, Discrete, false)
            .describe("True while the tip touches the wall in the driven steps: pushing, let go of inside it, or resting on it (false while every input is held)")
            .depends_on_nothing(),
        LAW_VALID = Variable::boolean(normal_law::VALID, Input, Discrete, false)
            .describe("Normal-law model valid (from environment.law.valid): the contact force comes from law.* at this FMU's own state inside its steps; false holds contact.*"),
        LAW_OFFSET_GATED = Variable::boolean(normal_law::OFFSET_GATED, Input, Discrete, true)
            .describe("Normal-law model: the disturbance acts only while delta > 0"),
        TORQUE_MODEL_VALID = Variable::boolean(torque_model::VALID, Input, Discrete, false)
            .describe("Torque model valid (from controller.torqueModel.valid): the torques come from tau<i>.c0 and dtau<i>.* inside the steps; false holds tau1, tau2"),
        ACTUATOR_STARTED = Variable::boolean("actuator.started", Local, Discrete, false)
            .describe("Whether the lagging actuator's state was set (on the first step's command; false before the first step)"),
    }
}

/// The default of `solver.tolerance`.
pub const DEFAULT_TOLERANCE: f64 = 1e-10;
/// The default of `solver.minDwell` (s).
pub const DEFAULT_MIN_DWELL: f64 = 1e-7;
/// The default of `contact.restTime` (s).
pub const DEFAULT_REST_TIME: f64 = 1e-4;

/// The plant with its checked parameters; its state lives in the FMU's values.
#[derive(Clone, Debug)]
pub struct Robot {
    params: PlantParams,
    max_substep: f64,
    tolerance: f64,
    min_dwell: f64,
    /// The most Dormand–Prince steps one communication step may take (`solver.maxSteps`).
    max_steps: u64,
    /// The state-only outputs of the last state they were computed for: a master reads
    /// the tip before and the sensor after setting the contact force, and only the second
    /// read depends on the new input.
    observed: Option<(PlantState, PlantObservation)>,
    /// The sampled force sensor, when noise, a filter or a delay is set: its state is this
    /// model's internal state.
    sensor: Option<SampledSensor>,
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

    /// The error tolerance of the driven steps (`solver.tolerance`).
    pub fn tolerance(&self) -> f64 {
        self.tolerance
    }

    /// The least dwell in a contact mode (`solver.minDwell`).
    pub fn min_dwell(&self) -> f64 {
        self.min_dwell
    }

    /// Whether the force sensor is sampled (noise, a filter or a delay set).
    pub fn has_sampled_sensor(&self) -> bool {
        self.sensor.is_some()
    }

    /// The initial state the parameters give (docs/model.md §2.4).
    pub fn initial_state(v: &Values) -> PlantState {
        PlantState {
            q: Vector2::new(v[INIT_Q1], v[INIT_Q2]),
            qd: Vector2::new(v[INIT_QD1], v[INIT_QD2]),
            s: 0.0,
            sd: 0.0,
            tau: Vector2::zeros(),
        }
    }
}

fn state_of(v: &Values) -> PlantState {
    PlantState {
        q: Vector2::new(v[Q1], v[Q2]),
        qd: Vector2::new(v[QD1], v[QD2]),
        s: v[PASSIVE_S],
        sd: v[PASSIVE_SD],
        tau: Vector2::new(v[ACTUATOR_TAU1], v[ACTUATOR_TAU2]),
    }
}

/// Writes the plant state a step reached.
fn write_state(v: &mut Values, state: &PlantState) {
    v[Q1] = state.q.x;
    v[Q2] = state.q.y;
    v[QD1] = state.qd.x;
    v[QD2] = state.qd.y;
    v[PASSIVE_S] = state.s;
    v[PASSIVE_SD] = state.sd;
    v[ACTUATOR_TAU1] = state.tau.x;
    v[ACTUATOR_TAU2] = state.tau.y;
}

fn inputs_of(v: &Values) -> PlantInputs {
    PlantInputs {
        tau: Vector2::new(v[TAU1], v[TAU2]),
        contact: Vector2::new(v[CONTACT_FX], v[CONTACT_FY]),
        tau_dist: Vector2::new(v[DIST_TAU1], v[DIST_TAU2]),
    }
}

/// The interface models the robot reads (docs/model.md §11).
const LAW: normal_law::Variables = fmu_interface::normal_law_variables!();
const TORQUE_MODEL: torque_model::Variables = fmu_interface::torque_model_variables!();

/// The arm's parameters (docs/model.md §10).
const ARM: arm::Variables = arm::Variables {
    l1: L1,
    l2: L2,
    m1: M1,
    m2: M2,
    lc1: LC1,
    lc2: LC2,
    i1: I1,
    i2: I2,
    g: G,
};

/// What drives the plant from the communication point at `time`: the held inputs with
/// the derivatives a master set, and the interface models whose `valid` input is true.
fn drive_of(v: &Values, time: f64) -> Drive {
    let law = LAW.read(v);
    let torque = TORQUE_MODEL.read(v);
    Drive {
        held: inputs_of(v),
        rates: PlantInputs {
            tau: Vector2::new(v.rate(TAU1), v.rate(TAU2)),
            contact: Vector2::new(v.rate(CONTACT_FX), v.rate(CONTACT_FY)),
            tau_dist: Vector2::new(v.rate(DIST_TAU1), v.rate(DIST_TAU2)),
        },
        start: time,
        law,
        torque,
        measured: None,
    }
}

/// The located events as they stand in the values (`start` is the start time, which the
/// times read before the first event of their kind).
fn events_of(v: &Values) -> ContactEvents {
    let count = |x: i32| u64::try_from(x).unwrap_or(0);
    let onsets = count(v[EVENT_ONSETS]);
    ContactEvents {
        onsets,
        lift_offs: count(v[EVENT_LIFT_OFFS]),
        first_onset: (onsets > 0).then_some(v[EVENT_FIRST_ONSET]),
        last_onset: (onsets > 0).then_some(v[EVENT_LAST_ONSET]),
        last_lift_off: (v[EVENT_LIFT_OFFS] > 0).then_some(v[EVENT_LAST_LIFT_OFF]),
    }
}

/// The contact phase's code in `solver.mode`.
fn mode_code(phase: ContactPhase) -> i32 {
    match phase {
        ContactPhase::Law(ContactMode::Free) => 0,
        ContactPhase::Law(ContactMode::Pushing) => 1,
        ContactPhase::Law(ContactMode::Clipped) => 2,
        ContactPhase::Resting => 3,
    }
}

fn mode_of(code: i32) -> Option<ContactPhase> {
    match code {
        0 => Some(ContactPhase::Law(ContactMode::Free)),
        1 => Some(ContactPhase::Law(ContactMode::Pushing)),
        2 => Some(ContactPhase::Law(ContactMode::Clipped)),
        3 => Some(ContactPhase::Resting),
        _ => None,
    }
}

fn write_events(v: &mut Values, e: &ContactEvents) {
    let count = |x: u64| i32::try_from(x).unwrap_or(i32::MAX);
    v[EVENT_ONSETS] = count(e.onsets);
    v[EVENT_LIFT_OFFS] = count(e.lift_offs);
    if let Some(t) = e.first_onset {
        v[EVENT_FIRST_ONSET] = t;
    }
    if let Some(t) = e.last_onset {
        v[EVENT_LAST_ONSET] = t;
    }
    if let Some(t) = e.last_lift_off {
        v[EVENT_LAST_LIFT_OFF] = t;
    }
}

impl Model for Robot {
    const INFO: ModelInfo = ModelInfo {
        model_identifier: "robot",
        model_name: "Two-link robot arm with passive compliant tool",
        description: "A 2-DOF planar arm in a vertical plane carrying a tool that is rigid, spring-mounted or spring-damper-mounted along the wall normal; outputs joint states, tip motion and the measured interaction force.",
        default_stop_time: fmu_interface::DEFAULT_STOP_TIME,
        default_step_size: fmu_interface::DEFAULT_STEP_SIZE,
        can_interpolate_inputs: true,
        producer: fmi_export::producer_from_manifest!(),
    };

    fn variables() -> Vec<Variable> {
        variables()
    }

    fn configure(v: &Values) -> Result<Self, ModelError> {
        let params = PlantParams {
            arm: ARM.read(v),
            tool: ToolParams {
                kind: v.choice::<ToolKind>(TOOL_KIND)?,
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
            actuator_lag: v[ACTUATOR_LAG],
            sensor_location: v.choice::<SensorLocation>(SENSOR_LOCATION)?,
            sensor_bias: Vector2::new(v[SENSOR_BIAS_FX], v[SENSOR_BIAS_FY]),
            rest_time: v[CONTACT_REST_TIME],
        };
        params.validate().map_err(|e| ModelError(e.to_string()))?;
        if params.has_actuator_lag() && params.actuator_lag < v[SOLVER_MAX_STEP] {
            return Err(ModelError(format!(
                "parameter `actuator.lag` = {} s: must be 0 (no lag) or >= solver.maxStep = {} s, the longest RK4 substep, for the substeps to follow the lag stably",
                v[ACTUATOR_LAG], v[SOLVER_MAX_STEP]
            )));
        }
        let chain = SensorChain {
            period: v[SENSOR_PERIOD],
            noise_std: v[SENSOR_NOISE_STD],
            seed: u64::try_from(v[SENSOR_NOISE_SEED]).unwrap_or(0),
            filter: FirstOrderLag {
                time_constant: v[SENSOR_FILTER_TAU],
            },
            delay_samples: SensorChain::delay_samples(v[SENSOR_DELAY], v[SENSOR_PERIOD]).map_err(
                |rule| {
                    ModelError(format!(
                        "parameter `sensor.delay` = {}: {rule}",
                        v[SENSOR_DELAY]
                    ))
                },
            )?,
        };
        // solver.* and contact.restTime have bounds only, which the layer checked.
        Ok(Robot {
            params,
            max_substep: v[SOLVER_MAX_STEP],
            tolerance: v[SOLVER_TOLERANCE],
            min_dwell: v[SOLVER_MIN_DWELL],
            max_steps: u64::try_from(v[SOLVER_MAX_STEPS_PER_CALL]).unwrap_or(1),
            observed: None,
            // Started at the start time by `start`.
            sensor: chain.is_sampled().then(|| SampledSensor::new(chain, 0.0)),
        })
    }

    fn start(&mut self, v: &mut Values, time: f64) {
        v[Q1] = v[INIT_Q1];
        v[Q2] = v[INIT_Q2];
        v[QD1] = v[INIT_QD1];
        v[QD2] = v[INIT_QD2];
        v[PASSIVE_S] = 0.0;
        v[PASSIVE_SD] = 0.0;
        v[ACTUATOR_TAU1] = 0.0;
        v[ACTUATOR_TAU2] = 0.0;
        v[ACTUATOR_STARTED] = false;
        v[SOLVER_STEP] = 0.0;
        v[SOLVER_ERROR] = 0.0;
        v[SOLVER_HOLD_UNTIL] = time;
        v[SOLVER_MODE] = -1;
        v[EVENT_IN_CONTACT] = false;
        v[SOLVER_STEPS] = 0;
        v[EVENT_ONSETS] = 0;
        v[EVENT_LIFT_OFFS] = 0;
        v[EVENT_FIRST_ONSET] = time;
        v[EVENT_LAST_ONSET] = time;
        v[EVENT_LAST_LIFT_OFF] = time;
        if let Some(sensor) = &mut self.sensor {
            *sensor = SampledSensor::new(*sensor.chain(), time);
        }
    }

    fn update_outputs(&mut self, v: &mut Values, time: f64, _log: &mut Log) {
        let state = state_of(v);
        let (sensor, commanded) = self.sensor_and_command(v, time);
        let p = self.params;
        let observation = match self.observed {
            Some((seen, observation)) if seen == state => observation,
            _ => {
                let observation = p.observe(&state);
                self.observed = Some((state, observation));
                observation
            }
        };
        let limited = p.applied_torque(commanded);
        let applied = if p.has_actuator_lag() && v[ACTUATOR_STARTED] {
            state.tau
        } else {
            limited
        };
        v[TIP_X] = observation.tip.x;
        v[TIP_Y] = observation.tip.y;
        v[TIP_VX] = observation.tip_velocity.x;
        v[TIP_VY] = observation.tip_velocity.y;
        v[SENSOR_FX] = sensor.x;
        v[SENSOR_FY] = sensor.y;
        v[APPLIED_TAU1] = applied.x;
        v[APPLIED_TAU2] = applied.y;
        v[SATURATED] = limited != commanded;
        v[ENERGY_KINETIC] = observation.kinetic_energy;
        v[ENERGY_POTENTIAL] = observation.potential_energy;
    }

    fn do_step(
        &mut self,
        v: &mut Values,
        time: f64,
        step: f64,
        _log: &mut Log,
    ) -> Result<(), ModelError> {
        if self.params.has_actuator_lag() && !v[ACTUATOR_STARTED] {
            // The actuators start settled on the first command; set on a copy, so that a
            // step that fails leaves the state as it was.
            let mut values = v.clone();
            let (_, commanded) = self.sensor_and_command(&values, time);
            let settled = self.params.applied_torque(commanded);
            values[ACTUATOR_TAU1] = settled.x;
            values[ACTUATOR_TAU2] = settled.y;
            values[ACTUATOR_STARTED] = true;
            self.step_from(&mut values, time, step)?;
            *v = values;
            return Ok(());
        }
        self.step_from(v, time, step)
    }

    fn max_step_size(&self) -> f64 {
        // The bound of the held-input path; the driven one's cost follows the physics,
        // not the step. A sampled sensor takes each of its samples.
        let held = self.max_substep * MAX_SUBSTEPS_PER_STEP;
        match &self.sensor {
            Some(sensor) => held.min(sensor.chain().period * MAX_SENSOR_SAMPLES_PER_STEP),
            None => held,
        }
    }

    fn equations_html() -> &'static str {
        include_str!("equations.html")
    }

    fn internal_state(&self) -> Vec<f64> {
        self.sensor
            .as_ref()
            .map_or_else(Vec::new, SampledSensor::state)
    }

    fn restore_internal_state(&mut self, numbers: &[f64], time: f64) -> Result<(), String> {
        match &mut self.sensor {
            Some(sensor) => {
                let mut restored = SampledSensor::new(*sensor.chain(), time);
                restored.restore(numbers)?;
                *sensor = restored;
                Ok(())
            }
            None if numbers.is_empty() => Ok(()),
            None => Err(format!(
                "{} numbers of sensor state, and this robot's sensor is ideal (not sampled)",
                numbers.len()
            )),
        }
    }
}

impl Robot {
    /// The measured force and the commanded torque at the communication point at `time`.
    /// With a model valid they are the models' at this state, so no master's lag reaches
    /// them; a sampled sensor reads its held sample, which the torque model then reads.
    fn sensor_and_command(&self, v: &Values, time: f64) -> (Vector2<f64>, Vector2<f64>) {
        let state = state_of(v);
        let drive = drive_of(v, time);
        let p = &self.params;
        let mode = mode_of(v[SOLVER_MODE]);
        let (mut sensor, mut commanded) = if drive.law.is_some() || drive.torque.is_some() {
            let u = p.driven_inputs(time, &state, &drive, mode);
            (u.sensor, u.inputs.tau)
        } else {
            (p.sensor_force(&state, drive.held.contact), drive.held.tau)
        };
        if let Some(sampled) = &self.sensor {
            let reading = Vector2::from(sampled.reading(time, sensor.into()));
            if drive.torque.is_some() {
                let measured = Drive {
                    measured: Some(reading),
                    ..drive
                };
                commanded = p.driven_inputs(time, &state, &measured, mode).inputs.tau;
            }
            sensor = reading;
        }
        (sensor, commanded)
    }

    /// One communication step from the values `v` hold, by the path its inputs take.
    fn step_from(&mut self, v: &mut Values, time: f64, step: f64) -> Result<(), ModelError> {
        let drive = drive_of(v, time);
        if self.sensor.is_some() {
            return self.sampled_step(v, time, step, drive);
        }
        if !drive.is_held() {
            return self.driven_step(v, time, step, &drive);
        }
        self.held_step(v, step, &drive)
    }

    /// A step with the sensor sampled: the step cut at the sample instants, each sample
    /// taken from the state and inputs of its instant, the torque model (if any) reading
    /// the held sample over each piece. Written to `v` only once the whole step is good.
    fn sampled_step(
        &mut self,
        v: &mut Values,
        time: f64,
        step: f64,
        drive: Drive,
    ) -> Result<(), ModelError> {
        let Some(mut sensor) = self.sensor.clone() else {
            return Err(ModelError("internal: no sampled sensor".into()));
        };
        let mut values = v.clone();
        let end = time + step;
        // A sample closer to the step's end than this is the next step's first.
        let slack = 1e-9 * sensor.chain().period;
        let mut t = time;
        loop {
            while sensor.is_due(t) {
                let force = self.true_sensor_force(&values, t, &drive);
                sensor.take(force.into());
            }
            let next = sensor.next_instant();
            let until = if next < end - slack { next } else { end };
            if until <= t {
                return Err(ModelError(format!(
                    "sensor.period = {} s is too short to count its samples at t = {t} s (the sample instants no longer advance in double precision)",
                    sensor.chain().period
                )));
            }
            let piece = Drive {
                measured: drive.torque.is_some().then(|| Vector2::from(sensor.held())),
                ..drive
            };
            if piece.is_held() {
                self.held_step(&mut values, until - t, &piece)?;
            } else {
                self.driven_step(&mut values, t, until - t, &piece)?;
            }
            if until == end {
                break;
            }
            t = until;
        }
        *v = values;
        self.sensor = Some(sensor);
        Ok(())
    }

    /// What an ideal sensor reads at `time` in the state `v` holds.
    fn true_sensor_force(&self, v: &Values, time: f64, drive: &Drive) -> Vector2<f64> {
        let state = state_of(v);
        if !drive.is_held() {
            self.params
                .driven_inputs(time, &state, drive, mode_of(v[SOLVER_MODE]))
                .sensor
        } else {
            self.params.sensor_force(&state, drive.held.contact)
        }
    }

    /// A step with every input held: fixed RK4 substeps.
    fn held_step(&mut self, v: &mut Values, step: f64, drive: &Drive) -> Result<(), ModelError> {
        let mut state = state_of(v);
        let inputs = drive.held;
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
        write_state(v, &state);
        Ok(())
    }

    /// A step with inputs that are not held: the interface models of docs/model.md §11.3 or
    /// inputs extrapolated with their derivatives, under error control, every contact
    /// onset and lift-off located. The new state is written only once it is complete.
    fn driven_step(
        &mut self,
        v: &mut Values,
        time: f64,
        step: f64,
        drive: &Drive,
    ) -> Result<(), ModelError> {
        if let Some((name, value, rule)) = drive.law.as_ref().and_then(NormalLaw::defect) {
            return Err(ModelError(format!("input `{name}` = {value}: {rule}")));
        }
        let mut state = state_of(v);
        let mut memory = Memory {
            step: v[SOLVER_STEP],
            mode: mode_of(v[SOLVER_MODE]),
            hold_until: v[SOLVER_HOLD_UNTIL],
            error: v[SOLVER_ERROR],
        };
        let mut counters = Counters {
            steps: u64::try_from(v[SOLVER_STEPS]).unwrap_or(0),
            ..Counters::default()
        };
        let mut events = events_of(v);
        self.params
            .advance_driven(
                &mut state,
                time,
                step,
                drive,
                &Settings {
                    tolerance: self.tolerance,
                    max_step: f64::INFINITY,
                    min_dwell: self.min_dwell,
                    max_steps: self.max_steps,
                },
                &mut memory,
                &mut counters,
                |s| events.record(&s),
            )
            .map_err(|e| {
                ModelError(format!(
                    "{e} (solver.tolerance = {}, solver.maxSteps = {}; the inputs were tau = ({}, {}) N.m, contact = ({}, {}) N, law.valid = {}, torqueModel.valid = {})",
                    self.tolerance,
                    self.max_steps,
                    drive.held.tau.x,
                    drive.held.tau.y,
                    drive.held.contact.x,
                    drive.held.contact.y,
                    drive.law.is_some(),
                    drive.torque.is_some()
                ))
            })?;
        let finite = state.q.iter().chain(state.qd.iter()).all(|x| x.is_finite())
            && state.s.is_finite()
            && state.sd.is_finite();
        if !finite {
            return Err(ModelError(format!(
                "the plant state became non-finite within the step from t = {time} (law.valid = {}, torqueModel.valid = {})",
                drive.law.is_some(),
                drive.torque.is_some()
            )));
        }
        write_state(v, &state);
        v[SOLVER_STEP] = memory.step;
        v[SOLVER_MODE] = memory.mode.map_or(-1, mode_code);
        v[EVENT_IN_CONTACT] =
            drive.law.is_some() && memory.mode.is_some_and(ContactPhase::in_contact);
        v[SOLVER_HOLD_UNTIL] = memory.hold_until;
        v[SOLVER_ERROR] = memory.error;
        v[SOLVER_STEPS] = i32::try_from(counters.steps).unwrap_or(i32::MAX);
        write_events(v, &events);
        Ok(())
    }
}

#[cfg(test)]
mod tests;
