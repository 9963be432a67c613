//! The real window, rendered under Xvfb with Mesa's software Vulkan: `tvdsim drive --screenshot`
//! must save a picture in which the pad, the car and the lever panel are where they belong; a
//! drive driven by real key presses (xdotool) records a replay that re-simulates bit for bit; and
//! `tvdsim replay` plays one back with its timeline.
//!
//! Without Xvfb (or xdotool) a test says in one line that it did not run; `.ci/run` sets
//! `TVDSIM_REQUIRE_WINDOW=1`, which turns that skip into a failure so CI always renders.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::Mutex;

use crate::common::bin;

/// One window at a time: software rendering takes both cores, and three windows at once slow each
/// other down so much that frames are captured late.
static ONE_WINDOW: Mutex<()> = Mutex::new(());

fn one_window() -> std::sync::MutexGuard<'static, ()> {
    ONE_WINDOW.lock().unwrap_or_else(|e| e.into_inner())
}

/// Whether the tools are installed; a one-line skip otherwise, or a failure where CI requires it.
fn tools_available(tools: &[&str]) -> bool {
    let missing: Vec<_> = tools
        .iter()
        .filter(|t| {
            !Command::new("sh")
                .args(["-c", &format!("command -v {t}")])
                .output()
                .is_ok_and(|o| o.status.success())
        })
        .collect();
    if missing.is_empty() {
        return true;
    }
    let msg = format!(
        "window test did not run: {missing:?} not installed (apt-get install xvfb xauth mesa-vulkan-drivers xdotool)"
    );
    assert!(std::env::var_os("TVDSIM_REQUIRE_WINDOW").is_none(), "{msg}");
    eprintln!("{msg}");
    false
}

struct Picture {
    width: usize,
    height: usize,
    rgb: Vec<u8>,
}

impl Picture {
    fn load(path: &std::path::Path) -> Self {
        let decoder =
            png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
        let mut reader = decoder.read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size()];
        let info = reader.next_frame(&mut buf).unwrap();
        assert_eq!(info.color_type, png::ColorType::Rgb, "tvdsim saves RGB");
        buf.truncate(info.buffer_size());
        Self {
            width: info.width as usize,
            height: info.height as usize,
            rgb: buf,
        }
    }

    /// Fraction of pixels in a region (fractions of width and height) that satisfy `f(r, g, b)`.
    fn share(&self, x: (f64, f64), y: (f64, f64), f: impl Fn(u8, u8, u8) -> bool) -> f64 {
        let (x0, x1) = (
            (x.0 * self.width as f64) as usize,
            (x.1 * self.width as f64) as usize,
        );
        let (y0, y1) = (
            (y.0 * self.height as f64) as usize,
            (y.1 * self.height as f64) as usize,
        );
        let mut hits = 0;
        for py in y0..y1 {
            for px in x0..x1 {
                let i = 3 * (py * self.width + px);
                hits += usize::from(f(self.rgb[i], self.rgb[i + 1], self.rgb[i + 2]));
            }
        }
        hits as f64 / ((x1 - x0) * (y1 - y0)) as f64
    }
}

/// Opens `scene` in the real window under xvfb on a `screen` ("WxH"), drives it to scene time
/// `after_s` and takes a screenshot: the picture's path and the process's output (it must have
/// succeeded). The window picks its own size and quality (auto: Low on llvmpipe).
fn drive_screenshot(
    dir: &Path,
    screen: &str,
    scene: &str,
    after_s: &str,
) -> (PathBuf, std::process::Output) {
    let shot = dir.join("window.png");
    let out = Command::new("xvfb-run")
        .args(["-a", "-s", &format!("-screen 0 {screen}x24")])
        // a window that never reaches its screenshot fails the test instead of hanging CI
        .args(["timeout", "300"])
        .arg(env!("CARGO_BIN_EXE_tvdsim"))
        .args(["drive", scene, "--after", after_s, "--screenshot"])
        .arg(&shot)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "drive failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    (shot, out)
}

