//! The life cycle driven directly, without the C ABI: every allowed transition, and every
//! call of the state machine in every reachable state against one table. (`fatal` is never
//! entered by this layer; `fmi2CancelStep`, the String and serialization functions and
//! `fmi2SetDebugLogging` check their state in `ffi` and are covered through the C ABI by
//! tests/robustness/bad_input.rs::every_call_in_every_state.)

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
