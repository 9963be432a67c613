//! The paper's cornering comparison: SA, OD, SPC-TVD and Rav-TVD on the fixed 5 degree left steer at
//! 60 km/h, each TVD with the actuator that tightens the turn (actuator 2 turns left, see README).
//!
//! Two comparisons. At equal actuator torque: every TVD's actuator at the paper's full 7200 N
//! (230 N m), as the paper ran it; a TVD that moves more wheel torque per N m then mostly shows its
//! size. At equal yaw moment: each TVD's force set so that its rear axle's drive-torque
//! difference gives the yaw moment the Rav-TVD's gives at full B2, `M = delta_T track / (2 r)`.
//! Quasi-statically `delta_T = transfer x T_actuator` (`driveline::actuator_transfer`) and a
//! sliding actuator's torque is proportional to its force, so the force is
//! `F = F_ref |transfer_ref| c_ref / (|transfer| c)` with c the kinetic torque per N; the moment
//! each run achieved is then measured from its telemetry, `(Fx_rr - Fx_rl) track / 2` over the
//! steady part (the rear tires' longitudinal forces: the drive-torque difference over the wheel
//! radius, less the wheels' own inertia and rolling-resistance difference, both small in a
//! steady turn).

use std::path::{Path, PathBuf};

use super::vehicle_runs::{
    actuator_label, engaged_actuator, final_steer_deg, fmt_opt, run_paper_files, run_plan,
    trajectory,
};
use crate::analysis::{RunResult, steady_part};
use crate::driveline::{DrivelineKind, actuator_transfer};
use crate::export::plot::{Panel, save_panels};
use crate::scene::{Outcome, Scene, Schedule};
use crate::vehicle::Axle;

/// Long enough for every car to settle on its circle (the SA and OD scenes' own duration).
pub const DURATION_S: f64 = 20.0;
/// The paper's scenes of the four drivelines on the 5 degree turn: the SA / OD comparison's, and
/// each TVD's actuation case with the actuator that tightens a left turn (actuator 2).
const CASE_FILES: [&str; 4] = [
    "sa_vs_od_5deg_sa",
    "sa_vs_od_5deg_od",
    "actuation_spctvd_5deg_c2",
    "actuation_ravtvd_5deg_b2",
];

pub struct CorneringCase {
    pub kind: DrivelineKind,
    pub actuation: String,
    pub result: RunResult,
    /// The engaged actuator's largest commanded force (N), 0 without one.
    pub force_n: f64,
    /// The yaw moment its rear axle's drive-torque difference achieved (N m, positive left);
    /// `None` when the run did not settle on a circle.
    pub yaw_moment_nm: Option<f64>,
    /// The same case at the equal yaw moment; `None` for SA and OD (no actuator) and for the
    /// reference (the Rav-TVD at full B2, which is its own equal-moment case).
    pub equal_yaw: Option<EqualYawRun>,
}

/// A TVD's run at the force that gives the reference's yaw moment.
pub struct EqualYawRun {
    /// Its actuator's force (N), from the transfer ratios.
    pub force_n: f64,
    /// The yaw moment the run achieved (N m); `None` when it did not settle on a circle.
    pub yaw_moment_nm: Option<f64>,
    /// The run.
    pub result: RunResult,
}

/// Largest force of a schedule (N).
fn peak(s: &Schedule) -> f64 {
    s.points.iter().map(|p| p.1).fold(s.initial, f64::max)
}

/// The engaged actuator's schedule of a scene, and its index.
fn engaged_schedule(scene: &Scene) -> Option<(usize, &Schedule)> {
    let m = &scene.maneuver;
    engaged_actuator(scene).map(|a| (a, [&m.actuator1_n, &m.actuator2_n][a]))
}

/// Wheel-torque difference per N of force of actuator `index` of the scene's driveline (N m per N):
/// its quasi-static transfer times its kinetic torque per N.
fn transfer_per_newton(scene: &Scene, index: usize) -> anyhow::Result<f64> {
    let d = scene.driveline.build(scene.vehicle.wheel_inertia_kgm2)?;
    let law = d.actuator(index).map(|f| f.law).unwrap_or_default();
    Ok(actuator_transfer(&d, index).abs() * law.kinetic_torque_nm(1.0))
}

