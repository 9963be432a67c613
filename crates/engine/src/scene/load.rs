//! Loading scene files: RON parsing, then semantic validation, with every error pointing at the
//! file, line, column and field it is about and saying what is allowed there.
//!
//! RON dialect: `ron::Options::default()` with the `IMPLICIT_SOME` extension, so an `Option` field
//! is written as its bare value (`radius_m: (30.0, 40.0)`, `outcome: circle`); `Some(...)` and
//! `None` are accepted as well. The driveline kinds whose names contain a `-` may be written bare
//! (`kind: SPC-TVD`) as well as in RON's raw-identifier form (`kind: r#SPC-TVD`, what the RON
//! serializer writes).

use std::path::{Path, PathBuf};

use ron::Options;
use ron::extensions::Extensions;

use super::finite::check_finite;
use super::positions::Lexed;
use super::preset;
use super::schema::{Scene, TireSpec};
use super::validate::{FieldError, validate_scene};
use crate::tire::TirError;
use crate::vehicle::Axle;

/// Field name used when an error is about the file as a whole.
pub const FILE_FIELD: &str = "<file>";

/// Why a scene file could not be loaded: where (file, 1-based line and column; 0:0 when the file
/// could not be read), which field (dotted path such as `maneuver.steer_deg.points`, or `<file>`),
/// what is wrong and what is allowed (empty when nothing specific can be said).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error(
    "{}:{}:{}: field {}: {}{}",
    .path.display(),
    .line,
    .column,
    .field,
    .message,
    allowed_suffix(.allowed)
)]
pub struct SceneError {
    /// The scene file.
    pub path: PathBuf,
    /// 1-based line (0 when the file could not be read).
    pub line: usize,
    /// 1-based column, in characters (0 when the file could not be read).
    pub column: usize,
    /// Dotted field path, or `<file>`.
    pub field: String,
    /// What is wrong.
    pub message: String,
    /// What is allowed there (empty when nothing specific can be said).
    pub allowed: String,
}

pub(crate) fn allowed_suffix(allowed: &str) -> String {
    if allowed.is_empty() {
        String::new()
    } else {
        format!(" (allowed: {allowed})")
    }
}

/// The RON options scene files are read with (and may be written with).
pub fn ron_options() -> Options {
    Options::default().with_default_extension(Extensions::IMPLICIT_SOME)
}

/// The scene as scene-file text: RON, pretty, in the dialect of [`ron_options`] (an `Option` as
/// its bare value), which [`parse_scene`] reads back to the same scene.
pub fn scene_text(scene: &Scene) -> String {
    ron_options()
        .to_string_pretty(scene, ron::ser::PrettyConfig::default())
        .expect("a scene always serializes")
}

/// Reads, parses and validates a scene file; a relative tire file is resolved against the scene
/// file's folder, and the tire file is read: a missing, unreadable or unusable one is an error at
/// the `tire.file` field (the tire's own message names its file, line and key).
pub fn load_scene(path: &Path) -> Result<Scene, SceneError> {
    let text = crate::files::read_text(path).map_err(|e| SceneError {
        path: path.to_path_buf(),
        line: 0,
        column: 0,
        field: FILE_FIELD.to_string(),
        message: format!("cannot read the scene file: {e}"),
        allowed: String::new(),
    })?;
    parse_scene_file(&text, path)
}

/// Parses and validates the text of the scene file `path` as [`load_scene`] does once it has read
/// it: a relative tire file is resolved against `path`'s folder and the tire file is read.
pub fn parse_scene_file(text: &str, path: &Path) -> Result<Scene, SceneError> {
    text_size(text, path)?;
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let lexed = Lexed::new(text);
    let scene = parse_lexed(&lexed, path)?;
    let scene = with_files_from(scene, path.parent().unwrap_or(Path::new("")));
    check_tire_files(&scene.tire, &lexed, path, "the scene file")?;
    Ok(scene)
}

