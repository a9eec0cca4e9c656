//! Call-sequence fuzzing of each FMU of the registry (`fmu_tests::FMUS`, the test-only ones
//! too) through its C ABI.
//!
//! proptest draws random sequences of FMI 2.0 calls — setupExperiment, entering and
//! leaving initialization, get/set of every type with valid and invalid value references
//! and values (NaN, ±inf, huge), doStep with valid and invalid times and step sizes,
//! terminate, reset, get/set/free of FMU states, their serialization and deserialization
//! (valid, corrupted, re-sealed with garbage content, of other models), the status
//! functions with every kind, debug logging, the unsupported functions, null pointers with
//! n > 0 — against one instance per sequence. After every call the test compares what the
//! FMU did with a model of the FMI 2.0 Co-Simulation state machine written here:
//!
//! * a call the model says is illegal returns fmi2Error and changes nothing (the instance's
//!   complete serialized state is byte for byte the same), with an error message naming the
//!   function whenever error logging is on;
//! * a legal call succeeds, and leaves the instance in the life-cycle state, at the time and
//!   with the values the model predicts (a set writes exactly the values given, a step
//!   advances the time to t + h, reset gives a fresh instance, fmi2SetFMUstate the saved
//!   state, a deserialized state serializes back to the same content);
//! * no panic escapes (an escaping panic would abort the test process) and none is caught
//!   either (the layer reports caught ones as "internal error" and enters the error state);
//! * no Real output read is NaN (inputs that are not finite are refused, so every output
//!   handed out comes from finite inputs); a read whose outputs come out NaN from finite but
//!   absurd values (a velocity of 1e300) is refused naming the output, and changes nothing
//!   but the stale outputs it wrote, which no read hands out.
//!
//! The model decides what is illegal from the state machine and the arguments; whether a
//! set of parameter values is valid (fmi2ExitInitializationMode, deserialized states) it
//! asks `fmi_export::configure` (the declared bounds, then the model crate's own
//! `Model::configure`), the rules the FMU applies.
//!
//! Every sequence runs twice over: through the raw fmi2 function pointers (the library
//! loaded once per test, components from `fmi2Instantiate` with fmi-rs's logger callback,
//! every call including those fmi-rs cannot make), and through fmi-rs's safe `FMU2<CS>`
//! wrappers (fmi-rs keeps its component pointer private, so the calls it cannot express —
//! null pointers, fmi2GetStatus, status kinds outside its enum, fmi2SetDebugLogging, the
//! Model Exchange functions — are skipped in that pass).
//!
//! Bounded by default: FMI_FUZZ_CASES sequences per FMU and importer (2000, about a second
//! each), with fixed seeds, so that a failure reproduces. With FMI_FUZZ_SECONDS=N,
//! `long_run` fuzzes every FMU of the registry through both importers for N seconds with fresh random
//! seeds and prints how many sequences and calls it ran; a failure prints its seed and the
//! shrunk sequence.

use fmi_export::Values;
use fmi_rs::model_description::fmi2::{Causality, Variability};
use fmu_tests::raw::{FMI2_CO_SIMULATION, RawInstance, RawLib, status as raw_status};
use fmu_tests::{Capture, Fmu, Logged, Ty, fmi2Status, fmi2StatusKind, ty};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed, TestCaseError, TestRunner};
use robustness::blob::{self, Blob, phase};
use std::ffi::{CString, c_char, c_int, c_void};
use std::time::{Duration, Instant};

type S = fmi2Status;

// ---------------------------------------------------------------------------------------
// The FMU under test.

#[derive(Clone, Debug)]
struct VarInfo {
    vr: u32,
    name: String,
    causality: Causality,
    variability: Variability,
    /// The declared [min, max] of a Real (infinite where none).
    bounds: (f64, f64),
}

/// What the test knows of one FMU: its variables from the modelDescription.xml (through
/// fmi-rs), the parameter checks of its model crate, a fresh instance's state.
struct Target {
    fmu: Fmu,
    id: &'static str,
    guid: Vec<u8>,
    /// Per type (Real, Integer, Boolean), in modelDescription order.
    vars: [Vec<VarInfo>; 3],
    /// Value references of the outputs, per type.
    outputs: [Vec<u32>; 3],
    real_inputs: Vec<u32>,
    /// Values stored per type (one per value reference).
    counts: [usize; 3],
    /// `fmi_export::configure`: Ok(largest step) or the refusal.
    configure: fn(&Values) -> Result<f64, String>,
    /// A fresh instance's serialized state, and decoded (the start values).
    fresh: Vec<u8>,
    start: Blob,
    /// Fresh states of the other FMUs.
    foreign: Vec<Vec<u8>>,
    /// canInterpolateInputs: fmi2SetRealInputDerivatives is honoured, not refused.
    interpolates: bool,
    /// Value references, per type, of the registry's `failure_switches`: sets and crafted
    /// states leave them at their start values.
    held: [Vec<u32>; 3],
}

fn fresh_blob(fmu: &Fmu) -> Vec<u8> {
    fmu.instantiate("fresh").state_bytes()
}

impl Target {
    fn new(id: &'static str) -> Target {
        let fmu = Fmu::open(id);
        let linked = fmu_tests::entry(id);
        let configure = linked.model.configure;
        let mut vars: [Vec<VarInfo>; 3] = Default::default();
        let mut outputs: [Vec<u32>; 3] = Default::default();
        for v in &fmu.md.modelVariables {
            let slot = match ty(v) {
                Ty::Real => 0,
                Ty::Integer => 1,
                Ty::Boolean => 2,
                Ty::String => panic!("{id}: String variables are not fuzzed"),
            };
            if v.causality == Causality::Output {
                outputs[slot].push(v.valueReference);
            }
            vars[slot].push(VarInfo {
                vr: v.valueReference,
                name: v.name.clone(),
                causality: v.causality,
                variability: v.variability,
                bounds: fmu_tests::real_bounds(v),
            });
        }
        let real_inputs = vars[0]
            .iter()
            .filter(|v| v.causality == Causality::Input)
            .map(|v| v.vr)
            .collect();
        let fresh = fresh_blob(&fmu);
        let decoded = blob::parse(&fresh).expect("a fresh state in the layer's format");
        let counts = [
            decoded.values.reals.len(),
            decoded.values.integers.len(),
            decoded.values.booleans.len(),
        ];
        for (t, list) in vars.iter().enumerate() {
            assert_eq!(
                list.len(),
                counts[t],
                "{id}: dense value references per type"
            );
        }
        let foreign = fmu_tests::FMUS
            .iter()
            .map(|e| e.model_identifier())
            .filter(|&other| other != id)
            .map(|other| fresh_blob(&Fmu::open(other)))
            .collect();
        let held = std::array::from_fn(|t| {
            vars[t]
                .iter()
                .filter(|v| linked.failure_switches.contains(&v.name.as_str()))
                .map(|v| v.vr)
                .collect()
        });
        Target {
            held,
            start: decoded,
            interpolates: fmu
                .md
                .coSimulation
                .as_ref()
                .is_some_and(|cs| cs.canInterpolateInputs),
            guid: fmu.guid().as_bytes().to_vec(),
            fmu,
            id,
            vars,
            outputs,
            real_inputs,
            counts,
            configure,
            fresh,
            foreign,
        }
    }

    fn var(&self, t: usize, vr: u32) -> Option<&VarInfo> {
        self.vars[t].iter().find(|v| v.vr == vr)
    }

    /// Whether `vr` of type `t` is an output or local (reading it computes the outputs).
    fn is_result(&self, t: usize, vr: u32) -> bool {
        self.var(t, vr)
            .is_some_and(|v| matches!(v.causality, Causality::Output | Causality::Local))
    }
}

// ---------------------------------------------------------------------------------------
// The two importers.

/// One instance, called through one importer. Every call takes the C ABI's arguments;
/// None when this importer cannot make the call.
///
/// # Safety (of every method)
/// Non-null pointers point to as many elements as the count says, for the call.
trait Importer {
    fn log(&self) -> &Capture;
    fn setup(&self, tol: Option<f64>, start: f64, stop: Option<f64>) -> Option<S>;
    fn enter(&self) -> Option<S>;
    fn exit(&self) -> Option<S>;
    fn terminate(&self) -> Option<S>;
    fn reset(&self) -> Option<S>;
    fn do_step(&self, t: f64, h: f64) -> Option<S>;
    unsafe fn get_real(&self, vr: *const u32, n: usize, v: *mut f64) -> Option<S>;
    unsafe fn get_int(&self, vr: *const u32, n: usize, v: *mut c_int, boolean: bool) -> Option<S>;
    unsafe fn set_real(&self, vr: *const u32, n: usize, v: *const f64) -> Option<S>;
    unsafe fn set_int(&self, vr: *const u32, n: usize, v: *const c_int, boolean: bool)
    -> Option<S>;
    unsafe fn string(
        &self,
        get: bool,
        vr: *const u32,
        n: usize,
        v: *mut *const c_char,
    ) -> Option<S>;
    unsafe fn get_state(&self, slot: *mut *mut c_void) -> Option<S>;
    fn set_state(&self, state: *mut c_void) -> Option<S>;
    unsafe fn free_state(&self, slot: *mut *mut c_void) -> Option<S>;
    unsafe fn state_size(&self, state: *mut c_void, size: *mut usize) -> Option<S>;
    unsafe fn serialize(&self, state: *mut c_void, bytes: *mut u8, size: usize) -> Option<S>;
    unsafe fn deserialize(
        &self,
        bytes: *const u8,
        size: usize,
        slot: *mut *mut c_void,
    ) -> Option<S>;
    /// `function`: 0 fmi2GetStatus, 1 Real, 2 Integer, 3 Boolean, 4 String status.
    unsafe fn status(&self, function: u8, kind: c_int, value: *mut c_void) -> Option<S>;
    unsafe fn debug_logging(
        &self,
        on: bool,
        n: usize,
        categories: *const *const c_char,
    ) -> Option<S>;
    /// One of the functions the FMUs do not support (see `UNSUPPORTED`).
    fn unsupported(&self, which: usize) -> Option<S>;
}

const UNSUPPORTED: &[&str] = &[
    "fmi2EnterEventMode",
    "fmi2NewDiscreteStates",
    "fmi2EnterContinuousTimeMode",
    "fmi2CompletedIntegratorStep",
    "fmi2SetTime",
    "fmi2SetContinuousStates",
    "fmi2GetDerivatives",
    "fmi2GetEventIndicators",
    "fmi2GetContinuousStates",
    "fmi2GetNominalsOfContinuousStates",
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2CancelStep",
];

const STATUS_FUNCTIONS: &[&str] = &[
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

struct Raw<'a>(RawInstance<'a>);

