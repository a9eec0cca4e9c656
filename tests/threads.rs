//! Several instances of one FMU: in parallel threads they give the results of one alone,
//! and in one thread they do not influence each other.

use fmu_tests::{Fmu, Outputs, STEPS, fmi2Status};

/// A longer run with variable steps, inputs depending on `seed`, and parameter `tweak`
/// (name, value) set before initialization.
fn scenario(fmu: &Fmu, name: &str, seed: f64, tweak: Option<(&str, f64)>) -> Vec<Outputs> {
    let inst = fmu.instantiate(name);
    if let Some((parameter, value)) = tweak {
        assert_eq!(inst.set_real(parameter, value), fmi2Status::Ok);
    }
    inst.init(0.0, None);
    let steps: Vec<f64> = STEPS.iter().copied().cycle().take(400).collect();
    inst.run(0.0, &steps, seed)
}

#[test]
fn two_threads_match_one_alone() {
    for fmu in Fmu::all() {
        let alone = scenario(&fmu, "alone", 0.0, None);
        let other_alone = scenario(&fmu, "other alone", 1.0, None);
        let (a, b) = std::thread::scope(|s| {
            let a = s.spawn(|| scenario(&fmu, "thread a", 0.0, None));
            let b = s.spawn(|| scenario(&fmu, "thread b", 1.0, None));
            (a.join().expect("thread a"), b.join().expect("thread b"))
        });
        assert_eq!(a, alone, "{}: thread a", fmu.id);
        assert_eq!(b, other_alone, "{}: thread b", fmu.id);
        // Many threads with the same scenario.
        let results: Vec<Vec<Outputs>> = std::thread::scope(|s| {
            let handles: Vec<_> = (0..8)
                .map(|i| {
                    let fmu = &fmu;
                    s.spawn(move || scenario(fmu, &format!("thread {i}"), 0.0, None))
                })
                .collect();
            handles
                .into_iter()
                .map(|h| h.join().expect("thread"))
                .collect()
        });
        for (i, r) in results.iter().enumerate() {
            assert_eq!(r, &alone, "{}: thread {i}", fmu.id);
        }
    }
}

#[test]
fn two_instances_in_one_thread_are_independent() {
    for fmu in Fmu::all() {
        let (parameter, value) = fmu.tweakable_parameter();
        let parameter = parameter.name.clone();
        let expected_a = scenario(&fmu, "solo a", 0.0, None);
        let expected_b = scenario(&fmu, "solo b", 2.0, Some((&parameter, value)));
        assert_ne!(
            expected_a, expected_b,
            "{}: the two scenarios differ",
            fmu.id
        );

        let a = fmu.instantiate("a");
        let b = fmu.instantiate("b");
        assert_eq!(b.set_real(&parameter, value), fmi2Status::Ok);
        a.init(0.0, None);
        b.init(0.0, None);
        let steps: Vec<f64> = STEPS.iter().copied().cycle().take(400).collect();
        let (mut ta, mut tb) = (0.0, 0.0);
        let (mut got_a, mut got_b) = (Vec::new(), Vec::new());
        // Interleaved, with b's inputs set between a's input setting and a's step.
        for &h in &steps {
            a.set_inputs(ta, 0.0);
            b.set_inputs(tb, 2.0);
            assert_eq!(a.doStep(ta, h, 1), fmi2Status::Ok);
            ta += h;
            got_a.push(a.outputs());
            assert_eq!(b.doStep(tb, h, 1), fmi2Status::Ok);
            tb += h;
            got_b.push(b.outputs());
        }
        assert_eq!(got_a, expected_a, "{}: instance a", fmu.id);
        assert_eq!(got_b, expected_b, "{}: instance b", fmu.id);
        // States of one instance cannot be restored into the other.
        let mut state = std::ptr::null_mut();
        assert_eq!(a.getFMUstate(&mut state), fmi2Status::Ok);
        assert_eq!(b.setFMUstate(state), fmi2Status::Error);
        assert_eq!(a.freeFMUstate(&mut state), fmi2Status::Ok);
        // Terminating and freeing one leaves the other running.
        assert_eq!(a.terminate(), fmi2Status::Ok);
        drop(a);
        assert_eq!(b.doStep(tb, 1e-3, 1), fmi2Status::Ok);
    }
}
