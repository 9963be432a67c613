//! The scene's `control` field: whether the yaw-rate controller runs, its target understeer
//! gradient, and its gains and limits, each with its default and physical range.

use serde::{Deserialize, Serialize};

use crate::driveline::FrictionLaw;

/// Whether the closed-loop yaw controller drives the actuators.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum ControlMode {
    /// No controller: the maneuver's actuator schedules (or the driver) set the forces.
    #[default]
    Off,
    /// The yaw-rate controller ([`super::YawController`]) sets the actuator forces every tick,
    /// overriding the command's own.
    YawRate,
}

/// The yaw-rate controller's setup (the scene's `control` field). Every field has a default, so a
/// scene writes only `control: (mode: YawRate)` to switch it on.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ControlSpec {
    /// Off (default) or YawRate.
    pub mode: ControlMode,
    /// Target understeer gradient K_us of the reference (deg/g, positive = understeer; range
    /// 0..=10 deg/g: passenger cars measure about 1-6 deg/g in ISO 4138 (Gillespie, *Fundamentals
    /// of Vehicle Dynamics*, SAE 1992, ch. 6); 0 asks for neutral steer. An oversteering target is
    /// refused: its reference v delta / (L + K v^2) has a pole at the critical speed
    /// sqrt(-L / K), about 97 km/h already at -2 deg/g on this wheelbase). `None`: the passive car's own, measured by the
    /// steady-circle maneuver (`analysis::resolve_control` fills it in); left unresolved, the
    /// controller uses the gradient of the car's linear single-track model (its cornering
    /// stiffnesses at the static loads), see [`super::SingleTrack::understeer_gradient_rad_per_mps2`].
    pub understeer_gradient_deg_per_g: Option<f64>,
    /// Time constant of the first-order shaping of the reference (s; default 0.10 s, range
    /// 0..=1 s, 0 = unshaped). A car's own yaw response to a steer step has a time constant of
    /// about 0.1-0.3 s (ISO 7401 response times of passenger cars), so 0.10 s asks for a response
    /// a little quicker than the passive car's without demanding an instant one.
    pub reference_time_constant_s: f64,
    /// The share of the grip limit mu g / v the reference may ask for (default 0.85, range
    /// (0, 1]): a steady yaw rate r at speed v needs a lateral acceleration v r <= mu g; below 1 it
    /// keeps a margin for the tires' longitudinal force and for load transfer (ESC practice,
    /// Rajamani, Vehicle Dynamics and Control, 2nd ed., ch. 8, bounds the target at 0.85 mu g).
    pub grip_fraction: f64,
    /// Weight of the steady-state yaw-moment feedforward (dimensionless, default 1.0, range 0..=1;
    /// 0 = feedback only).
    pub feedforward_gain: f64,
    /// Proportional gain as a dimensionless loop gain (default 3.0, range 0..=20): the yaw moment
    /// per rad/s of yaw-rate error is `kp` times the inverse of the single-track model's steady
    /// yaw-rate gain per N m at the current speed ([`super::SingleTrack::moment_per_yaw_rate`]),
    /// so the loop gain stays the same at every speed (gain scheduling by plant inversion).
    pub kp: f64,
    /// Integral gain (1/s, default 10, range 0..=100), scheduled on speed like `kp`.
    pub ki_per_s: f64,
    /// Below this speed both feedback gains shrink in proportion to the speed (m/s; default
    /// 15 m/s, range 1..=60). Why: the tires build their side force over a relaxation length
    /// sigma (about 0.3-0.6 m for a passenger tire: Pacejka, *Tyre and Vehicle Dynamics*, 2nd ed.,
    /// ch. 7), a lag of sigma / v that grows as the car slows, so a loop gain held constant down
    /// to walking pace loses its phase margin: with 3.0 the Rav-TVD's brake cycled at about
    /// 25 Hz between 18 and 25 km/h. Scaling the loop gain with v keeps the crossover below the
    /// tire lag's corner frequency v / sigma.
    pub full_gain_speed_mps: f64,
    /// Largest press-on force the controller commands per actuator (N; default 7200 N, the
    /// paper's Appendix Table A1 maximum; range (0, 50000] N, the scene's actuator schedule range).
    pub max_actuator_force_n: f64,
    /// Below this speed the controller commands nothing and resets its integrator (m/s; default
    /// 5 m/s, range 0.5..=30): the reference v delta / L and the scheduled gains lose meaning as v
    /// goes to 0 (a parking car has no yaw-rate target).
    pub min_speed_mps: f64,
}

