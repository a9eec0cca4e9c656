//! Every error path of the export layer, against every packaged FMU: each refused call
//! returns fmi2Error (or NULL) with a message naming the function and what was wrong,
//! changes nothing, and the instance keeps working afterwards.

use fmu_tests::raw::{FMI2_CO_SIMULATION, FMI2_MODEL_EXCHANGE, RawInstance, RawLib, status};
use fmu_tests::{
    Capture, Fmu, Instance, STEPS, Ty, assert_logged, assert_refused, fmi2Status, real_start,
};
use std::ffi::{CString, c_char, c_int};
use std::time::{Duration, Instant};

/// Asserts that `call` is refused with a message containing `needles`, that the
/// instance's serialized state is the same before and after, and returns.
#[track_caller]
fn refused_unchanged(inst: &Instance<'_>, call: impl FnOnce() -> fmi2Status, needles: &[&str]) {
    let before = inst.state_bytes();
    inst.log.take();
    let s = call();
    assert_refused(s, &inst.log, needles);
    assert_eq!(
        inst.state_bytes(),
        before,
        "{}: a refused call changed the instance ({needles:?})",
        inst.def.id
    );
}

/// The instance still runs exactly like a fresh one.
#[track_caller]
fn still_works(inst: &Instance<'_>, t0: f64) {
    let reference = inst.def.instantiate("reference");
    reference.init(0.0, None);
    let mut t = 0.0;
    while t < t0 {
        assert_eq!(reference.doStep(t, 1e-3, 1), fmi2Status::Ok);
        t += 1e-3;
    }
    assert_eq!(
        inst.run(t0, STEPS, 0.0),
        reference.run(t, STEPS, 0.0),
        "{}: the instance works as before after refused calls",
        inst.def.id
    );
}

#[test]
fn illegal_call_sequences() {
    for fmu in Fmu::all() {
        let inst = fmu.instantiate("sequence");
        let output = fmu.first_output().valueReference;
        let input = fmu.real_inputs()[0].valueReference;
        let mut value = [0.0];
        // Instantiated.
        refused_unchanged(
            &inst,
            || inst.doStep(0.0, 1e-3, 1),
            &["fmi2DoStep", "not allowed in state 'instantiated'"],
        );
        refused_unchanged(
            &inst,
            || inst.exitInitializationMode(),
            &["fmi2ExitInitializationMode", "state 'instantiated'"],
        );
        refused_unchanged(
            &inst,
            || inst.getReal(&[output], &mut value),
            &["fmi2GetReal", "state 'instantiated'"],
        );
        refused_unchanged(
            &inst,
            || inst.terminate(),
            &["fmi2Terminate", "state 'instantiated'"],
        );
        let mut t = 0.0;
        refused_unchanged(
            &inst,
            || inst.getRealStatus(&fmu_tests::fmi2StatusKind::LastSuccessfulTime, &mut t),
            &["fmi2GetRealStatus", "state 'instantiated'"],
        );
        // Initialization mode.
        assert_eq!(inst.setupExperiment(None, 0.0, None), fmi2Status::Ok);
        assert_eq!(inst.enterInitializationMode(), fmi2Status::Ok);
        refused_unchanged(
            &inst,
            || inst.enterInitializationMode(),
            &["fmi2EnterInitializationMode", "state 'initialization mode'"],
        );
        refused_unchanged(
            &inst,
            || inst.setupExperiment(None, 0.0, None),
            &["fmi2SetupExperiment", "state 'initialization mode'"],
        );
        refused_unchanged(
            &inst,
            || inst.doStep(0.0, 1e-3, 1),
            &["fmi2DoStep", "state 'initialization mode'"],
        );
        refused_unchanged(
            &inst,
            || inst.terminate(),
            &["fmi2Terminate", "state 'initialization mode'"],
        );
        // Step complete.
        assert_eq!(inst.exitInitializationMode(), fmi2Status::Ok);
        refused_unchanged(
            &inst,
            || inst.exitInitializationMode(),
            &["fmi2ExitInitializationMode", "state 'step complete'"],
        );
        refused_unchanged(
            &inst,
            || inst.enterInitializationMode(),
            &["fmi2EnterInitializationMode", "state 'step complete'"],
        );
        refused_unchanged(
            &inst,
            || inst.setupExperiment(None, 0.0, None),
            &["fmi2SetupExperiment", "state 'step complete'"],
        );
        still_works(&inst, 0.0);
        // Terminated.
        assert_eq!(inst.terminate(), fmi2Status::Ok);
        let t_end: f64 = STEPS.iter().sum();
        refused_unchanged(
            &inst,
            || inst.terminate(),
            &["fmi2Terminate", "state 'terminated'"],
        );
        refused_unchanged(
            &inst,
            || inst.doStep(t_end, 1e-3, 1),
            &["fmi2DoStep", "state 'terminated'"],
        );
        refused_unchanged(
            &inst,
            || inst.setReal(&[input], &[0.1]),
            &["fmi2SetReal", "state 'terminated'"],
        );
        refused_unchanged(
            &inst,
            || inst.exitInitializationMode(),
            &["fmi2ExitInitializationMode", "state 'terminated'"],
        );
        // Outputs stay readable after terminate.
        assert_eq!(inst.getReal(&[output], &mut value), fmi2Status::Ok);
        // Reset recovers.
        assert_eq!(inst.reset(), fmi2Status::Ok);
        inst.init(0.0, None);
        still_works(&inst, 0.0);
    }
}

