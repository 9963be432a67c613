"""The driver's steer profiles of ``tvdsim/YawTrack-v0``, drawn from a seeded generator.

Each profile is the mean front road-wheel steer angle (degrees, positive = left) at every control
step of an episode, held through the step (a steering robot at the control rate). Amplitudes are
drawn as a steady lateral acceleration and turned into a steer angle through the car's linear
single-track model, ``delta = a_y (L + K v^2) / v^2`` (the inverse of the steady yaw-rate gain,
Gillespie, *Fundamentals of Vehicle Dynamics*, ch. 6), so the same draw asks the same of every
car and every speed:

- ``ramp``: straight, then a ramp to a held steer (a quasi-steady turn-in), direction random;
- ``sine``: a sine sweep of one random frequency (0.2..1.2 Hz) after a straight start;
- ``random``: a smooth random steer, cosine-blended between knots every 0.5..1.0 s.

A profile is a pure function of the generator's draws, so an episode is repeated exactly by
``reset(seed=s)``.
"""

from __future__ import annotations

import numpy as np

PROFILES = ("ramp", "sine", "random")


def steer_for_lateral_accel_deg(accel_mps2, speed_mps: float, wheelbase_m: float, k_rad_per_mps2: float):
    """Road-wheel steer (degrees) of the single-track model's steady turn at `accel_mps2`."""
    return np.degrees(accel_mps2 * (wheelbase_m + k_rad_per_mps2 * speed_mps**2) / speed_mps**2)


def draw_profile(rng: np.random.Generator, kind: str, steps: int, dt_s: float, speed_mps: float,
                 wheelbase_m: float, k_rad_per_mps2: float, max_accel_mps2: float) -> np.ndarray:
    """The steer (degrees) at each of `steps` control steps of `dt_s`, the profile `kind` drawn
    from `rng`; lateral accelerations up to `max_accel_mps2`."""
    if kind not in PROFILES:
        raise ValueError(f"profile: {kind!r} is not one of {', '.join(PROFILES)}")
    t = np.arange(steps, dtype=np.float64) * dt_s
    to_deg = lambda a: steer_for_lateral_accel_deg(a, speed_mps, wheelbase_m, k_rad_per_mps2)  # noqa: E731
    sign = 1.0 if rng.random() < 0.5 else -1.0
    if kind == "ramp":
        start = rng.uniform(0.3, 1.0)
        rise = rng.uniform(0.5, 3.0)
        peak = sign * to_deg(rng.uniform(0.3, 1.0) * max_accel_mps2)
        return peak * np.clip((t - start) / rise, 0.0, 1.0)
    if kind == "sine":
        start = rng.uniform(0.2, 0.8)
        freq = rng.uniform(0.2, 1.2)
        amp = sign * to_deg(rng.uniform(0.3, 1.0) * max_accel_mps2)
        return np.where(t > start, amp * np.sin(2.0 * np.pi * freq * (t - start)), 0.0)
    # random: knots from a straight start, each at a lateral acceleration in +/- the limit
    duration = steps * dt_s
    knots_t = [0.0, rng.uniform(0.2, 0.8)]
    while knots_t[-1] < duration:
        knots_t.append(knots_t[-1] + rng.uniform(0.5, 1.0))
    knots_t = np.array(knots_t)
    knots_a = rng.uniform(-1.0, 1.0, size=len(knots_t)) * max_accel_mps2
    knots_a[:2] = 0.0
    k = np.clip(np.searchsorted(knots_t, t, side="right") - 1, 0, len(knots_t) - 2)
    u = (t - knots_t[k]) / (knots_t[k + 1] - knots_t[k])
    blend = 0.5 * (1.0 - np.cos(np.pi * u))
    accel = knots_a[k] + (knots_a[k + 1] - knots_a[k]) * blend
    return to_deg(accel)
