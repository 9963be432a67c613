//! STC-TVD: the open differential with two simple planetary sets, one beside each wheel, each
//! with its sun braked.
//!
//! Sizing rule (the same for every TVD here): equal wheel-torque transfer per N m of actuator
//! torque, `|T_W1 - T_W2| / T_actuator` (see `actuator_transfer`), as close to the SPC-TVD's as
//! the gearset allows. A clutch of the SPC-TVD sits on the wheel shaft itself and moves exactly
//! 1 N m per N m whatever its gear ratios. A braked sun cannot: with the carrier on the
//! differential carrier and the ring on a wheel, Willis' equation
//! `R_s w_s + R_r w_r = (R_s + R_r) w_c` gives the sun's slip `w_s = w_in - z delta` (z = R_r / R_s,
//! delta the half wheel-speed difference), so by virtual work it moves z N m per N m, and every
//! other braked-sun arrangement moves z or more (1 + z with the ring on the carrier, as the earlier
//! 4:1 layout's PG2 did: +4 / -5). z = 1 would need planets of zero size, so the closest physical
//! set is the smallest ring/sun ratio that still holds a planet: z = 1.5, the ratio of the paper's
//! own Ravigneaux ring to its large sun (60 / 40 mm), e.g. Z_r = 90, Z_s = 60, Z_p = 15 at a
//! module of 4/3 mm (120 mm ring pitch diameter; 15 planet teeth need a small positive profile
//! shift against undercut at 20 degrees pressure angle; (Z_s + Z_r) / 3 = 50 lets three planets
//! assemble). The STC-TVD then moves +1.5 / -1.5 N m per N m against the SPC-TVD's +1 / -1.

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
    /// Ring/sun radius ratio z = R_r / R_s of both sets (default 1.5: the closest to the SPC-TVD's
    /// unit torque transfer a physical set gives, see the module's sizing rule; allowed: z > 1).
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
            ring_sun_ratio: Self::MIN_PHYSICAL_RING_SUN_RATIO,
            actuator: FrictionLaw::default(),
        }
    }
}

impl StcTvdParams {
    /// The smallest ring/sun ratio taken as buildable: the paper's Ravigneaux ring over its large
    /// sun, 60 / 40 mm (a 90 / 60 / 15 tooth set; see the module's sizing rule).
    pub const MIN_PHYSICAL_RING_SUN_RATIO: f64 = 1.5;

    /// Checks every field.
    pub fn validate(&self) -> Result<(), ParamError> {
        positive("input_inertia_kgm2", self.input_inertia_kgm2)?;
        positive("member_inertia_kgm2", self.member_inertia_kgm2)?;
        positive("ring_radius_m", self.ring_radius_m)?;
        ratio_above_one("ring_sun_ratio", self.ring_sun_ratio)?;
        self.actuator.validate("actuator")
    }

    /// PG1 (carrier on IN, ring on W1, sun s1 braked by B1) and its mirror PG2 (carrier on IN,
    /// ring on W2, sun s2 braked by B2). A locked sun holds its wheel at (1+z)/z times the carrier
    /// speed, so B1 speeds W1 up and B2 speeds W2 up (slows W1 relative to W2); each moves z N m
    /// of wheel torque per N m of brake torque, in opposite directions.
    pub fn build(&self, wheel_inertia_kgm2: f64) -> Result<Driveline, ParamError> {
        self.validate()?;
        let mut p = Parts::new(self.input_inertia_kgm2, wheel_inertia_kgm2)?;
        let (input, w1, w2) = (p.input, p.w1, p.w2);
        p.add_open_differential();
        let s1 = p.net.add_shaft("s1", self.member_inertia_kgm2);
        let s2 = p.net.add_shaft("s2", self.member_inertia_kgm2);
        let ring = self.ring_radius_m;
        let sun = ring / self.ring_sun_ratio;
        p.net
            .add_constraint(planetary_constraint("PG1", sun, ring, s1, input, w1));
        p.net
            .add_constraint(planetary_constraint("PG2", sun, ring, s2, input, w2));
        let law = self.actuator;
        p.add_actuator(FrictionElement::brake("B1", s1, law));
        p.add_actuator(FrictionElement::brake("B2", s2, law));
        Ok(p.finish(DrivelineSpec::StcTvd(self.clone())))
    }
}
