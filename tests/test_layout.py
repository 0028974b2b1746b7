"""The Python package's layout: no import cycle, no file of the package over 400 lines and
no source or test file of the repository over 450, no default value of a physical parameter
and no output name, unit or axis name written in Python, ``dir(gripcore)`` the documented
surface, presets that are data, and one registry each for the CLI's controllers and plot
kinds."""

from __future__ import annotations

import ast
import importlib
import math
from pathlib import Path

import pytest

import gripcore
from gripcore import _core
from gripcore.cli import build_parser, main
from gripcore.config import DEFAULTS, SCHEMA, Config
from gripcore.config import _toml as tomllib

PACKAGE = Path(gripcore.__file__).parent
MAX_LINES = 400


def _module_name(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


SOURCES = {_module_name(p): p for p in sorted(PACKAGE.rglob("*.py"))}
MODULES = set(SOURCES) | {_module_name(p) for p in PACKAGE.rglob("*.pyi")}


def _is_type_checking(test: ast.expr) -> bool:
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING"
    )


def _module_level_imports(body: list[ast.stmt]):
    """The import statements that run when the module is imported: at module level, in
    module-level ``if``/``try``/``with`` and class bodies; not in functions, not under
    ``if TYPE_CHECKING:``."""
    for node in body:
        if isinstance(node, (ast.Import, ast.ImportFrom)):
            yield node
        elif isinstance(node, ast.If):
            if not _is_type_checking(node.test):
                yield from _module_level_imports(node.body)
            yield from _module_level_imports(node.orelse)
        elif isinstance(node, ast.Try):
            for block in (node.body, node.orelse, node.finalbody, *(h.body for h in node.handlers)):
                yield from _module_level_imports(block)
        elif isinstance(node, (ast.With, ast.ClassDef)):
            yield from _module_level_imports(node.body)


