"""Environment steps per second per core at 50 Hz control, and where the time goes.

    python python/bench/env_throughput.py [--steps 4000] [--driveline Rav-TVD] [--json]

Measures, each on one core (the process's CPU time, so other work on the machine does not count;
the wall-clock rate is printed beside it):

- the single environment ``tvdsim/YawTrack-v0`` (``gymnasium.make``, its wrappers included): its
  steps per second without resets (one long episode) and with them (the default 8 s episodes);
- the vector environment of 32 cars (``gymnasium.make_vec(..., "vector_entry_point")``): its
  env-steps per second (32 per call);
- the split: the native call alone (``env_step``: the engine's ticks and the fast path's
  per-tick work), the engine alone (``Simulator.step`` / ``BatchSimulator.step`` holding one
  command, per car-tick), and the rest, the environment's Python.

Targets (issue 24): one environment >= 5,000 steps/s, the 32-car vector environment >= 50,000
env-steps/s per core.
"""

from __future__ import annotations

import argparse
import json
import os
import time

import gymnasium
import numpy as np

import tvdsim


def rate(fn, n: int) -> tuple[float, float]:
    """(n / CPU second, n / wall second) of `fn()` run once."""
    c0, w0 = time.process_time(), time.perf_counter()
    fn()
    c1, w1 = time.process_time(), time.perf_counter()
    return n / max(c1 - c0, 1e-9), n / max(w1 - w0, 1e-9)


def single(driveline: str, steps: int) -> dict:
    env = gymnasium.make("tvdsim/YawTrack-v0", driveline=driveline, episode_s=600.0)
    env.reset(seed=0)
    action = np.zeros(1, dtype=np.float32)
    for _ in range(100):
        env.step(action)

    def run():
        for _ in range(steps):
            env.step(action)

    no_resets = rate(run, steps)

    env8 = gymnasium.make("tvdsim/YawTrack-v0", driveline=driveline)
    env8.reset(seed=0)

    def run_with_resets():
        for _ in range(steps):
            _, _, term, trunc, _ = env8.step(action)
            if term or trunc:
                env8.reset()

    with_resets = rate(run_with_resets, steps)

    sim = env.unwrapped.simulator

    def native():
        for _ in range(steps):
            sim.env_step_one(0.0, [0.0], False)

    native_rate = rate(native, steps)
    ticks = env.unwrapped.task.ticks
    engine = tvdsim.Simulator(sim.scene)
    engine.step({"target_speed_kmh": 80.0}, ticks=4000)
    engine_rate = rate(lambda: engine.step(ticks=steps * ticks), steps * ticks)
    return {
        "env_steps_per_s": no_resets[0],
        "env_steps_per_s_wall": no_resets[1],
        "env_steps_per_s_with_resets": with_resets[0],
        "native_call_us": 1e6 / native_rate[0],
        "engine_tick_us": 1e6 / engine_rate[0],
        "ticks_per_step": ticks,
    }


def vector(driveline: str, steps: int, n: int = 32) -> dict:
    venv = gymnasium.make_vec("tvdsim/YawTrack-v0", num_envs=n, vectorization_mode="vector_entry_point",
                              driveline=driveline, episode_s=600.0)
    venv.reset(seed=0)
    actions = np.zeros((n, 1), dtype=np.float32)
    for _ in range(20):
        venv.step(actions)
    calls = max(steps // n * 4, 50)

    def run():
        for _ in range(calls):
            venv.step(actions)

    env_rate = rate(run, calls * n)
    sim = venv.unwrapped.simulator
    driver = np.zeros(n).tobytes()
    acts = actions.astype(np.float64).tobytes()
    begin = np.zeros(n, dtype=np.uint8).tobytes()

    def native():
        for _ in range(calls):
            sim.env_step(driver, acts, begin)

    native_rate = rate(native, calls)
    ticks = venv.unwrapped.task.ticks
    batch = tvdsim.BatchSimulator([scene_of(venv)] * n)
    batch.step([{"target_speed_kmh": 80.0}] * n, ticks=4000)
    engine_rate = rate(lambda: batch.step([None] * n, ticks=calls * ticks), calls * ticks * n)
    return {
        "cars": n,
        "env_steps_per_s": env_rate[0],
        "env_steps_per_s_wall": env_rate[1],
        "native_call_us": 1e6 / native_rate[0],
        "native_call_us_per_car": 1e6 / native_rate[0] / n,
        "engine_car_tick_us": 1e6 / engine_rate[0],
        "ticks_per_step": ticks,
    }


def scene_of(venv):
    """The scene every car of the vector env runs."""
    from tvdsim import _native

    task = venv.unwrapped.task
    return _native.env_scene(task.scene_ron(), task.surface)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--steps", type=int, default=4000)
    p.add_argument("--driveline", default="Rav-TVD")
    p.add_argument("--json", action="store_true")
    a = p.parse_args()
    out = {
        "driveline": a.driveline,
        "load_average": os.getloadavg(),
        "single": single(a.driveline, a.steps),
        "vector": vector(a.driveline, a.steps),
    }
    s, v = out["single"], out["vector"]
    s["python_us"] = 1e6 / s["env_steps_per_s"] - s["native_call_us"]
    v["python_us_per_call"] = 1e6 / v["env_steps_per_s"] * v["cars"] - v["native_call_us"]
    if a.json:
        print(json.dumps(out, indent=2))
        return
    print(f"YawTrack-v0, {a.driveline}, 50 Hz control ({s['ticks_per_step']} ticks of 5 ms a step), "
          f"per core (CPU time; load average {out['load_average'][0]:.2f})")
    print(f"  single env:  {s['env_steps_per_s']:8.0f} steps/s ({s['env_steps_per_s_wall']:.0f} wall), "
          f"{s['env_steps_per_s_with_resets']:.0f} with 8 s episodes' resets  [target 5,000]")
    print(f"     a step:   {1e6 / s['env_steps_per_s']:6.1f} us = native call {s['native_call_us']:.1f} us "
          f"(engine {s['ticks_per_step']} x {s['engine_tick_us']:.1f} us) + Python {s['python_us']:.1f} us")
    print(f"  vector env:  {v['env_steps_per_s']:8.0f} env-steps/s ({v['env_steps_per_s_wall']:.0f} wall), "
          f"{v['cars']} cars  [target 50,000]")
    print(f"     a call:   {1e6 / v['env_steps_per_s'] * v['cars']:6.1f} us = native call {v['native_call_us']:.1f} us "
          f"(engine {v['cars']} x {v['ticks_per_step']} x {v['engine_car_tick_us']:.2f} us) "
          f"+ Python {v['python_us_per_call']:.1f} us")


if __name__ == "__main__":
    main()
