//! The FMU's variables as one table: the same list writes `modelDescription.xml`
//! ([`super::description`]) and answers the library's `fmi2Get*`/`fmi2Set*` calls, so the two
//! cannot disagree. A variable's value reference is its index in the table.

/// What a variable is to the importer (FMI 2.0 `causality`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    /// Set before the run starts (`variability="fixed"`, `initial="exact"`).
    Parameter,
    /// Set by the importer before each communication step.
    Input,
    /// Read by the importer after each step.
    Output,
}

/// The value's type in the C interface.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// `fmi2Real` (f64).
    Real,
    /// `fmi2Integer` (a mode, a slip state).
    Integer,
    /// `fmi2Boolean`.
    Boolean,
}

/// One scalar variable.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    /// Its name in `modelDescription.xml` (units in the name, as everywhere in tvdsim).
    pub name: String,
    /// Parameter, input or output.
    pub causality: Causality,
    /// Real, Integer or Boolean.
    pub kind: Kind,
    /// Its unit, one of [`UNITS`] (`""` for a mode, a state or a ratio).
    pub unit: &'static str,
    /// What it is.
    pub description: String,
    /// The start value (parameters and inputs; an output starts at what the model computes).
    pub start: Option<f64>,
    /// The allowed range, written as `min`/`max` (inclusive), when it is a plain interval.
    pub range: Option<(f64, f64)>,
}

impl Variable {
    /// A real variable.
    pub fn real(
        name: impl Into<String>,
        causality: Causality,
        unit: &'static str,
        description: impl Into<String>,
    ) -> Self {
        Self {
            name: name.into(),
            causality,
            kind: Kind::Real,
            unit,
            description: description.into(),
            start: None,
            range: None,
        }
    }

    /// The same variable with another type.
    pub fn of_kind(mut self, kind: Kind) -> Self {
        self.kind = kind;
        self
    }

    /// The same variable with a start value.
    pub fn start(mut self, v: f64) -> Self {
        self.start = Some(v);
        self
    }

    /// The same variable with an allowed range.
    pub fn range(mut self, lo: f64, hi: f64) -> Self {
        self.range = Some((lo, hi));
        self
    }
}

/// Every unit a variable may name, with its SI base-unit exponents (kg, m, s, rad) and factor,
/// for `<UnitDefinitions>`.
pub const UNITS: &[(&str, [i32; 4], f64)] = &[
    ("s", [0, 0, 1, 0], 1.0),
    ("m", [0, 1, 0, 0], 1.0),
    ("kg", [1, 0, 0, 0], 1.0),
    ("N", [1, 1, -2, 0], 1.0),
    ("N.m", [1, 2, -2, 0], 1.0),
    ("W", [1, 2, -3, 0], 1.0),
    ("kg.m2", [1, 2, 0, 0], 1.0),
    ("m/s2", [0, 1, -2, 0], 1.0),
    ("km/h", [0, 1, -1, 0], 1.0 / 3.6),
    ("rad/s", [0, 0, -1, 1], 1.0),
    ("deg", [0, 0, 0, 1], std::f64::consts::PI / 180.0),
    ("deg/s", [0, 0, -1, 1], std::f64::consts::PI / 180.0),
];

/// The slip state of a brake or clutch as an Integer output.
pub fn slip_state_code(s: tvdsim_engine::driveline::SlipState) -> i32 {
    use tvdsim_engine::driveline::SlipState;
    match s {
        SlipState::Open => 0,
        SlipState::Stuck => 1,
        SlipState::Forward => 2,
        SlipState::Backward => 3,
    }
}

/// How [`slip_state_code`]'s numbers read, for the variables' descriptions.
pub const SLIP_STATE_CODES: &str = "0 open, 1 stuck, 2 slipping forward, 3 slipping backward";

/// The checks both models make before they take a real value, in one place so the two FMUs refuse
/// alike: a value must be finite, and a parameter is set only before the run starts (FMI 2.0,
/// section 4.2.4: a parameter of causality "parameter" and variability "fixed" may change only
/// during initialization). An input is stored at once and gives `Ok(true)`; a parameter that may be
/// set gives `Ok(false)`, left to the model.
pub(crate) fn take_real_input(
    vars: &[Variable],
    inputs: &mut [f64],
    vr: usize,
    value: f64,
    started: bool,
) -> Result<bool, super::ModelError> {
    let v = &vars[vr];
    if !value.is_finite() {
        return Err(super::ModelError::error(format!(
            "{} = {value}: not a number (allowed: a finite value in {})",
            v.name, v.unit
        )));
    }
    if vr < inputs.len() {
        inputs[vr] = value;
        return Ok(true);
    }
    if started {
        return Err(super::ModelError::error(format!(
            "{} is a parameter: it is set before the run starts (before \
             fmi2ExitInitializationMode, or after fmi2Reset)",
            v.name
        )));
    }
    Ok(false)
}
