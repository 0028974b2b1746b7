"""The default geometry, as the core's default ``contact.points`` encode it.

The paper gives neither the object's size nor the fingers' start. gripcore's default: a disc
object of radius :data:`OBJECT_RADIUS` = 30 mm centred at the origin; three fingers at
:data:`FINGER_ANGLES_DEG` = 45°, 165°, 285° start :data:`START_RADIUS` = 80 mm from the
centre (50 mm outside the disc) and move radially inward. In each axis's own frame the
finger approaches its contact point in the + direction, starting at ``q = 0``; the contact
point is the distance travelled along that axis, so for the finger at angle θ

    qs_x = 0.05 |cos θ|,   qs_y = 0.05 |sin θ|        (m)

which is the core's default ``contact.points`` (:data:`DEFAULT_CONTACT_POINTS`). A point
``q`` of finger ``i`` in its own frame sits in the world at
``(START_RADIUS cos θ - sgn(cos θ) q_x, START_RADIUS sin θ - sgn(sin θ) q_y)``; the world
view of :func:`gripcore.plot.plot_paths` draws it so.
"""

from __future__ import annotations

from .. import _core

__all__ = ["DEFAULT_CONTACT_POINTS", "FINGER_ANGLES_DEG", "OBJECT_RADIUS", "START_RADIUS"]

_GEOMETRY = _core.geometry()

FINGER_ANGLES_DEG: tuple[float, float, float] = tuple(_GEOMETRY["finger_angles_deg"])
"""Angular positions of fingers 1, 2, 3 around the object, degrees (the core's)."""

OBJECT_RADIUS: float = float(_GEOMETRY["object_radius"])
"""Radius of the default disc object, m (the core's)."""

START_RADIUS: float = float(_GEOMETRY["start_radius"])
"""Distance of the fingers' start from the object's centre, m (the core's)."""

DEFAULT_CONTACT_POINTS: tuple[float, ...] = tuple(_GEOMETRY["default_contact_points"])
"""Contact point ``qs`` per axis (x1, y1, x2, y2, x3, y3), m: the core's default."""
