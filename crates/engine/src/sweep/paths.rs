//! Scene paths: a swept parameter addresses a scene field as the scene file writes it
//! (`vehicle.cg_to_front_axle_m`, `maneuver.steer_deg.initial`, `tire.file`,
//! `maneuver.actuator1_n.points.0.1`). The scene is serialized to a generic JSON tree, the path is
//! set there, and the tree is read back as a [`Scene`], so the schema's own types and
//! `deny_unknown_fields` judge the value, and [`validate_scene`] its range.
//!
//! - A list element or a tuple member is a number segment, from 0 (`points.0.1` is the value of
//!   the first `(t_s, value)` point).
//! - Short driveline forms: `driveline.X`, where `X` is not a field of the driveline itself but a
//!   field of exactly one of its sub-structs, means `driveline.SUB.X`: `driveline.i_sl` is
//!   `driveline.ratios.i_sl`, `driveline.mu_kinetic` is `driveline.actuator.mu_kinetic`. The
//!   full path is accepted as well.
//! - `driveline.kind` sets the driveline to that kind with its documented defaults (the other
//!   kind's fields would not fit it); the plan's other driveline parameters apply after it.

use serde_json::Value;

use crate::scene::{AxleTire, Scene, TireScaling, TireSpec, validate_scene};
use crate::vehicle::AxleParams;

/// The driveline's field in a scene, and its kind tag.
const DRIVELINE: &str = "driveline";
const KIND: &str = "kind";

/// A path that does not exist in the scene: how far it got, and what that level has.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(super) struct PathError {
    /// What is wrong, naming the segment.
    pub message: String,
    /// The names (or index range) allowed at the level where it failed, with a "did you mean".
    pub allowed: String,
}

/// A scene path resolved against a scene tree: its segments in full form.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(super) struct Resolved(pub Vec<String>);

impl Resolved {
    /// `driveline.kind`: setting it resets the driveline.
    pub(super) fn is_driveline_kind(&self) -> bool {
        self.0.len() == 2 && self.0[0] == DRIVELINE && self.0[1] == KIND
    }

    /// The dotted form.
    pub(super) fn dotted(&self) -> String {
        self.0.join(".")
    }
}

/// The scene as a generic tree, with the fields its serializer leaves out when unset (the tire's
/// scaling factors, the old cornering-stiffness scale, the per-axle tires and an axle's own
/// track, rates and toe) present, so a path can name them: an optional value as `null`, a
/// per-axle tire as its (filled) empty struct, the toe as 0.
pub(super) fn tree(scene: &Scene) -> Value {
    let mut t = serde_json::to_value(scene).expect("a scene always serializes to JSON");
    let scaling = struct_fields::<TireScaling>();
    let axle_tire = struct_fields::<AxleTire>();
    let axle = struct_fields::<AxleParams>();
    // Outer levels first: a per-axle tire is filled in before its scaling is.
    for (at, fields) in [
        (&["tire"][..], struct_fields::<TireSpec>()),
        (&["tire", "scaling"][..], scaling),
        (&["tire", "front"][..], axle_tire),
        (&["tire", "rear"][..], axle_tire),
        (&["tire", "front", "scaling"][..], scaling),
        (&["tire", "rear", "scaling"][..], scaling),
        (&["vehicle", "front"][..], axle),
        (&["vehicle", "rear"][..], axle),
    ] {
        if let Some(Value::Object(m)) = at.iter().try_fold(&mut t, |v, k| v.get_mut(*k)) {
            for &f in fields {
                m.entry(f.to_string()).or_insert_with(|| match f {
                    "front" | "rear" | "scaling" => Value::Object(Default::default()),
                    "toe_deg" => Value::from(0.0),
                    _ => Value::Null,
                });
            }
        }
    }
    t
}

/// The field names a derived struct reads, asked from its `Deserialize` itself: a deserializer
/// that stops at `deserialize_struct` with the names it was given.
fn struct_fields<'de, T: serde::Deserialize<'de>>() -> &'static [&'static str] {
    match T::deserialize(FieldNames) {
        Err(Names(Some(names))) => names,
        _ => &[],
    }
}

