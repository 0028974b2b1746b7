"""No import cycle in either language, counting the imports a module-level reading misses:
in Python those inside functions and methods, in Rust every ``crate::``/``super::`` path of
a module file (``use`` lines, paths in the code, inline test modules). The graphs are built
by ``tests/import_graph.py``, which ``python tests/import_graph.py`` also prints."""

from __future__ import annotations

from pathlib import Path

import pytest

from import_graph import ROOT, cycles, python_edges, python_graph, rust_edges, rust_graph, rust_modules


def test_the_package_has_no_cycle_with_imports_in_functions_counted():
    graph = python_graph(ROOT / "python" / "gripcore")
    # the graph holds imports inside functions: the diagnosis imports the search in one
    assert "gripcore.paper.search" in graph["gripcore.paper.diagnosis"]
    assert "gripcore._core" in graph["gripcore._outputs"]
    assert cycles(graph) == []


@pytest.mark.parametrize("crate", ["gripcore", "gripcore-py"])
def test_the_crates_have_no_module_cycle(crate):
    graph = rust_graph(ROOT / "rust" / crate / "src")
    if crate == "gripcore":
        critic = ("control", "critic")
        assert critic in graph[critic + ("controller",)]  # a child uses its parent's types
        assert critic + ("controller",) not in graph[critic]  # the parent's re-export: no edge
        assert ("sim", "params") in graph[("sim", "closed_loop")]
    assert cycles(graph) == []


def test_a_cycle_through_a_function_body_is_found(tmp_path: Path):
    pkg = tmp_path / "pkg"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("")
    (pkg / "a.py").write_text("from . import b\n")
    (pkg / "b.py").write_text("def f():\n    from .a import x\n")
    (pkg / "c.py").write_text("from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    from . import a\n")
    graph = python_graph(pkg)
    assert graph == {"pkg": set(), "pkg.a": {"pkg.b"}, "pkg.b": {"pkg.a"}, "pkg.c": set()}
    assert cycles(graph) == [["pkg.a", "pkg.b"]]
    mods = {"pkg", "pkg.a", "pkg.b"}
    assert python_edges("pkg.b", pkg / "b.py", mods) == {"pkg.a"}


def test_a_rust_cycle_through_a_nested_use_or_an_inline_path_is_found(tmp_path: Path):
    src = tmp_path / "src"
    (src / "a").mkdir(parents=True)
    (src / "lib.rs").write_text("pub mod a;\npub mod b;\npub use a::A;\n")
    (src / "a" / "mod.rs").write_text(
        "//! uses crate::b::gone in a comment only\nmod inner;\npub use inner::I;\n"
        "pub struct A;\nfn f() -> u8 { crate::b::value() }\n")
    (src / "a" / "inner.rs").write_text("use super::{A, super::b::{self, B}};\n")
    (src / "b.rs").write_text("pub struct B;\n#[cfg(test)]\nmod tests {\n    use super::*;\n}\n")
    modules = rust_modules(src)
    assert set(modules) == {(), ("a",), ("a", "inner"), ("b",)}
    graph = rust_graph(src)
    assert graph[("a",)] == {("b",)}  # the inline path; not the comment, not the re-export
    assert graph[("a", "inner")] == {("a",), ("b",)}
    assert graph[("b",)] == set()  # `use super::*` in an inline test module is b itself
    assert cycles(graph) == []
    (src / "b.rs").write_text("use crate::a::inner::I;\n")
    assert cycles(rust_graph(src)) == [[("a",), ("a", "inner"), ("b",)]]
    assert rust_edges(("b",), src / "b.rs", modules) == {("a", "inner")}
