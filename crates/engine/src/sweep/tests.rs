//! The plan reader's tests: expansion orders and counts, ranges, draws, Latin hypercube strata,
//! hashes, and the positions of errors.

use std::path::{Path, PathBuf};

use super::*;
use crate::driveline::DrivelineSpec;
use crate::scene::Scene;

/// The repository's root (two folders above this crate's).
fn repo_root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .ancestors()
        .nth(2)
        .unwrap()
}

/// A plan "file" in the repository root, so `scenes/paper/...` resolves as in a user's plan.
fn at_root() -> PathBuf {
    repo_root().join("test.sweep.ron")
}

fn plan(text: &str) -> SweepPlan {
    parse_plan(text, &at_root()).unwrap_or_else(|e| panic!("{e}"))
}

fn error(text: &str) -> String {
    let e = match parse_plan(text, &at_root()) {
        Ok(p) => p.points().expect_err("the plan should be refused"),
        Err(e) => e,
    };
    // Relative to the root, so the text can be compared.
    e.to_string()
        .replace(&format!("{}/", repo_root().display()), "")
}

fn ratios(s: &Scene) -> (f64, f64) {
    match &s.driveline {
        DrivelineSpec::RavTvd(r) => (r.ratios.i_sl, r.ratios.i_ss),
        other => panic!("not a Rav-TVD: {other:?}"),
    }
}

fn num(v: &ParameterValue) -> f64 {
    match v {
        ParameterValue::Number(x) => *x,
        ParameterValue::Text(t) => panic!("not a number: {t}"),
    }
}

const SMALLEST: &str = r#"Sweep(base: "scenes/paper/rav_b1_no_steer.ron", parameters: [(path: "driveline.i_sl", values: [1.35, 1.5, 1.65])])"#;

#[test]
fn the_smallest_plan_expands_to_three_scenes_with_their_i_sl() {
    let p = plan(SMALLEST);
    assert_eq!(p.parameter_paths(), ["driveline.i_sl"]);
    let points = p.points().unwrap();
    assert_eq!(points.len(), 3);
    for (k, (pt, want)) in points.iter().zip([1.35, 1.5, 1.65]).enumerate() {
        assert_eq!(pt.index, k);
        assert_eq!(ratios(&pt.scene), (want, 2.0));
        assert_eq!(
            pt.values,
            [("driveline.i_sl".to_string(), ParameterValue::Number(want))]
        );
        // Everything else is the base scene's: its B1 schedule, its name.
        assert_eq!(pt.scene.maneuver, p.base().maneuver);
        assert_eq!(pt.scene.name, "paper-rav-b1-no-steer");
        assert_eq!(pt.hash, scene_hash(&pt.scene));
    }
}

#[test]
fn a_grid_varies_the_last_parameter_fastest() {
    let p = plan(
        r#"Sweep(
            base: "scenes/paper/rav_b1_no_steer.ron",
            parameters: [
                (path: "vehicle.mass_kg", values: [1100, 1300]),
                (path: "maneuver.steer_deg.initial", values: [1.0, 3.0, 5.0]),
            ],
        )"#,
    );
    let got: Vec<(f64, f64)> = p
        .points()
        .unwrap()
        .iter()
        .map(|pt| {
            (
                pt.scene.vehicle.mass_kg,
                pt.scene.maneuver.steer_deg.initial,
            )
        })
        .collect();
    let mut want = Vec::new();
    for m in [1100.0, 1300.0] {
        for s in [1.0, 3.0, 5.0] {
            want.push((m, s));
        }
    }
    assert_eq!(got, want);
}

