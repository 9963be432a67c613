//! What a field allows, for the "allowed: ..." part of an error: from the field's type where the
//! type says it (the driveline kinds, the outcomes, the interpolations: their serde names), else
//! from the field's path or the kind of error.

use serde::Deserialize;
use serde::de::{self, Visitor};

use super::maneuvers::{ManeuverKind, SteerDirection};
use super::schema::{Interpolation, Outcome};
use crate::driveline::DrivelineKind;

/// The driveline kinds a scene may name, as written: the serde names of [`DrivelineKind`].
pub fn driveline_kinds() -> String {
    enum_names::<DrivelineKind>().join(", ")
}

/// The outcome names an expectation may name: the serde names of [`Outcome`].
pub fn outcomes() -> String {
    enum_names::<Outcome>().join(", ")
}

/// The variant names serde reads for a unit-variant enum, asked from its `Deserialize` itself: a
/// deserializer that stops at `deserialize_enum` with the names it was given.
pub(super) fn enum_names<'de, T: Deserialize<'de>>() -> &'static [&'static str] {
    match T::deserialize(EnumNames) {
        Err(Names(Some(names))) => names,
        _ => &[],
    }
}

struct EnumNames;

#[derive(Debug)]
struct Names(Option<&'static [&'static str]>);

impl std::fmt::Display for Names {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("not an enum")
    }
}

impl std::error::Error for Names {}

impl de::Error for Names {
    fn custom<T: std::fmt::Display>(_: T) -> Self {
        Names(None)
    }
}

impl<'de> de::Deserializer<'de> for EnumNames {
    type Error = Names;

    fn deserialize_any<V: Visitor<'de>>(self, _: V) -> Result<V::Value, Names> {
        Err(Names(None))
    }

    fn deserialize_enum<V: Visitor<'de>>(
        self,
        _: &'static str,
        variants: &'static [&'static str],
        _: V,
    ) -> Result<V::Value, Names> {
        Err(Names(Some(variants)))
    }

    serde::forward_to_deserialize_any! {
        bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string bytes byte_buf
        option unit unit_struct newtype_struct seq tuple tuple_struct map struct identifier
        ignored_any
    }
}

/// Kind names that contain a `-`: RON only reads them as raw identifiers, so bare ones are
/// rewritten to `r#...` before parsing.
pub(super) fn dashed_kinds() -> impl Iterator<Item = &'static str> {
    DrivelineKind::ALL
        .into_iter()
        .map(DrivelineKind::code)
        .filter(|c| c.contains('-'))
}

/// The last segment of a type's path, as RON names an enum in its errors.
pub(super) fn short_name<T>() -> &'static str {
    let full = std::any::type_name::<T>();
    full.rsplit("::").next().unwrap_or(full)
}

/// What an enum is called in an "unknown ..." message, from the type name RON reports.
pub(super) fn enum_what(outer: Option<&str>) -> String {
    match outer {
        Some(o) if o == short_name::<DrivelineKind>() => "driveline kind".to_string(),
        Some(o) if o == short_name::<Outcome>() => "outcome".to_string(),
        Some(o) if o == short_name::<Interpolation>() => "interpolation".to_string(),
        Some(o) if o == short_name::<ManeuverKind>() => "maneuver kind".to_string(),
        Some(o) if o == short_name::<SteerDirection>() => "steer direction".to_string(),
        Some(o) => format!("variant of {o}"),
        None => "variant".to_string(),
    }
}

/// What a field accepts, for errors about the form of its value.
pub(super) fn hint_for_path(path: &str, code: &ron::Error) -> Option<String> {
    use ron::Error as E;
    let about_value = matches!(
        code,
        E::ExpectedFloat
            | E::ExpectedInteger
            | E::ExpectedBoolean
            | E::ExpectedString
            | E::ExpectedArray
            | E::ExpectedStructLike
            | E::ExpectedNamedStructLike(_)
            | E::ExpectedOption
            | E::ExpectedUnit
            | E::ExpectedIdentifier
            | E::SuggestRawIdentifier(_)
            | E::InvalidValueForType { .. }
            | E::ExpectedDifferentLength { .. }
            | E::IntegerOutOfBounds
            | E::InvalidIntegerDigit { .. }
            | E::ExpectedChar
            | E::UnexpectedChar(_)
            | E::Message(_)
    );
    if !about_value {
        return None;
    }
    let last = path.rsplit('.').next().unwrap_or(path);
    let in_maneuver = path.starts_with("maneuver.");
    if path == "driveline.kind" {
        return Some(driveline_kinds());
    }
    if path == "control.mode" {
        return Some(format!(
            "one of {}",
            enum_names::<crate::vehicle::ControlMode>().join(", ")
        ));
    }
    if path == "expect.outcome" {
        return Some(format!("one of {}, or None", outcomes()));
    }
    if let Some((_, hint)) = PATH_HINTS.iter().find(|(paths, _)| paths.contains(&path)) {
        return Some(hint.to_string());
    }
    Some(match path {
        _ if in_maneuver && last == "points" => {
            "a list of (t_s, value) pairs, e.g. [(1.0, 10.0), (2.0, 0.0)]".to_string()
        }
        _ if in_maneuver && last == "interpolation" => enum_names::<Interpolation>().join(", "),
        _ if in_maneuver && path.matches('.').count() == 1 && path != "maneuver.launch_s" => {
            format!(
                "a schedule (initial: v, points: [(t_s, v), ...], interpolation: {})",
                enum_names::<Interpolation>().join(" or ")
            )
        }
        _ => return None,
    })
}

