"""Aligned text tables: a run's metrics, a sweep's summary."""

from __future__ import annotations

import csv
import io
import math
from typing import Any, Sequence

from .._axes import AXES
from ._common import UsageError

__all__ = ["LAWS_WITH_NN", "format_metrics", "format_sweep", "metric_specs", "metrics_csv",
           "shown_metrics", "sweep_metric_names", "sweep_table"]

LAWS_WITH_NN: tuple[str, ...] = ("critic",)
"""The controller kinds that have an NN: only their tables show the NN-only metrics."""


def metric_specs() -> dict[str, dict[str, Any]]:
    """Each metric's entry of the core's ``metrics_schema()`` (name, unit, per_axis,
    nn_only, description), by name."""
    from .. import _core

    return {m["name"]: m for m in _core.metrics_schema()}


def shown_metrics(metrics: dict[str, Any], kind: str | None) -> dict[str, Any]:
    """The metrics a table for people shows: all but the NN-only ones (``rms_nn_error``)
    for a law without an NN, where they measure nothing."""
    if kind is None or kind in LAWS_WITH_NN:
        return dict(metrics)
    specs = metric_specs()
    return {k: v for k, v in metrics.items() if not specs.get(k, {}).get("nn_only", False)}


def _unit(name: str) -> str:
    """A metric's unit as a table shows it (``-`` for a flag or an unknown name)."""
    return metric_specs().get(name, {}).get("unit") or "-"


def _fmt(v: Any) -> str:
    if type(v).__name__ in ("bool", "bool_"):
        return "yes" if v else "no"
    v = float(v)
    if math.isnan(v):
        return "nan"
    if math.isinf(v):
        return "inf" if v > 0 else "-inf"
    return f"{v:.4g}"


def format_metrics(metrics: dict[str, Any], kind: str | None = None) -> str:
    """The metrics as an aligned text table: each metric's unit (from the core), scalars
    in column ``all``, per-axis metrics one column per axis. With the controller ``kind``,
    the NN-only metrics of a law without an NN are left out (:func:`shown_metrics`)."""
    header = ["metric", "unit", "all", *AXES]
    rows = []
    for name, value in shown_metrics(metrics, kind).items():
        if getattr(value, "ndim", 0) == 1 and len(value) == len(AXES):
            rows.append([name, _unit(name), "", *(_fmt(x) for x in value)])
        else:
            rows.append([name, _unit(name), _fmt(value), *([""] * len(AXES))])
    widths = [max(len(r[c]) for r in [header, *rows]) for c in range(len(header))]
    lines = []
    for r in [header, *rows]:
        cells = [r[c].ljust(widths[c]) for c in (0, 1)] + [r[c].rjust(widths[c])
                                                         for c in range(2, len(r))]
        lines.append("  ".join(cells).rstrip())
    lines.insert(1, "-" * len(lines[0]))
    return "\n".join(lines)


def _csv_value(v: Any) -> str:
    if type(v).__name__ in ("bool", "bool_"):
        return "true" if v else "false"
    return repr(float(v))


def metrics_csv(metrics: dict[str, Any]) -> str:
    """The metrics as CSV, one row per metric: ``metric,all,x1,...,y3`` (a scalar in
    ``all``, a per-axis metric in the axis columns), full precision."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["metric", "all", *AXES])
    for name, value in metrics.items():
        if getattr(value, "ndim", 0) == 1 and len(value) == len(AXES):
            w.writerow([name, "", *(_csv_value(x) for x in value)])
        else:
            w.writerow([name, _csv_value(value), *([""] * len(AXES))])
    return buf.getvalue()


def sweep_metric_names(summary_columns: Sequence[str], fields: Sequence[str]) -> list[str]:
    """The metric names behind a sweep summary's columns (``NAME_count`` and
    ``NAME_maxabs`` as ``NAME``)."""
    from ..study.frames import field_columns

    cols = list(summary_columns)
    fixed = {"point", "runs", "diverged", *(c for f in fields for c in field_columns(cols, f))}
    names = [c.rsplit("_", 1)[0] if c.endswith(("_count", "_maxabs")) else c
             for c in summary_columns if c not in fixed]
    return list(dict.fromkeys(names))


DEFAULT_SWEEP_ORDER: tuple[str, ...] = (
    "rms_tracking_error", "final_force_error", "force_overshoot", "contact_made",
    "max_tracking_error", "max_penetration",
)
"""The metrics a sweep's default table shows first, so that the force metrics fit an
80-column terminal; the others follow in the core's order."""


def _metric_of(column: str) -> str:
    """The metric behind a summary column (``NAME_count`` / ``NAME_maxabs`` -> ``NAME``)."""
    return column.rsplit("_", 1)[0] if column.endswith(("_count", "_maxabs")) else column