#[test]
fn instantiate_refusals() {
    for fmu in Fmu::all() {
        let guid = fmu.guid().to_owned();
        // Wrong GUID: one character changed.
        let mut wrong = guid.clone().into_bytes();
        wrong[1] = if wrong[1] == b'0' { b'1' } else { b'0' };
        let wrong = String::from_utf8(wrong).expect("ASCII");
        let log = fmu
            .try_instantiate("wrong guid", &wrong, false)
            .err()
            .expect("a wrong GUID is refused");
        assert_logged(
            &log,
            fmi2Status::Error,
            &[
                "fmi2Instantiate",
                &format!("fmuGUID {wrong} does not match"),
                &guid,
            ],
        );
        // Empty GUID.
        let log = fmu
            .try_instantiate("empty guid", "", false)
            .err()
            .expect("an empty GUID is refused");
        assert_logged(&log, fmi2Status::Error, &["fmi2Instantiate", "fmuGUID"]);
        // Empty instance name, and one of blanks.
        for name in ["", "  \t"] {
            let log = fmu
                .try_instantiate(name, &guid, false)
                .err()
                .expect("an empty instance name is refused");
            assert_logged(
                &log,
                fmi2Status::Error,
                &["fmi2Instantiate", "instanceName is empty"],
            );
        }
        // Model Exchange, through fmi-rs's own ME instantiation.
        let log = std::sync::Arc::new(Capture::default());
        let me = fmi_rs::fmi2::FMU2::<fmi_rs::fmi2::ME>::new(
            fmu.dir(),
            fmu.id,
            "model exchange",
            &guid,
            false,
            false,
            false,
            log.clone(),
            false,
        );
        assert!(me.is_err(), "{}: Model Exchange is refused", fmu.id);
        assert_logged(
            &log.take(),
            fmi2Status::Error,
            &[
                "fmi2Instantiate",
                "fmuType = 0",
                "Co-Simulation",
                "Model Exchange",
            ],
        );

        let lib = RawLib::load(&fmu);
        // Null GUID, null instance name.
        let inst = lib.instantiate_with(Some("null guid"), FMI2_CO_SIMULATION, None, None, false);
        assert!(inst.c.is_null());
        assert_logged(
            &inst.log.take(),
            fmi2Status::Error,
            &["fmi2Instantiate", "fmuGUID is null"],
        );
        let inst = lib.instantiate_with(None, FMI2_CO_SIMULATION, Some(&guid), None, false);
        assert!(inst.c.is_null());
        assert_logged(
            &inst.log.take(),
            fmi2Status::Error,
            &["fmi2Instantiate", "instanceName is null"],
        );
        let inst = lib.instantiate_with(Some("me"), FMI2_MODEL_EXCHANGE, Some(&guid), None, false);
        assert!(inst.c.is_null());
        let inst = lib.instantiate_with(Some("type 7"), 7, Some(&guid), None, false);
        assert!(inst.c.is_null());
        assert_logged(
            &inst.log.take(),
            fmi2Status::Error,
            &["fmi2Instantiate", "fmuType = 7"],
        );
        // Null callbacks struct, and a struct with a null logger: NULL, nothing to log to.
        let name = CString::new("no callbacks").expect("no NUL");
        let guid_c = CString::new(guid.clone()).expect("no NUL");
        // SAFETY: null callbacks are what is being tested; the layer checks them.
        let c = unsafe {
            (lib.f.instantiate)(
                name.as_ptr(),
                FMI2_CO_SIMULATION,
                guid_c.as_ptr(),
                std::ptr::null(),
                std::ptr::null(),
                0,
                0,
            )
        };
        assert!(c.is_null(), "null callbacks are refused");
        #[repr(C)]
        struct NullCallbacks {
            logger: Option<unsafe extern "C" fn()>,
            allocate_memory: Option<unsafe extern "C" fn()>,
            free_memory: Option<unsafe extern "C" fn()>,
            step_finished: Option<unsafe extern "C" fn()>,
            component_environment: *mut std::ffi::c_void,
        }
        let callbacks = NullCallbacks {
            logger: None,
            allocate_memory: None,
            free_memory: None,
            step_finished: None,
            component_environment: std::ptr::null_mut(),
        };
        // SAFETY: the struct has the layout of fmi2CallbackFunctions, logger null.
        let c = unsafe {
            (lib.f.instantiate)(
                name.as_ptr(),
                FMI2_CO_SIMULATION,
                guid_c.as_ptr(),
                std::ptr::null(),
                (&callbacks as *const NullCallbacks).cast(),
                0,
                0,
            )
        };
        assert!(c.is_null(), "a null logger is refused");
        // A resource location that is not a file URI is only a warning.
        let inst = lib.instantiate_with(
            Some("resources"),
            FMI2_CO_SIMULATION,
            Some(&guid),
            Some("http://example.org/%s%n"),
            true,
        );
        assert!(!inst.c.is_null());
        assert_logged(
            &inst.log.take(),
            fmi2Status::Warning,
            &[
                "fmi2Instantiate",
                "fmuResourceLocation 'http://example.org/%s%n'",
            ],
        );
        // The library still instantiates normally afterwards.
        let inst = lib.instantiate(&fmu, "after refusals", false);
        inst.init();
    }
}

/// Messages travel through a "%s" format: '%' in GUIDs, names and categories arrives as
/// is through fmi-rs's vsnprintf-based logger proxy.
#[test]
fn messages_with_percent_signs() {
    for fmu in Fmu::all() {
        let bad = "{bad%s%n%d%x%%-guid}";
        let log = fmu
            .try_instantiate("inst%s%n%d", bad, false)
            .err()
            .expect("refused");
        assert_logged(
            &log,
            fmi2Status::Error,
            &[&format!("fmi2Instantiate: fmuGUID {bad} does not match")],
        );
        let inst = fmu.instantiate("inst%s%n%d");
        let lib = RawLib::load(&fmu);
        let raw = lib.instantiate(&fmu, "inst%s%n%d", true);
        let category = CString::new("cat%s%n%d").expect("no NUL");
        let list = [category.as_ptr()];
        // SAFETY: one valid category string.
        let s = unsafe { (raw.f().set_debug_logging)(raw.c, 1, 1, list.as_ptr()) };
        assert_refused(
            status(s),
            &raw.log,
            &["fmi2SetDebugLogging: unknown log category 'cat%s%n%d'"],
        );
        // The instance with '%' in its name works.
        inst.init(0.0, None);
        inst.run(0.0, STEPS, 0.0);
    }
}

