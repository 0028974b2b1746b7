"""A sweep's rows as pandas DataFrames: one row per run, and the per-point summary."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Mapping, Sequence

import numpy as np

from .._axes import AXES, N_AXES, axis_name
from ..config import Config
from .grid import column_value

if TYPE_CHECKING:  # pragma: no cover
    import pandas

__all__ = ["RUN_COLUMNS", "SWEEP_EXTRA", "frame", "pandas_module", "summarize"]

SWEEP_EXTRA = "pip install 'gripcore[sweep]'"

RUN_COLUMNS: tuple[str, ...] = (
    "run",
    "seed",
    "diverged",
    "diverged_t",
    "diverged_axis",
    "diverged_quantity",
)
"""Columns every sweep DataFrame has, after the swept fields (in this order)."""


def pandas_module() -> Any:
    """``pandas``, or an ImportError that names the extra to install."""
    try:
        import pandas as pd
    except ImportError as e:
        raise ImportError(f"gripcore.sweep needs pandas: {SWEEP_EXTRA}") from e
    return pd


def _metric_columns(records: Sequence[Mapping[str, Any]]) -> dict[str, tuple[str, bool]]:
    """metric name -> (kind "scalar" | "axis", boolean?) in order of first appearance."""
    kinds: dict[str, tuple[str, bool]] = {}
    for rec in records:
        for name, v in (rec["metrics"] or {}).items():
            if name in kinds:
                continue
            arr = np.asarray(v)
            kind = "axis" if arr.ndim == 1 and arr.shape[0] == N_AXES else "scalar"
            kinds[name] = (kind, arr.dtype == np.bool_)
    return kinds


def frame(
    points: Sequence[Config],
    fields: Sequence[str],
    runs: int | None,
    seeds: Sequence[int] | None,
    records: Sequence[Mapping[str, Any]],
    rows: Sequence[int] | None = None,
) -> pandas.DataFrame:
    """One row per record: ``point``, the swept fields, :data:`RUN_COLUMNS`, then every
    metric (per-axis ones as ``name_x1`` ... ``name_y3``; NaN or NA where diverged).
    ``rows``: the sweep's row index of each record (default ``0..n-1``), for a part of
    a sweep (a finished batch, the rows done before an interruption)."""
    pd = pandas_module()
    per = 1 if runs is None else runs
    n = len(records)
    row_idx = np.arange(n) if rows is None else np.asarray(rows, dtype=np.int64)
    point_idx = row_idx // per
    cols: dict[str, Any] = {"point": point_idx}
    for f in fields:
        vals = [column_value(points[int(p)].get(f)) for p in point_idx]
        if any(isinstance(v, list) for v in vals):  # a per-axis field: lists throughout
            vals = [v if isinstance(v, list) else [v] * N_AXES for v in vals]
            cols[f] = pd.Series(vals, dtype=object)
        else:
            cols[f] = vals
    cols["run"] = row_idx % per
    if seeds is None:
        cols["seed"] = np.array([points[int(p)].sim.seed for p in point_idx], dtype=np.uint64)
    else:
        cols["seed"] = np.array([seeds[int(i) % per] for i in row_idx], dtype=np.uint64)
    divs = [rec["divergence"] for rec in records]
    cols["diverged"] = np.array([d is not None for d in divs], dtype=bool)
    cols["diverged_t"] = np.array([np.nan if d is None else d["t"] for d in divs], dtype=float)
    # Text columns: pandas' own inference (str in pandas 3), so Parquet round-trips them.
    axes = [None if d is None else axis_name(int(d["axis"])) for d in divs]
    cols["diverged_axis"] = pd.Series(axes)
    cols["diverged_quantity"] = pd.Series([None if d is None else str(d["quantity"]) for d in divs])
    for name, (kind, is_bool) in _metric_columns(records).items():
        width = N_AXES if kind == "axis" else 1
        data = np.full((n, width), np.nan)
        present = np.zeros(n, dtype=bool)
        for i, rec in enumerate(records):
            m = rec["metrics"]
            if m is not None and name in m and rec["divergence"] is None:
                data[i] = np.asarray(m[name], dtype=np.float64).reshape(width)
                present[i] = True
        names = [name] if kind == "scalar" else [f"{name}_{ax}" for ax in AXES]
        for j, col in enumerate(names):
            if is_bool:
                arr = pd.array(data[:, j].astype(bool), dtype="boolean")
                arr[~present] = pd.NA
                cols[col] = arr
            else:
                cols[col] = data[:, j]
    return pd.DataFrame(cols)


def _axis_base(column: str) -> str | None:
    """``"contact_made"`` for ``"contact_made_x1"``; None for a column without an axis suffix."""
    base, _, axis = column.rpartition("_")
    return base if base and axis in AXES else None


def summarize(
    df: pandas.DataFrame,
    n_points: int,
    fields: Sequence[str],
    metric_names: Sequence[str],
    agg: str,
) -> pandas.DataFrame:
    """One row per grid point (see :meth:`SweepResult.summary
    <gripcore.study.SweepResult.summary>`)."""
    pd = pandas_module()
    cols: dict[str, Any] = {}
    done: set[str] = set()
    for c in metric_names:
        base = _axis_base(c)
        axis_cols = [f"{base}_{ax}" for ax in AXES] if base else []
        if base and all(a in df.columns for a in axis_cols):
            if base in done:
                continue
            done.add(base)
            block = df[axis_cols]
            if all(pd.api.types.is_bool_dtype(df[a]) for a in axis_cols):
                cols[f"{base}_count"] = block.astype("float64").sum(axis=1, min_count=N_AXES)
            else:
                cols[f"{base}_maxabs"] = block.abs().max(axis=1, skipna=False)
        else:
            col = df[c]
            cols[c] = col.astype("float64") if pd.api.types.is_bool_dtype(col) else col
    reduced = pd.DataFrame(cols, index=df.index)
    ok = ~df["diverged"].to_numpy(dtype=bool)
    groups = df["point"]
    agg_metrics = reduced[ok].groupby(groups[ok]).agg(agg)
    out = pd.DataFrame({"point": np.arange(n_points)})
    first = df.groupby("point", sort=True).head(1).set_index("point")
    for f in fields:
        out[f] = first[f].reindex(out["point"]).to_numpy()
    out["runs"] = df.groupby("point").size().reindex(out["point"]).to_numpy()
    out["diverged"] = df.groupby("point")["diverged"].sum().reindex(out["point"]).to_numpy()
    agg_metrics = agg_metrics.reindex(out["point"])
    for c in agg_metrics.columns:
        out[c] = agg_metrics[c].to_numpy()
    return out
