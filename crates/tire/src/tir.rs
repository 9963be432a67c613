//! Reader (and writer) for MF-Tyre / PAC2002 tyre property files (`.tir`).
//!
//! The format: `[SECTION]` headers, `KEY = value` lines, comments from `$` or `!` to the end of
//! the line (outside quotes), quoted strings such as `'meter'`, numbers such as `1.2e-3` (the
//! Fortran form `1.2D-3` is accepted too). Table sections like `[SHAPE]` have lines without `=`;
//! those, and every key this module does not use, are ignored. Keys match case-insensitively and
//! wherever they appear, since files disagree about which section some keys belong in.
//!
//! Required keys are the ones without which the model is meaningless: `FNOMIN`,
//! `UNLOADED_RADIUS`, `PCX1`, `PDX1`, `PKX1`, `PCY1`, `PDY1`, `PKY1`, `PKY2`, `PTX1`, `PTY1`,
//! `PTY2`. A missing scaling factor (`L...`) means 1, any other missing coefficient 0 (the term
//! it belongs to vanishes), which is also how MF-Tyre treats absent coefficients.
//!
//! # Which files: `FITTYP` and `PROPERTY_FILE_FORMAT`
//!
//! The model is MF 5.2 (see [`super::magic_formula`]). In `[MODEL]`, `FITTYP = 6` is MF-Tyre 5.2,
//! `61` MF-Tyre 6.1 and `62` MF-Tyre 6.2 (Chrono, `ChPac02Tire.h`: "MFTire 5.2; 61 = 6.1;
//! 62 = 6.2"); `FITTYP = 5` is MF-Tyre 5.0 (TNO MF-Tool's export headers, e.g. Chrono's
//! `data/vehicle/feda/tires/*.tir`: "TIRE_VERSION: MF-TYRE 5.0", `FITTYP = 5`), which uses the
//! same coefficient names and is read with the 5.2 equations, as Chrono does. Read: `FITTYP` 5 or
//! 6 or none; `PROPERTY_FILE_FORMAT` `'PAC2002'` or `'MF_05'` (the two Chrono's PAC2002 reader
//! accepts) or none, and `'USER'` only together with `FITTYP` 5 or 6 (MF-Tyre 5.2 files exported
//! for Adams are `'USER'`, and so are the MF 6.x ones). MF 6.x files have the same key names but
//! other equations (pressure terms, a different cornering stiffness), so they are refused by
//! name rather than misread.
//!
//! # Units: `[UNITS]`
//!
//! `LENGTH`, `FORCE`, `ANGLE`, `MASS`, `TIME` (and `PRESSURE`) name the units of the dimensional
//! values; missing ones mean SI. The dimensional keys read here are converted to SI:
//! `UNLOADED_RADIUS`, `WIDTH` (length), `FNOMIN`, `FZMIN`, `FZMAX` (force),
//! `VERTICAL_STIFFNESS` (force / length) and `LONGVL` (length / time). The MF force coefficients
//! themselves are dimensionless: forces are normalised by Fz or Fz0, lengths (`PTX*`, `PTY*`) by
//! R0, and slip angle and camber enter in radians. Only radians are read for `ANGLE`: whether a
//! file in degrees also means its angle coefficients (`PHY1`, `PDY3`, `RBY3`, ...) per degree is
//! not something this reader can know, so it refuses the file instead of guessing. Unit names
//! match case-insensitively; the factors are exact (SI definitions of the inch, foot, mile, pound
//! and kilogram-force). A unit it does not know is an error naming it and the allowed names.
//!
//! # Side: `TYRESIDE`
//!
//! `'LEFT'` (or `'UNKNOWN'`, or no `TYRESIDE`) is read as it is; `'RIGHT'` is mirrored into the
//! left-tire frame the vehicle evaluates every tire in (see
//! [`MfCoefficients::mirror_side`]); anything else is an error.

use std::collections::HashMap;
use std::fmt::Write as _;
use std::path::Path;

use super::coefficients::{MfCoefficients, TyreSide};

