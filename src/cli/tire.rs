//! `tvdsim tire [FILE.tir | --scene SCENE [--axle front|rear]] [--load N]... [--json] [--out
//! DIR]`: the characteristic curves of a tire (the built-in set, a property file, or the tire a
//! scene puts on one axle, with the scene's scaling factors), as CSV and PNG in `--out`, and with
//! `--json` one object on stdout. The curves are [`crate::tire::tire_curves`], at zero camber.

use std::path::{Path, PathBuf};

use serde_json::json;

use super::Exit;
use super::args::TireArgs;
use super::output::{print_json, write_atomic};
use crate::export::plot::{Panel, Series, save_panels};
use crate::tire::{MfCoefficients, TireCurves, default_loads_n, nominal_load_n};
use crate::vehicle::Axle;

/// Largest load accepted by `--load`, as a multiple of the tire's nominal load: MF fits are made
/// up to about 2-3 FNOMIN (the `FZMAX` of the PAC2002 files at hand), and beyond 5 FNOMIN the
/// curves are extrapolation only.
const MAX_LOAD_FACTOR: f64 = 5.0;

/// The name shown for the built-in tire (the stem of its shipped property file).
const BUILT_IN_NAME: &str = "pac2002_205_60R15";

/// The tire to show and its name: the file as it is (every scaling factor the file's own), or
/// the built-in set as a scene uses it.
fn load_tire(file: Option<&Path>) -> Result<(String, MfCoefficients), Exit> {
    match file {
        None => Ok((BUILT_IN_NAME.to_string(), crate::scene::builtin_tire())),
        Some(path) => {
            if path.is_dir() {
                return Err(Exit::Usage(format!(
                    "{}: is a folder, not a .tir property file",
                    path.display()
                )));
            }
            let c = MfCoefficients::from_tir_file(path).map_err(|e| Exit::Usage(e.to_string()))?;
            let name = path.file_stem().map_or_else(
                || "tire".to_string(),
                |s| crate::files::safe_file_stem(&s.to_string_lossy()),
            );
            Ok((name, c))
        }
    }
}

/// What the scene multiplied onto its tire's own factors: (`.tir` key, factor), the old
/// `cornering_stiffness_scale` as `LKY` first where the scene has it.
type AppliedScaling = Vec<(String, f64)>;

/// The tire a scene puts on `axle`: its name (`<tire>_<scene>_<axle>`), its coefficients as the
/// run uses them ([`crate::scene::TireSpec::coefficients`] of the axle's spec) and the factors
/// the scene applied. A scene that does not load is bad input (exit 2, the loader's
/// file:line:column).
fn scene_tire(path: &Path, axle: Axle) -> Result<(String, MfCoefficients, AppliedScaling), Exit> {
    let scene = crate::scene::load_scene(path).map_err(|e| Exit::Usage(e.to_string()))?;
    let spec = scene.tire.for_axle(axle);
    let c = spec
        .coefficients()
        .map_err(|e| Exit::Usage(format!("{}: tire: {e}", path.display())))?;
    let tire = spec.file.as_deref().map_or(BUILT_IN_NAME.to_string(), |f| {
        Path::new(f)
            .file_stem()
            .map_or_else(|| "tire".to_string(), |s| s.to_string_lossy().into_owned())
    });
    let name = crate::files::safe_file_stem(&format!("{tire}_{}_{axle}", scene.name));
    let mut applied: AppliedScaling = Vec::new();
    if let Some(x) = spec.cornering_stiffness_scale {
        applied.push(("LKY (cornering_stiffness_scale)".to_string(), x));
    }
    applied.extend(
        spec.scaling
            .factors()
            .into_iter()
            .filter_map(|(key, x)| x.map(|x| (key.to_string(), x))),
    );
    Ok((name, c, applied))
}

