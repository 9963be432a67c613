//! Loading and running scenes, shared by `run` and `check`: every file is read before anything
//! runs, then the runs go on all cores with a progress bar each.

use std::path::PathBuf;

use super::Exit;
use crate::analysis::RunResult;
use crate::scene::Scene;

/// Loads every scene first, so a bad file stops the command before anything runs (exit code 2,
/// with the loader's file:line:column, field and allowed values; a tire file that cannot be used
/// is bad input too). A tire that does not fit its car is warned about on stderr.
pub(super) fn load_scenes(paths: &[PathBuf]) -> Result<Vec<Scene>, Exit> {
    let scenes = paths
        .iter()
        .map(|p| crate::scene::load_scene(p).map_err(|e| Exit::Usage(e.to_string())))
        .collect::<Result<Vec<_>, _>>()?;
    for (path, scene) in paths.iter().zip(&scenes) {
        for w in tire_warnings(scene) {
            eprintln!("warning: {}: {w}", path.display());
        }
    }
    Ok(scenes)
}

/// The tire-fit warnings of a scene, each naming the tire ([`crate::scene::tire_fit_warnings`]);
/// with a tire per axle, each axle's tire on its own corners, naming the axle too.
fn tire_warnings(scene: &Scene) -> Vec<String> {
    if !scene.tire.is_per_axle() {
        // load_scene has read the tire already; a tire that fails here fails the run with its
        // error.
        let Ok(c) = scene.tire.coefficients() else {
            return Vec::new();
        };
        let tire = scene.tire.file.as_deref().unwrap_or("(built-in)");
        return crate::scene::tire_fit_warnings(&c, &scene.vehicle)
            .iter()
            .map(|w| format!("tire {tire}: {w}"))
            .collect();
    }
    let mut out = Vec::new();
    for axle in crate::vehicle::Axle::BOTH {
        let spec = scene.tire.for_axle(axle);
        let Ok(c) = spec.coefficients() else { continue };
        let tire = spec.file.as_deref().unwrap_or("(built-in)");
        for w in crate::scene::axle_tire_fit_warnings(&c, &scene.vehicle, axle) {
            out.push(format!("{axle} tire {tire}: {w}"));
        }
    }
    out
}

/// Runs scenes on all cores (one App per worker), with a progress bar per long run; the results
/// come back in the order of `scenes`.
pub(super) fn run_all(scenes: Vec<Scene>, quiet: bool) -> Vec<anyhow::Result<RunResult>> {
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
        .map(|scene| {
            let long = scene.duration_s + scene.maneuver.launch_s > 1.0;
            let bar = if long {
                multi.add(ProgressBar::new(1000))
            } else {
                ProgressBar::hidden()
            };
            bar.set_style(style.clone());
            bar.set_prefix(scene.name.clone());
            let r = crate::analysis::run_scene(&scene, |f| bar.set_position((f * 1000.0) as u64));
            bar.finish_and_clear();
            r
        })
        .collect()
}
