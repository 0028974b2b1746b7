"""Configuration: errors that name the field, equivalent inputs, TOML round trips,
replace(), per-axis scalars (the warnings a config gives: ``test_config_warnings.py``)."""

from __future__ import annotations

import math
import warnings
from decimal import Decimal

import numpy as np
import pytest

import gripcore
from gripcore import Config, ConfigError, GripcoreWarning
from gripcore.config import _toml as tomllib
from gripcore.simulate import coerce_config
from conftest import assert_results_identical, run_quiet


@pytest.fixture
def base():
    return gripcore.presets.paper_case2(controller="pd").replace("sim.t_end", 0.5)


def _raises(fn):
    """The ConfigError fn raises (exact type), its message."""
    with pytest.raises(ConfigError) as info:
        fn()
    assert type(info.value) is ConfigError
    assert isinstance(info.value, ValueError)
    return str(info.value)


# ------------------------------------------------------------------ error classes


def test_config_error_is_a_value_error_exported_at_top_level():
    assert issubclass(gripcore.ConfigError, ValueError)
    assert gripcore.ConfigError is gripcore.errors.ConfigError is gripcore._core.ConfigError
    assert "ConfigError" in gripcore.__all__


# ------------------------------------------------------------------ value rules (core)


def test_negative_sigma0(base):
    msg = _raises(lambda: gripcore.simulate(base.replace("friction.sigma0", -1.0)))
    assert "friction.sigma0" in msg and "-1.0" in msg and "> 0" in msg


def test_negative_sigma0_on_one_axis_names_the_axis(base):
    msg = _raises(lambda: base.replace("friction.sigma0", [0.1, 0.1, -2.5, 0.1, 0.1, 0.1]))
    assert "friction.sigma0[2] (x2)" in msg and "-2.5" in msg and "> 0" in msg


@pytest.mark.parametrize("bad", [math.nan, math.inf])
def test_non_finite_ks(base, bad):
    msg = _raises(lambda: gripcore.simulate(base.replace("contact.ks", bad)))
    assert "contact.ks" in msg and "finite" in msg


@pytest.mark.parametrize(
    "path, value, rule",
    [
        ("sim.dt", 0.0, "> 0"),
        ("sim.dt", -1e-3, "> 0"),
        ("sim.t_end", 0.0, "> 0"),
        ("sim.substeps", 0, ">= 1"),
        ("sim.log_every", 0, ">= 1"),
        ("controller.Kv", -1.0, ">= 0"),
        ("reference.duration", 0.0, ">= 1e-6 s"),
        ("gripper.gamma", 0.0, "> 0"),
    ],
)
def test_value_rules(base, path, value, rule):
    msg = _raises(lambda: gripcore.simulate(base.replace(path, value)))
    assert path in msg and rule in msg


def test_sampled_substeps_zero(base):
    msg = _raises(lambda: base.replace_many({"sim.mode": "sampled", "sim.substeps": 0}))
    assert "sim.substeps" in msg and ">= 1" in msg


def test_a_dt_larger_than_t_end_takes_one_step_that_ends_at_t_end(base):
    # Before: rounded to one whole step of dt, past t_end (or to none: an error).
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", GripcoreWarning)
        res = gripcore.simulate(base.replace_many({"sim.t_end": 1e-4, "sim.dt": 1e-3}))
    assert res.t.tolist() == [0.0, 1e-4]


@pytest.mark.parametrize(
    "path, words",
    [
        ("controller.kind", ("critic", "pd", "pid", "exact")),
        ("friction.model", ("lugre", "none")),
        ("force.gate", ("contact", "always", "off")),
        ("sim.mode", ("continuous", "sampled")),
        ("gripper.mass_formula", ("reflected", "as-printed")),
    ],
)
def test_unknown_enum_word(base, path, words):
    msg = _raises(lambda: gripcore.simulate(base.replace(path, "foo")))
    assert path in msg and "foo" in msg
    for w in words:
        assert w in msg


def test_simulate_many_error_names_the_config_index(base):
    cfgs = [base, {"sim": {"dt": 0.0}}]
    msg = _raises(lambda: gripcore.simulate_many(cfgs, threads=2))
    assert "configs[1]" in msg and "sim.dt" in msg


# ------------------------------------------------------------------ structure


def test_unknown_section_did_you_mean():
    msg = _raises(lambda: Config.from_dict({"controler": {"Kv": 30.0}}))
    assert "controler" in msg and "did you mean 'controller'" in msg


def test_unknown_field_did_you_mean():
    msg = _raises(lambda: Config.from_dict({"controller": {"Kvv": 30.0}}))
    assert "controller.Kvv" in msg and "Kv'?" in msg and "did you mean 'controller.Kv'" in msg


