//! The controller FMU (docs/model.md §4–5): feedback-linearized hybrid control, position along
//! the wall (a double-S reference) and force along its normal.
#![forbid(unsafe_code)]

use contact_physics::controller::{ControllerParams, ForceRateFilter, ForceRateSource, Gains};
use contact_physics::double_s::{DoubleS, DoubleSLimits};
use contact_physics::signal::hold::SampleClock;
use contact_physics::torque_model::ControllerPoint;
use fmi_export::{
    Causality::*, Log, Model, ModelError, ModelInfo, Values, Variability::*, Variable,
};
use fmu_interface::{arm, torque_model};
use nalgebra::Vector2;

const ALL_INPUTS: &[&str] = &["q1", "q2", "qd1", "qd2", "force.fx", "force.fy"];
const JOINTS: &[&str] = &["q1", "q2", "qd1", "qd2"];

fmi_export::declare_variables! {
    real {
        Q1 = Variable::real("q1", Input, Continuous, 0.109190).unit("rad").display_unit("deg")
            .describe("Measured joint 1 angle (encoder)"),
        Q2 = Variable::real("q2", Input, Continuous, 1.570883).unit("rad").display_unit("deg")
            .describe("Measured joint 2 angle (encoder)"),
        QD1 = Variable::real("qd1", Input, Continuous, 0.0).unit("rad/s").display_unit("deg/s")
            .describe("Measured joint 1 velocity"),
        QD2 = Variable::real("qd2", Input, Continuous, 0.0).unit("rad/s").display_unit("deg/s")
            .describe("Measured joint 2 velocity"),
        FORCE_FX = Variable::real("force.fx", Input, Continuous, 0.0).unit("N")
            .describe("Measured interaction force f, x (force sensor; pushing the wall gives fx > 0)"),
        FORCE_FY = Variable::real("force.fy", Input, Continuous, 0.0).unit("N")
            .describe("Measured interaction force f, y"),
        TAU1 = Variable::real("tau1", Output, Continuous, 0.0).unit("N.m")
            .describe("Joint 1 torque command (after limits.tau1)").depends_on(ALL_INPUTS),
        TAU2 = Variable::real("tau2", Output, Continuous, 0.0).unit("N.m")
            .describe("Joint 2 torque command (after limits.tau2)").depends_on(ALL_INPUTS),
        REF_X = Variable::real("ref.x", Output, Continuous, 0.0).unit("m")
            .describe("Desired normal position x_D = wall.x (reported only: the normal axis is force-controlled)")
            .depends_on_nothing(),
        REF_Y = Variable::real("ref.y", Output, Continuous, 0.0).unit("m")
            .describe("Desired tangential position y_D(t) (double-S profile)").depends_on_nothing(),
        REF_VY = Variable::real("ref.vy", Output, Continuous, 0.0).unit("m/s")
            .describe("Desired tangential velocity").depends_on_nothing(),
        REF_AY = Variable::real("ref.ay", Output, Continuous, 0.0).unit("m/s2")
            .describe("Desired tangential acceleration").depends_on_nothing(),
        REF_FX = Variable::real("ref.fx", Output, Continuous, 0.0).unit("N")
            .describe("Desired normal force f_D = ref.fN").depends_on_nothing(),
        ERROR_X = Variable::real("error.x", Output, Continuous, 0.0).unit("m")
            .describe("Normal position error wall.x - x at the wrist estimate W(q)").depends_on(&["q1", "q2"]),
        ERROR_Y = Variable::real("error.y", Output, Continuous, 0.0).unit("m")
            .describe("Tangential position error y_D - y at the wrist estimate").depends_on(&["q1", "q2"]),
        ERROR_VX = Variable::real("error.vx", Output, Continuous, 0.0).unit("m/s")
            .describe("Normal velocity error 0 - xdot at the wrist estimate").depends_on(JOINTS),
        ERROR_VY = Variable::real("error.vy", Output, Continuous, 0.0).unit("m/s")
            .describe("Tangential velocity error ydot_D - ydot at the wrist estimate").depends_on(JOINTS),
        ERROR_FX = Variable::real("error.fx", Output, Continuous, 0.0).unit("N")
            .describe("Normal force error f_D - fx").depends_on(&["force.fx"]),
        ERROR_FY = Variable::real("error.fy", Output, Continuous, 0.0).unit("N")
            .describe("Tangential force error 0 - fy").depends_on(&["force.fy"]),
        COMMAND_AX = Variable::real("command.ax", Output, Continuous, 0.0).unit("m/s2")
            .describe("Task command a_x of the normal force law (Eq. 24)")
            .depends_on(&["q1", "q2", "qd1", "qd2", "force.fx"]),
        COMMAND_AY = Variable::real("command.ay", Output, Continuous, 0.0).unit("m/s2")
            .describe("Task command a_y of the tangential position law (Eq. 16)").depends_on(JOINTS),
        TASK_FORCE_FX = Variable::real("taskForce.fx", Output, Continuous, 0.0).unit("N")
            .describe("Task-space force J^-T tau, x").depends_on(ALL_INPUTS),
        TASK_FORCE_FY = Variable::real("taskForce.fy", Output, Continuous, 0.0).unit("N")
            .describe("Task-space force J^-T tau, y (the paper's tangential 'force')").depends_on(ALL_INPUTS),
        TAU1_C0 = Variable::real(torque_model::ROWS[0][0], Output, Continuous, 0.0).unit("N.m")
            .describe("Torque model (docs/model.md §11.2): tau1 = c0 + sum_j dtau1/dy_j y_j + dtau1/dt t, y = (q1, q2, qd1, qd2, fx, fy), absolute time t; the limit where tau1 is clipped")
            .depends_on(ALL_INPUTS).on_demand(),
        DTAU1_DQ1 = Variable::real(torque_model::ROWS[0][1], Output, Continuous, 0.0).unit("N.m/rad")
            .describe("Torque model: d tau1 / d q1 (0 where tau1 is clipped)").depends_on(ALL_INPUTS).on_demand(),
        DTAU1_DQ2 = Variable::real(torque_model::ROWS[0][2], Output, Continuous, 0.0).unit("N.m/rad")
            .describe("Torque model: d tau1 / d q2").depends_on(ALL_INPUTS).on_demand(),
        DTAU1_DQD1 = Variable::real(torque_model::ROWS[0][3], Output, Continuous, 0.0).unit("N.m.s/rad")
            .describe("Torque model: d tau1 / d qd1").depends_on(ALL_INPUTS).on_demand(),
        DTAU1_DQD2 = Variable::real(torque_model::ROWS[0][4], Output, Continuous, 0.0).unit("N.m.s/rad")
            .describe("Torque model: d tau1 / d qd2").depends_on(ALL_INPUTS).on_demand(),
        DTAU1_DFX = Variable::real(torque_model::ROWS[0][5], Output, Continuous, 0.0).unit("m")
            .describe("Torque model: d tau1 / d fx").depends_on(ALL_INPUTS).on_demand(),
        DTAU1_DFY = Variable::real(torque_model::ROWS[0][6], Output, Continuous, 0.0).unit("m")
            .describe("Torque model: d tau1 / d fy").depends_on(ALL_INPUTS).on_demand(),
        DTAU1_DT = Variable::real(torque_model::ROWS[0][7], Output, Continuous, 0.0).unit("N.m/s")
            .describe("Torque model: d tau1 / d t (the tangential reference and the force-rate filter)").depends_on(ALL_INPUTS).on_demand(),
        TAU2_C0 = Variable::real(torque_model::ROWS[1][0], Output, Continuous, 0.0).unit("N.m")
            .describe("Torque model: tau2 = c0 + sum_j dtau2/dy_j y_j + dtau2/dt t").depends_on(ALL_INPUTS).on_demand(),
        DTAU2_DQ1 = Variable::real(torque_model::ROWS[1][1], Output, Continuous, 0.0).unit("N.m/rad")
            .describe("Torque model: d tau2 / d q1 (0 where tau2 is clipped)").depends_on(ALL_INPUTS).on_demand(),
        DTAU2_DQ2 = Variable::real(torque_model::ROWS[1][2], Output, Continuous, 0.0).unit("N.m/rad")
            .describe("Torque model: d tau2 / d q2").depends_on(ALL_INPUTS).on_demand(),
        DTAU2_DQD1 = Variable::real(torque_model::ROWS[1][3], Output, Continuous, 0.0).unit("N.m.s/rad")
            .describe("Torque model: d tau2 / d qd1").depends_on(ALL_INPUTS).on_demand(),
        DTAU2_DQD2 = Variable::real(torque_model::ROWS[1][4], Output, Continuous, 0.0).unit("N.m.s/rad")
            .describe("Torque model: d tau2 / d qd2").depends_on(ALL_INPUTS).on_demand(),
        DTAU2_DFX = Variable::real(torque_model::ROWS[1][5], Output, Continuous, 0.0).unit("m")
            .describe("Torque model: d tau2 / d fx").depends_on(ALL_INPUTS).on_demand(),
        DTAU2_DFY = Variable::real(torque_model::ROWS[1][6], Output, Continuous, 0.0).unit("m")
            .describe("Torque model: d tau2 / d fy").depends_on(ALL_INPUTS).on_demand(),
        DTAU2_DT = Variable::real(torque_model::ROWS[1][7], Output, Continuous, 0.0).unit("N.m/s")
            .describe("Torque model: d tau2 / d t").depends_on(ALL_INPUTS).on_demand(),
        SAMPLE_TAU1 = Variable::real("sample.tau1", Local, Discrete, 0.0).unit("N.m")
            .describe("Sampled controller: joint 1 torque held since the last sample"),
        SAMPLE_TAU2 = Variable::real("sample.tau2", Local, Discrete, 0.0).unit("N.m")
            .describe("Sampled controller: joint 2 torque held since the last sample"),
        SAMPLE_NEXT = Variable::real("sample.next", Local, Discrete, 0.0)
            .describe("Sampled controller: index k of the next sample instant k * sample.period"),
        FILTER_STATE = Variable::real("forceRate.filterState", Local, Continuous, 0.0).unit("N")
            .describe("Memory of the low-pass filter of the measured force (forceRate.source = 1)"),
        GAIN_KTP = Variable::real("gain.kTP", Parameter, Fixed, Gains::FIXED.k_tp).unit("1/s2").min(0.0)
            .describe("Tangential position gain k_TP"),
        GAIN_KTV = Variable::real("gain.kTV", Parameter, Fixed, Gains::FIXED.k_tv).unit("1/s").min(0.0)
            .describe("Tangential velocity gain k_TV"),
        GAIN_KNP = Variable::real("gain.kNP", Parameter, Fixed, Gains::FIXED.k_np).unit("1/s2").min(0.0)
            .describe("Normal force gain k_NP (fixed set 1e7; published variable set 10)"),
        GAIN_KNV = Variable::real("gain.kNV", Parameter, Fixed, Gains::FIXED.k_nv).unit("1/s").min(0.0)
            .describe("Normal force-rate gain k_NV (fixed set 1e3; published variable set 0.01)"),
        K_ENV = Variable::real("kEnv", Parameter, Fixed, 1e6).unit("N/m").positive()
            .describe("The controller's estimate of the wall stiffness"),
        FORCE_RATE_TAU = Variable::real("forceRate.tau", Parameter, Fixed, 1e-3).unit("s").positive()
            .describe("Time constant of the measured-force derivative filter"),
        REF_FN = Variable::real("ref.fN", Parameter, Fixed, 10.0).unit("N")
            .describe("Desired normal force f_D"),
        WALL_X = Variable::real("wall.x", Parameter, Fixed, 0.5).unit("m")
            .describe("Wall position x_D, reported as ref.x"),
        TRAJ_Y0 = Variable::real("traj.y0", Parameter, Fixed, 0.0).unit("m")
            .describe("Start of the tangential double-S profile"),
        TRAJ_Y1 = Variable::real("traj.y1", Parameter, Fixed, 0.45).unit("m")
            .describe("End of the tangential double-S profile"),
        TRAJ_VMAX = Variable::real("traj.vmax", Parameter, Fixed, 0.04).unit("m/s").positive()
            .describe("Velocity limit of the profile"),
        TRAJ_AMAX = Variable::real("traj.amax", Parameter, Fixed, 0.01).unit("m/s2").positive()
            .describe("Acceleration limit of the profile"),
        TRAJ_JMAX = Variable::real("traj.jmax", Parameter, Fixed, 0.005).unit("m/s3").positive()
            .describe("Jerk limit of the profile"),
        TRAJ_T_START = Variable::real("traj.tStart", Parameter, Fixed, 0.0).unit("s")
            .describe("Start time of the profile"),
        DLS_THRESHOLD = Variable::real("dls.threshold", Parameter, Fixed, 1e-3).unit("m2").min(0.0)
            .describe("|det J| below which damped least squares replaces the inverse"),
        DLS_LAMBDA = Variable::real("dls.lambda", Parameter, Fixed, 1e-2).unit("m").positive()
            .describe("Damping lambda of the damped least-squares inverse"),
        MODEL_L1 = Variable::real("model.L1", Parameter, Fixed, 0.4).unit("m").positive().describe("Controller model: length of link 1"),
        MODEL_L2 = Variable::real("model.L2", Parameter, Fixed, 0.3).unit("m").positive().describe("Controller model: length of link 2"),
        MODEL_M1 = Variable::real("model.m1", Parameter, Fixed, 1.0).unit("kg").positive().describe("Controller model: mass of link 1"),
        MODEL_M2 = Variable::real("model.m2", Parameter, Fixed, 0.5).unit("kg").positive().describe("Controller model: mass of link 2"),
        MODEL_LC1 = Variable::real("model.lc1", Parameter, Fixed, 0.2).unit("m").min(0.0).describe("Controller model: centre of mass of link 1"),
        MODEL_LC2 = Variable::real("model.lc2", Parameter, Fixed, 0.15).unit("m").min(0.0).describe("Controller model: centre of mass of link 2"),
        MODEL_I1 = Variable::real("model.I1", Parameter, Fixed, 1.0 * 0.4 * 0.4 / 12.0).unit("kg.m2").min(0.0).describe("Controller model: inertia of link 1"),
        MODEL_I2 = Variable::real("model.I2", Parameter, Fixed, 0.5 * 0.3 * 0.3 / 12.0).unit("kg.m2").min(0.0).describe("Controller model: inertia of link 2"),
        MODEL_G = Variable::real("model.g", Parameter, Fixed, 9.81).unit("m/s2").describe("Controller model: gravity along -y"),
        MODEL_TOOL_MASS = Variable::real("model.toolMass", Parameter, Fixed, 0.1).unit("kg").min(0.0)
            .describe("Controller model: tool mass, lumped at the wrist"),
        SAMPLE_PERIOD = Variable::real("sample.period", Parameter, Fixed, 0.0).unit("s").min(0.0)
            .describe("Sample period of a digital controller: the torques are computed at the instants k * sample.period from the inputs of the communication point and held in between, and torqueModel.valid is false (a held torque has no sensitivities); 0 = continuous. Exact when the communication step divides it"),
        LIMITS_TAU1 = Variable::real("limits.tau1", Parameter, Fixed, 0.0).unit("N.m").min(0.0).infinite_allowed()
            .describe("Torque limit |tau1| of the command (0 = no limit)"),
        LIMITS_TAU2 = Variable::real("limits.tau2", Parameter, Fixed, 0.0).unit("N.m").min(0.0).infinite_allowed()
            .describe("Torque limit |tau2| of the command (0 = no limit)"),
    }
    integer {
        FORCE_RATE_SOURCE = Variable::integer("forceRate.source", Parameter, Fixed, 0).choice::<ForceRateSource>()
            .describe("Force rate used by the normal law"),
    }
    boolean {
        SINGULAR = Variable::boolean("singular", Output, Discrete, false)
            .describe("True while |det J| < dls.threshold and damped least squares is used")
            .depends_on(&["q1", "q2"]),
        TORQUE_MODEL_VALID = Variable::boolean(torque_model::VALID, Output, Discrete, false)
            .describe("Torque model: true, tau<i>.c0 and dtau<i>.* model the torques (connect to robot.torqueModel.valid)")
            .depends_on_nothing(),
    }
}

