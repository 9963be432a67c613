#!/usr/bin/env bash
# Regenerates the documentation's screenshots from the current build, in a real window under Xvfb
# with Mesa's software Vulkan (apt-get install xvfb xauth mesa-vulkan-drivers): run from anywhere,
# `bash assets/screenshots/regenerate.sh`. Each picture is a scene (or replay) at a fixed time, so
# a change to what the window shows is seen here the next time this runs.
set -euo pipefail
cd "$(dirname "$0")/../.."
cargo build --release --bin tvdsim
bin="${CARGO_TARGET_DIR:-target}/release/tvdsim"
shot() { xvfb-run -a -s "-screen 0 1600x900x24" "$bin" "$@" --size 1600x900; }
# README and docs/window.md: the Rav-TVD with B2 pressed in a 5 degree turn, 3 s in.
shot drive scenes/paper/actuation_ravtvd_5deg_b2.ron --after 3 \
    --screenshot assets/screenshots/window.png
# docs/replays.md: the reference replay with a reset, played back, 6 s into its timeline.
shot replay tests/replays/window_drive_with_reset.tvdr --after 6 \
    --screenshot assets/screenshots/replay.png
