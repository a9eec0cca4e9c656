//! One FMU instance: the FMI 2.0 Co-Simulation state machine, the value store and the
//! checks every call goes through. Safe Rust; the C boundary is in `ffi`.

use crate::logging::{Log, Logger, Status};
use crate::variables::{Causality, VarType, Variability, Variable};
use crate::{Model, Values};
use std::fmt;

/// The states of the FMI 2.0 Co-Simulation state machine (FMI 2.0.4 §4.2.4). The
/// `stepInProgress`/`stepCanceled` states never occur: every `fmi2DoStep` completes before
/// it returns.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
    Fatal,
}

impl fmt::Display for Phase {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Phase::Instantiated => "instantiated",
            Phase::InitializationMode => "initialization mode",
            Phase::StepComplete => "step complete",
            Phase::StepFailed => "step failed",
            Phase::Terminated => "terminated",
            Phase::Error => "error",
            Phase::Fatal => "fatal",
        })
    }
}

impl Phase {
    pub(crate) fn to_byte(self) -> u8 {
        self as u8
    }

    pub(crate) fn from_byte(byte: u8) -> Option<Phase> {
        [
            Phase::Instantiated,
            Phase::InitializationMode,
            Phase::StepComplete,
            Phase::StepFailed,
            Phase::Terminated,
            Phase::Error,
            Phase::Fatal,
        ]
        .get(byte as usize)
        .copied()
    }
}

/// Phases in which values may be read (FMI 2.0.4 allows reading for diagnosis after an
/// error, too).
const READABLE: &[Phase] = &[
    Phase::InitializationMode,
    Phase::StepComplete,
    Phase::StepFailed,
    Phase::Terminated,
    Phase::Error,
];
const WRITABLE: &[Phase] = &[
    Phase::Instantiated,
    Phase::InitializationMode,
    Phase::StepComplete,
];
const STATUS_QUERY: &[Phase] = &[Phase::StepComplete, Phase::StepFailed, Phase::Terminated];
/// Every phase but fatal: where FMU-state functions, reset and debug logging are legal.
pub(crate) const NOT_FATAL: &[Phase] = &[
    Phase::Instantiated,
    Phase::InitializationMode,
    Phase::StepComplete,
    Phase::StepFailed,
    Phase::Terminated,
    Phase::Error,
];

/// Everything an FMU state saves: the whole dynamic content of an instance.
#[derive(Clone)]
pub(crate) struct Core<M> {
    pub(crate) phase: Phase,
    pub(crate) time: f64,
    pub(crate) start_time: f64,
    pub(crate) stop_time: Option<f64>,
    pub(crate) last_successful_time: f64,
    pub(crate) values: Values,
    pub(crate) model: Option<M>,
    pub(crate) outputs_stale: bool,
    /// Set whenever the outputs are recomputed, cleared when the on-demand ones follow.
    pub(crate) on_demand_stale: bool,
    /// Set when a Real input may have changed since the inputs were last found finite.
    pub(crate) inputs_unchecked: bool,
}

/// A value type the FMI get/set functions move (Real, Integer, Boolean).
pub trait Slot: Copy {
    const TYPE: VarType;
    /// The C type the importer passes (`fmi2Real`, `fmi2Integer`, `fmi2Boolean`).
    type C: Copy;
    fn to_c(self) -> Self::C;
    fn from_c(c: Self::C) -> Self;
    fn store(values: &Values) -> &[Self];
    fn store_mut(values: &mut Values) -> &mut [Self];
    /// Whether a value the importer passes is finite (always, but for a Real).
    fn is_finite_c(_c: Self::C) -> bool {
        true
    }
    /// The value as a Real, for the bounds of a Real input (None for the other types).
    fn real_c(_c: Self::C) -> Option<f64> {
        None
    }
}

impl Slot for f64 {
    const TYPE: VarType = VarType::Real;
    type C = f64;
    fn to_c(self) -> f64 {
        self
    }
    fn from_c(c: f64) -> f64 {
        c
    }
    fn is_finite_c(c: f64) -> bool {
        c.is_finite()
    }
    fn real_c(c: f64) -> Option<f64> {
        Some(c)
    }
    fn store(values: &Values) -> &[f64] {
        &values.reals
    }
    fn store_mut(values: &mut Values) -> &mut [f64] {
        &mut values.reals
    }
}