def _edges(name: str, path: Path, modules: set[str]) -> set[str]:
    """The ``modules`` that module ``name`` imports at import time. ``from X import a``
    imports ``X.a`` when that is a module, else ``X``."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    out: set[str] = set()
    for node in _module_level_imports(tree.body):
        if isinstance(node, ast.Import):
            out.update(a.name for a in node.names if a.name in modules)
            continue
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


def _find_cycle(graph: dict[str, set[str]]) -> list[str] | None:
    """A cycle of ``graph`` (module -> modules it imports) as a path, or None."""
    state: dict[str, int] = {}  # 1: on the current path, 2: done
    stack: list[str] = []

    def visit(node: str) -> list[str] | None:
        state[node] = 1
        stack.append(node)
        for nxt in sorted(graph.get(node, ())):
            if state.get(nxt) == 1:
                return stack[stack.index(nxt):] + [nxt]
            if nxt not in state:
                found = visit(nxt)
                if found:
                    return found
        stack.pop()
        state[node] = 2
        return None

    for name in sorted(graph):
        if name not in state:
            found = visit(name)
            if found:
                return found
    return None


def test_the_package_has_no_import_cycle():
    graph = {name: _edges(name, path, MODULES) for name, path in SOURCES.items()}
    assert graph["gripcore"] >= {"gripcore.config", "gripcore.simulate", "gripcore.study"}
    assert "gripcore.config._schema" in graph["gripcore.config._sections"]
    cycle = _find_cycle(graph)
    assert cycle is None, "import cycle: " + " -> ".join(cycle or [])


def test_the_import_graph_holds_only_imports_that_run_and_finds_a_cycle(tmp_path):
    pkg = tmp_path / "pkg"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("from . import a\n")
    (pkg / "a.py").write_text("from .b import x\n")
    (pkg / "b.py").write_text(
        "from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    from . import c\n"
        "from . import a\n"
    )
    (pkg / "c.py").write_text("def f():\n    from . import a\n")
    mods = {"pkg", "pkg.a", "pkg.b", "pkg.c"}
    graph = {m: _edges(m, pkg / ("__init__.py" if m == "pkg" else f"{m[4:]}.py"), mods) for m in mods}
    assert graph == {"pkg": {"pkg.a"}, "pkg.a": {"pkg.b"}, "pkg.b": {"pkg.a"}, "pkg.c": set()}
    assert _find_cycle(graph) == ["pkg.a", "pkg.b", "pkg.a"]
    assert _find_cycle({"pkg.a": {"pkg.b"}, "pkg.b": set()}) is None


@pytest.mark.parametrize("name", sorted(SOURCES))
def test_no_file_over_400_lines(name):
    n = len(SOURCES[name].read_text(encoding="utf-8").splitlines())
    assert n <= MAX_LINES, f"{SOURCES[name]} has {n} lines"


def test_the_stub_is_short_too():
    stub = PACKAGE / "_core.pyi"
    assert len(stub.read_text(encoding="utf-8").splitlines()) <= MAX_LINES


REPO = Path(__file__).resolve().parent.parent  # the checkout (the package may be installed)
MAX_REPO_LINES = 450
SOURCE_DIRS = ("python", "rust", "tests", "benches", "examples", "docs")


def _repo_sources() -> list[Path]:
    out = []
    for d in SOURCE_DIRS:
        for ext in ("*.py", "*.pyi", "*.rs"):
            out += [p for p in (REPO / d).rglob(ext) if "target" not in p.relative_to(REPO).parts]
    return sorted(out)


def test_no_source_or_test_file_of_the_repository_over_450_lines():
    files = _repo_sources()
    assert REPO / "rust" / "gripcore" / "src" / "lib.rs" in files and Path(__file__) in files
    long = {str(p.relative_to(REPO)): n for p in files
            if (n := len(p.read_text(encoding="utf-8").splitlines())) > MAX_REPO_LINES}
    assert long == {}, f"over {MAX_REPO_LINES} lines: {long}"


# ---------------------------------------------------------------- the documented surface

#: The submodules the package's docstring documents, attributes of ``gripcore`` once imported.
DOCUMENTED_SUBMODULES = {"cli", "config", "errors", "grasp", "mujoco", "paper", "plot", "provenance",
                         "result", "result_file", "sample", "simulate", "study", "tuning"}

#: Submodules that become attributes of ``gripcore`` only when something imports them (the
#: Gymnasium environment needs its extra; the grasp plot and the animation need matplotlib).
LAZY_SUBMODULES = {"animate", "gym", "plot_grasp"}


def test_dir_of_gripcore_is_all_and_the_documented_submodules():
    public = {n for n in dir(gripcore) if not n.startswith("_")} - LAZY_SUBMODULES
    surface = set(gripcore.__all__) - {"__version__"}  # `plot`, `simulate` are in both
    assert public - (DOCUMENTED_SUBMODULES - surface) == surface
    assert {"Any", "sys", "importlib", "annotations"}.isdisjoint(dir(gripcore))
    for name in DOCUMENTED_SUBMODULES:
        assert f":mod:`~gripcore.{name}`" in gripcore.__doc__, name
        module = importlib.import_module(f"gripcore.{name}")
        assert name in surface or getattr(gripcore, name) is module


# ---------------------------------------------------------------- outputs and axes live in the core


def _code_strings(path: Path) -> list[ast.Constant]:
    """The string literals of a module, docstrings left out."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    docs = {id(n.body[0].value) for n in ast.walk(tree)
            if isinstance(n, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef))
            and n.body and isinstance(n.body[0], ast.Expr) and isinstance(n.body[0].value, ast.Constant)}
    # a bare string after an assignment documents it (attribute docstrings)
    docs |= {id(n.value) for n in ast.walk(tree) if isinstance(n, ast.Expr) and isinstance(n.value, ast.Constant)}
    return [n for n in ast.walk(tree)
            if isinstance(n, ast.Constant) and isinstance(n.value, str) and id(n) not in docs]


OUTPUT_NAMES = {o["name"] for o in _core.outputs()}
OUTPUT_UNITS = {o["unit"] for o in _core.outputs()}


def test_the_core_names_the_outputs_axes_and_geometry():
    outs = _core.outputs()
    assert [o["name"] for o in outs][:2] == ["t", "q"] and outs[-1]["name"] == "weights_norm"
    assert {o["name"]: o["unit"] for o in outs}["force"] == "N"
    assert all(o["description"] and o["equation"] and o["dims"][0] == "time" for o in outs)
    geo = _core.geometry()
    assert tuple(geo["axes"]) == gripcore.AXES and geo["fingers"] == 3
    # the default contact point of an axis: the travel 80 - 30 mm along it, |cos| or |sin|
    th = math.radians(geo["finger_angles_deg"][1])
    assert geo["default_contact_points"][2:4] == pytest.approx((0.05 * abs(math.cos(th)), 0.05 * abs(math.sin(th))))
    assert gripcore.config.DEFAULT_CONTACT_POINTS == tuple(DEFAULTS["contact"]["points"])
    res = gripcore.simulate({"sim": {"t_end": 0.01}})
    per_axis = {o["name"] for o in outs if o["dims"] == ("time", "axis")}
    assert per_axis == set(gripcore.result.QUANTITIES)
    assert res.to_pandas(units="attrs").attrs["units"]["force_x1"] == "N"


