"""A cross-entropy search over a linear yaw-rate feedback policy on ``tvdsim/YawTrack-v0``, in the
32-car vector environment, and the pictures of docs/python.md: the learning curve and the learned
policy's yaw rate beside the passive car's.

    pip install ./python gymnasium matplotlib
    python examples/python/cross_entropy.py [--driveline Rav-TVD] [--out assets/python]

The policy is ``a = clip(k_e e / 0.05 + k_b beta / 0.05, -1, 1)``: the yaw-rate error (rad/s) and
the sideslip (rad), each over 0.05, as a fraction of the driveline's yaw-moment envelope. Each
iteration draws a population of gains from a Gaussian, runs each on the same training seeds, and
refits the Gaussian to the best quarter. The curve is the mean gains' return on 32 held-out seeds
after each iteration, beside the passive car's (the action 0) on the same seeds. The test
``test_a_cross_entropy_search_of_a_linear_policy_beats_the_passive_rav_tvd_car`` runs a shorter
search of the same kind. matplotlib draws the pictures here only; the package does not need it.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import gymnasium
import numpy as np

import tvdsim  # noqa: F401  (registers the environments)

SCALES = np.array([0.05, 0.05])
HELD_OUT = [90_000 + k for k in range(32)]


def actions_of(theta: np.ndarray, obs: np.ndarray) -> np.ndarray:
    x = obs[:, :2].astype(np.float64) / SCALES
    return np.clip(np.sum(theta * x, axis=1), -1.0, 1.0)[:, None].astype(np.float32)


def returns_of(venv, theta: np.ndarray, seeds: list[int]) -> np.ndarray:
    """Each car's return over its first episode: car i runs gains theta[i] on seed seeds[i]."""
    obs, _ = venv.reset(seed=seeds)
    total = np.zeros(venv.num_envs)
    done = np.zeros(venv.num_envs, dtype=bool)
    while not done.all():
        obs, r, term, trunc, _ = venv.step(actions_of(theta, obs))
        total += np.where(done, 0.0, r)
        done |= term | trunc
    return total


def search(venv, iterations: int, population: int, episodes: int, seed: int = 0):
    rng = np.random.default_rng(seed)
    mean, std = np.zeros(2), np.ones(2)
    n = venv.num_envs
    passive = returns_of(venv, np.zeros((n, 2)), HELD_OUT).mean()
    curve = [returns_of(venv, np.tile(mean, (n, 1)), HELD_OUT).mean()]
    for it in range(iterations):
        thetas = rng.normal(mean, std, size=(population, 2))
        seeds = [1000 * it + k for k in range(episodes)] * population
        score = returns_of(venv, np.repeat(thetas, episodes, axis=0), seeds).reshape(population, episodes).mean(1)
        elite = thetas[np.argsort(score)[-max(2, population // 4):]]
        mean, std = elite.mean(axis=0), elite.std(axis=0) + 0.05
        curve.append(returns_of(venv, np.tile(mean, (n, 1)), HELD_OUT).mean())
        print(f"iteration {it + 1}: gains {mean.round(3)}, held-out return {curve[-1]:.4f} (passive {passive:.4f})")
    return mean, np.array(curve), passive


def trace(driveline: str, theta: np.ndarray, seed: int, profile: str) -> dict:
    """One held-out episode of the learned gains and of the passive car: time, yaw rate,
    reference."""
    out = {}
    for name, gains in (("learned", theta), ("passive", np.zeros(2))):
        env = gymnasium.make("tvdsim/YawTrack-v0", driveline=driveline, profile=profile)
        obs, info = env.reset(seed=seed)
        t, r, ref, a = [info["t_s"]], [info["yaw_rate_radps"]], [info["yaw_rate_ref_radps"]], [0.0]
        done = False
        while not done:
            act = actions_of(gains[None, :], obs[None, :])[0]
            obs, _, term, trunc, info = env.step(act)
            done = term or trunc
            t.append(info["t_s"])
            r.append(info["yaw_rate_radps"])
            ref.append(info["yaw_rate_ref_radps"])
            a.append(float(act[0]))
        out[name] = {k: np.array(v) for k, v in (("t", t), ("r", r), ("ref", ref), ("a", a))}
    return out


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--driveline", default="Rav-TVD")
    p.add_argument("--iterations", type=int, default=10)
    p.add_argument("--population", type=int, default=16)
    p.add_argument("--episodes", type=int, default=2)
    p.add_argument("--out", default="assets/python")
    a = p.parse_args()
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    start = time.perf_counter()
    venv = gymnasium.make_vec("tvdsim/YawTrack-v0", num_envs=32, vectorization_mode="vector_entry_point",
                              driveline=a.driveline)
    theta, curve, passive = search(venv, a.iterations, a.population, a.episodes)
    took = time.perf_counter() - start
    print(f"gains {theta}, held-out return {curve[-1]:.4f} vs passive {passive:.4f}, {took:.0f} s")
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)

    fig, ax = plt.subplots(figsize=(6.4, 3.6), dpi=100)
    ax.plot(np.arange(len(curve)), curve, "o-", color="tab:blue", label="learned gains (mean of the search)")
    ax.axhline(passive, color="tab:gray", ls="--", label="passive car (action 0)")
    ax.set_xlabel("cross-entropy iteration")
    ax.set_ylabel("mean return, 32 held-out episodes")
    ax.set_title(f"YawTrack-v0, {a.driveline}: linear feedback on yaw-rate error and sideslip", fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    fig.savefig(out / "yawtrack_cem_curve.png")

    # a held-out random-steer episode
    tr = trace(a.driveline, theta, HELD_OUT[3], "random")
    fig, (ax, ax2) = plt.subplots(2, 1, figsize=(6.4, 4.8), dpi=100, sharex=True,
                                  gridspec_kw={"height_ratios": [3, 1]})
    ax.plot(tr["passive"]["t"], np.degrees(tr["passive"]["ref"]), color="tab:green", lw=2.2, label="reference")
    ax.plot(tr["passive"]["t"], np.degrees(tr["passive"]["r"]), color="tab:gray", label="passive car")
    ax.plot(tr["learned"]["t"], np.degrees(tr["learned"]["r"]), color="tab:blue", label="learned policy")
    ax.set_ylabel("yaw rate (deg/s)")
    ax.set_title(f"YawTrack-v0, {a.driveline}, 80 km/h, a held-out random steer", fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax2.plot(tr["learned"]["t"], tr["learned"]["a"], color="tab:blue")
    ax2.set_ylabel("action")
    ax2.set_xlabel("t (s)")
    ax2.set_ylim(-1.05, 1.05)
    ax2.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out / "yawtrack_yaw_rate.png")
    err = {k: float(np.sqrt(np.mean((v["r"] - v["ref"]) ** 2))) for k, v in tr.items()}
    print(f"rms yaw-rate error on that episode: learned {np.degrees(err['learned']):.2f} deg/s, "
          f"passive {np.degrees(err['passive']):.2f} deg/s")


if __name__ == "__main__":
    main()
