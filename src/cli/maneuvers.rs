//! `tvdsim maneuvers`: the standard maneuvers' comparison ([`crate::maneuvers`]); a table per
//! maneuver on stdout, or with `--json` the array of results; CSVs and PNGs under `--out`.

use super::Exit;
use super::args::ManeuversArgs;
use crate::driveline::DrivelineKind;
use std::path::Path;

use crate::maneuvers::{Maneuver, SuiteOptions, run_suite, tables};
use crate::scene::{VehicleFile, find_preset, load_vehicle_file};
use crate::vehicle::SurfaceSpec;

/// Bad names exit 2 before anything runs; a suite that cannot write its files exits 1.
pub(super) fn run(args: &ManeuversArgs) -> Result<(), Exit> {
    let maneuvers = match &args.maneuver {
        None => Maneuver::ALL.to_vec(),
        Some(n) => vec![Maneuver::from_name(n).ok_or_else(|| {
            Exit::Usage(format!(
                "--maneuver {n}: not a maneuver; allowed: {}",
                Maneuver::ALL.map(|m| m.name()).join(", ")
            ))
        })?],
    };
    let drivelines = match &args.driveline {
        None => DrivelineKind::ALL.to_vec(),
        Some(n) => vec![DrivelineKind::from_code(n).ok_or_else(|| {
            Exit::Usage(format!(
                "--driveline {n}: not a driveline; allowed: {}",
                DrivelineKind::ALL.map(|k| k.code()).join(", ")
            ))
        })?],
    };
    if let Some(s) = &args.surface
        && SurfaceSpec::named(s).is_none()
    {
        return Err(Exit::Usage(format!(
            "--surface {s}: not a surface; allowed: {}",
            SurfaceSpec::names().join(", ")
        )));
    }
    let car = match &args.vehicle {
        None => VehicleFile::default(),
        Some(v) => car(v)?,
    };
    let rows = run_suite(&SuiteOptions {
        maneuvers,
        drivelines,
        surface: args.surface.clone(),
        out_dir: args.out.clone(),
        car,
    })?;
    if args.json {
        let text = serde_json::to_string_pretty(&rows).map_err(|e| Exit::Failure(e.to_string()))?;
        println!("{text}");
    } else {
        print!("{}", tables(&rows));
        eprintln!(
            "wrote the runs' CSVs and the plots under {}",
            args.out.display()
        );
    }
    Ok(())
}

/// `--vehicle`: a preset's name (looked up from the working folder, see `scene::presets_dir`),
/// else a vehicle file's path; neither, or a bad file, exits 2 naming what is allowed.
fn car(v: &str) -> Result<VehicleFile, Exit> {
    let file = match find_preset(v, Path::new("")) {
        Ok(f) => f,
        Err(_) if Path::new(v).is_file() => v.into(),
        Err(allowed) => {
            return Err(Exit::Usage(format!(
                "--vehicle {v}: not a preset nor a vehicle file; allowed: {allowed}, or a vehicle \
                 file's path"
            )));
        }
    };
    load_vehicle_file(&file).map_err(|e| Exit::Usage(format!("--vehicle {v}: {e}")))
}
