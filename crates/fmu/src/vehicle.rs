//! The vehicle FMU's model: a [`Stepper`] on the packaged scene, its command from the inputs,
//! its outputs from the latest sample. A communication step is a whole number of the scene's
//! ticks (`step_s`, 5 ms by default) holding the inputs, which is what `tvdsim run` does with a
//! schedule that changes only at communication points: the same telemetry, bit for bit.

use tvdsim_engine::scene::{Scene, validate_scene};
use tvdsim_engine::sim::{Actuators, CarSnapshot, Drive, StepCommand, StepError, Stepper};
use tvdsim_engine::vehicle::{CORNER_NAMES, Car};

use super::actuator_torque::force_for_torque;
use super::params::{Param, params_of};
use super::ticks::ticks_of;
use super::variables::{
    Causality, Kind, SLIP_STATE_CODES, Variable, slip_state_code, take_real_input,
};
use super::{ModelError, StepDone};

/// The inputs, in value-reference order (0..8).
const INPUTS: [(&str, &str, &str); 8] = [
    (
        "steer_deg",
        "deg",
        "mean front road-wheel steer angle, positive left (within the steer lock)",
    ),
    (
        "target_speed_kmh",
        "km/h",
        "the speed the speed controller holds (drive_mode 0)",
    ),
    (
        "drive_torque_nm",
        "N.m",
        "drive torque at the propshaft (drive_mode 1; within max_drive_torque_nm)",
    ),
    (
        "actuator1_force_n",
        "N",
        "press-on force of actuator 1 (actuator_mode 0)",
    ),
    (
        "actuator2_force_n",
        "N",
        "press-on force of actuator 2 (actuator_mode 0)",
    ),
    (
        "yaw_moment_nm",
        "N.m",
        "yaw-moment request for the allocator, positive turning left (actuator_mode 1)",
    ),
    (
        "actuator1_torque_command_nm",
        "N.m",
        "kinetic friction torque asked of actuator 1 (actuator_mode 3), carried as the press-on \
         force of its law",
    ),
    (
        "actuator2_torque_command_nm",
        "N.m",
        "kinetic friction torque asked of actuator 2 (actuator_mode 3), carried as the press-on \
         force of its law",
    ),
];
/// The two mode parameters, after the inputs.
const DRIVE_MODE: usize = 8;
const ACTUATOR_MODE: usize = 9;
/// The first of the scene's real parameters.
const FIRST_PARAM: usize = 10;
/// The highest `actuator_mode`.
const MAX_ACTUATOR_MODE: i32 = 3;

/// The real outputs after the parameters, each read from the latest sample.
fn real_outputs() -> Vec<(String, &'static str, String)> {
    let mut v: Vec<(String, &str, String)> = [
        ("speed_kmh", "km/h", "speed of the CG"),
        ("yaw_rate_degps", "deg/s", "yaw rate, positive turning left"),
        (
            "lateral_accel_mps2",
            "m/s2",
            "acceleration along the body's left axis",
        ),
        ("sideslip_deg", "deg", "body sideslip angle at the CG"),
        ("x_m", "m", "CG position, forward of the start"),
        ("y_m", "m", "CG position, left of the start"),
        (
            "heading_deg",
            "deg",
            "unwrapped heading, positive turned left",
        ),
        ("roll_deg", "deg", "roll angle, positive left side up"),
        (
            "drive_torque_out_nm",
            "N.m",
            "the drive torque applied at the propshaft in the last tick",
        ),
    ]
    .into_iter()
    .map(|(n, u, d)| (n.to_string(), u, d.to_string()))
    .collect();
    for c in CORNER_NAMES {
        v.push((
            format!("{c}_omega_radps"),
            "rad/s",
            format!("{c} wheel spin speed"),
        ));
    }
    for c in ["rl", "rr"] {
        v.push((
            format!("{c}_hub_torque_nm"),
            "N.m",
            format!("torque the driveline put on the {c} wheel in the last tick"),
        ));
    }
    for a in 1..=2 {
        v.push((
            format!("actuator{a}_applied_force_n"),
            "N",
            format!("press-on force actuator {a} carried (from the command, the allocator or the controller)"),
        ));
        v.push((
            format!("actuator{a}_torque_nm"),
            "N.m",
            format!("friction torque of actuator {a}"),
        ));
        v.push((
            format!("actuator{a}_slip_power_w"),
            "W",
            format!("slip power (heat) of actuator {a}"),
        ));
    }
    v.push((
        "yaw_rate_ref_degps".into(),
        "deg/s",
        "the yaw controller's reference yaw rate (0 when off)".into(),
    ));
    v.push((
        "yaw_moment_demand_nm".into(),
        "N.m",
        "the yaw controller's or the request's yaw moment (0 when off)".into(),
    ));
    v
}

