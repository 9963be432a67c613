"""FMPy, an independent FMI importer, against tvdsim's FMUs (run by tests/it/fmu.rs).

usage: fmu_check.py VEHICLE_FMU DRIVELINE_FMU RUN_CSV MANEUVER_JSON

1. fmpy.validate_fmu finds no problem in either FMU.
2. fmpy.simulate_fmu of the vehicle FMU, 10 ms communication steps over the scene's schedules
   (MANEUVER_JSON, the scene's `maneuver`), gives `tvdsim run`'s CSV (RUN_CSV) cell for cell: every
   row, every column the FMU has, printed as the CSV prints it (6 decimals).
3. The driveline FMU, stepped tick by tick (5 ms) through FMPy's FMU2Slave with the vehicle FMU's
   rear wheel speeds (each tick's end speeds), drive torque and actuator forces, gives the vehicle's
   hub torques.

Prints one JSON line of figures at the end.
"""

import csv
import json
import sys

import numpy as np
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.validation import validate_fmu
from fmpy.fmi2 import FMU2Slave

vehicle_fmu, driveline_fmu, run_csv, maneuver_json = sys.argv[1:5]
figures = {}

# 1. validation
for path in (vehicle_fmu, driveline_fmu):
    problems = validate_fmu(path)
    assert problems == [], f"{path}: {problems}"
    figures[f"problems {path.rsplit('/', 1)[-1]}"] = len(problems)

md = read_model_description(vehicle_fmu)
start = float(md.defaultExperiment.startTime)
stop = float(md.defaultExperiment.stopTime)

# 2. the scene's schedules as FMPy input: each a step schedule (the scene has no Linear one), a
# value change at a point written as two rows at its time (FMPy applies the right-hand value at
# the communication point, as the run's tick that starts there does).
maneuver = json.loads(maneuver_json)
signals = {
    "steer_deg": maneuver["steer_deg"],
    "target_speed_kmh": maneuver["target_speed_kmh"],
    "actuator1_force_n": maneuver["actuator1_n"],
    "actuator2_force_n": maneuver["actuator2_n"],
    # not read in the FMU's default modes (target speed, actuator forces): held at 0
    "drive_torque_nm": {"initial": 0.0, "points": [], "interpolation": "Step"},
    "yaw_moment_nm": {"initial": 0.0, "points": [], "interpolation": "Step"},
}
for name, s in signals.items():
    assert s["interpolation"] == "Step", f"{name}: a Linear schedule cannot be matched exactly"
times = sorted({start, stop} | {p[0] for s in signals.values() for p in s["points"]})


def value(s, t, after):
    v = s["initial"]
    for pt, pv in s["points"]:
        if pt < t or (after and pt == t):
            v = pv
    return v


rows = []
for t in times:
    rows.append((t, *[value(s, t, False) for s in signals.values()]))
    rows.append((t, *[value(s, t, True) for s in signals.values()]))
dtype = [("time", np.float64)] + [(n, np.float64) for n in signals]
inputs = np.array(rows, dtype=dtype)

with open(run_csv, newline="") as f:
    reader = csv.reader(f)
    header = next(reader)
    table = list(reader)
actuators = [h[: -len("_slip_power_w")] for h in header if h.endswith("_slip_power_w")]
columns = {
    "speed_kmh": "speed_kmh",
    "yaw_rate_degps": "yaw_rate_degps",
    "lateral_accel_mps2": "lateral_accel_mps2",
    "sideslip_deg": "sideslip_deg",
    "x_m": "x_m",
    "y_m": "y_m",
    "heading_deg": "heading_deg",
    "roll_deg": "roll_deg",
    "drive_torque_nm": "drive_torque_out_nm",
    "fl_omega_radps": "fl_omega_radps",
    "fr_omega_radps": "fr_omega_radps",
    "rl_omega_radps": "rl_omega_radps",
    "rr_omega_radps": "rr_omega_radps",
    "yaw_rate_ref_degps": "yaw_rate_ref_degps",
    "yaw_moment_demand_nm": "yaw_moment_demand_nm",
}
for i, a in enumerate(actuators, start=1):
    columns[f"{a}_force_n"] = f"actuator{i}_applied_force_n"
    columns[f"{a}_torque_nm"] = f"actuator{i}_torque_nm"
    columns[f"{a}_slip_power_w"] = f"actuator{i}_slip_power_w"