impl Slot for i32 {
    const TYPE: VarType = VarType::Integer;
    type C = i32;
    fn to_c(self) -> i32 {
        self
    }
    fn from_c(c: i32) -> i32 {
        c
    }
    fn store(values: &Values) -> &[i32] {
        &values.integers
    }
    fn store_mut(values: &mut Values) -> &mut [i32] {
        &mut values.integers
    }
}

impl Slot for bool {
    const TYPE: VarType = VarType::Boolean;
    type C = std::ffi::c_int;
    fn to_c(self) -> std::ffi::c_int {
        std::ffi::c_int::from(self)
    }
    /// FMI 2.0 booleans are C ints: any non-zero value is true.
    fn from_c(c: std::ffi::c_int) -> bool {
        c != 0
    }
    fn store(values: &Values) -> &[bool] {
        &values.booleans
    }
    fn store_mut(values: &mut Values) -> &mut [bool] {
        &mut values.booleans
    }
}

/// How the layer may touch one value reference, as bits of one byte (`Instance::flags`),
/// so that the loop over the references of a get or set is a load and an `or` per value
/// instead of a walk through the declaration.
mod flag {
    /// Some variable has this value reference.
    pub const KNOWN: u8 = 1;
    /// An output or local: reading it needs the outputs up to date.
    pub const COMPUTED: u8 = 2;
    /// A Real input: setting it may bring in a non-finite value.
    pub const REAL_INPUT: u8 = 4;
    /// A parameter (setting one after initialization reconfigures the model).
    pub const PARAMETER: u8 = 8;
    /// Settable before initialization ends / also after it.
    pub const SETTABLE_EARLY: u8 = 16;
    pub const SETTABLE_LATE: u8 = 32;
    /// A Real input with a declared min or max, checked when it is set.
    pub const BOUNDED_INPUT: u8 = 64;
    /// An output computed only when read (`Variable::on_demand`).
    pub const ON_DEMAND: u8 = 128;
}

fn flags_of(v: &Variable) -> u8 {
    let bit = |on: bool, b: u8| if on { b } else { 0 };
    let (early, late) = match (v.causality, v.variability) {
        (Causality::Input, _) => (true, true),
        (Causality::Parameter, Variability::Tunable) => (true, true),
        (Causality::Parameter, Variability::Fixed) => (true, false),
        _ => (false, false),
    };
    flag::KNOWN
        | bit(
            matches!(v.causality, Causality::Output | Causality::Local),
            flag::COMPUTED,
        )
        | bit(
            v.causality == Causality::Input && v.var_type == VarType::Real,
            flag::REAL_INPUT,
        )
        | bit(v.causality == Causality::Parameter, flag::PARAMETER)
        | bit(early, flag::SETTABLE_EARLY)
        | bit(late, flag::SETTABLE_LATE)
        | bit(
            v.causality == Causality::Input
                && v.var_type == VarType::Real
                && (v.min.is_some() || v.max.is_some()),
            flag::BOUNDED_INPUT,
        )
        | bit(v.on_demand, flag::ON_DEMAND)
}

pub(crate) struct Instance<M: Model> {
    pub(crate) logger: Logger,
    /// The model's GUID, shared by every instance (see `ffi::cached_guid`).
    pub(crate) guid: &'static str,
    variables: Vec<Variable>,
    /// Position in `variables` of each value reference, per type.
    by_reference: [Vec<usize>; 3],
    /// What each value reference may do (see `flag`), per type; 0 for an unknown one.
    flags: [Vec<u8>; 3],
    /// The smallest range of Real slots holding every output and local `update_outputs`
    /// computes (on-demand ones may lie inside it).
    results_span: std::ops::Range<usize>,
    real_inputs: Vec<usize>,
    /// Value references of the Real outputs and locals that `update_outputs` computes, and
    /// of those `update_on_demand_outputs` computes.
    real_results: Vec<usize>,
    on_demand_results: Vec<usize>,
    starts: Values,
    /// Scratch copy of the values, so a failed step restores them without allocating.
    backup: Values,
    pub(crate) core: Core<M>,
}

