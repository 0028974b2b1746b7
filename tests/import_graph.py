"""The import graphs of the package and of the core, with every import counted: in Python
the imports inside functions and methods too (only those under ``if TYPE_CHECKING:``, which
never run, are left out), in Rust every path
through ``crate::`` or ``super::`` (``use`` lines and paths written in the code), so that a
cycle hidden in a function body or a test module is a cycle all the same.

An edge runs from the module that names a path to the module the path resolves to (the
longest prefix that is a module). In Rust a parent's ``pub use`` of its own child and its
``mod`` lines are the facade of the folder, not a use of the child's code: they make no
edge."""

from __future__ import annotations

import ast
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


# ---------------------------------------------------------------- Python


def _module_name(package: Path, path: Path) -> str:
    parts = path.relative_to(package.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def python_modules(package: Path) -> dict[str, Path]:
    """Module name -> source file, for every ``.py`` of ``package``."""
    return {_module_name(package, p): p for p in sorted(package.rglob("*.py"))}


def python_edges(name: str, path: Path, modules: set[str]) -> set[str]:
    """The ``modules`` that ``name`` imports anywhere in its source. ``from X import a``
    imports ``X.a`` when that is a module, else ``X``."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    out: set[str] = set()
    for node in _runnable(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                parts = alias.name.split(".")
                hits = [".".join(parts[:i]) for i in range(len(parts), 0, -1)]
                out.update(h for h in hits[:1] if h in modules)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[: len(base) - (node.level - 1)]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            for alias in node.names:
                sub = f"{target}.{alias.name}"
                if sub in modules:
                    out.add(sub)
                elif target in modules:
                    out.add(target)
    out.discard(name)
    return out


def _is_type_checking(test: ast.expr) -> bool:
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING"
    )


def _runnable(tree: ast.AST):
    """Every node of ``tree`` but the bodies of ``if TYPE_CHECKING:``."""
    todo = [tree]
    while todo:
        node = todo.pop()
        yield node
        if isinstance(node, ast.If) and _is_type_checking(node.test):
            todo.extend(node.orelse)
            continue
        todo.extend(ast.iter_child_nodes(node))


def python_graph(package: Path) -> dict[str, set[str]]:
    sources = python_modules(package)
    # the native module ``_core`` is a module too (its stub names it)
    mods = set(sources) | {_module_name(package, p) for p in package.rglob("*.pyi")}
    return {n: python_edges(n, p, mods) for n, p in sources.items()}


# ---------------------------------------------------------------- Rust


def rust_modules(src: Path) -> dict[tuple[str, ...], Path]:
    """Module path (``("sim", "closed_loop")``) -> file, for a crate's ``src``."""
    out: dict[tuple[str, ...], Path] = {}
    for p in sorted(src.rglob("*.rs")):
        parts = p.relative_to(src).with_suffix("").parts
        if parts[-1] in ("mod", "lib", "main"):
            parts = parts[:-1]
        out[tuple(parts)] = p
    return out


_COMMENT = re.compile(r"//[^\n]*|/\*.*?\*/", re.S)
_STRING = re.compile(r'"(?:\\.|[^"\\])*"')
_USE = re.compile(r"\b(pub(?:\([^)]*\))?\s+)?use\s+([^;]+);")
_PATH = re.compile(r"\b((?:crate|super|self)(?:::\w+)+)")


def _use_paths(tree: str) -> list[str]:
    """The paths of a ``use`` tree: ``a::{b, c::{d, e}}`` -> ``a::b``, ``a::c::d``, ..."""
    tree = re.sub(r"\s+", "", re.sub(r"\s+as\s+\w+", "", tree))
    i = tree.find("{")
    if i < 0:
        return [tree]
    prefix, inner = tree[:i], tree[i + 1 : tree.rindex("}")]
    depth, start, parts = 0, 0, []
    for j, ch in enumerate(inner):
        if ch == "{":
            depth += 1
        elif ch == "}":
            depth -= 1
        elif ch == "," and depth == 0:
            parts.append(inner[start:j])
            start = j + 1
    parts.append(inner[start:])
    out: list[str] = []
    for part in filter(None, parts):
        for p in _use_paths(part):
            out.append(prefix + p if p != "self" else prefix.rstrip(":"))
    return out


def _resolve(path: str, here: tuple[str, ...], modules) -> tuple[str, ...] | None:
    """The module a ``crate::``/``super::``/``self::`` path names, from module ``here``."""
    segs = path.split("::")
    if segs[0] == "crate":
        base: list[str] = []
        segs = segs[1:]
    else:
        base = list(here)
        while segs and segs[0] in ("super", "self"):
            if segs.pop(0) == "super":
                base = base[:-1]
    full = base + segs
    for n in range(len(full), -1, -1):
        if tuple(full[:n]) in modules:
            return tuple(full[:n])
    return None


def rust_edges(here: tuple[str, ...], path: Path, modules) -> set[tuple[str, ...]]:
    text = _STRING.sub('""', _COMMENT.sub("", path.read_text(encoding="utf-8")))
    # inline test modules (`mod tests { use super::*; }`) are one level deeper
    out: set[tuple[str, ...]] = set()
    for m in _USE.finditer(text):
        public, tree = m.group(1), m.group(2)
        for p in _use_paths(tree):
            inline = _inline_depth(text, m.start())
            target = _resolve(p, here + ("<inline>",) * inline, modules) if inline else _resolve(p, here, modules)
            if target is None:
                continue
            if public and len(target) == len(here) + 1 and target[: len(here)] == here:
                continue  # a parent's re-export of its own child: the facade
            out.add(target)
    for m in _PATH.finditer(_USE.sub("", text)):
        target = _resolve(m.group(1), here, modules)
        if target is not None:
            out.add(target)
    out.discard(here)
    return out


def _inline_depth(text: str, at: int) -> int:
    """How many inline ``mod name {`` blocks enclose offset ``at``."""
    depth, stack = 0, []
    for m in re.finditer(r"\bmod\s+\w+\s*\{|\{|\}", text[:at]):
        tok = m.group(0)
        if tok == "}":
            if stack and stack.pop():
                depth -= 1
        else:
            is_mod = tok != "{"
            stack.append(is_mod)
            depth += is_mod
    return depth


def rust_graph(src: Path) -> dict[tuple[str, ...], set[tuple[str, ...]]]:
    modules = rust_modules(src)
    return {m: rust_edges(m, p, modules) for m, p in modules.items()}


# ---------------------------------------------------------------- cycles


def cycles(graph: dict) -> list[list]:
    """The strongly connected components of ``graph`` with more than one node (each holds
    at least one cycle), each sorted; Tarjan's algorithm."""
    index: dict = {}
    low: dict = {}
    on: set = set()
    stack: list = []
    out: list[list] = []
    counter = [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return sorted(out)


if __name__ == "__main__":
    py = cycles(python_graph(ROOT / "python" / "gripcore"))
    rs = {c: cycles(rust_graph(ROOT / "rust" / c / "src")) for c in ("gripcore", "gripcore-py")}
    print(f"python: {len(py)} cycle(s)")
    for c in py:
        print("  ", " <-> ".join(c))
    for crate, cs in rs.items():
        print(f"rust {crate}: {len(cs)} cycle(s)")
        for c in cs:
            print("  ", " <-> ".join("::".join(m) or "lib" for m in c))
