"""The single environments: one car on a ``tvdsim.Simulator``, one native call a step."""

from __future__ import annotations

import gymnasium
import numpy as np

from . import _options as opt
from ._core import Stepper, Trace
from ._tasks import DoubleLaneChange, SineDwell, Task, YawTrack

class TvdEnv(gymnasium.Env):
    """A task on one car. The options of ``gymnasium.make`` are the task's (see its class):
    ``driveline``, ``surface``, ``speed_kmh``, ``control_hz``, ``action`` and the task's own;
    ``render_mode="rgb_array"`` draws a top-down frame (:meth:`render`)."""

    TASK: type[Task] = Task
    metadata = {"render_modes": ["rgb_array"], "render_fps": 50}

    def __init__(self, render_mode=None, **options):
        self.render_mode = opt.render_mode(render_mode)
        self.task = self.TASK(**options)
        self._cars = Stepper(self.task, 1, batch=False)
        self.observation_space = self.task.observation_space
        self.action_space = self.task.action_space
        self.metadata = {"render_modes": ["rgb_array"], "render_fps": self.task.control_hz}
        self._trace = Trace(self.task) if self.render_mode == "rgb_array" else None
        self._row = None
        self._no_action = [0.0] * self.task.width

    @property
    def simulator(self):
        """The native ``Simulator`` the episodes run on."""
        return self._cars.sim

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.task.begin(0, self.np_random, options)
        row = self._cars.call_one(self._no_action, True)
        self._row = row
        if self._trace is not None:
            self._trace.start(np.asarray(row))
        return self.task.observe_one(row, self._no_action), self.task.info(row)

    def step(self, action):
        if self._row is None:
            raise gymnasium.error.ResetNeeded("call reset() before step()")
        # The action clipped to the box, as floats (an array of the action's shape, or a
        # sequence of numbers).
        a = [min(max(float(x), -1.0), 1.0) for x in np.ravel(action)]
        if len(a) != self.task.width:
            raise ValueError(f"action: {len(a)} numbers (allowed: {self.task.width}, the action space {self.action_space})")
        row = self._cars.call_one(a, False)
        self._row = row
        reward, terminated, truncated = self.task.evaluate(row, self.task.k_one)
        self.task.k_one += 1
        if self._trace is not None:
            self._trace.add(np.asarray(row))
        return self.task.observe_one(row, a), reward, terminated, truncated, self.task.info(row)

    def render(self):
        """The episode so far seen from above (``render_mode="rgb_array"``): an (360, 480, 3)
        uint8 array; ``None`` in any other render mode."""
        if self._trace is None:
            return None
        if self._row is None:
            raise gymnasium.error.ResetNeeded("call reset() before render()")
        if self.task.car_info.get("course") is not None:
            self._trace.cones_down = self._cars.sim.env_cones_down(0)
        return self._trace.frame()


class YawTrackEnv(TvdEnv):
    __doc__ = YawTrack.__doc__
    TASK = YawTrack


class SineDwellEnv(TvdEnv):
    __doc__ = SineDwell.__doc__
    TASK = SineDwell


class DoubleLaneChangeEnv(TvdEnv):
    __doc__ = DoubleLaneChange.__doc__
    TASK = DoubleLaneChange
