//! A built driveline and the parts every builder (see [`super::spec`]) starts from.
//!
//! Shaft naming is shared so telemetry columns line up: `in` (differential carrier and whatever is
//! fixed to it), `w1`, `w2` (the two wheel half-shafts; W1 is the wheel the first actuator speeds up),
//! then the actuator members.

use std::fmt;

use super::configs::RavConfig;
use super::friction::FrictionElement;
use super::network::{Constraint, Network, ShaftId};
use super::params::{ParamError, positive};
use super::solve::{LinearLoad, StepReport};
use super::spec::DrivelineSpec;

/// Which driveline.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum DrivelineKind {
    /// SA: both rear wheels on one rigid shaft.
    #[serde(rename = "SA")]
    SolidAxle,
    /// OD: bevel open differential (carrier speed = mean wheel speed, equal torque split).
    #[serde(rename = "OD")]
    OpenDiff,
    /// SPC-TVD: open differential plus gear pairs G1, G2 ending in clutches C1, C2 (Deur 2010).
    #[serde(rename = "SPC-TVD")]
    SpcTvd,
    /// STC-TVD: open differential plus planetary sets PG1, PG2 with brakes B1, B2 to the housing.
    #[serde(rename = "STC-TVD")]
    StcTvd,
    /// Rav-TVD, the paper's design: open differential plus one Ravigneaux set with brakes B1, B2.
    #[serde(rename = "Rav-TVD")]
    RavTvd,
}

impl DrivelineKind {
    /// All five drivelines: SA, OD, SPC-TVD, STC-TVD, Rav-TVD.
    pub const ALL: [DrivelineKind; 5] = [
        DrivelineKind::SolidAxle,
        DrivelineKind::OpenDiff,
        DrivelineKind::SpcTvd,
        DrivelineKind::StcTvd,
        DrivelineKind::RavTvd,
    ];

    /// The paper's short name (SA, OD, SPC-TVD, STC-TVD, Rav-TVD), also its serde name.
    pub fn code(self) -> &'static str {
        match self {
            DrivelineKind::SolidAxle => "SA",
            DrivelineKind::OpenDiff => "OD",
            DrivelineKind::SpcTvd => "SPC-TVD",
            DrivelineKind::StcTvd => "STC-TVD",
            DrivelineKind::RavTvd => "Rav-TVD",
        }
    }

    /// The kind whose short name is `s` (case-insensitive), `None` if none is.
    pub fn from_code(s: &str) -> Option<Self> {
        Self::ALL
            .into_iter()
            .find(|k| k.code().eq_ignore_ascii_case(s))
    }

    /// Whether it has actuators: the TVDs do, SA and OD do not.
    pub fn has_actuators(self) -> bool {
        !matches!(self, DrivelineKind::SolidAxle | DrivelineKind::OpenDiff)
    }
}

impl fmt::Display for DrivelineKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.code())
    }
}

/// An actuator of a TVD: a named friction element (B1/B2 brakes or C1/C2 clutches).
#[derive(Debug, Clone, PartialEq)]
pub struct Actuator {
    /// Actuator name (B1, B2, C1, C2), the same as its friction element's.
    pub name: String,
    /// Index into `Network::friction`.
    pub friction: usize,
}

/// A built driveline: its network, current shaft speeds, and the shafts and actuators that the vehicle
/// and the displays need.
#[derive(Debug, Clone)]
pub struct Driveline {
    /// What it was built from (its kind and that kind's parameters).
    pub spec: DrivelineSpec,
    /// Its shafts, ideal constraints and friction elements.
    pub network: Network,
    /// Shaft speeds (rad/s), in network order.
    pub speeds_radps: Vec<f64>,
    /// Differential carrier (the paper's IN).
    pub input: ShaftId,
    /// Where drive torque enters: `input`, or the powertrain shaft ahead of the final drive.
    pub drive: ShaftId,
    /// Wheel half-shafts W1 and W2.
    pub wheels: [ShaftId; 2],
    /// Zero actuators for SA and OD, two for the TVDs.
    pub actuators: Vec<Actuator>,
    /// The Ravigneaux arrangement, for the Rav-TVD.
    pub rav_config: Option<RavConfig>,
    /// Multipliers and friction torques of the last step, for display.
    pub last_step: StepReport,
}

impl Driveline {
    /// Which driveline this is.
    pub fn kind(&self) -> DrivelineKind {
        self.spec.kind()
    }

