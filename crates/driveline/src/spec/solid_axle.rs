//! SA: both rear wheels rigidly on the carrier (a solid axle), no actuators.

use super::super::layouts::{Driveline, Parts};
use super::super::network::Constraint;
use super::super::params::{ParamError, positive};
use super::{DrivelineSpec, PAPER_INPUT_INERTIA_KGM2};

/// The solid axle's parameters.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SolidAxleParams {
    /// The axle's own inertia besides the wheels (paper: I_in = 0.18 kg m^2).
    pub input_inertia_kgm2: f64,
}

impl Default for SolidAxleParams {
    fn default() -> Self {
        Self {
            input_inertia_kgm2: PAPER_INPUT_INERTIA_KGM2,
        }
    }
}

impl SolidAxleParams {
    /// Checks every field.
    pub fn validate(&self) -> Result<(), ParamError> {
        positive("input_inertia_kgm2", self.input_inertia_kgm2)?;
        Ok(())
    }

    /// The axle: W1 and W2 rigid on IN.
    pub fn build(&self, wheel_inertia_kgm2: f64) -> Result<Driveline, ParamError> {
        self.validate()?;
        let mut p = Parts::new(self.input_inertia_kgm2, wheel_inertia_kgm2)?;
        p.net
            .add_constraint(Constraint::rigid("axle w1", p.w1, p.input));
        p.net
            .add_constraint(Constraint::rigid("axle w2", p.w2, p.input));
        Ok(p.finish(DrivelineSpec::SolidAxle(self.clone())))
    }
}
