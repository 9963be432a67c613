"""The long calls: a run, a sweep, the paper's studies. Each releases the GIL while the engine
works and answers Ctrl-C with ``KeyboardInterrupt`` (the engine's runs stop within a fraction of
a second)."""

from __future__ import annotations

import json
import os
import tempfile
from typing import Any, Iterable, Mapping, Union

from . import _native
from ._plan import plan_to_ron
from ._results import RunResult, SweepResult

PlanLike = Union[str, "os.PathLike[str]", Mapping[str, Any]]

#: The name a plan given as a dictionary has in its errors (its relative paths are relative to
#: the working folder).
PLAN_DICT_PATH = "<plan dict>"


def run(scene: _native.Scene) -> RunResult:
    """Runs ``scene`` to its end, as ``tvdsim run`` does, and returns its :class:`RunResult`.

    A controlled scene without a target understeer gradient has the passive car's measured
    first. Raises :class:`RunError` when the scene cannot run.
    """
    if not isinstance(scene, _native.Scene):
        raise TypeError(
            f"run: expected a tvdsim.Scene (tvdsim.load_scene or Scene.from_ron), "
            f"not {type(scene).__name__}"
        )
    return RunResult(_native.run(scene))


def sweep(plan: PlanLike) -> SweepResult:
    """Expands a sweep plan and runs its points on all cores; returns the results table.

    ``plan`` is a plan file (``*.sweep.ron``, its relative paths relative to its folder) or a
    dictionary of the same schema, its relative paths relative to the working folder::

        {"base": "scenes/paper/rav_b1_no_steer.ron",
         "parameters": [{"path": "driveline.i_sl", "values": [1.35, 1.5, 1.65]}]}

    ``base`` may also be a :class:`Scene`; ``combine`` is ``"Grid"``, ``"Zip"``,
    ``"OneAtATime"`` or ``{"LatinHypercube": {"points": N, "seed": S}}``; ``linear`` and ``log``
    take ``(from, to, count)``; ``random`` takes ``{"distribution": {"Uniform": (lo, hi)},
    "count": N, "seed": S}``. A mistake raises :class:`SceneError` naming the field.
    """
    if isinstance(plan, Mapping):
        return SweepResult(_native.sweep_text(plan_to_ron(plan), PLAN_DICT_PATH))
    if isinstance(plan, (str, os.PathLike)):
        return SweepResult(_native.sweep_file(os.fspath(plan)))
    raise TypeError(
        f"sweep: expected a plan file's path or a plan dictionary, not {type(plan).__name__}"
    )


def paper(
    studies: Union[str, Iterable[str], None] = None,
    out: Union[str, "os.PathLike[str]", None] = None,
) -> dict[str, Any]:
    """Runs the reference paper's studies on all cores and returns what ``tvdsim paper --json``
    prints, as a dict by study name.

    ``studies``: a name or names (see :func:`studies`); all of them by default, in the order
    ``tvdsim paper`` runs them. ``out``: the folder their CSV and PNG files go to; by default a
    temporary one, removed afterwards.
    """
    if studies is None:
        names: list[str] = []
    elif isinstance(studies, str):
        names = [studies]
    else:
        names = list(studies)
    if out is not None:
        return json.loads(_native.paper(names, os.fspath(out)))
    with tempfile.TemporaryDirectory(prefix="tvdsim-paper-") as tmp:
        return json.loads(_native.paper(names, tmp))


def studies() -> dict[str, str]:
    """The paper's studies: name -> what it computes, in the order ``tvdsim paper`` runs them."""
    return dict(_native.study_names())
