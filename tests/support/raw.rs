//! The 44 fmi2 functions of an unzipped FMU's shared library, called directly, for the
//! calls fmi-rs's safe wrappers cannot make: null pointers with n > 0, null callbacks,
//! the Model Exchange and derivative functions.
//!
//! Messages still go through fmi-rs: the callbacks are fmi-rs's own logger behind its C
//! logger proxy (which formats with vsnprintf, like most importers), with a pointer to a
//! [`Capture`] as the component environment.
#![allow(clippy::type_complexity)]

use crate::{Capture, Fmu, fmi2Status};
use fmi_rs::fmi2::log::Logger;
use fmi_rs::fmi2::types::fmi2CallbackFunctions;
use libloading::Library;
use std::ffi::{CString, c_char, c_int, c_void};
use std::sync::Arc;

pub type C = *mut c_void;
pub type Vr = u32;
pub type S = c_int;

unsafe extern "C" {
    /// fmi-rs's C logger proxy (src/c/src/logger_proxy.c): replaces `logger` with a
    /// variadic function that formats the message with vsnprintf.
    fn add_logger_proxy(functions: *mut fmi2CallbackFunctions);
}

macro_rules! functions {
    ($($field:ident = $symbol:literal : fn($($arg:ty),*) $(-> $ret:ty)?;)*) => {
        /// Every fmi2 function of one shared library.
        pub struct Functions {
            $(pub $field: unsafe extern "C" fn($($arg),*) $(-> $ret)?,)*
        }

        impl Functions {
            /// # Safety
            /// `library` must be an FMI 2.0 library whose functions have these signatures.
            unsafe fn load(library: &Library) -> Functions {
                Functions {
                    $($field: {
                        // SAFETY: the signature is the one FMI 2.0 fmi2Functions.h declares.
                        let symbol = unsafe {
                            library.get::<unsafe extern "C" fn($($arg),*) $(-> $ret)?>($symbol)
                        };
                        *symbol.unwrap_or_else(|e| panic!("{}: {e}", $symbol))
                    },)*
                }
            }
        }

        /// The names of the 44 functions of FMI 2.0 (fmi2Functions.h).
        pub const FMI2_FUNCTIONS: &[&str] = &[$($symbol),*];
    };
}

functions! {
    get_types_platform = "fmi2GetTypesPlatform": fn() -> *const c_char;
    get_version = "fmi2GetVersion": fn() -> *const c_char;
    set_debug_logging = "fmi2SetDebugLogging": fn(C, c_int, usize, *const *const c_char) -> S;
    instantiate = "fmi2Instantiate": fn(*const c_char, c_int, *const c_char, *const c_char, *const c_void, c_int, c_int) -> C;
    free_instance = "fmi2FreeInstance": fn(C);
    setup_experiment = "fmi2SetupExperiment": fn(C, c_int, f64, f64, c_int, f64) -> S;
    enter_initialization_mode = "fmi2EnterInitializationMode": fn(C) -> S;
    exit_initialization_mode = "fmi2ExitInitializationMode": fn(C) -> S;
    terminate = "fmi2Terminate": fn(C) -> S;
    reset = "fmi2Reset": fn(C) -> S;
    get_real = "fmi2GetReal": fn(C, *const Vr, usize, *mut f64) -> S;
    get_integer = "fmi2GetInteger": fn(C, *const Vr, usize, *mut c_int) -> S;
    get_boolean = "fmi2GetBoolean": fn(C, *const Vr, usize, *mut c_int) -> S;
    get_string = "fmi2GetString": fn(C, *const Vr, usize, *mut *const c_char) -> S;
    set_real = "fmi2SetReal": fn(C, *const Vr, usize, *const f64) -> S;
    set_integer = "fmi2SetInteger": fn(C, *const Vr, usize, *const c_int) -> S;
    set_boolean = "fmi2SetBoolean": fn(C, *const Vr, usize, *const c_int) -> S;
    set_string = "fmi2SetString": fn(C, *const Vr, usize, *const *const c_char) -> S;
    get_fmu_state = "fmi2GetFMUstate": fn(C, *mut *mut c_void) -> S;
    set_fmu_state = "fmi2SetFMUstate": fn(C, *mut c_void) -> S;
    free_fmu_state = "fmi2FreeFMUstate": fn(C, *mut *mut c_void) -> S;
    serialized_fmu_state_size = "fmi2SerializedFMUstateSize": fn(C, *mut c_void, *mut usize) -> S;
    serialize_fmu_state = "fmi2SerializeFMUstate": fn(C, *mut c_void, *mut u8, usize) -> S;
    deserialize_fmu_state = "fmi2DeSerializeFMUstate": fn(C, *const u8, usize, *mut *mut c_void) -> S;
    get_directional_derivative = "fmi2GetDirectionalDerivative": fn(C, *const Vr, usize, *const Vr, usize, *const f64, *mut f64) -> S;
    enter_event_mode = "fmi2EnterEventMode": fn(C) -> S;
    new_discrete_states = "fmi2NewDiscreteStates": fn(C, *mut c_void) -> S;
    enter_continuous_time_mode = "fmi2EnterContinuousTimeMode": fn(C) -> S;
    completed_integrator_step = "fmi2CompletedIntegratorStep": fn(C, c_int, *mut c_int, *mut c_int) -> S;
    set_time = "fmi2SetTime": fn(C, f64) -> S;
    set_continuous_states = "fmi2SetContinuousStates": fn(C, *const f64, usize) -> S;
    get_derivatives = "fmi2GetDerivatives": fn(C, *mut f64, usize) -> S;
    get_event_indicators = "fmi2GetEventIndicators": fn(C, *mut f64, usize) -> S;
    get_continuous_states = "fmi2GetContinuousStates": fn(C, *mut f64, usize) -> S;
    get_nominals_of_continuous_states = "fmi2GetNominalsOfContinuousStates": fn(C, *mut f64, usize) -> S;
    set_real_input_derivatives = "fmi2SetRealInputDerivatives": fn(C, *const Vr, usize, *const c_int, *const f64) -> S;
    get_real_output_derivatives = "fmi2GetRealOutputDerivatives": fn(C, *const Vr, usize, *const c_int, *mut f64) -> S;
    do_step = "fmi2DoStep": fn(C, f64, f64, c_int) -> S;
    cancel_step = "fmi2CancelStep": fn(C) -> S;
    get_status = "fmi2GetStatus": fn(C, c_int, *mut c_int) -> S;
    get_real_status = "fmi2GetRealStatus": fn(C, c_int, *mut f64) -> S;
    get_integer_status = "fmi2GetIntegerStatus": fn(C, c_int, *mut c_int) -> S;
    get_boolean_status = "fmi2GetBooleanStatus": fn(C, c_int, *mut c_int) -> S;
    get_string_status = "fmi2GetStringStatus": fn(C, c_int, *mut *const c_char) -> S;
}

