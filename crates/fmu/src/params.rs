//! The scene's main scalars as FMU parameters: the car's mass, CG and inertia, the final drive
//! and drive-torque limit, the yaw controller's force limit, and the driveline's ratios and
//! actuator friction (what sets its capacity). Each parameter is a place in the [`Scene`]; a value
//! set from outside is checked as a scene file's would be (`validate_scene`, then the car built).

use tvdsim_engine::driveline::{DrivelineSpec, FrictionLaw};
use tvdsim_engine::scene::Scene;
use tvdsim_engine::vehicle::VehicleParams;

/// One parameter: its name, unit, description and place.
pub struct Param {
    /// The variable's name.
    pub name: &'static str,
    /// Its unit (one of [`super::variables::UNITS`], or `""`).
    pub unit: &'static str,
    /// What it is.
    pub description: &'static str,
    /// Whether it is the driveline's own (not the vehicle's or the controller's).
    pub driveline: bool,
    /// Where it is in a scene (`None` if the scene's driveline has no such field).
    pub place: fn(&mut Scene) -> Option<&mut f64>,
}

/// The vehicle's parameters, then those of the driveline `spec` has.
pub fn params_of(spec: &DrivelineSpec) -> Vec<&'static Param> {
    let mut scene = Scene {
        driveline: spec.clone(),
        ..Scene::default()
    };
    PARAMS
        .iter()
        .filter(|p| (p.place)(&mut scene).is_some())
        .collect()
}

/// The parameters a driveline FMU takes from the vehicle (the wheel shafts' and powertrain's
/// inertia, the final drive: what its network is built from), then the driveline's own.
pub fn driveline_params_of(spec: &DrivelineSpec) -> Vec<&'static Param> {
    const FROM_VEHICLE: [&str; 3] = [
        "wheel_inertia_kgm2",
        "powertrain_inertia_kgm2",
        "final_drive_ratio",
    ];
    params_of(spec)
        .into_iter()
        .filter(|p| FROM_VEHICLE.contains(&p.name) || p.driveline)
        .collect()
}

fn vehicle(s: &mut Scene) -> &mut VehicleParams {
    &mut s.vehicle
}

fn actuator(s: &mut Scene) -> Option<&mut FrictionLaw> {
    match &mut s.driveline {
        DrivelineSpec::SpcTvd(p) => Some(&mut p.actuator),
        DrivelineSpec::StcTvd(p) => Some(&mut p.actuator),
        DrivelineSpec::RavTvd(p) => Some(&mut p.actuator),
        DrivelineSpec::SolidAxle(_) | DrivelineSpec::OpenDiff(_) => None,
    }
}

/// Every parameter any scene can have.
static PARAMS: &[Param] = &[
    Param {
        name: "mass_kg",
        unit: "kg",
        description: "the car's total mass",
        driveline: false,
        place: |s| Some(&mut vehicle(s).mass_kg),
    },
    Param {
        name: "cg_to_front_axle_m",
        unit: "m",
        description: "distance from the front axle back to the CG",
        driveline: false,
        place: |s| Some(&mut vehicle(s).cg_to_front_axle_m),
    },
    Param {
        name: "cg_height_m",
        unit: "m",
        description: "CG height above the ground",
        driveline: false,
        place: |s| Some(&mut vehicle(s).cg_height_m),
    },
    Param {
        name: "wheelbase_m",
        unit: "m",
        description: "wheelbase",
        driveline: false,
        place: |s| Some(&mut vehicle(s).wheelbase_m),
    },
    Param {
        name: "yaw_inertia_kgm2",
        unit: "kg.m2",
        description: "the body's yaw moment of inertia about the CG",
        driveline: false,
        place: |s| Some(&mut vehicle(s).yaw_inertia_kgm2),
    },
    Param {
        name: "wheel_inertia_kgm2",
        unit: "kg.m2",
        description: "each wheel's spin inertia (on its driveline shaft)",
        driveline: false,
        place: |s| Some(&mut vehicle(s).wheel_inertia_kgm2),
    },
    Param {
        name: "powertrain_inertia_kgm2",
        unit: "kg.m2",
        description: "the powertrain's inertia, lumped on the differential carrier",
        driveline: false,
        place: |s| Some(&mut vehicle(s).powertrain_inertia_kgm2),
    },
    Param {
        name: "final_drive_ratio",
        unit: "",
        description: "propshaft speed / differential carrier speed",
        driveline: false,
        place: |s| Some(&mut vehicle(s).final_drive_ratio),
    },
    Param {
        name: "max_drive_torque_nm",
        unit: "N.m",
        description: "the drive-torque limit at the propshaft",
        driveline: false,
        place: |s| Some(&mut vehicle(s).max_drive_torque_nm),
    },
    Param {
        name: "control_max_actuator_force_n",
        unit: "N",
        description: "the yaw controller's and the yaw-moment allocator's press-on force limit",
        driveline: false,
        place: |s| Some(&mut s.control.max_actuator_force_n),
    },
    Param {
        name: "i_sl",
        unit: "",
        description: "Rav-TVD ratio ring / large sun (i_ss > i_sl > 1)",
        driveline: true,
        place: |s| match &mut s.driveline {
            DrivelineSpec::RavTvd(p) => Some(&mut p.ratios.i_sl),
            _ => None,
        },
    },
    Param {
        name: "i_ss",
        unit: "",
        description: "Rav-TVD ratio ring / small sun (i_ss > i_sl > 1)",
        driveline: true,
        place: |s| match &mut s.driveline {
            DrivelineSpec::RavTvd(p) => Some(&mut p.ratios.i_ss),
            _ => None,
        },
    },
    Param {
        name: "ratio_fast",
        unit: "",
        description: "SPC-TVD speed ratio of the fast superposition pair",
        driveline: true,
        place: |s| match &mut s.driveline {
            DrivelineSpec::SpcTvd(p) => Some(&mut p.ratio_fast),
            _ => None,
        },
    },
    Param {
        name: "ratio_slow",
        unit: "",
        description: "SPC-TVD speed ratio of the slow superposition pair",
        driveline: true,
        place: |s| match &mut s.driveline {
            DrivelineSpec::SpcTvd(p) => Some(&mut p.ratio_slow),
            _ => None,
        },
    },
    Param {
        name: "ring_sun_ratio",
        unit: "",
        description: "STC-TVD ring / sun ratio of each planetary set",
        driveline: true,
        place: |s| match &mut s.driveline {
            DrivelineSpec::StcTvd(p) => Some(&mut p.ring_sun_ratio),
            _ => None,
        },
    },
    Param {
        name: "actuator_mu_kinetic",
        unit: "",
        description: "the actuators' kinetic friction coefficient (their capacity per N)",
        driveline: true,
        place: |s| actuator(s).map(|a| &mut a.mu_kinetic),
    },
    Param {
        name: "actuator_mu_static",
        unit: "",
        description: "the actuators' static friction coefficient (>= the kinetic one)",
        driveline: true,
        place: |s| actuator(s).map(|a| &mut a.mu_static),
    },
    Param {
        name: "actuator_effective_radius_m",
        unit: "m",
        description: "the actuators' effective friction radius",
        driveline: true,
        place: |s| actuator(s).map(|a| &mut a.effective_radius_m),
    },
];
