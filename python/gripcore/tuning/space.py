"""The search space of a tuning study: which fields, over which distributions.

A space is a dict of dotted field -> :mod:`gripcore.sample` distribution, the same objects
a sampled sweep takes: :class:`~gripcore.sample.LogUniform` and
:class:`~gripcore.sample.Uniform` become optuna floats (log-scale or linear),
:class:`~gripcore.sample.Choice` a categorical, :class:`~gripcore.sample.Fixed` a value
every trial gets. A field named without a distribution (``["controller.Kv"]``) gets the
schema's default range: log-uniform from a tenth to ten times the config's own value, its
lower end raised to the field's rule (``must be >= 0`` / ``> 0``), since every gain of the
laws is a positive scale. One value holds for every axis (the paper's gains are shared).

The default space of each law (:data:`GAINS`): ``pd`` and ``exact`` tune ``Kv``, ``Lambda``
and ``Kf`` (3.49); ``pid`` adds ``Ki`` and ``Kfi``; ``critic`` adds the learning rate
``Gamma`` (3.26), the critic gain ``P`` (3.25) and the robust term's ``K`` (3.29).
"""

from __future__ import annotations

import re
from typing import Any, Mapping, Sequence

import numpy as np

from ..config import Config
from ..config._schema import SCHEMA
from ..errors import config_error, one_error
from ..sample import Choice, Distribution, Fixed, LogUniform, Normal, Uniform, check_spec

__all__ = ["GAINS", "SHARED", "default_range", "default_space", "resolve_space", "suggest"]

SHARED = ("controller.Kv", "controller.Lambda", "controller.Kf")
"""The gains every law has: the filtered error's ``Lambda``, the PD ``Kv`` and the force
loop's ``Kf`` (3.20), (3.49)."""

GAINS: dict[str, tuple[str, ...]] = {
    "pd": SHARED,
    "exact": SHARED,
    "pid": (*SHARED, "controller.Ki", "controller.Kfi"),
    "critic": (*SHARED, "controller.Gamma", "controller.P", "controller.K"),
}
"""Each law's default search space: the fields tuned when ``space`` is None."""

SPAN = 10.0
"""The default range spans the config's value divided and multiplied by this."""

_BY_PATH = {e["path"]: e for e in SCHEMA}


def _rule_floor(rule: str) -> float:
    """The lower bound a rule gives (``must be >= 0`` -> 0.0), or -inf."""
    m = re.match(r"must be >=? (-?[0-9.e+-]+)", rule or "")
    return float(m.group(1)) if m else -np.inf


def default_range(cfg: Config, field: str) -> Distribution:
    """The schema's range of ``field`` around ``cfg``'s value (see the module's doc)."""
    entry = _BY_PATH.get(field)
    if entry is None:
        cfg.get(field)  # raises the ConfigError naming the unknown field
    assert entry is not None
    if entry["kind"] == "word":
        return Choice(list(entry["words"]))
    if entry["kind"] not in ("float", "axis", "int"):
        rule = "has no default range: give its distribution in space="
        raise config_error(f"{field} {rule}", one_error(field, rule))
    value = float(np.mean(np.asarray(cfg.get(field), dtype=float)))
    floor = _rule_floor(entry["rule"])
    if value > 0:
        lo = max(value / SPAN, floor if floor > 0 else 0.0)
        return LogUniform(lo if lo > 0 else value / SPAN, value * SPAN)
    lo = 0.0 if floor > -np.inf else -1.0
    return Uniform(lo, 1.0)


def default_space(cfg: Config, controller: str | None = None) -> dict[str, Distribution]:
    """The default space of ``controller`` (default: ``cfg``'s law) around ``cfg``'s gains."""
    kind = controller or cfg.controller.kind
    return {f: default_range(cfg, f) for f in GAINS[kind]}


def resolve_space(cfg: Config, space: Any) -> dict[str, Distribution]:
    """``space`` (None, a list of field names, or a dict of field -> distribution / None /
    a string such as ``"loguniform:1:100"``) as checked distributions."""
    if space is None:
        return default_space(cfg)
    if isinstance(space, str) or not isinstance(space, (Mapping, Sequence)):
        raise TypeError(f"space must be a dict of field -> distribution or a list of fields, got {space!r}")
    if not space:
        raise ValueError("space must name at least one field to tune, got an empty one")
    items = space.items() if isinstance(space, Mapping) else ((f, None) for f in space)
    out: dict[str, Any] = {}
    for f, d in items:
        out[f] = default_range(cfg, f) if d is None else d
    checked = check_spec(out, cfg)
    for f, d in checked.items():
        if d.relative or d.offset or d.per_axis:
            rule = "must be a plain distribution in a tuning space (no per_axis, relative, offset)"
            raise config_error(f"space[{f!r}] {rule}", one_error(f, rule))
        if isinstance(d, Normal) and not (np.isfinite(d.lo) and np.isfinite(d.hi)):
            rule = "a Normal in a tuning space needs finite lo and hi"
            raise config_error(f"space[{f!r}]: {rule}", one_error(f, rule))
    return checked


def suggest(trial: Any, space: Mapping[str, Distribution]) -> dict[str, Any]:
    """A trial's values: ``trial.suggest_*`` for each field of ``space``."""
    out: dict[str, Any] = {}
    for f, d in space.items():
        if isinstance(d, LogUniform):
            out[f] = trial.suggest_float(f, d.lo, d.hi, log=True)
        elif isinstance(d, Uniform):
            out[f] = trial.suggest_float(f, d.lo, d.hi)
        elif isinstance(d, Normal):
            lo, hi = d.support()[0], d.support()[-1]
            if not lo < hi:
                rule = "a Normal in a tuning space needs finite lo and hi"
                raise config_error(f"space[{f!r}]: {rule}", one_error(f, rule))
            out[f] = trial.suggest_float(f, lo, hi)
        elif isinstance(d, Choice):
            out[f] = trial.suggest_categorical(f, list(d.values))
        elif isinstance(d, Fixed):
            out[f] = d.value
        else:  # pragma: no cover - check_spec admits only these
            raise TypeError(f"space[{f!r}]: cannot tune over {d!r}")
    return out