impl Importer for Raw<'_> {
    fn log(&self) -> &Capture {
        &self.0.log
    }
    fn setup(&self, tol: Option<f64>, start: f64, stop: Option<f64>) -> Option<S> {
        let f = self.0.f();
        // SAFETY: live component of this library.
        Some(raw_status(unsafe {
            (f.setup_experiment)(
                self.0.c,
                c_int::from(tol.is_some()),
                tol.unwrap_or(0.0),
                start,
                c_int::from(stop.is_some()),
                stop.unwrap_or(0.0),
            )
        }))
    }
    fn enter(&self) -> Option<S> {
        // SAFETY: live component.
        Some(raw_status(unsafe {
            (self.0.f().enter_initialization_mode)(self.0.c)
        }))
    }
    fn exit(&self) -> Option<S> {
        // SAFETY: live component.
        Some(raw_status(unsafe {
            (self.0.f().exit_initialization_mode)(self.0.c)
        }))
    }
    fn terminate(&self) -> Option<S> {
        // SAFETY: live component.
        Some(raw_status(unsafe { (self.0.f().terminate)(self.0.c) }))
    }
    fn reset(&self) -> Option<S> {
        // SAFETY: live component.
        Some(raw_status(unsafe { (self.0.f().reset)(self.0.c) }))
    }
    fn do_step(&self, t: f64, h: f64) -> Option<S> {
        // SAFETY: live component.
        Some(raw_status(unsafe {
            (self.0.f().do_step)(self.0.c, t, h, 1)
        }))
    }
    unsafe fn get_real(&self, vr: *const u32, n: usize, v: *mut f64) -> Option<S> {
        // SAFETY: the caller's contract.
        Some(raw_status(unsafe {
            (self.0.f().get_real)(self.0.c, vr, n, v)
        }))
    }
    unsafe fn get_int(&self, vr: *const u32, n: usize, v: *mut c_int, boolean: bool) -> Option<S> {
        let f = self.0.f();
        let call = if boolean {
            f.get_boolean
        } else {
            f.get_integer
        };
        // SAFETY: the caller's contract.
        Some(raw_status(unsafe { call(self.0.c, vr, n, v) }))
    }
    unsafe fn set_real(&self, vr: *const u32, n: usize, v: *const f64) -> Option<S> {
        // SAFETY: the caller's contract.
        Some(raw_status(unsafe {
            (self.0.f().set_real)(self.0.c, vr, n, v)
        }))
    }
    unsafe fn set_int(
        &self,
        vr: *const u32,
        n: usize,
        v: *const c_int,
        boolean: bool,
    ) -> Option<S> {
        let f = self.0.f();
        let call = if boolean {
            f.set_boolean
        } else {
            f.set_integer
        };
        // SAFETY: the caller's contract.
        Some(raw_status(unsafe { call(self.0.c, vr, n, v) }))
    }
    unsafe fn string(
        &self,
        get: bool,
        vr: *const u32,
        n: usize,
        v: *mut *const c_char,
    ) -> Option<S> {
        let f = self.0.f();
        // SAFETY: the caller's contract.
        Some(raw_status(unsafe {
            if get {
                (f.get_string)(self.0.c, vr, n, v)
            } else {
                (f.set_string)(self.0.c, vr, n, v.cast_const())
            }
        }))
    }
    unsafe fn get_state(&self, slot: *mut *mut c_void) -> Option<S> {
        // SAFETY: the caller's contract.
        Some(raw_status(unsafe {
            (self.0.f().get_fmu_state)(self.0.c, slot)
        }))
    }
    fn set_state(&self, state: *mut c_void) -> Option<S> {
        // SAFETY: the FMU never dereferences a state pointer it did not hand out.
        Some(raw_status(unsafe {
            (self.0.f().set_fmu_state)(self.0.c, state)
        }))
    }
    unsafe fn free_state(&self, slot: *mut *mut c_void) -> Option<S> {
        // SAFETY: the caller's contract.
        Some(raw_status(unsafe {
            (self.0.f().free_fmu_state)(self.0.c, slot)
        }))
    }
    unsafe fn state_size(&self, state: *mut c_void, size: *mut usize) -> Option<S> {
        // SAFETY: the caller's contract.
        Some(raw_status(unsafe {
            (self.0.f().serialized_fmu_state_size)(self.0.c, state, size)
        }))
    }
    unsafe fn serialize(&self, state: *mut c_void, bytes: *mut u8, size: usize) -> Option<S> {
        // SAFETY: the caller's contract.
        Some(raw_status(unsafe {
            (self.0.f().serialize_fmu_state)(self.0.c, state, bytes, size)
        }))
    }
    unsafe fn deserialize(
        &self,
        bytes: *const u8,
        size: usize,
        slot: *mut *mut c_void,
    ) -> Option<S> {
        // SAFETY: the caller's contract.
        Some(raw_status(unsafe {
            (self.0.f().deserialize_fmu_state)(self.0.c, bytes, size, slot)
        }))
    }
    unsafe fn status(&self, function: u8, kind: c_int, value: *mut c_void) -> Option<S> {
        let f = self.0.f();
        let c = self.0.c;
        // SAFETY: the caller's contract (value points to room for the largest status type).
        Some(raw_status(unsafe {
            match function {
                0 => (f.get_status)(c, kind, value.cast()),
                1 => (f.get_real_status)(c, kind, value.cast()),
                2 => (f.get_integer_status)(c, kind, value.cast()),
                3 => (f.get_boolean_status)(c, kind, value.cast()),
                _ => (f.get_string_status)(c, kind, value.cast()),
            }
        }))
    }
    unsafe fn debug_logging(
        &self,
        on: bool,
        n: usize,
        categories: *const *const c_char,
    ) -> Option<S> {
        // SAFETY: the caller's contract.
        Some(raw_status(unsafe {
            (self.0.f().set_debug_logging)(self.0.c, c_int::from(on), n, categories)
        }))
    }
    fn unsupported(&self, which: usize) -> Option<S> {
        let f = self.0.f();
        let c = self.0.c;
        let mut x = [0.0f64; 4];
        let mut flags = [0 as c_int; 4];
        let vr = [0u32];
        let order = [1 as c_int];
        // SAFETY: valid component and buffers big enough for every call (the FMUs refuse
        // these calls without touching them).
        Some(raw_status(unsafe {
            match which {
                0 => (f.enter_event_mode)(c),
                1 => (f.new_discrete_states)(c, flags.as_mut_ptr().cast()),
                2 => (f.enter_continuous_time_mode)(c),
                3 => (f.completed_integrator_step)(c, 1, &mut flags[0], &mut flags[1]),
                4 => (f.set_time)(c, 0.5),
                5 => (f.set_continuous_states)(c, x.as_ptr(), 1),
                6 => (f.get_derivatives)(c, x.as_mut_ptr(), 1),
                7 => (f.get_event_indicators)(c, x.as_mut_ptr(), 1),
                8 => (f.get_continuous_states)(c, x.as_mut_ptr(), 1),
                9 => (f.get_nominals_of_continuous_states)(c, x.as_mut_ptr(), 1),
                10 => {
                    let (known, unknown) = x.split_at_mut(2);
                    (f.get_directional_derivative)(
                        c,
                        vr.as_ptr(),
                        1,
                        vr.as_ptr(),
                        1,
                        known.as_ptr(),
                        unknown.as_mut_ptr(),
                    )
                }
                11 => (f.set_real_input_derivatives)(c, vr.as_ptr(), 1, order.as_ptr(), x.as_ptr()),
                12 => (f.get_real_output_derivatives)(
                    c,
                    vr.as_ptr(),
                    1,
                    order.as_ptr(),
                    x.as_mut_ptr(),
                ),
                _ => (f.cancel_step)(c),
            }
        }))
    }
}

/// The same instance calls through fmi-rs's safe wrappers.
struct Rs<'a>(fmu_tests::Instance<'a>);

/// The slice of `n` elements at `ptr` (empty for n = 0), or None for a null pointer.
///
/// # Safety
/// A non-null `ptr` points to `n` elements.
unsafe fn slice<'a, T>(ptr: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        Some(&[])
    } else if ptr.is_null() {
        None
    } else {
        // SAFETY: the caller's contract.
        Some(unsafe { std::slice::from_raw_parts(ptr, n) })
    }
}

/// # Safety
/// As [`slice`], writable.
unsafe fn slice_mut<'a, T>(ptr: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        Some(&mut [])
    } else if ptr.is_null() {
        None
    } else {
        // SAFETY: the caller's contract.
        Some(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
    }
}

fn kind_of(kind: c_int) -> Option<fmi2StatusKind> {
    match kind {
        0 => Some(fmi2StatusKind::DoStepStatus),
        1 => Some(fmi2StatusKind::PendingStatus),
        2 => Some(fmi2StatusKind::LastSuccessfulTime),
        3 => Some(fmi2StatusKind::Terminated),
        _ => None,
    }
}

