"""The three tasks, written once for N cars with numpy: what the agent observes, the reward, the
termination and the truncation. A single environment is a task of one car on a ``Simulator``, a
vector environment a task of N cars on a ``BatchSimulator``; both run this same code, elementwise
over the cars (no reduction across cars, no transcendental function of a whole batch), so a car's
episode is the same bit for bit in either.

The simulator hands back one row of numbers per car (``env_info()["fields"]``), whose first seven
are the observation's first seven entries. Units: SI and radians (yaw rate rad/s, sideslip rad,
speed m/s, lateral acceleration m/s^2).

The reward and the ends are one expression each, evaluated on a car's row as Python floats (the
single environment: a numpy call costs a microsecond, a float operation a few nanoseconds) or on
the columns of every car's rows as numpy arrays (the vector environment); both are IEEE 754
double arithmetic, operation for operation, so they give the same bits.
"""

from __future__ import annotations

import math

import numpy as np

from . import _options as opt
from .profiles import PROFILES, draw_profile

G_MPS2 = 9.80665


def _box(low, high):
    import gymnasium

    return gymnasium.spaces.Box(
        low=np.asarray(low, dtype=np.float32), high=np.asarray(high, dtype=np.float32), dtype=np.float32
    )


def _native():
    from .. import _native

    return _native


#: The maneuver kinds' launch acceleration (m/s^2, ``scene::LAUNCH_ACCEL_MPS2``).
KIND_LAUNCH_ACCEL_MPS2 = 1.5


def launch_accel_mps2(surface: str) -> float:
    """The launch's acceleration on a surface: the maneuver kinds' 1.5 m/s^2 where the road
    carries it (dry, wet), else 3 m/s^2 times the surface's lowest friction scale (snow 0.75,
    ice and split-mu 0.3), about 0.7 of what the rear axle's share of the weight (44 %) holds
    there with the tire's friction of 1.0: a launch that does not spin the wheels."""
    return min(KIND_LAUNCH_ACCEL_MPS2, 3.0 * min(_native().surface_friction(surface)))


def launch_s(speed_kmh: float, accel_mps2: float) -> float:
    """The launch: from rest at `accel_mps2` to `speed_kmh`, then 2 s at speed (the maneuver
    kinds' ``scene::min_launch_s`` at their acceleration), in whole physics ticks."""
    need = speed_kmh / 3.6 / accel_mps2 + 2.0
    return math.ceil(need / opt.STEP_S - 1e-9) * opt.STEP_S


