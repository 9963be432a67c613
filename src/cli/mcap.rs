//! `--mcap FILE`: a finished run handed to [`crate::export::mcap`] as plain data (each telemetry
//! sample field by field, the car's shape from its parameters, the scene as RON) and written
//! atomically. An MCAP file is the user's like a recording: an existing one is never replaced,
//! and that is refused before anything runs ([`refuse_existing`]).

use std::path::Path;

use super::Exit;
use crate::analysis::RunResult;
use crate::driveline::SlipState;
use crate::export::mcap::{
    ActuatorMode, ActuatorState, BodyState, CarShape, CommandState, McapRun, Tick, WheelState,
    YawControlState, encode_mcap,
};
use crate::files::{self, Existing};
use crate::scene::Scene;
use crate::sim::Sample;
use crate::vehicle::{BODY_CENTRE_FROM_CG, BODY_HALF_EXTENTS, ackermann_angles_rad, bevy_to_iso};

/// Drawn tire width (m; display only): a 205-225 mm passenger-car tread.
const WHEEL_WIDTH_M: f64 = 0.22;

/// Refuses `file` when it exists already (bad input, exit 2), naming it, before a run starts.
pub(super) fn refuse_existing(flag: &str, file: &Path) -> Result<(), Exit> {
    if file.is_dir() {
        return Err(Exit::Usage(format!(
            "{flag} {}: is a folder; give the name of a new .mcap file",
            file.display()
        )));
    }
    if file.exists() {
        return Err(Exit::Usage(format!(
            "{flag} {}: the file exists already; an MCAP file is never overwritten",
            file.display()
        )));
    }
    Ok(())
}

/// The car's drawn shape from the scene's vehicle (ISO body axes, origin at the CG).
fn car_shape(scene: &Scene) -> CarShape {
    let p = &scene.vehicle;
    let corners = crate::vehicle::corners(p);
    CarShape {
        wheel_centres_m: std::array::from_fn(|k| {
            let h = corners[k].hardpoint_m;
            let axle = crate::vehicle::Axle::of(corners[k].is_front);
            let loaded =
                p.wheel_radius_m - corners[k].static_load_n / p.tire_vertical_stiffness_of(axle);
            [h[0], h[1], loaded - p.cg_height_m]
        }),
        wheel_radius_m: p.wheel_radius_m,
        wheel_width_m: WHEEL_WIDTH_M,
        body_centre_m: bevy_to_iso(BODY_CENTRE_FROM_CG.as_dvec3()),
        // Half extents are lengths, not a position: only the axes are swapped.
        body_half_extents_m: bevy_to_iso(BODY_HALF_EXTENTS.as_dvec3()).map(f64::abs),
        cg_height_m: p.cg_height_m,
    }
}

fn mode(s: SlipState) -> ActuatorMode {
    match s {
        SlipState::Open => ActuatorMode::Open,
        SlipState::Forward => ActuatorMode::SlipForward,
        SlipState::Stuck => ActuatorMode::Stuck,
        SlipState::Backward => ActuatorMode::SlipBackward,
    }
}

/// One sample as the export's tick: the same fields, the same units.
fn tick(scene: &Scene, s: &Sample) -> Tick {
    let p = &scene.vehicle;
    let (steer_l, steer_r) = ackermann_angles_rad(
        s.command.steer_deg.to_radians(),
        p.wheelbase_m,
        p.track_of(crate::vehicle::Axle::Front),
    );
    Tick {
        body: BodyState {
            t_s: s.t_s,
            x_m: s.x_m,
            y_m: s.y_m,
            heading_deg: s.heading_deg,
            speed_kmh: s.speed_kmh,
            yaw_rate_degps: s.yaw_rate_degps,
            lateral_accel_mps2: s.lateral_accel_mps2,
            sideslip_deg: s.sideslip_deg,
            roll_deg: s.roll_deg,
            up_z: s.up_z,
            drive_torque_nm: s.drive_torque_nm,
        },
        command: CommandState {
            target_speed_kmh: s.command.target_speed_kmh,
            steer_deg: s.command.steer_deg,
            actuator_1_n: s.command.actuator_n[0],
            actuator_2_n: s.command.actuator_n[1],
            throttle: s.command.throttle.unwrap_or(0.0),
            throttle_on: s.command.throttle.is_some(),
            yaw_control: s.command.yaw_control,
        },
        wheels: s.wheels.map(|w| WheelState {
            omega_radps: w.omega_radps,
            kappa: w.kappa,
            alpha_deg: w.alpha_deg,
            fx_n: w.fx_n,
            fy_n: w.fy_n,
            fz_n: w.fz_n,
            camber_deg: w.camber_deg,
            loaded_radius_m: w.loaded_radius_m,
            mu_scale: w.mu_scale,
        }),
        wheel_steer_deg: [steer_l.to_degrees(), steer_r.to_degrees(), 0.0, 0.0],
        actuators: s.actuators.map(|a| ActuatorState {
            force_n: a.force_n,
            torque_nm: a.torque_nm,
            state: mode(a.state),
            slip_power_w: a.slip_power_w,
        }),
        shafts_radps: s.shafts_radps.clone(),
        yaw_control: YawControlState {
            yaw_rate_ref_degps: s.yaw_rate_ref_degps,
            yaw_moment_demand_nm: s.yaw_moment_demand_nm,
        },
    }
}

/// Writes the run `r` as MCAP at `file` (never replacing one; its folder is created), and says
/// what it wrote unless `quiet`.
pub(super) fn write_run_mcap(r: &RunResult, file: &Path, quiet: bool) -> Result<(), Exit> {
    let fail = |e: &dyn std::fmt::Display| Exit::Failure(format!("{}: {e}", file.display()));
    let scene_ron = ron::ser::to_string_pretty(&r.scene, ron::ser::PrettyConfig::default())
        .map_err(|e| fail(&e))?;
    // The summary without the fields that measure the machine (wall time, real-time factor), so
    // the same run, or its replay re-simulated, gives the same file byte for byte.
    let mut summary = serde_json::to_value(&r.summary).map_err(|e| fail(&e))?;
    if let Some(fields) = summary.as_object_mut() {
        fields.remove("wall_time_s");
        fields.remove("real_time_factor");
    }
    let summary_json = serde_json::to_string_pretty(&summary).map_err(|e| fail(&e))?;
    let ticks: Vec<Tick> = r.history.iter().map(|s| tick(&r.scene, s)).collect();
    let run = McapRun {
        scene_name: &r.scene.name,
        scene_ron: &scene_ron,
        summary_json: &summary_json,
        start_time_s: -r.scene.maneuver.launch_s,
        car: car_shape(&r.scene),
        shaft_names: &r.shaft_names,
        actuator_names: &r.actuator_names,
        ticks: &ticks,
    };
    let (bytes, stats) = encode_mcap(&run).map_err(|e| fail(&e))?;
    files::write_atomic(file, Existing::Refuse, |out| out.write_all(&bytes)).map_err(|e| {
        // A folder, an unwritable place or a file that appeared meanwhile: the user's to fix.
        Exit::Usage(format!("--mcap {}: {e}", file.display()))
    })?;
    if !quiet {
        eprintln!(
            "wrote {} ({} messages on {} topics, {:.3} s)",
            file.display(),
            stats.messages,
            stats.topics.len(),
            (stats.time_range_ns.1 - stats.time_range_ns.0) as f64 * 1e-9
        );
    }
    Ok(())
}
