//! The saloon body as one procedural low-poly mesh, built from the car's own dimensions: a lower
//! body (bonnet, flanks with wheel arches cut round the wheels, boot) and a greenhouse on it whose
//! glass (side windows, windscreen, rear window) is a darker band, all in per-vertex colors so
//! the whole body is one mesh with one material (a few hundred flat-shaded vertices: cheap for a
//! software renderer).
//!
//! Frame: the car's body frame at the CG, Bevy axes (x forward, y up, z right), as the drawn root.

use bevy::asset::RenderAssetUsages;
use bevy::mesh::PrimitiveTopology;
use bevy::prelude::*;

use crate::vehicle::{Axle, BODY_CENTRE_FROM_CG, BODY_HALF_EXTENTS, VehicleParams};

/// Body paint, linear RGBA (the red the window test looks for).
pub const PAINT: [f32; 4] = [0.55, 0.012, 0.015, 1.0];
/// Window glass: a dark blue-grey, so the greenhouse reads as glass at a glance.
pub const GLASS: [f32; 4] = [0.02, 0.03, 0.05, 1.0];
/// Inside of the wheel arches and the underside: near black.
pub const UNDERSIDE: [f32; 4] = [0.01, 0.01, 0.01, 1.0];
/// Bumpers: dark plastic, so nose and tail read as a car's from the chase camera.
pub const BUMPER: [f32; 4] = [0.03, 0.03, 0.035, 1.0];
/// Tail lights.
pub const TAIL_LIGHT: [f32; 4] = [1.0, 0.03, 0.02, 1.0];
/// Headlights.
pub const HEAD_LIGHT: [f32; 4] = [0.9, 0.9, 0.8, 1.0];
/// Share of the nose's and tail's height taken by the bumper, from the bottom.
const BUMPER_SHARE: f32 = 0.3;

/// Clearance between a tire and its arch (m): the arch's radius is the wheel's plus this, so
/// the wheel can rise with the suspension's bump travel left at rest (about 0.1 m, see
/// `SuspensionParams::travel_m`) and stay visible inside it.
const ARCH_CLEARANCE_M: f32 = 0.08;
/// Chamfer of the lower body's top edges and the width lost to the greenhouse's tumblehome (m).
const CHAMFER_M: f32 = 0.07;
/// How far the greenhouse's roof is drawn in from the flanks, each side (m; saloons: 0.15-0.3).
const TUMBLEHOME_M: f32 = 0.24;

/// The body's dimensions, in the body frame at the CG (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyDims {
    /// Front and rear ends: the body shell's (`vehicle::BODY_HALF_EXTENTS` about
    /// `BODY_CENTRE_FROM_CG`), i.e. the front overhang ahead of the front axle and the rear one
    /// behind the rear axle.
    pub front_x: f32,
    /// See `front_x`.
    pub rear_x: f32,
    /// Front and rear axle positions: `cg_to_front_axle_m` and `wheelbase_m` of the car.
    pub front_axle_x: f32,
    /// See `front_axle_x`.
    pub rear_axle_x: f32,
    /// Bottom (the ground clearance) and roof heights of the body shell.
    pub bottom_y: f32,
    /// See `bottom_y`.
    pub roof_y: f32,
    /// Half the body's width: half the track plus 2 cm, so the tires sit under the arches with
    /// their tread showing a few centimetres beyond the flanks, which the chase camera behind
    /// the car needs to see the wheels at all (a track of 1.8 m gives a 1.84 m body; the collider
    /// is narrower, 1.7 m, a simplification of the physics, not of the picture).
    pub half_width: f32,
    /// The wheels' centre height at rest (the wheel radius above the ground).
    pub wheel_centre_y: f32,
    /// The wheel radius.
    pub wheel_radius: f32,
}

impl BodyDims {
    /// The dimensions of the car built from `p`.
    pub fn of(p: &VehicleParams) -> Self {
        let cg = p.cg_height_m as f32;
        let a = p.cg_to_front_axle_m as f32;
        Self {
            front_x: BODY_CENTRE_FROM_CG.x + BODY_HALF_EXTENTS.x,
            rear_x: BODY_CENTRE_FROM_CG.x - BODY_HALF_EXTENTS.x,
            front_axle_x: a,
            rear_axle_x: a - p.wheelbase_m as f32,
            bottom_y: BODY_CENTRE_FROM_CG.y - BODY_HALF_EXTENTS.y,
            roof_y: BODY_CENTRE_FROM_CG.y + BODY_HALF_EXTENTS.y,
            // the wider axle's
            half_width: 0.5 * p.track_of(Axle::Front).max(p.track_of(Axle::Rear)) as f32 + 0.02,
            wheel_centre_y: p.wheel_radius_m as f32 - cg,
            wheel_radius: p.wheel_radius_m as f32,
        }
    }

