//! Real MF-Tyre property files (Chrono's PAC2002 files in `tests/fixtures/tir`, see its README)
//! load as they come, and the reader honours what their `[UNITS]`, `FITTYP` and `TYRESIDE` say.

use crate::common::repo_text;
use tvdsim_engine::scene::Scene;
use tvdsim_engine::sim::build_car;
use tvdsim_engine::tire::{MfCoefficients, TirError, TireSide, combined_forces};

const SEDAN: &str = include_str!("../../../../tests/fixtures/tir/Sedan_Pac02Tire.tir");
const VAN: &str = include_str!("../../../../tests/fixtures/tir/mf_185_80R14.tir");
const HMMWV: &str = include_str!("../../../../tests/fixtures/tir/HMMWV_Pac02Tire.tir");

fn read(text: &str) -> Result<MfCoefficients, TirError> {
    MfCoefficients::from_tir_str(text, "Sedan_Pac02Tire.tir")
}

/// The text with the value of `key` (the first `KEY = value` line) replaced by `f(value)`.
fn rewrite(text: &str, key: &str, f: impl Fn(&str) -> String) -> String {
    let mut done = false;
    let out: Vec<String> = text
        .lines()
        .map(|line| {
            let Some((k, rest)) = line.split_once('=') else {
                return line.to_owned();
            };
            if done || !k.trim().eq_ignore_ascii_case(key) {
                return line.to_owned();
            }
            done = true;
            // The value ends where a `$` comment starts.
            let (value, comment) = match rest.find('$') {
                Some(i) => (&rest[..i], &rest[i..]),
                None => (rest, ""),
            };
            format!("{k}= {} {comment}", f(value.trim()))
        })
        .collect();
    assert!(done, "{key} not in the text");
    out.join("\n")
}

/// The 1-based line of the first line holding `needle`.
fn line_of(text: &str, needle: &str) -> usize {
    text.lines().position(|l| l.contains(needle)).unwrap() + 1
}

fn scaled(factor: f64) -> impl Fn(&str) -> String {
    move |v| format!("{:?}", v.parse::<f64>().unwrap() * factor)
}

#[test]
fn chrono_files_load_as_they_come_with_their_key_values() {
    let c = read(SEDAN).unwrap();
    assert_eq!(c.fnomin_n, 4850.0);
    assert_eq!(c.unloaded_radius_m, 0.344);
    assert_eq!(c.width_m, Some(0.245));
    assert_eq!(c.vertical_stiffness_npm, Some(280835.2941));
    assert_eq!((c.fzmin_n, c.fzmax_n), (Some(225.0), Some(10125.0)));
    assert_eq!(c.longvl_mps, Some(16.6));
    assert_eq!((c.pdy1, c.pky1, c.pky2), (1.0489, -21.92, 2.0012));
    assert_eq!((c.pcx1, c.pdx1, c.pkx1), (1.6411, 1.1739, 22.303));
    assert_eq!((c.lfzo, c.lky), (0.81, 1.0));
    assert_eq!(c.tire_side, TireSide::Left);

    let v = MfCoefficients::from_tir_str(VAN, "mf_185_80R14.tir").unwrap();
    assert_eq!((v.fnomin_n, v.unloaded_radius_m), (3800.0, 0.376));
    assert_eq!((v.fzmin_n, v.fzmax_n), (Some(190.0), Some(8550.0)));
    assert_eq!((v.pdy1, v.phy1, v.pvy1), (0.94002, 0.0024749, 0.031255));

    let h = MfCoefficients::from_tir_str(HMMWV, "HMMWV_Pac02Tire.tir").unwrap();
    assert_eq!((h.fnomin_n, h.unloaded_radius_m), (35000.0, 0.4699));
    assert_eq!((h.fzmin_n, h.fzmax_n), (Some(1750.0), Some(78750.0)));
    assert_eq!(h.pdy1, 0.73957);

    // Positive PDY1 with negative PKY1 still gives the ISO sign: Fy < 0 for alpha > 0.
    for c in [&c, &v] {
        let f = combined_forces(c, 4000.0, 0.0, 0.05, 0.0);
        assert!(f.fy_n < -2000.0, "{}", f.fy_n);
    }
}

