//! How a driveline is written in a scene: `driveline: (kind: Rav-TVD, config: 2, ...)`, the `kind`
//! first and that kind's fields beside it (`kind` left out means Rav-TVD). Serialize writes the
//! same form, so a scene round-trips through RON and JSON.
//!
//! The old form `(kind: X, params: (...))`, the union of every driveline's fields, still loads:
//! the fields the kind reads are taken over, and an old field the kind never read is refused,
//! with the new form to write, if it differs from its default (it never had an effect). Replays
//! of format 1 and 2 hold the old form: [`upgrade_old_drivelines`] converts them leniently.

use serde::de::value::{MapAccessDeserializer, StringDeserializer};
use serde::de::{self, DeserializeSeed, MapAccess, Visitor};
use serde::ser::{self, Impossible, SerializeStruct};
use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::driveline::{
    DrivelineKind, DrivelineSpec, FrictionLaw, OpenDiffParams, PAPER_WHEEL_INERTIA_KGM2, RavRatios,
    RavTvdParams, SolidAxleParams, SpcTvdParams, StcTvdParams,
};

/// The scene's field that holds the driveline (tests check it against the schema).
pub(super) const DRIVELINE_FIELD: &str = "driveline";
/// The field that names the driveline kind, written first.
pub const TAG: &str = "kind";
/// The old form's field holding the union of every driveline's parameters.
const OLD_PARAMS: &str = "params";

/// Writes a scene's driveline in this form (the scene's `driveline` field names this module in
/// `#[serde(with)]`: the driveline crate knows no file form, and the form is the scene's).
pub(super) fn serialize<S: Serializer>(spec: &DrivelineSpec, s: S) -> Result<S::Ok, S::Error> {
    Written(spec).serialize(s)
}

/// Reads a scene's driveline in this form or the old one.
pub(super) fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<DrivelineSpec, D::Error> {
    Read::deserialize(d).map(|r| r.0)
}

/// A driveline as the scene writes it.
struct Written<'a>(&'a DrivelineSpec);

/// A driveline as the scene reads it.
struct Read(DrivelineSpec);

impl Serialize for Written<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let s = KindFirst {
            inner: s,
            kind: self.0.kind(),
        };
        match self.0 {
            DrivelineSpec::SolidAxle(p) => p.serialize(s),
            DrivelineSpec::OpenDiff(p) => p.serialize(s),
            DrivelineSpec::SpcTvd(p) => p.serialize(s),
            DrivelineSpec::StcTvd(p) => p.serialize(s),
            DrivelineSpec::RavTvd(p) => p.serialize(s),
        }
    }
}

impl<'de> Deserialize<'de> for Read {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_struct("DrivelineSpec", &[TAG, OLD_PARAMS], SpecVisitor)
            .map(Read)
    }
}

/// The old union of every driveline's parameters (before each kind had its own).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
struct OldParams {
    input_inertia_kgm2: f64,
    wheel_inertia_kgm2: f64,
    member_inertia_kgm2: f64,
    ring_radius_m: f64,
    rav: RavRatios,
    rav_config: u8,
    spc_ratio_fast: f64,
    spc_ratio_slow: f64,
    stc_ring_sun_ratio: f64,
    actuator: FrictionLaw,
}

impl Default for OldParams {
    fn default() -> Self {
        Self::from_spec(&DrivelineSpec::default(), PAPER_WHEEL_INERTIA_KGM2)
    }
}

impl OldParams {
    /// The old union holding a spec's fields, every other field at its old default.
    fn from_spec(spec: &DrivelineSpec, wheel_inertia_kgm2: f64) -> Self {
        let rav = RavTvdParams::default();
        let spc = SpcTvdParams::default();
        let stc = StcTvdParams::default();
        let mut o = Self {
            input_inertia_kgm2: rav.input_inertia_kgm2,
            wheel_inertia_kgm2,
            member_inertia_kgm2: rav.member_inertia_kgm2,
            ring_radius_m: rav.ring_radius_m,
            rav: rav.ratios,
            rav_config: rav.config,
            spc_ratio_fast: spc.ratio_fast,
            spc_ratio_slow: spc.ratio_slow,
            stc_ring_sun_ratio: stc.ring_sun_ratio,
            actuator: rav.actuator,
        };
        match spec {
            DrivelineSpec::SolidAxle(p) => o.input_inertia_kgm2 = p.input_inertia_kgm2,
            DrivelineSpec::OpenDiff(p) => o.input_inertia_kgm2 = p.input_inertia_kgm2,
            DrivelineSpec::SpcTvd(p) => {
                o.input_inertia_kgm2 = p.input_inertia_kgm2;
                o.member_inertia_kgm2 = p.member_inertia_kgm2;
                o.spc_ratio_fast = p.ratio_fast;
                o.spc_ratio_slow = p.ratio_slow;
                o.actuator = p.actuator;
            }
            DrivelineSpec::StcTvd(p) => {
                o.input_inertia_kgm2 = p.input_inertia_kgm2;
                o.member_inertia_kgm2 = p.member_inertia_kgm2;
                o.ring_radius_m = p.ring_radius_m;
                o.stc_ring_sun_ratio = p.ring_sun_ratio;
                o.actuator = p.actuator;
            }
            DrivelineSpec::RavTvd(p) => {
                o.input_inertia_kgm2 = p.input_inertia_kgm2;
                o.member_inertia_kgm2 = p.member_inertia_kgm2;
                o.ring_radius_m = p.ring_radius_m;
                o.rav = p.ratios;
                o.rav_config = p.config;
                o.actuator = p.actuator;
            }
        }
        o
    }

