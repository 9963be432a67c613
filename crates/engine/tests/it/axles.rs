//! Per-axle vehicle data (issue 26): each axle's own track, rates, toe and tire, as a scene
//! writes them; a scene giving one value for both runs as before, to the bit, and an axle's own
//! value moves the car's understeer the way vehicle dynamics says it must.

use std::path::Path;

use tvdsim_engine::analysis::{RunResult, run_scene, steady_part};
use tvdsim_engine::scene::{Scene, parse_scene};
use tvdsim_engine::vehicle::{Axle, AxleParams};

fn parse(text: &str) -> Scene {
    parse_scene(text, Path::new("axles.ron")).unwrap_or_else(|e| panic!("{text}: {e}"))
}

/// A steady circle: OD at 60 km/h, 2 degrees of steer from 0.2 s, 8 s; `extra` adds fields.
fn circle(extra: &str) -> Scene {
    parse(&format!(
        "(driveline: (kind: OD), duration_s: 8.0, \
         maneuver: (steer_deg: (initial: 0.0, points: [(0.2, 2.0)])), {extra})"
    ))
}

fn run(s: &Scene) -> RunResult {
    run_scene(s, |_| {}).expect("scene runs")
}

/// The understeer gradient measured on the steady part (deg/g): K = (delta - L r / v) / (v r)
/// with the mean speed v, yaw rate r and road-wheel steer delta (SAE J266's steady-state
/// definition, delta - L/R = K a_y).
fn understeer_deg_per_g(r: &RunResult) -> f64 {
    let steady = steady_part(&r.scene, &r.history);
    assert!(steady.len() > 100, "{}", steady.len());
    let n = steady.len() as f64;
    let v = steady.iter().map(|s| s.speed_kmh / 3.6).sum::<f64>() / n;
    let yaw = steady
        .iter()
        .map(|s| s.yaw_rate_degps.to_radians())
        .sum::<f64>()
        / n;
    let delta = steady
        .iter()
        .map(|s| s.command.steer_deg.to_radians())
        .sum::<f64>()
        / n;
    let k = (delta - r.scene.vehicle.wheelbase_m * yaw / v) / (v * yaw);
    k.to_degrees() * 9.81
}

/// Regression: a partial `rear: (...)` took its missing fields from the FRONT's defaults (the
/// one `Default` of the axle type), so a rear bar alone moved the rear roll centre to 0.08 m.
#[test]
fn a_partial_rear_axle_keeps_the_rear_defaults_and_an_axle_value_overrides_the_shared_one() {
    let s = parse("(vehicle: (track_m: 1.7, rear: (anti_roll_bar_npm: 5000.0, track_m: 1.6)))");
    let rear = &s.vehicle.rear;
    let defaults = AxleParams::rear_default();
    assert_eq!(rear.anti_roll_bar_npm, 5000.0);
    assert_eq!(rear.roll_centre_height_m, defaults.roll_centre_height_m);
    assert_eq!(rear.roll_camber, defaults.roll_camber);
    assert_eq!(rear.static_camber_deg, defaults.static_camber_deg);
    assert_eq!(rear.unsprung_mass_kg, defaults.unsprung_mass_kg);
    assert_eq!(s.vehicle.front, AxleParams::front_default());
    // the shared track for the front, the rear's own for the rear
    assert_eq!(s.vehicle.track_of(Axle::Front), 1.7);
    assert_eq!(s.vehicle.track_of(Axle::Rear), 1.6);
    let f = parse("(vehicle: (front: (toe_deg: 0.1)))");
    assert_eq!(f.vehicle.front.toe_deg, 0.1);
    assert_eq!(f.vehicle.front.anti_roll_bar_npm, 10_000.0);
    assert_eq!(f.vehicle.rear, AxleParams::rear_default());
    // a tire factor per axle overrides the shared one of its name, the others stay
    let t = parse("(tire: (scaling: (lmuy: 0.9, lky: 1.1), rear: (scaling: (lmuy: 0.8))))");
    let [front, rear] = Axle::BOTH.map(|a| t.tire.for_axle(a).coefficients().unwrap());
    let shared = t.tire.coefficients().unwrap();
    assert_eq!(front, shared);
    assert_eq!(rear.lmuy, shared.lmuy / 0.9 * 0.8);
    assert_eq!(rear.lky, shared.lky);
}

/// A scene that writes the shared values into each axle runs the very run of the scene that
/// writes them once: the per-axle path (two tire models, each axle's own rates and track) is
/// the shared one when the numbers agree.
#[test]
fn axle_values_equal_to_the_shared_ones_run_bit_for_bit_as_the_shared_ones() {
    let shared = circle("tire: (scaling: (lmuy: 0.9))");
    let per_axle = circle(
        "tire: (front: (scaling: (lmuy: 0.9)), rear: (scaling: (lmuy: 0.9))), \
         vehicle: (front: (track_m: 1.8, spring_npm: 15000.0, damper_nspm: 1500.0, \
         tire_vertical_stiffness_npm: 200000.0, toe_deg: 0.0), \
         rear: (track_m: 1.8, spring_npm: 15000.0, damper_nspm: 1500.0))",
    );
    assert!(per_axle.tire.is_per_axle());
    let (a, b) = (run(&shared), run(&per_axle));
    assert_eq!(a.history.len(), b.history.len());
    for (x, y) in a.history.iter().zip(&b.history) {
        assert_eq!(
            [x.x_m, x.y_m, x.heading_deg, x.yaw_rate_degps].map(f64::to_bits),
            [y.x_m, y.y_m, y.heading_deg, y.yaw_rate_degps].map(f64::to_bits),
            "t = {}",
            x.t_s
        );
    }
}

