//! A tiny model for the crate's unit tests: one state `x` integrating the input `u`, and
//! a tunable `fail` parameter that makes the next step fail on purpose (discard or panic),
//! so the tests reach every life-cycle state without a real FMU or the C ABI.

use crate::{Log, Model, ModelError, ModelInfo, Values};

crate::declare_variables! {
    real {
        U = crate::Variable::real("u", crate::Causality::Input, crate::Variability::Continuous, 1.0)
            .min(-10.0).max(10.0),
        X = crate::Variable::real("x", crate::Causality::Output, crate::Variability::Continuous, 0.0)
            .depends_on_nothing(),
        Y = crate::Variable::real("y", crate::Causality::Output, crate::Variability::Continuous, 0.0)
            .depends_on(&["u"]),
        GAIN = crate::Variable::real("gain", crate::Causality::Parameter, crate::Variability::Tunable, 2.0)
            .positive().max(100.0),
    }
    integer {
        FAIL = crate::Variable::integer("fail", crate::Causality::Parameter, crate::Variability::Tunable, 0)
            .describe("What the next step does").choice::<Fail>(),
    }
    boolean {
        ENABLED = crate::Variable::boolean("enabled", crate::Causality::Parameter, crate::Variability::Tunable, true),
        POSITIVE = crate::Variable::boolean("positive", crate::Causality::Output, crate::Variability::Discrete, false)
            .depends_on_nothing(),
    }
}

crate::choice_enum! {
    /// What the next step does (`fail`).
    pub(crate) enum Fail {
        Never = 0 => "never",
        Discard = 1 => "discarded",
        Panic = 2 => "panics",
    }
}

/// The configured parameters.
#[derive(Clone, Debug)]
pub(crate) struct Tiny {
    pub(crate) gain: f64,
    pub(crate) fail: Fail,
}

impl Model for Tiny {
    const INFO: ModelInfo = ModelInfo {
        model_identifier: "tiny",
        model_name: "Tiny (unit tests)",
        description: "x' = u, y = gain (x + u)",
        default_stop_time: 1.0,
        default_step_size: 0.1,
        can_interpolate_inputs: true,
        producer: crate::producer_from_manifest!(),
    };

    fn variables() -> Vec<crate::Variable> {
        variables()
    }

    fn configure(v: &Values) -> Result<Self, ModelError> {
        Ok(Tiny {
            gain: v[GAIN],
            fail: v.choice::<Fail>(FAIL)?,
        })
    }

    fn start(&mut self, v: &mut Values, _time: f64) {
        v[X] = 0.0;
    }

    fn update_outputs(&mut self, v: &mut Values, _time: f64, _log: &mut Log) {
        v[Y] = self.gain * (v[X] + v[U]);
        v[POSITIVE] = v[X] > 0.0;
    }

    fn do_step(
        &mut self,
        v: &mut Values,
        time: f64,
        step: f64,
        _log: &mut Log,
    ) -> Result<(), ModelError> {
        match self.fail {
            Fail::Discard => Err(ModelError(format!("injected discard at t = {time}"))),
            Fail::Panic => panic!("injected panic at t = {time}"),
            Fail::Never => {
                v[X] += v[U] * step;
                Ok(())
            }
        }
    }

    fn equations_html() -> &'static str {
        "<p>x' = u, y = gain (x + u)</p>"
    }
}