/// The component environment reaches the logger unchanged: fmi-rs passes a pointer to
/// its own logger object, and our raw callbacks a pointer to ours; both receive messages.
#[test]
fn component_environment_reaches_the_logger() {
    for fmu in Fmu::all() {
        let a = fmu.instantiate_logging("a");
        let b = fmu.instantiate_logging("b");
        a.init(0.0, None);
        b.init(0.0, None);
        a.log.take();
        b.log.take();
        assert_refused(a.doStep(5.0, 1e-3, 1), &a.log, &["fmi2DoStep"]);
        assert!(
            b.log.take().is_empty(),
            "each instance logs to its own environment"
        );
        assert_eq!(b.doStep(0.0, 1e-3, 1), fmi2Status::Ok);
        assert_logged(
            &b.log.take(),
            fmi2Status::Ok,
            &["fmi2DoStep: t = 0, h = 0.001"],
        );
        assert!(a.log.take().is_empty());
        let lib = RawLib::load(&fmu);
        let raw = lib.instantiate(&fmu, "raw", true);
        raw.init();
        // SAFETY: live component.
        let s = unsafe { (raw.f().do_step)(raw.c, 0.0, 2e-3, 1) };
        assert_eq!(status(s), fmi2Status::Ok);
        assert_logged(
            &raw.log.take(),
            fmi2Status::Ok,
            &["fmi2DoStep: t = 0, h = 0.002"],
        );
    }
}

#[test]
fn null_arrays() {
    for fmu in Fmu::all() {
        let lib = RawLib::load(&fmu);
        let inst = lib.instantiate(&fmu, "null arrays", false);
        inst.init();
        let f = inst.f();
        let c = inst.c;
        let vr = [fmu.real_inputs()[0].valueReference];
        let null_vr = std::ptr::null::<u32>();
        let mut real = [0.0];
        let mut int = [0 as c_int; 2];
        let mut text: [*const c_char; 1] = [std::ptr::null()];
        // SAFETY: null pointers are what is being tested; everything else is valid.
        unsafe {
            let check = |s: i32, needles: &[&str]| assert_refused(status(s), &inst.log, needles);
            check(
                (f.get_real)(c, null_vr, 1, real.as_mut_ptr()),
                &["fmi2GetReal", "vr is null with nvr = 1"],
            );
            check(
                (f.get_real)(c, vr.as_ptr(), 1, std::ptr::null_mut()),
                &["fmi2GetReal", "value is null with nvr = 1"],
            );
            check(
                (f.get_integer)(c, null_vr, 2, int.as_mut_ptr()),
                &["fmi2GetInteger", "vr is null with nvr = 2"],
            );
            check(
                (f.get_integer)(c, vr.as_ptr(), 1, std::ptr::null_mut()),
                &["fmi2GetInteger", "value is null"],
            );
            check(
                (f.get_boolean)(c, null_vr, 1, int.as_mut_ptr()),
                &["fmi2GetBoolean", "vr is null"],
            );
            check(
                (f.get_boolean)(c, vr.as_ptr(), 1, std::ptr::null_mut()),
                &["fmi2GetBoolean", "value is null"],
            );
            check(
                (f.get_string)(c, null_vr, 1, text.as_mut_ptr()),
                &["fmi2GetString", "vr is null"],
            );
            check(
                (f.get_string)(c, vr.as_ptr(), 1, std::ptr::null_mut()),
                &["fmi2GetString", "value is null"],
            );
            check(
                (f.set_real)(c, null_vr, 1, real.as_ptr()),
                &["fmi2SetReal", "vr is null"],
            );
            check(
                (f.set_real)(c, vr.as_ptr(), 1, std::ptr::null()),
                &["fmi2SetReal", "value is null"],
            );
            check(
                (f.set_integer)(c, null_vr, 1, int.as_ptr()),
                &["fmi2SetInteger", "vr is null"],
            );
            check(
                (f.set_integer)(c, vr.as_ptr(), 1, std::ptr::null()),
                &["fmi2SetInteger", "value is null"],
            );
            check(
                (f.set_boolean)(c, null_vr, 1, int.as_ptr()),
                &["fmi2SetBoolean", "vr is null"],
            );
            check(
                (f.set_boolean)(c, vr.as_ptr(), 1, std::ptr::null()),
                &["fmi2SetBoolean", "value is null"],
            );
            check(
                (f.set_string)(c, null_vr, 1, text.as_ptr()),
                &["fmi2SetString", "vr is null"],
            );
            check(
                (f.set_string)(c, vr.as_ptr(), 1, std::ptr::null()),
                &["fmi2SetString", "value is null"],
            );
            check(
                (f.set_debug_logging)(c, 1, 3, std::ptr::null()),
                &[
                    "fmi2SetDebugLogging",
                    "categories is null with nCategories = 3",
                ],
            );
            // n = 0 with null arrays is a valid empty call.
            let empty = [
                (f.get_real)(c, std::ptr::null(), 0, std::ptr::null_mut()),
                (f.get_integer)(c, std::ptr::null(), 0, std::ptr::null_mut()),
                (f.get_boolean)(c, std::ptr::null(), 0, std::ptr::null_mut()),
                (f.get_string)(c, std::ptr::null(), 0, std::ptr::null_mut()),
                (f.set_real)(c, std::ptr::null(), 0, std::ptr::null()),
                (f.set_integer)(c, std::ptr::null(), 0, std::ptr::null()),
                (f.set_boolean)(c, std::ptr::null(), 0, std::ptr::null()),
                (f.set_string)(c, std::ptr::null(), 0, std::ptr::null()),
                (f.set_debug_logging)(c, 0, 0, std::ptr::null()),
            ];
            for (i, s) in empty.into_iter().enumerate() {
                assert_eq!(
                    status(s),
                    fmi2Status::Ok,
                    "empty call {i}: {:#?}",
                    inst.log.peek()
                );
            }
            // Null out-pointers of the FMU-state functions.
            assert_refused(
                status((f.get_fmu_state)(c, std::ptr::null_mut())),
                &inst.log,
                &["fmi2GetFMUstate", "FMUstate is null"],
            );
            assert_refused(
                status((f.free_fmu_state)(c, std::ptr::null_mut())),
                &inst.log,
                &["fmi2FreeFMUstate", "FMUstate is null"],
            );
            let mut state = std::ptr::null_mut();
            assert_eq!(status((f.get_fmu_state)(c, &mut state)), fmi2Status::Ok);
            assert_refused(
                status((f.serialized_fmu_state_size)(
                    c,
                    state,
                    std::ptr::null_mut(),
                )),
                &inst.log,
                &["fmi2SerializedFMUstateSize", "size is null"],
            );
            let mut size = 0;
            assert_eq!(
                status((f.serialized_fmu_state_size)(c, state, &mut size)),
                fmi2Status::Ok
            );
            assert_refused(
                status((f.serialize_fmu_state)(
                    c,
                    state,
                    std::ptr::null_mut(),
                    size,
                )),
                &inst.log,
                &["fmi2SerializeFMUstate", "serializedState is null"],
            );
            assert_refused(
                status((f.deserialize_fmu_state)(
                    c,
                    std::ptr::null(),
                    size,
                    &mut state,
                )),
                &inst.log,
                &["fmi2DeSerializeFMUstate", "serializedState is null"],
            );
            // Freeing a NULL state is a no-op.
            let mut none = std::ptr::null_mut();
            assert_eq!(status((f.free_fmu_state)(c, &mut none)), fmi2Status::Ok);
            assert_eq!(status((f.free_fmu_state)(c, &mut state)), fmi2Status::Ok);
            // Still works.
            assert_eq!(status((f.do_step)(c, 0.0, 1e-3, 1)), fmi2Status::Ok);
        }
        // Null component: fmi2Error (nothing to log to), no crash.
        // SAFETY: null component is what is being tested.
        unsafe {
            let null = std::ptr::null_mut();
            assert_eq!(status((f.do_step)(null, 0.0, 1e-3, 1)), fmi2Status::Error);
            assert_eq!(
                status((f.get_real)(null, vr.as_ptr(), 1, real.as_mut_ptr())),
                fmi2Status::Error
            );
            assert_eq!(status((f.reset)(null)), fmi2Status::Error);
            assert_eq!(status((f.enter_event_mode)(null)), fmi2Status::Error);
        }
    }
}

