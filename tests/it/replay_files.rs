//! Files that travel (issue 26): a replay embeds the bytes of every file its run read (the .tir)
//! with their SHA-256, and `replay verify`, `export` and `upgrade` open no path the replay names.
//! Each test records for real with the binary, then moves, edits or cuts what it must.

use std::path::Path;
use std::process::Output;

use tvdsim::files::sha256_hex;
use tvdsim::replay::{Replay, ReplayFiles};

use crate::common::bin;

/// `tvdsim ARGS` in `dir`.
fn tvdsim(args: &[&str], dir: &Path) -> Output {
    bin()
        .args(args)
        .current_dir(dir)
        .output()
        .expect("run tvdsim")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A folder with `my.tir` (the shipped 205/60R15 file) and `s.ron` naming it, recorded into
/// `r.tvdr` by `tvdsim run --record`.
fn recorded() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let tir = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/tires/pac2002_205_60R15.tir");
    std::fs::copy(&tir, d.join("my.tir")).unwrap();
    std::fs::write(
        d.join("s.ron"),
        "(name: \"own-tire\", duration_s: 0.6, maneuver: (launch_s: 0.3, steer_deg: (initial: \
         0.0, points: [(0.1, 2.0)])), tire: (file: \"my.tir\", scaling: (lky: 1.3)))",
    )
    .unwrap();
    let out = tvdsim(
        &[
            "run", "--quiet", "--out", "o", "--record", "r.tvdr", "s.ron",
        ],
        d,
    );
    assert!(out.status.success(), "{}", stderr(&out));
    dir
}

/// The file's CRC-32 and end marker made right again after an edit (a deliberate forgery).
fn with_valid_crc(mut b: Vec<u8>) -> Vec<u8> {
    let body_end = b.len() - 12;
    let crc = crc32fast::hash(&b[..body_end]);
    b[body_end..body_end + 4].copy_from_slice(&crc.to_le_bytes());
    b
}

/// Where the embedded .tir's bytes start in the replay's bytes.
fn tire_bytes_at(replay: &[u8], tir: &[u8]) -> usize {
    replay
        .windows(tir.len())
        .position(|w| w == tir)
        .expect("the tire file's bytes are in the replay")
}

/// The same recording as a format 4 file (before replays embedded their files): the header's
/// `files` and the embedded section taken out, version 4, checksum made right.
fn as_format_4(bytes: &[u8], embedded_len: usize) -> Vec<u8> {
    let header_len = u32::from_le_bytes(bytes[12..16].try_into().unwrap()) as usize;
    let header = std::str::from_utf8(&bytes[16..16 + header_len]).unwrap();
    // `files` is the header's last field.
    let cut = header.rfind(",\"files\":").expect("a files field");
    let old_header = format!("{}}}", &header[..cut]);
    let mut b = b"TVDSIMRP".to_vec();
    b.extend_from_slice(&4u32.to_le_bytes());
    b.extend_from_slice(&(old_header.len() as u32).to_le_bytes());
    b.extend_from_slice(old_header.as_bytes());
    b.extend_from_slice(&bytes[16 + header_len + 8 + embedded_len..]);
    with_valid_crc(b)
}

#[test]
fn a_replay_verifies_and_exports_after_its_tire_file_is_gone() {
    let dir = recorded();
    let d = dir.path();
    let tir_bytes = std::fs::read(d.join("my.tir")).unwrap();
    std::fs::remove_file(d.join("my.tir")).unwrap();
    let out = tvdsim(&["replay", "verify", "r.tvdr"], d);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(
        String::from_utf8_lossy(&out.stdout).contains("re-simulates bit for bit"),
        "{out:?}"
    );
    assert!(
        !stderr(&out).contains("warning"),
        "an embedding replay warns of nothing: {}",
        stderr(&out)
    );
    let out = tvdsim(&["replay", "export", "r.tvdr", "--csv", "x.csv"], d);
    assert!(out.status.success(), "{}", stderr(&out));
    // The replay holds the file's very bytes, named by its field and path, hashed.
    let replay = Replay::read(&d.join("r.tvdr")).unwrap();
    let ReplayFiles::Embedded(files) = &replay.files else {
        panic!("a new replay embeds its files")
    };
    assert_eq!(files.files.len(), 1);
    let f = &files.files[0];
    assert_eq!(f.role, "tire.file");
    assert!(f.path.ends_with("my.tir"), "{}", f.path);
    assert_eq!(f.bytes, tir_bytes);
    assert_eq!(f.sha256_hex(), sha256_hex(&tir_bytes));
}

