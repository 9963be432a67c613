//! The vehicle's own parameter checks: every number of [`VehicleParams`] (and its suspension and
//! axles) in the range the simulator supports, the limits of those ranges each with its source.
//! An error names the field below the vehicle (`mass_kg`, `front.anti_roll_bar_npm`); the scene's
//! validation puts it below `vehicle.` and at its line and column.

use super::axle::AxleParams;
use super::params::{SuspensionParams, VehicleParams};
use crate::driveline::{ParamError, non_negative, positive};

/// The heaviest vehicle a scene may be (kg): 60 t, above the 44 t a five-axle road train may
/// weigh in the EU (Directive 96/53/EC, Annex I, 2.2); the paper's car is 1200 kg.
pub const MAX_MASS_KG: f64 = 60_000.0;
/// The longest wheelbase (m): 10 m; a rigid vehicle may be 12 m long (96/53/EC, Annex I, 1.1).
pub const MAX_WHEELBASE_M: f64 = 10.0;
/// The widest track (m): 3 m; a vehicle may be 2.55 m wide (96/53/EC, Annex I, 1.2).
pub const MAX_TRACK_M: f64 = 3.0;
/// The largest wheel radius (m): 1 m; a 315/80R22.5 truck tire's is 0.54 m (ETRTO), a large
/// tractor's rear about 0.9 m.
pub const MAX_WHEEL_RADIUS_M: f64 = 1.0;
/// The largest wheel or powertrain inertia (kg m^2): 100; a truck wheel with its tire is about
/// 15 (m r^2 / 2 with 100 kg at 0.54 m), a passenger car's 0.3-1.
pub const MAX_SHAFT_INERTIA_KGM2: f64 = 100.0;
/// The largest static toe angle per wheel (deg), either sign: 2; road cars are aligned within
/// about -0.2..+0.3 deg per wheel (Reimpell, Stoll and Betzler, *The Automotive Chassis*, 2nd
/// ed., 2001, ch. 3, "toe-in"), so 2 deg is room for a study of a badly misaligned axle, short of
/// where a wheel would scrub at every speed.
pub const MAX_TOE_DEG: f64 = 2.0;
/// The largest body radius of gyration sqrt(I / m) (m): 10; a car's are 0.6-1.3 m (see
/// `VehicleParams::roll_inertia_kgm2`), a 12 m bus's yaw about 3.5 m (a uniform 12 m x 2.5 m
/// slab: sqrt((12^2 + 2.5^2) / 12)).
pub const MAX_GYRATION_RADIUS_M: f64 = 10.0;

/// `v` finite and `ok`, else the error for `field = v` with what is `allowed`.
pub(crate) fn range(field: &str, v: f64, ok: bool, allowed: &str) -> Result<(), ParamError> {
    if ok && v.is_finite() {
        Ok(())
    } else {
        Err(ParamError::new(field, v, allowed))
    }
}

/// A track (the vehicle's or an axle's own): 0 < value <= [`MAX_TRACK_M`].
fn track(name: &str, x: f64) -> Result<(), ParamError> {
    positive(name, x)?;
    range(
        name,
        x,
        x > 0.0 && x <= MAX_TRACK_M,
        &format!(
            "0 < value <= {MAX_TRACK_M} m (a road vehicle is at most 2.55 m wide: EU Directive \
             96/53/EC limits)"
        ),
    )
}

