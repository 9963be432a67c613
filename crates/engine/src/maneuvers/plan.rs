//! The suite's runs: which scenes, in which order (stages that depend on earlier results), on all
//! cores, and the rows they give.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use rayon::prelude::*;
use serde::Serialize;

use super::plots::{PlotRun, write_plots};
use crate::analysis::maneuver::{DISPLACEMENT_FROM_A, SineWithDwellMetrics, sine_with_dwell_pass};
use crate::analysis::{MetricMap, RunResult, circle_duration_s, run_scene};
use crate::driveline::{DrivelineKind, DrivelineSpec};
use crate::files::{Existing, write_atomic};
use crate::scene::{
    DoubleLaneChange, ManeuverKind, Scene, SineWithDwell, SlowlyIncreasingSteer, SteadyCircle,
    SteerDirection, StepSteer, VehicleFile, launch_distance_m, min_launch_s,
};
use crate::vehicle::{ControlMode, SurfaceSpec};

/// The step steer's steady lateral acceleration (m/s^2; ISO 7401 clause 6.3: 4 m/s^2).
pub const STEP_STEER_TARGET_MPS2: f64 = 4.0;
/// The lane change's entry speeds tried (km/h): from 30 km/h up in [`LANE_CHANGE_SPEED_STEP_KMH`]
/// steps to 120 km/h (ISO 3888-2 clause 8 runs the course at a chosen entry speed; the result is
/// the highest one with no cone down, so the resolution is the step).
pub const LANE_CHANGE_SPEEDS_KMH: (f64, f64) = (30.0, 120.0);
/// The lane change's speed step (km/h).
pub const LANE_CHANGE_SPEED_STEP_KMH: f64 = 5.0;
/// FMVSS 126 S7.9.4: the series' final amplitude is the greater of 6.5 A and 270 degrees of
/// steering wheel, provided 6.5 A is at most 300 degrees (else 300 degrees).
const SINE_MAX_A: f64 = 6.5;
const SINE_FLOOR_DEG: f64 = 270.0;
const SINE_CAP_DEG: f64 = 300.0;

/// A maneuver of the suite, with the name `--maneuver` and the JSON use.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Maneuver {
    /// ISO 4138.
    SteadyCircle,
    /// ISO 7401.
    StepSteer,
    /// FMVSS 126 / UN R140.
    SineWithDwell,
    /// ISO 3888-2.
    DoubleLaneChange,
}

impl Maneuver {
    /// All four, in table order.
    pub const ALL: [Maneuver; 4] = [
        Maneuver::SteadyCircle,
        Maneuver::StepSteer,
        Maneuver::SineWithDwell,
        Maneuver::DoubleLaneChange,
    ];

    /// The snake-case name.
    pub fn name(self) -> &'static str {
        match self {
            Maneuver::SteadyCircle => "steady_circle",
            Maneuver::StepSteer => "step_steer",
            Maneuver::SineWithDwell => "sine_with_dwell",
            Maneuver::DoubleLaneChange => "double_lane_change",
        }
    }

    /// The maneuver named `s`, if any.
    pub fn from_name(s: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|m| m.name() == s)
    }

    /// The surfaces it runs on by default (the issue: dry and wet, split-mu for the step steer).
    pub fn default_surfaces(self) -> &'static [&'static str] {
        match self {
            Maneuver::StepSteer => &["dry", "wet", "split_mu"],
            _ => &["dry", "wet"],
        }
    }
}

/// What to run and where the files go.
#[derive(Debug, Clone)]
pub struct SuiteOptions {
    /// The maneuvers.
    pub maneuvers: Vec<Maneuver>,
    /// The drivelines.
    pub drivelines: Vec<DrivelineKind>,
    /// One surface for every maneuver instead of each maneuver's defaults.
    pub surface: Option<String>,
    /// Folder for the CSVs and PNGs.
    pub out_dir: PathBuf,
    /// The car and its tire (`VehicleFile::default()`: the paper's car with the built-in tire;
    /// `tvdsim maneuvers --vehicle` a preset's).
    pub car: VehicleFile,
}

