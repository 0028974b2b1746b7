"""The paper's simulation claims (Section IV, and Remarks 2 and 3), each turned into a
measurement with a verdict fixed before any run: *reproduced*, *partly*, *on the edge* or
*not reproduced*.

A judge reads a :class:`Trajectory` (the logged arrays a claim is about), so each can be
tested on a trajectory made by hand; :func:`evaluate` cuts each run to the horizon of its
case first. Every threshold is a constant of this module, set once from the paper's words
and the task, never from the results; each says why:

- :data:`BAND_PERCENT` = 2 %: "close to zero" means within the usual 2 % settling band of
  control engineering, on each axis's own scale: 2 % of that axis's travel (C1a); "no
  damage" (C2) within 2 % of the longest path (the core's ``settling_band``, 0.97 mm).
- :data:`CONVERGED_BY` = 1 s: the paper's "within a very short time of 1 s".
- :data:`PD_FACTOR` = 2: the paper says the NN "significantly" reduces the tracking error
  of PD; an error at most half of PD's is the smallest reduction we call significant.
- :data:`GAP_TOLERANCE` = 20 um: a touch (``q > qs``) and a miss are told apart only by
  more than this. Pressed 20 um into the object the sensor reads ``ks * 20 um`` = 6 mN,
  1.2 % of ``lambda_d``, inside the 5 % force band, and the object's place is not known to
  20 um: a verdict that turns on a smaller gap is *on the edge*, with its gap printed.
- :data:`FORCE_TOLERANCE` = 5 % of ``lambda_d``: the usual 5 % settling band for a force.
- :data:`HORIZON` = 12 s: Case 1's horizon (the paper's 10 s path and 2 s of holding; the
  text we hold does not give the time axis of Figs. 3-9). Case 2 runs each reading over a
  horizon long enough for its forces to settle (``Reading.horizon``), stated in the verdict.
- :data:`RUNAWAY` = 0.1 m: twice the fingers' 50 mm stroke; an error that large means
  the model has left the mechanism, so a run past it fails every claim it enters, and a
  run may stop there (the as-printed critic's runaway screen).
- :data:`FORCE_DWELL` = 1 s: "the actual force tends to be equal to the desired force"
  asks for a force that has settled, not one that crosses the band at the last sample:
  the force must enter the band and stay in it at least the last second of the horizon.
- :data:`PEAK_OVERSHOOT` = 25 %: Remark 2 warns that overshoot of the force "may damage the
  object"; the force was chosen for the object, and a peak within a quarter above it
  (the overshoot of a damping ratio of 0.4, a common limit) is read as no damage;
  *partly* below twice ``lambda_d``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Mapping, Optional, Union

import numpy as np

from ..result import Result
from .trajectory import Trajectory, approach_errors, axis_gaps, travel
from .trajectory import force_settling_time as _settling
from .trajectory import stop_excursion as _excursion

__all__ = [
    "BAND_PERCENT", "CONVERGED_BY", "Claim", "FORCE_DWELL", "FORCE_TOLERANCE", "GAP_TOLERANCE",
    "HORIZON", "ON_EDGE", "PD_FACTOR", "PEAK_OVERSHOOT", "RUNAWAY", "SPECS", "TEXTS", "Trajectory",
    "VERDICTS", "approach_error", "at_horizon", "evaluate", "force_settling_time", "touch_state",
]

REPRODUCED, PARTLY, ON_EDGE, NOT = "reproduced", "partly", "on the edge", "not reproduced"
VERDICTS = (REPRODUCED, PARTLY, ON_EDGE, NOT)
RANK = {REPRODUCED: 3, PARTLY: 2, ON_EDGE: 1, NOT: 0, "n/a": -1}

BAND_PERCENT = 2
"""The band in % of each axis's travel (C1a) or of the longest path (C2, the core's ``settling_band``)."""
CONVERGED_BY = 1.0
"""s: the paper's "within about 1 s"."""
PD_FACTOR = 2.0
"""C1b: the critic's error after 1 s must be at most ``1 / PD_FACTOR`` of PD's ("significantly")."""
GAP_TOLERANCE = 20e-6
"""m: a touch or a miss by less than this is *on the edge*."""
FORCE_TOLERANCE = 0.05
"""Fraction of ``lambda_d``: the force band."""
FORCE_TOLERANCE_PARTLY = 0.5
"""Fraction of ``lambda_d``: C4 *partly* when the mean force error over the last second is
within it (and every axis is in contact at the horizon)."""
HORIZON = 12.0
"""s: Case 1's horizon (the presets' ``t_end``; the path takes 10 s)."""
FORCE_DWELL = 1.0
"""s: the force must stay in its band at least this long before the horizon."""
RUNAWAY = 0.1
"""m: an error this large (twice the 50 mm stroke) has run away."""
PEAK_OVERSHOOT = 0.25
"""Fraction of ``lambda_d``: the largest force overshoot read as no damage (Remark 2)."""

