//! The standard handling maneuvers as scene kinds (`maneuver.kind`): each a struct whose fields
//! default to its standard's numbers, and the open-loop steer and speed signals they define.
//!
//! Clause numbers and values are those of the standards as they are commonly cited (ISO 4138:2021,
//! ISO 7401:2011, FMVSS No. 126 (49 CFR 571.126) S7.6 and S7.9, UN R140 Annex 3, ISO 3888-2:2011);
//! where a standard leaves a choice open the field's doc says which value is taken and why.
//! The path-following kinds (steady circle, lane change) are driven by the pure-pursuit driver of
//! [`crate::vehicle::PurePursuit`]; the steer-pattern kinds are open loop in steer.

use serde::{Deserialize, Serialize};

/// Which maneuver a scene runs. `Schedules` (the default) is the scene's own `target_speed_kmh`,
/// `steer_deg` and actuator schedules, exactly as before the kinds existed; every other kind
/// generates its own speed and steer (the actuator schedules still apply, so a kind can be run
/// with a brake held).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub enum ManeuverKind {
    /// The scene's schedules (`target_speed_kmh`, `steer_deg`, `actuator1_n`, `actuator2_n`).
    #[default]
    Schedules,
    /// ISO 4138 steady-state circular driving, constant-radius method.
    SteadyCircle(SteadyCircle),
    /// ISO 7401 step steer.
    StepSteer(StepSteer),
    /// FMVSS 126 S7.6 / UN R140 slowly increasing steer (finds the angle A of 0.3 g).
    SlowlyIncreasingSteer(SlowlyIncreasingSteer),
    /// FMVSS 126 S7.9 / UN R140 sine with dwell.
    SineWithDwell(SineWithDwell),
    /// ISO 3888-2 double lane change (obstacle avoidance).
    DoubleLaneChange(DoubleLaneChange),
}

impl ManeuverKind {
    /// Whether this is the schedules kind (the default; not written out when serialising, so a
    /// scene or replay without a kind writes exactly as before).
    pub fn is_schedules(&self) -> bool {
        matches!(self, ManeuverKind::Schedules)
    }

    /// The kind's name as a scene writes it (the serde variant name).
    pub fn label(&self) -> &'static str {
        match self {
            ManeuverKind::Schedules => "Schedules",
            ManeuverKind::SteadyCircle(_) => "SteadyCircle",
            ManeuverKind::StepSteer(_) => "StepSteer",
            ManeuverKind::SlowlyIncreasingSteer(_) => "SlowlyIncreasingSteer",
            ManeuverKind::SineWithDwell(_) => "SineWithDwell",
            ManeuverKind::DoubleLaneChange(_) => "DoubleLaneChange",
        }
    }

    /// The speed the kind starts its measured part at (km/h), which its launch reaches; `None`
    /// for the schedules kind (its own `target_speed_kmh` schedule launches it).
    pub fn entry_speed_kmh(&self) -> Option<f64> {
        match self {
            ManeuverKind::Schedules => None,
            ManeuverKind::SteadyCircle(k) => Some(k.start_speed_kmh),
            ManeuverKind::StepSteer(k) => Some(k.speed_kmh),
            ManeuverKind::SlowlyIncreasingSteer(k) => Some(k.speed_kmh),
            ManeuverKind::SineWithDwell(k) => Some(k.speed_kmh),
            ManeuverKind::DoubleLaneChange(k) => Some(k.entry_speed_kmh),
        }
    }

    /// Beginning of steer (s, scene time) where the kind defines it: the step steer's and the
    /// steer patterns' start.
    pub fn beginning_of_steer_s(&self) -> Option<f64> {
        match self {
            ManeuverKind::StepSteer(k) => Some(k.start_s),
            ManeuverKind::SlowlyIncreasingSteer(k) => Some(k.start_s),
            ManeuverKind::SineWithDwell(k) => Some(k.start_s),
            _ => None,
        }
    }

    /// Completion of steer (s, scene time) where the kind defines it: the end of the step
    /// steer's ramp, the end of the sine with dwell (FMVSS 126 S7.9 "COS"), the end of the slowly
    /// increasing steer's ramp.
    pub fn completion_of_steer_s(&self, steering_ratio: f64) -> Option<f64> {
        match self {
            ManeuverKind::StepSteer(k) => Some(k.start_s + k.ramp_s(steering_ratio)),
            ManeuverKind::SlowlyIncreasingSteer(k) => Some(k.start_s + k.ramp_s()),
            ManeuverKind::SineWithDwell(k) => Some(k.completion_of_steer_s()),
            _ => None,
        }
    }
}

