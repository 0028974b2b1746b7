"""The command line with its streams closed, interrupted, or given a MuJoCo step that
cannot work: one ``error:`` line or a clean exit, never a traceback, and JSON on stdout
that stays JSON. Each test failed before its fix."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from gripcore.cli import main

SHORT = ["--controller", "pd", "--set", "sim.t_end=0.01"]
CLI = f"{sys.executable!r} -m gripcore"


def _shell(command, **kw):
    return subprocess.run(["sh", "-c", command], capture_output=True, timeout=120, **kw)


def test_json_on_stdout_stays_json_with_stderr_closed():
    # The defaults warn (fs < fc): the warning must not land on stdout.
    proc = _shell(f"{CLI} run paper_case2 {' '.join(SHORT)} --format json 2>&-")
    assert proc.returncode == 0
    doc = json.loads(proc.stdout)
    assert doc["metrics"]


def test_a_config_from_a_closed_stdin_is_one_error_line():
    proc = _shell(f"{CLI} run - {' '.join(SHORT)} <&-")
    assert proc.returncode == 2
    assert proc.stderr.decode().startswith("error: - reads a TOML config from standard input")
    assert b"Traceback" not in proc.stderr


def test_a_closed_stdout_is_one_error_line():
    proc = _shell(f"{CLI} presets >&-")
    assert proc.returncode == 2
    assert proc.stderr.decode().startswith("error: standard output is closed")
    assert b"Traceback" not in proc.stderr


def test_ctrl_c_during_a_run_is_one_line_and_exit_130():
    env = {**os.environ, "PYTHONWARNINGS": "ignore"}
    code = (
        "import sys; from gripcore.cli import main\n"
        "print('ready', file=sys.stderr, flush=True)\n"
        "sys.exit(main(['run', 'paper_case2', '--set', 'sim.t_end=3000', '--set', "
        "'sim.log_every=100000', '--quiet']))\n"
    )
    proc = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, env=env)
    assert proc.stderr.readline() == b"ready\n"
    time.sleep(1.0)  # the run under way
    assert proc.poll() is None
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err.decode()
    assert err.decode() == "interrupted\n"


@pytest.mark.parametrize("timestep, rule", [
    ("0", "positive, finite"),
    ("-1e-3", "positive, finite"),
    ("nan", "positive, finite"),
    ("1e-300", "too short"),
    ("1", "at most the control period"),
])
def test_a_mujoco_timestep_that_cannot_work_is_one_error_line(capsys, timestep, rule):
    pytest.importorskip("mujoco")
    code = main(["mujoco", "paper_case2", *SHORT, f"--timestep={timestep}"])
    err = capsys.readouterr().err
    assert code == 2
    assert err.startswith("error: timestep") and rule in err, err


@pytest.mark.parametrize("integrator", ["RK4", "Euler"])
def test_a_mujoco_run_whose_t_end_is_off_the_period_grid_ends_there(integrator):
    pytest.importorskip("mujoco")
    import gripcore
    from gripcore import mujoco as gm

    cfg = gripcore.Config().replace_many({"controller.kind": "pd", "sim.t_end": 0.0125,
                                          "sim.mode": "sampled", "sim.log_every": 1})
    with pytest.warns(gripcore.GripcoreWarning):
        res = gm.simulate(cfg, integrator=integrator)
    np.testing.assert_array_equal(res.t, [*(k * 1e-3 for k in range(13)), 0.0125])
    assert np.isfinite(res.q).all()
