//! The maneuver kinds inside the tick: the command each kind writes (its speed profile, its steer
//! pattern or its path-following driver), and what the run sees of the kind (the path error,
//! the cones down, the entry into the lane-change course, the end of a steady circle).
//!
//! Everything here is a function of the scene and the previous tick's sample (the car's pose
//! and speed in the ISO world frame, as telemetry reports them), so a run is deterministic and a
//! replay, which feeds the recorded commands back, re-creates the same trace.

use super::source::maneuver_command;
use super::telemetry::Sample;
use crate::scene::{CarOutline, Course, ManeuverKind, Scene, launch_speed_kmh};
use crate::vehicle::{
    Axle, BODY_CENTRE_FROM_CG, BODY_HALF_EXTENTS, Car, DriveCommand, PurePursuit, TargetPath,
};

/// Tire section width used for the car's width when the tire set gives none (m; the paper's
/// 210 mm, Appendix Table A1).
const FALLBACK_TIRE_WIDTH_M: f64 = 0.21;
/// The lane change's run ends this far past the exit gate (m): the car is clear of the course.
const PAST_EXIT_M: f64 = 20.0;
/// Chords of the steady circle's path (chord error 0.4 mm at 40 m).
const CIRCLE_SEGMENTS: usize = 720;

/// One cone the car touched.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ConeHit {
    /// The cone's id in [`Course::cones`].
    pub id: usize,
    /// Scene time of the first touch (s).
    pub t_s: f64,
}

/// What the run's maneuver kind laid out and has seen (empty for the schedules kind).
#[derive(Debug, Clone, Default)]
pub struct ManeuverTrace {
    /// The lane change's course (lanes, cones, centre line).
    pub course: Option<Course>,
    /// The path the driver follows (the circle, or the course's centre line).
    pub path: Option<TargetPath>,
    /// The car's outline for the cone test.
    pub outline: Option<CarOutline>,
    /// Cones down, in the order they were first touched.
    pub cones_down: Vec<ConeHit>,
    /// The CG's signed distance from the path at the last sample (m, positive left).
    pub path_error_m: f64,
    /// Largest |path error| from t = 0 on (m).
    pub max_path_error_m: f64,
    /// The step steer's constant throttle, latched at the step.
    pub held_throttle: Option<f64>,
    /// (scene time, speed in km/h) when the CG crossed the lane change's entry gate.
    pub entry: Option<(f64, f64)>,
    /// Why the kind ends the run (the steady circle lost, the course passed).
    pub stop: Option<String>,
}

impl ManeuverTrace {
    /// The trace of a new run: the kind's path and course laid out for this car.
    pub fn for_run(scene: &Scene, car: &Car) -> Self {
        let p = &car.params;
        // The wider axle over its tires.
        let width = [(Axle::Front, &car.tire), (Axle::Rear, &car.rear_tire)]
            .map(|(axle, tire)| {
                p.track_of(axle) + tire.coefficients.width_m.unwrap_or(FALLBACK_TIRE_WIDTH_M)
            })
            .into_iter()
            .fold(f64::NEG_INFINITY, f64::max);
        let outline = CarOutline {
            front_m: f64::from(BODY_HALF_EXTENTS.x + BODY_CENTRE_FROM_CG.x)
                .max(p.cg_to_front_axle_m + p.wheel_radius_m),
            rear_m: f64::from(BODY_HALF_EXTENTS.x - BODY_CENTRE_FROM_CG.x)
                .max(p.wheelbase_m - p.cg_to_front_axle_m + p.wheel_radius_m),
            half_width_m: f64::from(BODY_HALF_EXTENTS.z).max(0.5 * width),
        };
        match &scene.maneuver.kind {
            ManeuverKind::SteadyCircle(k) => Self {
                path: Some(TargetPath::circle(
                    [0.0, 0.0],
                    0.0,
                    k.radius_m,
                    k.direction.sign(),
                    CIRCLE_SEGMENTS,
                )),
                ..Self::default()
            },
            ManeuverKind::DoubleLaneChange(k) => {
                let course = Course::iso_3888_2(k, width);
                Self {
                    path: Some(course.path.clone()),
                    course: Some(course),
                    outline: Some(outline),
                    ..Self::default()
                }
            }
            _ => Self::default(),
        }
    }

