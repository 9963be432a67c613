//! Command implementations behind `main.rs`: each returns an [`Exit`] so errors map to exit codes.

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::driveline::configs;
use crate::driveline::gearsets::RavRatios;
use crate::study;

/// How a command ended: `Usage` errors (bad input) exit with 2, `Failure` (could not do the work)
/// with 1.
#[derive(Debug)]
pub enum Exit {
    Usage(String),
    Failure(String),
}

impl Exit {
    pub fn code(&self) -> i32 {
        match self {
            Exit::Usage(_) => 2,
            Exit::Failure(_) => 1,
        }
    }

    pub fn message(&self) -> &str {
        match self {
            Exit::Usage(m) | Exit::Failure(m) => m,
        }
    }
}

impl From<anyhow::Error> for Exit {
    fn from(e: anyhow::Error) -> Self {
        Exit::Failure(format!("{e:#}"))
    }
}

fn print_json(v: &serde_json::Value) -> Result<(), Exit> {
    let mut out = std::io::stdout().lock();
    serde_json::to_writer_pretty(&mut out, v).map_err(|e| Exit::Failure(e.to_string()))?;
    writeln!(out).map_err(|e| Exit::Failure(e.to_string()))
}

/// `tvdsim configs`.
pub fn configs(i_sl: f64, i_ss: f64, json: bool) -> Result<(), Exit> {
    let ratios = RavRatios::new(i_sl, i_ss).map_err(|e| {
        Exit::Usage(format!(
            "--{} {}: not allowed ({})",
            e.field.replace('_', "-"),
            e.value,
            e.allowed
        ))
    })?;
    if json {
        let rows: Vec<_> = configs::analyse_all(&ratios)
            .iter()
            .map(configs::to_json)
            .collect();
        print_json(&serde_json::Value::Array(rows))
    } else {
        print!("{}", configs::format_table(&ratios));
        Ok(())
    }
}

/// `tvdsim paper`.
pub fn paper(studies: &[String], list: bool, json: bool, out_dir: &Path) -> Result<(), Exit> {
    if list {
        for (name, what) in study::STUDIES {
            println!("{name:<10} {what}");
        }
        return Ok(());
    }
    for s in studies {
        if !study::is_known(s) {
            return Err(Exit::Usage(format!(
                "--study {s}: unknown study (allowed: {})",
                study::STUDIES
                    .iter()
                    .map(|(n, _)| *n)
                    .collect::<Vec<_>>()
                    .join(", ")
            )));
        }
    }
    let names: Vec<&str> = if studies.is_empty() {
        study::STUDIES.iter().map(|(n, _)| *n).collect()
    } else {
        studies.iter().map(String::as_str).collect()
    };
    let mut obj = serde_json::Map::new();
    for name in names {
        let out = study::run(name, out_dir)?;
        if !json {
            println!("== {} ==\n{}", out.name, out.report);
        }
        for f in &out.files {
            eprintln!("wrote {}", f.display());
        }
        obj.insert(out.name.to_string(), out.json);
    }
    if json {
        print_json(&serde_json::Value::Object(obj))?;
    }
    Ok(())
}

/// Loads every scene first, so a bad file stops the command before anything runs.
fn load_scenes(paths: &[std::path::PathBuf]) -> Result<Vec<crate::scene::Scene>, Exit> {
    paths
        .iter()
        .map(|p| crate::scene::load::load_scene(p).map_err(|e| Exit::Usage(e.to_string())))
        .collect()
}

fn scene_dir(path: &Path) -> std::path::PathBuf {
    path.parent().map(Path::to_path_buf).unwrap_or_default()
}

/// Runs scenes on all cores (one App per worker), with a progress bar per long run.
fn run_all(
    paths: &[std::path::PathBuf],
    scenes: Vec<crate::scene::Scene>,
    quiet: bool,
) -> Vec<anyhow::Result<crate::sim::runner::RunResult>> {
    use indicatif::{MultiProgress, ProgressBar, ProgressDrawTarget, ProgressStyle};
    use rayon::prelude::*;
    let multi = MultiProgress::with_draw_target(if quiet {
        ProgressDrawTarget::hidden()
    } else {
        ProgressDrawTarget::stderr()
    });
    let style = ProgressStyle::with_template("{prefix:>24} [{bar:30}] {percent:>3}% {elapsed}")
        .unwrap_or_else(|_| ProgressStyle::default_bar())
        .progress_chars("=> ");
    scenes
        .into_par_iter()
        .zip(paths.par_iter())
        .map(|(scene, path)| {
            let long = scene.duration_s + scene.maneuver.launch_s > 1.0;
            let bar = if long {
                multi.add(ProgressBar::new(1000))
            } else {
                ProgressBar::hidden()
            };
            bar.set_style(style.clone());
            bar.set_prefix(scene.name.clone());
            let r = crate::sim::runner::run_scene(&scene, &scene_dir(path), |f| {
                bar.set_position((f * 1000.0) as u64)
            });
            bar.finish_and_clear();
            r
        })
        .collect()
}

