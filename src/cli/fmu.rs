//! `tvdsim fmu`: an FMI 2.0 Co-Simulation FMU of a scene's vehicle or of a driveline, packed by
//! `tvdsim_fmu::write_fmu` around the FMU library (the `tvdsim-fmu` crate's shared library,
//! found beside this executable unless `--library` or `TVDSIM_FMU_LIBRARY` names it).

use std::path::PathBuf;

use tvdsim_fmu::{FmuKind, PackError, read_driveline, write_fmu};

use super::Exit;
use super::args::FmuArgs;
use super::scenes::load_scenes;

/// The library's file name as Cargo writes it.
const LIBRARY_FILE: &str = "libtvdsim_fmu.so";

/// Writes the FMU; exit code 2 for a scene or driveline that does not read or a library that is
/// not there, 1 for a file that cannot be written.
pub(super) fn run(args: &FmuArgs) -> Result<(), Exit> {
    if !cfg!(all(target_os = "linux", target_arch = "x86_64")) {
        return Err(Exit::Usage(
            "tvdsim fmu packs a linux64 binary: run it on x86-64 Linux".into(),
        ));
    }
    let kind = match (&args.scene, &args.driveline) {
        (_, Some(d)) => FmuKind::Driveline(read_driveline(d).map_err(usage)?),
        (Some(path), None) => {
            let scene = load_scenes(std::slice::from_ref(path))?.remove(0);
            FmuKind::Vehicle(Box::new(scene))
        }
        (None, None) => {
            return Err(Exit::Usage(
                "give a scene file or --driveline (see tvdsim fmu --help)".into(),
            ));
        }
    };
    if args.out.exists() && !args.force {
        return Err(Exit::Usage(format!(
            "-o {}: exists already; tvdsim fmu does not write over a file unless told to \
             (choose another name, or --force to replace it)",
            args.out.display()
        )));
    }
    let library = library(args)?;
    write_fmu(&kind, &library, &args.out).map_err(|e| match e {
        PackError::Input(m) => Exit::Usage(m),
        PackError::Write(m) => Exit::Failure(format!("cannot write the FMU {m}")),
    })?;
    eprintln!("wrote {}", args.out.display());
    Ok(())
}

fn usage(e: PackError) -> Exit {
    Exit::Usage(e.to_string())
}

/// The library to pack: `--library`, else `TVDSIM_FMU_LIBRARY`, else the newer of
/// `libtvdsim_fmu.so` beside this executable (where `cargo build --release -p tvdsim-fmu` or
/// `--workspace` puts it) and `deps/libtvdsim_fmu.so` there (where `cargo test --workspace`
/// leaves it: Cargo builds a member's cdylib for its tests but does not copy it up). The newer,
/// so that a library left from an older build is never packed in place of the one just built.
fn library(args: &FmuArgs) -> Result<PathBuf, Exit> {
    let explicit = if let Some(p) = &args.library {
        Some((p.clone(), "--library"))
    } else {
        std::env::var_os("TVDSIM_FMU_LIBRARY").map(|p| (PathBuf::from(p), "TVDSIM_FMU_LIBRARY"))
    };
    if let Some((path, from)) = explicit {
        if path.is_file() {
            return Ok(path);
        }
        return Err(missing(&format!("{} ({from})", path.display())));
    }
    let exe = std::env::current_exe()
        .map_err(|e| Exit::Failure(format!("cannot find this executable: {e}")))?;
    let dir = exe.parent().map(PathBuf::from).unwrap_or_default();
    let candidates = [dir.join(LIBRARY_FILE), dir.join("deps").join(LIBRARY_FILE)];
    let newest = candidates
        .iter()
        .filter_map(|p| Some((std::fs::metadata(p).ok()?.modified().ok()?, p)))
        .max_by_key(|(t, _)| *t);
    match newest {
        Some((_, p)) => Ok(p.clone()),
        None => Err(missing(&format!(
            "{} (beside the tvdsim executable)",
            candidates[0].display()
        ))),
    }
}

fn missing(what: &str) -> Exit {
    Exit::Usage(format!(
        "the FMU library {what} does not exist: build it with `cargo build --release -p \
         tvdsim-fmu` (or `cargo build --release --workspace`), or name it with --library or \
         TVDSIM_FMU_LIBRARY"
    ))
}
