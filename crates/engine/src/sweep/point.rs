//! One point of a design sweep: its stable index, the values of the swept parameters, the scene
//! they make and a hash of that scene.

use serde::{Deserialize, Serialize};

use crate::scene::Scene;

/// The value a swept parameter takes at one point: a number, or a text (a tire file, a driveline
/// kind, a surface name).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum ParameterValue {
    /// A number, in the unit of the scene field it sets.
    Number(f64),
    /// A text value.
    Text(String),
}

impl std::fmt::Display for ParameterValue {
    /// Numbers print in Rust's shortest round-trip form, so a CSV cell reads back to the same
    /// `f64` bit for bit.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ParameterValue::Number(x) => write!(f, "{x}"),
            ParameterValue::Text(s) => f.write_str(s),
        }
    }
}

/// One expanded point of a plan.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepPoint {
    /// Its place in the expanded plan, from 0; stable for a given plan file.
    pub index: usize,
    /// The swept parameters' scene paths and values, in the plan's parameter order.
    pub values: Vec<(String, ParameterValue)>,
    /// The scene the point runs: the plan's base with the values set.
    pub scene: Scene,
    /// [`scene_hash`] of `scene`.
    pub hash: String,
}

/// A 64-bit FNV-1a hash (Fowler, Noll and Vo; the IETF draft "The FNV Non-Cryptographic Hash
/// Algorithm") of the scene's canonical RON text, as 16 hex digits: equal scenes hash equal on
/// every machine and run, so a point can be recognised in a resumed or merged sweep. Not a
/// cryptographic hash: it detects mix-ups, not tampering.
pub fn scene_hash(scene: &Scene) -> String {
    let text = ron::to_string(scene).expect("a scene always serializes");
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in text.bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("{h:016x}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_hash_sees_every_field_and_nothing_else() {
        let a = Scene::default();
        let mut b = Scene::default();
        assert_eq!(scene_hash(&a), scene_hash(&b));
        b.vehicle.mass_kg += 1e-9;
        assert_ne!(scene_hash(&a), scene_hash(&b));
        assert_eq!(scene_hash(&a).len(), 16);
    }

    #[test]
    fn numbers_print_so_they_read_back_bit_for_bit() {
        for x in [0.1, 1.0 / 3.0, 1.35, -2.0e-7, 7200.0] {
            let s = ParameterValue::Number(x).to_string();
            assert_eq!(s.parse::<f64>().unwrap().to_bits(), x.to_bits(), "{s}");
        }
    }
}