def _rank(name: str) -> int:
    return DEFAULT_SWEEP_ORDER.index(name) if name in DEFAULT_SWEEP_ORDER else len(DEFAULT_SWEEP_ORDER)


def _with_unit(column: str) -> str:
    """A summary column's header with its unit: ``rms_tracking_error [m]``; a count of
    axes (``contact_made_count``) has none."""
    unit = metric_specs().get(_metric_of(column), {}).get("unit", "")
    return column if not unit or column.endswith("_count") else f"{column} [{unit}]"


def _fmt_cell(v: Any) -> str:
    if isinstance(v, str):
        return v
    if v is None:
        return ""
    if getattr(v, "ndim", 0) == 1 or isinstance(v, (list, tuple)):
        return "[" + ",".join(_fmt(x) for x in v) + "]"
    try:
        return _fmt(v)
    except (TypeError, ValueError):
        return str(v)


def format_sweep(sw: Any, metrics: Sequence[str] | None = None, width: int | None = None) -> str:
    """A sweep's summary as an aligned text table (see :func:`sweep_table`)."""
    return sweep_table(sw, metrics, width)[0]


def sweep_table(sw: Any, metrics: Sequence[str] | None = None,
                width: int | None = None) -> tuple[str, list[str]]:
    """A sweep's :meth:`~gripcore.study.SweepResult.summary` as an aligned text table, one
    line per grid point: the swept fields, ``runs`` (when more than one), ``diverged``,
    then the metrics (mean over the point's runs that did not diverge; per-axis metrics
    as ``name_count``, axes where true, or ``name_maxabs``, the largest magnitude).
    ``metrics``: the metric names to show (default: all that fit). ``width``: when
    ``metrics`` is not given, the metric columns are taken in order while the table stays
    within ``width`` characters (at least one is shown). Returns the table and the
    summary columns left out."""
    from ..study.frames import field_columns, field_value

    summary = sw.summary()
    fields = list(sw.fields)
    scols = list(summary.columns)
    fixed = {"point", "runs", "diverged", *(c for f in fields for c in field_columns(scols, f))}
    metric_cols = [c for c in summary.columns if c not in fixed]
    kinds = {str(p.get("controller.kind")) for p in sw.points}
    if not metrics:  # by default: the force metrics early, no NN metric for laws without one
        specs = metric_specs()
        if kinds and not kinds & set(LAWS_WITH_NN):
            metric_cols = [c for c in metric_cols
                           if not specs.get(_metric_of(c), {}).get("nn_only", False)]
        metric_cols = sorted(metric_cols, key=lambda c: _rank(_metric_of(c)))
    if metrics:
        chosen = []
        for name in metrics:
            hits = [c for c in metric_cols if c == name or c in (f"{name}_count", f"{name}_maxabs")]
            if not hits:
                names = sweep_metric_names(metric_cols, fields)
                raise UsageError(f"--metrics: no metric {name!r}; metrics are {', '.join(names)}")
            chosen += hits
        metric_cols = chosen
    many = (sw.runs or 1) > 1
    header = [*(fields or ["point"]), *(["runs"] if many else []), "diverged",
              *(_with_unit(c) for c in metric_cols)]
    rows = []
    first = sw.metrics.groupby("point").head(1).set_index("point")
    for _, r in summary.iterrows():
        cells = ([_fmt_cell(field_value(r, f, scols)) for f in fields] if fields
                 else [str(int(r["point"]))])
        if many:
            cells.append(str(int(r["runs"])))
            cells.append(str(int(r["diverged"])))
        elif int(r["diverged"]):
            d = first.loc[int(r["point"])]
            cells.append(f"at {_fmt(d['diverged_t'])} s, {d['diverged_axis']}")
        else:
            cells.append("no")
        for c in metric_cols:
            v = r[c]
            cells.append("-" if int(r["diverged"]) == int(r["runs"]) else _fmt_cell(v))
        rows.append(cells)
    widths = [max(len(row[c]) for row in [header, *rows]) for c in range(len(header))]
    left_out: list[str] = []
    if width is not None and not metrics:
        n_fixed = len(header) - len(metric_cols)
        used = sum(widths[:n_fixed]) + 2 * (n_fixed - 1)
        keep = n_fixed
        for c in range(n_fixed, len(header)):
            if keep > n_fixed and used + 2 + widths[c] > width:
                break
            used += 2 + widths[c]
            keep += 1
        left_out = header[keep:]
        header, widths = header[:keep], widths[:keep]
        rows = [row[:keep] for row in rows]
    nf = len(fields) or 1
    lines = []
    for row in [header, *rows]:
        cells = [row[c].ljust(widths[c]) if c < nf else row[c].rjust(widths[c])
                 for c in range(len(row))]
        lines.append("  ".join(cells).rstrip())
    lines.insert(1, "-" * max(len(line) for line in lines))
    return "\n".join(lines), left_out
