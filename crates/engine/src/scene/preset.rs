//! Vehicle presets and vehicle files: a scene's `vehicle: (preset: "bmw_320i")` or
//! `vehicle: (file: "my_car.ron")`, the fields written beside either overriding the file's.
//!
//! A vehicle file holds a car: `(vehicle: (...), tire: (...))`, what a scene's `vehicle` and `tire`
//! sections hold (RON, every field optional, the defaults the paper's car and the built-in tire;
//! a tire file relative to the vehicle file). A preset is the vehicle file `<name>.ron` of the presets folder:
//! the first `vehicles/` folder found in the scene file's folder or one above it, else the
//! source tree's (`vehicles/` at the repository's root, where the library lives). A `file` is
//! relative to the scene file, like a tire file.
//!
//! How the override works: the `preset` or `file` entry is cut from the scene text (blanked to
//! spaces, so every other error keeps its line and column), the rest parses as before, and each
//! innermost field written below the scene's `vehicle` or `tire` replaces the file's value; every
//! other field keeps the file's. The scene then holds the whole resolved car, so a written scene
//! or a replay needs no vehicle file.

use std::path::{Path, PathBuf};

use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use serde_json::Value;

use super::load::{
    FILE_FIELD, SceneError, check_tire_files, ron_options, text_size, tire_files_from,
};
use super::positions::{Lexed, skip_string, skip_trivia};
use super::schema::TireSpec;
use super::validate::FieldError;
use crate::driveline::ParamError;
use crate::vehicle::VehicleParams;

/// The field that names a preset.
pub const PRESET_FIELD: &str = "vehicle.preset";
/// The field that names a vehicle file.
pub const VEHICLE_FILE_FIELD: &str = "vehicle.file";
/// The presets folder's name.
pub const PRESETS_DIR: &str = "vehicles";

/// The source tree's presets folder, the last place a preset is looked for (a binary run from
/// anywhere in a checkout finds the library).
const SOURCE_TREE_PRESETS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../vehicles");

/// What a vehicle file holds: the car and its tire.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct VehicleFile {
    /// The car, as a scene's `vehicle` section.
    pub vehicle: VehicleParams,
    /// Its tire, as a scene's `tire` section (a file relative to the vehicle file).
    pub tire: TireSpec,
}

/// Which of the two a scene names.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Source {
    Preset,
    File,
}

/// A scene's `preset` or `file` entry, cut from its text.
pub(super) struct VehicleRef {
    source: Source,
    value: String,
    /// The scene text with the entry blanked out.
    pub(super) text: String,
}

/// The scene's `vehicle.preset` or `vehicle.file`, if it writes one; an error (at the field) when
/// it writes both or its value is not a string.
pub(super) fn vehicle_ref(
    lexed: &Lexed<'_>,
    path: &Path,
) -> Result<Option<VehicleRef>, SceneError> {
    let at = |field: &str, message: String, allowed: &str| {
        lexed.field_error(FieldError::new(field, message, allowed), path)
    };
    let preset = cut_string_entry(lexed, PRESET_FIELD);
    let file = cut_string_entry(lexed, VEHICLE_FILE_FIELD);
    let (source, field, cut) = match (preset, file) {
        (None, None) => return Ok(None),
        (Some(_), Some(_)) => {
            return Err(at(
                VEHICLE_FILE_FIELD,
                "vehicle.preset is given too".into(),
                "one of vehicle.preset (a preset's name) and vehicle.file (a vehicle file)",
            ));
        }
        (Some(c), None) => (Source::Preset, PRESET_FIELD, c),
        (None, Some(c)) => (Source::File, VEHICLE_FILE_FIELD, c),
    };
    let (value, text) = cut.map_err(|m| at(field, m, "a string in double quotes"))?;
    Ok(Some(VehicleRef {
        source,
        value,
        text,
    }))
}

