"""The repository stands on its own: the README, ARCHITECTURE.md and the docs pages link
only to files in the repository (every relative link resolves to a file or folder of it, no
link is an absolute local path), and no tracked file cites a document or a path outside the
repository. Also: the design documents exist, every repository path they name exists, and
every configuration switch docs/design.md names is a field (and words) of the schema."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
PAGES = [ROOT / "README.md", ROOT / "ARCHITECTURE.md", *sorted((ROOT / "docs").glob("*.md"))]
DESIGN_DOCS = [ROOT / "ARCHITECTURE.md", ROOT / "docs" / "design.md"]

# Paths the design documents name that arrive with work in progress (the critic as a folder,
# the switches under the closed loop, the glossary): remove each once it is in the tree.
PLANNED_PATHS = frozenset({
    "docs/glossary.md",
    "rust/gripcore/src/control/critic",
    "rust/gripcore/src/control/critic/mod.rs",
    "rust/gripcore/src/sim/closed_loop",
})
# Switches docs/design.md marks "planned": remove each once the schema has it.
PLANNED_FIELDS: frozenset[str] = frozenset()
PLANNED_WORDS: frozenset[tuple[str, str]] = frozenset()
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
        elif not resolved.exists() and resolved.relative_to(ROOT).as_posix() not in PLANNED_PATHS:
            bad.append(f"{target}: no such file")
    assert not bad, f"{page.name}: " + "; ".join(bad)


def test_the_pages_have_links_to_check():
    assert sum(len(_links(p)) for p in PAGES if p.exists()) >= 5


# --- no tracked file cites a document or a path outside the repository ---------------------

# Built from pieces, so that this file does not cite what it forbids.
_OUTSIDE = (
    (re.compile("DESIGN" + r"\.md"), "a design file outside the repository: cite docs/design.md"),
    (re.compile(r"\.\./+" + "shared" + r"\b|\b" + "shared" + r"/(?:paper|DESIGN)"),
     "the shared folder outside the repository"),
    (re.compile(r"(?<![\w.~])/(?:work|home/\w+|Users/\w+)/"), "an absolute path of a machine"),
)
_UP = re.compile(r"(?<![\w.])(?:\.\./)+[\w.\-]*(?:/[\w.\-]+)*")


def outside_citations(path: Path, text: str, root: Path = ROOT) -> list[str]:
    """Every citation in ``text`` (the content of ``path``) of something outside ``root``: a
    forbidden name or path, or a relative ``../`` path that climbs out of ``root``."""
    found = []
    for n, line in enumerate(text.splitlines(), 1):
        for pattern, why in _OUTSIDE:
            if pattern.search(line):
                found.append(f"{path.relative_to(root)}:{n}: {why}")
        for m in _UP.finditer(line):
            target = (path.parent / m.group(0)).resolve()
            if target != root and root not in target.parents:
                found.append(f"{path.relative_to(root)}:{n}: {m.group(0)} is outside the repository")
    return found


def _tracked_files() -> list[Path]:
    import subprocess

    try:
        out = subprocess.run(["git", "-C", str(ROOT), "ls-files", "-z"], capture_output=True,
                             check=True, timeout=60).stdout
    except (OSError, subprocess.SubprocessError):  # pragma: no cover - no git, an sdist
        pytest.skip("not a git checkout")
    return [ROOT / p for p in out.decode().split("\0") if p]


def test_no_tracked_file_cites_outside_the_repository():
    files = _tracked_files()
    assert len(files) > 100 and ROOT / "pyproject.toml" in files
    bad = []
    for f in files:
        if not f.is_file():  # deleted in the work tree, not yet in the index
            continue
        data = f.read_bytes()
        if b"\0" in data:  # binary: images
            continue
        bad += outside_citations(f, data.decode("utf-8", errors="replace"))
    assert not bad, "\n".join(bad)


def test_the_citation_check_finds_what_it_forbids(tmp_path):
    root = tmp_path / "repo"
    (root / "rust" / "core").mkdir(parents=True)
    page = root / "rust" / "core" / "lib.rs"
    up = ".." + "/"  # written so, the file itself cites nothing
    ok = f'//! see docs/design.md section 2\npath = "{up * 2}examples/a.rs"\ngripcore = "{up}core"\n'
    assert outside_citations(page, ok, root) == []
    for bad in ("//! see " + "DESIGN" + ".md section 5", f"# the model of {up}sha" + "red/x",
                "text in /wo" + "rk/x/", f'path = "{up * 3}elsewhere/b.rs"'):
        assert len(outside_citations(page, bad, root)) == 1, bad


# --- the design documents ------------------------------------------------------------------

_TOP = ("rust", "python", "docs", "tests", "benches", "examples", ".ci")
_PATH_TOKEN = re.compile(r"(?<![\w./-])((?:%s)/[\w.\-/]*)" % "|".join(re.escape(t) for t in _TOP))
_FILE_SPAN = re.compile(r"`([\w.\-]+(?:/[\w.\-]+)*/?)`")
_FILE_END = (".md", ".rs", ".py", ".pyi", ".toml", ".yml", ".lock", ".typed")


def named_paths(text: str) -> set[str]:
    """The repository paths ``text`` names: every token that starts with a top-level folder
    (code blocks included), and every code span that ends like a file name."""
    paths = {m.rstrip("/.,") for m in _PATH_TOKEN.findall(text)}
    paths |= {s.rstrip("/") for s in _FILE_SPAN.findall(text) if s.endswith(_FILE_END)}
    return {p for p in paths if p}


@pytest.mark.parametrize("doc", DESIGN_DOCS, ids=lambda p: str(p.relative_to(ROOT)))
def test_every_path_a_design_document_names_exists(doc):
    assert doc.is_file(), f"{doc.relative_to(ROOT)} is missing"
    paths = named_paths(doc.read_text(encoding="utf-8"))
    assert len(paths) >= 5, paths
    missing = sorted(p for p in paths if not (ROOT / p).exists() and p not in PLANNED_PATHS)
    assert not missing, f"{doc.name} names paths that do not exist: {missing}"


def test_named_paths_reads_spans_tokens_and_not_prose():
    text = "`docs/design.md`, `Cargo.toml` and\n```\n-> rust/gripcore/src/sim/log.rs, x.rs\n```\n" \
           "`sim.t_end`, `gripcore._core`, the `critic`; see docs/x/."
    assert named_paths(text) == {"docs/design.md", "Cargo.toml", "rust/gripcore/src/sim/log.rs",
                                 "docs/x"}


def _switches(text: str):
    """``(field, words)`` for every ``section.field`` a code span names in ``text``: its words
    are the quoted ones in the same span (`f = "a" | "b"`) or in the word spans right after
    it on its line (`f`: `"a"`, `"b"`, the form a table cell can hold)."""
    for line in text.splitlines():
        current = None
        for span in re.findall(r"`([^`]+)`", line):
            word = re.fullmatch(r'"([^"]+)"', span)
            if word and current is not None:
                current[1].append(word.group(1))
                continue
            if current is not None:
                yield current
                current = None
            m = re.fullmatch(r"(\w+\.\w+)(?:\s*=\s*(.*))?", span)
            if m:
                current = (m.group(1), re.findall(r'"([^"]+)"', m.group(2) or ""))
        if current is not None:
            yield current


def test_the_switches_of_the_design_are_the_schemas():
    from gripcore.config import SCHEMA

    fields = {f["path"]: f for f in SCHEMA}
    sections = {f["section"] for f in SCHEMA}
    text = re.sub(r"```.*?```", "", (ROOT / "docs" / "design.md").read_text(encoding="utf-8"),
                  flags=re.S)
    named = words = 0
    for path, said in _switches(text):
        if path.split(".")[0] not in sections:
            continue
        named += 1
        if path in PLANNED_FIELDS:
            assert path not in fields, f"{path} is in the schema now: drop it from PLANNED_FIELDS"
            continue
        assert path in fields, f"docs/design.md names {path!r}, which the schema does not have"
        for word in said:
            words += 1
            if (path, word) not in PLANNED_WORDS:
                assert word in (fields[path]["words"] or ()), f"{path} has no word {word!r}"
    assert named >= 15 and words >= 15, (named, words)
    for k in range(1, 13):
        assert re.search(rf"^\| E{k} \|", text, flags=re.M), f"erratum E{k} has no row"


def test_switches_reads_both_forms():
    line = 'a `force.gate`: `"contact"`, `"off"` and `sim.mode = "sampled" | "x"`; `q` `"y"`'
    assert list(_switches(line)) == [("force.gate", ["contact", "off"]),
                                     ("sim.mode", ["sampled", "x"])]
