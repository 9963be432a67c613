//! Scene files (`scenes/*.ron`): the schema, and loading with exact error positions.

pub mod load;
pub mod schema;

pub use load::{SceneError, load_scene, parse_scene};
pub use schema::{Expectations, Maneuver, Outcome, Scene, Schedule};
