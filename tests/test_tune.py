"""gripcore.tune (optuna): improvement over the paper's gains, failures, seeds, storage,
kill -9 and resume, objectives, the command line."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import time
import warnings

import numpy as np
import pytest

import gripcore

optuna = pytest.importorskip("optuna")
pytest.importorskip("pandas")

from gripcore.sample import Choice, LogUniform  # noqa: E402
from gripcore.tuning import OBJECTIVES, default_space, tune  # noqa: E402

STIFF = gripcore.presets.paper_case2("pd").replace_many({"sim.t_end": 0.5, "contact.ks": 1000.0})


def quiet(fn, *a, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", gripcore.GripcoreWarning)
        return fn(*a, **kw)


def test_tune_improves_tracking_over_the_paper_gains():
    cfg = STIFF.replace("sim.t_end", 1.0)
    tr = quiet(tune, cfg, objective="tracking", objects=3, trials=16, seed=0, progress=False)
    # The baseline is the paper's gains over the same three objects, computed apart.
    runs = quiet(gripcore.simulate_many, tr.objects)
    assert tr.baseline_value == pytest.approx(
        np.mean([r.metrics["rms_tracking_error"] for r in runs]), rel=1e-12)
    assert tr.best_value < 0.7 * tr.baseline_value
    # best_config is the tuned gains on the config; its value is the best trial's.
    best = quiet(gripcore.simulate_many, [o.replace_many(tr.best_params) for o in tr.objects])
    assert np.mean([r.metrics["rms_tracking_error"] for r in best]) == tr.best_value
    assert tr.best_config.get("controller.Kv") == tr.best_params["controller.Kv"]
    df = tr.trials
    assert len(df) == 16 and set(df["state"]) == {"COMPLETE"}
    ev = quiet(tr.evaluate, 4, seed=9)
    assert len(ev) == 4 and (ev["tuned"] < ev["baseline"]).all()


def test_same_seed_same_study():
    a = quiet(tune, STIFF, objective="tracking", trials=10, seed=3, batch=4, progress=False)
    b = quiet(tune, STIFF, objective="tracking", trials=10, seed=3, batch=4, progress=False)
    assert list(a.trials["value"]) == list(b.trials["value"])


def test_diverged_trials_fail_and_the_study_goes_on():
    space = {"controller.Kv": Choice([20.0, 1e7]), "controller.Lambda": LogUniform(1.0, 10.0)}
    tr = quiet(tune, STIFF, space=space, objective="tracking", trials=12, seed=1, progress=False)
    states = tr.trials.set_index("number")["state"]
    kv = tr.trials.set_index("number")["params_controller.Kv"]
    assert len(states) == 12
    assert (states[kv == 1e7] == "FAIL").all() and (kv == 1e7).any()
    assert (states[kv == 20.0] == "COMPLETE").all()
    assert tr.best_params["controller.Kv"] == 20.0


def test_default_space_is_the_schema_range_on_a_log_scale():
    cfg = gripcore.presets.paper_case2("critic")
    space = default_space(cfg)
    assert list(space) == ["controller.Kv", "controller.Lambda", "controller.Kf",
                           "controller.Gamma", "controller.P", "controller.K"]
    kv = np.mean(cfg.get("controller.Kv"))
    assert space["controller.Kv"] == LogUniform(kv / 10, kv * 10)
    assert list(default_space(cfg, "pd")) == ["controller.Kv", "controller.Lambda", "controller.Kf"]


def test_objectives_by_hand():
    res = quiet(gripcore.simulate, STIFF.replace("sim.t_end", 1.5))
    m, band = res.metrics, res.metrics["settling_band"]
    want = (m["max_tracking_error_after_1s"] / band + m["max_penetration"] / band
            + np.mean(m["final_force_error"]) / 0.5 + (1 - np.mean(m["contact_made"])))
    assert OBJECTIVES["claims"](m, STIFF) == pytest.approx(want, rel=1e-14)
    assert OBJECTIVES["force"](m, STIFF) == np.mean(m["final_force_error"])
    with pytest.raises(ValueError, match=r"grasp_held.*\[object\]"):
        OBJECTIVES["grasp_held"](m, STIFF)
    with pytest.raises(ValueError, match="unknown objective 'nope'"):
        quiet(tune, STIFF, objective="nope", trials=1, progress=False)


def test_worst_and_quantile_aggregates():
    objs = [{"contact.ks": k} for k in (200.0, 600.0, 1000.0)]
    kw = dict(objective="tracking", objects=objs, trials=2, seed=0, progress=False)
    worst = quiet(tune, STIFF, aggregate="worst", **kw)
    costs = worst.study.user_attrs["baseline_costs"]
    assert worst.baseline_value == max(costs)
    q = quiet(tune, STIFF, aggregate=0.5, **kw)
    assert q.baseline_value == float(np.median(costs))
    with pytest.raises(ValueError, match="aggregate"):
        tune(STIFF, aggregate="best", **kw)


CHILD = textwrap.dedent("""
    import sys, warnings
    warnings.simplefilter("ignore")
    import gripcore
    from gripcore.tuning import tune
    cfg = gripcore.presets.paper_case2("pd").replace_many({"sim.t_end": 0.5, "contact.ks": 1000.0})
    tune(cfg, objective="tracking", objects=2, trials=int(sys.argv[2]), seed=5, batch=1,
         storage=sys.argv[1], progress=False)
