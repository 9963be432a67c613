"""A sweep plan given as a dictionary, written as the plan file's RON text (the schema is the
plan file's; see docs/sweeps.md), so the engine reads and checks it exactly as it reads a file.

The dictionary's shape, by field:

- ``base``: a scene file (str or path) or a :class:`tvdsim.Scene`;
- ``parameters``: a list of ``{"path": ..., FORM: ...}``, FORM one of ``values`` (a list of
  numbers or strings), ``linear`` / ``log`` (``(from, to, count)``), ``random``
  (``{"distribution": {"Uniform": (lo, hi)}, "count": N, "seed": S}``; also ``Normal``,
  ``LogUniform``);
- ``combine``: ``"Grid"``, ``"Zip"``, ``"OneAtATime"`` or ``{"LatinHypercube": {"points": N,
  "seed": S}}``;
- ``blocks``: a list of ``{"base": ..., "parameters": [...], "combine": ...}``;
- ``skip_invalid``: a bool.

Anything else is written as it is, so the engine's reader refuses it with its own message.
"""

from __future__ import annotations

import math
import os
import re
from typing import Any, Mapping

import numpy as np

from . import _native

_IDENT = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")
#: Fields whose value is a tuple in RON.
_TUPLES = {"linear", "log"}
#: Fields whose value is an enum variant.
_ENUMS = {"combine", "distribution"}


def plan_to_ron(plan: Mapping[str, Any]) -> str:
    """The plan file text of a plan dictionary (one parameter per line)."""
    return "Sweep(\n" + _fields(plan, indent=1) + ")\n"


def _fields(d: Mapping[str, Any], indent: int) -> str:
    pad = "    " * indent
    lines = []
    for key, value in d.items():
        if not isinstance(key, str) or not _IDENT.match(key):
            raise ValueError(f"sweep plan: {key!r} is not a field name")
        if value is None:
            continue  # an optional field left out
        lines.append(f"{pad}{key}: {_value(key, value, indent)},\n")
    return "".join(lines)


def _value(key: str, v: Any, indent: int) -> str:
    if key == "base" and isinstance(v, _native.Scene):
        return v.to_ron()
    if key == "base" and isinstance(v, os.PathLike):
        return _string(os.fspath(v))
    if key in _ENUMS:
        return _variant(key, v, indent)
    if key in _TUPLES and isinstance(v, (list, tuple)):
        return "(" + ", ".join(_scalar(key, x) for x in v) + ")"
    if key in ("parameters", "blocks") and isinstance(v, (list, tuple)):
        pad = "    " * (indent + 1)
        items = "".join(f"{pad}{_value(key + '[]', x, indent + 1)},\n" for x in v)
        return "[\n" + items + "    " * indent + "]"
    if isinstance(v, Mapping):
        return "(\n" + _fields(v, indent + 1) + "    " * indent + ")"
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_scalar(key, x) for x in v) + "]"
    return _scalar(key, v)


def _variant(key: str, v: Any, indent: int) -> str:
    """``"Grid"`` as ``Grid``; ``{"LatinHypercube": {...}}`` as ``LatinHypercube(points: ..)``;
    ``{"Uniform": (lo, hi)}`` as ``Uniform(lo, hi)``."""
    if isinstance(v, str) and _IDENT.match(v):
        return v
    if isinstance(v, Mapping) and len(v) == 1:
        (name, payload), = v.items()
        if isinstance(name, str) and _IDENT.match(name):
            if isinstance(payload, Mapping):
                inner = ", ".join(f"{k}: {_scalar(k, x)}" for k, x in payload.items())
                return f"{name}({inner})"
            if isinstance(payload, (list, tuple)):
                return f"{name}(" + ", ".join(_scalar(key, x) for x in payload) + ")"
            return f"{name}({_scalar(key, payload)})"
    # Written as it is: the reader names the variants it takes.
    return _scalar(key, v)


def _scalar(key: str, v: Any) -> str:
    if isinstance(v, (bool, np.bool_)):
        return "true" if v else "false"
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    if isinstance(v, (float, np.floating)):
        x = float(v)
        if not math.isfinite(x):
            raise ValueError(f"sweep plan: {key} has the value {x}, which is not finite")
        # repr is the shortest text that reads back to the same float; RON takes no "+" in the
        # exponent.
        return repr(x).replace("e+", "e")
    if isinstance(v, str):
        return _string(v)
    if isinstance(v, os.PathLike):
        return _string(os.fspath(v))
    raise TypeError(
        f"sweep plan: {key} holds a {type(v).__name__}; plans hold numbers, strings, "
        f"lists and dicts"
    )


def _string(s: str) -> str:
    out = ['"']
    for ch in s:
        if ch == '"':
            out.append('\\"')
        elif ch == "\\":
            out.append("\\\\")
        elif ch == "\n":
            out.append("\\n")
        elif ch == "\t":
            out.append("\\t")
        elif ch == "\r":
            out.append("\\r")
        elif ord(ch) < 0x20:
            out.append(f"\\u{{{ord(ch):x}}}")
        else:
            out.append(ch)
    out.append('"')
    return "".join(out)
