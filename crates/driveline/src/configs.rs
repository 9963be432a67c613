//! The twelve ways to connect the Ravigneaux set (the paper's Table 1) and their kinematic analysis.
//!
//! The assignments (which member is IN, W1, B1, B2) are the paper's definitions. Whether an
//! arrangement works as a TVD is DERIVED here from the lever: with every member's speed on one
//! straight line over its lever position x, braking member B pivots the lever about x_B, so the
//! speed ratio W1/IN becomes `rho_B = (x_W1 - x_B) / (x_IN - x_B)`. The brake makes W1 faster than IN
//! when `rho_B > 1` (B and W1 on opposite sides of IN), slower when `rho_B < 1`. An arrangement is a
//! TVD when its two brakes push W1 in opposite directions.

use super::gearsets::{Member, RavRatios};
use super::params::ParamError;

/// One connection arrangement of the Ravigneaux set.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RavConfig {
    /// Configuration number in the paper's Table 1 (1..=12).
    pub no: u8,
    /// Member driven by the input IN (tied to the differential carrier).
    pub input: Member,
    /// Member fixed to wheel W1's half-shaft.
    pub w1: Member,
    /// Member that brake B1 holds to the housing.
    pub b1: Member,
    /// Member that brake B2 holds to the housing.
    pub b2: Member,
}

use Member::{C, R, Sl, Ss};

/// The paper's Table 1: (IN, W1, B1, B2) for configurations 1..=12.
const TABLE1: [(Member, Member, Member, Member); 12] = [
    (R, C, Sl, Ss),
    (R, Sl, Ss, C),
    (R, Ss, C, Sl),
    (C, R, Sl, Ss),
    (C, Sl, R, Ss),
    (C, Ss, R, Sl),
    (Sl, R, C, Ss),
    (Sl, C, R, Ss),
    (Sl, Ss, R, C),
    (Ss, R, C, Sl),
    (Ss, C, R, Sl),
    (Ss, Sl, R, C),
];

impl RavConfig {
    /// Number of arrangements in the paper's Table 1.
    pub const COUNT: u8 = 12;

    /// Configuration `no` (1..=12) of the paper's Table 1; an error for any other number.
    pub fn table1(no: u8) -> Result<Self, ParamError> {
        let (input, w1, b1, b2) =
            *TABLE1.get(usize::from(no).wrapping_sub(1)).ok_or_else(|| {
                ParamError::new(
                    "configuration",
                    no,
                    "a configuration number 1..=12 of the paper's Table 1",
                )
            })?;
        Ok(Self {
            no,
            input,
            w1,
            b1,
            b2,
        })
    }

    /// All twelve configurations of Table 1, numbers 1..=12 in order.
    pub fn all() -> impl Iterator<Item = RavConfig> {
        (1..=Self::COUNT).map(|no| Self::table1(no).expect("1..=12 exist"))
    }

    /// Member held by brake `brake` (0 = B1, any other index = B2).
    pub fn brake_member(&self, brake: usize) -> Member {
        if brake == 0 { self.b1 } else { self.b2 }
    }
}

/// Which way a brake moves wheel W1 relative to the input when it slows its member.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum BrakeEffect {
    /// W1 turns faster than IN (`rho_B > 1`: B and W1 on opposite sides of IN on the lever).
    Faster,
    /// W1 turns slower than IN (`rho_B < 1`).
    Slower,
}

impl BrakeEffect {
    /// Word printed in the table and the JSON: "faster" or "slower".
    pub fn label(self) -> &'static str {
        match self {
            BrakeEffect::Faster => "faster",
            BrakeEffect::Slower => "slower",
        }
    }
}

/// The lever analysis of one brake of one arrangement.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BrakeAnalysis {
    /// Member the brake holds.
    pub member: Member,
    /// Lever position x_B of that member (dimensionless; carrier 0, ring 1).
    pub lever_position: f64,
    /// W1/IN speed ratio with this brake's member held still.
    pub locked_ratio: f64,
    /// Which way the brake moves W1 relative to IN, from `locked_ratio`.
    pub effect: BrakeEffect,
    /// Quasi-static torque moved to W1 (W1 torque minus W2 torque) per N m of brake torque, when the
    /// car drives straight forward (derived in `driveline::transfer`).
    pub torque_transfer: f64,
}

/// The lever analysis of one arrangement.
#[derive(Debug, Clone, PartialEq)]
pub struct ConfigAnalysis {
    /// The arrangement analysed.
    pub config: RavConfig,
    /// Lever position x_IN of the input member (dimensionless).
    pub input_position: f64,
    /// Lever position x_W1 of W1's member (dimensionless).
    pub w1_position: f64,
    /// Analyses of B1 and B2, in that order.
    pub brakes: [BrakeAnalysis; 2],
    /// Whether it works as a TVD: the two brakes have opposite effects on W1.
    pub feasible: bool,
}