/// The Sedan file in millimetres and kilonewtons, every dimensional value the reader uses
/// rewritten to match: the same tire.
#[test]
fn a_millimetre_kilonewton_file_gives_the_same_model() {
    let mut text = rewrite(SEDAN, "LENGTH", |_| "'mm'".into());
    text = rewrite(&text, "FORCE", |_| "'kN'".into());
    for key in [
        "UNLOADED_RADIUS",
        "WIDTH",
        "RIM_RADIUS",
        "RIM_WIDTH",
        "LONGVL",
    ] {
        text = rewrite(&text, key, scaled(1000.0));
    }
    for key in ["FNOMIN", "FZMIN", "FZMAX"] {
        text = rewrite(&text, key, scaled(1e-3));
    }
    // N/m to kN/mm.
    text = rewrite(&text, "VERTICAL_STIFFNESS", scaled(1e-6));
    let si = read(SEDAN).unwrap();
    let mm = read(&text).unwrap();
    // The rewritten decimal numbers are not exactly the SI ones times 1000: compare to 1e-12.
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * a.abs().max(b.abs());
    let pairs = [
        (si.unloaded_radius_m, mm.unloaded_radius_m),
        (si.width_m.unwrap(), mm.width_m.unwrap()),
        (si.fnomin_n, mm.fnomin_n),
        (si.fzmin_n.unwrap(), mm.fzmin_n.unwrap()),
        (si.fzmax_n.unwrap(), mm.fzmax_n.unwrap()),
        (
            si.vertical_stiffness_npm.unwrap(),
            mm.vertical_stiffness_npm.unwrap(),
        ),
        (si.longvl_mps.unwrap(), mm.longvl_mps.unwrap()),
    ];
    for (a, b) in pairs {
        assert!(close(a, b), "{a} against {b}");
    }
    // The dimensionless coefficients are untouched, so the forces agree.
    for fz in [2000.0, 4850.0, 8000.0] {
        for (kappa, alpha) in [(0.0, 0.05), (0.08, 0.0), (-0.1, -0.12), (0.3, 0.2)] {
            let a = combined_forces(&si, fz, kappa, alpha, 0.02);
            let b = combined_forces(&mm, fz, kappa, alpha, 0.02);
            assert!(
                close(a.fx_n, b.fx_n) && close(a.fy_n, b.fy_n),
                "{a:?} {b:?}"
            );
        }
    }
}

#[test]
fn units_the_reader_does_not_convert_are_refused_by_name() {
    for (key, unit) in [
        ("LENGTH", "'furlong'"),
        ("ANGLE", "'degree'"),
        ("FORCE", "'poundal'"),
    ] {
        let text = rewrite(SEDAN, key, |_| unit.into());
        let line = line_of(&text, unit);
        let e = read(&text).unwrap_err();
        assert!(
            matches!(&e, TirError::Unsupported { key: k, line: l, .. } if k == key && *l == line),
            "{e}"
        );
        let m = e.to_string();
        assert!(
            m.starts_with(&format!("Sedan_Pac02Tire.tir:{line}: key {key}: ")),
            "{m}"
        );
        assert!(m.contains(unit), "{m}");
        assert!(m.contains("allowed: "), "{m}");
    }
}

#[test]
fn mf_6_files_are_refused_by_name_and_mf_5_accepted() {
    let with = |model_line: &str| SEDAN.replace("[MODEL]", &format!("[MODEL]\n{model_line}"));
    for (fittyp, name) in [(61, "MF-Tyre 6.1"), (62, "MF-Tyre 6.2")] {
        let text = with(&format!("FITTYP = {fittyp}"));
        let e = read(&text).unwrap_err();
        let m = e.to_string();
        let line = line_of(&text, "FITTYP");
        assert!(
            m.starts_with(&format!("Sedan_Pac02Tire.tir:{line}: key FITTYP: {name}")),
            "{m}"
        );
        assert!(
            m.contains("allowed: 5 (MF-Tyre 5.0) or 6 (MF-Tyre 5.2)"),
            "{m}"
        );
    }
    let e = read(&with("FITTYP = 7")).unwrap_err();
    assert!(
        matches!(&e, TirError::Unsupported { key, .. } if key == "FITTYP"),
        "{e}"
    );
    // MF 5.2 exported for Adams is 'USER' with FITTYP 6; 'USER' alone says nothing.
    let user = SEDAN.replace("'PAC2002'", "'USER'");
    let e = read(&user).unwrap_err();
    assert!(e.to_string().contains("key PROPERTY_FILE_FORMAT"), "{e}");
    let user6 = user.replace("[MODEL]", "[MODEL]\nFITTYP = 6");
    assert_eq!(read(&user6).unwrap(), read(SEDAN).unwrap());
    assert_eq!(read(&with("FITTYP = 5")).unwrap(), read(SEDAN).unwrap());
    let e = read(&SEDAN.replace("'PAC2002'", "'PAC89'")).unwrap_err();
    assert!(e.to_string().contains("PAC89"), "{e}");
}

