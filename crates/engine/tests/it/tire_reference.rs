//! The built-in tire (Pacejka 2006, Table A3.1: 205/60R15, MF 5.2) against published cornering
//! stiffness data, computed from the model's own steady-state forces.
//!
//! Published values (quoted by McHenry Software's SMAC/MSMAC documentation,
//! <https://mchenrysoftware.com/medit32/readme/msmac/furtherreading.htm> and
//! <http://www.mchenrysoftware.com/medit32/readme/msmac/truck.trailertireproperties.htm>):
//!
//! - T. D. Gillespie, *Fundamentals of Vehicle Dynamics*, SAE 1992, pp. 347-355: radial passenger
//!   car tires have a cornering stiffness of about 15 % of the load per degree of slip angle,
//!   range 11-19 % per degree; low aspect ratio (0.60 and lower) performance tires "as much as
//!   25 % to 30 %";
//! - G. A. Tapia, "Extended Tire Testing", Calspan, Nov 1983 (NTIS PB 85 103604), p. 120:
//!   automobile tires generally 16-17 % of the load per degree.
//!
//! Per radian (x 180/pi): radial 6.3-10.9 (typical 8.6), low-aspect up to 14.3-17.2, Calspan
//! 9.2-9.7.

use tvdsim_engine::tire::TireModel;

const DEG: f64 = std::f64::consts::PI / 180.0;

/// Cornering coefficient -dFy/dalpha / Fz at zero slip, per radian, by a central difference of
/// the model's steady-state lateral force (slip angle in ISO sign, Fy < 0 for alpha > 0).
fn cornering_coefficient_per_rad(m: &TireModel, fz: f64) -> f64 {
    let h = 1e-5;
    let (_, fy_p) = m.steady_state(fz, 0.0, h);
    let (_, fy_m) = m.steady_state(fz, 0.0, -h);
    -(fy_p - fy_m) / (2.0 * h) / fz
}

#[test]
fn built_in_cornering_stiffness_lies_in_the_published_band_for_a_60_series_tire() {
    // The book's set as it is (LKY = 1), at its nominal load of 4 kN.
    let m = TireModel::default();
    assert_eq!(m.coefficients.lky, 1.0);
    let fz = m.coefficients.fnomin_n;
    let c = cornering_coefficient_per_rad(&m, fz);
    let per_degree = c * DEG;
    // 11.5 per radian = 0.201 of the load per degree: above Gillespie's ordinary radial band
    // (0.11-0.19 per degree) and Calspan's 0.16-0.17, below the 0.25-0.30 of low-aspect
    // performance tires: inside the published 0.11-0.30 per degree for this class (aspect 0.60).
    assert!(
        (0.11..=0.30).contains(&per_degree),
        "{per_degree} per degree"
    );
    assert!(
        per_degree > 0.19,
        "now inside the ordinary radial band: {per_degree}"
    );
    assert!(
        per_degree < 0.25,
        "now a low-aspect performance tire: {per_degree}"
    );
    assert!((c - 11.50).abs() < 0.01, "{c} per radian");
}

#[test]
fn built_in_lateral_force_is_linear_at_small_slip_angles() {
    // Gillespie's "cornering stiffness" is the slope of the linear range: the secant to 1 degree
    // must be within a few percent of the slope at zero (here 3 %), and beyond it the curve
    // bends ever more (the secant falls with the angle).
    let m = TireModel::default();
    let fz = 4000.0;
    let c0 = cornering_coefficient_per_rad(&m, fz) * fz;
    let secant = |a_deg: f64| {
        let (_, fy_p) = m.steady_state(fz, 0.0, a_deg * DEG);
        let (_, fy_m) = m.steady_state(fz, 0.0, -a_deg * DEG);
        -(fy_p - fy_m) / (2.0 * a_deg * DEG)
    };
    let s1 = secant(1.0);
    assert!(
        (s1 - c0).abs() < 0.03 * c0,
        "secant at 1 deg {s1} vs slope {c0}"
    );
    let secants: Vec<f64> = [1.0, 2.0, 4.0, 8.0].iter().map(|&a| secant(a)).collect();
    assert!(secants.windows(2).all(|w| w[1] < w[0]), "{secants:?}");
}

/// Regression: the calibration put LKY 1.8 on the built-in tire, 24 per radian of
/// load at the rear's static load (0.42 per degree), a race tire's stiffness. The tire a scene
/// uses now lies in the published band of its class at every static wheel load of the car.
#[test]
fn the_built_in_tire_as_the_car_uses_it_stays_in_the_passenger_tire_band() {
    let m = TireModel::new(tvdsim_engine::scene::builtin_tire());
    for corner in tvdsim_engine::vehicle::corners(&tvdsim_engine::vehicle::VehicleParams::default())
    {
        let per_degree = cornering_coefficient_per_rad(&m, corner.static_load_n) * DEG;
        assert!(
            (0.11..=0.30).contains(&per_degree),
            "{per_degree} per degree at {} N",
            corner.static_load_n
        );
    }
}