/// The torque model the controller publishes (docs/model.md §11.2).
const TORQUE_MODEL: torque_model::Variables = fmu_interface::torque_model_variables!();

/// The controller's model of the arm (docs/model.md §10, the `model.` parameters).
const ARM: arm::Variables = arm::Variables {
    l1: MODEL_L1,
    l2: MODEL_L2,
    m1: MODEL_M1,
    m2: MODEL_M2,
    lc1: MODEL_LC1,
    lc2: MODEL_LC2,
    i1: MODEL_I1,
    i2: MODEL_I2,
    g: MODEL_G,
};

/// The controller with its checked parameters and planned reference.
#[derive(Clone, Debug)]
pub struct Controller {
    params: ControllerParams,
    reference: DoubleS,
    /// The sample clock of a digital controller (`sample.period` > 0).
    clock: Option<SampleClock>,
    /// Whether the last evaluation was singular, so the warning is given once per entry.
    was_singular: bool,
}

impl Controller {
    /// The controller parameters this configuration checked.
    pub fn params(&self) -> &ControllerParams {
        &self.params
    }

    /// The planned tangential reference.
    pub fn reference(&self) -> &DoubleS {
        &self.reference
    }

    /// Whether the controller is digital (`sample.period` > 0).
    pub fn is_sampled(&self) -> bool {
        self.clock.is_some()
    }