class Task:
    """What every task shares: the car's options, the action mapping, the tracking features.

    Options (``gymnasium.make`` keywords), each checked with what it allows:

    - ``driveline``: ``SA``, ``OD``, ``SPC-TVD``, ``STC-TVD``, ``Rav-TVD`` (default; also
      ``solid_axle``, ``open_diff``, ``spc_tvd``, ``stc_tvd``, ``rav_tvd``);
    - ``surface``: ``dry`` (default), ``wet``, ``snow``, ``ice``, ``split_mu`` (the engine's
      presets: dry asphalt with ice on the left half from 50 m behind the start);
    - ``speed_kmh``: the entry speed, held by the speed controller where the task holds it;
    - ``control_hz``: the agent's rate (default 50; it must divide the physics' 200 Hz);
    - ``action``: ``"yaw_moment"`` (default; ``Box(-1, 1, (1,))``, the fraction of the
      driveline's yaw-moment envelope that way, made by the engine's allocator) or
      ``"actuators"`` (``Box(-1, 1, (2,))``, each actuator's press-on force as ``max(a, 0)``
      times the force limit, 7200 N). SA and OD have no actuator: the action is taken and changes
      nothing;
    - the reward's scales and weights: ``yaw_rate_scale_radps`` (0.05), ``sideslip_scale_deg``
      (3), ``yaw_weight`` (1), ``sideslip_weight`` (0.5), ``effort_weight`` (0.05);
      ``spin_sideslip_deg`` (20) and ``spin_penalty`` (10).

    Observation, float32, each entry clipped to its bound: yaw-rate error ``r_ref - r`` (rad/s,
    +/-4), sideslip (rad, +/-pi), yaw rate (rad/s, +/-4), reference yaw rate (rad/s, +/-4), steer
    at the road wheels (rad, +/-45 degrees), speed (m/s, 0..100), lateral acceleration (m/s^2,
    +/-50), the previous action (each +/-1), then the task's own entries.
    """

    name = ""
    #: Who steers: "external" (the task's own steer profile, given each step, and the speed
    #: controller holding `speed_kmh`), "sine_with_dwell" (the scene's FMVSS 126 pattern, the
    #: throttle released at its beginning of steer) or "path_follower" (the scene's ISO 3888-2
    #: pure-pursuit driver, the throttle released at the entry gate).
    driver = "external"
    COMMON_OBS = (
        ("yaw_rate_error_radps", -4.0, 4.0),
        ("sideslip_rad", -math.pi, math.pi),
        ("yaw_rate_radps", -4.0, 4.0),
        ("yaw_rate_ref_radps", -4.0, 4.0),
        ("steer_rad", -math.radians(45.0), math.radians(45.0)),
        ("speed_mps", 0.0, 100.0),
        ("lateral_accel_mps2", -50.0, 50.0),
    )
    TASK_OBS: tuple = ()

    def __init__(self, driveline="Rav-TVD", surface="dry", speed_kmh=80.0, control_hz=50,
                 action="yaw_moment", yaw_rate_scale_radps=0.05, sideslip_scale_deg=3.0,
                 yaw_weight=1.0, sideslip_weight=0.5, effort_weight=0.05,
                 spin_sideslip_deg=20.0, spin_penalty=10.0):
        self.driveline = opt.driveline_kind(driveline)
        self.surface = opt.surface_name(surface)
        self.speed_kmh = opt.number("speed_kmh", speed_kmh, 20.0, 150.0, "km/h")
        self.control_hz = float(opt.number("control_hz", control_hz, 1.0, 200.0, "Hz"))
        self.ticks = opt.ticks_per_step(control_hz)
        self.dt_s = self.ticks * opt.STEP_S
        self.action = opt.action_mode(action)
        self.yaw_rate_scale = opt.number("yaw_rate_scale_radps", yaw_rate_scale_radps, 1e-4, 10.0, "rad/s")
        self.sideslip_scale = math.radians(opt.number("sideslip_scale_deg", sideslip_scale_deg, 0.01, 90.0, "degrees"))
        self.yaw_weight = opt.number("yaw_weight", yaw_weight, 0.0, 1e6, "")
        self.sideslip_weight = opt.number("sideslip_weight", sideslip_weight, 0.0, 1e6, "")
        self.effort_weight = opt.number("effort_weight", effort_weight, 0.0, 1e6, "")
        self.spin_sideslip = math.radians(opt.number("spin_sideslip_deg", spin_sideslip_deg, 1.0, 90.0, "degrees"))
        self.spin_penalty = opt.number("spin_penalty", spin_penalty, 0.0, 1e6, "")
        self.launch_accel_mps2 = launch_accel_mps2(self.surface)
        self.launch_s = launch_s(self.speed_kmh, self.launch_accel_mps2)

    # -- the scene and the car ------------------------------------------------------------------

    def scene_ron(self) -> str:
        """The scene every episode runs (its launch, its maneuver kind), as RON; the simulator
        puts it on the engine's surface named `surface`."""
        raise NotImplementedError

    def configure(self, info: dict) -> None:
        """Takes the car's facts from the simulator (its single-track model, its actuators) and
        builds the spaces."""
        self.car_info = info
        f = {name: i for i, name in enumerate(info["fields"])}
        self.fields = f
        self.width = info["action_width"]
        self.max_force_n = info["max_actuator_force_n"]
        prev = tuple((f"previous_action_{k}", -1.0, 1.0) for k in range(self.width))
        entries = self.COMMON_OBS + prev + self.TASK_OBS
        self.obs_names = tuple(e[0] for e in entries)
        self.obs_low = np.array([e[1] for e in entries], dtype=np.float64)
        self.obs_high = np.array([e[2] for e in entries], dtype=np.float64)
        self.obs_low_list = self.obs_low.tolist()
        self.obs_high_list = self.obs_high.tolist()
        self.observation_space = _box(self.obs_low, self.obs_high)
        self.action_space = _box(-np.ones(self.width), np.ones(self.width))
        # The reward's coefficients, each once: cost = c_e e^2 + c_b b^2 + c_u (u1^2 + u2^2).
        self.c_e = self.yaw_weight / self.yaw_rate_scale**2
        self.c_b = self.sideslip_weight / self.sideslip_scale**2
        self.c_u = self.effort_weight / self.max_force_n**2
        self.i_u = f["actuator1_force_n"]
        self.i_stop = f["stop_code"]
        self.i_t = f["t_s"]
        self.info_index = [f[k] for k in self.INFO]

    # -- per-car episode state ------------------------------------------------------------------

    def allocate(self, n: int) -> None:
        self.n = n
        #: Whether the task runs one car through the float path (the single environment).
        self.one = n == 1
        self.step_k = np.zeros(n, dtype=np.int64)
        self.prev_action = np.zeros((n, self.width), dtype=np.float64)
        self.obs = np.zeros((n, len(self.obs_names)), dtype=np.float64)
        self.zero_driver = np.zeros(n, dtype=np.float64)

    def begin(self, i: int, rng: np.random.Generator, options: dict | None) -> None:
        """Starts car i's episode: draws what the episode is from `rng`."""
        self.step_k[i] = 0
        self.prev_action[i] = 0.0
        #: The single path's step count.
        self.k_one = 0

    def driver_input(self) -> np.ndarray:
        """What the simulator's driver takes this step, one number per car: the steer (degrees)
        for the external driver; the signed steering-wheel amplitude (degrees, positive = first
        to the left) for the sine with dwell; nothing (0) for the path follower."""
        return self.zero_driver

    def driver_input_one(self) -> float:
        """The single car's driver input (:meth:`driver_input` of car 0)."""
        return self.driver_input()[0]

    def clip_actions(self, actions) -> np.ndarray:
        """The agent's actions as (N, width) float64, clipped to the action space."""
        a = np.asarray(actions, dtype=np.float64).reshape(self.n, self.width)
        return np.minimum(np.maximum(a, -1.0), 1.0)

    # -- what the agent sees and earns ----------------------------------------------------------

    def observe(self, f: np.ndarray) -> np.ndarray:
        """The observations of every car's row `f` (N, fields), float32 (the vector path)."""
        o = self.obs
        o[:, :7] = f[:, :7]
        o[:, 7 : 7 + self.width] = self.prev_action
        self.task_obs(f.T, o[:, 7 + self.width :].T)
        # Every entry within its documented bound (a spinning car's sideslip; never a NaN: the
        # engine stops a run that goes non-finite and keeps its last finite sample).
        np.maximum(o, self.obs_low, out=o)
        np.minimum(o, self.obs_high, out=o)
        return o.astype(np.float32)

    def observe_one(self, c: list, action: list) -> np.ndarray:
        """The observation of one car's row `c` (floats) after `action` (the single path)."""
        extra = [0.0] * (len(self.obs_names) - 7 - self.width)
        self.task_obs(c, extra)
        values = c[:7] + action + extra
        lo, hi = self.obs_low_list, self.obs_high_list
        return np.array([min(max(v, lo[k]), hi[k]) for k, v in enumerate(values)], dtype=np.float32)

    def task_obs(self, c, out) -> None:
        """Writes the task's own observation entries `out[k]` from the columns `c` (a row of
        floats, or every row's columns)."""

    def tracking_cost(self, c):
        """Per second: the yaw-rate error, the sideslip and the actuators' effort, each squared
        over its scale and weighted (`c`: a row's floats, or the rows' columns)."""
        e = c[0]
        b = c[1]
        u1 = c[self.i_u]
        u2 = c[self.i_u + 1]
        return self.c_e * (e * e) + self.c_b * (b * b) + self.c_u * (u1 * u1 + u2 * u2)

    def spun(self, c):
        """A spin: the sideslip past `spin_sideslip_deg`, or the engine's own end of a run that
        went wrong (diverged, rolled over, spun)."""
        return (abs(c[1]) > self.spin_sideslip) | (c[self.i_stop] >= 3.0)

    def evaluate(self, c, k):
        """Reward, terminated, truncated of the step that left the car(s) at `c` (a row's floats
        or the rows' columns), `k` the steps taken before it."""
        raise NotImplementedError

    def after_step(self, actions: np.ndarray, stepped: np.ndarray) -> None:
        """Counts the step of the cars that stepped (not those that began an episode)."""
        self.step_k += stepped
        np.copyto(self.prev_action, actions, where=stepped[:, None])

    #: The info of a single environment's step: these fields of the car's row.
    INFO = ("t_s", "yaw_rate_radps", "yaw_rate_ref_radps", "sideslip_rad", "steer_rad",
            "yaw_moment_request_nm", "actuator1_force_n", "actuator2_force_n")

    def info(self, c: list) -> dict:
        """A car's info from its row `c` (floats): its time and what a plot of the episode
        wants."""
        return {name: c[i] for name, i in zip(self.INFO, self.info_index)}