/// The vehicle FMU's variables for `scene`, in value-reference order.
pub fn variables(scene: &Scene) -> Vec<Variable> {
    let mut v: Vec<Variable> = INPUTS
        .iter()
        .map(|&(n, u, d)| Variable::real(n, Causality::Input, u, d).start(0.0))
        .collect();
    v[1].start = Some(scene.maneuver.target_speed_kmh.initial);
    v.push(
        Variable::real(
            "drive_mode",
            Causality::Parameter,
            "",
            "0: target_speed_kmh drives the speed controller; 1: drive_torque_nm at the propshaft",
        )
        .of_kind(Kind::Integer)
        .start(0.0)
        .range(0.0, 1.0),
    );
    v.push(
        Variable::real(
            "actuator_mode",
            Causality::Parameter,
            "",
            "0: the actuator forces; 1: yaw_moment_nm through the allocator; 2: the scene's \
             yaw-rate controller; 3: the actuator torque commands",
        )
        .of_kind(Kind::Integer)
        .start(0.0)
        .range(0.0, f64::from(MAX_ACTUATOR_MODE)),
    );
    let mut s = scene.clone();
    for p in params_of(&scene.driveline) {
        let value = (p.place)(&mut s).map_or(0.0, |x| *x);
        v.push(Variable::real(p.name, Causality::Parameter, p.unit, p.description).start(value));
    }
    for (n, u, d) in real_outputs() {
        v.push(Variable::real(n, Causality::Output, u, d));
    }
    for a in 1..=2 {
        v.push(
            Variable::real(
                format!("actuator{a}_state"),
                Causality::Output,
                "",
                format!("actuator {a}: {SLIP_STATE_CODES}"),
            )
            .of_kind(Kind::Integer),
        );
    }
    v.push(
        Variable::real(
            "finished",
            Causality::Output,
            "",
            "the run has ended (diverged, rolled over, spun, the scene's duration or turn)",
        )
        .of_kind(Kind::Boolean),
    );
    v
}

/// The vehicle model of one instance.
pub struct VehicleModel {
    /// The scene as packaged (what a reset goes back to).
    packaged: Scene,
    /// The scene with the parameters set.
    scene: Scene,
    vars: Vec<Variable>,
    params: Vec<&'static Param>,
    inputs: [f64; 8],
    modes: [i32; 2],
    stepper: Option<Stepper>,
    /// Whether the stepper runs this run (false from instantiation or reset until initialized).
    running: bool,
    hub_torque_nm: [f64; 2],
}

/// A vehicle instance's saved state (`fmi2GetFMUstate`).
pub struct VehicleState {
    snapshot: Option<CarSnapshot>,
    inputs: [f64; 8],
    hub_torque_nm: [f64; 2],
}

impl VehicleModel {
    /// The model of `scene`, no stepper yet (it is built when initialization ends).
    pub fn new(scene: Scene) -> Self {
        let vars = variables(&scene);
        let params = params_of(&scene.driveline);
        let mut m = Self {
            packaged: scene.clone(),
            scene,
            vars,
            params,
            inputs: [0.0; 8],
            modes: [0, 0],
            stepper: None,
            running: false,
            hub_torque_nm: [0.0; 2],
        };
        m.reset_values();
        m
    }

    fn reset_values(&mut self) {
        self.scene = self.packaged.clone();
        for (i, x) in self.inputs.iter_mut().enumerate() {
            *x = self.vars[i].start.unwrap_or(0.0);
        }
        self.modes = [0, 0];
        self.hub_torque_nm = [0.0; 2];
    }

    /// The variables, in value-reference order.
    pub fn variables(&self) -> &[Variable] {
        &self.vars
    }

    /// The scene time the next tick starts at (s).
    pub fn time_s(&self) -> f64 {
        match &self.stepper {
            Some(s) if self.running => s.time_s(),
            _ => -self.scene.maneuver.launch_s,
        }
    }

    /// The scene's tick (s).
    pub fn step_s(&self) -> f64 {
        self.scene.step_s
    }

