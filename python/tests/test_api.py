"""The scripting API: scenes, parameters, runs, sweeps, the paper's studies, errors, Ctrl-C.

Every comparison with the command line runs the `tvdsim` binary of the same checkout (TVDSIM_BIN,
see conftest.py) on the same inputs and compares what it wrote with what the package returned,
value for value."""

from __future__ import annotations

import csv
import json
import math
import pickle
import re
import signal
import subprocess
import sys
import textwrap
import threading
import time
from pathlib import Path

import numpy as np
import pytest

import tvdsim

REPO = Path(__file__).resolve().parents[2]
#: A short scene whose brake slips: the Rav-TVD, B1 at 7200 N from 0.2 s, 5 s after the launch.
PAPER_B1 = REPO / "scenes/paper/rav_b1_no_steer.ron"
#: A short maneuver scene with metrics.
STEP_STEER = REPO / "scenes/maneuvers/step_steer.ron"
#: Summary fields that measure the machine, not the physics.
MACHINE = {"wall_time_s", "real_time_factor"}


def short(scene: tvdsim.Scene, seconds: float = 2.0) -> tvdsim.Scene:
    return scene.with_params({"duration_s": seconds})


# ---- scenes --------------------------------------------------------------------------------


def test_a_scene_loads_from_its_file_and_from_its_text_alike():
    from_file = tvdsim.load_scene(PAPER_B1)
    from_text = tvdsim.Scene.from_ron(PAPER_B1.read_text(), path=PAPER_B1)
    assert from_file == from_text
    assert from_file.name == "paper-rav-b1-no-steer"
    assert from_file.driveline == "Rav-TVD"
    # to_ron writes what from_ron reads back, and a pickle goes through it.
    assert tvdsim.Scene.from_ron(from_file.to_ron()) == from_file
    assert pickle.loads(pickle.dumps(from_file)) == from_file


def test_with_params_sets_the_sweep_plans_paths_and_leaves_the_scene_as_it_was():
    base = tvdsim.load_scene(PAPER_B1)
    changed = base.with_params({"driveline.i_sl": 1.4, "vehicle.cg_to_front_axle_m": 1.2})
    assert changed.get("driveline.i_sl") == 1.4
    assert changed.get("driveline.ratios.i_sl") == 1.4  # the short form's full path
    assert changed.get("vehicle.cg_to_front_axle_m") == 1.2
    assert base.get("driveline.i_sl") == 1.5  # the paper's
    assert changed != base
    # A list element by number, and the driveline's kind (a text) with its defaults.
    assert base.with_params({"maneuver.actuator1_n.points.0.1": 6000}).get(
        "maneuver.actuator1_n.points.0.1"
    ) == 6000.0
    od = base.with_params({"driveline.kind": "OD"})
    assert od.driveline == "OD"


def test_with_params_gives_the_scene_a_sweep_point_runs():
    plan = {
        "base": str(PAPER_B1),
        "parameters": [{"path": "driveline.i_sl", "values": [1.4]}],
    }
    scene = tvdsim.load_scene(PAPER_B1).with_params({"driveline.i_sl": 1.4})
    swept = tvdsim.sweep(plan)
    assert list(swept.table["driveline.i_sl"]) == [1.4]
    alone = tvdsim.run(scene)
    # The sweep's row is this scene's summary, bit for bit.
    for key, value in alone.summary.items():
        if key in MACHINE or not isinstance(value, float):
            continue
        assert swept.table[key][0] == value, key


def test_a_typo_in_a_parameter_path_gets_the_plans_guess():
    scene = tvdsim.load_scene(PAPER_B1)
    with pytest.raises(tvdsim.ParameterError) as e:
        scene.with_params({"vehicle.mas_kg": 1200.0})
    assert isinstance(e.value, ValueError)
    assert e.value.path == "vehicle.mas_kg"
    assert "`vehicle` has no field `mas_kg`" in e.value.message
    assert "did you mean `mass_kg`?" in e.value.allowed
    assert str(e.value).startswith("parameter vehicle.mas_kg: ")


