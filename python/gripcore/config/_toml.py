"""TOML reading (``tomllib``, or ``tomli`` before Python 3.11) and writing (``tomli_w``)."""

from __future__ import annotations

import sys
from typing import Any, Mapping

import tomli_w

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python < 3.11
    import tomli as tomllib

__all__ = ["TOMLDecodeError", "dumps", "loads"]

TOMLDecodeError = tomllib.TOMLDecodeError


def loads(text: str) -> dict[str, Any]:
    """Parse a TOML document."""
    return tomllib.loads(text)


def dumps(data: Mapping[str, Any]) -> str:
    """Write a nested dict as TOML."""
    return tomli_w.dumps(data)
