//! The FMI 2.0 Co-Simulation C API: all 25 common and 9 co-simulation functions, with the
//! standard's signatures (fmi2FunctionTypes.h). This is the crate's `unsafe` boundary: every
//! export runs inside one panic guard, checks its pointers before building slices, and hands
//! safe values to [`Instance`].

use super::access::StatusKind;
use super::instance::Instance;
use super::logging::HostLogger;
use super::snapshot::Snapshot;
use super::state::{allowed, FmiState, Status};
use libc::{c_char, c_int, c_uint, c_void, size_t};
use std::ffi::{CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};

/// `fmi2Component`.
pub type Fmi2Component = *mut c_void;
/// `fmi2ComponentEnvironment`.
pub type Fmi2ComponentEnvironment = *mut c_void;
/// `fmi2FMUstate`.
pub type Fmi2FmuState = *mut c_void;
/// `fmi2ValueReference`.
pub type Fmi2ValueReference = c_uint;
/// `fmi2Real`.
pub type Fmi2Real = f64;
/// `fmi2Integer`.
pub type Fmi2Integer = c_int;
/// `fmi2Boolean`.
pub type Fmi2Boolean = c_int;
/// `fmi2String`.
pub type Fmi2String = *const c_char;
/// `fmi2Byte`.
pub type Fmi2Byte = c_char;
/// `fmi2Status` (a C enum: `unsigned int` with gcc and clang).
pub type Fmi2Status = c_uint;
/// `fmi2Type` (a C enum).
pub type Fmi2Type = c_uint;
/// `fmi2StatusKind` (a C enum).
pub type Fmi2StatusKind = c_uint;

/// `fmi2CallbackLogger`: variadic; the FMU always passes `"%s"` and the message.
pub type Fmi2CallbackLogger =
    Option<unsafe extern "C" fn(Fmi2ComponentEnvironment, Fmi2String, Fmi2Status, Fmi2String, Fmi2String, ...)>;

/// `fmi2CallbackFunctions`.
#[repr(C)]
#[derive(Clone, Copy)]
pub struct Fmi2CallbackFunctions {
    /// The logger.
    pub logger: Fmi2CallbackLogger,
    /// `allocateMemory` (not used: `canNotUseMemoryManagementFunctions`).
    pub allocate_memory: Option<unsafe extern "C" fn(size_t, size_t) -> *mut c_void>,
    /// `freeMemory` (not used).
    pub free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    /// `stepFinished` (not used: the FMU steps synchronously).
    pub step_finished: Option<unsafe extern "C" fn(Fmi2ComponentEnvironment, Fmi2Status)>,
    /// `componentEnvironment`, passed back to the logger.
    pub component_environment: Fmi2ComponentEnvironment,
}

const COMPONENT_MAGIC: u64 = 0x4849_5057_4541_5232; // "HIPWEAR2"
const STATE_MAGIC: u64 = 0x4849_5057_5354_4154; // "HIPWSTAT"
const FMI2_CO_SIMULATION: Fmi2Type = 1;

/// What an `fmi2Component` points to.
struct Component {
    magic: u64,
    instance: Instance,
}

/// What an `fmi2FMUstate` points to.
struct StateBox {
    magic: u64,
    snapshot: Snapshot,
    bytes: Option<Vec<u8>>,
}

/// The host's logger callback, with its environment and the instance name.
struct CLogger {
    callback: unsafe extern "C" fn(Fmi2ComponentEnvironment, Fmi2String, Fmi2Status, Fmi2String, Fmi2String, ...),
    environment: Fmi2ComponentEnvironment,
    name: CString,
}

// SAFETY: the FMI standard lets a host use one instance from one thread at a time; the
// environment pointer is only handed back to the host's own callback.
unsafe impl Send for CLogger {}

fn c_text(text: &str) -> CString {
    CString::new(text.replace('\0', " ")).unwrap_or_default()
}

impl HostLogger for CLogger {
    fn log(&self, status: Status, category: &str, message: &str) {
        let category = c_text(category);
        let message = c_text(message);
        // SAFETY: the callback was given by the host for this purpose; every string is a
        // valid NUL-terminated C string that outlives the call; the format is "%s".
        unsafe {
            (self.callback)(
                self.environment,
                self.name.as_ptr(),
                status as Fmi2Status,
                category.as_ptr(),
                c"%s".as_ptr(),
                message.as_ptr(),
            )
        }
    }
}

