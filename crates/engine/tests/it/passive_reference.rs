//! The passive car's yaw-rate error is measured against the reference the controller would
//! follow with the car's own understeer gradient: on its steady circle the gradient that circle
//! measures (ISO 4138), in the maneuver table the one its driveline's dry circle measured, never
//! the single-track model's stand-in when a measured one exists (issue 26).

use tvdsim_engine::analysis::maneuver::yaw_rate_rms_error_degps;
use tvdsim_engine::analysis::{
    RunResult, controller_reference_series_degps, passive_circle_scene, run_scene,
};
use tvdsim_engine::driveline::DrivelineKind;
use tvdsim_engine::maneuvers::{Maneuver, SuiteOptions, run_suite};
use tvdsim_engine::scene::Scene;
use tvdsim_engine::sim::build_car;
use tvdsim_engine::vehicle::YawController;

fn metric(r: &RunResult, name: &str) -> f64 {
    r.summary.metrics.as_ref().unwrap()[name].unwrap()
}

/// The passive circle of `scene`'s car, run.
fn circle(scene: &Scene) -> (RunResult, YawController) {
    let s = passive_circle_scene(scene);
    let ctl = build_car(&s).unwrap().yaw_control;
    (run_scene(&s, |_| {}).unwrap(), ctl)
}

/// RMS of yaw rate minus `reference` (deg/s) over the samples with `lo <= a_y <= hi` (m/s^2).
fn rms_where(r: &RunResult, reference: &[f64], lo: f64, hi: f64) -> f64 {
    let e: Vec<f64> = r
        .history
        .iter()
        .zip(reference)
        .filter(|(s, _)| s.t_s >= 0.0 && (lo..=hi).contains(&s.lateral_accel_mps2.abs()))
        .map(|(s, r)| s.yaw_rate_degps - r)
        .collect();
    assert!(e.len() > 100, "{} samples", e.len());
    (e.iter().map(|x| x * x).sum::<f64>() / e.len() as f64).sqrt()
}

/// (reference with the gradient `k` deg/g, the measured part's times, yaw rates and reference).
fn reference_with(ctl: &YawController, k: Option<f64>, r: &RunResult) -> Vec<f64> {
    let mut c = ctl.clone();
    c.spec.understeer_gradient_deg_per_g = k;
    controller_reference_series_degps(&c, &r.history)
}

fn measured_part(r: &RunResult, reference: &[f64]) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let mut t = Vec::new();
    let mut yaw = Vec::new();
    let mut rf = Vec::new();
    for (s, x) in r.history.iter().zip(reference) {
        if s.t_s >= 0.0 {
            t.push(s.t_s);
            yaw.push(s.yaw_rate_degps);
            rf.push(*x);
        }
    }
    (t, yaw, rf)
}

#[test]
fn the_passive_circles_error_is_against_the_gradient_it_measures_and_near_zero_in_steady_state() {
    let base = Scene::default();
    let (r, ctl) = circle(&base);
    let k = metric(&r, "understeer_gradient_deg_per_g");
    let model_k = tvdsim_engine::vehicle::understeer_gradient_deg_per_g(
        ctl.model.understeer_gradient_rad_per_mps2(),
    );
    let own = reference_with(&ctl, Some(k), &r);
    let stand_in = reference_with(&ctl, None, &r);
    // The row's metric is the RMS against the car's own measured gradient, not the stand-in.
    let (t, yaw, rf) = measured_part(&r, &own);
    let against_own = yaw_rate_rms_error_degps(&t, &yaw, &rf, 0.0).unwrap();
    let (_, _, rf_model) = measured_part(&r, &stand_in);
    let against_model = yaw_rate_rms_error_degps(&t, &yaw, &rf_model, 0.0).unwrap();
    let row = metric(&r, "yaw_rate_rms_error_degps");
    eprintln!(
        "measured K {k:.3} deg/g, single-track K {model_k:.3} deg/g; RMS error over the run: \
         own {against_own:.4}, stand-in {against_model:.4}, row {row:.4} deg/s"
    );
    assert_eq!(row.to_bits(), against_own.to_bits());
    assert!((k - model_k).abs() > 0.05, "the two gradients differ");
    assert_ne!(row.to_bits(), against_model.to_bits());
    // In the linear range the gradient is fitted over (0.5 to 3 m/s^2), the steady yaw rate
    // v delta / (L + K v^2) with the car's own K is the car's: the error is a small part of the
    // yaw rate (about 8 deg/s at 3 m/s^2 on the 40 m circle), smaller than the stand-in's.
    let steady_own = rms_where(&r, &own, 0.5, 3.0);
    let steady_model = rms_where(&r, &stand_in, 0.5, 3.0);
    eprintln!("linear range RMS: own {steady_own:.4}, stand-in {steady_model:.4} deg/s");
    assert!(steady_own < 0.05, "{steady_own} deg/s");
    assert!(steady_own < steady_model, "{steady_own} vs {steady_model}");
}

