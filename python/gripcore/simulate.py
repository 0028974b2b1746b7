"""Running simulations: :func:`simulate` and :func:`simulate_many`.

Both hand :meth:`Config.to_core` dicts to the native core ``gripcore._core`` (which
releases the GIL for the run), wrap the output in :class:`~gripcore.result.Result`, turn
the core's warnings into :class:`~gripcore.errors.GripcoreWarning` and raise
:class:`~gripcore.errors.SimulationDiverged` (carrying the partial result) when a run's
state stopped being finite.
"""

from __future__ import annotations

import os
import warnings
from typing import Any, Iterable, Mapping, Union

from . import _core
from .config import Config, coerce_config
from .errors import GripcoreWarning, SimulationDiverged
from .result import Result

__all__ = ["ConfigLike", "simulate", "simulate_many"]

ConfigLike = Union[Config, Mapping[str, Any], str, "os.PathLike[str]"]
"""Anything :func:`~gripcore.config.coerce_config` accepts."""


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
        cfg: a :class:`Config`, a nested dict, or a path to a TOML file.

    Raises:
        ConfigError: a field has the wrong type or breaks a rule (named in the message).
        SimulationDiverged: the state stopped being finite; ``.result`` holds the run so far.
    """
    cfg = coerce_config(cfg)
    out = _core.simulate(cfg.to_core())
    return _finish(out, cfg, stacklevel=2)


def simulate_many(cfgs: Iterable[ConfigLike], threads: int | None = None) -> list[Result]:
    """Run several simulations in parallel in the core (``threads``: worker count,
    ``None`` = the core's default). Results come back in input order.

    Raises:
        SimulationDiverged: for the first (in input order) run that diverged.
    """
    configs = [coerce_config(c) for c in cfgs]
    outs = _core.simulate_many([c.to_core() for c in configs], threads)
    results = []
    for out, cfg in zip(outs, configs):  # a loop, not a comprehension: keeps stacklevel exact
        results.append(_finish(out, cfg, stacklevel=2))
    return results
