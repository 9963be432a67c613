//! Run metrics from the telemetry: radius of curvature (circle fit and speed / yaw rate over the
//! steady part), peak lateral acceleration, and the outcome.

use super::circle_fit::fit_circle;
use super::summary::{ConeDown, DrivelineEnergy, ManeuverSummary, RunSummary, SolverHealth};
use crate::scene::{Outcome, Scene};
use crate::sim::{SPIN_SIDESLIP_DEG, Sample, SimStatus, Telemetry};

/// A trajectory that turns less than this over its steady part is straight (degrees).
pub const STRAIGHT_TURN_DEG: f64 = 0.5;
/// Circle fits beyond this radius are treated as straight (m).
pub const MAX_RADIUS_M: f64 = 100_000.0;

/// The steady part: from `steady_from_s`, or the last half of the measured run.
pub fn steady_part<'a>(scene: &Scene, history: &'a [Sample]) -> &'a [Sample] {
    let end = history.last().map_or(0.0, |s| s.t_s);
    let from = scene.output.steady_from_s.unwrap_or(0.5 * end.max(0.0));
    let k = history.partition_point(|s| s.t_s < from);
    &history[k..]
}

/// Two estimates of the radius of curvature of a steady part of a run.
pub struct Radii {
    /// Least-squares circle through the trajectory (m); `None` when the part is straight.
    pub circle_fit_m: Option<f64>,
    /// Mean speed over mean yaw rate (m); `None` when the part is straight.
    pub speed_over_yaw_m: Option<f64>,
    /// Heading change over the part (degrees).
    pub arc_deg: f64,
}

/// The radii of a steady part: straight (both `None`) when it turns less than
/// [`STRAIGHT_TURN_DEG`] or has fewer than 3 samples.
pub fn radii(steady: &[Sample]) -> Radii {
    let arc_deg = match (steady.first(), steady.last()) {
        (Some(a), Some(b)) => (b.heading_deg - a.heading_deg).abs(),
        _ => 0.0,
    };
    if arc_deg < STRAIGHT_TURN_DEG || steady.len() < 3 {
        return Radii {
            circle_fit_m: None,
            speed_over_yaw_m: None,
            arc_deg,
        };
    }
    let points: Vec<(f64, f64)> = steady.iter().map(|s| (s.x_m, s.y_m)).collect();
    let circle_fit_m = fit_circle(&points, MAX_RADIUS_M).map(|c| c.radius);
    let n = steady.len() as f64;
    let mean_speed = steady.iter().map(|s| s.speed_kmh / 3.6).sum::<f64>() / n;
    let mean_yaw = steady
        .iter()
        .map(|s| s.yaw_rate_degps.to_radians())
        .sum::<f64>()
        / n;
    let speed_over_yaw_m = (mean_yaw.abs() > 1e-9)
        .then(|| mean_speed / mean_yaw.abs())
        .filter(|r| *r < MAX_RADIUS_M);
    Radii {
        circle_fit_m,
        speed_over_yaw_m,
        arc_deg,
    }
}

