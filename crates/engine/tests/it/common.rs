//! What the engine's integration tests share: the repository's files by path. The scenes,
//! assets, examples and fixtures live at the repository's root, two folders above this crate,
//! and a test's working folder is the crate's own.

use std::path::{Path, PathBuf};

/// The repository's root.
pub fn repo_root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .ancestors()
        .nth(2)
        .expect("the engine crate sits at crates/engine")
}

/// A file or folder of the repository, by its path from the root.
pub fn repo(rel: impl AsRef<Path>) -> PathBuf {
    repo_root().join(rel)
}

/// [`repo`] as the text a scene's file fields hold.
pub fn repo_text(rel: &str) -> String {
    repo(rel).to_string_lossy().into_owned()
}

/// Every file under the repository's folder `dir` (its subfolders too) whose name ends in `ext`,
/// sorted; there must be one.
pub fn files_under(dir: &str, ext: &str) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![repo(dir)];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else if p.to_string_lossy().ends_with(ext) {
                out.push(p);
            }
        }
    }
    out.sort();
    assert!(!out.is_empty(), "no {ext} files under {dir}");
    out
}