#[test]
fn zip_pairs_values_and_refuses_lists_of_two_lengths() {
    let p = plan(
        r#"Sweep(base: "scenes/paper/rav_b1_no_steer.ron", combine: Zip, parameters: [
            (path: "driveline.i_sl", values: [1.4, 1.6]),
            (path: "driveline.i_ss", values: [1.9, 2.2]),
        ])"#,
    );
    let got: Vec<_> = p
        .points()
        .unwrap()
        .iter()
        .map(|pt| ratios(&pt.scene))
        .collect();
    assert_eq!(got, [(1.4, 1.9), (1.6, 2.2)]);
    assert_eq!(
        error(
            "Sweep(base: \"scenes/paper/rav_b1_no_steer.ron\", combine: Zip, parameters: [\n  (path: \"driveline.i_sl\", values: [1.4, 1.6]),\n  (path: \"driveline.i_ss\", values: [1.9, 2.2, 2.4]),\n])"
        ),
        "test.sweep.ron:3:10: field driveline.i_ss: Zip needs lists of one length: `driveline.i_ss` has 3 values, \
         `driveline.i_sl` has 2 (allowed: 2 values, or combine: Grid)"
    );
}

#[test]
fn one_at_a_time_varies_each_alone_around_the_base() {
    let p = plan(
        r#"Sweep(base: "scenes/paper/rav_b1_no_steer.ron", combine: OneAtATime, parameters: [
            (path: "driveline.i_sl", values: [1.2, 1.8]),
            (path: "driveline.ratios.i_ss", values: [1.9, 2.1, 2.3]),
        ])"#,
    );
    let points = p.points().unwrap();
    let got: Vec<_> = points.iter().map(|pt| ratios(&pt.scene)).collect();
    assert_eq!(
        got,
        [(1.2, 2.0), (1.8, 2.0), (1.5, 1.9), (1.5, 2.1), (1.5, 2.3)]
    );
    // The column of the parameter not varied shows the base's value.
    assert_eq!(
        points[0].values[1],
        (
            "driveline.ratios.i_ss".to_string(),
            ParameterValue::Number(2.0)
        )
    );
    assert_eq!(
        points[4].values[0],
        ("driveline.i_sl".to_string(), ParameterValue::Number(1.5))
    );
}

#[test]
fn linear_and_log_ranges_are_exact_at_the_ends() {
    // Ends that a naive `from + k * step` misses: 0.1 + 2 * 0.1 = 0.30000000000000004.
    let p = plan(
        r#"Sweep(base: "scenes/paper/rav_b1_no_steer.ron", combine: OneAtATime, parameters: [
            (path: "vehicle.rolling_resistance", linear: (0.1, 0.3, 3)),
            (path: "vehicle.mass_kg", log: (700.0, 2900.0, 7)),
        ])"#,
    );
    let points = p.points().unwrap();
    let lin: Vec<f64> = points[..3].iter().map(|pt| num(&pt.values[0].1)).collect();
    assert_eq!(lin[0], 0.1);
    assert_eq!(lin[2], 0.3);
    assert!((lin[1] - 0.2).abs() < 1e-15);
    let log: Vec<f64> = points[3..]
        .iter()
        .map(|pt| pt.scene.vehicle.mass_kg)
        .collect();
    assert_eq!((log[0], log[6]), (700.0, 2900.0));
    // Even in the logarithm: each ratio is (2900/700)^(1/6).
    let r = (2900.0f64 / 700.0).powf(1.0 / 6.0);
    for w in log.windows(2) {
        assert!((w[1] / w[0] - r).abs() < 1e-12, "{w:?}");
    }
}

#[test]
fn uniform_draws_are_reproducible_and_within_bounds() {
    let text = r#"Sweep(base: "scenes/paper/rav_b1_no_steer.ron", parameters: [
        (path: "vehicle.mass_kg", random: (distribution: Uniform(1100.0, 1300.0), count: 200, seed: 42)),
    ])"#;
    let a: Vec<f64> = plan(text)
        .points()
        .unwrap()
        .iter()
        .map(|p| p.scene.vehicle.mass_kg)
        .collect();
    let b: Vec<f64> = plan(text)
        .points()
        .unwrap()
        .iter()
        .map(|p| p.scene.vehicle.mass_kg)
        .collect();
    assert_eq!(a, b);
    assert!(a.iter().all(|&m| (1100.0..1300.0).contains(&m)), "{a:?}");
    // They fill the range: both ends' tenths are reached.
    assert!(a.iter().any(|&m| m < 1120.0) && a.iter().any(|&m| m > 1280.0));
    let other = text.replace("seed: 42", "seed: 43");
    let c: Vec<f64> = plan(&other)
        .points()
        .unwrap()
        .iter()
        .map(|p| p.scene.vehicle.mass_kg)
        .collect();
    assert_ne!(a, c);
}