impl Importer for Rs<'_> {
    fn log(&self) -> &Capture {
        &self.0.log
    }
    fn setup(&self, tol: Option<f64>, start: f64, stop: Option<f64>) -> Option<S> {
        Some(self.0.setupExperiment(tol, start, stop))
    }
    fn enter(&self) -> Option<S> {
        Some(self.0.enterInitializationMode())
    }
    fn exit(&self) -> Option<S> {
        Some(self.0.exitInitializationMode())
    }
    fn terminate(&self) -> Option<S> {
        Some(self.0.terminate())
    }
    fn reset(&self) -> Option<S> {
        Some(self.0.reset())
    }
    fn do_step(&self, t: f64, h: f64) -> Option<S> {
        Some(self.0.doStep(t, h, 1))
    }
    unsafe fn get_real(&self, vr: *const u32, n: usize, v: *mut f64) -> Option<S> {
        // SAFETY: the caller's contract.
        let (vr, v) = unsafe { (slice(vr, n)?, slice_mut(v, n)?) };
        Some(self.0.getReal(vr, v))
    }
    unsafe fn get_int(&self, vr: *const u32, n: usize, v: *mut c_int, boolean: bool) -> Option<S> {
        // SAFETY: the caller's contract.
        let (vr, v) = unsafe { (slice(vr, n)?, slice_mut(v, n)?) };
        Some(if boolean {
            self.0.getBoolean(vr, v)
        } else {
            self.0.getInteger(vr, v)
        })
    }
    unsafe fn set_real(&self, vr: *const u32, n: usize, v: *const f64) -> Option<S> {
        // SAFETY: the caller's contract.
        let (vr, v) = unsafe { (slice(vr, n)?, slice(v, n)?) };
        Some(self.0.setReal(vr, v))
    }
    unsafe fn set_int(
        &self,
        vr: *const u32,
        n: usize,
        v: *const c_int,
        boolean: bool,
    ) -> Option<S> {
        // SAFETY: the caller's contract.
        let (vr, v) = unsafe { (slice(vr, n)?, slice(v, n)?) };
        Some(if boolean {
            self.0.setBoolean(vr, v)
        } else {
            self.0.setInteger(vr, v)
        })
    }
    unsafe fn string(
        &self,
        _get: bool,
        _vr: *const u32,
        _n: usize,
        _v: *mut *const c_char,
    ) -> Option<S> {
        // fmi-rs's getString reads the returned pointers even when the call failed.
        None
    }
    unsafe fn get_state(&self, slot: *mut *mut c_void) -> Option<S> {
        Some(self.0.getFMUstate(slot))
    }
    fn set_state(&self, state: *mut c_void) -> Option<S> {
        Some(self.0.setFMUstate(state))
    }
    unsafe fn free_state(&self, slot: *mut *mut c_void) -> Option<S> {
        Some(self.0.freeFMUstate(slot))
    }
    unsafe fn state_size(&self, state: *mut c_void, size: *mut usize) -> Option<S> {
        // SAFETY: the caller's contract.
        let size = unsafe { size.as_mut()? };
        Some(self.0.serializedFMUstateSize(state, size))
    }
    unsafe fn serialize(&self, state: *mut c_void, bytes: *mut u8, size: usize) -> Option<S> {
        // SAFETY: the caller's contract.
        let bytes = unsafe { slice_mut(bytes, size)? };
        Some(self.0.serializeFMUstate(state, bytes))
    }
    unsafe fn deserialize(
        &self,
        bytes: *const u8,
        size: usize,
        slot: *mut *mut c_void,
    ) -> Option<S> {
        // SAFETY: the caller's contract.
        let bytes = unsafe { slice(bytes, size)? };
        Some(self.0.deSerializeFMUstate(bytes, slot))
    }
    unsafe fn status(&self, function: u8, kind: c_int, value: *mut c_void) -> Option<S> {
        let kind = kind_of(kind)?;
        if value.is_null() {
            return None;
        }
        // SAFETY: the caller's contract: `value` has room for any status type.
        unsafe {
            match function {
                1 => Some(self.0.getRealStatus(&kind, &mut *value.cast::<f64>())),
                2 => Some(self.0.getIntegerStatus(&kind, &mut *value.cast::<c_int>())),
                3 => Some(self.0.getBooleanStatus(&kind, &mut *value.cast::<c_int>())),
                4 => {
                    let mut text = String::new();
                    let s = self.0.getStringStatus(&kind, &mut text);
                    *value.cast::<*const c_char>() = c"".as_ptr();
                    Some(s)
                }
                _ => None,
            }
        }
    }
    unsafe fn debug_logging(
        &self,
        _on: bool,
        _n: usize,
        _categories: *const *const c_char,
    ) -> Option<S> {
        None
    }
    fn unsupported(&self, which: usize) -> Option<S> {
        match UNSUPPORTED[which] {
            "fmi2GetDirectionalDerivative" => {
                let mut dv = [0.0];
                Some(self.0.getDirectionalDerivative(&[0], &[0], &[1.0], &mut dv))
            }
            "fmi2CancelStep" => Some(self.0.cancelStep()),
            _ => None,
        }
    }
}

// ---------------------------------------------------------------------------------------
// The calls, as proptest draws them.

#[derive(Clone, Copy, Debug)]
enum RealArg {
    /// The variable's start value.
    Start,
    /// start × (1 + x) + x.
    Near(f64),
    Value(f64),
}

#[derive(Clone, Copy, Debug)]
enum IntArg {
    Start,
    Value(i32),
}

#[derive(Clone, Copy, Debug)]
struct ValueArg {
    real: RealArg,
    int: IntArg,
}

#[derive(Clone, Copy, Debug)]
enum Ref {
    /// The i-th variable of the type (modulo their number).
    Valid(usize),
    /// A value reference past the last one of the type.
    Past(u32),
    /// An exact value reference (expansions only).
    Vr(u32),
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Null {
    No,
    Vr,
    Value,
}

#[derive(Clone, Copy, Debug)]
enum TimeArg {
    /// The FMU's time.
    Current,
    /// The FMU's time plus k × 1e-12 × max(|time|, 1): inside the tolerance for |k| ≤ 1000.
    Near(i32),
    /// The FMU's time plus this.
    Off(f64),
    Value(f64),
}

#[derive(Clone, Copy, Debug)]
enum StepArg {
    /// 10^x.
    Small(f64),
    Value(f64),
    /// Exactly up to the stop time (or 1e-3 without one).
    ToStop,
}

#[derive(Clone, Copy, Debug)]
enum StopArg {
    /// start + this.
    After(f64),
    Value(f64),
    /// start − 1.
    Before,
}

/// Which FMU state pointer a call gets.
#[derive(Clone, Copy, Debug)]
enum StateArg {
    /// The i-th live state this instance handed out (a foreign pointer when there is none).
    Live(usize),
    /// A state freed before (never dereferenced; the allocator may have reused it).
    Freed(usize),
    /// A pointer to the test's own memory.
    Foreign,
    Null,
}

/// The `fmi2FMUstate*` slot of fmi2GetFMUstate / fmi2FreeFMUstate / deserialization.
#[derive(Clone, Copy, Debug)]
enum SlotArg {
    /// A slot holding this pointer.
    Holding(StateArg),
    /// The slot pointer itself is null.
    NullSlot,
}

#[derive(Clone, Copy, Debug)]
enum SizeArg {
    Exact,
    Larger(usize),
    Smaller(usize),
}

#[derive(Clone, Debug)]
enum Source {
    /// The instance's current state.
    Current,
    /// The serialization of a live state (the current one when there is none).
    Live(usize),
    /// A fresh instance's state.
    Fresh,
    /// A fresh state of another FMU of the project.
    Foreign(usize),
}

#[derive(Clone, Debug)]
enum Craft {
    Phase(u8),
    Time(f64),
    StartTime(f64),
    Stop(bool, f64),
    /// The i-th Real value (modulo their number).
    Real(usize, RealArg),
    Integer(usize, i32),
    /// One Real value more than the FMU has.
    ExtraReal,
    Guid(Vec<u8>),
}

#[derive(Clone, Debug)]
enum BlobArg {
    Genuine(Source),
    /// One byte XORed with a non-zero mask.
    Flip(Source, usize, u8),
    Truncate(Source, usize),
    Extend(Source, Vec<u8>),
    /// Bytes overwritten, then the checksum recomputed: well formed, garbage content.
    Reseal(Source, Vec<(usize, u8)>),
    /// One field changed, correctly encoded.
    Crafted(Source, Craft),
}

#[derive(Clone, Copy, Debug)]
enum Category {
    Known(usize),
    Unknown,
    Null,
}

const CATEGORIES: &[&str] = &[
    "logStatusWarning",
    "logStatusDiscard",
    "logStatusError",
    "logStatusFatal",
    "logAll",
];

#[derive(Clone, Debug)]
enum Action {
    Setup {
        tol: Option<f64>,
        start: f64,
        stop: Option<StopArg>,
    },
    EnterInit,
    ExitInit,
    Terminate,
    Reset,
    Get {
        ty: usize,
        refs: Vec<Ref>,
        null: Null,
    },
    Set {
        ty: usize,
        refs: Vec<(Ref, ValueArg)>,
        null: Null,
    },
    /// Every output of every type.
    Outputs,
    /// Every Real input.
    Inputs(Vec<RealArg>),
    Step {
        t: TimeArg,
        h: StepArg,
    },
    /// n steps of 1e-4 s from the current time.
    Run(u8),
    GetState(SlotArg),
    SetState(StateArg),
    FreeState(SlotArg),
    Size(StateArg, bool),
    Serialize(StateArg, SizeArg, bool),
    Deserialize(BlobArg, bool, bool),
    Status {
        function: u8,
        kind: c_int,
        null: bool,
    },
    Logging {
        on: bool,
        categories: Vec<Category>,
        null_list: bool,
    },
    Unsupported(usize),
    Strings {
        get: bool,
        n: usize,
        null_vr: bool,
        null_value: bool,
    },
}

fn special_real() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(1e300),
        Just(-1e300),
        Just(f64::MAX),
        Just(-f64::MAX),
        Just(1e30),
        Just(-1e30),
        Just(0.0),
        Just(-0.0),
        Just(5e-324),
        Just(1e-300),
        Just(-1.0),
    ]
}

fn real_arg() -> impl Strategy<Value = RealArg> {
    prop_oneof![
        6 => Just(RealArg::Start),
        6 => (-0.5f64..0.5).prop_map(RealArg::Near),
        2 => (-1e3f64..1e3).prop_map(RealArg::Value),
        3 => special_real().prop_map(RealArg::Value),
        1 => any::<f64>().prop_map(RealArg::Value),
    ]
}

fn int_arg() -> impl Strategy<Value = IntArg> {
    prop_oneof![
        4 => Just(IntArg::Start),
        4 => (-2i32..5).prop_map(IntArg::Value),
        1 => any::<i32>().prop_map(IntArg::Value),
    ]
}

fn value_arg() -> impl Strategy<Value = ValueArg> {
    (real_arg(), int_arg()).prop_map(|(real, int)| ValueArg { real, int })
}

fn ref_arg() -> impl Strategy<Value = Ref> {
    prop_oneof![
        10 => any::<usize>().prop_map(Ref::Valid),
        1 => (0u32..100).prop_map(Ref::Past),
        1 => Just(Ref::Vr(u32::MAX)),
    ]
}

fn null_arg() -> impl Strategy<Value = Null> {
    prop_oneof![12 => Just(Null::No), 1 => Just(Null::Vr), 1 => Just(Null::Value)]
}

fn state_arg() -> impl Strategy<Value = StateArg> {
    prop_oneof![
        6 => any::<usize>().prop_map(StateArg::Live),
        1 => any::<usize>().prop_map(StateArg::Freed),
        1 => Just(StateArg::Foreign),
        1 => Just(StateArg::Null),
    ]
}

fn slot_arg() -> impl Strategy<Value = SlotArg> {
    prop_oneof![8 => state_arg().prop_map(SlotArg::Holding), 1 => Just(SlotArg::NullSlot)]
}

fn source() -> impl Strategy<Value = Source> {
    prop_oneof![
        3 => Just(Source::Current),
        3 => any::<usize>().prop_map(Source::Live),
        1 => Just(Source::Fresh),
        1 => (0usize..2).prop_map(Source::Foreign),
    ]
}

fn craft() -> impl Strategy<Value = Craft> {
    prop_oneof![
        3 => (0u8..9).prop_map(Craft::Phase),
        1 => prop_oneof![special_real(), -10.0f64..10.0].prop_map(Craft::Time),
        1 => prop_oneof![special_real(), -10.0f64..10.0].prop_map(Craft::StartTime),
        1 => (any::<bool>(), prop_oneof![special_real(), -10.0f64..10.0])
            .prop_map(|(h, s)| Craft::Stop(h, s)),
        3 => (any::<usize>(), real_arg()).prop_map(|(i, x)| Craft::Real(i, x)),
        1 => (any::<usize>(), prop_oneof![-2i32..5, any::<i32>()])
            .prop_map(|(i, x)| Craft::Integer(i, x)),
        1 => Just(Craft::ExtraReal),
        1 => prop::collection::vec(any::<u8>(), 0..40).prop_map(Craft::Guid),
    ]
}

