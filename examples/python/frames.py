"""The environments' ``render_mode="rgb_array"`` frames of docs/python.md: each task's episode
with no action, drawn at its end (numpy draws them; matplotlib only writes the PNG here).

    pip install ./python gymnasium matplotlib
    python examples/python/frames.py [--out assets/python]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import gymnasium
import numpy as np

import tvdsim  # noqa: F401  (registers the environments)

EPISODES = {
    "YawTrack-v0": {"profile": "sine"},
    "SineDwell-v0": {},
    "DoubleLaneChange-v0": {"speed_kmh": 60.0},
}


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--out", default="assets/python")
    a = p.parse_args()
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    for name, options in EPISODES.items():
        env = gymnasium.make(f"tvdsim/{name}", render_mode="rgb_array", **options)
        env.reset(seed=1, options={"amplitude_a": 5.0} if name == "SineDwell-v0" else None)
        done, steps = False, 0
        while not done and steps < 175:
            _, _, term, trunc, info = env.step(np.zeros(env.action_space.shape, dtype=np.float32))
            done, steps = term or trunc, steps + 1
        frame = env.render()
        plt.imsave(out / f"frame_{name.split('-')[0].lower()}.png", frame)
        print(name, steps, "steps", {k: round(v, 3) for k, v in info.items() if k in ("t_s", "cones_down")})


if __name__ == "__main__":
    main()