struct FieldNames;

#[derive(Debug)]
struct Names(Option<&'static [&'static str]>);

impl std::fmt::Display for Names {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("not a struct")
    }
}

impl std::error::Error for Names {}

impl serde::de::Error for Names {
    fn custom<T: std::fmt::Display>(_: T) -> Self {
        Names(None)
    }
}

impl<'de> serde::de::Deserializer<'de> for FieldNames {
    type Error = Names;

    fn deserialize_any<V: serde::de::Visitor<'de>>(self, _: V) -> Result<V::Value, Names> {
        Err(Names(None))
    }

    fn deserialize_struct<V: serde::de::Visitor<'de>>(
        self,
        _: &'static str,
        fields: &'static [&'static str],
        _: V,
    ) -> Result<V::Value, Names> {
        Err(Names(Some(fields)))
    }

    serde::forward_to_deserialize_any! {
        bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string bytes byte_buf
        option unit unit_struct newtype_struct seq tuple tuple_struct map enum identifier
        ignored_any
    }
}

/// Resolves a dotted path in `root` (a scene tree), expanding the driveline's short forms.
pub(super) fn resolve(root: &Value, path: &str) -> Result<Resolved, PathError> {
    if path.is_empty() {
        return Err(PathError {
            message: "the path is empty".to_string(),
            allowed: names(root),
        });
    }
    let mut out: Vec<String> = Vec::new();
    let mut at = root;
    for seg in path.split('.') {
        let here = if out.is_empty() {
            "the scene".to_string()
        } else {
            format!("`{}`", out.join("."))
        };
        match at {
            Value::Object(map) => {
                if let Some(v) = map.get(seg) {
                    out.push(seg.to_string());
                    at = v;
                    continue;
                }
                // The driveline's short forms: a field of exactly one sub-struct.
                if out.len() == 1 && out[0] == DRIVELINE {
                    let owners: Vec<(&String, &Value)> = map
                        .iter()
                        .filter_map(|(k, v)| v.as_object()?.get(seg).map(|v| (k, v)))
                        .collect();
                    if let [(sub, v)] = owners[..] {
                        out.push(sub.clone());
                        out.push(seg.to_string());
                        at = v;
                        continue;
                    }
                }
                let mut allowed = names(at);
                let mut candidates: Vec<&str> = map.keys().map(String::as_str).collect();
                if out.len() == 1 && out[0] == DRIVELINE {
                    let short = short_forms(map);
                    if !short.is_empty() {
                        allowed = format!("{allowed}; short forms: {}", short.join(", "));
                    }
                    candidates.extend(short);
                }
                return Err(PathError {
                    message: format!("{here} has no field `{seg}`"),
                    allowed: with_guess(allowed, seg, candidates.into_iter()),
                });
            }
            Value::Array(items) => match seg.parse::<usize>() {
                Ok(i) if i < items.len() => {
                    out.push(seg.to_string());
                    at = &items[i];
                }
                _ => {
                    return Err(PathError {
                        message: format!("{here} has no element `{seg}`"),
                        allowed: names(at),
                    });
                }
            },
            _ => {
                return Err(PathError {
                    message: format!("{here} is a single value, it has no field `{seg}`"),
                    allowed: format!("the path `{}` itself", out.join(".")),
                });
            }
        }
    }
    if matches!(at, Value::Object(_) | Value::Array(_)) {
        return Err(PathError {
            message: format!(
                "`{}` is a group of fields, not one value: name one of them",
                out.join(".")
            ),
            allowed: names(at)
                .split(", ")
                .map(|n| format!("{}.{n}", out.join(".")))
                .collect::<Vec<_>>()
                .join(", "),
        });
    }
    Ok(Resolved(out))
}

/// The driveline's short forms: the fields of exactly one of its sub-structs.
fn short_forms(map: &serde_json::Map<String, Value>) -> Vec<&str> {
    let subs: Vec<&str> = map
        .values()
        .filter_map(Value::as_object)
        .flat_map(|m| m.keys().map(String::as_str))
        .collect();
    subs.iter()
        .copied()
        .filter(|k| subs.iter().filter(|j| *j == k).count() == 1 && !map.contains_key(*k))
        .collect()
}

