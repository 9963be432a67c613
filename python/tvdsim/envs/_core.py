"""What the single and the vector environments share: the simulator a task runs on (one native
call a step for every car), and the trace a rendered frame is drawn from."""

from __future__ import annotations

import math

import numpy as np

from . import render as draw


def _native():
    from .. import _native

    return _native


def build_simulator(task, n: int, batch: bool):
    """The simulator of `n` cars of the task's scene (a ``BatchSimulator`` when `batch`, else a
    ``Simulator``), set up for the task's driver and action, and the task configured from it."""
    native = _native()
    scene = native.env_scene(task.scene_ron(), task.surface)
    sim = native.BatchSimulator([scene] * n) if batch else native.Simulator(scene)
    sim.env_configure(
        driver=task.driver,
        action=task.action,
        speed_kmh=task.speed_kmh,
        ticks=task.ticks,
        launch_accel_mps2=task.launch_accel_mps2,
    )
    info = sim.env_info()
    task.configure(info)
    task.allocate(n)
    return sim


class Stepper:
    """One native call a step: the cars that begin an episode start it (no tick), the others run
    the step's ticks with the task's driver input and the agent's actions."""

    def __init__(self, task, n: int, batch: bool):
        self.task = task
        self.n = n
        self.sim = build_simulator(task, n, batch)
        self.row_width = len(task.car_info["fields"])

    def call(self, actions: np.ndarray, begin: np.ndarray) -> np.ndarray:
        """`actions`: (N, width) float64, clipped; `begin`: (N,) uint8."""
        raw = self.sim.env_step(self.task.driver_input().tobytes(), actions.tobytes(), begin.tobytes())
        return np.frombuffer(raw, dtype=np.float64).reshape(self.n, self.row_width)

    def call_one(self, action: list, begin: bool) -> list:
        """The single car's step (`action`: floats, clipped): its row, as floats."""
        return self.sim.env_step_one(float(self.task.driver_input_one()), action, begin)


class Trace:
    """One car's episode for the picture: its CG path, and the path of a reference car that
    starts where it did, moves at its speed and turns at the reference yaw rate."""

    def __init__(self, task):
        self.task = task
        self.xy = []
        self.ref_xy = []
        self.heading = 0.0
        self.ref_heading = 0.0
        #: The ids of the cones down (the environment sets them before drawing).
        self.cones_down = ()

    def start(self, row: np.ndarray) -> None:
        c = self.task.fields
        self.xy = [(row[c["x_m"]], row[c["y_m"]])]
        self.ref_xy = [self.xy[0]]
        self.heading = row[c["heading_rad"]]
        self.ref_heading = self.heading
        self.row = row

    def add(self, row: np.ndarray) -> None:
        c = self.task.fields
        dt = self.task.dt_s
        self.ref_heading += row[c["yaw_rate_ref_radps"]] * dt
        x, y = self.ref_xy[-1]
        v = row[c["speed_mps"]]
        self.ref_xy.append((x + v * dt * math.cos(self.ref_heading), y + v * dt * math.sin(self.ref_heading)))
        self.xy.append((row[c["x_m"]], row[c["y_m"]]))
        self.heading = row[c["heading_rad"]]
        self.row = row

    def frame(self, width_px: int = 480, height_px: int = 360) -> np.ndarray:
        """The top-down picture: the course (lane change: cones, down ones marked; the driver's
        path, blue), the pad's edges (sine with dwell, blue), the reference car's path and the
        reference car (green), the car's path (red) and the car (dark, its front yellow)."""
        task, info = self.task, self.task.car_info
        x, y = self.xy[-1]
        course = info.get("course")
        if course is not None:
            # The course around the car, a little ahead of it (60 m of it across the frame).
            lanes = course["lanes"]
            mid_y = 0.5 * (min(l[2] for l in lanes) + max(l[3] for l in lanes))
            view = draw.View(width_px, height_px, (x + 10.0, mid_y), 8.0)
        else:
            view = draw.View(width_px, height_px, (x, y), 6.0)
        img = view.blank()
        if course is not None:
            draw.polyline(img, view, np.asarray(info["path"]), draw.PATH, 1)
            down = set(self.cones_down)
            for k, cone in enumerate(course["cones"]):
                colour = draw.CONE_DOWN if k in down else draw.CONE
                draw.disc(img, view, cone, course["cone_radius_m"], colour, 2.5)
        pad = getattr(task, "pad_half_width_m", None)
        if pad is not None:
            for edge in (pad, -pad):
                draw.polyline(img, view, np.array([[x - 200.0, edge], [x + 200.0, edge]]), draw.PATH, 1)
        draw.polyline(img, view, np.asarray(self.ref_xy), draw.REFERENCE, 2)
        draw.polyline(img, view, np.asarray(self.xy), draw.TRACE, 2)
        rx, ry = self.ref_xy[-1]
        draw.draw_car(img, view, rx, ry, self.ref_heading, info["outline_m"], body=draw.GHOST)
        draw.draw_car(img, view, x, y, self.heading, info["outline_m"])
        return img
