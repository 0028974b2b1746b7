"""What the subcommands share: ``--set`` and ``--grid`` parsing, loading a config or a
preset, the config options, and the usage error (exit code 2)."""

from __future__ import annotations

import argparse
import difflib
import json
import math
import sys
import warnings
from pathlib import Path
from typing import Any, Sequence, TextIO

from .._axes import AXES
from ..config import Config, _toml, words
from ..errors import ConfigError, in_context
from ..paper import presets

__all__ = [
    "FORMATS",
    "UsageError",
    "add_config_arguments",
    "add_output_arguments",
    "check_names",
    "dump_json",
    "jsonable",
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


def read_source(source: str) -> Config:
    """A preset (by name), a TOML file, or ``-``: a TOML config read from stdin."""
    if source == "-":
        if sys.stdin is None or sys.stdin.closed:
            raise UsageError("- reads a TOML config from standard input, which is closed")
        try:
            return Config.from_toml_str(sys.stdin.read())
        except ConfigError as e:
            raise in_context(e, "<stdin>") from None
    if source in presets.PRESETS:
        return presets.get(source)
    if Path(source).is_file():
        return Config.from_toml(source)
    close = difflib.get_close_matches(source, list(presets.PRESETS), n=1)
    hint = f"did you mean {close[0]!r}? " if close else ""
    raise UsageError(
        f"{source!r} is neither a preset ({', '.join(presets.PRESETS)}), a TOML file, "
        f"nor - (a TOML config on stdin); {hint}".rstrip("; ")
    )


def load_config(source: str, controller: str | None, sets: Sequence[str]) -> Config:
    """A preset (by name), a TOML file or ``-`` (stdin), with ``--controller`` and
    ``--set`` applied in one validated change."""
    changes: dict[str, Any] = {}
    cfg = read_source(source)
    if controller is not None:
        changes["controller.kind"] = controller
    changes.update(parse_set(s) for s in sets)
    return cfg.replace_many(changes) if changes else cfg


def add_config_arguments(p: argparse.ArgumentParser, source: str = "config") -> None:
    """The positional config source and ``--controller``, ``--set``."""
    if source == "config":
        p.add_argument("config", metavar="CONFIG.toml|PRESET|-",
                       help="a TOML config file, a preset name, or - to read TOML from stdin")
    else:
        p.add_argument("preset", metavar="PRESET|CONFIG.toml",
                       help="a preset name (see `gripcore presets`), a TOML config file, "
                       "or - to read TOML from stdin")
    p.add_argument("--controller", choices=CONTROLLERS,
                   help="controller kind (overrides the preset's or file's)")
    p.add_argument("--set", action="append", metavar="section.field=value", help=SET_HELP)


def print_warnings(caught: Sequence[warnings.WarningMessage], err: TextIO) -> None:
    """Each caught warning as a ``warning: ...`` line on ``err``."""
    for w in caught:
        print(f"warning: {w.message}", file=err)


FORMATS: tuple[str, ...] = ("table", "json", "csv")
"""The ``--format`` choices."""


def add_output_arguments(p: argparse.ArgumentParser, what: str) -> None:
    """``--format table|json|csv`` and ``--quiet``."""
    p.add_argument("--format", choices=FORMATS, default="table",
                   help=f"how to print {what}: an aligned table for people (default), one "
                   "JSON object, or CSV")
    p.add_argument("-q", "--quiet", action="store_true",
                   help="nothing on stderr but errors: no progress bar, no warnings, no notes")


def check_names(option: str, names: Sequence[str], known: Sequence[str]) -> None:
    """Raise a UsageError for the first of ``names`` not in ``known``, with a
    did-you-mean."""
    for name in names:
        if name not in known:
            close = difflib.get_close_matches(name, known, n=1)
            hint = f"did you mean {close[0]!r}? " if close else ""
            raise UsageError(f"{option}: no metric {name!r}; {hint}metrics are {', '.join(known)}")


def jsonable(v: Any) -> Any:
    """A metric or field value as plain, strict JSON: NaN as ``null``, infinities as the
    strings ``"inf"`` and ``"-inf"`` (a time that never came is not a missing value),
    numpy scalars as Python ones, a per-axis array of 6 as ``{"x1": ..., ..., "y3": ...}``."""
    if isinstance(v, str) or v is None:
        return v
    if type(v).__name__ in ("bool", "bool_"):
        return bool(v)
    if getattr(v, "ndim", 0) == 1 and len(v) == len(AXES):
        return {a: jsonable(x) for a, x in zip(AXES, v)}
    if isinstance(v, (list, tuple)) or getattr(v, "ndim", 0) >= 1:
        return [jsonable(x) for x in v]
    if isinstance(v, dict):
        return {str(k): jsonable(x) for k, x in v.items()}
    try:
        if type(v).__name__ in ("NAType", "NaTType"):
            return None
        if isinstance(v, (int,)) or type(v).__name__.startswith(("int", "uint")):
            return int(v)
        f = float(v)
    except (TypeError, ValueError):
        return str(v)
    if math.isnan(f):
        return None
    return f if math.isfinite(f) else ("inf" if f > 0 else "-inf")


def dump_json(obj: Any, out: TextIO) -> None:
    """``obj`` as one strict JSON document (no NaN) and a newline on ``out``."""
    json.dump(jsonable(obj), out, indent=2, allow_nan=False)
    out.write("\n")
