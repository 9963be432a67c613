//! The FMU state (get, set, free; not serialized), the functions this FMU does not support, the
//! step and the status queries.

use std::ffi::{c_char, c_int, c_uint, c_void};

use super::{Component, STATUS_DISCARD, STATUS_OK, Status, guard, phase_error};
use crate::instance::{Phase, Saved};
use crate::{ModelError, StepDone};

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
                crate::instance::Model::Vehicle(m) => m.get_boolean(0),
                crate::instance::Model::Driveline(_) => false,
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
