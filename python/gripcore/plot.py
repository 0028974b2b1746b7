"""Plots of :class:`~gripcore.result.Result` objects (needs matplotlib:
``pip install 'gripcore[plot]'``).

matplotlib is imported when a plot is first made; the backend is left to matplotlib.
When ``matplotlib.pyplot`` has been imported (a script with ``import matplotlib.pyplot as
plt``, a notebook's ``%matplotlib``), figures are made with pyplot, so ``plt.show()``
shows them; otherwise they are plain :class:`matplotlib.figure.Figure` objects, which need
no display and no backend (``fig.savefig(...)`` works headless; Jupyter shows them
inline). Nothing here calls ``plt.show()``: every function returns its Figure.

Units: positions and tracking errors are drawn in mm, forces and control terms in N; each
y-label names the quantity and its unit (``torque tau [N]``), each legend the quantity.

The one way in is :meth:`Result.plot(kind) <gripcore.result.Result.plot>`, with a kind
of :data:`KINDS`; :func:`compare` overlays several results. The time plots (``"errors"``,
``"forces"``, ``"force_errors"``, ``"torques"``) have a panel per finger, its x axis solid
and its y axis dashed, and a note naming the axes whose curves coincide, so all six axes
stay visible when the geometry is symmetric. ``gripcore.plot.plot_<kind>(res)`` and
``res.plot_<kind>()`` are deprecated spellings of ``res.plot(kind)``.

``ax``: every kind draws into new axes by default, or into the axes you pass: one Axes for
single-panel plots, a sequence of the documented number of Axes otherwise.
"""

from __future__ import annotations

import math
import warnings
from typing import TYPE_CHECKING, Any, Callable, Sequence

import numpy as np

from ._axes import AXES, N_FINGERS
from ._plot_base import (
    MM,
    _axis_panels,
    _expanded,
    _figure,
    _finger_label,
    _nanrange,
    _panels,
    _shade_object,
)
from ._plot_time import TORQUE_PANELS
from ._plot_time import plot_errors as _plot_errors
from ._plot_time import plot_force_errors as _plot_force_errors
from ._plot_time import plot_forces as _plot_forces
from ._plot_time import plot_torques as _plot_torques
from .config.geometry import DEFAULT_CONTACT_POINTS, FINGER_ANGLES_DEG, OBJECT_RADIUS, START_RADIUS

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from .result import Result

__all__ = ["KINDS", "TORQUE_PANELS", "compare"]

# ---------------------------------------------------------------------------- paths


def _plot_paths(res: Result, ax: Any = None, frame: str = "finger") -> Figure:
    """Actual path ``q`` and desired path ``q_des`` of each finger (paper Figs. 3, 5).

    ``frame="finger"`` (default): three panels, one per finger, in that finger's own
    (x, y) axis frame; the start (``reference.start``) and the contact point
    (``contact.points``) are marked and the object region ``x > xs or y > ys`` is shaded.
    ``frame="world"``: one panel with the three fingers placed around the object by the
    default geometry of :mod:`gripcore.config.geometry` (the disc is drawn when ``contact.points``
    is the default).
    """
    if frame == "world":
        return _plot_paths_world(res, ax)
    if frame != "finger":
        raise ValueError(f"frame must be 'finger' or 'world', got {frame!r}")
    fig, axs = _panels(ax, N_FINGERS, 1, N_FINGERS, (13, 4.5), "plot('paths')")
    points = _expanded(res, "contact", "points") * MM
    start = _expanded(res, "reference", "start") * MM
    q, q_des = res.q * MM, res.q_des * MM
    for i, a in enumerate(axs):
        ix, iy = 2 * i, 2 * i + 1
        xs, ys = points[ix], points[iy]
        xlim = _nanrange(q[:, ix], q_des[:, ix], [start[ix], xs])
        ylim = _nanrange(q[:, iy], q_des[:, iy], [start[iy], ys])
        _shade_object(a, xs, ys, xlim, ylim)
        a.plot(q_des[:, ix], q_des[:, iy], "k--", lw=1.2, label="desired position q_des")
        a.plot(q[:, ix], q[:, iy], color="C0", lw=1.6, label="position q")
        a.plot(start[ix], start[iy], "o", color="C2", label="start")
        a.plot(xs, ys, "X", color="C3", ms=9, label="contact point")
        a.set_xlim(*xlim)
        a.set_ylim(*ylim)
        a.locator_params(axis="x", nbins=5)
        a.set_xlabel(f"position {AXES[ix]} [mm]")
        a.set_ylabel(f"position {AXES[iy]} [mm]")
        a.set_title(_finger_label(i))
        a.grid(True, alpha=0.3)
    axs[0].legend(loc="best", fontsize="small")
    fig.suptitle(f"Paths in each finger's frame ({res.config.controller.kind})")
    return fig