#[test]
fn unknown_value_references() {
    for fmu in Fmu::all() {
        let inst = fmu.instantiate("unknown vr");
        inst.init(0.0, None);
        let real = fmu.unknown_vr(Ty::Real);
        let integer = fmu.unknown_vr(Ty::Integer);
        let boolean = fmu.unknown_vr(Ty::Boolean);
        let known = fmu.first_output().valueReference;
        let mut r = [0.0; 2];
        let mut i = [0; 1];
        refused_unchanged(
            &inst,
            || inst.getReal(&[known, real], &mut r),
            &["fmi2GetReal", &format!("unknown value reference {real}")],
        );
        refused_unchanged(
            &inst,
            || inst.setReal(&[real], &[1.0]),
            &["fmi2SetReal", &format!("unknown value reference {real}")],
        );
        refused_unchanged(
            &inst,
            || inst.getInteger(&[integer], &mut i),
            &[
                "fmi2GetInteger",
                &format!("unknown value reference {integer}"),
            ],
        );
        refused_unchanged(
            &inst,
            || inst.setInteger(&[integer], &[1]),
            &[
                "fmi2SetInteger",
                &format!("unknown value reference {integer}"),
            ],
        );
        refused_unchanged(
            &inst,
            || inst.getBoolean(&[boolean], &mut i),
            &[
                "fmi2GetBoolean",
                &format!("unknown value reference {boolean}"),
            ],
        );
        refused_unchanged(
            &inst,
            || inst.setBoolean(&[boolean], &[1]),
            &[
                "fmi2SetBoolean",
                &format!("unknown value reference {boolean}"),
            ],
        );
        refused_unchanged(
            &inst,
            || inst.setReal(&[u32::MAX], &[1.0]),
            &["fmi2SetReal", "unknown value reference 4294967295"],
        );
        // Strings through the raw functions: fmi-rs's getString reads the returned
        // pointers even when the call failed.
        let lib = RawLib::load(&fmu);
        let raw = lib.instantiate(&fmu, "strings", false);
        raw.init();
        let mut text: [*const c_char; 1] = [std::ptr::null()];
        let value = CString::new("x").expect("no NUL");
        // SAFETY: valid component and arrays of one element.
        unsafe {
            assert_refused(
                status((raw.f().get_string)(
                    raw.c,
                    [0].as_ptr(),
                    1,
                    text.as_mut_ptr(),
                )),
                &raw.log,
                &[
                    "fmi2GetString",
                    "unknown value reference 0",
                    "no String variables",
                ],
            );
            assert_refused(
                status((raw.f().set_string)(
                    raw.c,
                    [3].as_ptr(),
                    1,
                    [value.as_ptr()].as_ptr(),
                )),
                &raw.log,
                &["fmi2SetString", "unknown value reference 3"],
            );
        }
        // A batch with one bad reference sets none of the good ones.
        let input = &fmu.real_inputs()[0];
        refused_unchanged(
            &inst,
            || {
                inst.setReal(
                    &[input.valueReference, real],
                    &[real_start(input) + 1.0, 0.0],
                )
            },
            &["fmi2SetReal", "unknown value reference"],
        );
        still_works(&inst, 0.0);
    }
}