/// One result of the suite: a JSON object of `tvdsim maneuvers --json`.
#[derive(Debug, Clone, Serialize)]
pub struct Row {
    /// `steady_circle`, `step_steer`, `sine_with_dwell` or `double_lane_change`.
    pub maneuver: String,
    /// SA, OD, SPC-TVD, STC-TVD, Rav-TVD.
    pub driveline: String,
    /// `passive` or `yaw_rate`.
    pub control: String,
    /// The surface's name.
    pub surface: String,
    /// The standard's pass mark, `None` where it has none (or the run could not be made).
    pub pass: Option<bool>,
    /// The metrics by name (null: not produced).
    pub metrics: MetricMap,
    /// The run's time series (relative to the working directory); `None` when nothing ran.
    pub csv: Option<String>,
    /// Sine with dwell: the steering-wheel amplitude (deg).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub amplitude_deg: Option<f64>,
    /// Sine with dwell: `left` or `right`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub direction: Option<String>,
    /// Why a row has no result ("no actuator", a run's error).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub note: Option<String>,
}

/// One run of the plan.
#[derive(Debug, Clone)]
pub(super) struct Job {
    maneuver: Maneuver,
    driveline: DrivelineKind,
    controlled: bool,
    surface: String,
    pub(super) kind: ManeuverKind,
    duration_s: f64,
    /// The target gradient: the passive car's, measured by its dry circle (stage 1), for a
    /// controlled run's controller and a passive run's reference; `None` for the circle itself
    /// (it measures against the gradient it measures) and where the circle gave none.
    gradient_deg_per_g: Option<f64>,
    /// Sine: amplitude over A.
    amplitude_over_a: Option<f64>,
    tag: String,
    car: Arc<VehicleFile>,
}

/// What a run left: its metrics, CSV path and, for the plotted maneuvers, its history.
pub(super) struct Done {
    job: Job,
    pub(super) metrics: Result<MetricMap, String>,
    csv: Option<String>,
    plot: Option<PlotRun>,
}

fn control_label(controlled: bool) -> &'static str {
    if controlled { "yaw_rate" } else { "passive" }
}

fn scene_of(job: &Job) -> anyhow::Result<Scene> {
    let mut s = Scene {
        name: format!(
            "{}-{}-{}-{}{}",
            job.maneuver.name(),
            job.driveline.code(),
            control_label(job.controlled),
            job.surface,
            job.tag
        ),
        driveline: DrivelineSpec::default_for(job.driveline),
        duration_s: job.duration_s,
        vehicle: job.car.vehicle.clone(),
        tire: job.car.tire.clone(),
        ..Scene::default()
    };
    s.surface = SurfaceSpec::named(&job.surface)
        .ok_or_else(|| anyhow::anyhow!("unknown surface {}", job.surface))?;
    s.maneuver.kind = job.kind.clone();
    s.output.y_at_s = vec![];
    s.output.sample_every_s = 0.01;
    // A passive run carries the controller's target too: its yaw-rate error is measured against
    // the reference the controlled run follows.
    s.control.understeer_gradient_deg_per_g = job.gradient_deg_per_g;
    if job.controlled {
        s.control.mode = ControlMode::YawRate;
    }
    if let Some(entry) = s.maneuver.kind.entry_speed_kmh() {
        // The shortest launch the kind accepts, to a tenth of a second.
        s.maneuver.launch_s = (min_launch_s(entry) * 10.0).ceil() / 10.0;
        let x0 = launch_distance_m(entry, s.maneuver.launch_s);
        // A surface's regions begin where the car is at t = 0: the launch is on dry asphalt,
        // and the maneuver drives onto the split-mu at speed.
        for r in &mut s.surface.regions {
            r.x_m.0 = r.x_m.0.max(x0);
        }
        if let ManeuverKind::DoubleLaneChange(k) = &mut s.maneuver.kind {
            // Two seconds at the entry speed on the path before the entry gate.
            k.approach_m = x0 + 2.0 * entry / 3.6;
        }
    }
    Ok(s)
}

fn file_stem(name: &str) -> String {
    crate::files::safe_file_stem(name)
}

