//! Road surfaces on the pad, with real physics: the shipped scenes of `scenes/surfaces/` run and
//! each test asserts measured numbers against what the friction scale says they should be.

use crate::common::repo;

use tvdsim_engine::analysis::{RunResult, run_scene};
use tvdsim_engine::driveline::{DrivelineKind, DrivelineSpec};
use tvdsim_engine::scene::{Scene, load_scene};
use tvdsim_engine::sim::Sample;
use tvdsim_engine::tire::{MfCoefficients, combined_forces};
use tvdsim_engine::vehicle::{GRAVITY_MPS2, Grip, SurfaceSpec};

fn shipped(name: &str) -> Scene {
    let path = repo(format!("scenes/surfaces/{name}.ron"));
    load_scene(&path).unwrap_or_else(|e| panic!("{e}"))
}

fn run(scene: &Scene) -> RunResult {
    run_scene(scene, |_| {}).expect("scene runs")
}

fn mean(xs: &[&Sample], f: impl Fn(&Sample) -> f64) -> f64 {
    assert!(!xs.is_empty());
    xs.iter().map(|s| f(s)).sum::<f64>() / xs.len() as f64
}

/// The samples from `from_s` on whose four wheels stand on friction scale `scale`, until the
/// first one that does not (one stretch of road).
fn stretch(r: &RunResult, from_s: f64, scale: f64) -> Vec<&Sample> {
    r.history
        .iter()
        .skip_while(|s| s.t_s < from_s || s.wheels.iter().any(|w| w.mu_scale != scale))
        .take_while(|s| s.wheels.iter().all(|w| w.mu_scale == scale))
        .collect()
}

#[test]
fn a_car_on_a_steady_circle_loses_its_grip_on_an_ice_patch_and_regains_it_after() {
    let scene = shipped("ice_patch");
    let ice = scene.surface.regions[0].grip.scale();
    assert_eq!(ice, Grip::Ice.scale());
    let r = run(&scene);

    // The patch's friction bound: the tire's peak lateral friction at the static corner load,
    // times the patch's scale, times g (the whole car sliding at its tires' peak).
    let corner_load_n = scene.vehicle.mass_kg * GRAVITY_MPS2 / 4.0;
    let mu_dry = (1..=300)
        .map(|k| {
            combined_forces(
                &MfCoefficients::default(),
                corner_load_n,
                0.0,
                f64::from(k) * 1e-3,
                0.0,
            )
            .fy_n
            .abs()
                / corner_load_n
        })
        .fold(0.0, f64::max);
    let bound_mps2 = ice * mu_dry * GRAVITY_MPS2;

    // On dry asphalt before the patch: the steady circle of 3 degrees (5.0 m/s^2, R 54.6 m).
    let before: Vec<_> = stretch(&r, 1.0, 1.0);
    let dry_ay = mean(&before, |s| s.lateral_accel_mps2);
    let dry_r = mean(&before, |s| {
        s.speed_kmh / 3.6 / s.yaw_rate_degps.to_radians()
    });
    assert!(dry_ay > 4.5 && dry_ay < 5.5, "dry a_y {dry_ay} m/s^2");
    assert!(
        before.len() > 30,
        "{} samples before the patch",
        before.len()
    );
    assert!(
        dry_ay > 3.0 * bound_mps2,
        "the circle asks more than the ice gives"
    );

    // On the ice, once the tires' transient has settled (0.2 s, a few relaxation lengths at
    // 16.6 m/s), the lateral acceleration is the ice's bound: the circle needs five times it.
    let on = stretch(&r, 0.0, ice);
    assert!(on.len() > 60, "{} samples on the ice", on.len());
    let settled: Vec<_> = on
        .iter()
        .copied()
        .filter(|s| s.t_s > on[0].t_s + 0.2)
        .collect();
    let ice_ay = mean(&settled, |s| s.lateral_accel_mps2);
    let ice_r = mean(&settled, |s| {
        s.speed_kmh / 3.6 / s.yaw_rate_degps.to_radians()
    });
    assert!(
        (ice_ay / bound_mps2 - 1.0).abs() < 0.15,
        "a_y on ice {ice_ay} m/s^2 against the bound {bound_mps2} (mu {mu_dry} x {ice} x g)"
    );
    assert!(
        settled
            .iter()
            .all(|s| s.lateral_accel_mps2 < 1.3 * bound_mps2),
        "no sample above the ice's bound"
    );
    assert!(
        ice_r > 4.0 * dry_r,
        "path radius {ice_r} m on ice, {dry_r} m dry"
    );

    eprintln!(
        "dry a_y {dry_ay:.3} m/s^2 R {dry_r:.1} m; ice a_y {ice_ay:.3} m/s^2 (bound \
         {bound_mps2:.3}) R {ice_r:.1} m"
    );
    // Back on dry asphalt, 0.5 s after the last wheel left the ice, the same circle again.
    let after = stretch(&r, on.last().unwrap().t_s, 1.0);
    let regained: Vec<_> = after
        .iter()
        .copied()
        .filter(|s| s.t_s > after[0].t_s + 0.5)
        .collect();
    assert!(regained.len() > 100);
    let back_ay = mean(&regained, |s| s.lateral_accel_mps2);
    assert!(
        (back_ay / dry_ay - 1.0).abs() < 0.03,
        "a_y back on dry {back_ay}, before {dry_ay}"
    );
    // and the wheels over the patch reported the patch, the ones off it dry
    assert!(r.history.iter().all(|s| {
        s.wheels
            .iter()
            .all(|w| w.mu_scale == 1.0 || w.mu_scale == ice)
    }));
}