/// The applied factors as one line: `LMUY x 0.8, LKY x 1.1`, or that there are none.
fn applied_text(applied: &AppliedScaling) -> String {
    if applied.is_empty() {
        return "none (the tire's own factors)".to_string();
    }
    applied
        .iter()
        .map(|(k, x)| format!("{k} x {x}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The loads to evaluate: the `--load` values, checked, or the default fractions of FNOMIN.
fn loads(args: &TireArgs, c: &MfCoefficients) -> Result<Vec<f64>, Exit> {
    if args.loads.is_empty() {
        return Ok(default_loads_n(c));
    }
    let max = MAX_LOAD_FACTOR * nominal_load_n(c);
    for &fz in &args.loads {
        if !(fz.is_finite() && fz > 0.0 && fz <= max) {
            return Err(Exit::Usage(format!(
                "--load {fz}: a wheel load in newtons is needed, > 0 and at most {MAX_LOAD_FACTOR} \
                 times this tire's nominal load FNOMIN * LFZO ({max} N)"
            )));
        }
    }
    Ok(args.loads.clone())
}

/// The scaling factors of `c` by their .tir names.
fn scaling(c: &MfCoefficients) -> serde_json::Value {
    json!({
        "LFZO": c.lfzo, "LCX": c.lcx, "LMUX": c.lmux, "LEX": c.lex, "LKX": c.lkx,
        "LHX": c.lhx, "LVX": c.lvx, "LCY": c.lcy, "LMUY": c.lmuy, "LEY": c.ley,
        "LKY": c.lky, "LHY": c.lhy, "LVY": c.lvy, "LXAL": c.lxal, "LYKA": c.lyka,
        "LVYKA": c.lvyka, "LSGKP": c.lsgkp, "LSGAL": c.lsgal,
    })
}

fn pairs(points: &[(f64, f64)]) -> serde_json::Value {
    points.iter().map(|&(x, y)| json!([x, y])).collect()
}

/// The `--json` object; with `--scene`, also the scene, the axle and the factors it applied
/// (`scaling` is always the factors the curves were drawn with).
fn to_json(
    name: &str,
    c: &MfCoefficients,
    t: &TireCurves,
    from_scene: Option<(&Path, Axle, &AppliedScaling)>,
) -> serde_json::Value {
    let mut v = plain_json(name, c, t);
    if let (Some((path, axle, applied)), Some(m)) = (from_scene, v.as_object_mut()) {
        m.insert("scene".into(), json!(path.display().to_string()));
        m.insert("axle".into(), json!(axle.name()));
        m.insert(
            "scene_scaling".into(),
            applied.iter().map(|(k, x)| (k.clone(), json!(x))).collect(),
        );
    }
    v
}

fn plain_json(name: &str, c: &MfCoefficients, t: &TireCurves) -> serde_json::Value {
    json!({
        "tire": name,
        "curves": t.curves.iter().map(|lc| json!({
            "fz_n": lc.fz_n,
            "fy_pure": pairs(&lc.fy_pure),
            "fx_pure": pairs(&lc.fx_pure),
        })).collect::<Vec<_>>(),
        "cornering_stiffness_n_per_rad": pairs(&t.cornering_stiffness),
        "scaling": scaling(c),
    })
}

/// A CSV with the shared first column `x_name` and one column per load.
fn write_by_load(
    path: &Path,
    x_name: &str,
    y_name: &str,
    t: &TireCurves,
    pick: fn(&crate::tire::LoadCurves) -> &Vec<(f64, f64)>,
) -> Result<(), Exit> {
    write_atomic(path, |out| {
        write!(out, "{x_name}")?;
        for lc in &t.curves {
            write!(out, ",{y_name}_at_{}_n", lc.fz_n)?;
        }
        writeln!(out)?;
        let rows = t.curves.first().map_or(0, |lc| pick(lc).len());
        for i in 0..rows {
            write!(out, "{}", pick(&t.curves[0])[i].0)?;
            for lc in &t.curves {
                write!(out, ",{}", pick(lc)[i].1)?;
            }
            writeln!(out)?;
        }
        Ok(())
    })
}

fn write_files(dir: &Path, name: &str, t: &TireCurves) -> Result<Vec<PathBuf>, Exit> {
    std::fs::create_dir_all(dir).map_err(|e| Exit::Failure(format!("{}: {e}", dir.display())))?;
    let fy = dir.join("fy_pure.csv");
    write_by_load(&fy, "alpha_deg", "fy", t, |lc| &lc.fy_pure)?;
    let fx = dir.join("fx_pure.csv");
    write_by_load(&fx, "kappa", "fx", t, |lc| &lc.fx_pure)?;
    let ellipse = dir.join("friction_ellipse.csv");
    write_atomic(&ellipse, |out| {
        writeln!(out, "fz_n,alpha_deg,kappa,fx_n,fy_n")?;
        for e in &t.ellipse {
            for &(k, fx, fy) in &e.points {
                writeln!(out, "{},{},{k},{fx},{fy}", e.fz_n, e.alpha_deg)?;
            }
        }
        Ok(())
    })?;
    let stiffness = dir.join("cornering_stiffness.csv");
    write_atomic(&stiffness, |out| {
        writeln!(out, "fz_n,cornering_stiffness_n_per_rad")?;
        for &(fz, c) in &t.cornering_stiffness_sweep {
            writeln!(out, "{fz},{c}")?;
        }
        Ok(())
    })?;
    let png = dir.join("curves.png");
    write_png(&png, name, t)?;
    Ok(vec![fy, fx, ellipse, stiffness, png])
}

/// The four panels, drawn to a temporary file beside `path` that then takes its name (so a
/// failed plot never leaves half a PNG; plotters picks the format from the `.png` ending).
fn write_png(path: &Path, name: &str, t: &TireCurves) -> Result<(), Exit> {
    let kn = |fz: f64| format!("Fz = {:.2} kN", fz / 1000.0);
    let by_load = |pick: fn(&crate::tire::LoadCurves) -> &Vec<(f64, f64)>| {
        t.curves
            .iter()
            .map(|lc| Series::new(kn(lc.fz_n), pick(lc).clone()))
            .collect::<Vec<_>>()
    };
    let fz0 = t.ellipse.first().map_or(0.0, |e| e.fz_n);
    let panels = [
        Panel::new(
            &format!("{name}: Fy, pure lateral slip (ISO signs)"),
            "slip angle alpha, deg",
            "Fy, N",
            by_load(|lc| &lc.fy_pure),
        ),
        Panel::new(
            "Fx, pure longitudinal slip",
            "slip ratio kappa",
            "Fx, N",
            by_load(|lc| &lc.fx_pure),
        ),
        Panel::new(
            &format!("friction ellipse at {} (kappa -1..1)", kn(fz0)),
            "Fx, N",
            "Fy, N",
            t.ellipse
                .iter()
                .map(|e| {
                    Series::new(
                        format!("alpha = {} deg", e.alpha_deg),
                        e.points.iter().map(|&(_, fx, fy)| (fx, fy)).collect(),
                    )
                })
                .collect(),
        )
        .equal_axes(),
        Panel::new(
            "cornering stiffness against load",
            "Fz, N",
            "-dFy/dalpha, N/rad",
            vec![Series::new("C = -Ky", t.cornering_stiffness_sweep.clone())],
        ),
    ];
    let file = path
        .file_name()
        .map_or_else(|| "curves".into(), |n| n.to_string_lossy().into_owned());
    let tmp = path.with_file_name(format!(".{file}.{}.png", std::process::id()));
    let drawn = save_panels(&tmp, &panels, 2, (1400, 1100))
        .and_then(|()| std::fs::rename(&tmp, path).map_err(anyhow::Error::from));
    if drawn.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    drawn.map_err(|e| {
        Exit::Failure(format!(
            "{}: {}",
            path.display(),
            crate::files::error_chain(&*e)
        ))
    })
}

/// Runs `tvdsim tire`.
pub(super) fn run(args: &TireArgs) -> Result<(), Exit> {
    let axle = args.axle.unwrap_or(Axle::Front);
    let (name, c, applied) = match &args.scene {
        Some(scene) => {
            let (name, c, applied) = scene_tire(scene, axle)?;
            (name, c, Some(applied))
        }
        None => {
            let (name, c) = load_tire(args.file.as_deref())?;
            (name, c, None)
        }
    };
    let from_scene = args
        .scene
        .as_deref()
        .zip(applied.as_ref())
        .map(|(p, a)| (p, axle, a));
    let loads = loads(args, &c)?;
    let curves = crate::tire::tire_curves(&c, &loads);
    let dir = args
        .out
        .clone()
        .unwrap_or_else(|| Path::new("out/tire").join(&name));
    // Outputs are replaced, but never silently: an existing file is named as replaced.
    let existed: Vec<bool> = [
        "fy_pure.csv",
        "fx_pure.csv",
        "friction_ellipse.csv",
        "cornering_stiffness.csv",
        "curves.png",
    ]
    .iter()
    .map(|f| dir.join(f).exists())
    .collect();
    let files = write_files(&dir, &name, &curves)?;
    for (f, was) in files.iter().zip(existed) {
        let verb = if was { "replaced" } else { "wrote" };
        eprintln!("{verb} {}", f.display());
    }
    if args.json {
        print_json(&to_json(&name, &c, &curves, from_scene))?;
    } else {
        println!("{name}: MF 5.2, FNOMIN {} N", c.fnomin_n);
        if let Some((path, axle, applied)) = from_scene {
            println!(
                "scaling from scene {} ({axle} axle): {}",
                path.display(),
                applied_text(applied)
            );
        }
        println!(
            "{:>10}  {:>14}  {:>10}  {:>10}",
            "Fz, N", "C, N/rad", "max Fy, N", "max Fx, N"
        );
        for (lc, &(_, cs)) in curves.curves.iter().zip(&curves.cornering_stiffness) {
            let peak = |pts: &[(f64, f64)]| pts.iter().fold(0.0f64, |m, p| m.max(p.1.abs()));
            println!(
                "{:>10.0}  {:>14.0}  {:>10.0}  {:>10.0}",
                lc.fz_n,
                cs,
                peak(&lc.fy_pure),
                peak(&lc.fx_pure)
            );
        }
    }
    Ok(())
}
