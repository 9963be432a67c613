//! Tire marks on the pad where a tire slides, fading with time, bounded in number.
//!
//! **When a tire marks**: when its combined slip is past the peak of its own force curves, i.e.
//! the normalised slip `(kappa / kappa_peak)^2 + (alpha / alpha_peak)^2 > 1`, with `kappa_peak`
//! the slip ratio at which the pure longitudinal force `|Fx0(kappa)|` peaks and `alpha_peak` the
//! slip angle at which the pure lateral force `|Fy0(alpha)|` peaks, both from the car's Magic
//! Formula tire at the wheel's load and the road's friction scale. That is the normalisation of
//! the similarity method for combined slip (each slip divided by its value at the pure-slip
//! peak: Pacejka, *Tyre and Vehicle Dynamics*, 2nd ed., 2006, ch. 4, the similarity method,
//! sec. 4.2, combined slip; the circle of radius 1 is about where the resultant force stops
//! rising), so a tire marks where it has
//! passed its grip peak and slides, in braking, traction, cornering or any mix of them.
//!
//! **Drawing**: one mesh of [`MAX_SEGMENTS`] quads (a ring: the oldest mark gives way to the
//! newest), rewritten in place only when a mark is laid or the fade steps, with an unlit
//! vertex-colored blended material. One draw call whatever the number of marks; gizmo lines
//! would be one pixel wide, not a tire's width, and rebuilt every frame.

use std::collections::HashMap;

use bevy::asset::RenderAssetUsages;
use bevy::camera::visibility::NoFrustumCulling;
use bevy::mesh::{Indices, PrimitiveTopology, VertexAttributeValues};
use bevy::prelude::*;

use super::WindowSet;
use crate::sim::{SimClock, SimSettings};
use crate::tire::{MfCoefficients, TireModel, combined_forces};
use crate::vehicle::Car;

/// Most mark segments kept (the ring's size): four wheels sliding at 20 m/s lay about 320
/// segments a second at [`SEGMENT_M`], so the ring holds the last 6 s of such a slide and far more
/// of a usual one- or two-wheel one; 8192 vertices, rewritten in well under a millisecond.
pub const MAX_SEGMENTS: usize = 2048;
/// Length of a mark segment (m): the distance a sliding contact travels before the next segment
/// is laid (at a low frame rate a segment is the path of one frame, longer).
pub const SEGMENT_M: f32 = 0.25;
/// Scene seconds over which a mark fades from full to nothing.
pub const MARK_LIFETIME_S: f32 = 20.0;
/// Opacity of a fresh mark: dark rubber on the asphalt without hiding the pad's lines.
const MARK_ALPHA: f32 = 0.75;
/// A contact that jumps farther than this between frames (a restart, a seek) starts a new mark
/// instead of joining the old one (m).
const MAX_JOIN_M: f32 = 4.0;
/// Height of the marks above the pad (m): above the asphalt (at -0.002), below the painted lines
/// (0.01), so the lines stay on top.
const MARK_Y_M: f32 = 0.004;
/// Scene seconds between rewrites of the fade when no mark is laid.
const FADE_STEP_S: f64 = 0.5;
/// Load buckets of the peak-slip cache (N): the peak slips change little within 100 N.
const LOAD_BUCKET_N: f64 = 100.0;
/// Slip-ratio steps of the peak search: 0.0025 up to 1 (the fitted range of MF 5.2 sets).
const KAPPA_STEPS: usize = 400;
/// Slip-angle steps of the peak search: 0.05 deg up to 20 deg (passenger tires peak at 4-10 deg).
const ALPHA_STEPS: usize = 400;
/// Largest slip angle searched (rad, 20 deg).
const ALPHA_MAX_RAD: f64 = 20.0 * std::f64::consts::PI / 180.0;

/// The slips at which a tire's pure-slip forces peak.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeakSlip {
    /// Slip ratio of the largest `|Fx0|` at zero slip angle.
    pub kappa: f64,
    /// Slip angle of the largest `|Fy0|` at zero slip ratio (rad).
    pub alpha_rad: f64,
}

