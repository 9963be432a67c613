//! The Gymnasium environments' fast path: one call a control step for every car of a simulator
//! (one [`Stepper`] or a [`BatchStepper`]), numbers in and numbers out, no dict.
//!
//! Per car and tick it writes the command the environment's driver and the agent's action make,
//! and after each tick it updates the reference yaw rate the agent is asked to track. What the
//! environment reads back is a row of [`FIELDS`] per car.
//!
//! - Drivers: `external` (the environment's steer, given each step, with the speed controller
//!   holding the environment's speed), `sine_with_dwell` (the scene's FMVSS 126 pattern at the
//!   amplitude the environment gives, the throttle released at its beginning of steer) and
//!   `path_follower` (the scene's ISO 3888-2 course followed by the engine's pure-pursuit driver,
//!   the throttle released at the entry gate). From t = 0 the last two are the engine's
//!   maneuver kinds' commands as `sim`'s timeline writes them (same functions, same inputs: the
//!   previous tick's sample and the run's maneuver trace), with the environment's actuators in
//!   place of the scene's schedules; the launch before it is the environment's (below).
//! - Actions, each in -1..1: `yaw_moment` (one number: the fraction of the driveline's yaw-moment
//!   envelope in that direction, through the engine's allocator) or `actuators` (one number per
//!   actuator: `max(a, 0)` times the scene's `control.max_actuator_force_n`). SA and OD have no
//!   actuator: the action changes nothing.
//! - The reference: the engine's yaw controller's ([`reference_yaw_rate_radps`] of the shaped
//!   steer, [`first_order_step`] with the scene's `control.reference_time_constant_s`, the target
//!   understeer gradient of [`YawController::target_gradient_rad_per_mps2`], the grip bound
//!   [`grip_bound_radps`] with the tire's nominal friction times the mean friction scale under the
//!   wheels in contact), updated after every tick from its sample (for the external driver's
//!   steer, held through a step, once a step with the lag over the whole step: the same for a
//!   held input, to rounding).
//! - Episodes: the first episode runs the launch (from rest to the entry speed at the launch
//!   acceleration, the maneuver kinds' ramp: their 1.5 m/s^2 unless the environment asks for
//!   less on a slippery road, then held to t = 0), once, on a car of its own, and keeps the car's
//!   state at t = 0 ([`CarSnapshot`]); every episode of every car starts from that state. Through the launch the path
//!   follower follows its course; the other drivers hold the start line (y = 0) with the same
//!   pure-pursuit driver, so that a split-mu launch does not turn the car before its episode.

use tvdsim_engine::scene::{LAUNCH_ACCEL_MPS2, ManeuverKind, Scene, SineWithDwell, SteerDirection};
use tvdsim_engine::sim::{Actuators, CarSnapshot, Drive, StepCommand, Stepper};
use tvdsim_engine::vehicle::{
    Car, FAR_M, PurePursuit, TargetPath, first_order_step, grip_bound_radps,
    reference_yaw_rate_radps,
};

pub use super::cars::Cars;
pub use super::facts::Facts;

/// The numbers of each car's row, in order; the first seven are the environments'
/// observation's first entries, so that they are one slice of the row.
pub const FIELDS: [&str; 19] = [
    "yaw_rate_error_radps",
    "sideslip_rad",
    "yaw_rate_radps",
    "yaw_rate_ref_radps",
    "steer_rad",
    "speed_mps",
    "lateral_accel_mps2",
    "t_s",
    "x_m",
    "y_m",
    "heading_rad",
    "actuator1_force_n",
    "actuator2_force_n",
    "yaw_moment_request_nm",
    "drive_torque_nm",
    "path_error_m",
    "cones_down",
    "stop_code",
    "roll_rad",
];

/// `stop_code`: the run goes on.
const RUNNING: f64 = 0.0;
/// `stop_code`: the scene's duration was reached.
const DURATION: f64 = 1.0;
/// `stop_code`: the maneuver ended it (the lane change's course passed).
const MANEUVER_END: f64 = 2.0;
/// `stop_code`: the state went non-finite or the driveline's solve failed.
const DIVERGED: f64 = 3.0;
/// `stop_code`: the car rolled over.
const ROLLED_OVER: f64 = 4.0;
/// `stop_code`: the engine's own spin (sideslip past 45 degrees at speed, 3 s on).
const SPUN: f64 = 5.0;

/// Who steers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Driver {
    /// The environment's steer, the speed controller holding the speed.
    External,
    /// The scene's sine with dwell at the environment's amplitude.
    SineWithDwell,
    /// The scene's course, followed by the pure-pursuit driver.
    PathFollower,
}

