//! "No allocation in the steady-state step of any FMU or of the master loop."
//!
//! A counting `#[global_allocator]` counts the heap allocations (alloc, alloc_zeroed,
//! realloc) and deallocations made by the current thread while a region is being counted
//! (the counters are thread-local, so tests running in parallel do not see each other).
//!
//! (a) The FMU crates are linked as Rust libraries (their `export` feature is off), and
//!     each FMU is driven through the generic C-ABI bodies in `fmi_export::ffi` that the
//!     exported `fmi2*` symbols forward to: instantiate, parameters, initialization, then
//!     10,000 steady-state steps of "set inputs, get outputs, fmi2DoStep", counted. The
//!     FMUs' own code thus allocates through the counting allocator. The importer's
//!     `fmi2CallbackLogger` must be C-variadic, which Rust 1.95 cannot define
//!     (`c_variadic` is unstable), so the test reuses fmi-rs's C logger proxy
//!     (`add_logger_proxy`, a variadic C function that formats with vsnprintf and forwards
//!     to a Rust callback) exactly as the fmi-rs importer does.
//! (b) The master (`cosim_engine::run::System`, the FMUs loaded from dist/ through fmi-rs): the
//!     allocations of `System::run` over N1 and N2 steps (fresh systems, same scenario)
//!     must be equal, i.e. no allocation per step, with and without CSV. This counts the
//!     master process's Rust code (cosim, fmi-rs); the FMUs' shared libraries have their own
//!     Rust runtime and allocate through libc's malloc directly, which (a) covers in-process
//!     and `benchmarks --probe cosim` under valgrind covers for the shared libraries
//!     (BENCHMARKS.md).
//!
//! On failure the message carries the backtrace of the first allocation counted past the
//! warm-up (release builds keep function names).
//!
//! Run: `cargo test --release -p benchmarks --test no_allocation -- --nocapture`

use contact_system::{COMMUNICATION_STEP, Scenario, connections, scenario};
use cosim_engine::algorithm::RunOptions;
use cosim_engine::observer::CsvFile;
use cosim_engine::system::System;
use fmi_export::ffi::{self, CallbackFunctions, Fmi2Component};
use fmi_export::{Causality, Model, VarType, Variable};
use fmi_rs::fmi2::log::Logger;
use fmi_rs::fmi2::types::{fmi2CallbackFunctions, fmi2Status};
use fmi_values::Value;
use std::alloc::{GlobalAlloc, Layout, System as SystemAlloc};
use std::cell::{Cell, RefCell};
use std::ffi::{CString, c_int, c_void};
use std::marker::PhantomData;
use std::sync::{Arc, Mutex};

// ---------------------------------------------------------------------------------------
// The counting allocator.

struct Counting;

thread_local! {
    static COUNTING: Cell<bool> = const { Cell::new(false) };
    static ALLOCS: Cell<u64> = const { Cell::new(0) };
    static DEALLOCS: Cell<u64> = const { Cell::new(0) };
    static BYTES: Cell<u64> = const { Cell::new(0) };
    /// Capture the backtrace of allocation number CAPTURE_AFTER + 1 of the region.
    static CAPTURE_AFTER: Cell<u64> = const { Cell::new(0) };
    static CAPTURED: RefCell<Option<String>> = const { RefCell::new(None) };
}

fn note_alloc(size: usize) {
    if !COUNTING.try_with(Cell::get).unwrap_or(false) {
        return;
    }
    let n = ALLOCS.with(|c| {
        c.set(c.get() + 1);
        c.get()
    });
    BYTES.with(|c| c.set(c.get() + size as u64));
    if n - 1 == CAPTURE_AFTER.with(Cell::get) {
        // Not counted: the capture itself allocates.
        COUNTING.with(|c| c.set(false));
        let trace = std::backtrace::Backtrace::force_capture().to_string();
        CAPTURED
            .with(|c| *c.borrow_mut() = Some(format!("allocation of {size} bytes at\n{trace}")));
        COUNTING.with(|c| c.set(true));
    }
}