fn panic_text(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into())
}

/// Runs `f` on the instance behind `c` inside the panic guard. A NULL or foreign pointer is
/// an error; a panic becomes `fmi2Fatal` and puts the instance in the fatal state.
///
/// # Safety
/// `c` must be NULL or a pointer returned by `fmi2Instantiate` and not yet freed.
unsafe fn with_instance(c: Fmi2Component, f: impl FnOnce(&mut Instance) -> Status) -> Fmi2Status {
    if c.is_null() {
        return Status::Error as Fmi2Status;
    }
    // SAFETY: by the contract above, a non-NULL `c` points to a live `Component`.
    let component = unsafe { &mut *(c as *mut Component) };
    if component.magic != COMPONENT_MAGIC {
        return Status::Error as Fmi2Status;
    }
    if component.instance.state() == FmiState::Fatal {
        return Status::Fatal as Fmi2Status;
    }
    match catch_unwind(AssertUnwindSafe(|| f(&mut component.instance))) {
        Ok(status) => status as Fmi2Status,
        Err(payload) => {
            let text = format!(
                "internal error (a bug in HipWear, please report it): {}",
                panic_text(payload.as_ref())
            );
            let _ = catch_unwind(AssertUnwindSafe(|| component.instance.fail(Status::Fatal, &text)));
            Status::Fatal as Fmi2Status
        }
    }
}

/// A slice from a host array, or an error if it is NULL while `n > 0`.
///
/// # Safety
/// A non-NULL `ptr` must point to `n` valid elements.
unsafe fn slice<'a, T>(ptr: *const T, n: size_t) -> Option<&'a [T]> {
    if n == 0 {
        Some(&[])
    } else if ptr.is_null() || n > isize::MAX as usize / std::mem::size_of::<T>().max(1) {
        None
    } else {
        // SAFETY: non-NULL, and the host promises `n` elements.
        Some(unsafe { std::slice::from_raw_parts(ptr, n) })
    }
}

/// A mutable slice from a host array, or an error if it is NULL while `n > 0`.
///
/// # Safety
/// A non-NULL `ptr` must point to `n` valid, writable elements.
unsafe fn slice_mut<'a, T>(ptr: *mut T, n: size_t) -> Option<&'a mut [T]> {
    if n == 0 {
        Some(&mut [])
    } else if ptr.is_null() || n > isize::MAX as usize / std::mem::size_of::<T>().max(1) {
        None
    } else {
        // SAFETY: non-NULL, and the host promises `n` writable elements.
        Some(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
    }
}

fn null_array(instance: &mut Instance, function: &str) -> Status {
    instance.fail(
        Status::Error,
        &format!("{function}: an array argument is NULL while nvr > 0"),
    )
}

/// Reads a C string, or `None` for NULL.
///
/// # Safety
/// A non-NULL `s` must be a valid NUL-terminated string.
unsafe fn text(s: Fmi2String) -> Option<String> {
    if s.is_null() {
        None
    } else {
        // SAFETY: non-NULL and NUL-terminated by the caller's contract.
        Some(unsafe { CStr::from_ptr(s) }.to_string_lossy().into_owned())
    }
}

/// `fmi2GetTypesPlatform`.
#[no_mangle]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

/// `fmi2GetVersion`.
#[no_mangle]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

/// `fmi2Instantiate`: checks the type and the GUID, copies the callbacks.
///
/// # Safety
/// String arguments must be NULL or NUL-terminated; `functions` NULL or a valid struct.
#[no_mangle]
pub unsafe extern "C" fn fmi2Instantiate(
    instance_name: Fmi2String,
    fmu_type: Fmi2Type,
    fmu_guid: Fmi2String,
    _fmu_resource_location: Fmi2String,
    functions: *const Fmi2CallbackFunctions,
    _visible: Fmi2Boolean,
    logging_on: Fmi2Boolean,
) -> Fmi2Component {
    let result = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: the host passes NULL or valid NUL-terminated strings and struct.
        let name = unsafe { text(instance_name) };
        let callbacks = if functions.is_null() {
            None
        } else {
            Some(unsafe { *functions })
        };
        let logger: Option<Box<dyn HostLogger>> = callbacks.and_then(|f| f.logger).map(|callback| {
            Box::new(CLogger {
                callback,
                environment: callbacks.map_or(std::ptr::null_mut(), |f| f.component_environment),
                name: c_text(name.as_deref().unwrap_or("")),
            }) as Box<dyn HostLogger>
        });
        let instance = Instance::new(name.clone().unwrap_or_default(), logger, logging_on != 0);
        let refuse = |instance: &mut Instance, text: &str| {
            instance.fail(Status::Error, &format!("fmi2Instantiate: {text}"));
            std::ptr::null_mut()
        };
        let mut instance = instance;
        let Some(name) = name.filter(|n| !n.is_empty()) else {
            return refuse(&mut instance, "the instance name is NULL or empty");
        };
        let _ = name;
        if fmu_type != FMI2_CO_SIMULATION {
            return refuse(
                &mut instance,
                "this FMU supports Co-Simulation only (fmuType must be fmi2CoSimulation)",
            );
        }
        // SAFETY: as above.
        let guid = unsafe { text(fmu_guid) };
        if guid.as_deref() != Some(super::xml::guid()) {
            let text = format!(
                "the GUID {:?} is not this FMU's {}",
                guid.unwrap_or_default(),
                super::xml::guid()
            );
            return refuse(&mut instance, &text);
        }
        Box::into_raw(Box::new(Component {
            magic: COMPONENT_MAGIC,
            instance,
        })) as Fmi2Component
    }));
    result.unwrap_or(std::ptr::null_mut())
}

