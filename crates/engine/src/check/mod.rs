//! Scene checks: a run's summary against the scene's expectations (`tvdsim check`), and the JUnit
//! XML report CI systems read.

mod expect;
mod junit;

pub use expect::{CheckResult, check};
pub use junit::{SuiteCase, junit_xml};
