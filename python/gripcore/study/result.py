""":class:`SweepResult`: the rows of a :func:`~gripcore.study.sweep`."""

from __future__ import annotations

import html
import os
from dataclasses import dataclass
from dataclasses import field as dataclass_field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from .._axes import AXES, axis_index
from ..config import Config
from .frames import RUN_COLUMNS, SWEEP_EXTRA, field_columns, summarize

if TYPE_CHECKING:  # pragma: no cover
    import pandas
    import xarray

    from ..result import Result

__all__ = ["SweepResult"]


@dataclass
class SweepResult:
    """The rows of a :func:`~gripcore.study.sweep`.

    Attributes:
        metrics: DataFrame, one row per run, in the documented order (see
            :mod:`gripcore.study`): ``point`` (grid point index), the swept fields (dotted
            names: a scalar value as one column, a per-axis value as one float column per
            axis, ``controller.Kv_x1 ... controller.Kv_y3``), ``run`` (Monte Carlo index),
            ``seed`` (its ``sim.seed``), ``diverged``, ``diverged_t`` (s),
            ``diverged_axis`` (``"x1"`` ... ``"y3"``), ``diverged_quantity``, then every
            metric: scalars as one column, per-axis metrics as ``name_x1 ... name_y3``. A
            diverged row's metrics are NaN (NA for boolean ones). :meth:`metric`,
            :meth:`field` and :meth:`axis_metrics` select by name and axis.
        results: the :class:`~gripcore.result.Result` of every row (the partial one for a
            diverged row) when ``keep_results=True``, else None.
        fields: the swept fields.
        points: the Config of every grid point (before its runs' seeds).
        runs: Monte Carlo runs per point (None: one run with each point's own seed).
        seed: the entropy the seeds came from (reproduces the sweep even when ``seed``
            was None), or None when ``runs`` was None.
        warnings: the distinct warnings the runs gave.
        grid: the grid's values by field, whose cartesian product the points are (the
            dimensions of :meth:`to_xarray`); None for a ``configs=`` sweep.
        samples: every row's sampled values (``sweep(..., sample=...)``), ``{field:
            value}`` per row in row order, or None. Their columns follow the grid's.
        provenance: for a sweep read by :func:`gripcore.load_sweep`, what its file
            recorded (``gripcore_version``, ``config_sha256``, ``created``); else None.
    """

    metrics: pandas.DataFrame
    results: list[Result] | None
    fields: tuple[str, ...]
    points: list[Config]
    runs: int | None = None
    seed: Any = None
    warnings: tuple[str, ...] = dataclass_field(default_factory=tuple)
    grid: dict[str, list[Any]] | None = None
    samples: list[dict[str, Any]] | None = None
    provenance: dict[str, Any] | None = None

    @property
    def sampled(self) -> tuple[str, ...]:
        """The sampled fields (``sweep(..., sample=...)``), in the spec's order."""
        return tuple(self.samples[0]) if self.samples else ()

    def __len__(self) -> int:
        return len(self.metrics)

    @property
    def n_diverged(self) -> int:
        """Number of rows whose run diverged."""
        return int(self.metrics["diverged"].sum())

    def config(self, row: int) -> Config:
        """The exact Config of row ``row`` (its point with its ``sim.seed``):
        ``gripcore.simulate(sw.config(i))`` reproduces that row."""
        r = self.metrics.iloc[row]
        cfg = self.points[int(r["point"])]
        if self.runs is None:
            return cfg
        drawn = self.samples[int(r["point"]) * self.runs + int(r["run"])] if self.samples else {}
        return cfg.replace_many({"sim.seed": int(r["seed"]), **drawn})

    def metric_names(self) -> list[str]:
        """The metric columns of :attr:`metrics`."""
        cols = list(self.metrics.columns)
        named = (*self.fields, *self.sampled)
        fixed = {"point", *RUN_COLUMNS, *(c for f in named for c in field_columns(cols, f))}
        return [c for c in cols if c not in fixed]

    def _metrics_by_name(self) -> dict[str, list[str]]:
        """metric name -> its columns (one, or ``name_x1 ... name_y3``)."""
        names = self.metric_names()
        present = set(names)
        out: dict[str, list[str]] = {}
        for c in names:
            base, _, axis = c.rpartition("_")
            if axis in AXES and all(f"{base}_{a}" in present for a in AXES):
                out.setdefault(base, [f"{base}_{a}" for a in AXES])
            else:
                out[c] = [c]
        return out

    def metric(self, name: str, axis: str | None = None) -> Any:
        """Metric ``name`` by name, no regex over the columns: a scalar metric's Series;
        a per-axis metric's DataFrame with one column per axis (``x1`` ... ``y3``), or
        with ``axis="x1"`` that axis's Series (column ``name_x1``).
        ``sw.metric("settling_time")``, ``sw.metric("final_force_error", axis="y2")``."""
        by_name = self._metrics_by_name()
        if name not in by_name:
            raise KeyError(f"no metric {name!r}: the metrics are {', '.join(by_name)}")
        cols = by_name[name]
        if len(cols) == 1:
            if axis is not None:
                raise ValueError(f"{name!r} is a scalar metric: it has no axis {axis!r}")
            return self.metrics[cols[0]]
        if axis is not None:
            return self.metrics[cols[axis_index(axis)]]
        return self.metrics[cols].set_axis(list(AXES), axis=1)

    def axis_metrics(self, axis: str) -> pandas.DataFrame:
        """The per-axis metrics of axis ``axis`` (``"x1"`` ... ``"y3"``), one row per run,
        columns the metrics' bare names (``final_force_error``, ``contact_made``, ...)."""
        i = axis_index(axis)
        per = {k: v[i] for k, v in self._metrics_by_name().items() if len(v) > 1}
        return self.metrics[list(per.values())].set_axis(list(per), axis=1)

    def field(self, name: str, axis: str | None = None) -> Any:
        """Swept field ``name`` in every row: a Series when it is one column (a scalar
        value; with ``axis=`` too, since a scalar holds for every axis); a per-axis value
        as a DataFrame with one column per axis (``x1`` ... ``y3``), or with ``axis="x1"``
        that axis's Series (column ``name_x1``)."""
        if name not in self.fields:
            raise KeyError(f"{name!r} is not swept: the swept fields are "
                           f"{', '.join(self.fields) or 'none'}")
        cols = field_columns(list(self.metrics.columns), name)
        pre = len(name) + 1
        if cols == [name]:
            if axis is not None:
                axis_index(axis)
            return self.metrics[name]
        if axis is None:
            return self.metrics[cols].set_axis([c[pre:] for c in cols], axis=1)
        mine = [c for c in cols if c[pre:].partition("_")[0] == AXES[axis_index(axis)]]
        if len(mine) == 1:
            return self.metrics[mine[0]]
        return self.metrics[mine].set_axis([c[pre:].partition("_")[2] for c in mine], axis=1)

    def to_xarray(self) -> xarray.Dataset:
        """The rows as an :class:`xarray.Dataset` (``pip install 'gripcore[xarray]'``):
        dimensions ``(grid..., run, axis)``, one per grid field in the grid's order (the
        values as its coordinate), then the Monte Carlo ``run`` and the ``axis`` of the
        per-axis metrics; see :func:`gripcore.study.labelled.to_xarray` for the variables,
        units and attributes. ``ds.to_netcdf(path)`` round-trips it (the extra installs
        the h5netcdf engine)."""
        from .labelled import to_xarray

        return to_xarray(self)

    def summary(self, agg: str = "mean") -> pandas.DataFrame:
        """One row per grid point: ``point``, the swept fields, ``runs``, ``diverged``
        (count), then each metric aggregated by ``agg`` (a pandas aggregation name) over
        the point's runs that did not diverge. Per-axis metrics are reduced first:
        boolean ones to ``name_count`` (axes where true, of 6), numeric ones to
        ``name_maxabs`` (the largest magnitude over the axes)."""
        return summarize(self.metrics, len(self.points), self.fields, self.metric_names(), agg)

    def to_csv(self, path: str | os.PathLike[str], **kwargs: Any) -> Path:
        """Write :attr:`metrics` as CSV (no index), atomically (a temporary file renamed
        over ``path``: a failed write leaves the old file), and the sweep's metadata
        (provenance, points, units: :mod:`gripcore.study.saved`) in the sidecar
        ``PATH.meta.json``; :func:`gripcore.load_sweep` reads both. Returns the path."""
        from .saved import write_csv

        return write_csv(self, path, **kwargs)

    def to_parquet(self, path: str | os.PathLike[str], **kwargs: Any) -> Path:
        """Write :attr:`metrics` as Parquet (needs pyarrow), atomically, with the sweep's
        metadata (provenance, points, units) in the file's schema metadata;
        ``pandas.read_parquet`` reads the rows back equal, :func:`gripcore.load_sweep`
        the whole sweep. Returns the path."""
        try:
            import pyarrow  # noqa: F401
        except ImportError as e:
            raise ImportError(f"SweepResult.to_parquet needs pyarrow: {SWEEP_EXTRA}") from e
        from .saved import write_parquet

        return write_parquet(self, path, **kwargs)

    def save(self, path: str | os.PathLike[str]) -> Path:
        """Write :attr:`metrics` by extension: ``.csv`` or ``.parquet`` / ``.pq``."""
        suffix = Path(path).suffix.lower()
        if suffix == ".csv":
            return self.to_csv(path)
        if suffix in (".parquet", ".pq"):
            return self.to_parquet(path)
        raise ValueError(f"cannot write {str(path)!r}: the name must end in .csv or .parquet")

    def _repr_html_(self) -> str:
        """Jupyter's view: the one-line summary, then :attr:`metrics` as pandas shows it
        (long tables truncated by ``pandas.options.display``)."""
        table = getattr(self.metrics, "_repr_html_", None)
        body = table() if table is not None else html.escape(str(self.metrics))
        warn = "".join(
            f"<p style='color:#a60'>warning: {html.escape(w)}</p>" for w in self.warnings
        )
        return (
            f"<div class='gripcore-sweep'><p><b>{html.escape(repr(self))}</b></p>"
            f"{warn}{body}</div>"
        )

    def __repr__(self) -> str:
        runs = "" if self.runs is None else f" x {self.runs} runs"
        fields = ", ".join(self.fields) or "no fields"
        return (
            f"<SweepResult {len(self.points)} points ({fields}){runs}: "
            f"{len(self)} rows, {self.n_diverged} diverged>"
        )
