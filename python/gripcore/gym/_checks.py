"""The checks at the environments' door: an action, ``reset``'s options, a positive
number. Each refuses with the argument's name and its rule (no numpy reshape or
conversion message, no NaN made into zero)."""

from __future__ import annotations

import math
from typing import Any, Mapping

import numpy as np

__all__ = ["as_action", "check_objects", "object_option", "positive"]


def as_action(action: Any, shape: tuple[int, ...]) -> np.ndarray:
    """``action`` as float64 of ``shape`` (any array of as many elements), clipped to
    ``[-1, 1]``; a ValueError for a wrong size, non-real values, NaN or inf."""
    a = np.asarray(action)
    if a.dtype.kind not in "biuf":
        raise ValueError(f"action must be real numbers (shape {shape}), got dtype {a.dtype}: {action!r:.80}")
    if a.size != math.prod(shape):
        raise ValueError(f"action must have shape {shape}, got shape {a.shape}")
    a = a.astype(np.float64).reshape(shape)
    if not np.isfinite(a).all():
        raise ValueError(f"action must be finite (no NaN or inf), got {a!r:.120}")
    return np.clip(a, -1.0, 1.0)


def object_option(options: Any, default: Any) -> Any:
    """``options["object"]`` (default ``default``); ``options`` must be None or a dict."""
    if options is None:
        return default
    if not isinstance(options, Mapping):
        raise TypeError(f"reset(options=...) must be a dict (such as {{'object': spec}}) or None, got {options!r}")
    return options.get("object", default)


def check_objects(cfg: Any, objects: Any) -> None:
    """The constructor's ``objects``: None, a sample spec (checked against ``cfg``) or a
    dict of overrides (applied to ``cfg`` once, to validate them), before any reset."""
    if objects is None:
        return
    if not isinstance(objects, Mapping):
        raise TypeError(f"objects must be a sample spec or a dict of overrides, got {objects!r}")
    from ..sample import Distribution, check_spec

    if any(isinstance(v, (Distribution, str)) for v in objects.values()):
        check_spec(objects, cfg)
    else:
        cfg.replace_many(objects)


def positive(name: str, value: Any) -> float:
    """``value`` as a float, a ValueError naming ``name`` unless it is a finite number > 0."""
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ValueError(f"{name} must be a finite number > 0, got {value!r}")
    v = float(value)
    if not (math.isfinite(v) and v > 0):
        raise ValueError(f"{name} must be a finite number > 0, got {value!r}")
    return v
