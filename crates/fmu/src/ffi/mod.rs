//! The FMI 2.0 C interface, by hand: the types of `fmi2TypesPlatform.h` and
//! `fmi2FunctionTypes.h` as `#[repr(C)]` Rust, and every function a Co-Simulation FMU exports
//! as `#[unsafe(no_mangle)] extern "C"`. Each function checks its pointers, catches any panic
//! (`guard`), and turns the instance's errors into a status and a logged message.
//!
//! Here: the types, the guard and the life cycle (instantiate to reset); in `values` the getters
//! and setters; in `state` the FMU state, the step and the status queries. Model Exchange is not
//! offered; its functions are not exported (FMPy and other importers look them up only for an FMU
//! that declares `<ModelExchange>`).

#![allow(clippy::missing_safety_doc)]

use std::ffi::{CStr, CString, c_char, c_int, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};

use super::ModelError;
use super::instance::{Instance, Phase, load_model, log_to, resource_dir};

mod state;
mod values;

pub use state::*;
pub use values::*;

/// `fmi2Status`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(C)]
pub enum Status {
    /// fmi2OK
    Ok = 0,
    /// fmi2Warning
    Warning = 1,
    /// fmi2Discard
    Discard = 2,
    /// fmi2Error
    Error = 3,
    /// fmi2Fatal
    Fatal = 4,
}

/// `fmi2CallbackLogger`: `(env, instanceName, status, category, message, ...)`, printf-style.
pub type Logger =
    unsafe extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char, ...);

/// `fmi2CallbackFunctions`.
#[derive(Clone, Copy)]
#[repr(C)]
pub struct CallbackFunctions {
    /// The logger (may be null).
    pub logger: Option<Logger>,
    /// fmi2CallbackAllocateMemory (unused: `canNotUseMemoryManagementFunctions`).
    pub allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    /// fmi2CallbackFreeMemory (unused).
    pub free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    /// fmi2StepFinished (unused: steps are synchronous).
    pub step_finished: Option<unsafe extern "C" fn(*mut c_void, c_int)>,
    /// The importer's environment pointer, passed back to the logger.
    pub component_environment: *mut c_void,
}

/// `fmi2Component`: a boxed instance (its model, phase and logger).
pub type Component = *mut c_void;

pub(crate) const STATUS_DISCARD: c_int = Status::Discard as c_int;
const STATUS_ERROR: c_int = Status::Error as c_int;
pub(crate) const STATUS_OK: c_int = Status::Ok as c_int;

/// The instance behind `c`, if any.
unsafe fn instance<'a>(c: Component) -> Option<&'a mut Instance> {
    // SAFETY: a non-null component is one fmi2Instantiate made and fmi2FreeInstance has not
    // freed (the importer's side of the contract).
    unsafe { (c as *mut Instance).as_mut() }
}

/// Runs `f` on the instance, a panic or an error becoming `fmi2Error` (or `fmi2Discard`) with
/// the message logged; `what` names the call for the log.
pub(crate) unsafe fn guard(
    c: Component,
    what: &str,
    f: impl FnOnce(&mut Instance) -> Result<c_int, ModelError>,
) -> c_int {
    // SAFETY: see `instance`.
    let Some(inst) = (unsafe { instance(c) }) else {
        return STATUS_ERROR;
    };
    let result = catch_unwind(AssertUnwindSafe(|| f(inst)));
    match result {
        Ok(Ok(status)) => status,
        Ok(Err(e)) => {
            let status = if e.discard {
                Status::Discard
            } else {
                Status::Error
            };
            inst.log(status, &format!("{what}: {}", e.message));
            if status == Status::Error {
                inst.phase = Phase::Failed;
            }
            status as c_int
        }
        Err(panic) => {
            let m = panic
                .downcast_ref::<String>()
                .map(String::as_str)
                .or_else(|| panic.downcast_ref::<&str>().copied())
                .unwrap_or("(no message)");
            inst.log(
                Status::Error,
                &format!("{what}: internal error (a bug in tvdsim, please report it): {m}"),
            );
            inst.phase = Phase::Failed;
            STATUS_ERROR
        }
    }
}

pub(crate) fn phase_error(what: &str, phase: Phase) -> ModelError {
    ModelError::error(format!("{what} is not allowed in phase {phase:?}"))
}

unsafe fn c_str<'a>(p: *const c_char) -> &'a str {
    if p.is_null() {
        ""
    } else {
        // SAFETY: a non-null fmi2String is a NUL-terminated string.
        unsafe { CStr::from_ptr(p) }.to_str().unwrap_or("")
    }
}

pub(crate) unsafe fn slice<'a, T>(p: *const T, n: usize) -> Result<&'a [T], ModelError> {
    if n == 0 {
        return Ok(&[]);
    }
    if p.is_null() {
        return Err(ModelError::error("null array pointer".into()));
    }
    // SAFETY: the importer passes arrays of n elements.
    Ok(unsafe { std::slice::from_raw_parts(p, n) })
}

