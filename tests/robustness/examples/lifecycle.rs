//! A full life cycle of each packaged FMU, for valgrind (tests/robustness/valgrind.sh):
//! through fmi-rs, instantiate, set up, set parameters and inputs, initialize, step with
//! inputs and outputs, FMU states (get, set, serialize, deserialize, free), status
//! queries, a discarded step (robot), refused calls of every kind (bad sequence, unknown
//! references, null pointers, corrupted state, Model Exchange), terminate, reset, a second
//! run, free; several instances alive at once.
//!
//! Exits non-zero if any call does not return what it should.

use fmu_tests::raw::{RawLib, status};
use fmu_tests::{Fmu, STEPS, fmi2Status, fmi2StatusKind};
use std::process::ExitCode;

fn check(what: &str, got: fmi2Status, expected: fmi2Status) -> Result<(), String> {
    if got == expected {
        Ok(())
    } else {
        Err(format!("{what}: {got:?}, expected {expected:?}"))
    }
}

fn life_cycle(fmu: &Fmu) -> Result<(), String> {
    let id = fmu.id;
    let a = fmu.instantiate_logging("valgrind a");
    let b = fmu.instantiate("valgrind b");
    // Refused before initialization.
    check(
        "doStep before init",
        a.doStep(0.0, 1e-3, 1),
        fmi2Status::Error,
    )?;
    let (parameter, value) = fmu.tweakable_parameter();
    check(
        "set parameter",
        a.set_real(&parameter.name, value),
        fmi2Status::Ok,
    )?;
    check(
        "setup",
        a.setupExperiment(Some(1e-6), 0.0, Some(1.0)),
        fmi2Status::Ok,
    )?;
    check("enter", a.enterInitializationMode(), fmi2Status::Ok)?;
    a.set_inputs(0.0, 0.0);
    let _ = a.outputs();
    check("exit", a.exitInitializationMode(), fmi2Status::Ok)?;
    b.init(0.0, None);
    let first = a.run(0.0, STEPS, 0.0);
    let t: f64 = STEPS.iter().sum();
    // FMU states.
    let mut state = std::ptr::null_mut();
    check("getFMUstate", a.getFMUstate(&mut state), fmi2Status::Ok)?;
    let bytes = a.serialize(state);
    let more = a.run(t, STEPS, 1.0);
    check("setFMUstate", a.setFMUstate(state), fmi2Status::Ok)?;
    if a.run(t, STEPS, 1.0) != more {
        return Err(format!("{id}: restored state does not repeat"));
    }
    let mut copy = std::ptr::null_mut();
    check(
        "deserialize",
        a.deSerializeFMUstate(&bytes, &mut copy),
        fmi2Status::Ok,
    )?;
    check("setFMUstate copy", a.setFMUstate(copy), fmi2Status::Ok)?;
    check("free copy", a.freeFMUstate(&mut copy), fmi2Status::Ok)?;
    let mut corrupted = bytes.clone();
    corrupted[20] ^= 0x40;
    let mut refused = std::ptr::null_mut();
    check(
        "corrupted state",
        a.deSerializeFMUstate(&corrupted, &mut refused),
        fmi2Status::Error,
    )?;
    check(
        "truncated state",
        a.deSerializeFMUstate(&bytes[..bytes.len() / 2], &mut refused),
        fmi2Status::Error,
    )?;
    // Status queries.
    let mut last = 0.0;
    check(
        "last successful time",
        a.getRealStatus(&fmi2StatusKind::LastSuccessfulTime, &mut last),
        fmi2Status::Ok,
    )?;
    let mut pending = String::new();
    check(
        "pending status",
        a.getStringStatus(&fmi2StatusKind::PendingStatus, &mut pending),
        fmi2Status::Discard,
    )?;
    // Refused calls.
    let mut r = [0.0];
    check(
        "unknown vr",
        a.getReal(&[fmu.unknown_vr(fmu_tests::Ty::Real)], &mut r),
        fmi2Status::Error,
    )?;
    check("wrong time", a.doStep(123.0, 1e-3, 1), fmi2Status::Error)?;
    check("NaN step", a.doStep(t, f64::NAN, 1), fmi2Status::Error)?;
    check(
        "enter again",
        a.enterInitializationMode(),
        fmi2Status::Error,
    )?;
    if id == "robot" {
        check("huge torque", a.set_real("tau1", 1e308), fmi2Status::Ok)?;
        let t_now = a.time();
        check("discarded", a.doStep(t_now, 1e-2, 1), fmi2Status::Discard)?;
        check("restore", a.setFMUstate(state), fmi2Status::Ok)?;
    }
    check("free state", a.freeFMUstate(&mut state), fmi2Status::Ok)?;
    // A state left for fmi2FreeInstance to free.
    let mut kept = std::ptr::null_mut();
    check("kept state", b.getFMUstate(&mut kept), fmi2Status::Ok)?;
    check("terminate", a.terminate(), fmi2Status::Ok)?;
    check("reset", a.reset(), fmi2Status::Ok)?;
    a.init(0.0, None);
    a.set_real(&parameter.name, value);
    let _ = first;
    a.run(0.0, &STEPS[..4], 0.0);
    b.run(0.0, STEPS, 0.5);

    // The calls fmi-rs cannot make: null pointers, Model Exchange, null component.
    let lib = RawLib::load(fmu);
    let raw = lib.instantiate(fmu, "valgrind raw", true);
    raw.init();
    let f = raw.f();
    let mut value = [0.0f64];
    // SAFETY: a live component; the null pointers are what is checked.
    unsafe {
        let vr = [0u32];
        for (what, s) in [
            (
                "null vr",
                (f.get_real)(raw.c, std::ptr::null(), 1, value.as_mut_ptr()),
            ),
            (
                "null value",
                (f.set_real)(raw.c, vr.as_ptr(), 1, std::ptr::null()),
            ),
            (
                "null state slot",
                (f.get_fmu_state)(raw.c, std::ptr::null_mut()),
            ),
            ("model exchange", (f.enter_event_mode)(raw.c)),
            (
                "null component",
                (f.do_step)(std::ptr::null_mut(), 0.0, 1e-3, 1),
            ),
        ] {
            check(what, status(s), fmi2Status::Error)?;
        }
        check(
            "raw step",
            status((f.do_step)(raw.c, 0.0, 1e-3, 1)),
            fmi2Status::Ok,
        )?;
    }
    // Refused instantiations.
    if fmu.try_instantiate("wrong guid", "{nope}", false).is_ok() {
        return Err(format!("{id}: a wrong GUID was accepted"));
    }
    Ok(())
}

fn main() -> ExitCode {
    let mut failed = false;
    // Every FMU of the registry, the test-only ones too.
    for fmu in Fmu::every() {
        let id = fmu.id;
        match life_cycle(&fmu) {
            Ok(()) => println!("{id}: life cycle ok"),
            Err(e) => {
                eprintln!("{id}: {e}");
                failed = true;
            }
        }
    }
    if failed {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    }
}