/// Reads each tire file `tire` names (the shared one, or each axle's own), as a file of `lexed`
/// at `path`: a missing, unreadable or unusable one is an error at its field (`tire.file`,
/// `tire.rear.file`), whose message names the tire's file, line and key; the files are relative
/// to `relative_to` (what the allowed values say).
pub(super) fn check_tire_files(
    tire: &TireSpec,
    lexed: &Lexed<'_>,
    path: &Path,
    relative_to: &str,
) -> Result<(), SceneError> {
    for axle in Axle::BOTH {
        let spec = tire.for_axle(axle);
        // One tire for both is read once.
        if spec.file.is_none() || (axle == Axle::Rear && !tire.is_per_axle()) {
            continue;
        }
        if let Err(e) = spec.coefficients() {
            // An Unsupported error already says what is allowed.
            let allowed = match e {
                TirError::Unsupported { .. } => String::new(),
                _ => format!(
                    "a readable MF-Tyre 5.x property file (.tir), relative to {relative_to}"
                ),
            };
            return Err(lexed.field_error(
                FieldError::new(tire_file_field(tire, axle), e.to_string(), allowed),
                path,
            ));
        }
    }
    Ok(())
}

/// The field that names the tire file of `axle`: the axle's own (`tire.rear.file`) where it
/// gives one, else the shared `tire.file`.
fn tire_file_field(tire: &TireSpec, axle: Axle) -> String {
    let own = match axle {
        Axle::Front => &tire.front,
        Axle::Rear => &tire.rear,
    };
    match own.file {
        Some(_) => format!("tire.{axle}.file"),
        None => "tire.file".to_string(),
    }
}

/// The scene with its file references (the tire files, shared and per axle) resolved against `dir`, the scene file's
/// folder, once and here only: the scene then means the same from any working directory, and a
/// replay that embeds it re-simulates the same run.
fn with_files_from(mut scene: Scene, dir: &Path) -> Scene {
    tire_files_from(&mut scene.tire, dir);
    scene
}

/// `tire`'s relative files (shared and per axle) resolved against `dir`.
pub(super) fn tire_files_from(tire: &mut TireSpec, dir: &Path) {
    for (_, f) in tire.files_mut() {
        if Path::new(f.as_str()).is_relative() {
            *f = dir.join(f.as_str()).display().to_string();
        }
    }
}

/// Parses and validates scene text; `path` is used for error messages and the default name (the
/// file stem, when the scene's `name` is empty).
pub fn parse_scene(text: &str, path: &Path) -> Result<Scene, SceneError> {
    text_size(text, path)?;
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    parse_lexed(&Lexed::new(text), path)
}

/// Text longer than [`crate::files::MAX_TEXT_BYTES`] is refused before it is lexed (the lexer
/// holds about 40 bytes per character).
pub(crate) fn text_size(text: &str, path: &Path) -> Result<(), SceneError> {
    let max = crate::files::MAX_TEXT_BYTES;
    if text.len() <= max {
        return Ok(());
    }
    Err(SceneError {
        path: path.to_path_buf(),
        line: 0,
        column: 0,
        field: FILE_FIELD.to_string(),
        message: format!("the text is {} bytes", text.len()),
        allowed: format!("at most {max} bytes (1 MiB; a scene or plan is a few KB)"),
    })
}

/// Parses the lexed scene text; a vehicle preset or file it names is read (relative to `path`'s
/// folder) and the vehicle fields it writes put over it (see [`super::preset`]).
fn parse_lexed(lexed: &Lexed<'_>, path: &Path) -> Result<Scene, SceneError> {
    let vehicle_ref = preset::vehicle_ref(lexed, path)?;
    let blanked = vehicle_ref.as_ref().map(|r| Lexed::new(&r.text));
    let text = blanked.as_ref().unwrap_or(lexed);
    let mut scene: Scene = ron_options()
        .from_str(&text.rewritten)
        .map_err(|e| text.ron_error(&e, path))?;
    if scene.name.is_empty()
        && let Some(stem) = path.file_stem()
    {
        scene.name = stem.to_string_lossy().into_owned();
    }
    if let Some(r) = &vehicle_ref {
        // The overlay goes through JSON, which has no non-finite numbers: find them first.
        check_finite(&scene).map_err(|e| text.field_error(e, path))?;
        let car = preset::resolve(r, (&scene.vehicle, &scene.tire), lexed, text, path)?;
        (scene.vehicle, scene.tire) = (car.vehicle, car.tire);
    }
    validate_scene(&scene).map_err(|e| text.field_error(e, path))?;
    Ok(scene)
}
