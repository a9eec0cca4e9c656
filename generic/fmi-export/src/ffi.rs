//! The C boundary: the generic bodies of the 44 FMI 2.0 functions, each catching panics,
//! checking every pointer before use, and handing safe slices to the instance.
//!
//! [`crate::export_fmu!`] expands to `#[no_mangle]` wrappers that call these for one model.

use crate::Model;
use crate::guard::guarded;
use crate::instance::{Instance, NOT_FATAL, Phase};
use crate::logging::{Logger, LoggerFn, Status};
use crate::state::{self, Snapshot};
use std::ffi::{CStr, c_char, c_int, c_uint, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::OnceLock;

pub type Fmi2Status = c_int;
pub type Fmi2Component = *mut c_void;
pub type Fmi2FmuState = *mut c_void;
pub type Fmi2ValueReference = c_uint;

const FMI2_CO_SIMULATION: c_int = 1;
const STATUS_KIND_DO_STEP: c_int = 0;
const STATUS_KIND_PENDING: c_int = 1;
const STATUS_KIND_LAST_SUCCESSFUL_TIME: c_int = 2;
const STATUS_KIND_TERMINATED: c_int = 3;

/// `fmi2CallbackFunctions`, as the importer passes it.
#[repr(C)]
pub struct CallbackFunctions {
    pub logger: Option<LoggerFn>,
    pub allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    pub free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    pub step_finished: Option<unsafe extern "C" fn(*mut c_void, c_int)>,
    pub component_environment: *mut c_void,
}

/// What `fmi2Component` points to: the instance and the FMU states it handed out.
struct Component<M: Model> {
    magic: u64,
    instance: Instance<M>,
    /// FMU states given to the importer; a pointer not in this list is never dereferenced.
    states: Vec<*mut Snapshot<M>>,
}

/// A per-model tag at the start of every component, so that a pointer from another FMU's
/// library, or a freed one still holding garbage, is refused instead of misread.
const fn magic_of(identifier: &str) -> u64 {
    let bytes = identifier.as_bytes();
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    let mut i = 0;
    while i < bytes.len() {
        hash ^= bytes[i] as u64;
        hash = hash.wrapping_mul(0x0000_0100_0000_01b3);
        i += 1;
    }
    hash
}

fn status(s: Status) -> Fmi2Status {
    s as Fmi2Status
}

/// The component behind `c`, or None for null or a pointer that is not one of ours.
///
/// # Safety
/// `c` must be null or a pointer returned by this library's `fmi2Instantiate` and not yet
/// freed (the magic check catches some, not all, violations of that contract).
unsafe fn component<'a, M: Model>(c: Fmi2Component) -> Option<&'a mut Component<M>> {
    if c.is_null() || !(c as *mut Component<M>).is_aligned() {
        return None;
    }
    // SAFETY: by the caller's contract `c` points to a live `Component<M>` that only the
    // calling thread uses during this call (FMI 2.0 forbids concurrent calls on one
    // instance).
    let component = unsafe { &mut *(c as *mut Component<M>) };
    (component.magic == const { magic_of(M::INFO.model_identifier) }).then_some(component)
}

/// Runs `body` on the instance behind `c`, turning a panic into `fmi2Error` with the
/// instance moved to the error state (see [`guarded`]), so that no unwind crosses the C
/// boundary.
fn with_instance<M: Model>(
    c: Fmi2Component,
    body: impl FnOnce(&mut Component<M>) -> Status,
) -> Fmi2Status {
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: `c` comes from the importer, which FMI obliges to pass a live instance.
        match unsafe { component::<M>(c) } {
            Some(component) => guarded(component, |comp| &mut comp.instance, body),
            None => Status::Error,
        }
    }));
    status(outcome.unwrap_or(Status::Error))
}

/// The importer's array as a slice: empty for n = 0 whatever the pointer (so a null
/// pointer never reaches `slice::from_raw_parts`), None for a null, misaligned or
/// impossibly long array.
///
/// # Safety
/// A non-null `ptr` must point to `n` readable elements for the duration of the call.
unsafe fn input_slice<'a, T>(ptr: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        return Some(&[]);
    }
    if ptr.is_null() || !ptr.is_aligned() || n > isize::MAX as usize / size_of::<T>().max(1) {
        return None;
    }
    // SAFETY: non-null, aligned, length within isize; validity is the caller's contract.
    Some(unsafe { std::slice::from_raw_parts(ptr, n) })
}

/// # Safety
/// A non-null `ptr` must point to `n` writable elements for the duration of the call.
unsafe fn output_slice<'a, T>(ptr: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        return Some(&mut []);
    }
    if ptr.is_null() || !ptr.is_aligned() || n > isize::MAX as usize / size_of::<T>().max(1) {
        return None;
    }
    // SAFETY: non-null, aligned, length within isize; validity is the caller's contract.
    Some(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
}

/// # Safety
/// `ptr` must be null or a NUL-terminated string.
unsafe fn c_str<'a>(ptr: *const c_char) -> Option<&'a CStr> {
    // SAFETY: non-null pointers are NUL-terminated strings by the caller's contract.
    (!ptr.is_null()).then(|| unsafe { CStr::from_ptr(ptr) })
}