#[test]
fn normal_draws_have_the_mean_and_sd_asked_for() {
    let p = plan(
        r#"Sweep(base: "scenes/paper/rav_b1_no_steer.ron", parameters: [
            (path: "vehicle.cg_height_m", random: (distribution: Normal(0.5, 0.02), count: 4000, seed: 7)),
        ])"#,
    );
    let x: Vec<f64> = p
        .points()
        .unwrap()
        .iter()
        .map(|p| p.scene.vehicle.cg_height_m)
        .collect();
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    let sd = (x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    // Standard errors: of the mean 0.02 / sqrt(4000) = 3.2e-4, of the sd about sd / sqrt(2n) =
    // 2.2e-4; within 4 of them.
    assert!((mean - 0.5).abs() < 1.3e-3, "mean {mean}");
    assert!((sd - 0.02).abs() < 0.9e-3, "sd {sd}");
}

#[test]
fn a_latin_hypercube_hits_every_stratum_once_and_repeats_with_its_seed() {
    let text = r#"Sweep(base: "scenes/paper/rav_b1_no_steer.ron", combine: LatinHypercube(points: 20, seed: 9), parameters: [
        (path: "vehicle.mass_kg", linear: (1000.0, 1400.0, 20)),
        (path: "vehicle.cg_height_m", log: (0.4, 0.6, 20)),
        (path: "maneuver.target_speed_kmh.initial", random: (distribution: Normal(60.0, 5.0), count: 20, seed: 1)),
        (path: "vehicle.frontal_area_m2", values: [1.4, 1.41, 1.42, 1.43, 1.44, 1.45, 1.46, 1.47, 1.48, 1.49, 1.5, 1.51, 1.52, 1.53, 1.54, 1.55, 1.56, 1.57, 1.58, 1.59]),
    ])"#;
    let points = plan(text).points().unwrap();
    assert_eq!(points.len(), 20);
    let col = |j: usize| {
        points
            .iter()
            .map(|p| num(&p.values[j].1))
            .collect::<Vec<f64>>()
    };
    let strata = |u: Vec<f64>| {
        let mut s: Vec<usize> = u.iter().map(|&u| (u * 20.0).floor() as usize).collect();
        s.sort_unstable();
        s
    };
    let all: Vec<usize> = (0..20).collect();
    assert_eq!(
        strata(col(0).iter().map(|m| (m - 1000.0) / 400.0).collect()),
        all
    );
    let (a, b) = (0.4f64.ln(), 0.6f64.ln());
    assert_eq!(
        strata(col(1).iter().map(|h| (h.ln() - a) / (b - a)).collect()),
        all
    );
    // The normal's strata: the k-th smallest value lies between the k/20 and (k+1)/20
    // quantiles of N(60, 5), the strata's bounds.
    let mut speed = col(2);
    speed.sort_by(f64::total_cmp);
    for (k, v) in speed.iter().enumerate() {
        let q = |p: f64| 60.0 + 5.0 * super::draws::normal_quantile(p);
        let lo = if k == 0 {
            f64::NEG_INFINITY
        } else {
            q(k as f64 / 20.0)
        };
        let hi = if k == 19 {
            f64::INFINITY
        } else {
            q((k + 1) as f64 / 20.0)
        };
        assert!(lo < *v && *v < hi, "value {k}: {v} not in ({lo}, {hi})");
    }
    let mut areas = col(3);
    areas.sort_by(f64::total_cmp);
    assert_eq!(
        areas,
        (0..20)
            .map(|k| [
                1.4, 1.41, 1.42, 1.43, 1.44, 1.45, 1.46, 1.47, 1.48, 1.49, 1.5, 1.51, 1.52, 1.53,
                1.54, 1.55, 1.56, 1.57, 1.58, 1.59
            ][k])
            .collect::<Vec<_>>()
    );
    // The same seed, the same points; another seed, others.
    assert_eq!(plan(text).points().unwrap(), points);
    let other = plan(&text.replace("seed: 9", "seed: 10")).points().unwrap();
    assert_ne!(
        other.iter().map(|p| p.hash.clone()).collect::<Vec<_>>(),
        points.iter().map(|p| p.hash.clone()).collect::<Vec<_>>()
    );
}

