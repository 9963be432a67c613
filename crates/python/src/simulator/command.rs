//! A Python command (a dict) onto the engine's [`StepCommand`]: the keys it gives replace those
//! of the command in force, the others hold.

use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict};
use tvdsim_engine::sim::{Actuators, Drive, StepCommand};

/// The keys a command may have, for the messages.
pub const KEYS: &str = "steer_deg; one of target_speed_kmh, throttle, drive_torque_nm; one of \
                        actuator_n (two forces), yaw_moment_nm, yaw_control (True)";

/// `held` with the keys of `command` set; a key it does not know, two keys of one group, a value
/// of the wrong type, a NaN or an out-of-range value is a `ValueError` (`TypeError` for a type)
/// naming the key and what it allows. The ranges are the engine's ([`StepCommand`]'s checks).
pub fn update(
    held: &StepCommand,
    command: &Bound<'_, PyDict>,
    max_drive_torque_nm: f64,
) -> PyResult<StepCommand> {
    let mut c = *held;
    let mut drive: Option<&'static str> = None;
    let mut actuators: Option<&'static str> = None;
    for (k, v) in command.iter() {
        let key: String = k
            .extract()
            .map_err(|_| PyTypeError::new_err(format!("command keys are str ({KEYS})")))?;
        let once = |group: &mut Option<&'static str>, name: &'static str| match group {
            Some(other) => Err(PyValueError::new_err(format!(
                "command gives both {other} and {name} (allowed: one of them)"
            ))),
            None => {
                *group = Some(name);
                Ok(())
            }
        };
        match key.as_str() {
            "steer_deg" => c.steer_deg = number("steer_deg", &v)?,
            "target_speed_kmh" => {
                once(&mut drive, "target_speed_kmh")?;
                c.drive = Drive::TargetSpeedKmh(number("target_speed_kmh", &v)?);
            }
            "throttle" => {
                once(&mut drive, "throttle")?;
                c.drive = Drive::Throttle(number("throttle", &v)?);
            }
            "drive_torque_nm" => {
                once(&mut drive, "drive_torque_nm")?;
                c.drive = Drive::TorqueNm(number("drive_torque_nm", &v)?);
            }
            "actuator_n" => {
                once(&mut actuators, "actuator_n")?;
                let pair: Vec<Bound<'_, PyAny>> = v.try_iter().map_or_else(
                    |_| Err(pair_error(&v)),
                    |it| it.collect::<PyResult<Vec<_>>>(),
                )?;
                if pair.len() != 2 {
                    return Err(pair_error(&v));
                }
                c.actuators = Actuators::ForcesN([
                    number("actuator_n[0]", &pair[0])?,
                    number("actuator_n[1]", &pair[1])?,
                ]);
            }
            "yaw_moment_nm" => {
                once(&mut actuators, "yaw_moment_nm")?;
                c.actuators = Actuators::YawMomentNm(number("yaw_moment_nm", &v)?);
            }
            "yaw_control" => {
                once(&mut actuators, "yaw_control")?;
                if !v.is_instance_of::<PyBool>() || !v.extract::<bool>()? {
                    return Err(PyValueError::new_err(format!(
                        "command field yaw_control = {} (allowed: True, the scene's yaw-rate \
                         controller; give actuator_n or yaw_moment_nm to leave it)",
                        repr(&v)
                    )));
                }
                c.actuators = Actuators::YawControl;
            }
            other => {
                return Err(PyValueError::new_err(format!(
                    "command has no field {other:?} (allowed: {KEYS})"
                )));
            }
        }
    }
    // The engine's own check: NaN and every range, naming the field.
    c.to_drive_command(max_drive_torque_nm)
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    Ok(c)
}

/// The command as a dict of the keys [`update`] takes.
pub fn to_dict<'py>(py: Python<'py>, c: &StepCommand) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("steer_deg", c.steer_deg)?;
    match c.drive {
        Drive::TargetSpeedKmh(v) => d.set_item("target_speed_kmh", v)?,
        Drive::Throttle(f) => d.set_item("throttle", f)?,
        Drive::TorqueNm(t) => d.set_item("drive_torque_nm", t)?,
    }
    match c.actuators {
        Actuators::ForcesN(f) => d.set_item("actuator_n", (f[0], f[1]))?,
        Actuators::YawMomentNm(m) => d.set_item("yaw_moment_nm", m)?,
        Actuators::YawControl => d.set_item("yaw_control", true)?,
    }
    Ok(d)
}

/// A number (a float, an int, a numpy scalar: whatever `float()` takes, but not a bool).
fn number(field: &str, v: &Bound<'_, PyAny>) -> PyResult<f64> {
    if v.is_instance_of::<PyBool>() {
        return Err(PyTypeError::new_err(format!(
            "command field {field} = {} is not a number",
            repr(v)
        )));
    }
    v.extract::<f64>().map_err(|_| {
        PyTypeError::new_err(format!(
            "command field {field} = {} is not a number",
            repr(v)
        ))
    })
}

fn pair_error(v: &Bound<'_, PyAny>) -> PyErr {
    PyValueError::new_err(format!(
        "command field actuator_n = {} (allowed: two press-on forces in N, actuator 1 and 2)",
        repr(v)
    ))
}

fn repr(v: &Bound<'_, PyAny>) -> String {
    v.repr()
        .map_or_else(|_| "?".to_string(), |r| r.to_string_lossy().into_owned())
}
