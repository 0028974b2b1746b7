"""A top view of a grasp as an animation: :func:`animate` (``Result.animate(path)``,
``gripcore run --animate grasp.gif``).

The fingers sit around the object as :mod:`gripcore.config.geometry` places them: finger
``i`` starts ``START_RADIUS`` from the object's centre at ``FINGER_ANGLES_DEG[i]`` and moves
inward, a point ``q`` of its own frame being at
``(START_RADIUS cos θ - sgn(cos θ) q_x, START_RADIUS sin θ - sgn(sin θ) q_y)`` in the world.
Each frame draws the fingers' paths so far, their tips, the desired tips, and at each tip
the contact force the finger applies to the object (``lambda`` of its two axes, turned into
the world) as an arrow. A ``.gif`` is written through Pillow (a matplotlib dependency), an
``.mp4`` through ffmpeg (``matplotlib.animation.FFMpegWriter``), which must be on ``PATH``.
"""

from __future__ import annotations

import math
import os
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ._axes import N_FINGERS
from ._plot_base import MM, _expanded, _finger_label, file_figure
from .config.geometry import DEFAULT_CONTACT_POINTS, FINGER_ANGLES_DEG, OBJECT_RADIUS, START_RADIUS

if TYPE_CHECKING:  # pragma: no cover
    from .result import Result

__all__ = ["FORMATS", "animate", "world_positions"]

FORMATS: dict[str, str] = {".gif": "pillow", ".mp4": "ffmpeg"}
"""File suffix -> the matplotlib writer that makes it."""


def _frame_geometry() -> tuple[np.ndarray, np.ndarray]:
    """Each finger's start in the world (m) and its inward signs, ``(3, 2)`` each."""
    origins, inward = [], []
    for deg in FINGER_ANGLES_DEG:
        c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
        origins.append((START_RADIUS * c, START_RADIUS * s))
        inward.append((-math.copysign(1.0, c), -math.copysign(1.0, s)))
    return np.array(origins), np.array(inward)


def world_positions(values: np.ndarray) -> np.ndarray:
    """Finger-frame positions ``(..., 6)`` (m) as world points ``(..., 3, 2)`` (m): the
    finger's start plus its inward signs times its two coordinates."""
    origins, inward = _frame_geometry()
    pairs = np.asarray(values, dtype=np.float64).reshape(*np.shape(values)[:-1], N_FINGERS, 2)
    return origins + inward * pairs


def world_forces(force: np.ndarray) -> np.ndarray:
    """Contact forces ``(..., 6)`` (N) as the world vectors ``(..., 3, 2)`` (N) the fingers
    apply to the object: each axis's ``lambda`` along that axis's inward direction."""
    _, inward = _frame_geometry()
    return inward * np.asarray(force, dtype=np.float64).reshape(*np.shape(force)[:-1], N_FINGERS, 2)


def _writer(path: Path, fps: int) -> Any:
    from matplotlib import animation

    suffix = path.suffix.lower()
    if suffix not in FORMATS:
        raise ValueError(f"animate: {path.name!r} must end in .gif or .mp4, got {suffix or 'no suffix'!r}")
    if suffix == ".mp4":
        if not animation.FFMpegWriter.isAvailable():
            raise RuntimeError(
                "animate: writing .mp4 needs ffmpeg on PATH, which is not installed "
                "(apt-get install ffmpeg, brew install ffmpeg or conda install ffmpeg); "
                "a .gif needs only Pillow, which matplotlib brings")
        return animation.FFMpegWriter(fps=fps)
    return animation.PillowWriter(fps=fps)


