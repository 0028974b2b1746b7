"""A sweep's rows as pandas DataFrames: one row per run, and the per-point summary."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Mapping, Sequence

import numpy as np

from .._axes import AXES, N_AXES, axis_name
from ..config import Config
from .grid import column_value

if TYPE_CHECKING:  # pragma: no cover
    import pandas

__all__ = [
    "RUN_COLUMNS",
    "SWEEP_EXTRA",
    "field_columns",
    "field_shapes",
    "field_value",
    "frame",
    "pandas_module",
    "summarize",
]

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


def field_shapes(points: Sequence[Config], fields: Sequence[str]) -> dict[str, tuple[int, ...]]:
    """Each swept field's shape over the whole sweep: ``()`` when it is a scalar at every
    point, ``(6,)`` when some point gives six per-axis values, ``(6, 24)`` for a matrix.
    Computed once per sweep, so that every part of it (a streamed batch) has the whole
    sweep's columns."""
    out: dict[str, tuple[int, ...]] = {}
    for f in fields:
        shapes = [np.shape(v) for v in (column_value(p.get(f)) for p in points)
                  if isinstance(v, list)]
        out[f] = max(shapes, key=len) if shapes else ()
    return out


def _field_cols(field: str, shape: tuple[int, ...], vals: Sequence[Any]) -> dict[str, Any]:
    """The columns of a swept field of ``shape`` (:func:`field_shapes`): one for a
    scalar; else one float column per axis (``field_x1`` ... ``field_y3``; a matrix
    field ``field_x1_0`` ..., its row's axis, then the column index), scalars broadcast."""
    vals = [column_value(v) for v in vals]
    if not shape:
        return {field: vals}
    data = np.empty((len(vals), int(np.prod(shape))))
    for i, v in enumerate(vals):
        data[i] = np.broadcast_to(np.asarray(v, dtype=np.float64), shape).ravel()
    names = _axis_names(field, shape)
    return {name: data[:, j] for j, name in enumerate(names)}


def _axis_names(field: str, shape: tuple[int, ...]) -> list[str]:
    if len(shape) == 1:
        return [f"{field}_{ax}" for ax in AXES[: shape[0]]]
    return [f"{field}_{ax}_{j}" for ax in AXES[: shape[0]] for j in range(shape[1])]


def _is_axis_suffix(rest: str) -> bool:
    axis, _, col = rest.partition("_")
    return axis in AXES and (not col or col.isdigit())


def field_columns(columns: Sequence[str], field: str) -> list[str]:
    """The columns that hold swept field ``field`` in a sweep's table: ``[field]`` for a
    scalar value, ``field_x1`` ... ``field_y3`` for a per-axis one (``field_x1_0`` ...
    for a matrix)."""
    if field in columns:
        return [field]
    pre = f"{field}_"
    return [c for c in columns if c.startswith(pre) and _is_axis_suffix(c[len(pre):])]


def field_value(row: Mapping[str, Any], field: str, columns: Sequence[str]) -> Any:
    """A swept field's value in one row (a dict or Series): the scalar, or for a
    per-axis field the list of its six values (a matrix: six lists)."""
    cols = field_columns(columns, field)
    if cols == [field]:
        return row[field]
    vals = [float(row[c]) for c in cols]
    if cols and "_" in cols[0][len(field) + 1:]:  # a matrix: field_x1_0 ...
        width = len(vals) // N_AXES
        return [vals[i * width:(i + 1) * width] for i in range(N_AXES)]
    return vals


def frame(
    points: Sequence[Config],
    fields: Sequence[str],
    runs: int | None,
    seeds: Sequence[int] | None,
    records: Sequence[Mapping[str, Any]],
    rows: Sequence[int] | None = None,
    shapes: Mapping[str, tuple[int, ...]] | None = None,
    samples: Sequence[Mapping[str, Any]] | None = None,
) -> pandas.DataFrame:
    """One row per record: ``point``, the swept fields (a per-axis value as one column
    per axis, :func:`field_columns`), :data:`RUN_COLUMNS`, then every metric (per-axis
    ones as ``name_x1`` ... ``name_y3``; NaN or NA where diverged).
    ``rows``: the sweep's row index of each record (default ``0..n-1``), for a part of
    a sweep (a finished batch, the rows done before an interruption). ``shapes``: the
    fields' :func:`field_shapes` (computed from ``points`` when not given). ``samples``:
    every row's sampled values (the sweep's, in row order), as columns after the grid's."""
    pd = pandas_module()
    per = 1 if runs is None else runs
    n = len(records)
    row_idx = np.arange(n) if rows is None else np.asarray(rows, dtype=np.int64)
    point_idx = row_idx // per
    cols: dict[str, Any] = {"point": point_idx}
    shapes = field_shapes(points, fields) if shapes is None else shapes
    for f in fields:
        cols.update(_field_cols(f, shapes[f], [points[int(p)].get(f) for p in point_idx]))
    if samples:
        for f in samples[0]:
            shape = (N_AXES,) if any(isinstance(s[f], list) for s in samples) else ()
            cols.update(_field_cols(f, shape, [samples[int(i)][f] for i in row_idx]))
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
        for c in field_columns(list(df.columns), f):
            out[c] = first[c].reindex(out["point"]).to_numpy()
    out["runs"] = df.groupby("point").size().reindex(out["point"]).to_numpy()
    out["diverged"] = df.groupby("point")["diverged"].sum().reindex(out["point"]).to_numpy()
    agg_metrics = agg_metrics.reindex(out["point"])
    for c in agg_metrics.columns:
        out[c] = agg_metrics[c].to_numpy()
    return out