impl Default for ControlSpec {
    fn default() -> Self {
        Self {
            mode: ControlMode::Off,
            understeer_gradient_deg_per_g: None,
            reference_time_constant_s: 0.10,
            grip_fraction: 0.85,
            feedforward_gain: 1.0,
            kp: 3.0,
            ki_per_s: 10.0,
            full_gain_speed_mps: 15.0,
            max_actuator_force_n: FrictionLaw::PAPER_MAX_FORCE_N,
            min_speed_mps: 5.0,
        }
    }
}

/// A field of [`ControlSpec`] out of its range: the field's name (below `control.`), its value and
/// what is allowed.
#[derive(Debug, Clone, PartialEq)]
pub struct ControlSpecError {
    /// The field's name, e.g. `kp`.
    pub field: &'static str,
    /// The value given.
    pub value: f64,
    /// What is allowed.
    pub allowed: &'static str,
}

impl ControlSpec {
    /// Whether the controller is on.
    pub fn is_on(&self) -> bool {
        self.mode == ControlMode::YawRate
    }

    /// Checks every number against its documented range; the first problem found.
    pub fn validate(&self) -> Result<(), ControlSpecError> {
        let checks: [(&'static str, f64, bool, &'static str); 9] = [
            (
                "understeer_gradient_deg_per_g",
                self.understeer_gradient_deg_per_g.unwrap_or(0.0),
                (0.0..=10.0).contains(&self.understeer_gradient_deg_per_g.unwrap_or(0.0)),
                "0 <= understeer_gradient_deg_per_g <= 10 deg/g, or None (the passive car's own)",
            ),
            (
                "reference_time_constant_s",
                self.reference_time_constant_s,
                (0.0..=1.0).contains(&self.reference_time_constant_s),
                "0 <= reference_time_constant_s <= 1 s (0: unshaped)",
            ),
            (
                "grip_fraction",
                self.grip_fraction,
                self.grip_fraction > 0.0 && self.grip_fraction <= 1.0,
                "0 < grip_fraction <= 1 (the share of mu g / v the reference may ask for)",
            ),
            (
                "feedforward_gain",
                self.feedforward_gain,
                (0.0..=1.0).contains(&self.feedforward_gain),
                "0 <= feedforward_gain <= 1",
            ),
            (
                "kp",
                self.kp,
                (0.0..=20.0).contains(&self.kp),
                "0 <= kp <= 20 (a dimensionless loop gain)",
            ),
            (
                "ki_per_s",
                self.ki_per_s,
                (0.0..=100.0).contains(&self.ki_per_s),
                "0 <= ki_per_s <= 100 1/s",
            ),
            (
                "full_gain_speed_mps",
                self.full_gain_speed_mps,
                (1.0..=60.0).contains(&self.full_gain_speed_mps),
                "1 <= full_gain_speed_mps <= 60 m/s",
            ),
            (
                "max_actuator_force_n",
                self.max_actuator_force_n,
                self.max_actuator_force_n > 0.0 && self.max_actuator_force_n <= 50_000.0,
                "0 < max_actuator_force_n <= 50000 N",
            ),
            (
                "min_speed_mps",
                self.min_speed_mps,
                (0.5..=30.0).contains(&self.min_speed_mps),
                "0.5 <= min_speed_mps <= 30 m/s",
            ),
        ];
        for (field, value, ok, allowed) in checks {
            if !(ok && value.is_finite()) {
                return Err(ControlSpecError {
                    field,
                    value,
                    allowed,
                });
            }
        }
        Ok(())
    }
}
