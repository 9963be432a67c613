//! Loading scene files: RON parsing, then semantic validation, with every error pointing at the
//! file, line, column and field it is about and saying what is allowed there.
//!
//! RON dialect: `ron::Options::default()` with the `IMPLICIT_SOME` extension, so an `Option` field
//! is written as its bare value (`radius_m: (30.0, 40.0)`, `outcome: circle`); `Some(...)` and
//! `None` are accepted as well. The driveline kinds whose names contain a `-` may be written bare
//! (`kind: SPC-TVD`) as well as in RON's raw-identifier form (`kind: r#SPC-TVD`, what the RON
//! serializer writes).

use std::borrow::Cow;
use std::fmt;
use std::path::{Path, PathBuf};

use ron::Options;
use ron::extensions::Extensions;
use serde::Serialize;
use serde::ser;

use super::schema::{Scene, Schedule};

/// The driveline kinds a scene may name (the serde names of `DrivelineKind`).
pub const DRIVELINE_KINDS: &str = "SA, OD, SPC-TVD, STC-TVD, Rav-TVD";
/// The outcome names an expectation may name.
pub const OUTCOMES: &str = "straight, circle, spin, rollover, diverged";

/// Field name used when an error is about the file as a whole.
pub const FILE_FIELD: &str = "<file>";

/// Kind names that contain a `-`: RON only reads them as raw identifiers, so bare ones are
/// rewritten to `r#...` before parsing.
const DASHED_KINDS: [&str; 3] = ["SPC-TVD", "STC-TVD", "Rav-TVD"];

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
    pub path: PathBuf,
    pub line: usize,
    pub column: usize,
    pub field: String,
    pub message: String,
    pub allowed: String,
}

fn allowed_suffix(allowed: &str) -> String {
    if allowed.is_empty() {
        String::new()
    } else {
        format!(" (allowed: {allowed})")
    }
}

/// A semantic problem with one field of a parsed scene (no position: see [`SceneError`]).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FieldError {
    /// Dotted path, e.g. `vehicle.suspension.spring_npm`.
    pub field: String,
    pub message: String,
    pub allowed: String,
}

impl FieldError {
    fn new(
        field: impl Into<String>,
        message: impl Into<String>,
        allowed: impl Into<String>,
    ) -> Self {
        Self {
            field: field.into(),
            message: message.into(),
            allowed: allowed.into(),
        }
    }
}

impl fmt::Display for FieldError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "field {}: {}{}",
            self.field,
            self.message,
            allowed_suffix(&self.allowed)
        )
    }
}

impl std::error::Error for FieldError {}

/// The RON options scene files are read with (and may be written with).
pub fn ron_options() -> Options {
    Options::default().with_default_extension(Extensions::IMPLICIT_SOME)
}

/// Reads, parses and validates a scene file; a relative tire file is resolved against the scene
/// file's folder.
pub fn load_scene(path: &Path) -> Result<Scene, SceneError> {
    let text = std::fs::read_to_string(path).map_err(|e| SceneError {
        path: path.to_path_buf(),
        line: 0,
        column: 0,
        field: FILE_FIELD.to_string(),
        message: format!("cannot read the scene file: {e}"),
        allowed: String::new(),
    })?;
    let scene = parse_scene(&text, path)?;
    Ok(with_files_from(
        scene,
        path.parent().unwrap_or(Path::new("")),
    ))
}

/// The scene with its file references (the tire file) resolved against `dir`, the scene file's
/// folder, once and here only: the scene then means the same from any working directory, and a
/// replay that embeds it re-simulates the same run.
fn with_files_from(mut scene: Scene, dir: &Path) -> Scene {
    if let Some(f) = &scene.tire.file
        && Path::new(f).is_relative()
    {
        scene.tire.file = Some(dir.join(f).display().to_string());
    }
    scene
}

/// Parses and validates scene text; `path` is used for error messages and the default name (the
/// file stem, when the scene's `name` is empty).
pub fn parse_scene(text: &str, path: &Path) -> Result<Scene, SceneError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let lexed = Lexed::new(text);
    let mut scene: Scene = ron_options()
        .from_str(&lexed.rewritten)
        .map_err(|e| lexed.ron_error(&e, path))?;
    if scene.name.is_empty()
        && let Some(stem) = path.file_stem()
    {
        scene.name = stem.to_string_lossy().into_owned();
    }
    validate_scene(&scene).map_err(|e| lexed.field_error(e, path))?;
    Ok(scene)
}

// ---------------------------------------------------------------------------------------------
// Semantic validation

/// Checks what the RON types cannot: every number finite, and the ranges the simulator supports.
/// Returns the first problem found.
pub fn validate_scene(s: &Scene) -> Result<(), FieldError> {
    check_finite(s)?;

    let v = &s.vehicle;
    for (name, x) in [
        ("mass_kg", v.mass_kg),
        ("wheelbase_m", v.wheelbase_m),
        ("track_m", v.track_m),
        ("wheel_radius_m", v.wheel_radius_m),
        ("wheel_inertia_kgm2", v.wheel_inertia_kgm2),
        ("powertrain_inertia_kgm2", v.powertrain_inertia_kgm2),
        ("final_drive_ratio", v.final_drive_ratio),
        ("air_density_kgpm3", v.air_density_kgpm3),
        ("frontal_area_m2", v.frontal_area_m2),
        ("cg_height_m", v.cg_height_m),
        ("roll_inertia_kgm2", v.roll_inertia_kgm2),
        ("pitch_inertia_kgm2", v.pitch_inertia_kgm2),
        ("yaw_inertia_kgm2", v.yaw_inertia_kgm2),
        ("speed_gain_nm_per_mps", v.speed_gain_nm_per_mps),
        ("max_drive_torque_nm", v.max_drive_torque_nm),
    ] {
        positive(&format!("vehicle.{name}"), x)?;
    }
    positive(
        "tire.cornering_stiffness_scale",
        s.tire.cornering_stiffness_scale,
    )?;
    for (name, x) in [
        ("rolling_resistance", v.rolling_resistance),
        ("drag_coefficient", v.drag_coefficient),
    ] {
        non_negative(&format!("vehicle.{name}"), x)?;
    }
    range(
        "vehicle.cg_to_front_axle_m",
        v.cg_to_front_axle_m,
        v.cg_to_front_axle_m > 0.0 && v.cg_to_front_axle_m < v.wheelbase_m,
        format!("0 < cg_to_front_axle_m < wheelbase_m = {}", v.wheelbase_m),
    )?;
    let sp = &v.suspension;
    for (name, x) in [
        ("spring_npm", sp.spring_npm),
        ("damper_nspm", sp.damper_nspm),
        ("free_length_m", sp.free_length_m),
        ("travel_m", sp.travel_m),
    ] {
        positive(&format!("vehicle.suspension.{name}"), x)?;
    }

    s.driveline.params.validate().map_err(|e| {
        FieldError::new(
            format!("driveline.params.{}", e.field),
            format!("{} is out of range", e.value),
            e.allowed,
        )
    })?;

    range(
        "duration_s",
        s.duration_s,
        s.duration_s > 0.0 && s.duration_s <= 3600.0,
        "0 < duration_s <= 3600 s",
    )?;
    range(
        "step_s",
        s.step_s,
        (1e-4..=0.01).contains(&s.step_s),
        "0.0001 <= step_s <= 0.01 s",
    )?;
    if let Some(turn) = s.stop_after_turn_deg {
        range(
            "stop_after_turn_deg",
            turn,
            turn > 0.0,
            "a heading change > 0 degrees, or None",
        )?;
    }

    let m = &s.maneuver;
    range(
        "maneuver.launch_s",
        m.launch_s,
        m.launch_s >= 0.0,
        "launch_s >= 0 s",
    )?;
    schedule("target_speed_kmh", &m.target_speed_kmh, 0.0, 250.0, "km/h")?;
    schedule("steer_deg", &m.steer_deg, -45.0, 45.0, "degrees")?;
    schedule("actuator1_n", &m.actuator1_n, 0.0, 50_000.0, "N")?;
    schedule("actuator2_n", &m.actuator2_n, 0.0, 50_000.0, "N")?;

    let o = &s.output;
    range(
        "output.sample_every_s",
        o.sample_every_s,
        o.sample_every_s >= s.step_s,
        format!("sample_every_s >= step_s = {} s", s.step_s),
    )?;
    for (k, &t) in o.y_at_s.iter().enumerate() {
        if t.is_nan() || t < 0.0 {
            return Err(FieldError::new(
                "output.y_at_s",
                format!("element [{k}] = {t} is out of range"),
                "times >= 0 s",
            ));
        }
    }
    if let Some(t) = o.steady_from_s {
        range(
            "output.steady_from_s",
            t,
            t >= 0.0,
            "a time >= 0 s, or None",
        )?;
    }

    let e = &s.expect;
    for (k, &(t, lo, hi)) in e.y_at.iter().enumerate() {
        if t.is_nan() || t < 0.0 {
            return Err(FieldError::new(
                "expect.y_at",
                format!("element [{k}] has time {t} s, out of range"),
                "(t_s, min_m, max_m) with t_s >= 0",
            ));
        }
        if lo.is_nan() || hi.is_nan() || lo > hi {
            return Err(FieldError::new(
                "expect.y_at",
                format!("element [{k}] has min {lo} > max {hi}"),
                "(t_s, min_m, max_m) with min_m <= max_m",
            ));
        }
    }
    min_max("expect.radius_m", e.radius_m)?;
    min_max("expect.final_speed_kmh", e.final_speed_kmh)?;
    if let Some(a) = e.max_lateral_accel_mps2 {
        range(
            "expect.max_lateral_accel_mps2",
            a,
            a >= 0.0,
            "a limit >= 0 m/s^2, or None",
        )?;
    }
    Ok(())
}