fn blob_arg() -> impl Strategy<Value = BlobArg> {
    prop_oneof![
        4 => source().prop_map(BlobArg::Genuine),
        2 => (source(), any::<usize>(), 1u8..=255).prop_map(|(s, i, m)| BlobArg::Flip(s, i, m)),
        1 => (source(), any::<usize>()).prop_map(|(s, n)| BlobArg::Truncate(s, n)),
        1 => (source(), prop::collection::vec(any::<u8>(), 1..8))
            .prop_map(|(s, b)| BlobArg::Extend(s, b)),
        2 => (source(), prop::collection::vec((any::<usize>(), any::<u8>()), 1..4))
            .prop_map(|(s, e)| BlobArg::Reseal(s, e)),
        3 => (source(), craft()).prop_map(|(s, c)| BlobArg::Crafted(s, c)),
    ]
}

fn action() -> impl Strategy<Value = Action> {
    let setup = (
        prop::option::of(prop_oneof![1e-6f64..1e-2, special_real()]),
        prop_oneof![
            4 => Just(0.0),
            2 => -10.0f64..10.0,
            1 => special_real(),
            1 => 1e6f64..1e9,
        ],
        prop::option::of(prop_oneof![
            3 => (0.0f64..1.0).prop_map(StopArg::After),
            1 => special_real().prop_map(StopArg::Value),
            1 => Just(StopArg::Before),
        ]),
    )
        .prop_map(|(tol, start, stop)| Action::Setup { tol, start, stop });
    let get = (
        0usize..3,
        prop::collection::vec(ref_arg(), 0..5),
        null_arg(),
    )
        .prop_map(|(ty, refs, null)| Action::Get { ty, refs, null });
    let set = (
        0usize..3,
        prop::collection::vec((ref_arg(), value_arg()), 0..4),
        null_arg(),
    )
        .prop_map(|(ty, refs, null)| Action::Set { ty, refs, null });
    let step = (
        prop_oneof![
            12 => Just(TimeArg::Current),
            1 => (-1000i32..1000).prop_map(TimeArg::Near),
            1 => prop_oneof![-1.0f64..1.0, 1e-12f64..1e-6].prop_map(TimeArg::Off),
            1 => special_real().prop_map(TimeArg::Value),
        ],
        prop_oneof![
            12 => (-7.0f64..-2.0).prop_map(StepArg::Small),
            1 => (0.01f64..0.2).prop_map(StepArg::Value),
            1 => Just(StepArg::ToStop),
            2 => prop_oneof![special_real(), Just(1e9)].prop_map(StepArg::Value),
        ],
    )
        .prop_map(|(t, h)| Action::Step { t, h });
    let status = (
        0u8..5,
        prop_oneof![4 => 0 as c_int..4, 1 => any::<c_int>()],
        prop::bool::weighted(0.1),
    )
        .prop_map(|(function, kind, null)| Action::Status {
            function,
            kind,
            null,
        });
    let logging = (
        any::<bool>(),
        prop::collection::vec(
            prop_oneof![
                6 => (0..CATEGORIES.len()).prop_map(Category::Known),
                1 => Just(Category::Unknown),
                1 => Just(Category::Null),
            ],
            0..4,
        ),
        prop::bool::weighted(0.1),
    )
        .prop_map(|(on, categories, null_list)| Action::Logging {
            on,
            categories,
            null_list,
        });
    let size = prop_oneof![
        4 => Just(SizeArg::Exact),
        1 => (1usize..17).prop_map(SizeArg::Larger),
        1 => (1usize..10).prop_map(SizeArg::Smaller),
    ];
    prop_oneof![
        3 => setup,
        3 => Just(Action::EnterInit),
        3 => Just(Action::ExitInit),
        1 => Just(Action::Terminate),
        1 => Just(Action::Reset),
        4 => get,
        4 => set,
        3 => Just(Action::Outputs),
        3 => prop::collection::vec(real_arg(), 6).prop_map(Action::Inputs),
        8 => step,
        3 => (1u8..40).prop_map(Action::Run),
        2 => slot_arg().prop_map(Action::GetState),
        2 => state_arg().prop_map(Action::SetState),
        2 => slot_arg().prop_map(Action::FreeState),
        1 => (state_arg(), prop::bool::weighted(0.1)).prop_map(|(s, n)| Action::Size(s, n)),
        1 => (state_arg(), size, prop::bool::weighted(0.1))
            .prop_map(|(s, z, n)| Action::Serialize(s, z, n)),
        3 => (blob_arg(), prop::bool::weighted(0.05), prop::bool::weighted(0.05))
            .prop_map(|(b, nb, ns)| Action::Deserialize(b, nb, ns)),
        2 => status,
        1 => logging,
        1 => (0..UNSUPPORTED.len()).prop_map(Action::Unsupported),
        1 => (any::<bool>(), 0usize..3, prop::bool::weighted(0.2), prop::bool::weighted(0.2))
            .prop_map(|(get, n, null_vr, null_value)| Action::Strings {
                get,
                n,
                null_vr,
                null_value
            }),
    ]
}

/// One case: the logging flag of fmi2Instantiate, whether to start with a plain
/// initialization, and the calls.
fn sequence() -> impl Strategy<Value = (bool, bool, Vec<Action>)> {
    (
        prop::bool::weighted(0.3),
        prop::bool::weighted(0.6),
        prop::collection::vec(action(), 1..48),
    )
}

// ---------------------------------------------------------------------------------------
// The model and the checks.

const READABLE: &[u8] = &[
    phase::INITIALIZATION_MODE,
    phase::STEP_COMPLETE,
    phase::STEP_FAILED,
    phase::TERMINATED,
    phase::ERROR,
];
const WRITABLE: &[u8] = &[
    phase::INSTANTIATED,
    phase::INITIALIZATION_MODE,
    phase::STEP_COMPLETE,
];
const STATUS_QUERY: &[u8] = &[phase::STEP_COMPLETE, phase::STEP_FAILED, phase::TERMINATED];
/// Phases where the layer computes outputs from the inputs when they are read.
const COMPUTING: &[u8] = &[
    phase::INITIALIZATION_MODE,
    phase::STEP_COMPLETE,
    phase::STEP_FAILED,
    phase::TERMINATED,
];

macro_rules! check {
    ($cond:expr, $($fmt:tt)*) => {
        if !$cond {
            return Err(TestCaseError::fail(format!($($fmt)*)));
        }
    };
}

/// A state the instance handed out and has not freed, with its content.
struct Held {
    ptr: *mut c_void,
    bytes: Vec<u8>,
    /// Restored from a re-sealed or crafted blob: its values may be anything.
    tainted: bool,
}

/// A call's status, the instance's state after it, and what it logged.
type Outcome = (S, Vec<u8>, Vec<Logged>);

/// What a run of sequences did.
#[derive(Clone, Debug, Default)]
struct Stats {
    sequences: u64,
    calls: u64,
    /// Per function: calls the model judged legal, and illegal.
    functions: std::collections::BTreeMap<&'static str, [u64; 2]>,
    /// Calls made in each life-cycle state (instantiated ... error).
    phases: [u64; 6],
    discards: u64,
    /// Legal reads refused because the model computed a NaN.
    nan_refusals: u64,
}

impl Stats {
    fn add(&mut self, other: &Stats) {
        self.sequences += other.sequences;
        self.calls += other.calls;
        for (f, [a, b]) in &other.functions {
            let e = self.functions.entry(f).or_default();
            e[0] += a;
            e[1] += b;
        }
        for (a, b) in self.phases.iter_mut().zip(other.phases) {
            *a += b;
        }
        self.discards += other.discards;
        self.nan_refusals += other.nan_refusals;
    }

    fn summary(&self) -> String {
        let (legal, illegal) = self
            .functions
            .values()
            .fold((0, 0), |(a, b), [x, y]| (a + x, b + y));
        let phases: Vec<String> = self
            .phases
            .iter()
            .enumerate()
            .map(|(p, n)| format!("{} {n}", phase::name(p as u8)))
            .collect();
        format!(
            "{} sequences, {} checked calls ({legal} legal, {illegal} illegal; {} functions; {} discarded steps, {} NaN refusals); calls by state: {}",
            self.sequences,
            self.calls,
            self.functions.len(),
            self.discards,
            self.nan_refusals,
            phases.join(", ")
        )
    }
}

/// How a call is expected to end.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Expect {
    /// fmi2Error, nothing changed.
    Refused,
    /// Any of the statuses the action allows.
    Legal,
}

impl From<bool> for Expect {
    fn from(legal: bool) -> Expect {
        if legal {
            Expect::Legal
        } else {
            Expect::Refused
        }
    }
}

struct Checker<'t, I: Importer> {
    t: &'t Target,
    inst: I,
    held: Vec<Held>,
    freed: Vec<*mut c_void>,
    tainted: bool,
    /// The layer's log categories (warning, discard, error, fatal, all).
    logging: [bool; 5],
    stats: Stats,
    /// Keeps the test's "foreign" memory alive.
    foreign: Box<[u64; 16]>,
}

fn set_all(on: bool) -> [bool; 5] {
    if on {
        [true; 5]
    } else {
        [false, true, true, true, false]
    }
}

fn finite_inputs(t: &Target, b: &Blob) -> bool {
    t.real_inputs
        .iter()
        .all(|&vr| b.values.reals[vr as usize].is_finite())
}

/// The values of the parameters and inputs, bit for bit.
fn fixed_part(t: &Target, b: &Blob) -> Vec<u64> {
    let keep = |v: &VarInfo| matches!(v.causality, Causality::Parameter | Causality::Input);
    let mut out = Vec::new();
    out.extend(
        t.vars[0]
            .iter()
            .filter(|v| keep(v))
            .map(|v| b.values.reals[v.vr as usize].to_bits()),
    );
    out.extend(
        t.vars[1]
            .iter()
            .filter(|v| keep(v))
            .map(|v| b.values.integers[v.vr as usize] as u32 as u64),
    );
    out.extend(
        t.vars[2]
            .iter()
            .filter(|v| keep(v))
            .map(|v| u64::from(b.values.booleans[v.vr as usize])),
    );
    out
}

fn tolerance(x: f64) -> f64 {
    1e-9 * x.abs().max(1.0)
}

