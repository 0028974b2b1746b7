""":meth:`SweepResult.to_xarray <gripcore.study.SweepResult.to_xarray>`: a sweep's rows
as an :class:`xarray.Dataset` over ``(grid..., run, axis)``.

* **Dimensions.** One per grid field, in the grid's order (its length the number of
  values), then ``run`` (the Monte Carlo runs; length 1 when ``runs`` was None), then
  ``axis`` (``x1`` ... ``y3``) for the per-axis variables. A ``configs=`` sweep has no
  grid: its points are one dimension, ``point``.
* **Coordinates.** A grid field whose values are scalars is its dimension's coordinate
  (``ds.sel({"controller.Kv": 20.0})``). A grid field with a per-axis value (six
  numbers) cannot index its dimension: the dimension is then ``FIELD_index``
  (``0 ... n-1``) and the coordinate ``FIELD`` holds the values over
  ``(FIELD_index, axis)``. A ``configs=`` sweep's fields are coordinates over ``point``
  (and ``axis`` for per-axis ones). ``point`` (the grid point's index, as in
  ``sw.metrics``) is a coordinate over the point dimensions, ``run`` the runs' index,
  ``seed`` (uint64) each row's ``sim.seed`` over ``(grid..., run)``.
* **Variables.** ``diverged`` (bool), ``diverged_t`` (s, NaN when it did not),
  ``diverged_axis`` and ``diverged_quantity`` (text, ``""`` when it did not), then every
  metric by its bare name: scalars over ``(grid..., run)``, per-axis ones over
  ``(grid..., run, axis)``. A boolean metric is bool, or float (1.0 / 0.0, NaN where a
  run diverged) when some run has no value. Rows an interrupted sweep did not run are
  NaN (``""`` for text, ``diverged`` float too). ``config`` holds each point's config as
  TOML text (before its runs' seeds) over the point dimensions.
* **Attributes.** Each variable's ``units`` (``m``, ``s``, ``N``; ``""`` for counts,
  flags and text); the dataset's ``fields`` (the swept fields, comma-separated),
  ``runs`` (0 when None), ``seed`` (the entropy, as text: it may exceed 64 bits),
  ``controller`` and ``mode`` (``"swept"`` when the grid changes them), the provenance
  ``gripcore_version``, ``config_sha256`` (of the first point) and ``created``, and
  ``config`` (the first point's config as TOML).

netCDF: ``ds.to_netcdf(path)`` and ``xarray.open_dataset(path)`` give back the same
values and attributes with an engine that stores uint64 and text (h5netcdf, installed by
``gripcore[xarray]``, or netCDF4); the netCDF3 engine (scipy) cannot hold the uint64 seeds.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from .._axes import AXES, N_AXES
from ..provenance import provenance
from .frames import field_columns

if TYPE_CHECKING:  # pragma: no cover
    import xarray

    from .result import SweepResult

__all__ = ["metric_units", "to_xarray"]

def metric_units() -> dict[str, str]:
    """The unit of each metric the core reports (``""``: a flag), from the core."""
    from .saved import metric_units as units

    return units()


def _point_dims(sw: SweepResult) -> tuple[list[str], dict[str, Any], tuple[int, ...]]:
    """The point dimensions, their coordinates, and their shape."""
    coords: dict[str, Any] = {}
    if sw.grid is None:
        n = len(sw.points)
        cols = list(sw.metrics.columns)
        for f in sw.fields:
            values = [p.get(f) for p in sw.points]
            if field_columns(cols, f) == [f]:
                coords[f] = ("point", _plain(values))
            else:
                coords[f] = (("point", "axis"), _per_axis(values))
        coords["point"] = ("point", np.arange(n))
        return ["point"], coords, (n,)
    dims = []
    for key, values in sw.grid.items():
        if any(isinstance(v, (tuple, list)) for v in values):
            dim = f"{key}_index"
            coords[dim] = (dim, np.arange(len(values)))
            coords[key] = ((dim, "axis"), _per_axis(values))
        else:
            dim = key
            coords[key] = (dim, _plain(values))
        dims.append(dim)
    shape = tuple(len(v) for v in sw.grid.values())
    coords["point"] = (tuple(dims), np.arange(len(sw.points)).reshape(shape))
    return dims, coords, shape


def _plain(values: list[Any]) -> np.ndarray:
    return np.array([str(v) if isinstance(v, str) else v for v in values])


def _per_axis(values: list[Any]) -> np.ndarray:
    """Per-axis values (scalars broadcast) as an ``(n, 6)`` float array; a matrix value
    (six rows) cannot be a coordinate over ``axis``: an error that says so."""
    arrays = [np.asarray(v, dtype=np.float64) for v in values]
    if any(a.ndim > 1 for a in arrays):
        raise ValueError("to_xarray: a swept matrix field (controller.B) has no labelled "
                         "form; use SweepResult.metrics")
    return np.stack([np.broadcast_to(a, (N_AXES,)) for a in arrays])


def _grid(sw: SweepResult, values: np.ndarray, shape: tuple[int, ...], runs: int,
          fill: Any) -> np.ndarray:
    """A column of ``sw.metrics`` (as numpy) laid out over ``shape + (runs,)``; rows that
    are not in the table hold ``fill`` (the column becomes float for a NaN fill)."""
    n = len(sw.points) * runs
    where = sw.metrics["point"].to_numpy(np.int64) * runs + sw.metrics["run"].to_numpy(np.int64)
    complete = len(where) == n and np.array_equal(np.sort(where), np.arange(n))
    if complete and values.dtype != object:
        out = np.empty(n, dtype=values.dtype)
    else:
        dtype = object if isinstance(fill, str) else np.float64
        out = np.full(n, fill, dtype=dtype)
    out[where] = values
    return out.reshape(*shape, runs)


def _metric(col: Any, pd: Any) -> np.ndarray:
    """A metric column as plain numpy values: a boolean one without NA as bool, else
    float with NaN."""
    if pd.api.types.is_bool_dtype(col.dtype) and not col.isna().any():
        return col.to_numpy(dtype=bool)
    return col.astype("Float64").to_numpy(dtype=np.float64, na_value=np.nan)


def to_xarray(sw: SweepResult) -> xarray.Dataset:
    """``sw`` as an :class:`xarray.Dataset` (see the module)."""
    try:
        import xarray as xr
    except ImportError as e:
        raise ImportError("SweepResult.to_xarray needs xarray: pip install 'gripcore[xarray]'") from e
    import pandas as pd

    df = sw.metrics
    runs = sw.runs or 1
    dims, coords, shape = _point_dims(sw)
    row_dims = (*dims, "run")
    coords["run"] = ("run", np.arange(runs))
    coords["axis"] = ("axis", list(AXES))
    coords["seed"] = (row_dims, _seeds(sw, shape, runs), {"units": ""})
    data: dict[str, Any] = {}
    div = df["diverged"].to_numpy(dtype=bool)
    data["diverged"] = (row_dims, _grid(sw, div, shape, runs, np.nan), {"units": ""})
    data["diverged_t"] = (row_dims, _grid(sw, _metric(df["diverged_t"], pd), shape, runs, np.nan),
                          {"units": "s"})
    for name in ("diverged_axis", "diverged_quantity"):
        text = np.array(["" if pd.isna(v) else str(v) for v in df[name]], dtype=object)
        data[name] = (row_dims, _grid(sw, text, shape, runs, "").astype(str), {"units": ""})
    units = metric_units()
    for name, cols in sw._metrics_by_name().items():
        unit = {"units": units.get(name, "")}
        parts = [_grid(sw, _metric(df[c], pd), shape, runs, np.nan) for c in cols]
        if len(cols) == 1:
            data[name] = (row_dims, parts[0], unit)
        else:
            data[name] = ((*row_dims, "axis"), np.stack(parts, axis=-1), unit)
    configs = np.array([p.to_toml() for p in sw.points], dtype=object).astype(str)
    data["config"] = (tuple(dims), configs.reshape(shape), {"units": ""})
    return xr.Dataset(data, coords=coords, attrs=_attrs(sw))


def _seeds(sw: SweepResult, shape: tuple[int, ...], runs: int) -> np.ndarray:
    """Every row's ``sim.seed``: the run's seed (the same at every point), or each
    point's own with ``runs=None``."""
    if sw.runs is None:
        seeds = np.array([[int(p.sim.seed)] for p in sw.points], dtype=np.uint64)
    else:
        from .grid import draw_seeds

        drawn, _ = draw_seeds(runs, sw.seed)
        seeds = np.tile(np.array(drawn, dtype=np.uint64), (len(sw.points), 1))
    return seeds.reshape(*shape, runs)


def _attrs(sw: SweepResult) -> dict[str, Any]:
    first = sw.points[0]

    def common(path: str) -> str:
        vals = {str(p.get(path)) for p in sw.points}
        return vals.pop() if len(vals) == 1 else "swept"

    return {
        **{k: "" if v is None else str(v) for k, v in provenance(first).items()},
        "fields": ", ".join(sw.fields),
        "runs": int(sw.runs or 0),
        "seed": "" if sw.seed is None else str(sw.seed),
        "controller": common("controller.kind"),
        "mode": common("sim.mode"),
        "config": first.to_toml(),
    }
