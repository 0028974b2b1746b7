"""The one schema, owned by the core: Config's fields and defaults come from it, every
Config is validated by the core when it is built or changed, and a ConfigError lists every
violation with its field, index, axis, value and rule."""

from __future__ import annotations

import dataclasses
import pickle
import warnings

import numpy as np
import pytest

import gripcore
from gripcore import Config, ConfigError, _core
from gripcore.config import SECTION_CLASSES, SECTIONS

SECTION_ORDER = ("gripper", "friction", "contact", "reference", "force", "controller",
                 "observer", "disturbance", "noise", "sim", "object")
KINDS = {"float", "axis", "int", "word", "matrix"}


def _error(fn) -> ConfigError:
    with pytest.raises(ConfigError) as info:
        fn()
    assert type(info.value) is ConfigError
    return info.value


def _entry(field, index, axis, value, rule):
    return {"field": field, "index": index, "axis": axis, "value": value, "rule": rule}


# ---------------------------------------------------------------- the schema


def test_schema_lists_every_field_with_unit_description_and_rule():
    schema = _core.schema()
    assert tuple(dict.fromkeys(e["section"] for e in schema)) == SECTION_ORDER == SECTIONS
    assert len({e["path"] for e in schema}) == len(schema)
    for e in schema:
        assert e["path"] == f"{e['section']}.{e['name']}"
        assert e["kind"] in KINDS, e
        for key in ("unit", "description", "rule"):
            assert isinstance(e[key], str), (e["path"], key)
        assert e["description"].strip() and e["rule"].strip(), e["path"]
        assert e["shape"] == {"axis": [6], "matrix": [6, 24]}.get(e["kind"], []), e["path"]
        if e["kind"] == "word":
            assert e["words"] and all(isinstance(w, str) for w in e["words"]), e["path"]
            assert e["default"] in e["words"], e["path"]
        else:
            assert e["words"] is None, e["path"]
        if e["optional"]:
            assert e["default"] is None and e["derived"] in {x["path"] for x in schema}
        else:
            assert e["derived"] is None and e["default"] is not None, e["path"]


def test_schema_names_the_optional_fields_and_what_they_derive_from():
    derived = {e["path"]: e["derived"] for e in _core.schema() if e["optional"]}
    assert derived == {
        "reference.end": "contact.points",
        "observer.sigma0": "friction.sigma0",
        "observer.fc": "friction.fc",
        "observer.fs": "friction.fs",
        "observer.vs": "friction.vs",
    }
    kinds = {e["path"]: e["kind"] for e in _core.schema()}
    assert kinds["controller.B"] == "matrix"
    assert {p for p, k in kinds.items() if k == "int"} == {"sim.substeps", "sim.log_every",
                                                            "sim.seed"}


def test_schema_defaults_are_default_config():
    defaults = _core.default_config()
    assert tuple(defaults) == SECTION_ORDER
    for e in _core.schema():
        assert defaults[e["section"]][e["name"]] == e["default"], e["path"]
    assert set(defaults) == set(SECTIONS)
    for s in SECTIONS:
        assert list(defaults[s]) == [e["name"] for e in _core.schema() if e["section"] == s]


def test_config_defaults_equal_the_core_defaults():
    cfg = Config()
    for e in _core.schema():
        want = _core.default_config()[e["section"]][e["name"]]
        got = cfg.get(e["path"])
        if isinstance(want, list):
            want = tuple(tuple(r) if isinstance(r, list) else r for r in want)
        assert got == want, e["path"]
        assert type(got) is type(want), e["path"]
    assert [f.name for f in dataclasses.fields(Config)] == list(SECTIONS)
    for s, cls in SECTION_CLASSES.items():
        assert cls.field_names() == tuple(e["name"] for e in _core.schema() if e["section"] == s)
    # and the core runs an empty dict exactly as it runs Config()
    native = _core.simulate({"sim": {"t_end": 0.2}})
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", gripcore.GripcoreWarning)
        py = gripcore.simulate(Config(sim={"t_end": 0.2}))
    np.testing.assert_array_equal(native["q"], py.q)