/// A property file that cannot be used. Messages read `path:line: key KEY: ...`.
#[derive(Debug, thiserror::Error)]
pub enum TirError {
    /// The file could not be read.
    #[error("{path}: cannot read the file: {source}")]
    Io {
        /// The file's path as shown in messages.
        path: String,
        /// The underlying I/O error.
        #[source]
        source: std::io::Error,
    },
    /// A required key (see the module docs) is absent.
    #[error("{path}: missing required key {key}")]
    MissingKey {
        /// The file's path as shown in messages.
        path: String,
        /// The missing key, upper case.
        key: String,
    },
    /// A value does not parse as a number.
    #[error("{path}:{line}: key {key}: expected a number, found '{found}'")]
    NotANumber {
        /// The file's path as shown in messages.
        path: String,
        /// 1-based line number of the key.
        line: usize,
        /// The key, upper case.
        key: String,
        /// The value text as written (comment stripped).
        found: String,
    },
    /// A value parses but is infinite or NaN.
    #[error("{path}:{line}: key {key}: expected a finite number, found '{found}'")]
    NotFinite {
        /// The file's path as shown in messages.
        path: String,
        /// 1-based line number of the key.
        line: usize,
        /// The key, upper case.
        key: String,
        /// The value text as written (comment stripped).
        found: String,
    },
    /// A value the model divides by breaks its constraint (`FNOMIN`, `UNLOADED_RADIUS`, `LFZO`
    /// must be > 0; `PKY2`, `PTY2` must not be 0).
    #[error("{path}:{line}: key {key}: {requirement}, found {value}")]
    InvalidValue {
        /// The file's path as shown in messages.
        path: String,
        /// 1-based line number of the key.
        line: usize,
        /// The key, upper case.
        key: String,
        /// The value found.
        value: f64,
        /// The constraint in words, e.g. "must be > 0".
        requirement: &'static str,
    },
    /// A value the reader understands but does not take: an MF version it does not implement, a
    /// unit it does not convert, an unknown tire side.
    #[error("{path}:{line}: key {key}: {reason}: {found} (allowed: {allowed})")]
    Unsupported {
        /// The file's path as shown in messages.
        path: String,
        /// 1-based line number of the key.
        line: usize,
        /// The key, upper case.
        key: String,
        /// The value as written (comment stripped).
        found: String,
        /// Why it is refused, e.g. "MF-Tyre 6.1 is not implemented (this model is MF 5.2)".
        reason: &'static str,
        /// What the key may be.
        allowed: String,
    },
    /// The text has none of the keys an MF-Tyre property file must have.
    #[error(
        "{path}: not an MF-Tyre property file (.tir): none of its required keys (FNOMIN, \
         UNLOADED_RADIUS, PCX1, PDY1, ...) is there"
    )]
    NotATirFile {
        /// The file's path as shown in messages.
        path: String,
    },
    /// The values parse and are each finite, but together make the Magic Formula non-finite
    /// somewhere in the tire's operating range (e.g. `PKX3 = 4294967296`: `exp(PKX3 dfz)`
    /// overflows), which would put a NaN into the car's state at the first tick.
    #[error(
        "{path}:{line}: key {key}: {value} makes the Magic Formula non-finite ({at}; allowed: \
         coefficients whose forces are finite for loads of {lo} to {hi} x FNOMIN, slip ratios \
         -1 to 1, slip angles -0.5 to 0.5 rad and camber -0.1 to 0.1 rad)",
        lo = PROBE_LOAD_FACTORS[0],
        hi = PROBE_LOAD_FACTORS[PROBE_LOAD_FACTORS.len() - 1]
    )]
    NonFiniteModel {
        /// The file's path as shown in messages.
        path: String,
        /// 1-based line number of the key (0 when no single key is to blame).
        line: usize,
        /// The key whose neutral value (0, or 1 for a scaling factor) makes the forces finite
        /// again, upper case; `<coefficients>` when no single key does.
        key: String,
        /// The key's value.
        value: f64,
        /// Where the forces went non-finite, in words.
        at: String,
    },
    /// A key the model uses appears twice (which one was meant is unknowable).
    #[error("{path}:{line}: key {key} is defined again (first on line {first_line})")]
    DuplicateKey {
        /// The file's path as shown in messages.
        path: String,
        /// 1-based line number of the second definition.
        line: usize,
        /// The key, upper case.
        key: String,
        /// 1-based line number of the first definition.
        first_line: usize,
    },
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    /// Must be present.
    Required,
    /// Missing means 0.
    Optional,
    /// A scaling factor: missing means 1.
    Scaling,
}

struct Field {
    section: &'static str,
    key: &'static str,
    kind: Kind,
    slot: fn(&mut MfCoefficients) -> &mut f64,
}

macro_rules! fields {
    ($($section:literal $kind:ident $key:literal $field:ident;)*) => {
        const FIELDS: &[Field] = &[
            $(Field { section: $section, key: $key, kind: Kind::$kind, slot: |c| &mut c.$field },)*
        ];
    };
}

