"""gripcore: a three-finger gripper (six axes, LuGre friction, contact) under the
adaptive-critic hybrid position/force controller of Jagannathan & Galan and its baselines.

    import gripcore
    cfg = gripcore.presets.paper_case2(controller="critic")   # or Config(...), a dict, a TOML path
    res = gripcore.simulate(cfg)
    res.metrics["rms_tracking_error"]; res.plot("forces").savefig("forces.png")
    ctl = gripcore.Controller(cfg); cmd = ctl.update(t, q, v, force)   # one tick, any loop
    gripcore.simulate(cfg, plant=my_plant)                      # gripcore's loop, your plant
    sw = gripcore.sweep(cfg, grid={"controller.Kv": [10, 20, 40]}, runs=10, seed=1)
    sw.metrics                                                  # pandas DataFrame, one row a run
    tr = gripcore.tune(cfg, objective="claims", objects=16, trials=100)   # gripcore[tune]
    res.axis("x1")["q"]; gripcore.AXES                          # one axis's columns, by name
    res.to_pandas(units="attrs"); res.to_xarray()               # labelled data, units kept

The simulation runs in the Rust core ``gripcore._core``, which also owns the configuration's
schema (every field, default, unit, rule and word) and validates every config. This package
is laid out by role: :mod:`~gripcore.config` (:class:`Config`), :mod:`~gripcore.simulate`,
:mod:`~gripcore.result`, :mod:`~gripcore.errors`, :mod:`~gripcore.plot` (needs
``pip install 'gripcore[plot]'``), :mod:`~gripcore.study` (sweeps: ``pip install
'gripcore[sweep]'``), :mod:`~gripcore.paper` (presets, claims, reproduction),
:mod:`~gripcore.sample` (distributions over any field), :mod:`~gripcore.tuning` (``tune``,
``compare_tuned``: ``pip install 'gripcore[tune]'``), :mod:`~gripcore.grasp` (the grasp
metrics of a shaped object), :mod:`~gripcore.provenance` (the version and config fingerprint
every artifact records), :mod:`~gripcore.result_file` (the result file's format),
:mod:`~gripcore.mujoco` (the same gripper in MuJoCo, imported on first use),
:mod:`~gripcore.gym` (a Gymnasium environment: ``pip install 'gripcore[gym]'``, imported on
first use) and :mod:`~gripcore.cli`.
"""

import importlib as _importlib
import sys as _sys

from . import plot, sample
from ._axes import AXES
from ._core import Command, Controller, ControllerBatch, Friction, Plant, PlantBatch
from ._version import __version__
from .config import Config
from .errors import ConfigError, GripcoreWarning, ResultFileError, SimulationDiverged
from .paper import presets
from .result import Result, load
from .simulate import simulate, simulate_many
from .study import SweepResult, load_sweep, sweep
from .tuning import CompareResult, TuneResult, compare_tuned, tune

# ``gripcore.presets`` is gripcore.paper.presets, under its old name too for ``import``.
_sys.modules[f"{__name__}.presets"] = presets


def __getattr__(name: str) -> object:
    # ``gripcore.mujoco`` on first use: importing it needs no MuJoCo, running it does.
    if name == "mujoco":
        return _importlib.import_module(f"{__name__}.mujoco")
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")

__all__ = [
    "AXES",
    "Command",
    "CompareResult",
    "Config",
    "ConfigError",
    "Controller",
    "ControllerBatch",
    "Friction",
    "GripcoreWarning",
    "Plant",
    "PlantBatch",
    "Result",
    "ResultFileError",
    "SimulationDiverged",
    "SweepResult",
    "TuneResult",
    "__version__",
    "compare_tuned",
    "load",
    "load_sweep",
    "plot",
    "presets",
    "sample",
    "simulate",
    "simulate_many",
    "sweep",
    "tune",
]
