//! One telemetry sample per tick, taken once after the physics step; the CSV writer, the plots, the
//! lever panel and the recorder all read it.

use bevy::math::DVec3;
use bevy::prelude::*;
use bevy_rapier3d::prelude::{RapierConfiguration, Velocity};
use serde::Serialize;

use super::maneuver::ManeuverTrace;
use super::settings::{SimClock, SimSettings, StopAtTick};
use super::stop::{DrivelineFlags, SimStatus, decide_stop};
use crate::driveline::SlipState;
use crate::vehicle::{Car, DriveCommand, bevy_to_iso};

/// One wheel after a tick; tire quantities in the wheel frame (ISO: x along the wheel's heading,
/// y to its left).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct WheelSample {
    /// Spin speed (rad/s, positive rolling forward).
    pub omega_radps: f64,
    /// Longitudinal slip (the tire state's transient value, dimensionless).
    pub kappa: f64,
    /// Slip angle (degrees).
    pub alpha_deg: f64,
    /// Longitudinal tire force (N, positive drives).
    pub fx_n: f64,
    /// Lateral tire force (N, positive pushes left).
    pub fy_n: f64,
    /// Normal load (N).
    pub fz_n: f64,
    /// Inclination to the ground in the tire's own frame (degrees; ISO, positive with the top
    /// leaning to the tire's right, a right-hand tire mirrored), as fed to the Magic Formula.
    pub camber_deg: f64,
    /// Loaded radius, wheel centre to ground (m).
    pub loaded_radius_m: f64,
    /// The road's friction scale under the wheel (1 on dry asphalt; see `vehicle::SurfaceSpec`).
    pub mu_scale: f64,
}

/// One actuator (brake or clutch) after a tick.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct ActuatorSample {
    /// Press-on force commanded (N).
    pub force_n: f64,
    /// Friction torque it carried (N m).
    pub torque_nm: f64,
    /// Open, stuck or slipping.
    pub state: SlipState,
    /// Slip power (W): friction torque times relative speed at mid-step, the heat the element
    /// makes; >= 0 (0 when open or stuck through the whole step).
    pub slip_power_w: f64,
}

/// The car's state after one tick. World frame: x forward at the start, y to the left (ISO).
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Sample {
    /// Scene time at the end of the tick (s, 0 = start of the measured part).
    pub t_s: f64,
    /// CG position, forward of the start (m).
    pub x_m: f64,
    /// CG position, left of the start (m).
    pub y_m: f64,
    /// Unwrapped heading (degrees, positive = turned left).
    pub heading_deg: f64,
    /// Speed of the CG (km/h).
    pub speed_kmh: f64,
    /// Yaw rate (degrees/s, positive turning left).
    pub yaw_rate_degps: f64,
    /// Acceleration along the body's left axis (m/s^2, positive to the left).
    pub lateral_accel_mps2: f64,
    /// Body sideslip angle at the CG (degrees; 0 below 0.5 m/s).
    pub sideslip_deg: f64,
    /// Roll angle (degrees, positive = left side up).
    pub roll_deg: f64,
    /// Body up-axis vertical component (1 upright, < 0 upside down).
    pub up_z: f64,
    /// Drive torque at the propshaft this tick (N m).
    pub drive_torque_nm: f64,
    /// The tick's command.
    pub command: DriveCommand,
    /// The four wheels in corner order (fl, fr, rl = W1, rr = W2).
    pub wheels: [WheelSample; 4],
    /// Actuator 1 and 2 (zero for SA and OD).
    pub actuators: [ActuatorSample; 2],
    /// Every driveline shaft's speed (rad/s), in network order.
    pub shafts_radps: Vec<f64>,
    /// The yaw controller's reference yaw rate (degrees/s, positive turning left; 0 when off).
    pub yaw_rate_ref_degps: f64,
    /// The yaw controller's desired yaw moment (N m, positive turning left; 0 when off).
    pub yaw_moment_demand_nm: f64,
}