    /// Where the actuator lamps sit: on the boot deck, on the car's centre line.
    pub fn lamp_anchor(&self) -> Vec3 {
        let x = self.rear_x + 0.3;
        Vec3::new(x, self.top_y(x), 0.0)
    }

    /// Height of the belt line (where the glass starts): 60 % of the way from the bottom to the
    /// roof, a saloon's proportion.
    fn belt_y(&self) -> f32 {
        self.bottom_y + 0.6 * (self.roof_y - self.bottom_y)
    }

    /// The lower body's top line at `x`: the boot deck, the flat waist under the greenhouse, the
    /// bonnet sloping down to the nose (heights as fractions of the body's height).
    fn top_y(&self, x: f32) -> f32 {
        let h = self.roof_y - self.bottom_y;
        let belt = self.belt_y();
        let profile = [
            (self.rear_x, self.bottom_y + 0.5 * h),
            (self.rear_x + 0.12, belt - 0.02 * h),
            (self.rear_axle_x - 0.45, belt),
            (self.front_axle_x - 0.45, belt),
            (self.front_x - 0.2, belt - 0.1 * h),
            (self.front_x, self.bottom_y + 0.45 * h),
        ];
        piecewise(&profile, x)
    }

    /// The lower body's bottom line at `x`: the ground clearance, or the arch's top over a wheel.
    fn bottom_at(&self, x: f32) -> f32 {
        let r = self.wheel_radius + ARCH_CLEARANCE_M;
        [self.front_axle_x, self.rear_axle_x]
            .into_iter()
            .map(|ax| {
                let d = x - ax;
                if d.abs() < r {
                    self.wheel_centre_y + (r * r - d * d).sqrt()
                } else {
                    self.bottom_y
                }
            })
            .fold(self.bottom_y, f32::max)
    }

    /// The lower body's stations along x: the ends, the profile's corners and the arches in
    /// eight steps each.
    fn stations(&self) -> Vec<f32> {
        let r = self.wheel_radius + ARCH_CLEARANCE_M;
        let mut xs = vec![
            self.rear_x,
            self.rear_x + 0.12,
            self.rear_axle_x - 0.45,
            self.front_axle_x - 0.45,
            self.front_x - 0.2,
            self.front_x,
        ];
        for ax in [self.front_axle_x, self.rear_axle_x] {
            xs.extend((0..=8).map(|k| ax - r + 2.0 * r * k as f32 / 8.0));
        }
        xs.retain(|&x| (self.rear_x..=self.front_x).contains(&x));
        xs.sort_by(f32::total_cmp);
        xs.dedup_by(|a, b| (*a - *b).abs() < 1e-4);
        xs
    }
}

/// Linear interpolation along a polyline of `(x, y)` sorted by x, held at the ends.
fn piecewise(points: &[(f32, f32)], x: f32) -> f32 {
    let Some(&(x0, y0)) = points.first() else {
        return 0.0;
    };
    if x <= x0 {
        return y0;
    }
    for w in points.windows(2) {
        let ((xa, ya), (xb, yb)) = (w[0], w[1]);
        if x <= xb {
            let t = if xb > xa { (x - xa) / (xb - xa) } else { 1.0 };
            return ya + t * (yb - ya);
        }
    }
    points.last().map_or(0.0, |p| p.1)
}

/// Flat-shaded triangles with a color per face, gathered into one mesh.
#[derive(Default)]
struct Builder {
    positions: Vec<[f32; 3]>,
    colors: Vec<[f32; 4]>,
}

impl Builder {
    /// A quad `a b c d` (counter-clockwise seen from outside), as two triangles.
    fn quad(&mut self, a: Vec3, b: Vec3, c: Vec3, d: Vec3, color: [f32; 4]) {
        self.tri(a, b, c, color);
        self.tri(a, c, d, color);
    }

    fn tri(&mut self, a: Vec3, b: Vec3, c: Vec3, color: [f32; 4]) {
        // a degenerate triangle (a station where two lines meet) adds nothing to the picture
        if (b - a).cross(c - a).length_squared() < 1e-12 {
            return;
        }
        self.positions
            .extend([a.to_array(), b.to_array(), c.to_array()]);
        self.colors.extend([color; 3]);
    }

