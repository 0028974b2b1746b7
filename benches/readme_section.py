"""What the benches that write the README share: the commit they measured, and a section
written between two markers of a file (``compiled.py --readme``, ``instructions.py
--readme``)."""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

HERE = Path(__file__).resolve().parent


def commit() -> str:
    """The short hash of the checkout the benches run from, or ``?``."""
    try:
        return subprocess.run(["git", "-C", str(HERE), "rev-parse", "--short", "HEAD"],
                              capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "?"


def write_between(path: Path, start: str, end: str, section: str) -> None:
    """Replace what stands between the markers ``start`` and ``end`` of ``path``."""
    text = path.read_text()
    pat = re.compile(re.escape(start) + r".*?" + re.escape(end), re.S)
    if not pat.search(text):
        raise SystemExit(f"{path}: no {start} ... {end} markers")
    path.write_text(pat.sub(lambda _: f"{start}\n{section}\n{end}", text, count=1))
