"""What the subcommands share: ``--set`` and ``--grid`` parsing, loading a config or a
preset, the config options, and the usage error (exit code 2)."""

from __future__ import annotations

import argparse
import warnings
from pathlib import Path
from typing import Any, Sequence, TextIO

from ..config import Config, _toml, words
from ..paper import presets

__all__ = [
    "UsageError",
    "add_config_arguments",
    "load_config",
    "parse_grid",
    "parse_set",
    "print_warnings",
]

CONTROLLERS: tuple[str, ...] = words("controller.kind")
"""The controller kinds ``--controller`` takes (the core's words)."""

SET_HELP = (
    "change a field, as section.field=value with a TOML value "
    "(controller.Kv=30, controller.kind=pd, contact.points=[0.1,0.1,0.1,0.1,0.1,0.1]); "
    "repeatable"
)


class UsageError(Exception):
    """A command-line mistake that is not a ConfigError (exit code 2)."""


def parse_set(item: str) -> tuple[str, Any]:
    """``"section.field=value"`` -> ``("section.field", value)``, value parsed as TOML
    (a bare word that is not valid TOML is taken as a string)."""
    key, sep, raw = item.partition("=")
    key, raw = key.strip(), raw.strip()
    if not sep or "." not in key or not raw:
        raise UsageError(f"--set expects section.field=value, got {item!r}")
    try:
        value = _toml.loads(f"v = {raw}")["v"]
    except _toml.TOMLDecodeError:
        value = raw
    return key, value


def _split_top_level(raw: str) -> list[str]:
    """Split at commas that are outside brackets, braces and quotes."""
    parts, depth, quote, start = [], 0, "", 0
    for i, ch in enumerate(raw):
        if quote:
            if ch == quote and raw[i - 1] != "\\":
                quote = ""
        elif ch in "\"'":
            quote = ch
        elif ch in "[{":
            depth += 1
        elif ch in "]}":
            depth -= 1
        elif ch == "," and depth == 0:
            parts.append(raw[start:i])
            start = i + 1
    parts.append(raw[start:])
    return [p.strip() for p in parts]


def parse_grid(item: str) -> tuple[str, list[Any]]:
    """``"section.field=v1,v2,..."`` -> ``("section.field", [v1, v2, ...])``, each value
    parsed as TOML (a bare word is a string); commas inside ``[...]`` or quotes do not
    split, so a per-axis value is one ``[a,b,c,d,e,f]``."""
    key, sep, raw = item.partition("=")
    key, raw = key.strip(), raw.strip()
    if not sep or "." not in key or not raw:
        raise UsageError(f"--grid expects section.field=v1,v2,..., got {item!r}")
    values = []
    for part in _split_top_level(raw):
        if not part:
            raise UsageError(f"--grid {key}: empty value in {raw!r}")
        values.append(parse_set(f"{key}={part}")[1])
    return key, values


def load_config(source: str, controller: str | None, sets: Sequence[str]) -> Config:
    """A preset (by name) or a TOML file, with ``--controller`` and ``--set`` applied in
    one validated change."""
    changes: dict[str, Any] = {}
    if source in presets.PRESETS:
        cfg = presets.get(source)
    elif Path(source).is_file():
        cfg = Config.from_toml(source)
    else:
        raise UsageError(
            f"{source!r} is neither a preset ({', '.join(presets.PRESETS)}) nor a TOML file"
        )
    if controller is not None:
        changes["controller.kind"] = controller
    changes.update(parse_set(s) for s in sets)
    return cfg.replace_many(changes) if changes else cfg


def add_config_arguments(p: argparse.ArgumentParser, source: str = "config") -> None:
    """The positional config source and ``--controller``, ``--set``."""
    if source == "config":
        p.add_argument("config", metavar="CONFIG.toml|PRESET",
                       help="a TOML config file or a preset name")
    else:
        p.add_argument("preset", metavar="PRESET", help="a preset name (see `gripcore presets`)")
    p.add_argument("--controller", choices=CONTROLLERS,
                   help="controller kind (overrides the preset's or file's)")
    p.add_argument("--set", action="append", metavar="section.field=value", help=SET_HELP)


def print_warnings(caught: Sequence[warnings.WarningMessage], err: TextIO) -> None:
    """Each caught warning as a ``warning: ...`` line on ``err``."""
    for w in caught:
        print(f"warning: {w.message}", file=err)
