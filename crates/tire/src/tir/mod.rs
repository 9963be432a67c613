//! Reader (and writer) for MF-Tyre / PAC2002 tire property files (`.tir`).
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
//!
//! # The reader's parts
//!
//! `parse` is the lexer and section reader (text to the `KEY = value` entries, read back as
//! checked numbers), `model_keys` what the `[MODEL]` keys say (version, side), `units` the
//! `[UNITS]` conversions to SI, `fields` the mapping of keys onto [`MfCoefficients`], `probe` the
//! check that the coefficients give finite forces, `writer` the writer, `error` the errors.

mod error;
mod fields;
mod model_keys;
mod parse;
mod probe;
mod units;
mod writer;

pub use error::TirError;

use std::path::Path;

use super::coefficients::{MfCoefficients, TireSide};
use fields::{FIELDS, Kind, OPTIONAL_FIELDS, zeroed};
use parse::Parsed;
use probe::{blame, non_finite_at};
use units::dimension;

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
        c.tire_side = parsed.side()?;
        if c.tire_side == TireSide::Right {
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
}

#[cfg(test)]
mod tests {
    use super::*;

    const SHIPPED: &str = include_str!("../../../../assets/tires/pac2002_205_60R15.tir");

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
