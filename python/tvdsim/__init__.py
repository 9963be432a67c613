"""tvdsim from Python: scenes, headless runs, design sweeps and the reference paper's studies.

The engine is tvdsim's own (the Rust crate ``tvdsim-engine``, linked into ``tvdsim._native``);
this package gives it numpy arrays, pandas frames and Python exceptions::

    import tvdsim
    scene = tvdsim.load_scene("scenes/paper/rav_b1_no_steer.ron")
    result = tvdsim.run(scene.with_params({"driveline.i_sl": 1.4}))
    result.telemetry["y_m"]          # numpy float64, the CSV's column
    result.summary["radius_m"]       # the `tvdsim run --json` summary

See docs/python.md in the repository for every function with an example.
"""

from ._native import (
    BatchSimulator,
    ParameterError,
    RunError,
    Scene,
    SceneError,
    Simulator,
    __version__,
    load_scene,
)
from ._api import paper, run, studies, sweep
from ._results import RunResult, SweepResult

__all__ = [
    "BatchSimulator",
    "ParameterError",
    "RunError",
    "RunResult",
    "Scene",
    "SceneError",
    "Simulator",
    "SweepResult",
    "__version__",
    "load_scene",
    "paper",
    "run",
    "studies",
    "sweep",
]

# The Gymnasium environments (tvdsim/YawTrack-v0, ...), registered when Gymnasium is installed.
from . import envs as _envs  # noqa: E402

_envs.register()