#: The claims as the paper words them.
TEXTS = {
    "C1a": "Tracking errors of the NN controller converge close to zero within about 1 s (Case 1)",
    "C1b": "The NN significantly reduces PD's tracking error (Case 1)",
    "C2": "The fingers stop at contact without damaging the object (Case 1)",
    "C3": "The PD controller does not track and does not make contact (Case 1)",
    "C4": "With the force loop the NN controller's force reaches the desired force (Case 2)",
    "C5": "Without the NN the force stays zero (Case 2, PD)",
    "C6": "In Case 2, as in Case 1, the tracking errors are very small",
    "R2": "Remark 2: no force overshoot that damages the object (Case 2)",
    "R3": "Remark 3: gain tuning can be avoided with the addition of an NN inner loop",
}

_TOL = f"gap tolerance {GAP_TOLERANCE * 1e6:g} um: within it, on the edge"
#: How each judge decides, in words (the report prints them).
RULES = {
    "C1a": f"on every axis, max abs(q - q_d) for {CONVERGED_BY:g} s <= t < its first contact (and the "
           f"path's end) within {BAND_PERCENT:g} % of that axis's travel; partly: within {BAND_PERCENT:g} % "
           f"of the longest path",
    "C1b": f"the critic's max abs(q - q_d) after {CONVERGED_BY:g} s at most 1/{PD_FACTOR:g} of PD's; "
           f"partly: below PD's",
    "C2": f"every axis touches (max(q - qs) > 0; {_TOL}) and from its first touch to the horizon "
          f"stays within the band of it; partly: every axis touches",
    "C3": f"PD's error after 1 s outside some axis's band AND no axis touches ({_TOL}); partly: one of the two",
    "C4": f"every axis's force enters {FORCE_TOLERANCE * 100:g} % of lambda_d and stays there from at "
          f"least {FORCE_DWELL:g} s before the Case 2 horizon (stated) to it; partly: every axis in contact "
          f"at the horizon and mean error over its last second within {FORCE_TOLERANCE_PARTLY * 100:g} %",
    "C5": f"no axis of PD touches up to the Case 2 horizon ({_TOL}); the peak force is printed",
    "C6": "C1a's rule on the critic's Case 2 run",
    "R2": f"the critic's peak Case 2 force at most {1 + PEAK_OVERSHOOT:g} lambda_d; partly: below 2 lambda_d",
    "R3": "at the same untuned gains, the critic reproduces its own claims (C1a, C2, C4, C6) where PD, "
          "judged alike, fails one; partly: the critic is no worse than PD on each and better on one",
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


Run = Union[Result, Trajectory]


def _traj(x: Run) -> Trajectory:
    return Trajectory.of(x)


def at_horizon(x: Run, horizon: float = HORIZON) -> Trajectory:
    """The trajectory a judge reads: ``x`` up to ``horizon``."""
    return _traj(x).upto(horizon)


def approach_error(x: Run) -> float:
    """Largest ``|q - q_d|`` over every axis for ``1 s <= t <`` its first contact (or the
    path's end), m; ``nan`` if every window is empty."""
    e = approach_errors(_traj(x), CONVERGED_BY)
    return float(np.nanmax(e)) if np.isfinite(e).any() else float("nan")


def force_settling_time(x: Run, tolerance: float = FORCE_TOLERANCE) -> np.ndarray:
    return _settling(_traj(x), tolerance)


def stop_excursion(x: Run) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    return _excursion(_traj(x))


def touch_state(tr: Trajectory, every: bool) -> tuple[Optional[bool], float]:
    """Did every axis (``every``) or any axis touch: ``True``, ``False``, or ``None`` when
    the deciding gap is within :data:`GAP_TOLERANCE`; and that gap, m (``every``: the
    shallowest axis's ``max(q - qs)``; else the deepest's)."""
    g = axis_gaps(tr)
    gap = float(g.min() if every else g.max())
    return (None if abs(gap) <= GAP_TOLERANCE else gap > 0), gap


def _either(verdict_of: Callable[[bool], str], touched: Optional[bool]) -> str:
    """The verdict given the touch, or, when the touch is on the edge, the verdict both
    readings agree on, else :data:`ON_EDGE`."""
    if touched is not None:
        return verdict_of(touched)
    a, b = verdict_of(True), verdict_of(False)
    return a if a == b else ON_EDGE


def _gap(gap: float) -> str:
    return f"gap {gap * 1e6:+.3g} um (tolerance {GAP_TOLERANCE * 1e6:g} um)"


def _per_axis_band(tr: Trajectory) -> tuple[np.ndarray, np.ndarray]:
    e = approach_errors(tr, CONVERGED_BY)
    return e, BAND_PERCENT / 100.0 * travel(tr)


def tracking_small(x: Run, key: str = "C1a") -> Claim:
    """C1a (and C6): every axis's error after 1 s within 2 % of its own travel."""
    tr = _traj(x)
    e, bands = _per_axis_band(tr)
    with np.errstate(invalid="ignore", divide="ignore"):
        ratio = np.where(bands > 0, e / bands, np.inf)
    k = int(np.nanargmax(ratio)) if np.isfinite(e).any() else 0
    worst, e_max = float(np.nanmax(ratio)), float(np.nanmax(e))
    verdict = REPRODUCED if worst <= 1.0 else PARTLY if e_max <= tr.band else NOT
    return Claim(key, TEXTS[key],
                 f"worst axis {k + 1}: max abs(e) after {CONVERGED_BY:g} s {e[k] * 1e3:.3g} mm against its band "
                 f"{bands[k] * 1e3:.3g} mm ({BAND_PERCENT:g} % of {bands[k] / BAND_PERCENT * 100e3:.3g} mm travel); "
                 f"largest error {e_max * 1e3:.3g} mm (band of the longest path {tr.band * 1e3:.3g} mm)",
                 verdict, worst)


def reduces_pd_error(critic: Run, pd: Run) -> Claim:
    """C1b: the critic's error after 1 s at most 1/PD_FACTOR of PD's."""
    e_nn, e_pd = approach_error(critic), approach_error(pd)
    ratio = e_pd / e_nn if e_nn > 0 else float("inf")
    verdict = REPRODUCED if ratio >= PD_FACTOR else PARTLY if ratio > 1.0 else NOT
    return Claim("C1b", TEXTS["C1b"],
                 f"max abs(e) after {CONVERGED_BY:g} s: NN {e_nn * 1e3:.3g} mm, PD {e_pd * 1e3:.3g} mm, "
                 f"PD/NN = {ratio:.3g} (needs >= {PD_FACTOR:g})", verdict, e_nn)


def stops_at_contact(critic: Run) -> Claim:
    """C2: every axis touches and stays within the band of its contact point to the horizon."""
    tr = _traj(critic)
    touched, gap = touch_state(tr, every=True)
    made, pen, back = _excursion(tr)
    worst = float(np.nanmax(np.maximum(pen, back))) if made.any() else float("inf")
    stays = worst <= tr.band
    verdict = _either(lambda t: (REPRODUCED if stays else PARTLY) if t else NOT, touched)
    detail = (f"after touching: max penetration {np.nanmax(pen) * 1e3:.3g} mm, max bounce back "
              f"{np.nanmax(back) * 1e3:.3g} mm (band {tr.band * 1e3:.3g} mm)" if made.any() else "never touches")
    return Claim("C2", TEXTS["C2"], f"contact on {int(made.sum())}/6 axes, shallowest axis {_gap(gap)}; {detail}",
                 verdict, worst)


def pd_fails(pd: Run) -> Claim:
    """C3: PD tracks outside some axis's band after 1 s and never touches."""
    tr = _traj(pd)
    e, bands = _per_axis_band(tr)
    poor = bool(np.nanmax(e / np.where(bands > 0, bands, np.inf)) > 1.0) if np.isfinite(e).any() else False
    touched, gap = touch_state(tr, every=False)
    verdict = _either(lambda t: REPRODUCED if (poor and not t) else PARTLY if (poor or not t) else NOT, touched)
    return Claim("C3", TEXTS["C3"],
                 f"PD max abs(e) after {CONVERGED_BY:g} s {np.nanmax(e) * 1e3:.3g} mm ("
                 f"{'outside' if poor else 'inside'} its axis's band); deepest axis {_gap(gap)}",
                 verdict, float(np.nanmax(e)))


def last_second_force_error(x: Run) -> np.ndarray:
    """Mean ``|lambda - lambda_d|`` over the horizon's last second, per axis, N."""
    tr = _traj(x)
    mask = tr.t >= tr.t[-1] - 1.0
    return np.abs(tr.force[mask] - tr.force_des[mask]).mean(axis=0)


def force_reached(critic: Run) -> Claim:
    """C4: every axis's force settles in the 5 % band at least FORCE_DWELL before the horizon."""
    tr = _traj(critic)
    ts = _settling(tr, FORCE_TOLERANCE)
    ld = tr.force_des[-1]
    active = ld > 0
    t_worst = float(np.max(ts[active])) if active.any() else float("nan")
    rel = float(np.max(last_second_force_error(tr)[active] / ld[active])) if active.any() else float("nan")
    in_contact = bool((tr.force[-1][active] > 0).all())
    horizon = tr.horizon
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


def force_stays_zero(pd: Run) -> Claim:
    """C5: no axis of PD touches up to the horizon (the gap tolerance decides)."""
    tr = _traj(pd)
    peak = float(np.max(tr.force))
    touched, gap = touch_state(tr, every=False)
    made, _ = tr.contact()
    return Claim("C5", TEXTS["C5"],
                 f"peak force {peak:.3g} N; contact on {int(made.sum())}/6 axes; deepest axis {_gap(gap)} "
                 f"(horizon {tr.horizon:g} s)",
                 _either(lambda t: NOT if t else REPRODUCED, touched), peak)


def peak_force(critic: Run) -> Claim:
    """R2: the critic's peak Case 2 force at most (1 + PEAK_OVERSHOOT) lambda_d."""
    tr = _traj(critic)
    ld = tr.force_des[-1]
    active = ld > 0
    if not active.any() or float(np.max(tr.force)) <= 0.0:
        return Claim("R2", TEXTS["R2"], "no force on any axis: the object is never grasped", NOT, float("inf"))
    rel = np.max(tr.force[:, active], axis=0) / ld[active]
    k = int(np.argmax(rel))
    worst = float(rel[k])
    verdict = REPRODUCED if worst <= 1 + PEAK_OVERSHOOT else PARTLY if worst < 2.0 else NOT
    t_peak = float(tr.t[int(np.argmax(tr.force[:, np.flatnonzero(active)[k]]))])
    return Claim("R2", TEXTS["R2"], f"peak force {worst:.3g} lambda_d ({worst * ld[active][k]:.3g} N at "
                 f"t = {t_peak:.3g} s; needs <= {1 + PEAK_OVERSHOOT:g})", verdict, worst)


def tuning_avoided(c1_nn: Run, c1_pd: Run, c2_nn: Run, c2_pd: Run) -> Claim:
    """R3: with the untuned preset gains the critic reproduces its claims where PD fails one."""
    def own(case1: Run, case2: Run) -> list[Claim]:
        return [tracking_small(case1), stops_at_contact(case1), force_reached(case2), tracking_small(case2, "C6")]
    nn, pd = own(c1_nn, c2_nn), own(c1_pd, c2_pd)
    a, b = [RANK[c.verdict] for c in nn], [RANK[c.verdict] for c in pd]
    if all(c.verdict == REPRODUCED for c in nn) and any(c.verdict != REPRODUCED for c in pd):
        verdict = REPRODUCED
    elif all(x >= y for x, y in zip(a, b)) and any(x > y for x, y in zip(a, b)):
        verdict = PARTLY
    else:
        verdict = NOT
    text = "; ".join(f"{c.key} NN {c.verdict}, PD {d.verdict}" for c, d in zip(nn, pd))
    return Claim("R3", TEXTS["R3"], text + " (the tuning study is the full test)", verdict,
                 float(sum(y - x for x, y in zip(a, b))))


Judge = Callable[..., Claim]

#: Each claim: the runs it reads, as (case, controller), and its judge.
SPECS: tuple[tuple[str, tuple[tuple[str, str], ...], Judge], ...] = (
    ("C1a", (("case1", "critic"),), tracking_small),
    ("C1b", (("case1", "critic"), ("case1", "pd")), reduces_pd_error),
    ("C2", (("case1", "critic"),), stops_at_contact),
    ("C3", (("case1", "pd"),), pd_fails),
    ("C4", (("case2", "critic"),), force_reached),
    ("C5", (("case2", "pd"),), force_stays_zero),
    ("C6", (("case2", "critic"),), lambda x: tracking_small(x, "C6")),
    ("R2", (("case2", "critic"),), peak_force),
    ("R3", (("case1", "critic"), ("case1", "pd"), ("case2", "critic"), ("case2", "pd")), tuning_avoided),
)
#: The claims about the critic alone: the ones "closest reading" ranks by.
CRITIC_CLAIMS = ("C1a", "C2", "C4", "C6", "R2")


def runaway(x: Run) -> Optional[tuple[float, float]]:
    """``(t, max abs(e) so far)`` at the first sample where ``abs(q - q_d) > RUNAWAY``, or
    ``None``."""
    tr = _traj(x)
    big = np.abs(tr.q - tr.q_des).max(axis=1) > RUNAWAY
    if not big.any():
        return None
    i = int(np.argmax(big))
    return float(tr.t[i]), float(np.abs(tr.q - tr.q_des).max())


def evaluate(runs: Mapping[tuple[str, str], Run], horizons: Optional[Mapping[str, float]] = None) -> list[Claim]:
    """All claims from ``runs[(case, controller)]`` (cases ``"case1"``, ``"case2"``;
    controllers ``"critic"``, ``"pd"``), each run cut to its case's horizon
    (``horizons``, default :data:`HORIZON` for both). A claim whose run is missing
    (diverged) or ends before the horizon without running away is ``"n/a"``; one whose
    run ran away (:data:`RUNAWAY`) is *not reproduced*."""
    hz = {"case1": HORIZON, "case2": HORIZON, **(horizons or {})}
    cut = {k: at_horizon(v, hz[k[0]]) for k, v in runs.items()}
    out = []
    for key, needed, judge in SPECS:
        missing = [f"{case} {ctrl}" for case, ctrl in needed if (case, ctrl) not in cut]
        if missing:
            out.append(Claim(key, TEXTS[key], "no result: " + ", ".join(missing) + " diverged", "n/a"))
            continue
        away = [(k, runaway(cut[k])) for k in needed]
        away = [(k, a) for k, a in away if a is not None]
        if away:
            (case, ctrl), (t, e) = away[0]
            out.append(Claim(key, TEXTS[key], f"{case} {ctrl} ran away: abs(e) > {RUNAWAY:g} m at "
                             f"t = {t:.3g} s (max {e:.3g} m by t = {cut[case, ctrl].t[-1]:.3g} s)",
                             NOT, float("inf")))
            continue
        short = [f"{case} {ctrl}" for case, ctrl in needed if cut[case, ctrl].t[-1] < hz[case] - 1e-9]
        if short:
            out.append(Claim(key, TEXTS[key], "run shorter than the horizon: " + ", ".join(short), "n/a"))
            continue
        out.append(judge(*(cut[k] for k in needed)))
    return out