STATE_LABELS = {0: "open", 1: "stuck", 2: "slip+", 3: "slip-"}

result = simulate_fmu(
    vehicle_fmu,
    start_time=start,
    stop_time=stop,
    output_interval=0.01,
    input=inputs,
    output=list(columns.values()) + ["actuator1_state", "actuator2_state"],
)
by_time = {f"{t:.4f}": i for i, t in enumerate(result["time"])}
compared = 0
for row in table:
    cells = dict(zip(header, row))
    i = by_time.get(cells["t_s"])
    if i is None:
        # The run's first sample is at its first tick (5 ms), between two communication points.
        assert float(cells["t_s"]) < start + 0.01, f"no FMU output at t = {cells['t_s']}"
        continue
    for col, var in columns.items():
        got = f"{result[var][i]:.6f}"
        assert got == cells[col], f"t = {cells['t_s']}: {col} {got} (FMU) vs {cells[col]} (run)"
    for k, a in enumerate(actuators, start=1):
        label = STATE_LABELS[int(result[f"actuator{k}_state"][i])]
        assert label == cells[f"{a}_state"], f"t = {cells['t_s']}: {a}_state {label}"
    compared += 1
assert compared >= len(table) - 1, (compared, len(table))
figures["csv rows compared"] = compared
figures["csv cells compared"] = compared * (len(columns) + len(actuators))

# 3. the driveline fed the vehicle's wheel speeds, tick by tick
tick_s = 0.005
ticks = simulate_fmu(
    vehicle_fmu,
    start_time=start,
    stop_time=start + 7.0,
    output_interval=tick_s,
    input=inputs,
    output=[
        "rl_omega_radps",
        "rr_omega_radps",
        "drive_torque_out_nm",
        "actuator1_applied_force_n",
        "actuator2_applied_force_n",
        "rl_hub_torque_nm",
        "rr_hub_torque_nm",
    ],
)
dmd = read_model_description(driveline_fmu)
vr = {v.name: v.valueReference for v in dmd.modelVariables}
unzipped = extract(driveline_fmu)
fmu = FMU2Slave(
    guid=dmd.guid,
    unzipDirectory=unzipped,
    modelIdentifier=dmd.coSimulation.modelIdentifier,
    instanceName="driveline",
)
fmu.instantiate()
fmu.setupExperiment(startTime=0.0)
fmu.enterInitializationMode()
fmu.exitInitializationMode()
names = [
    "w1_speed_radps",
    "w2_speed_radps",
    "input_torque_nm",
    "actuator1_force_n",
    "actuator2_force_n",
]
refs = [vr[n] for n in names]
out = [vr["w1_hub_torque_nm"], vr["w2_hub_torque_nm"]]
worst = largest = 0.0
t = 0.0
for k in range(1, len(ticks)):
    r = ticks[k]
    fmu.setReal(
        refs,
        [
            r["rl_omega_radps"],
            r["rr_omega_radps"],
            r["drive_torque_out_nm"],
            r["actuator1_applied_force_n"],
            r["actuator2_applied_force_n"],
        ],
    )
    fmu.doStep(currentCommunicationPoint=t, communicationStepSize=tick_s)
    t = k * tick_s
    got = fmu.getReal(out)
    want = [r["rl_hub_torque_nm"], r["rr_hub_torque_nm"]]
    worst = max(worst, *(abs(g - w) for g, w in zip(got, want)))
    largest = max(largest, *(abs(w) for w in want))
fmu.terminate()
fmu.freeInstance()
assert largest > 100.0, largest
# The same network stepped with the same loads but for the wheels' road torque, which the
# driveline FMU solves for (Newton's method to 1e-13 of the wheel speed): rounding, not physics.
assert worst <= 1e-9 * largest, (worst, largest)
figures["driveline ticks"] = len(ticks) - 1
figures["hub torque largest N m"] = largest
figures["hub torque off N m"] = worst
print(json.dumps(figures))