/// Fields whose form the type alone does not describe well: (their dotted paths, what they take).
/// A test writes each path into a scene and checks the schema knows it.
pub(super) const PATH_HINTS: &[(&[&str], &str)] = &[
    (
        &["expect.y_at"],
        "a list of (t_s, min_m, max_m) triples, e.g. [(5.0, 1.9, 2.1)]",
    ),
    (
        &["expect.metrics"],
        "a list of (\"metric_name\", min, max) triples, e.g. [(\"yaw_ratio_1_00s\", 0.0, 0.35)]",
    ),
    (
        &["expect.radius_m", "expect.final_speed_kmh"],
        "(min, max), e.g. (30.0, 40.0), or None",
    ),
    (
        &[
            "expect.max_lateral_accel_mps2",
            "stop_after_turn_deg",
            "output.steady_from_s",
            "control.understeer_gradient_deg_per_g",
        ],
        "a number, e.g. 5.0, or None",
    ),
    (&["output.y_at_s"], "a list of times in s, e.g. [5.0, 10.0]"),
    (&["tire.file"], "a file name in double quotes, or None"),
    (
        &["tire.scaling"],
        "MF scaling factors, each a number multiplying the tire's own, e.g. (lky: 1.2, lmuy: 0.9)",
    ),
    (
        &["tire.cornering_stiffness_scale"],
        "a number > 0 (the old form of tire.scaling.lky), or None",
    ),
    (&["name", "description"], "a string in double quotes"),
    (
        &["driveline.config"],
        "an integer 1..=12 (the paper's Table 1)",
    ),
    (&["driveline.actuator.friction_faces"], "an integer >= 1"),
    (&["driveline.ratios"], "(i_sl: number, i_ss: number)"),
];

/// What is allowed, from the error alone.
pub(super) fn hint_for_code(code: &ron::Error, top_level: bool) -> String {
    use ron::Error as E;
    let s = match code {
        E::Eof if top_level => "a scene: ( field: value, ... ) or Scene( ... )",
        E::ExpectedNamedStructLike(_) | E::ExpectedStructLike if top_level => {
            "a scene: ( field: value, ... ) or Scene( ... )"
        }
        E::Eof => "the rest of the scene: check for a missing `)` or `]`",
        E::ExpectedFloat => "a number, e.g. 5.0",
        E::ExpectedInteger => "an integer, e.g. 2",
        E::IntegerOutOfBounds => "an integer in the field's range",
        E::ExpectedBoolean => "true or false",
        E::ExpectedString => "a string in double quotes",
        E::ExpectedStringEnd => "a closing `\"`",
        E::ExpectedArray => "a list [a, b, ...]",
        E::ExpectedArrayEnd => "`,` or `]`",
        E::ExpectedStructLike | E::ExpectedNamedStructLike(_) => {
            "a parenthesised struct ( field: value, ... ) or tuple ( a, b )"
        }
        E::ExpectedStructLikeEnd | E::ExpectedOptionEnd => "`,` or `)`",
        E::ExpectedComma => "`,` between entries, or the closing bracket",
        E::ExpectedMapColon => "`:` after the field name",
        E::ExpectedIdentifier => "a field or variant name (no quotes)",
        E::SuggestRawIdentifier(_) => "a name of letters, digits and `_`, or r#name",
        E::TrailingCharacters => "nothing after the scene's closing `)` except comments",
        E::UnclosedBlockComment => "`*/` closing the comment",
        E::InvalidEscape(_) => "\\\\, \\\", \\n, \\r, \\t, \\0, \\u{...}",
        E::ExpectedDifferentStructName { expected, .. } => {
            return format!("{expected}( ... ) or just ( ... )");
        }
        E::InvalidValueForType { expected, .. } => return expected.clone(),
        E::ExpectedDifferentLength { expected, .. } => return expected.clone(),
        E::ExceededRecursionLimit => "at most 128 nested brackets",
        _ => "",
    };
    s.to_string()
}