    /// Sets a real variable (an input any time, a parameter before the run starts).
    pub fn set_real(&mut self, vr: usize, value: f64, started: bool) -> Result<(), ModelError> {
        if take_real_input(&self.vars, &mut self.inputs, vr, value, started)? {
            return Ok(());
        }
        let p = self.params[vr - FIRST_PARAM];
        let mut scene = self.scene.clone();
        if let Some(x) = (p.place)(&mut scene) {
            *x = value;
        }
        validate_scene(&scene)
            .map_err(|e| ModelError::error(format!("{} = {value} is out of range: {e}", p.name)))?;
        tvdsim_engine::sim::build_car(&scene).map_err(|e| {
            ModelError::error(format!(
                "{} = {value} is out of range: {}",
                p.name,
                tvdsim_engine::files::error_chain(&*e)
            ))
        })?;
        self.scene = scene;
        Ok(())
    }

    /// Sets an integer variable (the two modes, before the run starts).
    pub fn set_integer(&mut self, vr: usize, value: i32, started: bool) -> Result<(), ModelError> {
        let name = &self.vars[vr].name;
        let (index, max) = match vr {
            DRIVE_MODE => (0, 1),
            ACTUATOR_MODE => (1, MAX_ACTUATOR_MODE),
            _ => unreachable!("the instance checks the kind"),
        };
        if started {
            return Err(ModelError::error(format!(
                "{name} is a parameter: it is set before the run starts"
            )));
        }
        if !(0..=max).contains(&value) {
            return Err(ModelError::error(format!(
                "{name} = {value} (allowed: 0 to {max}; see its description)"
            )));
        }
        self.modes[index] = value;
        Ok(())
    }

    /// A real variable's value.
    pub fn get_real(&self, vr: usize) -> f64 {
        if vr < INPUTS.len() {
            return self.inputs[vr];
        }
        if vr < FIRST_PARAM + self.params.len() {
            let p = self.params[vr - FIRST_PARAM];
            let mut scene = self.scene.clone();
            return (p.place)(&mut scene).map_or(0.0, |x| *x);
        }
        let Some(s) = self.sample() else {
            return 0.0;
        };
        let k = vr - FIRST_PARAM - self.params.len();
        let body = [
            s.speed_kmh,
            s.yaw_rate_degps,
            s.lateral_accel_mps2,
            s.sideslip_deg,
            s.x_m,
            s.y_m,
            s.heading_deg,
            s.roll_deg,
            s.drive_torque_nm,
        ];
        let a = &s.actuators;
        let rest = [
            s.wheels[0].omega_radps,
            s.wheels[1].omega_radps,
            s.wheels[2].omega_radps,
            s.wheels[3].omega_radps,
            self.hub_torque_nm[0],
            self.hub_torque_nm[1],
            a[0].force_n,
            a[0].torque_nm,
            a[0].slip_power_w,
            a[1].force_n,
            a[1].torque_nm,
            a[1].slip_power_w,
            s.yaw_rate_ref_degps,
            s.yaw_moment_demand_nm,
        ];
        body.iter().chain(&rest).nth(k).copied().unwrap_or(0.0)
    }

    /// An integer variable's value (the modes, the actuator states).
    pub fn get_integer(&self, vr: usize) -> i32 {
        match vr {
            DRIVE_MODE => self.modes[0],
            ACTUATOR_MODE => self.modes[1],
            _ => {
                let first_state = self.vars.len() - 3;
                let a = vr - first_state;
                self.sample()
                    .map_or(0, |s| slip_state_code(s.actuators[a].state))
            }
        }
    }

    /// The Boolean output `finished`.
    pub fn get_boolean(&self, _vr: usize) -> bool {
        self.running && self.stepper.as_ref().is_some_and(|s| s.status().finished)
    }

    /// The latest sample of this run (`None` before its first tick).
    fn sample(&self) -> Option<&tvdsim_engine::sim::Sample> {
        self.stepper.as_ref().filter(|_| self.running)?.sample()
    }

