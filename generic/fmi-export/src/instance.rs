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
                "{F}: tolerance {tol} noted; the FMU integrates with fixed steps (solver.maxStep where it has one)"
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

/// The life cycle driven directly, without the C ABI: every allowed transition, and every
/// call of the state machine in every reachable state against one table. (`fatal` is never
/// entered by this layer; `fmi2CancelStep`, the String and serialization functions and
/// `fmi2SetDebugLogging` check their state in `ffi` and are covered through the C ABI by
/// tests/robustness/bad_input.rs::every_call_in_every_state.)
#[cfg(test)]
mod tests {
    use super::{Core, Instance, NOT_FATAL, Phase};
    use crate::guard::guarded;
    use crate::logging::{Logger, Status};
    use crate::test_model::{self, Tiny};
    use crate::{Model, Values};

    const STEP: f64 = 0.1;

    fn fresh() -> Instance<Tiny> {
        Instance::new(Logger::capture(false), "{test-guid}", Tiny::variables())
    }

    /// A call through the same panic guard as the C boundary.
    fn run(inst: &mut Instance<Tiny>, body: impl FnOnce(&mut Instance<Tiny>) -> Status) -> Status {
        guarded(inst, |i| i, body)
    }

    fn set_fail(inst: &mut Instance<Tiny>, kind: i32) -> Status {
        inst.set::<i32>("fmi2SetInteger", &[test_model::FAIL.0], &[kind])
    }

    #[track_caller]
    fn ok(inst: &mut Instance<Tiny>, status: Status) {
        assert_eq!(status, Status::Ok, "{:?}", inst.logger.take_messages());
        assert_eq!(inst.logger.take_messages(), vec![]);
    }

    /// An instance in `phase`, reached through the legal transitions (each checked).
    fn in_phase(phase: Phase) -> Instance<Tiny> {
        let mut inst = fresh();
        if phase == Phase::Instantiated {
            return inst;
        }
        let s = inst.setup_experiment(None, 0.0, Some(10.0));
        ok(&mut inst, s);
        let s = inst.enter_initialization_mode();
        ok(&mut inst, s);
        assert_eq!(inst.core.phase, Phase::InitializationMode);
        if phase == Phase::InitializationMode {
            return inst;
        }
        let s = inst.exit_initialization_mode();
        ok(&mut inst, s);
        assert_eq!(inst.core.phase, Phase::StepComplete);
        let s = run(&mut inst, |i| i.do_step(0.0, STEP));
        ok(&mut inst, s);
        assert_eq!(inst.core.phase, Phase::StepComplete);
        match phase {
            Phase::StepComplete => {}
            Phase::Terminated => {
                let s = inst.terminate();
                ok(&mut inst, s);
            }
            Phase::StepFailed => {
                let s = set_fail(&mut inst, 1);
                ok(&mut inst, s);
                assert_eq!(run(&mut inst, |i| i.do_step(STEP, STEP)), Status::Discard);
                let log = inst.logger.take_messages();
                assert_eq!(log.len(), 1, "{log:?}");
                assert_eq!(log[0].0, Status::Discard);
                assert!(
                    log[0].1.starts_with(
                        "fmi2DoStep: step from t = 0.1 by 0.1 discarded: injected discard"
                    ),
                    "{log:?}"
                );
            }
            Phase::Error => {
                let s = set_fail(&mut inst, 2);
                ok(&mut inst, s);
                assert_eq!(run(&mut inst, |i| i.do_step(STEP, STEP)), Status::Error);
                let log = inst.logger.take_messages();
                assert_eq!(log.len(), 1, "{log:?}");
                assert_eq!(log[0].0, Status::Error);
                assert!(
                    log[0].1.starts_with("internal error: injected panic at t = 0.1 (the instance is now in the error state"),
                    "{log:?}"
                );
            }
            Phase::Instantiated | Phase::InitializationMode | Phase::Fatal => unreachable!(),
        }
        assert_eq!(inst.core.phase, phase);
        inst
    }

