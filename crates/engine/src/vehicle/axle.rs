//! The axles' own data: what differs between front and rear ([`AxleParams`]), which axle
//! ([`Axle`]), and the rule that joins an axle's own values with the ones the vehicle gives for
//! both.
//!
//! The rule (docs/vehicles.md, "Per-axle data"): a value the vehicle gives once (`track_m`,
//! `suspension.spring_npm`, `suspension.damper_nspm`, `tire_vertical_stiffness_npm`) applies to
//! both axles; an axle's own value of it (`front: (track_m: 1.52)`) overrides it for that axle
//! only. What only an axle has (anti-roll bar, roll centre, roll camber, static camber, toe,
//! unsprung mass) takes, when that axle's `(...)` leaves it out, that axle's documented default:
//! [`AxleParams::front_default`] for `front`, [`AxleParams::rear_default`] for `rear`.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Deserializer, Serialize};

use super::params::{SuspensionParams, VehicleParams};

/// One of the car's two axles.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Axle {
    /// The front (steered) axle: corners fl, fr.
    Front,
    /// The rear (driven) axle: corners rl (W1), rr (W2).
    Rear,
}

impl Axle {
    /// Both axles, front first.
    pub const BOTH: [Axle; 2] = [Axle::Front, Axle::Rear];

    /// The axle of a corner that is (`true`) or is not a front one.
    pub fn of(is_front: bool) -> Self {
        if is_front { Axle::Front } else { Axle::Rear }
    }

    /// Its name as a scene writes it: `front`, `rear`.
    pub fn name(self) -> &'static str {
        match self {
            Axle::Front => "front",
            Axle::Rear => "rear",
        }
    }
}

impl fmt::Display for Axle {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Axle {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "front" => Ok(Axle::Front),
            "rear" => Ok(Axle::Rear),
            _ => Err(format!("unknown axle `{s}` (allowed: front, rear)")),
        }
    }
}