#[test]
fn setting_what_cannot_be_set() {
    for fmu in Fmu::all() {
        let inst = fmu.instantiate("permissions");
        let output = fmu.first_output();
        let fixed = fmu.fixed_real_parameter();
        // An output, before initialization, in it and after.
        let set_output = || match fmu_tests::ty(output) {
            Ty::Real => inst.setReal(&[output.valueReference], &[1.0]),
            Ty::Integer => inst.setInteger(&[output.valueReference], &[1]),
            _ => inst.setBoolean(&[output.valueReference], &[1]),
        };
        let needles = [
            "fmi2Set",
            &format!("`{}` has causality output", output.name),
        ];
        refused_unchanged(&inst, set_output, &needles);
        // A fixed parameter can be set before initialization ends ...
        let value = real_start(fixed);
        assert_eq!(inst.set_real(&fixed.name, value), fmi2Status::Ok);
        assert_eq!(inst.setupExperiment(None, 0.0, None), fmi2Status::Ok);
        assert_eq!(inst.enterInitializationMode(), fmi2Status::Ok);
        assert_eq!(inst.set_real(&fixed.name, value), fmi2Status::Ok);
        refused_unchanged(&inst, set_output, &needles);
        assert_eq!(inst.exitInitializationMode(), fmi2Status::Ok);
        // ... but not afterwards.
        refused_unchanged(
            &inst,
            || inst.set_real(&fixed.name, value * 2.0 + 1.0),
            &[
                "fmi2SetReal",
                &format!("`{}` is a fixed parameter", fixed.name),
                "state 'step complete'",
            ],
        );
        refused_unchanged(&inst, set_output, &needles);
        still_works(&inst, 0.0);
    }
}

#[test]
fn bad_communication_points_and_step_sizes() {
    for fmu in Fmu::all() {
        let inst = fmu.instantiate("steps");
        inst.init(0.0, None);
        assert_eq!(inst.doStep(0.0, 1e-3, 1), fmi2Status::Ok);
        for current in [0.0, 0.0011, -1.0, f64::NAN, f64::INFINITY] {
            refused_unchanged(
                &inst,
                || inst.doStep(current, 1e-3, 1),
                &[
                    "fmi2DoStep",
                    &format!("currentCommunicationPoint = {current}"),
                ],
            );
        }
        for h in [0.0, -1e-3, -0.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            refused_unchanged(
                &inst,
                || inst.doStep(1e-3, h, 1),
                &["fmi2DoStep", &format!("communicationStepSize = {h}")],
            );
        }
        for h in [1e300, f64::MAX, 1e9] {
            let started = Instant::now();
            refused_unchanged(
                &inst,
                || inst.doStep(1e-3, h, 1),
                &[
                    "fmi2DoStep",
                    &format!("communicationStepSize = {h}"),
                    "must be <=",
                ],
            );
            assert!(
                started.elapsed() < Duration::from_secs(5),
                "a huge step is refused at once"
            );
        }
        still_works(&inst, 1e-3);
    }
}

/// A Real input with a declared range (the wall law's stiffness, damping and friction
/// coefficients, docs/model.md §11.1) refuses a value outside it when it is set, naming the
/// input, the value and the bound, and keeps the instance as it was.
#[test]
fn inputs_outside_their_declared_range_are_refused_when_set() {
    let mut checked = Vec::new();
    for fmu in Fmu::all() {
        for input in fmu.real_inputs() {
            let (lo, hi) = fmu_tests::real_bounds(input);
            let bad: Vec<(f64, String)> = [
                (lo.is_finite()).then(|| (lo - 1.0 - lo.abs(), format!("must be >= {lo}"))),
                (hi.is_finite()).then(|| (hi + 1.0 + hi.abs(), format!("must be <= {hi}"))),
            ]
            .into_iter()
            .flatten()
            .collect();
            for (value, rule) in bad {
                let inst = fmu.instantiate("bounded input");
                inst.init(0.0, None);
                assert_eq!(inst.doStep(0.0, 1e-3, 1), fmi2Status::Ok);
                refused_unchanged(
                    &inst,
                    || inst.set_real(&input.name, value),
                    &[
                        "fmi2SetReal",
                        &format!("input `{}` = {value}", input.name),
                        &format!("{rule} (declared bound); nothing of this call was set"),
                    ],
                );
                assert_eq!(inst.doStep(1e-3, 1e-3, 1), fmi2Status::Ok);
                checked.push(format!("{}.{}", fmu.id, input.name));
            }
        }
    }
    for name in [
        "robot.law.k",
        "robot.law.d",
        "robot.law.mu",
        "robot.law.vEps",
    ] {
        assert!(
            checked.iter().any(|c| c == name),
            "{name} has no declared range: {checked:?}"
        );
    }
    // law.vEps = 0 lies in its declared range [0, inf) but divides the friction law: a
    // step with the law valid is discarded, naming it, with the state kept.
    let robot = Fmu::all()
        .into_iter()
        .find(|f| f.id == "robot")
        .expect("the robot");
    let inst = robot.instantiate("vEps zero");
    inst.init(0.0, None);
    assert_eq!(inst.set_boolean("law.valid", true), fmi2Status::Ok);
    assert_eq!(inst.set_real("law.vEps", 0.0), fmi2Status::Ok);
    inst.log.take();
    assert_eq!(inst.doStep(0.0, 1e-3, 1), fmi2Status::Discard);
    assert_logged(
        &inst.log.take(),
        fmi2Status::Discard,
        &[
            "fmi2DoStep",
            "input `law.vEps` = 0: must be > 0",
            "state kept at t = 0",
        ],
    );
    assert_eq!(
        inst.time(),
        0.0,
        "the discarded step kept the time and the state"
    );
}