pub(super) fn run_job(job: Job, out_dir: &Path, keep_history: bool) -> Done {
    let result = scene_of(&job).and_then(|s| run_scene(&s, |_| {}));
    match result {
        Err(e) => Done {
            job,
            metrics: Err(crate::files::error_chain(&*e)),
            csv: None,
            plot: None,
        },
        Ok(r) => {
            let csv = write_csv(&r, out_dir, job.maneuver);
            let metrics = r.summary.metrics.clone().unwrap_or_default();
            let plot = keep_history.then(|| PlotRun::from_run(&r, &job.surface, job.controlled));
            Done {
                job,
                metrics: Ok(metrics),
                csv: csv.ok(),
                plot,
            }
        }
    }
}

fn write_csv(r: &RunResult, out_dir: &Path, m: Maneuver) -> anyhow::Result<String> {
    let path = out_dir
        .join(m.name())
        .join(format!("{}.csv", file_stem(&r.summary.scene)));
    write_atomic(&path, Existing::Replace, |out| {
        crate::export::csv::write_csv(out, &r.shaft_names, &r.actuator_names, &r.history)
            .map_err(std::io::Error::from)
    })?;
    Ok(path.display().to_string())
}

fn run_all(jobs: Vec<Job>, out_dir: &Path, keep_history: bool) -> Vec<Done> {
    jobs.into_par_iter()
        .map(|j| run_job(j, out_dir, keep_history))
        .collect()
}

/// The sine-with-dwell amplitudes for a car of A = `a_deg` (steering-wheel degrees): 1.5 A up in
/// steps of 0.5 A to the final amplitude of FMVSS 126 S7.9.4, the greater of 6.5 A and 270
/// degrees, provided 6.5 A is at most 300 degrees; if any 0.5 A step up to 6.5 A passes 300
/// degrees, the final run is at 300 degrees. The last amplitude is that final one (a step less
/// than a degree below it is left out: it would repeat the final run).
pub fn sine_amplitudes_deg(a_deg: f64) -> Vec<f64> {
    let top = if SINE_MAX_A * a_deg <= SINE_CAP_DEG {
        (SINE_MAX_A * a_deg).max(SINE_FLOOR_DEG)
    } else {
        SINE_CAP_DEG
    };
    let mut out = Vec::new();
    let mut k = 3;
    // A step within a degree of the final amplitude would repeat the final run.
    while 0.5 * k as f64 * a_deg < top - 1.0 {
        out.push(0.5 * k as f64 * a_deg);
        k += 1;
    }
    out.push(top);
    out
}

pub(super) fn metric(m: &Result<MetricMap, String>, name: &str) -> Option<f64> {
    m.as_ref().ok().and_then(|m| m.get(name).copied().flatten())
}

