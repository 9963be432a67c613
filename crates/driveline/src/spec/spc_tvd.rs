//! SPC-TVD: the open differential with two superposition gear pairs, each closed onto wheel 1 by a
//! clutch (Deur et al. 2010).

use super::super::friction::{FrictionElement, FrictionLaw};
use super::super::layouts::{Driveline, Parts};
use super::super::network::Constraint;
use super::super::params::{ParamError, positive, ratio_above_one};
use super::{DrivelineSpec, PAPER_INPUT_INERTIA_KGM2, PAPER_MEMBER_INERTIA_KGM2};

/// The SPC-TVD's parameters.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SpcTvdParams {
    /// Differential carrier (paper: I_in = 0.18 kg m^2).
    pub input_inertia_kgm2: f64,
    /// Each clutch drum (as the paper's brake members: 0.01 kg m^2).
    pub member_inertia_kgm2: f64,
    /// Gear ratio drum/carrier of G1 (speed-up) and G2 (speed-down). +/-15 % covers wheel-speed
    /// differences down to a 6 m turn radius on a 1.8 m track before a clutch's slip would reverse
    /// (Deur et al. 2010 use ratios of this order).
    pub ratio_fast: f64,
    /// See `ratio_fast`.
    pub ratio_slow: f64,
    /// Friction law of both clutches: 7200 N gives 230 N m (paper).
    pub actuator: FrictionLaw,
}

impl Default for SpcTvdParams {
    fn default() -> Self {
        Self {
            input_inertia_kgm2: PAPER_INPUT_INERTIA_KGM2,
            member_inertia_kgm2: PAPER_MEMBER_INERTIA_KGM2,
            ratio_fast: 1.15,
            ratio_slow: 0.85,
            actuator: FrictionLaw::default(),
        }
    }
}

impl SpcTvdParams {
    /// Checks every field.
    pub fn validate(&self) -> Result<(), ParamError> {
        positive("input_inertia_kgm2", self.input_inertia_kgm2)?;
        positive("member_inertia_kgm2", self.member_inertia_kgm2)?;
        ratio_above_one("ratio_fast", self.ratio_fast)?;
        if !(self.ratio_slow.is_finite() && self.ratio_slow > 0.0 && self.ratio_slow < 1.0) {
            return Err(ParamError::new(
                "ratio_slow",
                self.ratio_slow,
                "a finite ratio between 0 and 1",
            ));
        }
        self.actuator.validate("actuator")
    }

    /// Carrier -> gear pair -> clutch drum; each clutch's other half is wheel 1's half-shaft.
    pub fn build(&self, wheel_inertia_kgm2: f64) -> Result<Driveline, ParamError> {
        self.validate()?;
        let mut p = Parts::new(self.input_inertia_kgm2, wheel_inertia_kgm2)?;
        let (input, w1) = (p.input, p.w1);
        p.add_open_differential();
        let d1 = p.net.add_shaft("d1", self.member_inertia_kgm2);
        let d2 = p.net.add_shaft("d2", self.member_inertia_kgm2);
        p.net
            .add_constraint(Constraint::gear_pair("G1", input, d1, self.ratio_fast));
        p.net
            .add_constraint(Constraint::gear_pair("G2", input, d2, self.ratio_slow));
        let law = self.actuator;
        p.add_actuator(FrictionElement::clutch("C1", d1, w1, law));
        p.add_actuator(FrictionElement::clutch("C2", d2, w1, law));
        Ok(p.finish(DrivelineSpec::SpcTvd(self.clone())))
    }
}
