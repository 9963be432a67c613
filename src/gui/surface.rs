//! The road surfaces on the pad: one flat quad per surface region (and one for the base when it is
//! not dry asphalt), colored by preset, laid just above the pad so they do not flicker against it
//! (z-fighting) and below the grid lines, which stay visible over them.

use bevy::prelude::*;

use super::WindowSet;
use crate::vehicle::{Grip, PadSurface, SurfaceSpec};

/// A drawn surface quad (all are replaced when the run's surface changes).
#[derive(Component)]
struct SurfaceQuad;

/// The drawn quads end here (m from the start): the pad mesh is 8 km across.
const DRAWN_REACH_M: f64 = 4000.0;
/// Height of the base quad above the pad mesh's top (m; the mesh lies at -0.002 m).
const BASE_HEIGHT_M: f32 = -0.001;
/// The regions are stacked from here up to [`TOP_HEIGHT_M`], each later one higher (m), below the
/// grid lines at 0.01 m.
const FIRST_HEIGHT_M: f32 = 0.001;
const TOP_HEIGHT_M: f32 = 0.008;

/// The surfaces, redrawn whenever a (re)start sets the run's surface.
pub fn plugin(app: &mut App) {
    app.add_systems(Update, draw_surfaces.in_set(WindowSet::Views));
}

/// A preset's color, legible against the dark asphalt and against each other: wet asphalt dark
/// blue, snow white, ice pale cyan, a free value from pale yellow (no grip) to asphalt (dry).
fn color(grip: Grip) -> (Color, f32) {
    match grip {
        Grip::Dry => (Color::srgb(0.22, 0.22, 0.24), 0.95),
        Grip::Wet => (Color::srgb(0.12, 0.18, 0.34), 0.3),
        Grip::Snow => (Color::srgb(0.93, 0.94, 0.97), 0.9),
        Grip::Ice => (Color::srgb(0.62, 0.86, 0.96), 0.15),
        Grip::Scale(s) => {
            let t = (s as f32).clamp(0.0, 1.0);
            let (lo, hi) = ([0.95, 0.82, 0.35], [0.22, 0.22, 0.24]);
            let c: [f32; 3] = std::array::from_fn(|k| lo[k] + (hi[k] - lo[k]) * t);
            (Color::srgb(c[0], c[1], c[2]), 0.6)
        }
    }
}

/// The quads of a surface: (centre (x, z) and size (x, z) in Bevy axes, height, grip), in drawing
/// order.
fn quads(surface: &SurfaceSpec) -> Vec<(Vec2, Vec2, f32, Grip)> {
    let mut out = Vec::new();
    if surface.base != Grip::Dry {
        let size = 2.0 * DRAWN_REACH_M as f32;
        out.push((Vec2::ZERO, Vec2::splat(size), BASE_HEIGHT_M, surface.base));
    }
    let n = surface.regions.len().max(1) as f32;
    for (k, r) in surface.regions.iter().enumerate() {
        let clip = |(lo, hi): (f64, f64)| {
            (
                lo.clamp(-DRAWN_REACH_M, DRAWN_REACH_M) as f32,
                hi.clamp(-DRAWN_REACH_M, DRAWN_REACH_M) as f32,
            )
        };
        let (x0, x1) = clip(r.x_m);
        let (y0, y1) = clip(r.y_m);
        if x1 <= x0 || y1 <= y0 {
            continue; // wholly beyond the drawn pad
        }
        // ISO y (left) is Bevy's -z.
        let centre = Vec2::new(0.5 * (x0 + x1), -0.5 * (y0 + y1));
        let size = Vec2::new(x1 - x0, y1 - y0);
        let height = FIRST_HEIGHT_M + (TOP_HEIGHT_M - FIRST_HEIGHT_M) * k as f32 / n;
        out.push((centre, size, height, r.grip));
    }
    out
}

fn draw_surfaces(
    mut commands: Commands,
    surface: Option<Res<PadSurface>>,
    drawn: Query<Entity, With<SurfaceQuad>>,
    mut meshes: ResMut<Assets<Mesh>>,
    mut materials: ResMut<Assets<StandardMaterial>>,
) {
    let Some(surface) = surface else { return };
    if !surface.is_changed() {
        return;
    }
    for e in &drawn {
        commands.entity(e).despawn();
    }
    for (centre, size, height, grip) in quads(&surface.0) {
        let (base_color, perceptual_roughness) = color(grip);
        commands.spawn((
            SurfaceQuad,
            Mesh3d(meshes.add(Plane3d::default().mesh().size(size.x, size.y))),
            MeshMaterial3d(materials.add(StandardMaterial {
                base_color,
                perceptual_roughness,
                ..default()
            })),
            Transform::from_xyz(centre.x, height, centre.y),
        ));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vehicle::SurfaceRegion;

    #[test]
    fn regions_are_placed_in_bevy_axes_clipped_to_the_pad_and_stacked_in_order() {
        let mut s = SurfaceSpec::named("split_mu").unwrap();
        s.regions.push(SurfaceRegion {
            x_m: (90.0, 110.0),
            y_m: (-20.0, 30.0),
            grip: Grip::Snow,
        });
        let q = quads(&s);
        assert_eq!(q.len(), 2, "a dry base is the pad itself");
        // split-mu's ice: x from -50 m to the drawn edge, y left of 0 (Bevy -z)
        assert_eq!(q[0].0, Vec2::new(1975.0, -2000.0));
        assert_eq!(q[0].1, Vec2::new(4050.0, 4000.0));
        assert_eq!(q[1].0, Vec2::new(100.0, -5.0));
        assert_eq!(q[1].1, Vec2::new(20.0, 50.0));
        assert!(q[1].2 > q[0].2 && q[1].2 < 0.01);
        let wet = SurfaceSpec {
            base: Grip::Wet,
            regions: Vec::new(),
        };
        assert_eq!(quads(&wet)[0].2, BASE_HEIGHT_M);
    }
}