def test_no_axis_name_is_written_in_python():
    axes = set(_core.geometry()["axes"])
    for name, path in SOURCES.items():
        found = sorted({c.value for c in _code_strings(path)} & axes)
        assert not found, f"{path} writes the axis names {found}: use gripcore.AXES"


def test_no_output_name_table_or_unit_is_written_in_python():
    for name, path in SOURCES.items():
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            if isinstance(node, ast.Dict):
                pairs = [(k.value, v.value) for k, v in zip(node.keys, node.values)
                         if isinstance(k, ast.Constant) and isinstance(v, ast.Constant)]
                # a unit table {"q": "m", ...}, or a record {"quantity": "z", "unit": "m"}
                units = [(k, v) for k, v in pairs if k in OUTPUT_NAMES and isinstance(v, str) and v in OUTPUT_UNITS]
                names = [v for k, v in pairs if k not in ("unit", "units") and v in OUTPUT_NAMES]
                units += [(k, v) for k, v in pairs if k in ("unit", "units") and names and v in OUTPUT_UNITS]
                assert not units, f"{path}:{node.lineno} writes the units {units}: they are the core's"
            if isinstance(node, (ast.Tuple, ast.List, ast.Set, ast.Dict)):
                items = node.keys if isinstance(node, ast.Dict) else node.elts
                names = [e.value for e in items if isinstance(e, ast.Constant) and e.value in OUTPUT_NAMES]
                assert len(names) < 3, f"{path}:{node.lineno} lists the outputs {names}: use _core.outputs()"


# ---------------------------------------------------------------- defaults live in the core

# Values of the paper that appear nowhere else: a float literal equal to one of them in
# the package's Python is a copy of a default.
DISTINCTIVE = ("gripper.J_G", "gripper.gamma", "friction.fv", "friction.fc", "friction.fs",
               "contact.ks", "controller.Kf")


def _floats(path: Path) -> set[float]:
    tree = ast.parse(path.read_text(encoding="utf-8"))
    return {n.value for n in ast.walk(tree) if isinstance(n, ast.Constant) and type(n.value) is float}


def test_no_physical_default_is_written_in_python():
    values = {}
    for path in DISTINCTIVE:
        section, name = path.split(".")
        v = DEFAULTS[section][name]
        values[path] = float(v if isinstance(v, (int, float)) else v[0])
    assert values["gripper.J_G"] == 6.1e-6 and values["contact.ks"] == 300.0  # the paper's
    for name, path in SOURCES.items():
        found = _floats(path)
        copies = [f"{p} = {v!r}" for p, v in values.items() if v in found]
        assert not copies, f"{path} writes the core's default {', '.join(copies)}"


