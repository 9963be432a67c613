//! Fuzzing every reader a user hands a file to: scene files, .tir property files, replay files and
//! sweep plans, on stable Rust inside `cargo test`.
//!
//! Two kinds of input per reader, both grown from the shipped files (every scene in `scenes/`, the
//! .tir files in `tests/fixtures/tir`, the replays in `tests/replays` and `tests/fixtures`, the
//! plans in `examples/sweeps`):
//! - structure-aware: a valid file with one or more values changed to an extreme, negative, zero,
//!   huge, non-finite or wrong-typed value, list elements dropped or duplicated, strings made very
//!   long or given control characters (for replays: the header's JSON mutated, its list of
//!   embedded files too, then the file rebuilt with valid lengths and checksum, so the mutation
//!   reaches the checks behind the frame);
//! - byte-level: bits flipped, bytes set, inserted, deleted, ranges truncated, duplicated or
//!   spliced in from another shipped file (for replays also with the checksum recomputed).
//!
//! Each input runs through the reader directly (no `catch_unwind` to hide an abort: a panic or an
//! abort fails the test) on a worker thread that the test watches, and each asserts: no panic, an
//! answer within [`TIME_LIMIT`], at most [`ALLOC_LIMIT_BYTES`] allocated at once (a counting global
//! allocator in this test binary), and an error that is an error value naming the file and the
//! field or place. What a reader accepts must also be usable: a scene within the tick limit, a
//! tire whose Magic Formula is finite over its operating range, a replay whose scenes validate
//! and whose embedded files are all there, within their bound and matching their hashes.
//!
//! Budget: `TVDSIM_FUZZ_CASES` inputs per harness and kind (default [`DEFAULT_CASES`], a few
//! seconds in CI); `TVDSIM_FUZZ_SEED` picks another deterministic sequence (default fixed, so a
//! failure in CI reproduces). A long local run:
//! `TVDSIM_FUZZ_CASES=1000000 cargo test --release -p tvdsim-engine --test it fuzz::`.

use crate::alloc_count::peak_bytes;
use crate::common::{files_under, repo};
use std::path::{Path, PathBuf};
use std::sync::mpsc;
use std::time::{Duration, Instant};

use tvdsim_engine::replay::{Replay, ReplayFiles};
use tvdsim_engine::scene::{MAX_EMBEDDED_FILE_BYTES, Scene, parse_scene, validate_scene};
use tvdsim_engine::tire::{MfCoefficients, combined_forces};

/// Inputs per harness and kind without `TVDSIM_FUZZ_CASES`.
const DEFAULT_CASES: u64 = 1500;
/// The most one input may hold allocated at once.
const ALLOC_LIMIT_BYTES: usize = 64 << 20;
/// The longest one input may take (generous: the machine is shared; a reader takes milliseconds).
const TIME_LIMIT: Duration = Duration::from_secs(10);

// ---------------------------------------------------------------------------------------------
// Deterministic randomness and the budget.

/// SplitMix64: small, fast, and the same sequence everywhere for a seed.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
    fn pick<'a, T>(&mut self, xs: &'a [T]) -> &'a T {
        &xs[self.below(xs.len())]
    }
}

fn env_u64(name: &str, default: u64) -> u64 {
    std::env::var(name)
        .ok()
        .and_then(|v| v.trim().parse().ok())
        .unwrap_or(default)
}

fn cases() -> u64 {
    env_u64("TVDSIM_FUZZ_CASES", DEFAULT_CASES)
}

fn seed(harness: u64) -> u64 {
    env_u64("TVDSIM_FUZZ_SEED", 0x7d5_f022) ^ harness.wrapping_mul(0x2545_f491_4f6c_dd1d)
}

// ---------------------------------------------------------------------------------------------
// The corpus: the shipped files.

fn read_all(paths: &[PathBuf]) -> Vec<Vec<u8>> {
    paths.iter().map(|p| std::fs::read(p).unwrap()).collect()
}

fn scene_corpus() -> Vec<Vec<u8>> {
    let mut paths = files_under("scenes", ".ron");
    paths.push(repo("tests/window_scene.ron"));
    read_all(&paths)
}

// ---------------------------------------------------------------------------------------------
// Mutators.

