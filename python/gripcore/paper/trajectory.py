"""What the judges of :mod:`.claims` read: a run's logged arrays (:class:`Trajectory`) and
the measurements made on them: the approach error per axis, each axis's travel, the gap
to the contact point that decides a touch, the excursion after touching, the force's
settling time."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Optional

import numpy as np

from ..result import Result

__all__ = ["Trajectory", "approach_errors", "axis_gaps", "force_settling_time", "stop_excursion", "travel"]


@dataclass(frozen=True)
class Trajectory:
    """What the judges read: logged ``t`` ``(n,)``, ``q``, ``q_des``, ``force``,
    ``force_des`` ``(n, 6)``, the contact points ``(6,)``, the path's duration and the band,
    m. ``touched`` (6 bools) and ``touch_time`` (6, s; ``inf`` if never) come from the
    core's every-step metrics when built from a :class:`Result`; by hand they default to
    what the log shows (``q > qs``)."""

    t: np.ndarray
    q: np.ndarray
    q_des: np.ndarray
    force: np.ndarray
    force_des: np.ndarray
    points: np.ndarray
    path_end: float
    band: float
    touched: Optional[np.ndarray] = None
    touch_time: Optional[np.ndarray] = None

    @classmethod
    def from_result(cls, res: Result) -> "Trajectory":
        points = np.broadcast_to(np.asarray(res.config.to_core()["contact"]["points"], float), 6)
        return cls(
            t=res.t, q=res.q, q_des=res.q_des, force=res.force, force_des=res.force_des,
            points=np.array(points), path_end=float(res.config.reference.duration),
            band=float(res.metrics["settling_band"]),
            touched=np.asarray(res.metrics["contact_made"], dtype=bool),
            touch_time=np.asarray(res.metrics["contact_time"], dtype=float),
        )

    @classmethod
    def of(cls, x: "Result | Trajectory") -> "Trajectory":
        return x if isinstance(x, Trajectory) else cls.from_result(x)

    def upto(self, horizon: float) -> "Trajectory":
        """The trajectory up to ``horizon`` (touches after it do not count)."""
        keep = self.t <= horizon + 1e-9
        touched, touch_time = self.touched, self.touch_time
        if touch_time is not None:
            touched = np.isfinite(touch_time) & (touch_time <= horizon + 1e-9)
            touch_time = np.where(touched, touch_time, np.inf)
        return Trajectory(self.t[keep], self.q[keep], self.q_des[keep], self.force[keep],
                          self.force_des[keep], self.points, self.path_end, self.band,
                          touched, touch_time)

    @property
    def horizon(self) -> float:
        return float(self.t[-1])

    def contact(self) -> tuple[np.ndarray, np.ndarray]:
        """Per axis: touched (bool) and the time of the first touch (``inf`` if never)."""
        if self.touched is not None and self.touch_time is not None:
            return np.asarray(self.touched, bool), np.asarray(self.touch_time, float)
        inside = self.q > self.points
        touched = inside.any(axis=0)
        first = np.where(touched, self.t[np.argmax(inside, axis=0)], np.inf)
        return touched, first

    def overshoot(self) -> float:
        """``max(q - qs)`` over every axis and time, m: how far past (> 0) or short of (< 0)
        its contact point the deepest axis went."""
        return float(np.max(axis_gaps(self)))


def axis_gaps(tr: Trajectory) -> np.ndarray:
    """Per axis, ``max(q - qs)`` over the log, m: past (> 0) or short of (< 0) the contact
    point. An axis the core saw touch between two logged samples counts as gap 0."""
    gap = np.max(tr.q - tr.points, axis=0)
    touched, _ = tr.contact()
    return np.where(touched & (gap <= 0.0), 0.0, gap)


def travel(tr: Trajectory) -> np.ndarray:
    """Per axis, the length of the desired path, ``max(q_d) - min(q_d)``, m."""
    return np.ptp(tr.q_des, axis=0)


def approach_errors(tr: Trajectory, converged_by: float) -> np.ndarray:
    """Per axis, the largest ``|q - q_d|`` over ``converged_by <= t <`` the axis's first
    contact (and the path's end), m; ``nan`` where that window is empty."""
    _, first = tr.contact()
    out = np.full(6, np.nan)
    for k in range(6):
        end = min(float(first[k]), tr.path_end, tr.horizon + 1e-12)
        mask = (tr.t >= converged_by) & (tr.t < end)
        if mask.any():
            out[k] = float(np.abs(tr.q[mask, k] - tr.q_des[mask, k]).max())
    return out


def stop_excursion(tr: Trajectory) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per axis: touched, deepest penetration ``max(q - qs)`` and farthest retreat
    ``max(qs - q)``, both from the first touch to the horizon (``nan`` if never touched), m."""
    touched, first = tr.contact()
    pen = np.full(6, np.nan)
    back = np.full(6, np.nan)
    for k in range(6):
        if touched[k]:
            after = tr.t >= first[k] - 1e-12
            if not after.any():
                after = tr.t >= tr.t[-1]
            d = tr.q[after, k] - tr.points[k]
            pen[k], back[k] = max(float(d.max()), 0.0), max(float((-d).max()), 0.0)
    return touched, pen, back


def force_settling_time(tr: Trajectory, tolerance: float) -> np.ndarray:
    """Per axis: the time from which ``|lambda - lambda_d| <= tolerance lambda_d`` holds to
    the horizon, s (``inf`` if it does not hold at the horizon; axes with ``lambda_d = 0``:
    ``nan``)."""
    ld = tr.force_des[-1]
    out = np.full(6, np.nan)
    for k in range(6):
        if ld[k] <= 0:
            continue
        ok = np.abs(tr.force[:, k] - tr.force_des[:, k]) <= tolerance * ld[k]
        if not ok[-1]:
            out[k] = np.inf
            continue
        bad = np.flatnonzero(~ok)
        out[k] = tr.t[0] if bad.size == 0 else tr.t[bad[-1] + 1]
    return out