    /// Ends initialization: the stepper on the scene with the parameters set (a stepper of the
    /// same scene is reset, not built again).
    pub fn initialize(&mut self) -> Result<(), ModelError> {
        match &mut self.stepper {
            Some(s) if *s.scene() == self.scene => {
                if s.tick() > 0 {
                    s.reset();
                }
            }
            _ => {
                let s = Stepper::new(&self.scene).map_err(|e| {
                    ModelError::error(format!(
                        "scene {}: {}",
                        self.scene.name,
                        tvdsim_engine::files::error_chain(&*e)
                    ))
                })?;
                self.stepper = Some(s);
            }
        }
        self.hub_torque_nm = [0.0; 2];
        self.running = true;
        Ok(())
    }

    /// Back to the values after instantiation (the stepper is kept for the next run).
    pub fn reset(&mut self) {
        self.reset_values();
        self.running = false;
    }

    fn command(&self) -> Result<StepCommand, ModelError> {
        let i = &self.inputs;
        Ok(StepCommand {
            steer_deg: i[0],
            drive: if self.modes[0] == 1 {
                Drive::TorqueNm(i[2])
            } else {
                Drive::TargetSpeedKmh(i[1])
            },
            actuators: match self.modes[1] {
                1 => Actuators::YawMomentNm(i[5]),
                2 => Actuators::YawControl,
                3 => Actuators::ForcesN([
                    self.force_for_torque(0, i[6])?,
                    self.force_for_torque(1, i[7])?,
                ]),
                _ => Actuators::ForcesN([i[3], i[4]]),
            },
        })
    }

    /// The press-on force that makes actuator `a` (index 0 or 1) slide with `torque_nm`
    /// ([`force_for_torque`] with the car's law for it).
    fn force_for_torque(&self, a: usize, torque_nm: f64) -> Result<f64, ModelError> {
        let law = self
            .stepper
            .as_ref()
            .and_then(|s| s.car().driveline.actuator(a))
            .map(|f| f.law);
        force_for_torque(law, a, torque_nm)
    }

    /// One communication step from `t_s` of `h_s`.
    pub fn do_step(&mut self, t_s: f64, h_s: f64) -> Result<StepDone, ModelError> {
        let step_s = self.scene.step_s;
        let now = self.time_s();
        let ticks = ticks_of(t_s, h_s, now, step_s)?;
        let command = self.command()?;
        let Some(stepper) = self.stepper.as_mut().filter(|_| self.running) else {
            return Err(ModelError::error("fmi2DoStep before initialization".into()));
        };
        let outcome = stepper.step(&command, ticks).map_err(|e| match e {
            StepError::RunOver { .. } => ModelError::discard(e.to_string()),
            e => ModelError::error(format!("at t = {t_s} s: {e}")),
        })?;
        self.hub_torque_nm = hub_torques(stepper);
        Ok(StepDone {
            complete: outcome.ticks == ticks,
            reason: stepper.status().stop_reason.clone(),
        })
    }

    /// The state to come back to.
    pub fn save(&self) -> Result<VehicleState, ModelError> {
        let snapshot = match &self.stepper {
            Some(s) => Some(s.snapshot().map_err(|e| ModelError::error(e.to_string()))?),
            None => None,
        };
        Ok(VehicleState {
            snapshot,
            inputs: self.inputs,
            hub_torque_nm: self.hub_torque_nm,
        })
    }

    /// Back to a saved state of this instance's scene.
    pub fn restore(&mut self, saved: &VehicleState) -> Result<(), ModelError> {
        if let (Some(snap), Some(s)) = (&saved.snapshot, &mut self.stepper) {
            s.restore(snap)
                .map_err(|e| ModelError::error(e.to_string()))?;
        }
        self.inputs = saved.inputs;
        self.hub_torque_nm = saved.hub_torque_nm;
        Ok(())
    }
}

/// The torque the driveline put on each rear wheel in the last tick (N m): the wheel shaft's
/// inertia times its acceleration, less the tire's torque on it (the solve's applied load), as
/// the driveline FMU reports it ([`super::DrivelineModel`]).
pub fn hub_torques(stepper: &Stepper) -> [f64; 2] {
    let world = stepper.world();
    let Some(mut q) = world.try_query::<&Car>() else {
        return [0.0; 2];
    };
    let Some(car) = q.iter(world).next() else {
        return [0.0; 2];
    };
    let d = &car.driveline;
    let r = &d.last_step;
    [2, 3].map(|k| {
        let w = car.wheel_shafts[k].0;
        match (r.accel.get(w), r.applied_torque_nm.get(w)) {
            (Some(a), Some(t)) => d.network.shafts[w].inertia_kgm2 * a - t,
            _ => 0.0,
        }
    })
}
