//! The run's context as MCAP metadata records (key-value text a viewer lists beside the data):
//! the scene that ran, its summary, and how log time maps to scene time.

use std::collections::BTreeMap;

use super::input::McapRun;

/// The records `scene` (its name and RON text), `summary` (the run summary's JSON), `tvdsim`
/// (the program's version and the scene time at log time 0) and `files` (per file the run read,
/// `<role>.path`, `<role>.sha256` and `<role>.bytes`: `tire.file.sha256`; empty for the
/// built-in tire).
pub fn metadata_records(run: &McapRun) -> Vec<::mcap::records::Metadata> {
    let record = |name: &str, pairs: &[(&str, String)]| ::mcap::records::Metadata {
        name: name.to_string(),
        metadata: pairs
            .iter()
            .map(|(k, v)| (k.to_string(), v.clone()))
            .collect::<BTreeMap<_, _>>(),
    };
    let files: Vec<(String, String)> = run
        .files
        .iter()
        .flat_map(|f| {
            [
                (format!("{}.path", f.role), f.path.clone()),
                (format!("{}.sha256", f.role), f.sha256.clone()),
                (format!("{}.bytes", f.role), f.bytes.to_string()),
            ]
        })
        .collect();
    let files: Vec<(&str, String)> = files.iter().map(|(k, v)| (k.as_str(), v.clone())).collect();
    vec![
        record(
            "scene",
            &[
                ("name", run.scene_name.to_string()),
                ("ron", run.scene_ron.to_string()),
            ],
        ),
        record("summary", &[("json", run.summary_json.to_string())]),
        record(
            "tvdsim",
            &[
                ("version", env!("CARGO_PKG_VERSION").to_string()),
                // How a reader gets scene time back: t_s = this + log_time / 1e9.
                (
                    "scene_time_at_log_time_zero_s",
                    format!("{}", run.start_time_s),
                ),
            ],
        ),
        record("files", &files),
    ]
}