def test_section_docstrings_come_from_the_schema():
    doc = gripcore.config.ControllerConfig.__doc__
    for e in _core.schema():
        if e["section"] == "controller":
            assert f"``{e['name']}``" in doc and e["description"] in doc and e["rule"] in doc


# ---------------------------------------------------------------- validated at once


def test_replace_with_a_bad_value_raises_at_once():
    e = _error(lambda: Config().replace("controller.Kv", -1.0))
    assert str(e) == "controller.Kv must be >= 0, got -1.0"  # one number: all axes
    assert e.errors == [_entry("controller.Kv", None, None, -1.0, "must be >= 0")]
    e = _error(lambda: Config().replace("controller.Kv", [-1.0, 20, 20, 20, 20, 20]))
    assert str(e) == "controller.Kv[0] (x1) must be >= 0, got -1.0"
    assert e.errors == [_entry("controller.Kv", 0, "x1", -1.0, "must be >= 0")]


@pytest.mark.parametrize("build", [
    lambda: Config(controller={"Kv": -1.0}),
    lambda: Config.from_dict({"controller": {"Kv": -1.0}}),
    lambda: Config.from_toml_str("[controller]\nKv = -1.0\n"),
    lambda: Config().replace_many({"controller.Kv": -1.0}),
    lambda: Config().replace(**{"controller.Kv": -1.0}),
    lambda: gripcore.config.ControllerConfig(Kv=-1.0),
    lambda: dataclasses.replace(Config().controller, Kv=-1.0),
])
def test_every_way_of_building_validates(build):
    e = _error(build)
    assert e.errors == [_entry("controller.Kv", None, None, -1.0, "must be >= 0")]