fields! {
    "DIMENSION" Required "UNLOADED_RADIUS" unloaded_radius_m;
    "VERTICAL" Required "FNOMIN" fnomin_n;
    "SCALING_COEFFICIENTS" Scaling "LFZO" lfzo;
    "SCALING_COEFFICIENTS" Scaling "LCX" lcx;
    "SCALING_COEFFICIENTS" Scaling "LMUX" lmux;
    "SCALING_COEFFICIENTS" Scaling "LEX" lex;
    "SCALING_COEFFICIENTS" Scaling "LKX" lkx;
    "SCALING_COEFFICIENTS" Scaling "LHX" lhx;
    "SCALING_COEFFICIENTS" Scaling "LVX" lvx;
    "SCALING_COEFFICIENTS" Scaling "LCY" lcy;
    "SCALING_COEFFICIENTS" Scaling "LMUY" lmuy;
    "SCALING_COEFFICIENTS" Scaling "LEY" ley;
    "SCALING_COEFFICIENTS" Scaling "LKY" lky;
    "SCALING_COEFFICIENTS" Scaling "LHY" lhy;
    "SCALING_COEFFICIENTS" Scaling "LVY" lvy;
    "SCALING_COEFFICIENTS" Scaling "LXAL" lxal;
    "SCALING_COEFFICIENTS" Scaling "LYKA" lyka;
    "SCALING_COEFFICIENTS" Scaling "LVYKA" lvyka;
    "SCALING_COEFFICIENTS" Scaling "LSGKP" lsgkp;
    "SCALING_COEFFICIENTS" Scaling "LSGAL" lsgal;
    "LONGITUDINAL_COEFFICIENTS" Required "PCX1" pcx1;
    "LONGITUDINAL_COEFFICIENTS" Required "PDX1" pdx1;
    "LONGITUDINAL_COEFFICIENTS" Optional "PDX2" pdx2;
    "LONGITUDINAL_COEFFICIENTS" Optional "PDX3" pdx3;
    "LONGITUDINAL_COEFFICIENTS" Optional "PEX1" pex1;
    "LONGITUDINAL_COEFFICIENTS" Optional "PEX2" pex2;
    "LONGITUDINAL_COEFFICIENTS" Optional "PEX3" pex3;
    "LONGITUDINAL_COEFFICIENTS" Optional "PEX4" pex4;
    "LONGITUDINAL_COEFFICIENTS" Required "PKX1" pkx1;
    "LONGITUDINAL_COEFFICIENTS" Optional "PKX2" pkx2;
    "LONGITUDINAL_COEFFICIENTS" Optional "PKX3" pkx3;
    "LONGITUDINAL_COEFFICIENTS" Optional "PHX1" phx1;
    "LONGITUDINAL_COEFFICIENTS" Optional "PHX2" phx2;
    "LONGITUDINAL_COEFFICIENTS" Optional "PVX1" pvx1;
    "LONGITUDINAL_COEFFICIENTS" Optional "PVX2" pvx2;
    "LONGITUDINAL_COEFFICIENTS" Optional "RBX1" rbx1;
    "LONGITUDINAL_COEFFICIENTS" Optional "RBX2" rbx2;
    "LONGITUDINAL_COEFFICIENTS" Optional "RCX1" rcx1;
    "LONGITUDINAL_COEFFICIENTS" Optional "REX1" rex1;
    "LONGITUDINAL_COEFFICIENTS" Optional "REX2" rex2;
    "LONGITUDINAL_COEFFICIENTS" Optional "RHX1" rhx1;
    "LONGITUDINAL_COEFFICIENTS" Required "PTX1" ptx1;
    "LONGITUDINAL_COEFFICIENTS" Optional "PTX2" ptx2;
    "LONGITUDINAL_COEFFICIENTS" Optional "PTX3" ptx3;
    "LATERAL_COEFFICIENTS" Required "PCY1" pcy1;
    "LATERAL_COEFFICIENTS" Required "PDY1" pdy1;
    "LATERAL_COEFFICIENTS" Optional "PDY2" pdy2;
    "LATERAL_COEFFICIENTS" Optional "PDY3" pdy3;
    "LATERAL_COEFFICIENTS" Optional "PEY1" pey1;
    "LATERAL_COEFFICIENTS" Optional "PEY2" pey2;
    "LATERAL_COEFFICIENTS" Optional "PEY3" pey3;
    "LATERAL_COEFFICIENTS" Optional "PEY4" pey4;
    "LATERAL_COEFFICIENTS" Required "PKY1" pky1;
    "LATERAL_COEFFICIENTS" Required "PKY2" pky2;
    "LATERAL_COEFFICIENTS" Optional "PKY3" pky3;
    "LATERAL_COEFFICIENTS" Optional "PHY1" phy1;
    "LATERAL_COEFFICIENTS" Optional "PHY2" phy2;
    "LATERAL_COEFFICIENTS" Optional "PHY3" phy3;
    "LATERAL_COEFFICIENTS" Optional "PVY1" pvy1;
    "LATERAL_COEFFICIENTS" Optional "PVY2" pvy2;
    "LATERAL_COEFFICIENTS" Optional "PVY3" pvy3;
    "LATERAL_COEFFICIENTS" Optional "PVY4" pvy4;
    "LATERAL_COEFFICIENTS" Optional "RBY1" rby1;
    "LATERAL_COEFFICIENTS" Optional "RBY2" rby2;
    "LATERAL_COEFFICIENTS" Optional "RBY3" rby3;
    "LATERAL_COEFFICIENTS" Optional "RCY1" rcy1;
    "LATERAL_COEFFICIENTS" Optional "REY1" rey1;
    "LATERAL_COEFFICIENTS" Optional "REY2" rey2;
    "LATERAL_COEFFICIENTS" Optional "RHY1" rhy1;
    "LATERAL_COEFFICIENTS" Optional "RHY2" rhy2;
    "LATERAL_COEFFICIENTS" Optional "RVY1" rvy1;
    "LATERAL_COEFFICIENTS" Optional "RVY2" rvy2;
    "LATERAL_COEFFICIENTS" Optional "RVY3" rvy3;
    "LATERAL_COEFFICIENTS" Optional "RVY4" rvy4;
    "LATERAL_COEFFICIENTS" Optional "RVY5" rvy5;
    "LATERAL_COEFFICIENTS" Optional "RVY6" rvy6;
    "LATERAL_COEFFICIENTS" Required "PTY1" pty1;
    "LATERAL_COEFFICIENTS" Required "PTY2" pty2;
}

/// Keys stored as `Option<f64>`: present or not, never required.
struct OptionalField {
    section: &'static str,
    key: &'static str,
    slot: fn(&mut MfCoefficients) -> &mut Option<f64>,
}

