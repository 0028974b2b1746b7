"""The Rust core against an independent NumPy model (tests/numpy_reference.py) of
docs/design.md section 2: pd controller in continuous mode (RK4 on the joined state), plus
the pid baseline and the sampled mode.

Observed agreement over 11 s runs through contact (dt = 1e-3): q, z <= 1.5e-15,
v <= 6.3e-15, force <= 1.3e-13, tau <= 8e-12 (the force gain Kf = 64 amplifies the
force difference). The tolerance here is 1e-9 absolute on every compared array.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

import gripcore
from numpy_reference import PdModel

ATOL = 1e-9

# Contact points from the documented geometry: fingers at 45, 165, 285 degrees travel
# 50 mm radially inward; each axis's contact point is the travel along that axis.
POINTS = [0.05 * abs(f(math.radians(d))) for d in (45.0, 165.0, 285.0) for f in (math.cos, math.sin)]

COMPARED = ("t", "q", "v", "z", "force", "tau", "q_des", "v_des", "force_des", "f_true")


# The NumPy model is plain fixed-step RK4, each stage on the side its state is on:
# compare with gripcore's "ignore" (the located switches are tested by convergence order
# in test_switches.py).
PLAIN_RK4 = {"sim.switches": "ignore"}


def _run_core(changes: dict) -> gripcore.Result:
    cfg = gripcore.presets.paper_case2(controller="pd").replace_many({**PLAIN_RK4, **changes})
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", gripcore.GripcoreWarning)
        return gripcore.simulate(cfg)


def _run_core_kind(controller: str, changes: dict) -> gripcore.Result:
    cfg = gripcore.presets.paper_case2(controller=controller).replace_many({**PLAIN_RK4, **changes})
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", gripcore.GripcoreWarning)
        return gripcore.simulate(cfg)


def _compare(res: gripcore.Result, ref: dict) -> None:
    assert res.t.shape == ref["t"].shape
    got = {k: getattr(res, k) for k in COMPARED}
    got["tau_pd"] = res.tau_parts["pd"]
    got["tau_force"] = res.tau_parts["force"]
    for key, value in got.items():
        np.testing.assert_allclose(value, ref[key], rtol=0, atol=ATOL, err_msg=key)


def test_contact_points_match_documented_geometry():
    cfg = gripcore.presets.paper_case2(controller="pd")
    np.testing.assert_allclose(cfg.contact.points, POINTS, rtol=0, atol=1e-15)


CASES = {
    "standard": ({}, {}),
    "sign-as-printed": ({"friction.sign": "as-printed"}, {"friction_sign": "as-printed"}),
    "friction-none": ({"friction.model": "none"}, {"friction_model": "none"}),
}


@pytest.mark.parametrize(
    "name, log_every",
    [("standard", 1), ("standard", 10), ("sign-as-printed", 10), ("friction-none", 1)],
)
def test_pd_case2_matches_numpy(name, log_every):
    core_changes, model_kw = CASES[name]
    t_end = 11.0  # past the path's end at 10 s: contact and the force loop are exercised
    res = _run_core({"sim.t_end": t_end, "sim.log_every": log_every, **core_changes})
    ref = PdModel(qs=POINTS, t_end=t_end, dt=1e-3, log_every=log_every, **model_kw).run()
    assert len(res) == 11000 // log_every + 1
    # The run reaches contact on every axis, and the force loop acts.
    assert (res.force > 0).any(axis=0).all()
    assert np.abs(res.tau_parts["force"]).max() > 1.0
    if name == "friction-none":
        assert np.all(res.z == 0.0)
    else:
        assert np.abs(res.z).max() > 1e-3
    _compare(res, ref)


def test_pd_mass_as_printed_tiny_step_matches_numpy():
    # M = J_G / (gamma^2 + m) = 6.1e-5 kg: the loop's time constant is ~3 us.
    t_end, dt = 2e-3, 1e-6
    res = _run_core(
        {"gripper.mass_formula": "as-printed", "sim.t_end": t_end, "sim.dt": dt, "sim.log_every": 1}
    )
    ref = PdModel(qs=POINTS, t_end=t_end, dt=dt, log_every=1, mass_formula="as-printed").run()
    assert len(res) == 2001
    # The light finger catches up with the reference speed within the 2 ms.
    np.testing.assert_allclose(res.v[-1], res.v_des[-1], rtol=0.05)
    _compare(res, ref)


def test_pd_gate_always_matches_numpy():
    # As (3.24) is printed: the force loop acts before contact too and pushes the fingers
    # off their path, into the object long before the path ends (t = 10 s).
    t_end = 3.0
    res = _run_core({"force.gate": "always", "sim.t_end": t_end, "sim.log_every": 10})
    ref = PdModel(qs=POINTS, t_end=t_end, dt=1e-3, log_every=10, gate="always").run()
    free = res.force == 0.0
    assert free[0].all() and (~free).any()
    # Where lambda = 0 the force term is lambda_d (1 + Kf) = 32.5 N.
    np.testing.assert_allclose(res.tau_parts["force"][free], 0.5 * 65.0, rtol=0, atol=1e-12)
    assert (res.metrics["contact_time"][res.metrics["contact_made"]] < t_end).all()
    _compare(res, ref)


@pytest.mark.parametrize(
    "kind, amplitude, frequency",
    [("constant", [0.3, -0.2, 0.1, 0.0, 0.5, -0.4], 1.0), ("sine", 0.4, [0.5, 1.0, 1.5, 2.0, 2.5, 3.0])],
)
def test_pd_with_disturbance_matches_numpy(kind, amplitude, frequency):
    # M v' = tau - F - lambda - tau_d: a positive tau_d pushes the finger back.
    t_end = 3.0
    res = _run_core(
        {"sim.t_end": t_end, "disturbance.kind": kind, "disturbance.amplitude": amplitude,
         "disturbance.frequency": frequency}
    )
    ref = PdModel(qs=POINTS, t_end=t_end, dt=1e-3, log_every=10, disturbance=kind,
                  amplitude=amplitude, frequency=frequency).run()
    _compare(res, ref)
    undisturbed = _run_core({"sim.t_end": t_end})
    shift = res.q[-1] - undisturbed.q[-1]
    if kind == "constant":
        amp = np.asarray(amplitude)
        assert np.all(np.sign(shift[amp != 0]) == -np.sign(amp[amp != 0]))
        assert shift[amp == 0] == pytest.approx(0.0, abs=1e-15)
    else:
        assert np.abs(shift).max() > 1e-6


def test_pid_continuous_matches_numpy():
    # The PID's integrators join the plant state in RK4; the force integral runs only
    # while in contact. 11 s: contact is made (about 8.7 s) and the PI force loop acts.
    t_end = 11.0
    res = _run_core_kind("pid", {"sim.t_end": t_end})
    ref = PdModel(qs=POINTS, t_end=t_end, controller="pid", log_every=10).run()
    assert (res.force > 0).any(axis=0).all()
    _compare(res, ref)


@pytest.mark.parametrize("controller, rate, substeps", [("pd", 200.0, 4), ("pid", 250.0, 2)])
def test_sampled_mode_matches_numpy(controller, rate, substeps):
    # Sampled: the controller reads the sensors every 1/rate s and its torque is held
    # while the plant takes `substeps` RK4 steps; controller state by forward Euler.
    t_end = 11.0
    res = _run_core_kind(
        controller,
        {"sim.t_end": t_end, "sim.mode": "sampled", "sim.control_rate": rate,
         "sim.substeps": substeps, "sim.log_every": 2},
    )
    ref = PdModel(qs=POINTS, t_end=t_end, controller=controller, mode="sampled",
                  control_rate=rate, substeps=substeps, log_every=2).run()
    assert len(res) == round(t_end * rate) // 2 + 1
    assert (res.force > 0).any(axis=0).all()
    _compare(res, ref)
