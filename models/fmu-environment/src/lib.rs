//! The environment FMU (docs/model.md §3): the contact force of a wall on the tool tip.
#![forbid(unsafe_code)]

use contact_physics::environment::{Disturbance, DisturbanceGating, EnvironmentParams, WallModel};
use fmi_export::{
    Causality::*, Log, Model, ModelError, ModelInfo, Values, Variability::*, Variable,
};
use fmu_interface::normal_law;
use nalgebra::Vector2;

fmi_export::declare_variables! {
    real {
        TIP_X = Variable::real("tip.x", Input, Continuous, 0.3649).unit("m")
            .describe("Tool tip position along the wall normal"),
        TIP_Y = Variable::real("tip.y", Input, Continuous, 0.3418).unit("m")
            .describe("Tool tip position along the wall"),
        TIP_VX = Variable::real("tip.vx", Input, Continuous, 0.0).unit("m/s")
            .describe("Tool tip velocity along the wall normal"),
        TIP_VY = Variable::real("tip.vy", Input, Continuous, 0.0).unit("m/s")
            .describe("Tool tip velocity along the wall"),
        FORCE_FX = Variable::real("force.fx", Output, Continuous, 0.0).unit("N")
            .describe("Normal contact force on the tool, F_x = -(F_n + d) (negative: the wall pushes back)")
            .depends_on(&["tip.x", "tip.vx"]),
        FORCE_FY = Variable::real("force.fy", Output, Continuous, 0.0).unit("N")
            .describe("Tangential friction force on the tool, F_t = -mu (F_n + d) tanh(v_y / v_eps)")
            .depends_on(&["tip.x", "tip.vx", "tip.vy"]),
        FORCE_NORMAL = Variable::real("force.normal", Output, Continuous, 0.0).unit("N")
            .describe("Normal force magnitude F_n + d (wall force plus the disturbance where it applies)")
            .depends_on(&["tip.x", "tip.vx"]),
        PENETRATION = Variable::real("penetration", Output, Continuous, 0.0).unit("m")
            .describe("Penetration delta = tip.x - wall.x (negative: in free space)")
            .depends_on(&["tip.x"]),
        POWER = Variable::real("power", Output, Continuous, 0.0).unit("W")
            .describe("Power F . v delivered by the environment to the tool")
            .depends_on(&["tip.x", "tip.vx", "tip.vy"]),
        LAW_X = Variable::real(normal_law::X, Output, Continuous, 0.0).unit("m")
            .describe("Interface model (docs/model.md §11.1): the surface x_s; delta = tip.x - law.x")
            .depends_on_nothing(),
        LAW_C0 = Variable::real(normal_law::C0, Output, Continuous, 0.0).unit("N")
            .describe("Interface model: Fn = max(0, c0 + k delta + d delta_dot) while delta > 0 (0 for the linear walls; Hunt-Crossley's tangent or chord)")
            .depends_on(&["tip.x", "tip.vx"]),
        LAW_K = Variable::real(normal_law::K, Output, Continuous, 0.0).unit("N/m")
            .describe("Interface model: stiffness k of the normal law (wall.k for the linear walls)")
            .depends_on(&["tip.x", "tip.vx"]),
        LAW_D = Variable::real(normal_law::D, Output, Continuous, 0.0).unit("N.s/m")
            .describe("Interface model: damping d of the normal law (wall.d for kelvin-voigt)")
            .depends_on(&["tip.x", "tip.vx"]),
        LAW_OFFSET = Variable::real(normal_law::OFFSET, Output, Continuous, 0.0).unit("N")
            .describe("Interface model: the disturbance as offset + offsetRate * t (its tangent at the communication point, absolute time)")
            .depends_on_nothing(),
        LAW_OFFSET_RATE = Variable::real(normal_law::OFFSET_RATE, Output, Continuous, 0.0).unit("N/s")
            .describe("Interface model: rate of the disturbance's tangent")
            .depends_on_nothing(),
        LAW_MU = Variable::real(normal_law::MU, Output, Continuous, 0.0)
            .describe("Interface model: friction coefficient of Ft = -mu (Fn + d) tanh(v_y / vEps) on the surface")
            .depends_on_nothing(),
        LAW_V_EPS = Variable::real(normal_law::V_EPS, Output, Continuous, 0.0).unit("m/s")
            .describe("Interface model: velocity scale of the friction law")
            .depends_on_nothing(),
        // Until the first step the horizon is the communication step the FMU declares.
        LAW_HORIZON = Variable::real("law.horizon", Local, Continuous, fmu_interface::DEFAULT_STEP_SIZE).unit("s")
            .describe("The last communication step: how far ahead the free-space Hunt-Crossley chord looks"),
        WALL_X = Variable::real("wall.x", Parameter, Fixed, 0.5).unit("m")
            .describe("Position of the wall surface (the wall occupies x > wall.x)"),
        WALL_K = Variable::real("wall.k", Parameter, Fixed, 1e6).unit("N/m").min(0.0)
            .describe("Wall stiffness K_env (N/m^n for hunt-crossley)"),
        WALL_D = Variable::real("wall.d", Parameter, Fixed, 1e2).unit("N.s/m").min(0.0)
            .describe("Wall damping D_env of the kelvin-voigt model"),
        WALL_N = Variable::real("wall.n", Parameter, Fixed, 1.5).positive()
            .describe("Hunt-Crossley exponent n"),
        WALL_LAMBDA = Variable::real("wall.lambda", Parameter, Fixed, 0.0).min(0.0)
            .describe("Hunt-Crossley damping lambda (N.s/m^(n+1))"),
        DISTURBANCE_A = Variable::real("disturbance.A", Parameter, Fixed, 10.0).unit("N")
            .describe("Disturbance amplitude A of d(t) = A sin(2 pi t / T + phi) + B"),
        DISTURBANCE_B = Variable::real("disturbance.B", Parameter, Fixed, 50.0).unit("N")
            .describe("Disturbance offset B"),
        DISTURBANCE_T = Variable::real("disturbance.T", Parameter, Fixed, 22.0).unit("s").positive()
            .describe("Disturbance period T"),
        DISTURBANCE_PHI = Variable::real("disturbance.phi", Parameter, Fixed, 0.0).unit("rad").display_unit("deg")
            .describe("Disturbance phase phi"),
        FRICTION_MU = Variable::real("friction.mu", Parameter, Fixed, 0.0).min(0.0)
            .describe("Tangential friction coefficient mu (0: frictionless wall)"),
        FRICTION_V_EPS = Variable::real("friction.vEps", Parameter, Fixed, 1e-3).unit("m/s").positive()
            .describe("Velocity scale v_eps of the tanh friction law"),
    }
    integer {
        WALL_MODEL = Variable::integer("wall.model", Parameter, Fixed, 2).choice::<WallModel>()
            .describe("Normal contact law"),
        DISTURBANCE_GATING = Variable::integer("disturbance.gating", Parameter, Fixed, 0).choice::<DisturbanceGating>()
            .describe("Where the disturbance acts"),
    }
    boolean {
        IN_CONTACT = Variable::boolean("inContact", Output, Discrete, false)
            .describe("True while the tip penetrates the wall (penetration > 0)")
            .depends_on(&["tip.x"]),
        LAW_VALID = Variable::boolean(normal_law::VALID, Output, Discrete, false)
            .describe("Interface model: true, the law.* signals model the normal law (connect to robot.law.valid)")
            .depends_on_nothing(),
        LAW_OFFSET_GATED = Variable::boolean(normal_law::OFFSET_GATED, Output, Discrete, false)
            .describe("Interface model: the disturbance acts only while delta > 0")
            .depends_on_nothing(),
        DISTURBANCE_ENABLED = Variable::boolean("disturbance.enabled", Parameter, Fixed, false)
            .describe("Switches the normal disturbance d(t) of the variable-environment scenarios on"),
    }
}