#[test]
fn a_staggered_car_s_replay_carries_both_axles_tire_files() {
    // Each axle's own .tir is a file the run read: both are embedded, and the replay verifies
    // with neither left on disk.
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let tir = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/tires/pac2002_205_60R15.tir");
    let front = std::fs::read(&tir).unwrap();
    let mut rear = front.clone();
    rear.extend_from_slice(b"\n! the rear axle's copy\n");
    std::fs::write(d.join("front.tir"), &front).unwrap();
    std::fs::write(d.join("rear.tir"), &rear).unwrap();
    std::fs::write(
        d.join("s.ron"),
        "(name: \"staggered\", duration_s: 0.6, maneuver: (launch_s: 0.3, steer_deg: (initial: \
         0.0, points: [(0.1, 2.0)])), tire: (file: \"front.tir\", rear: (file: \"rear.tir\", \
         scaling: (lky: 0.9))))",
    )
    .unwrap();
    let out = tvdsim(
        &[
            "run", "--quiet", "--out", "o", "--record", "r.tvdr", "s.ron",
        ],
        d,
    );
    assert!(out.status.success(), "{}", stderr(&out));
    std::fs::remove_file(d.join("front.tir")).unwrap();
    std::fs::remove_file(d.join("rear.tir")).unwrap();
    let out = tvdsim(&["replay", "verify", "r.tvdr"], d);
    assert!(out.status.success(), "{}", stderr(&out));
    let replay = Replay::read(&d.join("r.tvdr")).unwrap();
    let ReplayFiles::Embedded(files) = &replay.files else {
        panic!("a new replay embeds its files")
    };
    let held: Vec<(&str, &[u8])> = files
        .files
        .iter()
        .map(|f| (f.role.as_str(), f.bytes.as_slice()))
        .collect();
    assert_eq!(
        held,
        [("tire.file", &front[..]), ("tire.rear.file", &rear[..])]
    );
}

#[test]
fn a_replay_whose_embedded_tire_was_edited_exits_2_naming_the_file() {
    let dir = recorded();
    let d = dir.path();
    let bytes = std::fs::read(d.join("r.tvdr")).unwrap();
    let at = tire_bytes_at(&bytes, &std::fs::read(d.join("my.tir")).unwrap());
    // One digit of a coefficient changed: with the checksum left wrong, and forged right.
    let mut edited = bytes.clone();
    let digit = at + edited[at..].iter().position(u8::is_ascii_digit).unwrap();
    edited[digit] = if edited[digit] == b'9' { b'8' } else { b'9' };
    for (name, b) in [
        ("edited.tvdr", edited.clone()),
        ("forged.tvdr", with_valid_crc(edited)),
    ] {
        std::fs::write(d.join(name), b).unwrap();
        for cmd in [
            &["replay", "verify", name][..],
            &["replay", "export", name, "--csv", "x.csv"],
            &["replay", "upgrade", name, "--out", "new.tvdr"],
        ] {
            let out = tvdsim(cmd, d);
            let e = stderr(&out);
            assert_eq!(out.status.code(), Some(2), "{}: {e}", cmd.join(" "));
            assert!(
                e.contains(name)
                    && e.contains("tire.file")
                    && e.contains("my.tir")
                    && e.contains("do not match their SHA-256"),
                "{}: {e}",
                cmd.join(" ")
            );
            assert_says_each_cause_once(&e);
        }
    }
    assert!(!d.join("new.tvdr").exists() && !d.join("x.csv").exists());
}

