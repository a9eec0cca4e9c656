//! A test-only FMU on the project's export layer that fails on purpose, for the master's
//! fault tests (tests/robustness/master_faults.rs).
//!
//! It has the environment FMU's interface (tip in, force out), so it can take the
//! environment's place in the paper's system; its force is always 0. When a step would
//! pass `fault.time` it fails as `fault.kind` says:
//!
//! | `fault.kind` | what happens | what the importer sees |
//! |---|---|---|
//! | 0 | nothing | every call succeeds |
//! | 1 | the model refuses the step | `fmi2DoStep` returns `fmi2Discard`, step failed state |
//! | 2 | the model panics inside the step | `fmi2DoStep` returns `fmi2Error`, error state |
//! | 3 | computing the outputs at or after `fault.time` panics | `fmi2GetReal` returns `fmi2Error` |
//! | 4 | the step aborts the process (a crashing binary) | the importing process dies of SIGABRT |
#![forbid(unsafe_code)]

use fmi_export::{
    Causality::*, Log, Model, ModelError, ModelInfo, Values, Variability::*, Variable,
};

fmi_export::declare_variables! {
    real {
        TIP_X = Variable::real("tip.x", Input, Continuous, 0.3649).unit("m")
            .describe("Tool tip position along the wall normal (ignored)"),
        TIP_Y = Variable::real("tip.y", Input, Continuous, 0.3418).unit("m")
            .describe("Tool tip position along the wall (ignored)"),
        TIP_VX = Variable::real("tip.vx", Input, Continuous, 0.0).unit("m/s")
            .describe("Tool tip velocity along the wall normal (ignored)"),
        TIP_VY = Variable::real("tip.vy", Input, Continuous, 0.0).unit("m/s")
            .describe("Tool tip velocity along the wall (ignored)"),
        FORCE_FX = Variable::real("force.fx", Output, Continuous, 0.0).unit("N")
            .describe("Always 0").depends_on(&["tip.x", "tip.vx"]),
        FORCE_FY = Variable::real("force.fy", Output, Continuous, 0.0).unit("N")
            .describe("Always 0").depends_on(&["tip.x", "tip.vx", "tip.vy"]),
        FAULT_TIME = Variable::real("fault.time", Parameter, Fixed, 1e9).unit("s")
            .describe("The first step that would pass this time fails (finite)"),
    }
    integer {
        FAULT_KIND = Variable::integer("fault.kind", Parameter, Fixed, 0).min(0.0).max(4.0)
            .describe("How to fail: 0 never, 1 fmi2Discard, 2 panic in fmi2DoStep, 3 panic computing the outputs, 4 abort the process in fmi2DoStep"),
        STEPS = Variable::integer("steps", Output, Discrete, 0)
            .describe("Completed steps").depends_on_nothing(),
    }
    boolean {
        ARMED = Variable::boolean("armed", Output, Discrete, false)
            .describe("True when fault.kind is not 0").depends_on_nothing(),
    }
}

/// The configured fault.
#[derive(Clone, Debug)]
pub struct Fault {
    kind: i32,
    time: f64,
}

impl Model for Fault {
    const INFO: ModelInfo = ModelInfo {
        model_identifier: "fault",
        model_name: "Fault injection (test only)",
        description: "A test double with the environment's interface that fails on purpose when a step passes fault.time.",
        default_stop_time: 1.0,
        default_step_size: 1e-5,
        can_interpolate_inputs: false,
        producer: fmi_export::producer_from_manifest!(),
    };

    fn variables() -> Vec<Variable> {
        variables()
    }

    fn configure(v: &Values) -> Result<Self, ModelError> {
        // fault.kind's range and fault.time's finiteness are declared, so the layer has
        // checked them before this is called.
        Ok(Fault {
            kind: v[FAULT_KIND],
            time: v[FAULT_TIME],
        })
    }

    fn start(&mut self, v: &mut Values, _time: f64) {
        v[STEPS] = 0;
    }

    fn update_outputs(&mut self, v: &mut Values, time: f64, _log: &mut Log) {
        if self.kind == 3 && time >= self.time {
            panic!("injected panic computing the outputs at t = {time}");
        }
        v[FORCE_FX] = 0.0;
        v[FORCE_FY] = 0.0;
        v[ARMED] = self.kind != 0;
    }

    fn do_step(
        &mut self,
        v: &mut Values,
        time: f64,
        step: f64,
        _log: &mut Log,
    ) -> Result<(), ModelError> {
        if time + step > self.time {
            match self.kind {
                1 => {
                    return Err(ModelError(format!(
                        "injected fault: the step passes fault.time = {}",
                        self.time
                    )));
                }
                2 => panic!("injected panic in the step from t = {time}"),
                // What a binary with a memory error does to its host: no status, no
                // message, the process gone.
                4 => std::process::abort(),
                _ => {}
            }
        }
        v[STEPS] = v[STEPS].saturating_add(1);
        Ok(())
    }

    fn equations_html() -> &'static str {
        include_str!("equations.html")
    }
}
