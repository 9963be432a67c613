//! Everything the commands write: stdout JSON, the one-line run summary, and files. Every file
//! goes through [`write_atomic`], so an interrupted or failed write never leaves a truncated file
//! under the real name. (Recordings are written by [`crate::replay::Replay::write_new`], which is
//! atomic too and also refuses an existing file.)

use std::io::Write;
use std::path::{Path, PathBuf};

use super::Exit;
use crate::analysis::{RunResult, RunSummary};
use crate::files::{self, Existing};

/// Prints `v` pretty on stdout, with a newline.
pub(super) fn print_json(v: &serde_json::Value) -> Result<(), Exit> {
    let fail = |e: &dyn std::fmt::Display| Exit::Failure(format!("stdout: {e}"));
    let mut out = std::io::stdout().lock();
    serde_json::to_writer_pretty(&mut out, v).map_err(|e| fail(&e))?;
    writeln!(out).map_err(|e| fail(&e))
}

/// `v` as one line of JSON.
pub(super) fn json_line(v: &impl serde::Serialize) -> Result<String, Exit> {
    serde_json::to_string(v).map_err(|e| Exit::Failure(e.to_string()))
}

/// Writes `path` atomically with [`crate::files::write_atomic`] (an existing output is replaced;
/// commands that must never replace one, recordings, refuse before they start), the error naming
/// the file.
pub(super) fn write_atomic(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<(), Exit> {
    files::write_atomic(path, Existing::Replace, write)
        .map_err(|e| Exit::Failure(format!("{}: {e}", path.display())))
}

/// A run's time series as CSV at `path` (the columns of [`crate::export::csv`]), written atomically.
pub(super) fn write_run_csv(r: &RunResult, path: &Path) -> Result<(), Exit> {
    write_atomic(path, |out| {
        crate::export::csv::write_csv(out, &r.shaft_names, &r.actuator_names, &r.history)
            .map_err(std::io::Error::from)
    })
}

/// Writes `<scene>.csv` and `<scene>.json` under `dir`, creating it (each run replaces its own
/// earlier outputs, and the caller says so); returns the two paths.
pub(super) fn write_run_outputs(r: &RunResult, dir: &Path) -> Result<Vec<PathBuf>, Exit> {
    std::fs::create_dir_all(dir).map_err(|e| Exit::Failure(format!("{}: {e}", dir.display())))?;
    let stem = file_stem_for(&r.summary.scene);
    let csv_path = dir.join(format!("{stem}.csv"));
    let json_path = dir.join(format!("{stem}.json"));
    write_run_csv(r, &csv_path)?;
    let json =
        serde_json::to_string_pretty(&r.summary).map_err(|e| Exit::Failure(e.to_string()))?;
    write_atomic(&json_path, |out| writeln!(out, "{json}"))?;
    Ok(vec![csv_path, json_path])
}

/// A scene name as a file stem (see [`crate::files::safe_file_stem`]).
fn file_stem_for(scene_name: &str) -> String {
    crate::files::safe_file_stem(scene_name)
}

/// The CSV file of segment `k` (0-based): `OUT` for the first, `OUT` with `-segN` before the
/// extension for the others, since each segment may be a different driveline with other columns.
pub(super) fn segment_csv_path(out: &Path, k: usize) -> PathBuf {
    if k == 0 {
        return out.to_path_buf();
    }
    let stem = out.file_stem().unwrap_or_default().to_string_lossy();
    let ext = out
        .extension()
        .map_or(String::new(), |e| format!(".{}", e.to_string_lossy()));
    out.with_file_name(format!("{stem}-seg{}{ext}", k + 1))
}

fn opt(v: Option<f64>, unit: &str) -> String {
    v.map_or_else(|| "-".to_string(), |x| format!("{x:.2} {unit}"))
}

/// The one-line summary `tvdsim run` prints per scene (with its newline).
pub(super) fn format_summary(s: &RunSummary) -> String {
    let ys: Vec<String> = s
        .y_at
        .iter()
        .map(|(t, y)| format!("y({t} s) = {}", opt(*y, "m")))
        .collect();
    // Only what happened: an actuator that never slipped and a solver that always settled add
    // nothing to the line.
    let e = &s.driveline_energy;
    let mut extra = String::new();
    for a in 0..2 {
        if e.slip_energy_kj[a] > 0.0 {
            extra.push_str(&format!(
                "; {} slip {:.1} kJ (mean {:.2} kW, peak {:.2} kW)",
                e.actuators[a],
                e.slip_energy_kj[a],
                e.mean_slip_power_w[a] / 1000.0,
                e.peak_slip_power_w[a] / 1000.0
            ));
        }
    }
    let h = &s.driveline_solver;
    if h.unsettled_steps > 0 {
        extra.push_str(&format!(
            "; driveline: {} unsettled stick/slip steps (first at t = {})",
            h.unsettled_steps,
            opt(h.first_unsettled_at_s, "s")
        ));
    }
    if let Some(t) = h.solve_failed_at_s {
        extra.push_str(&format!("; driveline solve failed at t = {t:.3} s"));
    }
    format!(
        "{} [{}]: {} ({}); t = {:.2} s, end at ({:.2}, {:.2}) m, heading {:.2} deg, {:.1} km/h; {}; \
         radius {} (fit) / {} (v/r); peak a_y {:.2} m/s^2{}; {:.0}x real time\n",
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
        extra,
        s.real_time_factor
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn later_segments_get_their_number_before_the_extension() {
        let out = Path::new("dir/run.csv");
        assert_eq!(segment_csv_path(out, 0), out);
        assert_eq!(segment_csv_path(out, 1), Path::new("dir/run-seg2.csv"));
        assert_eq!(segment_csv_path(Path::new("run"), 2), Path::new("run-seg3"));
    }

    #[test]
    fn a_scene_name_becomes_a_safe_file_stem() {
        assert_eq!(file_stem_for("paper-rav b2/x.y"), "paper-rav_b2_x_y");
    }

    #[test]
    fn an_atomic_write_replaces_the_file_whole_and_a_failed_one_leaves_it() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a.csv");
        std::fs::write(&path, "old").unwrap();
        write_atomic(&path, |out| write!(out, "new")).unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "new");
        let err = write_atomic(&path, |out| {
            write!(out, "half")?;
            Err(std::io::Error::other("disk full"))
        })
        .unwrap_err();
        assert_eq!(err.code(), 1);
        assert!(err.message().contains("a.csv") && err.message().contains("disk full"));
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "new");
        // no temporary file is left behind
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }
}
