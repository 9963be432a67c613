"""A yaw-rate controller closed around tvdsim's vehicle FMU through FMPy.

    tvdsim fmu scenes/paper/actuation_ravtvd_5deg_none.ron -o car.fmu
    python examples/fmu/yaw_control.py car.fmu

The car (a Rav-TVD) launches to 60 km/h; at t = 0.5 s the steer steps to 1.5 degrees. Run twice:
passive (the brakes open), and with a PI controller that asks the FMU for a yaw moment
(`actuator_mode = 1`: the FMU's allocator turns the request into brake forces) so that the yaw
rate follows the neutral-steer reference r_ref = v * delta / L. Prints the mean yaw-rate error
over the last second of each run, then one JSON line with both.
"""

import json
import math
import sys

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

STEP_S = 0.01  # the controller's period: two of the engine's 5 ms ticks
STEER_DEG = 1.5
STEER_AT_S = 0.5
END_S = 4.0
KP = 1.5e5  # N m per rad/s of yaw-rate error
KI = 1.0e6  # N m per rad of integrated error


def run(path, closed_loop):
    md = read_model_description(path)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    fmu = FMU2Slave(
        guid=md.guid,
        unzipDirectory=extract(path),
        modelIdentifier=md.coSimulation.modelIdentifier,
        instanceName="car",
    )
    fmu.instantiate()
    t = float(md.defaultExperiment.startTime)  # the scene's time: -launch_s
    fmu.setupExperiment(startTime=t)
    fmu.enterInitializationMode()
    if closed_loop:
        fmu.setInteger([vr["actuator_mode"]], [1])
    fmu.exitInitializationMode()
    wheelbase_m = fmu.getReal([vr["wheelbase_m"]])[0]
    fmu.setReal([vr["target_speed_kmh"]], [60.0])
    integral, errors = 0.0, []
    while t < END_S - 1e-9:
        steer_deg = STEER_DEG if t >= STEER_AT_S - 1e-9 else 0.0
        speed_kmh, yaw_rate_degps = fmu.getReal([vr["speed_kmh"], vr["yaw_rate_degps"]])
        v = speed_kmh / 3.6
        r_ref = v * math.radians(steer_deg) / wheelbase_m
        error = r_ref - math.radians(yaw_rate_degps)
        moment_nm = 0.0
        if closed_loop and t >= 0.0:
            integral += error * STEP_S
            moment_nm = KP * error + KI * integral
        fmu.setReal([vr["steer_deg"], vr["yaw_moment_nm"]], [steer_deg, moment_nm])
        fmu.doStep(currentCommunicationPoint=t, communicationStepSize=STEP_S)
        t += STEP_S
        if t >= END_S - 1.0:
            errors.append(abs(math.degrees(error)))
    fmu.terminate()
    fmu.freeInstance()
    return sum(errors) / len(errors)


if __name__ == "__main__":
    path = sys.argv[1] if len(sys.argv) > 1 else "car.fmu"
    open_loop = run(path, closed_loop=False)
    closed = run(path, closed_loop=True)
    print(f"mean yaw-rate error over the last second: passive {open_loop:.3f} deg/s, "
          f"controlled {closed:.3f} deg/s")
    print(json.dumps({"open_loop_error_degps": open_loop, "closed_loop_error_degps": closed}))
