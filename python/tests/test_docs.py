"""docs/python.md's scripting-API examples run as they are, from the repository's root."""

from __future__ import annotations

import contextlib
import io
import re
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
DOC = REPO / "docs" / "python.md"
START = "<!-- scripting-api examples:"
END = "<!-- end of the scripting-api examples -->"


def examples() -> list[str]:
    text = DOC.read_text()
    part = text[text.index(START) : text.index(END)]
    return re.findall(r"```python\n(.*?)```", part, flags=re.S)


def test_the_doc_has_examples():
    assert len(examples()) >= 6


@pytest.mark.parametrize("k", range(len(examples())))
def test_an_example_runs(k, monkeypatch):
    if "to_pandas" in examples()[k]:
        pytest.importorskip("pandas")
    monkeypatch.chdir(REPO)
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(examples()[k], f"docs/python.md example {k}", "exec"), {})
    assert out.getvalue(), "an example prints what it shows"
