//! The paper's sensitivity study of the Rav-TVD: no steer, one brake from 0.2 s, lateral
//! displacement y at t = 5 s, with i_sl and i_ss varied by +/-10 % (each run with both brakes) and
//! each brake's maximum press-on force varied by +/-10 % (with its own brake).

use std::path::{Path, PathBuf};

use super::vehicle_runs::{run_plan, study_scene, trajectory};
use crate::analysis::RunResult;
use crate::driveline::DrivelineSpec;
use crate::export::plot::{Panel, save_panels};
use crate::scene::Scene;

pub const VARIATIONS_PCT: [i32; 3] = [-10, 0, 10];
pub const Y_AT_S: f64 = 5.0;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Parameter {
    ISl,
    ISs,
    ForceB1,
    ForceB2,
}

impl Parameter {
    pub const ALL: [Parameter; 4] = [
        Parameter::ISl,
        Parameter::ISs,
        Parameter::ForceB1,
        Parameter::ForceB2,
    ];

    pub fn code(self) -> &'static str {
        match self {
            Parameter::ISl => "i_sl",
            Parameter::ISs => "i_ss",
            Parameter::ForceB1 => "force_b1",
            Parameter::ForceB2 => "force_b2",
        }
    }

    /// The brakes this parameter is run with.
    fn brakes(self) -> &'static [usize] {
        match self {
            Parameter::ISl | Parameter::ISs => &[0, 1],
            Parameter::ForceB1 => &[0],
            Parameter::ForceB2 => &[1],
        }
    }
}

pub struct Row {
    pub parameter: Parameter,
    pub variation_pct: i32,
    pub brake: usize,
    pub result: RunResult,
}

impl Row {
    pub fn y_at_5s_m(&self) -> Option<f64> {
        self.result.summary.y_at.first().and_then(|(_, y)| *y)
    }
}

/// A row's scene: the calibration row of its brake (`rav_b1_no_steer` / `rav_b2_no_steer`), with
/// one parameter varied by `pct` percent.
fn scene(p: Parameter, pct: i32, brake: usize) -> Scene {
    let f = 1.0 + f64::from(pct) / 100.0;
    let mut s = study_scene(
        &format!("rav_b{}_no_steer", brake + 1),
        format!("table3-{}{pct:+}-B{}", p.code(), brake + 1),
        Y_AT_S,
    );
    s.output.y_at_s = vec![Y_AT_S];
    let DrivelineSpec::RavTvd(rav_tvd) = &mut s.driveline else {
        unreachable!("the calibration rows' scenes are Rav-TVD")
    };
    let rav = &mut rav_tvd.ratios;
    let m = &mut s.maneuver;
    let force = if brake == 0 {
        &mut m.actuator1_n
    } else {
        &mut m.actuator2_n
    };
    match p {
        Parameter::ISl => rav.i_sl *= f,
        Parameter::ISs => rav.i_ss *= f,
        Parameter::ForceB1 | Parameter::ForceB2 => force.scale(f),
    }
    s
}

pub fn run() -> anyhow::Result<Vec<Row>> {
    let plan: Vec<(Parameter, i32, usize)> = Parameter::ALL
        .iter()
        .flat_map(|&p| {
            p.brakes()
                .iter()
                .flat_map(move |&b| VARIATIONS_PCT.iter().map(move |&v| (p, v, b)))
        })
        .collect();
    Ok(run_plan(plan, |&(p, v, b)| scene(p, v, b))?
        .into_iter()
        .map(|((parameter, variation_pct, brake), result)| Row {
            parameter,
            variation_pct,
            brake,
            result,
        })
        .collect())
}

pub fn to_json(rows: &[Row]) -> serde_json::Value {
    serde_json::Value::Array(
        rows.iter()
            .map(|r| {
                serde_json::json!({
                    "parameter": r.parameter.code(),
                    "variation_pct": r.variation_pct,
                    "brake": format!("B{}", r.brake + 1),
                    "y_at_5s_m": r.y_at_5s_m(),
                })
            })
            .collect(),
    )
}

pub fn format_report(rows: &[Row]) -> String {
    let mut s = String::from(
        "Rav-TVD sensitivity (paper Table 3): no steer, brake from 0.2 s, y at 5 s (m); \
         y < 0 is a turn to the right (B1), y > 0 to the left (B2). The paper's values are the \
         test of the model and are not reproduced here.\n",
    );
    s.push_str(&format!(
        "{:<10} {:<6} {:>10} {:>10} {:>10}\n",
        "parameter", "brake", "-10 %", "0 %", "+10 %"
    ));
    for p in Parameter::ALL {
        for &b in p.brakes() {
            let cell = |v: i32| {
                rows.iter()
                    .find(|r| r.parameter == p && r.brake == b && r.variation_pct == v)
                    .and_then(Row::y_at_5s_m)
                    .map_or("-".to_string(), |y| format!("{y:+.3}"))
            };
            s.push_str(&format!(
                "{:<10} B{:<5} {:>10} {:>10} {:>10}\n",
                p.code(),
                b + 1,
                cell(-10),
                cell(0),
                cell(10)
            ));
        }
    }
    s
}

pub fn write_outputs(rows: &[Row], dir: &Path) -> anyhow::Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir)?;
    let panels: Vec<Panel> = Parameter::ALL
        .iter()
        .map(|&p| {
            let series = rows
                .iter()
                .filter(|r| r.parameter == p)
                .map(|r| {
                    trajectory(
                        format!("B{} {:+} %", r.brake + 1, r.variation_pct),
                        &r.result,
                    )
                })
                .collect();
            Panel::new(
                &format!("{} varied, no steer", p.code()),
                "x (m)",
                "y (m)",
                series,
            )
        })
        .collect();
    let path = dir.join("table3.png");
    save_panels(&path, &panels, 2, (1400, 1000))?;
    Ok(vec![path])
}