impl<'t, I: Importer> Checker<'t, I> {
    fn new(t: &'t Target, inst: I, logging_on: bool) -> Self {
        Checker {
            t,
            inst,
            held: Vec::new(),
            freed: Vec::new(),
            tainted: false,
            logging: set_all(logging_on),
            stats: Stats::default(),
            foreign: Box::new([0; 16]),
        }
    }

    /// The instance's complete state, through the importer (getFMUstate, serialize, free).
    fn snapshot(&self) -> Vec<u8> {
        let mut state: *mut c_void = std::ptr::null_mut();
        // SAFETY: valid slot; the state is freed below.
        unsafe {
            assert_eq!(self.inst.get_state(&mut state), Some(S::Ok), "getFMUstate");
            let mut size = 0usize;
            assert_eq!(self.inst.state_size(state, &mut size), Some(S::Ok));
            let mut bytes = vec![0u8; size];
            assert_eq!(
                self.inst.serialize(state, bytes.as_mut_ptr(), size),
                Some(S::Ok)
            );
            assert_eq!(self.inst.free_state(&mut state), Some(S::Ok));
            bytes
        }
    }

    fn decode(&self, bytes: &[u8]) -> Result<Blob, TestCaseError> {
        let b = blob::parse(bytes)
            .ok_or_else(|| TestCaseError::fail("the FMU's own state does not decode"))?;
        check!(b.guid == self.t.guid, "the state carries another GUID");
        Ok(b)
    }

    fn foreign_ptr(&mut self) -> *mut c_void {
        self.foreign.as_mut_ptr().cast()
    }

    fn state_ptr(&mut self, arg: StateArg) -> *mut c_void {
        match arg {
            StateArg::Live(i) if !self.held.is_empty() => self.held[i % self.held.len()].ptr,
            StateArg::Freed(i) if !self.freed.is_empty() => self.freed[i % self.freed.len()],
            StateArg::Null => std::ptr::null_mut(),
            _ => self.foreign_ptr(),
        }
    }

    fn held_index(&self, ptr: *mut c_void) -> Option<usize> {
        (!ptr.is_null())
            .then(|| self.held.iter().position(|h| h.ptr == ptr))
            .flatten()
    }

    fn real_value(&self, vr: u32, arg: RealArg) -> f64 {
        let start = self.t.start.values.reals[vr as usize];
        if self.t.held[0].contains(&vr) {
            return start;
        }
        match arg {
            RealArg::Start => start,
            RealArg::Near(x) => start * (1.0 + x) + x,
            RealArg::Value(x) => x,
        }
    }

    fn int_value(&self, ty: usize, vr: u32, arg: IntArg) -> c_int {
        let fresh = &self.t.start;
        let arg = if self.t.held[ty].contains(&vr) {
            IntArg::Start
        } else {
            arg
        };
        match arg {
            IntArg::Start if ty == 1 => fresh.values.integers[vr as usize],
            IntArg::Start => c_int::from(fresh.values.booleans[vr as usize]),
            IntArg::Value(x) => x,
        }
    }

    fn vr_of(&self, ty: usize, r: Ref) -> u32 {
        match r {
            Ref::Valid(i) => self.t.vars[ty][i % self.t.vars[ty].len()].vr,
            Ref::Past(k) => self.t.counts[ty] as u32 + k,
            Ref::Vr(vr) => vr,
        }
    }

    /// The bytes of a blob source.
    fn source_bytes(&self, s: &Source, current: &[u8]) -> (Vec<u8>, bool) {
        match s {
            Source::Current => (current.to_vec(), self.tainted),
            Source::Live(i) if !self.held.is_empty() => {
                let h = &self.held[i % self.held.len()];
                (h.bytes.clone(), h.tainted)
            }
            Source::Live(_) => (current.to_vec(), self.tainted),
            Source::Fresh => (self.t.fresh.clone(), false),
            Source::Foreign(i) => (self.t.foreign[i % self.t.foreign.len()].clone(), false),
        }
    }

    /// Whether the FMU must accept these bytes as a state, and the content it then holds.
    fn judge_blob(&self, bytes: &[u8]) -> Option<Vec<u8>> {
        let mut b = blob::parse(bytes)?;
        if b.guid != self.t.guid
            || b.values.reals.len() != self.t.counts[0]
            || b.values.integers.len() != self.t.counts[1]
            || b.values.booleans.len() != self.t.counts[2]
            || b.phase > phase::ERROR
            || ![b.time, b.start_time, b.last_successful_time]
                .iter()
                .all(|x| x.is_finite())
        {
            return None;
        }
        if b.phase >= phase::STEP_COMPLETE && (self.t.configure)(&b.values).is_err() {
            return None;
        }
        if !b.has_stop {
            b.stop = 0.0;
        }
        Some(b.encode())
    }

    /// Runs `call` and checks the generic part of the contract; returns the status and the
    /// state afterwards (None when the importer cannot make the call).
    fn run(
        &mut self,
        function: &'static str,
        expect: Expect,
        before: &[u8],
        allowed: &[S],
        call: impl FnOnce(&mut Self) -> Option<S>,
    ) -> Result<Option<Outcome>, TestCaseError> {
        self.inst.log().take();
        let Some(s) = call(self) else {
            return Ok(None);
        };
        self.stats.calls += 1;
        self.stats.phases[usize::from(blob::phase_of(before).min(5))] += 1;
        self.stats.functions.entry(function).or_default()
            [usize::from(expect == Expect::Refused)] += 1;
        if s == S::Discard && function == "fmi2DoStep" {
            self.stats.discards += 1;
        }
        let messages = self.inst.log().take();
        let after = self.snapshot();
        if let Some(m) = messages
            .iter()
            .find(|m| robustness::is_internal_error(&m.message))
        {
            return Err(TestCaseError::fail(format!(
                "{function}: the FMU caught a panic: {}",
                m.message
            )));
        }
        if s == S::Error && self.logging[2] {
            check!(
                messages
                    .iter()
                    .any(|m| m.status == S::Error && m.message.contains(function)),
                "{function} returned fmi2Error without an error message naming it: {messages:#?}"
            );
        }
        match expect {
            Expect::Refused => {
                check!(
                    s == S::Error,
                    "{function}: an illegal call returned {s:?}, not fmi2Error ({messages:#?})"
                );
                check!(
                    after == before,
                    "{function}: a refused call changed the instance"
                );
            }
            Expect::Legal => {
                check!(
                    allowed.contains(&s),
                    "{function}: a legal call returned {s:?} (allowed {allowed:?}): {messages:#?}"
                );
            }
        }
        Ok(Some((s, after, messages)))
    }