#[test]
fn hashes_are_equal_for_equal_scenes_only() {
    let p = plan(
        r#"Sweep(base: "scenes/paper/rav_b1_no_steer.ron", parameters: [(path: "driveline.i_sl", values: [1.4, 1.6, 1.4])])"#,
    );
    let h: Vec<String> = p.points().unwrap().into_iter().map(|p| p.hash).collect();
    assert_eq!(h[0], h[2]);
    assert_ne!(h[0], h[1]);
}

#[test]
fn a_wrong_path_is_placed_at_its_path_string_with_what_is_there() {
    assert_eq!(
        error(
            "Sweep(\n  base: \"scenes/paper/rav_b1_no_steer.ron\",\n  parameters: [(path: \"vehicle.mas_kg\", values: [1.0])],\n)"
        ),
        format!(
            "test.sweep.ron:3:23: field vehicle.mas_kg: `vehicle` has no field `mas_kg` (allowed: {}; did you mean `mass_kg`?)",
            serde_json::to_value(crate::vehicle::VehicleParams::default())
                .unwrap()
                .as_object()
                .unwrap()
                .keys()
                .cloned()
                .collect::<Vec<_>>()
                .join(", ")
        )
    );
    let e = error(
        r#"Sweep(base: "scenes/paper/rav_b1_no_steer.ron", parameters: [(path: "driveline.i_xx", values: [1.0])])"#,
    );
    assert!(
        e.starts_with(
            "test.sweep.ron:1:69: field driveline.i_xx: `driveline` has no field `i_xx` (allowed: "
        ),
        "{e}"
    );
    assert!(
        e.contains("ratios") && e.contains("config") && e.contains("short forms: "),
        "{e}"
    );
    assert!(e.contains("i_sl") && e.contains("mu_kinetic"), "{e}");
    let e = error(
        r#"Sweep(base: "scenes/paper/rav_b1_no_steer.ron", parameters: [(path: "driveline.i_sk", values: [1.0])])"#,
    );
    assert!(e.ends_with("did you mean `i_sl`?)"), "{e}");
}

#[test]
fn a_wrong_value_is_placed_at_the_value_and_named() {
    // Out of range: the scene validation's message, at the value in the list.
    let e = error(
        "Sweep(base: \"scenes/paper/rav_b1_no_steer.ron\", parameters: [\n  (path: \"driveline.i_sl\", values: [1.5, 2.5]),\n])",
    );
    assert!(
        e.starts_with("test.sweep.ron:2:42: field driveline.i_sl: point 1 (driveline.i_sl = 2.5) is not a valid scene, field driveline.ratios.i_ss: "),
        "{e}"
    );
    assert!(e.contains("i_ss > i_sl = 2.5"), "{e}");
    // The wrong type: a text for a number.
    let e = error(
        "Sweep(base: \"scenes/paper/rav_b1_no_steer.ron\", parameters: [\n  (path: \"vehicle.mass_kg\", values: [1200, \"heavy\"]),\n])",
    );
    assert!(e.starts_with("test.sweep.ron:2:44: field vehicle.mass_kg: the value \"heavy\" does not fit the field: invalid type: string \"heavy\""), "{e}");
}