/// What a level has: its field names, or its index range.
fn names(at: &Value) -> String {
    match at {
        Value::Object(map) => map.keys().cloned().collect::<Vec<_>>().join(", "),
        Value::Array(items) if items.is_empty() => "nothing: the list is empty".to_string(),
        Value::Array(items) => format!("0..={}", items.len() - 1),
        _ => String::new(),
    }
}

/// Adds "did you mean `x`" when one name is within a small edit distance of `given`.
fn with_guess<'a>(
    allowed: String,
    given: &str,
    candidates: impl Iterator<Item = &'a str>,
) -> String {
    match did_you_mean(given, candidates) {
        Some(g) => format!("{allowed}; did you mean `{g}`?"),
        None => allowed,
    }
}

/// The closest candidate by Levenshtein distance (insertions, deletions, substitutions), if it
/// is at most a third of the longer name: close enough to be a typo, not another field.
pub(super) fn did_you_mean<'a>(
    given: &str,
    candidates: impl Iterator<Item = &'a str>,
) -> Option<&'a str> {
    candidates
        .map(|c| (levenshtein(given, c), c))
        .filter(|(d, c)| *d > 0 && 3 * *d <= given.chars().count().max(c.chars().count()))
        .min_by_key(|(d, _)| *d)
        .map(|(_, c)| c)
}

fn levenshtein(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut prev = row[0];
        row[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let cur = row[j + 1];
            row[j + 1] = (prev + usize::from(ca != cb)).min(row[j] + 1).min(cur + 1);
            prev = cur;
        }
    }
    row[b.len()]
}

/// The value at a resolved path.
pub(super) fn get<'a>(root: &'a Value, path: &Resolved) -> Option<&'a Value> {
    path.0.iter().try_fold(root, |at, seg| match at {
        Value::Object(m) => m.get(seg),
        Value::Array(a) => a.get(seg.parse::<usize>().ok()?),
        _ => None,
    })
}

/// Sets `value` at a resolved path: a number goes in as an integer where the tree holds one there
/// (a configuration number, a count of friction faces), so the integer field reads it.
/// `driveline.kind` replaces the driveline with that kind alone (its defaults).
pub(super) fn set(root: &mut Value, path: &Resolved, value: Value) -> Result<(), String> {
    if path.is_driveline_kind() {
        let mut d = serde_json::Map::new();
        d.insert(KIND.to_string(), value);
        root[DRIVELINE] = Value::Object(d);
        return Ok(());
    }
    let mut at = root;
    for seg in &path.0 {
        at = match at {
            // A field the driveline of a newly set kind does not hold yet: it reads its value.
            Value::Object(m) => Some(m.entry(seg.clone()).or_insert(Value::Null)),
            Value::Array(a) => seg.parse::<usize>().ok().and_then(|i| a.get_mut(i)),
            _ => None,
        }
        .ok_or_else(|| format!("`{}` is not in this scene", path.dotted()))?;
    }
    let value = match (&*at, value) {
        (Value::Number(old), Value::Number(new)) if old.is_u64() || old.is_i64() => {
            let x = new.as_f64().unwrap_or(f64::NAN);
            if x.fract() != 0.0 || !x.is_finite() {
                return Err(format!(
                    "{x} is not an integer, and `{}` takes one",
                    path.dotted()
                ));
            }
            // Exact: an integral f64 within i64's range converts without rounding.
            if (0.0..1.8e19).contains(&x) {
                Value::from(x as u64)
            } else if (-9.2e18..0.0).contains(&x) {
                Value::from(x as i64)
            } else {
                return Err(format!(
                    "{x} is out of the integer range of `{}`",
                    path.dotted()
                ));
            }
        }
        (_, v) => v,
    };
    *at = value;
    Ok(())
}