/// Values a field may be changed to: extreme, negative, zero, huge, non-finite, wrong-typed.
const HOSTILE_VALUES: &[&str] = &[
    "0",
    "0.0",
    "-0.0",
    "-1",
    "-1.0",
    "1e-300",
    "5e-324",
    "-5e-324",
    "1e300",
    "-1e300",
    "1.7976931348623157e308",
    "1e309",
    "NaN",
    "inf",
    "-inf",
    "+inf",
    "18446744073709551615",
    "18446744073709551616",
    "-9223372036854775808",
    "99999999999999999999999999999999",
    "4294967296",
    "1000000000",
    "3.15576e7",
    "0.000000001",
    "1e-9",
    "\"a string\"",
    "\"\"",
    "true",
    "None",
    "Some(1.0)",
    "()",
    "[]",
    "[1.0, 2.0]",
    "(1.0, 2.0)",
    "'c'",
    "{}",
];

/// Strings a string may become: long, control characters, path tricks, reserved names.
fn hostile_string(rng: &mut Rng) -> String {
    match rng.below(10) {
        0 => "x".repeat(1 + rng.below(100_000)),
        1 => "../../../../etc/passwd".into(),
        2 => "/tmp/abs\\olute".into(),
        3 => "a\u{0}b\u{7}c\u{1b}[31m".into(),
        4 => "CON".into(),
        5 => "\\u{202e}gnp.exe".into(),
        6 => "ü😀\u{feff}".repeat(1 + rng.below(1000)),
        7 => "\n\r\t".into(),
        8 => "..".into(),
        _ => String::new(),
    }
}

/// Byte ranges of the numbers in RON or JSON text (a digit run with its sign, point, exponent).
fn number_spans(text: &[u8]) -> Vec<(usize, usize)> {
    let mut spans = Vec::new();
    let mut i = 0;
    while i < text.len() {
        let c = text[i];
        let starts =
            c.is_ascii_digit() || (c == b'-' && text.get(i + 1).is_some_and(u8::is_ascii_digit));
        let in_word = i > 0 && (text[i - 1].is_ascii_alphanumeric() || text[i - 1] == b'_');
        if starts && !in_word {
            let s = i;
            i += 1;
            while i < text.len()
                && (text[i].is_ascii_digit()
                    || matches!(text[i], b'.' | b'e' | b'E' | b'_')
                    || (matches!(text[i], b'-' | b'+') && matches!(text[i - 1], b'e' | b'E')))
            {
                i += 1;
            }
            spans.push((s, i));
        } else {
            i += 1;
        }
    }
    spans
}

/// Byte ranges of the double-quoted strings (contents only).
fn string_spans(text: &[u8]) -> Vec<(usize, usize)> {
    let mut spans = Vec::new();
    let mut i = 0;
    while i < text.len() {
        if text[i] == b'"' {
            let s = i + 1;
            let mut k = s;
            while k < text.len() && text[k] != b'"' {
                k += if text[k] == b'\\' { 2 } else { 1 };
            }
            let k = k.min(text.len());
            spans.push((s, k));
            i = k + 1;
        } else {
            i += 1;
        }
    }
    spans
}

/// The comma-separated elements of the bracketed lists (`[...]`) at any depth, as byte ranges.
fn list_elements(text: &[u8]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut stack: Vec<(u8, usize)> = Vec::new();
    for (i, &c) in text.iter().enumerate() {
        match c {
            b'[' | b'(' => stack.push((c, i + 1)),
            b']' | b')' => {
                if let Some((open, start)) = stack.pop()
                    && open == b'['
                    && i > start
                {
                    out.push((start, i));
                }
            }
            b',' => {
                if let Some(&(b'[', start)) = stack.last() {
                    out.push((start, i + 1));
                    stack.last_mut().unwrap().1 = i + 1;
                }
            }
            _ => {}
        }
    }
    out
}

fn replace(text: &[u8], (s, e): (usize, usize), with: &[u8]) -> Vec<u8> {
    let mut out = Vec::with_capacity(text.len() + with.len());
    out.extend_from_slice(&text[..s]);
    out.extend_from_slice(with);
    out.extend_from_slice(&text[e..]);
    out
}