/// Runs the whole plan; the rows come back in table order (maneuver, driveline, control, surface).
pub fn run_suite(opts: &SuiteOptions) -> anyhow::Result<Vec<Row>> {
    std::fs::create_dir_all(&opts.out_dir)?;
    let surfaces = |m: Maneuver| -> Vec<String> {
        match &opts.surface {
            Some(s) => vec![s.clone()],
            None => m.default_surfaces().iter().map(|s| s.to_string()).collect(),
        }
    };
    let car = Arc::new(opts.car.clone());
    let job = |maneuver, driveline, controlled, surface: &str, kind, duration_s| Job {
        maneuver,
        driveline,
        controlled,
        surface: surface.to_string(),
        kind,
        duration_s,
        gradient_deg_per_g: None,
        amplitude_over_a: None,
        tag: String::new(),
        car: Arc::clone(&car),
    };
    let circle = SteadyCircle::default();
    let circle_s = circle_duration_s(&circle);
    let sis = SlowlyIncreasingSteer::default();
    let needs_a = opts.maneuvers.contains(&Maneuver::SineWithDwell);

    // Stage 1: per driveline, the passive dry circle and the slowly increasing steer (A). The
    // circle always runs: its measured understeer gradient is the car's own, the controller's
    // target and the reference every passive row's yaw-rate error is measured against (its own
    // row measures against it too: `analysis::maneuver_metrics`), so no row falls back to the
    // single-track model's.
    let mut stage1 = Vec::new();
    for &d in &opts.drivelines {
        stage1.push(job(
            Maneuver::SteadyCircle,
            d,
            false,
            "dry",
            ManeuverKind::SteadyCircle(circle.clone()),
            circle_s,
        ));
        if needs_a {
            // 150 deg of steering wheel: past 0.375 g (the regression's top) for a car whose A
            // is up to ~110 deg; the ramp's remaining 120 deg are not needed.
            let mut j = job(
                Maneuver::SineWithDwell,
                d,
                false,
                "dry",
                ManeuverKind::SlowlyIncreasingSteer(sis.clone()),
                sis.start_s + 150.0 / sis.steer_rate_degps,
            );
            j.tag = "-slowly_increasing_steer".into();
            stage1.push(j);
        }
    }
    let stage1 = run_all(stage1, &opts.out_dir, true);
    let gradient = |d: DrivelineKind| {
        stage1
            .iter()
            .find(|x| x.job.driveline == d && x.job.maneuver == Maneuver::SteadyCircle)
            .and_then(|x| metric(&x.metrics, "understeer_gradient_deg_per_g"))
    };
    let a_deg = |d: DrivelineKind| {
        stage1
            .iter()
            .find(|x| x.job.driveline == d && x.job.maneuver == Maneuver::SineWithDwell)
            .and_then(|x| metric(&x.metrics, "steering_wheel_angle_a_deg"))
    };

    let mut rows = Vec::new();
    let mut all_plots = Vec::new();
    for m in opts.maneuvers.clone() {
        let mut jobs = Vec::new();
        let mut done = Vec::new();
        let mut missing = Vec::new();
        for &d in &opts.drivelines {
            for controlled in [false, true] {
                for surface in surfaces(m) {
                    if controlled && !d.has_actuators() {
                        missing.push((d, controlled, surface, "no actuator".to_string()));
                        continue;
                    }
                    let base = |kind, duration_s| {
                        let mut j = job(m, d, controlled, &surface, kind, duration_s);
                        j.gradient_deg_per_g = gradient(d);
                        j
                    };
                    match m {
                        Maneuver::SteadyCircle => {
                            if !controlled && surface == "dry" {
                                continue; // ran in stage 1
                            }
                            jobs.push(base(ManeuverKind::SteadyCircle(circle.clone()), circle_s));
                        }
                        Maneuver::StepSteer => {
                            let k = StepSteer::default();
                            jobs.push(base(ManeuverKind::StepSteer(k.clone()), k.start_s + 4.0));
                        }
                        Maneuver::SineWithDwell => {
                            let Some(a) = a_deg(d) else {
                                missing.push((
                                    d,
                                    controlled,
                                    surface.clone(),
                                    "no A: the slowly increasing steer gave none".into(),
                                ));
                                continue;
                            };
                            for amp in sine_amplitudes_deg(a) {
                                for dir in [SteerDirection::Left, SteerDirection::Right] {
                                    let k = SineWithDwell {
                                        amplitude_deg: amp,
                                        direction: dir,
                                        ..SineWithDwell::default()
                                    };
                                    let mut j = base(
                                        ManeuverKind::SineWithDwell(k.clone()),
                                        k.completion_of_steer_s() + 2.0,
                                    );
                                    j.amplitude_over_a = Some(amp / a);
                                    j.tag = format!("-{:.0}deg-{}", amp, dir.label());
                                    jobs.push(j);
                                }
                            }
                        }
                        Maneuver::DoubleLaneChange => {
                            let k = DoubleLaneChange::default();
                            // The run ends itself 20 m past the exit gate; 15 s is more than any entry speed
                            // tried needs to get there.
                            jobs.push(base(ManeuverKind::DoubleLaneChange(k), 15.0));
                        }
                    }
                }
            }
        }
        if m == Maneuver::SteadyCircle {
            done.extend(
                stage1
                    .iter()
                    .filter(|x| x.job.maneuver == Maneuver::SteadyCircle)
                    .filter(|_| opts.surface.as_deref().is_none_or(|s| s == "dry"))
                    .map(|x| Done {
                        job: x.job.clone(),
                        metrics: x.metrics.clone(),
                        csv: x.csv.clone(),
                        plot: x.plot.clone(),
                    }),
            );
        }
        match m {
            Maneuver::StepSteer => {
                // The steering-wheel angle for 4 m/s^2 is the passive car's on dry (ISO 7401
                // sizes the step on the test car's steady response); every run of that driveline
                // (controlled, wet, split-mu) gets the same driver input, so they compare.
                let probes: Vec<Job> = opts
                    .drivelines
                    .iter()
                    .map(|&d| {
                        let k = StepSteer::default();
                        let mut j = job(
                            m,
                            d,
                            false,
                            "dry",
                            ManeuverKind::StepSteer(k.clone()),
                            k.start_s + 4.0,
                        );
                        j.tag = "-probe".into();
                        j
                    })
                    .collect();
                let probes = run_all(probes, &opts.out_dir, false);
                let amplitude = |d: DrivelineKind| {
                    probes.iter().find(|x| x.job.driveline == d).and_then(|x| {
                        let ay = metric(&x.metrics, "steady_lateral_accel_mps2")?;
                        (ay > 0.1).then(|| {
                            (StepSteer::default().amplitude_deg * STEP_STEER_TARGET_MPS2 / ay)
                                .clamp(1.0, 720.0)
                        })
                    })
                };
                for j in &mut jobs {
                    if let (ManeuverKind::StepSteer(k), Some(a)) =
                        (&mut j.kind, amplitude(j.driveline))
                    {
                        k.amplitude_deg = a;
                    }
                }
                done.extend(run_all(jobs, &opts.out_dir, true));
            }
            Maneuver::DoubleLaneChange => {
                done.extend(super::lane_change::lane_change(jobs, &opts.out_dir))
            }
            _ => done.extend(run_all(jobs, &opts.out_dir, m == Maneuver::SteadyCircle)),
        }
        for (d, controlled, surface, note) in missing {
            rows.push(Row {
                maneuver: m.name().into(),
                driveline: d.code().into(),
                control: control_label(controlled).into(),
                surface,
                pass: None,
                metrics: MetricMap::new(),
                csv: None,
                amplitude_deg: None,
                direction: None,
                note: Some(note),
            });
        }
        for x in done {
            all_plots.extend(x.plot.iter().map(|p| (m, x.job.driveline, p.clone())));
            rows.push(row_of(x));
        }
    }
    rows.sort_by_key(|r| {
        (
            Maneuver::from_name(&r.maneuver).map(|m| m as usize),
            DrivelineKind::ALL
                .iter()
                .position(|k| k.code() == r.driveline),
            r.control.clone(),
            r.surface.clone(),
            r.direction.clone(),
            r.amplitude_deg.map(|a| (a * 1000.0) as i64),
        )
    });
    write_plots(&opts.out_dir, &all_plots)?;
    Ok(rows)
}

