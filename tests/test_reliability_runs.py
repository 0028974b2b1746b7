"""Reliability of runs: reproducible from a seed, the same from many Python threads,
interruptible by Ctrl-C, bounded in memory."""

from __future__ import annotations

import select
import signal
import subprocess
import sys
import textwrap
import threading
import time
import warnings

import numpy as np
import pytest

import gripcore
from conftest import assert_results_identical

pytestmark = pytest.mark.filterwarnings("ignore::gripcore.GripcoreWarning")


# ------------------------------------------------------------------------ 3. reproducibility


def _noisy(seed, controller="critic", **extra):
    return gripcore.Config().replace_many({
        "controller.kind": controller,
        "sim.t_end": 0.5, "sim.log_every": 1, "sim.seed": seed,
        "noise.position": 1e-5, "noise.velocity": 1e-4, "noise.force": 1e-2,
        "disturbance.kind": "noise", "disturbance.amplitude": 0.05,
        **extra,
    })


@pytest.mark.parametrize("mode", ["continuous", "sampled"])
def test_same_seed_is_bit_identical_different_seed_differs(mode):
    extra = {"sim.mode": mode, "sim.substeps": 4}
    a, b = gripcore.simulate(_noisy(7, **extra)), gripcore.simulate(_noisy(7, **extra))
    assert_results_identical(a, b)
    c = gripcore.simulate(_noisy(8, **extra))
    assert not np.array_equal(a.q, c.q)
    assert not np.array_equal(a.tau, c.tau)
    # the noise is really there: a run without it differs too
    quiet = gripcore.simulate(_noisy(7, **extra).replace_many({
        "noise.position": 0.0, "noise.velocity": 0.0, "noise.force": 0.0,
        "disturbance.kind": "none"}))
    assert not np.array_equal(a.q, quiet.q)


def test_same_seed_is_bit_identical_inside_simulate_many():
    target = _noisy(7)
    others = [_noisy(s, c) for s, c in [(1, "pd"), (2, "pid"), (3, "exact"), (7, "pd")]]
    batch = gripcore.simulate_many([others[0], target, others[1], target, others[2],
                                    others[3]], threads=2)
    single = gripcore.simulate(target)
    assert_results_identical(batch[1], single)
    assert_results_identical(batch[3], single)
    for cfg, res in zip([others[0], others[1], others[2], others[3]],
                        [batch[0], batch[2], batch[4], batch[5]]):
        assert_results_identical(res, gripcore.simulate(cfg))
    different = gripcore.simulate_many([_noisy(8), target], threads=2)
    assert not np.array_equal(different[0].q, single.q)
    assert_results_identical(different[1], single)


# ------------------------------------------------------------------------ 4. threads


def test_eight_python_threads_match_serial_runs():
    kinds = ["critic", "pd", "pid", "exact"]
    cfgs = [
        _noisy(100 + i, kinds[i % 4]).replace_many({
            "sim.t_end": 2.0, "sim.log_every": 5,
            "sim.mode": "sampled" if i >= 4 else "continuous",
            "force.desired": 0.25 + 0.1 * i,
        })
        for i in range(8)
    ]
    serial = [gripcore.simulate(c) for c in cfgs]
    barrier = threading.Barrier(8)
    results: list = [None] * 8
    errors: list = []

    def work(i):
        try:
            barrier.wait(timeout=30)
            results[i] = gripcore.simulate(cfgs[i])
        except BaseException as e:  # noqa: BLE001 - reported below
            errors.append((i, e))

    for _ in range(2):
        threads = [threading.Thread(target=work, args=(i,)) for i in range(8)]
        for t in threads:
            t.start()
        for t in threads:
            t.join(timeout=120)
        assert not errors, errors
        for a, b in zip(serial, results):
            assert_results_identical(a, b)
        barrier.reset()


