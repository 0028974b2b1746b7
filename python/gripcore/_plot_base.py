"""The building blocks of :mod:`gripcore.plot`: new figures (leaving the backend to
matplotlib), panels, units and the object region.

Nothing here selects a backend or imports pyplot: a figure is pyplot's only when the
caller has imported pyplot (so ``plt.show()`` shows it), and the code that only writes
files (the command line, ``gripcore reproduce``) draws on plain
:class:`~matplotlib.figure.Figure` objects (:func:`file_figure`, :func:`plain_figures`),
which need no backend and no display."""

from __future__ import annotations

import contextlib
import contextvars
import io
import sys
from typing import TYPE_CHECKING, Any, Iterator

import numpy as np

from ._axes import AXES, N_FINGERS

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from .result import Result

MM = 1e3
"""Metres to millimetres: positions and tracking errors are drawn in mm."""


def _matplotlib() -> Any:
    try:
        import matplotlib
    except ImportError as e:
        raise ImportError("gripcore's plots need matplotlib: pip install 'gripcore[plot]'") from e
    return matplotlib


_PLAIN: contextvars.ContextVar[bool] = contextvars.ContextVar("gripcore_plain_figures",
                                                             default=False)


@contextlib.contextmanager
def plain_figures() -> Iterator[None]:
    """Inside, the plot functions make plain Figures even when pyplot is imported: for
    code that only saves them to files (no figure manager, no window, nothing to close)."""
    token = _PLAIN.set(True)
    try:
        yield
    finally:
        _PLAIN.reset(token)


def _figure(size: tuple[float, float]) -> Figure:
    """A new figure: made by pyplot when pyplot is imported (so ``plt.show()`` shows it)
    and not inside :func:`plain_figures`, else a plain :class:`~matplotlib.figure.Figure`
    (no backend, no display needed), which Jupyter shows as a PNG (:func:`_show_in_ipython`)."""
    _matplotlib()
    if "matplotlib.pyplot" in sys.modules and not _PLAIN.get():
        import matplotlib.pyplot as plt

        return plt.figure(figsize=size, layout="constrained")
    from matplotlib.figure import Figure

    _show_in_ipython(Figure)
    return Figure(figsize=size, layout="constrained")


def _figure_png(fig: Figure) -> bytes:
    """The figure as PNG bytes, as Jupyter's inline backend renders it (tight, 100 dpi)."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=100, bbox_inches="tight")
    return buf.getvalue()


def _show_in_ipython(figure_type: type) -> None:
    """In an IPython kernel, let a plain Figure display as a picture: register a PNG
    formatter for the Figure type unless one is there (pyplot's inline backend registers
    its own when pyplot is imported). Outside IPython, nothing; no backend is chosen."""
    ipython = sys.modules.get("IPython")
    get = getattr(ipython, "get_ipython", None)
    shell = get() if get is not None else None
    formatters = getattr(getattr(shell, "display_formatter", None), "formatters", None)
    if not formatters or "image/png" not in formatters:
        return
    png = formatters["image/png"]
    if figure_type not in png.type_printers:
        png.for_type(figure_type, _figure_png)


def identical_axes_note(values: np.ndarray) -> str:
    """The note under a time plot: which axes' logged curves coincide (to 1e-12 of the
    largest value), e.g. ``"identical curves (symmetric geometry): x1 = y1, ..."``."""
    finite = np.abs(values[np.isfinite(values)])
    scale = max(float(finite.max()) if finite.size else 0.0, 1e-300)
    seen: set[int] = set()
    groups = []
    for i in range(len(AXES)):
        if i in seen:
            continue
        same = [j for j in range(i + 1, len(AXES))
                if np.nanmax(np.abs(values[:, i] - values[:, j]), initial=0.0) <= 1e-12 * scale]
        if same:
            groups.append(" = ".join(AXES[k] for k in (i, *same)))
            seen.update(same)
    if not groups:
        return "x axes solid, y axes dashed; every axis differs"
    return ("x axes solid, y axes dashed; identical curves (symmetric geometry): "
            + ", ".join(groups) + "; each is drawn in its own finger's panel")


def file_figure(**kwargs: Any) -> Figure:
    """A plain :class:`~matplotlib.figure.Figure` (``Figure(**kwargs)``) for a figure that
    is only saved to a file: never pyplot's, whatever is imported, and no backend chosen."""
    _matplotlib()
    from matplotlib.figure import Figure

    return Figure(**kwargs)


def file_formats() -> dict[str, str]:
    """The file formats matplotlib can save (extension -> description), asked of a
    plain Figure's canvas (no backend chosen)."""
    return dict(file_figure().canvas.get_supported_filetypes())


def _panels(
    ax: Any, n: int, nrows: int, ncols: int, size: tuple[float, float], what: str
) -> tuple[Figure, list[Axes]]:
    """New ``nrows x ncols`` axes (row-major, first ``n``), or the ``n`` Axes given."""
    if ax is None:
        fig = _figure(size)
        axs = fig.subplots(nrows, ncols, squeeze=False)
        return fig, list(axs.flat)[:n]
    axs = [ax] if hasattr(ax, "plot") else list(np.asarray(ax, dtype=object).ravel())
    if len(axs) != n:
        wanted = "an Axes" if n == 1 else f"a sequence of {n} Axes"
        raise ValueError(f"{what} draws {n} panel(s): pass {wanted}, got {len(axs)}")
    return axs[0].figure, axs


def _axis_panels(ax: Any, what: str) -> tuple[Figure, list[Axes]]:
    """Six panels in axis order x1, y1, ..., laid out with one column per finger
    (x on top, y below)."""
    if ax is None:
        fig = _figure((12, 6))
        grid = fig.subplots(2, N_FINGERS, sharex=True, squeeze=False)
        return fig, [grid[j][i] for i in range(N_FINGERS) for j in range(2)]
    return _panels(ax, len(AXES), 2, N_FINGERS, (12, 6), what)


def _finger_label(i: int) -> str:
    return f"finger {i + 1}"


def _expanded(res: Result, section: str, name: str) -> np.ndarray:
    return np.asarray(res.config.to_core()[section][name], dtype=np.float64)


def _nanrange(*arrays: Any) -> tuple[float, float]:
    vals = np.concatenate([np.ravel(a) for a in arrays])
    vals = vals[np.isfinite(vals)]
    if vals.size == 0:
        return -1.0, 1.0
    lo, hi = float(vals.min()), float(vals.max())
    pad = 0.08 * (hi - lo) if hi > lo else max(abs(hi), 1e-3) * 0.1
    return lo - pad, hi + pad


def _shade_object(
    ax: Axes, xs: float, ys: float, xlim: tuple[float, float], ylim: tuple[float, float]
) -> None:
    """Shade the object region ``x > xs or y > ys`` (an L shape), generously past the view."""
    big = 10.0 * max(xlim[1] - xlim[0], ylim[1] - ylim[0], 1e-3)
    x0, x1 = xlim[0] - big, xlim[1] + big
    y0, y1 = ylim[0] - big, ylim[1] + big
    ax.fill(
        [xs, x1, x1, x0, x0, xs],
        [y0, y0, y1, y1, ys, ys],
        color="0.85",
        zorder=0,
        label="object (x > xs or y > ys)",
    )