impl Sample {
    /// Whether every body, wheel and shaft quantity is finite (a run that is not stops as
    /// diverged).
    pub fn is_finite(&self) -> bool {
        // Plain loops: the same test as a chain of iterators, at a third of its instructions
        // (it runs once per car and tick).
        let body = [
            self.x_m,
            self.y_m,
            self.heading_deg,
            self.speed_kmh,
            self.yaw_rate_degps,
            self.lateral_accel_mps2,
        ];
        body.iter().all(|x| x.is_finite())
            && self.wheels.iter().all(|w| {
                [w.fx_n, w.fy_n, w.fz_n, w.omega_radps]
                    .iter()
                    .all(|x| x.is_finite())
            })
            && self.shafts_radps.iter().all(|x| x.is_finite())
    }
}

/// Builds the sample from the car after the step into `s`, whose shaft-speed vector is reused:
/// the tick's sample costs no allocation (a fresh `Sample` a tick was a malloc and a free per car
/// and tick). Every field of `s` is overwritten. `prev` supplies the previous velocity (for the
/// lateral acceleration) and heading (for unwrapping). Returns the body's velocity.
#[allow(clippy::too_many_arguments)]
pub fn sample_car(
    s: &mut Sample,
    t_s: f64,
    dt_s: f64,
    car: &Car,
    tf: &Transform,
    vel: &Velocity,
    command: &DriveCommand,
    prev: Option<(&Sample, DVec3)>,
) -> DVec3 {
    let rot = tf.rotation.as_dquat();
    let fwd = rot * DVec3::X;
    let up = rot * DVec3::Y;
    let left = rot * DVec3::NEG_Z;
    let v = vel.linear.as_dvec3();
    let pos = bevy_to_iso(tf.translation.as_dvec3());
    let f_iso = bevy_to_iso(fwd);
    let raw_heading = f_iso[1].atan2(f_iso[0]).to_degrees();
    let heading_deg = match prev {
        Some((p, _)) => {
            let mut d = raw_heading - p.heading_deg.rem_euclid(360.0);
            d = (d + 180.0).rem_euclid(360.0) - 180.0;
            p.heading_deg + d
        }
        None => raw_heading,
    };
    let lateral_accel = prev.map_or(0.0, |(_, v_prev)| ((v - v_prev) / dt_s).dot(left));
    let v_fwd = v.dot(fwd);
    let v_left = v.dot(left);
    let sideslip = if v.length() > 0.5 {
        v_left.atan2(v_fwd).to_degrees()
    } else {
        0.0
    };
    let wheels = std::array::from_fn(|k| {
        let w = &car.wheels[k];
        WheelSample {
            omega_radps: car.wheel_speed_radps(k),
            kappa: w.forces.kappa,
            alpha_deg: w.forces.alpha_rad.to_degrees(),
            fx_n: w.forces.fx_n,
            fy_n: w.forces.fy_n,
            fz_n: w.normal_load_n,
            camber_deg: w.camber_rad.to_degrees(),
            loaded_radius_m: w.loaded_radius_m,
            mu_scale: w.surface_mu_scale,
        }
    });
    let actuators = std::array::from_fn(|a| match car.driveline.actuator(a) {
        Some(f) => ActuatorSample {
            force_n: f.force_n,
            torque_nm: f.torque_nm,
            state: f.state,
            slip_power_w: actuator_slip_power_w(car, a),
        },
        None => ActuatorSample::default(),
    });
    s.t_s = t_s;
    s.x_m = pos[0];
    s.y_m = pos[1];
    s.heading_deg = heading_deg;
    s.speed_kmh = v.length() * 3.6;
    s.yaw_rate_degps = vel.angular.as_dvec3().dot(DVec3::Y).to_degrees();
    s.lateral_accel_mps2 = lateral_accel;
    s.sideslip_deg = sideslip;
    s.roll_deg = left.y.atan2(up.y).to_degrees();
    s.up_z = up.y;
    s.drive_torque_nm = car.drive_torque_nm;
    s.command = *command;
    s.wheels = wheels;
    s.actuators = actuators;
    s.shafts_radps.clear();
    s.shafts_radps
        .extend_from_slice(&car.driveline.speeds_radps);
    s.yaw_rate_ref_degps = car.yaw_control.state.yaw_rate_ref_radps.to_degrees();
    s.yaw_moment_demand_nm = car.yaw_control.state.moment_demand_nm;
    v
}