fn type_slot(ty: VarType) -> usize {
    match ty {
        VarType::Real => 0,
        VarType::Integer => 1,
        VarType::Boolean => 2,
    }
}

impl<M: Model> Instance<M> {
    pub(crate) fn new(logger: Logger, guid: &'static str, variables: Vec<Variable>) -> Self {
        let mut by_reference: [Vec<usize>; 3] = Default::default();
        for (index, v) in variables.iter().enumerate() {
            let table = &mut by_reference[type_slot(v.var_type)];
            let slot = v.value_reference as usize;
            if table.len() <= slot {
                table.resize(slot + 1, usize::MAX);
            }
            table[slot] = index;
        }
        let flags = [0, 1, 2].map(|t| {
            by_reference[t]
                .iter()
                .map(|&index| variables.get(index).map_or(0, flags_of))
                .collect::<Vec<u8>>()
        });
        let real_inputs = variables
            .iter()
            .filter(|v| v.var_type == VarType::Real && v.causality == Causality::Input)
            .map(|v| v.value_reference as usize)
            .collect();
        let computed_slots = |on_demand: bool| -> Vec<usize> {
            variables
                .iter()
                .filter(|v| {
                    v.var_type == VarType::Real
                        && matches!(v.causality, Causality::Output | Causality::Local)
                        && v.on_demand == on_demand
                })
                .map(|v| v.value_reference as usize)
                .collect()
        };
        let (real_results, on_demand_results) = (computed_slots(false), computed_slots(true));
        let results_span = match (real_results.iter().min(), real_results.iter().max()) {
            (Some(&lo), Some(&hi)) => lo..hi + 1,
            _ => 0..0,
        };
        let starts = Values::from_starts(&variables);
        Instance {
            flags,
            results_span,
            logger,
            guid,
            by_reference,
            real_inputs,
            real_results,
            on_demand_results,
            backup: starts.clone(),
            core: Core {
                phase: Phase::Instantiated,
                time: 0.0,
                start_time: 0.0,
                stop_time: None,
                last_successful_time: 0.0,
                values: starts.clone(),
                model: None,
                outputs_stale: true,
                on_demand_stale: true,
                inputs_unchecked: true,
            },
            starts,
            variables,
        }
    }

    /// Logs an error for `function` and returns `fmi2Error`.
    pub(crate) fn error(&self, function: &str, message: fmt::Arguments<'_>) -> Status {
        self.logger
            .log(Status::Error, format_args!("{function}: {message}"));
        Status::Error
    }

    pub(crate) fn info(&self, message: fmt::Arguments<'_>) {
        self.logger.log(Status::Ok, message);
    }

    pub(crate) fn info_enabled(&self) -> bool {
        self.logger.is_enabled(Status::Ok)
    }

    /// Refuses a call that the state machine does not allow in the current phase.
    #[inline(always)]
    pub(crate) fn require(&self, function: &str, allowed: &[Phase]) -> Result<(), Status> {
        if allowed.contains(&self.core.phase) {
            Ok(())
        } else {
            Err(self.refuse_in_phase(function, allowed))
        }
    }

    #[cold]
    #[inline(never)]
    fn refuse_in_phase(&self, function: &str, allowed: &[Phase]) -> Status {
        let list: Vec<String> = allowed.iter().map(|p| p.to_string()).collect();
        self.error(
            function,
            format_args!(
                "not allowed in state '{}' (allowed in: {})",
                self.core.phase,
                list.join(", ")
            ),
        )
    }

    #[cold]
    #[inline(never)]
    fn first_unknown_reference(&self, function: &str, refs: &[u32], ty: VarType) -> Status {
        let table = &self.flags[type_slot(ty)];
        let vr = refs
            .iter()
            .copied()
            .find(|&vr| table.get(vr as usize).copied().unwrap_or(0) & flag::KNOWN == 0)
            .expect("called with an unknown reference");
        self.unknown_reference(function, vr, ty)
    }

    #[cold]
    #[inline(never)]
    fn unknown_reference(&self, function: &str, vr: u32, ty: VarType) -> Status {
        self.error(
            function,
            format_args!(
                "unknown value reference {vr} (no {} variable has it)",
                ty.as_str()
            ),
        )
    }

