"""Nothing silent, nothing unsafe: a controller never commands a non-finite torque (it
refuses and keeps its state), ``ctl.config`` is a copy, ``Friction.apply`` checks every
argument before writing, ``ControllerBatch.update(out=...)`` checks ``out`` before writing
it, ``paper.jobs.run_jobs`` leaves the warning filters alone, and ``sweep(runs=10**9)`` is
refused before anything is allocated. Each test failed before its fix."""

from __future__ import annotations

import copy
import pickle
import warnings

import numpy as np
import pytest

import gripcore
from gripcore.paper import jobs

pytestmark = pytest.mark.filterwarnings("ignore::gripcore.GripcoreWarning")

Z6 = np.zeros(6)


def _state(c):
    """A controller's state as plain lists (comparable)."""
    def plain(d):
        return {k: plain(v) if isinstance(v, dict) else np.asarray(v).tolist()
                for k, v in d.items()}
    return plain(c.state)


@pytest.mark.parametrize("kind", ["pd", "pid", "critic"])
@pytest.mark.parametrize("name, value", [("v", 1e160), ("q", 1e300), ("force", 1e305)])
def test_a_reading_too_large_is_refused_and_the_state_kept(kind, name, value):
    ctl = gripcore.Controller(gripcore.Config().replace("controller.kind", kind))
    ctl.update(0.0, Z6, Z6, Z6)
    ctl.update(1e-3, Z6, Z6, Z6)
    before = _state(ctl)
    huge = {"q": Z6, "v": Z6, "force": Z6, name: np.full(6, value)}
    for k in range(2, 6):  # again and again: never a non-finite torque
        try:
            cmd = ctl.update(k * 1e-3, huge["q"], huge["v"], huge["force"])
        except ValueError as e:
            assert f"{name}[" in str(e) and "finite" in str(e) and "refused" in str(e)
            assert _state(ctl) == before
        else:
            assert np.isfinite(cmd.tau).all()
            assert all(np.isfinite(np.asarray(v)).all() for v in ctl.state.values()
                       if not isinstance(v, dict) and v is not None)
            before = _state(ctl)
    ok = ctl.update(6e-3, Z6, Z6, Z6)
    assert np.isfinite(ok.tau).all()


def test_the_critic_refuses_v_1e160():
    ctl = gripcore.Controller(gripcore.Config().replace("controller.kind", "critic"))
    ctl.update(0.0, Z6, Z6, Z6)
    refused = 0
    for k in range(1, 4):
        try:
            ctl.update(k * 1e-3, Z6, np.full(6, 1e160), Z6)
        except ValueError as e:
            refused += 1
            assert "v[" in str(e)
    assert refused >= 1
    w = ctl.state["W"]
    assert np.isfinite(w).all()


def test_a_batch_refuses_for_one_and_keeps_every_state():
    cfg = gripcore.Config().replace("controller.kind", "critic")
    batch = gripcore.ControllerBatch([cfg, cfg])
    rows = np.zeros((2, 6))
    batch.update(0.0, rows, rows, rows)
    batch.update(1e-3, rows, rows, rows)
    before = [s["W"].copy() for s in batch.state]
    v = rows.copy()
    v[1] = 1e160
    for k in range(2, 5):
        try:
            batch.update(k * 1e-3, rows, v, rows)
        except ValueError as e:
            assert "controller 1" in str(e)
            for s, w in zip(batch.state, before):
                np.testing.assert_array_equal(s["W"], w)
        else:
            before = [s["W"].copy() for s in batch.state]


def test_config_is_a_copy():
    ctl = gripcore.Controller(gripcore.Config().replace("controller.kind", "pd"))
    cfg = ctl.config
    kv = cfg["controller"]["Kv"]
    cfg["controller"]["Kv"] = 12345.0
    assert ctl.config["controller"]["Kv"] == kv
    assert pickle.loads(pickle.dumps(ctl)).config["controller"]["Kv"] == kv
    assert copy.deepcopy(ctl).config["controller"]["Kv"] == kv
    batch = gripcore.ControllerBatch([gripcore.Config()])
    batch.configs[0]["controller"]["Kv"] = 1.0
    assert batch.configs[0]["controller"]["Kv"] == kv


# ---------------------------------------------------------------- Friction.apply


@pytest.fixture
def friction():
    return gripcore.Friction(gripcore.Config())


