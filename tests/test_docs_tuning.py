"""The examples of docs/tuning.md run as they stand (each python block, in order, in a
temporary directory), and what they assert holds."""

from __future__ import annotations

import re
import warnings
from pathlib import Path

import pytest

import gripcore

pytest.importorskip("optuna")
pytest.importorskip("gymnasium")
pytest.importorskip("pandas")

PAGE = Path(__file__).resolve().parent.parent / "docs" / "tuning.md"


def blocks():
    if not PAGE.exists():  # pragma: no cover - an sdist without the docs
        return []
    return re.findall(r"```python\n(.*?)```", PAGE.read_text(encoding="utf-8"), flags=re.S)


@pytest.mark.parametrize("i", range(len(blocks())))
def test_example_runs(i, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", gripcore.GripcoreWarning)
        exec(compile(blocks()[i], f"{PAGE.name} block {i}", "exec"), {})
    assert capsys.readouterr().out  # every example prints what it found
