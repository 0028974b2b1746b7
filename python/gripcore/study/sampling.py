"""The sampled rows of a sweep (``sweep(..., sample={...})``) and the warning for Monte
Carlo runs that have nothing random in them."""

from __future__ import annotations

import warnings
from typing import Any, Mapping, Sequence

import numpy as np

from ..config import Config
from ..errors import ConfigError, GripcoreWarning, in_context
from ..sample import Distribution, quantiles, values

__all__ = ["is_random", "sampled_rows", "warn_nothing_random"]


def sampled_rows(
    spec: Mapping[str, Distribution],
    points: Sequence[Config],
    seeds: Sequence[int],
    entropy: Any,
    design: str,
) -> tuple[list[dict[str, Any]], list[Config]]:
    """Every row's drawn values and its Config: row ``i * runs + k`` is point ``i`` with
    run ``k``'s ``sim.seed`` and run ``k``'s draws (the same quantiles at every point, so
    two points differ by their grid values alone). Every row is built, and so validated,
    here, before any run."""
    runs = len(seeds)
    us = quantiles(spec, runs, entropy, design)
    samples: list[dict[str, Any]] = []
    todo: list[Config] = []
    for i, p in enumerate(points):
        for k in range(runs):
            vals = values(spec, p, us[k])
            try:
                todo.append(p.replace_many({"sim.seed": seeds[k], **vals}))
            except ConfigError as e:
                raise in_context(e, f"sweep point {i}, run {k} (sampled {vals!r})") from None
            samples.append(vals)
    return samples, todo


def is_random(cfg: Config) -> bool:
    """Whether ``sim.seed`` changes a run of ``cfg``: sensor noise, or a noise disturbance."""
    noisy = any(np.any(np.asarray(cfg.get(f"noise.{q}"), dtype=float) != 0.0)
                for q in ("position", "velocity", "force"))
    disturbed = cfg.get("disturbance.kind") == "noise" and bool(
        np.any(np.asarray(cfg.get("disturbance.amplitude"), dtype=float) != 0.0))
    return noisy or disturbed


def warn_nothing_random(points: Sequence[Config], runs: int) -> None:
    """A :class:`GripcoreWarning` when ``runs > 1`` runs of a point can only be equal."""
    plain = [i for i, p in enumerate(points) if not is_random(p)]
    if not plain:
        return
    which = "every point" if len(plain) == len(points) else f"{len(plain)} of {len(points)} points"
    warnings.warn(
        f"runs={runs} but nothing in the runs is random at {which} (no sample=, noise.* all 0, "
        "no disturbance.kind = 'noise'): their runs are identical. Give sample={...} "
        "(gripcore.sample) to vary the object, or sensor noise",
        GripcoreWarning,
        stacklevel=4,
    )
