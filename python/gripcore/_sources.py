"""Where a config may come from: :func:`coerce_config` and :data:`ConfigLike`."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any, Mapping, Union, cast

from .config import Config
from .paper import presets

__all__ = ["ConfigLike", "coerce_config"]

ConfigLike = Union[Config, Mapping[str, Any], str, "os.PathLike[str]"]
"""A :class:`Config`, a nested dict, a path to a TOML file, or a preset's name."""


def coerce_config(x: ConfigLike) -> Config:
    """A :class:`Config` from a Config, a nested dict, or a path to a TOML file.

    A string that is not an existing file but is a preset's name (``"paper_case2"``)
    gives that preset with its default controller.

    Raises:
        FileNotFoundError: a path that does not exist.
        ConfigError: an invalid config (every violation listed).
    """
    if isinstance(x, Config):
        return x
    if isinstance(x, Mapping):
        return Config.from_dict(x)
    if isinstance(x, (str, os.PathLike)):
        p = Path(x)
        if not p.exists() and isinstance(x, str) and x in presets.PRESETS:
            return presets.get(x)
        if not p.exists():
            raise FileNotFoundError(f"config file not found: {str(p)!r}")
        return Config.from_toml(p)
    return Config.from_dict(cast(Any, x))  # not a config: the core says what is wrong
