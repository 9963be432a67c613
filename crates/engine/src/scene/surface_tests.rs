//! The scene reader on the pad's `surface`: presets and free values read, a scene without one is
//! dry and written as before, and every bad value is placed at its file:line:col and field.

use super::load::ron_options;
use super::schema::Scene;
use super::tests::{assert_at, err, parse};
use crate::vehicle::{Grip, SurfaceRegion, SurfaceSpec};

#[test]
fn a_surface_reads_presets_free_values_and_regions() {
    let s = parse(
        "(surface: (base: Wet, regions: [\n  (x_m: (20, 40), y_m: (-5, 5), grip: Ice),\n  \
         (x_m: (30, 35), y_m: (-5, 0), grip: Scale(0.4)),\n]))",
    )
    .unwrap();
    assert_eq!(s.surface.base, Grip::Wet);
    assert_eq!(
        s.surface.regions[1],
        SurfaceRegion {
            x_m: (30.0, 35.0),
            y_m: (-5.0, 0.0),
            grip: Grip::Scale(0.4),
        }
    );
    assert_eq!(s.surface.friction_scale_at(32.0, -1.0), 0.4);
    assert_eq!(s.surface.friction_scale_at(32.0, 1.0), 0.1);
    assert_eq!(s.surface.friction_scale_at(0.0, 0.0), 0.7);
}

#[test]
fn a_scene_without_a_surface_is_dry_and_is_written_without_one() {
    let s = parse("(duration_s: 2.0)").unwrap();
    assert!(s.surface.is_default());
    let text = ron::ser::to_string(&s).unwrap();
    assert!(!text.contains("surface"), "{text}");
    // and one with a surface keeps it through a round trip
    let split = Scene {
        surface: SurfaceSpec::named("split_mu").unwrap(),
        ..Scene::default()
    };
    let text = ron::ser::to_string(&split).unwrap();
    let back: Scene = ron_options().from_str(&text).unwrap();
    assert_eq!(back.surface, split.surface);
}

#[test]
fn bad_surfaces_are_placed_at_their_field() {
    // a free value out of range, in the base and in the second region
    let e = err("(\n  surface: (\n    base: Scale(0.0),\n  ),\n)");
    assert_at(&e, 3, 5, "surface.base");
    assert!(e.message.contains("0 is out of range"), "{e}");
    assert!(e.allowed.contains("0.05 <= s <= 1.5"), "{e}");
    let e = err(
        "(surface: (regions: [\n  (x_m: (0, 10), y_m: (-1, 1), grip: Snow),\n  \
         (x_m: (0, 10), y_m: (-1, 1), grip: Scale(2.5)),\n]))",
    );
    assert_at(&e, 3, 32, "surface.regions[1].grip");
    // an empty rectangle names the region and the extent
    let e = err(
        "(surface: (regions: [\n  (x_m: (0, 10), y_m: (-1, 1), grip: Snow),\n  \
         (x_m: (0, 10), y_m: (1, 1), grip: Ice),\n]))",
    );
    assert_at(&e, 3, 18, "surface.regions[1].y_m");
    assert!(e.message.contains("empty"), "{e}");
    let e = err("(surface: (regions: [(x_m: (5, -5), y_m: (-1, 1), grip: Ice)]))");
    assert_at(&e, 1, 23, "surface.regions[0].x_m");
    // a non-finite bound names its region too (RON writes inf and NaN)
    let e = err(
        "(surface: (regions: [\n  (x_m: (0, 10), y_m: (-1, 1), grip: Snow),\n  \
         (x_m: (0, inf), y_m: (-1, 1), grip: Ice),\n]))",
    );
    assert_at(&e, 3, 4, "surface.regions[1].x_m");
    assert_eq!(e.message, "element [1] = inf is not a finite number");
    let e = err("(surface: (base: Scale(NaN)))");
    assert_at(&e, 1, 12, "surface.base");
    // unknown presets and fields list what is allowed
    let e = err("(surface: (base: Gravel))");
    assert!(e.to_string().contains("Gravel"), "{e}");
    let e = err("(surface: (regions: [(x_m: (0, 1), y_m: (0, 1), grip: Ice, z_m: 1)]))");
    assert!(e.to_string().contains("z_m"), "{e}");
    let e = err("(surface: (regions: [(x_m: (0, 1), grip: Ice)]))");
    assert!(e.to_string().contains("y_m"), "{e}");
}
