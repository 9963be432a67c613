//! The 3-D scene as `foxglove.SceneUpdate`s on one topic: the pad, the body and the wheels once
//! (frame-locked to their frames, so the frame tree moves them), then at every sample the four
//! tire-force arrows and the trajectory drawn so far.

use foxglove::schemas::{
    ArrowPrimitive, Color, CubePrimitive, CylinderPrimitive, LinePrimitive, Point3, Pose,
    Quaternion, SceneEntity, SceneUpdate, Timestamp, Vector3, line_primitive,
};

use super::frames::{CHASSIS_FRAME, WORLD_FRAME, axis_angle, hub_frame, wheel_frame};
use super::input::{CORNERS, CarShape, Tick};

/// Arrow length per newton of horizontal tire force (m/N): 4 kN, about a wheel's static load,
/// draws as 2 m, longer than the car is wide and shorter than it is long.
pub const ARROW_M_PER_N: f64 = 0.5e-3;

/// Samples per trajectory piece: the line is sent as pieces of at most this many points, each
/// its own entity, so every update carries one short piece and the file grows linearly with the
/// run (one line resent whole at every sample would grow with its square).
pub const TRAJECTORY_PIECE_SAMPLES: usize = 64;

/// Margin of the drawn pad around the trajectory (m); the simulated pad is unbounded.
const PAD_MARGIN_M: f64 = 20.0;

const IDENTITY: Quaternion = Quaternion {
    x: 0.0,
    y: 0.0,
    z: 0.0,
    w: 1.0,
};

fn color(r: f64, g: f64, b: f64, a: f64) -> Option<Color> {
    Some(Color { r, g, b, a })
}

fn pose(p: [f64; 3], q: Quaternion) -> Option<Pose> {
    Some(Pose {
        position: Some(Vector3 {
            x: p[0],
            y: p[1],
            z: p[2],
        }),
        orientation: Some(q),
    })
}

fn vec3(v: [f64; 3]) -> Option<Vector3> {
    Some(Vector3 {
        x: v[0],
        y: v[1],
        z: v[2],
    })
}

fn entity(id: String, frame: &str, frame_locked: bool, stamp: Timestamp) -> SceneEntity {
    SceneEntity {
        timestamp: Some(stamp),
        frame_id: frame.to_string(),
        id,
        frame_locked,
        ..Default::default()
    }
}

/// The pad, the body and the wheels: sent once, at the first sample.
pub fn static_entities(car: &CarShape, ticks: &[Tick], stamp: Timestamp) -> SceneUpdate {
    // The pad covers the whole trajectory with a margin, 1 cm thick, its top at z = 0.
    let (mut lo, mut hi) = ([0.0f64; 2], [0.0f64; 2]);
    for t in ticks {
        let p = [t.body.x_m, t.body.y_m];
        if p.iter().all(|v| v.is_finite()) {
            for i in 0..2 {
                lo[i] = lo[i].min(p[i]);
                hi[i] = hi[i].max(p[i]);
            }
        }
    }
    let mut pad = entity("pad".into(), WORLD_FRAME, false, stamp);
    pad.cubes.push(CubePrimitive {
        pose: pose(
            [0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), -0.005],
            IDENTITY,
        ),
        size: vec3([
            hi[0] - lo[0] + 2.0 * PAD_MARGIN_M,
            hi[1] - lo[1] + 2.0 * PAD_MARGIN_M,
            0.01,
        ]),
        color: color(0.35, 0.37, 0.40, 1.0),
    });
    let mut body = entity("body".into(), CHASSIS_FRAME, true, stamp);
    let h = car.body_half_extents_m;
    body.cubes.push(CubePrimitive {
        pose: pose(car.body_centre_m, IDENTITY),
        size: vec3([2.0 * h[0], 2.0 * h[1], 2.0 * h[2]]),
        color: color(0.15, 0.45, 0.85, 0.6),
    });
    let mut entities = vec![pad, body];
    let r = car.wheel_radius_m;
    // A cylinder's axis is its z; turned a quarter about x it lies along the axle (y).
    let axle = axis_angle([1.0, 0.0, 0.0], std::f64::consts::FRAC_PI_2);
    for (k, corner) in CORNERS.iter().enumerate() {
        let mut w = entity(format!("wheel/{corner}"), &wheel_frame(k), true, stamp);
        w.cylinders.push(CylinderPrimitive {
            pose: pose([0.0; 3], axle),
            size: vec3([2.0 * r, 2.0 * r, car.wheel_width_m]),
            bottom_scale: 1.0,
            top_scale: 1.0,
            color: color(0.1, 0.1, 0.1, 1.0),
        });
        // A light spoke across the outer face, so the spin shows.
        let side = car.wheel_centres_m[k][1].signum();
        w.cubes.push(CubePrimitive {
            pose: pose([0.0, side * 0.5 * car.wheel_width_m, 0.0], IDENTITY),
            size: vec3([1.8 * r, 0.02, 0.12 * r]),
            color: color(0.9, 0.9, 0.9, 1.0),
        });
        entities.push(w);
    }
    SceneUpdate {
        deletions: vec![],
        entities,
    }
}