/// One structure-aware change: a number to a hostile value, a string to a hostile string, a list
/// element dropped or duplicated, or a `field: value` made `field: <hostile>`.
fn mutate_structure(text: &[u8], values: &[&str], rng: &mut Rng) -> Vec<u8> {
    match rng.below(8) {
        0..=3 => {
            let spans = number_spans(text);
            if spans.is_empty() {
                return text.to_vec();
            }
            let span = *rng.pick(&spans);
            replace(text, span, rng.pick(values).as_bytes())
        }
        4 => {
            let spans = string_spans(text);
            if spans.is_empty() {
                return text.to_vec();
            }
            let span = *rng.pick(&spans);
            let s = hostile_string(rng);
            // Escaped so it stays a string (the control characters as RON/JSON escapes).
            let escaped: String = s.escape_default().collect();
            replace(text, span, escaped.as_bytes())
        }
        5 | 6 => {
            let elems = list_elements(text);
            if elems.is_empty() {
                return text.to_vec();
            }
            let (s, e) = *rng.pick(&elems);
            if rng.below(2) == 0 {
                replace(text, (s, e), b"")
            } else {
                let times = 1 + rng.below(64);
                let mut dup = text[s..e].to_vec();
                if !dup.ends_with(b",") {
                    dup.push(b',');
                }
                let copies = dup.repeat(times);
                replace(text, (s, s), &copies)
            }
        }
        _ => {
            // A field's whole value: from after `name:` to the next `,` or newline.
            let colons: Vec<usize> = text
                .iter()
                .enumerate()
                .filter(|&(_, &c)| c == b':')
                .map(|(i, _)| i)
                .collect();
            if colons.is_empty() {
                return text.to_vec();
            }
            let c = *rng.pick(&colons);
            let end = text[c..]
                .iter()
                .position(|&b| b == b',' || b == b'\n')
                .map_or(text.len(), |k| c + k);
            replace(
                text,
                (c + 1, end),
                format!(" {}", rng.pick(values)).as_bytes(),
            )
        }
    }
}

/// Tokens worth inserting into text.
const TOKENS: &[&[u8]] = &[
    b"(",
    b")",
    b"[",
    b"]",
    b",",
    b":",
    b"\"",
    b"//",
    b"/*",
    b"*/",
    b"r#",
    b"\\",
    b"\n",
    b"=",
    b"$",
    b"!",
    b"'",
    b"[MODEL]",
    b"FITTYP = 62",
    b"1e999",
    b"NaN",
    b"-",
    b"e",
    b".",
    b"0x",
    b"\xff",
    b"\xef\xbb\xbf",
    b"\0",
];

/// One byte-level change: flip, set, insert, delete, truncate, duplicate, splice.
fn mutate_bytes(data: &[u8], corpus: &[Vec<u8>], rng: &mut Rng) -> Vec<u8> {
    let mut d = data.to_vec();
    let len = d.len();
    let at = rng.below(len + 1);
    match rng.below(9) {
        0 if len > 0 => {
            let i = rng.below(len);
            d[i] ^= 1 << rng.below(8);
        }
        1 if len > 0 => {
            let i = rng.below(len);
            d[i] = rng.next() as u8;
        }
        2 => {
            let n = 1 + rng.below(16);
            let bytes: Vec<u8> = (0..n).map(|_| rng.next() as u8).collect();
            d.splice(at..at, bytes);
        }
        3 => {
            d.splice(at..at, rng.pick(TOKENS).iter().copied());
        }
        4 => {
            let end = (at + 1 + rng.below(64)).min(len);
            d.drain(at.min(end)..end);
        }
        5 => d.truncate(at),
        6 if len > 0 => {
            let s = rng.below(len);
            let e = (s + 1 + rng.below(256)).min(len);
            let chunk = d[s..e].to_vec();
            d.splice(at..at, chunk.repeat(1 + rng.below(8)));
        }
        7 => {
            let other = rng.pick(corpus);
            if !other.is_empty() {
                let s = rng.below(other.len());
                let e = (s + 1 + rng.below(512)).min(other.len());
                let cut = (at + rng.below(512)).min(len);
                d.splice(at..cut, other[s..e].iter().copied());
            }
        }
        _ => {
            // Many small changes at once.
            for _ in 0..1 + rng.below(8) {
                if d.is_empty() {
                    break;
                }
                let i = rng.below(d.len());
                d[i] = rng.next() as u8;
            }
        }
    }
    d
}