/// `fmi2FreeInstance`.
///
/// # Safety
/// `c` must be NULL or a live pointer from `fmi2Instantiate`.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: Fmi2Component) {
    if c.is_null() {
        return;
    }
    let _ = catch_unwind(AssertUnwindSafe(|| {
        let component = c as *mut Component;
        // SAFETY: a live pointer from fmi2Instantiate (checked by its tag before freeing).
        unsafe {
            if (*component).magic == COMPONENT_MAGIC {
                (*component).magic = 0;
                drop(Box::from_raw(component));
            }
        }
    }));
}

/// `fmi2SetDebugLogging`.
///
/// # Safety
/// `categories` must be NULL or hold `n` NUL-terminated strings.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: Fmi2Component,
    logging_on: Fmi2Boolean,
    n: size_t,
    categories: *const Fmi2String,
) -> Fmi2Status {
    let call = |i: &mut Instance| {
        // SAFETY: `categories` is NULL or holds `n` strings (this function's contract).
        let Some(list) = (unsafe { slice(categories, n) }) else {
            return null_array(i, "fmi2SetDebugLogging");
        };
        // SAFETY: each of the `n` strings is NUL-terminated (this function's contract).
        let names: Vec<String> = list.iter().map(|s| unsafe { text(*s) }.unwrap_or_default()).collect();
        i.set_debug_logging(logging_on != 0, &names)
    };
    // SAFETY: `c` is NULL or a live instance, by this function's contract.
    unsafe { with_instance(c, call) }
}

/// `fmi2SetupExperiment`.
///
/// # Safety
/// `c` must be NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: Fmi2Component,
    tolerance_defined: Fmi2Boolean,
    tolerance: Fmi2Real,
    start_time: Fmi2Real,
    stop_time_defined: Fmi2Boolean,
    stop_time: Fmi2Real,
) -> Fmi2Status {
    let call = |i: &mut Instance| {
        i.setup_experiment(
            (tolerance_defined != 0).then_some(tolerance),
            start_time,
            (stop_time_defined != 0).then_some(stop_time),
        )
    };
    // SAFETY: `c` is NULL or a live instance, by this function's contract.
    unsafe { with_instance(c, call) }
}

