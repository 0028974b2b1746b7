"""The paper's Figs. 3-9, drawn so a reader can read them.

The preset geometry is symmetric, so three pairs of axes carry the same numbers
(``x1 = y1``, ``x2 = y3``, ``y2 = x3``): drawn on one axes they hide each other. Every
time plot here has one panel per finger, its x axis solid and its y axis dashed, and a
note that names the pairs. Lengths are in mm, forces in N, and each figure has one title
that states the span it draws (the horizon its judges read). Tick labels carry their
values (no offset notation), and each panel's label is its title, clear of its legend.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Sequence

import numpy as np

from .._axes import AXES, N_FINGERS
from .._atomic import atomic_path
from .._plot_base import file_figure, identical_axes_note
from ..result import Result

__all__ = ["FIGURES", "write"]

#: name -> (case, controller, kind, title)
FIGURES = {
    "fig3": ("case1", "critic", "paths", "Fig. 3: paths, adaptive critic NN, Case 1"),
    "fig4": ("case1", "critic", "errors", "Fig. 4: tracking errors, adaptive critic NN, Case 1"),
    "fig5": ("case1", "pd", "paths", "Fig. 5: paths, PD, Case 1"),
    "fig6": ("case1", "pd", "errors", "Fig. 6: tracking errors, PD, Case 1"),
    "fig7": ("case2", "critic", "forces", "Fig. 7: forces, adaptive critic NN, Case 2"),
    "fig8": ("case2", "pd", "forces", "Fig. 8: forces, PD, Case 2"),
    "fig9": ("case2", "pd", "force_errors", "Fig. 9: force errors, PD, Case 2"),
    "case2_tracking": ("case2", "critic", "errors", "Case 2 tracking errors, adaptive critic NN (the text after Fig. 7)"),
}


def _time_panels(res: Result, values: np.ndarray, desired: np.ndarray | None, ylabel: str,
                 title: str, band: float | None = None, legend: str = "lower right") -> Any:
    finite = values[np.isfinite(values)]
    lo, hi = (float(finite.min()), float(finite.max())) if finite.size else (-1.0, 1.0)
    if desired is not None:
        hi = max(hi, float(np.nanmax(desired)))
    pad = max(0.08 * (hi - lo), 1e-6)
    lo, hi = lo - pad, hi + pad
    fig = file_figure(figsize=(13, 4.2))
    axs = fig.subplots(1, N_FINGERS, sharey=True)
    fig.subplots_adjust(left=0.06, right=0.99, bottom=0.16, top=0.86, wspace=0.06)
    for i, a in enumerate(axs):
        for j, style in ((0, "-"), (1, "--")):
            k = 2 * i + j
            a.plot(res.t, values[:, k], style, color=f"C{k}", lw=1.6, label=AXES[k])
            if desired is not None:
                a.plot(res.t, desired[:, k], ":", color="k", lw=1.0,
                       label="desired" if j == 0 else None)
        if band is not None:
            off = "" if band <= max(hi, -lo) else " (off scale)"
            for y in (-band, band):
                a.axhline(y, color="0.5", lw=0.8, ls="-.", label=f"band +-{band:.3g}{off}" if y > 0 else None)
        a.axhline(0.0, color="k", lw=0.5)
        a.set_title(f"finger {i + 1}", loc="left", fontweight="bold", fontsize="medium")
        a.ticklabel_format(axis="y", useOffset=False)  # a constant error is drawn at its value
        a.grid(True, alpha=0.3)
        a.legend(loc=legend, fontsize="small")
    axs[0].set_ylabel(ylabel)
    axs[0].set_ylim(lo, hi)
    fig.suptitle(title)
    fig.text(0.5, 0.08, "t [s]", ha="center")
    fig.text(0.5, 0.015, identical_axes_note(values), ha="center", fontsize="small", style="italic")
    return fig


def _paths(res: Result, title: str) -> Any:
    points = np.broadcast_to(np.asarray(res.config.to_core()["contact"]["points"], float), 6) * 1e3
    fig = file_figure(figsize=(13, 4.5))
    axs = fig.subplots(1, N_FINGERS)
    fig.subplots_adjust(left=0.05, right=0.99, bottom=0.12, top=0.86, wspace=0.22)
    q, qd = res.q * 1e3, res.q_des * 1e3
    for i, a in enumerate(axs):
        ix, iy = 2 * i, 2 * i + 1
        xs = [np.nanmin(q[:, ix]), np.nanmax(q[:, ix]), np.nanmin(qd[:, ix]), points[ix]]
        ys = [np.nanmin(q[:, iy]), np.nanmax(q[:, iy]), np.nanmin(qd[:, iy]), points[iy]]
        pad_x, pad_y = 0.05 * (max(xs) - min(xs)) + 0.5, 0.05 * (max(ys) - min(ys)) + 0.5
        xlim, ylim = (min(xs) - pad_x, max(xs) + pad_x), (min(ys) - pad_y, max(ys) + pad_y)
        a.fill([points[ix], xlim[1], xlim[1], xlim[0], xlim[0], points[ix]],
               [ylim[0], ylim[0], ylim[1], ylim[1], points[iy], points[iy]],
               color="0.9", zorder=0, label="object (x > xs or y > ys)")
        a.set_xlim(*xlim)
        a.set_ylim(*ylim)
        a.plot(qd[:, ix], qd[:, iy], "k:", lw=1.2, label="desired")
        a.plot(q[:, ix], q[:, iy], color="C0", lw=1.6, label="actual")
        a.plot(points[ix], points[iy], "X", color="C3", ms=9, label="contact point")
        a.set_title(f"finger {i + 1}", loc="left", fontweight="bold", fontsize="medium")
        a.ticklabel_format(useOffset=False)
        a.set_xlabel(f"{AXES[ix]} [mm]")
        a.set_ylabel(f"{AXES[iy]} [mm]")
        a.grid(True, alpha=0.3)
    axs[0].legend(loc="lower right", fontsize="small")
    fig.suptitle(title)
    return fig


def figure(res: Result, kind: str, title: str) -> Any:
    """One figure of ``kind`` (``paths``, ``errors``, ``forces``, ``force_errors``)."""
    band = float(res.metrics["settling_band"]) * 1e3
    if kind == "paths":
        return _paths(res, title)
    if kind == "errors":
        return _time_panels(res, (res.q - res.q_des) * 1e3, None, "q - q_d [mm]", title, band, legend="best")
    if kind == "forces":
        return _time_panels(res, res.force, res.force_des, "force lambda [N]", title, legend="upper center")
    if kind == "force_errors":
        return _time_panels(res, res.force_des - res.force, None, "lambda_d - lambda [N]", title,
                            legend="upper center")
    raise ValueError(f"unknown figure kind {kind!r}")


def write(results: dict[tuple[str, str], Result], out: Path, suffix: str = "",
          names: Sequence[str] = tuple(FIGURES)) -> list[Path]:
    """Write the figures whose runs are in ``results`` to ``out``; the paths written.
    They are plain Figures (:func:`~gripcore._plot_base.file_figure`): no backend is
    chosen, no pyplot imported."""
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    for name in names:
        case, ctrl, kind, title = FIGURES[name]
        if (case, ctrl) not in results:
            continue
        res = results[case, ctrl]
        stopped = res.t[-1] < float(res.config.reference.duration)
        note = f" (run stopped at {res.t[-1]:.3g} s: it ran away)" if stopped else ""
        fig = figure(res, kind, f"{title}{suffix}, 0-{res.t[-1]:.3g} s{note}")
        path = out / f"{name}.png"
        with atomic_path(path) as tmp:
            fig.savefig(tmp, dpi=90, format="png")
        paths.append(path)
    return paths