/// Reads a tree back as a scene: the schema's types and unknown-field checks apply. The text
/// handed to the reader writes every driveline's `kind` first, as the scene reader requires (a
/// JSON map of this build keeps its keys sorted, not in the order the serializer wrote them).
pub(super) fn to_scene(root: &Value) -> Result<Scene, String> {
    let mut text = String::new();
    write_kind_first(root, &mut text);
    serde_json::from_str(&text).map_err(|e| {
        // serde_json's message ends with " at line 1 column N" of our internal text: not useful.
        let s = e.to_string();
        match s.rfind(" at line ") {
            Some(i) => s[..i].to_string(),
            None => s,
        }
    })
}

/// Reads a tree back as a scene and checks it like a scene file.
pub(super) fn to_valid_scene(root: &Value) -> Result<Scene, SceneProblem> {
    let scene = to_scene(root).map_err(SceneProblem::Type)?;
    validate_scene(&scene).map_err(|e| SceneProblem::Range {
        field: e.field,
        message: e.message,
        allowed: e.allowed,
    })?;
    Ok(scene)
}

/// Why a tree is not a usable scene.
#[derive(Debug, Clone, PartialEq)]
pub(super) enum SceneProblem {
    /// A value of the wrong type (the schema's reader says which).
    Type(String),
    /// A value out of the simulator's range (the scene validation says which field).
    Range {
        field: String,
        message: String,
        allowed: String,
    },
}

impl SceneProblem {
    /// (field, message, allowed): the field and what is allowed are empty for a type error.
    pub(super) fn into_parts(self) -> (String, String, String) {
        match self {
            SceneProblem::Type(m) => (String::new(), m, String::new()),
            SceneProblem::Range {
                field,
                message,
                allowed,
            } => (field, message, allowed),
        }
    }
}

fn write_kind_first(v: &Value, out: &mut String) {
    match v {
        Value::Object(map) => {
            out.push('{');
            let keys = map
                .get_key_value(KIND)
                .into_iter()
                .chain(map.iter().filter(|(k, _)| k.as_str() != KIND));
            for (n, (k, v)) in keys.enumerate() {
                if n > 0 {
                    out.push(',');
                }
                out.push_str(&Value::String(k.clone()).to_string());
                out.push(':');
                write_kind_first(v, out);
            }
            out.push('}');
        }
        Value::Array(items) => {
            out.push('[');
            for (n, v) in items.iter().enumerate() {
                if n > 0 {
                    out.push(',');
                }
                write_kind_first(v, out);
            }
            out.push(']');
        }
        other => out.push_str(&other.to_string()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_driveline_forms_resolve_to_the_full_path() {
        let t = tree(&Scene::default());
        assert_eq!(
            resolve(&t, "driveline.i_sl").unwrap().dotted(),
            "driveline.ratios.i_sl"
        );
        assert_eq!(
            resolve(&t, "driveline.ratios.i_ss").unwrap().dotted(),
            "driveline.ratios.i_ss"
        );
        assert_eq!(
            resolve(&t, "driveline.mu_kinetic").unwrap().dotted(),
            "driveline.actuator.mu_kinetic"
        );
    }

    #[test]
    fn a_scene_round_trips_through_the_tree() {
        let s = Scene::default();
        assert_eq!(to_scene(&tree(&s)).unwrap(), s);
    }

    #[test]
    fn a_typo_gets_a_guess_and_the_level_names() {
        let t = tree(&Scene::default());
        let e = resolve(&t, "vehicle.mas_kg").unwrap_err();
        assert!(
            e.message.contains("`vehicle` has no field `mas_kg`"),
            "{e:?}"
        );
        assert!(e.allowed.contains("did you mean `mass_kg`?"), "{e:?}");
        assert!(e.allowed.contains("wheelbase_m"), "{e:?}");
    }

    #[test]
    fn integers_stay_integers() {
        let mut t = tree(&Scene::default());
        let p = resolve(&t, "driveline.config").unwrap();
        set(&mut t, &p, serde_json::json!(3.0)).unwrap();
        let crate::driveline::DrivelineSpec::RavTvd(r) = to_scene(&t).unwrap().driveline else {
            panic!("the default is a Rav-TVD")
        };
        assert_eq!(r.config, 3);
        assert!(set(&mut t, &p, serde_json::json!(2.5)).is_err());
    }
}
