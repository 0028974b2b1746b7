""":class:`TuneResult`: what :func:`~gripcore.tuning.tune` found, and its held-out test."""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

import numpy as np

from .._atomic import atomic_path
from ..config import Config
from ..sample import Fixed
from .objectives import aggregate as aggregate_costs
from .objects import object_set
from .scoring import score, success

__all__ = ["TuneResult"]


@dataclass
class TuneResult:
    """A finished (or resumed) tuning study.

    Attributes:
        study: the ``optuna.Study`` (its storage holds every trial).
        config: the config tuned from (its gains are the baseline).
        space: field -> distribution searched.
        objective: the objective's name; aggregate: ``"mean"``, ``"worst"`` or a quantile.
        objects: the training object set (Configs).
    """

    study: Any
    config: Config
    space: dict[str, Any]
    objective: str
    objects: list[Config]
    aggregate: Any
    cost_fn: Callable[[dict[str, Any], Any], float]
    needs_result: bool = False
    threads: int | None = None

    @property
    def best_params(self) -> dict[str, Any]:
        """The best trial's values of the space's fields (Fixed ones included)."""
        fixed = {f: d.value for f, d in self.space.items() if isinstance(d, Fixed)}
        return {**fixed, **self._best().params}

    def _best(self) -> Any:
        """The best trial, or a ValueError saying why there is none (every trial failed)."""
        from optuna.trial import TrialState

        trials = self.study.get_trials(deepcopy=False)
        if not any(t.state == TrialState.COMPLETE for t in trials):
            why = next((t.user_attrs["failed"] for t in trials if "failed" in t.user_attrs), None)
            raise ValueError(
                f"study {self.study.study_name!r} has no completed trial: all {len(trials)} "
                f"failed" + (f" (the first: {why})" if why else "")
            )
        return self.study.best_trial

    @property
    def best_config(self) -> Config:
        """``config`` with the best trial's values: ``tr.best_config.to_toml("best.toml")``."""
        return self.config.replace_many(self.best_params)

    @property
    def best_value(self) -> float:
        """The best trial's value (lower is better)."""
        return float(self._best().value)

    @property
    def baseline_value(self) -> float:
        """The objective of ``config``'s own gains over the same objects."""
        return float(self.study.user_attrs["baseline_value"])

    @property
    def n_failed(self) -> int:
        """Trials that failed (a run diverged, an invalid config, or cut by a kill)."""
        from optuna.trial import TrialState

        return sum(1 for t in self.study.get_trials(deepcopy=False) if t.state == TrialState.FAIL)

    @property
    def trials(self) -> Any:
        """Every trial as a pandas DataFrame (``study.trials_dataframe()``): number, value,
        ``params_<field>``, state, and the per-object costs."""
        return self.study.trials_dataframe()

    def evaluate(self, objects: Any = None, *, n_objects: int | None = None, seed: int = 1,
                 config: Config | None = None) -> Any:
        """The best config and the baseline on ``objects`` (the forms of
        :mod:`gripcore.tuning.objects`; None: the training set; held out: another seed
        or list). A DataFrame, one row per object: ``object``, ``baseline`` and ``tuned``
        costs (NaN where a run diverged) and ``baseline_success`` / ``tuned_success``
        (:func:`~gripcore.tuning.scoring.success`). ``df.attrs`` holds both aggregates."""
        import pandas as pd

        objs = self.objects if objects is None else object_set(self.config, objects, n_objects, seed)
        tuned = config if config is not None else self.best_config
        params = {f: tuned.get(f) for f in self.space}
        runs = [*objs, *(o.replace_many(params) for o in objs)]
        costs, recs = score(runs, self.cost_fn, self.needs_result, self.threads, None)
        n = len(objs)
        ok = [success(r, c) for r, c in zip(recs, runs)]
        df = pd.DataFrame({
            "object": np.arange(n),
            "baseline": costs[:n],
            "tuned": costs[n:],
            "baseline_success": ok[:n],
            "tuned_success": ok[n:],
        })
        df.attrs["baseline"] = aggregate_costs(costs[:n], self.aggregate)
        df.attrs["tuned"] = aggregate_costs(costs[n:], self.aggregate)
        return df

    def save(self, path: str | os.PathLike[str]) -> Path:
        """Write :attr:`best_config` as TOML, atomically; returns the path."""
        path = Path(path)
        with atomic_path(path) as tmp:
            self.best_config.to_toml(tmp)
        return path

    def plot_history(self) -> Any:
        """optuna's optimisation history (matplotlib Axes; needs gripcore[plot])."""
        from optuna.visualization.matplotlib import plot_optimization_history

        return plot_optimization_history(self.study)

    def plot_importances(self) -> Any:
        """optuna's parameter importances (matplotlib Axes; needs scikit-learn-free fANOVA
        of optuna, and at least two completed trials)."""
        from optuna.visualization.matplotlib import plot_param_importances

        return plot_param_importances(self.study)

    def __repr__(self) -> str:
        return (f"<TuneResult {self.objective} ({self.aggregate}) over {len(self.objects)} objects, "
                f"{len(self.study.trials)} trials: best {self.best_value:.4g}, "
                f"baseline {self.baseline_value:.4g}>")
