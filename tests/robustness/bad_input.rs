//! The rows of docs/bad-input.md that the colleague's integration tests (tests/*.rs) and
//! the master's tests (study/cosim/tests/*.rs) do not already check: every call in every state
//! of the FMI 2.0 Co-Simulation state machine, a null pointer in every pointer argument,
//! accessors of the wrong type, huge and non-finite inputs and parameters, the extreme
//! step sizes, the tolerance of the communication point, parameters in each state, GUIDs,
//! instance names and resource locations, well-formed FMU states with bad content, the
//! singular arm and a tip far inside the wall, and the master's own checks of its options.
//!
//! None of them may end in a crash, an abort, a hang or a NaN output.

use cosim_engine::algorithm::RunOptions;
use cosim_engine::observer::CsvFile;
use cosim_engine::system::Assignment;
use cosim_engine::system::System;
use fmi_rs::model_description::fmi2::{Causality, Variability};
use fmu_tests::raw::{FMI2_CO_SIMULATION, RawInstance, RawLib, status};
use fmu_tests::{Fmu, Logged, Ty, assert_logged, assert_refused, fmi2Status, real_start, ty};
use robustness::blob::{self, phase};
use robustness::{raw_restore, raw_state};
use std::ffi::{c_char, c_int, c_void};
use std::time::{Duration, Instant};

type S = fmi2Status;

fn fault_fmu() -> Fmu {
    robustness::open_fmu(&robustness::package::fault_fmu(), "fault")
}

/// Sets Real `name` on a raw instance.
fn raw_set_real(inst: &RawInstance<'_>, fmu: &Fmu, name: &str, x: f64) -> S {
    let vr = [fmu.vr(name)];
    // SAFETY: a live component; arrays of one element.
    status(unsafe { (inst.f().set_real)(inst.c, vr.as_ptr(), 1, &x) })
}

fn raw_set_integer(inst: &RawInstance<'_>, fmu: &Fmu, name: &str, x: c_int) -> S {
    let vr = [fmu.vr(name)];
    // SAFETY: a live component; arrays of one element.
    status(unsafe { (inst.f().set_integer)(inst.c, vr.as_ptr(), 1, &x) })
}

fn raw_step(inst: &RawInstance<'_>, t: f64, h: f64) -> S {
    // SAFETY: a live component.
    status(unsafe { (inst.f().do_step)(inst.c, t, h, 1) })
}

// ---------------------------------------------------------------------------------------
// The state machine.

/// What a probe call may use.
struct Ctx<'a, 'b> {
    inst: &'a RawInstance<'b>,
    time: f64,
    output: u32,
    input: u32,
}

struct Probe {
    function: &'static str,
    /// The states where FMI 2.0 (and these FMUs) allow the call; empty: never.
    allowed: &'static [u8],
    call: fn(&Ctx<'_, '_>) -> c_int,
}

impl Probe {
    /// The states where `fmu` allows the call: input derivatives are set where inputs are
    /// (FMI 2.0 §4.2.1) by an FMU that can interpolate its inputs, never by the others.
    fn allowed_for(&self, fmu: &Fmu) -> &'static [u8] {
        if self.function == "fmi2SetRealInputDerivatives" && interpolates(fmu) {
            &[IS, IN, SC]
        } else {
            self.allowed
        }
    }
}

/// Whether `fmu` declares canInterpolateInputs.
fn interpolates(fmu: &Fmu) -> bool {
    fmu.md
        .coSimulation
        .as_ref()
        .is_some_and(|cs| cs.canInterpolateInputs)
}

use phase::{
    ERROR as ER, INITIALIZATION_MODE as IN, INSTANTIATED as IS, STEP_COMPLETE as SC,
    STEP_FAILED as SF, TERMINATED as TE,
};
const ALL: &[u8] = &[IS, IN, SC, SF, TE, ER];
const READ: &[u8] = &[IN, SC, SF, TE, ER];
const WRITE: &[u8] = &[IS, IN, SC];
const QUERY: &[u8] = &[SC, SF, TE];

