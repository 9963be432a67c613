//! The limits of the run's supported ranges (its length and step), each with its source; a
//! vehicle's size is bounded by the vehicle's own limits (`vehicle::MAX_MASS_KG` and the rest).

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
/// The largest road-wheel steer angle either way (degrees): the steer schedules' range, the
/// maneuver kinds' largest angle and an outside driver's (`sim::Stepper`) limit. A passenger car's
/// inner wheel locks at about 35-45 degrees; the mean angle stays below.
pub const MAX_STEER_DEG: f64 = 45.0;
/// The highest target speed the speed controller may be asked to hold (km/h): the
/// `target_speed_kmh` schedule's range and an outside driver's limit.
pub const MAX_TARGET_SPEED_KMH: f64 = 250.0;
/// The largest press-on force of one actuator (N): the actuator schedules' range and an outside
/// driver's limit (the paper's Table A1 maximum is 7200 N).
pub const MAX_ACTUATOR_FORCE_N: f64 = 50_000.0;
