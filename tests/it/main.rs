//! End-to-end tests of the `tvdsim` binary, one test binary (it links once): the command line, bad
//! input and exit codes, sweeps, replays, the maneuver table, MCAP read back by an independent
//! reader, the FMUs imported by FMPy, the Python package's own tests (pytest, against this binary), and the real window under
//! Xvfb. The engine's own integration tests are in `crates/engine/tests`.

mod common;

mod axles;
mod bad_input;
mod cli;
mod fmu;
mod maneuvers;
mod mcap;
mod presets;
mod python;
mod replay;
mod replay_files;
mod sweep;
#[cfg(feature = "window")]
mod window;