impl VehicleParams {
    /// Checks every number against the range the simulator supports (each bound with its source,
    /// see the limits of this module and the field docs); the first problem found, its field
    /// named below the vehicle (`mass_kg`, `suspension.travel_m`, `front.roll_camber`).
    pub fn validate(&self) -> Result<(), ParamError> {
        for (name, &x) in [
            field!(self.mass_kg),
            field!(self.wheelbase_m),
            field!(self.track_m),
            field!(self.wheel_radius_m),
            field!(self.wheel_inertia_kgm2),
            field!(self.powertrain_inertia_kgm2),
            field!(self.final_drive_ratio),
            field!(self.air_density_kgpm3),
            field!(self.frontal_area_m2),
            field!(self.cg_height_m),
            field!(self.roll_inertia_kgm2),
            field!(self.pitch_inertia_kgm2),
            field!(self.yaw_inertia_kgm2),
            field!(self.speed_gain_nm_per_mps),
            field!(self.max_drive_torque_nm),
        ] {
            positive(name, x)?;
        }
        // The upper limits: a road vehicle's size, not a car's (so a study may go well past the
        // paper's car), and short of where the numbers stop meaning a vehicle.
        for ((name, &x), max, unit, why) in [
            (
                field!(self.mass_kg),
                MAX_MASS_KG,
                "kg",
                "a loaded 44 t road train and more",
            ),
            (
                field!(self.wheelbase_m),
                MAX_WHEELBASE_M,
                "m",
                "a rigid vehicle is at most 12 m long",
            ),
            (
                field!(self.wheel_radius_m),
                MAX_WHEEL_RADIUS_M,
                "m",
                "a truck tire's is about 0.55 m",
            ),
            (
                field!(self.wheel_inertia_kgm2),
                MAX_SHAFT_INERTIA_KGM2,
                "kg m^2",
                "a truck wheel's is about 15 kg m^2",
            ),
            (
                field!(self.powertrain_inertia_kgm2),
                MAX_SHAFT_INERTIA_KGM2,
                "kg m^2",
                "a truck engine's is a few kg m^2",
            ),
        ] {
            range(
                name,
                x,
                x <= max,
                &format!("0 < value <= {max} {unit} ({why}: EU Directive 96/53/EC limits)"),
            )?;
        }
        let (name, &x) = field!(self.track_m);
        track(name, x)?;
        for (name, &x) in [
            field!(self.roll_inertia_kgm2),
            field!(self.pitch_inertia_kgm2),
            field!(self.yaw_inertia_kgm2),
        ] {
            let k = (x / self.mass_kg).sqrt();
            range(
                name,
                x,
                k <= MAX_GYRATION_RADIUS_M,
                &format!(
                    "0 < value <= mass_kg x {MAX_GYRATION_RADIUS_M}^2 = {:.0} kg m^2: a radius of \
                     gyration sqrt(I / m) of at most {MAX_GYRATION_RADIUS_M} m (here {k:.1} m; a \
                     car's are 0.6-1.3 m, a 12 m bus's yaw about 3.5 m)",
                    self.mass_kg * MAX_GYRATION_RADIUS_M * MAX_GYRATION_RADIUS_M
                ),
            )?;
        }
        for (name, &x) in [
            field!(self.rolling_resistance),
            field!(self.drag_coefficient),
        ] {
            non_negative(name, x)?;
        }
        let (name, &x) = field!(self.cg_to_front_axle_m);
        range(
            name,
            x,
            x > 0.0 && x < self.wheelbase_m,
            &format!(
                "0 < cg_to_front_axle_m < wheelbase_m = {}",
                self.wheelbase_m
            ),
        )?;
        let (name, suspension) = field!(self.suspension);
        suspension.validate().map_err(|e| e.under(name))?;
        let (name, &x) = field!(self.tire_vertical_stiffness_npm);
        positive(name, x)?;
        for (name, axle) in [field!(self.front), field!(self.rear)] {
            self.check_axle(axle).map_err(|e| e.under(name))?;
        }
        let (name, &x) = field!(self.steering_ratio);
        range(
            name,
            x,
            (5.0..=30.0).contains(&x),
            "5 <= steering_ratio <= 30 (passenger cars: about 12 to 20)",
        )
    }

