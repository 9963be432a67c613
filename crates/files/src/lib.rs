//! Writing output files so that nothing is ever half-written or lost: every file the program
//! writes goes to a temporary file beside its destination, is synced, and only then takes the
//! destination's name. A reader (or a crash) sees the old file or the new one, never a mix.
//!
//! The bottom layer of tvdsim's workspace: every reader and writer above it (the tire's `.tir`
//! reader, the engine's scenes, plans, replays and exports, the command line) reads and names files
//! through this crate. It imports only `std` and `crc32fast`.
//!
//! Its API: [`MAX_TEXT_BYTES`] and [`read_text`] (capped text input), the safe file stems, the
//! atomic writers, [`error_chain`], the one text of an error and its causes that every
//! message about a file goes through, and [`sha256`], the hash that names a file's bytes (a
//! replay's embedded files, an export's metadata).

#![warn(missing_docs)]

mod message;
mod sha256;

pub use message::error_chain;
pub use sha256::{sha256, sha256_hex};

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

/// The longest file stem [`safe_file_stem`] gives, in bytes: 255 (the limit of a file name on
/// ext4, XFS, APFS and NTFS) minus room for what is added to it (`-seg12.csv`, and the
/// `.<name>.<pid>.tmp` of [`write_atomic`]'s temporary file).
pub const MAX_FILE_STEM_BYTES: usize = 200;

/// Names Windows reserves in every folder, with any extension (`CON.csv` is the console): a stem
/// equal to one of them (in any case) gets a `_` in front.
const RESERVED_STEMS: &[&str] = &[
    "CON", "PRN", "AUX", "NUL", "COM1", "COM2", "COM3", "COM4", "COM5", "COM6", "COM7", "COM8",
    "COM9", "LPT1", "LPT2", "LPT3", "LPT4", "LPT5", "LPT6", "LPT7", "LPT8", "LPT9",
];

/// A name from a file a user was handed (a scene's name, a tire's) made into one safe file stem
/// inside the output folder, the one function every such name goes through: ASCII letters,
/// digits, `-` and `_` are kept and every other character (path separators, `.`, control
/// characters, spaces, non-ASCII) becomes `_`, so the stem can neither leave the folder (`..`,
/// `/abs`, `C:\`) nor be hidden; an empty name is `unnamed`; a reserved device name gets a `_`
/// in front; a name longer than [`MAX_FILE_STEM_BYTES`] is cut and ends in the CRC-32 of the
/// whole name, so two long names that differ only at the end stay two files.
pub fn safe_file_stem(name: &str) -> String {
    let mut stem: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if stem.is_empty() {
        stem = "unnamed".into();
    }
    if RESERVED_STEMS.iter().any(|r| r.eq_ignore_ascii_case(&stem)) {
        stem.insert(0, '_');
    }
    if stem.len() > MAX_FILE_STEM_BYTES {
        // The stem is ASCII by now, so any byte index is a character boundary.
        stem.truncate(MAX_FILE_STEM_BYTES - 9);
        stem.push_str(&format!("-{:08x}", crc32fast::hash(name.as_bytes())));
    }
    stem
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

    /// The stem as a path inside `out`: one component, right below it.
    fn stays_inside(stem: &str) -> bool {
        let p = Path::new("out").join(format!("{stem}.csv"));
        p.parent() == Some(Path::new("out")) && stem.len() <= MAX_FILE_STEM_BYTES
    }

    #[test]
    fn a_name_with_dot_dot_and_separators_cannot_leave_the_output_folder() {
        for name in [
            "../../x",
            "..",
            ".",
            "a/../../b",
            "..\\..\\win",
            "/etc/passwd",
            "C:\\x",
        ] {
            let stem = safe_file_stem(name);
            assert!(stays_inside(&stem), "{name:?} -> {stem:?}");
            assert!(
                !stem.contains(['/', '\\', '.', ':']),
                "{name:?} -> {stem:?}"
            );
        }
        assert_eq!(safe_file_stem("../../x"), "______x");
        assert_eq!(safe_file_stem("/etc/passwd"), "_etc_passwd");
    }

    #[test]
    fn control_characters_and_non_ascii_become_underscores() {
        assert_eq!(safe_file_stem("a\u{0}b\n\u{1b}[31m"), "a_b___31m");
        assert_eq!(safe_file_stem("Lenkwinkel ü"), "Lenkwinkel__");
    }

    #[test]
    fn an_empty_name_and_a_reserved_device_name_get_a_usable_stem() {
        assert_eq!(safe_file_stem(""), "unnamed");
        assert_eq!(safe_file_stem("CON"), "_CON");
        assert_eq!(safe_file_stem("nul"), "_nul");
        assert_eq!(safe_file_stem("lpt9"), "_lpt9");
        assert_eq!(safe_file_stem("CONSOLE"), "CONSOLE");
    }

    #[test]
    fn a_name_over_255_bytes_is_cut_and_two_long_names_stay_distinct() {
        let a = format!("{}a", "x".repeat(10_000));
        let b = format!("{}b", "x".repeat(10_000));
        let (sa, sb) = (safe_file_stem(&a), safe_file_stem(&b));
        assert_eq!(sa.len(), MAX_FILE_STEM_BYTES);
        assert!(stays_inside(&sa));
        assert_ne!(sa, sb);
        // Written for real: the file (and its temporary) can be created.
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join(format!("{sa}-seg12.csv"));
        write_atomic(&path, Existing::Replace, |w| w.write_all(b"ok")).unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"ok");
        // Multi-byte characters are cut as well (they become `_` first).
        assert_eq!(safe_file_stem(&"ü".repeat(300)).len(), MAX_FILE_STEM_BYTES);
    }

    #[test]
    fn a_text_input_over_a_mebibyte_or_not_utf8_or_a_folder_is_refused_with_the_reason() {
        let dir = tempfile::tempdir().unwrap();
        let big = dir.path().join("big.ron");
        std::fs::write(&big, vec![b' '; MAX_TEXT_BYTES + 1]).unwrap();
        let e = read_text(&big).unwrap_err().to_string();
        assert!(e.contains("at most 1048576 bytes"), "{e}");
        let bin = dir.path().join("bin.ron");
        std::fs::write(&bin, [b'(', 0xff, b')']).unwrap();
        let e = read_text(&bin).unwrap_err().to_string();
        assert!(e.contains("not UTF-8") && e.contains("offset 1"), "{e}");
        let e = read_text(dir.path()).unwrap_err().to_string();
        assert!(e.contains("is a folder"), "{e}");
        let ok = dir.path().join("ok.ron");
        std::fs::write(&ok, vec![b' '; MAX_TEXT_BYTES]).unwrap();
        assert_eq!(read_text(&ok).unwrap().len(), MAX_TEXT_BYTES);
    }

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
