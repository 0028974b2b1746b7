"""Reading a saved sweep back (:func:`load_sweep`): the rows and the metadata that
:mod:`gripcore.study.saved` wrote beside them."""

from __future__ import annotations

import os
from pathlib import Path

from ..config import Config
from .result import SweepResult
from .saved import _read

__all__ = ["load_sweep"]


def load_sweep(path: str | os.PathLike[str]) -> SweepResult:
    """Read a sweep written by ``SweepResult.to_csv`` / ``to_parquet`` (or ``sweep(...,
    out=)``, ``gripcore sweep --out``) back as a :class:`~gripcore.study.SweepResult`:
    its rows, points, fields, grid, runs, seed and warnings, with the file's provenance in
    ``sw.provenance``. ``sw.config(i)`` re-runs row ``i``. A file without metadata (a CSV
    without its sidecar) gives the rows with no points.

    Raises:
        FileNotFoundError: no such file.
        ValueError: a suffix other than ``.csv`` / ``.parquet`` / ``.pq``.
    """
    p = Path(path)
    if not p.exists():
        raise FileNotFoundError(f"no sweep file {str(p)!r}")
    df, meta = _read(p)
    if meta is None:
        return SweepResult(metrics=df, results=None, fields=(), points=[])
    grid = meta.get("grid")
    return SweepResult(
        metrics=df, results=None, fields=tuple(meta.get("fields") or ()),
        points=[Config.from_toml_str(t) for t in meta.get("points") or ()],
        runs=meta.get("runs"), seed=meta.get("seed"),
        warnings=tuple(meta.get("warnings") or ()),
        grid=None if grid is None else {str(k): list(v) for k, v in grid.items()},
        samples=meta.get("samples"),
        provenance={k: meta.get(k) for k in ("gripcore_version", "config_sha256", "created")},
    )
