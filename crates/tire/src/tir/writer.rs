//! The writer: coefficients back into a property file that the reader reads back exactly.

use std::fmt::Write as _;

use super::super::coefficients::{MfCoefficients, TireSide};
use super::fields::{FIELDS, OPTIONAL_FIELDS};

impl MfCoefficients {
    /// Writes the coefficients as a property file that [`Self::from_tir_str`] reads back
    /// exactly (numbers are printed in Rust's shortest round-trip form).
    ///
    /// A set read from a RIGHT file is written back as that RIGHT file: mirrored again, with
    /// `TYRESIDE = 'RIGHT'`.
    pub fn to_tir_string(&self) -> String {
        let mut copy = self.clone();
        if copy.tire_side == TireSide::Right {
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
                let side = match copy.tire_side {
                    TireSide::Left => "LEFT",
                    TireSide::Right => "RIGHT",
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