def test_unknown_path_in_replace(base):
    msg = _raises(lambda: base.replace("controller.Kvv", 30.0))
    assert "controller.Kvv" in msg and "'controller.Kv'" in msg
    msg = _raises(lambda: base.replace("controler.Kv", 30.0))
    assert "did you mean 'controller'" in msg


def test_field_in_wrong_section_points_to_the_right_one():
    msg = _raises(lambda: Config.from_dict({"controller": {"ks": 1.0}}))
    assert "controller.ks" in msg and "contact.ks" in msg


@pytest.mark.parametrize("build", ["dict", "replace", "section"])
def test_per_axis_list_of_length_5(base, build):
    five = [300.0] * 5
    fns = {
        "dict": lambda: Config.from_dict({"contact": {"ks": five}}),
        "replace": lambda: base.replace("contact.ks", five),
        "section": lambda: gripcore.config.ContactConfig(ks=five),
    }
    msg = _raises(fns[build])
    assert "contact.ks" in msg and "a list of 6 numbers" in msg and msg.count("300.0") == 5


def test_per_axis_list_of_length_5_in_the_core():
    # The native layer checks the structure too, when handed a dict directly.
    msg = _raises(lambda: gripcore._core.simulate({"contact": {"ks": [300.0] * 5}}))
    assert "contact.ks" in msg and "6" in msg


@pytest.mark.parametrize(
    "path, value",
    [
        ("controller.Kv", "fast"),
        ("sim.dt", "1e-3"),
        ("controller.Gamma", "10"),
        ("controller.Kv", True),
        ("contact.points", [0.1, 0.1, "x", 0.1, 0.1, 0.1]),
        ("sim.log_every", 2.5),
        ("controller.kind", 3),
    ],
)
def test_wrong_type(base, path, value):
    msg = _raises(lambda: base.replace(path, value))
    assert path in msg
    assert repr(value) in msg or "'x'" in msg


def test_string_where_number_goes_in_the_core():
    msg = _raises(lambda: gripcore._core.simulate({"controller": {"Kv": "fast"}}))
    assert "controller.Kv" in msg and "number" in msg


@pytest.mark.parametrize(
    "B, lengths",
    [
        ([[0.0] * 24] * 5, [5]),  # the lengths of the offending values: 5 rows
        ([[0.0] * 24] * 7, [7]),
        ([[0.0] * 23] * 6, [23] * 6),  # every row of 23
        ([[0.0] * 24] * 5 + [[0.0] * 25], [25]),  # the last row
        (np.zeros((24, 6)), [24]),
        (1.0, [None]),
    ],
)
def test_B_of_the_wrong_shape(base, B, lengths):
    with pytest.raises(ConfigError) as info:
        base.replace("controller.B", B)
    msg = str(info.value)
    assert "controller.B must be a 6 x 24 matrix" in msg or "must be a row of 24 numbers" in msg
    errors = info.value.errors
    assert [e["field"] for e in errors] == ["controller.B"] * len(lengths)
    assert [len(e["value"]) if isinstance(e["value"], list) else None for e in errors] == lengths
    # A row of the wrong length is named by its index and axis.
    for e in errors:
        if e["rule"] == "must be a row of 24 numbers":
            assert isinstance(e["index"], int) and e["axis"] == ("x1", "y1", "x2", "y2", "x3", "y3")[e["index"]]


def test_B_of_the_right_shape_is_accepted_and_used():
    cfg = gripcore.presets.paper_case2("critic").replace("sim.t_end", 0.5)
    B = np.zeros((6, 24))
    B[:, :6] = np.eye(6)  # the documented default selection matrix
    same = run_quiet(cfg.replace("controller.B", B))
    assert same.config.controller.B == tuple(tuple(row) for row in B.tolist())
    assert_results_identical(same, run_quiet(cfg))
    other = run_quiet(cfg.replace("controller.B", 2.0 * B))
    assert not np.array_equal(other.tau, same.tau)


def test_B_wrong_shape_in_the_core():
    msg = _raises(lambda: gripcore._core.simulate({"controller": {"B": [[0.0] * 23] * 6}}))
    assert msg.startswith("6 errors: controller.B[0] (x1) must be a row of 24 numbers")
    assert "; and 1 more" in msg


def test_section_of_the_wrong_type():
    msg = _raises(lambda: Config.from_dict({"sim": 3}))
    assert msg == "sim must be a table (dict) of fields, got 3"
    msg = _raises(lambda: Config(sim=3))
    assert "sim" in msg


# ------------------------------------------------------------------ equivalent inputs