/// Every function of the FMI 2.0 CS interface, called with valid arguments.
fn probes() -> Vec<Probe> {
    // SAFETY (every call below): a live component; valid, sized arrays and out-pointers.
    vec![
        Probe {
            function: "fmi2SetupExperiment",
            allowed: &[IS],
            call: |c| unsafe { (c.inst.f().setup_experiment)(c.inst.c, 0, 0.0, c.time, 0, 0.0) },
        },
        Probe {
            function: "fmi2EnterInitializationMode",
            allowed: &[IS],
            call: |c| unsafe { (c.inst.f().enter_initialization_mode)(c.inst.c) },
        },
        Probe {
            function: "fmi2ExitInitializationMode",
            allowed: &[IN],
            call: |c| unsafe { (c.inst.f().exit_initialization_mode)(c.inst.c) },
        },
        Probe {
            function: "fmi2DoStep",
            allowed: &[SC],
            call: |c| unsafe { (c.inst.f().do_step)(c.inst.c, c.time, 1e-4, 1) },
        },
        Probe {
            function: "fmi2Terminate",
            allowed: &[SC, SF],
            call: |c| unsafe { (c.inst.f().terminate)(c.inst.c) },
        },
        Probe {
            function: "fmi2Reset",
            allowed: ALL,
            call: |c| unsafe { (c.inst.f().reset)(c.inst.c) },
        },
        Probe {
            function: "fmi2GetReal",
            allowed: READ,
            call: |c| unsafe {
                let mut v = [0.0];
                (c.inst.f().get_real)(c.inst.c, &c.output, 1, v.as_mut_ptr())
            },
        },
        Probe {
            function: "fmi2GetInteger",
            allowed: READ,
            call: |c| unsafe {
                let mut v = [0];
                (c.inst.f().get_integer)(c.inst.c, &0, 1, v.as_mut_ptr())
            },
        },
        Probe {
            function: "fmi2GetBoolean",
            allowed: READ,
            call: |c| unsafe {
                let mut v = [0];
                (c.inst.f().get_boolean)(c.inst.c, &0, 1, v.as_mut_ptr())
            },
        },
        Probe {
            function: "fmi2GetString",
            allowed: READ,
            call: |c| unsafe {
                (c.inst.f().get_string)(c.inst.c, std::ptr::null(), 0, std::ptr::null_mut())
            },
        },
        Probe {
            function: "fmi2SetReal",
            allowed: WRITE,
            call: |c| unsafe { (c.inst.f().set_real)(c.inst.c, &c.input, 1, &0.01) },
        },
        Probe {
            function: "fmi2SetInteger",
            allowed: WRITE,
            call: |c| unsafe {
                (c.inst.f().set_integer)(c.inst.c, std::ptr::null(), 0, std::ptr::null())
            },
        },
        Probe {
            function: "fmi2SetBoolean",
            allowed: WRITE,
            call: |c| unsafe {
                (c.inst.f().set_boolean)(c.inst.c, std::ptr::null(), 0, std::ptr::null())
            },
        },
        Probe {
            function: "fmi2SetString",
            allowed: WRITE,
            call: |c| unsafe {
                (c.inst.f().set_string)(c.inst.c, std::ptr::null(), 0, std::ptr::null())
            },
        },
        Probe {
            function: "fmi2GetFMUstate",
            allowed: ALL,
            call: |c| unsafe {
                let mut s = std::ptr::null_mut();
                let r = (c.inst.f().get_fmu_state)(c.inst.c, &mut s);
                (c.inst.f().free_fmu_state)(c.inst.c, &mut s);
                r
            },
        },
        Probe {
            function: "fmi2SetFMUstate",
            allowed: ALL,
            call: |c| unsafe {
                let mut s = std::ptr::null_mut();
                (c.inst.f().get_fmu_state)(c.inst.c, &mut s);
                let r = (c.inst.f().set_fmu_state)(c.inst.c, s);
                (c.inst.f().free_fmu_state)(c.inst.c, &mut s);
                r
            },
        },
        Probe {
            function: "fmi2FreeFMUstate",
            allowed: ALL,
            call: |c| unsafe {
                let mut s = std::ptr::null_mut();
                (c.inst.f().get_fmu_state)(c.inst.c, &mut s);
                (c.inst.f().free_fmu_state)(c.inst.c, &mut s)
            },
        },
        Probe {
            function: "fmi2SerializeFMUstate",
            allowed: ALL,
            call: |c| unsafe {
                let f = c.inst.f();
                let mut s = std::ptr::null_mut();
                (f.get_fmu_state)(c.inst.c, &mut s);
                let mut size = 0;
                let a = (f.serialized_fmu_state_size)(c.inst.c, s, &mut size);
                let mut bytes = vec![0u8; size];
                let b = (f.serialize_fmu_state)(c.inst.c, s, bytes.as_mut_ptr(), size);
                let mut t = std::ptr::null_mut();
                let d = (f.deserialize_fmu_state)(c.inst.c, bytes.as_ptr(), size, &mut t);
                (f.free_fmu_state)(c.inst.c, &mut s);
                (f.free_fmu_state)(c.inst.c, &mut t);
                a.max(b).max(d)
            },
        },
        Probe {
            function: "fmi2SetDebugLogging",
            allowed: ALL,
            call: |c| unsafe {
                let list = [c"logStatusError".as_ptr()];
                (c.inst.f().set_debug_logging)(c.inst.c, 1, 1, list.as_ptr())
            },
        },
        Probe {
            function: "fmi2GetStatus",
            allowed: QUERY,
            call: |c| unsafe {
                let mut v = 0;
                (c.inst.f().get_status)(c.inst.c, 0, &mut v)
            },
        },
        Probe {
            function: "fmi2GetRealStatus",
            allowed: QUERY,
            call: |c| unsafe {
                let mut v = 0.0;
                (c.inst.f().get_real_status)(c.inst.c, 2, &mut v)
            },
        },
        Probe {
            function: "fmi2GetBooleanStatus",
            allowed: QUERY,
            call: |c| unsafe {
                let mut v = 0;
                (c.inst.f().get_boolean_status)(c.inst.c, 3, &mut v)
            },
        },
        Probe {
            function: "fmi2GetStringStatus",
            allowed: QUERY,
            call: |c| unsafe {
                let mut v: *const c_char = std::ptr::null();
                (c.inst.f().get_string_status)(c.inst.c, 1, &mut v)
            },
        },
        Probe {
            function: "fmi2GetIntegerStatus",
            allowed: &[],
            call: |c| unsafe {
                let mut v = 0;
                (c.inst.f().get_integer_status)(c.inst.c, 2, &mut v)
            },
        },
        Probe {
            function: "fmi2CancelStep",
            allowed: &[],
            call: |c| unsafe { (c.inst.f().cancel_step)(c.inst.c) },
        },
        Probe {
            function: "fmi2GetDirectionalDerivative",
            allowed: &[],
            call: |c| unsafe {
                let (mut dv, dk) = ([0.0], [1.0]);
                (c.inst.f().get_directional_derivative)(
                    c.inst.c,
                    &c.output,
                    1,
                    &c.input,
                    1,
                    dk.as_ptr(),
                    dv.as_mut_ptr(),
                )
            },
        },
        // Never for an FMU without canInterpolateInputs; see `allowed_for`.
        Probe {
            function: "fmi2SetRealInputDerivatives",
            allowed: &[],
            call: |c| unsafe {
                (c.inst.f().set_real_input_derivatives)(c.inst.c, &c.input, 1, &1, &0.0)
            },
        },
        Probe {
            function: "fmi2GetRealOutputDerivatives",
            allowed: &[],
            call: |c| unsafe {
                let mut v = 0.0;
                (c.inst.f().get_real_output_derivatives)(c.inst.c, &c.output, 1, &1, &mut v)
            },
        },
        Probe {
            function: "fmi2EnterEventMode",
            allowed: &[],
            call: |c| unsafe { (c.inst.f().enter_event_mode)(c.inst.c) },
        },
        Probe {
            function: "fmi2NewDiscreteStates",
            allowed: &[],
            call: |c| unsafe {
                let mut info = [0u8; 64];
                (c.inst.f().new_discrete_states)(c.inst.c, info.as_mut_ptr().cast())
            },
        },
        Probe {
            function: "fmi2EnterContinuousTimeMode",
            allowed: &[],
            call: |c| unsafe { (c.inst.f().enter_continuous_time_mode)(c.inst.c) },
        },
        Probe {
            function: "fmi2CompletedIntegratorStep",
            allowed: &[],
            call: |c| unsafe {
                let (mut a, mut b) = (0, 0);
                (c.inst.f().completed_integrator_step)(c.inst.c, 1, &mut a, &mut b)
            },
        },
        Probe {
            function: "fmi2SetTime",
            allowed: &[],
            call: |c| unsafe { (c.inst.f().set_time)(c.inst.c, c.time) },
        },
        Probe {
            function: "fmi2SetContinuousStates",
            allowed: &[],
            call: |c| unsafe { (c.inst.f().set_continuous_states)(c.inst.c, &0.0, 1) },
        },
        Probe {
            function: "fmi2GetDerivatives",
            allowed: &[],
            call: |c| unsafe {
                let mut x = 0.0;
                (c.inst.f().get_derivatives)(c.inst.c, &mut x, 1)
            },
        },
        Probe {
            function: "fmi2GetEventIndicators",
            allowed: &[],
            call: |c| unsafe {
                let mut x = 0.0;
                (c.inst.f().get_event_indicators)(c.inst.c, &mut x, 1)
            },
        },
        Probe {
            function: "fmi2GetContinuousStates",
            allowed: &[],
            call: |c| unsafe {
                let mut x = 0.0;
                (c.inst.f().get_continuous_states)(c.inst.c, &mut x, 1)
            },
        },
        Probe {
            function: "fmi2GetNominalsOfContinuousStates",
            allowed: &[],
            call: |c| unsafe {
                let mut x = 0.0;
                (c.inst.f().get_nominals_of_continuous_states)(c.inst.c, &mut x, 1)
            },
        },
    ]
}

/// The serialized state of an instance in each state of the machine that `fmu` can reach.
fn states_of(fmu: &Fmu, lib: &RawLib) -> Vec<(u8, Vec<u8>)> {
    let new = || lib.instantiate(fmu, "states", true);
    let init = |inst: &RawInstance<'_>| {
        // SAFETY: a live component.
        unsafe {
            assert_eq!(
                status((inst.f().setup_experiment)(inst.c, 0, 0.0, 0.0, 0, 0.0)),
                S::Ok
            );
            assert_eq!(status((inst.f().enter_initialization_mode)(inst.c)), S::Ok);
        }
    };
    let mut out = Vec::new();
    let inst = new();
    out.push((IS, raw_state(&inst)));
    init(&inst);
    out.push((IN, raw_state(&inst)));
    // SAFETY: a live component.
    assert_eq!(
        status(unsafe { (inst.f().exit_initialization_mode)(inst.c) }),
        S::Ok
    );
    assert_eq!(raw_step(&inst, 0.0, 1e-3), S::Ok);
    out.push((SC, raw_state(&inst)));
    // SAFETY: a live component.
    assert_eq!(status(unsafe { (inst.f().terminate)(inst.c) }), S::Ok);
    out.push((TE, raw_state(&inst)));
    match fmu.id {
        "robot" => {
            // An absurd torque: the plant state leaves the floating-point range.
            let inst = new();
            inst.init();
            assert_eq!(raw_set_real(&inst, fmu, "tau1", 1e308), S::Ok);
            assert_eq!(raw_step(&inst, 0.0, 1e-2), S::Discard);
            out.push((SF, raw_state(&inst)));
        }
        "fault" => {
            for (kind, expected, p) in [(1, S::Discard, SF), (2, S::Error, ER)] {
                let inst = new();
                init(&inst);
                assert_eq!(raw_set_integer(&inst, fmu, "fault.kind", kind), S::Ok);
                assert_eq!(raw_set_real(&inst, fmu, "fault.time", 0.0), S::Ok);
                // SAFETY: a live component.
                assert_eq!(
                    status(unsafe { (inst.f().exit_initialization_mode)(inst.c) }),
                    S::Ok
                );
                assert_eq!(raw_step(&inst, 0.0, 1e-3), expected);
                out.push((p, raw_state(&inst)));
            }
        }
        _ => {}
    }
    for (p, bytes) in &out {
        assert_eq!(
            blob::phase_of(bytes),
            *p,
            "{}: state {}",
            fmu.id,
            phase::name(*p)
        );
    }
    out
}

