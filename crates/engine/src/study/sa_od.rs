//! The paper's SA versus OD comparison on the fixed 5 degree left steer at 60 km/h: rear tire
//! speeds, traction and normal loads, and the trajectory of each rear tire.

use std::path::{Path, PathBuf};

use super::vehicle_runs::{fmt_opt, run_paper_files};
use crate::analysis::RunResult;
use crate::driveline::DrivelineKind;
use crate::export::plot::{Panel, Series, save_panels};
use crate::sim::Sample;
use crate::vehicle::Axle;

/// The comparison's length: the first 10 s of the SA and OD scenes (the steer comes on at 0.2 s).
pub const DURATION_S: f64 = 10.0;
/// Corner indices of the rear tires (rl = W1, rr = W2).
const REAR: [(usize, &str); 2] = [(2, "rear left"), (3, "rear right")];
/// The paper's SA and OD scenes on the 5 degree turn.
const CASE_FILES: [&str; 2] = ["sa_vs_od_5deg_sa", "sa_vs_od_5deg_od"];

/// Runs SA and OD, each its scene file for [`DURATION_S`].
pub fn run() -> anyhow::Result<Vec<(DrivelineKind, RunResult)>> {
    let runs = run_paper_files(&CASE_FILES, "sa-od", DURATION_S)?;
    Ok(runs
        .into_iter()
        .map(|r| (r.scene.driveline.kind(), r))
        .collect())
}

/// World position of a rear tire's contact patch from the body pose (flat pad).
fn rear_tire_xy(r: &RunResult, s: &Sample, side: f64) -> (f64, f64) {
    let v = &r.scene.vehicle;
    let b = v.wheelbase_m - v.cg_to_front_axle_m;
    let (sin, cos) = s.heading_deg.to_radians().sin_cos();
    let (dx, dy) = (-b, side * v.track_of(Axle::Rear) / 2.0);
    (s.x_m + cos * dx - sin * dy, s.y_m + sin * dx + cos * dy)
}

fn series(
    runs: &[(DrivelineKind, RunResult)],
    value: impl Fn(&RunResult, &Sample, usize) -> (f64, f64),
) -> Vec<Series> {
    runs.iter()
        .flat_map(|(k, r)| {
            let value = &value;
            REAR.iter().map(move |&(corner, name)| {
                Series::new(
                    format!("{} {name}", k.code()),
                    r.history
                        .iter()
                        .filter(|s| s.t_s >= 0.0)
                        .map(|s| value(r, s, corner))
                        .collect(),
                )
            })
        })
        .collect()
}

pub fn to_json(runs: &[(DrivelineKind, RunResult)]) -> serde_json::Value {
    serde_json::Value::Array(
        runs.iter()
            .map(|(k, r)| {
                let last = r.history.last();
                let rear = |q: fn(&Sample, usize) -> f64| {
                    last.map(|s| REAR.map(|(c, _)| q(s, c))).unwrap_or_default()
                };
                serde_json::json!({
                    "driveline": k.code(),
                    "radius_m": r.summary.radius_m,
                    "rear_fz_n": rear(|s, c| s.wheels[c].fz_n),
                    "rear_fx_n": rear(|s, c| s.wheels[c].fx_n),
                    "rear_omega_radps": rear(|s, c| s.wheels[c].omega_radps),
                })
            })
            .collect(),
    )
}

pub fn format_report(runs: &[(DrivelineKind, RunResult)]) -> String {
    let mut s = String::from(
        "SA vs OD, 5 degree left steer at 60 km/h, end of run (paper: OD turns more easily than SA; \
         normal load moves from the inner (left) to the outer (right) rear tire)\n",
    );
    for (k, r) in runs {
        let Some(last) = r.history.last() else {
            continue;
        };
        let w = |c: usize| &last.wheels[c];
        s.push_str(&format!(
            "{:<3} radius {:>7} m; rear left / right: Fz {:.0} / {:.0} N, Fx {:.0} / {:.0} N, \
             speed {:.2} / {:.2} rad/s\n",
            k.code(),
            fmt_opt(r.summary.radius_m, 2),
            w(2).fz_n,
            w(3).fz_n,
            w(2).fx_n,
            w(3).fx_n,
            w(2).omega_radps,
            w(3).omega_radps
        ));
    }
    s
}

pub fn write_outputs(
    runs: &[(DrivelineKind, RunResult)],
    dir: &Path,
) -> anyhow::Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir)?;
    let panels = [
        Panel::new(
            "Rear tire speed",
            "time (s)",
            "rad/s",
            series(runs, |_, s, c| (s.t_s, s.wheels[c].omega_radps)),
        ),
        Panel::new(
            "Rear tire traction Fx",
            "time (s)",
            "N",
            series(runs, |_, s, c| (s.t_s, s.wheels[c].fx_n)),
        ),
        Panel::new(
            "Rear tire normal load Fz",
            "time (s)",
            "N",
            series(runs, |_, s, c| (s.t_s, s.wheels[c].fz_n)),
        ),
        Panel::new(
            "Rear tire trajectories",
            "x (m)",
            "y (m)",
            series(runs, |r, s, c| {
                rear_tire_xy(r, s, if c == 2 { 1.0 } else { -1.0 })
            }),
        )
        .equal_axes(),
    ];
    let path = dir.join("sa_od.png");
    save_panels(&path, &panels, 2, (1400, 1100))?;
    Ok(vec![path])
}
