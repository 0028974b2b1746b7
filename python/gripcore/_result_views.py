"""The views of a :class:`~gripcore.result.Result` for notebooks and labelled-data
tools: :func:`to_pandas` (``Result.to_pandas``), :func:`to_xarray` (``Result.to_xarray``)
and :func:`result_html`
(``Result._repr_html_``, with a small inline PNG when matplotlib is installed)."""

from __future__ import annotations

import base64
import html
import io
from typing import TYPE_CHECKING, Any

import numpy as np

from ._axes import AXES, N_AXES
from ._outputs import QUANTITIES, TIME, UNIT_OF, WEIGHTS_NORM

if TYPE_CHECKING:  # pragma: no cover
    import pandas
    import xarray

    from .result import Result

__all__ = ["UNITS", "result_html", "to_pandas", "to_xarray"]

#: The ``units=`` of :meth:`Result.to_pandas <gripcore.result.Result.to_pandas>`.
UNITS: tuple[str, ...] = ("columns", "attrs")


def to_pandas(res: Result, layout: str, units: str) -> pandas.DataFrame:
    """``res`` as a DataFrame: see :meth:`Result.to_pandas <gripcore.result.Result.to_pandas>`."""
    try:
        import pandas as pd
    except ImportError as e:
        raise ImportError("Result.to_pandas needs pandas: pip install 'gripcore[sweep]'") from e
    if units not in UNITS:
        raise ValueError(f"units must be 'columns' or 'attrs', got {units!r}")
    bare = units == "attrs"
    arrays = res._arrays()
    if layout == "wide":
        cols: dict[str, np.ndarray] = {}
        unit_of: dict[str, str] = {TIME: UNIT_OF[TIME]}
        for key, unit in QUANTITIES.items():
            for i, ax in enumerate(AXES):
                name = f"{key}_{ax}" if bare else f"{key}_{ax} [{unit}]"
                cols[name] = arrays[key][:, i]
                unit_of[f"{key}_{ax}"] = unit
        cols["weights_norm"] = res.weights_norm
        unit_of[WEIGHTS_NORM] = UNIT_OF[WEIGHTS_NORM]
        df = pd.DataFrame(cols, index=pd.Index(res.t, name=TIME if bare else f"{TIME} [{UNIT_OF[TIME]}]"))
        if bare:
            df.attrs["units"] = unit_of
        return df
    if layout == "long" and bare:
        df = to_pandas(res, "long", "columns")
        df.attrs["units"] = dict(UNIT_OF)
        return df.drop(columns="unit")
    if layout == "long":
        n = len(res)
        frames = []
        for key, unit in QUANTITIES.items():
            frames.append(
                pd.DataFrame(
                    {
                        "t": np.tile(res.t, N_AXES),
                        "axis": np.repeat(np.array(AXES, dtype=object), n),
                        "quantity": key,
                        "unit": unit,
                        "value": arrays[key].T.reshape(-1),
                    }
                )
            )
        frames.append(
            pd.DataFrame(
                {
                    "t": res.t,
                    "axis": "",
                    "quantity": WEIGHTS_NORM,
                    "unit": UNIT_OF[WEIGHTS_NORM],
                    "value": res.weights_norm,
                }
            )
        )
        return pd.concat(frames, ignore_index=True)
    raise ValueError(f"layout must be 'wide' or 'long', got {layout!r}")


def to_xarray(res: Result) -> xarray.Dataset:
    """``res`` as an :class:`xarray.Dataset`: see :meth:`Result.to_xarray
    <gripcore.result.Result.to_xarray>`."""
    try:
        import xarray as xr
    except ImportError as e:
        raise ImportError("Result.to_xarray needs xarray: pip install 'gripcore[xarray]'") from e
    arrays = res._arrays()
    data_vars: dict[str, Any] = {
        key: (("time", "axis"), arrays[key], {"units": unit})
        for key, unit in QUANTITIES.items()
    }
    data_vars[WEIGHTS_NORM] = (("time",), res.weights_norm, {"units": UNIT_OF[WEIGHTS_NORM]})
    coords = {
        "time": ("time", res.t, {"units": UNIT_OF[TIME], "long_name": "time t"}),
        "axis": ("axis", list(AXES)),
    }
    attrs = {
        "controller": str(res.config.controller.kind),
        "mode": str(res.config.sim.mode),
        **{k: str(v) for k, v in res.provenance.items()},
        "config": res.config.to_toml(),
    }
    return xr.Dataset(data_vars, coords=coords, attrs=attrs)


def result_html(res: Result) -> str:
    """``res`` as HTML: see :meth:`Result._repr_html_ <gripcore.result.Result._repr_html_>`."""
    esc = html.escape
    head = ", ".join(esc(p) for p in res._summary())
    if res.divergence is not None:
        d = res.divergence
        head += (f", <b style='color:#b00'>DIVERGED</b> at t={d['t']:g} s on "
                 f"{esc(AXES[d['axis']] if 0 <= d['axis'] < N_AXES else '?')} "
                 f"({esc(d['quantity'])})")
    per_axis = [(k, v) for k, v in res.metrics.items()
                if isinstance(v, np.ndarray) and v.shape == (N_AXES,)]
    scalars = [(k, v) for k, v in res.metrics.items() if not isinstance(v, np.ndarray)]
    rows = "".join(
        "<tr><th style='text-align:left'>" + esc(k) + "</th>"
        + "".join(f"<td>{_cell(x)}</td>" for x in v) + "</tr>"
        for k, v in per_axis
    )
    table = (
        "<table class='gripcore-metrics'><thead><tr><th>metric</th>"
        + "".join(f"<th>{esc(a)}</th>" for a in AXES)
        + f"</tr></thead><tbody>{rows}</tbody></table>"
    )
    scalar_rows = "".join(
        f"<tr><th style='text-align:left'>{esc(k)}</th><td>{_cell(v)}</td></tr>"
        for k, v in scalars
    )
    parts = [f"<div class='gripcore-result'><p><b>Result</b>: {head}</p>", table]
    if scalar_rows:
        parts.append(f"<table class='gripcore-scalars'><tbody>{scalar_rows}</tbody></table>")
    png = _png(res)
    if png is not None:
        parts.append(f"<img alt='tracking errors' src='data:image/png;base64,{png}'/>")
    for w in res.warnings:
        parts.append(f"<p style='color:#a60'>warning: {esc(w)}</p>")
    parts.append("</div>")
    return "".join(parts)


def _png(res: Result) -> str | None:
    """A small PNG of the tracking errors, base64, or None without matplotlib (or for an
    empty log)."""
    if not len(res):
        return None
    try:
        from matplotlib.figure import Figure
    except ImportError:
        return None
    fig = Figure(figsize=(9, 2.6), layout="constrained")
    res.plot("errors", ax=fig.subplots(1, 3, sharey=True))
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=72)
    return base64.b64encode(buf.getvalue()).decode("ascii")


def _cell(v: Any) -> str:
    """One metric value as table text: booleans as yes/no, numbers to 4 significant digits."""
    if isinstance(v, (bool, np.bool_)):
        return "yes" if v else "no"
    return f"{float(v):.4g}"
