//! The mapping of a property file's keys onto [`MfCoefficients`]: each key's section, whether it
//! is required, and the coefficient it fills.

use super::super::coefficients::MfCoefficients;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Kind {
    /// Must be present.
    Required,
    /// Missing means 0.
    Optional,
    /// A scaling factor: missing means 1.
    Scaling,
}

pub(super) struct Field {
    pub(super) section: &'static str,
    pub(super) key: &'static str,
    pub(super) kind: Kind,
    pub(super) slot: fn(&mut MfCoefficients) -> &mut f64,
}

macro_rules! fields {
    ($($section:literal $kind:ident $key:literal $field:ident;)*) => {
        pub(super) const FIELDS: &[Field] = &[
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
pub(super) struct OptionalField {
    pub(super) section: &'static str,
    pub(super) key: &'static str,
    pub(super) slot: fn(&mut MfCoefficients) -> &mut Option<f64>,
}

pub(super) const OPTIONAL_FIELDS: &[OptionalField] = &[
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

/// Every coefficient zero; the parser overwrites each field from the table, so nothing from
/// [`MfCoefficients::default`] can leak into a parsed file.
pub(super) fn zeroed() -> MfCoefficients {
    let mut c = MfCoefficients::default();
    for field in FIELDS {
        *(field.slot)(&mut c) = 0.0;
    }
    for field in OPTIONAL_FIELDS {
        *(field.slot)(&mut c) = None;
    }
    c
}

#[cfg(test)]
mod tests {
    use super::*;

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
}
