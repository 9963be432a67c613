"""The vector environments: N cars of one task in one engine World (``tvdsim.BatchSimulator``),
one native call a step for all of them, with Gymnasium's next-step autoreset (the default) or its
same-step autoreset (``autoreset_mode="same_step"``: a second native call, in which no car ticks,
starts the episodes that ended; their last observations are in the info's ``final_obs``).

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
    """N cars of a task. Takes the single environment's options, ``num_envs`` and
    ``autoreset_mode`` (``AutoresetMode.NEXT_STEP``, the default, or ``SAME_STEP``; or their
    values ``"NextStep"``, ``"SameStep"``, or ``"next_step"``, ``"same_step"``)."""

    TASK: type[Task] = Task

    def __init__(self, num_envs: int = 1, render_mode=None, autoreset_mode=AutoresetMode.NEXT_STEP, **options):
        if not isinstance(num_envs, int) or num_envs < 1:
            raise ValueError(f"num_envs={num_envs!r} is not a number of cars (allowed: 1 or more)")
        modes = {"next_step": AutoresetMode.NEXT_STEP, "same_step": AutoresetMode.SAME_STEP,
                 "NextStep": AutoresetMode.NEXT_STEP, "SameStep": AutoresetMode.SAME_STEP}
        mode = autoreset_mode if isinstance(autoreset_mode, AutoresetMode) else modes.get(autoreset_mode)
        if mode not in (AutoresetMode.NEXT_STEP, AutoresetMode.SAME_STEP):
            raise ValueError(f"autoreset_mode={autoreset_mode!r} (allowed: AutoresetMode.NEXT_STEP or SAME_STEP)")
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
            "autoreset_mode": mode,
        }
        self._same_step = mode == AutoresetMode.SAME_STEP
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
        if self._same_step:
            return self._step_same(actions)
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

    def _step_same(self, actions):
        n = self.num_envs
        a = self.task.clip_actions(actions)
        f = self._cars.call(a, np.zeros(n, dtype=np.uint8))
        reward, terminated, truncated = self.task.evaluate(f.T, self.task.step_k)
        self.task.after_step(a, np.ones(n, dtype=bool))
        obs = self.task.observe(f)
        if self._traces is not None:
            for i in range(n):
                self._traces[i].add(f[i])
        done = terminated | truncated
        infos = {}
        if done.any():
            final = np.empty(n, dtype=object)
            for i in np.flatnonzero(done):
                final[i] = obs[i]
                self.task.begin(int(i), self._rngs[i], None)
            infos = {"final_obs": final, "_final_obs": done}
            # The ended cars begin their next episode; no car ticks in this call.
            f2 = self._cars.call(np.zeros((n, self.task.width)), np.where(done, 1, 2).astype(np.uint8))
            obs = np.where(done[:, None], self.task.observe(f2), obs)
            if self._traces is not None:
                for i in np.flatnonzero(done):
                    self._traces[i].start(f2[i])
        return obs, reward, terminated, truncated, infos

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