pub fn get_types_platform() -> *const c_char {
    c"default".as_ptr()
}

pub fn get_version() -> *const c_char {
    c"2.0".as_ptr()
}

/// The expected GUID of model `M`, from the same generator that wrote its XML.
///
/// This renders the whole modelDescription and hashes it: call it once per model and keep
/// the result (see [`cached_guid`]), not once per instance.
pub fn guid_of<M: Model>() -> String {
    crate::model_description::generate(&M::INFO, &M::variables())
        .map(|(_, guid)| guid)
        .unwrap_or_default()
}

/// The GUID of model `M`, computed by [`guid_of`] on first use and then read from `cell`.
///
/// `cell` must be the one cell of model `M` (one `static` per [`crate::export_fmu!`]
/// expansion, i.e. per model type and loaded library). It caches the value of a pure
/// function of `M`'s declaration, which cannot change while the library is loaded: it is
/// written once and immutable afterwards, not mutable state.
pub fn cached_guid<M: Model>(cell: &'static OnceLock<Guid>) -> &'static str {
    cell.get_or_init(|| Guid::new(&guid_of::<M>())).as_str()
}

/// A GUID held in place, without the heap: a `String` in a library's `static` is never
/// freed, and a leak checker reports it lost once the library is unloaded.
pub struct Guid {
    bytes: [u8; Guid::CAPACITY],
    len: usize,
}

impl Guid {
    /// Room for the `{8-4-4-4-12}` form (38 bytes) and any GUID up to 64 bytes.
    const CAPACITY: usize = 64;

    fn new(text: &str) -> Guid {
        let mut bytes = [0; Guid::CAPACITY];
        // Cut at a character boundary if a GUID were ever longer (ours are 38 ASCII bytes).
        let mut len = text.len().min(Guid::CAPACITY);
        while !text.is_char_boundary(len) {
            len -= 1;
        }
        bytes[..len].copy_from_slice(&text.as_bytes()[..len]);
        Guid { bytes, len }
    }

    fn as_str(&self) -> &str {
        std::str::from_utf8(&self.bytes[..self.len]).unwrap_or_default()
    }
}

/// `guid` is the cell of [`cached_guid`] for `M`, so the GUID is computed once per library
/// rather than at every instantiation.
///
/// # Safety
/// Pointers as FMI 2.0 `fmi2Instantiate` specifies (each may be null; we check).
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate<M: Model>(
    guid: &'static OnceLock<Guid>,
    instance_name: *const c_char,
    fmu_type: c_int,
    fmu_guid: *const c_char,
    fmu_resource_location: *const c_char,
    functions: *const CallbackFunctions,
    _visible: c_int,
    logging_on: c_int,
) -> Fmi2Component {
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: a non-null callback struct is the importer's, valid during the call.
        let functions = unsafe { functions.as_ref() }?;
        let callback = functions.logger?;
        // SAFETY: FMI strings are NUL-terminated or null.
        let name = unsafe { c_str(instance_name) };
        let logger_name = name
            .map(|n| n.to_owned())
            .unwrap_or_else(|| c"(no instance name)".to_owned());
        let logger = Logger::new(
            callback,
            functions.component_environment,
            logger_name,
            logging_on != 0,
        );
        const F: &str = "fmi2Instantiate";
        let refuse = |logger: &Logger, message: std::fmt::Arguments<'_>| {
            logger.log(Status::Error, format_args!("{F}: {message}"));
            None
        };
        match name {
            None => return refuse(&logger, format_args!("instanceName is null")),
            Some(n) if n.to_bytes().iter().all(|b| b.is_ascii_whitespace()) => {
                return refuse(&logger, format_args!("instanceName is empty"));
            }
            Some(_) => {}
        }
        if fmu_type != FMI2_CO_SIMULATION {
            return refuse(
                &logger,
                format_args!(
                    "fmuType = {fmu_type}: this FMU supports Co-Simulation (fmi2CoSimulation = 1) only, not Model Exchange"
                ),
            );
        }
        let expected = cached_guid::<M>(guid);
        // SAFETY: FMI strings are NUL-terminated or null.
        match unsafe { c_str(fmu_guid) } {
            None => {
                return refuse(
                    &logger,
                    format_args!("fmuGUID is null (expected {expected})"),
                );
            }
            Some(g) if g.to_bytes() != expected.as_bytes() => {
                return refuse(
                    &logger,
                    format_args!(
                        "fmuGUID {} does not match this binary's {expected}: the modelDescription.xml and the binary come from different builds",
                        g.to_string_lossy()
                    ),
                );
            }
            Some(_) => {}
        }
        // SAFETY: FMI strings are NUL-terminated or null.
        if let Some(location) = unsafe { c_str(fmu_resource_location) }
            && !location.to_bytes().starts_with(b"file:")
        {
            logger.log(
                Status::Warning,
                format_args!(
                    "{F}: fmuResourceLocation '{}' is not a file: URI; ignored (this FMU needs no resources)",
                    location.to_string_lossy()
                ),
            );
        }
        let instance = Instance::<M>::new(logger, expected, M::variables());
        let component = Box::new(Component {
            magic: const { magic_of(M::INFO.model_identifier) },
            instance,
            states: Vec::new(),
        });
        Some(Box::into_raw(component) as Fmi2Component)
    }));
    outcome.ok().flatten().unwrap_or(std::ptr::null_mut())
}

