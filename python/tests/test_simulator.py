"""The stepping API: `tvdsim.Simulator` and `tvdsim.BatchSimulator`.

A scene stepped from Python with its own schedule's commands gives, bit for bit, the headless run
of the scene (`tvdsim.run`, whose CSV is `tvdsim run`'s); a batch car gives its simulator's run;
bad commands are ValueErrors naming the field; a long step releases the GIL and answers
signals."""

from __future__ import annotations

import math
import signal
import threading
import time

import numpy as np
import pytest

import tvdsim

#: A schedules scene with a steer step, a brake step and a speed change (Rav-TVD, dry), short.
SCENE_RON = """
Scene(
    name: "stepping-bit-for-bit",
    driveline: (kind: Rav-TVD),
    duration_s: 3.0,
    output: (y_at_s: [], sample_every_s: 0.01),
    maneuver: (
        launch_s: 6.0,
        target_speed_kmh: (initial: 60.0, points: [(1.5, 55.0)]),
        steer_deg: (initial: 0.0, points: [(0.2, 3.0), (2.0, -1.0)]),
        actuator1_n: (initial: 0.0, points: [(0.5, 4000.0)]),
        actuator2_n: (initial: 0.0, points: [(2.2, 1500.0)]),
    ),
)
"""


def scene(**params) -> tvdsim.Scene:
    s = tvdsim.Scene.from_ron(SCENE_RON)
    return s.with_params(params) if params else s


def value_at(initial: float, points: list, t: float) -> float:
    """A step schedule's value at t (the engine's `Schedule::value_at`, Step interpolation)."""
    v = initial
    for pt, pv in points:
        if pt <= t:
            v = pv
    return v


def schedule_command(t: float) -> dict:
    return {
        "target_speed_kmh": value_at(60.0, [(1.5, 55.0)], t),
        "steer_deg": value_at(0.0, [(0.2, 3.0), (2.0, -1.0)], t),
        "actuator_n": (value_at(0.0, [(0.5, 4000.0)], t), value_at(0.0, [(2.2, 1500.0)], t)),
    }


def drive_schedule(sim) -> int:
    """Feeds the scene's own schedule to `sim`, one tick a step (each tick's command from the
    time it starts at), to the end of the run; returns the ticks."""
    ticks = 0
    while not sim.finished:
        sim.step(schedule_command(sim.time_s), ticks=1)
        ticks += 1
    return ticks


def bits(a) -> np.ndarray:
    return np.ascontiguousarray(a, dtype=np.float64).view(np.uint64)


def assert_same_columns(mine: dict, theirs: dict) -> None:
    assert list(mine) == list(theirs)
    for name in theirs:
        a, b = mine[name], theirs[name]
        if isinstance(a, list):
            assert a == list(b), name
        else:
            assert a.shape == b.shape, name
            assert np.array_equal(bits(a), bits(b)), f"column {name} differs"


def test_a_schedule_scene_fed_its_own_schedule_gives_the_headless_run_bit_for_bit():
    s = scene()
    sim = tvdsim.Simulator(s)
    assert sim.tick == 0 and sim.time_s == -6.0 and sim.state() is None
    ticks = drive_schedule(sim)
    assert ticks == round((6.0 + 3.0) / 0.005)
    assert sim.status()["stop_reason"] == "reached the scene's duration"
    run = tvdsim.run(s)
    assert_same_columns(sim.history(), run.telemetry)
    # and the CSV text, byte for byte (tvdsim.run's is `tvdsim run`'s)
    assert sim.history_csv() == run.to_csv()
    # the run did something: it turned and braked
    h = sim.history()
    assert h["yaw_rate_degps"].max() > 2.0
    assert h["B1_force_n"].max() == 4000.0


def test_the_history_csv_is_the_clis_csv_of_the_scene_byte_for_byte(cli, tmp_path):
    path = tmp_path / "stepping.ron"
    path.write_text(SCENE_RON)
    cli("run", str(path), "--out", str(tmp_path), "--quiet")
    sim = tvdsim.Simulator(tvdsim.load_scene(path))
    drive_schedule(sim)
    assert sim.history_csv() == (tmp_path / "stepping-bit-for-bit.csv").read_text()