macro_rules! simple_export {
    ($(#[$doc:meta])* $name:ident => $method:ident) => {
        $(#[$doc])*
        ///
        /// # Safety
        /// `c` must be NULL or a live instance.
        #[no_mangle]
        pub unsafe extern "C" fn $name(c: Fmi2Component) -> Fmi2Status {
            // SAFETY: `c` is NULL or a live instance, by this function's contract.
            unsafe { with_instance(c, |i| i.$method()) }
        }
    };
}

simple_export!(
    /// `fmi2EnterInitializationMode`.
    fmi2EnterInitializationMode => enter_initialization_mode
);
simple_export!(
    /// `fmi2ExitInitializationMode`.
    fmi2ExitInitializationMode => exit_initialization_mode
);
simple_export!(
    /// `fmi2Terminate`.
    fmi2Terminate => terminate
);
simple_export!(
    /// `fmi2Reset`.
    fmi2Reset => reset
);
simple_export!(
    /// `fmi2CancelStep`.
    fmi2CancelStep => cancel_step
);

/// Values a get or set call converts on the stack; longer calls use the heap.
const SCRATCH_VALUES: usize = 256;

/// Runs `f` on `n` default values: on the stack up to [`SCRATCH_VALUES`], so that the calls a
/// host makes every step allocate nothing.
fn with_scratch<T: Default, R>(n: usize, f: impl FnOnce(&mut [T]) -> R) -> R {
    if n <= SCRATCH_VALUES {
        let mut stack: [T; SCRATCH_VALUES] = std::array::from_fn(|_| T::default());
        f(&mut stack[..n])
    } else {
        f(&mut (0..n).map(|_| T::default()).collect::<Vec<T>>())
    }
}

macro_rules! get_export {
    ($(#[$doc:meta])* $name:ident, $c_ty:ty, $rust_ty:ty, $method:ident, $convert:expr) => {
        $(#[$doc])*
        ///
        /// # Safety
        /// `vr` and `value` must be NULL or hold `nvr` elements.
        #[no_mangle]
        pub unsafe extern "C" fn $name(c: Fmi2Component, vr: *const Fmi2ValueReference, nvr: size_t, value: *mut $c_ty) -> Fmi2Status {
            let call = |i: &mut Instance| {
            // SAFETY: `vr` is NULL or holds `nvr` elements (this function's contract).
                let refs = unsafe { slice(vr, nvr) };
                // SAFETY: `value` is NULL or holds `nvr` writable elements (this function's contract).
                let out = unsafe { slice_mut(value, nvr) };
                let (Some(refs), Some(out)) = (refs, out) else {
                return null_array(i, stringify!($name));
            };
            // Read into scratch first: `value` is written only if every read succeeds.
            with_scratch(refs.len(), |values: &mut [$rust_ty]| {
                let status = i.$method(refs, values);
                if status == Status::Ok {
                    for (o, v) in out.iter_mut().zip(values.iter()) {
                        *o = $convert(*v);
                    }
                }
                status
            })
            };
            // SAFETY: `c` is NULL or a live instance, by this function's contract.
            unsafe { with_instance(c, call) }
        }
    };
}

get_export!(
    /// `fmi2GetReal`.
    fmi2GetReal, Fmi2Real, f64, get_real, |v| v
);
get_export!(
    /// `fmi2GetInteger`.
    fmi2GetInteger, Fmi2Integer, i32, get_integer, |v| v
);
get_export!(
    /// `fmi2GetBoolean`.
    fmi2GetBoolean, Fmi2Boolean, bool, get_boolean, |v: bool| Fmi2Boolean::from(v)
);

/// `fmi2GetString`: the strings stay valid until the next call on the instance.
///
/// # Safety
/// `vr` and `value` must be NULL or hold `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetString(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: size_t,
    value: *mut Fmi2String,
) -> Fmi2Status {
    let call = |i: &mut Instance| {
        // SAFETY: `vr` is NULL or holds `nvr` elements (this function's contract).
        let refs = unsafe { slice(vr, nvr) };
        // SAFETY: `value` is NULL or holds `nvr` writable elements (this function's contract).
        let out = unsafe { slice_mut(value, nvr) };
        let (Some(refs), Some(out)) = (refs, out) else {
            return null_array(i, "fmi2GetString");
        };
        match i.get_string(refs) {
            Ok(texts) => {
                for (o, t) in out.iter_mut().zip(texts) {
                    *o = t.as_ptr();
                }
                Status::Ok
            }
            Err(status) => status,
        }
    };
    // SAFETY: `c` is NULL or a live instance, by this function's contract.
    unsafe { with_instance(c, call) }
}

macro_rules! set_export {
    ($(#[$doc:meta])* $name:ident, $c_ty:ty, $method:ident, $convert:expr) => {
        $(#[$doc])*
        ///
        /// # Safety
        /// `vr` and `value` must be NULL or hold `nvr` elements.
        #[no_mangle]
        pub unsafe extern "C" fn $name(c: Fmi2Component, vr: *const Fmi2ValueReference, nvr: size_t, value: *const $c_ty) -> Fmi2Status {
            let call = |i: &mut Instance| {
            // SAFETY: `vr` is NULL or holds `nvr` elements (this function's contract).
                let refs = unsafe { slice(vr, nvr) };
                // SAFETY: `value` is NULL or holds `nvr` elements (this function's contract).
                let values = unsafe { slice(value, nvr) };
                let (Some(refs), Some(values)) = (refs, values) else {
                return null_array(i, stringify!($name));
            };
            with_scratch(values.len(), |converted| {
                for (c, v) in converted.iter_mut().zip(values) {
                    *c = $convert(v);
                }
                i.$method(refs, converted)
            })
            };
            // SAFETY: `c` is NULL or a live instance, by this function's contract.
            unsafe { with_instance(c, call) }
        }
    };
}

set_export!(
    /// `fmi2SetReal`.
    fmi2SetReal, Fmi2Real, set_real, |v: &f64| *v
);
set_export!(
    /// `fmi2SetInteger`.
    fmi2SetInteger, Fmi2Integer, set_integer, |v: &i32| *v
);
set_export!(
    /// `fmi2SetBoolean`.
    fmi2SetBoolean, Fmi2Boolean, set_boolean, |v: &i32| *v != 0
);
set_export!(
    /// `fmi2SetString`.
    fmi2SetString, Fmi2String, set_string,
    // SAFETY: each string is NULL or NUL-terminated (this function's contract).
    |v: &Fmi2String| unsafe { text(*v) }.unwrap_or_default()
);

/// `fmi2GetFMUstate`: a copy of the whole state; an existing state of ours is overwritten.
///
/// # Safety
/// `state` must be NULL or point to NULL or to a state from this FMU.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetFMUstate(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    let call = |i: &mut Instance| {
        if let Err(s) = i.check_state("fmi2GetFMUstate", allowed::ANY_BUT_FATAL) {
            return s;
        }
        if state.is_null() {
            return i.fail(Status::Error, "fmi2GetFMUstate: the FMUstate pointer is NULL");
        }
        // SAFETY: `state` is non-NULL and points to NULL or a state (this function's contract).
        match unsafe { state_box(*state) } {
            Some(existing) => {
                i.snapshot_into(&mut existing.snapshot);
                existing.bytes = None;
            }
            None => {
                let fresh = Box::into_raw(Box::new(StateBox {
                    magic: STATE_MAGIC,
                    snapshot: i.snapshot(),
                    bytes: None,
                })) as Fmi2FmuState;
                // SAFETY: `state` is non-NULL and writable (this function's contract).
                unsafe { *state = fresh };
            }
        }
        Status::Ok
    };
    // SAFETY: `c` is NULL or a live instance, by this function's contract.
    unsafe { with_instance(c, call) }
}

/// The state box behind `state`, if it is one of ours.
///
/// # Safety
/// `state` must be NULL or a state from this FMU.
unsafe fn state_box<'a>(state: Fmi2FmuState) -> Option<&'a mut StateBox> {
    let b = state as *mut StateBox;
    // SAFETY: NULL is checked; otherwise a state from this FMU by the caller's contract.
    (!b.is_null() && unsafe { (*b).magic } == STATE_MAGIC).then(|| unsafe { &mut *b })
}

/// `fmi2SetFMUstate`.
///
/// # Safety
/// `state` must be NULL or a state from this FMU.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetFMUstate(c: Fmi2Component, state: Fmi2FmuState) -> Fmi2Status {
    let call = |i: &mut Instance| {
        if let Err(s) = i.check_state("fmi2SetFMUstate", allowed::ANY_BUT_FATAL) {
            return s;
        }
        // SAFETY: `state` is NULL or a state from this FMU (this function's contract).
        match unsafe { state_box(state) } {
            Some(b) => {
                i.restore(&b.snapshot);
                Status::Ok
            }
            None => i.fail(
                Status::Error,
                "fmi2SetFMUstate: the FMUstate is NULL or not a state of this FMU",
            ),
        }
    };
    // SAFETY: `c` is NULL or a live instance, by this function's contract.
    unsafe { with_instance(c, call) }
}

/// `fmi2FreeFMUstate`: frees the state and sets `*state` to NULL.
///
/// # Safety
/// `state` must be NULL or point to NULL or to a state from this FMU.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    let call = |i: &mut Instance| {
        if state.is_null() {
            return Status::Ok;
        }
        // SAFETY: `state` is non-NULL and points to NULL or a state (this function's contract).
        let target = unsafe { *state };
        if target.is_null() {
            return Status::Ok;
        }
        // SAFETY: `target` is a state from this FMU, or not ours (then `None`).
        match unsafe { state_box(target) } {
            Some(b) => {
                b.magic = 0;
                // SAFETY: `b` came from `Box::into_raw` in fmi2GetFMUstate or
                // fmi2DeSerializeFMUstate, and its tag was live until the line above.
                drop(unsafe { Box::from_raw(b as *mut StateBox) });
                // SAFETY: `state` is non-NULL and writable (this function's contract).
                unsafe { *state = std::ptr::null_mut() };
                Status::Ok
            }
            None => i.fail(
                Status::Error,
                "fmi2FreeFMUstate: the FMUstate is not a state of this FMU",
            ),
        }
    };
    // SAFETY: `c` is NULL or a live instance, by this function's contract.
    unsafe { with_instance(c, call) }
}