def test_dict_toml_path_and_config_give_identical_results(base, tmp_path):
    cfg = base.replace_many({"controller.Kv": 25.0, "contact.ks": [280.0, 290, 300, 310, 320, 330]})
    from_cfg = run_quiet(cfg)
    from_dict = run_quiet(cfg.to_dict())
    path = tmp_path / "cfg.toml"
    cfg.to_toml(path)
    from_path = run_quiet(path)
    from_str = run_quiet(str(path))
    for other in (from_dict, from_path, from_str):
        assert other.config == cfg
        assert_results_identical(from_cfg, other)


def test_preset_name_as_config_source():
    cfg = coerce_config("paper_case2")
    assert cfg == gripcore.presets.paper_case2()
    with pytest.raises(FileNotFoundError):
        coerce_config("no_such_file.toml")


@pytest.mark.parametrize(
    "cfg",
    [
        gripcore.presets.paper_case1(),
        gripcore.presets.paper_case2("pid"),
        Config(),
        gripcore.presets.paper_case2("critic").replace_many(
            {
                "controller.B": [[0.1 * (i + j) for j in range(24)] for i in range(6)],
                "contact.points": [0.1 + 0.2, 1e-17, 1 / 3, 2.5e-3, 7.0, 0.0],
                "reference.end": [0.01] * 6,
                "observer.sigma0": 0.3,
                "friction.fs": [0.3, 0.31, 0.32, 0.33, 0.34, 0.35],
                "sim.seed": 2**40 + 1,
                "sim.mode": "sampled",
                "disturbance.kind": "sine",
            }
        ),
    ],
    ids=["case1", "case2-pid", "defaults", "everything-changed"],
)
def test_toml_round_trip_is_exact(cfg, tmp_path):
    path = tmp_path / "c.toml"
    text = cfg.to_toml(path)
    assert path.read_text(encoding="utf-8") == text
    back = Config.from_toml(path)
    assert back == cfg
    assert back.to_core() == cfg.to_core()
    assert Config.from_toml_str(text) == cfg
    assert Config.from_dict(tomllib.loads(text)) == cfg


def test_default_config_is_paper_case2_pd_and_matches_core_defaults():
    assert Config() == gripcore.presets.paper_case2("pd")
    # The core's own defaults (an empty dict) agree with the Python defaults.
    native = gripcore._core.simulate({"sim": {"t_end": 0.5}})
    py = run_quiet(Config(sim={"t_end": 0.5}))
    for key in ("t", "q", "v", "z", "tau", "force", "q_des"):
        np.testing.assert_array_equal(native[key], getattr(py, key), err_msg=key)


# ------------------------------------------------------------------ replace


def test_replace_changes_only_that_field(base):
    new = base.replace("controller.Kv", 30.0)
    assert new.controller.Kv == 30.0 and base.controller.Kv == 20.0  # immutable original
    assert new.diff(base) == {"controller.Kv": (30.0, 20.0)}
    assert new.get("controller.Kv") == 30.0
    assert new.replace("controller.Kv", 20.0) == base
    with pytest.raises(Exception):
        new.controller.Kv = 40.0  # frozen


def test_replace_changes_the_simulation_accordingly(base):
    a, b = run_quiet(base), run_quiet(base.replace("controller.Kv", 30.0))
    assert not np.array_equal(a.q, b.q)
    for res, kv in ((a, 20.0), (b, 30.0)):
        r = (res.v - res.v_des) + 5.0 * (res.q - res.q_des)
        np.testing.assert_allclose(res.tau_parts["pd"], -kv * r, rtol=0, atol=1e-12)
    # Both start from the same state; the first torque scales with Kv.
    np.testing.assert_array_equal(a.q[0], b.q[0])
    np.testing.assert_allclose(b.tau[0], 1.5 * a.tau[0], rtol=1e-15)
    # A stiffer loop tracks better.
    assert b.metrics["rms_tracking_error"] < a.metrics["rms_tracking_error"]


def test_replace_keyword_form(base):
    new = base.replace(**{"controller.Kv": 30.0, "sim.dt": 5e-4})
    assert new.diff(base) == {"controller.Kv": (30.0, 20.0), "sim.dt": (5e-4, 1e-3)}


def test_a_decimal_is_a_number_in_replace_the_run_the_controller_and_a_batch(base):
    # Decimal is not a numbers.Real: it was stored as given, validated by the core, and
    # then refused (TypeError) by simulate, Controller and simulate_many.
    cfg = base.replace_many({"controller.Kv": Decimal("30"), "sim.t_end": Decimal("0.01")})
    ref = base.replace_many({"controller.Kv": 30.0, "sim.t_end": 0.01})
    assert cfg == ref and type(cfg.controller.Kv) is float and type(cfg.sim.t_end) is float
    assert_results_identical(run_quiet(cfg), run_quiet(ref))
    assert gripcore.Controller(cfg).kind == "pd"
    d = {"sim": {"t_end": Decimal("0.01"), "log_every": Decimal("2")}}
    [many] = gripcore.simulate_many([d])
    assert len(many.t) == len(run_quiet(ref.replace("sim.log_every", 2)).t) == 6
    with pytest.raises(ConfigError, match=r"sim\.t_end"):
        base.replace("sim.t_end", Decimal("NaN"))


