"""The paper's simulation claims (Section IV), each turned into a measurement with a
verdict fixed before any run: *reproduced*, *partly* or *not reproduced*.

Every threshold is set here, once, from the task and not from the results:

- ``band``: the settling band of the core's metrics (``settling_band``), 2 % of the longest path
  (0.97 mm with the preset geometry). "Close to zero" tracking and "no damage" both mean
  within the band.
- the approach phase: ``1 s <= t < first contact`` (and before the path ends), where
  the tracking error is a tracking error and not the penetration that the force loop asks
  for.
- force "reaches the desired force": the mean of ``|lambda - lambda_d|`` over the last
  second within 5 % of ``lambda_d`` (*partly*: contact on every axis and within 50 %).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping

import numpy as np

from ..result import Result

__all__ = ["Claim", "VERDICTS", "approach_error", "evaluate"]

REPRODUCED, PARTLY, NOT = "reproduced", "partly", "not reproduced"
VERDICTS = (REPRODUCED, PARTLY, NOT)
FORCE_TOLERANCE = 0.05
FORCE_TOLERANCE_PARTLY = 0.5

#: The claims as the paper words them (Section IV).
TEXTS = {
    "C1": "Tracking errors of the NN controller converge close to zero within about 1 s",
    "C2": "The fingers stop at contact without damaging the object (Case 1)",
    "C3": "The PD controller does not track and does not make contact",
    "C4": "With the force loop the NN controller's force reaches the desired force (Case 2)",
    "C5": "Without the NN the force stays zero (Case 2, PD)",
}


@dataclass(frozen=True)
class Claim:
    """One claim of the paper, what gripcore measured, and the verdict."""

    key: str
    text: str
    measured: str
    verdict: str


def band(res: Result) -> float:
    """The settling band: 2 % of the longest path, m."""
    return float(res.metrics["settling_band"])


def approach_error(res: Result) -> float:
    """Largest ``|q - q_d|`` over ``1 s <= t <`` first contact (or the end of the path), m."""
    first_contact = float(np.min(res.metrics["contact_time"]))
    end = min(first_contact, float(res.config.reference.duration), float(res.t[-1]) + 1e-12)
    mask = (res.t >= 1.0) & (res.t < end)
    if not mask.any():
        return float("nan")
    return float(np.abs(res.error[mask]).max())


def _contact_summary(res: Result) -> str:
    made = np.asarray(res.metrics["contact_made"], dtype=bool)
    return f"contact on {int(made.sum())}/6 axes"


def tracking_converges(critic: Result, pd: Result) -> Claim:
    e_nn, e_pd, b = approach_error(critic), approach_error(pd), band(critic)
    if e_nn <= b:
        verdict = REPRODUCED
    elif e_nn <= 0.5 * e_pd:
        verdict = PARTLY
    else:
        verdict = NOT
    return Claim(
        "C1",
        TEXTS["C1"],
        f"max abs(e) for t >= 1 s before contact: {e_nn * 1e3:.3g} mm (band {b * 1e3:.3g} mm; "
        f"PD: {e_pd * 1e3:.3g} mm)",
        verdict,
    )


def stops_at_contact(critic: Result) -> Claim:
    made = np.asarray(critic.metrics["contact_made"], dtype=bool)
    pen, b = float(critic.metrics["max_penetration"]), band(critic)
    if made.all() and pen <= b:
        verdict = REPRODUCED
    elif made.all():
        verdict = PARTLY
    else:
        verdict = NOT
    return Claim(
        "C2",
        TEXTS["C2"],
        f"{_contact_summary(critic)}; max penetration {pen * 1e3:.3g} mm (band {b * 1e3:.3g} mm)",
        verdict,
    )


def pd_fails(pd: Result) -> Claim:
    made = np.asarray(pd.metrics["contact_made"], dtype=bool)
    e_pd, b = approach_error(pd), band(pd)
    poor, no_contact = e_pd > b, not made.any()
    verdict = REPRODUCED if (poor and no_contact) else PARTLY if (poor or no_contact) else NOT
    return Claim(
        "C3",
        TEXTS["C3"],
        f"PD max abs(e) for t >= 1 s before contact: {e_pd * 1e3:.3g} mm (band {b * 1e3:.3g} mm); "
        f"{_contact_summary(pd)}",
        verdict,
    )


def last_second_force_error(res: Result) -> np.ndarray:
    """Mean ``|lambda - lambda_d|`` over the last second, per axis, N."""
    mask = res.t >= res.t[-1] - 1.0
    return np.abs(res.force[mask] - res.force_des[mask]).mean(axis=0)


def force_reached(critic: Result) -> Claim:
    err = last_second_force_error(critic)
    ld = critic.force_des[-1]
    rel = float(np.max(err / np.where(ld > 0, ld, np.inf)))
    made = np.asarray(critic.metrics["contact_made"], dtype=bool).all()
    if rel <= FORCE_TOLERANCE:
        verdict = REPRODUCED
    elif made and rel <= FORCE_TOLERANCE_PARTLY:
        verdict = PARTLY
    else:
        verdict = NOT
    return Claim(
        "C4",
        TEXTS["C4"],
        f"mean abs(lambda - lambda_d) over the last second: up to {rel * 100:.3g} % of lambda_d "
        f"(tolerance {FORCE_TOLERANCE * 100:.0f} %); {_contact_summary(critic)}",
        verdict,
    )


def force_stays_zero(pd: Result) -> Claim:
    peak = float(np.max(pd.force))
    return Claim(
        "C5",
        TEXTS["C5"],
        f"peak force {peak:.3g} N; {_contact_summary(pd)}",
        REPRODUCED if peak == 0.0 else NOT,
    )


#: Each claim: the runs it reads, as (case, controller), and how it is judged.
SPECS = (
    ("C1", (("case1", "critic"), ("case1", "pd")), tracking_converges),
    ("C2", (("case1", "critic"),), stops_at_contact),
    ("C3", (("case1", "pd"),), pd_fails),
    ("C4", (("case2", "critic"),), force_reached),
    ("C5", (("case2", "pd"),), force_stays_zero),
)


def evaluate(runs: Mapping[tuple[str, str], Result]) -> list[Claim]:
    """All claims from ``runs[(case, controller)]`` (cases ``"case1"``, ``"case2"``;
    controllers ``"critic"``, ``"pd"``). A claim whose runs are missing (diverged) is
    ``"n/a"``."""
    out = []
    for key, needed, judge in SPECS:
        missing = [f"{case} {ctrl}" for case, ctrl in needed if (case, ctrl) not in runs]
        if missing:
            out.append(Claim(key, TEXTS[key], "no result: " + ", ".join(missing) + " diverged", "n/a"))
        else:
            out.append(judge(*(runs[k] for k in needed)))
    return out