/// Declares [`AxleParams`] and, with the same fields, the form the scene's `rear: (...)` is read
/// in (whose left-out fields take the rear's defaults): one field list for both.
macro_rules! axle_params {
    ($(#[$attr:meta])* pub struct AxleParams { $($(#[$fattr:meta])* pub $field:ident: $ty:ty,)* }) => {
        $(#[$attr])*
        #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
        #[serde(default, deny_unknown_fields)]
        pub struct AxleParams {
            $($(#[$fattr])* pub $field: $ty,)*
        }

        /// The rear axle as read: a field left out is the rear's default. (Named as the public
        /// type, so an error message that names the struct names the same one.)
        mod rear {
            use super::*;

            #[derive(Deserialize)]
            #[serde(default = "rear_default", deny_unknown_fields)]
            pub(super) struct AxleParams {
                $($(#[$fattr])* pub(super) $field: $ty,)*
            }

            fn rear_default() -> AxleParams {
                let d = super::AxleParams::rear_default();
                AxleParams { $($field: d.$field,)* }
            }

            impl From<AxleParams> for super::AxleParams {
                fn from(r: AxleParams) -> Self {
                    Self { $($field: r.$field,)* }
                }
            }
        }
    };
}

axle_params! {
    /// What differs between the axles: the anti-roll bar, the roll centre, the camber change with
    /// roll, static camber and toe and the unsprung mass, and where an axle differs from the
    /// vehicle's shared values, its own track, spring, damper and tire radial stiffness (the
    /// simple "roll centre and roll stiffness" suspension of handling models: Milliken and
    /// Milliken, *Race Car Vehicle Dynamics*, SAE 1995, ch. 16-18; Gillespie ch. 7-8; the same
    /// level as CarSim's and Chrono::Vehicle's simpler suspensions).
    ///
    /// How they enter (see `vehicle::suspension`): the bar adds `anti_roll_bar_npm * (z_this -
    /// z_other)` to a wheel's strut force (z = compression), so an axle's roll stiffness is
    /// `track^2 (spring_npm / 2 + anti_roll_bar_npm)` (N m/rad, with this axle's track and
    /// spring); a wheel's lateral force reaches the body along the line from its contact patch to
    /// the roll centre, so that part of the load transfer goes through the links (geometric) and
    /// only the moment about the roll axis rolls the body (elastic); the wheel's inclination to
    /// the ground follows the body roll by `roll_camber`.
    ///
    /// The optional fields are left out of a written scene when unset, so scenes and replays
    /// without them read and write as before.
    pub struct AxleParams {
        /// Anti-roll bar rate at the wheel, N per m of left/right compression difference (front
        /// 10 kN/m, rear 0: with the springs that is 70 % of the roll stiffness at the front, the
        /// top of the 55-70 % of front-engine saloons tuned to understeer: Milliken ch. 18;
        /// calibrated within that range together with the CG, see README, "Calibration").
        pub anti_roll_bar_npm: f64,
        /// Roll centre height above the ground (front choice 0.08 m, a MacPherson strut, range
        /// about 0.03-0.15 m; rear 0.12 m, a multi-link axle, range about 0.05-0.20 m: Reimpell,
        /// Stoll and Betzler, *The Automotive Chassis*, 2nd ed., 2001, sec. 3.5; Milliken ch. 17).
        pub roll_centre_height_m: f64,
        /// Roll camber: the change of the wheel's inclination to the ground per unit of body
        /// roll, in the direction the body rolls (1 = the wheel leans with the body, 0 = it stays
        /// upright as on a beam axle). Front choice 0.8 (a MacPherson strut recovers little
        /// camber), rear 0.6; independent passenger-car suspensions lie at about 0.5-0.9
        /// (Gillespie ch. 8, "roll camber").
        pub roll_camber: f64,
        /// Static camber (deg, negative = the wheel top leans in, SAE usage; choice -0.5 front,
        /// -1.0 rear; range about -2.0 to 0 for road cars: Reimpell sec. 3.4).
        pub static_camber_deg: f64,
        /// Unsprung mass per corner: wheel, tire, brake, hub and part of the links (front choice
        /// 40 kg, rear 45 kg; mid-size saloons carry about 30-55 kg per corner: Gillespie ch. 5).
        /// Its weight reaches the tire without passing the spring; the rapier body carries the
        /// whole mass, since the wheels move with it in the ground plane.
        pub unsprung_mass_kg: f64,
        /// Static toe angle of each wheel of the axle (deg; default 0). Positive is TOE-IN, the
        /// wheel's front pointing towards the car's centre line (ISO 8855 and SAE J670 name it
        /// so): in the ISO 8855 body frame (z up, a positive steer turns left) it turns the left
        /// wheel by `-toe` and the right one by `+toe` on top of its steer angle, so toe-in
        /// cancels across the axle in a straight line. Road cars are aligned within about
        /// -0.2..+0.3 deg per wheel (Reimpell, Stoll and Betzler, ch. 3, "toe-in"); allowed
        /// -2..=2 deg, room for a study of a misaligned axle.
        #[serde(skip_serializing_if = "is_zero")]
        pub toe_deg: f64,
        /// This axle's track (m), where it differs from `vehicle.track_m` (None: that one).
        /// Production cars differ by a few cm front to rear. Same range as `vehicle.track_m`.
        #[serde(skip_serializing_if = "Option::is_none")]
        pub track_m: Option<f64>,
        /// This axle's spring rate at the wheel (N/m), where it differs from
        /// `vehicle.suspension.spring_npm` (None: that one). Same range.
        #[serde(skip_serializing_if = "Option::is_none")]
        pub spring_npm: Option<f64>,
        /// This axle's damper rate at the wheel (N s/m), where it differs from
        /// `vehicle.suspension.damper_nspm` (None: that one). Same range.
        #[serde(skip_serializing_if = "Option::is_none")]
        pub damper_nspm: Option<f64>,
        /// This axle's tire radial stiffness (N/m), where it differs from
        /// `vehicle.tire_vertical_stiffness_npm` (None: that one; a tire file's own
        /// `VERTICAL_STIFFNESS` takes the place of both). Same range.
        #[serde(skip_serializing_if = "Option::is_none")]
        pub tire_vertical_stiffness_npm: Option<f64>,
    }
}

fn is_zero(x: &f64) -> bool {
    *x == 0.0
}

/// Reads the scene's `rear: (...)`: a field left out is the rear's default (module docs).
pub(super) fn rear_axle<'de, D: Deserializer<'de>>(d: D) -> Result<AxleParams, D::Error> {
    rear::AxleParams::deserialize(d).map(Into::into)
}

impl AxleParams {
    /// The front axle's choices (see the field docs).
    pub fn front_default() -> Self {
        Self {
            anti_roll_bar_npm: 10_000.0,
            roll_centre_height_m: 0.08,
            roll_camber: 0.8,
            static_camber_deg: -0.5,
            unsprung_mass_kg: 40.0,
            toe_deg: 0.0,
            track_m: None,
            spring_npm: None,
            damper_nspm: None,
            tire_vertical_stiffness_npm: None,
        }
    }

    /// The rear axle's choices (see the field docs).
    pub fn rear_default() -> Self {
        Self {
            anti_roll_bar_npm: 0.0,
            roll_centre_height_m: 0.12,
            roll_camber: 0.6,
            static_camber_deg: -1.0,
            unsprung_mass_kg: 45.0,
            ..Self::front_default()
        }
    }
}

impl Default for AxleParams {
    /// The front axle's choices: the default of a `front: (...)` (the scene's `rear: (...)` is
    /// read with [`AxleParams::rear_default`]).
    fn default() -> Self {
        Self::front_default()
    }
}

impl VehicleParams {
    /// The parameters of one axle.
    pub fn axle(&self, axle: Axle) -> &AxleParams {
        match axle {
            Axle::Front => &self.front,
            Axle::Rear => &self.rear,
        }
    }

    /// The track of `axle` (m): its own, else the vehicle's `track_m`.
    pub fn track_of(&self, axle: Axle) -> f64 {
        self.axle(axle).track_m.unwrap_or(self.track_m)
    }

    /// The suspension of `axle`: the vehicle's, with the axle's own spring and damper rates where
    /// it gives them.
    pub fn suspension_of(&self, axle: Axle) -> SuspensionParams {
        let a = self.axle(axle);
        SuspensionParams {
            spring_npm: a.spring_npm.unwrap_or(self.suspension.spring_npm),
            damper_nspm: a.damper_nspm.unwrap_or(self.suspension.damper_nspm),
            ..self.suspension
        }
    }

    /// The tire radial stiffness of `axle` (N/m): its own, else the vehicle's.
    pub fn tire_vertical_stiffness_of(&self, axle: Axle) -> f64 {
        self.axle(axle)
            .tire_vertical_stiffness_npm
            .unwrap_or(self.tire_vertical_stiffness_npm)
    }

    /// The roll stiffness of `axle` from its springs and bar (N m/rad, the tire in series left
    /// out): `track^2 (spring / 2 + bar)` (see [`AxleParams`]).
    pub fn roll_stiffness_nm_per_rad(&self, axle: Axle) -> f64 {
        let t = self.track_of(axle);
        t * t * (self.suspension_of(axle).spring_npm / 2.0 + self.axle(axle).anti_roll_bar_npm)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The shared values apply to both axles until an axle gives its own.
    #[test]
    fn an_axle_value_overrides_the_shared_one_for_that_axle_only() {
        let mut v = VehicleParams::default();
        assert_eq!(v.track_of(Axle::Rear), v.track_m);
        assert_eq!(v.suspension_of(Axle::Front), v.suspension);
        v.rear.track_m = Some(1.5);
        v.rear.spring_npm = Some(20_000.0);
        assert_eq!(v.track_of(Axle::Rear), 1.5);
        assert_eq!(v.track_of(Axle::Front), v.track_m);
        assert_eq!(v.suspension_of(Axle::Rear).spring_npm, 20_000.0);
        assert_eq!(
            v.suspension_of(Axle::Rear).damper_nspm,
            v.suspension.damper_nspm
        );
        assert_eq!(
            v.suspension_of(Axle::Front).spring_npm,
            v.suspension.spring_npm
        );
    }

    #[test]
    fn an_axle_name_reads_back() {
        for a in Axle::BOTH {
            assert_eq!(a.name().parse::<Axle>(), Ok(a));
        }
        assert!(
            "middle"
                .parse::<Axle>()
                .unwrap_err()
                .contains("front, rear")
        );
    }
}