def test_threads_running_simulate_many_concurrently_match_serial_runs():
    cfgs = [_noisy(200 + i, "critic" if i % 2 else "pid") for i in range(4)]
    serial = [gripcore.simulate(c) for c in cfgs]
    out: list = [None] * 3
    errors: list = []

    def work(i):
        try:
            out[i] = gripcore.simulate_many(cfgs, threads=2)
        except BaseException as e:  # noqa: BLE001
            errors.append(e)

    threads = [threading.Thread(target=work, args=(i,)) for i in range(3)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(timeout=120)
    assert not errors, errors
    for batch in out:
        for a, b in zip(serial, batch):
            assert_results_identical(a, b)


# ------------------------------------------------------------------------ 5. Ctrl-C

LONG_PD = {"controller": {"kind": "pd"},
           "sim": {"dt": 1e-4, "t_end": 1e4, "log_every": 100000}}  # 1e8 steps

CHILD = textwrap.dedent(
    """
    import sys, time, warnings
    import gripcore
    warnings.simplefilter("ignore")
    cfg = {cfg!r}
    print("started", flush=True)
    t0 = time.monotonic()
    try:
        {call}
    except KeyboardInterrupt:
        print("interrupted", time.monotonic() - t0, flush=True)
        sys.exit(0)
    print("finished", time.monotonic() - t0, flush=True)
    sys.exit(1)
    """
)

def _interrupt(cfg, call, wait=1.0, bound=5.0, timeout=8.0):
    """Start a child running ``call``, SIGINT it after ``wait`` s; returns the latency."""
    code = CHILD.format(cfg=cfg, call=call)
    p = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    try:
        assert p.stdout.readline().strip() == "started"
        time.sleep(wait)  # well inside the run (import is done, the call has begun)
        assert p.poll() is None, "the child ended before SIGINT"
        sent = time.monotonic()
        p.send_signal(signal.SIGINT)
        ready, _, _ = select.select([p.stdout], [], [], timeout)
        latency = time.monotonic() - sent
        assert ready, f"no answer {timeout} s after SIGINT"
        line = p.stdout.readline().split()
        rc = p.wait(timeout=30)
    finally:
        if p.poll() is None:
            p.kill()
            p.wait()
    assert line and line[0] == "interrupted", (line, p.stderr.read()[-500:])
    in_call = float(line[1])
    assert in_call >= wait * 0.9, f"SIGINT arrived before the call ({in_call} s)"
    assert rc == 0
    assert latency < bound, f"Ctrl-C took {latency:.2f} s"
    return latency


@pytest.mark.parametrize("kind", ["pd", "critic"])
def test_ctrl_c_interrupts_simulate(kind):
    lat = _interrupt({**LONG_PD, "controller": {"kind": kind}}, "gripcore.simulate(cfg)")
    print(f"\nCtrl-C latency, simulate ({kind}, continuous, 1e8 steps): {lat * 1000:.0f} ms")


def test_ctrl_c_interrupts_simulate_many():
    cfgs = [LONG_PD, {**LONG_PD, "controller": {"kind": "critic"}}]
    lat = _interrupt(cfgs, "gripcore.simulate_many(cfg, threads=2)")
    print(f"\nCtrl-C latency, simulate_many (pd + critic, threads=2): {lat * 1000:.0f} ms")


def test_fixed_ctrl_c_interrupts_a_sampled_run_with_many_substeps():
    cfg = {"sim": {"mode": "sampled", "control_rate": 10.0, "substeps": 100000,
                   "t_end": 1e6, "log_every": 100000}}
    _interrupt(cfg, "gripcore.simulate(cfg)", bound=5.0)


# ------------------------------------------------------------------------ 6. memory


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="ru_maxrss in KiB: Linux")
def test_long_run_has_bounded_peak_memory():
    """1e7 steps, 10001 samples logged (15 columns: about 7 MB): the peak RSS must not grow
    with the number of steps. The child is started through ``sh`` (which forks it): on Linux
    a process's ru_maxrss starts at its parent's RSS at fork (it survives execve), so a
    child forked by pytest directly would start at pytest's RSS and hide any growth."""
    code = textwrap.dedent(
        """
        import resource, warnings
        import gripcore
        warnings.simplefilter("ignore")
        def hwm():
            return int([l.split()[1] for l in open("/proc/self/status") if l.startswith("VmHWM")][0])
        base, base_hwm = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss, hwm()
        res = gripcore.simulate({"controller": {"kind": "pd"},
                                 "sim": {"dt": 1e-4, "t_end": 1000.0, "log_every": 1000}})
        peak, peak_hwm = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss, hwm()
        print(base, peak, base_hwm, peak_hwm, len(res.t))
        """
    )
    p = subprocess.run(["/bin/sh", "-c", '"$0" -c "$1"; rc=$?; exit $rc', sys.executable, code],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr[-500:]
    base, peak, base_hwm, peak_hwm, n = map(int, p.stdout.split())
    assert n == 10**7 // 1000 + 1
    growth_mb, hwm_growth_mb = (peak - base) / 1024, (peak_hwm - base_hwm) / 1024
    print(f"\npeak RSS (ru_maxrss) after import {base / 1024:.1f} MB, after 1e7 steps "
          f"{peak / 1024:.1f} MB: growth {growth_mb:.1f} MB (VmHWM: {hwm_growth_mb:.1f} MB)")
    assert base < 200 * 1024, "the baseline is not the child's own (ru_maxrss inherited?)"
    assert growth_mb < 50, f"peak RSS grew by {growth_mb:.1f} MB"
    assert hwm_growth_mb < 50, f"VmHWM grew by {hwm_growth_mb:.1f} MB"