const OPTIONAL_FIELDS: &[OptionalField] = &[
    OptionalField {
        section: "MODEL",
        key: "LONGVL",
        slot: |c| &mut c.longvl_mps,
    },
    OptionalField {
        section: "MODEL",
        key: "VXLOW",
        slot: |c| &mut c.vxlow_mps,
    },
    OptionalField {
        section: "DIMENSION",
        key: "WIDTH",
        slot: |c| &mut c.width_m,
    },
    OptionalField {
        section: "VERTICAL",
        key: "VERTICAL_STIFFNESS",
        slot: |c| &mut c.vertical_stiffness_npm,
    },
    OptionalField {
        section: "VERTICAL_FORCE_RANGE",
        key: "FZMIN",
        slot: |c| &mut c.fzmin_n,
    },
    OptionalField {
        section: "VERTICAL_FORCE_RANGE",
        key: "FZMAX",
        slot: |c| &mut c.fzmax_n,
    },
];

/// What a dimensional key is measured in; every key not listed in [`dimension`] is dimensionless.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Dimension {
    Length,
    Force,
    /// Force per length (`VERTICAL_STIFFNESS`).
    Stiffness,
    /// Length per time (`LONGVL`).
    Speed,
}

/// The dimension of each dimensional key this reader stores (see the module docs).
fn dimension(key: &str) -> Option<Dimension> {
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
struct Unit {
    names: &'static [&'static str],
    multiply: f64,
    divide: f64,
}

/// A conversion to SI, `value * multiply / divide`: at SI units both are 1 and the value passes
/// unchanged, bit for bit.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Scale {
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

    fn to_si(self, value: f64) -> f64 {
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
const UNIT_KEYS: &[(&str, &[Unit])] = &[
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

/// The `[MODEL]` keys that say what a file is.
const MODEL_KEYS: &[&str] = &["FITTYP", "PROPERTY_FILE_FORMAT", "TYRESIDE"];

/// The MF versions by `FITTYP` (see the module docs): `(number, why it is refused)`, `None`
/// for the versions read.
const FITTYPS: &[(i64, Option<&str>)] = &[
    (5, None),
    (6, None),
    (
        61,
        Some("MF-Tyre 6.1 is not implemented (this model is MF 5.2)"),
    ),
    (
        62,
        Some("MF-Tyre 6.2 is not implemented (this model is MF 5.2)"),
    ),
];

const FITTYP_ALLOWED: &str = "5 (MF-Tyre 5.0) or 6 (MF-Tyre 5.2), or no FITTYP";
const FORMAT_ALLOWED: &str = "'PAC2002', 'MF_05', or 'USER' with FITTYP 5 or 6";
const SIDE_ALLOWED: &str = "'LEFT', 'RIGHT' or 'UNKNOWN' (read as LEFT)";

/// A value constraint beyond "finite": these quantities divide something.
struct Constraint {
    key: &'static str,
    holds: fn(f64) -> bool,
    requirement: &'static str,
}

const CONSTRAINTS: &[Constraint] = &[
    Constraint {
        key: "FNOMIN",
        holds: |x| x > 0.0,
        requirement: "must be > 0",
    },
    Constraint {
        key: "UNLOADED_RADIUS",
        holds: |x| x > 0.0,
        requirement: "must be > 0",
    },
    Constraint {
        key: "LFZO",
        holds: |x| x > 0.0,
        requirement: "must be > 0",
    },
    Constraint {
        key: "PKY2",
        holds: |x| x != 0.0,
        requirement: "must not be 0",
    },
    Constraint {
        key: "PTY2",
        holds: |x| x != 0.0,
        requirement: "must not be 0",
    },
];

/// One `KEY = value` line.
struct Entry<'a> {
    line: usize,
    value: &'a str,
}

/// Text before the first `$` or `!` that is not inside a quoted string.
fn strip_comment(line: &str) -> &str {
    let mut quote: Option<char> = None;
    for (i, ch) in line.char_indices() {
        match quote {
            Some(q) if ch == q => quote = None,
            Some(_) => {}
            None if ch == '\'' || ch == '"' => quote = Some(ch),
            None if ch == '$' || ch == '!' => return &line[..i],
            None => {}
        }
    }
    line
}

fn parse_number(text: &str) -> Option<f64> {
    text.parse::<f64>().ok().or_else(|| {
        // Fortran-style exponents (1.0D-3) still show up in files exported by older tools.
        let fortran = text.replace(['D', 'd'], "e");
        if fortran != text {
            fortran.parse::<f64>().ok()
        } else {
            None
        }
    })
}

struct Parsed<'a> {
    path: &'a str,
    entries: HashMap<String, Entry<'a>>,
    /// The `[UNITS]` keys, read only inside `[UNITS]` (`MASS` is also the tire's mass in MF 6.x
    /// `[INERTIA]` sections).
    units: HashMap<String, Entry<'a>>,
}

/// The text of a string value: the part inside its quotes, or the bare word.
fn string_value(value: &str) -> &str {
    let v = value.trim();
    for q in ['\'', '"'] {
        if let Some(inner) = v.strip_prefix(q).and_then(|r| r.strip_suffix(q)) {
            return inner.trim();
        }
    }
    v
}