/// Every function of the interface called in every state the FMU can be in: the calls
/// the state machine allows are not refused; every other call returns fmi2Error with a
/// message naming the function (and the state, for the state machine's refusals) and
/// changes nothing. The step-failed state comes from a discarded step (robot, fault FMU),
/// the error state from a panic the layer caught (fault FMU, same export layer).
#[test]
fn every_call_in_every_state() {
    let mut fmus = Fmu::all();
    fmus.push(fault_fmu());
    let mut checked = 0;
    for fmu in &fmus {
        let lib = RawLib::load(fmu);
        let states = states_of(fmu, &lib);
        let inst = lib.instantiate(fmu, "probe", false);
        let output = fmu
            .variables(Causality::Output, Ty::Real)
            .first()
            .expect("a Real output")
            .valueReference;
        let input = fmu.real_inputs()[0].valueReference;
        for probe in probes() {
            for (p, bytes) in &states {
                raw_restore(&inst, bytes);
                inst.log.take();
                let time = blob::parse(bytes).expect("a state").time;
                let ctx = Ctx {
                    inst: &inst,
                    time,
                    output,
                    input,
                };
                let s = status((probe.call)(&ctx));
                let messages = inst.log.take();
                let context = format!(
                    "{} {} in state '{}'",
                    fmu.id,
                    probe.function,
                    phase::name(*p)
                );
                assert!(
                    !messages
                        .iter()
                        .any(|m| robustness::is_internal_error(&m.message)),
                    "{context}: panic caught: {messages:#?}"
                );
                let allowed = probe.allowed_for(fmu);
                if allowed.contains(p) {
                    assert_ne!(s, S::Error, "{context}: refused: {messages:#?}");
                } else {
                    assert_eq!(s, S::Error, "{context}: not refused ({messages:#?})");
                    let state_machine = !allowed.is_empty();
                    let needle = format!("not allowed in state '{}'", phase::name(*p));
                    assert!(
                        messages.iter().any(|m| m.status == S::Error
                            && m.message.starts_with(probe.function)
                            && (!state_machine || m.message.contains(&needle))),
                        "{context}: no message naming it: {messages:#?}"
                    );
                    assert_eq!(
                        &raw_state(&inst),
                        bytes,
                        "{context}: the refusal changed the instance"
                    );
                }
                checked += 1;
            }
        }
    }
    println!("{checked} (FMU, function, state) combinations checked");
}

// ---------------------------------------------------------------------------------------
// Pointers.