    fn mesh(self) -> Mesh {
        // unindexed: every triangle has its own vertices, so flat normals can be computed
        let mut mesh = Mesh::new(
            PrimitiveTopology::TriangleList,
            RenderAssetUsages::default(),
        )
        .with_inserted_attribute(Mesh::ATTRIBUTE_POSITION, self.positions)
        .with_inserted_attribute(Mesh::ATTRIBUTE_COLOR, self.colors);
        mesh.compute_flat_normals();
        mesh
    }
}

/// The body mesh of a car with dimensions `d`.
pub fn body_mesh(d: &BodyDims) -> Mesh {
    let mut b = Builder::default();
    let w = d.half_width;
    let wc = w - CHAMFER_M;
    // lower body: between each pair of stations a slice with two flanks, two chamfers, the top
    // and the underside (the arches' inside)
    let xs = d.stations();
    let section = |x: f32| {
        let (top, bottom) = (d.top_y(x), d.bottom_at(x));
        let shoulder = (top - CHAMFER_M).max(bottom);
        (top, shoulder, bottom)
    };
    for pair in xs.windows(2) {
        let (x0, x1) = (pair[0], pair[1]);
        let ((t0, s0, u0), (t1, s1, u1)) = (section(x0), section(x1));
        for side in [-1.0f32, 1.0] {
            let z = side * w;
            let zc = side * wc;
            // the quads' winding flips with the side so each faces outwards
            let mut q = |a: Vec3, bb: Vec3, c: Vec3, dd: Vec3, color| {
                if side > 0.0 {
                    b.quad(a, bb, c, dd, color);
                } else {
                    b.quad(dd, c, bb, a, color);
                }
            };
            // flank
            q(
                Vec3::new(x0, u0, z),
                Vec3::new(x1, u1, z),
                Vec3::new(x1, s1, z),
                Vec3::new(x0, s0, z),
                PAINT,
            );
            // chamfer up to the top
            q(
                Vec3::new(x0, s0, z),
                Vec3::new(x1, s1, z),
                Vec3::new(x1, t1, zc),
                Vec3::new(x0, t0, zc),
                PAINT,
            );
        }
        b.quad(
            Vec3::new(x0, t0, wc),
            Vec3::new(x1, t1, wc),
            Vec3::new(x1, t1, -wc),
            Vec3::new(x0, t0, -wc),
            PAINT,
        );
        b.quad(
            Vec3::new(x0, u0, -w),
            Vec3::new(x1, u1, -w),
            Vec3::new(x1, u1, w),
            Vec3::new(x0, u0, w),
            UNDERSIDE,
        );
    }
    // the nose and the tail: a dark bumper below, paint above, and the lights
    for (x, facing) in [(d.front_x, 1.0f32), (d.rear_x, -1.0)] {
        let (t, s, u) = section(x);
        let m = u + BUMPER_SHARE * (s - u);
        let mut cap = |pts: &[Vec3], color| {
            for k in 1..pts.len() - 1 {
                if facing > 0.0 {
                    b.tri(pts[0], pts[k + 1], pts[k], color);
                } else {
                    b.tri(pts[0], pts[k], pts[k + 1], color);
                }
            }
        };
        cap(
            &[
                Vec3::new(x, u, -w),
                Vec3::new(x, u, w),
                Vec3::new(x, m, w),
                Vec3::new(x, m, -w),
            ],
            BUMPER,
        );
        cap(
            &[
                Vec3::new(x, m, -w),
                Vec3::new(x, m, w),
                Vec3::new(x, s, w),
                Vec3::new(x, t, wc),
                Vec3::new(x, t, -wc),
                Vec3::new(x, s, -w),
            ],
            PAINT,
        );
        // a light in each upper corner, standing 5 mm proud of the face
        let light = if facing > 0.0 { HEAD_LIGHT } else { TAIL_LIGHT };
        let xl = x + facing * 0.005;
        let (y0, y1) = (m + 0.45 * (s - m), s - 0.02);
        for side in [-1.0f32, 1.0] {
            let (z0, z1) = (side * (w - 0.06), side * (w - 0.36));
            cap(
                &[
                    Vec3::new(xl, y0, z0.min(z1)),
                    Vec3::new(xl, y0, z0.max(z1)),
                    Vec3::new(xl, y1, z0.max(z1)),
                    Vec3::new(xl, y1, z0.min(z1)),
                ],
                light,
            );
        }
    }
    greenhouse(&mut b, d);
    b.mesh()
}

