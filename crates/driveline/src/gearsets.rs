//! Gear sets as constraint rows: the Ravigneaux set (paper eqs. 1-5) and the simple planetary set
//! (Willis' equation), with their lever-diagram positions.

use std::fmt;

use super::network::{Constraint, ShaftId};
use super::params::ParamError;

/// The four external members of a Ravigneaux set.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Member {
    /// Ring gear.
    R,
    /// Carrier (holds both planet sets).
    C,
    /// Large sun (meshes with the long planets).
    Sl,
    /// Small sun (meshes with the short planets).
    Ss,
}

impl Member {
    /// The four members, in the order r, c, sl, ss.
    pub const ALL: [Member; 4] = [Member::R, Member::C, Member::Sl, Member::Ss];

    /// Short code as in the paper's Table 1: "r", "c", "sl", "ss".
    pub fn code(self) -> &'static str {
        match self {
            Member::R => "r",
            Member::C => "c",
            Member::Sl => "sl",
            Member::Ss => "ss",
        }
    }

    /// Name in words: "ring", "carrier", "large sun", "small sun".
    pub fn long_name(self) -> &'static str {
        match self {
            Member::R => "ring",
            Member::C => "carrier",
            Member::Sl => "large sun",
            Member::Ss => "small sun",
        }
    }
}

impl fmt::Display for Member {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.code())
    }
}

/// Ravigneaux ratios `i_sl = Z_r / Z_sl`, `i_ss = Z_r / Z_ss` (paper eqs. 3-5), validated so that
/// `i_ss > i_sl > 1`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RavRatios {
    /// Large-sun ratio `i_sl = Z_r / Z_sl` (paper eq. 4; dimensionless).
    pub i_sl: f64,
    /// Small-sun ratio `i_ss = Z_r / Z_ss` (paper eq. 3; dimensionless).
    pub i_ss: f64,
}

impl Default for RavRatios {
    fn default() -> Self {
        Self::PAPER
    }
}

impl RavRatios {
    /// The paper's design: R_r = 60 mm, R_sl = 40 mm, R_ss = 30 mm.
    pub const PAPER: RavRatios = RavRatios {
        i_sl: 1.5,
        i_ss: 2.0,
    };

    /// Checked ratios: an error unless both are finite and `i_ss > i_sl > 1` (paper eq. 5).
    pub fn new(i_sl: f64, i_ss: f64) -> Result<Self, ParamError> {
        for (name, v) in [("i_sl", i_sl), ("i_ss", i_ss)] {
            if !v.is_finite() {
                return Err(ParamError::new(name, v, "a finite number"));
            }
        }
        if i_sl <= 1.0 {
            return Err(ParamError::new(
                "i_sl",
                i_sl,
                "i_sl > 1 (paper eq. 5: i_ss > i_sl > 1)",
            ));
        }
        if i_ss <= i_sl {
            return Err(ParamError::new(
                "i_ss",
                i_ss,
                &format!("i_ss > i_sl = {i_sl} (paper eq. 5: i_ss > i_sl > 1)"),
            ));
        }
        Ok(Self { i_sl, i_ss })
    }

    /// Position of a member on the lever: carrier 0, ring 1, large sun -i_sl, small sun +i_ss.
    /// Every member's speed is `w_c + x (w_r - w_c)` (equations 1 and 2 rearranged).
    pub fn lever_position(&self, m: Member) -> f64 {
        match m {
            Member::C => 0.0,
            Member::R => 1.0,
            Member::Sl => -self.i_sl,
            Member::Ss => self.i_ss,
        }
    }

    /// Pitch radii (m) for a ring radius, `R_sl = R_r / i_sl`, `R_ss = R_r / i_ss`.
    pub fn radii_m(&self, ring_radius_m: f64) -> RavRadii {
        RavRadii {
            r: ring_radius_m,
            sl: ring_radius_m / self.i_sl,
            ss: ring_radius_m / self.i_ss,
        }
    }
}

/// Pitch radii of the Ravigneaux members (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RavRadii {
    /// Ring radius R_r (m).
    pub r: f64,
    /// Large-sun radius R_sl (m).
    pub sl: f64,
    /// Small-sun radius R_ss (m).
    pub ss: f64,
}

/// The two Ravigneaux constraint rows written with radii, exactly as in the paper's equation (7):
/// small-sun mesh `R_r w_r - R_ss w_ss + (R_ss - R_r) w_c = 0` (eq. 1 times -R_ss) and large-sun mesh
/// `-R_r w_r - R_sl w_sl + (R_sl + R_r) w_c = 0` (eq. 2 times -R_sl). Their multipliers are the mesh
/// forces F2 and F3 (N).
pub fn ravigneaux_constraints(
    radii: RavRadii,
    shaft_of: impl Fn(Member) -> ShaftId,
) -> [Constraint; 2] {
    let (r, c, sl, ss) = (
        shaft_of(Member::R),
        shaft_of(Member::C),
        shaft_of(Member::Sl),
        shaft_of(Member::Ss),
    );
    [
        Constraint::new(
            "rav small-sun mesh F2",
            vec![(r, radii.r), (ss, -radii.ss), (c, radii.ss - radii.r)],
        ),
        Constraint::new(
            "rav large-sun mesh F3",
            vec![(r, -radii.r), (sl, -radii.sl), (c, radii.sl + radii.r)],
        ),
    ]
}

/// Simple planetary set, Willis' equation with radii: `R_s w_s + R_r w_r - (R_s + R_r) w_c = 0`.
/// Multiplier: the sun-planet mesh force (N). Lever: carrier 0, ring 1, sun `-R_r / R_s`.
pub fn planetary_constraint(
    name: &str,
    sun_radius_m: f64,
    ring_radius_m: f64,
    sun: ShaftId,
    carrier: ShaftId,
    ring: ShaftId,
) -> Constraint {
    Constraint::new(
        name,
        vec![
            (sun, sun_radius_m),
            (ring, ring_radius_m),
            (carrier, -(sun_radius_m + ring_radius_m)),
        ],
    )
}
