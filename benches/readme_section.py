"""What the benches that write a docs page share: a section written between two markers
of a file (``compiled.py --doc docs/speed.md``, ``instructions.py --doc docs/speed.md``)."""

from __future__ import annotations

import re
from pathlib import Path


def write_between(path: Path, start: str, end: str, section: str) -> None:
    """Replace what stands between the markers ``start`` and ``end`` of ``path``."""
    text = path.read_text()
    pat = re.compile(re.escape(start) + r".*?" + re.escape(end), re.S)
    if not pat.search(text):
        raise SystemExit(f"{path}: no {start} ... {end} markers")
    path.write_text(pat.sub(lambda _: f"{start}\n{section}\n{end}", text, count=1))