/// `fmi2SerializedFMUstateSize`.
///
/// # Safety
/// `state` must be a state from this FMU; `size` NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: Fmi2Component,
    state: Fmi2FmuState,
    size: *mut size_t,
) -> Fmi2Status {
    let call = |i: &mut Instance| {
        // SAFETY: `state` is NULL or a state from this FMU (this function's contract).
        let Some(b) = (unsafe { state_box(state) }) else {
            return i.fail(
                Status::Error,
                "fmi2SerializedFMUstateSize: the FMUstate is NULL or not a state of this FMU",
            );
        };
        if size.is_null() {
            return i.fail(Status::Error, "fmi2SerializedFMUstateSize: the size pointer is NULL");
        }
        let bytes = b.bytes.get_or_insert_with(|| b.snapshot.to_bytes());
        // SAFETY: `size` is non-NULL and writable (this function's contract).
        unsafe { *size = bytes.len() };
        Status::Ok
    };
    // SAFETY: `c` is NULL or a live instance, by this function's contract.
    unsafe { with_instance(c, call) }
}

/// `fmi2SerializeFMUstate`: `size` must be at least `fmi2SerializedFMUstateSize` (whose bytes
/// the state keeps until they are copied out here).
///
/// # Safety
/// `state` must be a state from this FMU; `out` NULL or `size` writable bytes.
#[no_mangle]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: Fmi2Component,
    state: Fmi2FmuState,
    out: *mut Fmi2Byte,
    size: size_t,
) -> Fmi2Status {
    let call = |i: &mut Instance| {
        // SAFETY: `state` is NULL or a state from this FMU (this function's contract).
        let Some(b) = (unsafe { state_box(state) }) else {
            return i.fail(
                Status::Error,
                "fmi2SerializeFMUstate: the FMUstate is NULL or not a state of this FMU",
            );
        };
        let bytes = b.bytes.get_or_insert_with(|| b.snapshot.to_bytes());
        if size < bytes.len() {
            let text = format!(
                "fmi2SerializeFMUstate: the buffer holds {size} bytes, the state needs {}",
                bytes.len()
            );
            return i.fail(Status::Error, &text);
        }
        // SAFETY: `out` is NULL or holds `size` >= `bytes.len()` writable bytes (contract).
        let Some(dest) = (unsafe { slice_mut(out as *mut u8, bytes.len()) }) else {
            return i.fail(Status::Error, "fmi2SerializeFMUstate: the buffer is NULL");
        };
        dest.copy_from_slice(bytes);
        // The host holds them now: a state kept after it was saved holds no second copy
        // (6.2 MB at rho = 360); a second `fmi2SerializeFMUstate` serializes it again.
        b.bytes = None;
        Status::Ok
    };
    // SAFETY: `c` is NULL or a live instance, by this function's contract.
    unsafe { with_instance(c, call) }
}

