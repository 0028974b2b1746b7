"""Issue 12, the runs: nothing finished is lost, nothing wrong is silent, nothing crashes
at exit. Each test is a failure the issue lists, and failed before its fix."""

from __future__ import annotations

import math
import subprocess
import sys
import textwrap
import threading
import warnings

import numpy as np
import pytest

import gripcore
from gripcore import _core
from conftest import ARRAY_KEYS, run_quiet

PD = {"controller.kind": "pd", "sim.t_end": 0.05}
DIVERGES = {"controller.kind": "critic", "controller.Gamma": 1e10, "sim.mode": "sampled",
            "sim.t_end": 0.05}  # diverges at t = 0.004 s


def cfg(**over):
    return gripcore.Config().replace_many({**PD, **over})


def assert_finite(res):
    for key in ARRAY_KEYS:
        assert np.all(np.isfinite(getattr(res, key))), key
    for part in res.tau_parts.values():
        assert np.all(np.isfinite(part))


# ---------------------------------------------------------------- simulate_many keeps every run


def test_simulate_many_return_gives_every_result_a_diverged_one_marked():
    cfgs = [cfg(), gripcore.Config().replace_many(DIVERGES), cfg(**{"controller.Kv": 30.0})]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", gripcore.GripcoreWarning)
        out = gripcore.simulate_many(cfgs, on_error="return")
    assert [r.divergence is None for r in out] == [True, False, True]
    assert out[1].divergence["t"] > 0 and len(out[1]) >= 1
    for r in out:
        assert_finite(r)


def test_simulate_many_raise_carries_every_finished_result():
    cfgs = [cfg(), gripcore.Config().replace_many(DIVERGES), cfg(**{"controller.Kv": 30.0})]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", gripcore.GripcoreWarning)
        with pytest.raises(gripcore.SimulationDiverged) as info:
            gripcore.simulate_many(cfgs)
    e = info.value
    assert e.result is e.results[1]
    assert len(e.results) == 3 and e.results[0].divergence is None
    assert e.results[2].config.controller.Kv == 30.0
    with pytest.raises(ValueError, match="on_error"):
        gripcore.simulate_many(cfgs, on_error="ignore")


@pytest.mark.parametrize("bad", ["paper_case2", {"controller": {"kind": "pd"}}, gripcore.Config()])
def test_simulate_many_of_one_config_says_it_expects_a_list(bad):
    with pytest.raises(TypeError, match="expected a list of configs"):
        gripcore.simulate_many(bad)
    with pytest.raises(TypeError, match="expected a list of configs"):
        _core.simulate_many(bad if not isinstance(bad, gripcore.Config) else bad.to_core())


# ---------------------------------------------------------------- threads


def test_threads_are_bounded_by_the_runs_and_true_is_an_error(monkeypatch):
    seen = []
    real = _core.simulate_many
    monkeypatch.setattr(_core, "simulate_many", lambda c, t: seen.append(t) or real(c, t))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", gripcore.GripcoreWarning)
        out = gripcore.simulate_many([cfg()] * 2, threads=3000)
    assert len(out) == 2 and seen == [2]
    for bad in (True, 0, -1, 2.5, "2"):
        with pytest.raises(gripcore.ConfigError, match="threads"):
            gripcore.simulate_many([cfg()], threads=bad)
    monkeypatch.undo()
    # The core bounds them too, and rejects a bool.
    assert len(_core.simulate_many([cfg().to_core()] * 2, threads=3000)) == 2
    with pytest.raises(gripcore.ConfigError, match="threads"):
        _core.simulate_many([cfg().to_core()], threads=True)


# ---------------------------------------------------------------- the time grid


def test_t_end_not_a_whole_number_of_steps_is_honoured_exactly():
    res = run_quiet(cfg(**{"sim.t_end": 0.0105, "sim.dt": 1e-3, "sim.log_every": 1}))
    assert res.t[-1] == 0.0105 and len(res) == 12
    assert res.t[-2] == pytest.approx(0.010)
    plan = _core.plan(cfg(**{"sim.t_end": 0.0105}).to_core())
    assert plan["steps"] == 11 and plan["last_step"] == pytest.approx(5e-4)


def test_sampled_t_end_not_a_whole_number_of_periods_is_honoured_exactly():
    res = run_quiet(cfg(**{"sim.mode": "sampled", "sim.control_rate": 400.0,
                           "sim.t_end": 0.0101, "sim.log_every": 1}))
    assert res.t[-1] == pytest.approx(0.0101, abs=1e-15) and len(res) == 6


def test_a_dt_beyond_t_end_does_not_step_past_it():
    res = run_quiet(cfg(**{"sim.t_end": 3e-4, "sim.dt": 1e-3}))
    assert res.t.tolist() == [0.0, 3e-4]