    fn act(&mut self, a: &Action) -> Result<(), TestCaseError> {
        let before_bytes = self.snapshot();
        let before = self.decode(&before_bytes)?;
        let p = before.phase;
        match a {
            Action::Setup { tol, start, stop } => {
                let stop = stop.map(|s| match s {
                    StopArg::After(d) => start + d,
                    StopArg::Value(x) => x,
                    StopArg::Before => start - 1.0,
                });
                let legal = p == phase::INSTANTIATED
                    && start.is_finite()
                    && stop.is_none_or(|s| s.is_finite() && s >= *start);
                let expect = Expect::from(legal);
                if let Some((_, after, _)) = self.run(
                    "fmi2SetupExperiment",
                    expect,
                    &before_bytes,
                    &[S::Ok],
                    |c| c.inst.setup(*tol, *start, stop),
                )? && legal
                {
                    let mut predicted = before.clone();
                    predicted.time = *start;
                    predicted.start_time = *start;
                    predicted.last_successful_time = *start;
                    predicted.has_stop = stop.is_some();
                    predicted.stop = stop.unwrap_or(0.0);
                    check!(
                        after == predicted.encode(),
                        "fmi2SetupExperiment: not the predicted state"
                    );
                }
            }
            Action::EnterInit => {
                let legal = p == phase::INSTANTIATED;
                let expect = Expect::from(legal);
                if let Some((_, after, _)) = self.run(
                    "fmi2EnterInitializationMode",
                    expect,
                    &before_bytes,
                    &[S::Ok],
                    |c| c.inst.enter(),
                )? && legal
                {
                    let mut predicted = before.clone();
                    predicted.phase = phase::INITIALIZATION_MODE;
                    predicted.time = before.start_time;
                    check!(
                        after == predicted.encode(),
                        "fmi2EnterInitializationMode: not the predicted state"
                    );
                }
            }
            Action::ExitInit => {
                let configured = (self.t.configure)(&before.values);
                let legal = p == phase::INITIALIZATION_MODE && configured.is_ok();
                let expect = Expect::from(legal);
                if let Some((_, after, _)) = self.run(
                    "fmi2ExitInitializationMode",
                    expect,
                    &before_bytes,
                    &[S::Ok],
                    |c| c.inst.exit(),
                )? && legal
                {
                    let after = self.decode(&after)?;
                    check!(
                        after.phase == phase::STEP_COMPLETE && after.time == before.time,
                        "fmi2ExitInitializationMode: in {} at t = {}",
                        phase::name(after.phase),
                        after.time
                    );
                    check!(
                        fixed_part(self.t, &after) == fixed_part(self.t, &before),
                        "fmi2ExitInitializationMode changed a parameter or input"
                    );
                }
            }
            Action::Terminate => {
                let legal = matches!(p, phase::STEP_COMPLETE | phase::STEP_FAILED);
                let expect = Expect::from(legal);
                if let Some((_, after, _)) =
                    self.run("fmi2Terminate", expect, &before_bytes, &[S::Ok], |c| {
                        c.inst.terminate()
                    })?
                    && legal
                {
                    let mut predicted = before.clone();
                    predicted.phase = phase::TERMINATED;
                    check!(
                        after == predicted.encode(),
                        "fmi2Terminate: not the predicted state"
                    );
                }
            }
            Action::Reset => {
                if let Some((_, after, _)) =
                    self.run("fmi2Reset", Expect::Legal, &before_bytes, &[S::Ok], |c| {
                        c.inst.reset()
                    })?
                {
                    check!(after == self.t.fresh, "fmi2Reset: not a fresh instance");
                    self.tainted = false;
                }
            }
            Action::Get { ty, refs, null } => {
                let vrs: Vec<u32> = refs.iter().map(|&r| self.vr_of(*ty, r)).collect();
                self.get(*ty, &vrs, *null, &before_bytes, &before)?;
            }
            Action::Outputs => {
                for ty in 0..3 {
                    let vrs = self.t.outputs[ty].clone();
                    let before_bytes = self.snapshot();
                    let before = self.decode(&before_bytes)?;
                    self.get(ty, &vrs, Null::No, &before_bytes, &before)?;
                }
            }
            Action::Set { ty, refs, null } => {
                let mut vrs = Vec::new();
                let mut reals = Vec::new();
                let mut ints = Vec::new();
                for &(r, v) in refs {
                    let vr = self.vr_of(*ty, r);
                    vrs.push(vr);
                    let known = (vr as usize) < self.t.counts[*ty];
                    reals.push(if known && *ty == 0 {
                        self.real_value(vr, v.real)
                    } else {
                        0.5
                    });
                    ints.push(if known && *ty > 0 {
                        self.int_value(*ty, vr, v.int)
                    } else {
                        1
                    });
                }
                self.set(*ty, &vrs, &reals, &ints, *null, &before_bytes, &before)?;
            }
            Action::Inputs(values) => {
                let vrs = self.t.real_inputs.clone();
                let reals: Vec<f64> = vrs
                    .iter()
                    .zip(values.iter().cycle())
                    .map(|(&vr, &x)| self.real_value(vr, x))
                    .collect();
                let ints = vec![0; vrs.len()];
                self.set(0, &vrs, &reals, &ints, Null::No, &before_bytes, &before)?;
            }
            Action::Step { t, h } => {
                let time = before.time;
                let t = match *t {
                    TimeArg::Current => time,
                    TimeArg::Near(k) => time + f64::from(k) * 1e-12 * time.abs().max(1.0),
                    TimeArg::Off(d) => time + d,
                    TimeArg::Value(x) => x,
                };
                let h = match *h {
                    StepArg::Small(e) => 10f64.powf(e),
                    StepArg::Value(x) => x,
                    StepArg::ToStop => before.stop_time().map_or(1e-3, |s| s - time),
                };
                self.step(t, h, &before_bytes, &before)?;
            }
            Action::Run(n) => {
                for _ in 0..*n {
                    let before_bytes = self.snapshot();
                    let before = self.decode(&before_bytes)?;
                    let t = before.time;
                    self.step(t, 1e-4, &before_bytes, &before)?;
                }
            }
            Action::GetState(slot) => {
                let (mut holder, slot_ptr): (*mut c_void, bool) = match *slot {
                    SlotArg::Holding(s) => (self.state_ptr(s), true),
                    SlotArg::NullSlot => (std::ptr::null_mut(), false),
                };
                let existing = self.held_index(holder);
                let legal = slot_ptr && (holder.is_null() || existing.is_some());
                let expect = Expect::from(legal);
                let given = holder;
                if let Some((_, after, _)) =
                    self.run("fmi2GetFMUstate", expect, &before_bytes, &[S::Ok], |c| {
                        let slot: *mut *mut c_void = if slot_ptr {
                            &mut holder
                        } else {
                            std::ptr::null_mut()
                        };
                        // SAFETY: the slot is null or a valid local.
                        unsafe { c.inst.get_state(slot) }
                    })?
                {
                    check!(
                        after == before_bytes,
                        "fmi2GetFMUstate changed the instance"
                    );
                    if legal {
                        match existing {
                            Some(i) => {
                                check!(holder == given, "the state is updated in place");
                                self.held[i].bytes = before_bytes.clone();
                                self.held[i].tainted = self.tainted;
                            }
                            None => {
                                check!(!holder.is_null(), "fmi2GetFMUstate gave NULL");
                                check!(
                                    self.held_index(holder).is_none(),
                                    "fmi2GetFMUstate gave a live state's pointer"
                                );
                                self.freed.retain(|&p| p != holder);
                                self.held.push(Held {
                                    ptr: holder,
                                    bytes: before_bytes.clone(),
                                    tainted: self.tainted,
                                });
                            }
                        }
                    } else {
                        check!(
                            holder == given,
                            "a refused fmi2GetFMUstate changed the slot"
                        );
                    }
                }
            }
            Action::SetState(s) => {
                let ptr = self.state_ptr(*s);
                let index = self.held_index(ptr);
                let expect = if index.is_some() {
                    Expect::Legal
                } else {
                    Expect::Refused
                };
                if let Some((_, after, _)) =
                    self.run("fmi2SetFMUstate", expect, &before_bytes, &[S::Ok], |c| {
                        c.inst.set_state(ptr)
                    })?
                    && let Some(i) = index
                {
                    check!(
                        after == self.held[i].bytes,
                        "fmi2SetFMUstate: not the saved state"
                    );
                    self.tainted = self.held[i].tainted;
                }
            }
            Action::FreeState(slot) => {
                let (mut holder, slot_ptr) = match *slot {
                    SlotArg::Holding(s) => (self.state_ptr(s), true),
                    SlotArg::NullSlot => (std::ptr::null_mut(), false),
                };
                let index = self.held_index(holder);
                let legal = slot_ptr && (holder.is_null() || index.is_some());
                let expect = Expect::from(legal);
                let given = holder;
                if let Some((_, after, _)) =
                    self.run("fmi2FreeFMUstate", expect, &before_bytes, &[S::Ok], |c| {
                        let slot: *mut *mut c_void = if slot_ptr {
                            &mut holder
                        } else {
                            std::ptr::null_mut()
                        };
                        // SAFETY: the slot is null or a valid local.
                        unsafe { c.inst.free_state(slot) }
                    })?
                {
                    check!(
                        after == before_bytes,
                        "fmi2FreeFMUstate changed the instance"
                    );
                    if legal {
                        check!(holder.is_null(), "fmi2FreeFMUstate leaves NULL in the slot");
                        if let Some(i) = index {
                            let h = self.held.swap_remove(i);
                            self.freed.push(h.ptr);
                        }
                    } else {
                        check!(
                            holder == given,
                            "a refused fmi2FreeFMUstate changed the slot"
                        );
                    }
                }
            }
            Action::Size(s, null) => {
                let ptr = self.state_ptr(*s);
                let index = self.held_index(ptr);
                let legal = index.is_some() && !null;
                let expect = Expect::from(legal);
                let mut size = usize::MAX;
                if self
                    .run(
                        "fmi2SerializedFMUstateSize",
                        expect,
                        &before_bytes,
                        &[S::Ok],
                        |c| {
                            let out: *mut usize = if *null {
                                std::ptr::null_mut()
                            } else {
                                &mut size
                            };
                            // SAFETY: null or a valid local.
                            unsafe { c.inst.state_size(ptr, out) }
                        },
                    )?
                    .is_some()
                    && let Some(i) = index
                    && legal
                {
                    check!(
                        size == self.held[i].bytes.len(),
                        "fmi2SerializedFMUstateSize: {size}, the state has {} bytes",
                        self.held[i].bytes.len()
                    );
                }
            }
            Action::Serialize(s, size, null) => {
                let ptr = self.state_ptr(*s);
                let index = self.held_index(ptr);
                let needed = index.map_or(64, |i| self.held[i].bytes.len());
                let n = match *size {
                    SizeArg::Exact => needed,
                    SizeArg::Larger(k) => needed + k,
                    SizeArg::Smaller(k) => needed.saturating_sub(k),
                };
                let legal = index.is_some() && n >= needed && !null;
                let expect = Expect::from(legal);
                let mut buffer = vec![0xA5u8; n];
                if self
                    .run(
                        "fmi2SerializeFMUstate",
                        expect,
                        &before_bytes,
                        &[S::Ok],
                        |c| {
                            let out = if *null {
                                std::ptr::null_mut()
                            } else {
                                buffer.as_mut_ptr()
                            };
                            // SAFETY: null or n writable bytes.
                            unsafe { c.inst.serialize(ptr, out, n) }
                        },
                    )?
                    .is_some()
                    && let Some(i) = index
                    && legal
                {
                    check!(
                        buffer[..needed] == self.held[i].bytes[..]
                            && buffer[needed..].iter().all(|&b| b == 0xA5),
                        "fmi2SerializeFMUstate: not the state's bytes (or wrote past them)"
                    );
                }
            }
            Action::Deserialize(arg, null_bytes, null_slot) => {
                self.deserialize(arg, *null_bytes, *null_slot, &before_bytes)?;
            }
            Action::Status {
                function,
                kind,
                null,
            } => {
                let name = STATUS_FUNCTIONS[*function as usize];
                let queryable = STATUS_QUERY.contains(&p) && !null;
                let (legal, status) = match (*function, *kind) {
                    (2, _) => (false, S::Error),
                    (0, 0) => (queryable, S::Discard),
                    (1, 2) | (3, 3) => (queryable, S::Ok),
                    (4, 1) => (queryable, S::Discard),
                    _ => (false, S::Error),
                };
                let expect = Expect::from(legal);
                let mut value = [0u64; 2];
                if self
                    .run(name, expect, &before_bytes, &[status], |c| {
                        let out: *mut c_void = if *null {
                            std::ptr::null_mut()
                        } else {
                            value.as_mut_ptr().cast()
                        };
                        // SAFETY: null or 16 writable, aligned bytes.
                        unsafe { c.inst.status(*function, *kind, out) }
                    })?
                    .is_some()
                    && legal
                {
                    match function {
                        1 => check!(
                            f64::from_bits(value[0]) == before.last_successful_time,
                            "fmi2LastSuccessfulTime {} is not {}",
                            f64::from_bits(value[0]),
                            before.last_successful_time
                        ),
                        3 => {
                            let wants = before
                                .stop_time()
                                .is_some_and(|s| before.time >= s - tolerance(s));
                            let got = value[0] as u32 as c_int;
                            check!(
                                got == c_int::from(wants),
                                "fmi2Terminated {got}, expected {wants}"
                            );
                        }
                        _ => {}
                    }
                }
            }
            Action::Logging {
                on,
                categories,
                null_list,
            } => {
                let names: Vec<CString> = CATEGORIES
                    .iter()
                    .map(|n| CString::new(*n).expect("no NUL"))
                    .collect();
                let unknown = c"logNothing";
                let list: Vec<*const c_char> = categories
                    .iter()
                    .map(|c| match c {
                        Category::Known(i) => names[*i].as_ptr(),
                        Category::Unknown => unknown.as_ptr(),
                        Category::Null => std::ptr::null(),
                    })
                    .collect();
                let null_list = *null_list && !list.is_empty();
                let legal =
                    !null_list && categories.iter().all(|c| matches!(c, Category::Known(_)));
                let expect = Expect::from(legal);
                if self
                    .run(
                        "fmi2SetDebugLogging",
                        expect,
                        &before_bytes,
                        &[S::Ok],
                        |c| {
                            let ptr = if null_list {
                                std::ptr::null()
                            } else {
                                list.as_ptr()
                            };
                            // SAFETY: null or list.len() valid (or null) string pointers.
                            unsafe { c.inst.debug_logging(*on, list.len(), ptr) }
                        },
                    )?
                    .is_some()
                    && legal
                {
                    check!(
                        self.snapshot() == before_bytes,
                        "fmi2SetDebugLogging changed the instance"
                    );
                    if categories.is_empty() {
                        self.logging = set_all(*on);
                    } else {
                        for c in categories {
                            if let Category::Known(i) = c {
                                if *i == 4 {
                                    self.logging = [*on; 5];
                                } else {
                                    self.logging[*i] = *on;
                                }
                            }
                        }
                    }
                }
            }
            Action::Unsupported(which) => {
                let name = UNSUPPORTED[*which];
                // An FMU that interpolates its inputs takes the derivative (0 for its
                // first Real input, which changes nothing) where inputs can be set.
                if name == "fmi2SetRealInputDerivatives" && self.t.interpolates {
                    self.run(
                        name,
                        Expect::from(WRITABLE.contains(&p)),
                        &before_bytes,
                        &[S::Ok],
                        |c| c.inst.unsupported(*which),
                    )?;
                } else {
                    self.run(name, Expect::Refused, &before_bytes, &[], |c| {
                        c.inst.unsupported(*which)
                    })?;
                }
            }
            Action::Strings {
                get,
                n,
                null_vr,
                null_value,
            } => {
                let allowed = if *get { READABLE } else { WRITABLE };
                let legal = allowed.contains(&p) && *n == 0;
                let expect = Expect::from(legal);
                let vrs = [0u32, 1, 2];
                let text = c"x";
                let mut values: [*const c_char; 3] = [text.as_ptr(); 3];
                let name = if *get {
                    "fmi2GetString"
                } else {
                    "fmi2SetString"
                };
                self.run(name, expect, &before_bytes, &[S::Ok], |c| {
                    let vr = if *null_vr {
                        std::ptr::null()
                    } else {
                        vrs.as_ptr()
                    };
                    let v = if *null_value {
                        std::ptr::null_mut()
                    } else {
                        values.as_mut_ptr()
                    };
                    // SAFETY: null or arrays of 3 elements, n <= 2.
                    unsafe { c.inst.string(*get, vr, *n, v) }
                })?;
            }
        }
        Ok(())
    }