fn range(field: &str, v: f64, ok: bool, allowed: impl Into<String>) -> Result<(), FieldError> {
    if ok && v.is_finite() {
        Ok(())
    } else {
        Err(FieldError::new(
            field,
            format!("{v} is out of range"),
            allowed,
        ))
    }
}

fn positive(field: &str, v: f64) -> Result<(), FieldError> {
    range(field, v, v > 0.0, "a finite number > 0")
}

fn non_negative(field: &str, v: f64) -> Result<(), FieldError> {
    range(field, v, v >= 0.0, "a finite number >= 0")
}

fn min_max(field: &str, v: Option<(f64, f64)>) -> Result<(), FieldError> {
    match v {
        Some((lo, hi)) if lo.is_nan() || hi.is_nan() || lo > hi => Err(FieldError::new(
            field,
            format!("min {lo} > max {hi}"),
            "(min, max) with min <= max, or None",
        )),
        _ => Ok(()),
    }
}

fn schedule(name: &str, s: &Schedule, lo: f64, hi: f64, unit: &str) -> Result<(), FieldError> {
    let allowed = format!("values in [{lo}, {hi}] {unit}");
    let field = format!("maneuver.{name}");
    range(
        &format!("{field}.initial"),
        s.initial,
        (lo..=hi).contains(&s.initial),
        allowed.as_str(),
    )?;
    let points = format!("{field}.points");
    for (k, &(t, v)) in s.points.iter().enumerate() {
        if k > 0 && t < s.points[k - 1].0 {
            return Err(FieldError::new(
                points,
                format!(
                    "point [{k}] at t = {t} s comes after t = {} s: times decrease",
                    s.points[k - 1].0
                ),
                "(t_s, value) pairs with non-decreasing times",
            ));
        }
        if !(lo..=hi).contains(&v) {
            return Err(FieldError::new(
                points,
                format!("point [{k}] has value {v}, out of range"),
                allowed,
            ));
        }
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// Every f64 finite: a serializer that walks the whole scene, so fields added to the schema later
// are covered too.

fn check_finite(s: &Scene) -> Result<(), FieldError> {
    let mut walker = FiniteWalker { parts: Vec::new() };
    match s.serialize(&mut walker) {
        Ok(()) => Ok(()),
        Err(Stop(Some(e))) => Err(e),
        // The walker only stops for a non-finite number; anything else is not a finiteness problem.
        Err(Stop(None)) => Ok(()),
    }
}

enum Part {
    Field(&'static str),
    /// Index of the element being serialized (`usize::MAX` before the first).
    Index(usize),
}

struct FiniteWalker {
    parts: Vec<Part>,
}

impl FiniteWalker {
    fn number(&self, v: f64) -> Result<(), Stop> {
        if v.is_finite() {
            return Ok(());
        }
        // The field path is the dotted struct fields; the element indices after the last field
        // go into the message.
        let last_field = self
            .parts
            .iter()
            .rposition(|p| matches!(p, Part::Field(_)))
            .map_or(0, |i| i + 1);
        let field = self.parts[..last_field]
            .iter()
            .filter_map(|p| match p {
                Part::Field(f) => Some(*f),
                Part::Index(_) => None,
            })
            .collect::<Vec<_>>()
            .join(".");
        let mut at = String::new();
        for p in &self.parts[last_field..] {
            if let Part::Index(k) = p {
                if at.is_empty() {
                    at.push_str(&format!("[{k}]"));
                } else {
                    at.push_str(&format!(".{k}"));
                }
            }
        }
        let message = if at.is_empty() {
            format!("{v} is not a finite number")
        } else {
            format!("element {at} = {v} is not a finite number")
        };
        Err(Stop(Some(FieldError::new(
            if field.is_empty() { FILE_FIELD } else { &field },
            message,
            "a finite number",
        ))))
    }

    fn begin_elements(&mut self) {
        self.parts.push(Part::Index(usize::MAX));
    }

    fn next_element(&mut self) {
        if let Some(Part::Index(k)) = self.parts.last_mut() {
            *k = k.wrapping_add(1);
        }
    }

    fn end_elements(&mut self) {
        self.parts.pop();
    }

    fn field<T: ?Sized + Serialize>(&mut self, key: &'static str, value: &T) -> Result<(), Stop> {
        self.parts.push(Part::Field(key));
        let r = value.serialize(&mut *self);
        self.parts.pop();
        r
    }
}

#[derive(Debug)]
struct Stop(Option<FieldError>);

impl fmt::Display for Stop {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.0 {
            Some(e) => e.fmt(f),
            None => f.write_str("stopped"),
        }
    }
}

impl std::error::Error for Stop {}

impl ser::Error for Stop {
    fn custom<T: fmt::Display>(_msg: T) -> Self {
        Stop(None)
    }
}

impl ser::Serializer for &mut FiniteWalker {
    type Ok = ();
    type Error = Stop;
    type SerializeSeq = Self;
    type SerializeTuple = Self;
    type SerializeTupleStruct = Self;
    type SerializeTupleVariant = Self;
    type SerializeMap = Self;
    type SerializeStruct = Self;
    type SerializeStructVariant = Self;

    fn serialize_bool(self, _: bool) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_i8(self, _: i8) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_i16(self, _: i16) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_i32(self, _: i32) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_i64(self, _: i64) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_u8(self, _: u8) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_u16(self, _: u16) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_u32(self, _: u32) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_u64(self, _: u64) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_f32(self, v: f32) -> Result<(), Stop> {
        self.number(f64::from(v))
    }
    fn serialize_f64(self, v: f64) -> Result<(), Stop> {
        self.number(v)
    }
    fn serialize_char(self, _: char) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_str(self, _: &str) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_bytes(self, _: &[u8]) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_none(self) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_some<T: ?Sized + Serialize>(self, value: &T) -> Result<(), Stop> {
        value.serialize(self)
    }
    fn serialize_unit(self) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_unit_struct(self, _: &'static str) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_unit_variant(self, _: &'static str, _: u32, _: &'static str) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_newtype_struct<T: ?Sized + Serialize>(
        self,
        _: &'static str,
        value: &T,
    ) -> Result<(), Stop> {
        value.serialize(self)
    }
    fn serialize_newtype_variant<T: ?Sized + Serialize>(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        value: &T,
    ) -> Result<(), Stop> {
        value.serialize(self)
    }
    fn serialize_seq(self, _: Option<usize>) -> Result<Self, Stop> {
        self.begin_elements();
        Ok(self)
    }
    fn serialize_tuple(self, _: usize) -> Result<Self, Stop> {
        self.begin_elements();
        Ok(self)
    }
    fn serialize_tuple_struct(self, _: &'static str, _: usize) -> Result<Self, Stop> {
        self.begin_elements();
        Ok(self)
    }
    fn serialize_tuple_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Self, Stop> {
        self.begin_elements();
        Ok(self)
    }
    fn serialize_map(self, _: Option<usize>) -> Result<Self, Stop> {
        self.begin_elements();
        Ok(self)
    }
    fn serialize_struct(self, _: &'static str, _: usize) -> Result<Self, Stop> {
        Ok(self)
    }
    fn serialize_struct_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Self, Stop> {
        Ok(self)
    }
}

impl ser::SerializeSeq for &mut FiniteWalker {
    type Ok = ();
    type Error = Stop;
    fn serialize_element<T: ?Sized + Serialize>(&mut self, value: &T) -> Result<(), Stop> {
        self.next_element();
        value.serialize(&mut **self)
    }
    fn end(self) -> Result<(), Stop> {
        self.end_elements();
        Ok(())
    }
}

impl ser::SerializeTuple for &mut FiniteWalker {
    type Ok = ();
    type Error = Stop;
    fn serialize_element<T: ?Sized + Serialize>(&mut self, value: &T) -> Result<(), Stop> {
        self.next_element();
        value.serialize(&mut **self)
    }
    fn end(self) -> Result<(), Stop> {
        self.end_elements();
        Ok(())
    }
}

impl ser::SerializeTupleStruct for &mut FiniteWalker {
    type Ok = ();
    type Error = Stop;
    fn serialize_field<T: ?Sized + Serialize>(&mut self, value: &T) -> Result<(), Stop> {
        self.next_element();
        value.serialize(&mut **self)
    }
    fn end(self) -> Result<(), Stop> {
        self.end_elements();
        Ok(())
    }
}

impl ser::SerializeTupleVariant for &mut FiniteWalker {
    type Ok = ();
    type Error = Stop;
    fn serialize_field<T: ?Sized + Serialize>(&mut self, value: &T) -> Result<(), Stop> {
        self.next_element();
        value.serialize(&mut **self)
    }
    fn end(self) -> Result<(), Stop> {
        self.end_elements();
        Ok(())
    }
}

impl ser::SerializeMap for &mut FiniteWalker {
    type Ok = ();
    type Error = Stop;
    fn serialize_key<T: ?Sized + Serialize>(&mut self, _key: &T) -> Result<(), Stop> {
        self.next_element();
        Ok(())
    }
    fn serialize_value<T: ?Sized + Serialize>(&mut self, value: &T) -> Result<(), Stop> {
        value.serialize(&mut **self)
    }
    fn end(self) -> Result<(), Stop> {
        self.end_elements();
        Ok(())
    }
}

impl ser::SerializeStruct for &mut FiniteWalker {
    type Ok = ();
    type Error = Stop;
    fn serialize_field<T: ?Sized + Serialize>(
        &mut self,
        key: &'static str,
        value: &T,
    ) -> Result<(), Stop> {
        self.field(key, value)
    }
    fn end(self) -> Result<(), Stop> {
        Ok(())
    }
}

impl ser::SerializeStructVariant for &mut FiniteWalker {
    type Ok = ();
    type Error = Stop;
    fn serialize_field<T: ?Sized + Serialize>(
        &mut self,
        key: &'static str,
        value: &T,
    ) -> Result<(), Stop> {
        self.field(key, value)
    }
    fn end(self) -> Result<(), Stop> {
        Ok(())
    }
}

// ---------------------------------------------------------------------------------------------
// A light RON lexer: enough to know which field a position lies in, where each field is written,
// and to rewrite bare dashed driveline kinds into raw identifiers.

/// A 1-based line and column (in characters), as RON reports them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
struct Pos {
    line: usize,
    col: usize,
}

#[derive(Debug, Clone, PartialEq, Eq)]
enum Tok {
    /// An identifier followed by `:`, i.e. a struct field name.
    Field(String),
    Open,
    Close,
    /// Ends a field's value: until the next field name, no field is current.
    Comma,
}

/// Where a field is written: its dotted path and the position of its name.
#[derive(Debug, Clone)]
struct FieldAt {
    path: String,
    pos: Pos,
}

struct Lexed<'a> {
    /// The text given to RON: the original, with bare dashed kinds made raw identifiers.
    rewritten: Cow<'a, str>,
    /// For each `r#` inserted: its position in the rewritten text.
    inserted: Vec<Pos>,
    /// Structural tokens with their positions in the original text.
    tokens: Vec<(Pos, Tok)>,
    fields: Vec<FieldAt>,
    /// The original characters and the position of each (plus one for the end).
    chars: Vec<char>,
    pos: Vec<Pos>,
}

fn is_ident_start(c: char) -> bool {
    c == '_' || c.is_alphabetic()
}

fn is_ident_continue(c: char) -> bool {
    c == '_' || c.is_alphanumeric()
}

fn is_raw_ident_char(c: char) -> bool {
    matches!(c, '.' | '+' | '-') || is_ident_continue(c)
}

impl<'a> Lexed<'a> {
    fn new(text: &'a str) -> Self {
        let ch: Vec<char> = text.chars().collect();
        let n = ch.len();
        let at = |i: usize| ch.get(i).copied().unwrap_or('\0');
        // Position of every character (and of the end).
        let mut pos = Vec::with_capacity(n + 1);
        let (mut line, mut col) = (1, 1);
        for &c in &ch {
            pos.push(Pos { line, col });
            if c == '\n' {
                line += 1;
                col = 1;
            } else {
                col += 1;
            }
        }
        pos.push(Pos { line, col });

        let skip_trivia = |i: usize| skip_trivia(&ch, i);

        let mut tokens = Vec::new();
        let mut rewrite_at = Vec::new();
        let mut i = 0;
        while i < n {
            let c = ch[i];
            let start = i;
            if c.is_whitespace() || (c == '/' && matches!(at(i + 1), '/' | '*')) {
                i = skip_trivia(i);
                if i == start {
                    i += 1;
                }
                continue;
            }
            match c {
                '"' => i = skip_string(&ch, i + 1),
                'b' if at(i + 1) == '"' => i = skip_string(&ch, i + 2),
                'r' | 'b' if raw_string_start(&ch, i).is_some() => {
                    i = raw_string_start(&ch, i)
                        .map_or(n, |(q, hashes)| skip_raw_string(&ch, q + 1, hashes));
                }
                '\'' => i = skip_char_literal(&ch, i),
                'r' if at(i + 1) == '#' && is_raw_ident_char(at(i + 2)) => {
                    let mut j = i + 2;
                    while j < n && is_raw_ident_char(ch[j]) {
                        j += 1;
                    }
                    let name: String = ch[i + 2..j].iter().collect();
                    i = j;
                    Self::ident(&mut tokens, &ch, pos[start], name, skip_trivia(j));
                }
                c if is_ident_start(c) => {
                    let dashed = DASHED_KINDS.iter().find(|k| {
                        let k: Vec<char> = k.chars().collect();
                        ch.get(i..i + k.len()) == Some(&k[..])
                            && !is_raw_ident_char(at(i + k.len()))
                    });
                    let mut j = i + 1;
                    if let Some(k) = dashed {
                        rewrite_at.push(i);
                        j = i + k.chars().count();
                    } else {
                        while j < n && is_ident_continue(ch[j]) {
                            j += 1;
                        }
                    }
                    let name: String = ch[i..j].iter().collect();
                    i = j;
                    Self::ident(&mut tokens, &ch, pos[start], name, skip_trivia(j));
                }
                c if c.is_ascii_digit() => {
                    let mut j = i + 1;
                    while j < n
                        && (is_ident_continue(ch[j])
                            || ch[j] == '.'
                            || (matches!(ch[j], '+' | '-') && matches!(ch[j - 1], 'e' | 'E')))
                    {
                        j += 1;
                    }
                    i = j;
                }
                '(' | '[' | '{' => {
                    tokens.push((pos[i], Tok::Open));
                    i += 1;
                }
                ')' | ']' | '}' => {
                    tokens.push((pos[i], Tok::Close));
                    i += 1;
                }
                ',' => {
                    tokens.push((pos[i], Tok::Comma));
                    i += 1;
                }
                _ => i += 1,
            }
            // Never stall, whatever the input.
            if i <= start {
                i = start + 1;
            }
        }

        let (rewritten, inserted) = if rewrite_at.is_empty() {
            (Cow::Borrowed(text), Vec::new())
        } else {
            let mut out = String::with_capacity(text.len() + 2 * rewrite_at.len());
            let mut inserted = Vec::with_capacity(rewrite_at.len());
            let mut shift_line = 0;
            let mut shift = 0;
            let mut next = rewrite_at.iter().peekable();
            for (k, &c) in ch.iter().enumerate() {
                if next.peek() == Some(&&k) {
                    next.next();
                    let p = pos[k];
                    if p.line != shift_line {
                        shift_line = p.line;
                        shift = 0;
                    }
                    inserted.push(Pos {
                        line: p.line,
                        col: p.col + shift,
                    });
                    shift += 2;
                    out.push_str("r#");
                }
                out.push(c);
            }
            (Cow::Owned(out), inserted)
        };

        let fields = field_paths(&tokens);
        Self {
            rewritten,
            inserted,
            tokens,
            fields,
            chars: ch,
            pos,
        }
    }

    fn ident(tokens: &mut Vec<(Pos, Tok)>, ch: &[char], p: Pos, name: String, next: usize) {
        if ch.get(next) == Some(&':') && ch.get(next + 1) != Some(&':') {
            tokens.push((p, Tok::Field(name)));
        }
    }

    /// Maps a position in the rewritten text back to the original text.
    fn original(&self, p: Pos) -> Pos {
        let mut col = p.col;
        for ins in self.inserted.iter().filter(|q| q.line == p.line) {
            if p.col >= ins.col + 2 {
                col -= 2;
            } else if p.col > ins.col {
                col -= p.col - ins.col;
            }
        }
        Pos { line: p.line, col }
    }

    /// RON sometimes reports the position before the whitespace that precedes the offending
    /// token: moves to the token, unless only trivia follow (then the end is as good as any).
    fn significant(&self, p: Pos) -> Pos {
        let i = self.pos.partition_point(|q| *q < p);
        if i >= self.chars.len() {
            return p;
        }
        let j = skip_trivia(&self.chars, i);
        if j < self.chars.len() { self.pos[j] } else { p }
    }

    /// The stack of current field names (one per open bracket) just before `p`.
    fn stack_before(&self, p: Pos) -> Vec<Option<String>> {
        let mut stack: Vec<Option<String>> = vec![None];
        for (q, t) in &self.tokens {
            if *q >= p {
                break;
            }
            match t {
                Tok::Open => stack.push(None),
                Tok::Close => {
                    if stack.len() > 1 {
                        stack.pop();
                    }
                }
                Tok::Field(f) => {
                    if let Some(top) = stack.last_mut() {
                        *top = Some(f.clone());
                    }
                }
                Tok::Comma => {
                    if let Some(top) = stack.last_mut() {
                        *top = None;
                    }
                }
            }
        }
        stack
    }

    fn ron_error(&self, e: &ron::error::SpannedError, path: &Path) -> SceneError {
        use ron::Error as E;
        let p = self.significant(self.original(Pos {
            line: e.span.start.line,
            col: e.span.start.col,
        }));
        let stack = self.stack_before(p);
        let join = |frames: &[Option<String>], last: Option<&str>| -> String {
            let mut parts: Vec<&str> = frames.iter().flatten().map(String::as_str).collect();
            parts.extend(last);
            parts.join(".")
        };
        let parent = &stack[..stack.len().saturating_sub(1)];
        let current = join(&stack, None);
        let (field, message, allowed) = match &e.code {
            E::NoSuchStructField {
                expected, found, ..
            } => (
                join(parent, Some(found)),
                format!("unknown field `{found}`"),
                expected.join(", "),
            ),
            E::MissingStructField { field, .. } => (
                join(parent, Some(field)),
                format!("missing field `{field}` (this struct has no defaults)"),
                String::new(),
            ),
            E::DuplicateStructField { field, .. } => (
                join(parent, Some(field)),
                format!("field `{field}` is given twice"),
                "each field once".to_string(),
            ),
            E::NoSuchEnumVariant {
                expected,
                found,
                outer,
            } => {
                let what = match outer.as_deref() {
                    Some("DrivelineKind") => "driveline kind".to_string(),
                    Some("Outcome") => "outcome".to_string(),
                    Some("Interpolation") => "interpolation".to_string(),
                    Some(o) => format!("variant of {o}"),
                    None => "variant".to_string(),
                };
                (
                    current,
                    format!("unknown {what} `{found}`"),
                    expected.join(", "),
                )
            }
            code => {
                let allowed = hint_for_path(&current, code)
                    .map(str::to_string)
                    .unwrap_or_else(|| hint_for_code(code, current.is_empty()));
                (current, code.to_string(), allowed)
            }
        };
        SceneError {
            path: path.to_path_buf(),
            line: p.line,
            column: p.col,
            field: if field.is_empty() {
                FILE_FIELD.to_string()
            } else {
                field
            },
            message,
            allowed,
        }
    }

    /// Places a semantic error at the field's name in the text; a field not in the text (a default)
    /// is placed at its nearest written ancestor, or 1:1.
    fn field_error(&self, e: FieldError, path: &Path) -> SceneError {
        let found = self.fields.iter().find(|f| f.path == e.field);
        let (pos, default) = match found {
            Some(f) => (f.pos, false),
            None => {
                let mut anc = e.field.as_str();
                let mut pos = Pos { line: 1, col: 1 };
                while let Some((head, _)) = anc.rsplit_once('.') {
                    anc = head;
                    if let Some(f) = self.fields.iter().find(|f| f.path == anc) {
                        pos = f.pos;
                        break;
                    }
                }
                (pos, true)
            }
        };
        SceneError {
            path: path.to_path_buf(),
            line: pos.line,
            column: pos.col,
            field: e.field,
            message: if default {
                format!("{} (default)", e.message)
            } else {
                e.message
            },
            allowed: e.allowed,
        }
    }
}

/// Every field name token with its full dotted path.
fn field_paths(tokens: &[(Pos, Tok)]) -> Vec<FieldAt> {
    let mut out = Vec::new();
    let mut stack: Vec<Option<String>> = vec![None];
    for (p, t) in tokens {
        match t {
            Tok::Open => stack.push(None),
            Tok::Close => {
                if stack.len() > 1 {
                    stack.pop();
                }
            }
            Tok::Comma => {}
            Tok::Field(f) => {
                if let Some(top) = stack.last_mut() {
                    *top = Some(f.clone());
                }
                let path = stack
                    .iter()
                    .flatten()
                    .map(String::as_str)
                    .collect::<Vec<_>>()
                    .join(".");
                out.push(FieldAt { path, pos: *p });
            }
        }
    }
    out
}

/// Skips whitespace and comments from `i`; returns the next significant index (or the length).
fn skip_trivia(ch: &[char], mut i: usize) -> usize {
    let n = ch.len();
    loop {
        if i >= n {
            return n;
        }
        let c = ch[i];
        let next = ch.get(i + 1).copied();
        if c.is_whitespace() {
            i += 1;
        } else if c == '/' && next == Some('/') {
            while i < n && ch[i] != '\n' {
                i += 1;
            }
        } else if c == '/' && next == Some('*') {
            i = skip_block_comment(ch, i);
        } else {
            return i;
        }
    }
}

fn skip_block_comment(ch: &[char], mut i: usize) -> usize {
    let n = ch.len();
    let mut level = 0usize;
    while i < n {
        if ch[i] == '/' && ch.get(i + 1) == Some(&'*') {
            level += 1;
            i += 2;
        } else if ch[i] == '*' && ch.get(i + 1) == Some(&'/') {
            level = level.saturating_sub(1);
            i += 2;
            if level == 0 {
                return i;
            }
        } else {
            i += 1;
        }
    }
    n
}

/// From just after the opening quote: returns the index after the closing quote.
fn skip_string(ch: &[char], mut i: usize) -> usize {
    while i < ch.len() {
        match ch[i] {
            '\\' => i += 2,
            '"' => return i + 1,
            _ => i += 1,
        }
    }
    ch.len()
}

/// `r"`, `r#"`, `br##"` ...: the index of the opening quote and the number of hashes.
fn raw_string_start(ch: &[char], i: usize) -> Option<(usize, usize)> {
    let mut j = i;
    if ch.get(j) == Some(&'b') {
        j += 1;
    }
    if ch.get(j) != Some(&'r') {
        return None;
    }
    j += 1;
    let mut hashes = 0;
    while ch.get(j) == Some(&'#') {
        hashes += 1;
        j += 1;
    }
    (ch.get(j) == Some(&'"')).then_some((j, hashes))
}

fn skip_raw_string(ch: &[char], mut i: usize, hashes: usize) -> usize {
    while i < ch.len() {
        if ch[i] == '"' && (1..=hashes).all(|k| ch.get(i + k) == Some(&'#')) {
            return i + 1 + hashes;
        }
        i += 1;
    }
    ch.len()
}

fn skip_char_literal(ch: &[char], i: usize) -> usize {
    // 'x' or '\n' or '\u{..}': up to the next quote, within a short distance.
    let mut j = i + 1;
    if ch.get(j) == Some(&'\\') {
        j += 2;
    } else {
        j += 1;
    }
    while j < ch.len() && j < i + 12 {
        if ch[j] == '\'' {
            return j + 1;
        }
        j += 1;
    }
    i + 1
}

/// What a field accepts, for errors about the form of its value.
fn hint_for_path(path: &str, code: &ron::Error) -> Option<&'static str> {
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
    Some(match path {
        "driveline.kind" => DRIVELINE_KINDS,
        "expect.outcome" => "one of straight, circle, spin, rollover, diverged, or None",
        "expect.y_at" => "a list of (t_s, min_m, max_m) triples, e.g. [(5.0, 1.9, 2.1)]",
        "expect.radius_m" | "expect.final_speed_kmh" => "(min, max), e.g. (30.0, 40.0), or None",
        "expect.max_lateral_accel_mps2" | "stop_after_turn_deg" | "output.steady_from_s" => {
            "a number, e.g. 5.0, or None"
        }
        "output.y_at_s" => "a list of times in s, e.g. [5.0, 10.0]",
        "tire.file" => "a file name in double quotes, or None",
        "name" | "description" => "a string in double quotes",
        "driveline.params.rav_config" => "an integer 1..=12 (the paper's Table 1)",
        "driveline.params.actuator.friction_faces" => "an integer >= 1",
        "driveline.params.rav" => "(i_sl: number, i_ss: number)",
        _ if in_maneuver && last == "points" => {
            "a list of (t_s, value) pairs, e.g. [(1.0, 10.0), (2.0, 0.0)]"
        }
        _ if in_maneuver && last == "interpolation" => "Step, Linear",
        _ if in_maneuver && path.matches('.').count() == 1 && path != "maneuver.launch_s" => {
            "a schedule (initial: v, points: [(t_s, v), ...], interpolation: Step or Linear)"
        }
        _ => return None,
    })
}