/// Moving the CG rearwards (less load on the front tires, whose cornering stiffness then falls
/// less than the rear's rises) lowers the understeer gradient; the circle's reference follows the
/// car it measured.
#[test]
fn a_car_with_its_cg_moved_back_measures_another_gradient_and_is_measured_against_it() {
    let base = Scene::default();
    let mut back = base.clone();
    back.vehicle.cg_to_front_axle_m += 0.15;
    let (r0, _) = circle(&base);
    let (r1, ctl1) = circle(&back);
    let (k0, k1) = (
        metric(&r0, "understeer_gradient_deg_per_g"),
        metric(&r1, "understeer_gradient_deg_per_g"),
    );
    eprintln!("K: CG as built {k0:.3}, 0.15 m back {k1:.3} deg/g");
    assert!(k1 < k0 - 0.1, "{k0} -> {k1}");
    let own = reference_with(&ctl1, Some(k1), &r1);
    let (t, yaw, rf) = measured_part(&r1, &own);
    let against_own = yaw_rate_rms_error_degps(&t, &yaw, &rf, 0.0).unwrap();
    assert_eq!(
        metric(&r1, "yaw_rate_rms_error_degps").to_bits(),
        against_own.to_bits()
    );
    assert!(rms_where(&r1, &own, 0.5, 3.0) < 0.05);
}

/// The suite's passive rows get their driveline's measured gradient whatever maneuvers are
/// asked for: before, a car without actuators ran no circle for the step steer alone, and its
/// passive rows fell back to the single-track model's gradient.
#[test]
fn the_suites_passive_step_steer_error_does_not_depend_on_which_maneuvers_run() {
    let dir = tempfile::tempdir().unwrap();
    let run = |maneuvers: Vec<Maneuver>| {
        run_suite(&SuiteOptions {
            maneuvers,
            drivelines: vec![DrivelineKind::OpenDiff],
            surface: Some("dry".into()),
            out_dir: dir.path().to_path_buf(),
            car: Default::default(),
        })
        .unwrap()
    };
    let error = |rows: &[tvdsim_engine::maneuvers::Row]| {
        rows.iter()
            .find(|r| r.maneuver == "step_steer" && r.control == "passive")
            .and_then(|r| r.metrics["yaw_rate_rms_error_degps"])
            .unwrap()
    };
    let alone = error(&run(vec![Maneuver::StepSteer]));
    let with_circle = run(vec![Maneuver::SteadyCircle, Maneuver::StepSteer]);
    eprintln!("passive OD step steer RMS error: {alone:.4} deg/s");
    assert_eq!(alone.to_bits(), error(&with_circle).to_bits());
    // and the circle's own row is measured against the gradient in the same row
    let c = with_circle
        .iter()
        .find(|r| r.maneuver == "steady_circle")
        .unwrap();
    assert!(c.metrics["understeer_gradient_deg_per_g"].is_some());
    assert!(c.metrics["yaw_rate_rms_error_degps"].is_some());
}
