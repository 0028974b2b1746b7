"""The release files agree with the package: CITATION.cff cites the installed version and
the license pyproject.toml declares, and the sdist's include list carries every folder and
file the tests read, so that pytest runs in an unpacked sdist."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

import gripcore
from gripcore.config import _toml as tomllib

ROOT = Path(__file__).resolve().parent.parent
PYPROJECT = ROOT / "pyproject.toml"


def _glob(pattern: str) -> re.Pattern:
    """A path glob as maturin reads it: `**/` any folders (or none), `*` within a name."""
    out = ""
    i = 0
    while i < len(pattern):
        if pattern.startswith("**/", i):
            out, i = out + "(?:.*/)?", i + 3
        elif pattern[i] == "*":
            out, i = out + "[^/]*", i + 1
        else:
            out, i = out + re.escape(pattern[i]), i + 1
    return re.compile(out + r"\Z")


def test_the_glob_reads_as_maturin_reads_it():
    assert _glob("tests/**/*").match("tests/test_api.py")
    assert _glob("tests/**/*").match("tests/data/x.toml")
    assert not _glob("tests/*").match("tests/data/x.toml")
    assert not _glob("LICENSE").match("LICENSE.txt")


def _cff_field(text: str, name: str) -> str:
    """A top-level scalar of CITATION.cff (YAML, read without a YAML parser)."""
    m = re.search(rf"^{name}:\s*(.+?)\s*$", text, flags=re.M)
    assert m, f"CITATION.cff has no top-level {name}"
    return m.group(1).strip("\"'")


@pytest.fixture(scope="module")
def pyproject():
    if not PYPROJECT.exists():  # pragma: no cover - an installed package without its tree
        pytest.skip("no pyproject.toml here")
    return tomllib.loads(PYPROJECT.read_text(encoding="utf-8"))


def test_citation_cites_this_version_and_license(pyproject):
    text = (ROOT / "CITATION.cff").read_text(encoding="utf-8")
    if gripcore.__version__ != "0.0.0":  # 0.0.0: run from a tree without an install
        assert _cff_field(text, "version") == gripcore.__version__
    assert _cff_field(text, "license") == pyproject["project"]["license"]["text"]
    assert "Adaptive Critic Neural Network-Based Object Grasping Control" in text
    assert "MIT License" in (ROOT / "LICENSE").read_text(encoding="utf-8")


def test_the_sdist_carries_what_the_tests_read(pyproject):
    include = [
        entry["path"] if isinstance(entry, dict) else entry
        for entry in pyproject["tool"]["maturin"]["include"]
    ]
    # The test files, the pages test_doc_links reads, the benches test_bench_ports runs,
    # and the release files themselves.
    needed = [
        *(p.relative_to(ROOT).as_posix() for p in (ROOT / "tests").glob("*.py")),
        *(p.relative_to(ROOT).as_posix() for p in (ROOT / "docs").glob("*.md")),
        "benches/numpy_model.py",
        "LICENSE",
        "CITATION.cff",
    ]
    missing = [n for n in needed if not any(_glob(pat).match(n) for pat in include)]
    assert not missing, f"not in [tool.maturin] include: {missing}"