/// What is allowed, from the error alone.
fn hint_for_code(code: &ron::Error, top_level: bool) -> String {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::driveline::DrivelineKind;
    use crate::scene::schema::{Interpolation, Outcome};
    use proptest::prelude::*;

    const FULL: &str = r#"// A full scene: every section written out.
Scene(
    name: "full",
    description: "every field",
    vehicle: (
        mass_kg: 1250.0,
        wheelbase_m: 2.6,
        track_m: 1.8,
        wheel_radius_m: 0.31,
        wheel_inertia_kgm2: 0.3381,
        powertrain_inertia_kgm2: 1.0,
        final_drive_ratio: 3.9,
        rolling_resistance: 0.01,
        drag_coefficient: 0.3,
        air_density_kgpm3: 1.204,
        frontal_area_m2: 1.5,
        cg_to_front_axle_m: 1.2,
        cg_height_m: 0.55,
        roll_inertia_kgm2: 450.0,
        pitch_inertia_kgm2: 1700.0,
        yaw_inertia_kgm2: 1900.0,
        suspension: (
            spring_npm: 30000.0,
            damper_nspm: 3000.0,
            free_length_m: 0.45,
            travel_m: 0.25,
        ),
        speed_gain_nm_per_mps: 300.0,
        max_drive_torque_nm: 350.0,
    ),
    driveline: (
        kind: SPC-TVD,
        params: (
            input_inertia_kgm2: 0.18,
            rav: (i_sl: 1.5, i_ss: 2.0),
            rav_config: 2,
            actuator: (mu_kinetic: 0.1, mu_static: 0.12, effective_radius_m: 0.08, friction_faces: 4),
        ),
    ),
    tire: (file: "tires/car.tir"),
    maneuver: (
        launch_s: 6.0,
        target_speed_kmh: (initial: 60.0),
        steer_deg: (initial: 0.0, points: [(1.0, 5.0), (3.0, 5.0)], interpolation: Linear),
        actuator1_n: (initial: 0.0, points: [(1.0, 7200.0), (2.0, 0.0)]),
        actuator2_n: (initial: 0.0),
    ),
    duration_s: 10.0,
    step_s: 0.001,
    stop_after_turn_deg: 360.0,
    output: (y_at_s: [5.0, 10.0], sample_every_s: 0.01, steady_from_s: 5.0),
    expect: (
        y_at: [(5.0, 1.9, 2.1)],
        radius_m: (30.0, 40.0),
        outcome: circle,
        max_lateral_accel_mps2: 9.0,
        final_speed_kmh: (58.0, 62.0),
    ),
)
"#;

    fn parse(text: &str) -> Result<Scene, SceneError> {
        parse_scene(text, Path::new("scenes/x.ron"))
    }

    fn err(text: &str) -> SceneError {
        match parse(text) {
            Ok(s) => panic!("expected an error, got {s:?}"),
            Err(e) => e,
        }
    }

    #[track_caller]
    fn assert_at(e: &SceneError, line: usize, column: usize, field: &str) {
        assert_eq!(
            (e.line, e.column, e.field.as_str()),
            (line, column, field),
            "{e}"
        );
        assert!(
            e.to_string()
                .starts_with(&format!("scenes/x.ron:{line}:{column}: field {field}: "))
        );
    }

    #[test]
    fn full_scene_loads_and_round_trips() {
        let s = parse(FULL).unwrap();
        assert_eq!(s.name, "full");
        assert_eq!(s.vehicle.mass_kg, 1250.0);
        assert_eq!(s.driveline.kind, DrivelineKind::SpcTvd);
        assert_eq!(s.driveline.params.actuator.friction_faces, 4);
        assert_eq!(s.tire.file.as_deref(), Some("tires/car.tir"));
        assert_eq!(s.maneuver.steer_deg.points, vec![(1.0, 5.0), (3.0, 5.0)]);
        assert_eq!(s.maneuver.steer_deg.interpolation, Interpolation::Linear);
        assert_eq!(s.stop_after_turn_deg, Some(360.0));
        assert_eq!(s.output.steady_from_s, Some(5.0));
        assert_eq!(s.expect.radius_m, Some((30.0, 40.0)));
        assert_eq!(s.expect.outcome, Some(Outcome::Circle));
        assert_eq!(s.expect.final_speed_kmh, Some((58.0, 62.0)));

        // Written back by RON (with and without the implicit-Some extension) and read again.
        let pretty = ron::ser::PrettyConfig::default();
        let text = ron_options().to_string_pretty(&s, pretty.clone()).unwrap();
        assert_eq!(parse(&text).unwrap(), s, "{text}");
        let text = ron::ser::to_string_pretty(&s, pretty).unwrap();
        assert!(text.contains("r#SPC-TVD"), "{text}");
        assert!(text.contains("Some("), "{text}");
        assert_eq!(parse(&text).unwrap(), s, "{text}");
    }

    #[test]
    fn every_kind_reads_bare_and_raw() {
        for kind in DrivelineKind::ALL {
            for text in [
                format!("(driveline: (kind: {}))", kind.code()),
                format!("(driveline: (kind: r#{}))", kind.code()),
            ] {
                assert_eq!(parse(&text).unwrap().driveline.kind, kind, "{text}");
            }
        }
        // Only outside strings and comments.
        let s = parse(
            "( // kind: SPC-TVD\n description: \"SPC-TVD vs Rav-TVD\", driveline: (kind: OD))",
        )
        .unwrap();
        assert_eq!(s.description, "SPC-TVD vs Rav-TVD");
        assert_eq!(s.driveline.kind, DrivelineKind::OpenDiff);
    }

    #[test]
    fn minimal_scenes_load_with_defaults() {
        for text in ["()", "Scene()", "  Scene ( )  \n", "// nothing\n()\n"] {
            let s = parse(text).unwrap();
            assert_eq!(
                s,
                Scene {
                    name: "x".into(),
                    ..Scene::default()
                },
                "{text}"
            );
        }
        let s = parse_scene("(name: \"given\")", Path::new("a/b.ron")).unwrap();
        assert_eq!(s.name, "given");
        let s = parse_scene("(\u{feff})", Path::new("a/b.ron"));
        assert!(s.is_err());
        let s = parse_scene("\u{feff}()", Path::new("a/b.ron")).unwrap();
        assert_eq!(s.name, "b");
    }

    #[test]
    fn option_fields_take_bare_values_some_and_none() {
        let a = parse("(stop_after_turn_deg: 90, expect: (radius_m: (30.0, 40.0), outcome: spin))")
            .unwrap();
        let b = parse(
            "(stop_after_turn_deg: Some(90.0), expect: (radius_m: Some((30.0, 40.0)), outcome: Some(spin)))",
        )
        .unwrap();
        assert_eq!(a, b);
        assert_eq!(a.expect.outcome, Some(Outcome::Spin));
        let c = parse("(stop_after_turn_deg: None, expect: (radius_m: None))").unwrap();
        assert_eq!(c.stop_after_turn_deg, None);
        assert_eq!(c.expect.radius_m, None);
    }

    #[test]
    fn unreadable_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("missing.ron");
        let e = load_scene(&path).unwrap_err();
        assert_eq!((e.line, e.column, e.field.as_str()), (0, 0, FILE_FIELD));
        assert!(e.message.starts_with("cannot read the scene file: "), "{e}");
        assert!(
            e.to_string()
                .starts_with(&format!("{}:0:0: field <file>: ", path.display()))
        );
        assert!(!e.to_string().contains("allowed"), "{e}");

        let bad = dir.path().join("bad.ron");
        std::fs::write(&bad, b"(name: \"\xff\")").unwrap();
        let e = load_scene(&bad).unwrap_err();
        assert_eq!((e.line, e.column), (0, 0));

        let good = dir.path().join("circle_60.ron");
        std::fs::write(&good, "(duration_s: 8.0)").unwrap();
        let s = load_scene(&good).unwrap();
        assert_eq!((s.name.as_str(), s.duration_s), ("circle_60", 8.0));
    }

    #[test]
    fn syntax_errors() {
        let e = err("(\n  duration_s: 5.0\n  step_s: 0.01,\n)");
        assert_at(&e, 3, 3, "duration_s");
        assert_eq!(e.message, "Expected comma");
        assert!(e.allowed.contains("`,`"), "{e}");

        let e = err("(\n  vehicle: (mass_kg: 1200.0,\n");
        assert_at(&e, 2, 29, "vehicle");
        assert_eq!(e.message, "Unexpected end of RON");
        assert!(e.allowed.contains("missing `)`"), "{e}");

        // A broken field name after a comma is not blamed on the field before it.
        let e = err("(\n  vehicle: (\n    mass_kg: 1.0,\n    \"x\": 2.0,\n  ),\n)");
        assert_at(&e, 4, 5, "vehicle");
        assert_eq!(e.message, "Expected identifier");

        let e = err("");
        assert_at(&e, 1, 1, FILE_FIELD);
        assert!(e.allowed.contains("Scene("), "{e}");

        let e = err("(duration_s: 1.0) junk");
        assert_at(&e, 1, 19, FILE_FIELD);
        assert_eq!(e.message, "Non-whitespace trailing characters");

        let e = err("(\n  maneuver: (\n    steer_deg: (points: [(1.0 2.0)]),\n  ),\n)");
        assert_at(&e, 3, 31, "maneuver.steer_deg.points");
    }

    #[test]
    fn unknown_field_lists_the_allowed_ones() {
        let e = err("(\n  vehicle: (\n    mass_kg: 1200.0,\n    masss: 3,\n  ),\n)");
        assert_at(&e, 4, 5, "vehicle.masss");
        assert_eq!(e.message, "unknown field `masss`");
        assert!(
            e.allowed.starts_with("mass_kg, wheelbase_m, track_m"),
            "{e}"
        );
        assert!(e.allowed.contains("suspension"), "{e}");
        assert!(e.to_string().ends_with("max_drive_torque_nm)"), "{e}");

        let e = err("(\n  duration: 5.0,\n)");
        assert_at(&e, 2, 3, "duration");
        assert!(e.allowed.contains("duration_s"), "{e}");

        let e = err("(maneuver: (steer_deg: (points: [], interp: Linear)))");
        assert_at(&e, 1, 37, "maneuver.steer_deg.interp");
        assert_eq!(e.allowed, "initial, points, interpolation");
    }

    #[test]
    fn wrong_types() {
        let e = err("(\n  duration_s: \"abc\",\n)");
        assert_at(&e, 2, 15, "duration_s");
        assert_eq!(e.message, "Expected float");
        assert_eq!(e.allowed, "a number, e.g. 5.0");

        let e = err("(\n  expect: (\n    y_at: [(5.0, 2.0)],\n  ),\n)");
        assert_at(&e, 3, 21, "expect.y_at");
        assert!(e.message.contains("a tuple of size 3"), "{e}");
        assert!(e.allowed.contains("(t_s, min_m, max_m)"), "{e}");

        let e = err("(expect: (radius_m: 35.0))");
        assert_at(&e, 1, 21, "expect.radius_m");
        assert!(e.allowed.contains("(min, max)"), "{e}");

        let e = err("(vehicle: 5)");
        assert_at(&e, 1, 11, "vehicle");

        let e = err("(maneuver: (steer_deg: 5.0))");
        assert_at(&e, 1, 24, "maneuver.steer_deg");
        assert!(e.allowed.starts_with("a schedule"), "{e}");

        let e = err("(driveline: (params: (rav_config: 300)))");
        assert_at(&e, 1, 35, "driveline.params.rav_config");
        assert!(e.allowed.contains("1..=12"), "{e}");

        let e = err("Scenario(name: \"a\")");
        assert_at(&e, 1, 1, FILE_FIELD);
        assert_eq!(e.allowed, "Scene( ... ) or just ( ... )");
        let e = err("(vehicle: Vehicle(mass_kg: 1.0))");
        assert_at(&e, 1, 11, "vehicle");
        assert!(e.allowed.starts_with("VehicleParams("), "{e}");

        let e = err("(name: 5)");
        assert_at(&e, 1, 8, "name");
        assert_eq!(e.allowed, "a string in double quotes");

        // A ratio left out takes the paper's value, and the pair is still validated together.
        let s = parse("(driveline: (params: (rav: (i_sl: 1.8))))").unwrap();
        assert_eq!(s.driveline.params.rav.i_ss, 2.0);
        let e = err("(driveline: (params: (rav: (i_sl: 2.5))))");
        assert_eq!(e.field, "driveline.params.rav.i_ss");

        let e = err("(duration_s: 1.0,\n  duration_s: 2.0)");
        assert_at(&e, 2, 3, "duration_s");
        assert!(e.message.contains("twice"), "{e}");
    }

    #[test]
    fn unknown_driveline_kind() {
        let e = err("(\n  driveline: (\n    kind: Foo,\n  ),\n)");
        assert_at(&e, 3, 11, "driveline.kind");
        assert_eq!(e.message, "unknown driveline kind `Foo`");
        assert_eq!(e.allowed, DRIVELINE_KINDS);
        assert!(
            e.to_string()
                .ends_with("(allowed: SA, OD, SPC-TVD, STC-TVD, Rav-TVD)")
        );

        // Columns after a rewritten kind on the same line are those of the original text.
        let e = err("(driveline: (kind: SPC-TVD, kind: STC-TVD, x: 1))");
        assert_at(&e, 1, 29, "driveline.kind");
        let e = err("(driveline: (kind: SPC-TVD, x: 1))");
        assert_at(&e, 1, 29, "driveline.x");
        assert!(e.allowed.contains("kind, params"), "{e}");

        for text in [
            "(driveline: (kind: \"SA\"))",
            "(driveline: (kind: SPC-XYZ))",
            "(driveline: (kind: 3))",
        ] {
            let e = err(text);
            assert_at(&e, 1, 20, "driveline.kind");
            assert_eq!(e.allowed, DRIVELINE_KINDS, "{e}");
        }
        let e = err("(driveline: (kind: spc-tvd))");
        assert_eq!(e.field, "driveline.kind", "{e}");
    }

    #[test]
    fn unknown_outcome() {
        let e = err("(\n  expect: (\n    outcome: square,\n  ),\n)");
        assert_at(&e, 3, 14, "expect.outcome");
        assert_eq!(e.message, "unknown outcome `square`");
        assert_eq!(e.allowed, OUTCOMES);
        let e = err("(expect: (outcome: Some(Circle)))");
        assert_at(&e, 1, 25, "expect.outcome");
        assert_eq!(e.allowed, OUTCOMES);
    }

    #[test]
    fn non_finite_numbers_are_rejected() {
        let e = err("(\n  vehicle: (\n    mass_kg: inf,\n  ),\n)");
        assert_at(&e, 3, 5, "vehicle.mass_kg");
        assert_eq!(e.message, "inf is not a finite number");
        assert_eq!(e.allowed, "a finite number");

        let e = err("(\n  duration_s: NaN,\n)");
        assert_at(&e, 2, 3, "duration_s");
        assert!(e.message.contains("NaN"), "{e}");

        let e =
            err("(\n  maneuver: (\n    steer_deg: (points: [(1.0, 2.0), (-inf, 1.0)]),\n  ),\n)");
        assert_at(&e, 3, 17, "maneuver.steer_deg.points");
        assert_eq!(e.message, "element [1].0 = -inf is not a finite number");

        let e = err("(expect: (radius_m: (1.0, inf)))");
        assert_at(&e, 1, 11, "expect.radius_m");
        let e = err("(driveline: (params: (actuator: (mu_static: NaN))))");
        assert_at(&e, 1, 34, "driveline.params.actuator.mu_static");
        let e = err("(stop_after_turn_deg: inf)");
        assert_at(&e, 1, 2, "stop_after_turn_deg");
        let e = err("(output: (y_at_s: [1.0, NaN]))");
        assert_at(&e, 1, 11, "output.y_at_s");
        assert!(e.message.starts_with("element [1] = NaN"), "{e}");
    }

    #[test]
    fn rav_config_out_of_range() {
        let e = err(
            "(\n  driveline: (\n    kind: Rav-TVD,\n    params: (\n      rav_config: 13,\n    ),\n  ),\n)",
        );
        assert_at(&e, 5, 7, "driveline.params.rav_config");
        assert!(e.message.contains("13"), "{e}");
        assert!(e.allowed.contains("1..=12"), "{e}");
        let e = err("(driveline: (params: (rav_config: 0)))");
        assert_at(&e, 1, 23, "driveline.params.rav_config");
        let e = err("(driveline: (params: (rav: (i_sl: 2.5, i_ss: 2.0))))");
        assert_at(&e, 1, 40, "driveline.params.rav.i_ss");
    }

    #[test]
    fn semantic_ranges() {
        let cases: &[(&str, usize, usize, &str)] = &[
            ("(step_s: 0.05)", 1, 2, "step_s"),
            ("(step_s: 0.00001)", 1, 2, "step_s"),
            ("(duration_s: 0)", 1, 2, "duration_s"),
            ("(duration_s: 3601)", 1, 2, "duration_s"),
            ("(vehicle: (mass_kg: 0))", 1, 12, "vehicle.mass_kg"),
            (
                "(vehicle: (drag_coefficient: -0.1))",
                1,
                12,
                "vehicle.drag_coefficient",
            ),
            (
                "(vehicle: (suspension: (travel_m: -1)))",
                1,
                25,
                "vehicle.suspension.travel_m",
            ),
            (
                "(vehicle: (cg_to_front_axle_m: 2.6))",
                1,
                12,
                "vehicle.cg_to_front_axle_m",
            ),
            ("(maneuver: (launch_s: -1))", 1, 13, "maneuver.launch_s"),
            (
                "(maneuver: (target_speed_kmh: (initial: 251)))",
                1,
                32,
                "maneuver.target_speed_kmh.initial",
            ),
            (
                "(maneuver: (steer_deg: (points: [(1, 46)])))",
                1,
                25,
                "maneuver.steer_deg.points",
            ),
            (
                "(maneuver: (steer_deg: (points: [(2, 1), (1, 1)])))",
                1,
                25,
                "maneuver.steer_deg.points",
            ),
            (
                "(maneuver: (actuator2_n: (points: [(2, 50001)])))",
                1,
                27,
                "maneuver.actuator2_n.points",
            ),
            (
                "(maneuver: (actuator1_n: (initial: -1)))",
                1,
                27,
                "maneuver.actuator1_n.initial",
            ),
            (
                "(output: (sample_every_s: 0.0005))",
                1,
                11,
                "output.sample_every_s",
            ),
            ("(output: (y_at_s: [-1]))", 1, 11, "output.y_at_s"),
            ("(stop_after_turn_deg: 0)", 1, 2, "stop_after_turn_deg"),
            ("(expect: (y_at: [(5, 2.1, 1.9)]))", 1, 11, "expect.y_at"),
            ("(expect: (radius_m: (40, 30)))", 1, 11, "expect.radius_m"),
            (
                "(expect: (final_speed_kmh: (62, 58)))",
                1,
                11,
                "expect.final_speed_kmh",
            ),
            (
                "(driveline: (params: (spc_ratio_fast: 0.9)))",
                1,
                23,
                "driveline.params.spc_ratio_fast",
            ),
        ];
        for &(text, line, col, field) in cases {
            let e = err(text);
            assert_at(&e, line, col, field);
            assert!(!e.allowed.is_empty(), "{e}");
            assert!(!e.message.contains("(default)"), "{e}");
        }
        // The same name in another block is not taken for the offending field.
        let e = err("(maneuver: (target_speed_kmh: (initial: 5), steer_deg: (initial: 50)))");
        assert_at(&e, 1, 57, "maneuver.steer_deg.initial");
        assert!(e.allowed.contains("[-45, 45]"), "{e}");
    }

    #[test]
    fn defaults_that_break_a_range_point_at_the_parent() {
        // cg_to_front_axle_m keeps its default 1.2 m, beyond the shortened wheelbase.
        let e = err("(\n  vehicle: (\n    wheelbase_m: 1.0,\n  ),\n)");
        assert_at(&e, 2, 3, "vehicle.cg_to_front_axle_m");
        assert!(e.message.ends_with("(default)"), "{e}");
        assert!(e.allowed.contains("wheelbase_m = 1"), "{e}");
        // mu_static keeps its default 0.11, below the raised mu_kinetic: points at `actuator`.
        let e = err("(driveline: (params: (\n  actuator: (mu_kinetic: 0.2),\n)))");
        assert_at(&e, 2, 3, "driveline.params.actuator.mu_static");
        assert!(e.message.ends_with("(default)"), "{e}");
        assert!(e.allowed.contains("mu_kinetic"), "{e}");
        // No written ancestor at all: 1:1.
        let lexed = Lexed::new("Scene(\n  name: \"a\",\n)");
        let e = lexed.field_error(
            FieldError::new("output.sample_every_s", "0.001 is out of range", "x"),
            Path::new("scenes/x.ron"),
        );
        assert_at(&e, 1, 1, "output.sample_every_s");
        assert_eq!(e.message, "0.001 is out of range (default)");
    }

    #[test]
    fn display_format() {
        let e = SceneError {
            path: "scenes/x.ron".into(),
            line: 12,
            column: 5,
            field: "maneuver.steer_deg.points".into(),
            message: "bad".into(),
            allowed: "good".into(),
        };
        assert_eq!(
            e.to_string(),
            "scenes/x.ron:12:5: field maneuver.steer_deg.points: bad (allowed: good)"
        );
        let e = SceneError {
            allowed: String::new(),
            ..e
        };
        assert_eq!(
            e.to_string(),
            "scenes/x.ron:12:5: field maneuver.steer_deg.points: bad"
        );
    }

    #[test]
    fn lexer_handles_strings_comments_and_raw_strings() {
        let text = "(\n  /* a /* nested */ comment with kind: x */ name: r#\"a \"(quoted\" ]\"#,\n  description: \"esc \\\" ( [\", // x: (\n  duration_s: 0,\n)";
        let e = err(text);
        assert_at(&e, 4, 3, "duration_s");
    }

    fn mutate(base: &str, ops: &[(usize, u8, bool)]) -> String {
        let mut bytes = base.as_bytes().to_vec();
        for &(at, b, insert) in ops {
            if bytes.is_empty() {
                break;
            }
            let at = at % bytes.len();
            if insert {
                bytes.insert(at, b);
            } else {
                bytes.remove(at);
            }
        }
        String::from_utf8_lossy(&bytes).into_owned()
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(256))]

        #[test]
        fn random_text_never_panics(text in "\\PC{0,200}") {
            let _ = parse(&text);
        }

        #[test]
        fn ron_like_text_never_panics(text in "[()\\[\\]{}:,\"'#/*r a-z_0-9.\\-\\n]{0,120}") {
            let _ = parse(&text);
        }

        #[test]
        fn mutated_scene_never_panics(
            ops in proptest::collection::vec((0usize..4000, proptest::sample::select(
                b"()[]{}:,\"'#/*r \n-0.9eSPC-TVDinfNaN".to_vec()), any::<bool>()), 1..12)
        ) {
            let text = mutate(FULL, &ops);
            match parse(&text) {
                Ok(_) => {}
                Err(e) => {
                    prop_assert!(!e.field.is_empty());
                    prop_assert!(e.line >= 1);
                    prop_assert!(e.column >= 1);
                }
            }
        }
    }
}
