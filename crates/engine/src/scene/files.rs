//! The files a scene reads besides itself, and how a reference to one becomes its text.
//!
//! Two things live here and only here, so a new kind of file (the rear axle's tire, a driveline
//! file) is one line in each:
//! - [`scene_files`], the one list of the files a scene reads: each a [`FileRef`], the scene
//!   field that names it (its role, `tire.file`) and the path the scene holds;
//! - [`FileSource`], the one way such a reference is read: from disk ([`Disk`], a scene loaded
//!   from its file), or from bytes carried along ([`EmbeddedFiles`], a replay's), so re-simulating
//!   a replay opens no path the replay names.

use std::io;

use super::schema::Scene;
use crate::files::{MAX_TEXT_BYTES, read_text, sha256, sha256_hex};

/// One file a scene reads: the field that names it and the path it holds there.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FileRef {
    /// The scene field that names the file (`tire.file`): what the file is for.
    pub role: String,
    /// The path as the scene holds it (resolved against the scene file's folder on loading).
    pub path: String,
}

/// Every file `scene` reads, in a fixed order (one entry per field that names a file: the
/// shared tire's, then each axle's own; none for the built-in tire). A path named by two fields
/// is listed once, under the first.
pub fn scene_files(scene: &Scene) -> Vec<FileRef> {
    let tire = &scene.tire;
    let named = [
        ("tire.file", &tire.file),
        ("tire.front.file", &tire.front.file),
        ("tire.rear.file", &tire.rear.file),
    ];
    let mut out: Vec<FileRef> = Vec::new();
    for (role, path) in named {
        if let Some(path) = path
            && !out.iter().any(|f| &f.path == path)
        {
            out.push(FileRef {
                role: role.into(),
                path: path.clone(),
            });
        }
    }
    out
}

/// Where the text of a file a scene names comes from.
pub trait FileSource {
    /// The text of the file the scene names as `path`. The error says what is wrong, without
    /// the path (the caller names the file).
    fn read_text(&self, path: &str) -> io::Result<String>;
}

/// The file system: a path as the scene holds it, read with [`read_text`]'s limits.
#[derive(Debug, Clone, Copy, Default)]
pub struct Disk;

impl FileSource for Disk {
    fn read_text(&self, path: &str) -> io::Result<String> {
        read_text(std::path::Path::new(path))
    }
}

/// The largest file a scene may read and a replay embed: [`MAX_TEXT_BYTES`] (1 MiB), the limit
/// every text input has already.
pub const MAX_EMBEDDED_FILE_BYTES: usize = MAX_TEXT_BYTES;

/// The most files one replay embeds: 256 (a scene reads one today, a tire per axle and a
/// driveline file tomorrow; a drive of many segments that each load another scene may hold a
/// few dozen).
pub const MAX_EMBEDDED_FILES: usize = 256;

/// One file's bytes, carried along with what names them.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct EmbeddedFile {
    /// The scene field that named it when it was read (the first one, if several did).
    pub role: String,
    /// The path the scenes hold; the key a scene's reference is looked up by.
    pub path: String,
    /// The SHA-256 of `bytes`.
    pub sha256: [u8; 32],
    /// The whole file.
    pub bytes: Vec<u8>,
}

impl EmbeddedFile {
    /// The file of `role` at `path` with its bytes and their hash.
    pub fn new(role: &str, path: &str, bytes: Vec<u8>) -> Self {
        Self {
            role: role.to_string(),
            path: path.to_string(),
            sha256: sha256(&bytes),
            bytes,
        }
    }

    /// The hash as 64 hexadecimal digits.
    pub fn sha256_hex(&self) -> String {
        sha256_hex(&self.bytes)
    }
}

/// Files read once and carried along (a replay's), looked up by path: a [`FileSource`] that
/// never opens a file.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct EmbeddedFiles {
    /// The files, each path once, in the order they were first read.
    pub files: Vec<EmbeddedFile>,
}

impl EmbeddedFiles {
    /// The file held for `path`, if any.
    pub fn get(&self, path: &str) -> Option<&EmbeddedFile> {
        self.files.iter().find(|f| f.path == path)
    }