    /// The fields of `kind` taken from the old union (the rest it never read).
    fn to_spec(&self, kind: DrivelineKind) -> DrivelineSpec {
        match kind {
            DrivelineKind::SolidAxle => DrivelineSpec::SolidAxle(SolidAxleParams {
                input_inertia_kgm2: self.input_inertia_kgm2,
            }),
            DrivelineKind::OpenDiff => DrivelineSpec::OpenDiff(OpenDiffParams {
                input_inertia_kgm2: self.input_inertia_kgm2,
            }),
            DrivelineKind::SpcTvd => DrivelineSpec::SpcTvd(SpcTvdParams {
                input_inertia_kgm2: self.input_inertia_kgm2,
                member_inertia_kgm2: self.member_inertia_kgm2,
                ratio_fast: self.spc_ratio_fast,
                ratio_slow: self.spc_ratio_slow,
                actuator: self.actuator,
            }),
            DrivelineKind::StcTvd => DrivelineSpec::StcTvd(StcTvdParams {
                input_inertia_kgm2: self.input_inertia_kgm2,
                member_inertia_kgm2: self.member_inertia_kgm2,
                ring_radius_m: self.ring_radius_m,
                ring_sun_ratio: self.stc_ring_sun_ratio,
                actuator: self.actuator,
            }),
            DrivelineKind::RavTvd => DrivelineSpec::RavTvd(RavTvdParams {
                input_inertia_kgm2: self.input_inertia_kgm2,
                member_inertia_kgm2: self.member_inertia_kgm2,
                ring_radius_m: self.ring_radius_m,
                ratios: self.rav,
                config: self.rav_config,
                actuator: self.actuator,
            }),
        }
    }

    /// Converts to the new form; `strict` refuses an old field the kind never read that differs
    /// from its default (the names come from the old struct's own serde fields).
    fn convert(&self, kind: DrivelineKind, strict: bool) -> Result<DrivelineSpec, String> {
        let spec = self.to_spec(kind);
        if !strict {
            return Ok(spec);
        }
        let back = Self::from_spec(&spec, OldParams::default().wheel_inertia_kgm2);
        let (given, back) = (
            serde_json::to_value(self).map_err(|e| e.to_string())?,
            serde_json::to_value(&back).map_err(|e| e.to_string())?,
        );
        let (Some(given), Some(back)) = (given.as_object(), back.as_object()) else {
            return Ok(spec);
        };
        let now = crate::scene::ron_options()
            .to_string(&Written(&spec))
            .unwrap_or_default();
        for (field, v) in given {
            if back.get(field) == Some(v) {
                continue;
            }
            return Err(if field == "wheel_inertia_kgm2" {
                format!(
                    "the old form `{OLD_PARAMS}: (...)` gives wheel_inertia_kgm2 = {v}, which was never \
                     used: the wheel inertia is the vehicle's, write it as vehicle: (wheel_inertia_kgm2: {v})"
                )
            } else {
                format!(
                    "the old form `{OLD_PARAMS}: (...)` gives {field} = {v}, which a {} driveline does not \
                     have; write the driveline now as {now} (its fields beside `kind`)",
                    kind.code()
                )
            });
        }
        Ok(spec)
    }
}

