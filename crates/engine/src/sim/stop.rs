//! What a run has seen (divergence, roll-over, spin) and the decision to end it.

use bevy::prelude::*;

use super::settings::SimSettings;
use super::telemetry::{Sample, Telemetry};

/// How long after a roll-over or spin the run goes on before stopping (s): long enough to see the
/// car land or come to rest in the output.
const AFTER_ROLLOVER_S: f64 = 1.5;
const AFTER_SPIN_S: f64 = 3.0;
/// A car sliding more than this sideslip angle at speed is spinning.
pub const SPIN_SIDESLIP_DEG: f64 = 45.0;
const SPIN_MIN_SPEED_KMH: f64 = 10.0;

/// What the run has seen, and whether it is over.
#[derive(Resource, Debug, Clone, Default)]
pub struct SimStatus {
    /// The run is over (or held while a restart waits): the tick's systems do not run.
    pub finished: bool,
    /// Scene time at which the state went non-finite.
    pub diverged_at_s: Option<f64>,
    /// Scene time at which the body was first upside down.
    pub rollover_at_s: Option<f64>,
    /// Scene time at which the sideslip first passed [`SPIN_SIDESLIP_DEG`] at speed.
    pub spin_at_s: Option<f64>,
    /// Why the run ended, in words.
    pub stop_reason: String,
    /// Ticks whose driveline stick/slip search hit its pass limit unsettled (see
    /// `driveline::StepReport::unsettled`): the run goes on, but says so in its summary.
    pub unsettled_steps: u64,
    /// Scene time of the first unsettled driveline step.
    pub first_unsettled_at_s: Option<f64>,
    /// Scene time at which the driveline's solve failed (`StepReport::solve_failed`); the run
    /// stops there as diverged.
    pub solve_failed_at_s: Option<f64>,
}

/// What the driveline's step of this tick reported, for [`decide_stop`].
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct DrivelineFlags {
    /// The stick/slip search did not settle.
    pub unsettled: bool,
    /// The KKT solve failed.
    pub solve_failed: bool,
}

/// Watches for divergence (a non-finite state or a failed driveline solve), roll-over and spin,
/// counts unsettled driveline steps, and decides when the run is over.
pub(super) fn decide_stop(
    settings: &SimSettings,
    status: &mut SimStatus,
    telemetry: &Telemetry,
    s: &Sample,
    t: f64,
    finite: bool,
    driveline: DrivelineFlags,
) -> Option<String> {
    if driveline.unsettled {
        status.unsettled_steps += 1;
        status.first_unsettled_at_s.get_or_insert(t);
    }
    if driveline.solve_failed {
        // Its speeds were kept, not solved: whatever follows would rest on a made-up state.
        status.diverged_at_s = Some(t);
        status.solve_failed_at_s = Some(t);
        return Some(format!("driveline solve failed at t = {t:.3} s"));
    }
    if !finite {
        status.diverged_at_s = Some(t);
        return Some(format!("state went non-finite at t = {t:.3} s"));
    }
    if status.rollover_at_s.is_none() && s.up_z < 0.0 {
        status.rollover_at_s = Some(t);
    }
    if status.spin_at_s.is_none()
        && s.speed_kmh > SPIN_MIN_SPEED_KMH
        && s.sideslip_deg.abs() > SPIN_SIDESLIP_DEG
    {
        status.spin_at_s = Some(t);
    }
    if let Some(tr) = status.rollover_at_s
        && t >= tr + AFTER_ROLLOVER_S
    {
        return Some(format!("rolled over at t = {tr:.2} s"));
    }
    if let Some(ts) = status.spin_at_s
        && t >= ts + AFTER_SPIN_S
    {
        return Some(format!("spun at t = {ts:.2} s"));
    }
    if let (Some(limit), Some(h0)) = (
        settings.scene.stop_after_turn_deg,
        telemetry.heading_at_zero_deg,
    ) && (s.heading_deg - h0).abs() >= limit
    {
        return Some(format!("turned {limit} degrees at t = {t:.2} s"));
    }
    if let Some(reason) = &telemetry.maneuver.stop {
        return Some(reason.clone());
    }
    if t >= settings.scene.duration_s - 0.5 * settings.dt_s() {
        return Some("reached the scene's duration".to_string());
    }
    None
}

/// Whether the run's tick systems should run.
pub(super) fn running(status: Res<SimStatus>) -> bool {
    !status.finished
}