/// The heading (deg) and the rear wheels' spin (rad/s) at `t_s`.
fn at(r: &RunResult, t_s: f64) -> (f64, f64, f64) {
    let s = r
        .history
        .iter()
        .find(|s| s.t_s >= t_s - 1e-9)
        .expect("sample");
    (
        s.heading_deg,
        s.wheels[2].omega_radps,
        s.wheels[3].omega_radps,
    )
}

#[test]
fn a_split_mu_launch_yaws_a_solid_axle_towards_the_ice_and_spins_an_open_diffs_ice_wheel() {
    // Full-throttle launch (the speed controller, 60 km/h asked from rest), left wheels on ice
    // (0.1), right on dry asphalt.
    //
    // Solid axle: both rear wheels turn alike, so both slip alike and each gives its own road's
    // friction: the dry right wheel pushes about ten times the ice left wheel, a yaw moment
    // (Fx_r - Fx_l) t / 2 to the left, towards the ice, that the front tires cannot hold.
    //
    // Open differential: the torque is split equally and capped by the ice wheel, so both rear
    // forces are about the ice wheel's and there is (almost) no yaw moment; the spare torque
    // spins the ice wheel up (its only brake is its inertia), while the car creeps forward.
    let split = shipped("split_mu_launch");
    assert_eq!(split.surface, SurfaceSpec::named("split_mu").unwrap());
    let od = run(&split);
    let mut sa_scene = split.clone();
    sa_scene.driveline = DrivelineSpec::default_for(DrivelineKind::SolidAxle);
    let sa = run(&sa_scene);
    let t = 1.0;
    let (sa_heading, sa_rl, sa_rr) = at(&sa, t);
    let (od_heading, od_rl, od_rr) = at(&od, t);
    eprintln!(
        "at {t} s: SA heading {sa_heading:.2} deg, rear {sa_rl:.1} rad/s; OD heading \
         {od_heading:.3} deg, rl {od_rl:.1} rr {od_rr:.2} rad/s"
    );
    assert!(
        sa_heading > 5.0,
        "SA heading {sa_heading} deg at {t} s (positive = left, the ice side)"
    );
    assert!(
        od_heading.abs() < 0.5,
        "OD heading {od_heading} deg at {t} s"
    );
    assert_eq!(sa_rl, sa_rr, "a solid axle's wheels turn alike");
    assert!(
        od_rl > 20.0 * od_rr,
        "OD: ice wheel {od_rl} rad/s, dry wheel {od_rr} rad/s"
    );
    // The dry wheel of the open diff rolls with the car (it carries only the ice wheel's torque).
    let od_speed = od
        .history
        .iter()
        .find(|s| s.t_s >= t - 1e-9)
        .unwrap()
        .speed_kmh
        / 3.6;
    assert!(
        (od_rr * split.vehicle.wheel_radius_m / od_speed - 1.0).abs() < 0.1,
        "OD dry wheel {od_rr} rad/s at {od_speed} m/s"
    );
}

#[test]
fn a_dry_surface_written_out_is_the_run_without_one_bit_for_bit() {
    // A base of Scale(1.0) under a region of Dry is the tire's own friction everywhere: the same
    // run, sample for sample, as the scene without a surface.
    let mut plain = shipped("ice_patch");
    plain.surface = SurfaceSpec::default();
    plain.duration_s = 1.0;
    let mut written = plain.clone();
    written.surface.base = Grip::Scale(1.0);
    written.surface.regions = SurfaceSpec::named("split_mu").unwrap().regions;
    written.surface.regions[0].grip = Grip::Dry;
    assert_eq!(run(&plain).history, run(&written).history);
}
