//! The pure-pursuit path follower (R. C. Coulter, "Implementation of the Pure Pursuit Path
//! Tracking Algorithm", Carnegie Mellon University, CMU-RI-TR-92-01, 1992), with the look-ahead
//! distance proportional to speed (as in its use on Stanley and Boss: Snider, "Automatic Steering
//! Methods for Autonomous Automobile Path Tracking", CMU-RI-TR-09-08, 2009, sec. 2.2).
//!
//! From the rear axle's centre, the goal point lies on the path one look-ahead distance `l_d`
//! of arc length ahead of the nearest point. The circle through the rear axle tangent to the
//! car's heading and through the goal has the curvature (Coulter's eq. for gamma)
//!
//! ```text
//!     kappa = 2 y_g / l^2
//! ```
//!
//! with `y_g` the goal's lateral offset in the car's frame (left positive) and `l` its distance.
//! The kinematic single-track (bicycle) model turns it into the road-wheel angle
//! `delta = atan(L kappa)` (L the wheelbase). Look-ahead: `l_d = max(l_min, t_la v)`.

use super::path::TargetPath;

/// A pure-pursuit driver: look-ahead time and shortest look-ahead distance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PurePursuit {
    /// Look-ahead time (s): the look-ahead distance is this times the speed.
    pub look_ahead_s: f64,
    /// Shortest look-ahead distance (m), at low speed.
    pub min_look_ahead_m: f64,
    /// Wheelbase of the car (m), for the kinematic steer angle.
    pub wheelbase_m: f64,
}

impl PurePursuit {
    /// Look-ahead distance (m) at `speed_mps`.
    pub fn look_ahead_m(&self, speed_mps: f64) -> f64 {
        (self.look_ahead_s * speed_mps.abs()).max(self.min_look_ahead_m)
    }

    /// The commanded path curvature (1/m, positive left) for a car whose rear-axle centre is at
    /// `rear_axle_m` (world), heading `heading_rad` (world, from +x toward +y), at `speed_mps`;
    /// 0 for an empty path.
    pub fn curvature(
        &self,
        path: &TargetPath,
        rear_axle_m: [f64; 2],
        heading_rad: f64,
        speed_mps: f64,
    ) -> f64 {
        let Some(near) = path.project(rear_axle_m) else {
            return 0.0;
        };
        let goal = path.point_at(near.s_m + self.look_ahead_m(speed_mps));
        let (dx, dy) = (goal[0] - rear_axle_m[0], goal[1] - rear_axle_m[1]);
        let (sh, ch) = heading_rad.sin_cos();
        // The goal in the car's frame: x forward, y left.
        let y_g = -sh * dx + ch * dy;
        let l2 = dx * dx + dy * dy;
        if l2 <= 1e-9 { 0.0 } else { 2.0 * y_g / l2 }
    }

    /// The road-wheel steer angle (rad, positive left) for the same inputs as [`Self::curvature`]:
    /// `atan(L kappa)`.
    pub fn steer_rad(
        &self,
        path: &TargetPath,
        rear_axle_m: [f64; 2],
        heading_rad: f64,
        speed_mps: f64,
    ) -> f64 {
        (self.wheelbase_m * self.curvature(path, rear_axle_m, heading_rad, speed_mps)).atan()
    }

    /// The road-wheel steer angle (degrees, positive left) for a car whose centre of gravity is
    /// at `cg_m` (ISO x, y), heading `heading_deg`, at `speed_kmh`: pure pursuit steers the rear
    /// axle's centre, `cg_to_rear_m` behind the CG. The maneuver timeline's drivers and the
    /// Python environments' drivers both steer through this one function.
    pub fn steer_deg_from_cg(
        &self,
        path: &TargetPath,
        cg_m: [f64; 2],
        heading_deg: f64,
        cg_to_rear_m: f64,
        speed_kmh: f64,
    ) -> f64 {
        let h = heading_deg.to_radians();
        let rear = [
            cg_m[0] - cg_to_rear_m * h.cos(),
            cg_m[1] - cg_to_rear_m * h.sin(),
        ];
        self.steer_rad(path, rear, h, speed_kmh / 3.6).to_degrees()
    }
}
