"""The paper's two simulation cases as ready :class:`~gripcore.config.Config` objects.

A preset is data: a TOML file shipped in this package (``paper_case1.toml``,
``paper_case2.toml``) holding only what it changes from the core's defaults, with comments
saying which values are the paper's and which are gripcore's choices. The core's defaults
carry the paper's values (Section IV) and gripcore's documented choice for every value the
paper does not give (``docs/presets.md``).

    gripcore.presets.paper_case2(controller="critic")
    gripcore.presets.get("paper_case1", "pd")
    gripcore.presets.PRESETS          # name -> function (controller=None) -> Config
"""

from __future__ import annotations

import difflib
import functools
from importlib.resources import files
from typing import Callable

from ...config import Config, words
from ...errors import config_error, one_error

__all__ = [
    "CONTROLLERS", "PRESETS", "describe", "get", "paper_case1", "paper_case2", "summary", "text",
]

CONTROLLERS: tuple[str, ...] = words("controller.kind")
"""Controller kinds a preset can be built with (the core's words for ``controller.kind``)."""


def _names() -> tuple[str, ...]:
    return tuple(
        sorted(p.name[: -len(".toml")] for p in files(__name__).iterdir() if p.name.endswith(".toml"))
    )


def text(name: str) -> str:
    """The TOML text of preset ``name``."""
    return files(__name__).joinpath(f"{name}.toml").read_text(encoding="utf-8")


@functools.lru_cache(maxsize=None)
def _load(name: str) -> Config:
    return Config.from_toml_str(text(name))


def get(name: str, controller: str | None = None) -> Config:
    """The preset ``name``, with ``controller`` (default: the preset's own, ``"critic"``).

    Raises:
        ConfigError: an unknown preset or controller (with a did-you-mean).
    """
    if name not in PRESETS:
        close = difflib.get_close_matches(str(name), list(PRESETS), n=1, cutoff=0.6)
        hint = f"; did you mean {close[0]!r}?" if close else f"; presets are {', '.join(PRESETS)}"
        raise config_error(f"unknown preset {name!r}{hint}", one_error("preset", "unknown preset", name))
    cfg = _load(name)
    return cfg if controller is None else cfg.replace("controller.kind", controller)


PRESETS: dict[str, Callable[..., Config]] = {}
"""Preset name -> function ``(controller=None) -> Config``, one per TOML file."""
PRESETS.update({name: functools.partial(get, name) for name in _names()})


def paper_case1(controller: str = "critic") -> Config:
    """Case 1, object contact (Figs. 3-6): follow the path to the contact point, no force
    loop (``force.gate = "off"``, ``lambda_d = 0``)."""
    return get("paper_case1", controller)


def paper_case2(controller: str = "critic") -> Config:
    """Case 2, grasping (Figs. 7-9): the path, then ``lambda_d = 0.5 N`` per axis, the
    force loop on while in contact (``force.gate = "contact"``)."""
    return get("paper_case2", controller)


def summary(name: str) -> str:
    """The preset's one-line summary: the first line of its TOML file, a comment."""
    lines = text(name).splitlines()
    return lines[0].lstrip("#").strip() if lines and lines[0].startswith("#") else ""


def describe() -> str:
    """One line per preset: its name and what it runs."""
    width = max(map(len, PRESETS))
    return "\n".join(f"{name:<{width}}  {summary(name)}".rstrip() for name in PRESETS)
