//! The driveline FMU's model: a car's rear driveline network (the one `Car::new` builds, with the
//! powertrain on the carrier and the final drive to the propshaft) on its own, for a chassis
//! modelled elsewhere. The drive torque enters at the propshaft, the actuators take press-on
//! forces, and the wheels are coupled to the chassis one of two ways (`wheel_input`):
//! - 0, by speed: the inputs are the wheel speeds the step ends at; each tick the solver finds
//!   the road torque on each wheel shaft that brings it there (Newton's method on the implicit
//!   step, whose result is linear in that torque while the friction states stay) and reports the
//!   torque the driveline put on the hub. Fed a tvdsim run's wheel speeds one tick ahead, it
//!   gives that run's hub torques.
//! - 1, by torque: the inputs are the road's torques on the wheels (tire force times loaded
//!   radius, negative when the tire holds the wheel back) and the driveline integrates the
//!   wheels' speeds itself.

use tvdsim_engine::driveline::{Driveline, DrivelineSpec, LinearLoad, ShaftId};
use tvdsim_engine::scene::{Scene, TireSpec, validate_scene};
use tvdsim_engine::tire::TireModel;
use tvdsim_engine::vehicle::Car;

use super::actuator_torque::force_for_torque;
use super::params::{Param, driveline_params_of};
use super::ticks::ticks_of;
use super::variables::{
    Causality, Kind, SLIP_STATE_CODES, Variable, slip_state_code, take_real_input,
};
use super::{ModelError, StepDone};

/// The inputs, in value-reference order (0..9).
const INPUTS: [(&str, &str, &str); 9] = [
    ("input_torque_nm", "N.m", "drive torque at the propshaft"),
    (
        "w1_speed_radps",
        "rad/s",
        "W1 (rear left) wheel speed the step ends at (wheel_input 0)",
    ),
    (
        "w2_speed_radps",
        "rad/s",
        "W2 (rear right) wheel speed the step ends at (wheel_input 0)",
    ),
    (
        "w1_tire_torque_nm",
        "N.m",
        "the road's torque on W1 (rear left), positive driving it forward (wheel_input 1)",
    ),
    (
        "w2_tire_torque_nm",
        "N.m",
        "the road's torque on W2 (rear right), positive driving it forward (wheel_input 1)",
    ),
    (
        "actuator1_force_n",
        "N",
        "press-on force of actuator 1 (actuator_input 0)",
    ),
    (
        "actuator2_force_n",
        "N",
        "press-on force of actuator 2 (actuator_input 0)",
    ),
    (
        "actuator1_torque_command_nm",
        "N.m",
        "kinetic friction torque asked of actuator 1 (actuator_input 1), carried as the press-on \
         force of its law",
    ),
    (
        "actuator2_torque_command_nm",
        "N.m",
        "kinetic friction torque asked of actuator 2 (actuator_input 1), carried as the press-on \
         force of its law",
    ),
];
const WHEEL_INPUT: usize = 9;
const ACTUATOR_INPUT: usize = 10;
const STEP_S: usize = 11;
const FIRST_PARAM: usize = 12;
/// Newton iterations a tick at most (two are the rule: the step is linear in the wheel torques
/// while no friction element changes state).
const MAX_NEWTON: usize = 12;

/// A driveline FMU's setup: the scene fields its network is built from.
fn scene_of(spec: &DrivelineSpec) -> Scene {
    Scene {
        name: format!("driveline {}", spec.kind()),
        driveline: spec.clone(),
        ..Scene::default()
    }
}

/// The car's network (the front wheels' free shafts in it too, unloaded: the same network a
/// run solves, so the same arithmetic) and its rear wheel shafts.
fn build(scene: &Scene) -> anyhow::Result<(Driveline, [ShaftId; 2])> {
    let tire = TireModel::new(TireSpec::default().coefficients()?);
    let car = Car::new(&scene.vehicle, &scene.driveline, tire)?;
    Ok((car.driveline, [car.wheel_shafts[2], car.wheel_shafts[3]]))
}

