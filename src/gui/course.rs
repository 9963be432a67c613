//! The maneuver's layout on the pad: the driver's target path (the steady circle, the lane
//! change's centre line) and the lane change's cones, orange standing and red once down, drawn
//! each frame with gizmos from the run's telemetry (ISO world axes: y left = Bevy -z).

use bevy::prelude::*;

use super::WindowSet;
use crate::scene::CONE_RADIUS_M;
use crate::sim::Telemetry;

/// Height of the drawn path and cone rings above the pad (m), above the grid lines.
const LIFT_M: f32 = 0.04;
/// At most this many path vertices are drawn (the lane change's centre line has about 1200).
const MAX_PATH_VERTICES: usize = 4000;

/// Draws the maneuver's path and cones.
pub(super) fn plugin(app: &mut App) {
    app.add_systems(Update, draw_course.in_set(WindowSet::Views));
}

fn iso(xy: [f64; 2], lift: f32) -> Vec3 {
    Vec3::new(xy[0] as f32, lift, -xy[1] as f32)
}

fn draw_course(mut gizmos: Gizmos, telemetry: Res<Telemetry>) {
    let trace = &telemetry.maneuver;
    if let Some(path) = &trace.path {
        let mut points: Vec<Vec3> = path
            .points
            .iter()
            .take(MAX_PATH_VERTICES)
            .map(|&p| iso(p, LIFT_M))
            .collect();
        if path.closed
            && let Some(&first) = points.first()
        {
            points.push(first);
        }
        // Magenta: nothing else on the pad has it (the skid-pad circles are yellow, the trail cyan).
        gizmos.linestrip(points, Color::srgb(0.95, 0.1, 0.95));
    }
    let Some(course) = &trace.course else {
        return;
    };
    let flat = Quat::from_rotation_x(std::f32::consts::FRAC_PI_2);
    for cone in &course.cones {
        let down = trace.cones_down.iter().any(|c| c.id == cone.id);
        let color = if down {
            Color::srgb(0.9, 0.05, 0.05)
        } else {
            Color::srgb(1.0, 0.45, 0.0)
        };
        let base = iso(cone.xy_m, LIFT_M);
        gizmos.circle(Isometry3d::new(base, flat), CONE_RADIUS_M as f32, color);
        // The cone's axis, so it shows from the chase camera too.
        gizmos.line(base, base + Vec3::Y * 0.5, color);
    }
    // The lane edges, the lines the cones' inner faces sit on.
    for lane in &course.lanes {
        for y in lane.y_m {
            gizmos.line(
                iso([lane.x_m[0], y], LIFT_M),
                iso([lane.x_m[1], y], LIFT_M),
                Color::srgba(1.0, 1.0, 1.0, 0.6),
            );
        }
    }
}