/// The car a scene names with the vehicle and tire fields it writes beside the name put over it.
/// `named` is the scene's (vehicle, tire) as they parsed without the entry (the defaults plus
/// what the scene writes), `original` the scene's text as written (the entry's position),
/// `blanked` without the entry.
pub(super) fn resolve(
    r: &VehicleRef,
    named: (&VehicleParams, &TireSpec),
    original: &Lexed<'_>,
    blanked: &Lexed<'_>,
    path: &Path,
) -> Result<VehicleFile, SceneError> {
    let dir = path.parent().unwrap_or(Path::new(""));
    let file = match r.source {
        Source::Preset => find_preset(&r.value, dir).map_err(|allowed| {
            original.field_error(
                FieldError::new(
                    PRESET_FIELD,
                    format!("unknown preset `{}`", r.value),
                    allowed,
                ),
                path,
            )
        })?,
        Source::File => dir.join(&r.value),
    };
    let base = load_vehicle_file(&file)?;
    let fail = |part: &str, e: serde_json::Error| {
        blanked.field_error(
            FieldError::new(
                part,
                format!("cannot put the fields over the file's: {e}"),
                "",
            ),
            path,
        )
    };
    let leaves = |part: &str| written_leaves(blanked, &format!("{part}."));
    Ok(VehicleFile {
        vehicle: overlay(&base.vehicle, named.0, &leaves("vehicle"))
            .map_err(|e| fail("vehicle", e))?,
        tire: overlay(&base.tire, named.1, &leaves("tire")).map_err(|e| fail("tire", e))?,
    })
}

/// Reads, parses and checks a vehicle file (a preset or a scene's `vehicle.file`): every error
/// at the vehicle file's own line, column and field (`vehicle.mass_kg`, `tire.file`). Its tire
/// file is resolved against its folder (to an absolute path) and read.
pub fn load_vehicle_file(path: &Path) -> Result<VehicleFile, SceneError> {
    let whole = |message: String| SceneError {
        path: path.to_path_buf(),
        line: 0,
        column: 0,
        field: FILE_FIELD.to_string(),
        message,
        allowed: String::new(),
    };
    let text = crate::files::read_text(path)
        .map_err(|e| whole(format!("cannot read the vehicle file: {e}")))?;
    text_size(&text, path)?;
    let text = text.strip_prefix('\u{feff}').unwrap_or(&text);
    let lexed = Lexed::new(text);
    let at = |field: &str, message: String, allowed: &str| {
        lexed.field_error(FieldError::new(field, message, allowed), path)
    };
    for field in [PRESET_FIELD, VEHICLE_FILE_FIELD] {
        if lexed.field_start(field).1.is_some() {
            return Err(at(
                field,
                "a vehicle file cannot name another".into(),
                "the vehicle's own fields",
            ));
        }
    }
    let mut car: VehicleFile = ron_options()
        .from_str(&lexed.rewritten)
        .map_err(|e| lexed.ron_error(&e, path))?;
    car.vehicle
        .validate()
        .map_err(|e| lexed.field_error(field_error("vehicle", e), path))?;
    car.tire
        .validate()
        .map_err(|e| lexed.field_error(field_error("tire", e), path))?;
    let dir = std::path::absolute(path.parent().unwrap_or(Path::new(""))).map_err(|e| {
        whole(format!(
            "cannot make the vehicle file's folder absolute: {e}"
        ))
    })?;
    tire_files_from(&mut car.tire, &dir);
    check_tire_files(&car.tire, &lexed, path, "the vehicle file")?;
    Ok(car)
}

/// The presets folder for a scene in `from` (a folder): the first `vehicles/` in it or a folder
/// above it, else the source tree's if it exists.
pub fn presets_dir(from: &Path) -> Option<PathBuf> {
    from.ancestors()
        .map(|a| a.join(PRESETS_DIR))
        .chain([PathBuf::from(SOURCE_TREE_PRESETS)])
        .find(|d| d.is_dir())
}