/// `tvdsim run`.
pub fn run(
    paths: &[std::path::PathBuf],
    out_dir: &Path,
    json: bool,
    quiet: bool,
) -> Result<(), Exit> {
    let scenes = load_scenes(paths)?;
    let results = run_all(paths, scenes, quiet || json);
    let mut failed = None;
    for (path, r) in paths.iter().zip(results) {
        let r = match r {
            Ok(r) => r,
            Err(e) => {
                eprintln!("error: {}: {e:#}", path.display());
                failed = Some(Exit::Failure(format!("{} could not run", path.display())));
                continue;
            }
        };
        for f in write_run_outputs(&r, out_dir)? {
            if !quiet && !json {
                eprintln!("wrote {}", f.display());
            }
        }
        if json {
            let v = serde_json::to_value(&r.summary).map_err(|e| Exit::Failure(e.to_string()))?;
            println!(
                "{}",
                serde_json::to_string(&v).map_err(|e| Exit::Failure(e.to_string()))?
            );
        } else {
            print!("{}", format_summary(&r.summary));
        }
    }
    failed.map_or(Ok(()), Err)
}

/// Writes `<scene>.csv` and `<scene>.json` under `dir` (each run replaces its own earlier outputs,
/// and says so); the CSV goes through a temporary file so an interrupted run never leaves a
/// truncated series under the real name.
fn write_run_outputs(
    r: &crate::sim::runner::RunResult,
    dir: &Path,
) -> Result<Vec<std::path::PathBuf>, Exit> {
    let io = |e: std::io::Error| Exit::Failure(format!("{}: {e}", dir.display()));
    std::fs::create_dir_all(dir).map_err(io)?;
    let stem = sanitize(&r.summary.scene);
    let csv_path = dir.join(format!("{stem}.csv"));
    let json_path = dir.join(format!("{stem}.json"));
    write_run_csv(r, &csv_path)?;
    let json =
        serde_json::to_string_pretty(&r.summary).map_err(|e| Exit::Failure(e.to_string()))?;
    std::fs::write(&json_path, json + "\n").map_err(io)?;
    Ok(vec![csv_path, json_path])
}

