"""A fuzz test of the Python boundary (issue 12): the config tree, the TOML text, the
members of a result file and the command line's arguments. Whatever comes in, the answer
is a result or one of the documented errors (``ConfigError``, ``ResultFileError``, exit
code 2 with an ``error:`` line), never another exception or a traceback. Bounded for CI:
each property has a fixed number of examples and a per-example deadline."""

from __future__ import annotations

import io
import json
import warnings
from datetime import timedelta

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import gripcore
from gripcore import _core
from gripcore.cli import main
from conftest import run_quiet

BOUNDED = settings(
    max_examples=60,
    deadline=timedelta(seconds=10),
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
    database=None,
)

SCHEMA = _core.schema()
PATHS = [e["path"] for e in SCHEMA]
SECTIONS = sorted({p.split(".")[0] for p in PATHS})

leaf = st.one_of(
    st.none(), st.booleans(), st.integers(-(2**70), 2**70),
    st.floats(allow_nan=True, allow_infinity=True), st.text(max_size=8),
    st.sampled_from(["pd", "critic", "sampled", "lugre", "identity", "line", "noise"]),
)
value = st.recursive(leaf, lambda inner: st.lists(inner, max_size=7)
                     | st.dictionaries(st.text(max_size=5), inner, max_size=3), max_leaves=20)
field = st.sampled_from(PATHS + ["controller.Kvv", "nope.x", "sim"])


@st.composite
def config_trees(draw):
    tree: dict = {}
    for path in draw(st.lists(field, max_size=6)):
        section, _, name = path.partition(".")
        sec = tree.setdefault(section, {})
        if isinstance(sec, dict):
            sec[name or "x"] = draw(value)
    if draw(st.booleans()):
        tree[draw(st.sampled_from(SECTIONS + ["junk"]))] = draw(value)
    return tree


@BOUNDED
@given(config_trees())
def test_fuzz_config_tree(tree):
    try:
        cfg = gripcore.Config.from_dict(tree)
    except gripcore.ConfigError as e:
        assert str(e) and isinstance(e.errors, list) and e.errors
        return
    plan = _core.plan(cfg.to_core())
    assert plan["steps"] >= 1 and plan["end"] > 0
    assert plan["last_step"] > 0 and plan["last_step"] <= plan["period"] * (1 + 1e-12)


toml_text = st.one_of(
    st.text(max_size=200),
    st.builds(lambda t: _core_toml(t), config_trees()),
    st.sampled_from(["\ufeff[sim]\nt_end = 1.0\n", "[controller]\nKv = " + "[" * 5000,
                     "[sim]\nt_end = 1e400\n", "[[sim]]\n", "a.b.c = 1\n"]),
)


def _core_toml(tree):
    from gripcore.config import _toml

    try:
        return _toml.dumps(tree)
    except Exception:  # noqa: BLE001 - not every tree is TOML (None, mixed arrays)
        return json.dumps(tree, default=str)


@BOUNDED
@given(toml_text)
def test_fuzz_toml_text(text):
    try:
        gripcore.Config.from_toml_str(text)
    except gripcore.ConfigError as e:
        assert str(e)


@BOUNDED
@given(st.binary(max_size=300))
def test_fuzz_toml_bytes(tmp_path_factory, data):
    p = tmp_path_factory.mktemp("toml") / "c.toml"
    p.write_bytes(data)
    try:
        gripcore.Config.from_toml(p)
    except gripcore.ConfigError as e:
        assert str(p) in str(e)


@pytest.fixture(scope="module")
def members(tmp_path_factory):
    res = run_quiet(gripcore.Config().replace_many({"controller.kind": "pd", "sim.t_end": 0.01}))
    path = res.save(tmp_path_factory.mktemp("npz") / "good.npz")
    with np.load(path) as z:
        return {k: z[k] for k in z.files}


arrays = st.one_of(
    st.builds(np.zeros, st.tuples(st.integers(0, 4), st.integers(0, 7))),
    st.builds(lambda n: np.full(n, np.nan), st.integers(0, 4)),
    st.builds(lambda n: np.ones(n) + 1j, st.integers(0, 4)),
    st.builds(lambda s: np.array(s), st.text(max_size=20)),
    st.builds(lambda x: np.array(x), st.integers(-5, 5) | st.floats()),
    st.just(np.array([True, False])),
)


@BOUNDED
@given(st.data())
def test_fuzz_npz_members(members, tmp_path_factory, data):
    m = dict(members)
    for key in data.draw(st.lists(st.sampled_from(sorted(m)), max_size=3, unique=True)):
        if data.draw(st.booleans()):
            del m[key]
        else:
            m[key] = data.draw(arrays)
    if data.draw(st.booleans()):
        m[data.draw(st.sampled_from(["metrics", "divergence", "warnings", "config"]))] = np.array(
            data.draw(st.sampled_from(['{"a": [1, "x"]}', "[1, 2]", '{"t": 1}', "null", "{",
                                       '"x"', "[controller]\nkind = 3\n"])))
    buf = io.BytesIO()
    np.savez(buf, **m)
    raw = buf.getvalue()
    if data.draw(st.booleans()):
        cut = data.draw(st.integers(0, len(raw)))
        raw = raw[:cut]
    p = tmp_path_factory.mktemp("npz") / "f.npz"
    p.write_bytes(raw)
    try:
        res = gripcore.load(p)
    except gripcore.ResultFileError as e:
        assert str(p) in str(e)
        return
    for key in ("t", "q", "f_hat", "weights_norm"):
        assert np.all(np.isfinite(getattr(res, key)))


WORDS = ["run", "sweep", "config", "presets", "paper_case2", "paper_case1", "nope.toml",
         "--controller", "pd", "critic", "--set", "sim.t_end=0.01", "sim.t_end=-1",
         "controller.Kv=1e308", "sim.mode=sampled", "sim.dt=0.3", "controller.kind=pdd",
         "--grid", "controller.Kv=10,20", "sim.seed=1,2", "contact.ks=[1,2", "--runs", "2",
         "-1", "0", "--seed", "--metrics", "nope", "--threads", "--save", "x.csv",
         "--out", "/nonexistent/x.csv", "--no-progress", "--help", "", "\x00", "é"]


@pytest.fixture
def in_tmp(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # --save and --out write where the words say


@BOUNDED
@given(st.lists(st.sampled_from(WORDS), max_size=8))
def test_fuzz_cli_arguments(in_tmp, capsys, argv):
    # Every run is short: at most 0.01 s of simulated time unless the words ask otherwise.
    if argv and argv[0] in ("run", "sweep"):
        argv = [*argv, "--set", "sim.t_end=0.01"]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        code = main(argv)
    out, err = capsys.readouterr()
    assert code in (0, 1, 2), (argv, code)
    assert "Traceback" not in err and "Traceback" not in out, (argv, err)
    if code == 2 and "usage:" not in err:
        assert "error:" in err, (argv, err)
