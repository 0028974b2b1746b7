"""The time plots of :mod:`gripcore.plot`: errors, forces, force errors and torques.

The default geometry is symmetric, so pairs of axes carry the same numbers (``x1 = y1``,
``x2 = y3``, ``y2 = x3`` in the paper's cases): drawn as six solid lines on one axes they
hide each other. Every time plot here has one panel per finger, its x axis solid and its y
axis dashed (each axis in its own colour), so all six stay visible, and a note under the
panels names the axes whose curves coincide. The reproduce figures
(:mod:`gripcore.paper.figures`) are drawn the same way.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Sequence

import numpy as np

from ._axes import AXES, N_FINGERS
from ._plot_base import MM, _figure, _finger_label, _panels, identical_axes_note

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from .result import Result

__all__ = ["TORQUE_PANELS", "plot_errors", "plot_force_errors", "plot_forces", "plot_torques"]

AXIS_STYLES: tuple[str, str] = ("-", "--")
"""Line style of a finger's x axis and of its y axis."""

_PART_LABELS = {
    "pd": "PD term tau_pd = -Kv r",
    "nn": "NN term tau_nn = -f_hat",
    "robust": "robust term tau_robust = v",
    "force": "force-loop term tau_force",
}
"""Each term of ``tau`` (:attr:`Result.tau_parts <gripcore.result.Result.tau_parts>`) by
name: the title of its row in the ``"torques"`` plot."""

TORQUE_PANELS: tuple[str, ...] = ("tau", "pd", "nn", "robust", "force")
"""The rows of the ``"torques"`` plot, in order: the input ``tau``, then each of its terms."""


def _draw_fingers(axs: Sequence[Axes], t: np.ndarray, values: np.ndarray, quantity: str,
                  desired: np.ndarray | None = None, desired_label: str = "") -> None:
    """Into the three panels of one row: finger ``i``'s x axis (solid) and y axis (dashed),
    and optionally the desired values (thin, dotted, the same colour)."""
    for i, a in enumerate(axs):
        for j, style in enumerate(AXIS_STYLES):
            k = 2 * i + j
            a.plot(t, values[:, k], style, color=f"C{k}", lw=1.5, label=f"{quantity} {AXES[k]}")
            if desired is not None:
                a.plot(t, desired[:, k], ":", color=f"C{k}", lw=1.0,
                       label=f"{desired_label} {AXES[k]}")
        a.axhline(0.0, color="k", lw=0.5)
        a.grid(True, alpha=0.3)


def _finger_time_plot(res: Result, ax: Any, values: np.ndarray, ylabel: str, title: str,
                      what: str, quantity: str, desired: np.ndarray | None = None,
                      desired_label: str = "") -> Figure:
    """One row of three finger panels against time, with the note of coinciding axes."""
    fig, axs = _panels(ax, N_FINGERS, 1, N_FINGERS, (13, 4.2), what)
    _draw_fingers(axs, res.t, values, quantity, desired, desired_label)
    for i, a in enumerate(axs):
        a.set_title(_finger_label(i))
        a.set_xlabel("time t [s]")
        a.set_ylabel(ylabel)
        a.legend(fontsize="small", loc="best")
    if ax is None:
        fig.suptitle(f"{title} ({res.config.controller.kind})")
        fig.supxlabel(identical_axes_note(values), fontsize="small")
    return fig


def plot_errors(res: Result, ax: Any = None) -> Figure:
    """Tracking error ``q - q_des`` against time, in mm (paper Figs. 4, 6): a panel per
    finger, x solid, y dashed. ``ax``: a sequence of 3 Axes."""
    return _finger_time_plot(res, ax, (res.q - res.q_des) * MM, "tracking error q - q_des [mm]",
                             "Tracking errors", "plot('errors')", "error")


def plot_forces(res: Result, ax: Any = None) -> Figure:
    """Contact force ``lambda`` against time, with ``lambda_d`` dotted (paper Figs. 7, 8): a
    panel per finger, x solid, y dashed. ``ax``: a sequence of 3 Axes."""
    return _finger_time_plot(res, ax, res.force, "contact force lambda [N]", "Contact forces",
                             "plot('forces')", "force lambda", res.force_des, "desired lambda_d")


def plot_force_errors(res: Result, ax: Any = None) -> Figure:
    """Force error ``lambda_d - lambda`` against time (paper Fig. 9): a panel per finger, x
    solid, y dashed. ``ax``: a sequence of 3 Axes."""
    return _finger_time_plot(res, ax, res.force_des - res.force,
                             "force error lambda_d - lambda [N]", "Force errors",
                             "plot('force_errors')", "force error")


def plot_torques(res: Result, ax: Any = None) -> Figure:
    """The control input ``tau`` and each of its terms (``tau_parts``: PD, NN, robust, force
    loop): a row per term in the order of :data:`TORQUE_PANELS`, each on its own scale (the
    force loop's tens of N would flatten the others), a column per finger, x solid, y
    dashed. ``ax``: a sequence of 15 Axes, row by row."""
    n = len(TORQUE_PANELS)
    if ax is None:
        fig = _figure((13, 12))
        grid = fig.subplots(n, N_FINGERS, sharex=True, squeeze=False)
        rows = [list(r) for r in grid]
    else:
        fig, flat = _panels(ax, n * N_FINGERS, n, N_FINGERS, (0, 0), "plot('torques')")
        rows = [flat[r * N_FINGERS:(r + 1) * N_FINGERS] for r in range(n)]
    for row, part in zip(rows, TORQUE_PANELS):
        values = res.tau if part == "tau" else res.tau_parts[part]
        symbol = "tau" if part == "tau" else f"tau_{part}"
        _draw_fingers(row, res.t, values, symbol)
        quantity = "torque" if part == "tau" else f"{part} term"
        row[0].set_ylabel(f"{quantity} {symbol} [N]")
        for i, a in enumerate(row):
            name = "control input tau" if part == "tau" else _PART_LABELS[part]
            a.set_title(f"{name}, {_finger_label(i)}", fontsize="medium")
            a.legend(fontsize="x-small", loc="upper right")
    for a in rows[-1]:
        a.set_xlabel("time t [s]")
    if ax is None:
        fig.suptitle(f"Control input and its terms ({res.config.controller.kind})")
        fig.supxlabel(identical_axes_note(res.tau), fontsize="small")
    return fig