/// The shafts the FMU reports: the network's but the front wheels'.
fn shown_shafts(d: &Driveline, scene: &Scene) -> anyhow::Result<Vec<usize>> {
    let tire = TireModel::new(TireSpec::default().coefficients()?);
    let car = Car::new(&scene.vehicle, &scene.driveline, tire)?;
    let front = [car.wheel_shafts[0].0, car.wheel_shafts[1].0];
    Ok((0..d.network.shaft_count())
        .filter(|i| !front.contains(i))
        .collect())
}

/// The driveline FMU's variables for `spec`, in value-reference order.
pub fn variables(spec: &DrivelineSpec) -> anyhow::Result<Vec<Variable>> {
    let mut scene = scene_of(spec);
    let (d, _) = build(&scene)?;
    let mut v: Vec<Variable> = INPUTS
        .iter()
        .map(|&(n, u, desc)| Variable::real(n, Causality::Input, u, desc).start(0.0))
        .collect();
    v.push(
        Variable::real(
            "wheel_input",
            Causality::Parameter,
            "",
            "0: the wheels follow w1/w2_speed_radps; 1: the wheels are driven by \
             w1/w2_tire_torque_nm",
        )
        .of_kind(Kind::Integer)
        .start(0.0)
        .range(0.0, 1.0),
    );
    v.push(
        Variable::real(
            "actuator_input",
            Causality::Parameter,
            "",
            "0: the actuators take actuator1/2_force_n; 1: they take \
             actuator1/2_torque_command_nm",
        )
        .of_kind(Kind::Integer)
        .start(0.0)
        .range(0.0, 1.0),
    );
    v.push(
        Variable::real(
            "step_s",
            Causality::Parameter,
            "s",
            "the solver's tick; a communication step is a whole number of them",
        )
        .start(scene.step_s)
        .range(1e-4, 0.02),
    );
    for p in driveline_params_of(spec) {
        let value = (p.place)(&mut scene).map_or(0.0, |x| *x);
        v.push(Variable::real(p.name, Causality::Parameter, p.unit, p.description).start(value));
    }
    for w in ["w1", "w2"] {
        v.push(Variable::real(
            format!("{w}_hub_torque_nm"),
            Causality::Output,
            "N.m",
            format!("torque the driveline put on {w}'s hub in the last tick"),
        ));
    }
    for w in ["w1", "w2"] {
        v.push(Variable::real(
            format!("{w}_omega_radps"),
            Causality::Output,
            "rad/s",
            format!("{w}'s speed"),
        ));
    }
    let names = d.shaft_names();
    for name in shown_shafts(&d, &scene)?.into_iter().map(|i| names[i]) {
        v.push(Variable::real(
            format!("shaft_{name}_radps"),
            Causality::Output,
            "rad/s",
            format!("speed of the network's shaft {name}"),
        ));
    }
    for (a, act) in d.actuators.iter().enumerate().map(|(i, x)| (i + 1, x)) {
        v.push(Variable::real(
            format!("actuator{a}_torque_nm"),
            Causality::Output,
            "N.m",
            format!("friction torque of actuator {a} ({})", act.name),
        ));
    }
    for (a, act) in d.actuators.iter().enumerate().map(|(i, x)| (i + 1, x)) {
        v.push(
            Variable::real(
                format!("actuator{a}_state"),
                Causality::Output,
                "",
                format!("actuator {a} ({}): {SLIP_STATE_CODES}", act.name),
            )
            .of_kind(Kind::Integer),
        );
    }
    Ok(v)
}

