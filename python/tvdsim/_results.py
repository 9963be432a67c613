"""What a run and a sweep give back: numpy columns, the summary, pandas frames, the CSV text."""

from __future__ import annotations

import functools
import json
import os
from typing import TYPE_CHECKING, Any, Optional, Union

import numpy as np

from . import _native

if TYPE_CHECKING:  # pandas is optional: imported only when asked for
    import pandas

PANDAS_MISSING = (
    "to_pandas() needs pandas, which is not installed: pip install pandas "
    "(or pip install './python[pandas]' from the tvdsim repository)"
)


def _text_or_file(text: str, path: Union[str, "os.PathLike[str]", None]) -> Optional[str]:
    """`text` itself, or None once it is written to `path` (UTF-8, the newlines as they are)."""
    if path is None:
        return text
    with open(path, "w", encoding="utf-8", newline="") as f:
        f.write(text)
    return None


def _pandas() -> Any:
    try:
        import pandas
    except ImportError as e:
        raise ImportError(PANDAS_MISSING) from e
    return pandas


class RunResult:
    """One finished run: :attr:`telemetry`, :attr:`summary`, :attr:`metrics`, :meth:`to_pandas`."""

    def __init__(self, output: _native.RunOutput) -> None:
        self._output = output

    @functools.cached_property
    def telemetry(self) -> dict[str, np.ndarray]:
        """The time series, one numpy array per column of ``tvdsim run``'s CSV, in its order,
        with its names and units: float64 holding the exact values the CSV prints rounded
        (``t_s`` to 4 decimals, the rest to 6), and for each actuator's ``*_state`` column its
        labels (``open``, ``slip+``, ``stuck``, ``slip-``) as a str array."""
        names, rows, numbers, labels = self._output.telemetry_columns()
        label_at = dict(labels)
        block = np.frombuffer(numbers, dtype=np.float64).reshape(-1, rows) if rows else None
        out: dict[str, np.ndarray] = {}
        k = 0
        for i, name in enumerate(names):
            if i in label_at:
                out[name] = np.array(label_at[i], dtype=str)
            else:
                out[name] = block[k] if block is not None else np.empty(0, dtype=np.float64)
                k += 1
        return out

    @functools.cached_property
    def summary(self) -> dict[str, Any]:
        """The run's summary: what ``tvdsim run --json`` prints for the scene, as a dict."""
        return json.loads(self._output.summary_json())

    @property
    def metrics(self) -> Optional[dict[str, Optional[float]]]:
        """A maneuver scene's metrics (``understeer_gradient_deg_per_g``, ``yaw_ratio_1_00s``,
        ...; None for one the run could not produce), or None for a schedules scene."""
        return self.summary.get("metrics")

    @property
    def scene(self) -> _native.Scene:
        """The scene that ran (with a controller's measured target filled in)."""
        return self._output.scene

    def to_csv(self, path: Union[str, "os.PathLike[str]", None] = None) -> Optional[str]:
        """The telemetry as the CSV text ``tvdsim run`` writes (the same bytes); written to
        ``path`` when one is given."""
        return _text_or_file(self._output.csv(), path)

    def to_pandas(self) -> "pandas.DataFrame":
        """The telemetry as a pandas DataFrame, a column per CSV column (needs pandas)."""
        return _pandas().DataFrame(self.telemetry)

    def __repr__(self) -> str:
        s = self.summary
        return (
            f"RunResult(scene={s['scene']!r}, driveline={s['driveline']!r}, "
            f"outcome={s['outcome']!r}, rows={len(self.telemetry['t_s'])})"
        )


class SweepResult:
    """A finished sweep: :attr:`table` (the columns of its ``results.csv``), :meth:`to_pandas`,
    :meth:`to_csv`, :attr:`failed`."""

    def __init__(self, output: _native.SweepOutput) -> None:
        self._output = output

    @functools.cached_property
    def table(self) -> dict[str, np.ndarray]:
        """The results table, one numpy array per column of ``results.csv``, in its order: the
        point's ``index`` (int64) and ``hash``, the swept parameters, then the run summary's
        fields flattened. A column of numbers is float64 (NaN where the CSV cell is empty); any
        other is an object array (str, bool, None where the cell is empty)."""
        out: dict[str, np.ndarray] = {}
        for name, kind, data in self._output.table():
            if kind == "i":
                out[name] = np.frombuffer(data, dtype=np.int64)
            elif kind == "f":
                out[name] = np.frombuffer(data, dtype=np.float64)
            else:
                column = np.empty(len(data), dtype=object)
                column[:] = data
                out[name] = column
        return out

    @property
    def parameters(self) -> list[str]:
        """The swept parameters' paths, in plan order."""
        return self._output.parameters

    @property
    def failed(self) -> list[int]:
        """The indices of the points whose run failed (see their ``error`` column)."""
        return self._output.failed

    def to_csv(self, path: Union[str, "os.PathLike[str]", None] = None) -> Optional[str]:
        """The table as the ``results.csv`` text ``tvdsim sweep`` writes (the same bytes);
        written to ``path`` when one is given."""
        return _text_or_file(self._output.csv(), path)

    def to_pandas(self) -> "pandas.DataFrame":
        """The table as a pandas DataFrame, one row per point (needs pandas)."""
        return _pandas().DataFrame(self.table)

    def __len__(self) -> int:
        return len(self.table["index"])

    def __repr__(self) -> str:
        return (
            f"SweepResult(points={len(self)}, parameters={self.parameters!r}, "
            f"failed={len(self.failed)})"
        )