pub const FMI2_MODEL_EXCHANGE: c_int = 0;
pub const FMI2_CO_SIMULATION: c_int = 1;

/// The converted status of a raw call.
pub fn status(s: S) -> fmi2Status {
    fmi2Status::try_from(s).unwrap_or_else(|()| panic!("{s} is not an fmi2Status"))
}

/// An FMU's shared library, loaded directly.
pub struct RawLib {
    pub f: Functions,
    _library: Library,
}

impl RawLib {
    pub fn load(fmu: &Fmu) -> RawLib {
        let path = fmu.library();
        // SAFETY: loading an FMU library runs no initialization code of its own beyond
        // the Rust runtime's; the library is the FMU's linux64 binary.
        let library =
            unsafe { Library::new(&path) }.unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        // SAFETY: an FMI 2.0 library exports the functions with the standard signatures.
        let f = unsafe { Functions::load(&library) };
        RawLib {
            f,
            _library: library,
        }
    }

    /// fmi2Instantiate with explicit arguments and callbacks that report to a fresh
    /// [`Capture`]. Returns the component (possibly null) and what was logged.
    pub fn instantiate_with(
        &self,
        name: Option<&str>,
        fmu_type: c_int,
        guid: Option<&str>,
        resource_location: Option<&str>,
        logging_on: bool,
    ) -> RawInstance<'_> {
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
        let name = name.map(|n| CString::new(n).expect("no NUL"));
        let guid = guid.map(|g| CString::new(g).expect("no NUL"));
        let location = resource_location.map(|l| CString::new(l).expect("no NUL"));
        let ptr = |s: &Option<CString>| s.as_ref().map_or(std::ptr::null(), |s| s.as_ptr());
        // SAFETY: every pointer is null or valid for the duration of the call.
        let c = unsafe {
            (self.f.instantiate)(
                ptr(&name),
                fmu_type,
                ptr(&guid),
                ptr(&location),
                (&*callbacks as *const fmi2CallbackFunctions).cast(),
                0,
                c_int::from(logging_on),
            )
        };
        RawInstance {
            lib: self,
            c,
            log,
            _environment: environment,
            _callbacks: callbacks,
        }
    }

    /// A Co-Simulation instance with the right GUID, asserting success.
    pub fn instantiate(&self, fmu: &Fmu, name: &str, logging_on: bool) -> RawInstance<'_> {
        let instance = self.instantiate_with(
            Some(name),
            FMI2_CO_SIMULATION,
            Some(fmu.guid()),
            None,
            logging_on,
        );
        assert!(
            !instance.c.is_null(),
            "fmi2Instantiate failed: {:#?}",
            instance.log.peek()
        );
        instance
    }
}

/// A component created by [`RawLib::instantiate_with`]; freed on drop.
pub struct RawInstance<'a> {
    pub lib: &'a RawLib,
    pub c: C,
    pub log: Arc<Capture>,
    _environment: Box<Arc<dyn Logger>>,
    _callbacks: Box<fmi2CallbackFunctions>,
}

impl RawInstance<'_> {
    pub fn f(&self) -> &Functions {
        &self.lib.f
    }

    /// setupExperiment(no tolerance, 0, no stop time), enter and exit initialization.
    #[track_caller]
    pub fn init(&self) {
        // SAFETY: `c` is a live component of this library.
        unsafe {
            assert_eq!(
                status((self.f().setup_experiment)(self.c, 0, 0.0, 0.0, 0, 0.0)),
                fmi2Status::Ok
            );
            assert_eq!(
                status((self.f().enter_initialization_mode)(self.c)),
                fmi2Status::Ok
            );
            assert_eq!(
                status((self.f().exit_initialization_mode)(self.c)),
                fmi2Status::Ok,
                "{:#?}",
                self.log.peek()
            );
        }
    }
}

impl Drop for RawInstance<'_> {
    fn drop(&mut self) {
        if !self.c.is_null() {
            // SAFETY: `c` is a live component of this library, freed once.
            unsafe { (self.lib.f.free_instance)(self.c) };
        }
    }
}