impl Driver {
    /// The driver a name gives.
    pub fn named(name: &str) -> Option<Self> {
        Some(match name {
            "external" => Driver::External,
            "sine_with_dwell" => Driver::SineWithDwell,
            "path_follower" => Driver::PathFollower,
            _ => return None,
        })
    }
}

/// What an action sets.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Action {
    /// A fraction of the yaw-moment envelope, through the allocator.
    YawMoment,
    /// A fraction of the force limit per actuator.
    Actuators,
}

impl Action {
    /// The action a name gives.
    pub fn named(name: &str) -> Option<Self> {
        Some(match name {
            "yaw_moment" => Action::YawMoment,
            "actuators" => Action::Actuators,
            _ => return None,
        })
    }
}

/// One car's part of the fast path.
#[derive(Debug, Clone, Copy, Default)]
struct EnvCar {
    /// The steer through the reference's first-order lag (rad).
    shaped_steer_rad: f64,
    /// The reference yaw rate after the last tick (rad/s).
    yaw_rate_ref_radps: f64,
    /// The yaw moment the last action asked for (N m).
    moment_request_nm: f64,
    /// Whether the car has begun an episode.
    in_episode: bool,
}

/// The environments' fast path over a simulator's cars; see the module docs.
pub struct EnvCore {
    driver: Driver,
    action: Action,
    speed_kmh: f64,
    ticks: u32,
    launch_accel_mps2: f64,
    /// The start line the launch holds (the external and sine drivers).
    start_line: TargetPath,
    /// The facts of the first car (every car of an environment runs the same scene).
    pub facts: Facts,
    launch: Option<CarSnapshot>,
    cars: Vec<EnvCar>,
    commands: Vec<StepCommand>,
}

