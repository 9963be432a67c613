//! The driveline: a 1-D rotational network of rigid shafts, ideal gear constraints and friction
//! elements, plus the five drivelines of the reference paper built from it. No Bevy types here.
//!
//! Conventions: every shaft speed is in rad/s, positive in the direction the wheels turn when the car
//! drives forward; torques in N m act on a shaft in its positive direction.
//!
//! A model crate of tvdsim's workspace, below the engine: it imports only `nalgebra` and `serde`,
//! never Bevy or rapier (Cargo holds this: neither is a dependency). The modules are private; the
//! `pub use` lines below are the whole API: the network and its solver ([`Network`],
//! [`StepReport`]), friction ([`FrictionElement`]), the gearsets ([`Member`], [`RavRatios`]), the
//! drivelines ([`DrivelineSpec`], [`Driveline`]) and Table 1's analysis ([`analyse_all`]).

#![warn(missing_docs)]

mod configs;
mod friction;
mod gearsets;
mod layouts;
mod lu;
mod network;
mod params;
mod schur;
mod small_plan;
mod small_step;
mod solve;
mod sparse;
mod spec;
mod transfer;

pub use configs::{
    BrakeAnalysis, BrakeEffect, ConfigAnalysis, RavConfig, analyse, analyse_all, format_table1,
};
pub use friction::{FrictionElement, FrictionLaw, SlipState};
pub use gearsets::{Member, RavRatios};
pub use layouts::{Actuator, Driveline, DrivelineKind};
pub use network::{Constraint, Network, ShaftId};
pub use params::ParamError;
pub use params::{non_negative, positive};
pub use solve::{LinearLoad, StepReport};
pub use spec::{
    DrivelineSpec, OpenDiffParams, PAPER_WHEEL_INERTIA_KGM2, RavTvdParams, SolidAxleParams,
    SpcTvdParams, StcTvdParams,
};
pub use transfer::{actuator_transfer, step_with_wheels_held, straight_slip_sign};

#[cfg(test)]
mod tests;