/// Slip power of actuator `index` in the car's last driveline step (W; 0 if there is none).
fn actuator_slip_power_w(car: &Car, index: usize) -> f64 {
    let d = &car.driveline;
    d.actuators
        .get(index)
        .and_then(|a| d.last_step.friction_power_w.get(a.friction))
        .copied()
        .unwrap_or(0.0)
}

/// Kinetic energy of the driveline's shafts, `sum 1/2 I w^2` (J).
fn driveline_kinetic_energy_j(car: &Car) -> f64 {
    let d = &car.driveline;
    d.network
        .shafts
        .iter()
        .zip(&d.speeds_radps)
        .map(|(s, w)| 0.5 * s.inertia_kgm2 * w * w)
        .sum()
}

/// The driveline's energy over the measured part of the run (from t = 0), summed tick by tick
/// from the driveline's step reports (each power at mid-step speeds, times the step).
///
/// Balance (the driveline's power balance, `StepReport::power_residual_w`, integrated): the drive
/// energy in equals the work the wheel shafts do on the tires (tire torque and rolling
/// resistance) plus the actuators' slip heat plus the change of the shafts' kinetic energy.
#[derive(Debug, Clone, Default, PartialEq, Serialize, serde::Deserialize)]
pub struct EnergyTally {
    /// Measured time the tally covers (s).
    pub measured_s: f64,
    /// Drive torque times propshaft speed, integrated (J).
    pub drive_in_j: f64,
    /// Work the four wheel shafts delivered to their tires, integrated (J; positive when driving).
    pub tire_work_j: f64,
    /// Each actuator's slip heat (J), actuator 1 and 2.
    pub slip_energy_j: [f64; 2],
    /// Each actuator's largest slip power over the tally (W).
    pub peak_slip_power_w: [f64; 2],
    /// Driveline kinetic energy at t = 0 (J); `None` before the measured part starts.
    pub kinetic_energy_start_j: Option<f64>,
    /// Driveline kinetic energy at the last tallied tick (J).
    pub kinetic_energy_end_j: f64,
}

impl EnergyTally {
    /// Adds one tick of `dt_s` that ended at scene time `t_s`: the tally starts at the tick that
    /// ends at t = 0 (its kinetic energy) and sums every later one.
    fn add_tick(&mut self, car: &Car, t_s: f64, dt_s: f64) {
        let ke = driveline_kinetic_energy_j(car);
        if self.kinetic_energy_start_j.is_none() {
            if t_s >= -0.5 * dt_s {
                self.kinetic_energy_start_j = Some(ke);
                self.kinetic_energy_end_j = ke;
            }
            return;
        }
        let step = &car.driveline.last_step;
        let power = |shaft: usize| step.shaft_power_w.get(shaft).copied().unwrap_or(0.0);
        self.measured_s += dt_s;
        self.drive_in_j += power(car.driveline.drive.0) * dt_s;
        self.tire_work_j -= car.wheel_shafts.iter().map(|s| power(s.0)).sum::<f64>() * dt_s;
        for a in 0..2 {
            let p = actuator_slip_power_w(car, a);
            self.slip_energy_j[a] += p * dt_s;
            self.peak_slip_power_w[a] = self.peak_slip_power_w[a].max(p);
        }
        self.kinetic_energy_end_j = ke;
    }

