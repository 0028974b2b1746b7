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
from typing import Any, Iterable, Mapping

import numpy as np

from . import _core
from ._sources import ConfigLike, coerce_config
from .config import Config
from .errors import ConfigError, GripcoreWarning, SimulationDiverged, in_context
from .result import Result

__all__ = ["ON_ERROR", "ConfigLike", "coerce_config", "run_many", "simulate", "simulate_many"]


def _finish(out: Mapping[str, Any], cfg: Config, stacklevel: int) -> Result:
    res = Result(out, cfg)
    _warn(res, stacklevel + 1)
    if res.divergence is not None:
        raise _diverged(res)
    return res


def _warn(res: Result, stacklevel: int) -> None:
    """The run's warnings, raised with ``warnings.warn`` (never touching the filters)."""
    for msg in res.warnings:
        warnings.warn(msg, GripcoreWarning, stacklevel=stacklevel + 1)


def _diverged(res: Result, results: list[Result] | None = None) -> SimulationDiverged:
    d = res.divergence or {}
    return SimulationDiverged(
        d["t"], d["axis"], d["quantity"], result=res, message=d.get("message"), results=results
    )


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


ON_ERROR: tuple[str, ...] = ("raise", "return")
"""What :func:`simulate_many` does with a run that diverged."""


def _threads(threads: Any, runs: int) -> int | None:
    """``threads`` checked (a positive integer or None, not a bool) and bounded by the
    number of runs: a batch never builds more workers than it has runs."""
    if threads is None:
        return None
    if isinstance(threads, bool) or not isinstance(threads, (int, np.integer)) or threads < 1:
        raise ConfigError(f"threads must be a positive integer or None, got {threads!r}")
    return max(1, min(int(threads), runs))


def _configs(cfgs: Any) -> list[Config]:
    """The configs of a batch: a list (or other iterable) of config-likes, not one config."""
    if isinstance(cfgs, (str, bytes, os.PathLike, Mapping, Config)) or not isinstance(
        cfgs, Iterable
    ):
        raise TypeError(
            f"expected a list of configs, got {type(cfgs).__name__} "
            "(for one config: simulate(cfg) or simulate_many([cfg]))"
        )
    configs = []
    for i, c in enumerate(cfgs):
        try:
            configs.append(coerce_config(c))
        except ConfigError as e:
            raise in_context(e, f"configs[{i}]") from None
    return configs


def run_many(configs: list[Config], threads: int | None = None) -> list[Result]:
    """Run ``configs`` in the core's parallel batch and give every run's
    :class:`Result`, a diverged one with ``.divergence`` set. Raises nothing for a
    divergence and no warnings: each Result keeps its own in ``.warnings`` (for library
    code such as sweeps, which must not touch the process's warning filters)."""
    outs = _core.simulate_many([c.to_core() for c in configs], _threads(threads, len(configs)))
    return [Result(out, cfg) for out, cfg in zip(outs, configs)]


def simulate_many(
    cfgs: Iterable[ConfigLike], threads: int | None = None, on_error: str = "raise"
) -> list[Result]:
    """Run several simulations in parallel in the core. Results come back in input order.

    Args:
        cfgs: a list of configs (each a :class:`Config`, dict, TOML path or preset name).
        threads: worker count (``None``: one per core); never more than there are runs.
        on_error: ``"raise"`` (default) raises :class:`SimulationDiverged` for the first
            run, in input order, that diverged, with ``.results`` holding every run's
            Result; ``"return"`` returns every Result, a diverged one with
            ``.divergence`` set and its partial log.

    Raises:
        TypeError: ``cfgs`` is one config, not a list of them.
        ConfigError: a config is invalid (the message names its index, ``configs[1]: ...``),
            or ``threads`` is not a positive integer; raised before any run.
        SimulationDiverged: with ``on_error="raise"``, for the first run that diverged.
    """
    if on_error not in ON_ERROR:
        raise ValueError(f"on_error must be 'raise' or 'return', got {on_error!r}")
    results = run_many(_configs(cfgs), threads)
    for res in results:  # a loop, not a comprehension: keeps stacklevel exact
        _warn(res, stacklevel=2)
    if on_error == "raise":
        for res in results:
            if res.divergence is not None:
                raise _diverged(res, results)
    return results