impl ConfigAnalysis {
    /// One sentence on why the arrangement does or does not work as a TVD.
    pub fn reason(&self) -> String {
        let [b1, b2] = &self.brakes;
        if self.feasible {
            format!(
                "B1 ({}) makes W1 {} and B2 ({}) makes it {}: two opposite speed ratios",
                b1.member.long_name(),
                b1.effect.label(),
                b2.member.long_name(),
                b2.effect.label()
            )
        } else {
            format!(
                "both brakes make W1 {} than IN (B1 and B2 lie on the same side of IN on the lever)",
                b1.effect.label()
            )
        }
    }
}

/// Lever analysis of one arrangement for the given ratios.
pub fn analyse(config: RavConfig, ratios: &RavRatios) -> ConfigAnalysis {
    let x = |m| ratios.lever_position(m);
    let (x_in, x_w1) = (x(config.input), x(config.w1));
    let brake = |member: Member| {
        let x_b = x(member);
        let locked_ratio = (x_w1 - x_b) / (x_in - x_b);
        let effect = if locked_ratio > 1.0 {
            BrakeEffect::Faster
        } else {
            BrakeEffect::Slower
        };
        BrakeAnalysis {
            member,
            lever_position: x_b,
            locked_ratio,
            effect,
            torque_transfer: super::transfer::lever_brake_transfer(x_in, x_w1, x_b),
        }
    };
    let brakes = [brake(config.b1), brake(config.b2)];
    ConfigAnalysis {
        config,
        input_position: x_in,
        w1_position: x_w1,
        feasible: brakes[0].effect != brakes[1].effect,
        brakes,
    }
}

/// All twelve arrangements, analysed for the given ratios.
pub fn analyse_all(ratios: &RavRatios) -> Vec<ConfigAnalysis> {
    RavConfig::all().map(|c| analyse(c, ratios)).collect()
}

impl ConfigAnalysis {
    /// The JSON row of `tvdsim configs --json`.
    pub fn to_json(&self) -> serde_json::Value {
        let a = self;
        serde_json::json!({
        "no": a.config.no,
        "in": a.config.input.code(),
        "w1": a.config.w1.code(),
        "b1": a.config.b1.code(),
        "b2": a.config.b2.code(),
        "b1_effect": a.brakes[0].effect.label(),
        "b2_effect": a.brakes[1].effect.label(),
        "feasible": a.feasible,
        })
    }
}

/// The printed table, one row per arrangement, as the paper prints it plus the lever numbers.
pub fn format_table1(ratios: &RavRatios) -> String {
    let mut out = format!(
        "Ravigneaux connection arrangements (paper Table 1), i_sl = {}, i_ss = {}\n\
         lever positions: sl {:+.3}, c {:+.3}, r {:+.3}, ss {:+.3}\n\n",
        ratios.i_sl,
        ratios.i_ss,
        ratios.lever_position(Sl),
        ratios.lever_position(C),
        ratios.lever_position(R),
        ratios.lever_position(Ss)
    );
    out.push_str(&format!(
        "{:>3}  {:<9} {:<9} {:<9} {:<9} {:<24} {:<24} {}\n",
        "No.", "IN", "W1", "B1", "B2", "B1 on W1 (W1/IN, dT/Tb)", "B2 on W1 (W1/IN, dT/Tb)", "TVD?"
    ));
    for a in analyse_all(ratios) {
        let cell = |m: Member, x: f64| format!("{} ({:+.2})", m.code(), x);
        let effect = |b: &BrakeAnalysis| {
            format!(
                "{} ({:+.2}, {:+.2})",
                b.effect.label(),
                b.locked_ratio,
                b.torque_transfer
            )
        };
        out.push_str(&format!(
            "{:>3}  {:<9} {:<9} {:<9} {:<9} {:<24} {:<24} {}\n",
            a.config.no,
            cell(a.config.input, a.input_position),
            cell(a.config.w1, a.w1_position),
            cell(a.config.b1, a.brakes[0].lever_position),
            cell(a.config.b2, a.brakes[1].lever_position),
            effect(&a.brakes[0]),
            effect(&a.brakes[1]),
            if a.feasible { "yes" } else { "no" }
        ));
    }
    out.push_str(
        "\nfaster/slower: W1 relative to IN when the brake slows its member; W1/IN: the speed ratio \
         with that member held; dT/Tb: N m moved to W1 (T_W1 - T_W2) per N m of brake torque, \
         driving straight.\n",
    );
    out
}