/// The presets of the folder `dir`: the stems of its `.ron` files, sorted.
pub fn preset_names(dir: &Path) -> Vec<String> {
    let mut out: Vec<String> = std::fs::read_dir(dir)
        .into_iter()
        .flatten()
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "ron") && p.is_file())
        .filter_map(|p| Some(p.file_stem()?.to_str()?.to_string()))
        .filter(|n| is_preset_name(n))
        .collect();
    out.sort();
    out
}

/// The file of the preset `name` for a scene in `from` (see [`presets_dir`]), as an absolute
/// path; `Err` holds what is allowed: the presets there, or that there is no presets folder.
pub fn find_preset(name: &str, from: &Path) -> Result<PathBuf, String> {
    let Some(dir) = presets_dir(from) else {
        return Err(format!(
            "a preset of a `{PRESETS_DIR}/` folder, and none is in {} or above it",
            from.display()
        ));
    };
    let file = dir.join(format!("{name}.ron"));
    if is_preset_name(name) && file.is_file() {
        return Ok(std::path::absolute(&file).unwrap_or(file));
    }
    Err(format!(
        "{} (the presets in {})",
        preset_names(&dir).join(", "),
        dir.display()
    ))
}

/// A preset's name: lower-case letters, digits and `_` (a file stem, never a path).
fn is_preset_name(name: &str) -> bool {
    !name.is_empty()
        && name
            .chars()
            .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_')
}

/// A model's own [`ParamError`] as a [`FieldError`] named below `part`.
fn field_error(part: &str, e: ParamError) -> FieldError {
    let message = match e.problem {
        Some(problem) => format!("{} {problem}", e.value),
        None => format!("{} is out of range", e.value),
    };
    FieldError::new(format!("{part}.{}", e.field), message, e.allowed)
}

/// The string value of the field written at `field` and the text with the whole entry (name,
/// value and its comma) blanked to spaces; `None` when it is not written, `Err` (what is wrong)
/// when its value is not a string.
fn cut_string_entry(lexed: &Lexed<'_>, field: &str) -> Option<Result<(String, String), String>> {
    let (ch, start) = lexed.field_start(field);
    let start = start?;
    let mut i = start;
    while i < ch.len() && (ch[i] == '_' || ch[i].is_alphanumeric()) {
        i += 1;
    }
    i = skip_trivia(ch, i);
    if ch.get(i) != Some(&':') {
        return Some(Err("expected `:` after the field's name".into()));
    }
    i = skip_trivia(ch, i + 1);
    if ch.get(i) != Some(&'"') {
        return Some(Err("the value is not a string".into()));
    }
    let end = skip_string(ch, i + 1);
    let literal: String = ch[i..end].iter().collect();
    let value: String = match ron::from_str(&literal) {
        Ok(v) => v,
        Err(e) => return Some(Err(format!("the value is not a string: {e}"))),
    };
    let after = skip_trivia(ch, end);
    let cut_end = if ch.get(after) == Some(&',') {
        after + 1
    } else {
        end
    };
    let text = ch
        .iter()
        .enumerate()
        .map(|(k, &c)| {
            if (start..cut_end).contains(&k) && c != '\n' {
                ' '
            } else {
                c
            }
        })
        .collect();
    Some(Ok((value, text)))
}

/// The innermost written field paths below `prefix` (`suspension.spring_npm`, not
/// `suspension` too), each split at its dots. A struct written with no fields (`suspension: ()`)
/// overrides nothing and is left out.
fn written_leaves(lexed: &Lexed<'_>, prefix: &str) -> Vec<Vec<String>> {
    let below: Vec<&str> = lexed
        .written_paths()
        .filter(|p| p.starts_with(prefix))
        .collect();
    below
        .iter()
        .filter(|p| {
            !below
                .iter()
                .any(|q| q.len() > p.len() && q.starts_with(&format!("{p}.")))
        })
        .filter(|p| !is_empty_struct(lexed, p))
        .map(|p| p[prefix.len()..].split('.').map(str::to_string).collect())
        .collect()
}