/// # Safety
/// `c` is null or a live instance of this library; it is invalid after the call.
pub unsafe fn free_instance<M: Model>(c: Fmi2Component) {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: see `component`.
        if let Some(component) = unsafe { component::<M>(c) } {
            component.magic = 0;
            for snapshot in component.states.drain(..) {
                // SAFETY: every pointer in `states` came from Box::into_raw and is freed once.
                drop(unsafe { Box::from_raw(snapshot) });
            }
            // SAFETY: `c` came from Box::into_raw in `instantiate` and is freed once (the
            // magic was cleared, so a second free is refused by `component`).
            drop(unsafe { Box::from_raw(c as *mut Component<M>) });
        }
    }));
}

/// # Safety
/// `categories` points to `n` strings when n > 0.
pub unsafe fn set_debug_logging<M: Model>(
    c: Fmi2Component,
    logging_on: c_int,
    n: usize,
    categories: *const *const c_char,
) -> Fmi2Status {
    with_instance::<M>(c, |comp| {
        const F: &str = "fmi2SetDebugLogging";
        let inst = &mut comp.instance;
        if let Err(s) = inst.require(F, NOT_FATAL) {
            return s;
        }
        // SAFETY: the importer passes n category strings.
        let Some(list) = (unsafe { input_slice(categories, n) }) else {
            return inst.error(F, format_args!("categories is null with nCategories = {n}"));
        };
        if list.is_empty() {
            inst.logger.set_all(logging_on != 0);
            return Status::Ok;
        }
        // Check every name before changing any, so a bad list changes nothing.
        for &ptr in list {
            // SAFETY: FMI strings are NUL-terminated or null.
            let known = unsafe { c_str(ptr) }.is_some_and(|name| {
                crate::LOG_CATEGORIES
                    .iter()
                    .any(|(n, _)| n.as_bytes() == name.to_bytes())
            });
            if !known {
                // SAFETY: as above.
                let shown = unsafe { c_str(ptr) }
                    .map(|n| n.to_string_lossy().into_owned())
                    .unwrap_or_else(|| "(null)".to_owned());
                let names: Vec<&str> = crate::LOG_CATEGORIES.iter().map(|(n, _)| *n).collect();
                return inst.error(
                    F,
                    format_args!(
                        "unknown log category '{shown}' (known: {})",
                        names.join(", ")
                    ),
                );
            }
        }
        for &ptr in list {
            // SAFETY: checked non-null and NUL-terminated just above.
            let name = unsafe { CStr::from_ptr(ptr) };
            inst.logger.set_category(name.to_bytes(), logging_on != 0);
        }
        Status::Ok
    })
}

pub fn setup_experiment<M: Model>(
    c: Fmi2Component,
    tolerance_defined: c_int,
    tolerance: f64,
    start_time: f64,
    stop_time_defined: c_int,
    stop_time: f64,
) -> Fmi2Status {
    with_instance::<M>(c, |comp| {
        comp.instance.setup_experiment(
            (tolerance_defined != 0).then_some(tolerance),
            start_time,
            (stop_time_defined != 0).then_some(stop_time),
        )
    })
}

pub fn enter_initialization_mode<M: Model>(c: Fmi2Component) -> Fmi2Status {
    with_instance::<M>(c, |comp| comp.instance.enter_initialization_mode())
}

pub fn exit_initialization_mode<M: Model>(c: Fmi2Component) -> Fmi2Status {
    with_instance::<M>(c, |comp| comp.instance.exit_initialization_mode())
}

pub fn terminate<M: Model>(c: Fmi2Component) -> Fmi2Status {
    with_instance::<M>(c, |comp| comp.instance.terminate())
}

pub fn reset<M: Model>(c: Fmi2Component) -> Fmi2Status {
    with_instance::<M>(c, |comp| comp.instance.reset())
}

/// # Safety
/// `vr` and `value` point to `n` elements when n > 0.
pub unsafe fn get_values<M: Model, T: crate::instance::Slot>(
    function: &'static str,
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    n: usize,
    value: *mut T::C,
) -> Fmi2Status {
    with_instance::<M>(c, |comp| {
        let inst = &mut comp.instance;
        // SAFETY: the importer passes n value references and room for n values.
        let refs = unsafe { input_slice(vr, n) };
        // SAFETY: as above.
        let out = unsafe { output_slice(value, n) };
        match (refs, out) {
            (Some(refs), Some(out)) => inst.get::<T>(function, refs, out),
            (None, _) => inst.error(function, format_args!("vr is null with nvr = {n}")),
            (_, None) => inst.error(function, format_args!("value is null with nvr = {n}")),
        }
    })
}