/// A null pointer in every pointer argument of every function, one at a time (a null
/// array with n = 0 is a valid empty call): fmi2Error with a message naming the argument,
/// or NULL from fmi2Instantiate; never a crash. A null component: fmi2Error from every
/// function that takes one, nothing logged (there is no instance to log for).
#[test]
fn null_in_every_pointer_argument() {
    for fmu in Fmu::all() {
        let lib = RawLib::load(&fmu);
        let inst = lib.instantiate(&fmu, "nulls", true);
        inst.init();
        let f = inst.f();
        let c = inst.c;
        let before = raw_state(&inst);
        let vr = [fmu.real_inputs()[0].valueReference];
        let (mut r, mut i, mut text) = (
            [0.0f64; 2],
            [0 as c_int; 2],
            [std::ptr::null::<c_char>(); 2],
        );
        let nul = std::ptr::null_mut::<c_void>();
        let mut state = std::ptr::null_mut();
        // SAFETY: a live component; the null pointers are what is checked, every other
        // pointer is valid.
        unsafe {
            assert_eq!(status((f.get_fmu_state)(c, &mut state)), S::Ok);
            let mut size = 0usize;
            assert_eq!(
                status((f.serialized_fmu_state_size)(c, state, &mut size)),
                S::Ok
            );
            let mut bytes = vec![0u8; size];
            assert_eq!(
                status((f.serialize_fmu_state)(c, state, bytes.as_mut_ptr(), size)),
                S::Ok
            );
            let calls: Vec<(&str, &str, c_int)> = vec![
                (
                    "fmi2GetReal",
                    "vr is null",
                    (f.get_real)(c, std::ptr::null(), 1, r.as_mut_ptr()),
                ),
                (
                    "fmi2GetReal",
                    "value is null",
                    (f.get_real)(c, vr.as_ptr(), 1, std::ptr::null_mut()),
                ),
                (
                    "fmi2GetInteger",
                    "vr is null",
                    (f.get_integer)(c, std::ptr::null(), 1, i.as_mut_ptr()),
                ),
                (
                    "fmi2GetInteger",
                    "value is null",
                    (f.get_integer)(c, [0].as_ptr(), 1, std::ptr::null_mut()),
                ),
                (
                    "fmi2GetBoolean",
                    "vr is null",
                    (f.get_boolean)(c, std::ptr::null(), 1, i.as_mut_ptr()),
                ),
                (
                    "fmi2GetBoolean",
                    "value is null",
                    (f.get_boolean)(c, [0].as_ptr(), 1, std::ptr::null_mut()),
                ),
                (
                    "fmi2GetString",
                    "vr is null",
                    (f.get_string)(c, std::ptr::null(), 1, text.as_mut_ptr()),
                ),
                (
                    "fmi2GetString",
                    "value is null",
                    (f.get_string)(c, [0].as_ptr(), 1, std::ptr::null_mut()),
                ),
                (
                    "fmi2SetReal",
                    "vr is null",
                    (f.set_real)(c, std::ptr::null(), 2, r.as_ptr()),
                ),
                (
                    "fmi2SetReal",
                    "value is null",
                    (f.set_real)(c, vr.as_ptr(), 1, std::ptr::null()),
                ),
                (
                    "fmi2SetInteger",
                    "vr is null",
                    (f.set_integer)(c, std::ptr::null(), 1, i.as_ptr()),
                ),
                (
                    "fmi2SetInteger",
                    "value is null",
                    (f.set_integer)(c, [0].as_ptr(), 1, std::ptr::null()),
                ),
                (
                    "fmi2SetBoolean",
                    "vr is null",
                    (f.set_boolean)(c, std::ptr::null(), 1, i.as_ptr()),
                ),
                (
                    "fmi2SetBoolean",
                    "value is null",
                    (f.set_boolean)(c, [0].as_ptr(), 1, std::ptr::null()),
                ),
                (
                    "fmi2SetString",
                    "vr is null",
                    (f.set_string)(c, std::ptr::null(), 1, text.as_ptr()),
                ),
                (
                    "fmi2SetString",
                    "value is null",
                    (f.set_string)(c, [0].as_ptr(), 1, std::ptr::null()),
                ),
                (
                    "fmi2SetDebugLogging",
                    "categories is null with nCategories = 2",
                    (f.set_debug_logging)(c, 1, 2, std::ptr::null()),
                ),
                (
                    "fmi2SetDebugLogging",
                    "unknown log category '(null)'",
                    (f.set_debug_logging)(c, 1, 1, [std::ptr::null()].as_ptr()),
                ),
                (
                    "fmi2GetFMUstate",
                    "FMUstate is null",
                    (f.get_fmu_state)(c, std::ptr::null_mut()),
                ),
                (
                    "fmi2SetFMUstate",
                    "is not an FMU state of this instance",
                    (f.set_fmu_state)(c, nul),
                ),
                (
                    "fmi2FreeFMUstate",
                    "FMUstate is null",
                    (f.free_fmu_state)(c, std::ptr::null_mut()),
                ),
                (
                    "fmi2SerializedFMUstateSize",
                    "is not an FMU state of this instance",
                    (f.serialized_fmu_state_size)(c, nul, &mut size),
                ),
                (
                    "fmi2SerializedFMUstateSize",
                    "size is null",
                    (f.serialized_fmu_state_size)(c, state, std::ptr::null_mut()),
                ),
                (
                    "fmi2SerializeFMUstate",
                    "is not an FMU state of this instance",
                    (f.serialize_fmu_state)(c, nul, bytes.as_mut_ptr(), size),
                ),
                (
                    "fmi2SerializeFMUstate",
                    "serializedState is null",
                    (f.serialize_fmu_state)(c, state, std::ptr::null_mut(), size),
                ),
                (
                    "fmi2DeSerializeFMUstate",
                    "serializedState is null",
                    (f.deserialize_fmu_state)(c, std::ptr::null(), size, &mut state),
                ),
                (
                    "fmi2DeSerializeFMUstate",
                    "FMUstate is null",
                    (f.deserialize_fmu_state)(c, bytes.as_ptr(), size, std::ptr::null_mut()),
                ),
                (
                    "fmi2GetStatus",
                    "value is null",
                    (f.get_status)(c, 0, std::ptr::null_mut()),
                ),
                (
                    "fmi2GetRealStatus",
                    "value is null",
                    (f.get_real_status)(c, 2, std::ptr::null_mut()),
                ),
                (
                    "fmi2GetIntegerStatus",
                    "no Integer status",
                    (f.get_integer_status)(c, 2, std::ptr::null_mut()),
                ),
                (
                    "fmi2GetBooleanStatus",
                    "value is null",
                    (f.get_boolean_status)(c, 3, std::ptr::null_mut()),
                ),
                (
                    "fmi2GetStringStatus",
                    "value is null",
                    (f.get_string_status)(c, 1, std::ptr::null_mut()),
                ),
                (
                    "fmi2GetDirectionalDerivative",
                    "not provided",
                    (f.get_directional_derivative)(
                        c,
                        std::ptr::null(),
                        1,
                        std::ptr::null(),
                        1,
                        std::ptr::null(),
                        std::ptr::null_mut(),
                    ),
                ),
                (
                    "fmi2SetRealInputDerivatives",
                    if interpolates(&fmu) {
                        "vr is null"
                    } else {
                        "not used"
                    },
                    (f.set_real_input_derivatives)(
                        c,
                        std::ptr::null(),
                        1,
                        std::ptr::null(),
                        std::ptr::null(),
                    ),
                ),
                (
                    "fmi2GetRealOutputDerivatives",
                    "not provided",
                    (f.get_real_output_derivatives)(
                        c,
                        std::ptr::null(),
                        1,
                        std::ptr::null(),
                        std::ptr::null_mut(),
                    ),
                ),
                (
                    "fmi2NewDiscreteStates",
                    "not supported",
                    (f.new_discrete_states)(c, nul),
                ),
                (
                    "fmi2CompletedIntegratorStep",
                    "not supported",
                    (f.completed_integrator_step)(c, 1, std::ptr::null_mut(), std::ptr::null_mut()),
                ),
                (
                    "fmi2SetContinuousStates",
                    "not supported",
                    (f.set_continuous_states)(c, std::ptr::null(), 2),
                ),
                (
                    "fmi2GetDerivatives",
                    "not supported",
                    (f.get_derivatives)(c, std::ptr::null_mut(), 2),
                ),
                (
                    "fmi2GetEventIndicators",
                    "not supported",
                    (f.get_event_indicators)(c, std::ptr::null_mut(), 2),
                ),
                (
                    "fmi2GetContinuousStates",
                    "not supported",
                    (f.get_continuous_states)(c, std::ptr::null_mut(), 2),
                ),
                (
                    "fmi2GetNominalsOfContinuousStates",
                    "not supported",
                    (f.get_nominals_of_continuous_states)(c, std::ptr::null_mut(), 2),
                ),
            ];
            // Logged in call order: match them one by one.
            let messages = inst.log.take();
            let errors: Vec<&Logged> = messages.iter().filter(|m| m.status == S::Error).collect();
            assert_eq!(
                errors.len(),
                calls.len(),
                "{}: one error message per call: {messages:#?}",
                fmu.id
            );
            for ((function, needle, s), m) in calls.iter().zip(errors) {
                assert_eq!(status(*s), S::Error, "{} {function} ({needle})", fmu.id);
                assert!(
                    m.message.starts_with(function) && m.message.contains(needle),
                    "{} {function}: expected {needle:?}, got {:?}",
                    fmu.id,
                    m.message
                );
            }
            let mut holder = state;
            assert_eq!(status((f.free_fmu_state)(c, &mut holder)), S::Ok);
            // n = 0 with null arrays: valid empty calls.
            for s in [
                (f.get_real)(c, std::ptr::null(), 0, std::ptr::null_mut()),
                (f.set_integer)(c, std::ptr::null(), 0, std::ptr::null()),
                (f.get_string)(c, std::ptr::null(), 0, std::ptr::null_mut()),
                (f.set_debug_logging)(c, 1, 0, std::ptr::null()),
            ] {
                assert_eq!(status(s), S::Ok, "{}: an empty call", fmu.id);
            }
            // A slot holding NULL: freeing it is a no-op.
            let mut none = std::ptr::null_mut();
            assert_eq!(status((f.free_fmu_state)(c, &mut none)), S::Ok);
            assert_eq!(
                raw_state(&inst),
                before,
                "{}: the null pointers changed nothing",
                fmu.id
            );
            // A null component, for every function that takes one.
            let z = std::ptr::null_mut();
            let mut s: *mut c_void = std::ptr::null_mut();
            let results = [
                (f.set_debug_logging)(z, 1, 0, std::ptr::null()),
                (f.setup_experiment)(z, 0, 0.0, 0.0, 0, 0.0),
                (f.enter_initialization_mode)(z),
                (f.exit_initialization_mode)(z),
                (f.terminate)(z),
                (f.reset)(z),
                (f.get_real)(z, vr.as_ptr(), 1, r.as_mut_ptr()),
                (f.get_integer)(z, [0].as_ptr(), 1, i.as_mut_ptr()),
                (f.get_boolean)(z, [0].as_ptr(), 1, i.as_mut_ptr()),
                (f.get_string)(z, std::ptr::null(), 0, std::ptr::null_mut()),
                (f.set_real)(z, vr.as_ptr(), 1, r.as_ptr()),
                (f.set_integer)(z, [0].as_ptr(), 1, i.as_ptr()),
                (f.set_boolean)(z, [0].as_ptr(), 1, i.as_ptr()),
                (f.set_string)(z, std::ptr::null(), 0, std::ptr::null()),
                (f.get_fmu_state)(z, &mut s),
                (f.set_fmu_state)(z, s),
                (f.free_fmu_state)(z, &mut s),
                (f.serialized_fmu_state_size)(z, s, &mut size),
                (f.serialize_fmu_state)(z, s, bytes.as_mut_ptr(), size),
                (f.deserialize_fmu_state)(z, bytes.as_ptr(), size, &mut s),
                (f.get_directional_derivative)(
                    z,
                    vr.as_ptr(),
                    1,
                    vr.as_ptr(),
                    1,
                    r.as_ptr(),
                    r.as_mut_ptr(),
                ),
                (f.enter_event_mode)(z),
                (f.new_discrete_states)(z, nul),
                (f.enter_continuous_time_mode)(z),
                (f.completed_integrator_step)(z, 1, &mut i[0], &mut i[1]),
                (f.set_time)(z, 0.0),
                (f.set_continuous_states)(z, r.as_ptr(), 1),
                (f.get_derivatives)(z, r.as_mut_ptr(), 1),
                (f.get_event_indicators)(z, r.as_mut_ptr(), 1),
                (f.get_continuous_states)(z, r.as_mut_ptr(), 1),
                (f.get_nominals_of_continuous_states)(z, r.as_mut_ptr(), 1),
                (f.set_real_input_derivatives)(z, vr.as_ptr(), 1, [1].as_ptr(), r.as_ptr()),
                (f.get_real_output_derivatives)(z, vr.as_ptr(), 1, [1].as_ptr(), r.as_mut_ptr()),
                (f.do_step)(z, 0.0, 1e-3, 1),
                (f.cancel_step)(z),
                (f.get_status)(z, 0, &mut i[0]),
                (f.get_real_status)(z, 2, &mut r[0]),
                (f.get_integer_status)(z, 0, &mut i[0]),
                (f.get_boolean_status)(z, 3, &mut i[0]),
                (f.get_string_status)(z, 1, &mut text[0]),
            ];
            assert_eq!(
                results.len(),
                40,
                "every function but the four without a component"
            );
            for (k, s) in results.into_iter().enumerate() {
                assert_eq!(status(s), S::Error, "{}: null component, call {k}", fmu.id);
            }
            (f.free_instance)(z);
            assert!(s.is_null(), "no state handed out for a null component");
            assert!(
                inst.log.take().is_empty(),
                "nothing to log for a null component"
            );
            // The instance is unharmed.
            assert_eq!(raw_step(&inst, 0.0, 1e-3), S::Ok);
        }
    }
}

// ---------------------------------------------------------------------------------------
// Value references and types.

