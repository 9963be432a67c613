"""Gymnasium environments for learning torque-vectoring control on tvdsim's engine.

Three tasks, each a single environment (``gymnasium.make``) and a vector environment of N cars in
one engine World (``gymnasium.make_vec(..., vectorization_mode="vector_entry_point")``):

- ``tvdsim/YawTrack-v0``: a driver steers (ramp, sine and random steer profiles) at a held speed;
  the agent's torque vectoring makes the yaw rate follow the reference yaw rate of the car's
  linear single-track model;
- ``tvdsim/SineDwell-v0``: the FMVSS 126 sine with dwell at one of the regulation's amplitudes;
  ends on a spin or on leaving the pad;
- ``tvdsim/DoubleLaneChange-v0``: the ISO 3888-2 lane change at an entry speed, steered by the
  engine's path-following driver; cones down and the path error cost.

The environments are registered when ``tvdsim`` is imported and Gymnasium is installed
(Gymnasium is not a dependency of ``tvdsim``: without it nothing is registered). Observations,
actions, rewards and the options of ``gymnasium.make`` are documented on each task's class and in
docs/python-envs.md.
"""

from __future__ import annotations

ENV_IDS = ("tvdsim/YawTrack-v0", "tvdsim/SineDwell-v0", "tvdsim/DoubleLaneChange-v0")

_TASKS = {
    "tvdsim/YawTrack-v0": "YawTrack",
    "tvdsim/SineDwell-v0": "SineDwell",
    "tvdsim/DoubleLaneChange-v0": "DoubleLaneChange",
}


def register() -> bool:
    """Registers the three environments with Gymnasium; returns False (and registers nothing)
    when Gymnasium is not installed. Registering twice is harmless."""
    try:
        import gymnasium
    except ImportError:
        return False
    for env_id, task in _TASKS.items():
        if env_id in gymnasium.registry:
            continue
        gymnasium.register(
            id=env_id,
            entry_point=f"tvdsim.envs.single:{task}Env",
            vector_entry_point=f"tvdsim.envs.vector:{task}VectorEnv",
            # Each task truncates its own episodes (the vector env must do the same, and a
            # TimeLimit wrapper would only wrap the single env).
            max_episode_steps=None,
            disable_env_checker=False,
        )
    return True