    /// One axle's parameters (its field names below the axle): the roll centre is bounded by this
    /// car's CG height, the unsprung mass by its corner's share of the mass, the toe by
    /// [`MAX_TOE_DEG`]; an axle's own track, spring, damper and tire stiffness by the same rules
    /// as the vehicle's shared ones.
    fn check_axle(&self, a: &AxleParams) -> Result<(), ParamError> {
        if let (name, &Some(x)) = field!(a.track_m) {
            track(name, x)?;
        }
        // The same rules as the shared rates (`SuspensionParams::validate`, `positive` on
        // `tire_vertical_stiffness_npm`).
        if let (name, &Some(x)) = field!(a.spring_npm) {
            positive(name, x)?;
        }
        if let (name, &Some(x)) = field!(a.damper_nspm) {
            positive(name, x)?;
        }
        if let (name, &Some(x)) = field!(a.tire_vertical_stiffness_npm) {
            positive(name, x)?;
        }
        let (name, &x) = field!(a.toe_deg);
        range(
            name,
            x,
            (-MAX_TOE_DEG..=MAX_TOE_DEG).contains(&x),
            &format!(
                "-{MAX_TOE_DEG} <= toe_deg <= {MAX_TOE_DEG} degrees per wheel, positive = toe-in                  (road cars are aligned within about -0.2..+0.3)"
            ),
        )?;
        let (name, &x) = field!(a.anti_roll_bar_npm);
        range(name, x, x >= 0.0, "a bar rate >= 0 N/m (0: no bar)")?;
        let (name, &x) = field!(a.roll_centre_height_m);
        range(
            name,
            x,
            (-0.2..=self.cg_height_m).contains(&x),
            &format!(
                "-0.2 m <= roll_centre_height_m <= cg_height_m = {} m (a roll centre above the CG \
                 would roll the body into the turn)",
                self.cg_height_m
            ),
        )?;
        let (name, &x) = field!(a.roll_camber);
        range(
            name,
            x,
            (-0.5..=1.5).contains(&x),
            "-0.5 <= roll_camber <= 1.5 (1: the wheel leans with the body, 0: it stays upright)",
        )?;
        let (name, &x) = field!(a.static_camber_deg);
        range(
            name,
            x,
            (-10.0..=10.0).contains(&x),
            "-10 <= static_camber_deg <= 10 degrees",
        )?;
        let corner_kg = self.mass_kg / 4.0;
        let (name, &x) = field!(a.unsprung_mass_kg);
        range(
            name,
            x,
            x >= 0.0 && x < 0.5 * corner_kg,
            &format!(
                "0 <= unsprung_mass_kg < half a corner's share of mass_kg ({:.0} kg)",
                0.5 * corner_kg
            ),
        )
    }
}

impl SuspensionParams {
    /// Checks every number: all > 0, and the travel shorter than the spring's free length; the
    /// first problem found, its field named below the suspension (`travel_m`).
    pub fn validate(&self) -> Result<(), ParamError> {
        for (name, &x) in [
            field!(self.spring_npm),
            field!(self.damper_nspm),
            field!(self.free_length_m),
            field!(self.travel_m),
        ] {
            positive(name, x)?;
        }
        let (name, &x) = field!(self.travel_m);
        let free = self.free_length_m;
        range(
            name,
            x,
            x < free,
            &format!("0 < travel_m < free_length_m = {free} m (the strut cannot pass its mount)"),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vehicle::{Grip, SurfaceRegion, SurfaceSpec};

    #[test]
    fn the_default_car_is_valid_and_a_bad_field_is_named_below_the_vehicle() {
        assert_eq!(VehicleParams::default().validate(), Ok(()));
        let bad = |f: fn(&mut VehicleParams)| {
            let mut v = VehicleParams::default();
            f(&mut v);
            v.validate().unwrap_err()
        };
        let e = bad(|v| v.mass_kg = MAX_MASS_KG * 2.0);
        assert_eq!((e.field.as_str(), e.value.as_str()), ("mass_kg", "120000"));
        assert!(e.allowed.contains("96/53/EC"), "{e}");
        assert_eq!(
            bad(|v| v.rear.anti_roll_bar_npm = -1.0).field,
            "rear.anti_roll_bar_npm"
        );
        // a bound from another field of the car: the roll centre below its CG
        let e = bad(|v| v.front.roll_centre_height_m = 0.6);
        assert_eq!(e.field, "front.roll_centre_height_m");
        assert!(e.allowed.contains("cg_height_m = 0.55 m"), "{e}");
        assert_eq!(
            bad(|v| v.suspension.travel_m = 0.5).field,
            "suspension.travel_m"
        );
        assert_eq!(bad(|v| v.steering_ratio = f64::NAN).field, "steering_ratio");
        assert_eq!(bad(|v| v.yaw_inertia_kgm2 = 1e6).field, "yaw_inertia_kgm2");
    }

    #[test]
    fn a_surface_names_its_region_and_says_an_empty_extent_is_one() {
        let mut s = SurfaceSpec::named("split_mu").unwrap();
        assert_eq!(s.validate(), Ok(()));
        s.base = Grip::Scale(0.0);
        assert_eq!(s.validate().unwrap_err().field, "base");
        s.base = Grip::Dry;
        s.regions.push(SurfaceRegion {
            x_m: (0.0, 10.0),
            y_m: (1.0, 1.0),
            grip: Grip::Ice,
        });
        let e = s.validate().unwrap_err();
        assert_eq!(
            (e.field.as_str(), e.value.as_str()),
            ("regions[1].y_m", "(1, 1)")
        );
        assert_eq!(
            e.problem.as_deref(),
            Some("is an empty extent: min must be below max")
        );
    }
}