def _bindings(path: Path):
    """(field name or dotted path, literal value) of every dict entry ``"Kv": 20.0`` and
    keyword ``Kv=20.0`` with a number or string literal."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    for node in ast.walk(tree):
        if isinstance(node, ast.Dict):
            for k, v in zip(node.keys, node.values):
                if isinstance(k, ast.Constant) and isinstance(k.value, str) and isinstance(v, ast.Constant):
                    yield k.value, v.value
        elif isinstance(node, ast.keyword) and node.arg and isinstance(node.value, ast.Constant):
            yield node.arg, node.value.value


def test_no_field_is_bound_to_its_default_in_python():
    by_path = {e["path"]: e for e in SCHEMA}
    by_name: dict[str, list] = {}
    for e in SCHEMA:
        by_name.setdefault(e["name"], []).append(e)
    for name, path in SOURCES.items():
        for key, value in _bindings(path):
            entries = [by_path[key]] if key in by_path else by_name.get(key, [])
            for e in entries:
                d = DEFAULTS[e["section"]][e["name"]]
                if e["kind"] in ("float", "axis") and isinstance(value, float) and d == value:
                    pytest.fail(f"{path}: {key} = {value!r} is the core's default of {e['path']}")


# ---------------------------------------------------------------- presets are data


def _preset_files() -> dict[str, Path]:
    return {p.stem: p for p in (PACKAGE / "paper" / "presets").glob("*.toml")}


def test_every_preset_is_a_toml_file_in_the_package():
    files = _preset_files()
    assert set(files) == {"paper_case1", "paper_case2"} == set(gripcore.presets.PRESETS)
    for name, path in files.items():
        assert gripcore.presets.text(name) == path.read_text(encoding="utf-8")
        assert Config.from_toml(path) == gripcore.presets.get(name)
        assert gripcore.presets.summary(name).startswith("paper Case")


@pytest.mark.parametrize("name", ["paper_case1", "paper_case2"])
def test_a_preset_holds_only_what_it_changes_from_the_defaults(name):
    data = tomllib.loads(gripcore.presets.text(name))
    written = {f"{s}.{k}" for s, fields in data.items() for k in fields}
    assert written == set(gripcore.presets.get(name).diff())
    assert written >= {"controller.kind"}


def test_presets_give_the_configs_they_gave_before():
    # The same configs as the hand-written presets gave: Config() is Case 2 with PD; Case 1
    # is Case 2 without the force loop.
    assert gripcore.presets.paper_case2("pd") == Config()
    assert gripcore.presets.paper_case2() == Config().replace("controller.kind", "critic")
    assert gripcore.presets.paper_case1("pid") == Config().replace_many(
        {"controller.kind": "pid", "force.desired": 0.0, "force.gate": "off"})
    assert gripcore.presets.CONTROLLERS == tuple(_core_words("controller.kind"))


def _core_words(path: str) -> list[str]:
    return next(e["words"] for e in _core.schema() if e["path"] == path)


def test_gripcore_presets_is_importable_by_its_old_name():
    mod = importlib.import_module("gripcore.presets")
    assert mod is gripcore.presets is importlib.import_module("gripcore.paper.presets")
    from gripcore.presets import paper_case2

    assert paper_case2(controller="critic").controller.kind == "critic"


# ---------------------------------------------------------------- CLI choices from one source


def _choices(command: str, option: str) -> tuple:
    parser = build_parser()
    sub = next(a for a in parser._actions if a.dest == "command")
    action = next(a for a in sub.choices[command]._actions if option in a.option_strings)
    return tuple(action.choices)


@pytest.mark.parametrize("command", ["run", "config", "sweep"])
def test_cli_controllers_are_the_schema_words(command):
    assert _choices(command, "--controller") == tuple(_core_words("controller.kind"))


def test_cli_plot_kinds_are_the_plot_registry():
    assert _choices("run", "--plot-kind") == tuple(gripcore.plot.KINDS)
    assert "force_errors" in gripcore.plot.KINDS


@pytest.mark.parametrize("kind", sorted(gripcore.plot.KINDS))
def test_cli_draws_every_plot_kind(kind, tmp_path, capsys):
    png = tmp_path / f"{kind}.png"
    code = main(["run", "paper_case2", "--controller", "critic", "--set", "sim.t_end=0.2",
                 "--plot", str(png), "--plot-kind", kind])
    assert code == 0, capsys.readouterr().err
    assert f"wrote {png}" in capsys.readouterr().out
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


# ---------------------------------------------------------------- the stub is true


def test_the_stub_declares_what_the_native_module_has():
    tree = ast.parse((PACKAGE / "_core.pyi").read_text(encoding="utf-8"))
    functions = {n.name for n in tree.body if isinstance(n, ast.FunctionDef)}
    classes = {n.name for n in tree.body if isinstance(n, ast.ClassDef)}
    names = {t.id for n in tree.body if isinstance(n, ast.AnnAssign) for t in [n.target]}
    runtime = {n for n in dir(_core) if not n.startswith("_")}
    native = {n.name for n in tree.body if isinstance(n, ast.ClassDef)
              and not any(getattr(b, "id", None) == "TypedDict" for b in n.bases)}
    assert functions | native == runtime == set(_core.__all__) - {"__version__"}
    assert "ConfigError" in classes and "__version__" in names
    for name in functions:
        assert callable(getattr(_core, name)), name
    # the TypedDicts name the keys the core gives
    typed = {n.name: {s.target.id for s in n.body if isinstance(s, ast.AnnAssign)}
             for n in tree.body if isinstance(n, ast.ClassDef)}
    assert typed["SchemaEntry"] == set(_core.schema()[0])
    out = _core.simulate({"sim": {"t_end": 0.01}})
    assert typed["SimOutput"] == set(out)
    with pytest.raises(_core.ConfigError) as info:
        _core.validate({"controller": {"Kv": -1.0}})
    assert typed["ErrorEntry"] == set(info.value.errors[0])