/// The driveline model of one instance.
#[derive(Clone)]
pub struct DrivelineModel {
    packaged: Scene,
    scene: Scene,
    vars: Vec<Variable>,
    params: Vec<&'static Param>,
    inputs: [f64; 9],
    wheel_input: i32,
    /// 0: the actuators take forces; 1: torques.
    actuator_input: i32,
    driveline: Driveline,
    wheels: [ShaftId; 2],
    shown: Vec<usize>,
    time_s: f64,
    start_s: f64,
    tire_torque_nm: [f64; 2],
    hub_torque_nm: [f64; 2],
}

impl DrivelineModel {
    /// The model of `spec` (with the default vehicle's inertias and final drive).
    pub fn new(spec: &DrivelineSpec) -> anyhow::Result<Self> {
        let scene = scene_of(spec);
        let (driveline, wheels) = build(&scene)?;
        Ok(Self {
            shown: shown_shafts(&driveline, &scene)?,
            vars: variables(spec)?,
            params: driveline_params_of(spec),
            packaged: scene.clone(),
            scene,
            inputs: [0.0; 9],
            wheel_input: 0,
            actuator_input: 0,
            driveline,
            wheels,
            time_s: 0.0,
            start_s: 0.0,
            tire_torque_nm: [0.0; 2],
            hub_torque_nm: [0.0; 2],
        })
    }

    /// The variables, in value-reference order.
    pub fn variables(&self) -> &[Variable] {
        &self.vars
    }

    /// Where the run starts (fmi2SetupExperiment's start time).
    pub fn set_start(&mut self, t_s: f64) {
        self.start_s = t_s;
        self.time_s = t_s;
    }

    /// Sets a real variable (an input any time, a parameter before the run starts).
    pub fn set_real(&mut self, vr: usize, value: f64, started: bool) -> Result<(), ModelError> {
        if take_real_input(&self.vars, &mut self.inputs, vr, value, started)? {
            return Ok(());
        }
        let v = &self.vars[vr];
        let mut scene = self.scene.clone();
        if vr == STEP_S {
            let (lo, hi) = v.range.unwrap_or((0.0, 0.0));
            if !(lo..=hi).contains(&value) {
                return Err(ModelError::error(format!(
                    "step_s = {value} (allowed: {lo} to {hi} s)"
                )));
            }
            scene.step_s = value;
        } else {
            let p = self.params[vr - FIRST_PARAM];
            if let Some(x) = (p.place)(&mut scene) {
                *x = value;
            }
            validate_scene(&scene).map_err(|e| {
                ModelError::error(format!("{} = {value} is out of range: {e}", p.name))
            })?;
        }
        let (d, w) = build(&scene).map_err(|e| {
            ModelError::error(format!(
                "{} = {value} is out of range: {}",
                v.name,
                tvdsim_engine::files::error_chain(&*e)
            ))
        })?;
        self.scene = scene;
        self.driveline = d;
        self.wheels = w;
        Ok(())
    }

    /// Sets `wheel_input` or `actuator_input` (before the run starts).
    pub fn set_integer(&mut self, vr: usize, value: i32, started: bool) -> Result<(), ModelError> {
        let (name, allowed, slot) = match vr {
            WHEEL_INPUT => (
                "wheel_input",
                "0 by speed, 1 by tire torque",
                &mut self.wheel_input,
            ),
            ACTUATOR_INPUT => (
                "actuator_input",
                "0 by force, 1 by torque",
                &mut self.actuator_input,
            ),
            _ => unreachable!("the instance checks the kind"),
        };
        if started {
            return Err(ModelError::error(format!(
                "{name} is a parameter: it is set before the run starts"
            )));
        }
        if !(0..=1).contains(&value) {
            return Err(ModelError::error(format!(
                "{name} = {value} (allowed: {allowed})"
            )));
        }
        *slot = value;
        Ok(())
    }