@pytest.mark.parametrize(
    "params, says",
    [
        ({"driveline.i_ss": 1.0}, "not valid"),
        ({"vehicle.mass_kg": float("nan")}, "not finite"),
        ({"vehicle.mass_kg": "heavy"}, "does not fit the field"),
        ({"vehicle.mass_kg": True}, "the value is a bool"),
        ({"vehicle.mass_kg": [1200.0]}, "the value is a list"),
        ({"vehicle": 1.0}, "group of fields"),
    ],
)
def test_bad_parameter_values_are_value_errors_that_say_why(params, says):
    with pytest.raises(tvdsim.ParameterError) as e:
        tvdsim.load_scene(PAPER_B1).with_params(params)
    assert says in str(e.value)


# ---- errors --------------------------------------------------------------------------------

BAD_RANGE = """Scene(
    name: "bad",
    vehicle: (
        mass_kg: -5.0,
    ),
)
"""

BAD_FIELD = """Scene(
    name: "bad",
    driveline: (kind: Rav-TVD, ratios: (i_sl: 1.5, i_sx: 2.0)),
)
"""


def test_a_scene_file_with_a_bad_value_raises_scene_error_at_its_line_and_column(tmp_path):
    path = tmp_path / "bad.ron"
    path.write_text(BAD_RANGE)
    with pytest.raises(tvdsim.SceneError) as e:
        tvdsim.load_scene(path)
    err = e.value
    assert isinstance(err, ValueError)
    assert err.file == str(path)
    # At the field, on line 4.
    line = BAD_RANGE.splitlines()[3]
    assert (err.line, err.column) == (4, line.index("mass_kg") + 1)
    assert err.field == "vehicle.mass_kg"
    assert err.allowed
    assert str(err) == (
        f"{path}:{err.line}:{err.column}: field vehicle.mass_kg: {err.message} "
        f"(allowed: {err.allowed})"
    )


def test_an_unknown_field_is_placed_and_named_with_what_is_allowed(tmp_path):
    path = tmp_path / "typo.ron"
    path.write_text(BAD_FIELD)
    with pytest.raises(tvdsim.SceneError) as e:
        tvdsim.load_scene(path)
    line = BAD_FIELD.splitlines()[2]
    assert (e.value.line, e.value.column) == (3, line.index("i_sx") + 1)
    assert e.value.field == "driveline.ratios.i_sx"
    assert "i_ss" in e.value.allowed
    # The same text given as a string says <string>.
    with pytest.raises(tvdsim.SceneError) as e:
        tvdsim.Scene.from_ron(BAD_FIELD)
    assert e.value.file == "<string>"


def test_a_missing_file_is_a_scene_error_at_line_0(tmp_path):
    with pytest.raises(tvdsim.SceneError) as e:
        tvdsim.load_scene(tmp_path / "none.ron")
    assert (e.value.line, e.value.column, e.value.field) == (0, 0, "<file>")
    assert "cannot read the scene file" in e.value.message


def test_run_takes_a_scene_only():
    with pytest.raises(TypeError, match="tvdsim.Scene"):
        tvdsim.run(str(PAPER_B1))


# ---- runs ----------------------------------------------------------------------------------


def read_csv(path: Path) -> tuple[list[str], list[list[str]]]:
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def test_run_gives_the_clis_csv_columns_and_values_bit_for_bit(cli, tmp_path):
    scene = tvdsim.load_scene(PAPER_B1)
    result = tvdsim.run(scene)
    cli("run", str(PAPER_B1), "--out", str(tmp_path), "--quiet")
    csv_file = tmp_path / "paper-rav-b1-no-steer.csv"
    header, rows = read_csv(csv_file)
    t = result.telemetry
    assert list(t) == header
    assert all(len(v) == len(rows) for v in t.values())
    assert len(rows) > 100
    states = set()
    for k, name in enumerate(header):
        column = t[name]
        if name.endswith("_state"):
            assert column.dtype.kind == "U"
            assert list(column) == [r[k] for r in rows], name
            states |= set(column)
            continue
        assert column.dtype == np.float64
        decimals = 4 if name == "t_s" else 6
        # The CSV prints the exact values rounded: printing ours the same way gives its text.
        assert [f"{x:.{decimals}f}" for x in column] == [r[k] for r in rows], name
    assert len(states) >= 2, states  # the brake's label column is not one constant
    # The whole file, byte for byte, from the same cells.
    assert result.to_csv() == csv_file.read_text()


def test_run_summary_is_the_clis_json_summary(cli, tmp_path):
    result = tvdsim.run(tvdsim.load_scene(PAPER_B1))
    printed = cli("run", str(PAPER_B1), "--out", str(tmp_path), "--json").stdout
    theirs = json.loads(printed)
    ours = result.summary
    assert set(ours) == set(theirs)
    for key in set(ours) - MACHINE:
        assert ours[key] == theirs[key], key
    assert ours["outcome"] == theirs["outcome"]
    assert result.metrics is None  # a schedules scene has no maneuver metrics