/// `fmi2DeSerializeFMUstate`: a state from bytes; an existing state of ours is overwritten.
///
/// # Safety
/// `data` must be NULL or hold `size` bytes; `state` NULL or point to NULL or our state.
#[no_mangle]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: Fmi2Component,
    data: *const Fmi2Byte,
    size: size_t,
    state: *mut Fmi2FmuState,
) -> Fmi2Status {
    let call = |i: &mut Instance| {
        if let Err(s) = i.check_state("fmi2DeSerializeFMUstate", allowed::ANY_BUT_FATAL) {
            return s;
        }
        // SAFETY: `data` is NULL or holds `size` bytes (this function's contract).
        let data = unsafe { slice(data as *const u8, size) };
        let (Some(bytes), false) = (data, state.is_null()) else {
            return i.fail(
                Status::Error,
                "fmi2DeSerializeFMUstate: the data or the FMUstate pointer is NULL",
            );
        };
        let snapshot = match Snapshot::from_bytes(bytes) {
            Ok(s) => s,
            Err(e) => return i.fail(Status::Error, &format!("fmi2DeSerializeFMUstate: {e}")),
        };
        // SAFETY: `state` is non-NULL and points to NULL or a state (this function's contract).
        match unsafe { state_box(*state) } {
            Some(b) => {
                b.snapshot = snapshot;
                b.bytes = None;
            }
            None => {
                let fresh = Box::into_raw(Box::new(StateBox {
                    magic: STATE_MAGIC,
                    snapshot,
                    bytes: None,
                })) as Fmi2FmuState;
                // SAFETY: `state` is non-NULL and writable (this function's contract).
                unsafe { *state = fresh };
            }
        }
        Status::Ok
    };
    // SAFETY: `c` is NULL or a live instance, by this function's contract.
    unsafe { with_instance(c, call) }
}

