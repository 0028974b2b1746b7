"""The compiled peers of benches/compiled.py (the numba and JAX ports of the Case 2 model,
and NumPy vectorised across runs) agree with gripcore's plain RK4 before anything is timed
against them. Skipped when numba or jax is not installed (they come with the ``bench``
extra, not ``test``). Short runs (0.3 s, 3 runs in a batch) keep it to a few seconds, most
of it numba's first compilation (cached afterwards in benches/__pycache__)."""

from __future__ import annotations

import sys
import warnings
from pathlib import Path

import numpy as np
import pytest

import gripcore

BENCHES = Path(__file__).resolve().parent.parent / "benches"
T_END, DT, LOG_EVERY = 0.3, 1e-3, 10
TOL = 1e-12  # m; observed 1e-17 .. 3e-16


@pytest.fixture(scope="module", autouse=True)
def _path():
    sys.path.insert(0, str(BENCHES))
    yield
    sys.path.remove(str(BENCHES))


def _setup(kind: str, n: int = 3):
    from numpy_model import Model

    warnings.simplefilter("ignore", gripcore.GripcoreWarning)
    cfg = gripcore.presets.paper_case2(controller=kind).replace_many(
        {"sim.t_end": T_END, "sim.switches": "ignore", "sim.log_every": LOG_EVERY})
    model = Model.from_core(cfg.to_core())
    Kv = (1.0 + 0.5 * np.arange(n) / (n - 1))[:, None] * np.asarray(model.Kv)[None, :]
    lamd = np.full((n, 6), 0.5)
    cfgs = [cfg.replace("controller.Kv", [float(x) for x in row]) for row in Kv]
    ref = np.stack([r.q for r in gripcore.simulate_many(cfgs, threads=1)])
    return model, Kv, lamd, gripcore.simulate(cfg).q, ref


@pytest.mark.parametrize("kind", ["critic", "pd"])
def test_numba_port_agrees(kind):
    pytest.importorskip("numba")
    import numba_model as nm

    model, Kv, lamd, one, ref = _setup(kind)
    assert np.abs(nm.one(model, T_END, DT, LOG_EVERY)["q"] - one).max() <= TOL
    out = nm.batch(model, Kv, lamd, T_END, DT, LOG_EVERY, threads=2)["q"]
    assert np.abs(out - ref).max() <= TOL
    assert np.abs(ref[0] - ref[-1]).max() > 1e-6  # the runs differ


@pytest.mark.parametrize("kind", ["critic", "pd"])
def test_jax_port_agrees(kind):
    pytest.importorskip("jax")
    import jax_model as jm

    model, Kv, lamd, one, ref = _setup(kind)
    assert np.abs(jm.one(model, T_END, DT, LOG_EVERY)() - one).max() <= TOL
    assert np.abs(jm.batch(model, Kv, lamd, T_END, DT, LOG_EVERY)() - ref).max() <= TOL


@pytest.mark.parametrize("kind", ["critic", "pd"])
def test_numpy_batch_agrees(kind):
    from numpy_model import run_rk4_batch

    model, Kv, lamd, _, ref = _setup(kind)
    assert np.abs(run_rk4_batch(model, Kv, lamd, T_END, DT, LOG_EVERY)["q"] - ref).max() <= TOL
