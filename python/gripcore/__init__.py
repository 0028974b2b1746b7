"""gripcore: a three-finger gripper (six axes, LuGre friction, contact) under the
adaptive-critic hybrid position/force controller of Jagannathan & Galan and its baselines.

    import gripcore
    cfg = gripcore.presets.paper_case2(controller="critic")   # or Config(...), a dict, a TOML path
    res = gripcore.simulate(cfg)
    res.metrics["rms_tracking_error"]; res.plot("forces").savefig("forces.png")
    sw = gripcore.sweep(cfg, grid={"controller.Kv": [10, 20, 40]}, runs=10, seed=1)
    sw.metrics                                                  # pandas DataFrame, one row a run

The simulation runs in the Rust core ``gripcore._core``, which also owns the configuration's
schema (every field, default, unit, rule and word) and validates every config. This package
is laid out by role: :mod:`~gripcore.config` (:class:`Config`), :mod:`~gripcore.simulate`,
:mod:`~gripcore.result`, :mod:`~gripcore.errors`, :mod:`~gripcore.plot` (needs
``pip install 'gripcore[plot]'``), :mod:`~gripcore.study` (sweeps: ``pip install
'gripcore[sweep]'``), :mod:`~gripcore.paper` (presets, claims, reproduction) and
:mod:`~gripcore.cli`.
"""

from __future__ import annotations

import sys

from . import plot
from ._version import __version__
from .config import Config
from .errors import ConfigError, GripcoreWarning, ResultFileError, SimulationDiverged
from .paper import presets
from .result import Result, load
from .simulate import simulate, simulate_many
from .study import SweepResult, sweep

# ``gripcore.presets`` is gripcore.paper.presets, under its old name too for ``import``.
sys.modules[f"{__name__}.presets"] = presets

__all__ = [
    "Config",
    "ConfigError",
    "GripcoreWarning",
    "Result",
    "ResultFileError",
    "SimulationDiverged",
    "SweepResult",
    "__version__",
    "load",
    "plot",
    "presets",
    "simulate",
    "simulate_many",
    "sweep",
]