/// `fmi2GetDirectionalDerivative`: not provided (`providesDirectionalDerivative="false"`).
///
/// # Safety
/// `c` must be NULL or a live instance; the arrays are not read.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: Fmi2Component,
    _unknown: *const Fmi2ValueReference,
    _n_unknown: size_t,
    _known: *const Fmi2ValueReference,
    _n_known: size_t,
    _dv_known: *const Fmi2Real,
    _dv_unknown: *mut Fmi2Real,
) -> Fmi2Status {
    let call = |i: &mut Instance| {
        i.refuse("fmi2GetDirectionalDerivative: not provided by this FMU (providesDirectionalDerivative=false)")
    };
    // SAFETY: `c` is NULL or a live instance, by this function's contract.
    unsafe { with_instance(c, call) }
}

/// `fmi2SetRealInputDerivatives`: first derivatives (order 1) of inputs for the next step.
///
/// # Safety
/// `vr`, `order` and `value` must be NULL or hold `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: size_t,
    order: *const Fmi2Integer,
    value: *const Fmi2Real,
) -> Fmi2Status {
    let call = |i: &mut Instance| {
        // SAFETY: `vr`, `order` and `value` are NULL or hold `nvr` elements (contract).
        let arrays = unsafe { (slice(vr, nvr), slice(order, nvr), slice(value, nvr)) };
        let (Some(refs), Some(orders), Some(values)) = arrays else {
            return null_array(i, "fmi2SetRealInputDerivatives");
        };
        i.set_real_input_derivatives(refs, orders, values)
    };
    // SAFETY: `c` is NULL or a live instance, by this function's contract.
    unsafe { with_instance(c, call) }
}

/// `fmi2GetRealOutputDerivatives`: not provided (`maxOutputDerivativeOrder="0"`).
///
/// # Safety
/// `c` must be NULL or a live instance; the arrays are not read.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: Fmi2Component,
    _vr: *const Fmi2ValueReference,
    _nvr: size_t,
    _order: *const Fmi2Integer,
    _value: *mut Fmi2Real,
) -> Fmi2Status {
    let call = |i: &mut Instance| {
        i.refuse("fmi2GetRealOutputDerivatives: not provided by this FMU (maxOutputDerivativeOrder=0)")
    };
    // SAFETY: `c` is NULL or a live instance, by this function's contract.
    unsafe { with_instance(c, call) }
}

/// `fmi2DoStep`.
///
/// # Safety
/// `c` must be NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2DoStep(
    c: Fmi2Component,
    t: Fmi2Real,
    h: Fmi2Real,
    _no_set_prior: Fmi2Boolean,
) -> Fmi2Status {
    let call = |i: &mut Instance| {
        #[cfg(feature = "test-hooks")]
        i.maybe_panic();
        i.do_step(t, h)
    };
    // SAFETY: `c` is NULL or a live instance, by this function's contract.
    unsafe { with_instance(c, call) }
}

