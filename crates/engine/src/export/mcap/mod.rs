//! A run as an MCAP file with Foxglove's protobuf schemas, for Foxglove, Lichtblick and the Rerun
//! viewer: the frame tree (`foxglove.FrameTransforms`), the 3-D scene (`foxglove.SceneUpdate`:
//! pad, body, wheels, trajectory, tire-force arrows), every CSV quantity on plot topics, and the
//! scene, its summary and the hashes of the files the run read as metadata. Plain data in ([`McapRun`]), bytes out ([`encode_mcap`]):
//! no simulation types, no file system.
//!
//! One job per submodule: `input` (what an export is made of), `plots` (the plot topics'
//! messages), `frames` (the frame tree), `entities` (the 3-D scene), `metadata`, and `writer`
//! (schemas, channels, log times and the file).

mod entities;
mod frames;
mod input;
mod metadata;
mod plots;
mod writer;

pub use entities::{ARROW_M_PER_N, TRAJECTORY_PIECE_SAMPLES};
pub use frames::{CHASSIS_FRAME, WORLD_FRAME, hub_frame, wheel_frame};
pub use input::{CORNERS, CarShape, FileRecord, McapRun, Tick};
pub use plots::{
    ActuatorMode, ActuatorState, BodyState, CommandState, ShaftState, WheelState, YawControlState,
};
pub use writer::{McapError, McapStats, SCENE_TOPIC, TF_TOPIC, encode_mcap};