""")


def _finished(url):
    study = optuna.load_study(study_name="gripcore", storage=url)
    return [t for t in study.trials if t.state.is_finished()]


def test_killed_study_resumes_from_sqlite(tmp_path):
    url = f"sqlite:///{tmp_path / 'study.db'}"
    total = 400
    child = subprocess.Popen([sys.executable, "-c", CHILD, url, str(total)])
    try:
        deadline = time.time() + 120
        while time.time() < deadline:
            time.sleep(0.2)
            try:
                if len(_finished(url)) >= 3:
                    break
            except Exception:  # the study is not yet created
                pass
        os.kill(child.pid, signal.SIGKILL)
    finally:
        child.wait()
    assert child.returncode == -signal.SIGKILL
    before = {t.number: (t.value, t.params) for t in _finished(url)}
    assert 3 <= len(before) < total
    want = len(before) + 4
    tr = quiet(tune, STIFF, objective="tracking", objects=2, trials=want, seed=5, batch=1,
               storage=url, progress=False)
    study = tr.study
    counted = [t for t in study.trials if t.state.is_finished()
               and "gripcore_interrupted" not in t.user_attrs]
    assert len(counted) == want  # up to the requested total, not beyond
    for t in study.trials:  # every trial finished before the kill kept, with its value
        if t.number in before:
            assert (t.value, t.params) == before[t.number]
    assert not any(t.state == optuna.trial.TrialState.RUNNING for t in study.trials)
    # Asking again for the same total runs nothing more.
    again = quiet(tune, STIFF, objective="tracking", objects=2, trials=want, seed=5, batch=1,
                  storage=url, progress=False)
    assert len(again.study.trials) == len(study.trials)
    with pytest.raises(ValueError, match="another config"):
        quiet(tune, STIFF, objective="force", objects=2, trials=want, storage=url, progress=False)


def test_cli_tune_writes_the_best_config(tmp_path):
    from gripcore.cli import main

    out, db = tmp_path / "best.toml", tmp_path / "study.db"
    code = quiet(main, ["tune", "paper_case2", "--controller", "pd", "--set", "sim.t_end=0.5",
                        "--trials", "4", "--objects", "2", "--objective", "tracking",
                        "--storage", str(db), "--out", str(out), "--quiet"])
    assert code == 0
    best = gripcore.Config.from_toml(out)
    study = optuna.load_study(study_name="gripcore", storage=f"sqlite:///{db}")
    assert best.get("controller.Kv") == study.best_params["controller.Kv"]
    assert main(["tune", "paper_case2", "--trials", "0"]) == 2


def test_history_and_importance_plots():
    pytest.importorskip("matplotlib")
    import matplotlib

    matplotlib.use("Agg")
    tr = quiet(tune, STIFF, objective="tracking", trials=6, seed=2, progress=False)
    ax = tr.plot_history()
    ys = np.concatenate([line.get_ydata() for line in ax.get_lines()] or
                        [c.get_offsets()[:, 1] for c in ax.collections])
    assert np.isclose(ys, tr.best_value).any()
    names = {t.get_text() for t in tr.plot_importances().get_yticklabels()}
    assert names == set(tr.space)