/// Writes a status query's answer through the host's pointer, or reports why not.
///
/// # Safety
/// `value` must be NULL or writable.
unsafe fn answer<T>(i: &mut Instance, function: &str, result: Result<T, Status>, value: *mut T) -> Status {
    match result {
        Ok(v) if !value.is_null() => {
            // SAFETY: non-NULL and writable by the caller's contract.
            unsafe { *value = v };
            Status::Ok
        }
        Ok(_) => i.fail(Status::Error, &format!("{function}: the value pointer is NULL")),
        Err(s) => s,
    }
}

/// `fmi2GetStatus`.
///
/// # Safety
/// `value` must be NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetStatus(c: Fmi2Component, kind: Fmi2StatusKind, value: *mut Fmi2Status) -> Fmi2Status {
    let call = |i: &mut Instance| {
        let result = i.get_status(StatusKind::from_raw(kind)).map(|s| s as Fmi2Status);
        // SAFETY: `value` is NULL or writable (this function's contract).
        unsafe { answer(i, "fmi2GetStatus", result, value) }
    };
    // SAFETY: `c` is NULL or a live instance, by this function's contract.
    unsafe { with_instance(c, call) }
}

/// `fmi2GetRealStatus`: `fmi2LastSuccessfulTime`.
///
/// # Safety
/// `value` must be NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealStatus(c: Fmi2Component, kind: Fmi2StatusKind, value: *mut Fmi2Real) -> Fmi2Status {
    let call = |i: &mut Instance| {
        let result = i.get_real_status(StatusKind::from_raw(kind));
        // SAFETY: `value` is NULL or writable (this function's contract).
        unsafe { answer(i, "fmi2GetRealStatus", result, value) }
    };
    // SAFETY: `c` is NULL or a live instance, by this function's contract.
    unsafe { with_instance(c, call) }
}

/// `fmi2GetIntegerStatus`: there is no Integer status.
///
/// # Safety
/// `c` must be NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: Fmi2Component,
    kind: Fmi2StatusKind,
    _value: *mut Fmi2Integer,
) -> Fmi2Status {
    let call = |i: &mut Instance| {
        i.get_integer_status(StatusKind::from_raw(kind))
            .err()
            .unwrap_or(Status::Discard)
    };
    // SAFETY: `c` is NULL or a live instance, by this function's contract.
    unsafe { with_instance(c, call) }
}

/// `fmi2GetBooleanStatus`: `fmi2Terminated`.
///
/// # Safety
/// `value` must be NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: Fmi2Component,
    kind: Fmi2StatusKind,
    value: *mut Fmi2Boolean,
) -> Fmi2Status {
    let call = |i: &mut Instance| {
        let result = i.get_boolean_status(StatusKind::from_raw(kind)).map(Fmi2Boolean::from);
        // SAFETY: `value` is NULL or writable (this function's contract).
        unsafe { answer(i, "fmi2GetBooleanStatus", result, value) }
    };
    // SAFETY: `c` is NULL or a live instance, by this function's contract.
    unsafe { with_instance(c, call) }
}

/// `fmi2GetStringStatus`: no step is ever pending.
///
/// # Safety
/// `c` must be NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: Fmi2Component,
    kind: Fmi2StatusKind,
    _value: *mut Fmi2String,
) -> Fmi2Status {
    let call = |i: &mut Instance| {
        i.get_string_status(StatusKind::from_raw(kind))
            .err()
            .unwrap_or(Status::Discard)
    };
    // SAFETY: `c` is NULL or a live instance, by this function's contract.
    unsafe { with_instance(c, call) }
}

/// Arms a forced panic in the instance's next call (tests of the panic guard; Rust only, and
/// only in a build with the cargo feature `test-hooks`: the shipped library has no hook).
///
/// # Safety
/// `c` must be a live instance.
#[cfg(feature = "test-hooks")]
pub unsafe fn arm_panic_for_test(c: Fmi2Component) {
    // SAFETY: a live instance by the caller's contract.
    unsafe { (*(c as *mut Component)).instance.arm_panic_for_test() }
}