impl EnvCore {
    /// The fast path for `n` cars of `scene`, built as `car`, launched at `launch_accel_mps2`.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        driver: Driver,
        action: Action,
        speed_kmh: f64,
        ticks: u32,
        launch_accel_mps2: f64,
        scene: &Scene,
        car: &Car,
        n: usize,
    ) -> anyhow::Result<Self> {
        match (driver, &scene.maneuver.kind) {
            (Driver::External, _)
            | (Driver::SineWithDwell, ManeuverKind::SineWithDwell(_))
            | (Driver::PathFollower, ManeuverKind::DoubleLaneChange(_)) => {}
            (Driver::SineWithDwell, _) => {
                anyhow::bail!("driver sine_with_dwell needs a scene of maneuver kind SineWithDwell")
            }
            (Driver::PathFollower, _) => anyhow::bail!(
                "driver path_follower needs a scene of maneuver kind DoubleLaneChange"
            ),
        }
        anyhow::ensure!(
            ticks >= 1,
            "ticks = 0 (allowed: 1 or more physics ticks a step)"
        );
        anyhow::ensure!(
            (0.0..=250.0).contains(&speed_kmh),
            "speed_kmh = {speed_kmh} (allowed: 0 to 250 km/h)"
        );
        anyhow::ensure!(
            launch_accel_mps2 > 0.0 && launch_accel_mps2 <= LAUNCH_ACCEL_MPS2,
            "launch_accel_mps2 = {launch_accel_mps2} (allowed: above 0, up to the maneuver \
             kinds' {LAUNCH_ACCEL_MPS2} m/s^2)"
        );
        let entry_kmh = match &scene.maneuver.kind {
            ManeuverKind::SineWithDwell(k) => k.speed_kmh,
            ManeuverKind::DoubleLaneChange(k) => k.entry_speed_kmh,
            _ => speed_kmh,
        };
        let need_s = entry_kmh / 3.6 / launch_accel_mps2;
        anyhow::ensure!(
            scene.maneuver.launch_s >= need_s - 1e-9,
            "the scene's launch_s = {} s is too short to reach {entry_kmh} km/h at {} m/s^2 \
             (allowed: {need_s:.3} s or more)",
            scene.maneuver.launch_s,
            launch_accel_mps2
        );
        Ok(Self {
            driver,
            action,
            speed_kmh,
            ticks,
            launch_accel_mps2,
            start_line: TargetPath::new(vec![[-FAR_M, 0.0], [FAR_M, 0.0]], false),
            facts: Facts::of(scene, car),
            launch: None,
            cars: vec![EnvCar::default(); n],
            commands: vec![StepCommand::default(); n],
        })
    }

    /// Numbers in an action: 1 (a yaw moment) or 2 (one per actuator).
    pub fn action_width(&self) -> usize {
        match self.action {
            Action::YawMoment => 1,
            Action::Actuators => 2,
        }
    }

    /// One control step. `begin[i]` says what car `i` does: 0 runs the step's ticks with
    /// `driver_input[i]` and its action (the [`Self::action_width`] numbers from
    /// `actions[i * width]`, each clipped to -1..1); 1 starts an episode (its row is the
    /// episode's start, no tick of its counts); 2 holds (in a call where no car steps: a
    /// same-step autoreset's second call). Returns every car's row of [`FIELDS`].
    pub fn step(
        &mut self,
        cars: &mut dyn Cars,
        driver_input: &[f64],
        actions: &[f64],
        begin: &[u8],
    ) -> anyhow::Result<Vec<f64>> {
        let n = cars.len();
        let w = self.action_width();
        anyhow::ensure!(
            driver_input.len() == n && actions.len() == w * n && begin.len() == n,
            "env_step: {} driver inputs, {} action numbers and {} begin flags for {n} cars \
             (allowed: {n}, {} and {n})",
            driver_input.len(),
            actions.len(),
            begin.len(),
            w * n
        );
        let stepping: Vec<bool> = begin.iter().map(|&b| b == 0).collect();
        if let Some(bad) = begin.iter().position(|&b| b > 2) {
            anyhow::bail!(
                "car {bad}: begin = {} (allowed: 0 step, 1 begin, 2 hold)",
                begin[bad]
            );
        }
        if stepping.iter().any(|&s| s)
            && let Some(held) = begin.iter().position(|&b| b == 2)
        {
            anyhow::bail!(
                "car {held} holds in a step other cars take (allowed: hold only in a call where \
                 no car steps: the cars of one World tick together)"
            );
        }
        for i in (0..n).filter(|&i| stepping[i]) {
            anyhow::ensure!(
                self.cars[i].in_episode,
                "car {i} has no episode to step: begin one first"
            );
            anyhow::ensure!(
                driver_input[i].is_finite(),
                "car {i}: the driver's input is {} (allowed: a finite number)",
                driver_input[i]
            );
            for (a, x) in actions[w * i..w * (i + 1)].iter().enumerate() {
                anyhow::ensure!(
                    x.is_finite(),
                    "car {i}: action[{a}] = {x} (allowed: a finite number, -1 to 1)"
                );
            }
        }
        if stepping.iter().any(|&s| s) {
            for i in 0..n {
                let a = &actions[w * i..w * (i + 1)];
                self.cars[i].moment_request_nm = if stepping[i] { self.moment_of(a) } else { 0.0 };
            }
            if self.driver == Driver::External {
                // The steer holds through the step: one call of all its ticks, and the
                // reference's lag stepped over the whole step (for a held input the same as
                // tick by tick, to rounding).
                for i in 0..n {
                    self.commands[i] = if stepping[i] {
                        let mut c = self.drive_command(cars, i, cars.time_s(i), driver_input[i]);
                        c.actuators = self.actuators_of(i, &actions[w * i..w * (i + 1)]);
                        c
                    } else {
                        // A car about to begin an episode: its ticks do not count.
                        StepCommand::default()
                    };
                }
                cars.tick(&self.commands, self.ticks)?;
                let step_s = f64::from(self.ticks) * self.facts.dt_s;
                for i in (0..n).filter(|&i| stepping[i]) {
                    self.update_reference(cars, i, step_s);
                }
            } else {
                // The scene's drivers steer tick by tick, from the last sample.
                for _ in 0..self.ticks {
                    for i in 0..n {
                        self.commands[i] = if stepping[i] {
                            let mut c =
                                self.drive_command(cars, i, cars.time_s(i), driver_input[i]);
                            c.actuators = self.actuators_of(i, &actions[w * i..w * (i + 1)]);
                            c
                        } else {
                            StepCommand::default()
                        };
                    }
                    cars.tick(&self.commands, 1)?;
                    for i in (0..n).filter(|&i| stepping[i]) {
                        self.update_reference(cars, i, self.facts.dt_s);
                    }
                }
            }
        }
        if begin.contains(&1) {
            let launch = match self.launch.take() {
                Some(l) => l,
                None => self.run_launch(cars)?,
            };
            for i in (0..n).filter(|&i| begin[i] == 1) {
                cars.restore(i, &launch)?;
                self.cars[i] = EnvCar {
                    in_episode: true,
                    ..EnvCar::default()
                };
                self.start_reference(cars, i);
            }
            self.launch = Some(launch);
        }
        let mut out = Vec::with_capacity(n * FIELDS.len());
        for i in 0..n {
            self.row(cars, i, &mut out);
        }
        Ok(out)
    }

    /// Runs the launch of the cars' scene on a car of its own (a [`Stepper`] of car 0's scene:
    /// one car, whatever the batch's size), steered by the driver, the actuators open, and keeps
    /// its state at t = 0.
    fn run_launch(&self, cars: &dyn Cars) -> anyhow::Result<CarSnapshot> {
        let mut car = Stepper::new(cars.scene(0))?;
        // Whole ticks to t >= 0: the first episode step starts in the measured part.
        let launch_ticks = (car.scene().maneuver.launch_s / self.facts.dt_s - 1e-9).ceil() as u64;
        let mut command = [StepCommand::default()];
        for _ in 0..launch_ticks {
            command[0] = self.drive_command(&car, 0, Cars::time_s(&car, 0), 0.0);
            Cars::tick(&mut car, &command, 1)?;
        }
        Cars::snapshot(&car, 0)
    }

    /// The driver's steer and drive for car `i`'s tick at scene time `t_s`, as the maneuver
    /// kind's timeline writes them (`input`: the external steer, or the sine's signed amplitude).
    fn drive_command(&self, cars: &dyn Cars, i: usize, t_s: f64, input: f64) -> StepCommand {
        let scene = cars.scene(i);
        let launch_s = scene.maneuver.launch_s;
        // The maneuver kinds' launch (`scene::launch_speed_kmh`, the same expression) at the
        // environment's acceleration.
        let launching = |entry_kmh: f64| {
            if t_s < 0.0 {
                (self.launch_accel_mps2 * 3.6 * (t_s + launch_s)).clamp(0.0, entry_kmh)
            } else {
                entry_kmh
            }
        };
        let mut c = StepCommand::default();
        match (self.driver, &scene.maneuver.kind) {
            (Driver::SineWithDwell, ManeuverKind::SineWithDwell(k)) => {
                let k = SineWithDwell {
                    amplitude_deg: input.abs(),
                    direction: if input < 0.0 {
                        SteerDirection::Right
                    } else {
                        SteerDirection::Left
                    },
                    ..k.clone()
                };
                c.steer_deg = if t_s < 0.0 {
                    self.follow(cars, i, &self.start_line, 1.0, 4.0)
                } else {
                    k.steering_wheel_deg(t_s) / scene.vehicle.steering_ratio
                };
                c.drive = if t_s >= k.start_s {
                    // Throttle released at the beginning of steer: coasting.
                    Drive::Throttle(0.0)
                } else {
                    Drive::TargetSpeedKmh(launching(k.speed_kmh))
                };
            }
            (Driver::PathFollower, ManeuverKind::DoubleLaneChange(k)) => {
                let trace = &cars.telemetry(i).maneuver;
                c.steer_deg = trace.path.as_ref().map_or(0.0, |path| {
                    self.follow(cars, i, path, k.look_ahead_s, k.min_look_ahead_m)
                });
                c.drive = if trace.entry.is_some() {
                    // Throttle released at the entry gate.
                    Drive::Throttle(0.0)
                } else {
                    Drive::TargetSpeedKmh(launching(k.entry_speed_kmh))
                };
            }
            _ => {
                c.steer_deg = if t_s < 0.0 {
                    self.follow(cars, i, &self.start_line, 1.0, 4.0)
                } else {
                    input
                };
                c.drive = Drive::TargetSpeedKmh(launching(self.speed_kmh));
            }
        }
        c
    }

    /// The pure-pursuit driver's steer (degrees) for car `i` on `path`, from its last sample, as
    /// `sim`'s timeline steers a path kind (0 before the first sample).
    fn follow(
        &self,
        cars: &dyn Cars,
        i: usize,
        path: &TargetPath,
        look_ahead_s: f64,
        min_look_ahead_m: f64,
    ) -> f64 {
        let Some(s) = cars.sample(i) else {
            return 0.0;
        };
        let driver = PurePursuit {
            look_ahead_s,
            min_look_ahead_m,
            wheelbase_m: self.facts.wheelbase_m,
        };
        driver.steer_deg_from_cg(
            path,
            [s.x_m, s.y_m],
            s.heading_deg,
            self.facts.cg_to_rear_m,
            s.speed_kmh,
        )
    }

    /// The yaw moment an action asks for (N m): the fraction of the envelope that way (0 for
    /// the actuators' action).
    fn moment_of(&self, a: &[f64]) -> f64 {
        match self.action {
            Action::YawMoment => {
                let x = a[0].clamp(-1.0, 1.0);
                let [left, right] = self.facts.envelope_nm;
                if x >= 0.0 { x * left } else { x * right }
            }
            Action::Actuators => 0.0,
        }
    }

    /// The actuators' command of car `i`'s action.
    fn actuators_of(&self, i: usize, a: &[f64]) -> Actuators {
        match self.action {
            Action::YawMoment => Actuators::YawMomentNm(self.cars[i].moment_request_nm),
            Action::Actuators => {
                let f = self.facts.max_actuator_force_n;
                Actuators::ForcesN([0, 1].map(|k| a[k].clamp(-1.0, 1.0).max(0.0) * f))
            }
        }
    }

    /// The reference at an episode's start: the shaped steer where the steer is.
    fn start_reference(&mut self, cars: &dyn Cars, i: usize) {
        let steer = cars
            .sample(i)
            .map_or(0.0, |s| s.command.steer_deg.to_radians());
        self.cars[i].shaped_steer_rad = steer;
        self.cars[i].yaw_rate_ref_radps = self.reference(cars, i);
    }

    /// The reference after `dt_s` of the last command's steer: the steer through the lag over
    /// that time, then the reference of it.
    fn update_reference(&mut self, cars: &dyn Cars, i: usize, dt_s: f64) {
        let Some(s) = cars.sample(i) else { return };
        let f = &self.facts;
        self.cars[i].shaped_steer_rad = first_order_step(
            self.cars[i].shaped_steer_rad,
            s.command.steer_deg.to_radians(),
            f.reference_time_constant_s,
            dt_s,
        );
        self.cars[i].yaw_rate_ref_radps = self.reference(cars, i);
    }

    /// The reference yaw rate of car `i`'s last sample and shaped steer (rad/s).
    fn reference(&self, cars: &dyn Cars, i: usize) -> f64 {
        let Some(s) = cars.sample(i) else { return 0.0 };
        let f = &self.facts;
        let beta = s.sideslip_deg.to_radians();
        let v = s.speed_kmh / 3.6 * beta.cos();
        let (sum, n) = s
            .wheels
            .iter()
            .filter(|w| w.fz_n > 0.0)
            .fold((0.0, 0u32), |(a, n), w| (a + w.mu_scale, n + 1));
        if n == 0 || v < 0.5 {
            return 0.0;
        }
        let bound = grip_bound_radps(f.nominal_mu * sum / f64::from(n), f.grip_fraction, v);
        reference_yaw_rate_radps(
            v,
            self.cars[i].shaped_steer_rad,
            f.wheelbase_m,
            f.target_gradient_rad_per_mps2,
            bound,
        )
    }

    /// Car `i`'s row of [`FIELDS`] onto `out`.
    fn row(&self, cars: &dyn Cars, i: usize, out: &mut Vec<f64>) {
        let status = cars.status(i);
        let trace = &cars.telemetry(i).maneuver;
        let stop_code = if !status.finished {
            RUNNING
        } else if status.diverged_at_s.is_some() {
            DIVERGED
        } else if status.rollover_at_s.is_some() {
            ROLLED_OVER
        } else if status.spin_at_s.is_some() {
            SPUN
        } else if trace.stop.is_some() {
            MANEUVER_END
        } else {
            DURATION
        };
        let e = &self.cars[i];
        let Some(s) = cars.sample(i) else {
            out.extend(std::iter::repeat_n(0.0, FIELDS.len()));
            return;
        };
        let r = s.yaw_rate_degps.to_radians();
        out.extend_from_slice(&[
            e.yaw_rate_ref_radps - r,
            s.sideslip_deg.to_radians(),
            r,
            e.yaw_rate_ref_radps,
            s.command.steer_deg.to_radians(),
            s.speed_kmh / 3.6,
            s.lateral_accel_mps2,
            s.t_s,
            s.x_m,
            s.y_m,
            s.heading_deg.to_radians(),
            s.actuators[0].force_n,
            s.actuators[1].force_n,
            e.moment_request_nm,
            s.drive_torque_nm,
            trace.path_error_m,
            trace.cones_down.len() as f64,
            stop_code,
            s.roll_deg.to_radians(),
        ]);
    }

    /// Every car's episode is over (the simulator was reset): the next call must begin them.
    pub fn forget_episodes(&mut self) {
        for c in &mut self.cars {
            c.in_episode = false;
        }
    }

    /// Car `i`'s episode is over (its slot was reset).
    pub fn forget_episode(&mut self, i: usize) {
        if let Some(c) = self.cars.get_mut(i) {
            c.in_episode = false;
        }
    }

    /// The cones car `i` has knocked down, by id.
    pub fn cones_down(cars: &dyn Cars, i: usize) -> Vec<usize> {
        cars.telemetry(i)
            .maneuver
            .cones_down
            .iter()
            .map(|c| c.id)
            .collect()
    }
}