def test_a_step_of_many_ticks_is_the_same_as_as_many_steps_of_one():
    a, b = tvdsim.Simulator(scene()), tvdsim.Simulator(scene())
    command = {"target_speed_kmh": 50.0, "steer_deg": 2.0, "yaw_moment_nm": 400.0}
    a.step(command, ticks=1500)
    for _ in range(1500):
        b.step(command)
    assert a.state() == b.state()
    assert a.tick == b.tick == 1500


def test_state_has_the_csv_columns_and_the_command_holds_between_steps():
    sim = tvdsim.Simulator(scene())
    sim.step({"target_speed_kmh": 40.0, "steer_deg": 1.0}, ticks=10)
    state = sim.state()
    assert list(state) == sim.columns
    assert state["steer_deg"] == 1.0 and state["target_speed_kmh"] == 40.0
    assert state["B1_state"] in ("open", "stuck", "slip+", "slip-")
    sim.step({"steer_deg": -2.0}, ticks=10)  # the speed and the actuators hold
    assert sim.command == {"steer_deg": -2.0, "target_speed_kmh": 40.0, "actuator_n": (0.0, 0.0)}
    assert sim.state()["target_speed_kmh"] == 40.0
    sim.step({"throttle": 0.3, "yaw_control": True})
    assert sim.command["throttle"] == 0.3 and sim.command["yaw_control"] is True
    assert math.isclose(sim.state()["drive_torque_nm"], 0.3 * 350.0)


@pytest.mark.parametrize(
    "command, says",
    [
        ({"steer_deg": float("nan")}, "steer_deg"),
        ({"steer_deg": 60.0}, "steer_deg"),
        ({"target_speed_kmh": -1.0}, "target_speed_kmh"),
        ({"throttle": 1.5}, "throttle"),
        ({"drive_torque_nm": 1e4}, "drive_torque_nm"),
        ({"actuator_n": (0.0, float("inf"))}, "actuator_n[1]"),
        ({"actuator_n": (-5.0, 0.0)}, "actuator_n[0]"),
        ({"actuator_n": (1.0,)}, "actuator_n"),
        ({"yaw_moment_nm": float("nan")}, "yaw_moment_nm"),
        ({"yaw_control": False}, "yaw_control"),
        ({"steer": 1.0}, "steer_deg"),  # an unknown key lists the ones there are
        ({"throttle": 0.1, "target_speed_kmh": 30.0}, "one of them"),
        ({"actuator_n": (0, 0), "yaw_moment_nm": 1.0}, "one of them"),
    ],
)
def test_a_bad_command_is_a_value_error_naming_the_field_and_nothing_runs(command, says):
    sim = tvdsim.Simulator(scene())
    sim.step({"target_speed_kmh": 30.0}, ticks=5)
    before = sim.state()
    with pytest.raises(ValueError, match=None) as e:
        sim.step(command, ticks=5)
    assert says in str(e.value), str(e.value)
    assert sim.tick == 5 and sim.state() == before
    assert sim.command["target_speed_kmh"] == 30.0


def test_a_value_of_the_wrong_type_is_a_type_error_naming_the_field():
    sim = tvdsim.Simulator(scene())
    with pytest.raises(TypeError, match="steer_deg"):
        sim.step({"steer_deg": "left"})
    with pytest.raises(TypeError, match="steer_deg"):
        sim.step({"steer_deg": True})
    with pytest.raises(ValueError, match="ticks = 0"):
        sim.step(None, ticks=0)


def test_a_run_that_is_over_refuses_steps_until_reset_which_starts_it_over_bit_for_bit():
    s = scene(duration_s=0.5)
    sim = tvdsim.Simulator(s)
    assert sim.step({"target_speed_kmh": 50.0, "steer_deg": 2.0}, ticks=10**6) is True
    first = sim.history()
    assert sim.tick == round(6.5 / 0.005)
    with pytest.raises(RuntimeError, match="reset"):
        sim.step()
    sim.reset()
    assert sim.tick == 0 and sim.state() is None
    # the command in force stays through the reset
    sim.step(ticks=10**6)
    assert_same_columns(sim.history(), first)


