//! docs/scene-format.md against the schema, so the page cannot go stale: every field a scene
//! holds (the defaults of every driveline kind and every shipped scene, which between them use
//! every maneuver kind, surface, controller and expectation) has a row, and every row names a
//! field that exists. A field's path is written as RON nests it: an enum variant's name is left
//! out (`maneuver.kind.speed_kmh`), a list's elements are `[]` (`surface.regions[].x_m`).

use std::collections::BTreeSet;
use std::path::Path;

use serde_json::Value;
use tvdsim_engine::driveline::{DrivelineKind, DrivelineSpec};
use tvdsim_engine::scene::{Scene, load_scene, parse_scene};

use crate::common::{files_under, repo};

/// The header of the page's field tables (other tables, such as the old forms', are not read).
const FIELD_HEADER: &str = "| field | unit | range | default | meaning |";

/// The first column of every field table's rows, without its backticks.
fn documented_paths(page: &str) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    let mut in_table = false;
    for line in page.lines() {
        let line = line.trim();
        if line == FIELD_HEADER {
            in_table = true;
            continue;
        }
        if !line.starts_with('|') {
            in_table = false;
            continue;
        }
        if !in_table || line.starts_with("| ---") || line.starts_with("|---") {
            continue;
        }
        let first = line.split('|').nth(1).unwrap_or("").trim();
        let path = first.trim_matches('`');
        assert!(
            first.starts_with('`') && first.ends_with('`') && !path.is_empty(),
            "docs/scene-format.md: a field row's first column must be a path in backticks: {line}"
        );
        out.insert(path.to_string());
    }
    out
}

/// Whether a JSON key is an enum variant's name (the schema's fields are snake_case, its
/// externally tagged variants CamelCase).
fn is_variant(key: &str) -> bool {
    key.starts_with(|c: char| c.is_ascii_uppercase())
}

/// Every field path in `v` (a scene as JSON), parents included.
fn field_paths(v: &Value, prefix: &str, out: &mut BTreeSet<String>) {
    match v {
        Value::Object(map) => {
            for (k, child) in map {
                if is_variant(k) {
                    field_paths(child, prefix, out);
                    continue;
                }
                let path = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                out.insert(path.clone());
                field_paths(child, &path, out);
            }
        }
        Value::Array(items) => {
            for item in items.iter().filter(|i| i.is_object()) {
                field_paths(item, &format!("{prefix}[]"), out);
            }
        }
        _ => {}
    }
}

/// Whether the scene reader takes a field at `path` (given a number there: a field that wants
/// something else is still known, and refused for its value, not its name).
fn reader_knows(path: &str) -> bool {
    if path.contains("[]") {
        return false;
    }
    let parts: Vec<&str> = path.split('.').collect();
    let mut text = "1.0".to_string();
    for part in parts.iter().rev() {
        text = format!("({part}: {text})");
    }
    match parse_scene(&text, Path::new("probe.ron")) {
        Ok(_) => true,
        Err(e) => !e.to_string().contains("unknown field"),
    }
}

/// The scenes whose fields the page must cover.
fn scenes() -> Vec<Scene> {
    let mut out: Vec<Scene> = DrivelineKind::ALL
        .into_iter()
        .map(|kind| Scene {
            driveline: DrivelineSpec::default_for(kind),
            ..Scene::default()
        })
        .collect();
    let files = files_under("scenes", ".ron");
    assert!(files.len() > 20, "the shipped scenes: {files:?}");
    out.extend(
        files
            .iter()
            .map(|f| load_scene(f).unwrap_or_else(|e| panic!("{e}"))),
    );
    out
}

#[test]
fn the_scene_format_page_documents_every_field_and_only_fields() {
    let page = std::fs::read_to_string(repo("docs/scene-format.md")).unwrap();
    let documented = documented_paths(&page);
    let mut held = BTreeSet::new();
    for scene in scenes() {
        field_paths(&serde_json::to_value(&scene).unwrap(), "", &mut held);
    }
    assert!(held.len() > 100, "{held:?}");
    let undocumented: Vec<&String> = held.difference(&documented).collect();
    assert!(
        undocumented.is_empty(),
        "fields with no row in docs/scene-format.md: {undocumented:#?}"
    );
    // An optional field left out when unset (a tire scaling factor) is in no scene's JSON: the
    // reader must know it.
    let stale: Vec<&String> = documented
        .difference(&held)
        .filter(|p| !reader_knows(p))
        .collect();
    assert!(
        stale.is_empty(),
        "rows of docs/scene-format.md that name no field of a scene: {stale:#?}"
    );
}

#[test]
fn the_page_reader_sees_a_missing_and_a_stale_row() {
    let page = format!(
        "{FIELD_HEADER}\n| --- | --- | --- | --- | --- |\n| `name` | | | | |\n| `gone` | | | | |\n\n\
         | older form | read as | note |\n| --- | --- | --- |\n| `old` | | |\n"
    );
    let documented = documented_paths(&page);
    assert_eq!(
        documented,
        BTreeSet::from(["name".to_string(), "gone".to_string()])
    );
    let mut held = BTreeSet::new();
    field_paths(
        &serde_json::json!({"name": "x", "maneuver": {"kind": {"StepSteer": {"speed_kmh": 80.0}}},
                            "surface": {"regions": [{"x_m": [0.0, 1.0]}]}}),
        "",
        &mut held,
    );
    assert!(reader_knows("tire.scaling.lcx"));
    assert!(!reader_knows("tire.scaling.lzz"));
    assert!(!reader_knows("vehicle.no_such_field"));
    assert_eq!(
        held,
        BTreeSet::from(
            [
                "name",
                "maneuver",
                "maneuver.kind",
                "maneuver.kind.speed_kmh",
                "surface",
                "surface.regions",
                "surface.regions[].x_m"
            ]
            .map(String::from)
        )
    );
}