/// Assembles the summary once the run is over.
pub fn summarize(
    scene: &Scene,
    driveline: &str,
    telemetry: &Telemetry,
    status: &SimStatus,
    wall_time_s: f64,
    stepping: Option<(f64, f64)>,
) -> RunSummary {
    let history = &telemetry.history;
    let last = telemetry.latest.clone().unwrap_or_default();
    let measured = history.iter().filter(|s| s.t_s >= 0.0);
    let peak_lat = measured
        .map(|s| s.lateral_accel_mps2.abs())
        .fold(0.0, f64::max);
    let r = radii(steady_part(scene, history));
    let (outcome, reason) = if let Some(t) = status.solve_failed_at_s {
        (
            Outcome::Diverged,
            format!("the driveline solve failed at t = {t:.3} s"),
        )
    } else if let Some(t) = status.diverged_at_s {
        (
            Outcome::Diverged,
            format!("the state went non-finite at t = {t:.3} s"),
        )
    } else if let Some(t) = status.rollover_at_s {
        (
            Outcome::Rollover,
            format!("the body turned upside down at t = {t:.2} s"),
        )
    } else if let Some(t) = status.spin_at_s {
        (
            Outcome::Spin,
            format!("sideslip exceeded {SPIN_SIDESLIP_DEG} degrees at t = {t:.2} s"),
        )
    } else if r.circle_fit_m.is_some() {
        (
            Outcome::Circle,
            format!("turned {:.1} degrees over the steady part", r.arc_deg),
        )
    } else {
        (
            Outcome::Straight,
            format!("turned {:.2} degrees over the steady part", r.arc_deg),
        )
    };
    // A radius only means something for a steady circle, not for a car that spun or rolled.
    let (radius_m, radius_yaw_m) = if outcome == Outcome::Circle {
        (r.circle_fit_m, r.speed_over_yaw_m)
    } else {
        (None, None)
    };
    let sim_time_s = last.t_s.max(-scene.maneuver.launch_s);
    let total = sim_time_s + scene.maneuver.launch_s;
    RunSummary {
        scene: scene.name.clone(),
        driveline: driveline.to_string(),
        outcome,
        outcome_reason: reason,
        sim_time_s,
        launch_s: scene.maneuver.launch_s,
        wall_time_s,
        real_time_factor: match stepping {
            Some((sim_s, wall_s)) if wall_s > 0.0 => sim_s / wall_s,
            _ if wall_time_s > 0.0 => total / wall_time_s,
            _ => 0.0,
        },
        final_position_m: [last.x_m, last.y_m],
        final_heading_deg: last.heading_deg,
        final_speed_kmh: last.speed_kmh,
        y_at: telemetry.y_at.clone(),
        radius_m,
        radius_yaw_m,
        steady_arc_deg: r.arc_deg,
        peak_lateral_accel_mps2: peak_lat,
        diverged_at_s: status.diverged_at_s,
        driveline_solver: SolverHealth {
            unsettled_steps: status.unsettled_steps,
            first_unsettled_at_s: status.first_unsettled_at_s,
            solve_failed_at_s: status.solve_failed_at_s,
        },
        driveline_energy: driveline_energy(telemetry),
        metrics: None,
        cones_down: telemetry
            .maneuver
            .course
            .as_ref()
            .map(|_| telemetry.maneuver.cones_down.len()),
        maneuver: maneuver_summary(scene, telemetry),
    }
}

/// The maneuver kind's part of the summary; `None` for the schedules.
fn maneuver_summary(scene: &Scene, telemetry: &Telemetry) -> Option<ManeuverSummary> {
    let kind = &scene.maneuver.kind;
    if kind.is_schedules() {
        return None;
    }
    let trace = &telemetry.maneuver;
    let ratio = scene.vehicle.steering_ratio;
    Some(ManeuverSummary {
        kind: kind.label().to_string(),
        beginning_of_steer_s: kind.beginning_of_steer_s(),
        completion_of_steer_s: kind.completion_of_steer_s(ratio),
        steering_ratio: ratio,
        max_path_error_m: trace.path.as_ref().map(|_| trace.max_path_error_m),
        entry_speed_kmh: trace.entry.map(|e| e.1),
        entry_t_s: trace.entry.map(|e| e.0),
        cones_down: trace
            .cones_down
            .iter()
            .filter_map(|hit| {
                let cone = trace.course.as_ref()?.cones.get(hit.id)?;
                Some(ConeDown {
                    id: hit.id,
                    lane: cone.lane,
                    side: cone.side,
                    xy_m: cone.xy_m,
                    t_s: hit.t_s,
                })
            })
            .collect(),
        end_reason: trace.stop.clone(),
    })
}

/// The energy tally in the summary's units (kJ, W).
fn driveline_energy(telemetry: &Telemetry) -> DrivelineEnergy {
    let e = &telemetry.energy;
    let kj = |j: f64| j / 1000.0;
    DrivelineEnergy {
        actuators: telemetry.actuator_names.clone(),
        drive_in_kj: kj(e.drive_in_j),
        tire_work_kj: kj(e.tire_work_j),
        kinetic_energy_change_kj: kj(e.kinetic_energy_change_j()),
        slip_energy_kj: e.slip_energy_j.map(kj),
        mean_slip_power_w: [e.mean_slip_power_w(0), e.mean_slip_power_w(1)],
        peak_slip_power_w: e.peak_slip_power_w,
        balance_residual_kj: kj(e.balance_residual_j()),
    }
}
