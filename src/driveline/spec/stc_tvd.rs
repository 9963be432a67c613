//! STC-TVD: the open differential with two simple planetary sets between the carrier and wheel 1,
//! each with its sun braked.

use super::super::friction::{FrictionElement, FrictionLaw};
use super::super::gearsets::planetary_constraint;
use super::super::layouts::{Driveline, Parts};
use super::super::params::{ParamError, positive, ratio_above_one};
use super::{
    DrivelineSpec, PAPER_INPUT_INERTIA_KGM2, PAPER_MEMBER_INERTIA_KGM2, PAPER_RING_RADIUS_M,
};

/// The STC-TVD's parameters.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct StcTvdParams {
    /// Differential carrier (paper: I_in = 0.18 kg m^2).
    pub input_inertia_kgm2: f64,
    /// Each braked sun (as the paper's brake members: 0.01 kg m^2).
    pub member_inertia_kgm2: f64,
    /// Ring radius of both sets (as the paper's Ravigneaux ring: 60 mm).
    pub ring_radius_m: f64,
    /// Ring/sun radius ratio z of both sets (a common 4:1 set).
    pub ring_sun_ratio: f64,
    /// Friction law of both brakes: 7200 N gives 230 N m (paper).
    pub actuator: FrictionLaw,
}

impl Default for StcTvdParams {
    fn default() -> Self {
        Self {
            input_inertia_kgm2: PAPER_INPUT_INERTIA_KGM2,
            member_inertia_kgm2: PAPER_MEMBER_INERTIA_KGM2,
            ring_radius_m: PAPER_RING_RADIUS_M,
            ring_sun_ratio: 4.0,
            actuator: FrictionLaw::default(),
        }
    }
}

impl StcTvdParams {
    /// Checks every field.
    pub fn validate(&self) -> Result<(), ParamError> {
        positive("input_inertia_kgm2", self.input_inertia_kgm2)?;
        positive("member_inertia_kgm2", self.member_inertia_kgm2)?;
        positive("ring_radius_m", self.ring_radius_m)?;
        ratio_above_one("ring_sun_ratio", self.ring_sun_ratio)?;
        self.actuator.validate("actuator")
    }

    /// PG1 (carrier on IN, ring on W1) locks W1/IN = (1+z)/z (faster), PG2 (ring on IN, carrier
    /// on W1) locks W1/IN = z/(1+z) (slower).
    pub fn build(&self, wheel_inertia_kgm2: f64) -> Result<Driveline, ParamError> {
        self.validate()?;
        let mut p = Parts::new(self.input_inertia_kgm2, wheel_inertia_kgm2)?;
        let (input, w1) = (p.input, p.w1);
        p.add_open_differential();
        let s1 = p.net.add_shaft("s1", self.member_inertia_kgm2);
        let s2 = p.net.add_shaft("s2", self.member_inertia_kgm2);
        let ring = self.ring_radius_m;
        let sun = ring / self.ring_sun_ratio;
        p.net
            .add_constraint(planetary_constraint("PG1", sun, ring, s1, input, w1));
        p.net
            .add_constraint(planetary_constraint("PG2", sun, ring, s2, w1, input));
        let law = self.actuator;
        p.add_actuator(FrictionElement::brake("B1", s1, law));
        p.add_actuator(FrictionElement::brake("B2", s2, law));
        Ok(p.finish(DrivelineSpec::StcTvd(self.clone())))
    }
}
