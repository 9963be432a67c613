//! The files a replay carries (format 5 on): every file its scenes read, embedded with its
//! SHA-256, so re-simulation builds the car from the recorded bytes and opens no path the replay
//! names; replays from before (formats 1 to 4) name their files only, read from disk.
//!
//! In the file, the header lists each embedded file (`role`, `path`, `sha256` in hexadecimal,
//! `bytes`), and the section after the header holds, in that order, each file's length (u64)
//! and bytes. A file is accepted only if its length is the header's, at most
//! [`MAX_EMBEDDED_FILE_BYTES`], within the bytes left (checked before anything is allocated),
//! its bytes hash to the header's SHA-256, and every file a segment's scene names is there.

use serde::{Deserialize, Serialize};

use super::format::{Replay, ReplayError};
use super::reader::Reader;
use crate::files::sha256_hex;
use crate::scene::{
    Disk, EmbeddedFile, EmbeddedFiles, FileRef, FileSource, MAX_EMBEDDED_FILE_BYTES,
    MAX_EMBEDDED_FILES, Scene, scene_files,
};

/// The first format that embeds the files its scenes read.
pub const FIRST_EMBEDDING_FORMAT: u32 = 5;

/// Where a replay's files come from.
#[derive(Debug, Clone, PartialEq)]
pub enum ReplayFiles {
    /// Format 5 on: every file the scenes read, embedded.
    Embedded(EmbeddedFiles),
    /// Formats 1 to 4, which did not embed them: each file is read from disk at the path its
    /// scene holds (it may have changed or moved since the recording).
    OnDisk {
        /// The file's format version.
        format_version: u32,
    },
}

impl Default for ReplayFiles {
    fn default() -> Self {
        Self::Embedded(EmbeddedFiles::default())
    }
}

impl ReplayFiles {
    /// The source re-simulation reads the scenes' files from: the embedded bytes, or the disk
    /// for a replay from before format 5.
    pub fn source(&self) -> &dyn FileSource {
        match self {
            Self::Embedded(files) => files,
            Self::OnDisk { .. } => &Disk,
        }
    }

    /// The embedded files (none for a replay from before format 5).
    pub fn embedded(&self) -> Option<&EmbeddedFiles> {
        match self {
            Self::Embedded(files) => Some(files),
            Self::OnDisk { .. } => None,
        }
    }
}

/// Every file the scenes of `scenes` read, each path once, in order.
pub fn files_of<'a>(scenes: impl IntoIterator<Item = &'a Scene>) -> Vec<FileRef> {
    let mut out: Vec<FileRef> = Vec::new();
    for scene in scenes {
        for f in scene_files(scene) {
            if !out.iter().any(|o| o.path == f.path) {
                out.push(f);
            }
        }
    }
    out
}

/// What the header says about one embedded file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct FileEntry {
    role: String,
    path: String,
    sha256: String,
    bytes: u64,
}

/// The header's list of `files`.
pub(super) fn entries(files: &EmbeddedFiles) -> Vec<FileEntry> {
    files
        .files
        .iter()
        .map(|f| FileEntry {
            role: f.role.clone(),
            path: f.path.clone(),
            sha256: f.sha256_hex(),
            bytes: f.bytes.len() as u64,
        })
        .collect()
}

/// The section after the header: each file's length and bytes.
pub(super) fn write_files(b: &mut Vec<u8>, files: &EmbeddedFiles) {
    for f in &files.files {
        b.extend_from_slice(&(f.bytes.len() as u64).to_le_bytes());
        b.extend_from_slice(&f.bytes);
    }
}

/// `role path`, how every message names an embedded file.
fn named(e: &FileEntry) -> String {
    format!("the embedded file {} ({})", e.role, e.path)
}

/// Reads the section the header's `entries` announce, checking each file's length, bound and
/// hash (see the module doc); `header_at` is where the header starts (its errors point there).
pub(super) fn read_files(
    r: &mut Reader<'_>,
    entries: &[FileEntry],
    header_at: usize,
) -> Result<EmbeddedFiles, ReplayError> {
    if entries.len() > MAX_EMBEDDED_FILES {
        return Err(r.error(
            header_at,
            format!(
                "the header lists {} embedded files (allowed: at most {MAX_EMBEDDED_FILES})",
                entries.len()
            ),
        ));
    }
    let mut files = EmbeddedFiles::default();
    for e in entries {
        if files.get(&e.path).is_some() {
            return Err(r.error(
                header_at,
                format!("{} is listed twice in the header", named(e)),
            ));
        }
        if e.bytes > MAX_EMBEDDED_FILE_BYTES as u64 {
            return Err(r.error(
                header_at,
                format!(
                    "{}: the header says {} bytes (allowed: at most {MAX_EMBEDDED_FILE_BYTES}, \
                     1 MiB, the limit of every file a scene reads)",
                    named(e),
                    e.bytes
                ),
            ));
        }
        let at = r.pos;
        let len = r.u64(&format!("the length of {}", named(e)))?;
        if len != e.bytes {
            return Err(r.error(
                at,
                format!(
                    "{}: the header says {} bytes, the file holds {len}: it was cut or edited",
                    named(e),
                    e.bytes
                ),
            ));
        }
        let bytes = r.take(len as usize, &format!("the bytes of {}", named(e)))?;
        let found = sha256_hex(bytes);
        if found != e.sha256 {
            return Err(r.error(
                at + 8,
                format!(
                    "{}: its {len} bytes do not match their SHA-256 (the header says {}, the \
                     bytes hash to {found}): the replay was edited or corrupted",
                    named(e),
                    e.sha256
                ),
            ));
        }
        files
            .files
            .push(EmbeddedFile::new(&e.role, &e.path, bytes.to_vec()));
    }
    Ok(files)
}

/// The first file a segment's scene reads that `files` does not hold, as the error's words.
pub(super) fn missing_file<'a>(
    files: &EmbeddedFiles,
    scenes: impl IntoIterator<Item = &'a Scene>,
) -> Option<String> {
    scenes.into_iter().enumerate().find_map(|(k, scene)| {
        files.first_missing(&scene_files(scene)).map(|f| {
            format!(
                "segment {k}'s scene reads {} ({}), which the replay does not embed (missing)",
                f.role, f.path
            )
        })
    })
}

impl Replay {
    /// Every file the segments' scenes read, each path once.
    pub fn file_refs(&self) -> Vec<FileRef> {
        files_of(self.segments.iter().map(|s| &s.header.scene))
    }

    /// A replay from before format 5 made whole: every file its scenes read, read from disk
    /// now and embedded; the first that cannot be read is the error (naming its role and
    /// path). A replay that embeds its files already is left as it is.
    pub fn embed_from_disk(&mut self) -> anyhow::Result<()> {
        if let ReplayFiles::OnDisk { .. } = self.files {
            let files = EmbeddedFiles::read(&self.file_refs(), &Disk)?;
            self.files = ReplayFiles::Embedded(files);
        }
        Ok(())
    }

    /// Drops the embedded files no segment's scene reads (after segments were taken out).
    pub fn retain_referenced_files(&mut self) {
        let refs = self.file_refs();
        if let ReplayFiles::Embedded(files) = &mut self.files {
            files.retain_referenced(&refs);
        }
    }
}
