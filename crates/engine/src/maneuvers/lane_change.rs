//! The double lane change's entry-speed search (ISO 3888-2 clause 8: the highest entry speed
//! with no cone down).

use std::path::Path;

use rayon::prelude::*;

use super::plan::{Done, Job, LANE_CHANGE_SPEED_STEP_KMH, LANE_CHANGE_SPEEDS_KMH, metric, run_job};
use crate::analysis::maneuver::double_lane_change_pass;
use crate::scene::ManeuverKind;

/// The lane change for each job: entry speeds stepped up until a cone falls; the row is the last
/// speed with none down (the metrics of that run, `max_entry_speed_kmh` added).
pub(super) fn lane_change(jobs: Vec<Job>, out_dir: &Path) -> Vec<Done> {
    jobs.into_par_iter()
        .map(|job| {
            let (lo, hi) = LANE_CHANGE_SPEEDS_KMH;
            let mut best: Option<(f64, Done)> = None;
            let mut last = None;
            let mut v = lo;
            while v <= hi + 1e-9 {
                let mut j = job.clone();
                if let ManeuverKind::DoubleLaneChange(k) = &mut j.kind {
                    k.entry_speed_kmh = v;
                }
                let d = run_job(j, out_dir, false);
                let cones = metric(&d.metrics, "cones_down");
                // A run counts only if the car reached the course (crossed its entry gate): a car
                // that spun before it has knocked no cone and passed nothing.
                let entered = metric(&d.metrics, "entry_speed_kmh").is_some();
                match cones {
                    Some(c) if entered && double_lane_change_pass(c as u32) => best = Some((v, d)),
                    _ => {
                        last = Some(d);
                        break;
                    }
                }
                v += LANE_CHANGE_SPEED_STEP_KMH;
            }
            match (best, last) {
                (Some((v, mut d)), _) => {
                    if let Ok(m) = &mut d.metrics {
                        m.insert("max_entry_speed_kmh".into(), Some(v));
                    }
                    d
                }
                (None, Some(mut d)) => {
                    if let Ok(m) = &mut d.metrics {
                        m.insert("max_entry_speed_kmh".into(), None);
                    }
                    d
                }
                (None, None) => run_job(job, out_dir, false),
            }
        })
        .collect()
}
