""":class:`SweepResult`: the rows of a :func:`~gripcore.study.sweep`."""

from __future__ import annotations

import html
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from .._atomic import atomic_path
from ..config import Config
from .frames import RUN_COLUMNS, SWEEP_EXTRA, summarize

if TYPE_CHECKING:  # pragma: no cover
    import pandas

    from ..result import Result

__all__ = ["SweepResult"]


@dataclass
class SweepResult:
    """The rows of a :func:`~gripcore.study.sweep`.

    Attributes:
        metrics: DataFrame, one row per run, in the documented order (see
            :mod:`gripcore.study`): ``point`` (grid point index), the swept fields (dotted
            names), ``run`` (Monte Carlo index), ``seed`` (its ``sim.seed``), ``diverged``,
            ``diverged_t`` (s), ``diverged_axis`` (``"x1"`` ... ``"y3"``),
            ``diverged_quantity``, then every metric: scalars as one column, per-axis
            metrics as ``name_x1 ... name_y3``. A diverged row's metrics are NaN (NA for
            boolean ones).
        results: the :class:`~gripcore.result.Result` of every row (the partial one for a
            diverged row) when ``keep_results=True``, else None.
        fields: the swept fields.
        points: the Config of every grid point (before its runs' seeds).
        runs: Monte Carlo runs per point (None: one run with each point's own seed).
        seed: the entropy the seeds came from (reproduces the sweep even when ``seed``
            was None), or None when ``runs`` was None.
        warnings: the distinct warnings the runs gave.
    """

    metrics: pandas.DataFrame
    results: list[Result] | None
    fields: tuple[str, ...]
    points: list[Config]
    runs: int | None = None
    seed: Any = None
    warnings: tuple[str, ...] = field(default_factory=tuple)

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
        return cfg if self.runs is None else cfg.replace("sim.seed", int(r["seed"]))

    def metric_names(self) -> list[str]:
        """The metric columns of :attr:`metrics`."""
        fixed = {"point", *self.fields, *RUN_COLUMNS}
        return [c for c in self.metrics.columns if c not in fixed]

    def summary(self, agg: str = "mean") -> pandas.DataFrame:
        """One row per grid point: ``point``, the swept fields, ``runs``, ``diverged``
        (count), then each metric aggregated by ``agg`` (a pandas aggregation name) over
        the point's runs that did not diverge. Per-axis metrics are reduced first:
        boolean ones to ``name_count`` (axes where true, of 6), numeric ones to
        ``name_maxabs`` (the largest magnitude over the axes)."""
        return summarize(self.metrics, len(self.points), self.fields, self.metric_names(), agg)

    def to_csv(self, path: str | os.PathLike[str], **kwargs: Any) -> Path:
        """Write :attr:`metrics` as CSV (no index), atomically (a temporary file renamed
        over ``path``: a failed write leaves the old file); returns the path."""
        path = Path(path)
        with atomic_path(path) as tmp:
            self.metrics.to_csv(tmp, index=False, **kwargs)
        return path

    def to_parquet(self, path: str | os.PathLike[str], **kwargs: Any) -> Path:
        """Write :attr:`metrics` as Parquet (needs pyarrow), atomically;
        ``pandas.read_parquet`` reads it back equal. Returns the path."""
        try:
            import pyarrow  # noqa: F401
        except ImportError as e:
            raise ImportError(f"SweepResult.to_parquet needs pyarrow: {SWEEP_EXTRA}") from e
        path = Path(path)
        with atomic_path(path) as tmp:
            self.metrics.to_parquet(tmp, index=False, **kwargs)
        return path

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
