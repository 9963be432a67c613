//! The driver's geometry on paths with known answers.

use super::{PurePursuit, TargetPath};

fn driver() -> PurePursuit {
    PurePursuit {
        look_ahead_s: 1.0,
        min_look_ahead_m: 4.0,
        wheelbase_m: 2.6,
    }
}

#[test]
fn on_a_straight_path_the_car_on_the_line_steers_straight_and_an_offset_car_steers_back() {
    let path = TargetPath::new(vec![[0.0, 0.0], [100.0, 0.0]], false);
    let d = driver();
    assert_eq!(d.curvature(&path, [10.0, 0.0], 0.0, 10.0), 0.0);
    // 0.5 m to the left, heading along the path, look-ahead 10 m: the goal is 10 m ahead on the
    // line, so y_g = -0.5 m and l^2 = 100.25 m^2: kappa = -1 / 100.25 (Coulter's 2 y / l^2).
    let k = d.curvature(&path, [10.0, 0.5], 0.0, 10.0);
    assert!((k - (-1.0 / 100.25)).abs() < 1e-12, "{k}");
    // Mirror image to the right.
    let k = d.curvature(&path, [10.0, -0.5], 0.0, 10.0);
    assert!((k - 1.0 / 100.25).abs() < 1e-12, "{k}");
}

#[test]
fn on_a_circle_a_car_on_it_gets_the_circles_curvature() {
    for (sign, radius) in [(1.0, 40.0), (-1.0, 40.0), (1.0, 100.0)] {
        let path = TargetPath::circle([0.0, 0.0], 0.0, radius, sign, 3600);
        let d = driver();
        // At the start point heading along the tangent, any look-ahead chord of a circle gives
        // exactly the circle's curvature: kappa = 2 sin(alpha) / l with l = 2 R sin(alpha). The
        // polyline's goal point lies on a chord, inside the circle by at most R (1 - cos(pi/N))
        // (38 um at R = 100 m), against a lateral offset y_g of about 8 cm at l = 4 m: 0.1 %.
        for speed in [3.0, 10.0, 25.0] {
            let k = d.curvature(&path, [0.0, 0.0], 0.0, speed);
            assert!(
                (k - sign / radius).abs() < 1e-3 / radius,
                "R {radius}, sign {sign}, v {speed}: kappa {k}"
            );
            let delta = d.steer_rad(&path, [0.0, 0.0], 0.0, speed);
            assert!((delta - (2.6 * sign / radius).atan()).abs() < 1e-3 * 2.6 / radius);
        }
        // A quarter of the way round, the same.
        let p = path.point_at(path.length_m() / 4.0);
        let k = d.curvature(&path, p, sign * std::f64::consts::FRAC_PI_2, 10.0);
        assert!((k - sign / radius).abs() < 1e-3 / radius, "{k}");
    }
}

#[test]
fn projection_gives_the_signed_distance_from_the_path() {
    let path = TargetPath::circle([0.0, 0.0], 0.0, 40.0, 1.0, 720);
    // The centre is at (0, 40); a point 1 m inside the circle at the start is 1 m to the left.
    let p = path.project([0.0, 1.0]).unwrap();
    assert!((p.lateral_error_m - 1.0).abs() < 1e-3, "{p:?}");
    let p = path.project([0.0, -2.0]).unwrap();
    assert!((p.lateral_error_m + 2.0).abs() < 1e-3, "{p:?}");
    assert!((path.length_m() - std::f64::consts::TAU * 40.0).abs() < 0.01);
}
