//! The frame tree, one `foxglove.FrameTransforms` per sample: `world` -> `chassis` (the CG's
//! position and the body's heading and roll), `chassis` -> `<corner>_hub` (the wheel centre,
//! turned by its steer angle), `<corner>_hub` -> `<corner>_wheel` (the wheel's spin about its
//! axle). All frames are ISO 8855 (x forward, y left, z up), which is also Foxglove's convention,
//! so nothing is mirrored.

use foxglove::schemas::{FrameTransform, FrameTransforms, Quaternion, Timestamp, Vector3};

use super::input::{CORNERS, CarShape, Tick};

/// The fixed frame: the ground, origin at the start, x along the start heading.
pub const WORLD_FRAME: &str = "world";
/// The body frame, origin at the CG.
pub const CHASSIS_FRAME: &str = "chassis";

/// The hub frame of corner `k`: at the wheel centre, turned by the steer angle, not spinning.
pub fn hub_frame(k: usize) -> String {
    format!("{}_hub", CORNERS[k])
}

/// The wheel frame of corner `k`: the hub frame spun about its y axis (the axle).
pub fn wheel_frame(k: usize) -> String {
    format!("{}_wheel", CORNERS[k])
}

/// A unit quaternion for `angle_rad` about the unit `axis`.
pub(super) fn axis_angle(axis: [f64; 3], angle_rad: f64) -> Quaternion {
    let (s, c) = (0.5 * angle_rad).sin_cos();
    Quaternion {
        x: axis[0] * s,
        y: axis[1] * s,
        z: axis[2] * s,
        w: c,
    }
}

/// The Hamilton product `a * b` (first `b`, then `a`, for rotations of vectors).
pub(super) fn mul(a: Quaternion, b: Quaternion) -> Quaternion {
    Quaternion {
        w: a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z,
        x: a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
        y: a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
        z: a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w,
    }
}

/// The body's orientation in the world: heading about z, then roll about the body's x (positive
/// roll lifts the left side, which is a positive rotation about x). Pitch is not sampled, so it
/// is 0.
pub fn chassis_rotation(heading_deg: f64, roll_deg: f64) -> Quaternion {
    mul(
        axis_angle([0.0, 0.0, 1.0], heading_deg.to_radians()),
        axis_angle([1.0, 0.0, 0.0], roll_deg.to_radians()),
    )
}

/// Each wheel's spin angle at each tick (rad): the spin speed integrated by the trapezoid rule
/// over the samples, from 0 at the first. Display only: between samples farther apart than a
/// wheel turn the drawn spin aliases, as any sampled spin does.
pub fn spin_angles_rad(ticks: &[Tick]) -> Vec<[f64; 4]> {
    let mut out = Vec::with_capacity(ticks.len());
    let mut angle = [0.0; 4];
    for (i, t) in ticks.iter().enumerate() {
        if i > 0 {
            let prev = &ticks[i - 1];
            let dt = t.body.t_s - prev.body.t_s;
            for (k, a) in angle.iter_mut().enumerate() {
                *a += 0.5 * (prev.wheels[k].omega_radps + t.wheels[k].omega_radps) * dt;
                // Kept in one turn so the angle stays exact in f64 over long runs.
                *a = a.rem_euclid(std::f64::consts::TAU);
            }
        }
        out.push(angle);
    }
    out
}

/// The frame tree at one tick, `spin_rad` from [`spin_angles_rad`].
pub fn frame_transforms(
    car: &CarShape,
    tick: &Tick,
    spin_rad: [f64; 4],
    stamp: Timestamp,
) -> FrameTransforms {
    let b = &tick.body;
    let tf = |parent: &str, child: String, t: [f64; 3], r: Quaternion| FrameTransform {
        timestamp: Some(stamp),
        parent_frame_id: parent.to_string(),
        child_frame_id: child,
        translation: Some(Vector3 {
            x: t[0],
            y: t[1],
            z: t[2],
        }),
        rotation: Some(r),
    };
    let mut transforms = vec![tf(
        WORLD_FRAME,
        CHASSIS_FRAME.to_string(),
        [b.x_m, b.y_m, car.cg_height_m],
        chassis_rotation(b.heading_deg, b.roll_deg),
    )];
    for (k, &spin) in spin_rad.iter().enumerate() {
        let c = car.wheel_centres_m[k];
        // The wheel centre sits its loaded radius above the ground: below the CG by the CG
        // height less that radius (body heave and pitch are not sampled).
        let z = tick.wheels[k].loaded_radius_m - car.cg_height_m;
        let z = if z.is_finite() { z } else { c[2] };
        transforms.push(tf(
            CHASSIS_FRAME,
            hub_frame(k),
            [c[0], c[1], z],
            axis_angle([0.0, 0.0, 1.0], tick.wheel_steer_deg[k].to_radians()),
        ));
        transforms.push(tf(
            &hub_frame(k),
            wheel_frame(k),
            [0.0; 3],
            axis_angle([0.0, 1.0, 0.0], spin),
        ));
    }
    FrameTransforms { transforms }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rotate(q: Quaternion, v: [f64; 3]) -> [f64; 3] {
        let p = Quaternion {
            x: v[0],
            y: v[1],
            z: v[2],
            w: 0.0,
        };
        let conj = Quaternion {
            x: -q.x,
            y: -q.y,
            z: -q.z,
            w: q.w,
        };
        let r = mul(mul(q, p), conj);
        [r.x, r.y, r.z]
    }

    #[test]
    fn heading_turns_forward_to_the_left_and_roll_lifts_the_left_side() {
        let q = chassis_rotation(90.0, 0.0);
        let f = rotate(q, [1.0, 0.0, 0.0]);
        assert!((f[0]).abs() < 1e-12 && (f[1] - 1.0).abs() < 1e-12, "{f:?}");
        let q = chassis_rotation(0.0, 10.0);
        let left = rotate(q, [0.0, 1.0, 0.0]);
        assert!(left[2] > 0.17 && left[2] < 0.18, "{left:?}");
    }

    #[test]
    fn a_forward_spin_moves_the_top_of_the_wheel_forward() {
        let top = rotate(axis_angle([0.0, 1.0, 0.0], 0.3), [0.0, 0.0, 1.0]);
        assert!((top[0] - 0.3f64.sin()).abs() < 1e-12, "{top:?}");
    }
}
