//! Vehicle parameters: the paper's Appendix Table A1 where it gives them, and this simulator's
//! documented choices for what it leaves open. Pure data, no Bevy types.

use serde::{Deserialize, Serialize};

use super::axle::{AxleParams, rear_axle};

/// The car. Axes (body frame and world): x forward, y to the LEFT, z up (ISO 8855). A positive yaw
/// rate turns the car to the left; W1 is the LEFT rear wheel, W2 the right one.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct VehicleParams {
    /// Paper: 1200 kg.
    pub mass_kg: f64,
    /// Paper: 2.6 m.
    pub wheelbase_m: f64,
    /// Paper: 1.8 m (front and rear). The track of both axles unless an axle gives its own
    /// ([`AxleParams::track_m`]).
    pub track_m: f64,
    /// Paper: 310 mm unloaded radius.
    pub wheel_radius_m: f64,
    /// Paper: 0.3381 kg m^2 per wheel.
    pub wheel_inertia_kgm2: f64,
    /// Paper: 1 kg m^2 (Appendix Table A1), lumped on the differential carrier (the paper's input
    /// shaft IN), not on the propshaft: the paper's dynamic model (eq. 7) has an input inertia at
    /// the ring/carrier and no final drive, so its SimulationX powertrain inertia most likely sits
    /// at the differential input; ahead of the 3.9 final drive it would act as 15.2 kg m^2 at the
    /// carrier. See `Driveline::with_powertrain`.
    pub powertrain_inertia_kgm2: f64,
    /// Propshaft / differential-carrier speed ratio (choice: 3.9, a typical RWD final drive).
    pub final_drive_ratio: f64,
    /// Paper: 0.01.
    pub rolling_resistance: f64,
    /// Paper: Cd = 0.3, rho = 1.204 kg/m^3, A = 1.5 m^2.
    pub drag_coefficient: f64,
    /// Air density (paper: 1.204 kg/m^3).
    pub air_density_kgpm3: f64,
    /// Frontal area for aerodynamic drag (paper: 1.5 m^2).
    pub frontal_area_m2: f64,
    /// Distance of the centre of gravity behind the front axle (calibrated: 1.14 m, 56 % of the
    /// weight on the front axle; README, "Calibration"). Physical range: front-engine
    /// rear-wheel-drive saloons carry 50-56 % on the front axle (their makers' published kerb
    /// weight distributions, from 50:50 to about 56:44), i.e. 1.14-1.30 m on this wheelbase. The
    /// calibration rows ask for more understeer than 56 % gives (61.5 % would meet the radii), so
    /// the value sits at the range's edge and the gap is reported.
    pub cg_to_front_axle_m: f64,
    /// Centre-of-gravity height above the ground (choice: 0.55 m, a mid-size saloon).
    pub cg_height_m: f64,
    /// Body inertias about the CG (choice, radius-of-gyration estimates for a mid-size saloon:
    /// roll k = 0.61 m, pitch k = 1.19 m, yaw k = 1.26 m, i.e. about 0.34 track, 0.46 and 0.48
    /// wheelbase; I = m k^2).
    pub roll_inertia_kgm2: f64,
    /// Body pitch inertia about the CG (choice: 1700 kg m^2, pitch k = 1.19 m; see `roll_inertia_kgm2`).
    pub pitch_inertia_kgm2: f64,
    /// Body yaw inertia about the CG (choice: 1900 kg m^2, yaw k = 1.26 m; see `roll_inertia_kgm2`).
    pub yaw_inertia_kgm2: f64,
    /// Springs, dampers and travel: the rates of both axles unless an axle gives its own
    /// ([`AxleParams::spring_npm`], [`AxleParams::damper_nspm`]); see [`SuspensionParams`].
    pub suspension: SuspensionParams,
    /// Front axle: anti-roll bar, roll centre, camber, toe, unsprung mass, and its own track,
    /// spring and damper where they differ from the shared ones (see [`AxleParams`]).
    pub front: AxleParams,
    /// Rear axle, as `front`. A field the scene's `rear: (...)` leaves out takes the REAR's
    /// documented default ([`AxleParams::rear_default`]), not the front's.
    #[serde(deserialize_with = "rear_axle")]
    pub rear: AxleParams,
    /// Radial (vertical) stiffness of the tire, used when the .tir file gives no
    /// `VERTICAL_STIFFNESS` (choice: 200 kN/m; passenger-car tires at their normal pressure lie at
    /// about 150-300 kN/m: Pacejka, *Tyre and Vehicle Dynamics*, 2nd ed., ch. 9 and the published
    /// property files, e.g. Chrono's 245/40R18 sedan tire at 281 kN/m). Sets the loaded radius
    /// `R0 - Fz/cz` and, in series with the spring, the ride rate. Both axles' unless an axle
    /// gives its own ([`AxleParams::tire_vertical_stiffness_npm`]) or its tire file has one.
    pub tire_vertical_stiffness_npm: f64,
    /// Speed controller: drive torque at the propshaft per m/s of speed error (paper: a P controller).
    pub speed_gain_nm_per_mps: f64,
    /// Drive torque limit at the propshaft, both signs (choice: 350 N m).
    pub max_drive_torque_nm: f64,
    /// Overall steering ratio, steering-wheel angle per road-wheel angle (choice: 16:1).
    /// Converts the steering-wheel angles FMVSS 126 and ISO 7401 prescribe into the road-wheel
    /// angle the car takes (`steer_deg` is always the road-wheel angle). Passenger cars lie at
    /// about 12:1 (sports cars) to 20:1 (large saloons with light steering) (Gillespie,
    /// *Fundamentals of Vehicle Dynamics*, SAE 1992, ch. 8, "Steering systems", and Milliken and
    /// Milliken, *Race Car Vehicle Dynamics*, ch. 19); allowed 5..=30.
    pub steering_ratio: f64,
}