def _plot_paths_world(res: Result, ax: Any) -> Figure:
    fig, (a,) = _panels(ax, 1, 1, 1, (6, 6), "plot('paths', frame='world')")
    points = _expanded(res, "contact", "points")
    if np.allclose(points, DEFAULT_CONTACT_POINTS):
        th = np.linspace(0.0, 2.0 * math.pi, 256)
        a.fill(
            OBJECT_RADIUS * MM * np.cos(th),
            OBJECT_RADIUS * MM * np.sin(th),
            color="0.85",
            zorder=0,
            label="object",
        )
    for i, deg in enumerate(FINGER_ANGLES_DEG):
        c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
        origin = np.array([START_RADIUS * c, START_RADIUS * s])
        inward = -np.array([math.copysign(1.0, c), math.copysign(1.0, s)])
        # finger frame -> world: origin at the start, + along each axis toward the object
        q_des, q, qs = (
            (origin + inward * arr[..., 2 * i : 2 * i + 2]) * MM
            for arr in (res.q_des, res.q, points)
        )
        a.plot(
            q_des[..., 0], q_des[..., 1], "k--", lw=1.0,
            label="desired position q_des" if i == 0 else None,
        )
        a.plot(q[..., 0], q[..., 1], color=f"C{i}", lw=1.6, label=_finger_label(i))
        a.plot(qs[0], qs[1], "X", color=f"C{i}", ms=8)
    a.set_aspect("equal", adjustable="datalim")
    a.set_xlabel("world x [mm]")
    a.set_ylabel("world y [mm]")
    a.set_title(f"Finger paths ({res.config.controller.kind})")
    a.grid(True, alpha=0.3)
    a.legend(loc="best", fontsize="small")
    return fig


# ---------------------------------------------------------------------------- learning


def _finish_axis_panels(fig: Figure, axs: Sequence[Axes], title: str, ylabel: str) -> Figure:
    """Label six per-axis panels (x on top, y below, one column per finger)."""
    for k, a in enumerate(axs):
        a.set_title(AXES[k])
        a.set_ylabel(ylabel)
        a.grid(True, alpha=0.3)
    for a in axs[1::2]:
        a.set_xlabel("time t [s]")
    axs[0].legend(fontsize="small")
    fig.suptitle(title)
    return fig


def _plot_learning(res: Result, ax: Any = None) -> Figure:
    """The NN's learning: ``weights_norm`` against time (top) and ``f_hat`` against the
    true ``f(h)`` per axis (six panels). ``ax``: a sequence of 7 Axes, the norm's first."""
    if ax is None:
        fig = _figure((12, 8))
        gs = fig.add_gridspec(3, N_FINGERS)
        a_w = fig.add_subplot(gs[0, :])
        axs = [fig.add_subplot(gs[1 + j, i]) for i in range(N_FINGERS) for j in range(2)]
    else:
        fig, all_axes = _panels(ax, 1 + len(AXES), 1, 1, (0, 0), "plot('learning')")
        a_w, axs = all_axes[0], all_axes[1:]
    a_w.plot(res.t, res.weights_norm, color="C4")
    a_w.set_xlabel("time t [s]")
    a_w.set_ylabel("weight norm ||W|| [-]")
    a_w.set_title("NN weight norm")
    a_w.grid(True, alpha=0.3)
    for k, a in enumerate(axs):
        a.plot(res.t, res.f_true[:, k], "k--", lw=1.0, label="true dynamics f(h)")
        a.plot(res.t, res.f_hat[:, k], color="C0", label="NN estimate f_hat")
    return _finish_axis_panels(
        fig, axs, f"Learning ({res.config.controller.kind})", "dynamics f(h) [N]"
    )


# ---------------------------------------------------------------------------- comparison