    /// A real variable's value.
    pub fn get_real(&self, vr: usize) -> f64 {
        if vr < INPUTS.len() {
            return self.inputs[vr];
        }
        if vr == STEP_S {
            return self.scene.step_s;
        }
        if vr < FIRST_PARAM + self.params.len() {
            let mut scene = self.scene.clone();
            return (self.params[vr - FIRST_PARAM].place)(&mut scene).map_or(0.0, |x| *x);
        }
        let d = &self.driveline;
        let k = vr - FIRST_PARAM - self.params.len();
        let speeds = self.wheels.map(|w| d.speed(w));
        let shafts = self.shown.iter().map(|&i| d.speeds_radps[i]);
        let torques = (0..d.actuators.len()).map(|a| d.actuator(a).map_or(0.0, |f| f.torque_nm));
        self.hub_torque_nm
            .into_iter()
            .chain(speeds)
            .chain(shafts)
            .chain(torques)
            .nth(k)
            .unwrap_or(0.0)
    }

    /// An integer variable's value (`wheel_input`, the actuator states).
    pub fn get_integer(&self, vr: usize) -> i32 {
        if vr == WHEEL_INPUT {
            return self.wheel_input;
        }
        if vr == ACTUATOR_INPUT {
            return self.actuator_input;
        }
        let first_state = self.vars.len() - self.driveline.actuators.len();
        self.driveline
            .actuator(vr - first_state)
            .map_or(0, |f| slip_state_code(f.state))
    }

    /// The network at rest, as a car's is on the pad.
    pub fn initialize(&mut self) -> Result<(), ModelError> {
        let (d, w) = build(&self.scene)
            .map_err(|e| ModelError::error(tvdsim_engine::files::error_chain(&*e)))?;
        self.driveline = d;
        self.wheels = w;
        self.time_s = self.start_s;
        self.tire_torque_nm = [0.0; 2];
        self.hub_torque_nm = [0.0; 2];
        Ok(())
    }

    /// Back to the values after instantiation.
    pub fn reset(&mut self) {
        self.scene = self.packaged.clone();
        self.inputs = [0.0; 9];
        self.wheel_input = 0;
        self.actuator_input = 0;
        self.time_s = self.start_s;
    }

    /// One communication step from `t_s` of `h_s`.
    pub fn do_step(&mut self, t_s: f64, h_s: f64) -> Result<StepDone, ModelError> {
        let dt = self.scene.step_s;
        let ticks = ticks_of(t_s, h_s, self.time_s, dt)?;
        let start = self.wheels.map(|w| self.driveline.speed(w));
        let mut forces_n = [0.0; 2];
        for (a, force_n) in forces_n
            .iter_mut()
            .enumerate()
            .take(self.driveline.actuators.len())
        {
            *force_n = if self.actuator_input == 1 {
                let law = self.driveline.actuator(a).map(|f| f.law);
                force_for_torque(law, a, self.inputs[7 + a])?
            } else {
                let f = self.inputs[5 + a];
                if f < 0.0 {
                    return Err(ModelError::error(format!(
                        "actuator{}_force_n = {f} (allowed: >= 0 N, a press-on force)",
                        a + 1
                    )));
                }
                f
            };
        }
        for (a, &force_n) in forces_n
            .iter()
            .enumerate()
            .take(self.driveline.actuators.len())
        {
            self.driveline.set_actuator_force(a, force_n);
        }
        let mut loads = vec![LinearLoad::default(); self.driveline.network.shaft_count()];
        loads[self.driveline.drive.0] = LinearLoad::constant(self.inputs[0]);
        for k in 1..=ticks {
            let tau = if self.wheel_input == 1 {
                [self.inputs[3], self.inputs[4]]
            } else {
                // The wheels go linearly from where the step started to the inputs.
                let f = f64::from(k) / f64::from(ticks);
                let target = [0, 1].map(|i| start[i] + (self.inputs[1 + i] - start[i]) * f);
                self.torques_to_reach(&loads, target, dt)?
            };
            self.step_with(&mut loads, tau, dt);
            if self.driveline.last_step.solve_failed {
                return Err(ModelError::error(format!(
                    "at t = {} s the driveline's solve failed",
                    self.time_s
                )));
            }
            self.tire_torque_nm = tau;
            let r = &self.driveline.last_step;
            self.hub_torque_nm = self.wheels.map(|w| {
                self.driveline.network.shafts[w.0].inertia_kgm2 * r.accel[w.0]
                    - r.applied_torque_nm[w.0]
            });
        }
        self.time_s = t_s + h_s;
        Ok(StepDone {
            complete: true,
            reason: String::new(),
        })
    }