/// Which way a maneuver steers first (ISO 8855: positive steer and yaw are to the left).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum SteerDirection {
    /// First (or only) steer to the left: a counter-clockwise circle seen from above.
    #[default]
    Left,
    /// First (or only) steer to the right.
    Right,
}

impl SteerDirection {
    /// +1 for left, -1 for right (the sign of the steer angle and of the yaw rate).
    pub fn sign(self) -> f64 {
        match self {
            SteerDirection::Left => 1.0,
            SteerDirection::Right => -1.0,
        }
    }

    /// The name as a scene writes it, lower case for tables and JSON.
    pub fn label(self) -> &'static str {
        match self {
            SteerDirection::Left => "left",
            SteerDirection::Right => "right",
        }
    }
}

/// ISO 4138:2021, steady-state circular driving behaviour, the constant-radius method with slowly
/// increasing speed (clause 6.2 in the 2021 edition's numbering of the test methods): the driver
/// holds a circle of constant radius while the speed rises so slowly that every instant is a
/// steady state, from a low lateral acceleration to the limit.
///
/// The standard asks for a radius of at least 40 m, and recommends 100 m (a larger radius gives
/// the limit at a higher speed); 40 m is taken as the default so the run reaches the limit at a
/// modest speed (about 65 km/h at 8 m/s^2) in a short run. Quasi-steady: the standard's
/// continuous-speed variant keeps the rate of change of lateral acceleration small (at most
/// 0.1 m/s^2 per second is the usual reading); the speed here follows
/// `v(t) = sqrt(R (a0 + rate (t - settle_s)))` after a settling time at the start speed, so
/// the lateral acceleration rises at exactly `lateral_accel_rate_mps2_per_s`.
///
/// The run ends when the car can no longer hold the circle (the path error passes
/// `max_path_error_m` or the sideslip passes `max_sideslip_deg`) or at the scene's `duration_s`.
/// The scene's launch (from rest, `launch_s`) already follows the circle at the start speed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SteadyCircle {
    /// Circle radius (m; ISO 4138: at least 40 m, 100 m recommended; allowed 10..=500).
    pub radius_m: f64,
    /// Left = counter-clockwise.
    pub direction: SteerDirection,
    /// Speed held during the launch and the settling time (km/h; default 20 km/h, 0.77 m/s^2 on
    /// 40 m: the linear range's low end, where the standard starts; allowed 5..=150).
    pub start_speed_kmh: f64,
    /// Time at the start speed from t = 0 before the speed starts to rise (s; default 5 s, a few
    /// yaw time constants; allowed 0..=600).
    pub settle_s: f64,
    /// Rise of the lateral acceleration per second (m/s^2 per s; default 0.1, the quasi-steady
    /// bound; allowed (0, 1]).
    pub lateral_accel_rate_mps2_per_s: f64,
    /// The run ends once the distance of the CG from the circle passes this (m; default 2 m, about
    /// a lane's half width; allowed (0, 50]).
    pub max_path_error_m: f64,
    /// The run ends once |sideslip| passes this (degrees; default 15; allowed (0, 45]).
    pub max_sideslip_deg: f64,
    /// Look-ahead time of the pure-pursuit driver (s; default 1; allowed 0.1..=3).
    pub look_ahead_s: f64,
    /// Shortest look-ahead distance (m; default 4; allowed 0.5..=50).
    pub min_look_ahead_m: f64,
}

impl Default for SteadyCircle {
    fn default() -> Self {
        Self {
            radius_m: 40.0,
            direction: SteerDirection::Left,
            start_speed_kmh: 20.0,
            settle_s: 5.0,
            lateral_accel_rate_mps2_per_s: 0.1,
            max_path_error_m: 2.0,
            max_sideslip_deg: 15.0,
            look_ahead_s: 1.0,
            min_look_ahead_m: 4.0,
        }
    }
}