/// The normal law the environment publishes (docs/model.md §11.1).
const LAW: normal_law::Variables = fmu_interface::normal_law_variables!();

/// The environment model: its parameters, checked once (by the layer, against the
/// declaration); it has no state of its own.
#[derive(Clone, Debug)]
pub struct Environment {
    params: EnvironmentParams,
}

impl Environment {
    /// The wall parameters this configuration checked.
    pub fn params(&self) -> &EnvironmentParams {
        &self.params
    }
}

impl Model for Environment {
    const INFO: ModelInfo = ModelInfo {
        model_identifier: "environment",
        model_name: "Contact environment",
        description: "A wall at x = wall.x pushing back on a tool tip that penetrates it (elastic, Kelvin-Voigt or Hunt-Crossley), with an optional sinusoidal normal disturbance and tangential friction.",
        default_stop_time: fmu_interface::DEFAULT_STOP_TIME,
        default_step_size: fmu_interface::DEFAULT_STEP_SIZE,
        can_interpolate_inputs: false,
        producer: fmi_export::producer_from_manifest!(),
    };

    fn variables() -> Vec<Variable> {
        variables()
    }

    fn configure(v: &Values) -> Result<Self, ModelError> {
        let params = EnvironmentParams {
            model: v.choice::<WallModel>(WALL_MODEL)?,
            wall_x: v[WALL_X],
            k: v[WALL_K],
            d: v[WALL_D],
            n: v[WALL_N],
            lambda: v[WALL_LAMBDA],
            disturbance: Disturbance {
                enabled: v[DISTURBANCE_ENABLED],
                amplitude: v[DISTURBANCE_A],
                offset: v[DISTURBANCE_B],
                period: v[DISTURBANCE_T],
                phase: v[DISTURBANCE_PHI],
                gating: v.choice::<DisturbanceGating>(DISTURBANCE_GATING)?,
            },
            mu: v[FRICTION_MU],
            v_eps: v[FRICTION_V_EPS],
        };
        // Every rule of these parameters is a declared bound, checked by the layer before
        // this runs; none ties two of them together.
        Ok(Environment { params })
    }

    fn start(&mut self, v: &mut Values, _time: f64) {
        v[LAW_HORIZON] = fmu_interface::DEFAULT_STEP_SIZE;
    }

    fn update_outputs(&mut self, v: &mut Values, time: f64, _log: &mut Log) {
        let tip = Vector2::new(v[TIP_X], v[TIP_Y]);
        let velocity = Vector2::new(v[TIP_VX], v[TIP_VY]);
        let contact = self.params.contact(time, tip, velocity);
        let law = self.params.law(time, tip, velocity, v[LAW_HORIZON]);
        LAW.write(v, &law);
        v[FORCE_FX] = contact.force.x;
        v[FORCE_FY] = contact.force.y;
        v[FORCE_NORMAL] = contact.normal;
        v[PENETRATION] = contact.penetration;
        v[POWER] = contact.power;
        v[IN_CONTACT] = contact.in_contact;
    }

    fn do_step(
        &mut self,
        v: &mut Values,
        _time: f64,
        step: f64,
        _log: &mut Log,
    ) -> Result<(), ModelError> {
        // The wall has no state of its own: its outputs at the new time follow from the
        // inputs. It remembers the step, over which its next Hunt-Crossley chord looks.
        v[LAW_HORIZON] = step;
        Ok(())
    }

    fn equations_html() -> &'static str {
        include_str!("equations.html")
    }
}

#[cfg(test)]
mod tests;