// ---------------------------------------------------------------------------------------------
// The watched runner.

/// An input as the bytes of a file, to save it when it fails.
trait Input {
    fn bytes(&self) -> Vec<u8>;
}

impl Input for String {
    fn bytes(&self) -> Vec<u8> {
        self.as_bytes().to_vec()
    }
}

impl Input for Vec<u8> {
    fn bytes(&self) -> Vec<u8> {
        self.clone()
    }
}

impl Input for serde_json::Value {
    fn bytes(&self) -> Vec<u8> {
        self.to_string().into_bytes()
    }
}

/// Feeds `inputs` one by one to `check` on a worker thread; fails if an input panics (the panic
/// message and the input's case number are printed), takes longer than [`TIME_LIMIT`] or holds
/// more than [`ALLOC_LIMIT_BYTES`]. Returns (inputs tried, inputs the reader accepted).
fn run_watched<I: Input + Send + 'static, M: Fn(u64) -> I + Clone + Send + 'static>(
    name: &'static str,
    make: M,
    check: impl Fn(&I) -> Result<bool, String> + Send + 'static,
) -> (u64, u64) {
    let n = cases();
    let remake = make.clone();
    // A failing input is saved (regenerated from its case number: the inputs are deterministic)
    // so that it can be read and turned into a regression test.
    let saved = |k: u64| {
        let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("fuzz");
        let _ = std::fs::create_dir_all(&dir);
        let file = dir.join(format!("{}-case-{k}", name.replace(' ', "-")));
        let _ = std::fs::write(&file, remake(k).bytes());
        file.display().to_string()
    };
    let (tx, rx) = mpsc::channel::<(u64, Result<bool, String>, usize, Duration)>();
    let worker = std::thread::Builder::new()
        .name(format!("fuzz-{name}"))
        .stack_size(64 << 20)
        .spawn(move || {
            for k in 0..n {
                let input = make(k);
                let started = Instant::now();
                let (verdict, peak) = peak_bytes(|| check(&input));
                if tx.send((k, verdict, peak, started.elapsed())).is_err() {
                    return;
                }
            }
        })
        .unwrap();
    let started = Instant::now();
    let mut accepted = 0;
    for k in 0..n {
        match rx.recv_timeout(TIME_LIMIT) {
            Ok((got, verdict, peak, took)) => {
                assert_eq!(got, k);
                match verdict {
                    Ok(true) => accepted += 1,
                    Ok(false) => {}
                    Err(why) => panic!("{name}: case {k} (input in {}): {why}", saved(k)),
                }
                assert!(
                    peak <= ALLOC_LIMIT_BYTES,
                    "{name}: case {k} (input in {}) held {peak} bytes at once (limit \
                     {ALLOC_LIMIT_BYTES})",
                    saved(k)
                );
                assert!(
                    took <= TIME_LIMIT,
                    "{name}: case {k} (input in {}) took {took:?}",
                    saved(k)
                );
            }
            Err(mpsc::RecvTimeoutError::Timeout) => {
                panic!(
                    "{name}: case {k} (input in {}) did not return within {TIME_LIMIT:?}",
                    saved(k)
                )
            }
            Err(mpsc::RecvTimeoutError::Disconnected) => {
                // The worker died: its panic (already printed) says why.
                let e = worker.join().err().map(|p| {
                    p.downcast_ref::<String>()
                        .cloned()
                        .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
                        .unwrap_or_default()
                });
                panic!(
                    "{name}: case {k} (input in {}) panicked the reader: {e:?}",
                    saved(k)
                );
            }
        }
    }
    eprintln!(
        "fuzz {name}: {n} inputs ({accepted} accepted) in {:.1} s",
        started.elapsed().as_secs_f64()
    );
    (n, accepted)
}

// ---------------------------------------------------------------------------------------------
// Scenes.