def animate(res: Result, path: str | os.PathLike[str], *, frames: int = 60, fps: int = 15,
            dpi: int = 80, force_scale: float | None = None) -> Path:
    """Write the top view of ``res`` to ``path`` (``.gif`` or ``.mp4``) and return it.

    Args:
        res: the run.
        path: the file; its suffix picks the format. The write is atomic.
        frames: how many frames, sampled evenly over the log (at most its samples).
        fps: frames per second.
        dpi: resolution of each frame.
        force_scale: arrow length per newton, m/N; by default the largest force is drawn
            15 mm long.

    Raises:
        ValueError: a suffix other than ``.gif``/``.mp4``, ``frames`` or ``fps`` below 1.
        RuntimeError: ``.mp4`` without ffmpeg.
        ImportError: without matplotlib.
    """
    if frames < 1 or fps < 1:
        raise ValueError(f"animate: frames and fps must be >= 1, got frames={frames}, fps={fps}")
    if not len(res):
        raise ValueError("animate: the result has no samples")
    from ._plot_base import _matplotlib

    _matplotlib()
    path = Path(path)
    writer = _writer(path, fps)
    idx = np.unique(np.linspace(0, len(res) - 1, min(frames, len(res))).round().astype(int))
    tips, tips_des = world_positions(res.q) * MM, world_positions(res.q_des) * MM
    forces = world_forces(res.force)
    peak = float(np.nanmax(np.linalg.norm(forces, axis=-1), initial=0.0))
    scale = force_scale if force_scale is not None else (0.015 / peak if peak > 0 else 0.0)
    fig = file_figure(figsize=(5.5, 5.5), layout="constrained")
    a = fig.subplots()
    _draw_scene(a, res, tips, tips_des)
    trails = [a.plot([], [], color=f"C{i}", lw=1.5, label=_finger_label(i))[0] for i in range(N_FINGERS)]
    dots = a.scatter(tips[0, :, 0], tips[0, :, 1], c=[f"C{i}" for i in range(N_FINGERS)], s=40, zorder=3)
    arrows = a.quiver(tips[0, :, 0], tips[0, :, 1], np.zeros(N_FINGERS), np.zeros(N_FINGERS),
                      angles="xy", scale_units="xy", scale=1.0, color="C3", width=0.008, zorder=4)
    clock = a.text(0.03, 0.97, "", transform=a.transAxes, va="top", family="monospace")
    a.legend(loc="lower right", fontsize="small")
    tmp = path.with_name(f".{path.stem}.{os.getpid()}.tmp{path.suffix}")
    try:
        with writer.saving(fig, str(tmp), dpi):
            for k in idx:
                for i, line in enumerate(trails):
                    line.set_data(tips[: k + 1, i, 0], tips[: k + 1, i, 1])
                dots.set_offsets(tips[k])
                arrows.set_offsets(tips[k])
                f = np.nan_to_num(forces[k]) * scale * MM
                arrows.set_UVC(f[:, 0], f[:, 1])
                norms = np.linalg.norm(np.nan_to_num(forces[k]), axis=-1)
                clock.set_text(f"t = {res.t[k]:6.3f} s\n|lambda| = "
                               + " ".join(f"{n:.2f}" for n in norms) + " N")
                writer.grab_frame()
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()
    return path


def _draw_scene(a: Any, res: Result, tips: np.ndarray, tips_des: np.ndarray) -> None:
    """The still parts: the object (the default disc, or the contact points), the desired
    paths, the limits and the labels."""
    points = _expanded(res, "contact", "points")
    if np.allclose(points, DEFAULT_CONTACT_POINTS):
        th = np.linspace(0.0, 2.0 * math.pi, 256)
        a.fill(OBJECT_RADIUS * MM * np.cos(th), OBJECT_RADIUS * MM * np.sin(th), color="0.85",
               zorder=0, label="object")
    contact = world_positions(points) * MM
    a.plot(contact[:, 0], contact[:, 1], "kx", ms=7, label="contact points")
    for i in range(N_FINGERS):
        a.plot(tips_des[:, i, 0], tips_des[:, i, 1], ":", color="k", lw=0.8,
               label="desired path" if i == 0 else None)
    reach = START_RADIUS * MM * 1.15
    a.set_xlim(-reach, reach)
    a.set_ylim(-reach, reach)
    a.set_aspect("equal")
    a.set_xlabel("world x [mm]")
    a.set_ylabel("world y [mm]")
    a.set_title(f"Grasp, top view ({res.config.controller.kind}); arrows: contact force")
    a.grid(True, alpha=0.3)