def test_a_maneuver_scene_has_its_metrics(cli, tmp_path):
    result = tvdsim.run(tvdsim.load_scene(STEP_STEER))
    m = result.metrics
    assert m is not None and m == result.summary["metrics"]
    assert isinstance(m["yaw_rate_response_time_s"], float)
    theirs = json.loads(cli("run", str(STEP_STEER), "--out", str(tmp_path), "--json").stdout)
    assert m == theirs["metrics"]


def test_to_pandas_is_the_telemetry_as_a_frame():
    pd = pytest.importorskip("pandas")
    result = tvdsim.run(short(tvdsim.load_scene(PAPER_B1)))
    frame = result.to_pandas()
    assert isinstance(frame, pd.DataFrame)
    assert list(frame.columns) == list(result.telemetry)
    assert len(frame) == len(result.telemetry["t_s"])
    np.testing.assert_array_equal(frame["y_m"].to_numpy(), result.telemetry["y_m"])


def test_to_pandas_without_pandas_says_how_to_install_it(monkeypatch):
    result = tvdsim.run(short(tvdsim.load_scene(PAPER_B1), 0.5))
    monkeypatch.setitem(sys.modules, "pandas", None)  # import pandas now fails
    with pytest.raises(ImportError, match="pip install pandas"):
        result.to_pandas()
    # Everything else works without it.
    assert len(result.telemetry["t_s"]) > 0


def test_a_long_call_releases_the_gil():
    ticks = 0
    done = threading.Event()

    long = tvdsim.load_scene(PAPER_B1).with_params({"duration_s": 300.0})

    def work():
        tvdsim.run(long)
        done.set()

    worker = threading.Thread(target=work)
    start = time.perf_counter()
    worker.start()
    while not done.is_set():
        ticks += 1
        time.sleep(0.001)
    worker.join()
    elapsed = time.perf_counter() - start
    # This thread went on all along: about one tick a millisecond while the run took its time.
    assert elapsed > 0.2
    assert ticks > 0.3 * elapsed / 0.001, (ticks, elapsed)


# ---- sweeps --------------------------------------------------------------------------------

PLAN = """// Three ratios of the Rav-TVD's brake-only turn, 3 s each.
Sweep(
    base: "{base}",
    parameters: [
        (path: "driveline.i_sl", values: [1.35, 1.5, 1.65]),
        (path: "duration_s", values: [3.0]),
    ],
)
"""


def plan_file(tmp_path: Path) -> Path:
    """The plan as a file (its base by absolute path: a plan's base is relative to its folder)."""
    path = tmp_path / "ratios.sweep.ron"
    path.write_text(PLAN.replace("{base}", str(PAPER_B1)))
    return path


def text_of(value: object) -> str:
    """An object cell as the CSV writes it."""
    if value is None:
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    return str(value)


def test_sweep_gives_the_clis_results_csv(cli, tmp_path):
    path = plan_file(tmp_path)
    result = tvdsim.sweep(path)
    out = tmp_path / "sweep"
    cli("sweep", str(path), "--out", str(out), "--json")
    results = out / "results.csv"
    assert result.to_csv() == results.read_text()
    header, rows = read_csv(results)
    table = result.table
    assert list(table) == header
    assert len(result) == 3 and result.failed == []
    assert list(table["index"]) == [0, 1, 2]
    for k, name in enumerate(header):
        column = table[name]
        for row, value in zip(rows, column):
            cell = row[k]
            if column.dtype == np.float64:
                if cell == "":
                    assert math.isnan(value), name
                else:
                    assert float(cell) == value, name  # round-trip text: the same float
            elif column.dtype == np.int64:
                assert int(cell) == value
            else:
                assert text_of(value) == cell, name
    assert list(table["driveline.i_sl"]) == [1.35, 1.5, 1.65]


