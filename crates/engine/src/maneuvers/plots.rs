//! The suite's PNGs: understeer curves of every driveline on one plot (ISO 4138), and for the step
//! steer the yaw rate against the controller's reference, the sideslip and the actuator torques.

use std::path::Path;

use super::plan::Maneuver;
use crate::analysis::RunResult;
use crate::driveline::DrivelineKind;
use crate::export::plot::{Panel, Series, save_panels};

/// The few signals a plot needs of one run (t >= 0).
#[derive(Debug, Clone)]
pub(super) struct PlotRun {
    surface: String,
    controlled: bool,
    t_s: Vec<f64>,
    yaw_degps: Vec<f64>,
    yaw_ref_degps: Vec<f64>,
    sideslip_deg: Vec<f64>,
    torque_nm: [Vec<f64>; 2],
    ay_mps2: Vec<f64>,
    /// Steer minus the Ackermann steer L r / v (road-wheel deg), the understeer curve's ordinate.
    net_steer_deg: Vec<f64>,
}

impl PlotRun {
    pub(super) fn from_run(r: &RunResult, surface: &str, controlled: bool) -> Self {
        let h: Vec<_> = r.history.iter().filter(|s| s.t_s >= 0.0).collect();
        let l = r.scene.vehicle.wheelbase_m;
        let col = |f: &dyn Fn(&crate::sim::Sample) -> f64| h.iter().map(|s| f(s)).collect();
        PlotRun {
            surface: surface.to_string(),
            controlled,
            t_s: col(&|s| s.t_s),
            yaw_degps: col(&|s| s.yaw_rate_degps),
            yaw_ref_degps: col(&|s| s.yaw_rate_ref_degps),
            sideslip_deg: col(&|s| s.sideslip_deg),
            torque_nm: [
                col(&|s| s.actuators[0].torque_nm),
                col(&|s| s.actuators[1].torque_nm),
            ],
            ay_mps2: col(&|s| s.lateral_accel_mps2),
            net_steer_deg: col(&|s| {
                let v = s.speed_kmh / 3.6;
                if v > 0.5 {
                    s.command.steer_deg - (l * s.yaw_rate_degps.to_radians() / v).to_degrees()
                } else {
                    f64::NAN
                }
            }),
        }
    }

    fn label(&self, d: DrivelineKind) -> String {
        let c = if self.controlled {
            "yaw_rate"
        } else {
            "passive"
        };
        format!("{} {c}", d.code())
    }

    fn over_t(&self, label: String, y: &[f64]) -> Series {
        Series::new(
            label,
            self.t_s.iter().copied().zip(y.iter().copied()).collect(),
        )
    }
}

/// Writes `understeer.png` (dry circles) and `step_steer_dry.png` under `dir`.
pub(super) fn write_plots(
    dir: &Path,
    runs: &[(Maneuver, DrivelineKind, PlotRun)],
) -> anyhow::Result<()> {
    let circles: Vec<Series> = runs
        .iter()
        .filter(|(m, _, p)| *m == Maneuver::SteadyCircle && p.surface == "dry")
        .map(|(_, d, p)| {
            Series::new(
                p.label(*d),
                p.ay_mps2
                    .iter()
                    .copied()
                    .zip(p.net_steer_deg.iter().copied())
                    .collect(),
            )
        })
        .collect();
    if !circles.is_empty() {
        let panel = Panel::new(
            "Understeer curves, ISO 4138 steady circle (dry, 40 m)",
            "lateral acceleration (m/s^2)",
            "steer - Ackermann steer L r/v (road-wheel deg)",
            circles,
        );
        save_panels(&dir.join("understeer.png"), &[panel], 1, (1000, 700))?;
    }
    let steps: Vec<&(Maneuver, DrivelineKind, PlotRun)> = runs
        .iter()
        .filter(|(m, _, p)| *m == Maneuver::StepSteer && p.surface == "dry")
        .collect();
    if !steps.is_empty() {
        let mut yaw = Vec::new();
        let mut beta = Vec::new();
        let mut torque = Vec::new();
        for (_, d, p) in &steps {
            yaw.push(p.over_t(p.label(*d), &p.yaw_degps));
            if p.controlled {
                yaw.push(p.over_t(format!("{} r_ref", d.code()), &p.yaw_ref_degps));
                for a in 0..2 {
                    torque.push(
                        p.over_t(format!("{} actuator {}", d.code(), a + 1), &p.torque_nm[a]),
                    );
                }
            }
            beta.push(p.over_t(p.label(*d), &p.sideslip_deg));
        }
        let panels = [
            Panel::new(
                "Step steer (dry): yaw rate and reference",
                "t (s)",
                "yaw rate (deg/s)",
                yaw,
            ),
            Panel::new(
                "Step steer (dry): sideslip",
                "t (s)",
                "sideslip (deg)",
                beta,
            ),
            Panel::new(
                "Step steer (dry): actuator torques, controlled",
                "t (s)",
                "friction torque (N m)",
                torque,
            ),
        ];
        save_panels(&dir.join("step_steer_dry.png"), &panels, 1, (1000, 1500))?;
    }
    Ok(())
}