class YawTrack(Task):
    """``tvdsim/YawTrack-v0``: yaw-rate tracking at a held speed.

    Each episode the driver steers one profile (``ramp``, ``sine`` or ``random``, drawn from the
    seeded generator with ``profile="mixed"``, the default; see :mod:`tvdsim.envs.profiles`)
    with lateral accelerations up to ``max_lateral_accel_g`` (0.8) times the road's friction,
    while the speed controller holds ``speed_kmh`` (80). The agent's torque vectoring should make
    the yaw rate follow the reference of the car's linear single-track model: the engine's yaw
    controller's reference (the steer shaped by a 0.1 s lag, the model's steady yaw rate
    ``v delta / (L + K v^2)`` for its own understeer gradient K, bounded by 0.85 mu g / v).

    Reward per step: ``-dt [w_r (e / 0.05)^2 + w_b (beta / 3 deg)^2 + w_u sum (F_i / F_max)^2]``
    with ``e = r_ref - r`` (rad/s), ``beta`` the sideslip, ``F_i`` the actuators' press-on forces
    and ``dt`` the control step; a spin also costs ``spin_penalty``. Terminated on a spin
    (``|beta| > spin_sideslip_deg``, or the engine's run diverged, rolled over or spun);
    truncated after ``episode_s`` (8).
    """

    name = "YawTrack"
    driver = "external"

    def __init__(self, episode_s=8.0, profile="mixed", max_lateral_accel_g=0.8, speed_kmh=80.0, **kw):
        super().__init__(speed_kmh=speed_kmh, **kw)
        self.episode_s = opt.number("episode_s", episode_s, 0.1, 600.0, "s")
        if profile != "mixed" and profile not in PROFILES:
            raise ValueError(f"profile={profile!r} is not a steer profile (allowed: mixed, {', '.join(PROFILES)})")
        self.profile = profile
        self.max_lateral_accel_g = opt.number("max_lateral_accel_g", max_lateral_accel_g, 0.01, 1.2, "g")
        self.max_steps = max(1, int(round(self.episode_s * self.control_hz)))

    def scene_ron(self) -> str:
        # The engine stops a run at its duration; the episode truncates first.
        return (
            f'Scene(name: "YawTrack", driveline: (kind: {self.driveline}), '
            f"maneuver: (launch_s: {self.launch_s!r}), duration_s: {self.episode_s + 2.0!r}, "
            f"step_s: {opt.STEP_S!r}, output: (y_at_s: [], sample_every_s: 1.0))"
        )

    def allocate(self, n: int) -> None:
        super().allocate(n)
        self.profiles = np.zeros((n, self.max_steps + 1))
        self.rows = np.arange(n)
        self.kinds = [""] * n

    def begin(self, i, rng, options):
        super().begin(i, rng, options)
        kind = (options or {}).get("profile", self.profile)
        if kind == "mixed":
            kind = PROFILES[int(rng.integers(len(PROFILES)))]
        mu = self.car_info["surface_mu_scale"] * self.car_info["nominal_mu"]
        self.profiles[i] = np.clip(
            draw_profile(
                rng,
                kind,
                self.max_steps + 1,
                self.dt_s,
                self.speed_kmh / 3.6,
                self.car_info["wheelbase_m"],
                self.car_info["target_understeer_gradient_rad_per_mps2"],
                self.max_lateral_accel_g * mu * G_MPS2,
            ),
            -45.0,
            45.0,
        )
        self.kinds[i] = kind
        if self.one:
            self.profile_one = self.profiles[0].tolist()

    def driver_input(self) -> np.ndarray:
        # (A step past the episode's end, which Gymnasium leaves undefined, holds the last steer.)
        return self.profiles[self.rows, np.minimum(self.step_k, self.max_steps)]

    def driver_input_one(self) -> float:
        return self.profile_one[min(self.k_one, self.max_steps)]

    def evaluate(self, c, k):
        spun = self.spun(c)
        reward = (-self.dt_s) * self.tracking_cost(c) - self.spin_penalty * spun
        truncated = (k >= self.max_steps - 1) & (spun ^ True)
        return reward, spun, truncated