/// Makes the old-form driveline of a scene held as JSON (a replay header of format 1 or 2)
/// readable: old fields the kind never read are set to their defaults: they had no effect on the recorded run,
/// so the replay still re-simulates bit for bit.
pub fn upgrade_old_drivelines(scene: &mut serde_json::Value) -> Result<(), String> {
    let Some(d) = scene.get_mut("driveline") else {
        return Ok(());
    };
    let Some(old) = d.get(OLD_PARAMS) else {
        return Ok(());
    };
    let old: OldParams = serde_json::from_value(old.clone()).map_err(|e| e.to_string())?;
    let kind = match d.get(TAG) {
        Some(k) => serde_json::from_value(k.clone()).map_err(|e| e.to_string())?,
        None => DrivelineKind::RavTvd,
    };
    // Still the old form (a JSON object's keys lose their order here, and the old form needs
    // none), with the unread fields at their defaults, so the strict reader takes it.
    let spec = old.convert(kind, false)?;
    let params = OldParams::from_spec(&spec, OldParams::default().wheel_inertia_kgm2);
    d[OLD_PARAMS] = serde_json::to_value(params).map_err(|e| e.to_string())?;
    Ok(())
}

/// Where a driveline field of the new form is written in the old form (`driveline.config` was
/// `driveline.params.rav_config`), so an error about it points at the text.
pub(super) fn old_path(field: &str) -> Option<String> {
    let rest = field.strip_prefix(DRIVELINE_FIELD)?.strip_prefix('.')?;
    let (head, tail) = rest.split_once('.').map_or((rest, ""), |(h, t)| (h, t));
    let old = match head {
        "config" => "rav_config",
        "ratios" => "rav",
        "ratio_fast" => "spc_ratio_fast",
        "ratio_slow" => "spc_ratio_slow",
        "ring_sun_ratio" => "stc_ring_sun_ratio",
        other => other,
    };
    let dot = if tail.is_empty() { "" } else { "." };
    Some(format!("{DRIVELINE_FIELD}.{OLD_PARAMS}.{old}{dot}{tail}"))
}

/// A field name, read as the derived structs read theirs (an identifier).
struct Key(String);

impl<'de> Deserialize<'de> for Key {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl Visitor<'_> for V {
            type Value = Key;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("a field name")
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<Key, E> {
                Ok(Key(v.to_string()))
            }
        }
        d.deserialize_identifier(V)
    }
}

struct SpecVisitor;

impl<'de> Visitor<'de> for SpecVisitor {
    type Value = DrivelineSpec;

    fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("a driveline: (kind: ..., and that kind's fields)")
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<DrivelineSpec, A::Error> {
        let mut key = map.next_key::<Key>()?.map(|k| k.0);
        let mut kind = None;
        if key.as_deref() == Some(TAG) {
            kind = Some(map.next_value::<DrivelineKind>()?);
            key = map.next_key::<Key>()?.map(|k| k.0);
        }
        if key.as_deref() == Some(OLD_PARAMS) {
            let old: OldParams = map.next_value()?;
            while let Some(k) = map.next_key::<Key>()? {
                if k.0 == TAG && kind.is_none() {
                    kind = Some(map.next_value::<DrivelineKind>()?);
                } else if k.0 == TAG || k.0 == OLD_PARAMS {
                    return Err(de::Error::duplicate_field(if k.0 == TAG {
                        TAG
                    } else {
                        OLD_PARAMS
                    }));
                } else {
                    return Err(de::Error::unknown_field(&k.0, &[TAG, OLD_PARAMS]));
                }
            }
            return old
                .convert(kind.unwrap_or(DrivelineKind::RavTvd), true)
                .map_err(de::Error::custom);
        }
        let rest = MapAccessDeserializer::new(Rest {
            first: key,
            kind_given: kind.is_some(),
            inner: map,
        });
        Ok(match kind.unwrap_or(DrivelineKind::RavTvd) {
            DrivelineKind::SolidAxle => DrivelineSpec::SolidAxle(Deserialize::deserialize(rest)?),
            DrivelineKind::OpenDiff => DrivelineSpec::OpenDiff(Deserialize::deserialize(rest)?),
            DrivelineKind::SpcTvd => DrivelineSpec::SpcTvd(Deserialize::deserialize(rest)?),
            DrivelineKind::StcTvd => DrivelineSpec::StcTvd(Deserialize::deserialize(rest)?),
            DrivelineKind::RavTvd => DrivelineSpec::RavTvd(Deserialize::deserialize(rest)?),
        })
    }
}

/// The rest of the driveline's map, after `kind`, handed to the variant's own struct: the same
/// MapAccess, so RON's error positions stay those of the text.
struct Rest<A> {
    /// A key already read (to tell the old form apart), given back first.
    first: Option<String>,
    kind_given: bool,
    inner: A,
}

