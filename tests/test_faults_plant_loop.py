"""The loop over an external plant: the exact time grid and the bit-identity with the
sampled mode hold when ``t_end`` is not a whole number of periods, a run in a daemon
thread does not abort the interpreter's exit (nor hold it up for the whole run), and a
plant without ``internals()`` (NaN ``z``) saves and loads. Each test failed before its
fix."""

from __future__ import annotations

import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest

import gripcore
from conftest import assert_results_identical, run_quiet

pytestmark = pytest.mark.filterwarnings("ignore::gripcore.GripcoreWarning")


def _cfg(kind="pd", t_end=0.0125, **more):
    return gripcore.Config().replace_many({
        "controller.kind": kind, "sim.mode": "sampled", "sim.t_end": t_end,
        "sim.log_every": 1, **more,
    })


class Recording:
    """gripcore's own plant behind the Python interface, recording every ``dt``."""

    def __init__(self, cfg, internals=True):
        self.plant = gripcore.Plant(cfg)
        self.dts = []
        if internals:
            self.internals = self.plant.internals

    def reset(self, cfg):
        return self.plant.reset(cfg)

    def step(self, tau, dt):
        self.dts.append(dt)
        return self.plant.step(tau, dt)


@pytest.mark.parametrize("kind", ["pd", "critic"])
def test_a_t_end_off_the_period_grid_ends_exactly_and_matches_sampled_mode(kind):
    cfg = _cfg(kind)
    plant = Recording(cfg)
    ours = gripcore.simulate(cfg, plant=plant)
    assert ours.t[-1] == 0.0125
    np.testing.assert_array_equal(ours.t, [*(k * 1e-3 for k in range(13)), 0.0125])
    # 12 whole periods and the last, shorter one: 0.0125 - 12 ms
    assert plant.dts[:12] == [1e-3] * 12 and len(plant.dts) == 13
    assert plant.dts[-1] == pytest.approx(0.0005, abs=1e-15)
    assert_results_identical(ours, run_quiet(cfg))


def test_gripcores_own_plant_object_matches_too():
    cfg = _cfg("critic", t_end=0.0237, **{"noise.force": 0.01})
    ours = gripcore.simulate(cfg, plant=gripcore.Plant(cfg, environment=False))
    assert ours.t[-1] == 0.0237
    assert_results_identical(ours, run_quiet(cfg))


EXIT_SCRIPT = """
import threading, time, warnings
warnings.simplefilter("ignore")
import gripcore
cfg = gripcore.Config().replace_many({{"controller.kind": "pd", "sim.mode": "sampled",
                                       "sim.t_end": 2000.0, "sim.log_every": 100000}})
class Python:
    def __init__(self):
        self.p = gripcore.Plant(cfg)
    def reset(self, cfg):
        return self.p.reset(cfg)
    def step(self, tau, dt):
        return self.p.step(tau, dt)
plant = {plant}
started = threading.Event()
def go():
    started.set()
    gripcore.simulate(cfg, plant=plant)
threading.Thread(target=go, daemon=True).start()
started.wait()
time.sleep(0.3)
print("main done", flush=True)
"""


@pytest.mark.parametrize("plant", ["Python()", "gripcore.Plant(cfg)"])
def test_a_plant_run_in_a_daemon_thread_lets_the_interpreter_exit(plant):
    start = time.monotonic()
    proc = subprocess.run([sys.executable, "-c", textwrap.dedent(EXIT_SCRIPT.format(plant=plant))],
                          capture_output=True, text=True, timeout=120)
    took = time.monotonic() - start
    assert proc.returncode == 0, proc.stderr
    assert "main done" in proc.stdout
    assert "FATAL" not in proc.stderr and "Traceback" not in proc.stderr
    assert took < 30  # the run would take minutes: exit does not wait for it


def test_a_plant_without_internals_saves_and_loads_its_nan_z(tmp_path):
    cfg = _cfg("pd", t_end=0.01)
    res = gripcore.simulate(cfg, plant=Recording(cfg, internals=False))
    assert np.isnan(res.z).all() and np.isnan(res.f_true).all()
    back = gripcore.load(res.save(tmp_path / "run.npz"))
    assert_results_identical(back, res)


def test_an_infinite_z_in_a_file_is_still_refused(tmp_path):
    cfg = _cfg("pd", t_end=0.01)
    res = gripcore.simulate(cfg, plant=Recording(cfg, internals=False))
    path = res.save(tmp_path / "run.npz")
    with np.load(path) as npz:
        members = {k: npz[k] for k in npz.files}
    members["z"] = np.where(np.isnan(members["z"]), np.inf, members["z"])
    np.savez(path, **members)
    with pytest.raises(gripcore.ResultFileError, match="'z'"):
        gripcore.load(path)