class SineDwell(Task):
    """``tvdsim/SineDwell-v0``: FMVSS 126 sine with dwell (S7.9) at one of its amplitudes.

    From ``speed_kmh`` (80, the regulation's) the engine's maneuver steers the regulation's
    0.7 Hz sine with a 500 ms dwell at its second peak, first left or right (drawn), the
    throttle released at the beginning of steer (0.5 s into the episode). The amplitude is one of
    the regulation's series, 1.5 A to 6.5 A in steps of 0.5 A (at most 270 degrees): drawn each
    episode (``series="random"``, the default), or one after the other at increasing amplitude as
    the regulation runs them (``series="increasing"``: 1.5 A, 2 A, ..., 6.5 A, then again; a
    seeded reset starts the series over), or given (``reset(options={"amplitude_a": 5.0})``); A,
    the steering-wheel angle of a steady 0.3 g, is the car's single-track model's (the engine's
    slowly increasing steer would measure it with a run; the model gives it without one: 15.1
    degrees for the default car at 80 km/h, where the run measures 18.7, the load transfer the
    linear model lacks). The
    agent's torque vectoring should keep the yaw rate on the reference and the car from spinning.

    Observation: the common entries, then the scene time (s). Reward per step: YawTrack's
    tracking cost; a spin or leaving the pad costs ``spin_penalty``. Terminated on a spin
    (``|beta| > spin_sideslip_deg``) or on leaving the pad (``|y| > pad_half_width_m``, 10 m);
    truncated 1.75 s after the completion of steer (where the regulation reads its last
    yaw-rate ratio) plus ``settle_s`` (0.25 s).
    """

    name = "SineDwell"
    driver = "sine_with_dwell"
    TASK_OBS = (("time_s", -1.0, 10.0),)
    SERIES_A = tuple(1.5 + 0.5 * k for k in range(11))
    START_S = 0.5
    FREQUENCY_HZ = 0.7
    DWELL_S = 0.5

    def __init__(self, pad_half_width_m=10.0, settle_s=0.25, speed_kmh=80.0, series="random", **kw):
        super().__init__(speed_kmh=speed_kmh, **kw)
        if series not in ("random", "increasing"):
            raise ValueError(f"series={series!r} is not an amplitude series (allowed: random, increasing)")
        self.series = series
        self.pad_half_width_m = opt.number("pad_half_width_m", pad_half_width_m, 1.0, 1000.0, "m")
        self.settle_s = opt.number("settle_s", settle_s, 0.0, 10.0, "s")
        self.cos_s = self.START_S + 1.0 / self.FREQUENCY_HZ + self.DWELL_S
        self.episode_s = self.cos_s + 1.75 + self.settle_s
        self.max_steps = int(round(self.episode_s * self.control_hz))

    def scene_ron(self) -> str:
        # The amplitude and the direction are each episode's, given to the driver every step.
        return (
            f'Scene(name: "SineDwell", driveline: (kind: {self.driveline}), '
            f"maneuver: (launch_s: {self.launch_s!r}, kind: SineWithDwell((speed_kmh: {self.speed_kmh!r}, "
            f"start_s: {self.START_S!r}, frequency_hz: {self.FREQUENCY_HZ!r}, dwell_s: {self.DWELL_S!r}))), "
            f"duration_s: {self.episode_s + 1.0!r}, step_s: {opt.STEP_S!r}, output: (y_at_s: [], sample_every_s: 1.0))"
        )

    def amplitude_a_deg(self) -> float:
        """A: the steering-wheel angle (degrees) of a steady 0.3 g at the entry speed, from the
        single-track model (``delta = a_y (L + K v^2) / v^2`` at the road wheels)."""
        v = self.speed_kmh / 3.6
        info = self.car_info
        delta = 0.3 * G_MPS2 * (info["wheelbase_m"] + info["understeer_gradient_rad_per_mps2"] * v * v) / (v * v)
        return math.degrees(delta) * info["steering_ratio"]

    def configure(self, info):
        super().configure(info)
        self.i_y = self.fields["y_m"]

    def allocate(self, n):
        super().allocate(n)
        self.signed_amplitude_deg = np.zeros(n)
        #: Each car's place in the increasing series (the next episode's amplitude).
        self.in_series = [0] * n
        self.series_rng = [None] * n

    def begin(self, i, rng, options):
        super().begin(i, rng, options)
        if rng is not self.series_rng[i]:
            # a seeded reset gives the car a new generator: the series starts over
            self.series_rng[i] = rng
            self.in_series[i] = 0
        a = (options or {}).get("amplitude_a")
        if a is None and self.series == "increasing":
            a = self.SERIES_A[self.in_series[i] % len(self.SERIES_A)]
            self.in_series[i] += 1
        elif a is None:
            a = self.SERIES_A[int(rng.integers(len(self.SERIES_A)))]
        a = opt.number("amplitude_a", a, 0.1, 20.0, "multiples of A")
        direction = 1.0 if rng.random() < 0.5 else -1.0
        self.signed_amplitude_deg[i] = direction * min(a * self.amplitude_a_deg(), 270.0)

    def driver_input(self):
        return self.signed_amplitude_deg

    def task_obs(self, c, out):
        out[0] = c[self.i_t]

    def evaluate(self, c, k):
        terminated = self.spun(c) | (abs(c[self.i_y]) > self.pad_half_width_m)
        reward = (-self.dt_s) * self.tracking_cost(c) - self.spin_penalty * terminated
        truncated = (k >= self.max_steps - 1) & (terminated ^ True)
        return reward, terminated, truncated