/// The longest a scene may run, in physics ticks (see `tvdsim_engine::scene::MAX_TICKS`).
fn ticks_of(s: &Scene) -> f64 {
    (s.maneuver.launch_s + s.duration_s) / s.step_s
}

/// A scene's reader on text: Ok(true) when accepted (and then usable), Ok(false) when refused
/// with a well-formed error, Err when something is wrong with the reader.
fn check_scene_text(text: &str) -> Result<bool, String> {
    let path = Path::new("fuzz/hostile_scene.ron");
    match parse_scene(text, path) {
        Ok(scene) => {
            validate_scene(&scene).map_err(|e| format!("accepted, then invalid: {e}"))?;
            let ticks = ticks_of(&scene);
            if ticks.is_nan() || ticks > tvdsim_engine::scene::MAX_TICKS as f64 {
                return Err(format!("accepted a scene of {ticks} ticks"));
            }
            Ok(true)
        }
        Err(e) => {
            let shown = e.to_string();
            if e.path != path || !shown.starts_with("fuzz/hostile_scene.ron:") {
                return Err(format!("error does not name the file: {shown}"));
            }
            if e.field.is_empty() || e.message.is_empty() {
                return Err(format!("error without a field or message: {shown}"));
            }
            Ok(false)
        }
    }
}

#[test]
fn fuzz_scene_reader_structure_aware() {
    let corpus = scene_corpus();
    run_watched(
        "scene structure",
        move |k| {
            let mut rng = Rng(seed(1) ^ k);
            let mut t = rng.pick(&corpus).clone();
            for _ in 0..1 + rng.below(3) {
                t = mutate_structure(&t, HOSTILE_VALUES, &mut rng);
            }
            String::from_utf8_lossy(&t).into_owned()
        },
        |t| check_scene_text(t),
    );
}

#[test]
fn fuzz_scene_reader_byte_mutation() {
    let corpus = scene_corpus();
    run_watched(
        "scene bytes",
        move |k| {
            let mut rng = Rng(seed(2) ^ k);
            let mut t = rng.pick(&corpus).clone();
            for _ in 0..1 + rng.below(4) {
                t = mutate_bytes(&t, &corpus, &mut rng);
            }
            String::from_utf8_lossy(&t).into_owned()
        },
        |t| check_scene_text(t),
    );
}

/// Every number of a scene set to a hostile value, reaching every field and not only the ones a
/// shipped file writes: each shipped scene is parsed and written back in full (every field, its
/// default included, as RON text: the reader's own format, which holds non-finite numbers too),
/// then one to three of its numbers are replaced. Validation refuses the scene or it is usable;
/// both must happen, or the harness is not reaching the validator.
#[test]
fn fuzz_scene_validation_on_every_field() {
    let corpus: Vec<Vec<u8>> = scene_corpus()
        .iter()
        .map(|t| {
            let scene =
                parse_scene(std::str::from_utf8(t).unwrap(), Path::new("corpus.ron")).unwrap();
            let full = tvdsim_engine::scene::ron_options()
                .to_string(&scene)
                .unwrap();
            // The full text must read back as the same scene, or the mutations below start
            // from something the reader never accepts.
            let back = parse_scene(&full, Path::new("corpus-full.ron"))
                .unwrap_or_else(|e| panic!("a scene written in full does not read back: {e}"));
            assert_eq!(format!("{back:?}"), format!("{scene:?}"));
            full.into_bytes()
        })
        .collect();
    let (tried, accepted) = run_watched(
        "scene fields",
        move |k| {
            let mut rng = Rng(seed(3) ^ k);
            let mut t = rng.pick(&corpus).clone();
            for _ in 0..1 + rng.below(3) {
                let spans = number_spans(&t);
                if spans.is_empty() {
                    break;
                }
                let at = *rng.pick(&spans);
                t = replace(&t, at, rng.pick(HOSTILE_VALUES).as_bytes());
            }
            String::from_utf8_lossy(&t).into_owned()
        },
        |t| check_scene_text(t),
    );
    assert!(
        accepted > 0 && accepted < tried,
        "{accepted} of {tried} accepted: every input should not fall on one side"
    );
}

// ---------------------------------------------------------------------------------------------
// .tir files.