impl SteadyCircle {
    /// Target speed (km/h) at scene time `t_s`: the start speed through the launch and the settling
    /// time, then the speed whose lateral acceleration on the circle rises at the set rate.
    pub fn target_speed_kmh(&self, t_s: f64) -> f64 {
        let v0 = self.start_speed_kmh / 3.6;
        if t_s <= self.settle_s {
            return self.start_speed_kmh;
        }
        let a0 = v0 * v0 / self.radius_m;
        let a = a0 + self.lateral_accel_rate_mps2_per_s * (t_s - self.settle_s);
        (self.radius_m * a).sqrt() * 3.6
    }
}

/// ISO 7401:2011, lateral transient response, step steer input (clause 6.3): from straight running
/// at 80 km/h the steering wheel is turned as fast as possible to an angle that gives a steady
/// lateral acceleration of 4 m/s^2, and held there.
///
/// - Steer rate: the standard asks for a steering-wheel rate of 200..500 deg/s; 400 deg/s is
///   taken (the middle of the upper half: fast enough that the ramp, 0.06 s here, is short
///   against the yaw response, still a rate a test driver or a steering robot reaches).
/// - Amplitude: the orchestration finds the angle for 4 m/s^2; the default, 24 degrees at the
///   steering wheel (1.5 degrees at the road wheels at 16:1), gives 4.17 m/s^2 steady (peak
///   4.35) for the passive Rav-TVD car at 80 km/h (measured: `tvdsim run
///   scenes/maneuvers/step_steer.ron`). It was first estimated from the linear single-track
///   model with the understeer gradient that the paper's 1-degree circle (167.1 m at 60 km/h)
///   implies, 0.065 deg per m/s^2: 1.47 degrees at the road wheels, 23.4 at the wheel.
/// - Speed: the standard holds the throttle constant through the step (it does not hold the
///   speed); modelled as the drive torque the speed controller needed at the instant of the step,
///   held from then on (`throttle` = that torque over the torque limit).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct StepSteer {
    /// Speed before the step (km/h; ISO 7401: 80 km/h; allowed 10..=200).
    pub speed_kmh: f64,
    /// Scene time of the step's start (s; default 1 s of straight running at speed; >= 0).
    pub start_s: f64,
    /// Steering-wheel angle of the step (degrees; default 24; allowed (0, 720]).
    pub amplitude_deg: f64,
    /// Steering-wheel rate of the ramp (deg/s; ISO 7401: 200..500; default 400).
    pub steer_rate_degps: f64,
    /// Which way the step turns.
    pub direction: SteerDirection,
}

impl Default for StepSteer {
    fn default() -> Self {
        Self {
            speed_kmh: 80.0,
            start_s: 1.0,
            amplitude_deg: 24.0,
            steer_rate_degps: 400.0,
            direction: SteerDirection::Left,
        }
    }
}

impl StepSteer {
    /// Duration of the ramp (s), the same at any steering ratio (the rate is the steering wheel's).
    pub fn ramp_s(&self, _steering_ratio: f64) -> f64 {
        self.amplitude_deg / self.steer_rate_degps
    }

    /// Steering-wheel angle (degrees, positive left) at scene time `t_s`.
    pub fn steering_wheel_deg(&self, t_s: f64) -> f64 {
        let tau = t_s - self.start_s;
        let a = (self.steer_rate_degps * tau).clamp(0.0, self.amplitude_deg);
        self.direction.sign() * a
    }
}

/// FMVSS No. 126 S7.6 (and UN R140 Annex 3, 5.6), slowly increasing steer: at a constant 80 km/h
/// the steering wheel turns at 13.5 deg/s from straight ahead until the lateral acceleration is
/// about 0.5 g; A, the steering-wheel angle at 0.3 g (from a linear fit, S7.6.3), is what the
/// sine-with-dwell amplitudes are multiples of. The regulation holds the speed at 80 +/- 2 km/h
/// through the ramp, so the speed controller holds it here (no coast).
///
/// The ramp here goes on to `max_steering_wheel_deg` (a bound, not a stop at 0.5 g: finding the
/// angles is the analysis's job); the scene's `duration_s` ends the run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SlowlyIncreasingSteer {
    /// Speed held (km/h; FMVSS 126: 80; allowed 10..=200).
    pub speed_kmh: f64,
    /// Scene time the ramp starts (s; default 1; >= 0).
    pub start_s: f64,
    /// Steering-wheel rate (deg/s; FMVSS 126: 13.5; allowed (0, 100]).
    pub steer_rate_degps: f64,
    /// Where the ramp stops and holds (steering-wheel degrees; default 270, the regulation's
    /// largest sine-with-dwell amplitude, well past 0.5 g for a passenger car; allowed (0, 720]).
    pub max_steering_wheel_deg: f64,
    /// Which way the ramp turns (the regulation runs both; A is their mean).
    pub direction: SteerDirection,
}

