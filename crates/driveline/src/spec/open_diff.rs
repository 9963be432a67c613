//! OD: an open bevel differential, no actuators.

use super::super::layouts::{Driveline, Parts};
use super::super::params::{ParamError, positive};
use super::{DrivelineSpec, PAPER_INPUT_INERTIA_KGM2};

/// The open differential's parameters.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct OpenDiffParams {
    /// Differential carrier (paper: I_in = 0.18 kg m^2).
    pub input_inertia_kgm2: f64,
}

impl Default for OpenDiffParams {
    fn default() -> Self {
        Self {
            input_inertia_kgm2: PAPER_INPUT_INERTIA_KGM2,
        }
    }
}

impl OpenDiffParams {
    /// Checks every field.
    pub fn validate(&self) -> Result<(), ParamError> {
        positive("input_inertia_kgm2", self.input_inertia_kgm2)?;
        Ok(())
    }

    /// The differential F1 between IN, W1 and W2.
    pub fn build(&self, wheel_inertia_kgm2: f64) -> Result<Driveline, ParamError> {
        self.validate()?;
        let mut p = Parts::new(self.input_inertia_kgm2, wheel_inertia_kgm2)?;
        p.add_open_differential();
        Ok(p.finish(DrivelineSpec::OpenDiff(self.clone())))
    }
}
