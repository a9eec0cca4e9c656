//! The whole FMI 2.0 Co-Simulation life cycle of every packaged FMU, through fmi-rs.

use fmu_tests::raw::{RawLib, status};
use fmu_tests::{Fmu, STEPS, assert_logged, assert_refused, fmi2Status, fmi2StatusKind};

#[test]
fn version_and_types_platform() {
    for fmu in Fmu::all() {
        let instance = fmu.instantiate("version");
        assert_eq!(instance.getVersion(), "2.0", "{}", fmu.id);
        assert_eq!(instance.getTypesPlatform(), "default", "{}", fmu.id);
    }
}

/// The FMUs these generic tests run against are the registry's paper FMUs, those the
/// packer puts into dist/ (the list is derived from the registry, not written again here).
#[test]
fn the_tested_fmus_are_the_packed_ones() {
    let packed: Vec<&str> = fmu_packer::paper_fmus()
        .expect("declarations")
        .iter()
        .map(|f| f.model_identifier)
        .collect();
    let tested: Vec<&str> = Fmu::all().iter().map(|f| f.id).collect();
    assert_eq!(packed, tested);
    let paper: Vec<&str> = contact_system::paper_fmus()
        .map(|f| f.model_identifier())
        .collect();
    assert_eq!(tested, paper);
}

/// Instantiate, set up (with tolerance, without stop time), initialize with inputs set,
/// read outputs, step with variable step sizes, query the status functions, terminate,
/// reset and run again with the same results.
#[test]
fn whole_life_cycle_with_reset() {
    for fmu in Fmu::all() {
        let inst = fmu.instantiate_logging("lifecycle");
        let run_once = |first: bool| -> Vec<Vec<u64>> {
            // Tolerance defined, stop time not (the stop time value is ignored).
            assert_eq!(
                inst.setupExperiment(Some(1e-6), 0.0, None),
                fmi2Status::Ok,
                "{}",
                fmu.id
            );
            assert_eq!(inst.enterInitializationMode(), fmi2Status::Ok);
            inst.set_inputs(0.0, 0.0);
            let at_init = inst.outputs();
            assert_eq!(inst.exitInitializationMode(), fmi2Status::Ok);
            let mut recorded = vec![at_init];
            let mut t = 0.0;
            for &h in STEPS {
                inst.set_inputs(t, 0.0);
                assert_eq!(
                    inst.doStep(t, h, 1),
                    fmi2Status::Ok,
                    "{:#?}",
                    inst.log.peek()
                );
                t += h;
                recorded.push(inst.outputs());
                let mut last = f64::NAN;
                assert_eq!(
                    inst.getRealStatus(&fmi2StatusKind::LastSuccessfulTime, &mut last),
                    fmi2Status::Ok
                );
                assert_eq!(last, t, "fmi2LastSuccessfulTime");
                let mut terminated = -1;
                assert_eq!(
                    inst.getBooleanStatus(&fmi2StatusKind::Terminated, &mut terminated),
                    fmi2Status::Ok
                );
                assert_eq!(terminated, 0, "no stop time: the FMU never asks to stop");
            }
            let mut pending = String::from("unchanged");
            assert_eq!(
                inst.getStringStatus(&fmi2StatusKind::PendingStatus, &mut pending),
                fmi2Status::Discard
            );
            assert_logged(
                &inst.log.take(),
                fmi2Status::Discard,
                &["fmi2GetStringStatus", "fmi2PendingStatus"],
            );
            // Status kinds of the wrong type.
            let mut real = 0.0;
            assert_refused(
                inst.getRealStatus(&fmi2StatusKind::Terminated, &mut real),
                &inst.log,
                &["fmi2GetRealStatus", "status kind 3"],
            );
            let mut integer = 0;
            assert_refused(
                inst.getIntegerStatus(&fmi2StatusKind::LastSuccessfulTime, &mut integer),
                &inst.log,
                &["fmi2GetIntegerStatus"],
            );
            assert_eq!(inst.terminate(), fmi2Status::Ok);
            // Values stay readable after terminate.
            assert_eq!(&inst.outputs(), recorded.last().expect("steps"));
            let mut last = f64::NAN;
            assert_eq!(
                inst.getRealStatus(&fmi2StatusKind::LastSuccessfulTime, &mut last),
                fmi2Status::Ok
            );
            assert_eq!(last, t);
            if first {
                assert_eq!(inst.reset(), fmi2Status::Ok);
            }
            recorded
        };
        let first = run_once(true);
        let second = run_once(false);
        assert_eq!(
            first, second,
            "{}: a reset instance repeats its run",
            fmu.id
        );
        // A fresh instance gives the same results too.
        let fresh = fmu.instantiate("fresh");
        assert_eq!(fresh.setupExperiment(None, 0.0, None), fmi2Status::Ok);
        assert_eq!(fresh.enterInitializationMode(), fmi2Status::Ok);
        fresh.set_inputs(0.0, 0.0);
        let mut third = vec![fresh.outputs()];
        assert_eq!(fresh.exitInitializationMode(), fmi2Status::Ok);
        third.extend(fresh.run(0.0, STEPS, 0.0));
        assert_eq!(
            first, third,
            "{}: a fresh instance gives the same run",
            fmu.id
        );
    }
}