/// Value references are per type in these FMUs (FMI 2.0 requires them unique only per
/// base type): an Integer or Boolean accessor given a Real's value reference reads the
/// Integer or Boolean variable with that number if there is one, and refuses it as an
/// unknown reference otherwise; the same for every other pairing of types.
#[test]
fn wrong_type_accessors() {
    for fmu in Fmu::all() {
        let inst = fmu.instantiate("types");
        inst.init(0.0, None);
        let by_type = |t: Ty| -> Vec<(u32, String)> {
            fmu.md
                .modelVariables
                .iter()
                .filter(|v| ty(v) == t)
                .map(|v| (v.valueReference, v.name.clone()))
                .collect()
        };
        let types = [Ty::Real, Ty::Integer, Ty::Boolean];
        let (mut same, mut unknown) = (0, 0);
        for from in types {
            for (vr, name) in by_type(from) {
                for to in types {
                    if to == from {
                        continue;
                    }
                    let target = by_type(to).into_iter().find(|(v, _)| *v == vr);
                    let mut real = [f64::NAN];
                    let mut int = [-99];
                    let (s, function) = match to {
                        Ty::Real => (inst.getReal(&[vr], &mut real), "fmi2GetReal"),
                        Ty::Integer => (inst.getInteger(&[vr], &mut int), "fmi2GetInteger"),
                        _ => (inst.getBoolean(&[vr], &mut int), "fmi2GetBoolean"),
                    };
                    match target {
                        Some((_, other)) => {
                            assert!(
                                matches!(s, S::Ok | S::Warning),
                                "{}: {function}({vr}) of `{name}` reads `{other}`",
                                fmu.id
                            );
                            let expected = match to {
                                Ty::Real => inst.real(&other).to_bits(),
                                Ty::Integer => {
                                    let mut v = [0];
                                    inst.getInteger(&[vr], &mut v);
                                    v[0] as u64
                                }
                                _ => u64::from(inst.boolean(&other)),
                            };
                            let got = match to {
                                Ty::Real => real[0].to_bits(),
                                _ => int[0] as u64,
                            };
                            assert_eq!(got, expected, "{}: `{other}`", fmu.id);
                            same += 1;
                        }
                        None => {
                            let kind = match to {
                                Ty::Real => "Real",
                                Ty::Integer => "Integer",
                                _ => "Boolean",
                            };
                            assert_refused(
                                s,
                                &inst.log,
                                &[
                                    function,
                                    &format!(
                                        "unknown value reference {vr} (no {kind} variable has it)"
                                    ),
                                ],
                            );
                            unknown += 1;
                        }
                    }
                    inst.log.take();
                }
            }
        }
        // Setting through the wrong type: the same rule, and never a write into another
        // type's storage.
        let before = inst.state_bytes();
        let real_input = fmu.real_inputs()[0].valueReference;
        let integers = by_type(Ty::Integer);
        let s = inst.setInteger(&[real_input], &[7]);
        match integers.iter().find(|(v, _)| *v == real_input) {
            Some((_, name)) => assert_refused(
                s,
                &inst.log,
                &["fmi2SetInteger", &format!("`{name}` is a fixed parameter")],
            ),
            None => assert_refused(s, &inst.log, &["fmi2SetInteger", "unknown value reference"]),
        }
        assert_eq!(inst.state_bytes(), before);
        assert!(same > 0 && unknown > 0, "{}: both cases occur", fmu.id);
    }
}

// ---------------------------------------------------------------------------------------
// Values.

/// The Real outputs of an instance, or the message of the refusal to compute them.
fn real_outputs(inst: &fmu_tests::Instance<'_>) -> Result<Vec<(String, f64)>, String> {
    let outputs = inst.def.variables(Causality::Output, Ty::Real);
    let vrs: Vec<u32> = outputs.iter().map(|v| v.valueReference).collect();
    let mut values = vec![f64::NAN; vrs.len()];
    inst.log.take();
    match inst.getReal(&vrs, &mut values) {
        S::Ok | S::Warning => Ok(outputs.iter().map(|v| v.name.clone()).zip(values).collect()),
        s => {
            let messages = inst.log.take();
            assert_eq!(s, S::Error, "{messages:#?}");
            Err(messages
                .iter()
                .map(|m| m.message.clone())
                .collect::<Vec<_>>()
                .join(" | "))
        }
    }
}

/// Asserts that reading the outputs gives no NaN: either values that are not NaN, or a
/// refusal whose message names a NaN output (or a non-finite input). Returns whether the
/// outputs were read.
#[track_caller]
fn no_nan_outputs(inst: &fmu_tests::Instance<'_>, what: &str) -> bool {
    match real_outputs(inst) {
        Ok(values) => {
            for (name, x) in values {
                assert!(!x.is_nan(), "{what}: output `{name}` is NaN");
            }
            true
        }
        Err(message) => {
            assert!(
                message.contains("is NaN at t =") || message.contains("inputs must be finite"),
                "{what}: {message}"
            );
            false
        }
    }
}

const HUGE: &[f64] = &[1e300, -1e300, f64::MAX, -f64::MAX, 1e30, -1e30, 1e10, -1e10];

/// Every Real input of every FMU at huge finite values (±1e10 ... ±f64::MAX): fmi2DoStep
/// computes (fmi2OK), or discards a step it cannot compute (fmi2Discard, state kept); the
/// outputs read are never NaN: the layer refuses to hand out a NaN computed from finite
/// inputs, naming the output.
#[test]
fn huge_inputs_never_give_a_nan() {
    let mut refused = 0;
    let mut discarded = 0;
    for fmu in Fmu::all() {
        for input in fmu.real_inputs() {
            for &x in HUGE {
                let what = format!("{} {} = {x:e}", fmu.id, input.name);
                let inst = fmu.instantiate("huge");
                inst.init(0.0, None);
                assert_eq!(inst.doStep(0.0, 1e-3, 1), S::Ok);
                let (lo, hi) = fmu_tests::real_bounds(input);
                if !(lo..=hi).contains(&x) {
                    // Outside the declared bounds: refused when set, naming the input.
                    let before = inst.state_bytes();
                    assert_refused(
                        inst.set_real(&input.name, x),
                        &inst.log,
                        &[&format!("input `{}` = {x}", input.name), "declared"],
                    );
                    assert_eq!(inst.state_bytes(), before, "{what}: nothing changed");
                    refused += 1;
                    continue;
                }
                assert_eq!(inst.set_real(&input.name, x), S::Ok, "{what}");
                if !no_nan_outputs(&inst, &what) {
                    refused += 1;
                }
                let before = inst.state_bytes();
                match inst.doStep(1e-3, 1e-3, 1) {
                    S::Ok | S::Warning => {
                        assert_eq!(inst.time(), 2e-3, "{what}");
                    }
                    S::Discard => {
                        discarded += 1;
                        assert_eq!(inst.time(), 1e-3, "{what}: the state is kept");
                        let after = blob::parse(&inst.state_bytes()).expect("state");
                        let mut expected = blob::parse(&before).expect("state");
                        expected.phase = phase::STEP_FAILED;
                        assert_eq!(expected.encode(), after.encode(), "{what}");
                    }
                    s => panic!("{what}: doStep returned {s:?}: {:#?}", inst.log.take()),
                }
                if !no_nan_outputs(&inst, &what) {
                    refused += 1;
                }
            }
        }
    }
    println!("huge inputs: {discarded} steps discarded, {refused} reads refused (NaN outputs)");
}

/// Every parameter of every FMU at NaN, ±inf, huge, zero, negative and tiny values (Real)
/// and at out-of-range values (Integer): fmi2ExitInitializationMode either accepts it or
/// refuses it naming the parameter (and stays in initialization mode); when accepted, a
/// few steps run (or are discarded, or refused above the largest step) and no output read
/// is NaN.
#[test]
fn non_finite_and_huge_parameters() {
    let reals = [
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        1e300,
        -1e300,
        f64::MAX,
        0.0,
        -1.0,
        1e-300,
    ];
    let integers = [i32::MIN, -1, 4, 99, i32::MAX];
    let (mut accepted, mut refused) = (0, 0);
    for fmu in Fmu::all() {
        let params: Vec<_> = fmu
            .md
            .modelVariables
            .iter()
            .filter(|v| v.causality == Causality::Parameter)
            .collect();
        let names: Vec<&String> = params.iter().map(|p| &p.name).collect();
        for p in &params {
            let values: Vec<Result<f64, i32>> = match ty(p) {
                Ty::Real => reals.iter().map(|&x| Ok(x)).collect(),
                Ty::Integer => integers.iter().map(|&x| Err(x)).collect(),
                _ => continue,
            };
            for value in values {
                let what = format!("{} `{}` = {value:?}", fmu.id, p.name);
                let inst = fmu.instantiate("parameter");
                assert_eq!(inst.setupExperiment(None, 0.0, None), S::Ok);
                let s = match value {
                    Ok(x) => inst.set_real(&p.name, x),
                    Err(x) => inst.set_integer(&p.name, x),
                };
                assert_eq!(
                    s,
                    S::Ok,
                    "{what}: any value can be set before initialization"
                );
                assert_eq!(inst.enterInitializationMode(), S::Ok);
                inst.log.take();
                let s = inst.exitInitializationMode();
                if s == S::Error {
                    refused += 1;
                    // The message names the parameter, or the one whose rule involves it
                    // (`lc1` must be <= L1 refuses L1 = 1e-300; traj.y1 - traj.y0
                    // too long for the limits refuses traj.y0 = 1e308).
                    let messages = inst.log.take();
                    let names_it = |m: &Logged| m.message.contains(p.name.as_str());
                    assert!(
                        messages.iter().any(|m| m.status == S::Error
                            && m.message.starts_with("fmi2ExitInitializationMode: ")
                            && names.iter().any(|n| m.message.contains(n.as_str()))),
                        "{what}: {messages:#?}"
                    );
                    if !messages.iter().any(names_it) {
                        println!("{what}: refused as {:?}", messages[0].message);
                    }
                    // Still in initialization mode: a valid value then goes through.
                    let fix = match ty(p) {
                        Ty::Real => inst.set_real(&p.name, real_start(p)),
                        _ => inst.set_integer(
                            &p.name,
                            p.variableType
                                .start()
                                .as_deref()
                                .map_or(0, |s| s.parse().unwrap_or(0)),
                        ),
                    };
                    assert_eq!(fix, S::Ok, "{what}");
                    assert_eq!(
                        inst.exitInitializationMode(),
                        S::Ok,
                        "{what}: {:#?}",
                        inst.log.take()
                    );
                    continue;
                }
                accepted += 1;
                assert_eq!(s, S::Ok, "{what}");
                if let Ok(x) = value
                    && !x.is_finite()
                {
                    // Only where an infinite value means "no limit".
                    let no_limit = match p.name.as_str() {
                        "tool.sMin" => x == f64::NEG_INFINITY,
                        "tool.sMax" | "limits.tau1" | "limits.tau2" => x == f64::INFINITY,
                        _ => false,
                    };
                    assert!(no_limit, "{what}: a non-finite value accepted");
                }
                no_nan_outputs(&inst, &what);
                let mut t = 0.0;
                for _ in 0..5 {
                    match inst.doStep(t, 1e-3, 1) {
                        S::Ok | S::Warning => t += 1e-3,
                        S::Discard => break,
                        S::Error => {
                            assert_logged(
                                &inst.log.take(),
                                S::Error,
                                &["fmi2DoStep", "must be <="],
                            );
                            break;
                        }
                        s => panic!("{what}: {s:?}"),
                    }
                    no_nan_outputs(&inst, &what);
                }
            }
        }
    }
    println!("parameters: {accepted} accepted, {refused} refused at fmi2ExitInitializationMode");
}