    /// Mean slip power of actuator `index` over the tally (W; 0 for an empty tally).
    pub fn mean_slip_power_w(&self, index: usize) -> f64 {
        if self.measured_s > 0.0 {
            self.slip_energy_j[index] / self.measured_s
        } else {
            0.0
        }
    }

    /// Change of the driveline's kinetic energy over the tally (J).
    pub fn kinetic_energy_change_j(&self) -> f64 {
        self.kinetic_energy_start_j
            .map_or(0.0, |k0| self.kinetic_energy_end_j - k0)
    }

    /// Drive energy in minus (tire work + slip heat + kinetic energy change), J: zero up to
    /// rounding when the driveline's power balances.
    pub fn balance_residual_j(&self) -> f64 {
        self.drive_in_j
            - self.tire_work_j
            - self.slip_energy_j.iter().sum::<f64>()
            - self.kinetic_energy_change_j()
    }
}

/// The most history samples [`Telemetry::for_run`] reserves room for (about 40 MB at ~600 bytes a
/// sample; only the pages the run writes are ever touched): a longer run grows its history as
/// before.
const HISTORY_RESERVE_MAX: usize = 1 << 16;

/// The telemetry of the run: the latest sample every tick, a history at the scene's sample rate.
#[derive(Resource, Debug, Clone, Default)]
pub struct Telemetry {
    /// This tick's sample (the last finite one).
    pub latest: Option<Sample>,
    /// The body's velocity at `latest` (Bevy world axes), for the next lateral acceleration.
    pub latest_velocity: DVec3,
    /// Samples at the scene's `output.sample_every_s`, and the first tick's.
    pub history: Vec<Sample>,
    /// Driveline shaft names, in the order of `Sample::shafts_radps`.
    pub shaft_names: Vec<String>,
    /// (t, y) at the scene's requested times.
    pub y_at: Vec<(f64, Option<f64>)>,
    /// Heading at t = 0 (degrees), the reference of `stop_after_turn_deg`.
    pub heading_at_zero_deg: Option<f64>,
    /// The driveline's energy over the measured part.
    pub energy: EnergyTally,
    /// The two actuators' names, as the CSV's columns ("a1" / "a2" when there are none).
    pub actuator_names: [String; 2],
    /// The maneuver kind's course, path and what it has seen (empty for the schedules).
    pub maneuver: ManeuverTrace,
    /// The sample being taken this tick, swapped with `latest` when it is finite: the two
    /// buffers trade places each tick, so sampling allocates nothing.
    scratch: Sample,
}

impl Telemetry {
    /// Empty telemetry for a run of this scene with this car.
    pub fn for_run(settings: &SimSettings, car: &Car) -> Self {
        // Room for the whole run's history up front (up to a cap), so it is never copied to a
        // larger buffer as it grows: that copy was a tenth of a batch's memcpy.
        let history_len = settings.total_ticks / settings.sample_every_ticks.max(1) + 2;
        let history_len = usize::try_from(history_len)
            .map_or(HISTORY_RESERVE_MAX, |n| n.min(HISTORY_RESERVE_MAX));
        Self {
            history: Vec::with_capacity(history_len),
            shaft_names: car
                .driveline
                .shaft_names()
                .iter()
                .map(|s| s.to_string())
                .collect(),
            y_at: settings
                .scene
                .output
                .y_at_s
                .iter()
                .map(|&t| (t, None))
                .collect(),
            actuator_names: std::array::from_fn(|a| {
                car.driveline
                    .actuators
                    .get(a)
                    .map_or_else(|| format!("a{}", a + 1), |x| x.name.clone())
            }),
            maneuver: ManeuverTrace::for_run(&settings.scene, car),
            ..default()
        }
    }
}

