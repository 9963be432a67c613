//! The FMI 2.0 C interface, by hand: the types of `fmi2TypesPlatform.h` and
//! `fmi2FunctionTypes.h` as `#[repr(C)]` Rust, and every function a Co-Simulation FMU exports
//! as `#[unsafe(no_mangle)] extern "C"`. Each function checks its pointers, catches any panic
//! (`guard`), and turns the instance's errors into a status and a logged message.
//!
//! Model Exchange is not offered; its functions are not exported (FMPy and other importers look
//! them up only for an FMU that declares `<ModelExchange>`).

#![allow(clippy::missing_safety_doc)]

use std::ffi::{CStr, CString, c_char, c_int, c_uint, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};

use super::instance::{Instance, Phase, Saved, load_model, log_to, resource_dir};
use super::{ModelError, StepDone};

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

/// `fmi2Component`: a boxed [`Instance`].
pub type Component = *mut c_void;

const STATUS_DISCARD: c_int = Status::Discard as c_int;
const STATUS_ERROR: c_int = Status::Error as c_int;
const STATUS_OK: c_int = Status::Ok as c_int;

/// The instance behind `c`, if any.
unsafe fn instance<'a>(c: Component) -> Option<&'a mut Instance> {
    // SAFETY: a non-null component is one fmi2Instantiate made and fmi2FreeInstance has not
    // freed (the importer's side of the contract).
    unsafe { (c as *mut Instance).as_mut() }
}

/// Runs `f` on the instance, a panic or an error becoming `fmi2Error` (or `fmi2Discard`) with
/// the message logged; `what` names the call for the log.
unsafe fn guard(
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

fn phase_error(what: &str, phase: Phase) -> ModelError {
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

unsafe fn slice<'a, T>(p: *const T, n: usize) -> Result<&'a [T], ModelError> {
    if n == 0 {
        return Ok(&[]);
    }
    if p.is_null() {
        return Err(ModelError::error("null array pointer".into()));
    }
    // SAFETY: the importer passes arrays of n elements.
    Ok(unsafe { std::slice::from_raw_parts(p, n) })
}

unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> Result<&'a mut [T], ModelError> {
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

/// Gets `n` values through `get`.
unsafe fn get_values<T: Copy>(
    c: Component,
    what: &str,
    vr: *const c_uint,
    n: usize,
    value: *mut T,
    get: impl Fn(&Instance, u32) -> Result<T, ModelError>,
) -> c_int {
    // SAFETY: see `guard`; the arrays are the importer's, of n elements.
    unsafe {
        guard(c, what, |i| {
            let vrs = slice(vr, n)?;
            let out = slice_mut(value, n)?;
            for (o, &r) in out.iter_mut().zip(vrs) {
                *o = get(i, r)?;
            }
            Ok(STATUS_OK)
        })
    }
}

/// Sets `n` values through `set`.
unsafe fn set_values<T: Copy>(
    c: Component,
    what: &str,
    vr: *const c_uint,
    n: usize,
    value: *const T,
    set: impl Fn(&mut Instance, u32, T) -> Result<(), ModelError>,
) -> c_int {
    // SAFETY: see `guard`; the arrays are the importer's, of n elements.
    unsafe {
        guard(c, what, |i| {
            if i.phase == Phase::Failed {
                return Err(phase_error(what, i.phase));
            }
            let vrs = slice(vr, n)?;
            let vals = slice(value, n)?;
            for (&r, &v) in vrs.iter().zip(vals) {
                set(i, r, v)?;
            }
            Ok(STATUS_OK)
        })
    }
}

/// fmi2GetReal
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetReal(
    c: Component,
    vr: *const c_uint,
    n: usize,
    value: *mut f64,
) -> c_int {
    // SAFETY: see `get_values`.
    unsafe { get_values(c, "fmi2GetReal", vr, n, value, |i, r| i.get_real(r)) }
}

/// fmi2GetInteger
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetInteger(
    c: Component,
    vr: *const c_uint,
    n: usize,
    value: *mut c_int,
) -> c_int {
    // SAFETY: see `get_values`.
    unsafe { get_values(c, "fmi2GetInteger", vr, n, value, |i, r| i.get_integer(r)) }
}

/// fmi2GetBoolean
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: Component,
    vr: *const c_uint,
    n: usize,
    value: *mut c_int,
) -> c_int {
    // SAFETY: see `get_values`.
    unsafe {
        get_values(c, "fmi2GetBoolean", vr, n, value, |i, r| {
            i.get_boolean(r).map(c_int::from)
        })
    }
}

/// fmi2GetString: this FMU has no string variables.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetString(
    c: Component,
    vr: *const c_uint,
    n: usize,
    _value: *mut *const c_char,
) -> c_int {
    // SAFETY: see `guard`.
    unsafe { no_strings(c, "fmi2GetString", vr, n) }
}

/// fmi2SetReal
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetReal(
    c: Component,
    vr: *const c_uint,
    n: usize,
    value: *const f64,
) -> c_int {
    // SAFETY: see `set_values`.
    unsafe { set_values(c, "fmi2SetReal", vr, n, value, |i, r, v| i.set_real(r, v)) }
}