    /// What the law sees at `time`: the inputs, the reference and the filter memory.
    fn point(&self, v: &Values, time: f64) -> ControllerPoint {
        ControllerPoint {
            time,
            q: Vector2::new(v[Q1], v[Q2]),
            qd: Vector2::new(v[QD1], v[QD2]),
            force: Vector2::new(v[FORCE_FX], v[FORCE_FY]),
            reference: self.reference.eval(time),
            filter: ForceRateFilter {
                state: v[FILTER_STATE],
            },
        }
    }
}

impl Model for Controller {
    const INFO: ModelInfo = ModelInfo {
        model_identifier: "controller",
        model_name: "Hybrid force/position controller",
        description: "Feedback-linearized hybrid control of a 2-link arm against a wall: double-S position tracking along the wall, force regulation along its normal, damped least squares near singularities.",
        default_stop_time: fmu_interface::DEFAULT_STOP_TIME,
        default_step_size: fmu_interface::DEFAULT_STEP_SIZE,
        can_interpolate_inputs: false,
        producer: fmi_export::producer_from_manifest!(),
    };

    fn variables() -> Vec<Variable> {
        variables()
    }

    fn configure(v: &Values) -> Result<Self, ModelError> {
        let force_rate_source = v.choice::<ForceRateSource>(FORCE_RATE_SOURCE)?;
        let params = ControllerParams {
            model: ARM.read(v),
            tool_mass: v[MODEL_TOOL_MASS],
            gains: Gains {
                k_tp: v[GAIN_KTP],
                k_tv: v[GAIN_KTV],
                k_np: v[GAIN_KNP],
                k_nv: v[GAIN_KNV],
            },
            k_env: v[K_ENV],
            force_rate_source,
            force_rate_tau: v[FORCE_RATE_TAU],
            force_ref: v[REF_FN],
            wall_x: v[WALL_X],
            dls_threshold: v[DLS_THRESHOLD],
            dls_lambda: v[DLS_LAMBDA],
            torque_limits: Vector2::new(v[LIMITS_TAU1], v[LIMITS_TAU2]),
        };
        params.validate().map_err(|e| ModelError(e.to_string()))?;
        let limits = DoubleSLimits {
            vmax: v[TRAJ_VMAX],
            amax: v[TRAJ_AMAX],
            jmax: v[TRAJ_JMAX],
        };
        let reference = DoubleS::plan(v[TRAJ_Y0], v[TRAJ_Y1], 0.0, 0.0, limits, v[TRAJ_T_START])
            .map_err(|e| ModelError(format!("infeasible tangential trajectory: {e}")))?;
        let period = v[SAMPLE_PERIOD];
        Ok(Controller {
            params,
            reference,
            clock: (period > 0.0).then_some(SampleClock { period }),
            was_singular: false,
        })
    }