    /// Reads this tick's sample: path error, cones, the entry gate, the kind's own end.
    pub(super) fn observe(&mut self, scene: &Scene, s: &Sample) {
        let xy = [s.x_m, s.y_m];
        if let Some(path) = &self.path
            && let Some(near) = path.project(xy)
        {
            self.path_error_m = near.lateral_error_m;
            if s.t_s >= 0.0 {
                self.max_path_error_m = self.max_path_error_m.max(near.lateral_error_m.abs());
            }
        }
        match &scene.maneuver.kind {
            ManeuverKind::SteadyCircle(k) if s.t_s >= 0.0 && self.stop.is_none() => {
                if self.path_error_m.abs() > k.max_path_error_m {
                    self.stop = Some(format!(
                        "left the circle: path error {:.2} m at t = {:.2} s, {:.1} km/h",
                        self.path_error_m, s.t_s, s.speed_kmh
                    ));
                } else if s.sideslip_deg.abs() > k.max_sideslip_deg {
                    self.stop = Some(format!(
                        "sideslip {:.1} degrees at t = {:.2} s, {:.1} km/h",
                        s.sideslip_deg, s.t_s, s.speed_kmh
                    ));
                }
            }
            ManeuverKind::DoubleLaneChange(_) => {
                let (Some(course), Some(outline)) = (&self.course, &self.outline) else {
                    return;
                };
                if self.entry.is_none() && s.x_m >= course.entry_gate_x_m {
                    self.entry = Some((s.t_s, s.speed_kmh));
                }
                let heading = s.heading_deg.to_radians();
                for id in course.touched(outline, xy, heading) {
                    if !self.cones_down.iter().any(|c| c.id == id) {
                        self.cones_down.push(ConeHit { id, t_s: s.t_s });
                    }
                }
                if self.stop.is_none() && s.x_m >= course.exit_gate_x_m + PAST_EXIT_M {
                    self.stop = Some(format!(
                        "passed the course at t = {:.2} s, {} cones down",
                        s.t_s,
                        self.cones_down.len()
                    ));
                }
            }
            _ => {}
        }
    }
}

/// The command of the scene's maneuver at scene time `t_s`, from the previous tick's sample
/// `latest` (`None` on the first tick) and the run's trace (the step steer latches its throttle
/// in it).
pub(super) fn kind_command(
    scene: &Scene,
    t_s: f64,
    latest: Option<&Sample>,
    trace: &mut ManeuverTrace,
) -> DriveCommand {
    let m = &scene.maneuver;
    let mut c = maneuver_command(m, t_s);
    let v = &scene.vehicle;
    let ratio = v.steering_ratio;
    let follow = |look_ahead_s: f64, min_look_ahead_m: f64, trace: &ManeuverTrace| -> f64 {
        let (Some(path), Some(s)) = (&trace.path, latest) else {
            return 0.0;
        };
        let driver = PurePursuit {
            look_ahead_s,
            min_look_ahead_m,
            wheelbase_m: v.wheelbase_m,
        };
        // The rear axle is b = wheelbase - a behind the CG.
        let b = v.wheelbase_m - v.cg_to_front_axle_m;
        driver.steer_deg_from_cg(path, [s.x_m, s.y_m], s.heading_deg, b, s.speed_kmh)
    };
    let launching = |entry_kmh: f64| {
        if t_s < 0.0 {
            launch_speed_kmh(entry_kmh, m.launch_s, t_s)
        } else {
            entry_kmh
        }
    };
    match &m.kind {
        ManeuverKind::Schedules => {}
        ManeuverKind::SteadyCircle(k) => {
            c.target_speed_kmh = launching(k.target_speed_kmh(t_s));
            c.steer_deg = follow(k.look_ahead_s, k.min_look_ahead_m, trace);
        }
        ManeuverKind::StepSteer(k) => {
            c.target_speed_kmh = launching(k.speed_kmh);
            c.steer_deg = k.steering_wheel_deg(t_s) / ratio;
            if t_s >= k.start_s {
                // Throttle held constant from the step (ISO 7401): the torque that held the speed
                // just before it.
                let held = *trace.held_throttle.get_or_insert_with(|| {
                    latest.map_or(0.0, |s| s.drive_torque_nm / v.max_drive_torque_nm)
                });
                c.throttle = Some(held);
            }
        }
        ManeuverKind::SlowlyIncreasingSteer(k) => {
            c.target_speed_kmh = launching(k.speed_kmh);
            c.steer_deg = k.steering_wheel_deg(t_s) / ratio;
        }
        ManeuverKind::SineWithDwell(k) => {
            c.target_speed_kmh = launching(k.speed_kmh);
            c.steer_deg = k.steering_wheel_deg(t_s) / ratio;
            if t_s >= k.start_s {
                // Throttle released at the beginning of steer: coasting, no drive torque.
                c.throttle = Some(0.0);
            }
        }
        ManeuverKind::DoubleLaneChange(k) => {
            c.target_speed_kmh = launching(k.entry_speed_kmh);
            c.steer_deg = follow(k.look_ahead_s, k.min_look_ahead_m, trace);
            if trace.entry.is_some() {
                // Throttle released at the entry gate (ISO 3888-2).
                c.throttle = Some(0.0);
            }
        }
    }
    c
}