/// Reset from every state brings the instance back to `instantiated` with its start
/// values.
#[test]
fn reset_from_every_state() {
    for fmu in Fmu::all() {
        let reference = fmu.instantiate("reference");
        let start_bytes = reference.state_bytes();
        let inst = fmu.instantiate("reset");
        // Instantiated.
        assert_eq!(inst.reset(), fmi2Status::Ok);
        assert_eq!(inst.state_bytes(), start_bytes);
        // Initialization mode.
        assert_eq!(inst.setupExperiment(None, 0.5, None), fmi2Status::Ok);
        assert_eq!(inst.enterInitializationMode(), fmi2Status::Ok);
        assert_eq!(inst.reset(), fmi2Status::Ok);
        assert_eq!(inst.state_bytes(), start_bytes);
        // Step complete, after steps with changed inputs.
        inst.init(0.0, None);
        inst.run(0.0, STEPS, 1.0);
        assert_eq!(inst.reset(), fmi2Status::Ok);
        assert_eq!(inst.state_bytes(), start_bytes);
        // Terminated.
        inst.init(0.0, None);
        inst.run(0.0, STEPS, 1.0);
        assert_eq!(inst.terminate(), fmi2Status::Ok);
        assert_eq!(inst.reset(), fmi2Status::Ok);
        assert_eq!(inst.state_bytes(), start_bytes);
        // And it runs again.
        inst.init(0.0, None);
        assert_eq!(inst.run(0.0, STEPS, 0.0), reference_run(&fmu));
    }
}

fn reference_run(fmu: &Fmu) -> Vec<Vec<u64>> {
    let inst = fmu.instantiate("reference run");
    inst.init(0.0, None);
    inst.run(0.0, STEPS, 0.0)
}

/// With a stop time the FMU steps up to it exactly, then says it wants to terminate, and
/// refuses to step past it.
#[test]
fn stop_time_and_terminated_status() {
    for fmu in Fmu::all() {
        let inst = fmu.instantiate("stop");
        let stop = 0.01;
        inst.init(0.0, Some(stop));
        let mut t = 0.0;
        for _ in 0..10 {
            let mut terminated = -1;
            assert_eq!(
                inst.getBooleanStatus(&fmi2StatusKind::Terminated, &mut terminated),
                fmi2Status::Ok
            );
            assert_eq!(terminated, 0, "t = {t} < stop time");
            assert_eq!(inst.doStep(t, 1e-3, 1), fmi2Status::Ok);
            t += 1e-3;
        }
        let mut terminated = -1;
        assert_eq!(
            inst.getBooleanStatus(&fmi2StatusKind::Terminated, &mut terminated),
            fmi2Status::Ok
        );
        assert_eq!(terminated, 1, "at the stop time the FMU wants to terminate");
        let before = inst.state_bytes();
        assert_refused(
            inst.doStep(t, 1e-3, 1),
            &inst.log,
            &["fmi2DoStep", "stop time"],
        );
        assert_eq!(inst.state_bytes(), before);
        assert_eq!(inst.terminate(), fmi2Status::Ok);
    }
}