pub(crate) unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> Result<&'a mut [T], ModelError> {
    if n == 0 {
        return Ok(&mut []);
    }
    if p.is_null() {
        return Err(ModelError::error("null array pointer".into()));
    }
    // SAFETY: the importer passes arrays of n elements.
    Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
}

/// fmi2GetTypesPlatform
#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

/// fmi2GetVersion
#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

/// fmi2Instantiate: reads the resources; null (with the reason logged) when they do not load.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Instantiate(
    instance_name: *const c_char,
    fmu_type: c_int,
    guid: *const c_char,
    resource_location: *const c_char,
    functions: *const CallbackFunctions,
    _visible: c_int,
    logging_on: c_int,
) -> Component {
    if functions.is_null() {
        return std::ptr::null_mut();
    }
    // SAFETY: checked for null; the struct is copied, the importer's may go.
    let callbacks = unsafe { *functions };
    // SAFETY: fmi2Strings from the importer.
    let (name, guid, location) =
        unsafe { (c_str(instance_name), c_str(guid), c_str(resource_location)) };
    let name = CString::new(name).unwrap_or_default();
    let made = catch_unwind(AssertUnwindSafe(|| -> Result<Instance, String> {
        if fmu_type != 1 {
            return Err(format!(
                "fmuType = {fmu_type} (allowed: 1, fmi2CoSimulation: this FMU has no Model \
                 Exchange)"
            ));
        }
        let dir = resource_dir(location)?;
        let model = load_model(&dir, guid)?;
        Ok(Instance::new(
            name.clone(),
            callbacks,
            logging_on != 0,
            model,
        ))
    }));
    let message = match made {
        Ok(Ok(inst)) => return Box::into_raw(Box::new(inst)) as Component,
        Ok(Err(m)) => m,
        Err(_) => "internal error while instantiating (a bug in tvdsim, please report it)".into(),
    };
    log_to(
        &callbacks,
        &name,
        Status::Error,
        "logStatusError",
        &format!("fmi2Instantiate: {message}"),
    );
    std::ptr::null_mut()
}

/// fmi2FreeInstance
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeInstance(c: Component) {
    if c.is_null() {
        return;
    }
    // SAFETY: made by Box::into_raw in fmi2Instantiate; freed once.
    let inst = unsafe { Box::from_raw(c as *mut Instance) };
    let _ = catch_unwind(AssertUnwindSafe(move || drop(inst)));
}

/// fmi2SetDebugLogging: turns the OK-level messages on or off (errors are always logged).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: Component,
    logging_on: c_int,
    _n: usize,
    _categories: *const *const c_char,
) -> c_int {
    // SAFETY: see `guard`.
    unsafe {
        guard(c, "fmi2SetDebugLogging", |i| {
            i.logging_on = logging_on != 0;
            Ok(STATUS_OK)
        })
    }
}

/// fmi2SetupExperiment
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: Component,
    _tolerance_defined: c_int,
    _tolerance: f64,
    start_time: f64,
    _stop_time_defined: c_int,
    _stop_time: f64,
) -> c_int {
    // SAFETY: see `guard`.
    unsafe {
        guard(c, "fmi2SetupExperiment", |i| {
            if i.phase != Phase::Instantiated {
                return Err(phase_error("fmi2SetupExperiment", i.phase));
            }
            i.setup(start_time)?;
            Ok(STATUS_OK)
        })
    }
}

/// fmi2EnterInitializationMode
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: Component) -> c_int {
    // SAFETY: see `guard`.
    unsafe {
        guard(c, "fmi2EnterInitializationMode", |i| {
            if i.phase != Phase::Instantiated {
                return Err(phase_error("fmi2EnterInitializationMode", i.phase));
            }
            i.phase = Phase::Initialization;
            Ok(STATUS_OK)
        })
    }
}

/// fmi2ExitInitializationMode: the model is built with the parameters set.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: Component) -> c_int {
    // SAFETY: see `guard`.
    unsafe {
        guard(c, "fmi2ExitInitializationMode", |i| {
            if i.phase != Phase::Initialization {
                return Err(phase_error("fmi2ExitInitializationMode", i.phase));
            }
            i.initialize()?;
            i.phase = Phase::Stepping;
            Ok(STATUS_OK)
        })
    }
}

/// fmi2Terminate
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Terminate(c: Component) -> c_int {
    // SAFETY: see `guard`.
    unsafe {
        guard(c, "fmi2Terminate", |i| {
            i.phase = Phase::Terminated;
            Ok(STATUS_OK)
        })
    }
}

/// fmi2Reset: back to the state after fmi2Instantiate (every variable at its start value).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Reset(c: Component) -> c_int {
    // SAFETY: see `guard`.
    unsafe {
        guard(c, "fmi2Reset", |i| {
            i.reset();
            Ok(STATUS_OK)
        })
    }
}