    fn get(
        &mut self,
        ty: usize,
        vrs: &[u32],
        null: Null,
        before_bytes: &[u8],
        before: &Blob,
    ) -> Result<(), TestCaseError> {
        let p = before.phase;
        let n = vrs.len();
        let known = vrs.iter().all(|&vr| self.t.var(ty, vr).is_some());
        let computes = vrs.iter().any(|&vr| self.t.is_result(ty, vr));
        let mut legal = READABLE.contains(&p) && (n == 0 || null == Null::No) && known;
        if legal && computes && COMPUTING.contains(&p) {
            legal = finite_inputs(self.t, before)
                && (p != phase::INITIALIZATION_MODE || (self.t.configure)(&before.values).is_ok());
        }
        let expect = Expect::from(legal);
        let name = ["fmi2GetReal", "fmi2GetInteger", "fmi2GetBoolean"][ty];
        let mut reals = vec![f64::from_bits(0x7ff4_dead_beef_0000); n];
        let mut ints: Vec<c_int> = vec![-77; n];
        let allowed: &[S] = if computes {
            &[S::Ok, S::Warning, S::Error]
        } else {
            &[S::Ok]
        };
        let Some((s, after_bytes, messages)) =
            self.run(name, expect, before_bytes, allowed, |c| {
                let vr = if null == Null::Vr {
                    std::ptr::null()
                } else {
                    vrs.as_ptr()
                };
                // SAFETY: null or arrays of n elements.
                unsafe {
                    if ty == 0 {
                        let v = if null == Null::Value {
                            std::ptr::null_mut()
                        } else {
                            reals.as_mut_ptr()
                        };
                        c.inst.get_real(vr, n, v)
                    } else {
                        let v = if null == Null::Value {
                            std::ptr::null_mut()
                        } else {
                            ints.as_mut_ptr()
                        };
                        c.inst.get_int(vr, n, v, ty == 2)
                    }
                }
            })?
        else {
            return Ok(());
        };
        if !legal {
            return Ok(());
        }
        if s == S::Error {
            // The model cannot compute the outputs from these (finite) values: refused,
            // and nothing changed either.
            check!(
                !self.logging[2] || messages.iter().any(|m| m.message.contains("is NaN at t =")),
                "{name}: a legal read failed: {messages:#?}"
            );
            // Outside initialization the outputs the refresh wrote stay behind, stale: they
            // are never handed out (every read computes them again). Nothing else changes.
            let mut after = self.decode(&after_bytes)?;
            if before.phase != phase::INITIALIZATION_MODE {
                for &vr in &self.t.outputs[0] {
                    after.values.reals[vr as usize] = before.values.reals[vr as usize];
                }
                for &vr in &self.t.outputs[1] {
                    after.values.integers[vr as usize] = before.values.integers[vr as usize];
                }
                for &vr in &self.t.outputs[2] {
                    after.values.booleans[vr as usize] = before.values.booleans[vr as usize];
                }
            }
            check!(
                after.encode() == before_bytes,
                "{name}: a refused read changed the instance"
            );
            self.stats.nan_refusals += 1;
            return Ok(());
        }
        let after = self.decode(&after_bytes)?;
        check!(
            after.phase == before.phase && after.time == before.time,
            "{name} changed the life-cycle state or the time"
        );
        check!(
            fixed_part(self.t, &after) == fixed_part(self.t, before),
            "{name} changed a parameter or input"
        );
        for (i, &vr) in vrs.iter().enumerate() {
            let slot = vr as usize;
            match ty {
                0 => {
                    let stored = after.values.reals[slot];
                    check!(
                        reals[i].to_bits() == stored.to_bits(),
                        "{name}: vr {vr} read {} but the FMU holds {stored}",
                        reals[i]
                    );
                    if self.t.is_result(0, vr) && !self.tainted && p != phase::ERROR {
                        check!(
                            !reals[i].is_nan(),
                            "{name}: output `{}` is NaN (inputs finite)",
                            self.t.var(0, vr).map_or("?", |v| v.name.as_str())
                        );
                    }
                }
                1 => check!(
                    ints[i] == after.values.integers[slot],
                    "{name}: vr {vr} read {}",
                    ints[i]
                ),
                _ => check!(
                    ints[i] == c_int::from(after.values.booleans[slot]),
                    "{name}: vr {vr} read {} (fmi2True is 1)",
                    ints[i]
                ),
            }
        }
        Ok(())
    }

    #[allow(clippy::too_many_arguments)]
    fn set(
        &mut self,
        ty: usize,
        vrs: &[u32],
        reals: &[f64],
        ints: &[c_int],
        null: Null,
        before_bytes: &[u8],
        before: &Blob,
    ) -> Result<(), TestCaseError> {
        let p = before.phase;
        let n = vrs.len();
        let mut legal = WRITABLE.contains(&p) && (n == 0 || null == Null::No);
        let mut tunable = false;
        for (i, &vr) in vrs.iter().enumerate() {
            match self.t.var(ty, vr) {
                None => legal = false,
                Some(v) => match v.causality {
                    // A finite Real outside its declared bounds is refused when set (a
                    // NaN or an infinity where it is used).
                    Causality::Input if ty == 0 => {
                        let x = reals[i];
                        if x.is_finite() && !(v.bounds.0..=v.bounds.1).contains(&x) {
                            legal = false;
                        }
                    }
                    Causality::Input => {}
                    Causality::Parameter => match v.variability {
                        Variability::Constant => legal = false,
                        Variability::Fixed if p == phase::STEP_COMPLETE => legal = false,
                        Variability::Tunable => tunable = true,
                        _ => {}
                    },
                    _ => legal = false,
                },
            }
        }
        let mut predicted = before.clone();
        for (i, &vr) in vrs.iter().enumerate() {
            let slot = vr as usize;
            if slot < self.t.counts[ty] {
                match ty {
                    0 => predicted.values.reals[slot] = reals[i],
                    1 => predicted.values.integers[slot] = ints[i],
                    _ => predicted.values.booleans[slot] = ints[i] != 0,
                }
            }
        }
        if legal && tunable && p == phase::STEP_COMPLETE {
            legal = (self.t.configure)(&predicted.values).is_ok();
        }
        let expect = Expect::from(legal);
        let name = ["fmi2SetReal", "fmi2SetInteger", "fmi2SetBoolean"][ty];
        if let Some((_, after, _)) = self.run(name, expect, before_bytes, &[S::Ok], |c| {
            let vr = if null == Null::Vr {
                std::ptr::null()
            } else {
                vrs.as_ptr()
            };
            // SAFETY: null or arrays of n elements.
            unsafe {
                if ty == 0 {
                    let v = if null == Null::Value {
                        std::ptr::null()
                    } else {
                        reals.as_ptr()
                    };
                    c.inst.set_real(vr, n, v)
                } else {
                    let v = if null == Null::Value {
                        std::ptr::null()
                    } else {
                        ints.as_ptr()
                    };
                    c.inst.set_int(vr, n, v, ty == 2)
                }
            }
        })? && legal
        {
            check!(
                after == predicted.encode(),
                "{name}: the instance does not hold exactly the values set"
            );
        }
        Ok(())
    }

    fn step(
        &mut self,
        t: f64,
        h: f64,
        before_bytes: &[u8],
        before: &Blob,
    ) -> Result<(), TestCaseError> {
        let time = before.time;
        let mut legal = before.phase == phase::STEP_COMPLETE
            && h.is_finite()
            && h > 0.0
            && t.is_finite()
            && (t - time).abs() <= tolerance(time)
            && finite_inputs(self.t, before);
        if legal {
            let max = (self.t.configure)(&before.values).map_err(|e| {
                TestCaseError::fail(format!("a stepping instance does not configure: {e}"))
            })?;
            // As the layer compares: a NaN stop time (only in a crafted state) stops nothing.
            legal = h <= max
                && before.stop_time().is_none_or(|s| {
                    (t + h).partial_cmp(&(s + tolerance(s))) != Some(std::cmp::Ordering::Greater)
                });
        }
        let expect = Expect::from(legal);
        if let Some((s, after_bytes, _)) = self.run(
            "fmi2DoStep",
            expect,
            before_bytes,
            &[S::Ok, S::Warning, S::Discard],
            |c| c.inst.do_step(t, h),
        )? && legal
        {
            let after = self.decode(&after_bytes)?;
            if s == S::Discard {
                let mut predicted = before.clone();
                predicted.phase = phase::STEP_FAILED;
                check!(
                    after_bytes == predicted.encode(),
                    "a discarded step changed more than the life-cycle state"
                );
            } else {
                check!(
                    after.phase == phase::STEP_COMPLETE
                        && after.time == t + h
                        && after.last_successful_time == t + h,
                    "fmi2DoStep({t}, {h}): at t = {} (last successful {}), expected {}",
                    after.time,
                    after.last_successful_time,
                    t + h
                );
                check!(
                    fixed_part(self.t, &after) == fixed_part(self.t, before),
                    "fmi2DoStep changed a parameter or input"
                );
            }
        }
        Ok(())
    }