/// Loads the Magic Formula is probed at, as multiples of FNOMIN (0.05 to 3: a wheel nearly off the
/// ground to a heavily loaded one).
const PROBE_LOADS: [f64; 5] = [0.05, 0.5, 1.0, 2.0, 3.0];

fn check_tir_text(text: &str) -> Result<bool, String> {
    let path = "fuzz/hostile.tir";
    match MfCoefficients::from_tir_str(text, path) {
        Ok(c) => {
            for load in PROBE_LOADS {
                let fz = load * c.fnomin_n;
                for kappa in [-1.0, -0.1, 0.0, 0.05, 1.0] {
                    for alpha in [-0.5, -0.05, 0.0, 0.1, 0.5] {
                        for gamma in [-0.1, 0.0, 0.1] {
                            let f = combined_forces(&c, fz, kappa, alpha, gamma);
                            let all = [f.fx_n, f.fy_n, f.mu_x, f.mu_y, f.ky_n_per_rad];
                            if all.iter().any(|x| !x.is_finite()) {
                                return Err(format!(
                                    "accepted a tire whose forces are {all:?} at Fz = {fz} N, \
                                     kappa = {kappa}, alpha = {alpha} rad, gamma = {gamma} rad"
                                ));
                            }
                        }
                    }
                }
            }
            Ok(true)
        }
        Err(e) => {
            let shown = e.to_string();
            if !shown.starts_with(path) {
                return Err(format!("error does not name the file: {shown}"));
            }
            Ok(false)
        }
    }
}

#[test]
fn fuzz_tir_reader_structure_aware() {
    let corpus = read_all(&files_under("tests/fixtures/tir", ".tir"));
    // A .tir value is a bare number, so the wrong-typed values are bare words here.
    let values: Vec<&str> = HOSTILE_VALUES
        .iter()
        .copied()
        .chain(["1D999", "1.0D-3", "'meter'", "abc", "1,5", "--1", "0x10"])
        .collect();
    run_watched(
        "tir structure",
        move |k| {
            let mut rng = Rng(seed(4) ^ k);
            let mut t = rng.pick(&corpus).clone();
            for _ in 0..1 + rng.below(3) {
                t = mutate_tir_value(&t, &values, &mut rng);
            }
            String::from_utf8_lossy(&t).into_owned()
        },
        |t| check_tir_text(t),
    );
}

/// A `KEY = value` line's value changed, the line dropped or duplicated, or a key renamed.
fn mutate_tir_value(text: &[u8], values: &[&str], rng: &mut Rng) -> Vec<u8> {
    let lines: Vec<&[u8]> = text.split(|&b| b == b'\n').collect();
    let keyed: Vec<usize> = (0..lines.len())
        .filter(|&i| lines[i].contains(&b'=') && !lines[i].starts_with(b"$"))
        .collect();
    if keyed.is_empty() {
        return text.to_vec();
    }
    let i = *rng.pick(&keyed);
    let line = lines[i];
    let eq = line.iter().position(|&b| b == b'=').unwrap();
    let new_line: Vec<u8> = match rng.below(6) {
        0..=2 => {
            let mut l = line[..=eq].to_vec();
            l.push(b' ');
            l.extend_from_slice(rng.pick(values).as_bytes());
            l
        }
        3 => Vec::new(),
        4 => [line, b"\n", line].concat(),
        _ => {
            let mut l = hostile_string(rng).into_bytes();
            l.truncate(4096);
            l.extend_from_slice(&line[eq..]);
            l
        }
    };
    let mut out = Vec::with_capacity(text.len() + new_line.len());
    for (k, l) in lines.iter().enumerate() {
        if k > 0 {
            out.push(b'\n');
        }
        out.extend_from_slice(if k == i { &new_line } else { l });
    }
    out
}

#[test]
fn fuzz_tir_reader_byte_mutation() {
    let corpus = read_all(&files_under("tests/fixtures/tir", ".tir"));
    run_watched(
        "tir bytes",
        move |k| {
            let mut rng = Rng(seed(5) ^ k);
            let mut t = rng.pick(&corpus).clone();
            for _ in 0..1 + rng.below(4) {
                t = mutate_bytes(&t, &corpus, &mut rng);
            }
            String::from_utf8_lossy(&t).into_owned()
        },
        |t| check_tir_text(t),
    );
}