/// The exit report's line and a number read after `key` in it.
fn report_number(report: &str, key: &str) -> f64 {
    report
        .split_once(key)
        .and_then(|(_, r)| {
            r.trim_start()
                .split(|c: char| !(c.is_ascii_digit() || c == '.'))
                .next()
        })
        .and_then(|x| x.parse().ok())
        .unwrap_or_else(|| panic!("no {key:?} in {report}"))
}

/// The floor at Low on llvmpipe at 1280x720: half the window's 15 fps target on a software
/// renderer. On a quiet 2-core machine the window draws about 20 fps there (49 ms a frame, p95
/// 62 ms); with three other builds sharing the cores it draws 7-13 fps. A CI run, which has the
/// machine to itself, passes with room to spare, and a change that makes the window unusable
/// (it drew 1-1.6 fps before its software-renderer work) fails.
const MIN_FPS_LOW_1280X720: f64 = 7.5;

#[test]
fn the_window_renders_the_pad_the_car_and_the_lever_panel_at_low_quality_fast_enough() {
    if !tools_available(&["xvfb-run"]) {
        return;
    }
    let _window = one_window();
    let dir = tempfile::tempdir().unwrap();
    // a 1280x720 screen: the window fits it, and picks Low quality for llvmpipe by itself
    let (shot, out) = drive_screenshot(dir.path(), "1280x720", "tests/window_scene.ron", "10");
    let err = String::from_utf8_lossy(&out.stderr);
    let report = err
        .lines()
        .find(|l| l.starts_with("window: "))
        .unwrap_or_else(|| panic!("no frame report: {err}"));
    eprintln!("{report}");
    assert!(
        err.contains("quality low (auto: llvmpipe"),
        "auto quality on llvmpipe is low: {err}"
    );
    // slow frames must not slow the simulation: each frame catches up with real time
    let rtf = report_number(report, "simulated x");
    assert!(rtf > 0.95, "the simulation fell behind real time: {report}");
    let mean_ms = report_number(report, "frame time mean");
    let fps = 1000.0 / mean_ms;
    assert!(
        fps >= MIN_FPS_LOW_1280X720,
        "{fps:.1} fps at Low, below the floor of {MIN_FPS_LOW_1280X720}: {report}"
    );
    let p = Picture::load(&shot);
    // fitted to the screen with a margin (it was 1600x900 whatever the screen, and clipped)
    assert!(
        p.width <= 1280 && p.height <= 720 && p.width >= 1100 && p.height >= 600,
        "{}x{}",
        p.width,
        p.height
    );
    // the 3-D view is right of the lever panel (38 % of the width); the HUD is at its top right
    // sky: blue across the top of the 3-D view, left of the HUD
    let sky = p.share((0.40, 0.52), (0.0, 0.03), |r, g, b| {
        b > 180 && b > r + 40 && g > r
    });
    // pad: grey asphalt at the bottom right of the view (at Low unlit, in the lit pad's color)
    let pad = p.share((0.75, 1.0), (0.75, 0.95), |r, g, b| {
        r.abs_diff(g) < 12 && g.abs_diff(b) < 12 && (60..200).contains(&r)
    });
    // the car: red paint at the centre of the 3-D view, where the chase camera (no smoothing in
    // screenshot runs) puts the body, its red lower half just below the middle (the camera once
    // ran before the pose was interpolated and drew the car a frame ahead, higher up)
    let car = p.share((0.64, 0.74), (0.5, 0.62), |r, g, b| {
        u16::from(r) > 100 && u16::from(r) > 2 * u16::from(g.max(b))
    });
    // the lever panel on the left: egui's dark background, with the lever line (light blue) on it
    let panel = p.share((0.0, 0.33), (0.0, 1.0), |r, g, b| {
        r < 40 && g < 40 && b < 40
    });
    let lever = p.share((0.0, 0.33), (0.03, 0.3), |r, g, b| {
        b > 200 && r < 140 && g > 120
    });
    eprintln!("sky {sky:.3} pad {pad:.3} car {car:.3} panel {panel:.3} lever {lever:.4}");
    assert!(sky > 0.8, "sky {sky}");
    assert!(pad > 0.5, "pad {pad}");
    assert!(car > 0.15, "car {car}");
    assert!(panel > 0.4, "panel {panel}");
    assert!(lever > 0.001, "lever line {lever}");
}