    /// Adds the powertrain ahead of the differential: its inertia `inertia_kgm2` lumped on the
    /// differential carrier (the paper's input shaft IN), and a massless propshaft driving the
    /// carrier through a final drive of `final_drive_ratio` (propshaft speed / carrier speed).
    /// Drive torque then enters at the propshaft, as the vehicle's speed controller commands it.
    ///
    /// Why at the carrier: the paper gives a single powertrain inertia (1 kg m^2) and its dynamic
    /// model (eq. 7) has no final drive, only the input inertia I_in at the ring/carrier; the
    /// SimulationX model it was taken from most likely lumps it at the differential input. On the
    /// propshaft the final drive would multiply it by the ratio squared (15.2 kg m^2 at 3.9).
    pub fn with_powertrain(
        mut self,
        inertia_kgm2: f64,
        final_drive_ratio: f64,
    ) -> Result<Self, ParamError> {
        positive("powertrain_inertia_kgm2", inertia_kgm2)?;
        positive("final_drive_ratio", final_drive_ratio)?;
        self.network.shafts[self.input.0].inertia_kgm2 += inertia_kgm2;
        // Massless: the final-drive row fixes its speed, so the KKT system stays regular.
        let prop = self.network.add_shaft("prop", 0.0);
        self.network.add_constraint(Constraint::gear_pair(
            "final drive",
            prop,
            self.input,
            1.0 / final_drive_ratio,
        ));
        self.speeds_radps.push(0.0);
        self.drive = prop;
        Ok(self)
    }

    /// Adds a shaft with no constraint (a front wheel: it only needs the same implicit step).
    pub fn add_free_shaft(&mut self, name: &str, inertia_kgm2: f64) -> Result<ShaftId, ParamError> {
        positive(&format!("{name} inertia_kgm2"), inertia_kgm2)?;
        let id = self.network.add_shaft(name, inertia_kgm2);
        self.speeds_radps.push(0.0);
        Ok(id)
    }

    /// Sets every shaft to the speeds of rolling straight with the carrier at `w_in_radps`.
    pub fn set_rolling_speed(&mut self, w_in_radps: f64) {
        self.speeds_radps = super::transfer::admissible_speeds(self, w_in_radps, 0.0);
        for f in &mut self.network.friction {
            f.state = super::friction::SlipState::Open;
        }
    }

    /// Press-on force command of actuator `index` (N, clamped at 0).
    pub fn set_actuator_force(&mut self, index: usize, force_n: f64) {
        if let Some(a) = self.actuators.get(index) {
            self.network.friction[a.friction].force_n = force_n.max(0.0);
        }
    }

    /// Friction element of actuator `index`, `None` if there is no such actuator.
    pub fn actuator(&self, index: usize) -> Option<&FrictionElement> {
        self.actuators
            .get(index)
            .map(|a| &self.network.friction[a.friction])
    }

    /// One step with per-shaft linearised loads (indexed like the shafts).
    pub fn step(&mut self, loads: &[LinearLoad], dt_s: f64) -> &StepReport {
        // into the last report's vectors: a tick allocates nothing
        self.network
            .step_into(&mut self.speeds_radps, loads, dt_s, &mut self.last_step);
        &self.last_step
    }

    /// Shaft names in network order (the telemetry columns).
    pub fn shaft_names(&self) -> Vec<&str> {
        self.network
            .shafts
            .iter()
            .map(|s| s.name.as_str())
            .collect()
    }

    /// Current speed of `shaft` (rad/s).
    pub fn speed(&self, shaft: ShaftId) -> f64 {
        self.speeds_radps[shaft.0]
    }
}

/// What every builder starts from: the network with the carrier and the two wheel half-shafts,
/// then the builder's own members, constraints and actuators.
pub(super) struct Parts {
    pub net: Network,
    pub input: ShaftId,
    pub w1: ShaftId,
    pub w2: ShaftId,
    pub actuators: Vec<Actuator>,
    pub rav_config: Option<RavConfig>,
}

impl Parts {
    /// The carrier `in` and the wheel shafts `w1`, `w2`, each of the vehicle's wheel inertia.
    pub fn new(input_inertia_kgm2: f64, wheel_inertia_kgm2: f64) -> Result<Self, ParamError> {
        positive("wheel_inertia_kgm2", wheel_inertia_kgm2)?;
        let mut net = Network::default();
        let input = net.add_shaft("in", input_inertia_kgm2);
        let w1 = net.add_shaft("w1", wheel_inertia_kgm2);
        let w2 = net.add_shaft("w2", wheel_inertia_kgm2);
        Ok(Self {
            net,
            input,
            w1,
            w2,
            actuators: Vec::new(),
            rav_config: None,
        })
    }

    /// Adds the open bevel differential F1 between the carrier and the wheel shafts
    /// (2 w_in = w_w1 + w_w2), the base of OD and of every TVD here.
    pub fn add_open_differential(&mut self) {
        let (input, w1, w2) = (self.input, self.w1, self.w2);
        self.net
            .add_constraint(Constraint::bevel_differential("diff F1", input, w1, w2));
    }

    /// Adds a TVD actuator (a brake or clutch) to the network.
    pub fn add_actuator(&mut self, f: FrictionElement) {
        let name = f.name.clone();
        let friction = self.net.add_friction(f);
        self.actuators.push(Actuator { name, friction });
    }

    /// The built driveline, at rest, drive torque entering at the carrier.
    pub fn finish(self, spec: DrivelineSpec) -> Driveline {
        let speeds_radps = vec![0.0; self.net.shaft_count()];
        Driveline {
            spec,
            network: self.net,
            speeds_radps,
            input: self.input,
            drive: self.input,
            wheels: [self.w1, self.w2],
            actuators: self.actuators,
            rav_config: self.rav_config,
            last_step: StepReport::default(),
        }
    }
}