/// fmi2SetInteger
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetInteger(
    c: Component,
    vr: *const c_uint,
    n: usize,
    value: *const c_int,
) -> c_int {
    // SAFETY: see `set_values`.
    unsafe {
        set_values(c, "fmi2SetInteger", vr, n, value, |i, r, v| {
            i.set_integer(r, v)
        })
    }
}

/// fmi2SetBoolean: this FMU's only Boolean is an output.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: Component,
    vr: *const c_uint,
    n: usize,
    value: *const c_int,
) -> c_int {
    // SAFETY: see `set_values`.
    unsafe {
        set_values(c, "fmi2SetBoolean", vr, n, value, |i, r, _| {
            let v = i.variable(r, super::Kind::Boolean)?;
            Err(ModelError::error(format!(
                "{} is an output: it cannot be set",
                v.name
            )))
        })
    }
}

/// fmi2SetString: this FMU has no string variables.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetString(
    c: Component,
    vr: *const c_uint,
    n: usize,
    _value: *const *const c_char,
) -> c_int {
    // SAFETY: see `guard`.
    unsafe { no_strings(c, "fmi2SetString", vr, n) }
}

unsafe fn no_strings(c: Component, what: &str, vr: *const c_uint, n: usize) -> c_int {
    // SAFETY: see `guard`.
    unsafe {
        guard(c, what, |_| {
            let vrs = slice(vr, n)?;
            match vrs.first() {
                None => Ok(STATUS_OK),
                Some(r) => Err(ModelError::error(format!(
                    "value reference {r}: this FMU has no String variables"
                ))),
            }
        })
    }
}

/// fmi2GetFMUstate: a copy of the instance's state (a vehicle's `CarSnapshot`).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetFMUstate(c: Component, state: *mut *mut c_void) -> c_int {
    // SAFETY: see `guard`.
    unsafe {
        guard(c, "fmi2GetFMUstate", |i| {
            if state.is_null() {
                return Err(ModelError::error("null FMUstate pointer".into()));
            }
            let saved = Box::new(i.save()?);
            // SAFETY: checked for null. A state given back (non-null) is replaced: FMI lets
            // the FMU reuse it, and it was made here.
            let old = *state;
            if !old.is_null() {
                drop(Box::from_raw(old as *mut Saved));
            }
            *state = Box::into_raw(saved) as *mut c_void;
            Ok(STATUS_OK)
        })
    }
}

/// fmi2SetFMUstate
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetFMUstate(c: Component, state: *mut c_void) -> c_int {
    // SAFETY: see `guard`.
    unsafe {
        guard(c, "fmi2SetFMUstate", |i| {
            // SAFETY: a state fmi2GetFMUstate made and fmi2FreeFMUstate has not freed.
            let saved = (state as *const Saved)
                .as_ref()
                .ok_or_else(|| ModelError::error("null FMUstate".into()))?;
            i.restore(saved)?;
            if i.phase == Phase::Failed {
                i.phase = Phase::Stepping;
            }
            Ok(STATUS_OK)
        })
    }
}

/// fmi2FreeFMUstate
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeFMUstate(c: Component, state: *mut *mut c_void) -> c_int {
    // SAFETY: see `guard`.
    unsafe {
        guard(c, "fmi2FreeFMUstate", |_| {
            if !state.is_null() && !(*state).is_null() {
                // SAFETY: made by fmi2GetFMUstate, freed once.
                drop(Box::from_raw(*state as *mut Saved));
                *state = std::ptr::null_mut();
            }
            Ok(STATUS_OK)
        })
    }
}

fn not_supported(what: &str) -> ModelError {
    ModelError::error(format!(
        "{what} is not supported (see the capability flags in modelDescription.xml)"
    ))
}

/// fmi2SerializedFMUstateSize: not supported (`canSerializeFMUstate="false"`).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: Component,
    _state: *mut c_void,
    _size: *mut usize,
) -> c_int {
    // SAFETY: see `guard`.
    unsafe {
        guard(c, "fmi2SerializedFMUstateSize", |_| {
            Err(not_supported("serializing the FMU state"))
        })
    }
}

/// fmi2SerializeFMUstate: not supported.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: Component,
    _state: *mut c_void,
    _bytes: *mut c_char,
    _size: usize,
) -> c_int {
    // SAFETY: see `guard`.
    unsafe {
        guard(c, "fmi2SerializeFMUstate", |_| {
            Err(not_supported("serializing the FMU state"))
        })
    }
}

/// fmi2DeSerializeFMUstate: not supported.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: Component,
    _bytes: *const c_char,
    _size: usize,
    _state: *mut *mut c_void,
) -> c_int {
    // SAFETY: see `guard`.
    unsafe {
        guard(c, "fmi2DeSerializeFMUstate", |_| {
            Err(not_supported("serializing the FMU state"))
        })
    }
}

