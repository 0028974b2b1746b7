"""docs/config.md is what the core's schema gives (``python -m gripcore.config.reference``),
and it lists every field with its unit and default."""

from __future__ import annotations

from pathlib import Path

import pytest

from gripcore.config import reference
from gripcore.config._schema import SCHEMA

PAGE = Path(__file__).resolve().parent.parent / "docs" / "config.md"


def test_the_config_reference_page_is_current():
    if not PAGE.exists():  # pragma: no cover - an sdist without the docs
        pytest.skip("no docs/ here")
    assert PAGE.read_text(encoding="utf-8") == reference.markdown(), (
        "docs/config.md is stale: python -m gripcore.config.reference > docs/config.md")


def test_every_field_is_on_the_page_with_its_unit():
    text = reference.markdown()
    for e in SCHEMA:
        row = next(ln for ln in text.splitlines() if ln.startswith(f"| `{e['name']}`")
                   and ln in text.split(f"## `[{e['section']}]`", 1)[1])
        assert f"| {e['unit'] or '-'} |" in row, e["path"]
    kv = next(ln for ln in text.splitlines() if ln.startswith("| `Kv`"))
    assert "(3.49)" in kv and "N s/m" in kv