impl<'a> Parsed<'a> {
    fn new(text: &'a str, path: &'a str) -> Result<Self, TirError> {
        let used: Vec<&str> = FIELDS
            .iter()
            .map(|f| f.key)
            .chain(OPTIONAL_FIELDS.iter().map(|f| f.key))
            .chain(MODEL_KEYS.iter().copied())
            .collect();
        let mut entries: HashMap<String, Entry<'a>> = HashMap::new();
        let mut units: HashMap<String, Entry<'a>> = HashMap::new();
        let mut section = String::new();
        for (index, raw) in text.lines().enumerate() {
            let line = strip_comment(raw).trim();
            // Coefficients are looked up wherever they are; the section only matters for
            // [UNITS]. Lines without '=' are table rows.
            if let Some(header) = line.strip_prefix('[') {
                section = header
                    .split(']')
                    .next()
                    .unwrap_or("")
                    .trim()
                    .to_ascii_uppercase();
                continue;
            }
            let Some((key, value)) = line.split_once('=') else {
                continue;
            };
            let key = key.trim().to_ascii_uppercase();
            let map = if section == "UNITS" {
                if !UNIT_KEYS.iter().any(|(k, _)| *k == key) {
                    continue;
                }
                &mut units
            } else if used.contains(&key.as_str()) {
                &mut entries
            } else {
                continue;
            };
            let entry = Entry {
                line: index + 1,
                value: value.trim(),
            };
            if let Some(first) = map.get(&key) {
                return Err(TirError::DuplicateKey {
                    path: path.to_owned(),
                    line: entry.line,
                    key,
                    first_line: first.line,
                });
            }
            map.insert(key, entry);
        }
        Ok(Self {
            path,
            entries,
            units,
        })
    }

    fn unsupported(
        &self,
        key: &str,
        entry: &Entry<'_>,
        reason: &'static str,
        allowed: impl Into<String>,
    ) -> TirError {
        TirError::Unsupported {
            path: self.path.to_owned(),
            line: entry.line,
            key: key.to_owned(),
            found: entry.value.to_owned(),
            reason,
            allowed: allowed.into(),
        }
    }