/// # Safety
/// `vr` and `value` point to `n` elements when n > 0.
pub unsafe fn set_values<M: Model, T: crate::instance::Slot>(
    function: &'static str,
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    n: usize,
    value: *const T::C,
) -> Fmi2Status {
    with_instance::<M>(c, |comp| {
        let inst = &mut comp.instance;
        // SAFETY: the importer passes n value references and n values.
        let refs = unsafe { input_slice(vr, n) };
        // SAFETY: as above.
        let values = unsafe { input_slice(value, n) };
        match (refs, values) {
            (Some(refs), Some(values)) => inst.set::<T>(function, refs, values),
            (None, _) => inst.error(function, format_args!("vr is null with nvr = {n}")),
            (_, None) => inst.error(function, format_args!("value is null with nvr = {n}")),
        }
    })
}

/// # Safety
/// `vr`, `order` and `value` point to `n` elements when n > 0.
pub unsafe fn set_real_input_derivatives<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    n: usize,
    order: *const c_int,
    value: *const f64,
) -> Fmi2Status {
    const F: &str = "fmi2SetRealInputDerivatives";
    if !M::INFO.can_interpolate_inputs {
        return unsupported::<M>(
            c,
            F,
            "input derivatives are not used (canInterpolateInputs = false)",
        );
    }
    with_instance::<M>(c, |comp| {
        let inst = &mut comp.instance;
        // SAFETY: the importer passes n value references, n orders and n values.
        let refs = unsafe { input_slice(vr, n) };
        // SAFETY: as above.
        let orders = unsafe { input_slice(order, n) };
        // SAFETY: as above.
        let values = unsafe { input_slice(value, n) };
        match (refs, orders, values) {
            (Some(refs), Some(orders), Some(values)) => {
                inst.set_input_derivatives(F, refs, orders, values)
            }
            (None, _, _) => inst.error(F, format_args!("vr is null with nvr = {n}")),
            (_, None, _) => inst.error(F, format_args!("order is null with nvr = {n}")),
            (_, _, None) => inst.error(F, format_args!("value is null with nvr = {n}")),
        }
    })
}

/// String variables: this layer declares none, so any value reference is unknown.
///
/// # Safety
/// `vr` points to `n` elements when n > 0.
pub unsafe fn string_values<M: Model>(
    function: &'static str,
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    n: usize,
    value_is_null: bool,
    readable: bool,
) -> Fmi2Status {
    with_instance::<M>(c, |comp| {
        let inst = &mut comp.instance;
        let allowed: &[Phase] = if readable {
            &[
                Phase::InitializationMode,
                Phase::StepComplete,
                Phase::StepFailed,
                Phase::Terminated,
                Phase::Error,
            ]
        } else {
            &[
                Phase::Instantiated,
                Phase::InitializationMode,
                Phase::StepComplete,
            ]
        };
        if let Err(s) = inst.require(function, allowed) {
            return s;
        }
        // SAFETY: the importer passes n value references.
        match unsafe { input_slice(vr, n) } {
            None => inst.error(function, format_args!("vr is null with nvr = {n}")),
            Some(_) if n > 0 && value_is_null => {
                inst.error(function, format_args!("value is null with nvr = {n}"))
            }
            Some([]) => Status::Ok,
            Some([first, ..]) => inst.error(
                function,
                format_args!("unknown value reference {first} (this FMU has no String variables)"),
            ),
        }
    })
}

/// # Safety
/// `state` is null or points to an `fmi2FMUstate` slot.
pub unsafe fn get_fmu_state<M: Model>(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    with_instance::<M>(c, |comp| {
        const F: &str = "fmi2GetFMUstate";
        if let Err(s) = comp.instance.require(F, NOT_FATAL) {
            return s;
        }
        // SAFETY: a non-null slot is the importer's fmi2FMUstate variable.
        let Some(slot) = (unsafe { state.as_mut() }) else {
            return comp.instance.error(F, format_args!("FMUstate is null"));
        };
        let existing = *slot as *mut Snapshot<M>;
        if !existing.is_null() && comp.states.contains(&existing) {
            // SAFETY: `existing` is one of our live snapshots (checked in `states`).
            let snapshot = unsafe { &mut *existing };
            snapshot.core.clone_from(&comp.instance.core);
            return Status::Ok;
        }
        if !existing.is_null() {
            return comp.instance.error(
                F,
                format_args!("*FMUstate = {existing:p} is not an FMU state of this instance (pass NULL to get a new one)"),
            );
        }
        let snapshot = Box::into_raw(Box::new(Snapshot {
            core: comp.instance.core.clone(),
        }));
        comp.states.push(snapshot);
        *slot = snapshot as Fmi2FmuState;
        Status::Ok
    })
}

/// The snapshot behind `state`, only if this instance handed it out.
fn own_snapshot<'a, M: Model>(
    comp: &Component<M>,
    state: Fmi2FmuState,
) -> Option<&'a mut Snapshot<M>> {
    let ptr = state as *mut Snapshot<M>;
    // SAFETY: the pointer is in `states`, so it came from Box::into_raw and is not freed.
    (!ptr.is_null() && comp.states.contains(&ptr)).then(|| unsafe { &mut *ptr })
}

pub fn set_fmu_state<M: Model>(c: Fmi2Component, state: Fmi2FmuState) -> Fmi2Status {
    with_instance::<M>(c, |comp| {
        const F: &str = "fmi2SetFMUstate";
        if let Err(s) = comp.instance.require(F, NOT_FATAL) {
            return s;
        }
        match own_snapshot(comp, state) {
            Some(snapshot) => comp.instance.restore_state(F, &snapshot.core),
            None => comp.instance.error(
                F,
                format_args!("FMUstate {state:p} is not an FMU state of this instance"),
            ),
        }
    })
}