/// The greenhouse on the waist: rear window, roof, windscreen; its sides are the side windows.
/// Stations: the rear window's foot, the roof's rear and front edges, the windscreen's foot.
fn greenhouse(b: &mut Builder, d: &BodyDims) {
    let belt = d.belt_y();
    let wb = d.half_width - CHAMFER_M;
    let wr = d.half_width - TUMBLEHOME_M;
    let stations = [
        (d.rear_axle_x - 0.45, belt, wb, GLASS),
        (d.rear_axle_x + 0.25, d.roof_y, wr, PAINT),
        (d.front_axle_x - 1.2, d.roof_y, wr, GLASS),
        (d.front_axle_x - 0.45, belt, wb, GLASS),
    ];
    for pair in stations.windows(2) {
        let ((x0, y0, w0, top), (x1, y1, w1, _)) = (pair[0], pair[1]);
        // top surface: glass (rear window, windscreen) or the painted roof
        b.quad(
            Vec3::new(x0, y0, w0),
            Vec3::new(x1, y1, w1),
            Vec3::new(x1, y1, -w1),
            Vec3::new(x0, y0, -w0),
            top,
        );
        // side windows from the belt up to the roof line, leaning in (tumblehome)
        for side in [-1.0f32, 1.0] {
            let pts = [
                Vec3::new(x0, belt, side * wb),
                Vec3::new(x1, belt, side * wb),
                Vec3::new(x1, y1, side * w1),
                Vec3::new(x0, y0, side * w0),
            ];
            if side > 0.0 {
                b.quad(pts[0], pts[1], pts[2], pts[3], GLASS);
            } else {
                b.quad(pts[3], pts[2], pts[1], pts[0], GLASS);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn positions(mesh: &Mesh) -> Vec<Vec3> {
        match mesh.attribute(Mesh::ATTRIBUTE_POSITION) {
            Some(bevy::mesh::VertexAttributeValues::Float32x3(v)) => {
                v.iter().map(|p| Vec3::from_array(*p)).collect()
            }
            _ => panic!("positions"),
        }
    }

    #[test]
    fn the_body_spans_the_cars_own_dimensions_and_clears_its_wheels() {
        let p = VehicleParams::default();
        let d = BodyDims::of(&p);
        let mesh = body_mesh(&d);
        let v = positions(&mesh);
        // few vertices: cheap for a software renderer
        assert!(v.len() < 1000, "{} vertices", v.len());
        let (min, max) = v
            .iter()
            .fold((Vec3::MAX, Vec3::MIN), |(a, b), p| (a.min(*p), b.max(*p)));
        // length: the shell's overhangs about the wheelbase; height: clearance to roof
        let overhangs = (d.front_x - d.front_axle_x) + (d.rear_axle_x - d.rear_x);
        // (the lights stand 5 mm proud of the nose and the tail)
        assert!((max.x - min.x - (p.wheelbase_m as f32 + overhangs + 0.01)).abs() < 1e-4);
        assert!((min.y - d.bottom_y).abs() < 1e-4 && (max.y - d.roof_y).abs() < 1e-4);
        assert!(
            (max.z - 0.5 * p.track_m as f32 - 0.02).abs() < 0.01 && (min.z + max.z).abs() < 1e-4
        );
        // the arches: no part of the body comes within the wheel's radius of a wheel centre
        // (in the side view), so the wheels show
        for ax in [d.front_axle_x, d.rear_axle_x] {
            let centre = Vec2::new(ax, d.wheel_centre_y);
            let nearest = v
                .iter()
                .map(|p| Vec2::new(p.x, p.y).distance(centre))
                .fold(f32::MAX, f32::min);
            assert!(
                nearest > d.wheel_radius,
                "a vertex {nearest} m from the wheel centre"
            );
        }
        // a greenhouse: glass faces above the belt line, the roof painted
        let colors = match mesh.attribute(Mesh::ATTRIBUTE_COLOR) {
            Some(bevy::mesh::VertexAttributeValues::Float32x4(c)) => c.clone(),
            _ => panic!("colors"),
        };
        let glass_above_belt = v
            .iter()
            .zip(&colors)
            .filter(|(p, c)| **c == GLASS && p.y > d.belt_y() + 0.1)
            .count();
        assert!(glass_above_belt > 6, "{glass_above_belt}");
    }
}
