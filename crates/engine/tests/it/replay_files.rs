//! A replay's embedded files under hostile input (format 5): every length is checked against its
//! bound and the bytes left before anything is allocated, every file against its SHA-256, and a
//! scene's file that is not embedded is refused; each error names the file. And re-simulation
//! builds the car from the embedded bytes, never from the path.

use std::path::Path;

use crate::alloc_count::peak_bytes;
use crate::common::repo_text;
use tvdsim_engine::replay::{Replay, ReplayFiles, first_divergence, record_scene, resimulate};
use tvdsim_engine::scene::{MAX_EMBEDDED_FILE_BYTES, Scene};

/// A short run on Chrono's sedan tire (a file), recorded: a replay that embeds one file.
fn recorded_on(tire: &str) -> Replay {
    let mut s = Scene {
        name: "embedded".into(),
        duration_s: 0.3,
        ..Scene::default()
    };
    s.maneuver.launch_s = 0.2;
    s.tire.file = Some(tire.to_string());
    record_scene(&s).unwrap().1
}

fn sedan_replay() -> Replay {
    recorded_on(&repo_text("tests/fixtures/tir/Sedan_Pac02Tire.tir"))
}

/// The header's JSON text and where the section after it starts.
fn header(b: &[u8]) -> (String, usize) {
    let len = u32::from_le_bytes(b[12..16].try_into().unwrap()) as usize;
    (
        String::from_utf8(b[16..16 + len].to_vec()).unwrap(),
        16 + len,
    )
}

/// The file with the header replaced by `new_header` (its length right) and the checksum
/// recomputed: a crafted file that passes the frame.
fn with_header(b: &[u8], new_header: &str) -> Vec<u8> {
    let (_, rest_at) = header(b);
    let mut out = b[..12].to_vec();
    out.extend_from_slice(&(new_header.len() as u32).to_le_bytes());
    out.extend_from_slice(new_header.as_bytes());
    out.extend_from_slice(&b[rest_at..]);
    recrc(out)
}

fn recrc(mut b: Vec<u8>) -> Vec<u8> {
    let body_end = b.len() - 12;
    let crc = crc32fast::hash(&b[..body_end]);
    b[body_end..body_end + 4].copy_from_slice(&crc.to_le_bytes());
    b
}

#[test]
fn a_replay_embeds_its_tire_and_round_trips_through_its_bytes() {
    let replay = sedan_replay();
    let ReplayFiles::Embedded(files) = &replay.files else {
        panic!("embedded")
    };
    let tir = std::fs::read(repo_text("tests/fixtures/tir/Sedan_Pac02Tire.tir")).unwrap();
    assert_eq!(files.files.len(), 1);
    assert_eq!(files.files[0].bytes, tir);
    assert_eq!(
        files.files[0].sha256_hex(),
        tvdsim_engine::files::sha256_hex(&tir)
    );
    let back = Replay::from_bytes(&replay.to_bytes(), Path::new("mem.tvdr")).unwrap();
    assert!(back == replay);
}

/// The car is built from the embedded bytes: with another tire's text under the recorded path,
/// the replay still re-simulates bit for bit; a replay from before format 5 (its files on disk)
/// takes the file it finds, and diverges.
#[test]
fn re_simulation_reads_the_embedded_tire_not_the_file_under_its_path() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("t.tir");
    std::fs::copy(repo_text("tests/fixtures/tir/Sedan_Pac02Tire.tir"), &path).unwrap();
    let replay = recorded_on(&path.display().to_string());
    std::fs::copy(repo_text("tests/fixtures/tir/mf_185_80R14.tir"), &path).unwrap();
    let samples: Vec<_> = resimulate(&replay)
        .unwrap()
        .into_iter()
        .map(|(_, s)| s)
        .collect();
    assert_eq!(first_divergence(&replay, &samples), None);
    let mut old = replay.clone();
    old.files = ReplayFiles::OnDisk { format_version: 4 };
    let samples: Vec<_> = resimulate(&old)
        .unwrap()
        .into_iter()
        .map(|(_, s)| s)
        .collect();
    assert!(first_divergence(&old, &samples).is_some(), "another tire");
    std::fs::remove_file(&path).unwrap();
    let e = resimulate(&old)
        .err()
        .expect("the file is gone")
        .to_string();
    assert!(e.contains("tire.file") && e.contains("t.tir"), "{e}");
    // the embedding replay does not care
    assert!(resimulate(&replay).is_ok());
}