def test_from_toml_names_the_file_and_keeps_the_errors(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text('[controller]\nKv = [20, 20, -3, 20, 20, 20]\nkind = "crtic"\n')
    e = _error(lambda: Config.from_toml(path))
    assert str(e).startswith(f"{path}: 2 errors: ")
    assert _entry("controller.Kv", 2, "x2", -3.0, "must be >= 0") in e.errors
    assert [x["field"] for x in e.errors] == ["controller.kind", "controller.Kv"] or [
        x["field"] for x in e.errors] == ["controller.Kv", "controller.kind"]


def test_a_misspelt_word_raises_at_once_with_did_you_mean():
    e = _error(lambda: Config().replace("controller.kind", "crtic"))
    assert "did you mean 'critic'?" in str(e)
    assert str(e).startswith('controller.kind must be one of "critic" | "pd" | "pid" | "exact"')
    (entry,) = e.errors
    assert (entry["field"], entry["index"], entry["axis"], entry["value"]) == (
        "controller.kind", None, None, "crtic")


def test_two_bad_fields_are_both_reported():
    e = _error(lambda: Config.from_dict({
        "controller": {"Kv": [20.0, 20.0, -1.0, 20.0, 20.0, 20.0]},
        "noise": {"force": [0.0, 0.0, 0.0, 0.0, 0.0, -0.1]},
    }))
    assert len(e.errors) == 2
    assert _entry("controller.Kv", 2, "x2", -1.0, "must be >= 0") in e.errors
    assert _entry("noise.force", 5, "y3", -0.1, "must be >= 0") in e.errors
    msg = str(e)
    assert msg.startswith("2 errors: ")
    assert "controller.Kv[2] (x2) must be >= 0, got -1.0" in msg
    assert "noise.force[5] (y3) must be >= 0, got -0.1" in msg


def test_many_errors_list_five_and_count_the_rest():
    bad = {name: -1.0 for name in ("Kv", "Lambda", "Kf", "Ki", "Kfi", "Gamma", "K")}
    e = _error(lambda: Config(controller=bad))
    assert len(e.errors) == 7
    assert str(e).startswith("7 errors: ") and str(e).endswith("; and 2 more")


def test_unknown_key_section_and_word_say_did_you_mean():
    e = _error(lambda: Config.from_dict({"controller": {"Kvv": 30.0}}))
    assert str(e) == "unknown key 'controller.Kvv' in config; did you mean 'controller.Kv'?"
    assert e.errors[0]["field"] == "controller.Kvv" and e.errors[0]["value"] is None
    e = _error(lambda: Config.from_dict({"controler": {"Kv": 30.0}}))
    assert str(e) == "unknown section 'controler' in config; did you mean 'controller'?"
    e = _error(lambda: Config().replace("controller.kind", "crtic"))
    assert "got 'crtic'; did you mean 'critic'?" in str(e)
    # in every way of naming a field
    for fn in (lambda: Config().replace("controller.Kvv", 1.0), lambda: Config().get("controller.Kvv")):
        assert "did you mean 'controller.Kv'?" in str(_error(fn))
    for fn in (lambda: Config().replace("controler.Kv", 1.0), lambda: Config().get("controler.Kv")):
        assert "did you mean 'controller'?" in str(_error(fn))


def test_validate_is_public_and_passes_for_a_built_config():
    assert Config().validate() is None
    assert gripcore.presets.paper_case1("pid").validate() is None


def test_config_error_pickles_with_its_errors():
    e = _error(lambda: Config().replace_many({"controller.Kv": -1.0, "sim.dt": -1e-3}))
    back = pickle.loads(pickle.dumps(e))
    assert type(back) is ConfigError and str(back) == str(e)
    assert back.errors == e.errors and len(back.errors) >= 2


# ---------------------------------------------------------------- the Config object


def test_configs_pickle_hash_and_compare():
    cfg = gripcore.presets.paper_case2("critic").replace("contact.ks", [1.0, 2, 3, 4, 5, 6])
    back = pickle.loads(pickle.dumps(cfg))
    assert back == cfg and hash(back) == hash(cfg) and back is not cfg
    assert {cfg: 1}[back] == 1
    for name, cls in SECTION_CLASSES.items():
        assert type(getattr(back, name)) is cls
        assert pickle.loads(pickle.dumps(getattr(cfg, name))) == getattr(cfg, name)
    assert cfg != Config() and hash(Config()) == hash(gripcore.presets.paper_case2("pd"))
    with pytest.raises(dataclasses.FrozenInstanceError):
        cfg.controller = Config().controller


def test_shapes_are_normalised_and_rules_left_to_the_core():
    cfg = Config().replace_many({
        "contact.ks": np.float64(250),
        "controller.Kv": np.array([1, 2, 3, 4, 5, 6]),
        "sim.seed": np.uint64(7),
        "sim.log_every": 5.0,
        "reference.end": np.array(0.01),
    })
    assert cfg.contact.ks == 250.0 and type(cfg.contact.ks) is float
    assert cfg.controller.Kv == (1.0, 2.0, 3.0, 4.0, 5.0, 6.0)
    assert all(type(x) is float for x in cfg.controller.Kv)
    assert cfg.sim.seed == 7 and type(cfg.sim.seed) is int
    assert cfg.sim.log_every == 5 and type(cfg.sim.log_every) is int
    assert cfg.reference.end == 0.01
    assert cfg.to_core()["reference"]["end"] == [0.01] * 6
    assert Config().to_core()["reference"]["end"] == list(Config().contact.points)
    assert Config().to_core()["observer"]["fc"] == [Config().friction.fc] * 6


def test_sweep_reports_a_bad_point_before_running_anything(monkeypatch):
    pytest.importorskip("pandas")
    calls = []
    monkeypatch.setattr(gripcore.study.executors, "run_many", lambda *a, **k: calls.append(a))
    e = _error(lambda: gripcore.sweep(Config(), {"controller.Kv": [10.0, -1.0]}, progress=False))
    assert calls == []
    assert str(e) == "sweep point 1 (controller.Kv=-1.0): controller.Kv must be >= 0, got -1.0"
    assert e.errors == [_entry("controller.Kv", None, None, -1.0, "must be >= 0")]