/// # Safety
/// `state` is null or points to an `fmi2FMUstate` slot.
pub unsafe fn free_fmu_state<M: Model>(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    with_instance::<M>(c, |comp| {
        const F: &str = "fmi2FreeFMUstate";
        // SAFETY: a non-null slot is the importer's fmi2FMUstate variable.
        let Some(slot) = (unsafe { state.as_mut() }) else {
            return comp.instance.error(F, format_args!("FMUstate is null"));
        };
        if slot.is_null() {
            return Status::Ok;
        }
        let ptr = *slot as *mut Snapshot<M>;
        match comp.states.iter().position(|&p| p == ptr) {
            Some(index) => {
                comp.states.swap_remove(index);
                // SAFETY: the pointer was in `states`: allocated by Box::into_raw, freed once.
                drop(unsafe { Box::from_raw(ptr) });
                *slot = std::ptr::null_mut();
                Status::Ok
            }
            None => comp.instance.error(
                F,
                format_args!("FMUstate {ptr:p} is not an FMU state of this instance"),
            ),
        }
    })
}

/// # Safety
/// `size` is null or points to a `size_t`.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: Fmi2Component,
    state: Fmi2FmuState,
    size: *mut usize,
) -> Fmi2Status {
    with_instance::<M>(c, |comp| {
        const F: &str = "fmi2SerializedFMUstateSize";
        let Some(snapshot) = own_snapshot(comp, state) else {
            return comp.instance.error(
                F,
                format_args!("FMUstate {state:p} is not an FMU state of this instance"),
            );
        };
        // SAFETY: a non-null `size` is the importer's size_t.
        let Some(size) = (unsafe { size.as_mut() }) else {
            return comp.instance.error(F, format_args!("size is null"));
        };
        *size = state::serialized_size(&comp.instance, &snapshot.core);
        Status::Ok
    })
}

/// # Safety
/// `bytes` points to `size` writable bytes when size > 0.
pub unsafe fn serialize_fmu_state<M: Model>(
    c: Fmi2Component,
    state: Fmi2FmuState,
    bytes: *mut c_char,
    size: usize,
) -> Fmi2Status {
    with_instance::<M>(c, |comp| {
        const F: &str = "fmi2SerializeFMUstate";
        let Some(snapshot) = own_snapshot(comp, state) else {
            return comp.instance.error(
                F,
                format_args!("FMUstate {state:p} is not an FMU state of this instance"),
            );
        };
        let blob = state::serialize(&comp.instance, &snapshot.core);
        if size < blob.len() {
            return comp.instance.error(
                F,
                format_args!("size = {size} is smaller than the serialized state ({} bytes; ask fmi2SerializedFMUstateSize)", blob.len()),
            );
        }
        // SAFETY: the importer passes `size` writable bytes.
        let Some(out) = (unsafe { output_slice(bytes as *mut u8, size) }) else {
            return comp.instance.error(
                F,
                format_args!("serializedState is null with size = {size}"),
            );
        };
        out[..blob.len()].copy_from_slice(&blob);
        Status::Ok
    })
}

/// # Safety
/// `bytes` points to `size` readable bytes when size > 0; `state` is null or a slot.
pub unsafe fn deserialize_fmu_state<M: Model>(
    c: Fmi2Component,
    bytes: *const c_char,
    size: usize,
    state: *mut Fmi2FmuState,
) -> Fmi2Status {
    with_instance::<M>(c, |comp| {
        const F: &str = "fmi2DeSerializeFMUstate";
        if let Err(s) = comp.instance.require(F, NOT_FATAL) {
            return s;
        }
        // SAFETY: the importer passes `size` readable bytes.
        let Some(blob) = (unsafe { input_slice(bytes as *const u8, size) }) else {
            return comp.instance.error(
                F,
                format_args!("serializedState is null with size = {size}"),
            );
        };
        // SAFETY: a non-null slot is the importer's fmi2FMUstate variable.
        let Some(slot) = (unsafe { state.as_mut() }) else {
            return comp.instance.error(F, format_args!("FMUstate is null"));
        };
        match state::deserialize(&comp.instance, blob) {
            Ok(core) => {
                let snapshot = Box::into_raw(Box::new(Snapshot { core }));
                comp.states.push(snapshot);
                *slot = snapshot as Fmi2FmuState;
                Status::Ok
            }
            Err(reason) => comp
                .instance
                .error(F, format_args!("serialized state refused: {reason}")),
        }
    })
}

/// Functions of capabilities the FMU does not declare: each says why and fails.
pub fn unsupported<M: Model>(
    c: Fmi2Component,
    function: &'static str,
    why: &'static str,
) -> Fmi2Status {
    with_instance::<M>(c, |comp| {
        comp.instance.error(function, format_args!("{why}"))
    })
}

pub fn do_step<M: Model>(
    c: Fmi2Component,
    current_communication_point: f64,
    communication_step_size: f64,
    _no_set_fmu_state_prior: c_int,
) -> Fmi2Status {
    with_instance::<M>(c, |comp| {
        comp.instance
            .do_step(current_communication_point, communication_step_size)
    })
}