    /// The first Real input that is NaN or infinite, as (name, value).
    ///
    /// Scans only when a non-finite value may have been written to an input since the
    /// last scan found them all finite.
    #[inline(always)]
    fn non_finite_input(&mut self) -> Option<(&'static str, f64)> {
        if !self.core.inputs_unchecked {
            return None;
        }
        self.scan_inputs()
    }

    #[cold]
    #[inline(never)]
    fn scan_inputs(&mut self) -> Option<(&'static str, f64)> {
        let found = self.real_inputs.iter().find_map(|&slot| {
            let x = self.core.values.reals[slot];
            (!x.is_finite()).then(|| {
                let index = self.by_reference[0][slot];
                (self.variables[index].name, x)
            })
        });
        self.core.inputs_unchecked = found.is_some();
        found
    }

    /// The first Real output or local that is NaN, by name.
    #[inline(always)]
    fn nan_result(&self) -> Option<&'static str> {
        // One pass over the slots that hold the outputs (no branch, no lookup) finds none
        // in the normal case; only then the outputs are searched one by one.
        let any_nan = self.core.values.reals[self.results_span.clone()]
            .iter()
            .fold(false, |nan, x| nan | x.is_nan());
        if any_nan {
            self.first_nan_result()
        } else {
            None
        }
    }

    #[cold]
    #[inline(never)]
    fn first_nan_result(&self) -> Option<&'static str> {
        self.first_nan_in(&self.real_results)
    }

    /// The first of `slots` that is NaN, by name.
    fn first_nan_in(&self, slots: &[usize]) -> Option<&'static str> {
        slots.iter().find_map(|&slot| {
            self.core.values.reals[slot]
                .is_nan()
                .then(|| self.variables[self.by_reference[0][slot]].name)
        })
    }

    /// Brings calculated outputs up to date with the inputs and parameters.
    fn refresh_outputs(&mut self, function: &str) -> Result<Status, Status> {
        if !self.core.outputs_stale {
            return Ok(Status::Ok);
        }
        match self.core.phase {
            // After fmi2Terminate (and a discarded step) the outputs are still those of
            // the current states and inputs: compute them if the master did not read
            // them before.
            Phase::InitializationMode
            | Phase::StepComplete
            | Phase::StepFailed
            | Phase::Terminated => {}
            // After an internal error the model may be inconsistent: the last computed
            // outputs are what is read.
            _ => return Ok(Status::Ok),
        }
        // Every refusal leaves the instance as it was: the inputs are checked before the
        // initial states are set, and the values are restored when the outputs fail.
        if let Some((name, value)) = self.non_finite_input() {
            return Err(self.error(
                function,
                format_args!(
                    "input `{name}` = {value}: inputs must be finite to compute the outputs"
                ),
            ));
        }
        if self.core.phase == Phase::InitializationMode {
            let model = crate::configure_declared::<M>(&self.variables, &self.core.values)
                .map_err(|e| self.error(function, format_args!("{e}")))?;
            self.core.model = Some(model);
        }
        let time = self.core.time;
        let initializing = self.core.phase == Phase::InitializationMode;
        // Only initialization writes states here (the initial ones); later a refresh
        // writes outputs alone, which stay stale, and so are never read, if they fail.
        if initializing {
            self.save_values();
        }
        let Core { values, model, .. } = &mut self.core;
        let model = model
            .as_mut()
            .expect("configured in initialization mode or later");
        if initializing {
            model.start(values, time);
        }
        let mut log = Log::new(&self.logger);
        model.update_outputs(values, time, &mut log);
        let warned = log.warned();
        // Finite inputs with parameters far outside their physical range (a link of
        // 1e300 m, a velocity of 1e300 rad/s) can overflow to inf - inf inside the model:
        // a NaN is never handed out; the outputs stay stale, so every read says why.
        if let Some(name) = self.nan_result() {
            if initializing {
                self.restore_values();
            }
            return Err(self.error(
                function,
                format_args!(
                    "output `{name}` is NaN at t = {time} for finite inputs: an input or parameter is outside the range the model can compute (the outputs stay unavailable until it changes)"
                ),
            ));
        }
        self.core.outputs_stale = false;
        self.core.on_demand_stale = true;
        Ok(if warned { Status::Warning } else { Status::Ok })
    }

    /// Brings the on-demand outputs up to date with the others (refreshed first).
    fn refresh_on_demand_outputs(&mut self, function: &str) -> Result<(), Status> {
        // Outputs left stale (an instance in error) or current on-demand ones: nothing to do.
        if self.core.outputs_stale || !self.core.on_demand_stale {
            return Ok(());
        }
        let time = self.core.time;
        let Core { values, model, .. } = &mut self.core;
        let Some(model) = model.as_mut() else {
            return Ok(());
        };
        model.update_on_demand_outputs(values, time);
        if let Some(name) = self.first_nan_in(&self.on_demand_results) {
            return Err(self.error(
                function,
                format_args!(
                    "output `{name}` is NaN at t = {time} for finite inputs: an input or parameter is outside the range the model can compute (the outputs stay unavailable until it changes)"
                ),
            ));
        }
        self.core.on_demand_stale = false;
        Ok(())
    }

    /// Copies the values into the scratch backup (no allocation).
    fn save_values(&mut self) {
        self.backup.reals.copy_from_slice(&self.core.values.reals);
        self.backup
            .integers
            .copy_from_slice(&self.core.values.integers);
        self.backup
            .booleans
            .copy_from_slice(&self.core.values.booleans);
    }

    /// Puts the values saved by `save_values` back.
    fn restore_values(&mut self) {
        self.core.values.reals.copy_from_slice(&self.backup.reals);
        self.core
            .values
            .integers
            .copy_from_slice(&self.backup.integers);
        self.core
            .values
            .booleans
            .copy_from_slice(&self.backup.booleans);
    }

    pub(crate) fn get<T: Slot>(
        &mut self,
        function: &str,
        refs: &[u32],
        out: &mut [T::C],
    ) -> Status {
        if let Err(status) = self.require(function, READABLE) {
            return status;
        }
        let table = &self.flags[type_slot(T::TYPE)];
        // Branch-free over the references: every one known, and whether any is computed.
        let (mut all, mut any) = (flag::KNOWN, 0);
        for &vr in refs {
            let f = table.get(vr as usize).copied().unwrap_or(0);
            all &= f;
            any |= f;
        }
        if all & flag::KNOWN == 0 {
            return self.first_unknown_reference(function, refs, T::TYPE);
        }
        let status = if any & flag::COMPUTED != 0 {
            match self.refresh_outputs(function) {
                Ok(status) => status,
                Err(status) => return status,
            }
        } else {
            Status::Ok
        };
        if any & flag::ON_DEMAND != 0
            && let Err(status) = self.refresh_on_demand_outputs(function)
        {
            return status;
        }
        let store = T::store(&self.core.values);
        for (slot, &vr) in out.iter_mut().zip(refs) {
            *slot = store[vr as usize].to_c();
        }
        status
    }

    #[cold]
    #[inline(never)]
    fn first_refused_set(&self, function: &str, refs: &[u32], ty: VarType, settable: u8) -> Status {
        let t = type_slot(ty);
        for &vr in refs {
            let f = self.flags[t].get(vr as usize).copied().unwrap_or(0);
            if f & flag::KNOWN == 0 {
                return self.unknown_reference(function, vr, ty);
            }
            if f & settable == 0 {
                return self.refuse_set(function, self.by_reference[t][vr as usize]);
            }
        }
        unreachable!("called with a reference that cannot be set")
    }

    #[cold]
    #[inline(never)]
    fn refuse_set(&self, function: &str, index: usize) -> Status {
        let v = &self.variables[index];
        let reason = self.set_refusal(v).unwrap_or_else(|| {
            format!("`{}` cannot be set in state '{}'", v.name, self.core.phase)
        });
        self.error(function, format_args!("{reason}"))
    }

    /// Why `v` may not be set in the current phase, if it may not.
    fn set_refusal(&self, v: &Variable) -> Option<String> {
        let phase = self.core.phase;
        match v.causality {
            Causality::Input => None,
            Causality::Parameter => match v.variability {
                Variability::Fixed | Variability::Constant
                    if phase == Phase::StepComplete || v.variability == Variability::Constant =>
                {
                    Some(format!(
                        "`{}` is a {} parameter: it can be set only before initialization ends (state '{phase}')",
                        v.name,
                        v.variability.as_str()
                    ))
                }
                _ => None,
            },
            other => Some(format!(
                "`{}` has causality {}: it can never be set",
                v.name,
                other.as_str()
            )),
        }
    }

    pub(crate) fn set<T: Slot>(&mut self, function: &str, refs: &[u32], values: &[T::C]) -> Status {
        if let Err(status) = self.require(function, WRITABLE) {
            return status;
        }
        let late = self.core.phase == Phase::StepComplete;
        let settable = if late {
            flag::SETTABLE_LATE
        } else {
            flag::SETTABLE_EARLY
        };
        let table = &self.flags[type_slot(T::TYPE)];
        // Branch-free over the references; the first offending one is looked up again
        // only when there is one.
        let (mut all, mut any) = (flag::KNOWN | settable, 0);
        for &vr in refs {
            let f = table.get(vr as usize).copied().unwrap_or(0);
            all &= f;
            any |= f;
        }
        if all != flag::KNOWN | settable {
            return self.first_refused_set(function, refs, T::TYPE, settable);
        }
        if any & flag::BOUNDED_INPUT != 0
            && let Some(status) = self.out_of_bounds::<T>(function, refs, values)
        {
            return status;
        }
        let tunable_changed = any & flag::PARAMETER != 0;
        let input_changed = any & flag::REAL_INPUT != 0;
        // Only a non-finite value can make the inputs unfit to compute with (a finite
        // value over a non-finite one is found by the scan, which clears the flag).
        if input_changed && values.iter().any(|&x| !T::is_finite_c(x)) {
            self.core.inputs_unchecked = true;
        }
        let reconfigure = tunable_changed && late;
        if reconfigure {
            let store = T::store(&self.core.values);
            let backup = T::store_mut(&mut self.backup);
            for &vr in refs {
                backup[vr as usize] = store[vr as usize];
            }
        }
        let store = T::store_mut(&mut self.core.values);
        for (&vr, &value) in refs.iter().zip(values) {
            store[vr as usize] = T::from_c(value);
        }
        if reconfigure {
            // The reconfigured model carries on from the old one's internal state.
            let carried = crate::configure_declared::<M>(&self.variables, &self.core.values)
                .and_then(|mut model| {
                    if let Some(old) = &self.core.model {
                        model
                            .restore_internal_state(&old.internal_state(), self.core.time)
                            .map_err(crate::ModelError)?;
                    }
                    Ok(model)
                });
            match carried {
                Ok(model) => self.core.model = Some(model),
                Err(e) => {
                    let backup = T::store(&self.backup);
                    let store = T::store_mut(&mut self.core.values);
                    for &vr in refs {
                        store[vr as usize] = backup[vr as usize];
                    }
                    return self.error(function, format_args!("{e} (the previous value is kept)"));
                }
            }
        }
        self.core.outputs_stale = true;
        Status::Ok
    }

    /// The refusal of a set that gives a bounded Real input a value outside its declared
    /// [min, max], if it does; nothing of the call is set then.
    #[cold]
    #[inline(never)]
    fn out_of_bounds<T: Slot>(
        &self,
        function: &str,
        refs: &[u32],
        values: &[T::C],
    ) -> Option<Status> {
        let table = &self.flags[type_slot(T::TYPE)];
        refs.iter().zip(values).find_map(|(&vr, &value)| {
            let x = T::real_c(value)?;
            // A NaN or an infinity is refused as non-finite where it is used (the
            // step or the outputs), whatever the bounds.
            if table[vr as usize] & flag::BOUNDED_INPUT == 0 || !x.is_finite() {
                return None;
            }
            let v = &self.variables[self.by_reference[0][vr as usize]];
            let rule = v.real_rule(x)?;
            Some(self.error(
                function,
                format_args!("{}; nothing of this call was set", v.refusal(x, &rule)),
            ))
        })
    }

    /// `fmi2SetRealInputDerivatives`: the first derivatives of Real inputs for the next
    /// step. Every reference, order and value is checked before any is kept; an order
    /// above 1 is accepted and ignored with a warning (the models interpolate to first
    /// order).
    pub(crate) fn set_input_derivatives(
        &mut self,
        function: &str,
        refs: &[u32],
        orders: &[i32],
        values: &[f64],
    ) -> Status {
        if let Err(status) = self.require(function, WRITABLE) {
            return status;
        }
        debug_assert!(M::INFO.can_interpolate_inputs, "refused at the C boundary");
        let table = &self.flags[0];
        let mut ignored = None;
        for ((&vr, &order), &value) in refs.iter().zip(orders).zip(values) {
            let f = table.get(vr as usize).copied().unwrap_or(0);
            if f & flag::KNOWN == 0 {
                return self.unknown_reference(function, vr, VarType::Real);
            }
            let name = self.variables[self.by_reference[0][vr as usize]].name;
            if f & flag::REAL_INPUT == 0 {
                return self.error(
                    function,
                    format_args!("`{name}` is not a Real input: only inputs have derivatives (nothing of this call was set)"),
                );
            }
            if order < 1 {
                return self.error(
                    function,
                    format_args!(
                        "order {order} for `{name}`: must be >= 1 (nothing of this call was set)"
                    ),
                );
            }
            if !value.is_finite() {
                return self.error(
                    function,
                    format_args!("derivative of `{name}` = {value}: must be finite (nothing of this call was set)"),
                );
            }
            if order > 1 {
                ignored.get_or_insert((name, order));
            }
        }
        for ((&vr, &order), &value) in refs.iter().zip(orders).zip(values) {
            if order == 1 {
                self.core.values.input_rates[vr as usize] = value;
            }
        }
        match ignored {
            None => Status::Ok,
            Some((name, order)) => {
                self.logger.log(
                    Status::Warning,
                    format_args!("{function}: the order-{order} derivative of `{name}` is ignored: this FMU interpolates its inputs to first order"),
                );
                Status::Warning
            }
        }
    }

    pub(crate) fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> Status {
        const F: &str = "fmi2SetupExperiment";
        if let Err(status) = self.require(F, &[Phase::Instantiated]) {
            return status;
        }
        if !start_time.is_finite() {
            return self.error(F, format_args!("startTime = {start_time}: must be finite"));
        }
        if let Some(stop) = stop_time
            && !(stop.is_finite() && stop >= start_time)
        {
            return self.error(
                F,
                format_args!("stopTime = {stop}: must be finite and >= startTime = {start_time}"),
            );
        }
        if let Some(tol) = tolerance
            && self.info_enabled()
        {
            self.info(format_args!(
                "{F}: tolerance {tol} noted and not used: the model's own parameters set its accuracy (e.g. a solver tolerance parameter)"
            ));
        }
        self.core.start_time = start_time;
        self.core.time = start_time;
        self.core.last_successful_time = start_time;
        self.core.stop_time = stop_time;
        Status::Ok
    }

    pub(crate) fn enter_initialization_mode(&mut self) -> Status {
        if let Err(status) = self.require("fmi2EnterInitializationMode", &[Phase::Instantiated]) {
            return status;
        }
        self.core.phase = Phase::InitializationMode;
        self.core.time = self.core.start_time;
        self.core.outputs_stale = true;
        Status::Ok
    }

    pub(crate) fn exit_initialization_mode(&mut self) -> Status {
        const F: &str = "fmi2ExitInitializationMode";
        if let Err(status) = self.require(F, &[Phase::InitializationMode]) {
            return status;
        }
        match crate::configure_declared::<M>(&self.variables, &self.core.values) {
            Ok(mut model) => {
                model.start(&mut self.core.values, self.core.time);
                self.core.model = Some(model);
                self.core.phase = Phase::StepComplete;
                self.core.outputs_stale = true;
                Status::Ok
            }
            Err(e) => self.error(
                F,
                format_args!(
                    "{e} (the FMU stays in initialization mode; set a valid value and call again)"
                ),
            ),
        }
    }

    pub(crate) fn do_step(&mut self, current: f64, step: f64) -> Status {
        const F: &str = "fmi2DoStep";
        if let Err(status) = self.require(F, &[Phase::StepComplete]) {
            return status;
        }
        let time = self.core.time;
        if !(step.is_finite() && step > 0.0) {
            return self.error(
                F,
                format_args!("communicationStepSize = {step}: must be finite and > 0"),
            );
        }
        let tolerance = 1e-9 * time.abs().max(1.0);
        if !current.is_finite() || (current - time).abs() > tolerance {
            return self.error(
                F,
                format_args!(
                    "currentCommunicationPoint = {current} does not match the FMU's time {time}"
                ),
            );
        }
        let model = self
            .core
            .model
            .as_ref()
            .expect("configured at exitInitializationMode");
        let max_step = model.max_step_size();
        if step > max_step {
            return self.error(
                F,
                format_args!(
                    "communicationStepSize = {step}: must be <= {max_step} s for this FMU"
                ),
            );
        }
        if let Some(stop) = self.core.stop_time
            && current + step > stop + 1e-9 * stop.abs().max(1.0)
        {
            return self.error(
                F,
                format_args!(
                    "a step of {step} from {current} passes the stop time {stop} set by fmi2SetupExperiment"
                ),
            );
        }
        if let Some((name, value)) = self.non_finite_input() {
            return self.error(
                F,
                format_args!("input `{name}` = {value}: inputs must be finite (the FMU keeps its state at t = {time})"),
            );
        }
        if self.info_enabled() {
            self.info(format_args!("{F}: t = {current}, h = {step}"));
        }
        // No copy of the values here: `Model::do_step` leaves them as they were when it
        // fails (the robot writes its new state only once it is known to be finite).
        let Core { values, model, .. } = &mut self.core;
        let model = model
            .as_mut()
            .expect("configured at exitInitializationMode");
        let mut log = Log::new(&self.logger);
        let result = model.do_step(values, current, step, &mut log);
        let warned = log.warned();
        match result {
            Ok(()) => {
                self.core.time = current + step;
                self.core.last_successful_time = self.core.time;
                self.core.outputs_stale = true;
                // Input derivatives hold for the step they were set for.
                self.core.values.input_rates.fill(0.0);
                if warned { Status::Warning } else { Status::Ok }
            }
            Err(e) => {
                self.core.phase = Phase::StepFailed;
                self.logger.log(
                    Status::Discard,
                    format_args!("{F}: step from t = {current} by {step} discarded: {e} (state kept at t = {current})"),
                );
                Status::Discard
            }
        }
    }

    pub(crate) fn terminate(&mut self) -> Status {
        if let Err(status) =
            self.require("fmi2Terminate", &[Phase::StepComplete, Phase::StepFailed])
        {
            return status;
        }
        self.core.phase = Phase::Terminated;
        Status::Ok
    }

    pub(crate) fn reset(&mut self) -> Status {
        if let Err(status) = self.require("fmi2Reset", NOT_FATAL) {
            return status;
        }
        self.core = Core {
            phase: Phase::Instantiated,
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
            last_successful_time: 0.0,
            values: self.starts.clone(),
            model: None,
            outputs_stale: true,
            on_demand_stale: true,
            inputs_unchecked: true,
        };
        Status::Ok
    }

    /// `fmi2SetFMUstate`: the instance becomes the saved one, life-cycle state included
    /// (how an instance in error or step failed recovers without a reset).
    pub(crate) fn restore_state(&mut self, function: &str, saved: &Core<M>) -> Status {
        if let Err(status) = self.require(function, NOT_FATAL) {
            return status;
        }
        self.core.clone_from(saved);
        Status::Ok
    }

    pub(crate) fn status_query(&self, function: &str) -> Result<(), Status> {
        self.require(function, STATUS_QUERY)
    }

    /// `fmi2Terminated`: the FMU wants the simulation to end once it reached its stop time.
    pub(crate) fn wants_to_terminate(&self) -> bool {
        self.core
            .stop_time
            .is_some_and(|stop| self.core.time >= stop - 1e-9 * stop.abs().max(1.0))
    }

    pub(crate) fn value_counts(&self) -> [usize; 3] {
        [
            self.starts.reals.len(),
            self.starts.integers.len(),
            self.starts.booleans.len(),
        ]
    }

    /// Rebuilds the model from restored values (after deserializing an FMU state).
    pub(crate) fn rebuild_model(&self, core: &mut Core<M>) -> Result<(), String> {
        core.model = match core.phase {
            Phase::Instantiated | Phase::InitializationMode => None,
            _ => Some(
                crate::configure_declared::<M>(&self.variables, &core.values).map_err(|e| e.0)?,
            ),
        };
        core.outputs_stale = true;
        Ok(())
    }
}

#[cfg(test)]
mod tests;
