//! Writing output files so that nothing is ever half-written or lost: every file the program
//! writes goes to a temporary file beside its destination, is synced, and only then takes the
//! destination's name. A reader (or a crash) sees the old file or the new one, never a mix.

use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

/// The largest text input (a scene, a sweep plan, a .tir file) the readers take: 1 MiB. The
/// shipped scenes are 1 to 3 KB, the plans 2 KB, the largest .tir files (Chrono's, TNO's
/// examples) 20 to 60 KB; the readers hold about 40 bytes per character while they place errors
/// at line and column, so this bounds what a hostile file can make them allocate (about 40 MiB).
pub const MAX_TEXT_BYTES: usize = 1 << 20;

/// Reads a text input whole, refusing one larger than [`MAX_TEXT_BYTES`] before reading it (and
/// one that grows past it while being read), a folder, and one that is not UTF-8; the error says
/// which and what is allowed (the caller names the file).
pub fn read_text(path: &Path) -> io::Result<String> {
    let file = File::open(path)?;
    let meta = file.metadata()?;
    if meta.is_dir() {
        return Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            "is a folder, not a file",
        ));
    }
    let too_big = |n: u64| {
        io::Error::new(
            io::ErrorKind::InvalidData,
            format!(
                "is {n} bytes or more; a text input may be at most {MAX_TEXT_BYTES} bytes (1 MiB)"
            ),
        )
    };
    if meta.len() > MAX_TEXT_BYTES as u64 {
        return Err(too_big(meta.len()));
    }
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    io::Read::read_to_end(
        &mut io::Read::take(file, MAX_TEXT_BYTES as u64 + 1),
        &mut bytes,
    )?;
    if bytes.len() > MAX_TEXT_BYTES {
        return Err(too_big(bytes.len() as u64));
    }
    String::from_utf8(bytes).map_err(|e| {
        io::Error::new(
            io::ErrorKind::InvalidData,
            format!(
                "is not UTF-8 text (invalid byte at offset {}): not a text file",
                e.utf8_error().valid_up_to()
            ),
        )
    })
}

/// What to do when the destination exists already.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Existing {
    /// Replace it (outputs the program owns, rewritten by each run).
    Replace,
    /// Refuse with `io::ErrorKind::AlreadyExists` (a user's recording is never overwritten). The
    /// check and the rename are one step (a hard link), so a file that appears meanwhile is kept.
    Refuse,
}

/// Writes `path` atomically with `write`, creating its folder if needed.
pub fn write_atomic(
    path: &Path,
    existing: Existing,
    write: impl FnOnce(&mut dyn Write) -> io::Result<()>,
) -> io::Result<()> {
    if existing == Existing::Refuse && path.exists() {
        return Err(already_exists(path));
    }
    if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent)?;
    }
    let tmp = temporary_beside(path);
    let result = (|| {
        let mut out = BufWriter::new(File::create(&tmp)?);
        write(&mut out)?;
        let file = out.into_inner().map_err(|e| e.into_error())?;
        file.sync_all()?;
        match existing {
            Existing::Replace => std::fs::rename(&tmp, path),
            Existing::Refuse => std::fs::hard_link(&tmp, path).map_err(|e| {
                if e.kind() == io::ErrorKind::AlreadyExists {
                    already_exists(path)
                } else {
                    e
                }
            }),
        }
    })();
    // After a rename there is nothing left; after a hard link (or a failure) the temporary goes.
    let _ = std::fs::remove_file(&tmp);
    result
}

/// `dir/.name.<pid>.tmp`: hidden, beside the destination (so the rename stays on one file
/// system), and distinct per process so two runs writing the same folder do not collide.
fn temporary_beside(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map_or_else(|| "output".into(), |n| n.to_string_lossy().into_owned());
    path.with_file_name(format!(".{name}.{}.tmp", std::process::id()))
}

fn already_exists(path: &Path) -> io::Error {
    io::Error::new(
        io::ErrorKind::AlreadyExists,
        format!(
            "{} exists already and is never overwritten (choose another name)",
            path.display()
        ),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn replace_writes_and_leaves_no_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("sub/out.csv");
        write_atomic(&path, Existing::Replace, |w| w.write_all(b"a")).unwrap();
        write_atomic(&path, Existing::Replace, |w| w.write_all(b"bc")).unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"bc");
        let names: Vec<_> = std::fs::read_dir(path.parent().unwrap())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, ["out.csv"]);
    }

    #[test]
    fn refuse_keeps_an_existing_file_untouched() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("drive.tvdr");
        std::fs::write(&path, b"mine").unwrap();
        let e = write_atomic(&path, Existing::Refuse, |w| w.write_all(b"new")).unwrap_err();
        assert_eq!(e.kind(), io::ErrorKind::AlreadyExists);
        assert!(e.to_string().contains("never overwritten"), "{e}");
        assert_eq!(std::fs::read(&path).unwrap(), b"mine");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    #[test]
    fn a_failed_write_leaves_the_old_file_and_no_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.csv");
        std::fs::write(&path, b"old").unwrap();
        let e = write_atomic(&path, Existing::Replace, |w| {
            w.write_all(b"half")?;
            Err(io::Error::other("disk full"))
        })
        .unwrap_err();
        assert_eq!(e.to_string(), "disk full");
        assert_eq!(std::fs::read(&path).unwrap(), b"old");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }
}
