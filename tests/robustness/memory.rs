//! Each FMU of the registry (`fmu_tests::FMUS`) instantiated, run and freed 10 000 times: the resident memory of the process
//! grows by less than 1 MB after a warm-up.
//!
//! One test function in its own test binary, so no other test allocates meanwhile. The
//! library is loaded once (through `fmu_tests::raw`) and every cycle makes a complete life
//! cycle through the C ABI: instantiate, set up, initialize with parameters and inputs,
//! 300 steps with inputs set and outputs read, FMU states taken, serialized, deserialized
//! and freed, a few refused calls (their error messages), terminate, reset, free.

use fmi_rs::model_description::fmi2::Causality;
use fmu_tests::Fmu;
use fmu_tests::raw::{FMI2_CO_SIMULATION, RawInstance, RawLib, status};
use fmu_tests::{Ty, fmi2Status};
use std::ffi::c_int;

const CYCLES: usize = 10_000;
const WARM_UP: usize = 300;
const STEPS: usize = 300;
const LIMIT: u64 = 1 << 20;

struct Plan {
    inputs: Vec<u32>,
    starts: Vec<f64>,
    /// The declared [min, max] of each input: the values set stay within them.
    bounds: Vec<(f64, f64)>,
    outputs: [Vec<u32>; 3],
}

fn plan(fmu: &Fmu) -> Plan {
    let inputs: Vec<_> = fmu.real_inputs().iter().map(|v| v.valueReference).collect();
    let starts = fmu
        .real_inputs()
        .iter()
        .map(|v| fmu_tests::real_start(v))
        .collect();
    let bounds = fmu
        .real_inputs()
        .iter()
        .map(|v| fmu_tests::real_bounds(v))
        .collect();
    let of = |t: Ty| {
        fmu.variables(Causality::Output, t)
            .iter()
            .map(|v| v.valueReference)
            .collect::<Vec<_>>()
    };
    Plan {
        inputs,
        starts,
        bounds,
        outputs: [of(Ty::Real), of(Ty::Integer), of(Ty::Boolean)],
    }
}

fn ok(s: c_int) {
    assert_eq!(status(s), fmi2Status::Ok);
}

/// One complete life cycle.
fn cycle(lib: &RawLib, fmu: &Fmu, plan: &Plan, n: usize) {
    let inst: RawInstance<'_> = lib.instantiate_with(
        Some("memory"),
        FMI2_CO_SIMULATION,
        Some(fmu.guid()),
        Some("file:///tmp/"),
        false,
    );
    assert!(!inst.c.is_null());
    let f = inst.f();
    let c = inst.c;
    let mut reals = vec![0.0; plan.outputs[0].len()];
    let mut ints = vec![0 as c_int; plan.outputs[1].len().max(plan.outputs[2].len())];
    let mut inputs = plan.starts.clone();
    // SAFETY: a live component; every array has the length passed.
    unsafe {
        ok((f.setup_experiment)(c, 1, 1e-6, 0.0, 0, 0.0));
        ok((f.enter_initialization_mode)(c));
        ok((f.set_real)(
            c,
            plan.inputs.as_ptr(),
            inputs.len(),
            inputs.as_ptr(),
        ));
        ok((f.exit_initialization_mode)(c));
        let mut t = 0.0;
        let h = 1e-4;
        let mut state = std::ptr::null_mut();
        for k in 0..STEPS {
            for (i, x) in inputs.iter_mut().enumerate() {
                let (lo, hi) = plan.bounds[i];
                *x = (plan.starts[i] + 1e-3 * ((k + i + n) as f64 * 0.1).sin()).clamp(lo, hi);
            }
            ok((f.set_real)(
                c,
                plan.inputs.as_ptr(),
                inputs.len(),
                inputs.as_ptr(),
            ));
            let s = status((f.do_step)(c, t, h, 1));
            assert!(matches!(s, fmi2Status::Ok | fmi2Status::Warning), "{s:?}");
            t += h;
            let s = status((f.get_real)(
                c,
                plan.outputs[0].as_ptr(),
                reals.len(),
                reals.as_mut_ptr(),
            ));
            assert!(matches!(s, fmi2Status::Ok | fmi2Status::Warning), "{s:?}");
            ok((f.get_integer)(
                c,
                plan.outputs[1].as_ptr(),
                plan.outputs[1].len(),
                ints.as_mut_ptr(),
            ));
            ok((f.get_boolean)(
                c,
                plan.outputs[2].as_ptr(),
                plan.outputs[2].len(),
                ints.as_mut_ptr(),
            ));
            if k == STEPS / 2 {
                ok((f.get_fmu_state)(c, &mut state));
            }
        }
        // FMU states: serialize, deserialize, restore, and one left for fmi2FreeInstance.
        let mut size = 0;
        ok((f.serialized_fmu_state_size)(c, state, &mut size));
        let mut bytes = vec![0u8; size];
        ok((f.serialize_fmu_state)(c, state, bytes.as_mut_ptr(), size));
        let mut copy = std::ptr::null_mut();
        ok((f.deserialize_fmu_state)(
            c,
            bytes.as_ptr(),
            size,
            &mut copy,
        ));
        ok((f.set_fmu_state)(c, copy));
        ok((f.free_fmu_state)(c, &mut copy));
        // Refused calls: each logs an error message.
        bytes[size / 2] ^= 1;
        let mut refused = std::ptr::null_mut();
        assert_eq!(
            status((f.deserialize_fmu_state)(
                c,
                bytes.as_ptr(),
                size,
                &mut refused
            )),
            fmi2Status::Error
        );
        assert_eq!(status((f.do_step)(c, -1.0, h, 1)), fmi2Status::Error);
        assert_eq!(status((f.enter_event_mode)(c)), fmi2Status::Error);
        ok((f.terminate)(c));
        ok((f.reset)(c));
        ok((f.setup_experiment)(c, 0, 0.0, 0.0, 0, 0.0));
        ok((f.enter_initialization_mode)(c));
        ok((f.exit_initialization_mode)(c));
        ok((f.do_step)(c, 0.0, h, 1));
        // `state` is still held: fmi2FreeInstance (on drop) frees it.
    }
}

fn mib(bytes: u64) -> f64 {
    bytes as f64 / (1u64 << 20) as f64
}

#[test]
fn ten_thousand_life_cycles_per_fmu_do_not_grow_memory() {
    let mut report = Vec::new();
    // Every FMU of the registry, the test-only ones too: one registry entry puts an FMU
    // under this check.
    for fmu in Fmu::every() {
        let id = fmu.id;
        let lib = RawLib::load(&fmu);
        let plan = plan(&fmu);
        for n in 0..WARM_UP {
            cycle(&lib, &fmu, &plan, n);
        }
        let before = robustness::resident_bytes();
        let started = std::time::Instant::now();
        for n in 0..CYCLES {
            cycle(&lib, &fmu, &plan, n);
        }
        let after = robustness::resident_bytes();
        let growth = after.saturating_sub(before);
        let line = format!(
            "{id}: {CYCLES} life cycles of {STEPS} steps in {:.1} s; resident {:.2} MiB -> {:.2} MiB, growth {} bytes",
            started.elapsed().as_secs_f64(),
            mib(before),
            mib(after),
            growth
        );
        println!("{line}");
        assert!(growth < LIMIT, "{line}: more than 1 MB");
        report.push(line);
    }
    println!("{}", report.join("\n"));
}
