"""Running simulations: :func:`simulate` and :func:`simulate_many`.

Both hand :meth:`Config.to_core` dicts to the native core ``gripcore._core`` (which
releases the GIL for the run), wrap the output in :class:`~gripcore.result.Result`, turn
the core's warnings into :class:`~gripcore.errors.GripcoreWarning` and raise
:class:`~gripcore.errors.SimulationDiverged` (carrying the partial result) when a run's
state stopped being finite.
"""

from __future__ import annotations

import warnings
from typing import Any, Iterable, Mapping

from . import _core
from ._sources import ConfigLike, coerce_config
from .config import Config
from .errors import ConfigError, GripcoreWarning, SimulationDiverged, in_context
from .result import Result

__all__ = ["ConfigLike", "coerce_config", "simulate", "simulate_many"]


def _finish(out: Mapping[str, Any], cfg: Config, stacklevel: int) -> Result:
    res = Result(out, cfg)
    for msg in res.warnings:
        warnings.warn(msg, GripcoreWarning, stacklevel=stacklevel + 1)
    if res.divergence is not None:
        d = res.divergence
        raise SimulationDiverged(d["t"], d["axis"], d["quantity"], result=res, message=d.get("message"))
    return res


def simulate(cfg: ConfigLike) -> Result:
    """Run one simulation.

    Args:
        cfg: a :class:`Config`, a nested dict, a path to a TOML file, or a preset's name.

    Raises:
        ConfigError: the config is invalid (``.errors`` lists every violation).
        SimulationDiverged: the state stopped being finite; ``.result`` holds the run so far.
    """
    cfg = coerce_config(cfg)
    out = _core.simulate(cfg.to_core())
    return _finish(out, cfg, stacklevel=2)


def simulate_many(cfgs: Iterable[ConfigLike], threads: int | None = None) -> list[Result]:
    """Run several simulations in parallel in the core (``threads``: worker count,
    ``None`` = the core's default). Results come back in input order.

    Raises:
        ConfigError: a config is invalid (the message names its index, ``configs[1]: ...``).
        SimulationDiverged: for the first (in input order) run that diverged.
    """
    configs = []
    for i, c in enumerate(cfgs):
        try:
            configs.append(coerce_config(c))
        except ConfigError as e:
            raise in_context(e, f"configs[{i}]") from None
    outs = _core.simulate_many([c.to_core() for c in configs], threads)
    results = []
    for out, cfg in zip(outs, configs):  # a loop, not a comprehension: keeps stacklevel exact
        results.append(_finish(out, cfg, stacklevel=2))
    return results