def test_the_last_sample_is_logged_and_the_metrics_cover_the_same_samples():
    res = run_quiet(cfg(**{"sim.t_end": 0.05, "sim.log_every": 7}))  # 50 steps
    assert res.t[-1] == pytest.approx(0.05) and len(res) == 50 // 7 + 2
    every = run_quiet(cfg(**{"sim.t_end": 0.05, "sim.log_every": 1}))
    np.testing.assert_array_equal(res.q[-1], every.q[-1])
    assert res.metrics["max_tracking_error"] == every.metrics["max_tracking_error"]


# ---------------------------------------------------------------- every array finite


@pytest.mark.parametrize("mode", ["continuous", "sampled", "plant"])
def test_weights_whose_norm_overflows_are_a_divergence(mode):
    # Finite weights, each around 1e200: their Frobenius norm overflows to inf.
    c = gripcore.Config().replace_many({
        "controller.kind": "critic", "controller.Gamma": 7.7e113, "controller.kappa": 0.0,
        "controller.basis": "identity", "controller.P": 1.8e47, "controller.K": 0.4,
        "sim.mode": "continuous" if mode == "continuous" else "sampled",
        "sim.t_end": 0.2, "sim.log_every": 1,
    })
    # "plant": the same sampled run through the loop over any plant (gripcore's own here).
    plant = gripcore.Plant(c) if mode == "plant" else None
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", gripcore.GripcoreWarning)
        try:
            res = gripcore.simulate(c, plant=plant)
        except gripcore.SimulationDiverged as e:
            res = e.result
            assert res.divergence is not None
    assert_finite(res)


def test_a_divergence_at_the_first_step_has_no_perfect_metrics(capsys):
    with pytest.raises(gripcore.SimulationDiverged) as info:
        run_quiet(cfg(**{"controller.Kv": 1e308}))
    m = info.value.result.metrics
    assert math.isnan(m["rms_tracking_error"]) and math.isnan(m["settling_time"])
    from gripcore.cli import main

    assert main(["run", "paper_case2", "--controller", "pd", "--set", "controller.Kv=1e308"]) == 1
    captured = capsys.readouterr()
    assert "rms_tracking_error" not in captured.out and "partial metrics" in captured.err


# ---------------------------------------------------------------- warnings


def test_a_sampled_period_beyond_the_critic_euler_limit_warns():
    c = gripcore.Config().replace_many({"controller.kind": "critic", "controller.Gamma": 1e4,
                                        "sim.mode": "sampled", "sim.t_end": 0.01})
    plan = _core.plan(c.to_core())
    assert any("forward-Euler" in w and "Gamma" in w for w in plan["warnings"])
    quiet = _core.plan(c.replace("controller.Gamma", 10.0).to_core())
    assert not any("forward-Euler" in w for w in quiet["warnings"])


def test_a_stiff_lugre_bristle_is_in_the_step_check():
    c = gripcore.Config().replace_many({"controller.kind": "pd", "friction.fs": 0.3})
    assert _core.plan(c.to_core())["warnings"] == []
    stiff = _core.plan(c.replace("friction.sigma0", 1e6).to_core())["warnings"]
    assert any("large against the loop's fastest time constant" in w for w in stiff)


def test_sweeps_leave_the_warning_filters_alone(monkeypatch):
    pytest.importorskip("pandas")
    before = list(warnings.filters)
    during = []
    real = _core.simulate_many

    def spy(*a, **k):
        during.append(list(warnings.filters))
        return real(*a, **k)

    monkeypatch.setattr(_core, "simulate_many", spy)
    base = cfg(**{"sim.t_end": 0.01})
    errors = []

    def work():
        try:
            for _ in range(3):
                gripcore.sweep(base, {"controller.Kv": [10.0, 20.0]}, progress=False)
        except BaseException as e:  # noqa: BLE001
            errors.append(e)

    with warnings.catch_warnings(record=True):  # the sweeps' own warnings, not the filters
        workers = [threading.Thread(target=work) for _ in range(4)]
        for t in workers:
            t.start()
        for t in workers:
            t.join(timeout=120)
    assert not errors, errors
    assert warnings.filters == before
    assert during and all(f == during[0] for f in during)
    assert not any(f[0] == "ignore" and f[2] is gripcore.GripcoreWarning for f in during[0])


# ---------------------------------------------------------------- memory


def _available_memory():
    """MemAvailable + SwapFree from /proc/meminfo, read here (not by the code under test)."""
    try:
        lines = open("/proc/meminfo").read().splitlines()
    except OSError:
        pytest.skip("the available memory is not known here")
    kb = {ln.split(":")[0]: float(ln.split()[1]) for ln in lines if ":" in ln}
    return (kb["MemAvailable"] + kb.get("SwapFree", 0.0)) * 1024