/// Step sizes at the edges: the smallest positive (subnormal) step is computed, a step
/// above the FMU's largest step is refused at once, a step of exactly the largest (the
/// controller and the environment, whose steps cost nothing) is computed.
#[test]
fn tiny_and_largest_step_sizes() {
    for fmu in Fmu::all() {
        let inst = fmu.instantiate("steps");
        inst.init(0.0, None);
        for h in [5e-324, 1e-300, 1e-15] {
            let t = inst.time();
            assert_eq!(inst.doStep(t, h, 1), S::Ok, "{} h = {h:e}", fmu.id);
            assert_eq!(inst.time(), t + h);
            no_nan_outputs(&inst, &format!("{} after h = {h:e}", fmu.id));
        }
        let largest = match fmu.id {
            "robot" => 1e-5 * 1e7,
            _ => 1e6,
        };
        let t = inst.time();
        let started = Instant::now();
        let before = inst.state_bytes();
        assert_refused(
            inst.doStep(t, largest * (1.0 + 1e-12), 1),
            &inst.log,
            &[
                "fmi2DoStep",
                &format!("must be <= {largest} s for this FMU"),
            ],
        );
        assert_eq!(inst.state_bytes(), before);
        assert!(
            started.elapsed() < Duration::from_secs(1),
            "refused at once"
        );
        if fmu.id != "robot" {
            assert_eq!(inst.doStep(t, largest, 1), S::Ok, "{}", fmu.id);
            no_nan_outputs(&inst, &format!("{} after h = {largest}", fmu.id));
        }
    }
}

/// The communication point may differ from the FMU's time by 1e-9 relative (rounding of
/// the importer's own time keeping): accepted, and the step ends at t + h as given; a
/// larger difference is refused naming both times.
#[test]
fn communication_point_tolerance() {
    for fmu in Fmu::all() {
        for start in [0.0, 1.0, 1e6] {
            let inst = fmu.instantiate("tolerance");
            inst.init(start, None);
            let tol = 1e-9 * f64::max(start.abs(), 1.0);
            let t = start + 0.9 * tol;
            assert_eq!(inst.doStep(t, 1e-3, 1), S::Ok, "{} from {start}", fmu.id);
            assert_eq!(inst.time(), t + 1e-3);
            let now = inst.time();
            let before = inst.state_bytes();
            assert_refused(
                inst.doStep(now + 3.0 * tol, 1e-3, 1),
                &inst.log,
                &["fmi2DoStep", "does not match the FMU's time"],
            );
            assert_eq!(inst.state_bytes(), before);
        }
    }
}

/// Parameters (all of variability fixed) in each state: settable while instantiated and
/// in initialization mode, refused after it (naming the parameter, or the state where no
/// set at all is allowed), the value kept.
#[test]
fn parameters_in_each_state() {
    let mut fmus = Fmu::all();
    fmus.push(fault_fmu());
    for fmu in &fmus {
        let p = fmu
            .variables(Causality::Parameter, Ty::Real)
            .into_iter()
            .find(|v| v.variability == Variability::Fixed)
            .expect("a fixed parameter");
        let value = real_start(p);
        let lib = RawLib::load(fmu);
        let states = states_of(fmu, &lib);
        let inst = lib.instantiate(fmu, "parameters", false);
        for (ph, bytes) in &states {
            raw_restore(&inst, bytes);
            inst.log.take();
            let s = raw_set_real(&inst, fmu, &p.name, value);
            let what = format!("{} `{}` in state '{}'", fmu.id, p.name, phase::name(*ph));
            match *ph {
                IS | IN => assert_eq!(s, S::Ok, "{what}"),
                SC => {
                    assert_refused(
                        s,
                        &inst.log,
                        &[
                            "fmi2SetReal",
                            &format!("`{}` is a fixed parameter", p.name),
                            "state 'step complete'",
                        ],
                    );
                    assert_eq!(&raw_state(&inst), bytes, "{what}");
                }
                _ => {
                    assert_refused(
                        s,
                        &inst.log,
                        &[
                            "fmi2SetReal",
                            &format!("not allowed in state '{}'", phase::name(*ph)),
                        ],
                    );
                    assert_eq!(&raw_state(&inst), bytes, "{what}");
                }
            }
        }
    }
}

// ---------------------------------------------------------------------------------------
// Instantiation.

/// GUIDs and instance names the colleague's instantiate_refusals does not try: another
/// FMU's GUID, the right GUID with blanks or in upper case, a GUID of 10 000 characters;
/// instance names in UTF-8 and of 10 000 characters (accepted, and used in the messages).
#[test]
fn guids_and_instance_names() {
    let fmus = Fmu::all();
    for fmu in &fmus {
        let guid = fmu.guid().to_owned();
        let long = "x".repeat(10_000);
        let others: Vec<String> = fmus
            .iter()
            .filter(|o| o.id != fmu.id)
            .map(|o| o.guid().to_owned())
            .collect();
        let mut wrong = others.clone();
        wrong.extend([
            format!(" {guid}"),
            format!("{guid} "),
            guid.to_uppercase(),
            long.clone(),
        ]);
        for g in &wrong {
            if *g == guid {
                continue;
            }
            let log = fmu
                .try_instantiate("guid", g, false)
                .err()
                .unwrap_or_else(|| panic!("{}: GUID {:.40} accepted", fmu.id, g));
            assert_logged(
                &log,
                S::Error,
                &["fmi2Instantiate", "does not match this binary's"],
            );
        }
        for name in ["Roboter-Ärm №1 🤖", long.as_str()] {
            let inst = fmu.instantiate_logging(name);
            inst.init(0.0, None);
            assert_eq!(inst.doStep(0.0, 1e-3, 1), S::Ok);
            assert_refused(inst.doStep(0.0, 1e-3, 1), &inst.log, &["fmi2DoStep"]);
        }
    }
}

/// fmuResourceLocation: these FMUs need no resources, so any string is accepted; one that
/// is not a file: URI gets a warning naming it, a file: URI (even of a missing directory)
/// none, and NULL none.
#[test]
fn resource_locations_are_only_noted() {
    for fmu in Fmu::all() {
        let lib = RawLib::load(&fmu);
        let long = format!("file:///{}", "d/".repeat(5000));
        for (location, warns) in [
            (Some(""), true),
            (Some("relative/path"), true),
            (Some("C:\\resources"), true),
            (Some("http://example.org/fmu/resources/"), true),
            (Some("file:///nonexistent/resources/"), false),
            (Some("file:relative"), false),
            (Some(long.as_str()), false),
            (None, false),
        ] {
            let inst = lib.instantiate_with(
                Some("resources"),
                FMI2_CO_SIMULATION,
                Some(fmu.guid()),
                location,
                true,
            );
            assert!(!inst.c.is_null(), "{}: {location:?} refused", fmu.id);
            let messages = inst.log.take();
            let warned = messages.iter().any(|m| {
                m.status == S::Warning && m.message.contains("is not a file: URI; ignored")
            });
            assert_eq!(warned, warns, "{} {location:?}: {messages:#?}", fmu.id);
            inst.init();
            assert_eq!(raw_step(&inst, 0.0, 1e-3), S::Ok);
        }
    }
}