    /// The calls of the state machine that the instance implements.
    #[derive(Clone, Copy, Debug)]
    enum Call {
        SetupExperiment,
        EnterInitializationMode,
        ExitInitializationMode,
        DoStep,
        Terminate,
        Reset,
        GetReal,
        GetInteger,
        GetBoolean,
        SetReal,
        SetInteger,
        SetBoolean,
        SetRealInputDerivatives,
        GetStatus,
        GetRealStatus,
        GetBooleanStatus,
        GetStringStatus,
        GetFmuState,
        /// Restores a state saved in step complete at t = 0.1.
        SetFmuState,
    }

    impl Call {
        fn name(self) -> &'static str {
            match self {
                Call::SetupExperiment => "fmi2SetupExperiment",
                Call::EnterInitializationMode => "fmi2EnterInitializationMode",
                Call::ExitInitializationMode => "fmi2ExitInitializationMode",
                Call::DoStep => "fmi2DoStep",
                Call::Terminate => "fmi2Terminate",
                Call::Reset => "fmi2Reset",
                Call::GetReal => "fmi2GetReal",
                Call::GetInteger => "fmi2GetInteger",
                Call::GetBoolean => "fmi2GetBoolean",
                Call::SetReal => "fmi2SetReal",
                Call::SetInteger => "fmi2SetInteger",
                Call::SetBoolean => "fmi2SetBoolean",
                Call::SetRealInputDerivatives => "fmi2SetRealInputDerivatives",
                Call::GetStatus => "fmi2GetStatus",
                Call::GetRealStatus => "fmi2GetRealStatus",
                Call::GetBooleanStatus => "fmi2GetBooleanStatus",
                Call::GetStringStatus => "fmi2GetStringStatus",
                Call::GetFmuState => "fmi2GetFMUstate",
                Call::SetFmuState => "fmi2SetFMUstate",
            }
        }

