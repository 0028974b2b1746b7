"""The README and the docs pages link only to files in the repository (issue 14: the README
pointed readers to a design file outside it): every relative link resolves to a file or
folder of the repository, and no link is an absolute local path."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
LINK = re.compile(r"\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)")


def _links(page: Path) -> list[str]:
    text = page.read_text(encoding="utf-8")
    text = re.sub(r"```.*?```", "", text, flags=re.S)  # code blocks hold no links
    return LINK.findall(text)


@pytest.mark.parametrize("page", PAGES, ids=lambda p: str(p.relative_to(ROOT)))
def test_links_stay_in_the_repository(page):
    if not page.exists():  # pragma: no cover - an sdist without the docs
        pytest.skip(f"{page} is not here")
    bad = []
    for target in _links(page):
        if re.match(r"^[a-z][a-z0-9+.-]*:", target):  # https:, mailto: ...
            if target.startswith("file:"):
                bad.append(f"{target}: a local file")
            continue
        path = target.split("#", 1)[0]
        if not path:  # an anchor in the page
            continue
        if path.startswith("/"):
            bad.append(f"{target}: an absolute path")
            continue
        resolved = (page.parent / path).resolve()
        if ROOT not in resolved.parents and resolved != ROOT:
            bad.append(f"{target}: outside the repository")
        elif not resolved.exists():
            bad.append(f"{target}: no such file")
    assert not bad, f"{page.name}: " + "; ".join(bad)


def test_the_pages_have_links_to_check():
    assert sum(len(_links(p)) for p in PAGES if p.exists()) >= 5