/// Mean yaw moment of the rear axle's longitudinal-force difference over the steady part (N m,
/// positive turning left): `(Fx_rr - Fx_rl) track / 2`. `None` unless the run settled on a circle
/// (a mean over a spinning car says nothing about the driveline).
pub fn rear_yaw_moment_nm(r: &RunResult) -> Option<f64> {
    let steady = steady_part(&r.scene, &r.history);
    if steady.is_empty() || r.summary.outcome != Outcome::Circle {
        return None;
    }
    let half_track = 0.5 * r.scene.vehicle.track_of(Axle::Rear);
    let sum: f64 = steady
        .iter()
        .map(|s| (s.wheels[3].fx_n - s.wheels[2].fx_n) * half_track)
        .sum();
    Some(sum / steady.len() as f64)
}

/// Runs the four cases, each its scene file run for [`DURATION_S`]; the driveline and its
/// actuator are read from the scene. Then each TVD other than the Rav-TVD again, at the force that
/// gives the Rav-TVD's yaw moment.
pub fn run() -> anyhow::Result<Vec<CorneringCase>> {
    let runs = run_paper_files(&CASE_FILES, "cornering", DURATION_S)?;
    let reference = runs
        .iter()
        .find(|r| r.scene.driveline.kind() == DrivelineKind::RavTvd)
        .ok_or_else(|| anyhow::anyhow!("the cornering cases have no Rav-TVD"))?;
    let (ref_index, ref_schedule) = engaged_schedule(&reference.scene)
        .ok_or_else(|| anyhow::anyhow!("the Rav-TVD cornering case engages no brake"))?;
    let ref_per_n = transfer_per_newton(&reference.scene, ref_index)?;
    let ref_force = peak(ref_schedule);
    let mut plan = Vec::new();
    for (k, r) in runs.iter().enumerate() {
        let kind = r.scene.driveline.kind();
        if let Some((a, sch)) = engaged_schedule(&r.scene)
            && kind != DrivelineKind::RavTvd
        {
            let force = ref_force * ref_per_n / transfer_per_newton(&r.scene, a)?;
            let scale = force / peak(sch);
            let mut scene = r.scene.clone();
            scene.name = format!("{}-equal-yaw", r.scene.name);
            let m = &mut scene.maneuver;
            let s = [&mut m.actuator1_n, &mut m.actuator2_n][a].clone();
            let scaled = Schedule {
                initial: s.initial * scale,
                points: s.points.iter().map(|&(t, v)| (t, v * scale)).collect(),
                ..s
            };
            *[&mut m.actuator1_n, &mut m.actuator2_n][a] = scaled;
            plan.push((k, force, scene));
        }
    }
    let mut equal = run_plan(plan, |(_, _, scene)| scene.clone())?;
    Ok(runs
        .into_iter()
        .enumerate()
        .map(|(k, result)| {
            let kind = result.scene.driveline.kind();
            let equal_yaw = equal
                .iter()
                .position(|((i, _, _), _)| *i == k)
                .map(|p| equal.remove(p))
                .map(|((_, force_n, _), result)| EqualYawRun {
                    force_n,
                    yaw_moment_nm: rear_yaw_moment_nm(&result),
                    result,
                });
            CorneringCase {
                kind,
                actuation: actuator_label(kind, engaged_actuator(&result.scene)),
                force_n: engaged_schedule(&result.scene).map_or(0.0, |(_, s)| peak(s)),
                yaw_moment_nm: rear_yaw_moment_nm(&result),
                equal_yaw,
                result,
            }
        })
        .collect())
}

pub fn to_json(cases: &[CorneringCase]) -> serde_json::Value {
    serde_json::Value::Array(
        cases
            .iter()
            .map(|c| {
                // The equal-moment run of the reference is the reference itself.
                let equal = match &c.equal_yaw {
                    Some(e) => (
                        Some(e.force_n),
                        e.result.summary.radius_m,
                        e.yaw_moment_nm,
                        Some(e.result.summary.outcome.label()),
                    ),
                    None if c.force_n > 0.0 => (
                        Some(c.force_n),
                        c.result.summary.radius_m,
                        c.yaw_moment_nm,
                        Some(c.result.summary.outcome.label()),
                    ),
                    None => (None, None, None, None),
                };
                serde_json::json!({
                    "driveline": c.kind.code(),
                    "actuation": c.actuation,
                    "radius_m": c.result.summary.radius_m,
                    "actuator_force_n": c.force_n,
                    "yaw_moment_nm": c.yaw_moment_nm,
                    "equal_yaw_force_n": equal.0,
                    "equal_yaw_radius_m": equal.1,
                    "equal_yaw_moment_nm": equal.2,
                    "equal_yaw_outcome": equal.3,
                })
            })
            .collect(),
    )
}