        /// Makes the call with valid arguments (so only the state can refuse it).
        fn apply(self, inst: &mut Instance<Tiny>, saved: &Core<Tiny>) -> Status {
            let f = self.name();
            let mut real = [0.0];
            let mut int = [0];
            let mut boolean = [0];
            match self {
                Call::SetupExperiment => inst.setup_experiment(Some(1e-6), 0.0, None),
                Call::EnterInitializationMode => inst.enter_initialization_mode(),
                Call::ExitInitializationMode => inst.exit_initialization_mode(),
                Call::DoStep => {
                    let t = inst.core.time;
                    inst.do_step(t, STEP)
                }
                Call::Terminate => inst.terminate(),
                Call::Reset => inst.reset(),
                Call::GetReal => inst.get::<f64>(f, &[test_model::Y.0], &mut real),
                Call::GetInteger => inst.get::<i32>(f, &[test_model::FAIL.0], &mut int),
                Call::GetBoolean => inst.get::<bool>(f, &[test_model::POSITIVE.0], &mut boolean),
                Call::SetReal => inst.set::<f64>(f, &[test_model::U.0], &[2.0]),
                Call::SetInteger => {
                    let kind = inst.core.values[test_model::FAIL];
                    inst.set::<i32>(f, &[test_model::FAIL.0], &[kind])
                }
                Call::SetBoolean => inst.set::<bool>(f, &[test_model::ENABLED.0], &[1]),
                Call::SetRealInputDerivatives => {
                    inst.set_input_derivatives(f, &[test_model::U.0], &[1], &[0.5])
                }
                Call::GetStatus
                | Call::GetRealStatus
                | Call::GetBooleanStatus
                | Call::GetStringStatus => match inst.status_query(f) {
                    Ok(()) => Status::Ok,
                    Err(status) => status,
                },
                Call::GetFmuState => match inst.require(f, NOT_FATAL) {
                    Ok(()) => {
                        let _copy = inst.core.clone();
                        Status::Ok
                    }
                    Err(status) => status,
                },
                Call::SetFmuState => inst.restore_state(f, saved),
            }
        }
    }

    /// What a call does in a state: refused (state unchanged), or accepted with `fmi2OK`
    /// leaving the instance in the given state.
    #[derive(Clone, Copy, Debug, PartialEq)]
    enum Outcome {
        Refused,
        To(Phase),
    }

    /// The states a call is tried in, the columns of `TABLE`.
    const PHASES: [Phase; 6] = [
        Phase::Instantiated,
        Phase::InitializationMode,
        Phase::StepComplete,
        Phase::StepFailed,
        Phase::Terminated,
        Phase::Error,
    ];

    /// FMI 2.0.4 §4.2.4 as docs/bad-input.md "Call sequences" states it, one row per call,
    /// one column per state of `PHASES`.
    const TABLE: &[(Call, [Outcome; 6])] = {
        use Outcome::{Refused as No, To};
        use Phase::*;
        const ALL_TO_SC: [Outcome; 6] = [To(StepComplete); 6];
        const STAY: [Outcome; 6] = [
            To(Instantiated),
            To(InitializationMode),
            To(StepComplete),
            To(StepFailed),
            To(Terminated),
            To(Error),
        ];
        // Values are read from initialization mode on (after an error too, for diagnosis).
        const READ: [Outcome; 6] = [No, STAY[1], STAY[2], STAY[3], STAY[4], STAY[5]];
        // Inputs and parameters are set before a step failed, terminate or an error.
        const WRITE: [Outcome; 6] = [STAY[0], STAY[1], STAY[2], No, No, No];
        // Status queries only after the first step.
        const STATUS: [Outcome; 6] = [No, No, STAY[2], STAY[3], STAY[4], No];
        &[
            (
                Call::SetupExperiment,
                [To(Instantiated), No, No, No, No, No],
            ),
            (
                Call::EnterInitializationMode,
                [To(InitializationMode), No, No, No, No, No],
            ),
            (
                Call::ExitInitializationMode,
                [No, To(StepComplete), No, No, No, No],
            ),
            (Call::DoStep, [No, No, To(StepComplete), No, No, No]),
            (
                Call::Terminate,
                [No, No, To(Terminated), To(Terminated), No, No],
            ),
            (Call::Reset, [To(Instantiated); 6]),
            (Call::GetReal, READ),
            (Call::GetInteger, READ),
            (Call::GetBoolean, READ),
            (Call::SetReal, WRITE),
            (Call::SetInteger, WRITE),
            (Call::SetBoolean, WRITE),
            (Call::SetRealInputDerivatives, WRITE),
            (Call::GetStatus, STATUS),
            (Call::GetRealStatus, STATUS),
            (Call::GetBooleanStatus, STATUS),
            (Call::GetStringStatus, STATUS),
            (Call::GetFmuState, STAY),
            (Call::SetFmuState, ALL_TO_SC),
        ]
    };

    /// The part of the state a refused call must leave as it was.
    fn observable(core: &Core<Tiny>) -> (Phase, [f64; 3], Option<f64>, Values) {
        (
            core.phase,
            [core.time, core.start_time, core.last_successful_time],
            core.stop_time,
            core.values.clone(),
        )
    }

    #[test]
    fn every_call_in_every_state() {
        let saved = in_phase(Phase::StepComplete).core.clone();
        let mut checked = 0;
        for &(call, outcomes) in TABLE {
            for (&phase, &expected) in PHASES.iter().zip(&outcomes) {
                let mut inst = in_phase(phase);
                let before = observable(&inst.core);
                let status = run(&mut inst, |i| call.apply(i, &saved));
                let log = inst.logger.take_messages();
                let case = format!("{} in '{phase}'", call.name());
                match expected {
                    Outcome::To(next) => {
                        assert_eq!(status, Status::Ok, "{case}: {log:?}");
                        assert_eq!(log, vec![], "{case}");
                        assert_eq!(inst.core.phase, next, "{case}");
                    }
                    Outcome::Refused => {
                        assert_eq!(status, Status::Error, "{case}");
                        assert_eq!(observable(&inst.core), before, "{case} changed the state");
                        assert_eq!(log.len(), 1, "{case}: {log:?}");
                        let (level, message) = &log[0];
                        assert_eq!(*level, Status::Error, "{case}");
                        let prefix = format!("{}: not allowed in state '{phase}'", call.name());
                        assert!(message.starts_with(&prefix), "{case}: {message}");
                    }
                }
                checked += 1;
            }
        }
        assert_eq!(checked, 19 * 6);
    }

    #[test]
    fn the_table_agrees_with_the_documented_refusal_of_each_call() {
        // The refusal message lists the states the call is allowed in: the table's
        // accepting columns, in the same order.
        for &(call, outcomes) in TABLE {
            let allowed: Vec<String> = PHASES
                .iter()
                .zip(&outcomes)
                .filter(|(_, o)| **o != Outcome::Refused)
                .map(|(p, _)| p.to_string())
                .collect();
            let Some(refused) = PHASES
                .iter()
                .zip(&outcomes)
                .find(|(_, o)| **o == Outcome::Refused)
                .map(|(p, _)| *p)
            else {
                continue;
            };
            let saved = in_phase(Phase::StepComplete).core.clone();
            let mut inst = in_phase(refused);
            run(&mut inst, |i| call.apply(i, &saved));
            let log = inst.logger.take_messages();
            let expected = format!("(allowed in: {})", allowed.join(", "));
            assert!(log[0].1.ends_with(&expected), "{}: {log:?}", call.name());
        }
    }

    #[test]
    fn a_whole_life_cycle_and_a_reset_to_the_fresh_state() {
        let mut inst = in_phase(Phase::Terminated);
        assert!(
            (inst.core.values[test_model::X] - 0.1).abs() < 1e-12,
            "one step of u = 1"
        );
        assert_eq!(inst.core.time, STEP);
        let s = inst.reset();
        ok(&mut inst, s);
        let new = fresh();
        assert_eq!(observable(&inst.core), observable(&new.core));
        assert!(inst.core.model.is_none());
        // And the cycle runs again from there.
        let s = inst.enter_initialization_mode();
        ok(&mut inst, s);
        let s = inst.exit_initialization_mode();
        ok(&mut inst, s);
        let s = inst.do_step(0.0, STEP);
        ok(&mut inst, s);
        assert_eq!(inst.core.phase, Phase::StepComplete);
    }

    #[test]
    fn a_discarded_step_keeps_the_time_and_the_state() {
        let before = in_phase(Phase::StepComplete);
        let inst = in_phase(Phase::StepFailed);
        assert_eq!(inst.core.time, before.core.time);
        assert_eq!(inst.core.last_successful_time, STEP);
        assert_eq!(
            inst.core.values[test_model::X],
            before.core.values[test_model::X]
        );
    }

    #[test]
    fn step_failed_and_error_recover_by_reset_or_by_a_saved_state() {
        let saved = in_phase(Phase::StepComplete).core.clone();
        for phase in [Phase::StepFailed, Phase::Error] {
            let mut inst = in_phase(phase);
            let s = inst.restore_state("fmi2SetFMUstate", &saved);
            ok(&mut inst, s);
            assert_eq!(observable(&inst.core), observable(&saved), "{phase}");
            // The saved state has fail = 0: stepping works again.
            let s = run(&mut inst, |i| i.do_step(STEP, STEP));
            ok(&mut inst, s);
            assert_eq!(inst.core.time, 2.0 * STEP);

            let mut inst = in_phase(phase);
            let s = inst.reset();
            ok(&mut inst, s);
            assert_eq!(inst.core.phase, Phase::Instantiated);
            assert_eq!(
                inst.core.values[test_model::FAIL],
                0,
                "{phase}: start values"
            );
        }
    }

    #[test]
    fn an_invalid_parameter_keeps_initialization_mode_until_corrected() {
        let mut inst = in_phase(Phase::InitializationMode);
        let s = set_fail(&mut inst, 7);
        ok(&mut inst, s);
        assert_eq!(inst.exit_initialization_mode(), Status::Error);
        let log = inst.logger.take_messages();
        assert!(
            log[0]
                .1
                .starts_with("fmi2ExitInitializationMode: parameter `fail` = 7: must be 0 (never), 1 (discarded) or 2 (panics) (declared bound)"),
            "{log:?}"
        );
        assert_eq!(inst.core.phase, Phase::InitializationMode);
        let s = set_fail(&mut inst, 0);
        ok(&mut inst, s);
        let s = inst.exit_initialization_mode();
        ok(&mut inst, s);
        assert_eq!(inst.core.phase, Phase::StepComplete);
    }

    fn set_gain(inst: &mut Instance<Tiny>, gain: f64) -> Status {
        inst.set::<f64>("fmi2SetReal", &[test_model::GAIN.0], &[gain])
    }

    /// The layer refuses a parameter outside its declaration before the model sees it:
    /// at exitInitializationMode, which keeps the instance in initialization mode, and at
    /// a late set of a tunable one, which keeps the previous value; one message each.
    #[test]
    fn declared_bounds_are_enforced_by_the_layer() {
        let cases = [
            (0.0, "must be > 0"),
            (-1.0, "must be > 0"),
            (100.5, "must be <= 100"),
            (f64::NAN, "must be finite"),
            (f64::INFINITY, "must be finite"),
        ];
        for (bad, rule) in cases {
            let mut inst = in_phase(Phase::InitializationMode);
            let s = set_gain(&mut inst, bad);
            ok(&mut inst, s);
            assert_eq!(inst.exit_initialization_mode(), Status::Error);
            let log = inst.logger.take_messages();
            assert_eq!(
                log,
                vec![(
                    Status::Error,
                    format!(
                        "fmi2ExitInitializationMode: parameter `gain` = {bad}: {rule} (declared bound) (the FMU stays in initialization mode; set a valid value and call again)"
                    )
                )]
            );
            assert_eq!(inst.core.phase, Phase::InitializationMode);

            let mut inst = in_phase(Phase::StepComplete);
            let before = inst.core.values.clone();
            assert_eq!(set_gain(&mut inst, bad), Status::Error);
            let log = inst.logger.take_messages();
            assert_eq!(
                log,
                vec![(
                    Status::Error,
                    format!(
                        "fmi2SetReal: parameter `gain` = {bad}: {rule} (declared bound) (the previous value is kept)"
                    )
                )]
            );
            assert_eq!(inst.core.values, before, "the previous value is kept");
            assert_eq!(inst.core.model.as_ref().map(|m| m.gain), Some(2.0));
        }
        // On and inside the bounds: accepted, at both points.
        for good in [1e-300, 1.0, 100.0] {
            let mut inst = in_phase(Phase::InitializationMode);
            let s = set_gain(&mut inst, good);
            ok(&mut inst, s);
            let s = inst.exit_initialization_mode();
            ok(&mut inst, s);
            let s = set_gain(&mut inst, good / 2.0);
            ok(&mut inst, s);
            assert_eq!(inst.core.model.as_ref().map(|m| m.gain), Some(good / 2.0));
        }
    }

    /// A restored FMU state is checked as well: the model is rebuilt through the same
    /// checks, so a state with a value outside its declaration is refused.
    #[test]
    fn a_rebuilt_model_is_checked_against_the_declaration() {
        let inst = in_phase(Phase::StepComplete);
        let mut core = inst.core.clone();
        core.values[test_model::GAIN] = -3.0;
        assert_eq!(
            inst.rebuild_model(&mut core),
            Err("parameter `gain` = -3: must be > 0 (declared bound)".to_owned())
        );
        core.values[test_model::GAIN] = 3.0;
        assert_eq!(inst.rebuild_model(&mut core), Ok(()));
    }

    #[test]
    fn a_panic_outside_a_step_also_ends_in_the_error_state() {
        let mut inst = in_phase(Phase::StepComplete);
        let status = run(&mut inst, |_| panic!("boom"));
        assert_eq!(status, Status::Error);
        assert_eq!(inst.core.phase, Phase::Error);
        let log = inst.logger.take_messages();
        assert!(log[0].1.starts_with("internal error: boom"), "{log:?}");
    }
}