#[test]
fn non_finite_inputs_are_refused_at_do_step() {
    for fmu in Fmu::all() {
        for input in fmu.real_inputs() {
            for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                let inst = fmu.instantiate("nan input");
                inst.init(0.0, None);
                assert_eq!(inst.doStep(0.0, 1e-3, 1), fmi2Status::Ok);
                let good = real_start(input);
                assert_eq!(inst.set_real(&input.name, bad), fmi2Status::Ok);
                refused_unchanged(
                    &inst,
                    || inst.doStep(1e-3, 1e-3, 1),
                    &[
                        "fmi2DoStep",
                        &format!("input `{}` = {bad}", input.name),
                        "t = 0.001",
                    ],
                );
                assert_eq!(inst.time(), 1e-3, "the time is kept");
                // Reading outputs that depend on it is refused too, naming it.
                let mut out = vec![0.0; 1];
                let reals =
                    fmu.variables(fmi_rs::model_description::fmi2::Causality::Output, Ty::Real);
                if let Some(first) = reals.first() {
                    assert_refused(
                        inst.getReal(&[first.valueReference], &mut out),
                        &inst.log,
                        &["fmi2GetReal", &format!("input `{}` = {bad}", input.name)],
                    );
                }
                assert_eq!(inst.set_real(&input.name, good), fmi2Status::Ok);
                assert_eq!(
                    inst.doStep(1e-3, 1e-3, 1),
                    fmi2Status::Ok,
                    "{:#?}",
                    inst.log.peek()
                );
                assert_eq!(inst.time(), 2e-3);
            }
        }
    }
}

#[test]
fn input_derivatives_are_checked_and_honoured() {
    let robot = Fmu::open("robot");
    let lib = RawLib::load(&robot);
    let inst = lib.instantiate(&robot, "input derivatives", true);
    inst.init();
    let f = inst.f();
    let c = inst.c;
    let vr = |name: &str| {
        robot
            .md
            .variable_by_name(name)
            .unwrap_or_else(|_| panic!("{name}"))
            .valueReference
    };
    let call = |refs: &[u32], orders: &[c_int], values: &[f64]| {
        // SAFETY: live component, n references, orders and values.
        status(unsafe {
            (f.set_real_input_derivatives)(
                c,
                refs.as_ptr(),
                refs.len(),
                orders.as_ptr(),
                values.as_ptr(),
            )
        })
    };
    let (tau1, fx) = (vr("tau1"), vr("contact.fx"));
    // Each refusal names what is wrong, and nothing of the call is kept.
    for (refs, orders, values, needles) in [
        (
            vec![tau1, vr("q1")],
            vec![1, 1],
            vec![1.0, 2.0],
            vec!["`q1` is not a Real input"],
        ),
        (
            vec![tau1],
            vec![0],
            vec![1.0],
            vec!["order 0 for `tau1`", "must be >= 1"],
        ),
        (
            vec![fx],
            vec![1],
            vec![f64::NAN],
            vec!["derivative of `contact.fx` = NaN", "finite"],
        ),
        (
            vec![tau1, 9999],
            vec![1, 1],
            vec![1.0, 1.0],
            vec!["unknown value reference 9999"],
        ),
    ] {
        assert_refused(
            call(&refs, &orders, &values),
            &inst.log,
            &[&["fmi2SetRealInputDerivatives"][..], &needles[..]].concat(),
        );
    }
    // A second derivative is accepted and ignored, with a warning that says so.
    assert_eq!(call(&[tau1], &[2], &[5.0]), fmi2Status::Warning);
    assert_logged(
        &inst.log.take(),
        fmi2Status::Warning,
        &["order-2 derivative of `tau1` is ignored"],
    );
    // A first derivative is honoured: the same step with and without it differs, and
    // the step after it (with none set) holds the inputs again.
    let q1 = |c: *mut std::ffi::c_void| {
        let mut x = [0.0];
        // SAFETY: live component, one reference, room for one value.
        let s = status(unsafe { (f.get_real)(c, [vr("q1")].as_ptr(), 1, x.as_mut_ptr()) });
        assert_eq!(s, fmi2Status::Ok);
        x[0]
    };
    let held = lib.instantiate(&robot, "held", false);
    let cleared = lib.instantiate(&robot, "cleared by hand", false);
    held.init();
    cleared.init();
    let set = |c, refs: &[u32], values: &[f64]| {
        let orders = vec![1 as c_int; refs.len()];
        // SAFETY: live component, n references, orders and values.
        status(unsafe {
            (f.set_real_input_derivatives)(
                c,
                refs.as_ptr(),
                refs.len(),
                orders.as_ptr(),
                values.as_ptr(),
            )
        })
    };
    assert_eq!(set(inst.c, &[tau1, fx], &[50.0, -20.0]), fmi2Status::Ok);
    assert_eq!(set(cleared.c, &[tau1, fx], &[50.0, -20.0]), fmi2Status::Ok);
    let step = |c, t| {
        // SAFETY: live component.
        assert_eq!(
            status(unsafe { (f.do_step)(c, t, 1e-3, 1) }),
            fmi2Status::Ok
        );
    };
    for i in [&inst, &held, &cleared] {
        step(i.c, 0.0);
    }
    assert_ne!(q1(inst.c), q1(held.c), "the ramp moves the arm differently");
    assert_eq!(q1(inst.c), q1(cleared.c));
    // The derivatives held for that step only: a step without setting them again is the
    // step of one whose derivatives were set to zero.
    assert_eq!(set(cleared.c, &[tau1, fx], &[0.0, 0.0]), fmi2Status::Ok);
    step(inst.c, 1e-3);
    step(cleared.c, 1e-3);
    assert_eq!(
        q1(inst.c),
        q1(cleared.c),
        "the derivatives are cleared after a step"
    );
}