impl Default for SlowlyIncreasingSteer {
    fn default() -> Self {
        Self {
            speed_kmh: 80.0,
            start_s: 1.0,
            steer_rate_degps: 13.5,
            max_steering_wheel_deg: 270.0,
            direction: SteerDirection::Left,
        }
    }
}

impl SlowlyIncreasingSteer {
    /// Duration of the ramp to its bound (s).
    pub fn ramp_s(&self) -> f64 {
        self.max_steering_wheel_deg / self.steer_rate_degps
    }

    /// Steering-wheel angle (degrees, positive left) at scene time `t_s`.
    pub fn steering_wheel_deg(&self, t_s: f64) -> f64 {
        let tau = t_s - self.start_s;
        let a = (self.steer_rate_degps * tau).clamp(0.0, self.max_steering_wheel_deg);
        self.direction.sign() * a
    }
}

/// FMVSS No. 126 S7.9 (and UN R140 Annex 3, 5.9), sine with dwell: from 80 km/h the throttle is
/// released and the steering wheel follows one period of a 0.7 Hz sine, held (the dwell, 500 ms)
/// at its second peak: `A sin(2 pi f tau)` up to the second peak at `tau = 3/(4f)`, that peak
/// held for `dwell_s`, then the sine's last quarter back to zero, the completion of steer (COS)
/// at `tau = 1/f + dwell_s` (1.93 s). The yaw-rate ratios are read 1.00 s and 1.75 s after COS,
/// so the run must last at least 1.75 s past it (validated).
///
/// Throttle: the regulation has the driver release the throttle at the beginning of steer
/// (engine idle, coasting, S7.9.2 "within 2 seconds"); modelled as zero drive torque from the
/// beginning of steer (`throttle = 0`: no engine braking, the coast the regulation means). Before
/// it the speed controller holds `speed_kmh`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SineWithDwell {
    /// Entry speed (km/h; FMVSS 126: 80 +/- 2; allowed 10..=200).
    pub speed_kmh: f64,
    /// Beginning of steer, BOS (s scene time; default 1; >= 0).
    pub start_s: f64,
    /// Sine frequency (Hz; FMVSS 126: 0.7; allowed (0, 5]).
    pub frequency_hz: f64,
    /// Hold at the second peak (s; FMVSS 126: 0.5; allowed 0..=5).
    pub dwell_s: f64,
    /// Steering-wheel amplitude (degrees; the regulation runs 1.5 A upward in steps of 0.5 A to
    /// 6.5 A or 270 degrees; default 180, an example; allowed (0, 720]).
    pub amplitude_deg: f64,
    /// Left: the first half-wave to the left.
    pub direction: SteerDirection,
}

impl Default for SineWithDwell {
    fn default() -> Self {
        Self {
            speed_kmh: 80.0,
            start_s: 1.0,
            frequency_hz: 0.7,
            dwell_s: 0.5,
            amplitude_deg: 180.0,
            direction: SteerDirection::Left,
        }
    }
}

impl SineWithDwell {
    /// Completion of steer, COS (s, scene time).
    pub fn completion_of_steer_s(&self) -> f64 {
        self.start_s + 1.0 / self.frequency_hz + self.dwell_s
    }

    /// Steering-wheel angle (degrees, positive left) at scene time `t_s`.
    pub fn steering_wheel_deg(&self, t_s: f64) -> f64 {
        let tau = t_s - self.start_s;
        let f = self.frequency_hz;
        let second_peak = 0.75 / f;
        let phase_tau = if tau <= 0.0 {
            return 0.0;
        } else if tau < second_peak {
            tau
        } else if tau < second_peak + self.dwell_s {
            second_peak
        } else if tau < 1.0 / f + self.dwell_s {
            tau - self.dwell_s
        } else {
            return 0.0;
        };
        self.direction.sign()
            * self.amplitude_deg
            * (2.0 * std::f64::consts::PI * f * phase_tau).sin()
    }
}

