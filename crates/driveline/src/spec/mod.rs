//! What a driveline is made of, one variant per driveline of the paper: each variant holds only the
//! parameters its builder reads, with its own documented defaults and its own validation, and
//! builds itself (as Chrono::Vehicle's driveline templates each read only their own group). The
//! wheel shafts' inertia is not a driveline parameter: it is the vehicle's, passed to `build`.

mod open_diff;
mod rav_tvd;
mod solid_axle;
mod spc_tvd;
mod stc_tvd;

pub use open_diff::OpenDiffParams;
pub use rav_tvd::RavTvdParams;
pub use solid_axle::SolidAxleParams;
pub use spc_tvd::SpcTvdParams;
pub use stc_tvd::StcTvdParams;

use super::layouts::{Driveline, DrivelineKind};
use super::params::ParamError;

/// Each wheel shaft's inertia in the paper's Table 2 (its equation-7 check): 2.70 kg m^2. A car's
/// driveline takes the vehicle's `wheel_inertia_kgm2` instead.
pub const PAPER_WHEEL_INERTIA_KGM2: f64 = 2.70;

/// The paper's input shaft (differential carrier and what is tied to it), Table 2:
/// I_in = 0.18 kg m^2; every driveline's default.
pub const PAPER_INPUT_INERTIA_KGM2: f64 = 0.18;

/// The paper's brake members (I_b1 = I_b2 = 0.01 kg m^2, Table 2); the default of every TVD's
/// actuated members (brake members, clutch drums, planetary suns).
pub const PAPER_MEMBER_INERTIA_KGM2: f64 = 0.01;

/// The paper's Ravigneaux ring radius R_r = 60 mm; the STC-TVD's rings take the same size.
pub const PAPER_RING_RADIUS_M: f64 = 0.060;

/// One driveline and its parameters. In a scene: `driveline: (kind: Rav-TVD, config: 2, ...)`,
/// the `kind` first and that kind's fields beside it (see `scene::driveline`).
#[derive(Debug, Clone, PartialEq)]
pub enum DrivelineSpec {
    /// SA: both rear wheels on one rigid axle.
    SolidAxle(SolidAxleParams),
    /// OD: an open bevel differential.
    OpenDiff(OpenDiffParams),
    /// SPC-TVD: the open differential with two clutched superposition gear pairs.
    SpcTvd(SpcTvdParams),
    /// STC-TVD: the open differential with two simple planetary sets and sun brakes.
    StcTvd(StcTvdParams),
    /// Rav-TVD: the open differential with a braked Ravigneaux set (the paper's design).
    RavTvd(RavTvdParams),
}

impl Default for DrivelineSpec {
    /// The paper's Rav-TVD, configuration 2.
    fn default() -> Self {
        DrivelineSpec::RavTvd(RavTvdParams::default())
    }
}

impl DrivelineSpec {
    /// The given kind with its documented defaults.
    pub fn default_for(kind: DrivelineKind) -> Self {
        match kind {
            DrivelineKind::SolidAxle => DrivelineSpec::SolidAxle(SolidAxleParams::default()),
            DrivelineKind::OpenDiff => DrivelineSpec::OpenDiff(OpenDiffParams::default()),
            DrivelineKind::SpcTvd => DrivelineSpec::SpcTvd(SpcTvdParams::default()),
            DrivelineKind::StcTvd => DrivelineSpec::StcTvd(StcTvdParams::default()),
            DrivelineKind::RavTvd => DrivelineSpec::RavTvd(RavTvdParams::default()),
        }
    }

    /// Which driveline this is.
    pub fn kind(&self) -> DrivelineKind {
        match self {
            DrivelineSpec::SolidAxle(_) => DrivelineKind::SolidAxle,
            DrivelineSpec::OpenDiff(_) => DrivelineKind::OpenDiff,
            DrivelineSpec::SpcTvd(_) => DrivelineKind::SpcTvd,
            DrivelineSpec::StcTvd(_) => DrivelineKind::StcTvd,
            DrivelineSpec::RavTvd(_) => DrivelineKind::RavTvd,
        }
    }

    /// Checks the variant's own parameters; the error names the field within the variant.
    pub fn validate(&self) -> Result<(), ParamError> {
        match self {
            DrivelineSpec::SolidAxle(p) => p.validate(),
            DrivelineSpec::OpenDiff(p) => p.validate(),
            DrivelineSpec::SpcTvd(p) => p.validate(),
            DrivelineSpec::StcTvd(p) => p.validate(),
            DrivelineSpec::RavTvd(p) => p.validate(),
        }
    }

    /// Builds the driveline, each wheel half-shaft with `wheel_inertia_kgm2` (the vehicle's).
    pub fn build(&self, wheel_inertia_kgm2: f64) -> Result<Driveline, ParamError> {
        match self {
            DrivelineSpec::SolidAxle(p) => p.build(wheel_inertia_kgm2),
            DrivelineSpec::OpenDiff(p) => p.build(wheel_inertia_kgm2),
            DrivelineSpec::SpcTvd(p) => p.build(wheel_inertia_kgm2),
            DrivelineSpec::StcTvd(p) => p.build(wheel_inertia_kgm2),
            DrivelineSpec::RavTvd(p) => p.build(wheel_inertia_kgm2),
        }
    }
}
