//! Rav-TVD: the open differential with a Ravigneaux set connected in one of the paper's Table 1
//! arrangements, two of its members braked.

use super::super::configs::RavConfig;
use super::super::friction::{FrictionElement, FrictionLaw};
use super::super::gearsets::{Member, RavRatios, ravigneaux_constraints};
use super::super::layouts::{Driveline, Parts};
use super::super::params::{ParamError, positive};
use super::{
    DrivelineSpec, PAPER_INPUT_INERTIA_KGM2, PAPER_MEMBER_INERTIA_KGM2, PAPER_RING_RADIUS_M,
};

/// The Rav-TVD's parameters. Defaults are the paper's Table 2 (equation-7 check) values.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RavTvdParams {
    /// Input shaft: differential carrier plus the member tied to it (paper: I_in = 0.18 kg m^2).
    pub input_inertia_kgm2: f64,
    /// Each braked member (paper: I_b1 = I_b2 = 0.01 kg m^2).
    pub member_inertia_kgm2: f64,
    /// Ring radius (paper: R_r = 60 mm); the suns follow from the ratios.
    pub ring_radius_m: f64,
    /// Ravigneaux ratios (paper: i_sl = 1.5, i_ss = 2.0).
    pub ratios: RavRatios,
    /// Connection arrangement, 1..=12 of the paper's Table 1 (the paper builds no. 2).
    pub config: u8,
    /// Friction law of both brakes: 7200 N gives 230 N m (paper).
    pub actuator: FrictionLaw,
}

impl Default for RavTvdParams {
    fn default() -> Self {
        Self {
            input_inertia_kgm2: PAPER_INPUT_INERTIA_KGM2,
            member_inertia_kgm2: PAPER_MEMBER_INERTIA_KGM2,
            ring_radius_m: PAPER_RING_RADIUS_M,
            ratios: RavRatios::PAPER,
            config: 2,
            actuator: FrictionLaw::default(),
        }
    }
}

impl RavTvdParams {
    /// Checks every field.
    pub fn validate(&self) -> Result<(), ParamError> {
        positive("input_inertia_kgm2", self.input_inertia_kgm2)?;
        positive("member_inertia_kgm2", self.member_inertia_kgm2)?;
        positive("ring_radius_m", self.ring_radius_m)?;
        RavRatios::new(self.ratios.i_sl, self.ratios.i_ss).map_err(|e| ParamError {
            field: format!("ratios.{}", e.field),
            ..e
        })?;
        if !(1..=RavConfig::COUNT).contains(&self.config) {
            return Err(ParamError::new(
                "config",
                self.config,
                "a configuration number 1..=12 of the paper's Table 1",
            ));
        }
        self.actuator.validate("actuator")
    }

    /// The set's members tied to IN, W1, B1 and B2 as Table 1 says, B1 and B2 braked.
    pub fn build(&self, wheel_inertia_kgm2: f64) -> Result<Driveline, ParamError> {
        self.validate()?;
        let config = RavConfig::table1(self.config)?;
        let mut p = Parts::new(self.input_inertia_kgm2, wheel_inertia_kgm2)?;
        let (input, w1) = (p.input, p.w1);
        p.add_open_differential();
        let b1 = p.net.add_shaft("b1", self.member_inertia_kgm2);
        let b2 = p.net.add_shaft("b2", self.member_inertia_kgm2);
        let shaft_of = |m: Member| {
            if m == config.input {
                input
            } else if m == config.w1 {
                w1
            } else if m == config.b1 {
                b1
            } else {
                b2
            }
        };
        let radii = self.ratios.radii_m(self.ring_radius_m);
        p.net
            .add_constraints(ravigneaux_constraints(radii, shaft_of));
        let law = self.actuator;
        p.add_actuator(FrictionElement::brake("B1", b1, law));
        p.add_actuator(FrictionElement::brake("B2", b2, law));
        p.rav_config = Some(config);
        Ok(p.finish(DrivelineSpec::RavTvd(self.clone())))
    }
}
