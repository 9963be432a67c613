//! Packing an FMU: `modelDescription.xml`, the library as `binaries/linux64/tvdsim_fmu.so`, and
//! in `resources/` the model (`scene.ron` with every file it reads beside it, or
//! `driveline_scene.ron`, a scene whose driveline is the FMU's)
//! and `tvdsim.txt` (the kind and the GUID, which `fmi2Instantiate` checks). The zip is written
//! here, stored without compression (the library is most of it; FMI allows both): a few dozen
//! lines over `crc32fast`, instead of a zip crate and its compression dependencies.

use std::path::{Path, PathBuf};

use tvdsim_engine::driveline::{DrivelineKind, DrivelineSpec};
use tvdsim_engine::scene::{Scene, parse_scene, scene_text};

use super::description::{MODEL_IDENTIFIER, model_description};

/// What an FMU holds.
#[derive(Debug, Clone)]
pub enum FmuKind {
    /// The vehicle of a scene (as loaded: its tire file, if any, an absolute path).
    Vehicle(Box<Scene>),
    /// A driveline on its own.
    Driveline(DrivelineSpec),
}

/// Why an FMU could not be written.
#[derive(Debug)]
pub enum PackError {
    /// Bad input: a driveline that does not read, a file the scene names that cannot be read.
    Input(String),
    /// The FMU file could not be written.
    Write(String),
}

impl std::fmt::Display for PackError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            PackError::Input(m) | PackError::Write(m) => f.write_str(m),
        }
    }
}

impl std::error::Error for PackError {}

/// The driveline a `--driveline` argument names: a built-in kind (`SA`, `OD`, `SPC-TVD`,
/// `STC-TVD`, `Rav-TVD`, any case) with its defaults, or a RON file holding a scene's
/// `driveline:` value (`(kind: Rav-TVD, config: 2)`), read as a scene reads it.
pub fn read_driveline(arg: &str) -> Result<DrivelineSpec, PackError> {
    if let Some(kind) = DrivelineKind::from_code(arg) {
        return Ok(DrivelineSpec::default_for(kind));
    }
    let path = Path::new(arg);
    let text = tvdsim_engine::files::read_text(path).map_err(|e| {
        let kinds: Vec<&str> = DrivelineKind::ALL.iter().map(|k| k.code()).collect();
        PackError::Input(format!(
            "--driveline {arg}: not a built-in driveline and not a readable file ({e}) \
             (allowed: {}, or a RON file holding a scene's driveline: value)",
            kinds.join(", ")
        ))
    })?;
    // The value inside a scene, on the file's first line, so lines stay the file's own.
    const PREFIX: &str = "(driveline: ";
    let wrapped = format!("{PREFIX}{text}\n)");
    parse_scene(&wrapped, path)
        .map(|s| s.driveline)
        .map_err(|mut e| {
            if e.line == 1 {
                e.column = e.column.saturating_sub(PREFIX.len());
            }
            PackError::Input(e.to_string())
        })
}

/// The model's name, description, variables and default experiment.
fn describe(kind: &FmuKind) -> Result<(String, String), PackError> {
    Ok(match kind {
        FmuKind::Vehicle(scene) => {
            let vars = super::vehicle::variables(scene);
            let start = -scene.maneuver.launch_s;
            model_description(
                &format!("tvdsim vehicle {}", scene.name),
                &format!(
                    "tvdsim's vehicle on the scene {} ({}); time is the scene's (0 = the end of \
                     the launch)",
                    scene.name,
                    scene.driveline.kind()
                ),
                &vars,
                (start, scene.duration_s, 2.0 * scene.step_s),
            )
        }
        FmuKind::Driveline(spec) => {
            let vars = super::driveline::variables(spec).map_err(|e| {
                PackError::Input(format!(
                    "driveline {}: {}",
                    spec.kind(),
                    tvdsim_engine::files::error_chain(&*e)
                ))
            })?;
            model_description(
                &format!("tvdsim driveline {}", spec.kind()),
                &format!(
                    "tvdsim's {} rear driveline network (carrier, final drive, wheel shafts)",
                    spec.kind()
                ),
                &vars,
                (0.0, 10.0, 0.005),
            )
        }
    })
}

/// The files of the FMU, by their path in it.
fn entries(kind: &FmuKind, library: &[u8]) -> Result<Vec<(String, Vec<u8>)>, PackError> {
    let (xml, guid) = describe(kind)?;
    let mut files = vec![("modelDescription.xml".to_string(), xml.into_bytes())];
    files.push((
        format!("binaries/linux64/{MODEL_IDENTIFIER}.so"),
        library.to_vec(),
    ));
    match kind {
        FmuKind::Vehicle(scene) => {
            let mut scene = scene.as_ref().clone();
            // Every tire file the scene reads (the shared one and each axle's own), beside
            // scene.ron: the loader resolves a relative tire file against it. Two different
            // files of one name are kept apart by their field.
            let mut packed: Vec<(String, Vec<u8>)> = Vec::new();
            for (field, file) in scene.tire.files_mut() {
                let path = PathBuf::from(&*file);
                let bytes = std::fs::read(&path).map_err(|e| {
                    PackError::Input(format!("tire.{field} {}: {e}", path.display()))
                })?;
                let base = path
                    .file_name()
                    .map_or_else(|| "tire.tir".into(), |n| n.to_string_lossy().into_owned());
                let name = match packed.iter().find(|(n, _)| *n == base) {
                    Some((_, b)) if *b != bytes => format!("{}_{base}", field.replace('.', "_")),
                    _ => base,
                };
                if !packed.iter().any(|(n, _)| *n == name) {
                    packed.push((name.clone(), bytes));
                }
                *file = name;
            }
            for (name, bytes) in packed {
                files.push((format!("resources/{name}"), bytes));
            }
            files.push((
                "resources/scene.ron".into(),
                scene_text(&scene).into_bytes(),
            ));
            files.push((
                "resources/tvdsim.txt".into(),
                format!("kind=vehicle\nguid={guid}\n").into_bytes(),
            ));
        }
        FmuKind::Driveline(spec) => {
            let scene = Scene {
                driveline: spec.clone(),
                ..Scene::default()
            };
            let text = scene_text(&scene);
            files.push(("resources/driveline_scene.ron".into(), text.into_bytes()));
            files.push((
                "resources/tvdsim.txt".into(),
                format!("kind=driveline\nguid={guid}\n").into_bytes(),
            ));
        }
    }
    Ok(files)
}

