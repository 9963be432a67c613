//! Ackermann steering geometry: both front wheels point at the same turn centre on the rear axle
//! line (Milliken & Milliken, Race Car Vehicle Dynamics, 1995, sec. 19.2).

use bevy::math::{DQuat, DVec3};

/// Road-wheel angles (rad) of the (left, right) front wheels for a mean steer angle `delta_rad`
/// (positive = left) on a car of `wheelbase_m` and `track_m`: `tan d_i = L / (R -/+ t/2)` with the
/// turn radius `R = L / tan delta` at the rear-axle centre.
pub fn ackermann_angles_rad(delta_rad: f64, wheelbase_m: f64, track_m: f64) -> (f64, f64) {
    if delta_rad.abs() < 1e-9 {
        return (delta_rad, delta_rad);
    }
    let radius = wheelbase_m / delta_rad.tan();
    let left = (wheelbase_m / (radius - track_m / 2.0)).atan();
    let right = (wheelbase_m / (radius + track_m / 2.0)).atan();
    (left, right)
}

/// The four road wheels' steer angles (fl, fr, rl, rr; rad) and their headings in the body frame
/// (Bevy axes: `DQuat::from_rotation_y(angle) * DVec3::X`) for one mean steer angle, kept while
/// the command's steer stays the same: a constant-steer run works out its tangent, two
/// arctangents and four sine-cosine pairs once instead of every tick, with the same numbers.
#[derive(Debug, Clone, Copy, Default)]
pub struct SteerGeometry {
    /// The bits of (mean steer in degrees, wheelbase, track, front and rear toe) it was worked
    /// out for.
    key: Option<[u64; 5]>,
    angles_rad: [f64; 4],
    headings: [DVec3; 4],
}

impl SteerGeometry {
    /// The wheels' angles and body-frame headings at mean steer `steer_deg` (degrees, positive =
    /// left) on a car of `wheelbase_m` and `track_m`: [`ackermann_angles_rad`] at the front,
    /// straight at the rear. Worked out again only when an input differs in any bit.
    pub fn at(&mut self, steer_deg: f64, wheelbase_m: f64, track_m: f64) -> ([f64; 4], [DVec3; 4]) {
        self.at_with_toe(steer_deg, wheelbase_m, track_m, [0.0; 2])
    }

    /// [`SteerGeometry::at`] with each axle's static toe (deg, front and rear; positive = toe-in,
    /// see `AxleParams::toe_deg`) on top: the left wheel of an axle turned by `-toe`, the right
    /// one by `+toe` (ISO 8855: a positive angle turns left). A toe of 0 adds nothing, to the
    /// bit.
    pub fn at_with_toe(
        &mut self,
        steer_deg: f64,
        wheelbase_m: f64,
        track_m: f64,
        toe_deg: [f64; 2],
    ) -> ([f64; 4], [DVec3; 4]) {
        let key = [
            steer_deg.to_bits(),
            wheelbase_m.to_bits(),
            track_m.to_bits(),
            toe_deg[0].to_bits(),
            toe_deg[1].to_bits(),
        ];
        if self.key != Some(key) {
            let (left, right) = ackermann_angles_rad(steer_deg.to_radians(), wheelbase_m, track_m);
            self.angles_rad = [left, right, 0.0, 0.0];
            for (k, a) in self.angles_rad.iter_mut().enumerate() {
                let toe = toe_deg[k / 2];
                // Skipped at 0, so an axle without toe keeps its angle's bits (even -0.0).
                if toe != 0.0 {
                    let side = if k % 2 == 0 { 1.0 } else { -1.0 };
                    *a -= side * toe.to_radians();
                }
            }
            self.headings = self
                .angles_rad
                .map(|a| DQuat::from_rotation_y(a) * DVec3::X);
            self.key = Some(key);
        }
        (self.angles_rad, self.headings)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The kept geometry is the one worked out afresh, to the bit, through changes of steer
    /// (and back), zeros of both signs and a change of car.
    #[test]
    fn the_kept_steer_geometry_equals_a_fresh_one_bit_for_bit() {
        let mut kept = SteerGeometry::default();
        let cases = [
            (3.0, 2.6, 1.6),
            (3.0, 2.6, 1.6),
            (-7.5, 2.6, 1.6),
            (0.0, 2.6, 1.6),
            (-0.0, 2.6, 1.6),
            (3.0, 2.6, 1.6),
            (3.0, 2.9, 1.5),
            (1e-12, 2.9, 1.5),
        ];
        for (deg, l, t) in cases {
            let (angles, headings) = kept.at(deg, l, t);
            let (fresh_angles, fresh_headings) = SteerGeometry::default().at(deg, l, t);
            let (left, right) = ackermann_angles_rad(deg.to_radians(), l, t);
            assert_eq!(
                fresh_angles.map(f64::to_bits),
                [left, right, 0.0, 0.0].map(f64::to_bits)
            );
            assert_eq!(
                angles.map(f64::to_bits),
                fresh_angles.map(f64::to_bits),
                "{deg} {l} {t}"
            );
            for (h, f) in headings.iter().zip(&fresh_headings) {
                assert_eq!(
                    h.to_array().map(f64::to_bits),
                    f.to_array().map(f64::to_bits)
                );
            }
        }
    }

    /// Toe-in turns each wheel towards the centre line: the left one right (negative), the
    /// right one left, by the toe, front and rear alike.
    #[test]
    fn toe_in_turns_both_wheels_of_an_axle_inward() {
        let mut g = SteerGeometry::default();
        let (plain, _) = SteerGeometry::default().at(2.0, 2.6, 1.6);
        let (toed, headings) = g.at_with_toe(2.0, 2.6, 1.6, [0.2, -0.1]);
        let (f, r) = (0.2f64.to_radians(), 0.1f64.to_radians());
        let want = [plain[0] - f, plain[1] + f, r, -r];
        for k in 0..4 {
            assert!((toed[k] - want[k]).abs() < 1e-15, "{k}: {toed:?}");
            // the heading is the angle's, about Bevy's y (up): +angle points left (-z)
            assert!((headings[k].z + toed[k].sin()).abs() < 1e-12);
        }
        let (zero, _) = g.at_with_toe(2.0, 2.6, 1.6, [0.0; 2]);
        assert_eq!(zero.map(f64::to_bits), plain.map(f64::to_bits));
    }

    #[test]
    fn inner_wheel_steers_more_and_both_aim_at_one_centre() {
        let (l, r) = ackermann_angles_rad(5f64.to_radians(), 2.6, 1.8);
        assert!(l > 5f64.to_radians() && r < 5f64.to_radians(), "{l} {r}");
        let radius = 2.6 / 5f64.to_radians().tan();
        assert!((2.6 / l.tan() - (radius - 0.9)).abs() < 1e-9);
        assert!((2.6 / r.tan() - (radius + 0.9)).abs() < 1e-9);
        let (l2, r2) = ackermann_angles_rad(-5f64.to_radians(), 2.6, 1.8);
        assert!(
            (l2 + r).abs() < 1e-12 && (r2 + l).abs() < 1e-12,
            "mirror for a right turn"
        );
        assert_eq!(ackermann_angles_rad(0.0, 2.6, 1.8), (0.0, 0.0));
    }
}
