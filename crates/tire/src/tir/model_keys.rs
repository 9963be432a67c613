//! What the `[MODEL]` keys say a file is: its Magic Formula version (`FITTYP`,
//! `PROPERTY_FILE_FORMAT`), refused when this model does not implement it, and its side
//! (`TYRESIDE`).

use super::super::coefficients::TireSide;
use super::TirError;
use super::parse::{Parsed, parse_number, string_value};

/// The `[MODEL]` keys that say what a file is.
pub(super) const MODEL_KEYS: &[&str] = &["FITTYP", "PROPERTY_FILE_FORMAT", "TYRESIDE"];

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

impl Parsed<'_> {
    /// Refuses a file of an MF version this model does not implement (module docs).
    pub(super) fn check_version(&self) -> Result<(), TirError> {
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

    /// The side the file describes (module docs).
    pub(super) fn side(&self) -> Result<TireSide, TirError> {
        let Some(entry) = self.entries.get("TYRESIDE") else {
            return Ok(TireSide::Left);
        };
        match string_value(entry.value).to_ascii_uppercase().as_str() {
            "LEFT" | "UNKNOWN" => Ok(TireSide::Left),
            "RIGHT" => Ok(TireSide::Right),
            _ => Err(self.unsupported("TYRESIDE", entry, "not a tire side", SIDE_ALLOWED)),
        }
    }
}