/// A RIGHT tire's file read into the left-tire frame is the mirror image of the same numbers
/// read as a LEFT tire: Fy_L(kappa, alpha, gamma) = -Fy_R(kappa, -alpha, -gamma) and
/// Fx_L(kappa, alpha, gamma) = Fx_R(kappa, -alpha, -gamma).
#[test]
fn right_file_is_the_mirror_image_of_the_left_one() {
    let right_text = SEDAN.replace("'LEFT'", "'RIGHT'");
    let left = read(SEDAN).unwrap();
    let right = read(&right_text).unwrap();
    assert_eq!(right.tire_side, TireSide::Right);
    // The file is asymmetric (ply steer, conicity): mirroring changes the tire.
    let at_zero = |c: &MfCoefficients| combined_forces(c, 4000.0, 0.0, 0.0, 0.0).fy_n;
    assert!(at_zero(&left).abs() > 10.0, "{}", at_zero(&left));
    assert!((at_zero(&right) + at_zero(&left)).abs() < 1e-9);
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * (1.0 + a.abs());
    for fz in [1500.0, 4000.0, 7000.0] {
        for kappa in [-0.2, -0.03, 0.0, 0.05, 0.4] {
            for alpha in [-0.3, -0.04, 0.0, 0.01, 0.15] {
                for gamma in [-0.05, 0.0, 0.03] {
                    let r = combined_forces(&right, fz, kappa, alpha, gamma);
                    let l = combined_forces(&left, fz, kappa, -alpha, -gamma);
                    assert!(close(r.fx_n, l.fx_n), "{fz} {kappa} {alpha} {gamma}");
                    assert!(close(r.fy_n, -l.fy_n), "{fz} {kappa} {alpha} {gamma}");
                }
            }
        }
    }
    // Written back, it is the RIGHT file again.
    let written = right.to_tir_string();
    assert!(
        written.contains("TYRESIDE                 = 'RIGHT'"),
        "{written}"
    );
    assert_eq!(read(&written).unwrap(), right);
}

#[test]
fn an_unknown_tire_side_or_a_file_that_is_no_tir_is_refused() {
    let text = SEDAN.replace("'LEFT'", "'MIDDLE'");
    let e = read(&text).unwrap_err();
    let m = e.to_string();
    assert!(
        m.contains(&format!(":{}: key TYRESIDE", line_of(&text, "MIDDLE"))),
        "{m}"
    );
    assert!(
        m.contains("'MIDDLE'") && m.contains("'LEFT', 'RIGHT'"),
        "{m}"
    );
    // 'UNKNOWN' (what MF-Tool writes) is read as LEFT.
    let unknown = read(&SEDAN.replace("'LEFT'", "'UNKNOWN'")).unwrap();
    assert_eq!(unknown, read(SEDAN).unwrap());
    let e = MfCoefficients::from_tir_str("(duration_s: 5.0)\n", "scene.ron").unwrap_err();
    assert!(matches!(e, TirError::NotATirFile { .. }), "{e}");
    assert!(
        e.to_string()
            .starts_with("scene.ron: not an MF-Tyre property file")
    );
}

/// Regression: the scene's cornering-stiffness scale 1.8, the built-in tire's
/// calibration, was multiplied onto every tire, so a user's .tir file was silently 1.8 times
/// stiffer. A file is now used as it is; the built-in tire keeps its own (calibrated) LKY.
#[test]
fn a_users_tir_file_is_used_as_it_is_not_made_1_8_times_stiffer() {
    let mut scene = Scene::default();
    scene.tire.file = Some(repo_text("tests/fixtures/tir/Sedan_Pac02Tire.tir"));
    let car = build_car(&scene).unwrap();
    assert_eq!(car.tire.coefficients, read(SEDAN).unwrap());
    assert_eq!(car.tire.coefficients.lky, 1.0);
    let builtin = build_car(&Scene::default()).unwrap();
    assert_eq!(
        builtin.tire.coefficients.lky,
        tvdsim_engine::scene::BUILTIN_LKY
    );
}