#[test]
fn unsupported_functions() {
    for fmu in Fmu::all() {
        let lib = RawLib::load(&fmu);
        let inst = lib.instantiate(&fmu, "unsupported", false);
        inst.init();
        let f = inst.f();
        let c = inst.c;
        let mut x = [0.0; 4];
        let mut flags = [0 as c_int; 2];
        let vr = [0u32];
        let order = [1 as c_int];
        let mut info = [0u8; 64];
        let me = "Model Exchange functions are not supported";
        let mut checked = 0;
        let mut check = |function: &str, s: i32, needle: &str| {
            assert_refused(status(s), &inst.log, &[function, needle]);
            checked += 1;
        };
        // SAFETY: valid component and buffers; the functions refuse without using them.
        unsafe {
            check("fmi2EnterEventMode", (f.enter_event_mode)(c), me);
            check(
                "fmi2NewDiscreteStates",
                (f.new_discrete_states)(c, info.as_mut_ptr().cast()),
                me,
            );
            check(
                "fmi2EnterContinuousTimeMode",
                (f.enter_continuous_time_mode)(c),
                me,
            );
            check(
                "fmi2CompletedIntegratorStep",
                (f.completed_integrator_step)(c, 1, &mut flags[0], &mut flags[1]),
                me,
            );
            check("fmi2SetTime", (f.set_time)(c, 0.0), me);
            check(
                "fmi2SetContinuousStates",
                (f.set_continuous_states)(c, x.as_ptr(), 0),
                me,
            );
            check(
                "fmi2GetDerivatives",
                (f.get_derivatives)(c, x.as_mut_ptr(), 0),
                me,
            );
            check(
                "fmi2GetEventIndicators",
                (f.get_event_indicators)(c, x.as_mut_ptr(), 0),
                me,
            );
            check(
                "fmi2GetContinuousStates",
                (f.get_continuous_states)(c, x.as_mut_ptr(), 0),
                me,
            );
            check(
                "fmi2GetNominalsOfContinuousStates",
                (f.get_nominals_of_continuous_states)(c, x.as_mut_ptr(), 0),
                me,
            );
            let mut dv = [0.0];
            check(
                "fmi2GetDirectionalDerivative",
                (f.get_directional_derivative)(
                    c,
                    vr.as_ptr(),
                    1,
                    vr.as_ptr(),
                    1,
                    x.as_ptr(),
                    dv.as_mut_ptr(),
                ),
                "providesDirectionalDerivative = false",
            );
            if fmu
                .md
                .coSimulation
                .as_ref()
                .is_some_and(|cs| cs.canInterpolateInputs)
            {
                // Honoured (`input_derivatives_are_checked_and_honoured`): it refuses only
                // what is wrong, here an order of 0.
                let zero = [0 as c_int];
                check(
                    "fmi2SetRealInputDerivatives",
                    (f.set_real_input_derivatives)(c, vr.as_ptr(), 1, zero.as_ptr(), x.as_ptr()),
                    "must be >= 1",
                );
            } else {
                check(
                    "fmi2SetRealInputDerivatives",
                    (f.set_real_input_derivatives)(c, vr.as_ptr(), 1, order.as_ptr(), x.as_ptr()),
                    "canInterpolateInputs = false",
                );
            }
            check(
                "fmi2GetRealOutputDerivatives",
                (f.get_real_output_derivatives)(c, vr.as_ptr(), 1, order.as_ptr(), dv.as_mut_ptr()),
                "maxOutputDerivativeOrder = 0",
            );
            check(
                "fmi2CancelStep",
                (f.cancel_step)(c),
                "no step is in progress",
            );
        }
        assert_eq!(checked, 14, "the 10 Model Exchange functions and 4 others");
        // SAFETY: live component.
        assert_eq!(
            status(unsafe { (f.do_step)(c, 0.0, 1e-3, 1) }),
            fmi2Status::Ok
        );
        // The same through fmi-rs.
        let inst = fmu.instantiate("directional");
        inst.init(0.0, None);
        let mut dv = [0.0];
        assert_refused(
            inst.getDirectionalDerivative(&[0], &[0], &[1.0], &mut dv),
            &inst.log,
            &["fmi2GetDirectionalDerivative"],
        );
        assert_refused(
            inst.cancelStep(),
            &inst.log,
            &["fmi2CancelStep", "state 'step complete'"],
        );
    }
}

fn set_categories(inst: &RawInstance<'_>, on: bool, names: &[&str]) -> fmi2Status {
    let names: Vec<CString> = names
        .iter()
        .map(|n| CString::new(*n).expect("no NUL"))
        .collect();
    let ptrs: Vec<*const c_char> = names.iter().map(|n| n.as_ptr()).collect();
    // SAFETY: `ptrs` holds valid strings for the duration of the call.
    status(unsafe {
        (inst.f().set_debug_logging)(inst.c, c_int::from(on), ptrs.len(), ptrs.as_ptr())
    })
}

/// Provokes one Ok-category (information), one Discard and one Error message and returns
/// which categories arrived.
fn probe(inst: &RawInstance<'_>) -> Vec<String> {
    inst.log.take();
    let mut value = 0;
    let mut t = 0.0;
    // SAFETY: live, initialized component; valid out-pointers.
    unsafe {
        (inst.f().get_real_status)(inst.c, 2, &mut t);
        assert_eq!(
            status((inst.f().do_step)(inst.c, t, 1e-3, 1)),
            fmi2Status::Ok
        );
        assert_eq!(
            status((inst.f().get_status)(inst.c, 0, &mut value)),
            fmi2Status::Discard
        );
        assert_eq!(
            status((inst.f().do_step)(inst.c, -1.0, 1e-3, 1)),
            fmi2Status::Error
        );
    }
    let mut categories: Vec<String> = inst.log.take().into_iter().map(|m| m.category).collect();
    categories.dedup();
    categories
}