impl<'de, A: MapAccess<'de>> MapAccess<'de> for Rest<A> {
    type Error = A::Error;

    fn next_key_seed<K: DeserializeSeed<'de>>(
        &mut self,
        seed: K,
    ) -> Result<Option<K::Value>, A::Error> {
        let key = match self.first.take() {
            Some(k) => k,
            None => match self.inner.next_key::<Key>()? {
                Some(k) => k.0,
                None => return Ok(None),
            },
        };
        if key == TAG {
            return Err(if self.kind_given {
                de::Error::duplicate_field(TAG)
            } else {
                de::Error::custom(format!("`{TAG}` must be the driveline's first field"))
            });
        }
        seed.deserialize(StringDeserializer::new(key)).map(Some)
    }

    fn next_value_seed<V: DeserializeSeed<'de>>(&mut self, seed: V) -> Result<V::Value, A::Error> {
        self.inner.next_value_seed(seed)
    }
}

/// Serializes a variant's struct with `kind` written as its first field.
struct KindFirst<S> {
    inner: S,
    kind: DrivelineKind,
}

struct KindFirstStruct<T>(T);

impl<T: SerializeStruct> SerializeStruct for KindFirstStruct<T> {
    type Ok = T::Ok;
    type Error = T::Error;
    fn serialize_field<V: ?Sized + Serialize>(
        &mut self,
        key: &'static str,
        value: &V,
    ) -> Result<(), T::Error> {
        self.0.serialize_field(key, value)
    }
    fn end(self) -> Result<T::Ok, T::Error> {
        self.0.end()
    }
}

fn not_a_struct<E: ser::Error>() -> E {
    E::custom("a driveline's parameters serialize as a struct")
}

macro_rules! not_a_struct {
    ($($name:ident($($arg:ty),*) -> $ret:ty;)*) => {
        $(fn $name(self, $(_: $arg),*) -> Result<$ret, S::Error> {
            Err(not_a_struct())
        })*
    };
}

impl<S: Serializer> Serializer for KindFirst<S> {
    type Ok = S::Ok;
    type Error = S::Error;
    type SerializeSeq = Impossible<S::Ok, S::Error>;
    type SerializeTuple = Impossible<S::Ok, S::Error>;
    type SerializeTupleStruct = Impossible<S::Ok, S::Error>;
    type SerializeTupleVariant = Impossible<S::Ok, S::Error>;
    type SerializeMap = Impossible<S::Ok, S::Error>;
    type SerializeStruct = KindFirstStruct<S::SerializeStruct>;
    type SerializeStructVariant = Impossible<S::Ok, S::Error>;

    fn serialize_struct(
        self,
        _: &'static str,
        len: usize,
    ) -> Result<Self::SerializeStruct, S::Error> {
        let mut s = self.inner.serialize_struct("DrivelineSpec", len + 1)?;
        s.serialize_field(TAG, &self.kind)?;
        Ok(KindFirstStruct(s))
    }

    not_a_struct! {
        serialize_bool(bool) -> S::Ok;
        serialize_i8(i8) -> S::Ok;
        serialize_i16(i16) -> S::Ok;
        serialize_i32(i32) -> S::Ok;
        serialize_i64(i64) -> S::Ok;
        serialize_u8(u8) -> S::Ok;
        serialize_u16(u16) -> S::Ok;
        serialize_u32(u32) -> S::Ok;
        serialize_u64(u64) -> S::Ok;
        serialize_f32(f32) -> S::Ok;
        serialize_f64(f64) -> S::Ok;
        serialize_char(char) -> S::Ok;
        serialize_str(&str) -> S::Ok;
        serialize_bytes(&[u8]) -> S::Ok;
        serialize_none() -> S::Ok;
        serialize_unit() -> S::Ok;
        serialize_unit_struct(&'static str) -> S::Ok;
        serialize_unit_variant(&'static str, u32, &'static str) -> S::Ok;
        serialize_seq(Option<usize>) -> Self::SerializeSeq;
        serialize_tuple(usize) -> Self::SerializeTuple;
        serialize_tuple_struct(&'static str, usize) -> Self::SerializeTupleStruct;
        serialize_tuple_variant(&'static str, u32, &'static str, usize) -> Self::SerializeTupleVariant;
        serialize_map(Option<usize>) -> Self::SerializeMap;
        serialize_struct_variant(&'static str, u32, &'static str, usize) -> Self::SerializeStructVariant;
    }

    fn serialize_some<T: ?Sized + Serialize>(self, _: &T) -> Result<S::Ok, S::Error> {
        Err(not_a_struct())
    }
    fn serialize_newtype_struct<T: ?Sized + Serialize>(
        self,
        _: &'static str,
        _: &T,
    ) -> Result<S::Ok, S::Error> {
        Err(not_a_struct())
    }
    fn serialize_newtype_variant<T: ?Sized + Serialize>(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: &T,
    ) -> Result<S::Ok, S::Error> {
        Err(not_a_struct())
    }
}