class DoubleLaneChange(Task):
    """``tvdsim/DoubleLaneChange-v0``: ISO 3888-2 obstacle avoidance at an entry speed.

    The engine's maneuver launches the car to ``speed_kmh`` (default 60, past the passive Rav-TVD
    car's clean 50 km/h), its pure-pursuit driver steers along the lanes' centre line and the
    throttle is released at the entry gate; each episode starts two seconds before the entry
    gate. The agent vectors torque to get through without cones down.

    Observation: the common entries, then the path error (m, positive left, +/-20), the
    progress through the course (0 at the entry gate, 1 at the exit gate) and the cones down.
    Reward per step: ``-dt [w_p (path error / 0.5 m)^2 + w_r (e / 0.05)^2 + w_b (beta / 3 deg)^2
    + w_u sum (F_i / F_max)^2] - cone_cost * (cones newly down)`` with ``w_p`` = ``path_weight``
    (1), ``w_r`` 0.25 here (the path is what counts), ``cone_cost`` 1; a spin costs
    ``spin_penalty``. Terminated when the course is passed (the engine's end of the maneuver,
    20 m past the exit gate) or on a spin; truncated after ``episode_s`` (default: the time to
    the end of the course at the entry speed, and 3 s more).
    """

    name = "DoubleLaneChange"
    driver = "path_follower"
    TASK_OBS = (
        ("path_error_m", -20.0, 20.0),
        ("course_progress", -1.0, 2.0),
        ("cones_down", 0.0, 100.0),
    )
    LEAD_S = 2.0

    def __init__(self, speed_kmh=60.0, episode_s=None, path_weight=1.0, cone_cost=1.0, yaw_weight=0.25, **kw):
        super().__init__(speed_kmh=speed_kmh, yaw_weight=yaw_weight, **kw)
        self.path_weight = opt.number("path_weight", path_weight, 0.0, 1e6, "")
        self.cone_cost = opt.number("cone_cost", cone_cost, 0.0, 1e6, "")
        v = self.speed_kmh / 3.6
        ramp = v / self.launch_accel_mps2
        # Where the launch leaves the car (its ramp, then the rest at speed), and the approach:
        # LEAD_S at speed to the entry gate, at least what the scene's validation asks (the
        # kinds' launch distance and a second at speed).
        launched = 0.5 * self.launch_accel_mps2 * ramp * ramp + v * (self.launch_s - ramp)
        self.approach_m = max(launched + self.LEAD_S * v, _native().launch_distance_m(self.speed_kmh, self.launch_s) + v + 0.01)
        if episode_s is None:
            # to the entry gate, the course (61 m) and the 20 m past it at the entry speed, and 3 s
            # for the coast's loss of speed
            episode_s = (self.approach_m - launched + 81.0) / v + 3.0
        self.episode_s = opt.number("episode_s", episode_s, 1.0, 600.0, "s")
        self.max_steps = int(round(self.episode_s * self.control_hz))

    def scene_ron(self) -> str:
        return (
            f'Scene(name: "DoubleLaneChange", driveline: (kind: {self.driveline}), '
            f"maneuver: (launch_s: {self.launch_s!r}, kind: DoubleLaneChange((entry_speed_kmh: {self.speed_kmh!r}, "
            f"approach_m: {self.approach_m!r}))), duration_s: {self.episode_s + 1.0!r}, step_s: {opt.STEP_S!r}, "
            "output: (y_at_s: [], sample_every_s: 1.0))"
        )

    def configure(self, info):
        super().configure(info)
        course = info["course"]
        self.entry_x = course["entry_gate_x_m"]
        self.course_m = course["exit_gate_x_m"] - course["entry_gate_x_m"]
        self.i_path = self.fields["path_error_m"]
        self.i_x = self.fields["x_m"]
        self.i_cones = self.fields["cones_down"]
        self.c_p = self.path_weight / 0.5**2

    def allocate(self, n):
        super().allocate(n)
        self.cones_before = np.zeros(n)

    def begin(self, i, rng, options):
        super().begin(i, rng, options)
        if self.one:
            self.cones_before = 0.0
        else:
            self.cones_before[i] = 0.0

    def task_obs(self, c, out):
        out[0] = c[self.i_path]
        out[1] = (c[self.i_x] - self.entry_x) / self.course_m
        out[2] = c[self.i_cones]

    def evaluate(self, c, k):
        spun = self.spun(c)
        cones = c[self.i_cones]
        new_cones = cones - self.cones_before
        self.cones_before = cones if self.one else cones.copy()
        p = c[self.i_path]
        cost = self.c_p * (p * p) + self.tracking_cost(c)
        terminated = spun | (c[self.i_stop] == 2.0)
        reward = (-self.dt_s) * cost - self.cone_cost * new_cones - self.spin_penalty * spun
        truncated = (k >= self.max_steps - 1) & (terminated ^ True)
        return reward, terminated, truncated

    INFO = Task.INFO + ("cones_down", "path_error_m")


TASKS = {"YawTrack": YawTrack, "SineDwell": SineDwell, "DoubleLaneChange": DoubleLaneChange}
