"""Gain tuning with optuna (``pip install 'gripcore[tune]'``) and a fair comparison of
controllers.

    import gripcore
    cfg = gripcore.presets.paper_case2("pd").replace("sim.t_end", 2.0)
    tr = gripcore.tune(cfg, objective="claims", objects=16, trials=100, seed=0,
                       storage="sqlite:///study.db")
    tr.best_config.to_toml("best.toml"); tr.best_value, tr.baseline_value
    tr.evaluate(32, seed=1)        # held-out objects: one row each, baseline and tuned
    cmp = gripcore.compare_tuned(cfg, controllers=["pd", "critic"], trials=40, seeds=3,
                                 train=4, test=24)
    print(cmp.to_markdown())

The parts: :mod:`~gripcore.tuning.space` (what is searched), :mod:`~gripcore.tuning.objectives`
(what is minimised), :mod:`~gripcore.tuning.objects` (over which objects),
:mod:`~gripcore.tuning.study` (:func:`tune`), :mod:`~gripcore.tuning.result`
(:class:`TuneResult`), :mod:`~gripcore.tuning.compare` (:func:`compare_tuned`).
"""

from __future__ import annotations

from .compare import CompareResult, compare_tuned
from .objectives import OBJECTIVES
from .objects import DEFAULT_OBJECTS
from .result import TuneResult
from .space import GAINS, SHARED, default_space
from .study import tune

__all__ = [
    "DEFAULT_OBJECTS",
    "GAINS",
    "OBJECTIVES",
    "SHARED",
    "CompareResult",
    "TuneResult",
    "compare_tuned",
    "default_space",
    "tune",
]
