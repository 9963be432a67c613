"""Stable-Baselines3 on tvdsim's vector environments: a thin ``VecEnv`` adapter, and PPO trained
on ``tvdsim/YawTrack-v0`` with 32 cars in one engine World. Not run in CI (it needs torch).

    pip install ./python gymnasium stable-baselines3
    python examples/python/sb3_vecenv.py [--steps 300000] [--driveline Rav-TVD]

SB3 resets a sub-environment in the step that ended it and keeps the last observation in the
info's ``terminal_observation``: Gymnasium's same-step autoreset, which the tvdsim vector
environments give with ``autoreset_mode="same_step"`` (the ended cars' next episodes start in a
second native call in which no car ticks). The adapter maps one onto the other. After training,
the policy (deterministic) and the passive car (action 0) run the same 32 held-out episodes.
"""

from __future__ import annotations

import argparse
import time

import gymnasium
import numpy as np
from stable_baselines3.common.vec_env import VecEnv

import tvdsim  # noqa: F401  (registers the environments)


class TvdVecEnv(VecEnv):
    """An SB3 ``VecEnv`` of ``num_envs`` cars of a tvdsim environment (one engine World)."""

    def __init__(self, env_id: str, num_envs: int, **options):
        self.venv = gymnasium.make_vec(env_id, num_envs=num_envs, vectorization_mode="vector_entry_point",
                                       autoreset_mode="same_step", **options)
        super().__init__(num_envs, self.venv.single_observation_space, self.venv.single_action_space)
        self._actions = None

    def reset(self):
        seeds = None if all(s is None for s in self._seeds) else [s if s is not None else 0 for s in self._seeds]
        obs, _ = self.venv.reset(seed=seeds)
        self._reset_seeds()
        return obs

    def step_async(self, actions: np.ndarray) -> None:
        self._actions = actions

    def step_wait(self):
        obs, reward, terminated, truncated, info = self.venv.step(self._actions)
        done = terminated | truncated
        infos = [{} for _ in range(self.num_envs)]
        for i in np.flatnonzero(done):
            infos[i]["terminal_observation"] = info["final_obs"][i]
            infos[i]["TimeLimit.truncated"] = bool(truncated[i] and not terminated[i])
        return obs, reward.astype(np.float32), done, infos

    def close(self) -> None:
        self.venv.close()

    def get_attr(self, attr_name, indices=None):
        return [getattr(self.venv.unwrapped, attr_name)] * len(list(self._get_indices(indices)))

    def set_attr(self, attr_name, value, indices=None) -> None:
        raise AttributeError("the cars of a tvdsim vector env share their attributes")

    def env_method(self, method_name, *args, indices=None, **kwargs):
        raise AttributeError("the cars of a tvdsim vector env are not separate environments")

    def env_is_wrapped(self, wrapper_class, indices=None):
        return [False] * len(list(self._get_indices(indices)))


def held_out_returns(policy, driveline: str, seeds: list[int]) -> np.ndarray:
    venv = gymnasium.make_vec("tvdsim/YawTrack-v0", num_envs=len(seeds), vectorization_mode="vector_entry_point",
                              driveline=driveline)
    obs, _ = venv.reset(seed=seeds)
    total = np.zeros(len(seeds))
    done = np.zeros(len(seeds), dtype=bool)
    while not done.all():
        obs, r, term, trunc, _ = venv.step(policy(obs))
        total += np.where(done, 0.0, r)
        done |= term | trunc
    return total


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--steps", type=int, default=300_000)
    p.add_argument("--driveline", default="Rav-TVD")
    a = p.parse_args()
    import torch
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import VecMonitor

    torch.set_num_threads(1)
    env = VecMonitor(TvdVecEnv("tvdsim/YawTrack-v0", 32, driveline=a.driveline))
    model = PPO("MlpPolicy", env, n_steps=128, batch_size=1024, learning_rate=3e-4, gamma=0.99, seed=0, verbose=0)
    start = time.perf_counter()
    model.learn(total_timesteps=a.steps)
    took = time.perf_counter() - start
    seeds = [90_000 + k for k in range(32)]
    learned = held_out_returns(lambda o: model.predict(o, deterministic=True)[0], a.driveline, seeds)
    passive = held_out_returns(lambda o: np.zeros((len(o), 1), dtype=np.float32), a.driveline, seeds)
    print(f"PPO, {a.steps} steps in {took:.0f} s ({a.steps / took:.0f} steps/s with training)")
    print(f"held-out return: PPO {learned.mean():.4f}, passive {passive.mean():.4f}, "
          f"PPO better on {np.mean(learned > passive) * 100:.0f} % of the episodes")


if __name__ == "__main__":
    main()