/// FMU Compliance Checker style: stopTimeDefined = false with any stop time value, and a
/// start time other than 0.
#[test]
fn setup_experiment_variants() {
    for fmu in Fmu::all() {
        let lib = RawLib::load(&fmu);
        for (tolerance_defined, tolerance, stop_defined, stop) in [
            (0, 0.0, 0, 0.0),
            (0, f64::NAN, 0, f64::NAN),
            (1, 1e-4, 0, -5.0),
            (0, 0.0, 1, 10.0),
            (1, 1e-8, 1, 1.0),
        ] {
            let inst = lib.instantiate(&fmu, "setup", false);
            let f = inst.f();
            // SAFETY: live component of this library.
            unsafe {
                assert_eq!(
                    status((f.setup_experiment)(
                        inst.c,
                        tolerance_defined,
                        tolerance,
                        0.25,
                        stop_defined,
                        stop
                    )),
                    fmi2Status::Ok,
                    "{:#?}",
                    inst.log.peek()
                );
                assert_eq!(
                    status((f.enter_initialization_mode)(inst.c)),
                    fmi2Status::Ok
                );
                assert_eq!(status((f.exit_initialization_mode)(inst.c)), fmi2Status::Ok);
                assert_eq!(status((f.do_step)(inst.c, 0.25, 0.5, 1)), fmi2Status::Ok);
                let mut t = 0.0;
                assert_eq!(
                    status((f.get_real_status)(inst.c, 2, &mut t)),
                    fmi2Status::Ok
                );
                assert_eq!(t, 0.75);
            }
        }
        // A stop time before the start time is refused.
        let inst = lib.instantiate(&fmu, "setup", false);
        // SAFETY: live component of this library.
        let s = unsafe { (inst.f().setup_experiment)(inst.c, 0, 0.0, 1.0, 1, 0.5) };
        assert_refused(
            status(s),
            &inst.log,
            &["fmi2SetupExperiment", "stopTime = 0.5"],
        );
        // SAFETY: as above.
        let s = unsafe { (inst.f().setup_experiment)(inst.c, 0, 0.0, f64::NAN, 0, 0.0) };
        assert_refused(
            status(s),
            &inst.log,
            &["fmi2SetupExperiment", "startTime = NaN"],
        );
        // A start time other than 0 is where stepping begins.
        let inst = fmu.instantiate("start 2");
        inst.init(2.0, None);
        assert_eq!(inst.time(), 2.0);
        assert_refused(
            inst.doStep(0.0, 1e-3, 1),
            &inst.log,
            &["fmi2DoStep", "currentCommunicationPoint = 0", "time 2"],
        );
        assert_eq!(inst.doStep(2.0, 1e-3, 1), fmi2Status::Ok);
        assert_eq!(inst.time(), 2.001);
    }
}

/// fmi2GetStatus and friends, as FMI 2.0 §4.2.3 says: only after a step (not in
/// instantiated or initialization mode), and fmi2Discard for a status the slave cannot
/// provide (fmi2DoStepStatus and fmi2PendingStatus exist only after fmi2Pending, which
/// these FMUs never return).
#[test]
fn status_functions() {
    for fmu in Fmu::all() {
        let lib = RawLib::load(&fmu);
        // Logging on: fmi2Discard messages are only sent when asked for.
        let inst = lib.instantiate(&fmu, "status", true);
        let f = inst.f();
        let mut value = -1;
        let mut real = -1.0;
        // SAFETY: live component, valid out-pointers.
        unsafe {
            assert_refused(
                status((f.get_status)(inst.c, 0, &mut value)),
                &inst.log,
                &["fmi2GetStatus", "not allowed in state 'instantiated'"],
            );
            assert_refused(
                status((f.get_real_status)(inst.c, 2, &mut real)),
                &inst.log,
                &["fmi2GetRealStatus", "not allowed in state 'instantiated'"],
            );
            assert_refused(
                status((f.get_boolean_status)(inst.c, 3, &mut value)),
                &inst.log,
                &[
                    "fmi2GetBooleanStatus",
                    "not allowed in state 'instantiated'",
                ],
            );
        }
        inst.init();
        // SAFETY: live component, valid out-pointers.
        unsafe {
            assert_eq!(status((f.do_step)(inst.c, 0.0, 1e-3, 1)), fmi2Status::Ok);
            assert_eq!(
                status((f.get_status)(inst.c, 0, &mut value)),
                fmi2Status::Discard
            );
            assert_logged(
                &inst.log.take(),
                fmi2Status::Discard,
                &["fmi2GetStatus", "fmi2DoStepStatus"],
            );
            for kind in [1, 2, 3, 7] {
                assert_refused(
                    status((f.get_status)(inst.c, kind, &mut value)),
                    &inst.log,
                    &["fmi2GetStatus", &format!("status kind {kind}")],
                );
            }
            assert_refused(
                status((f.get_status)(inst.c, 0, std::ptr::null_mut())),
                &inst.log,
                &["fmi2GetStatus", "value is null"],
            );
            assert_eq!(
                status((f.get_real_status)(inst.c, 2, &mut real)),
                fmi2Status::Ok
            );
            assert_eq!(real, 1e-3);
            assert_refused(
                status((f.get_real_status)(inst.c, 2, std::ptr::null_mut())),
                &inst.log,
                &["fmi2GetRealStatus", "value is null"],
            );
            assert_eq!(
                status((f.get_boolean_status)(inst.c, 3, &mut value)),
                fmi2Status::Ok
            );
            assert_eq!(value, 0);
            let mut text: *const std::ffi::c_char = std::ptr::null();
            assert_eq!(
                status((f.get_string_status)(inst.c, 1, &mut text)),
                fmi2Status::Discard
            );
            assert_logged(
                &inst.log.take(),
                fmi2Status::Discard,
                &["fmi2GetStringStatus", "fmi2PendingStatus"],
            );
            assert_refused(
                status((f.get_integer_status)(inst.c, 0, &mut value)),
                &inst.log,
                &["fmi2GetIntegerStatus"],
            );
            assert_eq!(status((f.terminate)(inst.c)), fmi2Status::Ok);
            assert_eq!(
                status((f.get_real_status)(inst.c, 2, &mut real)),
                fmi2Status::Ok
            );
            assert_eq!(real, 1e-3);
        }
    }
}