/// The lane change in the window: the driver's target path (magenta, a color nothing else on the
/// pad has) runs ahead of the car through the course, whose cones stand beside it.
#[test]
fn the_window_draws_the_lane_changes_path_and_cones() {
    if !tools_available(&["xvfb-run"]) {
        return;
    }
    let _window = one_window();
    let dir = tempfile::tempdir().unwrap();
    // t = 12 s: the car is 1 s past the entry gate (11.0 s), the swerve to the side lane ahead.
    let (shot, _) = drive_screenshot(
        dir.path(),
        "1600x900",
        "scenes/maneuvers/double_lane_change.ron",
        "12.0",
    );
    if let Ok(keep) = std::env::var("TVDSIM_KEEP_SCREENSHOT") {
        std::fs::copy(&shot, keep).unwrap();
    }
    let p = Picture::load(&shot);
    let magenta = |r: u8, g: u8, b: u8| r > 150 && b > 150 && g < 90;
    // The 3-D view right of the lever panel, below the HUD (the plots' own magenta lines are in
    // the panel): the path runs there, from under the car to the side lane ahead.
    let path = p.share((0.40, 1.0), (0.35, 1.0), magenta);
    eprintln!("path {path:.4}");
    assert!(path > 0.0005, "no target path drawn: {path}");
}

/// Real key presses into the real window: drive off, start recording with V mid-drive, steer,
/// switch B1 on, reset with R, drive again, switch B2 on, stop recording with V, quit with Esc.
const KEYBOARD_DRIVE: &str = r#"
"$0" drive > drive.log 2>&1 &
pid=$!
for i in $(seq 1 240); do xdotool search --name tvdsim >/dev/null 2>&1 && break; sleep 0.5; done
sleep 5
xdotool windowfocus "$(xdotool search --name tvdsim | head -1)"
for k in Up Up Up Up Up Up; do xdotool key $k; sleep 0.5; done
sleep 2
xdotool key v; sleep 1
xdotool keydown Left; sleep 3; xdotool keyup Left; sleep 1
xdotool key 1; sleep 3
xdotool key r; sleep 3
xdotool key Up; sleep 0.5; xdotool key Up; sleep 2
xdotool key 2; sleep 3
xdotool key v; sleep 2
xdotool key Escape
wait $pid
"#;