    /// Refuses a file of an MF version this model does not implement (module docs).
    fn check_version(&self) -> Result<(), TirError> {
        let mut fittyp_ok = false;
        if let Some(entry) = self.entries.get("FITTYP") {
            let number = parse_number(entry.value).filter(|x| x.fract() == 0.0);
            let known = number.and_then(|n| FITTYPS.iter().find(|(k, _)| *k as f64 == n));
            match known {
                Some((_, None)) => fittyp_ok = true,
                Some((_, Some(reason))) => {
                    return Err(self.unsupported("FITTYP", entry, reason, FITTYP_ALLOWED));
                }
                None => {
                    return Err(self.unsupported(
                        "FITTYP",
                        entry,
                        "not a Magic Formula version this reader knows",
                        FITTYP_ALLOWED,
                    ));
                }
            }
        }
        if let Some(entry) = self.entries.get("PROPERTY_FILE_FORMAT") {
            match string_value(entry.value).to_ascii_uppercase().as_str() {
                "PAC2002" | "MF_05" => {}
                "USER" if fittyp_ok => {}
                "USER" => {
                    return Err(self.unsupported(
                        "PROPERTY_FILE_FORMAT",
                        entry,
                        "'USER' without FITTYP 5 or 6 does not say which Magic Formula it is \
                         (MF-Tyre 6.x files are 'USER' too)",
                        FORMAT_ALLOWED,
                    ));
                }
                _ => {
                    return Err(self.unsupported(
                        "PROPERTY_FILE_FORMAT",
                        entry,
                        "not a file format of the MF 5.2 family",
                        FORMAT_ALLOWED,
                    ));
                }
            }
        }
        Ok(())
    }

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
    fn si_scales(&self) -> Result<impl Fn(Dimension) -> Scale + use<>, TirError> {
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

    /// The side the file describes (module docs).
    fn side(&self) -> Result<TyreSide, TirError> {
        let Some(entry) = self.entries.get("TYRESIDE") else {
            return Ok(TyreSide::Left);
        };
        match string_value(entry.value).to_ascii_uppercase().as_str() {
            "LEFT" | "UNKNOWN" => Ok(TyreSide::Left),
            "RIGHT" => Ok(TyreSide::Right),
            _ => Err(self.unsupported("TYRESIDE", entry, "not a tire side", SIDE_ALLOWED)),
        }
    }

    /// The number stored under `key`, with its line, or `None` when the key is absent.
    fn number(&self, key: &str) -> Result<Option<(f64, usize)>, TirError> {
        let Some(entry) = self.entries.get(key) else {
            return Ok(None);
        };
        let value = parse_number(entry.value).ok_or_else(|| TirError::NotANumber {
            path: self.path.to_owned(),
            line: entry.line,
            key: key.to_owned(),
            found: entry.value.to_owned(),
        })?;
        if !value.is_finite() {
            return Err(TirError::NotFinite {
                path: self.path.to_owned(),
                line: entry.line,
                key: key.to_owned(),
                found: entry.value.to_owned(),
            });
        }
        if let Some(constraint) = CONSTRAINTS.iter().find(|c| c.key == key)
            && !(constraint.holds)(value)
        {
            return Err(TirError::InvalidValue {
                path: self.path.to_owned(),
                line: entry.line,
                key: key.to_owned(),
                value,
                requirement: constraint.requirement,
            });
        }
        Ok(Some((value, entry.line)))
    }
}

/// The loads the Magic Formula is probed at when a file is read, as multiples of FNOMIN: a wheel
/// nearly off the ground to one carrying three times its nominal load (the outer wheels of a car
/// cornering at its limit carry about 1.5-2 times theirs: Milliken and Milliken, *Race Car
/// Vehicle Dynamics*, ch. 18).
const PROBE_LOAD_FACTORS: [f64; 5] = [0.05, 0.5, 1.0, 2.0, 3.0];
/// Slip ratios probed: locked to spinning at twice the road speed (the model's range, ch. 4 of
/// Pacejka, *Tyre and Vehicle Dynamics*).
const PROBE_KAPPAS: [f64; 5] = [-1.0, -0.1, 0.0, 0.05, 1.0];
/// Slip angles probed (rad), up to about 29 degrees, beyond a tire's peak.
const PROBE_ALPHAS_RAD: [f64; 5] = [-0.5, -0.05, 0.0, 0.1, 0.5];
/// Camber angles probed (rad), about 6 degrees each way (static camber plus roll camber).
const PROBE_GAMMAS_RAD: [f64; 3] = [-0.1, 0.0, 0.1];

/// The first probe point (in words) where the combined-slip forces of `c` are not finite.
fn non_finite_at(c: &MfCoefficients) -> Option<String> {
    for load in PROBE_LOAD_FACTORS {
        let fz_n = load * c.fnomin_n;
        for kappa in PROBE_KAPPAS {
            for alpha in PROBE_ALPHAS_RAD {
                for gamma in PROBE_GAMMAS_RAD {
                    let f = super::magic_formula::combined_forces(c, fz_n, kappa, alpha, gamma);
                    let values = [f.fx_n, f.fy_n, f.mu_x, f.mu_y, f.kx_n, f.ky_n_per_rad];
                    if values.iter().any(|v| !v.is_finite()) {
                        return Some(format!(
                            "Fx = {}, Fy = {} N at Fz = {fz_n} N, slip ratio {kappa}, slip angle \
                             {alpha} rad, camber {gamma} rad",
                            f.fx_n, f.fy_n
                        ));
                    }
                }
            }
        }
    }
    None
}

/// The error for coefficients whose forces are non-finite at `at`: names the first key (in the
/// file's table order) whose neutral value (0, or 1 for a scaling factor, or the built-in set's
/// for a required key) makes them finite everywhere.
fn blame(c: &MfCoefficients, parsed: &Parsed<'_>, path: &str, at: String) -> TirError {
    let builtin = MfCoefficients::default();
    for field in FIELDS {
        let mut trial = c.clone();
        let value = *(field.slot)(&mut trial);
        *(field.slot)(&mut trial) = match field.kind {
            Kind::Required => *(field.slot)(&mut builtin.clone()),
            Kind::Optional => 0.0,
            Kind::Scaling => 1.0,
        };
        if non_finite_at(&trial).is_none() {
            return TirError::NonFiniteModel {
                path: path.to_owned(),
                line: parsed.entries.get(field.key).map_or(0, |e| e.line),
                key: field.key.to_owned(),
                value,
                at,
            };
        }
    }
    TirError::NonFiniteModel {
        path: path.to_owned(),
        line: 0,
        key: "<coefficients>".to_owned(),
        value: f64::NAN,
        at,
    }
}

/// Every coefficient zero; the parser overwrites each field from the table, so nothing from
/// [`MfCoefficients::default`] can leak into a parsed file.
fn zeroed() -> MfCoefficients {
    let mut c = MfCoefficients::default();
    for field in FIELDS {
        *(field.slot)(&mut c) = 0.0;
    }
    for field in OPTIONAL_FIELDS {
        *(field.slot)(&mut c) = None;
    }
    c
}

impl MfCoefficients {
    /// Parses the text of a `.tir` file; `path_for_messages` only names the file in errors.
    pub fn from_tir_str(text: &str, path_for_messages: &str) -> Result<Self, TirError> {
        if text.len() > tvdsim_files::MAX_TEXT_BYTES {
            return Err(TirError::Io {
                path: path_for_messages.to_owned(),
                source: std::io::Error::new(
                    std::io::ErrorKind::InvalidData,
                    format!(
                        "the text is {} bytes; a .tir file may be at most {} bytes (1 MiB)",
                        text.len(),
                        tvdsim_files::MAX_TEXT_BYTES
                    ),
                ),
            });
        }
        let parsed = Parsed::new(text, path_for_messages)?;
        let required = FIELDS.iter().filter(|f| f.kind == Kind::Required);
        if required
            .clone()
            .all(|f| !parsed.entries.contains_key(f.key))
        {
            return Err(TirError::NotATirFile {
                path: path_for_messages.to_owned(),
            });
        }
        // The version first: the coefficients of another MF version mean something else.
        parsed.check_version()?;
        let si = parsed.si_scales()?;
        let to_si = |key: &str, value: f64| match dimension(key) {
            Some(d) => si(d).to_si(value),
            None => value,
        };
        let mut c = zeroed();
        for field in FIELDS {
            let value = match (parsed.number(field.key)?, field.kind) {
                (Some((value, _)), _) => to_si(field.key, value),
                (None, Kind::Required) => {
                    return Err(TirError::MissingKey {
                        path: path_for_messages.to_owned(),
                        key: field.key.to_owned(),
                    });
                }
                (None, Kind::Optional) => 0.0,
                (None, Kind::Scaling) => 1.0,
            };
            *(field.slot)(&mut c) = value;
        }
        for field in OPTIONAL_FIELDS {
            *(field.slot)(&mut c) = parsed
                .number(field.key)?
                .map(|(value, _)| to_si(field.key, value));
        }
        c.tyre_side = parsed.side()?;
        if c.tyre_side == TyreSide::Right {
            c.mirror_side();
        }
        if let Some(at) = non_finite_at(&c) {
            return Err(blame(&c, &parsed, path_for_messages, at));
        }
        Ok(c)
    }