// ---------------------------------------------------------------------------------------
// FMU states.

/// Serialized states that pass the checksum (the test recomputes it) but whose content is
/// wrong: an unknown or the fatal phase, non-finite times, a value count of another
/// model, a parameter that the model refuses in a running state: refused, naming why, the
/// instance unchanged. Content the FMU can live with — NaN states and outputs — is
/// accepted, but no NaN output is then handed out.
#[test]
fn well_formed_states_with_bad_content() {
    for fmu in Fmu::all() {
        let inst = fmu.instantiate("blobs");
        inst.init(0.0, None);
        inst.run(0.0, &fmu_tests::STEPS[..3], 0.0);
        let good = blob::parse(&inst.state_bytes()).expect("a state");
        let before = inst.state_bytes();
        let refuse = |b: &blob::Blob, needle: &str| {
            let mut state = std::ptr::null_mut();
            let s = inst.deSerializeFMUstate(&b.encode(), &mut state);
            assert_refused(
                s,
                &inst.log,
                &[
                    "fmi2DeSerializeFMUstate",
                    "serialized state refused",
                    needle,
                ],
            );
            assert!(state.is_null());
            assert_eq!(inst.state_bytes(), before, "{}: {needle}", fmu.id);
        };
        for p in [6u8, 7, 200] {
            let mut b = good.clone();
            b.phase = p;
            refuse(
                &b,
                if p == 6 {
                    "phase 'fatal'"
                } else {
                    "unknown phase"
                },
            );
        }
        for x in [f64::NAN, f64::INFINITY] {
            let mut b = good.clone();
            b.time = x;
            refuse(&b, "a time in the state is not finite");
            let mut b = good.clone();
            b.last_successful_time = x;
            refuse(&b, "a time in the state is not finite");
        }
        let mut b = good.clone();
        b.values.reals.push(0.0);
        refuse(&b, "Real values:");
        let mut b = good.clone();
        b.values.booleans.clear();
        refuse(&b, "Boolean values:");
        // Internal state for a model that keeps none (no sampled sensor here).
        let mut b = good.clone();
        b.internal = vec![1.0, 2.0];
        refuse(&b, "2 numbers of");
        // A parameter the model refuses, in a running state (its model is rebuilt).
        let p = fmu.tweakable_parameter().0;
        let mut b = good.clone();
        b.values.reals[p.valueReference as usize] = f64::NAN;
        refuse(&b, &format!("`{}`", p.name));
        // The same in initialization mode is accepted: the check comes at its end.
        b.phase = phase::INITIALIZATION_MODE;
        let mut state = std::ptr::null_mut();
        assert_eq!(inst.deSerializeFMUstate(&b.encode(), &mut state), S::Ok);
        assert_eq!(inst.freeFMUstate(&mut state), S::Ok);
        // NaN in every output and local: accepted, but the outputs are computed again
        // before they are read, and never NaN.
        let mut b = good.clone();
        for v in fmu.md.modelVariables.iter().filter(|v| {
            ty(v) == Ty::Real && matches!(v.causality, Causality::Output | Causality::Local)
        }) {
            b.values.reals[v.valueReference as usize] = f64::NAN;
        }
        let mut state = std::ptr::null_mut();
        assert_eq!(inst.deSerializeFMUstate(&b.encode(), &mut state), S::Ok);
        assert_eq!(inst.setFMUstate(state), S::Ok);
        assert_eq!(inst.freeFMUstate(&mut state), S::Ok);
        no_nan_outputs(&inst, &format!("{}: NaN states restored", fmu.id));
        let t = inst.time();
        let s = inst.doStep(t, 1e-3, 1);
        assert!(matches!(s, S::Ok | S::Discard), "{}: {s:?}", fmu.id);
        no_nan_outputs(&inst, &format!("{}: after a step from NaN states", fmu.id));
    }
}

/// The robot's sampled sensor keeps its state beside the values: a blob whose sensor state
/// is malformed is refused, naming it, the instance unchanged.
#[test]
fn a_malformed_sensor_state_is_refused() {
    let fmu = Fmu::open("robot");
    let inst = fmu.instantiate("sensor blobs");
    assert_eq!(inst.setupExperiment(None, 0.0, None), S::Ok);
    assert_eq!(inst.set_real("sensor.delay", 3e-4), S::Ok);
    assert_eq!(inst.set_real("sensor.noise.std", 0.1), S::Ok);
    assert_eq!(inst.enterInitializationMode(), S::Ok);
    assert_eq!(inst.exitInitializationMode(), S::Ok);
    inst.run(0.0, &fmu_tests::STEPS[..3], 0.0);
    let good = blob::parse(&inst.state_bytes()).expect("a state");
    assert!(
        !good.internal.is_empty(),
        "the sensor's state is serialized"
    );
    let before = inst.state_bytes();
    let line = 3 + 2 * 4;
    for (internal, needle) in [
        (
            good.internal[..3].to_vec(),
            "lacks its last input or its first sample",
        ),
        (
            [vec![-1.0], good.internal[1..].to_vec()].concat(),
            "no valid sample index",
        ),
        (
            good.internal[..good.internal.len() - 1].to_vec(),
            "odd number",
        ),
        (
            [good.internal.clone(), vec![0.0; 2]].concat(),
            "more samples",
        ),
        (
            good.internal
                .iter()
                .enumerate()
                .map(|(k, &x)| if k == line - 1 { f64::NAN } else { x })
                .collect(),
            "non-finite",
        ),
    ] {
        let mut b = good.clone();
        b.internal = internal;
        let mut state = std::ptr::null_mut();
        assert_refused(
            inst.deSerializeFMUstate(&b.encode(), &mut state),
            &inst.log,
            &[
                "serialized state refused",
                "force sensor's saved state",
                needle,
            ],
        );
        assert!(state.is_null());
        assert_eq!(inst.state_bytes(), before, "{needle}");
    }
}

// ---------------------------------------------------------------------------------------
// Physics at the edges.

