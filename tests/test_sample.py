"""Distributions over config fields (gripcore.sample) and sampled sweeps."""

from __future__ import annotations

import math
import warnings
import zlib

import numpy as np
import pytest

import gripcore
from gripcore.sample import Choice, Fixed, LogUniform, Normal, Uniform, draw, parse

pytest.importorskip("pandas")

BASE = gripcore.presets.paper_case2("pd").replace("sim.t_end", 0.2)


def quiet_sweep(*args, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", gripcore.GripcoreWarning)
        return gripcore.sweep(*args, progress=False, **kw)


def test_inverse_cdfs_closed_forms():
    u = np.array([0.0, 0.25, 0.5])
    assert Uniform(2.0, 6.0).ppf(u) == [2.0, 3.0, 4.0]
    lu = LogUniform(100.0, 10000.0).ppf(u)
    assert lu[0] == pytest.approx(100.0, rel=1e-15)
    assert lu[2] == pytest.approx(1000.0, rel=1e-14)  # the geometric mean
    assert lu[1] == pytest.approx(100.0 * 10.0**0.5, rel=1e-14)
    assert Choice(["pd", "critic", "pid"]).ppf(np.array([0.0, 0.34, 0.999])) == ["pd", "critic", "pid"]
    assert Fixed(3.5).ppf(u) == [3.5, 3.5, 3.5]
    # Untruncated normal: the median is mu; u = Phi(1) gives mu + sd.
    n = Normal(1.0, 2.0)
    assert n.ppf(np.array([0.5]))[0] == pytest.approx(1.0, abs=1e-14)
    assert n.ppf(np.array([0.8413447460685429]))[0] == pytest.approx(3.0, rel=1e-9)


def test_truncated_normal_against_scipy():
    stats = pytest.importorskip("scipy.stats")
    d = Normal(0.5, 0.2, lo=0.3, hi=1.0)
    u = np.linspace(0.01, 0.99, 9)
    want = stats.truncnorm.ppf(u, (0.3 - 0.5) / 0.2, (1.0 - 0.5) / 0.2, loc=0.5, scale=0.2)
    np.testing.assert_allclose(d.ppf(u), want, rtol=1e-9)


@pytest.mark.parametrize(
    "make, field",
    [
        (lambda: Uniform(3.0, 1.0), "Uniform.hi"),
        (lambda: LogUniform(0.0, 10.0), "LogUniform.lo"),
        (lambda: Normal(0.0, -1.0), "Normal.sd"),
        (lambda: Normal(0.0, 1.0, lo=50.0, hi=60.0), "Normal.lo"),
        (lambda: Choice([]), "Choice.values"),
        (lambda: Uniform(0.0, math.nan), "Uniform.hi"),
    ],
)
def test_bad_bounds_are_config_errors(make, field):
    with pytest.raises(gripcore.ConfigError) as e:
        make()
    assert e.value.errors[0]["field"] == field


def test_bounds_checked_against_the_field_rule_naming_it():
    with pytest.raises(gripcore.ConfigError, match=r"contact\.ks must be >= 0"):
        draw({"contact.ks": Uniform(-5.0, 10.0)}, BASE, 2, 1)
    with pytest.raises(gripcore.ConfigError, match="contact.kz"):
        draw({"contact.kz": Uniform(5.0, 10.0)}, BASE, 2, 1)
    with pytest.raises(gripcore.ConfigError, match=r"sample\['contact.ks'\]"):
        draw({"contact.ks": "loguniform:-1:10"}, BASE, 2, 1)


def test_each_run_its_own_seeded_stream():
    spec = {"contact.ks": LogUniform(100.0, 1000.0), "controller.Kv": Uniform(10.0, 30.0)}
    runs = draw(spec, BASE, 4, 7)
    for k, vals in enumerate(runs):
        u = np.random.default_rng([7, k, zlib.crc32(b"contact.ks")]).random(1)[0]
        assert vals["contact.ks"] == pytest.approx(100.0 * 10.0**u, rel=1e-14)
        u = np.random.default_rng([7, k, zlib.crc32(b"controller.Kv")]).random(1)[0]
        assert vals["controller.Kv"] == 10.0 + 20.0 * u
    assert len({v["contact.ks"] for v in runs}) == 4
    # A run's draw of one field does not depend on the other fields or on the run count.
    alone = draw({"contact.ks": LogUniform(100.0, 1000.0)}, BASE, 2, 7)
    assert [a["contact.ks"] for a in alone] == [r["contact.ks"] for r in runs[:2]]


def test_per_axis_relative_and_offset():
    (v,) = draw({"friction.fc": Uniform(0.5, 1.5, relative=True, per_axis=True)}, BASE, 1, 3)
    fc = v["friction.fc"]
    assert len(fc) == 6 and len(set(fc)) == 6
    base = np.broadcast_to(np.asarray(BASE.get("friction.fc"), dtype=float), (6,))
    assert np.all((fc >= 0.5 * base) & (fc <= 1.5 * base))
    (w,) = draw({"contact.points": Uniform(-1e-3, 1e-3, offset=True)}, BASE, 1, 3)
    d = np.asarray(w["contact.points"]) - np.asarray(BASE.get("contact.points"))
    assert np.ptp(d) < 1e-15 and abs(d[0]) <= 1e-3  # one shared offset on every axis


def test_latin_hypercube_fills_every_stratum():
    pytest.importorskip("scipy")
    n = 16
    runs = draw({"controller.Kv": Uniform(0.0, 16.0), "contact.ks": Uniform(0.0, 16.0)}, BASE, n, 5,
                design="lhs")
    for f in ("controller.Kv", "contact.ks"):
        strata = sorted(int(r[f]) for r in runs)
        assert strata == list(range(n))
    assert runs == draw({"controller.Kv": Uniform(0.0, 16.0), "contact.ks": Uniform(0.0, 16.0)},
                        BASE, n, 5, design="lhs")


def test_parse_words():
    assert parse("loguniform:100:1000") == LogUniform(100.0, 1000.0)
    assert parse("normal:1:0.1:0.5:1.5:axis") == Normal(1.0, 0.1, lo=0.5, hi=1.5, per_axis=True)
    assert parse("uniform:0.5:1.5:rel") == Uniform(0.5, 1.5, relative=True)
    assert parse("choice:pd,critic") == Choice(["pd", "critic"])
    with pytest.raises(gripcore.ConfigError, match="uniform:LO:HI"):
        parse("beta:1:2")


def test_sampled_sweep_rows_distinct_reproducible_and_rebuilt():
    spec = {"contact.ks": LogUniform(100.0, 3000.0), "controller.Kv": Uniform(5.0, 40.0)}
    sw = quiet_sweep(BASE, grid={"force.desired": [0.5, 1.0]}, sample=spec, runs=3, seed=11)
    again = quiet_sweep(BASE, grid={"force.desired": [0.5, 1.0]}, sample=spec, runs=3, seed=11)
    assert sw.metrics.equals(again.metrics)
    df = sw.metrics
    assert sw.sampled == ("contact.ks", "controller.Kv")
    assert "contact.ks" not in sw.metric_names()
    # The same draws at both grid points (common random numbers), distinct across runs.
    assert list(df["contact.ks"][:3]) == list(df["contact.ks"][3:])
    assert df["contact.ks"][:3].nunique() == 3
    assert df["rms_tracking_error"][:3].nunique() == 3
    for i in (1, 5):
        cfg = sw.config(i)
        assert cfg.get("contact.ks") == df["contact.ks"][i]
        res = _run(cfg)
        assert res.metrics["rms_tracking_error"] == df["rms_tracking_error"][i]


def _run(cfg):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", gripcore.GripcoreWarning)
        return gripcore.simulate(cfg)


def test_sampled_per_axis_columns():
    sw = quiet_sweep(BASE, sample={"contact.ks": LogUniform(100.0, 1000.0, per_axis=True)},
                     runs=2, seed=2)
    cols = [f"contact.ks_{a}" for a in gripcore.AXES]
    assert all(c in sw.metrics.columns for c in cols)
    assert sw.metrics.loc[0, cols].nunique() == 6
    assert list(sw.config(1).get("contact.ks")) == list(sw.metrics.loc[1, cols])


def test_runs_without_anything_random_warn():
    with pytest.warns(gripcore.GripcoreWarning, match="nothing in the runs is random"):
        gripcore.sweep(BASE, runs=2, seed=1, progress=False)
    noisy = BASE.replace("noise.force", 1e-3)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        gripcore.sweep(noisy, runs=2, seed=1, progress=False)
    assert not any("nothing in the runs" in str(w.message) for w in caught)


def test_sampled_and_swept_field_is_refused():
    with pytest.raises(ValueError, match="both swept and sampled"):
        gripcore.sweep(BASE, grid={"contact.ks": [1.0, 2.0]},
                       sample={"contact.ks": Uniform(1.0, 2.0)}, runs=2, progress=False)


def test_cli_sample(tmp_path):
    from gripcore.cli import main

    out = tmp_path / "rows.csv"
    code = main(["sweep", "paper_case2", "--set", "sim.t_end=0.2", "--quiet", "--runs", "3",
                 "--seed", "1", "--sample", "contact.ks=loguniform:100:1000", "--out", str(out)])
    assert code == 0
    import pandas as pd

    df = pd.read_csv(out)
    want = [r["contact.ks"] for r in draw({"contact.ks": LogUniform(100.0, 1000.0)}, BASE, 3, 1)]
    np.testing.assert_allclose(df["contact.ks"], want, rtol=1e-15)
    assert main(["sweep", "paper_case2", "--runs", "2", "--sample",
                 "contact.ks=loguniform:-1:10"]) == 2