/// The four horizontal tire forces as arrows from each contact patch, in the hub frame (the
/// wheel's heading, so `fx_n` points along it and `fy_n` to its left).
fn force_arrows(tick: &Tick, stamp: Timestamp) -> Vec<SceneEntity> {
    (0..4)
        .map(|k| {
            let w = &tick.wheels[k];
            let mut e = entity(format!("force/{}", CORNERS[k]), &hub_frame(k), true, stamp);
            let f = w.fx_n.hypot(w.fy_n);
            if f.is_finite() && w.loaded_radius_m.is_finite() {
                let length = f * ARROW_M_PER_N;
                let head = length.min(0.15);
                e.arrows.push(ArrowPrimitive {
                    pose: pose(
                        [0.0, 0.0, -w.loaded_radius_m],
                        axis_angle([0.0, 0.0, 1.0], w.fy_n.atan2(w.fx_n)),
                    ),
                    shaft_length: length - head,
                    shaft_diameter: 0.04,
                    head_length: head,
                    head_diameter: 0.1,
                    color: color(1.0, 0.55, 0.1, 1.0),
                });
            }
            e
        })
        .collect()
}

/// The trajectory's current piece up to sample `i`: the CG's path on the ground, from the
/// piece's first sample (the last point of the piece before, so the pieces join) to `i`.
fn trajectory_piece(ticks: &[Tick], i: usize, stamp: Timestamp) -> SceneEntity {
    let piece = i / TRAJECTORY_PIECE_SAMPLES;
    let from = (piece * TRAJECTORY_PIECE_SAMPLES).saturating_sub(1);
    let mut e = entity(format!("trajectory/{piece}"), WORLD_FRAME, false, stamp);
    e.lines.push(LinePrimitive {
        r#type: line_primitive::Type::LineStrip as i32,
        pose: pose([0.0; 3], IDENTITY),
        thickness: 0.08,
        scale_invariant: false,
        points: ticks[from..=i]
            .iter()
            .map(|t| Point3 {
                x: t.body.x_m,
                y: t.body.y_m,
                z: 0.02,
            })
            .collect(),
        color: color(0.2, 0.85, 0.3, 1.0),
        colors: vec![],
        indices: vec![],
    });
    e
}

/// What changes at sample `i`: the force arrows and the trajectory's current piece.
pub fn tick_entities(ticks: &[Tick], i: usize, stamp: Timestamp) -> SceneUpdate {
    let mut entities = force_arrows(&ticks[i], stamp);
    entities.push(trajectory_piece(ticks, i, stamp));
    SceneUpdate {
        deletions: vec![],
        entities,
    }
}