#[test]
fn a_keyboard_drive_recorded_in_the_window_re_simulates_bit_for_bit() {
    use tvdsim::replay::Replay;
    use tvdsim::sim::RunCause;
    if !tools_available(&["xvfb-run", "xdotool"]) {
        return;
    }
    let _window = one_window();
    let dir = tempfile::tempdir().unwrap();
    let out = Command::new("xvfb-run")
        .args([
            "-a",
            "-s",
            "-screen 0 1600x900x24",
            "sh",
            "-c",
            KEYBOARD_DRIVE,
        ])
        .arg(env!("CARGO_BIN_EXE_tvdsim"))
        .current_dir(dir.path())
        .output()
        .unwrap();
    let log = std::fs::read_to_string(dir.path().join("drive.log")).unwrap_or_default();
    assert!(out.status.success(), "drive failed: {log}");
    let files: Vec<_> = std::fs::read_dir(dir.path().join("recordings"))
        .unwrap_or_else(|e| panic!("no recordings folder ({e}): {log}"))
        .map(|e| e.unwrap().path())
        .collect();
    assert_eq!(files.len(), 1, "{files:?}");
    let replay = Replay::read(&files[0]).unwrap();
    let causes: Vec<_> = replay.segments.iter().map(|s| s.header.cause).collect();
    assert_eq!(causes, [RunCause::Start, RunCause::Reset], "{log}");
    let first = &replay.segments[0];
    assert!(
        first.header.play_from_tick > 0,
        "recording started mid-drive"
    );
    assert!(
        first
            .commands
            .iter()
            .any(|(_, c)| c.actuator_n[0] > 0.0 && c.steer_deg > 0.0),
        "B1 and the left steer reached the recording"
    );
    let second = &replay.segments[1];
    assert!(second.commands.iter().any(|(_, c)| c.actuator_n[1] > 0.0));
    let verify = bin()
        .args(["replay", "verify"])
        .arg(&files[0])
        .output()
        .unwrap();
    let said = String::from_utf8_lossy(&verify.stdout);
    eprintln!("{said}");
    assert!(
        verify.status.success() && said.contains("bit for bit (2 segment(s)"),
        "{said}{}",
        String::from_utf8_lossy(&verify.stderr)
    );
}

#[test]
fn a_replay_plays_in_the_window_with_its_timeline_and_matches_the_recording() {
    if !tools_available(&["xvfb-run"]) {
        return;
    }
    let _window = one_window();
    let dir = tempfile::tempdir().unwrap();
    let shot = dir.path().join("replay.png");
    // 8 s into the timeline is in the second segment (after the reset at 6.07 s): the playback
    // restarts that segment and runs ahead to it
    let out = Command::new("xvfb-run")
        .args(["-a", "-s", "-screen 0 1600x900x24"])
        .arg(env!("CARGO_BIN_EXE_tvdsim"))
        .args([
            "replay",
            "tests/replays/window_drive_with_reset.tvdr",
            "--at",
            "8",
            "--after",
            "9",
            "--screenshot",
        ])
        .arg(&shot)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "replay failed: {err}");
    let report = err
        .lines()
        .find(|l| l.starts_with("playback: "))
        .unwrap_or_else(|| panic!("no playback report: {err}"));
    eprintln!("{report}");
    assert!(
        report.starts_with("playback: segment 2/2 at ") && report.ends_with("no difference"),
        "{report}"
    );
    let matched: usize = report
        .split(", ")
        .find_map(|p| p.strip_suffix(" recorded samples matched"))
        .and_then(|n| n.parse().ok())
        .unwrap_or(0);
    assert!(matched >= 10, "{report}");
    let p = Picture::load(&shot);
    // the timeline window at the bottom of the 3-D view, with its green "matches" line
    let timeline = p.share((0.48, 0.87), (0.84, 0.98), |r, g, b| {
        r < 40 && g < 40 && b < 40
    });
    let green = p.share((0.48, 0.87), (0.95, 0.98), |r, g, b| {
        g > 150 && r < 140 && b < 140
    });
    eprintln!("timeline {timeline:.3} green {green:.4}");
    assert!(timeline > 0.5, "timeline panel {timeline}");
    assert!(green > 0.005, "matching line {green}");
}

#[test]
fn a_screenshot_asked_for_after_the_runs_end_is_taken_at_its_end() {
    if !tools_available(&["xvfb-run"]) {
        return;
    }
    let _window = one_window();
    let dir = tempfile::tempdir().unwrap();
    // the scene ends at its duration, 5 s; the window once waited for t = 60 s for ever
    let (shot, out) = drive_screenshot(
        dir.path(),
        "1280x720",
        "scenes/paper/rav_b1_no_steer.ron",
        "60",
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("note: the run ended at t = ") && err.contains("before --after 60 s"),
        "{err}"
    );
    assert!(std::fs::metadata(&shot).unwrap().len() > 10_000);
}
