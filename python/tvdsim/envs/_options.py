"""The options every environment takes on ``gymnasium.make``, checked, with what is allowed."""

from __future__ import annotations

import math

# The five drivelines by the name a scene writes after `kind:`, and the other spellings accepted.
DRIVELINES = ("SA", "OD", "SPC-TVD", "STC-TVD", "Rav-TVD")
_DRIVELINE_ALIASES = {
    "sa": "SA",
    "solid_axle": "SA",
    "od": "OD",
    "open_diff": "OD",
    "open_differential": "OD",
    "spc-tvd": "SPC-TVD",
    "spc_tvd": "SPC-TVD",
    "stc-tvd": "STC-TVD",
    "stc_tvd": "STC-TVD",
    "rav-tvd": "Rav-TVD",
    "rav_tvd": "Rav-TVD",
}
# The engine's named surfaces (vehicle::SurfaceSpec::named).
SURFACES = ("dry", "wet", "snow", "ice", "split_mu")
ACTIONS = ("yaw_moment", "actuators")
# The physics step of every environment's scene (s): the engine's default, 200 Hz.
STEP_S = 0.005


def driveline_kind(name) -> str:
    """The scene's name of a driveline given as any accepted spelling."""
    if isinstance(name, str):
        if name in DRIVELINES:
            return name
        kind = _DRIVELINE_ALIASES.get(name.lower())
        if kind is not None:
            return kind
    raise ValueError(
        f"driveline={name!r} is not a driveline (allowed: {', '.join(DRIVELINES)}, or "
        "solid_axle, open_diff, spc_tvd, stc_tvd, rav_tvd)"
    )


def surface_name(name) -> str:
    if isinstance(name, str) and name in SURFACES:
        return name
    raise ValueError(f"surface={name!r} is not a surface (allowed: {', '.join(SURFACES)})")


def action_mode(name) -> str:
    if isinstance(name, str) and name in ACTIONS:
        return name
    raise ValueError(f"action={name!r} is not an action mode (allowed: {', '.join(ACTIONS)})")


def number(field: str, value, lo: float, hi: float, unit: str) -> float:
    """`value` as a float in [lo, hi], else a ValueError naming `field`."""
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{field}={value!r} is not a number (allowed: {lo} to {hi} {unit})") from None
    if not (math.isfinite(x) and lo <= x <= hi):
        raise ValueError(f"{field}={value!r} is out of range (allowed: {lo} to {hi} {unit})")
    return x


def ticks_per_step(control_hz) -> int:
    """Physics ticks per control step: the control rate must divide the physics rate (200 Hz)."""
    hz = number("control_hz", control_hz, 1.0, 1.0 / STEP_S, "Hz")
    ticks = round(1.0 / (STEP_S * hz))
    if abs(ticks * STEP_S * hz - 1.0) > 1e-9:
        rates = [200 // n for n in range(1, 201) if 200 % n == 0]
        raise ValueError(
            f"control_hz={control_hz!r} does not divide the physics rate of {1.0 / STEP_S:.0f} Hz "
            f"(allowed: {', '.join(str(r) for r in rates)})"
        )
    return ticks


def render_mode(mode):
    if mode is None or mode == "rgb_array":
        return mode
    raise ValueError(f"render_mode={mode!r} is not supported (allowed: None, 'rgb_array')")