    fn deserialize(
        &mut self,
        arg: &BlobArg,
        null_bytes: bool,
        null_slot: bool,
        before_bytes: &[u8],
    ) -> Result<(), TestCaseError> {
        let (bytes, tainted, crafted) = match arg {
            BlobArg::Genuine(s) => {
                let (b, t) = self.source_bytes(s, before_bytes);
                (b, t, false)
            }
            BlobArg::Flip(s, i, mask) => {
                let (mut b, t) = self.source_bytes(s, before_bytes);
                let i = i % b.len();
                b[i] ^= mask;
                (b, t, false)
            }
            BlobArg::Truncate(s, n) => {
                let (mut b, t) = self.source_bytes(s, before_bytes);
                b.truncate(n % b.len());
                (b, t, false)
            }
            BlobArg::Extend(s, extra) => {
                let (mut b, t) = self.source_bytes(s, before_bytes);
                b.extend_from_slice(extra);
                (b, t, false)
            }
            BlobArg::Reseal(s, edits) => {
                let (mut b, _) = self.source_bytes(s, before_bytes);
                let body = b.len() - 32;
                for &(i, x) in edits {
                    b[i % body] = x;
                }
                (blob::reseal(&b), true, true)
            }
            BlobArg::Crafted(s, craft) => {
                let (b, _) = self.source_bytes(s, before_bytes);
                let mut d = blob::parse(&b).expect("a genuine state");
                match craft {
                    Craft::Phase(p) => d.phase = *p,
                    Craft::Time(x) => d.time = *x,
                    Craft::StartTime(x) => d.start_time = *x,
                    Craft::Stop(has, x) => {
                        d.has_stop = *has;
                        d.stop = *x;
                    }
                    Craft::Real(i, x) => {
                        let n = d.values.reals.len();
                        let vr = (i % n) as u32;
                        // (The source may be another model's state.)
                        let start = self
                            .t
                            .start
                            .values
                            .reals
                            .get(vr as usize)
                            .copied()
                            .unwrap_or(0.0);
                        d.values.reals[vr as usize] = match *x {
                            _ if self.t.held[0].contains(&vr) => d.values.reals[vr as usize],
                            RealArg::Start => start,
                            RealArg::Near(e) => start * (1.0 + e) + e,
                            RealArg::Value(v) => v,
                        };
                    }
                    Craft::Integer(i, x) => {
                        let n = d.values.integers.len();
                        if n > 0 && !self.t.held[1].contains(&((i % n) as u32)) {
                            d.values.integers[i % n] = *x;
                        }
                    }
                    Craft::ExtraReal => d.values.reals.push(0.0),
                    Craft::Guid(g) => d.guid = g.clone(),
                }
                (d.encode(), true, true)
            }
        };
        let judged = if null_bytes && !bytes.is_empty() {
            None
        } else {
            self.judge_blob(&bytes)
        };
        let legal = judged.is_some() && !null_slot;
        if !crafted {
            // Flipped, truncated or extended bytes never pass the checksum.
            let genuine = matches!(arg, BlobArg::Genuine(_));
            check!(
                genuine || judged.is_none(),
                "a corrupted blob passes the checksum"
            );
        }
        let expect = Expect::from(legal);
        let mut holder: *mut c_void = std::ptr::null_mut();
        if self
            .run(
                "fmi2DeSerializeFMUstate",
                expect,
                before_bytes,
                &[S::Ok],
                |c| {
                    let ptr = if null_bytes {
                        std::ptr::null()
                    } else {
                        bytes.as_ptr()
                    };
                    let slot: *mut *mut c_void = if null_slot {
                        std::ptr::null_mut()
                    } else {
                        &mut holder
                    };
                    // SAFETY: null or the blob's bytes; null or a valid local slot.
                    unsafe { c.inst.deserialize(ptr, bytes.len(), slot) }
                },
            )?
            .is_some()
        {
            if let Some(content) = judged
                && legal
            {
                check!(
                    !holder.is_null() && self.held_index(holder).is_none(),
                    "fmi2DeSerializeFMUstate: no new state"
                );
                // SAFETY: a live state of this instance; serialized through the importer.
                let stored = unsafe {
                    let mut size = 0usize;
                    assert_eq!(self.inst.state_size(holder, &mut size), Some(S::Ok));
                    let mut out = vec![0u8; size];
                    assert_eq!(
                        self.inst.serialize(holder, out.as_mut_ptr(), size),
                        Some(S::Ok)
                    );
                    out
                };
                check!(
                    stored == content,
                    "the deserialized state does not serialize back to its content"
                );
                self.freed.retain(|&p| p != holder);
                self.held.push(Held {
                    ptr: holder,
                    bytes: stored,
                    tainted,
                });
            } else {
                check!(
                    holder.is_null(),
                    "a refused deserialization handed out a state"
                );
            }
        }
        Ok(())
    }

    /// Frees what the instance handed out (the instance itself is freed on drop).
    fn finish(mut self) -> Stats {
        for h in std::mem::take(&mut self.held) {
            let mut ptr = h.ptr;
            // SAFETY: a live state of this instance.
            let s = unsafe { self.inst.free_state(&mut ptr) };
            assert_eq!(s, Some(S::Ok));
        }
        self.stats
    }
}

// ---------------------------------------------------------------------------------------
// Running.

#[derive(Clone, Copy, Debug, PartialEq)]
enum Via {
    Raw,
    FmiRs,
}

/// The FMU under test, its library loaded once.
struct Bench {
    target: Target,
    lib: RawLib,
}

impl Bench {
    fn new(id: &'static str) -> Bench {
        let target = Target::new(id);
        let lib = RawLib::load(&target.fmu);
        Bench { target, lib }
    }

    /// One sequence on a fresh instance; returns the calls made.
    fn case(&self, via: Via, seq: &(bool, bool, Vec<Action>)) -> Result<Stats, TestCaseError> {
        let (logging_on, init, actions) = seq;
        let mut all: Vec<Action> = Vec::new();
        if *init {
            all.extend([
                Action::Setup {
                    tol: None,
                    start: 0.0,
                    stop: None,
                },
                Action::EnterInit,
                Action::ExitInit,
            ]);
        }
        all.extend(actions.iter().cloned());
        match via {
            Via::Raw => {
                let inst = self.lib.instantiate_with(
                    Some("fuzz"),
                    FMI2_CO_SIMULATION,
                    Some(self.target.fmu.guid()),
                    None,
                    *logging_on,
                );
                check!(!inst.c.is_null(), "fmi2Instantiate failed");
                drive(Checker::new(&self.target, Raw(inst), *logging_on), &all)
            }
            Via::FmiRs => {
                let inst = self
                    .target
                    .fmu
                    .try_instantiate("fuzz", self.target.fmu.guid(), *logging_on)
                    .map_err(|log| TestCaseError::fail(format!("instantiate: {log:?}")))?;
                drive(Checker::new(&self.target, Rs(inst), *logging_on), &all)
            }
        }
    }

    /// Runs `cases` sequences with the seed; Ok(calls) or the minimal failing sequence.
    fn fuzz(&self, via: Via, cases: u32, seed: u64) -> Result<Stats, String> {
        let mut runner = TestRunner::new(Config {
            cases,
            failure_persistence: None,
            rng_seed: RngSeed::Fixed(seed),
            max_shrink_iters: 2048,
            ..Config::default()
        });
        let stats = std::cell::RefCell::new(Stats::default());
        runner
            .run(&sequence(), |seq| {
                let case = self.case(via, &seq)?;
                stats.borrow_mut().add(&case);
                Ok(())
            })
            .map_err(|e| format!("{} through {via:?}, seed {seed}: {e}", self.target.id))?;
        Ok(stats.into_inner())
    }
}

fn drive<I: Importer>(
    mut checker: Checker<'_, I>,
    actions: &[Action],
) -> Result<Stats, TestCaseError> {
    for (i, a) in actions.iter().enumerate() {
        checker
            .act(a)
            .map_err(|e| TestCaseError::fail(format!("call {i} ({a:?}): {e}")))?;
    }
    let mut stats = checker.finish();
    stats.sequences = 1;
    Ok(stats)
}

fn cases() -> u32 {
    std::env::var("FMI_FUZZ_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(2000)
}

fn bounded(id: &'static str, via: Via) {
    let bench = Bench::new(id);
    let started = Instant::now();
    let cases = cases();
    match bench.fuzz(via, cases, 0x5eed_0000 + id.len() as u64) {
        Ok(stats) => println!(
            "{id} through {via:?} in {:.1} s: {}",
            started.elapsed().as_secs_f64(),
            stats.summary()
        ),
        Err(e) => panic!("{e}"),
    }
}

/// The ids of every FMU of the registry, test-only ones included: one registry entry puts
/// an FMU under the fuzzer.
fn registered() -> impl Iterator<Item = &'static str> {
    fmu_tests::FMUS.iter().map(|e| e.model_identifier())
}

#[test]
fn every_registered_fmu_through_the_c_abi() {
    for id in registered() {
        bounded(id, Via::Raw);
    }
}

#[test]
fn every_registered_fmu_through_fmi_rs() {
    for id in registered() {
        bounded(id, Via::FmiRs);
    }
}

/// FMI_FUZZ_SECONDS=N: all FMUs through both importers, fresh seeds, for N seconds.
#[test]
fn long_run() {
    let Some(seconds) = std::env::var("FMI_FUZZ_SECONDS")
        .ok()
        .and_then(|s| s.parse::<f64>().ok())
    else {
        println!("long run skipped (set FMI_FUZZ_SECONDS=N to fuzz for N seconds)");
        return;
    };
    let benches: Vec<Bench> = registered().map(Bench::new).collect();
    let base = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(1, |d| d.as_nanos() as u64);
    let started = Instant::now();
    let deadline = started + Duration::from_secs_f64(seconds);
    let mut total = Stats::default();
    let mut per = vec![[0u64; 2]; benches.len()];
    let mut round = 0u64;
    while Instant::now() < deadline {
        for (b, bench) in benches.iter().enumerate() {
            for (v, via) in [Via::Raw, Via::FmiRs].into_iter().enumerate() {
                let seed = base.wrapping_add(round);
                round += 1;
                match bench.fuzz(via, 32, seed) {
                    Ok(stats) => {
                        per[b][v] += stats.sequences;
                        total.add(&stats);
                    }
                    Err(e) => panic!("after {} sequences without failure: {e}", total.sequences),
                }
            }
        }
    }
    println!(
        "fuzz long run, {:.0} s, no failure: {}",
        started.elapsed().as_secs_f64(),
        total.summary()
    );
    let per: Vec<String> = registered()
        .zip(&per)
        .map(|(id, n)| format!("{id} {n:?}"))
        .collect();
    println!("  sequences (raw C ABI, fmi-rs): {}", per.join(", "));
    for (f, [legal, illegal]) in &total.functions {
        println!("  {f:<30} {legal:>10} legal {illegal:>10} illegal");
    }
}
