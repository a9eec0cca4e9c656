//! An FMI 2.0 Co-Simulation export layer: what every FMU written in Rust over it shares.
//!
//! A model crate implements [`Model`] (its variables and its step) and calls
//! [`export_fmu!`]; this crate supplies the 44 C functions of FMI 2.0, the state machine,
//! argument and permission checks, logging, FMU state and its serialization, and the
//! generated modelDescription.xml and documentation.
#![deny(unsafe_op_in_unsafe_fn)]

pub mod documentation;
pub mod ffi;
mod guard;
mod instance;
mod linked;
mod logging;
pub mod model_description;
mod real_text;
mod state;
#[cfg(test)]
mod test_model;
pub mod units;
mod variables;

pub use fmi_values::{Choice, choice_enum};
pub use instance::Phase;
#[doc(hidden)]
pub use instance::Slot;
pub use linked::LinkedModel;
pub use logging::Log;
pub use variables::{
    Boolean, Causality, Initial, Integer, Real, Start, Values, VarType, Variability, Variable,
    check_parameters,
};

/// The log categories every FMU declares, with their meaning.
pub const LOG_CATEGORIES: &[(&str, &str)] = &[
    (
        "logStatusWarning",
        "Messages of calls that return fmi2Warning",
    ),
    (
        "logStatusDiscard",
        "Messages of calls that return fmi2Discard",
    ),
    ("logStatusError", "Messages of calls that return fmi2Error"),
    ("logStatusFatal", "Messages of calls that return fmi2Fatal"),
    (
        "logAll",
        "Every message, including information on each call",
    ),
];

/// What a model tells the export layer about itself.
#[derive(Clone, Copy, Debug)]
pub struct ModelInfo {
    /// The FMI `modelIdentifier`: the shared library's and the `.fmu` file's name.
    pub model_identifier: &'static str,
    pub model_name: &'static str,
    pub description: &'static str,
    pub default_stop_time: f64,
    pub default_step_size: f64,
    /// `canInterpolateInputs`: whether the model uses the input derivatives an importer
    /// sets with `fmi2SetRealInputDerivatives` (read in its step with [`Values::rate`]).
    pub can_interpolate_inputs: bool,
    /// Who made the model: the modelDescription's `author`, `version` and `license`.
    pub producer: Producer,
}

/// The modelDescription's producer fields; [`producer_from_manifest!`] takes them from the
/// model crate's own Cargo manifest, so the layer names no author of its own.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Producer {
    pub author: &'static str,
    pub version: &'static str,
    pub license: &'static str,
}

/// The [`Producer`] of the crate this is written in: its manifest's `authors`, `version` and
/// `license` (`env!` expands in the calling crate, so these are the model's, not this layer's).
#[macro_export]
macro_rules! producer_from_manifest {
    () => {
        $crate::Producer {
            author: env!("CARGO_PKG_AUTHORS"),
            version: env!("CARGO_PKG_VERSION"),
            license: env!("CARGO_PKG_LICENSE"),
        }
    };
}

/// A failure of the model, reported to the importer with the message as given.
#[derive(Clone, Debug, PartialEq)]
pub struct ModelError(pub String);

impl std::fmt::Display for ModelError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for ModelError {}

/// The model `values` configure, as the layer builds it: every parameter checked against
/// its declaration first ([`check_parameters`]), then [`Model::configure`]. An in-process
/// run that configures a model outside an FMU calls this, so it refuses what the FMU
/// refuses, with the same message.
pub fn configure<M: Model>(values: &Values) -> Result<M, ModelError> {
    configure_declared(&M::variables(), values)
}

/// [`configure`] with the declaration at hand (the layer holds it).
pub(crate) fn configure_declared<M: Model>(
    variables: &[Variable],
    values: &Values,
) -> Result<M, ModelError> {
    check_parameters(variables, values)?;
    M::configure(values)
}

/// A model that the layer turns into an FMI 2.0 Co-Simulation FMU.
///
/// Every dynamic quantity of the model (states, filter memories, anything a step changes)
/// must live in [`Values`]: the layer's FMU state, its serialization and `fmi2Reset` only
/// save and restore the values, and rebuild the model itself with [`Model::configure`].
pub trait Model: Sized + Clone + Send + 'static {
    const INFO: ModelInfo;

    /// The one declaration of the variables (from [`declare_variables!`]).
    fn variables() -> Vec<Variable>;

    /// Builds what is derived from the parameters (a planned trajectory, parameter
    /// structs), checking only the rules a declaration cannot state (one parameter
    /// against another). Called when initialization ends and whenever a tunable parameter
    /// changes, always after the layer has checked every parameter against its declared
    /// bounds, choices and finiteness ([`configure`]); an error names the parameter, its
    /// value and the rule.
    fn configure(values: &Values) -> Result<Self, ModelError>;

    /// Sets the initial states from the parameters, at the start time.
    fn start(&mut self, values: &mut Values, time: f64);

    /// Computes every output from the states and the current inputs at `time`.
    fn update_outputs(&mut self, values: &mut Values, time: f64, log: &mut Log);

    /// Computes the outputs declared [`Variable::on_demand`], after `update_outputs` at the
    /// same states, inputs and time; the layer calls it only when a get reads one of them.
    fn update_on_demand_outputs(&mut self, _values: &mut Values, _time: f64) {}

    /// Advances the states from `time` to `time + step`, inputs held. On error it must
    /// leave `values` as they were (compute the new state aside, write it once it is
    /// known to be good): the step is discarded and the FMU keeps its state.
    fn do_step(
        &mut self,
        values: &mut Values,
        time: f64,
        step: f64,
        log: &mut Log,
    ) -> Result<(), ModelError>;

    /// The model's own state beyond its variables (a sensor's delay line), as numbers: what
    /// `fmi2SerializeFMUstate` writes besides the values. None by default.
    fn internal_state(&self) -> Vec<f64> {
        Vec::new()
    }

    /// Restores what [`internal_state`](Model::internal_state) gave at `time`, on a model
    /// configured from the same values; an error refuses the state and changes nothing.
    fn restore_internal_state(&mut self, numbers: &[f64], _time: f64) -> Result<(), String> {
        if numbers.is_empty() {
            Ok(())
        } else {
            Err(format!(
                "{} numbers of internal state, and this model keeps none",
                numbers.len()
            ))
        }
    }

    /// The largest communication step the model accepts (a step that would take hours to
    /// compute is refused instead of hanging the importer).
    fn max_step_size(&self) -> f64 {
        1e6
    }

    /// An HTML fragment with the model's equations, for `documentation/index.html`.
    fn equations_html() -> &'static str;
}

/// Exports a [`Model`] as the 44 `fmi2*` C functions of an FMI 2.0 shared library.
///
/// Invoke once, in the model crate's `lib.rs` (a `cdylib`).
#[macro_export]
macro_rules! export_fmu {
    ($model:ty) => {
        $crate::__export_functions!($model);
    };
}