    /// Reads every file of `refs` not held yet from `source` and holds it; the first that cannot
    /// be read is the error, naming its role and path.
    pub fn capture(&mut self, refs: &[FileRef], source: &dyn FileSource) -> anyhow::Result<()> {
        for r in refs {
            if self.get(&r.path).is_some() {
                continue;
            }
            let text = source
                .read_text(&r.path)
                .map_err(|e| anyhow::anyhow!("{} {}: cannot read the file: {e}", r.role, r.path))?;
            self.files
                .push(EmbeddedFile::new(&r.role, &r.path, text.into_bytes()));
        }
        Ok(())
    }

    /// The files of `refs` read from `source`: see [`Self::capture`].
    pub fn read(refs: &[FileRef], source: &dyn FileSource) -> anyhow::Result<Self> {
        let mut out = Self::default();
        out.capture(refs, source)?;
        Ok(out)
    }

    /// Keeps only the files some reference of `refs` names.
    pub fn retain_referenced(&mut self, refs: &[FileRef]) {
        self.files.retain(|f| refs.iter().any(|r| r.path == f.path));
    }

    /// The first reference of `refs` whose file is not held.
    pub fn first_missing<'a>(&self, refs: &'a [FileRef]) -> Option<&'a FileRef> {
        refs.iter().find(|r| self.get(&r.path).is_none())
    }
}

impl FileSource for EmbeddedFiles {
    fn read_text(&self, path: &str) -> io::Result<String> {
        let file = self.get(path).ok_or_else(|| {
            io::Error::new(
                io::ErrorKind::NotFound,
                "not among the files the replay embeds (its path is not opened)",
            )
        })?;
        String::from_utf8(file.bytes.clone()).map_err(|e| {
            io::Error::new(
                io::ErrorKind::InvalidData,
                format!(
                    "the embedded copy is not UTF-8 text (invalid byte at offset {})",
                    e.utf8_error().valid_up_to()
                ),
            )
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_built_in_tire_reads_no_file_and_a_tir_file_is_listed_by_its_field() {
        let mut s = Scene::default();
        assert_eq!(scene_files(&s), []);
        s.tire.file = Some("/x/my.tir".into());
        assert_eq!(
            scene_files(&s),
            [FileRef {
                role: "tire.file".into(),
                path: "/x/my.tir".into()
            }]
        );
    }

    #[test]
    fn each_axle_s_own_tire_file_is_listed_and_a_shared_path_once() {
        let mut s = Scene::default();
        s.tire.file = Some("/x/shared.tir".into());
        s.tire.front.file = Some("/x/shared.tir".into());
        s.tire.rear.file = Some("/x/rear.tir".into());
        let listed: Vec<(String, String)> = scene_files(&s)
            .into_iter()
            .map(|f| (f.role, f.path))
            .collect();
        assert_eq!(
            listed,
            [
                ("tire.file".to_string(), "/x/shared.tir".to_string()),
                ("tire.rear.file".to_string(), "/x/rear.tir".to_string()),
            ]
        );
    }

    #[test]
    fn embedded_files_answer_by_path_and_never_open_one() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("t.tir").display().to_string();
        std::fs::write(&path, "abc").unwrap();
        let refs = [FileRef {
            role: "tire.file".into(),
            path: path.clone(),
        }];
        let held = EmbeddedFiles::read(&refs, &Disk).unwrap();
        assert_eq!(held.files[0].sha256_hex(), sha256_hex(b"abc"));
        std::fs::remove_file(&path).unwrap();
        assert_eq!(held.read_text(&path).unwrap(), "abc");
        let e = held.read_text("/elsewhere.tir").unwrap_err();
        assert_eq!(e.kind(), io::ErrorKind::NotFound);
        // and from disk the file is gone
        let e = EmbeddedFiles::read(&refs, &Disk).unwrap_err().to_string();
        assert!(
            e.starts_with(&format!("tire.file {path}: cannot read")),
            "{e}"
        );
    }
}
