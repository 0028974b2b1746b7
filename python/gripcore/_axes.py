"""The six axes of the gripper and the fingers they belong to.

Axes are ordered ``(x1, y1, x2, y2, x3, y3)``: finger ``i`` (1-based) owns axes
``2*(i-1)`` (its x) and ``2*(i-1) + 1`` (its y).
"""

from __future__ import annotations

from . import _core

_GEOMETRY = _core.geometry()

AXES: tuple[str, ...] = tuple(_GEOMETRY["axes"])
"""Axis names, in the order every per-axis array uses."""

N_AXES: int = len(AXES)
"""Number of axes (6)."""

N_FINGERS: int = int(_GEOMETRY["fingers"])
"""Number of fingers (3), each with an x and a y axis."""


def axis_name(index: int) -> str:
    """Name of axis ``index`` (0-based), or ``"?"`` when it is out of range."""
    return AXES[index] if 0 <= index < N_AXES else "?"


def axis_index(name: str) -> int:
    """Index (0-based) of the axis called ``name`` (``"x1"`` ... ``"y3"``); a
    ``ValueError`` naming the axes for any other name."""
    try:
        return AXES.index(name)
    except ValueError:
        raise ValueError(f"unknown axis {name!r}: the axes are {', '.join(AXES)}") from None