#[test]
fn a_replay_cut_inside_its_embedded_tire_or_missing_it_exits_2_naming_the_file() {
    let dir = recorded();
    let d = dir.path();
    let bytes = std::fs::read(d.join("r.tvdr")).unwrap();
    let tir = std::fs::read(d.join("my.tir")).unwrap();
    let at = tire_bytes_at(&bytes, &tir);
    // Cut in the middle of the tire's bytes: the file ends there.
    std::fs::write(d.join("cut.tvdr"), &bytes[..at + tir.len() / 2]).unwrap();
    // The length field says more than the file's section holds (forged checksum).
    let mut longer = bytes.clone();
    longer[at - 8..at].copy_from_slice(&(tir.len() as u64 + 1).to_le_bytes());
    std::fs::write(d.join("longer.tvdr"), with_valid_crc(longer)).unwrap();
    for (name, what) in [
        (
            "cut.tvdr",
            "ends inside the bytes of the embedded file tire.file",
        ),
        ("longer.tvdr", "it was cut or edited"),
    ] {
        let out = tvdsim(&["replay", "verify", name], d);
        let e = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{name}: {e}");
        assert!(e.contains(what) && e.contains("my.tir"), "{name}: {e}");
        assert_says_each_cause_once(&e);
    }
    // The embedded file taken out, the header still naming the scene's tire: missing.
    let replay = Replay::read(&d.join("r.tvdr")).unwrap();
    let mut stripped = replay.clone();
    stripped.files = ReplayFiles::Embedded(Default::default());
    std::fs::write(d.join("missing.tvdr"), stripped.to_bytes()).unwrap();
    let out = tvdsim(&["replay", "verify", "missing.tvdr"], d);
    let e = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{e}");
    assert!(
        e.contains("reads tire.file") && e.contains("my.tir") && e.contains("(missing)"),
        "{e}"
    );
    // and such a replay is never written
    let err = stripped.write_new(&d.join("never.tvdr")).unwrap_err();
    assert!(err.what.contains("(missing)"), "{err}");
    assert!(!d.join("never.tvdr").exists());
}

#[test]
fn a_format_4_replay_verifies_from_disk_with_a_warning_and_upgrade_embeds_its_file() {
    let dir = recorded();
    let d = dir.path();
    let bytes = std::fs::read(d.join("r.tvdr")).unwrap();
    let tir = std::fs::read(d.join("my.tir")).unwrap();
    std::fs::write(d.join("old.tvdr"), as_format_4(&bytes, tir.len())).unwrap();
    let old = Replay::read(&d.join("old.tvdr")).unwrap();
    assert_eq!(old.files, ReplayFiles::OnDisk { format_version: 4 });

    let out = tvdsim(&["replay", "verify", "old.tvdr"], d);
    let e = stderr(&out);
    assert!(out.status.success(), "{e}");
    assert!(
        e.contains("warning: old.tvdr: format 4")
            && e.contains("tire.file is read from disk")
            && e.contains("replay upgrade"),
        "{e}"
    );

    let out = tvdsim(&["replay", "upgrade", "old.tvdr", "--out", "new.tvdr"], d);
    assert!(out.status.success(), "{}", stderr(&out));
    let report = String::from_utf8_lossy(&out.stdout);
    assert!(
        report.contains("already re-simulates bit for bit")
            && report.contains("embedded tire.file"),
        "{report}"
    );
    // The old file is kept as it was; the new one needs no file beside it.
    assert_eq!(
        std::fs::read(d.join("old.tvdr")).unwrap(),
        as_format_4(&bytes, tir.len())
    );
    std::fs::rename(d.join("my.tir"), d.join("moved.tir")).unwrap();
    let out = tvdsim(&["replay", "verify", "new.tvdr"], d);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(!stderr(&out).contains("warning"), "{}", stderr(&out));
    let new = Replay::read(&d.join("new.tvdr")).unwrap();
    assert_eq!(new.files, Replay::read(&d.join("r.tvdr")).unwrap().files);

    // With its file gone, the old replay cannot re-simulate: bad input, naming the file once.
    for cmd in [
        &["replay", "verify", "old.tvdr"][..],
        &["replay", "upgrade", "old.tvdr", "--out", "other.tvdr"],
    ] {
        let out = tvdsim(cmd, d);
        let e = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{e}");
        assert!(
            e.contains("old.tvdr") && e.contains("my.tir") && e.contains("No such file"),
            "{e}"
        );
        assert_says_each_cause_once(&e);
    }
    assert!(!d.join("other.tvdr").exists());
}