/// Advances the clock, takes this tick's sample and decides whether the run is over; systems
/// comparing or logging samples join [`super::SimSystems::Sampled`], after it.
#[allow(clippy::too_many_arguments)]
pub(super) fn take_sample(
    settings: Res<SimSettings>,
    mut clock: ResMut<SimClock>,
    mut status: ResMut<SimStatus>,
    mut telemetry: ResMut<Telemetry>,
    command: Res<DriveCommand>,
    stop_at: Res<StopAtTick>,
    cars: Query<(&Car, &Transform, &Velocity)>,
    mut rapier_config: Query<&mut RapierConfiguration>,
) {
    let Ok((car, tf, vel)) = cars.single() else {
        return;
    };
    let run = RunState {
        settings: &settings,
        clock: &mut clock,
        status: &mut status,
        telemetry: &mut telemetry,
        stop_at: *stop_at,
    };
    if sample_tick(run, &command, car, tf, vel) {
        for mut c in &mut rapier_config {
            c.physics_pipeline_active = false;
        }
    }
}

/// One run's state as the tick's sample works on it: the app's resources for the single-car app,
/// a car's own slot in a batch ([`super::batch`]); the same arithmetic either way.
pub(super) struct RunState<'a> {
    pub settings: &'a SimSettings,
    pub clock: &'a mut SimClock,
    pub status: &'a mut SimStatus,
    pub telemetry: &'a mut Telemetry,
    pub stop_at: StopAtTick,
}

/// Advances the run's clock, takes this tick's sample of `car` into its telemetry and decides
/// whether the run is over (then `status.finished` is set and this returns true).
pub(super) fn sample_tick(
    run: RunState<'_>,
    command: &DriveCommand,
    car: &Car,
    tf: &Transform,
    vel: &Velocity,
) -> bool {
    let RunState {
        settings,
        clock,
        status,
        telemetry,
        stop_at,
    } = run;
    clock.tick += 1;
    let t = settings.time_at(clock.tick);
    let dt = settings.dt_s();
    let Telemetry {
        latest,
        latest_velocity,
        scratch,
        ..
    } = telemetry;
    let prev = latest.as_ref().map(|s| (s, *latest_velocity));
    let v = sample_car(scratch, t, dt, car, tf, vel, command, prev);
    let sample = &telemetry.scratch;
    let finite = sample.is_finite() && !car.non_finite_force;
    if finite {
        if clock.tick.is_multiple_of(settings.sample_every_ticks) || clock.tick == 1 {
            telemetry.history.push(sample.clone());
        }
        for (t_req, y) in telemetry.y_at.iter_mut() {
            if (t - *t_req).abs() < 0.5 * dt {
                *y = Some(sample.y_m);
            }
        }
        if telemetry.heading_at_zero_deg.is_none() && t >= -0.5 * dt {
            telemetry.heading_at_zero_deg = Some(sample.heading_deg);
        }
        telemetry.energy.add_tick(car, t, dt);
        telemetry.maneuver.observe(&settings.scene, sample);
    }
    let step = &car.driveline.last_step;
    let flags = DrivelineFlags {
        unsettled: step.unsettled,
        solve_failed: step.solve_failed,
    };
    let stop = decide_stop(
        settings,
        status,
        telemetry,
        &telemetry.scratch,
        t,
        finite,
        flags,
    )
    .or_else(|| {
        stop_at
            .0
            .is_some_and(|end| clock.tick >= end)
            .then(|| "reached the end of the recording".to_string())
    });
    if finite {
        // The new sample becomes the latest; the old latest's buffers take the next sample.
        match &mut telemetry.latest {
            Some(latest) => std::mem::swap(latest, &mut telemetry.scratch),
            None => telemetry.latest = Some(telemetry.scratch.clone()),
        }
        telemetry.latest_velocity = v;
    }
    match stop {
        Some(reason) => {
            status.finished = true;
            status.stop_reason = reason;
            true
        }
        None => false,
    }
}
