"""The object set a study is scored over: configs that differ by the object.

``objects`` may be:

- None: the config alone;
- an int ``N``: ``N`` objects drawn from :data:`DEFAULT_OBJECTS` (stiffness log-uniform
  in 100..1000 N/m, friction within +-50 % of the config's, each contact point moved by
  up to +-2 mm);
- a sample spec (a dict of field -> :mod:`gripcore.sample` distribution): ``n_objects``
  draws from it (default 8);
- a list: each a Config (or nested dict, TOML path, preset name) or a dict of dotted
  overrides of the config (``{"contact.ks": 800.0}``).

Draws come from :func:`gripcore.sample.draw` with ``seed``, so the same arguments give
the same objects; an [object] section's fields are sampled like any other field.
"""

from __future__ import annotations

from typing import Any, Mapping

from .._sources import coerce_config
from ..config import Config
from ..errors import ConfigError, in_context
from ..sample import Distribution, LogUniform, Uniform, draw

__all__ = ["DEFAULT_OBJECTS", "N_OBJECTS", "object_set"]

DEFAULT_OBJECTS: dict[str, Distribution] = {
    "contact.ks": LogUniform(100.0, 1000.0),
    "friction.fc": Uniform(0.5, 1.5, relative=True),
    "friction.sigma0": Uniform(0.5, 1.5, relative=True),
    "contact.points": Uniform(-0.002, 0.002, offset=True, per_axis=True),
}
"""The unknown object of an ``objects=N`` study."""

N_OBJECTS = 8
"""Objects drawn from a spec when ``n_objects`` is not given."""


def _is_overrides(x: Any) -> bool:
    return isinstance(x, Mapping) and bool(x) and all(isinstance(k, str) and "." in k for k in x)


def object_set(cfg: Config, objects: Any, n_objects: int | None, seed: int) -> list[Config]:
    """The object set as Configs over ``cfg`` (see the module's doc)."""
    if objects is None:
        return [cfg]
    if isinstance(objects, bool):
        raise TypeError(f"objects must be None, an int, a sample spec or a list, got {objects!r}")
    if isinstance(objects, int):
        if objects < 1:
            raise ValueError(f"objects must be >= 1, got {objects}")
        return [cfg.replace_many(v) for v in draw(DEFAULT_OBJECTS, cfg, objects, seed)]
    if isinstance(objects, Mapping) and any(isinstance(v, (Distribution, str)) for v in objects.values()):
        n = N_OBJECTS if n_objects is None else int(n_objects)
        if n < 1:
            raise ValueError(f"n_objects must be >= 1, got {n}")
        return [cfg.replace_many(v) for v in draw(objects, cfg, n, seed)]
    if isinstance(objects, (str, Mapping)) or not hasattr(objects, "__iter__"):
        raise TypeError(f"objects must be None, an int, a sample spec or a list, got {objects!r}")
    out = []
    for i, item in enumerate(objects):
        try:
            out.append(cfg.replace_many(item) if _is_overrides(item) else coerce_config(item))
        except ConfigError as e:
            raise in_context(e, f"objects[{i}]") from None
    if not out:
        raise ValueError("objects is an empty list")
    return out