/// ISO 3888-2:2011, severe lane-change manoeuvre, part 2: obstacle avoidance. The car runs down an
/// entry lane, swerves left into a side lane and back into an exit lane, all marked by cones; the
/// throttle is released at the entry gate (the end of lane 1's entry, clause 8.2: the car passes
/// the course with the throttle released), and the highest entry speed with no cone down is the
/// result. The lane widths follow the standard's Table 1 from the vehicle width W (see
/// [`Course`](crate::scene::Course)); the driver is a pure-pursuit path follower on the
/// lanes' centre line.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DoubleLaneChange {
    /// Speed at the entry gate (km/h; the standard's test speed is the variable stepped upward;
    /// default 60; allowed 10..=200).
    pub entry_speed_kmh: f64,
    /// Straight run from the start point to the entry gate (m; default 250 m, enough to reach
    /// 120 km/h from rest with this car's torque limit and settle; allowed 20..=5000).
    pub approach_m: f64,
    /// Look-ahead time of the pure-pursuit driver (s; default 0.6; allowed 0.1..=3): the
    /// look-ahead distance is this times the speed, at least `min_look_ahead_m`. The default and
    /// `path_lead_m` were chosen together as the pair, of look-ahead 0.4..0.8 s and lead 0..5 m,
    /// with the highest clean entry speed for the passive Rav-TVD car (clean at 40, 45 and
    /// 50 km/h, cones down from 55 km/h; a shorter look-ahead overshoots the side lane, a longer
    /// one cuts into lane 1's and lane 3's inner cones).
    pub look_ahead_s: f64,
    /// Shortest look-ahead distance (m; default 4; allowed 0.5..=50).
    pub min_look_ahead_m: f64,
    /// How far the driver's centre line reaches into the lanes on either side of each gap (m;
    /// default 2, chosen with `look_ahead_s`; 0: the swerves lie in the gaps; allowed 0..=5): a
    /// driver who uses the lanes'
    /// length starts to swerve before the gap and settles after it.
    pub path_lead_m: f64,
}

impl Default for DoubleLaneChange {
    fn default() -> Self {
        Self {
            entry_speed_kmh: 60.0,
            approach_m: 250.0,
            look_ahead_s: 0.6,
            min_look_ahead_m: 4.0,
            path_lead_m: 2.0,
        }
    }
}

/// Acceleration of a maneuver kind's launch from rest (m/s^2). Every standard here starts from
/// steady driving at speed and says nothing of how the car got there, so the launch must not
/// matter: 1.5 m/s^2 (0.15 g) is what the rear-driven car carries on a wet road with margin (its
/// rear axle's share of the weight, 44 %, times a wet road's friction, about 0.7 of dry's 1.1, is
/// 3.3 m/s^2), where the full drive torque of the speed controller spins it (measured: the open
/// differential on `wet` spun at t = -1.6 s with an 80 km/h target from rest).
pub const LAUNCH_ACCEL_MPS2: f64 = 1.5;

/// Time at the entry speed before t = 0 (s): a few yaw and pitch time constants, so the
/// measured part starts from a steady state.
pub const LAUNCH_SETTLE_S: f64 = 2.0;

/// The target speed of a kind's launch at scene time `t_s` (km/h): from rest at `-launch_s`
/// rising at [`LAUNCH_ACCEL_MPS2`] to `entry_kmh`, and held there.
pub fn launch_speed_kmh(entry_kmh: f64, launch_s: f64, t_s: f64) -> f64 {
    (LAUNCH_ACCEL_MPS2 * 3.6 * (t_s + launch_s)).clamp(0.0, entry_kmh)
}

/// The shortest launch that reaches `entry_kmh` [`LAUNCH_SETTLE_S`] before t = 0 (s).
pub fn min_launch_s(entry_kmh: f64) -> f64 {
    entry_kmh / 3.6 / LAUNCH_ACCEL_MPS2 + LAUNCH_SETTLE_S
}

/// How far the launch carries the car by t = 0 (m), if it follows its target speed exactly: the
/// ramp from rest at [`LAUNCH_ACCEL_MPS2`], then the entry speed for the rest of `launch_s`.
pub fn launch_distance_m(entry_kmh: f64, launch_s: f64) -> f64 {
    let v = entry_kmh / 3.6;
    let ramp_s = (v / LAUNCH_ACCEL_MPS2).min(launch_s);
    0.5 * LAUNCH_ACCEL_MPS2 * ramp_s * ramp_s + v * (launch_s - ramp_s)
}