impl PeakSlip {
    /// The slips at which `tire`'s pure-slip forces peak at load `fz_n` on a road of friction
    /// scale `friction_scale` (the factor on LMUX and LMUY the tire model applies for a
    /// surface), searched on the positive side of each slip; `None` for a load or scale that
    /// gives no force.
    pub fn of(tire: &TireModel, fz_n: f64, friction_scale: f64) -> Option<Self> {
        if !(fz_n > 0.0 && friction_scale > 0.0 && fz_n.is_finite() && friction_scale.is_finite()) {
            return None;
        }
        let mut c: MfCoefficients = tire.coefficients.clone();
        c.lmux *= friction_scale;
        c.lmuy *= friction_scale;
        let argmax = |steps: usize, max: f64, force: &dyn Fn(f64) -> f64| {
            (1..=steps)
                .map(|k| max * k as f64 / steps as f64)
                .map(|s| (s, force(s).abs()))
                .fold((0.0, 0.0), |best, x| if x.1 > best.1 { x } else { best })
        };
        let (kappa, fx) = argmax(KAPPA_STEPS, 1.0, &|k| {
            combined_forces(&c, fz_n, k, 0.0, 0.0).fx_n
        });
        let (alpha_rad, fy) = argmax(ALPHA_STEPS, ALPHA_MAX_RAD, &|a| {
            combined_forces(&c, fz_n, 0.0, a, 0.0).fy_n
        });
        (fx > 0.0 && fy > 0.0).then_some(Self { kappa, alpha_rad })
    }

    /// The normalised combined slip `(kappa / kappa_peak)^2 + (alpha / alpha_peak)^2` (see the
    /// module docs): above 1 the tire is past its peak and slides.
    pub fn normalised_slip_squared(&self, kappa: f64, alpha_rad: f64) -> f64 {
        (kappa / self.kappa).powi(2) + (alpha_rad / self.alpha_rad).powi(2)
    }
}

/// Peak slips by (load bucket, friction scale), filled as loads are met; emptied for a new car.
#[derive(Resource, Default)]
struct PeakSlips(HashMap<(i64, u64), Option<PeakSlip>>);

impl PeakSlips {
    fn get(&mut self, tire: &TireModel, fz_n: f64, friction_scale: f64) -> Option<PeakSlip> {
        let bucket = (fz_n / LOAD_BUCKET_N).round() as i64;
        *self
            .0
            .entry((bucket, friction_scale.to_bits()))
            .or_insert_with(|| PeakSlip::of(tire, bucket as f64 * LOAD_BUCKET_N, friction_scale))
    }
}

/// One mark: a quad from `a` to `b`, `half_width` across, laid at scene time `born_s`.
#[derive(Debug, Clone, Copy, Default)]
struct Segment {
    a: Vec3,
    b: Vec3,
    half_width: Vec3,
    born_s: f32,
}

/// The marks laid: a ring of at most [`MAX_SEGMENTS`].
#[derive(Resource, Default)]
struct TireMarks {
    ring: Vec<Segment>,
    /// Where the next segment goes once the ring is full.
    next: usize,
    /// Each wheel's last mark point while it slides.
    last_point: [Option<Vec3>; 4],
    /// Scene time of the last frame (a step back is a restart or a seek: the marks go).
    last_t_s: f64,
    /// Scene time of the mesh's last rewrite.
    drawn_t_s: f64,
    /// A mark was laid or cleared since the last rewrite.
    dirty: bool,
}

impl TireMarks {
    fn clear(&mut self) {
        *self = Self {
            dirty: true,
            ..Self::default()
        };
    }

    fn push(&mut self, s: Segment) {
        if self.ring.len() < MAX_SEGMENTS {
            self.ring.push(s);
        } else {
            self.ring[self.next] = s;
            self.next = (self.next + 1) % MAX_SEGMENTS;
        }
        self.dirty = true;
    }
}

/// The one mesh all marks are drawn in.
#[derive(Component)]
struct MarksMesh;

/// Lays marks where tires slide and draws them.
pub fn plugin(app: &mut App) {
    app.init_resource::<TireMarks>()
        .init_resource::<PeakSlips>()
        .add_systems(Startup, spawn_mesh)
        .add_systems(
            Update,
            (lay_marks, draw_marks).chain().in_set(WindowSet::Views),
        );
}

