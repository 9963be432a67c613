//! Drivers that steer the car along a target path: pure models, no Bevy types. The scene's
//! maneuver kinds (steady circle, lane change) give the path; the sim's timeline asks the driver
//! for the tick's steer angle from the car's pose and speed (ISO world frame: x forward from the
//! start, y to the left).

mod path;
mod pure_pursuit;

pub use path::{PathPoint, TargetPath};
pub use pure_pursuit::PurePursuit;

#[cfg(test)]
mod tests;