    fn start(&mut self, v: &mut Values, time: f64) {
        v[FILTER_STATE] = ForceRateFilter::new(v[FORCE_FX]).state;
        v[SAMPLE_NEXT] = self.clock.map_or(0.0, |c| c.first_index_from(time) as f64);
        v[SAMPLE_TAU1] = 0.0;
        v[SAMPLE_TAU2] = 0.0;
    }

    fn update_outputs(&mut self, v: &mut Values, time: f64, log: &mut Log) {
        let point = self.point(v, time);
        let out = self.params.control_at(&point);
        if out.singular && !self.was_singular {
            log.warning(format_args!(
                "t = {time}: |det J| < dls.threshold = {} at q = ({}, {}); using damped least squares (lambda = {})",
                self.params.dls_threshold, point.q.x, point.q.y, self.params.dls_lambda
            ));
        }
        self.was_singular = out.singular;
        // A digital controller outputs the torque of its last sample (this instant's, if
        // one is due now, from these inputs).
        let tau = match self.clock {
            Some(clock) if !clock.is_due(v[SAMPLE_NEXT], time) => {
                Vector2::new(v[SAMPLE_TAU1], v[SAMPLE_TAU2])
            }
            _ => out.tau,
        };
        v[TORQUE_MODEL_VALID] = self.clock.is_none();
        v[TAU1] = tau.x;
        v[TAU2] = tau.y;
        v[REF_X] = self.params.wall_x;
        v[REF_Y] = point.reference.position;
        v[REF_VY] = point.reference.velocity;
        v[REF_AY] = point.reference.acceleration;
        v[REF_FX] = self.params.force_ref;
        v[ERROR_X] = out.error_x;
        v[ERROR_Y] = out.error_y;
        v[ERROR_VX] = out.error_vx;
        v[ERROR_VY] = out.error_vy;
        v[ERROR_FX] = out.error_fx;
        v[ERROR_FY] = out.error_fy;
        v[COMMAND_AX] = out.command.x;
        v[COMMAND_AY] = out.command.y;
        v[TASK_FORCE_FX] = out.task_force.x;
        v[TASK_FORCE_FY] = out.task_force.y;
        v[SINGULAR] = out.singular;
    }

