"""The paper's simulation claims (Section IV), each turned into a measurement with a
verdict fixed before any run: *reproduced*, *partly* or *not reproduced*.

A judge reads a :class:`Trajectory` (the logged arrays a claim is about), so each can be
tested on a trajectory made by hand. Every threshold is a constant of this module, set
once from the paper's words and the task, never from the results; each says why:

- :data:`BAND_PERCENT` = 2 %: "close to zero" and "no damage" both mean within the core's
  settling band (``settling_band``: 2 % of the longest path, 0.97 mm with the preset geometry), the
  usual 2 % settling criterion of control engineering, on the task's own scale.
- :data:`CONVERGED_BY` = 1 s: the paper's "within a very short time of 1 s".
- :data:`PD_FACTOR` = 2: the paper says the NN "significantly" reduces the tracking error
  of PD; an error at most half of PD's is the smallest reduction we call significant.
- :data:`FORCE_TOLERANCE` = 5 % of ``lambda_d``: the usual 5 % settling band for a force.
- :data:`HORIZON` = 12 s: the paper's path takes 10 s and the text we hold does not give
  the time axis of Figs. 3-9; gripcore's presets run 12 s (the path and 2 s of holding).
  A judge reads the run up to the horizon only, so a longer run cannot change a verdict.
- :data:`RUNAWAY` = 0.1 m: twice the fingers' 50 mm stroke; an error that large means
  the model has left the mechanism, so a run past it fails every claim it enters, and a
  run may stop there (the as-printed critic's runaway screen).
- :data:`FORCE_DWELL` = 1 s: "the actual force tends to be equal to the desired force"
  asks for a force that has settled, not one that crosses the band at the last sample:
  the force must enter the band and stay in it at least the last second of the horizon.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Mapping, Optional

import numpy as np

from ..result import Result

__all__ = [
    "BAND_PERCENT", "CONVERGED_BY", "Claim", "FORCE_DWELL", "FORCE_TOLERANCE", "HORIZON",
    "PD_FACTOR", "RUNAWAY", "SPECS", "at_horizon", "TEXTS", "Trajectory", "VERDICTS", "approach_error", "evaluate",
    "force_settling_time",
]

REPRODUCED, PARTLY, NOT = "reproduced", "partly", "not reproduced"
VERDICTS = (REPRODUCED, PARTLY, NOT)
RANK = {REPRODUCED: 2, PARTLY: 1, NOT: 0, "n/a": -1}

BAND_PERCENT = 2
"""The band in % of the longest path (the core's ``settling_band``, which the judges read)."""
CONVERGED_BY = 1.0
"""s: the paper's "within about 1 s"."""
PD_FACTOR = 2.0
"""The critic's error after 1 s must be at most ``1 / PD_FACTOR`` of PD's ("significantly")."""
FORCE_TOLERANCE = 0.05
"""Fraction of ``lambda_d``: the force band."""
FORCE_TOLERANCE_PARTLY = 0.5
"""Fraction of ``lambda_d``: *partly* when the mean force error over the last second is
within it (and every axis is in contact at the horizon)."""
HORIZON = 12.0
"""s: the horizon every judge reads (the presets' ``t_end``; the path takes 10 s)."""
FORCE_DWELL = 1.0
"""s: the force must stay in its band at least this long before the horizon."""
RUNAWAY = 0.1
"""m: an error this large (twice the 50 mm stroke) has run away."""

#: The claims as the paper words them (Section IV).
TEXTS = {
    "C1": "Tracking errors of the NN controller converge close to zero within about 1 s",
    "C2": "The fingers stop at contact without damaging the object (Case 1)",
    "C3": "The PD controller does not track and does not make contact",
    "C4": "With the force loop the NN controller's force reaches the desired force (Case 2)",
    "C5": "Without the NN the force stays zero (Case 2, PD)",
}

#: How each judge decides, in words (the report prints them).
RULES = {
    "C1": f"for {CONVERGED_BY:g} s <= t < first contact (and the path's end), max abs(q - q_d) "
          f"within the band AND at most 1/{PD_FACTOR:g} of PD's; partly: one of the two",
    "C2": "every axis touches its contact point (lambda > 0) and from its first touch to the "
          "horizon stays within the band of it (no penetration, no bounce back); partly: every "
          "axis touches",
    "C3": "PD's max abs(q - q_d) after 1 s above the band AND no axis touches; partly: one of the two",
    "C4": f"every axis's force enters {FORCE_TOLERANCE * 100:g} % of lambda_d and stays there "
          f"from at most {HORIZON - FORCE_DWELL:g} s to the horizon {HORIZON:g} s; partly: every "
          f"axis in contact at the horizon and mean error over its last second within "
          f"{FORCE_TOLERANCE_PARTLY * 100:g} %",
    "C5": "PD's force is exactly 0 on every axis up to the horizon",
}


@dataclass(frozen=True)
class Claim:
    """One claim of the paper, what gripcore measured, the verdict, and the judge's score
    (smaller is better; ``nan`` if none)."""

    key: str
    text: str
    measured: str
    verdict: str
    score: float = float("nan")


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

    def upto(self, horizon: float = HORIZON) -> "Trajectory":
        """The trajectory up to ``horizon`` (touches after it do not count)."""
        keep = self.t <= horizon + 1e-9
        touched, touch_time = self.touched, self.touch_time
        if touch_time is not None:
            touched = np.isfinite(touch_time) & (touch_time <= horizon + 1e-9)
            touch_time = np.where(touched, touch_time, np.inf)
        return Trajectory(self.t[keep], self.q[keep], self.q_des[keep], self.force[keep],
                          self.force_des[keep], self.points, self.path_end, self.band,
                          touched, touch_time)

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
        its contact point the deepest axis went: the margin that decides a touch."""
        return float(np.max(self.q - self.points))


def at_horizon(x: "Result | Trajectory") -> Trajectory:
    """The trajectory a judge reads: ``x`` up to :data:`HORIZON`."""
    return (x if isinstance(x, Trajectory) else Trajectory.from_result(x)).upto(HORIZON)


_traj = at_horizon


def approach_error(x: "Result | Trajectory") -> float:
    """Largest ``|q - q_d|`` over ``1 s <= t <`` first contact (or the path's end), m;
    ``nan`` if that window is empty."""
    tr = _traj(x)
    _, first = tr.contact()
    end = min(float(np.min(first)), tr.path_end, float(tr.t[-1]) + 1e-12)
    mask = (tr.t >= CONVERGED_BY) & (tr.t < end)
    if not mask.any():
        return float("nan")
    return float(np.abs(tr.q[mask] - tr.q_des[mask]).max())


def _um(x: float) -> str:
    return f"{x * 1e6:+.3g} um"


def tracking_converges(critic: "Result | Trajectory", pd: "Result | Trajectory") -> Claim:
    """C1: after 1 s the critic's error stays in the band and is at most 1/PD_FACTOR of PD's."""
    tr = _traj(critic)
    e_nn, e_pd, b = approach_error(critic), approach_error(pd), tr.band
    in_band = bool(e_nn <= b)
    better = bool(e_nn * PD_FACTOR <= e_pd)
    verdict = REPRODUCED if (in_band and better) else PARTLY if (in_band or better) else NOT
    ratio = e_pd / e_nn if e_nn > 0 else float("inf")
    return Claim(
        "C1", TEXTS["C1"],
        f"max abs(e) for t >= 1 s before contact: {e_nn * 1e3:.3g} mm (band {b * 1e3:.3g} mm: "
        f"{'in' if in_band else 'out'}); PD {e_pd * 1e3:.3g} mm, PD/NN = {ratio:.3g} "
        f"(needs >= {PD_FACTOR:g})",
        verdict, e_nn,
    )


def stop_excursion(x: "Result | Trajectory") -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per axis: touched, deepest penetration ``max(q - qs)`` and farthest retreat
    ``max(qs - q)``, both from the first touch to the horizon (``nan`` if never touched), m."""
    tr = _traj(x)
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


def stops_at_contact(critic: "Result | Trajectory") -> Claim:
    """C2: every axis touches and stays within the band of its contact point to the horizon."""
    tr = _traj(critic)
    touched, pen, back = stop_excursion(tr)
    worst = float(np.nanmax(np.maximum(pen, back))) if touched.any() else float("inf")
    if touched.all() and worst <= tr.band:
        verdict = REPRODUCED
    elif touched.all():
        verdict = PARTLY
    else:
        verdict = NOT
    detail = (f"after touching: max penetration {np.nanmax(pen) * 1e3:.3g} mm, max bounce back "
              f"{np.nanmax(back) * 1e3:.3g} mm (band {tr.band * 1e3:.3g} mm)" if touched.any()
              else "never touches")
    return Claim(
        "C2", TEXTS["C2"],
        f"contact on {int(touched.sum())}/6 axes (deepest max(q - qs) {_um(tr.overshoot())}); {detail}",
        verdict, worst,
    )


def pd_fails(pd: "Result | Trajectory") -> Claim:
    """C3: PD tracks outside the band after 1 s and never touches."""
    tr = _traj(pd)
    touched, _ = tr.contact()
    e_pd, b = approach_error(pd), tr.band
    poor, no_contact = bool(e_pd > b), not touched.any()
    verdict = REPRODUCED if (poor and no_contact) else PARTLY if (poor or no_contact) else NOT
    return Claim(
        "C3", TEXTS["C3"],
        f"PD max abs(e) for t >= 1 s before contact: {e_pd * 1e3:.3g} mm (band {b * 1e3:.3g} mm); "
        f"contact on {int(touched.sum())}/6 axes (deepest max(q - qs) {_um(tr.overshoot())})",
        verdict, e_pd,
    )


def force_settling_time(x: "Result | Trajectory", tolerance: float = FORCE_TOLERANCE) -> np.ndarray:
    """Per axis: the time from which ``|lambda - lambda_d| <= tolerance lambda_d`` holds to
    the horizon, s (``inf`` if it does not hold at the horizon; axes with ``lambda_d = 0``:
    ``nan``)."""
    tr = _traj(x)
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


def last_second_force_error(x: "Result | Trajectory") -> np.ndarray:
    """Mean ``|lambda - lambda_d|`` over the horizon's last second, per axis, N."""
    tr = _traj(x)
    mask = tr.t >= tr.t[-1] - 1.0
    return np.abs(tr.force[mask] - tr.force_des[mask]).mean(axis=0)


def force_reached(critic: "Result | Trajectory") -> Claim:
    """C4: every axis's force settles in the 5 % band by ``HORIZON - FORCE_DWELL``."""
    tr = _traj(critic)
    ts = force_settling_time(tr)
    ld = tr.force_des[-1]
    active = ld > 0
    t_worst = float(np.max(ts[active])) if active.any() else float("nan")
    rel = float(np.max(last_second_force_error(tr)[active] / ld[active])) if active.any() else float("nan")
    in_contact = bool((tr.force[-1][active] > 0).all())
    horizon = min(HORIZON, float(tr.t[-1]))
    if np.isfinite(t_worst) and t_worst <= horizon - FORCE_DWELL:
        verdict = REPRODUCED
    elif in_contact and rel <= FORCE_TOLERANCE_PARTLY:
        verdict = PARTLY
    else:
        verdict = NOT
    when = "never (at the horizon)" if not np.isfinite(t_worst) else f"{t_worst:.3g} s"
    return Claim(
        "C4", TEXTS["C4"],
        f"force within {FORCE_TOLERANCE * 100:g} % of lambda_d on every axis from: {when} "
        f"(needs <= {horizon - FORCE_DWELL:g} s, horizon {horizon:g} s); mean error over the last "
        f"second up to {rel * 100:.3g} %; in contact at the horizon: {'yes' if in_contact else 'no'}",
        verdict, t_worst,
    )


def force_stays_zero(pd: "Result | Trajectory") -> Claim:
    """C5: PD's force is exactly zero up to the horizon."""
    tr = _traj(pd)
    peak = float(np.max(tr.force))
    touched, _ = tr.contact()
    return Claim(
        "C5", TEXTS["C5"],
        f"peak force {peak:.3g} N; contact on {int(touched.sum())}/6 axes "
        f"(deepest max(q - qs) {_um(tr.overshoot())})",
        REPRODUCED if peak == 0.0 and not touched.any() else NOT, peak,
    )


Judge = Callable[..., Claim]

#: Each claim: the runs it reads, as (case, controller), and its judge.
SPECS: tuple[tuple[str, tuple[tuple[str, str], ...], Judge], ...] = (
    ("C1", (("case1", "critic"), ("case1", "pd")), tracking_converges),
    ("C2", (("case1", "critic"),), stops_at_contact),
    ("C3", (("case1", "pd"),), pd_fails),
    ("C4", (("case2", "critic"),), force_reached),
    ("C5", (("case2", "pd"),), force_stays_zero),
)


def runaway(x: "Result | Trajectory") -> Optional[tuple[float, float]]:
    """``(t, max abs(e) so far)`` at the first sample where ``abs(q - q_d) > RUNAWAY``, or
    ``None``."""
    tr = x if isinstance(x, Trajectory) else Trajectory.from_result(x)
    big = np.abs(tr.q - tr.q_des).max(axis=1) > RUNAWAY
    if not big.any():
        return None
    i = int(np.argmax(big))
    return float(tr.t[i]), float(np.abs(tr.q - tr.q_des).max())


def evaluate(runs: Mapping[tuple[str, str], "Result | Trajectory"]) -> list[Claim]:
    """All claims from ``runs[(case, controller)]`` (cases ``"case1"``, ``"case2"``;
    controllers ``"critic"``, ``"pd"``). A claim whose run is missing (diverged) or ends
    before the horizon without running away is ``"n/a"``; one whose run ran away
    (:data:`RUNAWAY`) is *not reproduced*."""
    out = []
    for key, needed, judge in SPECS:
        missing = [f"{case} {ctrl}" for case, ctrl in needed if (case, ctrl) not in runs]
        if missing:
            out.append(Claim(key, TEXTS[key], "no result: " + ", ".join(missing) + " diverged", "n/a"))
            continue
        away = [(k, runaway(runs[k])) for k in needed]
        away = [(k, a) for k, a in away if a is not None]
        if away:
            (case, ctrl), (t, e) = away[0]
            out.append(Claim(key, TEXTS[key], f"{case} {ctrl} ran away: abs(e) > {RUNAWAY:g} m at "
                             f"t = {t:.3g} s (max {e:.3g} m by t = {_traj(runs[case, ctrl]).t[-1]:.3g} s)",
                             NOT, float("inf")))
            continue
        short = [f"{case} {ctrl}" for case, ctrl in needed if _traj(runs[case, ctrl]).t[-1] < HORIZON - 1e-9]
        if short:
            out.append(Claim(key, TEXTS[key], "run shorter than the horizon: " + ", ".join(short), "n/a"))
            continue
        out.append(judge(*(runs[k] for k in needed)))
    return out
