//! The `[UNITS]` section: the units each key may name and the conversion of the dimensional
//! values to SI.

use super::TirError;
use super::parse::{Parsed, string_value};

/// What a dimensional key is measured in; every key not listed in [`dimension`] is dimensionless.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Dimension {
    Length,
    Force,
    /// Force per length (`VERTICAL_STIFFNESS`).
    Stiffness,
    /// Length per time (`LONGVL`).
    Speed,
}

/// The dimension of each dimensional key this reader stores (see the module docs).
pub(super) fn dimension(key: &str) -> Option<Dimension> {
    match key {
        "UNLOADED_RADIUS" | "WIDTH" => Some(Dimension::Length),
        "FNOMIN" | "FZMIN" | "FZMAX" => Some(Dimension::Force),
        "VERTICAL_STIFFNESS" => Some(Dimension::Stiffness),
        "LONGVL" | "VXLOW" => Some(Dimension::Speed),
        _ => None,
    }
}

/// One unit a `[UNITS]` key may name: its spellings (upper case) and its size in SI,
/// `multiply / divide` (two numbers so that metric prefixes stay exact: a value in mm is
/// divided by 1000, not multiplied by the inexact 0.001).
pub(super) struct Unit {
    names: &'static [&'static str],
    multiply: f64,
    divide: f64,
}

/// A conversion to SI, `value * multiply / divide`: at SI units both are 1 and the value passes
/// unchanged, bit for bit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Scale {
    multiply: f64,
    divide: f64,
}

impl Scale {
    const ONE: Scale = Scale {
        multiply: 1.0,
        divide: 1.0,
    };

    /// This unit per `other` (N per mm, mm per s).
    fn per(self, other: Scale) -> Scale {
        Scale {
            multiply: self.multiply * other.divide,
            divide: self.divide * other.multiply,
        }
    }

    pub(super) fn to_si(self, value: f64) -> f64 {
        value * self.multiply / self.divide
    }
}

const fn unit(names: &'static [&'static str], multiply: f64, divide: f64) -> Unit {
    Unit {
        names,
        multiply,
        divide,
    }
}

/// Pound-force in newtons: 0.45359237 kg (the international pound) times standard gravity
/// 9.80665 m/s^2, both exact by definition.
const POUND_FORCE_N: f64 = 4.448_221_615_260_5;

/// The `[UNITS]` keys, with the units each may name. The spellings are those of MSC Adams
/// property files as Chrono's `ChPac02Tire::LoadSectionUnits` reads them, plus the full words.
/// `ANGLE` takes radians only (see the module docs); `MASS` and `PRESSURE` are checked but no
/// value read here has them.
pub(super) const UNIT_KEYS: &[(&str, &[Unit])] = &[
    (
        "LENGTH",
        &[
            unit(&["METER", "METRE", "M"], 1.0, 1.0),
            unit(&["MM", "MILLIMETER", "MILLIMETRE"], 1.0, 1000.0),
            unit(&["CM", "CENTIMETER", "CENTIMETRE"], 1.0, 100.0),
            unit(&["KM", "KILOMETER", "KILOMETRE"], 1000.0, 1.0),
            unit(&["IN", "INCH"], 0.0254, 1.0),
            unit(&["FOOT", "FT"], 0.3048, 1.0),
            unit(&["MILE"], 1609.344, 1.0),
        ],
    ),
    (
        "FORCE",
        &[
            unit(&["NEWTON", "N"], 1.0, 1.0),
            unit(&["KNEWTON", "KN", "KILONEWTON", "KILO_NEWTON"], 1000.0, 1.0),
            unit(&["POUND_FORCE", "LBF"], POUND_FORCE_N, 1.0),
            unit(&["KPOUND_FORCE", "KIP"], POUND_FORCE_N * 1000.0, 1.0),
            unit(&["KG_FORCE", "KILOGRAM_FORCE", "KGF"], 9.80665, 1.0),
            unit(&["DYNE"], 1.0, 100_000.0),
            unit(&["OUNCE_FORCE"], POUND_FORCE_N, 16.0),
        ],
    ),
    ("ANGLE", &[unit(&["RADIAN", "RADIANS", "RAD"], 1.0, 1.0)]),
    (
        "MASS",
        &[
            unit(&["KG", "KILOGRAM"], 1.0, 1.0),
            unit(&["GRAM", "G"], 1.0, 1000.0),
            unit(&["POUND_MASS", "LBM"], 0.453_592_37, 1.0),
            unit(&["KPOUND_MASS"], 453.592_37, 1.0),
            unit(&["SLUG"], 14.593_902_937_206_364, 1.0),
            unit(&["OUNCE_MASS"], 0.453_592_37, 16.0),
        ],
    ),
    (
        "TIME",
        &[
            unit(&["SECOND", "SEC", "S"], 1.0, 1.0),
            unit(&["MILLISECOND", "MILLI", "MS"], 1.0, 1000.0),
            unit(&["MINUTE", "MIN"], 60.0, 1.0),
            unit(&["HOUR"], 3600.0, 1.0),
        ],
    ),
    (
        "PRESSURE",
        &[
            unit(&["PASCAL", "PA"], 1.0, 1.0),
            unit(&["KPASCAL", "KPA"], 1000.0, 1.0),
            unit(&["BAR"], 100_000.0, 1.0),
            unit(&["PSI"], POUND_FORCE_N, 0.0254 * 0.0254),
        ],
    ),
];

impl Parsed<'_> {
    /// The SI size of the unit `[UNITS]` names for `quantity` (1 when not given).
    fn unit_factor(&self, quantity: &str) -> Result<Scale, TirError> {
        let (_, units) = UNIT_KEYS
            .iter()
            .find(|(k, _)| *k == quantity)
            .expect("a [UNITS] key");
        let Some(entry) = self.units.get(quantity) else {
            return Ok(Scale::ONE);
        };
        let name = string_value(entry.value).to_ascii_uppercase();
        match units.iter().find(|u| u.names.contains(&name.as_str())) {
            Some(u) => Ok(Scale {
                multiply: u.multiply,
                divide: u.divide,
            }),
            None => {
                let allowed = units
                    .iter()
                    .flat_map(|u| u.names.iter())
                    .map(|n| format!("'{}'", n.to_ascii_lowercase()))
                    .collect::<Vec<_>>()
                    .join(", ");
                let reason = if quantity == "ANGLE" {
                    "only radians are read: the angle coefficients are per radian"
                } else {
                    "a unit this reader does not convert"
                };
                Err(self.unsupported(quantity, entry, reason, allowed))
            }
        }
    }

    /// The conversion from the file's units to SI for each dimension, every unit key checked.
    pub(super) fn si_scales(&self) -> Result<impl Fn(Dimension) -> Scale + use<>, TirError> {
        for (quantity, _) in UNIT_KEYS {
            self.unit_factor(quantity)?;
        }
        let length = self.unit_factor("LENGTH")?;
        let force = self.unit_factor("FORCE")?;
        let time = self.unit_factor("TIME")?;
        Ok(move |d| match d {
            Dimension::Length => length,
            Dimension::Force => force,
            Dimension::Stiffness => force.per(length),
            Dimension::Speed => length.per(time),
        })
    }
}