BYTES_PER_SAMPLE = (2 + 14 * 6) * 8  # t, weights_norm and 14 per-axis quantities


def _beyond_memory(factor=2.0):
    """A config whose log needs ``factor`` times the memory available."""
    t_end = factor * _available_memory() / BYTES_PER_SAMPLE * 1e-5
    return cfg(**{"sim.dt": 1e-5, "sim.t_end": t_end, "sim.log_every": 1})


def test_a_log_beyond_the_available_memory_is_refused_before_the_run():
    with pytest.raises(gripcore.ConfigError, match=r"sim\.log_every.*GB.*memory available") as info:
        gripcore.simulate(_beyond_memory())
    assert info.value.errors[0]["field"] == "sim.log_every"


def test_logs_that_fit_alone_but_not_together_are_refused_before_the_batch():
    one = _beyond_memory(0.45)
    with pytest.raises(gripcore.ConfigError, match="together"):
        gripcore.simulate_many([one, one, one])


def test_a_sweep_point_whose_logs_do_not_fit_is_refused_before_the_first_run(monkeypatch):
    pytest.importorskip("pandas")
    calls = []
    monkeypatch.setattr(_core, "simulate_many", lambda *a, **k: calls.append(a))
    big = _beyond_memory().sim.t_end
    with pytest.raises(gripcore.ConfigError, match=r"sweep point 1: sim\.log_every"):
        gripcore.sweep(cfg(**{"sim.dt": 1e-5, "sim.log_every": 1}),
                       {"sim.t_end": [0.01, big]}, progress=False)
    assert calls == []


# ---------------------------------------------------------------- exit with runs in flight

EXIT_CHILD = textwrap.dedent(
    """
    import sys, threading, time, warnings
    warnings.simplefilter("ignore")
    import gripcore
    cfg = gripcore.Config().replace_many(
        {"controller.kind": "pd", "sim.t_end": 1e4, "sim.log_every": 100000})
    def one():
        gripcore.simulate(cfg)
    def many():
        gripcore.simulate_many([cfg, cfg], threads=2)
    for target in [one, many] * 3:
        threading.Thread(target=target, daemon=True).start()
    time.sleep(0.3)
    print("exiting", flush=True)
    """
)


@pytest.mark.parametrize("attempt", range(2))
def test_exiting_with_runs_in_flight_is_clean(attempt):
    out = subprocess.run([sys.executable, "-c", EXIT_CHILD], capture_output=True, text=True,
                         timeout=120)
    assert out.returncode == 0, out.stderr
    assert "exiting" in out.stdout
    assert "panicked" not in out.stderr and "not initialized" not in out.stderr, out.stderr


JOIN_CHILD = textwrap.dedent(
    """
    import threading, warnings
    warnings.simplefilter("ignore")
    import gripcore
    cfg = gripcore.Config().replace_many(
        {"controller.kind": "pd", "sim.t_end": 1e4, "sim.log_every": 100000})
    t = threading.Thread(target=lambda: gripcore.simulate_many([cfg, cfg]))
    t.start()
    print("joining", flush=True)
    t.join()
    """
)


def test_ctrl_c_while_the_main_thread_joins_a_run_exits_without_a_panic():
    import signal
    import time

    p = subprocess.Popen([sys.executable, "-c", JOIN_CHILD], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    try:
        assert p.stdout.readline().strip() == "joining"
        time.sleep(0.3)
        p.send_signal(signal.SIGINT)  # KeyboardInterrupt in join(); Python waits for the thread
        time.sleep(0.5)
        p.send_signal(signal.SIGINT)  # stops that wait: the interpreter finalizes
        _, err = p.communicate(timeout=60)
    finally:
        if p.poll() is None:
            p.kill()
            p.communicate()
    assert "KeyboardInterrupt" in err
    assert "panicked" not in err and "not initialized" not in err, err


ATEXIT_CHILD = textwrap.dedent(
    """
    import atexit, warnings
    def last():  # runs after gripcore's own exit hook (registered later, run earlier)
        import gripcore
        cfg = {"controller": {"kind": "pd"}, "sim": {"t_end": 40.0, "log_every": 1000}}
        gripcore.simulate(cfg)
        gripcore.simulate_many([cfg, cfg])
        print("ran at exit", flush=True)
    atexit.register(last)
    warnings.simplefilter("ignore")
    import gripcore
    """
)


def test_a_run_in_an_atexit_hook_still_runs():
    out = subprocess.run([sys.executable, "-c", ATEXIT_CHILD], capture_output=True, text=True,
                         timeout=120)
    assert out.returncode == 0 and "ran at exit" in out.stdout, out.stderr