@pytest.mark.parametrize("dt", [float("nan"), -1e-3, 0.0, float("inf")])
def test_friction_apply_refuses_a_bad_dt_and_writes_nothing(friction, dt):
    z, out = np.full(6, 1e-6), np.full(6, 7.0)
    with pytest.raises(ValueError, match="dt"):
        friction.apply(np.full(6, 0.01), z, dt, out)
    np.testing.assert_array_equal(z, 1e-6)
    np.testing.assert_array_equal(out, 7.0)


def test_friction_apply_refuses_a_nan_z_and_a_float32_z_by_name(friction):
    z, out = np.full(6, 1e-6), np.full(6, 7.0)
    z[2] = np.nan
    with pytest.raises(ValueError, match=r"z must be finite: z\[2\]"):
        friction.apply(Z6, z, 1e-3, out)
    np.testing.assert_array_equal(out, 7.0)
    with pytest.raises(ValueError, match="z must be .*float64.*float32"):
        friction.apply(Z6, np.zeros(6, dtype=np.float32), 1e-3, out)
    with pytest.raises(ValueError, match="out must be .*float64"):
        friction.apply(Z6, np.zeros(6), 1e-3, np.zeros(5))
    ro = np.zeros(6)
    ro.flags.writeable = False
    with pytest.raises(ValueError, match="z must be .*read-only"):
        friction.apply(Z6, ro, 1e-3, out)


def test_friction_apply_is_the_law_and_one_euler_step(friction):
    v, z, out, dt = np.linspace(-0.02, 0.03, 6), np.full(6, 2e-7), np.zeros(6), 1e-4
    f, z_dot = friction(v, z)
    expect_z = z + dt * z_dot
    friction.apply(v, z, dt, out)
    np.testing.assert_array_equal(out, -f)
    np.testing.assert_array_equal(z, expect_z)


# ---------------------------------------------------------------- ControllerBatch(out=)


@pytest.mark.parametrize("shape", [(6, 2), (12, 1), (12,), (2, 6, 1)])
def test_batch_out_of_the_wrong_shape_is_refused_untouched(shape):
    batch = gripcore.ControllerBatch([gripcore.Config(), gripcore.Config()])
    out = np.full(shape, 7.0)
    rows = np.zeros((2, 6))
    with pytest.raises(ValueError, match=r"out must be .*\(2, 6\)"):
        batch.update(0.0, rows, rows, rows, out=out)
    np.testing.assert_array_equal(out, 7.0)
    assert batch.state[0]["t"] is None  # no controller changed


# ---------------------------------------------------------------- run_jobs and warnings


def test_run_jobs_leaves_the_warning_filters_of_other_threads_alone():
    cfg = gripcore.Config().replace_many({"controller.kind": "pd", "sim.t_end": 0.01})
    before = list(warnings.filters)
    seen = []

    def run(c):
        seen.append(list(warnings.filters))
        return jobs.quiet_simulate(c)

    out = jobs.run_jobs([jobs.Job("a", "p", cfg)], threads=1, progress=False, run=run)
    assert seen == [before]
    assert out["a"].result is not None and out["a"].result.warnings  # kept on the Result


def test_run_jobs_raises_no_warning_of_its_own():
    cfg = gripcore.Config().replace_many({"controller.kind": "pd", "sim.t_end": 0.01})
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        out = jobs.run_jobs([jobs.Job("a", "p", cfg)], threads=1, progress=False)
    assert caught == [] and out["a"].result.warnings


# ---------------------------------------------------------------- sweep(runs=10**9)


def test_a_billion_runs_are_refused_before_anything_is_allocated(monkeypatch):
    pytest.importorskip("pandas")
    from gripcore.study import runner

    def no_seeds(*a, **k):
        pytest.fail("seeds drawn before the check")

    monkeypatch.setattr(runner, "draw_seeds", no_seeds)
    with pytest.raises(ValueError, match=r"runs=1000000000 is too many"):
        gripcore.sweep(gripcore.Config(), None, runs=10**9, progress=False)


def test_the_command_line_refuses_a_billion_runs_in_one_line(capsys):
    pytest.importorskip("pandas")
    from gripcore.cli import main

    code = main(["sweep", "paper_case2", "--runs", str(10**9), "--no-progress"])
    err = capsys.readouterr().err
    assert code == 2 and err.startswith("error: runs=1000000000 is too many")
    assert "Traceback" not in err and "MemoryError" not in err