pub fn cancel_step<M: Model>(c: Fmi2Component) -> Fmi2Status {
    with_instance::<M>(c, |comp| {
        comp.instance.error(
            "fmi2CancelStep",
            format_args!(
                "no step is in progress in state '{}': fmi2DoStep always completes before it returns",
                comp.instance.core.phase
            ),
        )
    })
}

/// # Safety
/// `value` is null or points to an `fmi2Status`.
pub unsafe fn get_status<M: Model>(c: Fmi2Component, kind: c_int, value: *mut c_int) -> Fmi2Status {
    with_instance::<M>(c, |comp| {
        const F: &str = "fmi2GetStatus";
        let inst = &comp.instance;
        if let Err(s) = inst.status_query(F) {
            return s;
        }
        // SAFETY: a non-null `value` is the importer's fmi2Status.
        let Some(value) = (unsafe { value.as_mut() }) else {
            return inst.error(F, format_args!("value is null"));
        };
        match kind {
            STATUS_KIND_DO_STEP => {
                // FMI 2.0: only meaningful after fmi2Pending, which this FMU never returns.
                *value = status(Status::Ok);
                inst.logger.log(Status::Discard, format_args!("{F}: fmi2DoStepStatus is only available after fmi2DoStep returned fmi2Pending, which this FMU never does"));
                Status::Discard
            }
            other => inst.error(
                F,
                format_args!(
                    "status kind {other} does not deliver an fmi2Status (use fmi2DoStepStatus = 0)"
                ),
            ),
        }
    })
}

/// # Safety
/// `value` is null or points to an `fmi2Real`.
pub unsafe fn get_real_status<M: Model>(
    c: Fmi2Component,
    kind: c_int,
    value: *mut f64,
) -> Fmi2Status {
    with_instance::<M>(c, |comp| {
        const F: &str = "fmi2GetRealStatus";
        let inst = &comp.instance;
        if let Err(s) = inst.status_query(F) {
            return s;
        }
        // SAFETY: a non-null `value` is the importer's fmi2Real.
        let Some(value) = (unsafe { value.as_mut() }) else {
            return inst.error(F, format_args!("value is null"));
        };
        if kind == STATUS_KIND_LAST_SUCCESSFUL_TIME {
            *value = inst.core.last_successful_time;
            Status::Ok
        } else {
            inst.error(
                F,
                format_args!(
                    "status kind {kind} does not deliver a Real (use fmi2LastSuccessfulTime = 2)"
                ),
            )
        }
    })
}

/// # Safety
/// `value` is null or points to an `fmi2Integer`.
pub unsafe fn get_integer_status<M: Model>(
    c: Fmi2Component,
    kind: c_int,
    value: *mut c_int,
) -> Fmi2Status {
    with_instance::<M>(c, |comp| {
        let _ = value;
        comp.instance.error(
            "fmi2GetIntegerStatus",
            format_args!("status kind {kind}: FMI 2.0 defines no Integer status"),
        )
    })
}

/// # Safety
/// `value` is null or points to an `fmi2Boolean`.
pub unsafe fn get_boolean_status<M: Model>(
    c: Fmi2Component,
    kind: c_int,
    value: *mut c_int,
) -> Fmi2Status {
    with_instance::<M>(c, |comp| {
        const F: &str = "fmi2GetBooleanStatus";
        let inst = &comp.instance;
        if let Err(s) = inst.status_query(F) {
            return s;
        }
        // SAFETY: a non-null `value` is the importer's fmi2Boolean.
        let Some(value) = (unsafe { value.as_mut() }) else {
            return inst.error(F, format_args!("value is null"));
        };
        if kind == STATUS_KIND_TERMINATED {
            *value = c_int::from(inst.wants_to_terminate());
            Status::Ok
        } else {
            inst.error(
                F,
                format_args!(
                    "status kind {kind} does not deliver a Boolean (use fmi2Terminated = 3)"
                ),
            )
        }
    })
}

/// # Safety
/// `value` is null or points to an `fmi2String` slot.
pub unsafe fn get_string_status<M: Model>(
    c: Fmi2Component,
    kind: c_int,
    value: *mut *const c_char,
) -> Fmi2Status {
    with_instance::<M>(c, |comp| {
        const F: &str = "fmi2GetStringStatus";
        let inst = &comp.instance;
        if let Err(s) = inst.status_query(F) {
            return s;
        }
        // SAFETY: a non-null `value` is the importer's fmi2String slot.
        let Some(value) = (unsafe { value.as_mut() }) else {
            return inst.error(F, format_args!("value is null"));
        };
        if kind == STATUS_KIND_PENDING {
            *value = c"".as_ptr();
            inst.logger.log(Status::Discard, format_args!("{F}: fmi2PendingStatus is only available while a step is pending, which never happens with this FMU"));
            Status::Discard
        } else {
            inst.error(
                F,
                format_args!(
                    "status kind {kind} does not deliver a String (use fmi2PendingStatus = 1)"
                ),
            )
        }
    })
}