fn spawn_mesh(
    mut commands: Commands,
    mut meshes: ResMut<Assets<Mesh>>,
    mut materials: ResMut<Assets<StandardMaterial>>,
) {
    let n = 4 * MAX_SEGMENTS;
    let indices: Vec<u32> = (0..MAX_SEGMENTS as u32)
        .flat_map(|q| [0, 2, 1, 0, 3, 2].map(|k| 4 * q + k))
        .collect();
    let mesh = Mesh::new(
        PrimitiveTopology::TriangleList,
        RenderAssetUsages::default(),
    )
    .with_inserted_attribute(Mesh::ATTRIBUTE_POSITION, vec![[0.0f32; 3]; n])
    .with_inserted_attribute(Mesh::ATTRIBUTE_NORMAL, vec![[0.0f32, 1.0, 0.0]; n])
    .with_inserted_attribute(Mesh::ATTRIBUTE_COLOR, vec![[0.0f32; 4]; n])
    .with_inserted_indices(Indices::U32(indices));
    commands.spawn((
        MarksMesh,
        Mesh3d(meshes.add(mesh)),
        MeshMaterial3d(materials.add(StandardMaterial {
            base_color: Color::WHITE,
            unlit: true,
            alpha_mode: AlphaMode::Blend,
            ..default()
        })),
        Transform::default(),
        // the marks are anywhere on the pad; the mesh's bounds are those of its first (empty)
        // contents, so culling by them would hide every mark
        NoFrustumCulling,
    ));
}

fn lay_marks(
    cars: Query<(&Car, &Transform)>,
    added: Query<(), Added<Car>>,
    clock: Res<SimClock>,
    settings: Res<SimSettings>,
    mut marks: ResMut<TireMarks>,
    mut peaks: ResMut<PeakSlips>,
) {
    let t_s = clock.tick as f64 * settings.dt_s();
    if !added.is_empty() {
        // a new car may have another tire
        peaks.0.clear();
        marks.clear();
    }
    if t_s < marks.last_t_s {
        marks.clear();
    }
    marks.last_t_s = t_s;
    let Ok((car, body)) = cars.single() else {
        return;
    };
    let width = car
        .tire
        .coefficients
        .width_m
        .unwrap_or(super::vehicle_visual::DEFAULT_TIRE_WIDTH_M) as f32;
    for (k, w) in car.wheels.iter().enumerate() {
        let sliding = w.contact.is_some_and(|_| {
            peaks
                .get(&car.tire, w.normal_load_n, w.surface_mu_scale)
                .is_some_and(|p| {
                    p.normalised_slip_squared(w.forces.kappa, w.forces.alpha_rad) > 1.0
                })
        });
        let Some(c) = w.contact.filter(|_| sliding) else {
            marks.last_point[k] = None;
            continue;
        };
        let p = Vec3::new(c.point.x as f32, MARK_Y_M, c.point.z as f32);
        match marks.last_point[k] {
            Some(q) if q.distance(p) > MAX_JOIN_M => marks.last_point[k] = Some(p),
            Some(q) if q.distance(p) >= SEGMENT_M => {
                // across the wheel's own heading, so a sideways slide leaves a wide smear
                let heading = body.rotation * Quat::from_rotation_y(w.steer_rad as f32) * Vec3::X;
                let across = Vec3::Y.cross(heading).normalize_or_zero() * width / 2.0;
                marks.push(Segment {
                    a: q,
                    b: p,
                    half_width: across,
                    born_s: t_s as f32,
                });
                marks.last_point[k] = Some(p);
            }
            Some(_) => {}
            None => marks.last_point[k] = Some(p),
        }
    }
}

