"""Provenance in every artifact (npz, xarray, Parquet, CSV sidecar, JSON, report.md),
``gripcore.load_sweep``, the core's metric schema behind the tables' units, and the
command line's tables: units, NN-only metrics hidden for laws without an NN, the force
metrics in a sweep's default table, explicit infinities in JSON."""

from __future__ import annotations

import datetime
import hashlib
import json
import subprocess
import sys

import numpy as np
import pytest

import gripcore
from gripcore import _core
from gripcore.cli import main
from gripcore.provenance import fingerprint, provenance
from conftest import run_quiet

SHORT = ["--set", "sim.t_end=0.5"]


@pytest.fixture(scope="module")
def res():
    return run_quiet(gripcore.presets.paper_case2("pd").replace("sim.t_end", 0.5))


def _check(prov, cfg):
    assert prov["gripcore_version"] == gripcore.__version__
    assert prov["config_sha256"] == hashlib.sha256(cfg.to_toml().encode()).hexdigest()
    made = datetime.datetime.fromisoformat(prov["created"].replace("Z", "+00:00"))
    assert abs((datetime.datetime.now(datetime.timezone.utc) - made).total_seconds()) < 600


def test_fingerprint_is_the_canonical_tomls_hash():
    a = gripcore.presets.paper_case2("pd")
    assert fingerprint(a) == fingerprint(gripcore.Config.from_toml_str(a.to_toml()))
    assert fingerprint(a) != fingerprint(a.replace("controller.Kv", 21.0))
    assert provenance()["config_sha256"] is None


def test_npz_and_xarray_carry_provenance(res, tmp_path):
    path = res.save(tmp_path / "run.npz")
    with np.load(path, allow_pickle=False) as npz:
        _check(json.loads(str(npz["provenance"])), res.config)
    back = gripcore.load(path)
    assert back.provenance == json.loads(str(np.load(path)["provenance"]))
    pytest.importorskip("xarray")
    ds = res.to_xarray()
    _check({k: ds.attrs[k] for k in ("gripcore_version", "config_sha256", "created")}, res.config)


@pytest.mark.parametrize("name", ["rows.parquet", "rows.csv"])
def test_a_saved_sampled_sweep_rebuilds_every_row_with_its_draws(tmp_path, name):
    pytest.importorskip("pyarrow")
    base = gripcore.presets.paper_case2("pd").replace("sim.t_end", 0.2)
    sw = gripcore.sweep(base, sample={"contact.ks": gripcore.sample.LogUniform(100.0, 1000.0),
                                      "controller.Kv": gripcore.sample.Uniform(10.0, 30.0, per_axis=True)},
                        runs=3, seed=5, progress=False)
    back = gripcore.load_sweep(sw.save(tmp_path / name))
    assert back.sampled == sw.sampled == ("contact.ks", "controller.Kv")
    for i in range(len(sw)):
        assert back.config(i) == sw.config(i)
    assert back.config(1).controller.Kv != back.config(2).controller.Kv


@pytest.fixture(scope="module")
def sw():
    pytest.importorskip("pandas")
    base = gripcore.presets.paper_case2("pd").replace("sim.t_end", 0.3)
    return gripcore.sweep(base, grid={"contact.ks": [200.0, 400.0]}, runs=2, seed=3,
                          progress=False)


@pytest.mark.parametrize("name", ["rows.parquet", "rows.csv"])
def test_saved_sweeps_load_back_with_their_provenance(sw, tmp_path, name):
    pytest.importorskip("pyarrow")
    path = sw.save(tmp_path / name)
    back = gripcore.load_sweep(path)
    _check(back.provenance, sw.points[0])
    assert back.fields == sw.fields and back.runs == sw.runs and back.seed == sw.seed
    assert back.points == sw.points and back.grid == sw.grid
    np.testing.assert_allclose(back.metric("rms_tracking_error"), sw.metric("rms_tracking_error"))
    # every row re-runs from the loaded sweep
    again = run_quiet(back.config(3))
    assert again.metrics["rms_tracking_error"] == pytest.approx(
        float(sw.metrics["rms_tracking_error"].iloc[3]), rel=0, abs=0)
    meta = json.loads((tmp_path / (name + ".meta.json")).read_text()) if name.endswith(".csv") else None
    if meta is not None:
        assert meta["units"]["rms_tracking_error"] == "m"
        assert meta["units"]["final_force_error_x1"] == "N"