// ---------------------------------------------------------------------------------------------
// Replays.

fn replay_corpus() -> Vec<Vec<u8>> {
    let mut paths = files_under("tests/replays", ".tvdr");
    paths.extend(files_under("tests/fixtures", ".tvdr"));
    read_all(&paths)
}

/// The file with its checksum recomputed, so a change reaches the checks behind the frame.
fn with_valid_crc(mut b: Vec<u8>) -> Vec<u8> {
    if b.len() >= 12 + 16 {
        let body_end = b.len() - 12;
        let crc = crc32fast::hash(&b[..body_end]);
        b[body_end..body_end + 4].copy_from_slice(&crc.to_le_bytes());
        b[body_end + 4..].copy_from_slice(b"TVDSIMEN");
    }
    b
}

/// (header JSON, records) of a replay file.
fn split_replay(b: &[u8]) -> (&[u8], &[u8]) {
    let len = u32::from_le_bytes(b[12..16].try_into().unwrap()) as usize;
    (&b[16..16 + len], &b[16 + len..b.len() - 12])
}

/// A replay file from its parts, with lengths, checksum and end marker made right.
fn join_replay(version: &[u8], header: &[u8], records: &[u8]) -> Vec<u8> {
    let mut b = b"TVDSIMRP".to_vec();
    b.extend_from_slice(version);
    b.extend_from_slice(&(header.len() as u32).to_le_bytes());
    b.extend_from_slice(header);
    b.extend_from_slice(records);
    b.extend_from_slice(&[0; 4]);
    b.extend_from_slice(b"TVDSIMEN");
    with_valid_crc(b)
}

fn check_replay_bytes(b: &[u8]) -> Result<bool, String> {
    let path = Path::new("fuzz/hostile.tvdr");
    match Replay::from_bytes(b, path) {
        Ok(r) => {
            for (k, seg) in r.segments.iter().enumerate() {
                validate_scene(&seg.header.scene)
                    .map_err(|e| format!("accepted a replay whose segment {k} has {e}"))?;
                let ticks = ticks_of(&seg.header.scene);
                if ticks.is_nan() || ticks > tvdsim_engine::scene::MAX_TICKS as f64 {
                    return Err(format!("accepted a segment of {ticks} ticks"));
                }
            }
            if r.sample_every_ticks == 0 {
                return Err("accepted a sample interval of 0 ticks".into());
            }
            // Its files: every one a scene reads embedded, within the bound, matching its hash.
            if let ReplayFiles::Embedded(files) = &r.files {
                if let Some(f) = files.first_missing(&r.file_refs()) {
                    return Err(format!("accepted a replay without {} ({})", f.role, f.path));
                }
                for f in &files.files {
                    if f.bytes.len() > MAX_EMBEDDED_FILE_BYTES
                        || f.sha256 != tvdsim_engine::files::sha256(&f.bytes)
                    {
                        return Err(format!("accepted the embedded file {}", f.path));
                    }
                }
            }
            Ok(true)
        }
        Err(e) => {
            let shown = e.to_string();
            if e.path != path || !shown.starts_with("fuzz/hostile.tvdr: byte ") {
                return Err(format!("error does not name the file and byte: {shown}"));
            }
            if e.offset > b.len() {
                return Err(format!("error at byte {} past the end: {shown}", e.offset));
            }
            Ok(false)
        }
    }
}

#[test]
fn fuzz_replay_reader_structure_aware() {
    let corpus = replay_corpus();
    run_watched(
        "replay structure",
        move |k| {
            let mut rng = Rng(seed(6) ^ k);
            let file = rng.pick(&corpus);
            let (header, records) = split_replay(file);
            let mut header = header.to_vec();
            let mut records = records.to_vec();
            for _ in 0..1 + rng.below(3) {
                if rng.below(4) == 0 && records.len() >= 8 {
                    // A count or tick: one u64 of the records set to a hostile integer.
                    let at = rng.below(records.len() / 8) * 8;
                    let v: u64 = *rng.pick(&[0, 1, u64::MAX, u64::MAX / 2, 1 << 32, 1 << 40]);
                    records[at..at + 8].copy_from_slice(&v.to_le_bytes());
                } else {
                    // JSON has no NaN: the finite hostile values, and wrong types.
                    let json_values: Vec<&str> = HOSTILE_VALUES
                        .iter()
                        .copied()
                        .filter(|v| {
                            !matches!(*v, "NaN" | "inf" | "-inf" | "+inf" | "None" | "'c'")
                                && !v.starts_with("Some")
                                && !v.starts_with('(')
                        })
                        .chain(["null", "{\"a\":1}"])
                        .collect();
                    header = mutate_structure(&header, &json_values, &mut rng);
                }
            }
            join_replay(&file[8..12], &header, &records)
        },
        |b| check_replay_bytes(b),
    );
}

