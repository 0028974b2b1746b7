"""A Griffe extension for the docs site (mkdocs.yml): the docstrings' Sphinx roles
(``:class:`~gripcore.result.Result```, ``:func:`x <gripcore.plot.compare>```) become
Markdown code spans (`Result`, `x`), so the API pages show names, not raw roles."""

from __future__ import annotations

import re
from typing import Any

import griffe

ROLE = re.compile(r":(?:py:)?(?:class|func|meth|mod|data|attr|exc|obj|const|ref|term):`([^`]+)`")


def plain(text: str) -> str:
    """``text`` with every Sphinx role replaced by a code span of what it shows."""

    def shown(m: re.Match[str]) -> str:
        body = m.group(1).strip()
        titled = re.match(r"^(.*?)\s*<[^>]+>$", body)
        if titled:
            body = titled.group(1)
        elif body.startswith("~"):
            body = body[1:].rsplit(".", 1)[-1]
        return f"`{body}`"

    return ROLE.sub(shown, text)


class SphinxRoles(griffe.Extension):
    """Rewrite the roles of every docstring Griffe loads."""

    def on_instance(self, *, obj: Any, **kwargs: Any) -> None:
        doc = getattr(obj, "docstring", None)
        if doc is not None and doc.value:
            doc.value = plain(doc.value)