pub fn format_report(cases: &[CorneringCase]) -> String {
    let steer_deg = cases
        .first()
        .map_or(0.0, |c| final_steer_deg(&c.result.scene));
    let mut s = format!(
        "Cornering, {steer_deg} degree left steer at 60 km/h (paper: SPC-TVD tightest, then \
         Rav-TVD, both tighter than OD and SA; the paper gives no numbers here)\n\
         At equal actuator torque (each TVD's actuator at its full force):\n"
    );
    for c in cases {
        let r = &c.result.summary;
        s.push_str(&format!(
            "{:<8} actuation {:<5} {:>6.0} N  radius {:>8} m (v/r {:>8} m), rear yaw moment \
             {:>7} N m, outcome {}\n",
            c.kind.code(),
            c.actuation,
            c.force_n,
            fmt_opt(r.radius_m, 2),
            fmt_opt(r.radius_yaw_m, 2),
            fmt_opt(c.yaw_moment_nm, 1),
            r.outcome.label()
        ));
    }
    s.push_str(
        "At equal yaw moment (each TVD's force set for the Rav-TVD's moment at full force, by the \
         transfer ratios; moment as achieved):\n",
    );
    for c in cases.iter().filter(|c| c.force_n > 0.0) {
        let (force, moment, r) = match &c.equal_yaw {
            Some(e) => (e.force_n, e.yaw_moment_nm, &e.result.summary),
            None => (c.force_n, c.yaw_moment_nm, &c.result.summary),
        };
        s.push_str(&format!(
            "{:<8} actuation {:<5} {:>6.0} N  radius {:>8} m (v/r {:>8} m), rear yaw moment \
             {:>7} N m, outcome {}\n",
            c.kind.code(),
            c.actuation,
            force,
            fmt_opt(r.radius_m, 2),
            fmt_opt(r.radius_yaw_m, 2),
            fmt_opt(moment, 1),
            r.outcome.label()
        ));
    }
    s
}

pub fn write_outputs(cases: &[CorneringCase], dir: &Path) -> anyhow::Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir)?;
    let series = cases
        .iter()
        .map(|c| trajectory(format!("{} ({})", c.kind.code(), c.actuation), &c.result))
        .chain(cases.iter().filter_map(|c| {
            c.equal_yaw.as_ref().map(|e| {
                trajectory(
                    format!(
                        "{} ({}, {:.0} N, equal yaw moment)",
                        c.kind.code(),
                        c.actuation,
                        e.force_n
                    ),
                    &e.result,
                )
            })
        }))
        .collect();
    let path = dir.join("cornering.png");
    save_panels(
        &path,
        &[Panel::new(
            "Trajectories, 5 degree left steer, 60 km/h",
            "x (m)",
            "y (m)",
            series,
        )
        .equal_axes()],
        1,
        (900, 900),
    )?;
    Ok(vec![path])
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The equal-yaw-moment comparison: the SPC-TVD's force comes from the transfer ratios
    /// (7200 N x 0.4 / 1.0), and the moment its run achieves, measured from the rear tires'
    /// forces, is the Rav-TVD's within 2 % (the quasi-static transfer holds in a steady turn).
    /// At equal actuator torque the SPC-TVD moves 2.5 times the Rav-TVD's torque and does not
    /// settle on the same turn.
    #[test]
    fn at_equal_yaw_moment_the_spc_tvd_runs_at_the_force_its_transfer_ratio_gives() {
        let cases = run().unwrap();
        let find = |k| cases.iter().find(|c| c.kind == k).unwrap();
        let (spc, rav) = (find(DrivelineKind::SpcTvd), find(DrivelineKind::RavTvd));
        assert!(rav.equal_yaw.is_none(), "the reference is its own case");
        let e = spc.equal_yaw.as_ref().unwrap();
        assert!((e.force_n - 7200.0 * 0.4).abs() < 1e-6, "{}", e.force_n);
        let m_rav = rav.yaw_moment_nm.unwrap();
        let m_spc = e.yaw_moment_nm.unwrap();
        assert!(m_rav > 100.0, "Rav-TVD B2 turns left: {m_rav} N m");
        assert!(
            (m_spc - m_rav).abs() < 0.02 * m_rav,
            "SPC-TVD {m_spc} N m vs Rav-TVD {m_rav} N m"
        );
        assert_ne!(
            spc.yaw_moment_nm.map(|m| (m - m_rav).abs() < 0.02 * m_rav),
            Some(true),
            "at full force the SPC-TVD must not match the Rav-TVD's moment"
        );
        let json = to_json(&cases);
        let row = &json[2];
        assert_eq!(row["driveline"], "SPC-TVD");
        assert_eq!(row["equal_yaw_force_n"].as_f64(), Some(e.force_n));
        assert!(format_report(&cases).contains("At equal yaw moment"));
    }
}