/// Writes the FMU of `kind` to `out`, with the library file `library` as its binary.
pub fn write_fmu(kind: &FmuKind, library: &Path, out: &Path) -> Result<(), PackError> {
    let lib = std::fs::read(library)
        .map_err(|e| PackError::Input(format!("library {}: {e}", library.display())))?;
    let files = entries(kind, &lib)?;
    let zip = stored_zip(&files);
    std::fs::write(out, zip).map_err(|e| PackError::Write(format!("{}: {e}", out.display())))
}

/// Writes the FMU of `kind` unpacked into `dir` (as an importer unpacks it), without the
/// binary: `modelDescription.xml` and `resources/`; returns the GUID. For running the model in
/// this process (the crate's tests call the exported functions on it).
pub fn write_unpacked(kind: &FmuKind, dir: &Path) -> Result<String, PackError> {
    let (_, guid) = describe(kind)?;
    for (name, data) in entries(kind, &[])? {
        if name.starts_with("binaries/") {
            continue;
        }
        let path = dir.join(&name);
        let write = |p: &Path| -> std::io::Result<()> {
            if let Some(parent) = p.parent() {
                std::fs::create_dir_all(parent)?;
            }
            std::fs::write(p, &data)
        };
        write(&path).map_err(|e| PackError::Write(format!("{}: {e}", path.display())))?;
    }
    Ok(guid)
}

/// A zip archive of `files`, each stored (method 0), dated 1980-01-01 so the same input gives
/// the same bytes. The layout is PKWARE's APPNOTE 4.3: a local header and the data per file,
/// then the central directory and its end record.
fn stored_zip(files: &[(String, Vec<u8>)]) -> Vec<u8> {
    fn u16le(v: &mut Vec<u8>, x: u16) {
        v.extend_from_slice(&x.to_le_bytes());
    }
    fn u32le(v: &mut Vec<u8>, x: u32) {
        v.extend_from_slice(&x.to_le_bytes());
    }
    const DOS_DATE_1980_01_01: u16 = 0x0021;
    let mut out = Vec::new();
    let mut central = Vec::new();
    for (name, data) in files {
        let crc = crc32fast::hash(data);
        let offset = out.len() as u32;
        let (size, name_len) = (data.len() as u32, name.len() as u16);
        // local file header
        u32le(&mut out, 0x0403_4b50);
        u16le(&mut out, 20); // version needed: 2.0
        u16le(&mut out, 0); // flags
        u16le(&mut out, 0); // stored
        u16le(&mut out, 0); // time
        u16le(&mut out, DOS_DATE_1980_01_01);
        u32le(&mut out, crc);
        u32le(&mut out, size);
        u32le(&mut out, size);
        u16le(&mut out, name_len);
        u16le(&mut out, 0); // extra
        out.extend_from_slice(name.as_bytes());
        out.extend_from_slice(data);
        // central directory entry
        u32le(&mut central, 0x0201_4b50);
        u16le(&mut central, 0x0314); // made by: Unix, 2.0
        u16le(&mut central, 20);
        u16le(&mut central, 0);
        u16le(&mut central, 0);
        u16le(&mut central, 0);
        u16le(&mut central, DOS_DATE_1980_01_01);
        u32le(&mut central, crc);
        u32le(&mut central, size);
        u32le(&mut central, size);
        u16le(&mut central, name_len);
        u16le(&mut central, 0); // extra
        u16le(&mut central, 0); // comment
        u16le(&mut central, 0); // disk
        u16le(&mut central, 0); // internal attributes
        let mode: u32 = if name.ends_with(".so") {
            0o100755
        } else {
            0o100644
        };
        u32le(&mut central, mode << 16);
        u32le(&mut central, offset);
        central.extend_from_slice(name.as_bytes());
    }
    let (cd_offset, cd_size) = (out.len() as u32, central.len() as u32);
    out.extend_from_slice(&central);
    u32le(&mut out, 0x0605_4b50);
    u16le(&mut out, 0);
    u16le(&mut out, 0);
    u16le(&mut out, files.len() as u16);
    u16le(&mut out, files.len() as u16);
    u32le(&mut out, cd_size);
    u32le(&mut out, cd_offset);
    u16le(&mut out, 0);
    out
}