def test_sweep_xarray_attrs_have_provenance(sw):
    pytest.importorskip("xarray")
    ds = sw.to_xarray()
    _check({k: ds.attrs[k] for k in ("gripcore_version", "config_sha256", "created")}, sw.points[0])
    assert ds["settling_time"].attrs["units"] == "s"


def test_the_core_names_every_metric_and_its_unit(res):
    schema = _core.metrics_schema()
    assert [m["name"] for m in schema] == list(res.metrics)
    by = {m["name"]: m for m in schema}
    assert by["rms_tracking_error"]["unit"] == "m" and by["contact_time"]["per_axis"]
    assert [m["name"] for m in schema if m["nn_only"]] == ["rms_nn_error"]


def test_max_error_after_1s_is_nan_before_1s(res):
    assert np.isnan(res.metrics["max_tracking_error_after_1s"])
    longer = run_quiet(gripcore.presets.paper_case2("pd").replace("sim.t_end", 1.5))
    e = np.abs(longer.q - longer.q_des).max(axis=1)
    assert longer.metrics["max_tracking_error_after_1s"] == e[longer.t >= 1.0].max()


def test_run_table_has_units_and_hides_nn_metrics_for_pd(capsys):
    assert main(["run", "paper_case2", "--controller", "pd", *SHORT, "-q"]) == 0
    out = capsys.readouterr().out
    assert out.splitlines()[1].split()[:3] == ["metric", "unit", "all"]
    rows = {ln.split()[0]: ln.split() for ln in out.splitlines()[3:]}
    assert rows["rms_tracking_error"][1] == "m" and rows["settling_time"][1] == "s"
    assert rows["max_tracking_error_after_1s"][2] == "nan"
    assert "rms_nn_error" not in rows
    assert main(["run", "paper_case2", "--controller", "critic", *SHORT, "-q"]) == 0
    assert "rms_nn_error" in capsys.readouterr().out


def test_run_json_has_units_provenance_and_explicit_infinities(capsys):
    assert main(["run", "paper_case2", "--controller", "pd", *SHORT, "-q", "--format", "json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["units"]["rms_tracking_error"] == "m" and doc["units"]["contact_made"] == ""
    _check(doc["provenance"], gripcore.presets.paper_case2("pd").replace("sim.t_end", 0.5))
    # the fingers do not touch within 0.5 s: contact times are infinite, not missing
    assert doc["metrics"]["contact_time"]["x1"] == "inf"
    assert doc["metrics"]["max_tracking_error_after_1s"] is None  # NaN: not measured


def test_sweep_default_table_shows_force_metrics_with_units(capsys, monkeypatch):
    pytest.importorskip("pandas")
    monkeypatch.setenv("COLUMNS", "80")
    assert main(["sweep", "paper_case2", "--controller", "pd", *SHORT, "-q",
                 "--grid", "contact.ks=200,400"]) == 0
    header = capsys.readouterr().out.splitlines()[1]
    assert "rms_tracking_error [m]" in header and "final_force_error_maxabs [N]" in header
    assert "rms_nn_error" not in header


def test_the_paper_warning_shows_once_per_process():
    code = ("import gripcore\n"
            "for c in ('critic', 'pd', 'pid'):\n"
            "    gripcore.simulate(gripcore.presets.paper_case2(c).replace('sim.t_end', 0.01))\n")
    err = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stderr
    assert err.count("friction.fs < friction.fc") == 1, err
    # every run still records it, and an "always" filter sees each one
    with pytest.warns(gripcore.GripcoreWarning, match="fs < friction.fc") as rec:
        for _ in range(2):
            r = gripcore.simulate(gripcore.presets.paper_case2("pd").replace("sim.t_end", 0.01))
    assert len([w for w in rec if "fs < friction.fc" in str(w.message)]) == 2
    assert any("fs < friction.fc" in w for w in r.warnings)
