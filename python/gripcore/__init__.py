"""gripcore: a three-finger gripper (six axes, LuGre friction, contact) under the
adaptive-critic hybrid position/force controller of Jagannathan & Galan and its baselines.

    import gripcore
    cfg = gripcore.presets.paper_case2(controller="critic")   # or Config(...), a dict, a TOML path
    res = gripcore.simulate(cfg)
    res.metrics["rms_tracking_error"]; res.plot("forces").savefig("forces.png")
    sw = gripcore.sweep(cfg, grid={"controller.Kv": [10, 20, 40]}, runs=10, seed=1)
    sw.metrics                                                  # pandas DataFrame, one row a run

The simulation runs in the Rust core ``gripcore._core``; this package handles
configuration, results, sweeps and plots (plots need ``pip install 'gripcore[plot]'``,
sweeps ``pip install 'gripcore[sweep]'``).
"""

from __future__ import annotations

from importlib.metadata import PackageNotFoundError, version

from . import plot, presets
from .config import Config
from .errors import ConfigError, GripcoreWarning, SimulationDiverged
from .result import Result, load
from .simulate import simulate, simulate_many
from .sweep import SweepResult, sweep

try:
    __version__: str = version("gripcore")
except PackageNotFoundError:  # pragma: no cover - running from a source tree
    __version__ = "0.0.0"

__all__ = [
    "Config",
    "ConfigError",
    "GripcoreWarning",
    "Result",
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