def compare(
    results: Sequence[Result],
    labels: Sequence[str] | None = None,
    quantity: str = "error",
    ax: Any = None,
    title: str | None = None,
) -> Figure:
    """Overlay several results.

    ``quantity``: ``"error"`` (``q - q_des``, six panels), ``"force"`` (``lambda``, six
    panels, the first result's ``lambda_d`` dashed) or ``"path"`` (three finger-frame
    panels, the first result's desired path dashed and object region shaded).
    ``labels`` default to each result's controller kind; ``title`` (default: the quantity
    and the labels, ``"Tracking errors [mm]: critic vs pd"``) is the figure's overall title.
    Errors and paths are drawn in mm.
    """
    results = list(results)
    if not results:
        raise ValueError("compare needs at least one result")
    labels = [r.config.controller.kind for r in results] if labels is None else list(labels)
    if len(labels) != len(results):
        raise ValueError(f"got {len(results)} results but {len(labels)} labels")
    if quantity not in _COMPARE_TITLES:
        raise ValueError(f"quantity must be 'error', 'force' or 'path', got {quantity!r}")
    if title is None:
        title = f"{_COMPARE_TITLES[quantity]}: {' vs '.join(str(lab) for lab in labels)}"
    if quantity == "path":
        fig, axs = _panels(ax, N_FINGERS, 1, N_FINGERS, (13, 4.5), "compare(quantity='path')")
        first = results[0]
        points = _expanded(first, "contact", "points") * MM
        qs = [r.q * MM for r in results]
        q_des = first.q_des * MM
        for i, a in enumerate(axs):
            ix, iy = 2 * i, 2 * i + 1
            xlim = _nanrange(*(q[:, ix] for q in qs), q_des[:, ix], [points[ix]])
            ylim = _nanrange(*(q[:, iy] for q in qs), q_des[:, iy], [points[iy]])
            _shade_object(a, points[ix], points[iy], xlim, ylim)
            a.plot(q_des[:, ix], q_des[:, iy], "k--", lw=1.0, label="desired position q_des")
            for n, (q, lab) in enumerate(zip(qs, labels)):
                a.plot(q[:, ix], q[:, iy], color=f"C{n}", label=f"position q ({lab})")
            a.set_xlim(*xlim)
            a.set_ylim(*ylim)
            a.locator_params(axis="x", nbins=5)
            a.set_xlabel(f"position {AXES[ix]} [mm]")
            a.set_ylabel(f"position {AXES[iy]} [mm]")
            a.set_title(_finger_label(i))
            a.grid(True, alpha=0.3)
        axs[0].legend(fontsize="small")
        fig.suptitle(title)
        return fig
    fig, axs = _axis_panels(ax, f"compare(quantity={quantity!r})")
    for k, a in enumerate(axs):
        if quantity == "force":
            a.plot(
                results[0].t, results[0].force_des[:, k], "k--", lw=1.0,
                label="desired force lambda_d",
            )
        for n, (r, lab) in enumerate(zip(results, labels)):
            if quantity == "error":
                y, what = (r.q[:, k] - r.q_des[:, k]) * MM, "error"
            else:
                y, what = r.force[:, k], "force lambda"
            a.plot(r.t, y, color=f"C{n}", label=f"{what} ({lab})")
        a.set_title(AXES[k])
        a.set_ylabel(
            "tracking error q - q_des [mm]" if quantity == "error" else "contact force lambda [N]"
        )
        a.grid(True, alpha=0.3)
    for a in axs[1::2]:
        a.set_xlabel("time t [s]")
    axs[0].legend(fontsize="small")
    fig.suptitle(title)
    return fig


_COMPARE_TITLES = {
    "error": "Tracking errors [mm]",
    "force": "Contact forces [N]",
    "path": "Paths in each finger's frame [mm]",
}


KINDS: dict[str, Callable[..., Figure]] = {
    "paths": _plot_paths,
    "errors": _plot_errors,
    "forces": _plot_forces,
    "force_errors": _plot_force_errors,
    "torques": _plot_torques,
    "learning": _plot_learning,
}
"""The plot kinds, name -> function ``(result, ax=None, **kwargs) -> Figure``: the names
:meth:`Result.plot <gripcore.result.Result.plot>` (the one way in) and ``gripcore run
--plot-kind`` take. Each function's docstring says what it draws and how many Axes
``ax`` takes."""


def _deprecated(kind: str) -> Callable[..., Figure]:
    def plot_kind(res: Result, ax: Any = None, **kwargs: Any) -> Figure:
        warnings.warn(f"gripcore.plot.plot_{kind}(res) is deprecated: use res.plot({kind!r})",
                      DeprecationWarning, stacklevel=2)
        return res.plot(kind, ax=ax, **kwargs)

    plot_kind.__name__ = plot_kind.__qualname__ = f"plot_{kind}"
    plot_kind.__doc__ = f"Deprecated: use ``res.plot({kind!r})``."
    return plot_kind


def __getattr__(name: str) -> Any:
    """``gripcore.plot.plot_<kind>``: deprecated spellings of ``Result.plot(kind)``."""
    if name.startswith("plot_") and name[5:] in KINDS:
        return _deprecated(name[5:])
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