fn note_dealloc() {
    if COUNTING.try_with(Cell::get).unwrap_or(false) {
        DEALLOCS.with(|c| c.set(c.get() + 1));
    }
}

// SAFETY: forwards every call unchanged to the system allocator; the bookkeeping touches
// only const-initialized thread-locals without destructors (and, once per region, a
// backtrace taken with counting switched off).
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        note_alloc(layout.size());
        // SAFETY: the caller's contract, passed on.
        unsafe { SystemAlloc.alloc(layout) }
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        note_alloc(layout.size());
        // SAFETY: the caller's contract, passed on.
        unsafe { SystemAlloc.alloc_zeroed(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        note_dealloc();
        // SAFETY: the caller's contract, passed on.
        unsafe { SystemAlloc.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        note_alloc(new_size);
        // SAFETY: the caller's contract, passed on.
        unsafe { SystemAlloc.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// What a counted region did.
#[derive(Debug, Default)]
struct Counts {
    allocs: u64,
    deallocs: u64,
    bytes: u64,
    /// Backtrace of allocation number `capture_after + 1`, if there was one.
    captured: Option<String>,
}

/// Runs `f` with the current thread's allocations counted.
fn counted<T>(capture_after: u64, f: impl FnOnce() -> T) -> (Counts, T) {
    ALLOCS.with(|c| c.set(0));
    DEALLOCS.with(|c| c.set(0));
    BYTES.with(|c| c.set(0));
    CAPTURE_AFTER.with(|c| c.set(capture_after));
    CAPTURED.with(|c| c.borrow_mut().take());
    COUNTING.with(|c| c.set(true));
    let out = f();
    COUNTING.with(|c| c.set(false));
    let counts = Counts {
        allocs: ALLOCS.with(Cell::get),
        deallocs: DEALLOCS.with(Cell::get),
        bytes: BYTES.with(Cell::get),
        captured: CAPTURED.with(|c| c.borrow_mut().take()),
    };
    (counts, out)
}

#[test]
fn the_counter_sees_allocations() {
    let (counts, v) = counted(0, || {
        let mut v: Vec<u64> = Vec::with_capacity(4);
        v.extend(0..100);
        std::hint::black_box(v)
    });
    assert!(counts.allocs >= 2, "{counts:?}");
    assert!(counts.captured.is_some());
    drop(v);
    let (counts, ()) = counted(0, || {
        std::hint::black_box(1 + 1);
    });
    assert_eq!(counts.allocs, 0, "{counts:?}");
}

// ---------------------------------------------------------------------------------------
// (a) The FMUs through the C-ABI bodies of fmi_export::ffi.

/// Keeps the messages an FMU logs (through fmi-rs's C logger proxy).
#[derive(Default)]
struct Capture {
    messages: Mutex<Vec<String>>,
}

impl Logger for Capture {
    fn log_call(&self, _status: fmi2Status, _message: &str) {}

    fn log_message(&self, status: fmi2Status, category: &str, message: &str) {
        if let Ok(mut m) = self.messages.lock() {
            m.push(format!("[{status:?}] [{category}] {message}"));
        }
    }
}

unsafe extern "C" {
    /// fmi-rs's C logger proxy (fmi-rs src/c/src/logger_proxy.c): replaces `logger` with a
    /// C-variadic function that formats the message with vsnprintf and calls the original.
    fn add_logger_proxy(functions: *mut fmi2CallbackFunctions);
}

const OK: c_int = 0;
const WARNING: c_int = 1;

/// One instance of model `M`, called through the bodies of its exported functions.
struct Raw<M: Model> {
    c: Fmi2Component,
    log: Arc<Capture>,
    variables: Vec<Variable>,
    _environment: Box<Arc<dyn Logger>>,
    _callbacks: Box<fmi2CallbackFunctions>,
    _model: PhantomData<M>,
}

impl<M: Model> Raw<M> {
    fn instantiate(name: &str) -> Self {
        let log = Arc::new(Capture::default());
        let environment: Box<Arc<dyn Logger>> = Box::new(log.clone());
        let mut callbacks = Box::new(fmi2CallbackFunctions {
            logger: fmi_rs::fmi2::fmi2_logger_callback,
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: (&*environment as *const Arc<dyn Logger>) as *mut c_void,
        });
        // SAFETY: `callbacks` is a valid, writable fmi2CallbackFunctions.
        unsafe { add_logger_proxy(&mut *callbacks) };
        let name = CString::new(name).expect("no NUL");
        // The models are linked without their `export` feature, so no library-wide GUID
        // cell exists here: one cell per instance (a few bytes, kept for the test's life).
        let guid_cell: &'static std::sync::OnceLock<fmi_export::ffi::Guid> =
            Box::leak(Box::new(std::sync::OnceLock::new()));
        let guid = CString::new(ffi::cached_guid::<M>(guid_cell)).expect("no NUL");
        // SAFETY: fmi2CallbackFunctions and ffi::CallbackFunctions are the same #[repr(C)]
        // struct of fmi2Functions.h; every pointer is valid for the call; the logger is the
        // proxy's C-variadic function.
        let c = unsafe {
            ffi::instantiate::<M>(
                guid_cell,
                name.as_ptr(),
                1,
                guid.as_ptr(),
                std::ptr::null(),
                (&*callbacks as *const fmi2CallbackFunctions).cast::<CallbackFunctions>(),
                0,
                0,
            )
        };
        assert!(!c.is_null(), "fmi2Instantiate failed: {:?}", log.messages);
        Raw {
            c,
            log,
            variables: M::variables(),
            _environment: environment,
            _callbacks: callbacks,
            _model: PhantomData,
        }
    }

    fn messages(&self) -> Vec<String> {
        self.log
            .messages
            .lock()
            .map(|m| m.clone())
            .unwrap_or_default()
    }

    fn expect(&self, what: &str, status: c_int) {
        assert_eq!(status, OK, "{what}: {:?}", self.messages());
    }

    /// fmi2OK or fmi2Warning (a master goes on after a warning).
    fn expect_ok_or_warning(&self, what: &str, status: c_int) {
        assert!(
            status <= WARNING,
            "{what}: status {status}: {:?}",
            self.messages()
        );
    }

    fn vr(&self, name: &str) -> (VarType, u32) {
        let v = self
            .variables
            .iter()
            .find(|v| v.name == name)
            .unwrap_or_else(|| panic!("no variable {name}"));
        (v.var_type, v.value_reference)
    }

    fn refs(&self, causality: Causality, ty: VarType) -> Vec<u32> {
        self.variables
            .iter()
            .filter(|v| v.causality == causality && v.var_type == ty)
            .map(|v| v.value_reference)
            .collect()
    }

    fn set_real(&self, vr: &[u32], v: &[f64]) -> c_int {
        assert_eq!(vr.len(), v.len());
        // SAFETY: n value references and n values.
        unsafe {
            ffi::set_values::<M, f64>("fmi2SetReal", self.c, vr.as_ptr(), vr.len(), v.as_ptr())
        }
    }

    fn get_real(&self, vr: &[u32], v: &mut [f64]) -> c_int {
        assert_eq!(vr.len(), v.len());
        // SAFETY: n value references and room for n values.
        unsafe {
            ffi::get_values::<M, f64>("fmi2GetReal", self.c, vr.as_ptr(), vr.len(), v.as_mut_ptr())
        }
    }

    fn get_integer(&self, vr: &[u32], v: &mut [c_int]) -> c_int {
        assert_eq!(vr.len(), v.len());
        // SAFETY: n value references and room for n values.
        unsafe {
            ffi::get_values::<M, i32>(
                "fmi2GetInteger",
                self.c,
                vr.as_ptr(),
                vr.len(),
                v.as_mut_ptr(),
            )
        }
    }

    fn get_boolean(&self, vr: &[u32], v: &mut [c_int]) -> c_int {
        assert_eq!(vr.len(), v.len());
        // SAFETY: n value references and room for n values.
        unsafe {
            ffi::get_values::<M, bool>(
                "fmi2GetBoolean",
                self.c,
                vr.as_ptr(),
                vr.len(),
                v.as_mut_ptr(),
            )
        }
    }

    fn set_boolean(&self, vr: &[u32], v: &[c_int]) -> c_int {
        assert_eq!(vr.len(), v.len());
        // SAFETY: n value references and n values.
        unsafe {
            ffi::set_values::<M, bool>("fmi2SetBoolean", self.c, vr.as_ptr(), vr.len(), v.as_ptr())
        }
    }

    fn set_parameter(&self, name: &str, value: Value) {
        let (ty, vr) = self.vr(name);
        // SAFETY: one value reference and one value.
        let status = unsafe {
            match (ty, value) {
                (VarType::Real, Value::Real(x)) => {
                    ffi::set_values::<M, f64>("fmi2SetReal", self.c, &vr, 1, &x)
                }
                (VarType::Real, Value::Integer(x)) => {
                    ffi::set_values::<M, f64>("fmi2SetReal", self.c, &vr, 1, &f64::from(x))
                }
                (VarType::Integer, Value::Integer(x)) => {
                    ffi::set_values::<M, i32>("fmi2SetInteger", self.c, &vr, 1, &x)
                }
                (VarType::Boolean, Value::Boolean(x)) => {
                    ffi::set_values::<M, bool>("fmi2SetBoolean", self.c, &vr, 1, &c_int::from(x))
                }
                other => panic!("{name}: cannot set {other:?}"),
            }
        };
        self.expect(name, status);
    }

    /// Setup (no stop time), the settings of `component` in `scenario` plus `extra`,
    /// initialization: the instance is ready for fmi2DoStep from t = 0.
    fn initialize(&self, component: &str, scenario: &Scenario, extra: &[(&str, Value)]) {
        self.expect(
            "fmi2SetupExperiment",
            ffi::setup_experiment::<M>(self.c, 0, 0.0, 0.0, 0, 0.0),
        );
        for s in scenario
            .settings()
            .iter()
            .filter(|s| s.component == component)
        {
            self.set_parameter(s.name, s.value);
        }
        for &(name, value) in extra {
            self.set_parameter(name, value);
        }
        self.expect(
            "fmi2EnterInitializationMode",
            ffi::enter_initialization_mode::<M>(self.c),
        );
        self.expect(
            "fmi2ExitInitializationMode",
            ffi::exit_initialization_mode::<M>(self.c),
        );
    }

    fn do_step(&self, t: f64, h: f64) -> c_int {
        ffi::do_step::<M>(self.c, t, h, 1)
    }
}

impl<M: Model> Drop for Raw<M> {
    fn drop(&mut self) {
        // SAFETY: `c` is this instance, freed once.
        unsafe { ffi::free_instance::<M>(self.c) };
    }
}

const WARM_UP: u64 = 1_000;
const STEADY: u64 = 10_000;

/// One FMU alone: every step sets all its Real inputs (from `inputs(k)`), gets all its
/// outputs (Real, Integer, Boolean) and steps. Counts the steps after the warm-up.
fn steady_state<M: Model>(
    component: &str,
    scenario_name: &str,
    extra: &[(&str, Value)],
    h: f64,
    inputs: impl Fn(u64, &mut [f64]),
) {
    let sc = scenario(scenario_name).expect("scenario");
    let fmu = Raw::<M>::instantiate(component);
    fmu.initialize(component, sc, extra);
    let real_in = fmu.refs(Causality::Input, VarType::Real);
    let real_out = fmu.refs(Causality::Output, VarType::Real);
    let int_out = fmu.refs(Causality::Output, VarType::Integer);
    let bool_out = fmu.refs(Causality::Output, VarType::Boolean);
    let mut u = vec![0.0; real_in.len()];
    let mut y = vec![0.0; real_out.len()];
    let mut yi = vec![0; int_out.len()];
    let mut yb = vec![0; bool_out.len()];
    let mut t = 0.0;
    let mut warnings = 0u64;
    // The worst status of the step's calls (fmi2OK 0 < fmi2Warning 1 < fmi2Discard ...).
    let mut step = |k: u64| -> c_int {
        inputs(k, &mut u);
        let mut s = fmu.set_real(&real_in, &u);
        s = s.max(fmu.get_real(&real_out, &mut y));
        s = s.max(fmu.get_integer(&int_out, &mut yi));
        s = s.max(fmu.get_boolean(&bool_out, &mut yb));
        s = s.max(fmu.do_step(t, h));
        t += h;
        warnings += u64::from(s == WARNING);
        s
    };
    for k in 0..WARM_UP {
        let s = step(k);
        fmu.expect_ok_or_warning("warm-up step", s);
    }
    let (counts, status) = counted(0, || {
        let mut status = 0;
        for k in WARM_UP..WARM_UP + STEADY {
            status = status.max(step(k));
        }
        status
    });
    fmu.expect_ok_or_warning("steady-state step", status);
    println!(
        "{component} ({scenario_name}{}, h = {h:e}): {} allocations, {} deallocations in {STEADY} steady-state steps ({} Real inputs set, {} Real + {} Integer + {} Boolean outputs read per step; {warnings} steps returned fmi2Warning)",
        if extra.is_empty() {
            String::new()
        } else {
            format!(" + {extra:?}")
        },
        counts.allocs,
        counts.deallocs,
        real_in.len(),
        real_out.len(),
        int_out.len(),
        bool_out.len()
    );
    assert_eq!(
        (counts.allocs, counts.deallocs),
        (0, 0),
        "{component} allocates in its steady-state step ({} bytes); first: {}",
        counts.bytes,
        counts.captured.unwrap_or_default()
    );
}

/// A smooth wandering value: `centre` + `amplitude` sin(k / period).
fn wave(k: u64, centre: f64, amplitude: f64, period: f64) -> f64 {
    centre + amplitude * (k as f64 / period).sin()
}

#[test]
fn robot_steady_state_step_allocates_nothing() {
    // Inputs: tau1, tau2, contact.fx, contact.fy, disturbance.tau1, disturbance.tau2.
    let inputs = |k: u64, u: &mut [f64]| {
        u[0] = wave(k, 2.0, 0.5, 300.0);
        u[1] = wave(k, 0.3, 0.1, 200.0);
        u[2] = wave(k, -10.0, 10.0, 150.0).min(0.0);
        u[3] = wave(k, 0.0, 1.0, 100.0);
        u[4] = 0.0;
        u[5] = 0.0;
    };
    for name in [
        "fixed-rigid",
        "fixed-spring",
        "fixed-spring-damper",
        "variable-spring-damper",
    ] {
        steady_state::<fmu_robot::Robot>("robot", name, &[], 1e-5, inputs);
        steady_state::<fmu_robot::Robot>("robot", name, &[], 1e-4, inputs);
    }
    // Actuator limits that clip (applied.saturated switches) and the wrist sensor.
    steady_state::<fmu_robot::Robot>(
        "robot",
        "fixed-spring-damper",
        &[
            ("limits.tau1", Value::Real(2.2)),
            ("limits.tau2", Value::Real(0.35)),
            ("sensor.location", Value::Integer(1)),
        ],
        1e-6,
        inputs,
    );
}

#[test]
fn environment_steady_state_step_allocates_nothing() {
    // Inputs: tip.x, tip.y, tip.vx, tip.vy; the tip goes in and out of the wall at 0.5 m.
    let inputs = |k: u64, u: &mut [f64]| {
        u[0] = wave(k, 0.5, 2e-4, 50.0);
        u[1] = wave(k, 0.3, 0.01, 500.0);
        u[2] = wave(k, 0.0, 0.01, 70.0);
        u[3] = wave(k, 0.0, 0.02, 90.0);
    };
    steady_state::<fmu_environment::Environment>("environment", "fixed-rigid", &[], 1e-6, inputs);
    steady_state::<fmu_environment::Environment>(
        "environment",
        "variable-rigid",
        &[],
        1e-5,
        inputs,
    );
    for model in [1, 3] {
        steady_state::<fmu_environment::Environment>(
            "environment",
            "variable-rigid",
            &[
                ("wall.model", Value::Integer(model)),
                ("friction.mu", Value::Real(0.3)),
                ("disturbance.gating", Value::Integer(1)),
            ],
            1e-5,
            inputs,
        );
    }
}

#[test]
fn controller_steady_state_step_allocates_nothing() {
    // Inputs: q1, q2, qd1, qd2, force.fx, force.fy; q2 sweeps down toward the singular
    // stretched pose (the damped least squares branch) and back.
    let inputs = |k: u64, u: &mut [f64]| {
        u[0] = wave(k, 0.109190, 0.05, 400.0);
        u[1] = wave(k, 0.8, 0.799, 1000.0);
        u[2] = wave(k, 0.0, 0.1, 100.0);
        u[3] = wave(k, 0.0, 0.1, 130.0);
        u[4] = wave(k, 5.0, 8.0, 80.0);
        u[5] = wave(k, 0.0, 1.0, 60.0);
    };
    for name in [
        "fixed-rigid",
        "variable-rigid",
        "variable-published-gains-spring",
    ] {
        steady_state::<fmu_controller::Controller>(
            "controller",
            name,
            &[],
            COMMUNICATION_STEP,
            inputs,
        );
    }
    steady_state::<fmu_controller::Controller>(
        "controller",
        "fixed-rigid",
        &[
            ("forceRate.source", Value::Integer(1)),
            ("limits.tau1", Value::Real(1.0)),
        ],
        1e-6,
        inputs,
    );
}

/// The three FMUs coupled as the master couples them (contact_system::connections(), the interface
/// models of docs/model.md §11 included, settled in §6's order: robot tip -> environment ->
/// robot contact force and law -> robot sensor and joints -> controller -> robot torques
/// and torque model), every output read, then fmi2DoStep on each: the robot's
/// error-controlled steps with located contact events.
#[test]
fn closed_loop_through_the_c_abi_allocates_nothing() {
    for name in ["fixed-spring-damper", "variable-rigid"] {
        let sc = scenario(name).expect("scenario");
        let h = COMMUNICATION_STEP;
        let robot = Raw::<fmu_robot::Robot>::instantiate("robot");
        let environment = Raw::<fmu_environment::Environment>::instantiate("environment");
        let controller = Raw::<fmu_controller::Controller>::instantiate("controller");
        robot.initialize("robot", sc, &[]);
        environment.initialize("environment", sc, &[]);
        controller.initialize("controller", sc, &[]);
        let pairs = |from: &str, to: &str, ty: VarType| -> (Vec<u32>, Vec<u32>) {
            let ty_of = |c: &&ssp_format::Connection| match from {
                "robot" => robot.vr(&c.from.1).0,
                "environment" => environment.vr(&c.from.1).0,
                _ => controller.vr(&c.from.1).0,
            };
            let wires: Vec<_> = connections()
                .filter(|c| c.from.0 == from && c.to.0 == to)
                .filter(|c| ty_of(c) == ty)
                .collect();
            let src = |n: &str| match from {
                "robot" => robot.vr(n).1,
                "environment" => environment.vr(n).1,
                _ => controller.vr(n).1,
            };
            let dst = |n: &str| match to {
                "robot" => robot.vr(n).1,
                "environment" => environment.vr(n).1,
                _ => controller.vr(n).1,
            };
            (
                wires.iter().map(|c| src(&c.from.1)).collect(),
                wires.iter().map(|c| dst(&c.to.1)).collect(),
            )
        };
        let (r2e_from, r2e_to) = pairs("robot", "environment", VarType::Real);
        let (e2r_from, e2r_to) = pairs("environment", "robot", VarType::Real);
        let (e2r_bfrom, e2r_bto) = pairs("environment", "robot", VarType::Boolean);
        let (r2c_from, r2c_to) = pairs("robot", "controller", VarType::Real);
        let (c2r_from, c2r_to) = pairs("controller", "robot", VarType::Real);
        let (c2r_bfrom, c2r_bto) = pairs("controller", "robot", VarType::Boolean);
        assert_eq!(
            r2e_from.len()
                + e2r_from.len()
                + e2r_bfrom.len()
                + r2c_from.len()
                + c2r_from.len()
                + c2r_bfrom.len(),
            connections().count()
        );
        let outs = |causality, ty| {
            (
                robot.refs(causality, ty),
                environment.refs(causality, ty),
                controller.refs(causality, ty),
            )
        };
        let (ro, eo, co) = outs(Causality::Output, VarType::Real);
        let (rb, eb, cb) = outs(Causality::Output, VarType::Boolean);
        let mut buf = vec![0.0; 128];
        let mut bools = [0; 8];
        let mut t = 0.0;
        let mut step = || -> c_int {
            let mut s = 0;
            let mut transfer =
                |get: &dyn Fn(&mut [f64]) -> c_int, set: &dyn Fn(&[f64]) -> c_int, n: usize| {
                    get(&mut buf[..n]) | set(&buf[..n])
                };
            let mut transfer_bools =
                |get: &dyn Fn(&mut [c_int]) -> c_int, set: &dyn Fn(&[c_int]) -> c_int, n: usize| {
                    get(&mut bools[..n]) | set(&bools[..n])
                };
            s |= transfer(
                &|v| robot.get_real(&r2e_from, v),
                &|v| environment.set_real(&r2e_to, v),
                r2e_from.len(),
            );
            s |= transfer(
                &|v| environment.get_real(&e2r_from, v),
                &|v| robot.set_real(&e2r_to, v),
                e2r_from.len(),
            );
            s |= transfer_bools(
                &|v| environment.get_boolean(&e2r_bfrom, v),
                &|v| robot.set_boolean(&e2r_bto, v),
                e2r_bfrom.len(),
            );
            s |= transfer(
                &|v| robot.get_real(&r2c_from, v),
                &|v| controller.set_real(&r2c_to, v),
                r2c_from.len(),
            );
            s |= transfer(
                &|v| controller.get_real(&c2r_from, v),
                &|v| robot.set_real(&c2r_to, v),
                c2r_from.len(),
            );
            s |= transfer_bools(
                &|v| controller.get_boolean(&c2r_bfrom, v),
                &|v| robot.set_boolean(&c2r_bto, v),
                c2r_bfrom.len(),
            );
            // Record every output, as the master's CSV does.
            s |= robot.get_real(&ro, &mut buf[..ro.len()]);
            s |= environment.get_real(&eo, &mut buf[..eo.len()]);
            s |= controller.get_real(&co, &mut buf[..co.len()]);
            s |= robot.get_boolean(&rb, &mut bools[..rb.len()]);
            s |= environment.get_boolean(&eb, &mut bools[..eb.len()]);
            s |= controller.get_boolean(&cb, &mut bools[..cb.len()]);
            s |= robot.do_step(t, h);
            s |= environment.do_step(t, h);
            s |= controller.do_step(t, h);
            t += h;
            s
        };
        for _ in 0..WARM_UP {
            let s = step();
            robot.expect("warm-up step", s);
        }
        let (counts, status) = counted(0, || {
            let mut status = 0;
            for _ in 0..STEADY {
                status |= step();
            }
            status
        });
        assert_eq!(
            status,
            OK,
            "{:?} {:?} {:?}",
            robot.messages(),
            environment.messages(),
            controller.messages()
        );
        println!(
            "closed loop of the three FMUs ({name}, h = {h:e}): {} allocations, {} deallocations in {STEADY} steady-state steps",
            counts.allocs, counts.deallocs
        );
        assert_eq!(
            (counts.allocs, counts.deallocs),
            (0, 0),
            "the closed loop allocates ({} bytes); first: {}",
            counts.bytes,
            counts.captured.unwrap_or_default()
        );
    }
}

// ---------------------------------------------------------------------------------------
// (b) The master loop: cosim_engine::run::System over the packaged FMUs, through fmi-rs.

/// Allocations of one `System::run` of `steps` steps (load not counted); the backtrace
/// captured is that of allocation number `capture_after + 1`.
fn master_run(
    sc: &Scenario,
    steps: u64,
    csv: Option<&std::path::Path>,
    capture_after: u64,
) -> Counts {
    static FRESH: std::sync::Once = std::sync::Once::new();
    let dist = fmu_packer::workspace_root().join("dist");
    FRESH.call_once(|| {
        cosim::paper::ensure_fmus(&dist, env!("CARGO_PKG_NAME")).expect("FMUs in dist/")
    });
    let mut system = System::load(&cosim::paper::system(&dist)).expect("load");
    let assignments = cosim::paper::scenario_assignments(sc);
    let h = COMMUNICATION_STEP;
    let options = RunOptions {
        start_time: 0.0,
        stop_time: steps as f64 * h,
        step: h,
        output_interval: cosim::paper::DEFAULT_OUTPUT_INTERVAL,
        step_control: None,
    };
    let mut file = csv.map(CsvFile::new);
    let (counts, summary) = counted(capture_after, || match file.as_mut() {
        Some(file) => system.run(&assignments, &options, &mut [file]),
        None => system.run(&assignments, &options, &mut []),
    });
    let summary = summary.expect("run");
    assert_eq!(summary.steps, steps);
    counts
}

/// The master's allocations per run must not depend on the number of steps.
fn master_steady_state(name: &str, csv: bool) {
    let sc = scenario(name).expect("scenario");
    let dir = tempfile::tempdir().expect("temp dir");
    let path = |n: &str| dir.path().join(format!("{name}-{n}.csv"));
    let (n1, n2) = if csv {
        (20_000, 120_000)
    } else {
        (2_000, 12_000)
    };
    let short = master_run(sc, n1, csv.then(|| path("short")).as_deref(), u64::MAX);
    let long = master_run(sc, n2, csv.then(|| path("long")).as_deref(), short.allocs);
    println!(
        "master System::run ({name}, {}): {} allocations over {n1} steps, {} over {n2} steps: {} per step in the steady state",
        if csv { "CSV every 1 ms" } else { "no CSV" },
        short.allocs,
        long.allocs,
        (long.allocs as f64 - short.allocs as f64) / (n2 - n1) as f64
    );
    assert_eq!(
        long.allocs,
        short.allocs,
        "the master allocates per step ({} allocations more over {} more steps); the first one past the {} of the short run: {}",
        long.allocs - short.allocs.min(long.allocs),
        n2 - n1,
        short.allocs,
        long.captured.unwrap_or_default()
    );
    assert_eq!(long.deallocs, short.deallocs, "deallocations per step");
}

#[test]
fn master_loop_allocates_nothing_per_step_without_csv() {
    master_steady_state("fixed-rigid", false);
    master_steady_state("variable-spring-damper", false);
}

#[test]
fn master_loop_allocates_nothing_per_step_with_csv() {
    master_steady_state("fixed-rigid", true);
    master_steady_state("variable-spring-damper", true);
}