# ------------------------------------------------------------------ per-axis scalars


@pytest.mark.parametrize(
    "path, value",
    [("contact.ks", 300.0), ("controller.Kv", 20.0), ("friction.sigma0", 0.1), ("gripper.m", 0.1)],
)
def test_scalar_per_axis_equals_six_equal_values(base, path, value):
    scalar = base.replace(path, value)
    listed = base.replace(path, [value] * 6)
    assert scalar.get(path) == value and listed.get(path) == (value,) * 6
    assert scalar.to_core() == listed.to_core()
    assert_results_identical(run_quiet(scalar), run_quiet(listed))


def test_per_axis_accepts_numpy_and_tuples(base):
    arr = np.array([0.2, 0.21, 0.22, 0.23, 0.24, 0.25])
    a = base.replace("friction.sigma1", arr)
    b = base.replace("friction.sigma1", tuple(arr.tolist()))
    assert a == b and a.friction.sigma1 == tuple(arr.tolist())
    assert base.replace("contact.ks", np.float64(300.0)).contact.ks == 300.0


def test_per_axis_values_reach_their_axis(base):
    # A different contact point on each axis: the reference ends on each one's own.
    pts = [0.01, 0.02, 0.03, 0.04, 0.05, 0.06]
    res = run_quiet(base.replace_many({"contact.points": pts, "sim.t_end": 10.5}))
    np.testing.assert_array_equal(res.q_des[-1], pts)


# ------------------------------------------------------------------ TOML files


def test_unparsable_toml_names_file_and_line(tmp_path):
    path = tmp_path / "broken.toml"
    path.write_text("[sim]\nt_end = 1.0\ndt = = 2\n", encoding="utf-8")
    msg = _raises(lambda: Config.from_toml(path))
    assert str(path) in msg and "line 3" in msg
    msg = _raises(lambda: gripcore.simulate(path))
    assert str(path) in msg and "line 3" in msg


def test_unknown_key_in_toml_names_file(tmp_path):
    path = tmp_path / "typo.toml"
    path.write_text("[sim]\nt_endd = 1.0\n", encoding="utf-8")
    msg = _raises(lambda: Config.from_toml(path))
    assert str(path) in msg and "sim.t_endd" in msg and "'sim.t_end'" in msg


def test_partial_toml_takes_defaults(tmp_path):
    path = tmp_path / "short.toml"
    path.write_text('[controller]\nkind = "pid"\n\n[sim]\nt_end = 0.5\n', encoding="utf-8")
    cfg = Config.from_toml(path)
    assert cfg == Config().replace_many({"controller.kind": "pid", "sim.t_end": 0.5})


# ------------------------------------------------------------------ property: TOML round trip

from hypothesis import given, settings, strategies as st  # noqa: E402

# Valid values only (an invalid one cannot make a Config), every bit of them kept.
_finite = st.floats(allow_nan=False, allow_infinity=False, width=64)
_non_negative = st.floats(min_value=0.0, allow_infinity=False, width=64)


def _axis(values):
    return st.one_of(values, st.lists(values, min_size=6, max_size=6))


@settings(max_examples=60, deadline=None, database=None)
@given(ks=_axis(_non_negative), points=_axis(_finite), kv=_axis(_non_negative),
       dt=st.floats(1e-6, 12.0), seed=st.integers(0, 2**63 - 1),
       kind=st.sampled_from(gripcore.presets.CONTROLLERS))
def test_toml_round_trip_property(ks, points, kv, dt, seed, kind):
    cfg = Config().replace_many({"contact.ks": ks, "contact.points": points, "controller.Kv": kv,
                                 "sim.dt": dt, "sim.seed": seed, "controller.kind": kind})
    text = cfg.to_toml()
    assert Config.from_toml_str(text) == cfg


def test_config_error_pickles_across_processes():
    # A ConfigError raised in a worker process (a sweep on a process pool or Dask) must
    # come back to the caller intact.
    import pickle

    with pytest.raises(gripcore.ConfigError) as info:
        gripcore.simulate({"friction": {"sigma0": -1.0}})
    back = pickle.loads(pickle.dumps(info.value))
    assert type(back) is gripcore.ConfigError
    assert str(back) == str(info.value) == "friction.sigma0 must be > 0, got -1.0"
    assert back.errors == info.value.errors == [
        {"field": "friction.sigma0", "index": None, "axis": None, "value": -1.0, "rule": "must be > 0"}
    ]