    fn step_with(&mut self, loads: &mut [LinearLoad], tau: [f64; 2], dt: f64) {
        for (i, w) in self.wheels.iter().enumerate() {
            loads[w.0] = LinearLoad::constant(tau[i]);
        }
        self.driveline.step(loads, dt);
    }

    /// The wheel end speeds of one tick with the road torques `tau`, on a copy.
    fn trial(&self, loads: &[LinearLoad], tau: [f64; 2], dt: f64) -> [f64; 2] {
        let mut d = self.driveline.clone();
        let mut l = loads.to_vec();
        for (i, w) in self.wheels.iter().enumerate() {
            l[w.0] = LinearLoad::constant(tau[i]);
        }
        d.step(&l, dt);
        self.wheels.map(|w| d.speed(w))
    }

    /// The road torques on the wheels that end this tick at `target` (Newton's method with
    /// finite differences; exact in two iterations while the friction states stay). Wheels the
    /// driveline ties together (the solid axle) take one torque each and hold the mean speed.
    fn torques_to_reach(
        &self,
        loads: &[LinearLoad],
        target: [f64; 2],
        dt: f64,
    ) -> Result<[f64; 2], ModelError> {
        let mut tau = self.tire_torque_nm;
        let scale = 1.0 + target[0].abs().max(target[1].abs());
        let mut tied = false;
        let off = |w: [f64; 2], tied: bool| {
            let r = [w[0] - target[0], w[1] - target[1]];
            if tied {
                (0.5 * (r[0] + r[1])).abs()
            } else {
                r[0].abs().max(r[1].abs())
            }
        };
        for _ in 0..MAX_NEWTON {
            let w = self.trial(loads, tau, dt);
            if off(w, tied) <= 1e-13 * scale {
                return Ok(tau);
            }
            let r = [w[0] - target[0], w[1] - target[1]];
            // 100 N m probes: large enough that rounding in the speeds is small beside them.
            let h = 100.0;
            let c0 = self.trial(loads, [tau[0] + h, tau[1]], dt);
            let c1 = self.trial(loads, [tau[0], tau[1] + h], dt);
            let j = [
                [(c0[0] - w[0]) / h, (c1[0] - w[0]) / h],
                [(c0[1] - w[1]) / h, (c1[1] - w[1]) / h],
            ];
            let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
            let size = j.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()));
            if !tied && det.abs() > 1e-9 * size * size {
                tau[0] -= (j[1][1] * r[0] - j[0][1] * r[1]) / det;
                tau[1] -= (j[0][0] * r[1] - j[1][0] * r[0]) / det;
            } else {
                // Wheels the driveline ties together: one torque on each, for the mean speed.
                tied = true;
                let g = 0.5 * (j[0][0] + j[0][1] + j[1][0] + j[1][1]);
                let step = 0.5 * (r[0] + r[1]) / g;
                tau = [tau[0] - step, tau[1] - step];
            }
        }
        let r = off(self.trial(loads, tau, dt), tied);
        if r <= 1e-9 * scale {
            return Ok(tau);
        }
        Err(ModelError::discard(format!(
            "at t = {} s the wheels could not be brought to {:?} rad/s ({r} rad/s off)",
            self.time_s, target
        )))
    }

    /// A copy of the whole state (`fmi2GetFMUstate`).
    pub fn save(&self) -> Box<Self> {
        Box::new(self.clone())
    }

    /// Back to a saved state.
    pub fn restore(&mut self, saved: &Self) {
        *self = saved.clone();
    }
}