/// fmi2GetDirectionalDerivative: not supported (`providesDirectionalDerivative="false"`).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: Component,
    _unknown: *const c_uint,
    _n_unknown: usize,
    _known: *const c_uint,
    _n_known: usize,
    _dv_known: *const f64,
    _dv_unknown: *mut f64,
) -> c_int {
    // SAFETY: see `guard`.
    unsafe {
        guard(c, "fmi2GetDirectionalDerivative", |_| {
            Err(not_supported("directional derivatives"))
        })
    }
}

/// fmi2SetRealInputDerivatives: not supported (`canInterpolateInputs="false"`).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: Component,
    _vr: *const c_uint,
    _n: usize,
    _order: *const c_int,
    _value: *const f64,
) -> c_int {
    // SAFETY: see `guard`.
    unsafe {
        guard(c, "fmi2SetRealInputDerivatives", |_| {
            Err(not_supported("input derivatives"))
        })
    }
}

/// fmi2GetRealOutputDerivatives: not supported (`MaxOutputDerivativeOrder` is 0).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: Component,
    _vr: *const c_uint,
    _n: usize,
    _order: *const c_int,
    _value: *mut f64,
) -> c_int {
    // SAFETY: see `guard`.
    unsafe {
        guard(c, "fmi2GetRealOutputDerivatives", |_| {
            Err(not_supported("output derivatives"))
        })
    }
}

/// fmi2DoStep: a whole number of physics ticks holding the inputs; `fmi2Discard` when the run
/// ends before the step's end (then `fmi2GetRealStatus(fmi2LastSuccessfulTime)` says where).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2DoStep(
    c: Component,
    current: f64,
    step: f64,
    _no_set_state_prior: c_int,
) -> c_int {
    // SAFETY: see `guard`.
    unsafe {
        guard(c, "fmi2DoStep", |i| {
            if i.phase != Phase::Stepping {
                return Err(phase_error("fmi2DoStep", i.phase));
            }
            let StepDone { complete, reason } = i.do_step(current, step)?;
            if complete {
                return Ok(STATUS_OK);
            }
            i.log(
                Status::Discard,
                &format!(
                    "fmi2DoStep: the run ended at t = {} s ({reason}), before the step's end",
                    i.last_time_s
                ),
            );
            Ok(STATUS_DISCARD)
        })
    }
}

/// fmi2CancelStep: steps are synchronous, so there is never one to cancel.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2CancelStep(c: Component) -> c_int {
    // SAFETY: see `guard`.
    unsafe {
        guard(c, "fmi2CancelStep", |_| {
            Err(not_supported("fmi2CancelStep (steps are synchronous)"))
        })
    }
}

/// fmi2GetStatus: no asynchronous step, so no pending status.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetStatus(c: Component, _kind: c_int, value: *mut c_int) -> c_int {
    // SAFETY: see `guard`.
    unsafe {
        guard(c, "fmi2GetStatus", |_| {
            if !value.is_null() {
                *value = STATUS_OK;
            }
            Ok(STATUS_OK)
        })
    }
}

/// fmi2GetRealStatus: `fmi2LastSuccessfulTime` (kind 2) is the time the last step reached.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetRealStatus(c: Component, kind: c_int, value: *mut f64) -> c_int {
    // SAFETY: see `guard`.
    unsafe {
        guard(c, "fmi2GetRealStatus", |i| {
            if kind != 2 || value.is_null() {
                return Err(ModelError::discard(format!(
                    "status kind {kind} (allowed: 2, fmi2LastSuccessfulTime)"
                )));
            }
            *value = i.last_time_s;
            Ok(STATUS_OK)
        })
    }
}

/// fmi2GetIntegerStatus: none.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: Component,
    kind: c_int,
    _value: *mut c_int,
) -> c_int {
    // SAFETY: see `guard`.
    unsafe {
        guard(c, "fmi2GetIntegerStatus", |_| {
            Err(ModelError::discard(format!(
                "status kind {kind}: none is an integer"
            )))
        })
    }
}

/// fmi2GetBooleanStatus: `fmi2Terminated` (kind 3) is whether the run has ended.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: Component,
    kind: c_int,
    value: *mut c_int,
) -> c_int {
    // SAFETY: see `guard`.
    unsafe {
        guard(c, "fmi2GetBooleanStatus", |i| {
            if kind != 3 || value.is_null() {
                return Err(ModelError::discard(format!(
                    "status kind {kind} (allowed: 3, fmi2Terminated)"
                )));
            }
            let finished = match &i.model {
                super::instance::Model::Vehicle(m) => m.get_boolean(0),
                super::instance::Model::Driveline(_) => false,
            };
            *value = c_int::from(finished);
            Ok(STATUS_OK)
        })
    }
}

/// fmi2GetStringStatus: none.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: Component,
    kind: c_int,
    _value: *mut *const c_char,
) -> c_int {
    // SAFETY: see `guard`.
    unsafe {
        guard(c, "fmi2GetStringStatus", |_| {
            Err(ModelError::discard(format!(
                "status kind {kind}: none is a string"
            )))
        })
    }
}