/// Rewrites the mesh in place when marks were laid or cleared, or the fade has moved on.
fn draw_marks(
    mut marks: ResMut<TireMarks>,
    mut meshes: ResMut<Assets<Mesh>>,
    handles: Query<&Mesh3d, With<MarksMesh>>,
) {
    let t_s = marks.last_t_s;
    if !marks.dirty && (t_s - marks.drawn_t_s).abs() < FADE_STEP_S {
        return;
    }
    let Ok(handle) = handles.single() else {
        return;
    };
    let Some(mut mesh) = meshes.get_mut(&handle.0) else {
        return;
    };
    if let Some(VertexAttributeValues::Float32x3(pos)) =
        mesh.attribute_mut(Mesh::ATTRIBUTE_POSITION)
    {
        for (q, quad) in pos.chunks_exact_mut(4).enumerate() {
            let s = marks.ring.get(q).copied().unwrap_or_default();
            let corners = [
                s.a - s.half_width,
                s.b - s.half_width,
                s.b + s.half_width,
                s.a + s.half_width,
            ];
            for (v, c) in quad.iter_mut().zip(corners) {
                *v = c.to_array();
            }
        }
    }
    if let Some(VertexAttributeValues::Float32x4(col)) = mesh.attribute_mut(Mesh::ATTRIBUTE_COLOR) {
        for (q, quad) in col.chunks_exact_mut(4).enumerate() {
            let alpha = marks.ring.get(q).map_or(0.0, |s| {
                MARK_ALPHA * (1.0 - (t_s as f32 - s.born_s) / MARK_LIFETIME_S).clamp(0.0, 1.0)
            });
            quad.fill([0.02, 0.02, 0.02, alpha]);
        }
    }
    marks.dirty = false;
    marks.drawn_t_s = t_s;
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tire::nominal_load_n;

    #[test]
    fn the_peak_slips_are_the_tires_own_force_peaks_and_come_earlier_on_a_slippery_road() {
        let tire = TireModel::default();
        let fz = nominal_load_n(&tire.coefficients);
        let dry = PeakSlip::of(&tire, fz, 1.0).unwrap();
        // a peak inside the searched ranges, not at their ends (the built-in set, at its nominal
        // load, peaks at a slip ratio of 0.15 and a slip angle of 14 deg)
        assert!(dry.kappa > 0.01 && dry.kappa < 0.99, "{dry:?}");
        assert!(
            dry.alpha_rad > 0.01 && dry.alpha_rad < 0.99 * ALPHA_MAX_RAD,
            "{dry:?}"
        );
        // it is the peak: the force there beats the force 30 % either side of it
        let fx = |k: f64| tire.steady_state(fz, k, 0.0).0.abs();
        let fy = |a: f64| tire.steady_state(fz, 0.0, a).1.abs();
        assert!(fx(dry.kappa) > fx(0.7 * dry.kappa) && fx(dry.kappa) > fx(1.3 * dry.kappa));
        assert!(fy(dry.alpha_rad) > fy(0.7 * dry.alpha_rad));
        assert!(fy(dry.alpha_rad) > fy(1.3 * dry.alpha_rad));
        // LMUX/LMUY scale the peak force, not the cornering stiffness: B = K / (C D) rises, so
        // the peak comes at a smaller slip on a wet road (friction scale 0.6)
        let wet = PeakSlip::of(&tire, fz, 0.6).unwrap();
        assert!(
            wet.kappa < dry.kappa && wet.alpha_rad < dry.alpha_rad,
            "{wet:?} {dry:?}"
        );
        // the criterion: rolling and cornering gently do not mark; a wheelspin, a lock or a
        // slide past the peak angle does, and so do two slips each under its own peak whose
        // combination is past it
        assert!(dry.normalised_slip_squared(0.02, 1f64.to_radians()) < 1.0);
        assert!(dry.normalised_slip_squared(-2.0 * dry.kappa, 0.0) > 1.0);
        assert!(dry.normalised_slip_squared(0.0, 1.5 * dry.alpha_rad) > 1.0);
        assert!(dry.normalised_slip_squared(0.8 * dry.kappa, 0.8 * dry.alpha_rad) > 1.0);
        assert_eq!(PeakSlip::of(&tire, 0.0, 1.0), None);
        assert_eq!(PeakSlip::of(&tire, fz, f64::NAN), None);
    }

    #[test]
    fn the_ring_keeps_at_most_max_segments_the_newest_ones() {
        let mut marks = TireMarks::default();
        for k in 0..MAX_SEGMENTS + 10 {
            marks.push(Segment {
                born_s: k as f32,
                ..Segment::default()
            });
        }
        assert_eq!(marks.ring.len(), MAX_SEGMENTS);
        let oldest = marks.ring.iter().map(|s| s.born_s).fold(f32::MAX, f32::min);
        assert_eq!(oldest, 10.0);
    }
}