/// An embedded file that claims a terabyte, in the header or in its length field, with a valid
/// checksum: refused naming the file and the limit, and nothing near that size is allocated.
#[test]
fn an_embedded_file_of_a_terabyte_is_refused_before_allocating() {
    let bytes = sedan_replay().to_bytes();
    let (text, section_at) = header(&bytes);
    let n = std::fs::read(repo_text("tests/fixtures/tir/Sedan_Pac02Tire.tir"))
        .unwrap()
        .len();
    let claim = format!("\"bytes\":{n}");
    assert!(text.contains(&claim), "{text}");
    let huge = with_header(&bytes, &text.replace(&claim, "\"bytes\":1099511627776"));
    let (r, peak) = peak_bytes(|| Replay::from_bytes(&huge, Path::new("huge.tvdr")));
    let e = r.unwrap_err();
    assert!(
        e.what.contains("tire.file")
            && e.what.contains("Sedan_Pac02Tire.tir")
            && e.what
                .contains(&format!("at most {MAX_EMBEDDED_FILE_BYTES}")),
        "{e}"
    );
    assert!(peak < 4 * bytes.len() + (1 << 20), "{peak} bytes held");

    // The header right, the length field before the bytes a terabyte.
    let mut long = bytes.clone();
    long[section_at..section_at + 8].copy_from_slice(&(1u64 << 40).to_le_bytes());
    let (r, peak) = peak_bytes(|| Replay::from_bytes(&recrc(long), Path::new("long.tvdr")));
    let e = r.unwrap_err();
    assert_eq!(e.offset, section_at, "{e}");
    assert!(
        e.what.contains("the file holds 1099511627776") && e.what.contains("cut or edited"),
        "{e}"
    );
    assert!(peak < 4 * bytes.len() + (1 << 20), "{peak} bytes held");
}

/// A header that lists the file twice, lists too many files, or drops the list a format 5 file
/// must have: each refused with its reason.
#[test]
fn a_crafted_file_list_is_refused_with_its_reason() {
    let bytes = sedan_replay().to_bytes();
    let (text, _) = header(&bytes);
    let at = text.rfind(",\"files\":[").unwrap();
    let list = &text[at + ",\"files\":[".len()..text.len() - 2];
    let twice = format!("{},\"files\":[{list},{list}]}}", &text[..at]);
    let e = Replay::from_bytes(&with_header(&bytes, &twice), Path::new("t.tvdr")).unwrap_err();
    assert!(e.what.contains("listed twice"), "{e}");
    let many = format!(
        "{},\"files\":[{}]}}",
        &text[..at],
        vec![list; 300].join(",")
    );
    let e = Replay::from_bytes(&with_header(&bytes, &many), Path::new("t.tvdr")).unwrap_err();
    assert!(e.what.contains("300 embedded files"), "{e}");
    let none = format!("{}}}", &text[..at]);
    let e = Replay::from_bytes(&with_header(&bytes, &none), Path::new("t.tvdr")).unwrap_err();
    assert!(e.what.contains("has no `files`"), "{e}");
}

/// Every cut of a replay that embeds a file is refused, and one inside the file's bytes names it.
#[test]
fn every_truncation_is_refused_and_one_inside_the_embedded_bytes_names_the_file() {
    let bytes = sedan_replay().to_bytes();
    let (_, section_at) = header(&bytes);
    for len in (0..bytes.len()).step_by(97) {
        let e = Replay::from_bytes(&bytes[..len], Path::new("x.tvdr")).unwrap_err();
        assert!(e.to_string().starts_with("x.tvdr: byte "), "{e}");
        if len > section_at + 8 && len < section_at + 1000 {
            assert!(
                e.what
                    .contains("inside the bytes of the embedded file tire.file"),
                "{len}: {e}"
            );
        }
    }
}
