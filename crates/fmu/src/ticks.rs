//! A communication step as a whole number of physics ticks: the engine steps only whole ticks
//! (its fixed step is what makes runs repeat bit for bit), so a step that is not one is refused
//! with what is allowed, as are a step that is not positive and one that does not start where the
//! last one ended.

use super::ModelError;

/// How far (s) a communication point may be from the FMU's own time, and a step from a whole
/// number of ticks: an importer adds its steps in floating point (FMPy's `start + n * h`), so
/// they are a few ulps off; a real mismatch is a good part of a tick.
const SLACK_S: f64 = 1e-9;

/// The ticks of `step_s` in a step of `h_s` from `t_s`, the FMU being at `now_s`.
pub fn ticks_of(t_s: f64, h_s: f64, now_s: f64, step_s: f64) -> Result<u32, ModelError> {
    if !(h_s.is_finite() && h_s > 0.0) {
        return Err(ModelError::error(format!(
            "communicationStepSize = {h_s} (allowed: > 0, a whole number of the {step_s} s \
             physics tick)"
        )));
    }
    if !t_s.is_finite() || (t_s - now_s).abs() > SLACK_S.max(1e-12 * now_s.abs()) {
        return Err(ModelError::error(format!(
            "currentCommunicationPoint = {t_s} s, but the FMU is at {now_s} s (allowed: the end \
             of the last step)"
        )));
    }
    let n = (h_s / step_s).round();
    if n < 1.0 || (n * step_s - h_s).abs() > SLACK_S || n > f64::from(u32::MAX) {
        return Err(ModelError::error(format!(
            "communicationStepSize = {h_s} s is not a whole number of physics ticks (allowed: \
             a multiple of the scene's step_s = {step_s} s)"
        )));
    }
    Ok(n as u32)
}