def test_a_yaw_moment_request_yaws_the_car_its_way():
    rates = {}
    for moment in (-1500.0, 0.0, 1500.0):
        sim = tvdsim.Simulator(scene())
        sim.step({"target_speed_kmh": 60.0}, ticks=1200)  # the launch
        sim.step({"yaw_moment_nm": moment}, ticks=400)
        rates[moment] = sim.state()["yaw_rate_degps"]
    assert rates[-1500.0] < rates[0.0] - 0.5
    assert rates[1500.0] > rates[0.0] + 0.5


def test_each_batch_car_is_its_simulator_bit_for_bit():
    scenes = [scene(), scene(**{"driveline.kind": "SPC-TVD"}), scene(**{"driveline.kind": "OD"})]
    commands = [
        {"target_speed_kmh": 60.0, "steer_deg": 2.0},
        {"target_speed_kmh": 45.0, "yaw_moment_nm": 800.0},
        {"throttle": 0.4, "steer_deg": -3.0},
    ]
    batch = tvdsim.BatchSimulator(scenes)
    assert len(batch) == 3
    batch.step(commands, ticks=900)
    batch.step([None, {"steer_deg": 4.0}, None], ticks=300)
    for i, (s, c) in enumerate(zip(scenes, commands)):
        sim = tvdsim.Simulator(s)
        sim.step(c, ticks=900)
        sim.step({"steer_deg": 4.0} if i == 1 else None, ticks=300)
        assert_same_columns(batch.history(i), sim.history())
        assert batch.state(i) == sim.state()
    # a reset car starts over; the others go on undisturbed
    batch.reset_car(1)
    assert batch.state(1) is None and batch.time_s[1] == -6.0
    with pytest.raises(IndexError, match="3 cars"):
        batch.state(3)
    with pytest.raises(ValueError, match="car 2: .*steer_deg"):
        batch.step([None, None, {"steer_deg": float("nan")}])


def test_a_long_step_releases_the_gil():
    sim = tvdsim.Simulator(scene(duration_s=300.0))
    counts = []
    stop = threading.Event()

    def count():
        n = 0
        while not stop.is_set():
            n += 1
            if n % 1000 == 0:
                counts.append(time.perf_counter())

    t = threading.Thread(target=count)
    t.start()
    try:
        start = time.perf_counter()
        sim.step({"target_speed_kmh": 60.0}, ticks=30_000)  # a few tenths of a second
        end = time.perf_counter()
    finally:
        stop.set()
        t.join()
    during = [c for c in counts if start < c < end]
    # The other thread counted on through the step (with the GIL held it could not have).
    assert sim.tick == 30_000
    assert len(during) > 10, (len(during), end - start)


def test_a_signal_stops_a_long_step_between_slices():
    class Stop(Exception):
        pass

    def handler(signum, frame):
        raise Stop()

    sim = tvdsim.Simulator(scene(duration_s=3000.0))
    old = signal.signal(signal.SIGALRM, handler)
    try:
        signal.setitimer(signal.ITIMER_REAL, 0.2)
        start = time.perf_counter()
        with pytest.raises(Stop):
            sim.step({"target_speed_kmh": 60.0}, ticks=600_000)
        took = time.perf_counter() - start
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)
    # 600 000 ticks would take tens of seconds; the signal ended it within a slice.
    assert took < 2.0, took
    assert 0 < sim.tick < 600_000


# ---- docs/python.md's stepping examples ------------------------------------------------------


def stepping_examples() -> list[str]:
    import re
    from pathlib import Path

    text = (Path(__file__).resolve().parents[2] / "docs" / "python.md").read_text()
    part = text[text.index("<!-- stepping examples:") : text.index("<!-- end of the stepping examples -->")]
    return re.findall(r"```python\n(.*?)```", part, flags=re.S)


@pytest.mark.parametrize("k", range(len(stepping_examples())))
def test_the_docs_stepping_examples_run(k, monkeypatch):
    import contextlib
    import io
    from pathlib import Path

    monkeypatch.chdir(Path(__file__).resolve().parents[2])
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(stepping_examples()[k], f"docs/python.md stepping example {k}", "exec"), {})
    assert out.getvalue()


def test_a_batch_refuses_scenes_of_different_steps_and_a_simulator_a_scene_it_cannot_run():
    with pytest.raises(ValueError, match="step_s"):
        tvdsim.BatchSimulator([scene(), scene(step_s=0.0025)])
    with pytest.raises(ValueError, match="one scene or more"):
        tvdsim.BatchSimulator([])
