//! The parameter error every driveline part reports, and the common range checks.

use std::fmt;

/// A parameter outside what the model allows: names the field, the value and what is allowed.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamError {
    /// Name of the parameter (e.g. `actuator.mu_static`).
    pub field: String,
    /// The rejected value, as text.
    pub value: String,
    /// What the model allows, in words.
    pub allowed: String,
    /// What is wrong with the value when it is not simply outside the allowed range, in words
    /// that follow the value (e.g. `is an empty extent: min must be below max`); `None`: it is
    /// out of range.
    pub problem: Option<String>,
}

impl ParamError {
    /// The error for `field = value`, with what is allowed in words.
    pub fn new(field: &str, value: impl fmt::Display, allowed: &str) -> Self {
        Self {
            field: field.to_string(),
            value: value.to_string(),
            allowed: allowed.to_string(),
            problem: None,
        }
    }

    /// The same error, saying what is wrong with the value (words that follow it) where "out of
    /// range" would not.
    pub fn with_problem(self, problem: impl Into<String>) -> Self {
        Self {
            problem: Some(problem.into()),
            ..self
        }
    }

    /// The same error for the field as part of `prefix`: `anti_roll_bar_npm` under `front`
    /// becomes `front.anti_roll_bar_npm`.
    pub fn under(self, prefix: &str) -> Self {
        Self {
            field: format!("{prefix}.{}", self.field),
            ..self
        }
    }
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.problem {
            None => write!(
                f,
                "{} = {} is not allowed (allowed: {})",
                self.field, self.value, self.allowed
            ),
            Some(problem) => write!(
                f,
                "{} = {} {problem} (allowed: {})",
                self.field, self.value, self.allowed
            ),
        }
    }
}

impl std::error::Error for ParamError {}

/// Checks that a value is finite and strictly positive.
pub fn positive(field: &str, v: f64) -> Result<f64, ParamError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(ParamError::new(field, v, "a finite number > 0"))
    }
}

/// Checks that a value is finite and not negative.
pub fn non_negative(field: &str, v: f64) -> Result<f64, ParamError> {
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(ParamError::new(field, v, "a finite number >= 0"))
    }
}

/// Checks that a value is a finite ratio greater than one (a speed-up gear, a ring/sun ratio).
pub fn ratio_above_one(field: &str, v: f64) -> Result<f64, ParamError> {
    if v.is_finite() && v > 1.0 {
        Ok(v)
    } else {
        Err(ParamError::new(field, v, "a finite ratio > 1"))
    }
}
