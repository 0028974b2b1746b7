"""Every ```python block of the README and of the docs pages runs as written.

A block runs in a fresh namespace, in a temporary working directory (the files it writes
land there). A block whose first lines hold ``# needs: MODULE`` is skipped, with the
reason, when MODULE cannot be imported; ``# doc-test: skip (REASON)`` skips a block that
cannot run here (a remote scheduler). Nothing else is skipped, so a snippet that fails as
written fails here."""

from __future__ import annotations

import importlib.util
import re
import sys
import warnings
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
FENCE = re.compile(r"^(?P<indent>[ \t]*)```python[ \t]*\n(?P<body>.*?)^(?P=indent)```[ \t]*$",
                   re.S | re.M)
NEEDS = re.compile(r"^#\s*needs:\s*(?P<mods>[\w., ]+)$", re.M)
SKIP = re.compile(r"^#\s*doc-test:\s*skip\s*(?P<why>.*)$", re.M)


@pytest.fixture(autouse=True)
def _close_pyplot_figures():
    """Figures made while pyplot is imported (by another test file) are pyplot's: close
    the ones these tests made, so that no figure is left open for the tests after."""
    yield
    if "matplotlib.pyplot" in sys.modules:
        sys.modules["matplotlib.pyplot"].close("all")


def blocks(text: str) -> list[tuple[int, str]]:
    """The ```python blocks of a page: (line of the fence, code without its indent)."""
    out = []
    for m in FENCE.finditer(text):
        indent = m.group("indent")
        lines = [ln[len(indent):] if ln.startswith(indent) else ln
                 for ln in m.group("body").splitlines()]
        out.append((text.count("\n", 0, m.start()) + 1, "\n".join(lines) + "\n"))
    return out


CASES = [(page, line, code) for page in PAGES if page.exists()
         for line, code in blocks(page.read_text(encoding="utf-8"))]


@pytest.mark.parametrize("page,line,code", CASES,
                         ids=[f"{p.relative_to(ROOT)}:{ln}" for p, ln, _ in CASES])
def test_block_runs_as_written(page, line, code, tmp_path, monkeypatch):
    head = "\n".join(code.splitlines()[:3])
    skip = SKIP.search(head)
    if skip:
        pytest.skip(f"{page.name}:{line}: {skip.group('why').strip() or 'marked'}")
    needs = NEEDS.search(head)
    if needs:
        for mod in re.split(r"[,\s]+", needs.group("mods").strip()):
            if mod and importlib.util.find_spec(mod) is None:
                pytest.skip(f"{page.name}:{line} needs {mod}, which is not installed")
    monkeypatch.chdir(tmp_path)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the paper's own fs < fc warning, and the like
        exec(compile(code, f"{page.name}:{line}", "exec"), {"__name__": "__doc_block__"})


def test_the_pages_have_blocks():
    """The README and the docs have Python blocks (the extractor finds them)."""
    assert any(p.name == "README.md" for p, _, _ in CASES)
    assert len(CASES) >= 6


def test_fence_extraction_keeps_indented_blocks():
    text = "intro\n\n  ```python\n  x = 1\n  if x:\n      y = 2\n  ```\n\n```python\nz = 3\n```\n"
    got = blocks(text)
    assert [code for _, code in got] == ["x = 1\nif x:\n    y = 2\n", "z = 3\n"]
    assert [line for line, _ in got] == [3, 9]