#[test]
fn a_malformed_plan_is_placed_where_ron_stops() {
    let e = error(
        "Sweep(\n  base: \"scenes/paper/rav_b1_no_steer.ron\",\n  parameters: [(path: \"driveline.i_sl\", valuez: [1.4])],\n)",
    );
    assert!(
        e.starts_with("test.sweep.ron:3:41: field parameters.valuez: "),
        "{e}"
    );
    assert!(
        e.contains("(allowed: path, values, linear, log, random)"),
        "{e}"
    );
    let e = error(
        "Sweep(base: \"scenes/paper/rav_b1_no_steer.ron\", parameters: [(path: \"driveline.i_sl\", values: [1.4, 1.5)])",
    );
    assert!(e.starts_with("test.sweep.ron:1:104: field parameters.values: Expected comma (allowed: `,` between entries, or the closing bracket)"), "{e}");
    let e = error(
        "Sweep(base: \"scenes/paper/rav_b1_no_steer.ron\", combine: Grd, parameters: [(path: \"driveline.i_sl\", values: [1.4])])",
    );
    assert!(e.contains("Grid, Zip, OneAtATime, LatinHypercube"), "{e}");
}

#[test]
fn an_inline_base_scene_works_and_its_errors_are_placed_in_the_plan() {
    let p = plan(
        "Sweep(\n  base: Scene(\n    driveline: (kind: SPC-TVD),\n    duration_s: 2.0,\n  ),\n  parameters: [(path: \"driveline.ratio_fast\", values: [1.05, 1.1])],\n)",
    );
    let points = p.points().unwrap();
    assert_eq!(points.len(), 2);
    for (pt, want) in points.iter().zip([1.05, 1.1]) {
        let DrivelineSpec::SpcTvd(s) = &pt.scene.driveline else {
            panic!("an SPC-TVD")
        };
        assert_eq!(s.ratio_fast, want);
        assert_eq!(pt.scene.duration_s, 2.0);
    }
    // Bare `(...)` as well; an error inside it is at its place in the plan.
    let e = error(
        "Sweep(\n  base: (\n    duration_s: -2.0,\n  ),\n  parameters: [(path: \"duration_s\", values: [1.0])],\n)",
    );
    assert!(
        e.starts_with("test.sweep.ron:3:5: field base.duration_s: "),
        "{e}"
    );
}

