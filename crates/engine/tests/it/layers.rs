//! The engine's layer rule (its `src/lib.rs`), held by reading the sources: every `crate::<module>` path (and
//! every `super::` path that climbs out of a top-level module) in a top-level module names a module
//! of a lower layer or the module itself. A new import that points up or sideways fails here.

use std::collections::BTreeMap;
use std::path::Path;

use crate::common::{files_under, repo};

/// The layers of the engine's `src/lib.rs`, lowest (layer 0) first; layer 0 is the model crates it
/// re-exports under these names.
const LAYERS: &[&[&str]] = &[
    &["files", "driveline", "tire"],
    &["vehicle"],
    &["scene"],
    &["sim"],
    &["analysis", "export"],
    &["replay"],
    &["check", "study", "sweep", "maneuvers"],
];

fn layer_of(module: &str) -> Option<usize> {
    LAYERS.iter().position(|l| l.contains(&module))
}

/// The top-level module a source file belongs to (`src/sim/plugin.rs` -> `sim`).
fn module_of(src: &Path, file: &Path) -> Option<String> {
    let rel = file.strip_prefix(src).ok()?;
    let first = rel.components().next()?.as_os_str().to_string_lossy();
    let name = first.trim_end_matches(".rs").to_string();
    (name != "lib" && name != "main").then_some(name)
}

/// Every `crate::name` in the text, outside line comments.
fn crate_paths(text: &str) -> Vec<(usize, String)> {
    let mut out = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let code = line.split("//").next().unwrap_or("");
        let mut rest = code;
        while let Some(i) = rest.find("crate::") {
            let after = &rest[i + 7..];
            let name: String = after
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                .collect();
            // `use crate::{a, b}` names several modules at once.
            if name.is_empty() && after.starts_with('{') {
                let inner = &after[1..after.find('}').unwrap_or(after.len())];
                for part in inner.split(',') {
                    let m: String = part
                        .trim()
                        .chars()
                        .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                        .collect();
                    if !m.is_empty() {
                        out.push((n + 1, m));
                    }
                }
            } else if !name.is_empty() {
                out.push((n + 1, name));
            }
            rest = &rest[i + 7..];
        }
    }
    out
}

/// How many `super::` lead from this file's module to the crate root (`src/sim/plugin.rs`: 2,
/// `src/sim/mod.rs` and `src/files.rs`: 1).
fn module_depth(src: &Path, file: &Path) -> usize {
    let rel = file.strip_prefix(src).unwrap();
    let n = rel.components().count();
    if rel.file_name().is_some_and(|f| f == "mod.rs") {
        n - 1
    } else {
        n
    }
}

/// Every `super::super::...::name` in the text: its line, how many `super::` and the name after.
fn super_paths(text: &str) -> Vec<(usize, usize, String)> {
    let mut out = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let code = line.split("//").next().unwrap_or("");
        let mut rest = code;
        while let Some(i) = rest.find("super::") {
            let mut after = &rest[i..];
            let mut supers = 0;
            while let Some(r) = after.strip_prefix("super::") {
                supers += 1;
                after = r;
            }
            let name: String = after
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                .collect();
            out.push((n + 1, supers, name));
            rest = after;
        }
    }
    out
}

#[test]
fn layers_import_only_downward() {
    let src = repo("crates/engine/src");
    let files = files_under("crates/engine/src", ".rs");
    let mut wrong = Vec::new();
    let mut seen: BTreeMap<String, usize> = BTreeMap::new();
    for file in &files {
        let Some(module) = module_of(&src, file) else {
            continue;
        };
        let Some(own) = layer_of(&module) else {
            wrong.push(format!(
                "{}: module `{module}` is in no layer",
                file.display()
            ));
            continue;
        };
        let text = std::fs::read_to_string(file).unwrap();
        // `super::super::scene` from `src/sim/plugin.rs` climbs to the crate root and down again:
        // the same import. A chain of `super::` reaches the root once it is as long as the file's
        // module depth (inline modules only make it deeper, so this never flags too much).
        let depth = module_depth(&src, file);
        for (line, supers, target) in super_paths(&text) {
            if supers >= depth && target != module && layer_of(&target).is_some() {
                wrong.push(format!(
                    "{}:{line}: `{module}` reaches `{target}` through super::",
                    file.display()
                ));
            }
        }
        for (line, target) in crate_paths(&text) {
            *seen.entry(format!("{module} -> {target}")).or_default() += 1;
            if target == module {
                continue;
            }
            match layer_of(&target) {
                Some(l) if l < own => {}
                Some(l) => wrong.push(format!(
                    "{}:{line}: `{module}` (layer {}) uses `crate::{target}` (layer {})",
                    file.display(),
                    own + 1,
                    l + 1
                )),
                None => wrong.push(format!(
                    "{}:{line}: `crate::{target}` is no module of the layer table",
                    file.display()
                )),
            }
        }
    }
    assert!(
        wrong.is_empty(),
        "imports against the layer rule:\n{}",
        wrong.join("\n")
    );
    // The check must have seen the graph it guards, not an empty tree.
    assert!(
        seen.contains_key("sim -> vehicle") && seen.contains_key("maneuvers -> sim"),
        "{seen:?}"
    );
}

#[test]
fn the_layer_table_matches_lib_rs() {
    let lib =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("src/lib.rs")).unwrap();
    for (k, layer) in LAYERS.iter().enumerate() {
        let row = lib
            .lines()
            .find(|l| l.starts_with(&format!("//! | {} |", k)))
            .unwrap_or_else(|| panic!("lib.rs has no row for layer {}", k));
        for m in *layer {
            assert!(row.contains(&format!("[`{m}`]")), "layer {}: {row}", k);
        }
    }
}