fn row_of(x: Done) -> Row {
    let j = &x.job;
    let (amplitude_deg, direction) = match &j.kind {
        ManeuverKind::SineWithDwell(k) => (Some(k.amplitude_deg), Some(k.direction.label().into())),
        _ => (None, None),
    };
    let pass = match (&x.metrics, j.maneuver) {
        (Err(_), _) => None,
        (Ok(m), Maneuver::SineWithDwell) => {
            let get = |k: &str| m.get(k).copied().flatten();
            let sm = SineWithDwellMetrics {
                bos_s: 0.0,
                cos_s: 0.0,
                yaw_rate_peak_degps: 0.0,
                yaw_ratio_1_00s: get("yaw_ratio_1_00s"),
                yaw_ratio_1_75s: get("yaw_ratio_1_75s"),
                lateral_displacement_m: get("lateral_displacement_m"),
            };
            Some(sine_with_dwell_pass(
                &sm,
                j.amplitude_over_a.unwrap_or(DISPLACEMENT_FROM_A),
            ))
        }
        (Ok(m), Maneuver::DoubleLaneChange) => m
            .get("cones_down")
            .copied()
            .flatten()
            .map(|_| m.get("max_entry_speed_kmh").copied().flatten().is_some()),
        _ => None,
    };
    let mut metrics = x.metrics.clone().unwrap_or_default();
    if let ManeuverKind::StepSteer(k) = &j.kind {
        metrics.insert("steering_wheel_angle_deg".into(), Some(k.amplitude_deg));
    }
    Row {
        maneuver: j.maneuver.name().into(),
        driveline: j.driveline.code().into(),
        control: control_label(j.controlled).into(),
        surface: j.surface.clone(),
        pass,
        metrics,
        csv: x.csv,
        amplitude_deg,
        direction,
        note: x.metrics.err(),
    }
}
