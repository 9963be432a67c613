//! fmi2Get*/fmi2Set*: values by value reference, checked against the variable table.

use std::ffi::{c_char, c_int, c_uint};

use super::{Component, STATUS_OK, guard, phase_error, slice, slice_mut};
use crate::ModelError;
use crate::instance::{Instance, Phase};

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
            let v = i.variable(r, crate::Kind::Boolean)?;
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
