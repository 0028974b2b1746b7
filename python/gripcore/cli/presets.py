"""``gripcore presets`` (list them) and ``gripcore config PRESET|FILE`` (print a config as
TOML, every field with its unit and description)."""

from __future__ import annotations

import argparse
import csv
from typing import Any, TextIO

from ..config import Config, _toml
from ..config._schema import FIELDS
from ..paper import presets
from ._common import FORMATS, add_config_arguments, dump_json, load_config

__all__ = ["add_parsers", "commented_toml"]


def add_parsers(sub: Any) -> None:
    """Add ``presets`` and ``config`` to the subparsers ``sub``."""
    p = sub.add_parser("presets", help="list the presets", description="List the presets, one a line.")
    p.add_argument("--format", choices=FORMATS, default="table",
                   help="an aligned list (default), a JSON array of {name, description}, "
                   "or CSV with columns name,description")
    p.add_argument("-q", "--quiet", action="store_true", help="accepted for symmetry (nothing "
                   "goes to stderr anyway)")
    p.set_defaults(func=list_presets)
    c = sub.add_parser(
        "config",
        help="print a config as commented TOML",
        description="Print a preset's or a TOML file's full configuration (with --controller "
        "and --set applied and validated) as TOML: every field, with its unit, description "
        "and rule as comments; fields that are unset (derived from another one) as "
        "commented-out lines. `gripcore config PRESET | gripcore run -` runs the same thing.",
    )
    add_config_arguments(c, source="preset")
    c.set_defaults(func=print_config)


def list_presets(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """One line per preset: its name and what it runs (or JSON, or CSV)."""
    fmt = getattr(args, "format", "table")
    if fmt == "json":
        dump_json([{"name": n, "description": presets.summary(n)} for n in presets.PRESETS], out)
    elif fmt == "csv":
        w = csv.writer(out, lineterminator="\n")
        w.writerow(["name", "description"])
        for n in presets.PRESETS:
            w.writerow([n, presets.summary(n)])
    else:
        print(presets.describe(), file=out)
    return 0


def _value(v: Any) -> str:
    """One TOML value, inline."""
    text = _toml.dumps({"v": v}).strip()
    assert text.startswith("v = ")
    return " ".join(line.strip() for line in text[4:].splitlines()).replace("[ ", "[").replace(", ]", "]")


def _comment(e: Any) -> str:
    unit = e.get("unit") or ""
    parts = [f"{e['name']}" + (f" [{unit}]" if unit and unit != "-" else "")]
    if e.get("description"):
        parts.append(str(e["description"]))
    desc = ": ".join(parts)
    extra = []
    if e.get("kind") == "axis":
        extra.append("one number or six (x1 y1 x2 y2 x3 y3)")
    if e.get("words"):
        extra.append("one of " + ", ".join(e["words"]))
    elif e.get("rule"):
        extra.append(str(e["rule"]))
    return "# " + "; ".join([desc, *extra])


def commented_toml(cfg: Config, title: str | None = None) -> str:
    """``cfg`` as TOML, every field of the core's schema in order, each preceded by a
    comment with its unit, description and rule (or words); an unset field (``None``,
    derived from another) as a commented-out line. ``Config.from_toml_str`` of the text
    gives back ``cfg``."""
    lines = []
    if title:
        lines += [f"# {title}", ""]
    for section, specs in FIELDS.items():
        lines.append(f"[{section}]")
        sec = getattr(cfg, section)
        for e in specs:
            lines.append(_comment(e))
            v = getattr(sec, e["name"])
            if v is None:
                src = e.get("derived")
                lines.append(f"# {e['name']} = ...  (unset: {'same as ' + src if src else 'the default'})")
            elif e.get("kind") == "matrix":  # a row a line
                lines.append(f"{e['name']} = [")
                lines += [f"    {_value(_plain(row))}," for row in v]
                lines.append("]")
            else:
                lines.append(f"{e['name']} = {_value(_plain(v))}")
        lines.append("")
    return "\n".join(lines)


def _plain(v: Any) -> Any:
    if isinstance(v, tuple):
        return [_plain(x) for x in v]
    return v


def print_config(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """The whole config (with ``--controller`` and ``--set``, validated) as commented TOML."""
    cfg = load_config(args.preset, args.controller, args.set or [])
    title = (f"gripcore config {args.preset}: controller {cfg.controller.kind}; "
             "every field, with [unit], description and rule")
    out.write(commented_toml(cfg, title))
    return 0
