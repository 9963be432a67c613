"""The vector environments: N cars of one task in one engine World (``tvdsim.BatchSimulator``),
one native call a step for all of them, with Gymnasium's next-step autoreset.

Car i of a vector env seeded with ``s`` is, bit for bit, the single environment seeded with
``s + i`` (Gymnasium's ``SyncVectorEnv`` convention) given the same actions: its own generator
draws its episodes, the task's arithmetic is elementwise over the cars, and the engine runs each
car of a batch as it would run it alone.
"""

from __future__ import annotations

import gymnasium
import numpy as np
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode
from gymnasium.vector.utils import batch_space

from . import _options as opt
from ._core import Stepper, Trace
from ._tasks import DoubleLaneChange, SineDwell, Task, YawTrack


class TvdVectorEnv(gymnasium.vector.VectorEnv):
    """N cars of a task. Takes the single environment's options, and ``num_envs``."""

    TASK: type[Task] = Task

    def __init__(self, num_envs: int = 1, render_mode=None, **options):
        if not isinstance(num_envs, int) or num_envs < 1:
            raise ValueError(f"num_envs={num_envs!r} is not a number of cars (allowed: 1 or more)")
        self.num_envs = num_envs
        self.render_mode = opt.render_mode(render_mode)
        self.task = self.TASK(**options)
        self._cars = Stepper(self.task, num_envs, batch=True)
        self.single_observation_space = self.task.observation_space
        self.single_action_space = self.task.action_space
        self.observation_space = batch_space(self.single_observation_space, num_envs)
        self.action_space = batch_space(self.single_action_space, num_envs)
        self.metadata = {
            "render_modes": ["rgb_array"],
            "render_fps": self.task.control_hz,
            "autoreset_mode": AutoresetMode.NEXT_STEP,
        }
        self._rngs: list = [None] * num_envs
        self._autoreset = np.zeros(num_envs, dtype=bool)
        self._traces = [Trace(self.task) for _ in range(num_envs)] if self.render_mode else None
        self._started = False

    @property
    def simulator(self):
        """The native ``BatchSimulator`` the cars run on."""
        return self._cars.sim

    def reset(self, *, seed=None, options=None):
        n = self.num_envs
        if seed is None:
            seeds = [None] * n
        elif isinstance(seed, int):
            seeds = [seed + i for i in range(n)]
        else:
            seeds = list(seed)
            if len(seeds) != n:
                raise ValueError(f"seed: {len(seeds)} seeds for {n} cars (allowed: an int, None or one seed per car)")
        for i, s in enumerate(seeds):
            if s is not None or self._rngs[i] is None:
                self._rngs[i], _ = seeding.np_random(s)
            self.task.begin(i, self._rngs[i], options)
        f = self._cars.call(np.zeros((n, self.task.width)), np.ones(n, dtype=np.uint8))
        self._autoreset[:] = False
        self._started = True
        if self._traces is not None:
            for i in range(n):
                self._traces[i].start(f[i])
        return self.task.observe(f), {}

    def step(self, actions):
        if not self._started:
            raise gymnasium.error.ResetNeeded("call reset() before step()")
        a = self.task.clip_actions(actions)
        begin = self._autoreset
        if begin.any():
            for i in np.flatnonzero(begin):
                self.task.begin(int(i), self._rngs[i], None)
        f = self._cars.call(a, begin.view(np.uint8))
        reward, terminated, truncated = self.task.evaluate(f.T, self.task.step_k)
        # The cars that began an episode this step took no step in it.
        reward = np.where(begin, 0.0, reward)
        terminated = terminated & ~begin
        truncated = truncated & ~begin
        self.task.after_step(a, ~begin)
        self._autoreset = terminated | truncated
        if self._traces is not None:
            for i in range(self.num_envs):
                (self._traces[i].start if begin[i] else self._traces[i].add)(f[i])
        return self.task.observe(f), reward, terminated, truncated, {}

    def render(self):
        """Every car's frame (``render_mode="rgb_array"``), a tuple of (360, 480, 3) uint8
        arrays; ``None`` in any other render mode."""
        if self._traces is None:
            return None
        if self.task.car_info.get("course") is not None:
            for i, t in enumerate(self._traces):
                t.cones_down = self._cars.sim.env_cones_down(i)
        return tuple(t.frame() for t in self._traces)


class YawTrackVectorEnv(TvdVectorEnv):
    __doc__ = YawTrack.__doc__
    TASK = YawTrack


class SineDwellVectorEnv(TvdVectorEnv):
    __doc__ = SineDwell.__doc__
    TASK = SineDwell


class DoubleLaneChangeVectorEnv(TvdVectorEnv):
    __doc__ = DoubleLaneChange.__doc__
    TASK = DoubleLaneChange