/// Each axle's own value moves the measured understeer gradient its textbook way (Milliken and
/// Milliken, *Race Car Vehicle Dynamics*, ch. 5 and 18; Gillespie ch. 6): less rear cornering
/// stiffness and a stiffer rear bar (more of the load transfer at the rear, where the tires'
/// load sensitivity then loses grip) take understeer away; less front cornering stiffness and
/// rear toe-in (the loaded outer rear wheel points into the turn) add it. So does a narrower
/// rear track at the same wheel rates: the rear's roll stiffness `t^2 (k/2 + bar)` falls with
/// the square of the track while its load transfer per unit of roll moment rises only as 1/t, so
/// less of the load transfer is at the rear (Milliken ch. 18, roll stiffness at fixed wheel
/// rates). (The test first expected the opposite, the fixed-roll-stiffness rule of thumb; the
/// run showed the model right and the expectation wrong.)
#[test]
fn an_axle_of_its_own_moves_the_understeer_gradient_the_expected_way() {
    let base = understeer_deg_per_g(&run(&circle("")));
    let k = |extra: &str| understeer_deg_per_g(&run(&circle(extra)));
    let softer_rear_tire = k("tire: (rear: (scaling: (lky: 0.75)))");
    let softer_front_tire = k("tire: (front: (scaling: (lky: 0.75)))");
    let stiff_rear_bar = k("vehicle: (rear: (anti_roll_bar_npm: 20000.0))");
    let narrow_rear = k("vehicle: (rear: (track_m: 1.6))");
    let rear_toe_in = k("vehicle: (rear: (toe_deg: 0.3))");
    eprintln!(
        "K deg/g: base {base:.3}, rear LKY 0.75 {softer_rear_tire:.3}, front LKY 0.75 \
         {softer_front_tire:.3}, rear bar 20 kN/m {stiff_rear_bar:.3}, rear track 1.6 m \
         {narrow_rear:.3}, rear toe-in 0.3 deg {rear_toe_in:.3}"
    );
    assert!(base > 0.0, "the default car understeers: {base}");
    assert!(softer_rear_tire < base, "{softer_rear_tire} vs {base}");
    assert!(softer_front_tire > base, "{softer_front_tire} vs {base}");
    assert!(stiff_rear_bar < base, "{stiff_rear_bar} vs {base}");
    assert!(narrow_rear > base, "{narrow_rear} vs {base}");
    assert!(rear_toe_in > base, "{rear_toe_in} vs {base}");
}

/// An axle's value out of its range is refused at its line and column, naming the field below
/// the axle and the range.
#[test]
fn an_axle_value_out_of_range_is_refused_at_its_line_and_column() {
    for (text, field, says) in [
        (
            "(vehicle: (rear: (toe_deg: 5.0)))",
            "vehicle.rear.toe_deg",
            "toe-in",
        ),
        (
            "(vehicle: (front: (track_m: 4.0)))",
            "vehicle.front.track_m",
            "96/53/EC",
        ),
        (
            "(vehicle: (rear: (spring_npm: -1.0)))",
            "vehicle.rear.spring_npm",
            "> 0",
        ),
        (
            "(tire: (rear: (scaling: (lmuy: 0.0))))",
            "tire.rear.scaling.lmuy",
            "LMUY",
        ),
    ] {
        let e = parse_scene(text, Path::new("axles.ron")).unwrap_err();
        // at the field's name: one line, the column of `name:` (1-based)
        let key = field.rsplit('.').next().unwrap();
        let col = text.find(&format!("{key}:")).unwrap() + 1;
        assert_eq!((e.field.as_str(), e.line, e.column), (field, 1, col), "{e}");
        assert!(e.allowed.contains(says), "{e}");
    }
}

/// A sweep addresses an axle's own values by their scene paths, though a scene leaves them out
/// while unset: the sweep's scene tree holds them (`null`, the toe as 0, a per-axle tire as its
/// empty structure), and the rear's other fields keep the rear's values.
#[test]
fn a_sweep_sets_an_axles_own_values_by_their_paths() {
    use tvdsim_engine::sweep::{ParameterValue, set_parameters};
    let num = |p: &str, x: f64| (p.to_string(), ParameterValue::Number(x));
    let s = set_parameters(
        &Scene::default(),
        &[
            num("vehicle.rear.track_m", 1.55),
            num("vehicle.front.toe_deg", 0.1),
            num("tire.rear.scaling.lmuy", 0.8),
        ],
    )
    .unwrap();
    assert_eq!(s.vehicle.track_of(Axle::Rear), 1.55);
    assert_eq!(s.vehicle.track_of(Axle::Front), 1.8);
    assert_eq!(s.vehicle.front.toe_deg, 0.1);
    assert_eq!(s.vehicle.rear.roll_centre_height_m, 0.12);
    assert_eq!(s.tire.rear.scaling.lmuy, Some(0.8));
    assert_eq!(s.tire.front, Default::default());
    // and refuses an axle value out of range, naming its path
    let e = set_parameters(&Scene::default(), &[num("vehicle.rear.toe_deg", 9.0)]).unwrap_err();
    assert_eq!(e.path, "vehicle.rear.toe_deg");
}