/// The 44 `#[no_mangle]` functions for one model; see [`crate::export_fmu!`].
#[doc(hidden)]
#[macro_export]
macro_rules! __export_functions {
    ($m:ty) => {
        const _: () = {
            use ::std::ffi::{c_char, c_int, c_void};
            use $crate::ffi::{self, CallbackFunctions, Fmi2Component as C, Fmi2FmuState, Fmi2Status as S, Fmi2ValueReference as Vr};
            /// This library's GUID, computed at the first fmi2Instantiate (see `ffi::cached_guid`).
            static GUID: ::std::sync::OnceLock<$crate::ffi::Guid> = ::std::sync::OnceLock::new();
            const ME: &str = "this FMU implements FMI 2.0 Co-Simulation only; Model Exchange functions are not supported";

            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char { ffi::get_types_platform() }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetVersion() -> *const c_char { ffi::get_version() }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetDebugLogging(c: C, on: c_int, n: usize, cats: *const *const c_char) -> S {
                // SAFETY: arguments are forwarded unchanged; `ffi` checks them.
                unsafe { ffi::set_debug_logging::<$m>(c, on, n, cats) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Instantiate(name: *const c_char, ty: c_int, guid: *const c_char, res: *const c_char, f: *const CallbackFunctions, visible: c_int, on: c_int) -> C {
                // SAFETY: arguments are forwarded unchanged; `ffi` checks them.
                unsafe { ffi::instantiate::<$m>(&GUID, name, ty, guid, res, f, visible, on) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2FreeInstance(c: C) {
                // SAFETY: arguments are forwarded unchanged; `ffi` checks them.
                unsafe { ffi::free_instance::<$m>(c) }
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2SetupExperiment(c: C, tol_defined: c_int, tol: f64, start: f64, stop_defined: c_int, stop: f64) -> S {
                ffi::setup_experiment::<$m>(c, tol_defined, tol, start, stop_defined, stop)
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2EnterInitializationMode(c: C) -> S { ffi::enter_initialization_mode::<$m>(c) }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2ExitInitializationMode(c: C) -> S { ffi::exit_initialization_mode::<$m>(c) }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2Terminate(c: C) -> S { ffi::terminate::<$m>(c) }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2Reset(c: C) -> S { ffi::reset::<$m>(c) }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetReal(c: C, vr: *const Vr, n: usize, v: *mut f64) -> S {
                // SAFETY: arguments are forwarded unchanged; `ffi` checks them.
                unsafe { ffi::get_values::<$m, f64>("fmi2GetReal", c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetInteger(c: C, vr: *const Vr, n: usize, v: *mut c_int) -> S {
                // SAFETY: arguments are forwarded unchanged; `ffi` checks them.
                unsafe { ffi::get_values::<$m, i32>("fmi2GetInteger", c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetBoolean(c: C, vr: *const Vr, n: usize, v: *mut c_int) -> S {
                // SAFETY: arguments are forwarded unchanged; `ffi` checks them.
                unsafe { ffi::get_values::<$m, bool>("fmi2GetBoolean", c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetString(c: C, vr: *const Vr, n: usize, v: *mut *const c_char) -> S {
                // SAFETY: arguments are forwarded unchanged; `ffi` checks them.
                unsafe { ffi::string_values::<$m>("fmi2GetString", c, vr, n, v.is_null(), true) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetReal(c: C, vr: *const Vr, n: usize, v: *const f64) -> S {
                // SAFETY: arguments are forwarded unchanged; `ffi` checks them.
                unsafe { ffi::set_values::<$m, f64>("fmi2SetReal", c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetInteger(c: C, vr: *const Vr, n: usize, v: *const c_int) -> S {
                // SAFETY: arguments are forwarded unchanged; `ffi` checks them.
                unsafe { ffi::set_values::<$m, i32>("fmi2SetInteger", c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetBoolean(c: C, vr: *const Vr, n: usize, v: *const c_int) -> S {
                // SAFETY: arguments are forwarded unchanged; `ffi` checks them.
                unsafe { ffi::set_values::<$m, bool>("fmi2SetBoolean", c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetString(c: C, vr: *const Vr, n: usize, v: *const *const c_char) -> S {
                // SAFETY: arguments are forwarded unchanged; `ffi` checks them.
                unsafe { ffi::string_values::<$m>("fmi2SetString", c, vr, n, v.is_null(), false) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetFMUstate(c: C, s: *mut Fmi2FmuState) -> S {
                // SAFETY: arguments are forwarded unchanged; `ffi` checks them.
                unsafe { ffi::get_fmu_state::<$m>(c, s) }
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2SetFMUstate(c: C, s: Fmi2FmuState) -> S { ffi::set_fmu_state::<$m>(c, s) }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2FreeFMUstate(c: C, s: *mut Fmi2FmuState) -> S {
                // SAFETY: arguments are forwarded unchanged; `ffi` checks them.
                unsafe { ffi::free_fmu_state::<$m>(c, s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SerializedFMUstateSize(c: C, s: Fmi2FmuState, size: *mut usize) -> S {
                // SAFETY: arguments are forwarded unchanged; `ffi` checks them.
                unsafe { ffi::serialized_fmu_state_size::<$m>(c, s, size) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SerializeFMUstate(c: C, s: Fmi2FmuState, bytes: *mut c_char, size: usize) -> S {
                // SAFETY: arguments are forwarded unchanged; `ffi` checks them.
                unsafe { ffi::serialize_fmu_state::<$m>(c, s, bytes, size) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2DeSerializeFMUstate(c: C, bytes: *const c_char, size: usize, s: *mut Fmi2FmuState) -> S {
                // SAFETY: arguments are forwarded unchanged; `ffi` checks them.
                unsafe { ffi::deserialize_fmu_state::<$m>(c, bytes, size, s) }
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetDirectionalDerivative(c: C, _u: *const Vr, _nu: usize, _k: *const Vr, _nk: usize, _dk: *const f64, _du: *mut f64) -> S {
                ffi::unsupported::<$m>(c, "fmi2GetDirectionalDerivative", "directional derivatives are not provided (providesDirectionalDerivative = false)")
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2EnterEventMode(c: C) -> S { ffi::unsupported::<$m>(c, "fmi2EnterEventMode", ME) }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2NewDiscreteStates(c: C, _info: *mut c_void) -> S { ffi::unsupported::<$m>(c, "fmi2NewDiscreteStates", ME) }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2EnterContinuousTimeMode(c: C) -> S { ffi::unsupported::<$m>(c, "fmi2EnterContinuousTimeMode", ME) }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2CompletedIntegratorStep(c: C, _no_set: c_int, _enter: *mut c_int, _term: *mut c_int) -> S { ffi::unsupported::<$m>(c, "fmi2CompletedIntegratorStep", ME) }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2SetTime(c: C, _t: f64) -> S { ffi::unsupported::<$m>(c, "fmi2SetTime", ME) }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2SetContinuousStates(c: C, _x: *const f64, _n: usize) -> S { ffi::unsupported::<$m>(c, "fmi2SetContinuousStates", ME) }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetDerivatives(c: C, _x: *mut f64, _n: usize) -> S { ffi::unsupported::<$m>(c, "fmi2GetDerivatives", ME) }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetEventIndicators(c: C, _x: *mut f64, _n: usize) -> S { ffi::unsupported::<$m>(c, "fmi2GetEventIndicators", ME) }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetContinuousStates(c: C, _x: *mut f64, _n: usize) -> S { ffi::unsupported::<$m>(c, "fmi2GetContinuousStates", ME) }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetNominalsOfContinuousStates(c: C, _x: *mut f64, _n: usize) -> S { ffi::unsupported::<$m>(c, "fmi2GetNominalsOfContinuousStates", ME) }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetRealInputDerivatives(c: C, vr: *const Vr, n: usize, o: *const c_int, v: *const f64) -> S {
                // SAFETY: forwarded as received; `set_real_input_derivatives` checks them.
                unsafe { ffi::set_real_input_derivatives::<$m>(c, vr, n, o, v) }
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetRealOutputDerivatives(c: C, _vr: *const Vr, _n: usize, _o: *const c_int, _v: *mut f64) -> S {
                ffi::unsupported::<$m>(c, "fmi2GetRealOutputDerivatives", "output derivatives are not provided (maxOutputDerivativeOrder = 0)")
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2DoStep(c: C, t: f64, h: f64, no_prior: c_int) -> S { ffi::do_step::<$m>(c, t, h, no_prior) }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2CancelStep(c: C) -> S { ffi::cancel_step::<$m>(c) }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetStatus(c: C, k: c_int, v: *mut c_int) -> S {
                // SAFETY: arguments are forwarded unchanged; `ffi` checks them.
                unsafe { ffi::get_status::<$m>(c, k, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetRealStatus(c: C, k: c_int, v: *mut f64) -> S {
                // SAFETY: arguments are forwarded unchanged; `ffi` checks them.
                unsafe { ffi::get_real_status::<$m>(c, k, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetIntegerStatus(c: C, k: c_int, v: *mut c_int) -> S {
                // SAFETY: arguments are forwarded unchanged; `ffi` checks them.
                unsafe { ffi::get_integer_status::<$m>(c, k, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(c: C, k: c_int, v: *mut c_int) -> S {
                // SAFETY: arguments are forwarded unchanged; `ffi` checks them.
                unsafe { ffi::get_boolean_status::<$m>(c, k, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetStringStatus(c: C, k: c_int, v: *mut *const c_char) -> S {
                // SAFETY: arguments are forwarded unchanged; `ffi` checks them.
                unsafe { ffi::get_string_status::<$m>(c, k, v) }
            }
        };
    };
}

#[cfg(test)]
mod tests {
    use super::{cached_guid, guid_of};
    use crate::Model;
    use crate::test_model::Tiny;
    use std::sync::OnceLock;

    #[test]
    fn the_cached_guid_is_the_freshly_generated_one() {
        static CELL: OnceLock<super::Guid> = OnceLock::new();
        let (_, fresh) =
            crate::model_description::generate(&Tiny::INFO, &Tiny::variables()).expect("valid");
        let first = cached_guid::<Tiny>(&CELL);
        assert_eq!(first, fresh);
        assert_eq!(guid_of::<Tiny>(), fresh);
        let again = cached_guid::<Tiny>(&CELL);
        assert!(std::ptr::eq(first, again), "the second call reads the cell");
    }
}
