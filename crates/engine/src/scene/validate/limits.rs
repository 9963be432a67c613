//! The limits of the ranges the simulator supports (run length and step, a road vehicle's size),
//! each with its source.

/// The longest measured part a scene may ask for (s): an hour, the longest test drive a run
/// models (the standard maneuvers take seconds, a steady-state circle a few minutes).
pub const MAX_DURATION_S: f64 = 3600.0;
/// The longest launch before t = 0 (s): ten minutes; a maneuver's own launch needs well under a
/// minute ([`super::super::min_launch_s`]), so more is a typo, and unbounded it would make a run endless.
pub const MAX_LAUNCH_S: f64 = 600.0;
/// The finest physics step (s): 0.1 ms, far below the tire's relaxation time constants
/// (milliseconds at speed: Pacejka, *Tyre and Vehicle Dynamics*, ch. 7).
pub const MIN_STEP_S: f64 = 1e-4;
/// The coarsest physics step (s): 10 ms; above it the wheel-spin dynamics of the explicit
/// integration are unstable.
pub const MAX_STEP_S: f64 = 0.01;
/// The most physics ticks one run may take: the longest launch and measured part at the finest
/// step, (600 + 3600) s / 0.1 ms = 42 million, a few hours of computing. The limits above already
/// imply it; it is checked on its own so that widening one of them cannot make a billion-tick
/// run pass unnoticed.
pub const MAX_TICKS: u64 = 42_000_000;

/// The heaviest vehicle a scene may be (kg): 60 t, above the 44 t a five-axle road train may
/// weigh in the EU (Directive 96/53/EC, Annex I, 2.2); the paper's car is 1200 kg.
pub const MAX_MASS_KG: f64 = 60_000.0;
/// The longest wheelbase (m): 10 m; a rigid vehicle may be 12 m long (96/53/EC, Annex I, 1.1).
pub const MAX_WHEELBASE_M: f64 = 10.0;
/// The widest track (m): 3 m; a vehicle may be 2.55 m wide (96/53/EC, Annex I, 1.2).
pub const MAX_TRACK_M: f64 = 3.0;
/// The largest wheel radius (m): 1 m; a 315/80R22.5 truck tire's is 0.54 m (ETRTO), a large
/// tractor's rear about 0.9 m.
pub const MAX_WHEEL_RADIUS_M: f64 = 1.0;
/// The largest wheel or powertrain inertia (kg m^2): 100; a truck wheel with its tire is about
/// 15 (m r^2 / 2 with 100 kg at 0.54 m), a passenger car's 0.3-1.
pub const MAX_SHAFT_INERTIA_KGM2: f64 = 100.0;
/// The largest body radius of gyration sqrt(I / m) (m): 10; a car's are 0.6-1.3 m (see
/// `VehicleParams::roll_inertia_kgm2`), a 12 m bus's yaw about 3.5 m (a uniform 12 m x 2.5 m
/// slab: sqrt((12^2 + 2.5^2) / 12)).
pub const MAX_GYRATION_RADIUS_M: f64 = 10.0;
