"""The points of a sweep: the cartesian product of a grid, or a list of configs, and the
Monte Carlo seeds shared by every point."""

from __future__ import annotations

import itertools
from typing import Any, Iterable, Mapping, Sequence

import numpy as np

from .._sources import coerce_config
from ..config import Config
from ..errors import ConfigError, config_error, in_context, one_error

__all__ = ["build_points", "column_value", "draw_seeds", "grid_points", "grid_values", "listed"]


def grid_points(grid: Mapping[str, Iterable[Any]]) -> list[dict[str, Any]]:
    """The cartesian product of ``grid`` (dotted field -> values) as a list of
    ``{field: value}`` dicts: keys in the grid's order, the last varying fastest.

    ``grid_points({"a.x": [1, 2], "b.y": [3, 4]})`` is
    ``[{"a.x": 1, "b.y": 3}, {"a.x": 1, "b.y": 4}, {"a.x": 2, "b.y": 3}, {"a.x": 2, "b.y": 4}]``.
    An empty grid has one point, ``{}``.
    """
    if not isinstance(grid, Mapping):
        raise TypeError(
            f"grid must be a dict of field -> list of values, got {type(grid).__name__}"
        )
    keys, values = [], []
    for key, vals in grid.items():
        if not isinstance(key, str) or "." not in key:
            rule = "must be 'section.field'"
            raise config_error(f"grid keys {rule}, got {key!r}", one_error(str(key), rule))
        if isinstance(vals, (str, bytes, Mapping)) or not isinstance(vals, Iterable):
            rule = "must be a list of values"
            raise config_error(f"grid[{key!r}] {rule}, got {vals!r}", one_error(key, rule, vals))
        vals = list(vals)
        if not vals:
            raise config_error(f"grid[{key!r}] has no values", one_error(key, "has no values"))
        keys.append(key)
        values.append(vals)
    return [dict(zip(keys, combo)) for combo in itertools.product(*values)]


def listed(grid: Any) -> Any:
    """``grid`` with each iterable of values made a list (so that it can be read twice);
    anything else unchanged, for :func:`grid_points` to report."""
    if not isinstance(grid, Mapping):
        return grid
    return {
        k: list(v) if isinstance(v, Iterable) and not isinstance(v, (str, bytes, Mapping)) else v
        for k, v in grid.items()
    }


def grid_values(grid: Mapping[str, Sequence[Any]], points: Sequence[Config]) -> dict[str, list[Any]]:
    """Each grid key's values as the points hold them (validated: ``10`` is ``10.0`` for a
    float field, a per-axis value a tuple), in the grid's order."""
    sizes = [len(v) for v in grid.values()]
    out: dict[str, list[Any]] = {}
    for d, key in enumerate(grid):
        stride = int(np.prod(sizes[d + 1:], dtype=np.int64))
        out[key] = [points[j * stride].get(key) for j in range(sizes[d])]
    return out


def column_value(v: Any) -> Any:
    """A config value as stored in a DataFrame cell: tuples become lists."""
    if isinstance(v, tuple):
        return [list(x) if isinstance(x, tuple) else x for x in v]
    return v


def _is_override(item: Any) -> bool:
    return (
        isinstance(item, Mapping)
        and not isinstance(item, Config)
        and len(item) > 0
        and all(isinstance(k, str) and "." in k for k in item)
    )


def _apply(base: Config, overrides: Mapping[str, Any], i: int) -> Config:
    """``base`` with a point's overrides; an invalid point's error names it and its values."""
    try:
        return base.replace_many(overrides)
    except ConfigError as e:
        shown = ", ".join(f"{k}={column_value(v)!r}" for k, v in overrides.items())
        raise in_context(e, f"sweep point {i} ({shown})") from None


def build_points(
    base: Any, grid: Mapping[str, Iterable[Any]] | None, configs: Sequence[Any] | None
) -> tuple[list[Config], list[str]]:
    """The grid points as validated Configs, and the swept fields (dotted names). Every
    point is built (and so validated) before any run starts."""
    if grid is not None and configs is not None:
        raise ValueError("give either grid= or configs=, not both")
    base_cfg = None if base is None else coerce_config(base)
    if configs is None:
        if base_cfg is None:
            raise ValueError("sweep needs a base config for a grid")
        overrides = grid_points(grid or {})
        fields = list(overrides[0])
        return [_apply(base_cfg, o, i) if o else base_cfg for i, o in enumerate(overrides)], fields
    items = list(configs)
    if not items:
        raise ValueError("configs is empty")
    out = []
    for i, item in enumerate(items):
        if _is_override(item) or (base_cfg is not None and isinstance(item, Mapping) and not item):
            if base_cfg is None:
                raise ValueError(f"configs[{i}] is a dict of overrides but there is no base config")
            out.append(_apply(base_cfg, item, i))
        else:
            try:
                out.append(coerce_config(item))
            except ConfigError as e:
                raise in_context(e, f"configs[{i}]") from None
    ref = base_cfg if base_cfg is not None else out[0]
    changed: set[str] = set()
    for p in out:
        changed.update(p.diff(ref))
    order = [f"{s}.{f}" for s, sec in ref._sections() for f in sec.field_names()]
    return out, [f for f in order if f in changed]


def draw_seeds(runs: int, seed: Any) -> tuple[list[int], Any]:
    """``runs`` seeds from ``numpy.random.SeedSequence(seed)`` (one per Monte Carlo run),
    and the entropy they came from."""
    entropy = seed if isinstance(seed, (list, tuple)) else [seed]
    for e in entropy:
        if e is None and seed is None:
            continue
        if isinstance(e, bool) or not isinstance(e, (int, np.integer)) or e < 0:
            raise ValueError(f"seed must be a non-negative integer (or a list of them), got {seed!r}")
    ss = np.random.SeedSequence(seed)
    out = [int(child.generate_state(1, dtype=np.uint64)[0]) for child in ss.spawn(runs)]
    return out, ss.entropy
