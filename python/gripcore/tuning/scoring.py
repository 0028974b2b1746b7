"""Running a set of configs and scoring them: shared by :func:`~gripcore.tuning.tune`,
:meth:`~gripcore.tuning.TuneResult.evaluate` and :func:`~gripcore.tuning.compare_tuned`."""

from __future__ import annotations

from typing import Any, Callable, Sequence

import numpy as np

from ..config import Config
from ..study.executors import run_all
from .objectives import cost

__all__ = ["run_records", "score", "success"]


def run_records(
    configs: Sequence[Config], keep: bool, threads: int | None, pool: Any
) -> list[dict[str, Any]]:
    """Every config's record (metrics, divergence, warnings; the Result when ``keep``):
    one core batch (``simulate_many``) here, or batches on ``pool``."""
    size = None if pool is not None else max(1, len(configs))
    return run_all(list(configs), pool, keep, threads, size, False)


def score(
    configs: Sequence[Config],
    fn: Callable[[dict[str, Any], Any], float],
    keep: bool,
    threads: int | None,
    pool: Any,
) -> tuple[np.ndarray, list[dict[str, Any]]]:
    """Each config's cost (NaN where its run diverged), and the records."""
    recs = run_records(configs, keep, threads, pool)
    costs = np.array([cost(r, c, fn) for r, c in zip(recs, configs)], dtype=float)
    return costs, recs


def success(rec: dict[str, Any], cfg: Config) -> bool:
    """A run meets the paper's claims on its object: it did not diverge; every axis
    touched (C2); the error after 1 s stayed in the settling band (C1); no finger went
    deeper than the band (C2, no damage); every axis's final force is within 5 % of
    ``lambda_d`` (C4). Where the run reports ``grasp_held`` (an [object] shape), it must
    hold too."""
    if rec["divergence"] is not None:
        return False
    m = rec["metrics"]
    band = float(m["settling_band"])
    desired = np.broadcast_to(np.asarray(cfg.get("force.desired"), dtype=float), (6,))
    ok = (
        bool(np.all(np.asarray(m["contact_made"], dtype=bool)))
        and float(m["max_tracking_error_after_1s"]) <= band
        and float(m["max_penetration"]) <= band
        and bool(np.all(np.asarray(m["final_force_error"], dtype=float) <= 0.05 * desired))
    )
    if "grasp_held" in m:
        ok = ok and bool(np.all(np.asarray(m["grasp_held"], dtype=bool)))
    return ok
