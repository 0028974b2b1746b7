"""``gripcore presets`` (list them) and ``gripcore config PRESET`` (print one as TOML)."""

from __future__ import annotations

import argparse
from typing import Any, TextIO

from ..paper import presets
from ._common import add_config_arguments, load_config

__all__ = ["add_parsers"]


def add_parsers(sub: Any) -> None:
    """Add ``presets`` and ``config`` to the subparsers ``sub``."""
    p = sub.add_parser("presets", help="list the presets", description="List the presets, one a line.")
    p.set_defaults(func=list_presets)
    c = sub.add_parser(
        "config",
        help="print a preset as TOML",
        description="Print a preset's full configuration as TOML.",
    )
    add_config_arguments(c, source="preset")
    c.set_defaults(func=print_config)


def list_presets(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """One line per preset: its name and what it runs."""
    print(presets.describe(), file=out)
    return 0


def print_config(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """The preset's whole config (with ``--controller`` and ``--set``) as TOML."""
    if args.preset not in presets.PRESETS:
        presets.get(args.preset)  # raises ConfigError with a did-you-mean
    out.write(load_config(args.preset, args.controller, args.set or []).to_toml())
    return 0
