//! Tire model: Pacejka Magic Formula 5.2 steady-state forces with a transient
//! (relaxation-length) slip model that stays well behaved at standstill.
//!
//! * `magic_formula`: MF 5.2 pure and combined slip (Pacejka, *Tyre and Vehicle Dynamics*,
//!   2nd ed., section 4.3.2, eqs. 4.E1-4.E67), ISO sign convention;
//! * `coefficients`: [`MfCoefficients`], whose default is Pacejka's 205/60R15 car tire;
//! * `tir`: reading (and writing) MF-Tyre property files;
//! * `slip`: the carcass-deflection state [`TireState`] and its backward-Euler step;
//! * `contact`: [`TireModel`], the per-wheel API the vehicle and driveline call;
//! * `curves`: the characteristic curves of `tvdsim tire` ([`tire_curves`]).
//!
//! Per wheel and step the simulator does
//!
//! ```ignore
//! let forces = tire.predict(&state, &input, dt);    // as often as the driveline needs
//! let forces = tire.commit(&mut state, &input, dt); // once, with the final omega
//! ```
//!
//! with `ContactInput` in the wheel frame (x along the heading, y left). `fx_n > 0` drives,
//! `fy_n > 0` pushes left (it opposes a contact point sliding right), and `dfx_domega` lets the
//! wheel-spin equation `J domega/dt = T - fx Re` be solved implicitly.
//!
//! A model crate of tvdsim's workspace, below the engine: it imports `tvdsim-files` (capped reads
//! of `.tir` files), `serde` and `thiserror`, never Bevy or rapier (Cargo holds this). The modules
//! are private; the `pub use` lines below are the whole API.

#![warn(missing_docs)]

mod coefficients;
mod contact;
mod curves;
mod magic_formula;
mod slip;
mod tir;

pub use coefficients::{MfCoefficients, TireSide};
pub use contact::{ContactForces, ContactInput, PreparedContact, TireModel};
pub use curves::{
    DEFAULT_LOAD_FRACTIONS, ELLIPSE_SLIP_ANGLES_DEG, EllipseCurve, LoadCurves,
    SLIP_ANGLE_RANGE_DEG, SLIP_RATIO_RANGE, TireCurves, cornering_stiffness_n_per_rad,
    default_loads_n, tire_curves,
};
pub use magic_formula::{MfForces, combined_forces, lateral_force_opposing_slip_n, nominal_load_n};
pub use slip::TireState;
pub use tir::TirError;