/// The controller at the singular configurations of the arm (q2 = 0: stretched, q2 = π:
/// folded) and close to them: |det J| < dls.threshold, damped least squares instead of
/// J⁻¹, fmi2Warning with one message naming the configuration, `singular` true, every
/// output finite; back at a regular configuration `singular` is false and the status Ok.
#[test]
fn singular_arm_configuration() {
    let fmu = Fmu::open("controller");
    let inst = fmu.instantiate_logging("singular");
    inst.init(0.0, None);
    let mut t = 0.0;
    for q2 in [0.0, 1e-9, -1e-6, std::f64::consts::PI, 0.0] {
        assert_eq!(inst.set_real("q2", q2), S::Ok);
        assert_eq!(inst.set_real("qd2", 0.5), S::Ok);
        assert_eq!(inst.set_real("force.fx", 5.0), S::Ok);
        inst.log.take();
        let outputs = real_outputs(&inst).unwrap_or_else(|e| panic!("q2 = {q2}: {e}"));
        for (name, x) in &outputs {
            assert!(x.is_finite(), "q2 = {q2}: `{name}` = {x}");
        }
        assert!(inst.boolean("singular"), "q2 = {q2}: damped least squares");
        assert_eq!(inst.doStep(t, 1e-3, 1), S::Ok);
        t += 1e-3;
        // Back to a regular configuration.
        assert_eq!(inst.set_real("q2", 1.2), S::Ok);
        inst.log.take();
        assert!(real_outputs(&inst).is_ok());
        assert!(!inst.boolean("singular"), "q2 = 1.2 is regular");
        assert!(inst.log.take().iter().all(|m| m.status != S::Warning));
    }
    // The warning: once per entry into the singular region, naming it.
    let inst = fmu.instantiate_logging("warning");
    inst.init(0.0, None);
    assert_eq!(inst.set_real("q2", 0.0), S::Ok);
    inst.log.take();
    let vr = [fmu.vr("tau1")];
    let mut tau = [f64::NAN];
    assert_eq!(inst.getReal(&vr, &mut tau), S::Warning);
    assert!(tau[0].is_finite());
    assert_logged(
        &inst.log.take(),
        S::Warning,
        &[
            "|det J| < dls.threshold",
            "at q = (",
            ", 0)",
            "using damped least squares",
        ],
    );
    // The same configuration again: no new warning.
    assert_eq!(inst.set_real("qd1", 0.1), S::Ok);
    assert_eq!(inst.getReal(&vr, &mut tau), S::Ok);
    // The whole system starting stretched out (robot init.q2 = 0, the controller with it):
    // the run goes on, finite.
    let dir = tempfile::tempdir().expect("tempdir");
    let csv = dir.path().join("singular.csv");
    let mut system = System::load(&cosim::paper::system(&robustness::dist())).expect("loads");
    let mut assignments = cosim::paper::scenario_assignments(
        contact_system::scenario("fixed-rigid").expect("scenario"),
    );
    assignments.push(Assignment::parse("robot.init.q2=0").expect("valid"));
    let result = system.run(
        &assignments,
        &RunOptions {
            start_time: 0.0,
            stop_time: 0.05,
            step: 1e-5,
            output_interval: 1e-3,
            step_control: None,
        },
        &mut [&mut CsvFile::new(&csv)],
    );
    // The closed loop cannot hold the stretched arm (its commands through the damped
    // inverse drive the plant out of the floating-point range within a fraction of a
    // millisecond): the robot discards that step, and the master stops there, naming it.
    let table = cosim_engine::csv::read(&csv).expect("the CSV");
    assert!(
        table.columns.iter().flatten().all(|x| !x.is_nan()),
        "no NaN in the result ({result:?})"
    );
    let singular = table.column("controller.singular").expect("column");
    assert_eq!(singular[0], 1.0, "the run starts singular");
    match result {
        Ok(summary) => println!("stretched arm: the run completes ({} steps)", summary.steps),
        Err(e) => {
            assert!(
                e.0.contains("robot failed at t = ")
                    && e.0.contains("fmi2DoStep returned fmi2Discard"),
                "{e}"
            );
            println!("stretched arm: {}", e.0.lines().next().unwrap_or_default());
        }
    }
}

/// The environment with the tip far inside the wall (1 mm to 1e100 m, moving in or out),
/// for each contact law: huge but finite forces, no NaN; the robot fed the largest of them
/// discards the step it cannot compute (state kept) rather than producing NaN.
#[test]
fn tip_far_inside_the_wall() {
    let fmu = Fmu::open("environment");
    let mut largest: f64 = 0.0;
    for model in [1, 2, 3] {
        for depth in [1e-3, 1.0, 1e3, 1e100] {
            for vx in [0.0, 10.0, -10.0] {
                let what = format!("wall.model {model}, {depth} m inside, vx = {vx}");
                let inst = fmu.instantiate("deep");
                assert_eq!(inst.set_integer("wall.model", model), S::Ok);
                if model == 3 {
                    assert_eq!(inst.set_real("wall.lambda", 1.0), S::Ok);
                }
                inst.init(0.0, None);
                assert_eq!(inst.set_real("tip.x", 0.5 + depth), S::Ok);
                assert_eq!(inst.set_real("tip.vx", vx), S::Ok);
                assert_eq!(inst.set_real("tip.vy", 0.3), S::Ok);
                assert_eq!(inst.doStep(0.0, 1e-3, 1), S::Ok);
                let outputs = real_outputs(&inst).unwrap_or_else(|e| panic!("{what}: {e}"));
                for (name, x) in &outputs {
                    assert!(x.is_finite(), "{what}: `{name}` = {x}");
                }
                let fx = inst.real("force.fx");
                assert!(fx <= 0.0, "{what}: the wall pushes back ({fx})");
                assert!(inst.boolean("inContact"), "{what}");
                largest = largest.max(fx.abs());
            }
        }
    }
    assert!(largest > 1e100, "forces grow with the depth ({largest:e})");
    let robot = Fmu::open("robot");
    for force in [-1e6, -1e12, -largest] {
        let inst = robot.instantiate("pushed");
        inst.init(0.0, None);
        assert_eq!(inst.set_real("contact.fx", force), S::Ok);
        let before = inst.state_bytes();
        match inst.doStep(0.0, 1e-3, 1) {
            S::Ok => {}
            S::Discard => {
                let mut expected = blob::parse(&before).expect("state");
                expected.phase = phase::STEP_FAILED;
                assert_eq!(inst.state_bytes(), expected.encode(), "state kept");
            }
            s => panic!("contact force {force:e}: {s:?}"),
        }
        no_nan_outputs(&inst, &format!("robot pushed by {force:e} N"));
    }
    // The whole system with the arm starting 5 cm inside the wall: either it runs (the
    // wall pushes it out) or the master stops with the FMU's status; no NaN in the CSV.
    let dir = tempfile::tempdir().expect("tempdir");
    let csv = dir.path().join("inside.csv");
    let mut system = System::load(&cosim::paper::system(&robustness::dist())).expect("loads");
    let mut assignments = cosim::paper::scenario_assignments(
        contact_system::scenario("fixed-rigid").expect("scenario"),
    );
    assignments.push(Assignment::parse("environment.wall.x=0.3149").expect("valid"));
    let result = system.run(
        &assignments,
        &RunOptions {
            start_time: 0.0,
            stop_time: 0.02,
            step: 1e-6,
            output_interval: 1e-3,
            step_control: None,
        },
        &mut [&mut CsvFile::new(&csv)],
    );
    let table = cosim_engine::csv::read(&csv).expect("the CSV");
    assert!(
        table.columns.iter().flatten().all(|x| !x.is_nan()),
        "{result:?}"
    );
    let penetration = table.column("environment.penetration").expect("column");
    assert!(penetration[0] > 0.04, "starts inside the wall");
    if let Err(e) = &result {
        assert!(e.0.contains("failed at t ="), "{e}");
    }
}

// ---------------------------------------------------------------------------------------
// The master's own checks.

/// The master refuses a communication step or stop time that is NaN, infinite, zero or
/// negative before it touches an FMU; values given on the command line that are not
/// finite numbers are refused naming the variable; the command refuses such options.
#[test]
fn master_refuses_non_finite_options_and_values() {
    let spec = cosim::paper::system(&robustness::dist());
    let mut system = System::load(&spec).expect("loads");
    let base = RunOptions {
        start_time: 0.0,
        stop_time: 0.001,
        step: 1e-5,
        output_interval: 1e-3,
        step_control: None,
    };
    for step in [f64::NAN, f64::INFINITY, 0.0, -1e-5] {
        let e = system
            .run(
                &[],
                &RunOptions {
                    step,
                    ..base.clone()
                },
                &mut [],
            )
            .expect_err("refused");
        assert!(
            e.0.contains(&format!(
                "communication step {step}: must be finite and > 0"
            )),
            "{e}"
        );
    }
    for stop in [f64::NAN, f64::INFINITY, 0.0, -1.0] {
        let e = system
            .run(
                &[],
                &RunOptions {
                    stop_time: stop,
                    ..base.clone()
                },
                &mut [],
            )
            .expect_err("refused");
        assert!(
            e.0.contains(&format!(
                "stop time {stop}: must be finite and > start time 0"
            )),
            "{e}"
        );
    }
    for text in ["nan", "inf", "-inf", "1e400"] {
        let mut system = System::load(&spec).expect("loads");
        let a = Assignment::parse(&format!("robot.tool.k={text}")).expect("parses");
        let e = system.run(&[a], &base, &mut []).expect_err("refused");
        assert!(
            e.0.contains(&format!(
                "`robot.tool.k` is Real: '{text}' is not a finite number"
            )),
            "{e}"
        );
    }
    for (flag, value) in [
        ("--step", "-1e-5"),
        ("--step", "0"),
        ("--step", "nan"),
        ("--stop", "inf"),
    ] {
        let output = std::process::Command::new(robustness::cosim_binary())
            .args(["run", "--scenario", "fixed-rigid", flag, value])
            .output()
            .expect("cosim");
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{flag} {value}: {stderr}");
        assert!(
            stderr.contains(&format!("invalid value '{value}' for '{flag} <"))
                && stderr.contains("expected a positive number"),
            "{stderr}"
        );
    }
    // Huge but finite parameter values go to the FMU, which judges them.
    let mut system = System::load(&spec).expect("loads");
    let a = Assignment::parse("robot.L1=1e300").expect("parses");
    match system.run(&[a], &base, &mut []) {
        Ok(_) => {}
        Err(e) => assert!(e.0.contains("robot"), "{e}"),
    }
}