def test_a_plan_dict_is_the_plan_file(tmp_path):
    from_file = tvdsim.sweep(plan_file(tmp_path))
    base = tvdsim.load_scene(PAPER_B1)
    as_dict = {
        "base": str(PAPER_B1),
        "parameters": [
            {"path": "driveline.i_sl", "values": [1.35, 1.5, 1.65]},
            {"path": "duration_s", "values": [3.0]},
        ],
        "combine": "Grid",
    }
    assert tvdsim.sweep(as_dict).to_csv() == from_file.to_csv()
    # The base as a Scene, and ranges.
    with_scene = dict(as_dict, base=base)
    assert tvdsim.sweep(with_scene).to_csv() == from_file.to_csv()
    ranged = {
        "base": base,
        "parameters": [
            {"path": "driveline.i_sl", "linear": (1.35, 1.65, 3)},
            {"path": "duration_s", "values": [1.0]},
        ],
    }
    frame = tvdsim.sweep(ranged).to_pandas()
    assert list(frame["driveline.i_sl"]) == [1.35, 1.5, 1.65]


def test_a_mistake_in_a_plan_dict_is_a_scene_error_naming_the_field():
    plan = {
        "base": str(PAPER_B1),
        "parameters": [{"path": "driveline.i_sx", "values": [1.4]}],
    }
    with pytest.raises(tvdsim.SceneError) as e:
        tvdsim.sweep(plan)
    assert e.value.file == "<plan dict>"
    assert e.value.field == "driveline.i_sx"
    assert "did you mean `i_sl`?" in e.value.allowed or "i_sl" in e.value.allowed
    with pytest.raises(tvdsim.SceneError) as e:
        tvdsim.sweep({"base": str(PAPER_B1), "parameter": []})
    assert "unknown field `parameter`" in e.value.message
    with pytest.raises(ValueError, match="not finite"):
        tvdsim.sweep(
            {"base": str(PAPER_B1), "parameters": [{"path": "duration_s", "values": [math.inf]}]}
        )


# ---- the paper -----------------------------------------------------------------------------


def test_paper_is_what_tvdsim_paper_json_prints(cli, tmp_path):
    ours = tvdsim.paper()
    theirs = cli.json("paper", "--json", "--out", str(tmp_path))
    assert sorted(ours) == sorted(tvdsim.studies())  # every study (the JSON's keys are sorted)
    assert ours == theirs
    assert json.dumps(ours) == json.dumps(theirs)  # the same keys in the same order too


def test_an_unknown_study_is_a_value_error_naming_the_known_ones():
    with pytest.raises(ValueError, match="allowed: table1"):
        tvdsim.paper("table9")


# ---- Ctrl-C --------------------------------------------------------------------------------

#: Calls that take many seconds on any machine: 400 points of a 120 s scene (13 simulated hours)
#: on all cores, and one scene of an hour.
LONG_CALLS = {
    "sweep": """
        tvdsim.sweep({{
            "base": {base!r},
            "parameters": [
                {{"path": "driveline.i_sl", "linear": (1.2, 1.8, 400)}},
                {{"path": "duration_s", "values": [120.0]}},
                {{"path": "output.sample_every_s", "values": [0.5]}},
            ],
        }})
    """,
    "run": """
        tvdsim.run(tvdsim.load_scene({base!r}).with_params(
            {{"duration_s": 3600.0, "output.sample_every_s": 1.0}}
        ))
    """,
}

SCRIPT = """
import time, tvdsim
print("started", flush=True)
start = time.perf_counter()
try:
{call}
except KeyboardInterrupt:
    print(f"interrupted after {time.perf_counter() - start:.2f} s", flush=True)
    raise
print("finished", flush=True)
"""


@pytest.mark.parametrize("call", sorted(LONG_CALLS))
def test_ctrl_c_stops_a_long_call_with_keyboard_interrupt(call):
    body = textwrap.indent(textwrap.dedent(LONG_CALLS[call]).format(base=str(PAPER_B1)), "    ")
    script = SCRIPT.replace("{call}", body)
    child = subprocess.Popen(
        [sys.executable, "-c", script],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    assert child.stdout.readline().strip() == "started"
    time.sleep(2.0)  # well into the runs
    sent = time.perf_counter()
    child.send_signal(signal.SIGINT)
    out, err = child.communicate(timeout=60)
    stopped_in = time.perf_counter() - sent
    assert "finished" not in out
    assert re.search(r"interrupted after \d+\.\d\d s", out), (out, err)
    assert err.rstrip().endswith("KeyboardInterrupt"), err
    assert "panicked" not in err
    assert child.returncode != 0
    assert stopped_in < 5.0, f"it took {stopped_in:.2f} s to stop"