    /// The torque model (docs/model.md §11.2), in dual numbers: about seven times the cost
    /// of the law itself (BENCHMARKS.md), so it is computed only for the masters that read it.
    fn update_on_demand_outputs(&mut self, v: &mut Values, time: f64) {
        let (_, model) = self.params.torque_model(&self.point(v, time));
        TORQUE_MODEL.write_coefficients(v, &model);
    }

    fn do_step(
        &mut self,
        v: &mut Values,
        time: f64,
        step: f64,
        _log: &mut Log,
    ) -> Result<(), ModelError> {
        if let Some(clock) = self.clock {
            // The samples of [time, time + step) see the inputs held over the step, so the
            // last of them alone sets the torque held after it.
            let next = v[SAMPLE_NEXT];
            if let Some(last) = clock.last_index_before(time + step).filter(|&k| k >= next) {
                let at = clock.instant(last).max(time);
                let tau = self.params.control_at(&self.point(v, at)).tau;
                v[SAMPLE_TAU1] = tau.x;
                v[SAMPLE_TAU2] = tau.y;
                v[SAMPLE_NEXT] = last + 1.0;
            }
        }
        let mut filter = ForceRateFilter {
            state: v[FILTER_STATE],
        };
        filter.advance(v[FORCE_FX], self.params.force_rate_tau, step);
        v[FILTER_STATE] = filter.state;
        Ok(())
    }

    fn equations_html() -> &'static str {
        include_str!("equations.html")
    }
}

#[cfg(test)]
mod tests;