#[test]
fn the_base_tire_file_resolves_against_the_base_scenes_folder() {
    let dir = tempfile::tempdir().unwrap();
    let scenes = dir.path().join("scenes");
    std::fs::create_dir(&scenes).unwrap();
    let tir = repo_root().join("assets/tires/pac2002_205_60R15.tir");
    std::fs::copy(&tir, scenes.join("car.tir")).unwrap();
    std::fs::write(scenes.join("base.ron"), "Scene(tire: (file: \"car.tir\"))").unwrap();
    let plan_path = dir.path().join("p.sweep.ron");
    std::fs::write(&plan_path, r#"Sweep(base: "scenes/base.ron", parameters: [(path: "tire.scaling.lky", values: [1.0, 1.2])])"#).unwrap();
    let points = load_plan(&plan_path).unwrap().points().unwrap();
    assert_eq!(points.len(), 2);
    for pt in &points {
        assert_eq!(
            pt.scene.tire.file.as_deref(),
            Some(scenes.join("car.tir").display().to_string().as_str())
        );
        pt.scene.tire.coefficients().unwrap();
    }
    // A swept tire file is relative to the plan's folder; a missing one is refused at the plan's
    // parameter, naming the point and the value.
    std::fs::copy(&tir, dir.path().join("other.tir")).unwrap();
    std::fs::write(&plan_path, r#"Sweep(base: "scenes/base.ron", parameters: [(path: "tire.file", values: ["other.tir", "none.tir"])])"#).unwrap();
    let e = load_plan(&plan_path).unwrap().points().unwrap_err();
    assert_eq!(
        (e.line, e.column, e.field.as_str()),
        (1, 87, "tire.file"),
        "{e}"
    );
    assert!(
        e.message.starts_with("point 1: tire.file = \"none.tir\": "),
        "{e}"
    );
    std::fs::write(&plan_path, r#"Sweep(base: "scenes/base.ron", parameters: [(path: "tire.file", values: ["other.tir"])])"#).unwrap();
    let points = load_plan(&plan_path).unwrap().points().unwrap();
    assert_eq!(
        points[0].scene.tire.file.as_deref(),
        Some(dir.path().join("other.tir").display().to_string().as_str())
    );
    assert_eq!(
        points[0].values[0].1,
        ParameterValue::Text("other.tir".to_string())
    );
}

#[test]
fn an_axle_s_own_swept_tire_file_resolves_against_the_plan_and_a_bad_one_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let tir = repo_root().join("assets/tires/pac2002_205_60R15.tir");
    std::fs::copy(&tir, dir.path().join("rear.tir")).unwrap();
    let plan_path = dir.path().join("p.sweep.ron");
    std::fs::write(&plan_path, r#"Sweep(base: (), parameters: [(path: "tire.rear.file", values: ["rear.tir", "none.tir"])])"#).unwrap();
    let e = load_plan(&plan_path).unwrap().points().unwrap_err();
    assert_eq!(
        (e.line, e.column, e.field.as_str()),
        (1, 76, "tire.rear.file"),
        "{e}"
    );
    assert!(
        e.message
            .starts_with("point 1: tire.rear.file = \"none.tir\": "),
        "{e}"
    );
    std::fs::write(
        &plan_path,
        r#"Sweep(base: (), parameters: [(path: "tire.rear.file", values: ["rear.tir"])])"#,
    )
    .unwrap();
    let points = load_plan(&plan_path).unwrap().points().unwrap();
    let rear = points[0].scene.tire.rear.file.as_deref();
    assert_eq!(
        rear,
        Some(dir.path().join("rear.tir").display().to_string().as_str())
    );
    assert_eq!(
        points[0].scene.tire.file, None,
        "the front keeps the built-in tire"
    );
}

#[test]
fn a_driveline_kind_can_be_swept_and_a_plan_text_for_a_number_is_refused() {
    let p = plan(
        r#"Sweep(base: "scenes/paper/rav_b1_no_steer.ron", parameters: [(path: "driveline.kind", values: ["SA", "OD", "Rav-TVD"])])"#,
    );
    let kinds: Vec<String> = p
        .points()
        .unwrap()
        .iter()
        .map(|pt| pt.scene.driveline.kind().code().to_string())
        .collect();
    assert_eq!(kinds, ["SA", "OD", "Rav-TVD"]);
    let e = error(
        r#"Sweep(base: "scenes/paper/rav_b1_no_steer.ron", parameters: [(path: "driveline.kind", values: ["XX"])])"#,
    );
    assert!(
        e.contains("the value \"XX\" does not fit the field: unknown variant `XX`"),
        "{e}"
    );
}

#[test]
fn no_prefix_of_a_plan_panics_and_each_is_refused_or_read() {
    // Every truncation of a plan using every form: the reader never panics, and an empty block
    // is refused rather than expanded.
    let text = r#"Sweep(blocks: [
        (base: (driveline: (kind: Rav-TVD)), combine: Zip, parameters: [
            (path: "driveline.i_sl", values: [1.4, 1.6]), (path: "driveline.i_ss", linear: (1.9, 2.2, 2))]),
        (base: "scenes/paper/rav_b1_no_steer.ron", combine: LatinHypercube(points: 2, seed: 1), parameters: [
            (path: "vehicle.mass_kg", random: (distribution: LogUniform(1000.0, 1400.0), count: 2, seed: 3))]),
    ])"#;
    let chars: Vec<char> = text.chars().collect();
    for n in 0..chars.len() {
        let prefix: String = chars[..n].iter().collect();
        if let Ok(p) = parse_plan(&prefix, &at_root()) {
            let _ = p.points();
        }
    }
    assert_eq!(plan(text).points().unwrap().len(), 4);
    let e = error(
        r#"Sweep(base: "scenes/paper/rav_b1_no_steer.ron", blocks: [(combine: Zip, parameters: [])])"#,
    );
    assert!(e.contains("a block varies nothing"), "{e}");
}
