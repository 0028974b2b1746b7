"""What a tuning study minimises: a cost per run from its metrics, and one number per
trial over the object set.

Built-in objectives (:data:`OBJECTIVES`), each a cost in the metric's unit, lower better:

- ``"tracking"``: ``rms_tracking_error`` (m);
- ``"tracking_after_1s"``: ``max_tracking_error_after_1s`` (m), the paper's C1 measure;
- ``"force"``: the mean over the axes of ``final_force_error`` (N), C4's;
- ``"damage"``: ``max_penetration`` (m), how far a finger went into the object, C2's;
- ``"overshoot"``: the largest ``force_overshoot`` (N), the peak force above ``lambda_d``;
- ``"claims"``: the paper's claims as one cost, each term 1 at its threshold:
  ``max_tracking_error_after_1s / settling_band`` (C1) + ``max_penetration /
  settling_band`` (C2) + ``mean(final_force_error) / mean(lambda_d)`` (C4) + the fraction
  of axes that never touch (C2, C4);
- ``"grasp_held"``: ``1 - grasp_held``, where the run has an ``[object]`` shape that
  reports whether the grasp held (an error where no run reports it).

Any other metric's name is an objective too (a per-axis metric: its mean over the axes),
and so is a callable ``f(result) -> float`` of a run's :class:`~gripcore.result.Result`.
A run that diverged, or whose cost is not finite, fails its trial.

Over the object set a trial's value is ``aggregate`` of its runs' costs: ``"mean"``,
``"worst"`` (the largest) or a quantile ``0 < q < 1`` (``0.9``: the 90th percentile).
"""

from __future__ import annotations

from typing import Any, Callable, Mapping, Sequence, Union

import numpy as np

__all__ = ["OBJECTIVES", "Objective", "aggregate", "cost", "resolve_objective"]

Objective = Union[str, Callable[[Any], float]]


def _mean(m: Mapping[str, Any], name: str) -> float:
    if name not in m:
        raise KeyError(name)
    return float(np.mean(np.asarray(m[name], dtype=float)))


def _claims(m: Mapping[str, Any], cfg: Any) -> float:
    band = float(m["settling_band"])
    desired = float(np.mean(np.asarray(cfg.get("force.desired"), dtype=float))) or 1.0
    touched = np.asarray(m["contact_made"], dtype=bool)
    return (
        float(m["max_tracking_error_after_1s"]) / band
        + float(m["max_penetration"]) / band
        + _mean(m, "final_force_error") / desired
        + float(1.0 - touched.mean())
    )


def _held(m: Mapping[str, Any], cfg: Any) -> float:
    if "grasp_held" not in m:
        raise ValueError(
            "objective 'grasp_held' needs runs that report the grasp_held metric: give the "
            "config an [object] shape"
        )
    return 1.0 - float(np.mean(np.asarray(m["grasp_held"], dtype=float)))


OBJECTIVES: dict[str, Callable[[Mapping[str, Any], Any], float]] = {
    "tracking": lambda m, c: float(m["rms_tracking_error"]),
    "tracking_after_1s": lambda m, c: float(m["max_tracking_error_after_1s"]),
    "force": lambda m, c: _mean(m, "final_force_error"),
    "damage": lambda m, c: float(m["max_penetration"]),
    "overshoot": lambda m, c: float(np.max(np.asarray(m["force_overshoot"], dtype=float))),
    "claims": _claims,
    "grasp_held": _held,
}
"""Objective name -> cost of a run from its metrics dict and its Config."""


def _number(name: str, value: Any) -> float:
    """A callable objective's value as a float: a TypeError unless it is a real number
    (NaN and inf are numbers: they fail the trial)."""
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        if not (isinstance(value, np.ndarray) and value.shape == () and value.dtype.kind in "iuf"):
            raise TypeError(f"objective {name}(result) must return a real number, got {value!r:.80}")
    return float(value)


def resolve_objective(objective: Objective) -> tuple[str, Callable[[dict[str, Any], Any], float], bool]:
    """``(name, cost(record, cfg), needs_result)`` for an objective: a built-in name, any
    metric's name, or a callable of a Result."""
    if callable(objective):
        fn = objective
        name = getattr(fn, "__name__", "objective")
        return name, (lambda rec, cfg: _number(name, fn(rec["result"]))), True
    if not isinstance(objective, str):
        raise TypeError(f"objective must be a name or a callable, got {objective!r}")
    if objective in OBJECTIVES:
        f = OBJECTIVES[objective]
        return objective, (lambda rec, cfg: f(rec["metrics"], cfg)), False

    def metric(rec: dict[str, Any], cfg: Any) -> float:
        try:
            return _mean(rec["metrics"], objective)
        except KeyError:
            known = ", ".join([*OBJECTIVES, *rec["metrics"]])
            raise ValueError(f"unknown objective {objective!r}: give one of {known} or a callable") from None

    return objective, metric, False


def cost(rec: dict[str, Any], cfg: Any, fn: Callable[[dict[str, Any], Any], float]) -> float:
    """A run's cost, or NaN when it diverged or its cost is not finite (a failed run)."""
    if rec["divergence"] is not None:
        return float("nan")
    c = fn(rec, cfg)
    return c if np.isfinite(c) else float("nan")


def check_aggregate(how: Any) -> Any:
    """``how`` if it is ``"mean"``, ``"worst"`` or a quantile in (0, 1), else a ValueError."""
    if how in ("mean", "worst"):
        return how
    if isinstance(how, float) and 0.0 < how < 1.0:
        return how
    raise ValueError(f"aggregate must be 'mean', 'worst' or a quantile in (0, 1), got {how!r}")


def aggregate(costs: Sequence[float], how: Any) -> float:
    """The trial's value over its objects' costs (NaN if any run failed)."""
    c = np.asarray(costs, dtype=float)
    if c.size == 0 or np.any(np.isnan(c)):
        return float("nan")
    if how == "mean":
        return float(c.mean())
    if how == "worst":
        return float(c.max())
    return float(np.quantile(c, float(how)))