/// fmi2FreeInstance in every state, without fmi2Terminate; the library stays usable.
#[test]
fn free_instance_in_every_state() {
    for fmu in Fmu::all() {
        {
            let _instantiated = fmu.instantiate("free 1");
        }
        {
            let inst = fmu.instantiate("free 2");
            assert_eq!(inst.setupExperiment(None, 0.0, None), fmi2Status::Ok);
            assert_eq!(inst.enterInitializationMode(), fmi2Status::Ok);
        }
        {
            let inst = fmu.instantiate("free 3");
            inst.init(0.0, None);
            inst.run(0.0, STEPS, 0.0);
            // No terminate: dropping frees the instance.
        }
        {
            let inst = fmu.instantiate("free 4");
            inst.init(0.0, None);
            // With FMU states still allocated: freeInstance frees them too.
            let mut state = std::ptr::null_mut();
            assert_eq!(inst.getFMUstate(&mut state), fmi2Status::Ok);
            let mut other = std::ptr::null_mut();
            assert_eq!(inst.getFMUstate(&mut other), fmi2Status::Ok);
            assert_ne!(state, other);
        }
        // fmi2FreeInstance(NULL) is harmless.
        let lib = RawLib::load(&fmu);
        // SAFETY: the layer checks the pointer.
        unsafe { (lib.f.free_instance)(std::ptr::null_mut()) };
        assert_eq!(reference_run(&fmu), reference_run(&fmu));
    }
}

/// Many instances alive at once, freed in another order than created.
#[test]
fn many_instances() {
    for fmu in Fmu::all() {
        let mut instances: Vec<_> = (0..16)
            .map(|i| fmu.instantiate(&format!("many {i}")))
            .collect();
        for inst in &instances {
            inst.init(0.0, None);
        }
        let expected = reference_run(&fmu);
        while let Some(inst) = instances.pop() {
            assert_eq!(inst.run(0.0, STEPS, 0.0), expected);
            if !instances.is_empty() {
                drop(instances.remove(0));
            }
        }
    }
}

/// Outputs read after fmi2Terminate are those at the final time, even when the master did
/// not read them between its last fmi2DoStep and fmi2Terminate.
#[test]
fn outputs_after_terminate_are_current() {
    for fmu in Fmu::all() {
        let t: f64 = STEPS.iter().sum();
        let reading = fmu.instantiate("reads before terminate");
        reading.init(0.0, None);
        reading.run(0.0, STEPS, 0.0);
        reading.set_inputs(t, 5.0);
        assert_eq!(reading.doStep(t, 2e-3, 1), fmi2Status::Ok);
        let expected = reading.outputs();
        assert_eq!(reading.terminate(), fmi2Status::Ok);
        assert_eq!(reading.outputs(), expected);

        let silent = fmu.instantiate("terminates first");
        silent.init(0.0, None);
        silent.run(0.0, STEPS, 0.0);
        silent.set_inputs(t, 5.0);
        assert_eq!(silent.doStep(t, 2e-3, 1), fmi2Status::Ok);
        assert_eq!(silent.terminate(), fmi2Status::Ok);
        assert_eq!(
            silent.outputs(),
            expected,
            "{}: outputs after terminate are those at the final time",
            fmu.id
        );
    }
}