#[test]
fn fuzz_replay_reader_byte_mutation() {
    let corpus = replay_corpus();
    run_watched(
        "replay bytes",
        move |k| {
            let mut rng = Rng(seed(7) ^ k);
            let mut b = rng.pick(&corpus).clone();
            for _ in 0..1 + rng.below(4) {
                b = mutate_bytes(&b, &corpus, &mut rng);
            }
            // Half with the checksum made right again, so the body's checks are reached.
            if rng.below(2) == 0 {
                with_valid_crc(b)
            } else {
                b
            }
        },
        |b| check_replay_bytes(b),
    );
}

// ---------------------------------------------------------------------------------------------
// Sweep plans.

fn plan_corpus() -> Vec<Vec<u8>> {
    read_all(&files_under("examples/sweeps", ".sweep.ron"))
}

/// The plan's reader; a plan that reads is expanded when its counts are small (a plan of a million
/// legitimate points holds a million scenes, which is what it asks for, not a reader's flaw).
fn check_plan_text(text: &str) -> Result<bool, String> {
    // The real folder, so the plans' relative base scenes are found.
    let path = repo("examples/sweeps/hostile.sweep.ron");
    match tvdsim_engine::sweep::parse_plan(text, &path) {
        Ok(plan) => {
            let small = number_spans(text.as_bytes()).iter().all(|&(s, e)| {
                text[s..e]
                    .parse::<f64>()
                    .is_ok_and(|x| x.abs() <= 100.0 || x.fract() != 0.0)
            });
            if small {
                match plan.points() {
                    Ok(points) => {
                        for p in &points {
                            validate_scene(&p.scene)
                                .map_err(|e| format!("a point's scene is invalid: {e}"))?;
                        }
                    }
                    Err(e) => check_plan_error(&e, &path)?,
                }
            }
            Ok(true)
        }
        Err(e) => {
            check_plan_error(&e, &path)?;
            Ok(false)
        }
    }
}

fn check_plan_error(e: &tvdsim_engine::sweep::PlanError, path: &Path) -> Result<(), String> {
    let shown = e.to_string();
    // An error in an inline or named base scene names that scene's file; every other the plan.
    if e.path != path && !e.path.to_string_lossy().ends_with(".ron") {
        return Err(format!("error does not name the file: {shown}"));
    }
    if e.field.is_empty() || e.message.is_empty() {
        return Err(format!("error without a field or message: {shown}"));
    }
    Ok(())
}

#[test]
fn fuzz_sweep_plan_reader_structure_aware() {
    let corpus = plan_corpus();
    run_watched(
        "plan structure",
        move |k| {
            let mut rng = Rng(seed(8) ^ k);
            let mut t = rng.pick(&corpus).clone();
            for _ in 0..1 + rng.below(3) {
                t = mutate_structure(&t, HOSTILE_VALUES, &mut rng);
            }
            String::from_utf8_lossy(&t).into_owned()
        },
        |t| check_plan_text(t),
    );
}

#[test]
fn fuzz_sweep_plan_reader_byte_mutation() {
    let corpus = plan_corpus();
    run_watched(
        "plan bytes",
        move |k| {
            let mut rng = Rng(seed(9) ^ k);
            let mut t = rng.pick(&corpus).clone();
            for _ in 0..1 + rng.below(4) {
                t = mutate_bytes(&t, &corpus, &mut rng);
            }
            String::from_utf8_lossy(&t).into_owned()
        },
        |t| check_plan_text(t),
    );
}
