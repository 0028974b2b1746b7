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


def simulate(cfg: ConfigLike, plant: Any = None) -> Result:
    """Run one simulation.

    Args:
        cfg: a :class:`Config`, a nested dict, a path to a TOML file, or a preset's name.
        plant: ``None`` (gripcore's own plant, in the config's mode), or any object with
            ``reset(cfg) -> (q, v, force)`` and ``step(tau, dt) -> (q, v, force)``
            (arrays of 6): gripcore's loop then runs against it (reference, controller,
            sensor noise, metrics, divergence checks), every ``1 / sim.control_rate`` s
            (``sim.dt`` in continuous mode) reading the sensors, updating the controller,
            then stepping, in that order. A plant
            that also has ``internals() -> (z, friction)`` feeds the exact model and a
            critic with ``z_source = 'true'``; without it ``z`` and ``f_true`` are NaN,
            ``exact`` is refused and such a critic takes ``z`` from its observer (with a
            warning). ``reset`` gets the :class:`Config`.

    Raises:
        ConfigError: the config is invalid (``.errors`` lists every violation).
        SimulationDiverged: the state stopped being finite; ``.result`` holds the run so far.
    """
    cfg = coerce_config(cfg)
    if plant is not None:
        return _finish(_core.simulate_plant(cfg.to_core(), plant, cfg), cfg, stacklevel=2)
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