/// The controller's torque model is computed only when a get reads it
/// (`Variable::on_demand`), yet every read gives the model of the current inputs and time,
/// whatever was read before: only the torques, nothing, the model alone, after a step or
/// after a state restore. And it is the model about that point: c0 + D y + dt t is tau.
#[test]
fn on_demand_outputs_follow_the_inputs_whatever_was_read_before() {
    let fmu = Fmu::open("controller");
    let vrs = |names: &[&str]| -> Vec<u32> { names.iter().map(|n| fmu.vr(n)).collect() };
    let rows = [1, 2].map(|i| {
        vrs(&[
            &format!("tau{i}.c0"),
            &format!("dtau{i}.dq1"),
            &format!("dtau{i}.dq2"),
            &format!("dtau{i}.dqd1"),
            &format!("dtau{i}.dqd2"),
            &format!("dtau{i}.dfx"),
            &format!("dtau{i}.dfy"),
            &format!("dtau{i}.dt"),
        ])
    });
    let model = [rows[0].clone(), rows[1].clone()].concat();
    let inputs = vrs(&["q1", "q2", "qd1", "qd2", "force.fx", "force.fy"]);
    let torques = vrs(&["tau1", "tau2"]);
    let read = |i: &fmu_tests::Instance<'_>, refs: &[u32]| -> Vec<f64> {
        let mut v = vec![0.0; refs.len()];
        assert_eq!(
            i.getReal(refs, &mut v),
            fmi2Status::Ok,
            "{:#?}",
            i.log.peek()
        );
        v
    };
    let lazy = fmu.instantiate("reads the model last");
    let eager = fmu.instantiate("reads the model first");
    for i in [&lazy, &eager] {
        i.init(0.0, None);
    }
    assert_eq!(
        read(&lazy, &model),
        read(&eager, &model),
        "after initialization"
    );
    let mut t = 0.0;
    let mut saved = None;
    for (k, &h) in STEPS.iter().enumerate() {
        for i in [&lazy, &eager] {
            i.set_inputs(t, 0.3);
        }
        let first = read(&eager, &model);
        if k % 3 != 0 {
            read(&lazy, &torques);
        }
        let at = |i: &fmu_tests::Instance<'_>| {
            let mut together = read(i, &[torques.clone(), model.clone()].concat());
            let m = together.split_off(2);
            (together, m)
        };
        let (tau, m) = at(&lazy);
        assert_eq!(
            m, first,
            "step {k}: the model read last equals the model read first"
        );
        let y = read(&lazy, &inputs);
        for (i, row) in m.chunks(8).enumerate() {
            let affine = row[0] + (0..6).map(|j| row[1 + j] * y[j]).sum::<f64>() + row[7] * t;
            assert!(
                (affine - tau[i]).abs() <= 1e-9 * (1.0 + tau[i].abs()),
                "step {k}: the model gives tau{} = {affine} at its point, the controller {}",
                i + 1,
                tau[i]
            );
        }
        if k == 2 {
            let mut state = std::ptr::null_mut();
            assert_eq!(lazy.getFMUstate(&mut state), fmi2Status::Ok);
            saved = Some((state, t, m.clone()));
        }
        for i in [&lazy, &eager] {
            assert_eq!(i.doStep(t, h, 1), fmi2Status::Ok);
        }
        t += h;
        read(&lazy, &torques);
        assert_eq!(read(&lazy, &model), read(&eager, &model), "after step {k}");
    }
    let (mut state, t_saved, m_saved) = saved.expect("saved at step 2");
    assert_eq!(lazy.setFMUstate(state), fmi2Status::Ok);
    assert_eq!(lazy.time(), t_saved);
    read(&lazy, &torques);
    assert_eq!(
        read(&lazy, &model),
        m_saved,
        "after restoring the state of step 2"
    );
    assert_eq!(lazy.freeFMUstate(&mut state), fmi2Status::Ok);
}