fn sanitize(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

fn opt(v: Option<f64>, unit: &str) -> String {
    v.map_or_else(|| "-".to_string(), |x| format!("{x:.2} {unit}"))
}

pub fn format_summary(s: &crate::sim::summary::RunSummary) -> String {
    let ys: Vec<String> = s
        .y_at
        .iter()
        .map(|(t, y)| format!("y({t} s) = {}", opt(*y, "m")))
        .collect();
    format!(
        "{} [{}]: {} ({}); t = {:.2} s, end at ({:.2}, {:.2}) m, heading {:.2} deg, {:.1} km/h; {}; \
         radius {} (fit) / {} (v/r); peak a_y {:.2} m/s^2; {:.0}x real time\n",
        s.scene,
        s.driveline,
        s.outcome.label(),
        s.outcome_reason,
        s.sim_time_s,
        s.final_position_m[0],
        s.final_position_m[1],
        s.final_heading_deg,
        s.final_speed_kmh,
        ys.join(", "),
        opt(s.radius_m, "m"),
        opt(s.radius_yaw_m, "m"),
        s.peak_lateral_accel_mps2,
        s.real_time_factor
    )
}

/// `tvdsim check`: runs scenes and their expectations; `Ok` only if every one holds.
pub fn check(paths: &[std::path::PathBuf], junit: Option<&Path>, quiet: bool) -> Result<(), Exit> {
    use crate::scene::expect;
    use crate::scene::junit::{SuiteCase, junit_xml};
    let scenes = load_scenes(paths)?;
    let results = run_all(paths, scenes, quiet);
    let mut cases = Vec::new();
    let mut all_ok = true;
    for (path, r) in paths.iter().zip(results) {
        match r {
            Ok(r) => {
                let checks = expect::check(&r.scene.expect, &r.summary);
                for c in &checks {
                    all_ok &= c.passed;
                    println!(
                        "{} {}: {}: {}",
                        if c.passed { "PASS" } else { "FAIL" },
                        r.summary.scene,
                        c.name,
                        c.detail
                    );
                }
                if checks.is_empty() {
                    println!("PASS {}: ran (no expectations)", r.summary.scene);
                }
                cases.push(SuiteCase {
                    scene: r.summary.scene.clone(),
                    file: path.display().to_string(),
                    results: checks,
                    time_s: r.summary.wall_time_s,
                    error: None,
                });
            }
            Err(e) => {
                all_ok = false;
                println!("ERROR {}: {e:#}", path.display());
                cases.push(SuiteCase {
                    scene: path.display().to_string(),
                    file: path.display().to_string(),
                    results: vec![],
                    time_s: 0.0,
                    error: Some(format!("{e:#}")),
                });
            }
        }
    }
    if let Some(j) = junit {
        std::fs::write(j, junit_xml(&cases))
            .map_err(|e| Exit::Failure(format!("{}: {e}", j.display())))?;
    }
    if all_ok {
        Ok(())
    } else {
        Err(Exit::Failure("some expectations did not hold".to_string()))
    }
}

/// `tvdsim drive` (and `tvdsim` alone): the window, or one line saying why it cannot open.
pub fn drive(
    scene: Option<&Path>,
    screenshot: Option<PathBuf>,
    after_s: f64,
    record: Option<PathBuf>,
) -> Result<(), Exit> {
    if let Some(f) = &record
        && f.exists()
    {
        return Err(Exit::Usage(format!(
            "--record {}: the file exists already; a recording is never overwritten",
            f.display()
        )));
    }
    check_window_args(after_s)?;
    let (scene, dir) = match scene {
        Some(p) => (load_scenes(&[p.to_path_buf()])?.remove(0), scene_dir(p)),
        None => (
            crate::scene::Scene {
                name: "test pad".to_string(),
                duration_s: 3600.0,
                ..Default::default()
            },
            PathBuf::from("."),
        ),
    };
    let scene = scene.with_files_from(&dir);
    let car = crate::sim::runner::build_car(&scene, &dir)?;
    window_result(crate::gui::run_window(
        scene,
        car,
        crate::gui::DriveOptions {
            screenshot,
            after_s,
            record,
        },
        None,
    ))
}

/// The window needs a display; --after must be a time.
fn check_window_args(after_s: f64) -> Result<(), Exit> {
    if !crate::gui::display_available() {
        return Err(Exit::Failure(
            "no display (DISPLAY is not set), so no window: use the headless commands \
             `tvdsim run`, `tvdsim check`, `tvdsim paper`, `tvdsim replay verify` or `tvdsim configs`"
                .to_string(),
        ));
    }
    if !after_s.is_finite() {
        return Err(Exit::Usage(format!(
            "--after {after_s}: not allowed (allowed: a finite scene time in seconds)"
        )));
    }
    Ok(())
}

fn window_result(exit: bevy::app::AppExit) -> Result<(), Exit> {
    if exit.is_success() {
        Ok(())
    } else {
        Err(Exit::Failure("the window could not render".to_string()))
    }
}

/// `tvdsim replay FILE`: playback in the window.
pub fn replay_window(
    file: &Path,
    screenshot: Option<PathBuf>,
    after_s: f64,
    at_s: f64,
) -> Result<(), Exit> {
    let replay = read_replay(file)?;
    check_window_args(after_s)?;
    if !at_s.is_finite() || at_s < 0.0 {
        return Err(Exit::Usage(format!(
            "--at {at_s}: not allowed (allowed: seconds into the replay, 0 or more)"
        )));
    }
    let first = &replay.segments[0].header.scene;
    let car = crate::sim::runner::build_car(first, Path::new("."))?;
    let scene = first.clone();
    window_result(crate::gui::run_window(
        scene,
        car,
        crate::gui::DriveOptions {
            screenshot,
            after_s,
            record: None,
        },
        Some(crate::gui::Playback::new(replay, file.to_path_buf(), at_s)),
    ))
}

/// `tvdsim run SCENE --record FILE`.
pub fn record(
    paths: &[std::path::PathBuf],
    file: &Path,
    out_dir: &Path,
    json: bool,
    quiet: bool,
) -> Result<(), Exit> {
    let [path] = paths else {
        return Err(Exit::Usage(format!(
            "--record {}: records exactly one scene ({} given)",
            file.display(),
            paths.len()
        )));
    };
    if file.exists() {
        return Err(Exit::Usage(format!(
            "--record {}: the file exists already; a recording is never overwritten",
            file.display()
        )));
    }
    let scene = load_scenes(std::slice::from_ref(path))?.remove(0);
    let (result, replay) = crate::replay::verify::record_scene(&scene, &scene_dir(path))?;
    write_run_outputs(&result, out_dir)?;
    replay
        .write_new(file)
        .map_err(|e| Exit::Failure(e.to_string()))?;
    if json {
        let v = serde_json::to_string(&result.summary).map_err(|e| Exit::Failure(e.to_string()))?;
        println!("{v}");
    } else if !quiet {
        print!("{}", format_summary(&result.summary));
        let seg = &replay.segments[0];
        eprintln!(
            "recorded {} ({} command changes, {} samples)",
            file.display(),
            seg.commands.len(),
            seg.samples.len()
        );
    }
    Ok(())
}

fn read_replay(file: &Path) -> Result<crate::replay::Replay, Exit> {
    crate::replay::Replay::read(file).map_err(|e| Exit::Usage(e.to_string()))
}

/// `tvdsim replay verify FILE`.
pub fn replay_verify(file: &Path) -> Result<(), Exit> {
    let replay = read_replay(file)?;
    let samples: Vec<_> = crate::replay::verify::resimulate(&replay)?
        .into_iter()
        .map(|(_, s)| s)
        .collect();
    match crate::replay::verify::first_divergence(&replay, &samples) {
        None => {
            println!(
                "{}: re-simulates bit for bit ({} segment(s), {} samples compared, recorded by tvdsim {})",
                file.display(),
                samples.len(),
                samples.iter().map(Vec::len).sum::<usize>(),
                replay.tool_version
            );
            Ok(())
        }
        Some(d) => Err(Exit::Failure(format!("{}: diverges: {d}", file.display()))),
    }
}

/// A run's time series as CSV at `path`, written beside it first and renamed into place, so a
/// failed write never leaves a partial file under the real name.
fn write_run_csv(r: &crate::sim::runner::RunResult, path: &Path) -> Result<(), Exit> {
    let fail = |e: &dyn std::fmt::Display| Exit::Failure(format!("{}: {e}", path.display()));
    let name = path.file_name().unwrap_or_default().to_string_lossy();
    let tmp = path.with_file_name(format!(".{name}.tmp"));
    let file = std::fs::File::create(&tmp).map_err(|e| fail(&e))?;
    crate::sim::csv_out::write_csv(
        std::io::BufWriter::new(file),
        &r.shaft_names,
        &r.actuator_names,
        &r.history,
    )
    .map_err(|e| fail(&e))?;
    std::fs::rename(&tmp, path).map_err(|e| fail(&e))
}

/// The CSV file of segment `k` (0-based): `OUT` for the first, `OUT` with `-segN` before the
/// extension for the others, since each segment may be a different driveline with other columns.
pub fn segment_csv_path(out: &Path, k: usize) -> PathBuf {
    if k == 0 {
        return out.to_path_buf();
    }
    let stem = out.file_stem().unwrap_or_default().to_string_lossy();
    let ext = out
        .extension()
        .map_or(String::new(), |e| format!(".{}", e.to_string_lossy()));
    out.with_file_name(format!("{stem}-seg{}{ext}", k + 1))
}

/// `tvdsim replay export FILE --csv OUT`: the same columns as `tvdsim run`, one file per segment.
pub fn replay_export(file: &Path, csv_path: &Path) -> Result<(), Exit> {
    let replay = read_replay(file)?;
    let runs = crate::replay::verify::resimulate(&replay)?;
    for (k, (result, _)) in runs.iter().enumerate() {
        let path = segment_csv_path(csv_path, k);
        write_run_csv(result, &path)?;
        eprintln!(
            "wrote {} (segment {}: {})",
            path.display(),
            k + 1,
            replay.segments[k].header.cause.describe()
        );
    }
    Ok(())
}