/// The corner springs and dampers: a linear spring and damper acting along the body's vertical
/// axis between the body hardpoint and the wheel centre, the same at all four corners unless an
/// axle gives its own rates (not given by the paper; the front/rear roll stiffness split is set
/// by the anti-roll bars of [`AxleParams`]). Free length and travel are always shared.
///
/// Ranges: a mid-size saloon has body ride frequencies of about 1.0-1.5 Hz and damping ratios of
/// 0.2-0.4 (Gillespie, *Fundamentals of Vehicle Dynamics*, SAE 1992, ch. 5 and 6). With the tire
/// in series the choices below give 1.15 Hz front, 1.2 Hz rear and a damping ratio of about 0.35
/// at the default CG.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SuspensionParams {
    /// Spring rate at the wheel (choice: 15 kN/m; range 12-40 kN/m for the ride frequencies
    /// above at this car's corner masses).
    pub spring_npm: f64,
    /// Damper rate at the wheel (choice: 1.5 kN s/m, damping ratio about 0.35).
    pub damper_nspm: f64,
    /// Spring length at which it carries no load (from the hardpoint down to the wheel centre).
    pub free_length_m: f64,
    /// Travel from full droop to the bump stop (choice: 0.30 m, so the static state leaves
    /// about 0.1 m of bump travel).
    pub travel_m: f64,
}

impl Default for SuspensionParams {
    fn default() -> Self {
        Self {
            spring_npm: 15_000.0,
            damper_nspm: 1_500.0,
            free_length_m: 0.50,
            travel_m: 0.30,
        }
    }
}

impl Default for VehicleParams {
    fn default() -> Self {
        Self {
            mass_kg: 1200.0,
            wheelbase_m: 2.6,
            track_m: 1.8,
            wheel_radius_m: 0.31,
            wheel_inertia_kgm2: 0.3381,
            powertrain_inertia_kgm2: 1.0,
            final_drive_ratio: 3.9,
            rolling_resistance: 0.01,
            drag_coefficient: 0.3,
            air_density_kgpm3: 1.204,
            frontal_area_m2: 1.5,
            cg_to_front_axle_m: 1.14,
            cg_height_m: 0.55,
            roll_inertia_kgm2: 450.0,
            pitch_inertia_kgm2: 1700.0,
            yaw_inertia_kgm2: 1900.0,
            suspension: SuspensionParams::default(),
            front: AxleParams::front_default(),
            rear: AxleParams::rear_default(),
            tire_vertical_stiffness_npm: 200_000.0,
            speed_gain_nm_per_mps: 300.0,
            max_drive_torque_nm: 350.0,
            steering_ratio: 16.0,
        }
    }
}