#[test]
fn debug_logging_categories() {
    for fmu in Fmu::all() {
        let lib = RawLib::load(&fmu);
        let all = ["logAll", "logStatusDiscard", "logStatusError"];
        // loggingOn at instantiation: every category.
        let inst = lib.instantiate(&fmu, "logging", true);
        inst.init();
        assert_eq!(probe(&inst), all);
        // Categories the model description lists are accepted, unknown ones refused
        // without changing anything.
        assert_eq!(set_categories(&inst, false, &["logAll"]), fmi2Status::Ok);
        assert!(probe(&inst).is_empty(), "logAll off silences everything");
        assert_eq!(set_categories(&inst, true, &["logAll"]), fmi2Status::Ok);
        assert_eq!(probe(&inst), all);
        assert_eq!(
            set_categories(&inst, false, &["logStatusError"]),
            fmi2Status::Ok
        );
        assert_eq!(
            probe(&inst),
            ["logAll", "logStatusDiscard"],
            "logStatusError off silences errors, even with logAll on"
        );
        assert_eq!(
            set_categories(&inst, false, &["logStatusDiscard", "logAll"]),
            fmi2Status::Ok
        );
        assert!(probe(&inst).is_empty());
        assert_eq!(
            set_categories(&inst, true, &["logStatusDiscard"]),
            fmi2Status::Ok
        );
        assert_eq!(probe(&inst), ["logStatusDiscard"]);
        // Unknown: refused (the error category is on again to see the message), nothing
        // else of the list applied.
        assert_eq!(
            set_categories(&inst, true, &["logStatusError"]),
            fmi2Status::Ok
        );
        let s = set_categories(&inst, true, &["logAll", "logNope"]);
        assert_refused(
            s,
            &inst.log,
            &[
                "fmi2SetDebugLogging",
                "unknown log category 'logNope'",
                "logStatusWarning",
            ],
        );
        assert_eq!(probe(&inst), ["logStatusDiscard", "logStatusError"]);
        // A null string in the list is refused too.
        let list = [std::ptr::null::<c_char>()];
        // SAFETY: a list of one null pointer is what is being tested.
        let s = unsafe { (inst.f().set_debug_logging)(inst.c, 1, 1, list.as_ptr()) };
        assert_refused(
            status(s),
            &inst.log,
            &["fmi2SetDebugLogging", "unknown log category '(null)'"],
        );
        // loggingOn = false with no categories: everything but discards and errors off.
        // SAFETY: n = 0, no list.
        let s = unsafe { (inst.f().set_debug_logging)(inst.c, 0, 0, std::ptr::null()) };
        assert_eq!(status(s), fmi2Status::Ok);
        assert_eq!(probe(&inst), ["logStatusDiscard", "logStatusError"]);
        // loggingOn = true with no categories: everything on.
        // SAFETY: n = 0, no list.
        let s = unsafe { (inst.f().set_debug_logging)(inst.c, 1, 0, std::ptr::null()) };
        assert_eq!(status(s), fmi2Status::Ok);
        assert_eq!(probe(&inst), all);
        // Instantiated with loggingOn = false: only discards and errors.
        let quiet = lib.instantiate(&fmu, "quiet", false);
        quiet.init();
        assert_eq!(probe(&quiet), ["logStatusDiscard", "logStatusError"]);
        // Debug logging can be changed before initialization as well.
        let early = lib.instantiate(&fmu, "early", false);
        assert_eq!(set_categories(&early, true, &["logAll"]), fmi2Status::Ok);
        early.init();
        assert_eq!(probe(&early), all);
    }
}

/// A step the model cannot compute (the robot driven by an absurd torque) is discarded:
/// fmi2Discard with the reason, the state kept at the last communication point, then the
/// step-failed state of FMI 2.0: status queries, reads, terminate and reset work,
/// stepping does not.
#[test]
fn discarded_step() {
    let fmu = Fmu::open("robot");
    let inst = fmu.instantiate_logging("discard");
    inst.init(0.0, None);
    inst.run(0.0, &STEPS[..2], 0.0);
    let t: f64 = STEPS[..2].iter().sum();
    let before = inst.state_bytes();
    let outputs = inst.outputs();
    inst.log.take();
    assert_eq!(inst.set_real("tau1", 1e308), fmi2Status::Ok);
    assert_eq!(inst.doStep(t, 1e-2, 1), fmi2Status::Discard);
    assert_logged(
        &inst.log.take(),
        fmi2Status::Discard,
        &[
            "fmi2DoStep",
            &format!("step from t = {t} by 0.01 discarded"),
            "non-finite",
        ],
    );
    assert_eq!(inst.time(), t, "fmi2LastSuccessfulTime");
    let mut terminated = -1;
    assert_eq!(
        inst.getBooleanStatus(&fmu_tests::fmi2StatusKind::Terminated, &mut terminated),
        fmi2Status::Ok
    );
    assert_eq!(terminated, 0);
    // The states are those before the step; the outputs are those of the states kept.
    assert_eq!(
        inst.set_real("tau1", 0.0),
        fmi2Status::Error,
        "no inputs in step failed"
    );
    inst.log.take();
    assert_eq!(inst.outputs().len(), outputs.len(), "outputs are readable");
    let states = ["q1", "q2", "qd1", "qd2"].map(|n| inst.real(n).to_bits());
    let reference = fmu.instantiate("reference");
    reference.init(0.0, None);
    reference.run(0.0, &STEPS[..2], 0.0);
    assert_eq!(
        states,
        ["q1", "q2", "qd1", "qd2"].map(|n| reference.real(n).to_bits())
    );
    assert_refused(
        inst.doStep(t, 1e-3, 1),
        &inst.log,
        &["fmi2DoStep", "state 'step failed'"],
    );
    // The FMU state taken before the failed step brings the instance back.
    let mut state = std::ptr::null_mut();
    assert_eq!(
        inst.deSerializeFMUstate(&before, &mut state),
        fmi2Status::Ok
    );
    assert_eq!(inst.setFMUstate(state), fmi2Status::Ok);
    assert_eq!(inst.freeFMUstate(&mut state), fmi2Status::Ok);
    assert_eq!(inst.run(t, STEPS, 0.0), reference.run(t, STEPS, 0.0));
    // Terminate and reset from step failed.
    assert_eq!(inst.set_real("tau1", 1e308), fmi2Status::Ok);
    let t2 = STEPS.iter().fold(t, |a, h| a + h);
    assert_eq!(inst.doStep(t2, 1e-2, 1), fmi2Status::Discard);
    assert_eq!(inst.terminate(), fmi2Status::Ok);
    assert_eq!(inst.reset(), fmi2Status::Ok);
    inst.init(0.0, None);
    inst.run(0.0, STEPS, 0.0);
}