    /// Reads and parses a `.tir` file.
    pub fn from_tir_file(path: impl AsRef<Path>) -> Result<Self, TirError> {
        let path = path.as_ref();
        let shown = path.display().to_string();
        let text = tvdsim_files::read_text(path).map_err(|source| TirError::Io {
            path: shown.clone(),
            source,
        })?;
        Self::from_tir_str(&text, &shown)
    }

    /// Writes the coefficients as a property file that [`Self::from_tir_str`] reads back
    /// exactly (numbers are printed in Rust's shortest round-trip form).
    ///
    /// A set read from a RIGHT file is written back as that RIGHT file: mirrored again, with
    /// `TYRESIDE = 'RIGHT'`.
    pub fn to_tir_string(&self) -> String {
        let mut copy = self.clone();
        if copy.tyre_side == TyreSide::Right {
            copy.mirror_side();
        }
        let mut out = String::new();
        out.push_str(
            "[MDI_HEADER]\nFILE_TYPE = 'tir'\nFILE_VERSION = 3.0\nFILE_FORMAT = 'ASCII'\n",
        );
        out.push_str("$ written by tvdsim: MF 5.2 force coefficients only\n");
        out.push_str("[UNITS]\nLENGTH = 'meter'\nFORCE = 'newton'\nANGLE = 'radians'\nMASS = 'kg'\nTIME = 'second'\n");
        let mut sections: Vec<&str> = Vec::new();
        for s in OPTIONAL_FIELDS
            .iter()
            .map(|f| f.section)
            .chain(FIELDS.iter().map(|f| f.section))
        {
            if !sections.contains(&s) {
                sections.push(s);
            }
        }
        for section in sections {
            let _ = writeln!(out, "[{section}]");
            if section == "MODEL" {
                let side = match copy.tyre_side {
                    TyreSide::Left => "LEFT",
                    TyreSide::Right => "RIGHT",
                };
                let _ = writeln!(out, "{:<24} = 'PAC2002'", "PROPERTY_FILE_FORMAT");
                let _ = writeln!(out, "{:<24} = 6", "FITTYP");
                let _ = writeln!(out, "{:<24} = '{side}'", "TYRESIDE");
            }
            for field in OPTIONAL_FIELDS.iter().filter(|f| f.section == section) {
                if let Some(value) = *(field.slot)(&mut copy) {
                    let _ = writeln!(out, "{:<24} = {value:?}", field.key);
                }
            }
            for field in FIELDS.iter().filter(|f| f.section == section) {
                let _ = writeln!(out, "{:<24} = {:?}", field.key, *(field.slot)(&mut copy));
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SHIPPED: &str = include_str!("../../../assets/tires/pac2002_205_60R15.tir");

    /// The shipped file with `key`'s line replaced by `replacement` (or removed when `None`);
    /// returns the text and the 1-based line number of the key.
    fn edited(key: &str, replacement: Option<&str>) -> (String, usize) {
        let mut line_no = 0;
        let mut out = Vec::new();
        for (i, line) in SHIPPED.lines().enumerate() {
            let is_key = line
                .split('=')
                .next()
                .map(|k| k.trim() == key)
                .unwrap_or(false);
            if is_key {
                line_no = i + 1;
                if let Some(r) = replacement {
                    out.push(r.to_owned());
                }
            } else {
                out.push(line.to_owned());
            }
        }
        assert!(line_no > 0, "{key} not in the shipped file");
        (out.join("\n"), line_no)
    }

    #[test]
    fn shipped_file_round_trips_through_the_writer() {
        let c = MfCoefficients::from_tir_str(SHIPPED, "shipped").unwrap();
        assert_eq!(c, MfCoefficients::default());
        let again = MfCoefficients::from_tir_str(&c.to_tir_string(), "written").unwrap();
        assert_eq!(again, c);
        // Every coefficient distinct, so a key wired to the wrong field would show.
        let mut odd = zeroed();
        for (i, field) in FIELDS.iter().enumerate() {
            *(field.slot)(&mut odd) = 0.5 + i as f64 * 1.25e-3;
        }
        odd.longvl_mps = Some(11.176);
        odd.vertical_stiffness_npm = Some(2.1e5);
        let back = MfCoefficients::from_tir_str(&odd.to_tir_string(), "odd").unwrap();
        assert_eq!(back, odd);
    }

    #[test]
    fn table_covers_every_coefficient_exactly_once() {
        // Each field of the struct has one entry: the f64 ones in FIELDS, the optional ones in
        // OPTIONAL_FIELDS, and the side.
        let json = serde_json::to_value(MfCoefficients::default()).unwrap();
        let fields = json.as_object().unwrap().len();
        assert_eq!(fields, FIELDS.len() + OPTIONAL_FIELDS.len() + 1);
        let mut c = MfCoefficients::default();
        let mut addresses: Vec<usize> = FIELDS
            .iter()
            .map(|f| (f.slot)(&mut c) as *mut f64 as usize)
            .collect();
        addresses.sort_unstable();
        addresses.dedup();
        assert_eq!(addresses.len(), FIELDS.len());
        let mut keys: Vec<&str> = FIELDS.iter().map(|f| f.key).collect();
        keys.sort_unstable();
        keys.dedup();
        assert_eq!(keys.len(), FIELDS.len());
    }

    #[test]
    fn loads_from_a_file() {
        let path = std::env::temp_dir().join(format!("tvdsim_tir_test_{}.tir", std::process::id()));
        std::fs::write(&path, SHIPPED).unwrap();
        let c = MfCoefficients::from_tir_file(&path);
        std::fs::remove_file(&path).unwrap();
        assert_eq!(c.unwrap(), MfCoefficients::default());
        let missing = MfCoefficients::from_tir_file("/nonexistent/tvdsim/x.tir").unwrap_err();
        assert!(matches!(missing, TirError::Io { .. }));
        assert!(
            missing
                .to_string()
                .starts_with("/nonexistent/tvdsim/x.tir: cannot read")
        );
    }

    #[test]
    fn syntax_comments_quotes_and_unknown_keys() {
        let text = "\
[MDI_HEADER]
FILE_TYPE = 'tir'   $ a quoted string
COMMENT = 'has $ and ! inside' ! comment
[SHAPE]
{radial width}
 1.0    0.0
[DIMENSION]
unloaded_radius = 0.3135  $ lower-case key
[VERTICAL]
FNOMIN = 4.85E3
[LONGITUDINAL_COEFFICIENTS]
PCX1 = 1.6411 ! bang comment
PDX1=1.1739
PDX2 = -1.6395D-1
PKX1 = 22.303
PTX1 = 2.3657
SOMETHING_NEW = not a number, but unused
[LATERAL_COEFFICIENTS]
PCY1 = 1.3507
PDY1 = 1.0489
PKY1 = -21.92
PKY2 = 2.0012
PTY1 = 2.1439
PTY2 = 1.9829
";
        let c = MfCoefficients::from_tir_str(text, "mini.tir").unwrap();
        assert_eq!(c.unloaded_radius_m, 0.3135);
        assert_eq!(c.fnomin_n, 4850.0);
        assert_eq!(c.pdx1, 1.1739);
        assert_eq!(c.pdx2, -0.16395);
        assert_eq!(c.pey1, 0.0); // absent coefficient
        assert_eq!(c.lmux, 1.0); // absent scaling factor
        assert_eq!(c.longvl_mps, None);
        assert_eq!(c.vertical_stiffness_npm, None);
    }

    #[test]
    fn missing_required_key_is_named() {
        let (text, _) = edited("PDX1", None);
        let err = MfCoefficients::from_tir_str(&text, "tires/x.tir").unwrap_err();
        assert!(matches!(&err, TirError::MissingKey { key, .. } if key == "PDX1"));
        assert_eq!(err.to_string(), "tires/x.tir: missing required key PDX1");
        // Optional keys may go missing.
        let (text, _) = edited("PEX3", None);
        assert_eq!(MfCoefficients::from_tir_str(&text, "x").unwrap().pex3, 0.0);
    }

    #[test]
    fn bad_number_names_file_line_and_key() {
        let (text, line) = edited("PDX1", Some("PDX1                     = abc   $ broken"));
        let err = MfCoefficients::from_tir_str(&text, "tires/x.tir").unwrap_err();
        assert_eq!(
            err.to_string(),
            format!("tires/x.tir:{line}: key PDX1: expected a number, found 'abc'")
        );
        assert!(matches!(err, TirError::NotANumber { line: l, .. } if l == line));
        let (text, _) = edited("PKY1", Some("PKY1 = '1.0'"));
        assert!(matches!(
            MfCoefficients::from_tir_str(&text, "x"),
            Err(TirError::NotANumber { .. })
        ));
    }

    #[test]
    fn non_finite_and_out_of_range_values_are_rejected() {
        for bad in ["inf", "NaN", "1e999", "-infinity"] {
            let (text, line) = edited("PCY1", Some(&format!("PCY1 = {bad}")));
            let err = MfCoefficients::from_tir_str(&text, "tires/x.tir").unwrap_err();
            assert!(
                matches!(&err, TirError::NotFinite { key, line: l, .. } if key == "PCY1" && *l == line),
                "{bad}"
            );
            assert!(
                err.to_string()
                    .contains(&format!("tires/x.tir:{line}: key PCY1"))
            );
        }
        for (key, bad) in [
            ("FNOMIN", "0"),
            ("FNOMIN", "-4000"),
            ("UNLOADED_RADIUS", "0.0"),
            ("PTY2", "0"),
        ] {
            let (text, line) = edited(key, Some(&format!("{key} = {bad}")));
            let err = MfCoefficients::from_tir_str(&text, "tires/x.tir").unwrap_err();
            assert!(
                matches!(&err, TirError::InvalidValue { key: k, line: l, .. } if k == key && *l == line),
                "{key}"
            );
            assert!(
                err.to_string()
                    .starts_with(&format!("tires/x.tir:{line}: key {key}: must")),
                "{err}"
            );
        }
    }

    #[test]
    fn duplicate_keys_are_rejected() {
        let text = format!("{SHIPPED}\n[EXTRA]\nPDX1 = 1.0\n");
        let err = MfCoefficients::from_tir_str(&text, "x.tir").unwrap_err();
        assert!(
            matches!(err, TirError::DuplicateKey { ref key, .. } if key == "PDX1"),
            "{err}"
        );
    }
}