/// An existing `--out` is never replaced, the recording itself included.
#[test]
fn upgrade_never_writes_over_a_file() {
    let dir = recorded();
    let d = dir.path();
    let before = std::fs::read(d.join("r.tvdr")).unwrap();
    let out = tvdsim(&["replay", "upgrade", "r.tvdr", "--out", "r.tvdr"], d);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("never overwritten"),
        "{}",
        stderr(&out)
    );
    assert_eq!(std::fs::read(d.join("r.tvdr")).unwrap(), before);
}

/// No part of the message between `": "`s comes twice (as `bad_input.rs` checks it).
fn assert_says_each_cause_once(message: &str) {
    for line in message.lines() {
        let segments: Vec<&str> = line.trim_end().split(": ").collect();
        for (i, s) in segments.iter().enumerate() {
            assert!(
                !segments[i + 1..].contains(s),
                "the message says {s:?} twice: {message}"
            );
        }
    }
}

/// The MCAP project's own reader (`tests/mcap_read.py`) on `mcap`: its metadata record `files`.
fn mcap_files_metadata(python: &Path, mcap: &Path) -> serde_json::Value {
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/mcap_read.py");
    let out = std::process::Command::new(python)
        .arg(script)
        .arg(mcap)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", stderr(&out));
    let read: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    read["metadata"]["files"].clone()
}

/// A run's MCAP export and its replay's (after the tire file is gone) record the tire file's
/// SHA-256, read back by the MCAP project's reader and checked against Python's `hashlib`.
#[test]
fn an_mcap_export_records_the_hash_of_the_tire_file_the_run_read() {
    let Some(python) = crate::common::python_that_imports(
        "mcap.reader, mcap_protobuf.decoder",
        "TVDSIM_REQUIRE_MCAP_READER",
        "MCAP reader",
    ) else {
        return;
    };
    let dir = recorded();
    let d = dir.path();
    let out = tvdsim(
        &[
            "run", "--quiet", "--out", "o", "--mcap", "run.mcap", "s.ron",
        ],
        d,
    );
    assert!(out.status.success(), "{}", stderr(&out));
    let hashlib = std::process::Command::new(&python)
        .args([
            "-c",
            "import hashlib, sys; print(hashlib.sha256(open(sys.argv[1], 'rb').read()).hexdigest())",
        ])
        .arg(d.join("my.tir"))
        .output()
        .unwrap();
    let want = String::from_utf8_lossy(&hashlib.stdout).trim().to_string();
    assert_eq!(want.len(), 64, "{want}");
    let run = mcap_files_metadata(&python, &d.join("run.mcap"));
    assert_eq!(run["tire.file.sha256"], want.as_str(), "{run}");
    assert_eq!(
        run["tire.file.bytes"],
        std::fs::metadata(d.join("my.tir"))
            .unwrap()
            .len()
            .to_string()
            .as_str()
    );
    assert!(run["tire.file.path"].as_str().unwrap().ends_with("my.tir"));
    // the replay's export, from the embedded bytes with the file gone: the same record
    std::fs::remove_file(d.join("my.tir")).unwrap();
    let out = tvdsim(
        &["replay", "export", "r.tvdr", "--mcap", "replayed.mcap"],
        d,
    );
    assert!(out.status.success(), "{}", stderr(&out));
    assert_eq!(mcap_files_metadata(&python, &d.join("replayed.mcap")), run);
}