/// Whether the field written at `path` has the value `()`.
fn is_empty_struct(lexed: &Lexed<'_>, path: &str) -> bool {
    let (ch, Some(mut i)) = lexed.field_start(path) else {
        return false;
    };
    while i < ch.len() && ch[i] != ':' {
        i += 1;
    }
    let open = skip_trivia(ch, i + 1);
    ch.get(open) == Some(&'(') && ch.get(skip_trivia(ch, open + 1)) == Some(&')')
}

/// `base` with the value of each path in `leaves` taken from `named` (through JSON values: the
/// numbers are f64 both ways, so they carry over exactly; neither model has an enum field).
fn overlay<T: Serialize + DeserializeOwned>(
    base: &T,
    named: &T,
    leaves: &[Vec<String>],
) -> Result<T, serde_json::Error> {
    let mut out = serde_json::to_value(base)?;
    let over = serde_json::to_value(named)?;
    for leaf in leaves {
        copy_path(&mut out, &over, leaf);
    }
    serde_json::from_value(out)
}

/// Puts `src`'s value at `path` into `dst`. A field `src` does not hold was written as its
/// default and left out when serialized (a `None`, a zero toe), so it is taken out of `dst` too:
/// it deserializes to that default.
fn copy_path(dst: &mut Value, src: &Value, path: &[String]) {
    let Some((head, rest)) = path.split_first() else {
        *dst = src.clone();
        return;
    };
    match (dst, src.get(head.as_str())) {
        (Value::Object(d), Some(s)) => {
            copy_path(d.entry(head.as_str()).or_insert(Value::Null), s, rest)
        }
        (Value::Object(d), None) => {
            d.remove(head.as_str());
        }
        (d, _) => *d = src.clone(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_innermost_written_paths_are_the_leaves_and_an_empty_struct_none() {
        let text = "(name: \"x\", vehicle: (mass_kg: 1.0, suspension: (spring_npm: 2.0), \
                    front: ( /* nothing */ ), rear: (toe_deg: 0.1)))";
        let lexed = Lexed::new(text);
        let leaves = written_leaves(&lexed, "vehicle.");
        let joined: Vec<String> = leaves.iter().map(|l| l.join(".")).collect();
        assert_eq!(joined, ["mass_kg", "suspension.spring_npm", "rear.toe_deg"]);
    }

    #[test]
    fn a_written_field_replaces_the_files_and_the_rest_stays() {
        let base = VehicleParams {
            mass_kg: 1500.0,
            wheelbase_m: 2.9,
            ..VehicleParams::default()
        };
        let mut named = VehicleParams {
            mass_kg: 1600.0,
            ..VehicleParams::default()
        };
        named.suspension.spring_npm = 30_000.0;
        let leaves = vec![
            vec!["mass_kg".to_string()],
            vec!["suspension".to_string(), "spring_npm".to_string()],
        ];
        let mut base_front = base.clone();
        base_front.front.anti_roll_bar_npm = 1234.0;
        base_front.front.track_m = Some(1.5);
        let v = overlay(&base_front, &named, &leaves).unwrap();
        assert_eq!(v.mass_kg, 1600.0);
        assert_eq!(v.wheelbase_m, 2.9);
        assert_eq!(v.suspension.spring_npm, 30_000.0);
        assert_eq!(v.suspension.damper_nspm, base.suspension.damper_nspm);
        assert_eq!(v.front.anti_roll_bar_npm, 1234.0);
        assert_eq!(v.front.track_m, Some(1.5));
        // a field written as its default (left out when serialized) is that default
        let mut none = named.clone();
        none.front.track_m = None;
        let leaf = vec![vec!["front".to_string(), "track_m".to_string()]];
        assert_eq!(
            overlay(&base_front, &none, &leaf).unwrap().front.track_m,
            None
        );
    }

    #[test]
    fn a_preset_name_is_a_stem_never_a_path() {
        assert!(is_preset_name("bmw_320i"));
        for bad in ["", "../x", "a/b", "BMW", "x.ron", "a b"] {
            assert!(!is_preset_name(bad), "{bad}");
        }
    }
}
