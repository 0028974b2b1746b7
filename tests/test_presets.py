"""Every preset with every controller in both modes: shapes, dtypes, time axis, the
torque breakdown and the paper's values."""

from __future__ import annotations

import numpy as np
import pytest

import gripcore
from gripcore.config import DEFAULT_CONTACT_POINTS
from conftest import run_quiet

PRESETS = ("paper_case1", "paper_case2")
CONTROLLERS = ("pd", "pid", "exact", "critic")
MODES = ("continuous", "sampled")
PER_AXIS = ("q", "q_des", "v", "v_des", "z", "force", "force_des", "tau", "f_true", "f_hat")
T_END = 2.0


def _preset(name, controller):
    return getattr(gripcore.presets, name)(controller=controller)


@pytest.fixture(scope="module")
def runs():
    """(preset, controller, mode) -> Result, each run once for the whole module."""
    out = {}
    for p in PRESETS:
        for c in CONTROLLERS:
            for m in MODES:
                cfg = _preset(p, c).replace_many({"sim.t_end": T_END, "sim.mode": m})
                out[p, c, m] = run_quiet(cfg)
    return out


ALL = [(p, c, m) for p in PRESETS for c in CONTROLLERS for m in MODES]


@pytest.mark.parametrize("key", ALL, ids=["-".join(k) for k in ALL])
def test_shapes_dtypes_and_time_axis(runs, key):
    res = runs[key]
    sim = res.config.sim
    assert sim.mode == key[2] and res.config.controller.kind == key[1]
    if sim.mode == "continuous":
        n = round(sim.t_end / sim.dt) // sim.log_every + 1
        spacing = sim.log_every * sim.dt
    else:
        n = round(sim.t_end * sim.control_rate) // sim.log_every + 1
        spacing = sim.log_every / sim.control_rate
    assert n == 201
    assert res.t.shape == (n,) and res.t.dtype == np.float64
    assert res.weights_norm.shape == (n,) and res.weights_norm.dtype == np.float64
    for name in PER_AXIS:
        arr = getattr(res, name)
        assert arr.shape == (n, 6), name
        assert arr.dtype == np.float64, name
        assert np.isfinite(arr).all(), name
    assert set(res.tau_parts) == {"pd", "nn", "robust", "force"}
    for part, arr in res.tau_parts.items():
        assert arr.shape == (n, 6) and arr.dtype == np.float64 and np.isfinite(arr).all(), part
    assert np.isfinite(res.t).all() and np.isfinite(res.weights_norm).all()
    assert res.t[0] == 0.0
    np.testing.assert_allclose(np.diff(res.t), spacing, rtol=1e-9, atol=0)
    np.testing.assert_allclose(res.t, np.arange(n) * spacing, rtol=1e-12, atol=1e-15)
    assert res.t[-1] == pytest.approx(T_END, abs=1e-12)


@pytest.mark.parametrize("key", ALL, ids=["-".join(k) for k in ALL])
def test_breakdown_start_and_force_des(runs, key):
    res = runs[key]
    cfg = res.config
    parts = res.tau_parts
    np.testing.assert_allclose(
        res.tau, parts["pd"] + parts["nn"] + parts["robust"] + parts["force"], rtol=0, atol=1e-12
    )
    # The fingers start at rest at the reference's start; bristles relaxed.
    np.testing.assert_array_equal(res.q[0], np.full(6, cfg.reference.start))
    np.testing.assert_array_equal(res.q_des[0], res.q[0])
    np.testing.assert_array_equal(res.v[0], 0.0)
    np.testing.assert_array_equal(res.z[0], 0.0)
    # The line reference: q_des at the logged times, heading for contact.points.
    end = np.asarray(DEFAULT_CONTACT_POINTS)
    want = end * np.minimum(res.t / cfg.reference.duration, 1.0)[:, None]
    np.testing.assert_allclose(res.q_des, want, rtol=0, atol=1e-15)
    np.testing.assert_allclose(res.v_des, np.broadcast_to(end / 10.0, res.v_des.shape), atol=1e-16)
    np.testing.assert_array_equal(res.force_des, np.full(res.q.shape, cfg.force.desired))
    # The pd part is -Kv r with r = e' + Lambda e, from the logged arrays (Kv 20, Lambda 5)
    # -- for pid it also holds -Ki integral(r), which starts at zero.
    r = (res.v - res.v_des) + 5.0 * (res.q - res.q_des)
    if key[1] != "pid":
        np.testing.assert_allclose(parts["pd"], -20.0 * r, rtol=0, atol=1e-12)
    else:
        np.testing.assert_allclose(parts["pd"][0], -20.0 * r[0], rtol=0, atol=1e-15)
        assert np.abs(parts["pd"] + 20.0 * r).max() > 1e-6  # the integral term acts


@pytest.mark.parametrize("controller", CONTROLLERS)
@pytest.mark.parametrize("mode", MODES)
def test_controller_specific_parts(runs, controller, mode):
    for preset in PRESETS:
        res = runs[preset, controller, mode]
        parts = res.tau_parts
        if controller in ("pd", "pid"):
            assert np.all(parts["nn"] == 0.0)
            assert np.all(parts["robust"] == 0.0)
            assert np.all(res.f_hat == 0.0)
            assert np.all(res.weights_norm == 0.0)
        elif controller == "exact":
            # The oracle compensates the true f(h): nn = -f(h), f_hat = f(h).
            assert np.all(parts["robust"] == 0.0)
            np.testing.assert_allclose(parts["nn"], -res.f_true, rtol=0, atol=1e-12)
            np.testing.assert_allclose(res.f_hat, res.f_true, rtol=0, atol=1e-12)
            assert np.all(res.weights_norm == 0.0)
            # With the true f(h) cancelled, M r' = -Kv r before contact: r decays as
            # r(0) exp(-Kv t / M), M = J_G / gamma^2 + m, and r(0) = -v_d (start at rest).
            if mode == "continuous":
                M = 6.1e-6 / 0.294e-3**2 + 0.10
                r = (res.v - res.v_des) + 5.0 * (res.q - res.q_des)
                want = r[0] * np.exp(-20.0 / M * res.t)[:, None]
                np.testing.assert_allclose(r[0], -res.v_des[0], rtol=0, atol=0)
                np.testing.assert_allclose(r, want, rtol=0, atol=1e-12)
        else:  # critic: W starts at 0 and learns
            np.testing.assert_allclose(parts["nn"], -res.f_hat, rtol=0, atol=0)
            assert res.weights_norm[0] == 0.0
            assert np.all(res.weights_norm[1:] > 0.0)
            assert res.weights_norm[-1] > res.weights_norm[1]
            assert np.abs(parts["nn"][0]).max() == 0.0  # f_hat = W^T phi = 0 at t = 0
            assert np.abs(parts["robust"]).max() > 0.0
            # |v_rob| = K |s| / (|s| + eps) <= K = 0.2 (Euclidean norm over the axes).
            assert np.linalg.norm(parts["robust"], axis=1).max() <= 0.2 + 1e-12


@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize("controller", CONTROLLERS)
def test_case1_has_no_force_loop(runs, controller, mode):
    res = runs["paper_case1", controller, mode]
    assert res.config.force.gate == "off"
    assert np.all(res.tau_parts["force"] == 0.0)
    assert np.all(res.force_des == 0.0)


def test_force_loop_through_contact_case1_vs_case2():
    # Long enough to reach the object (path ends at 10 s): Case 1's force term stays zero
    # even in contact, Case 2's acts exactly where the sensor reads contact.
    c1 = run_quiet(gripcore.presets.paper_case1("pd").replace("sim.t_end", 11.0))
    c2 = run_quiet(gripcore.presets.paper_case2("pd").replace("sim.t_end", 11.0))
    assert (c1.force > 0).any(axis=0).all() and (c2.force > 0).any(axis=0).all()
    assert np.all(c1.tau_parts["force"] == 0.0)
    in_contact = c2.force > 0
    np.testing.assert_array_equal(c2.tau_parts["force"][~in_contact], 0.0)
    want = 0.5 + 64.0 * (0.5 - c2.force[in_contact])
    np.testing.assert_allclose(c2.tau_parts["force"][in_contact], want, rtol=0, atol=1e-12)


@pytest.mark.parametrize("name", PRESETS)
def test_paper_values(name):
    cfg = getattr(gripcore.presets, name)()
    assert cfg.controller.kind == "critic"  # the presets' default controller
    g, f, c, k = cfg.gripper, cfg.friction, cfg.contact, cfg.controller
    assert (g.J_G, g.m, g.gamma, g.mass_formula) == (6.1e-6, 0.10, 0.294e-3, "reflected")
    assert (f.model, f.sign) == ("lugre", "standard")
    assert (f.sigma0, f.sigma1, f.fv, f.fc, f.fs, f.vs) == (0.1, 0.2, 2.1e-3, 0.17, 0.02, 0.08)
    assert c.ks == 300.0
    assert c.points == DEFAULT_CONTACT_POINTS
    assert (k.Kv, k.Lambda, k.Kf) == (20.0, 5.0, 64.0)
    assert k.Kv * k.Lambda == 100.0  # Kp
    assert (cfg.reference.kind, cfg.reference.start, cfg.reference.duration) == ("line", 0.0, 10.0)
    assert cfg.reference.end is None  # defaults to contact.points
    assert cfg.to_core()["reference"]["end"] == list(DEFAULT_CONTACT_POINTS)
    # gripcore's documented choices
    assert (k.Gamma, k.P, k.K, k.eps, k.kappa, k.basis, k.z_source) == (
        10.0, 1.0, 0.2, 1e-3, 1.0, "identity", "true"
    )
    # B selects v: hbar = B h = v, h = [v, v_d, e', z_hat]
    assert k.B == tuple(tuple(1.0 if j == i else 0.0 for j in range(24)) for i in range(6))
    s = cfg.sim
    assert (s.t_end, s.dt, s.mode, s.log_every) == (12.0, 1e-3, "continuous", 10)
    if name == "paper_case1":
        assert (cfg.force.desired, cfg.force.gate) == (0.0, "off")
    else:
        assert (cfg.force.desired, cfg.force.gate) == (0.5, "contact")


def test_contact_points_geometry():
    # 30 mm disc, fingers 80 mm out at 45/165/285 degrees: travel 50 mm per finger.
    pts = np.asarray(DEFAULT_CONTACT_POINTS)
    assert pts.shape == (6,)
    np.testing.assert_allclose(np.hypot(pts[0::2], pts[1::2]), 0.05, rtol=1e-14)
    np.testing.assert_allclose(pts[0], 0.05 * np.cos(np.radians(45)), rtol=1e-14)


@pytest.mark.parametrize("controller", CONTROLLERS)
def test_preset_controller_argument(controller):
    for name in PRESETS:
        cfg = gripcore.presets.get(name, controller)
        assert cfg == getattr(gripcore.presets, name)(controller=controller)
        assert cfg.controller.kind == controller


def test_unknown_preset_and_controller():
    with pytest.raises(gripcore.ConfigError, match="paper_case2"):
        gripcore.presets.get("paper_case3")
    with pytest.raises(gripcore.ConfigError, match="critic"):
        gripcore.presets.paper_case1(controller="critc")


def test_full_case2_runs_make_contact_and_hold_lambda_d():
    # The whole 12 s Case 2 with every controller: contact on every axis, and after the
    # path the force oscillates (lightly damped: ks (1 + Kf) against M = 70.7 kg) around
    # its equilibrium near lambda_d = 0.5 N; the exact-model oracle settles on it.
    for controller in CONTROLLERS:
        res = run_quiet(gripcore.presets.paper_case2(controller))
        m = res.metrics
        assert m["contact_made"].all(), controller
        assert (m["contact_time"] > 8.0).all() and (m["contact_time"] < 11.0).all(), controller
        late = res.t >= 10.5
        np.testing.assert_allclose(res.force[late].mean(axis=0), 0.5, atol=0.1, err_msg=controller)
        if controller == "exact":
            assert np.abs(m["final_force_error"]).max() < 0.01


@pytest.mark.parametrize("mode", MODES)
def test_q0_equals_a_per_axis_reference_start(mode):
    start = [0.001, 0.002, 0.003, 0.004, 0.005, 0.006]
    cfg = gripcore.presets.paper_case2("critic").replace_many(
        {"reference.start": start, "sim.t_end": 0.5, "sim.mode": mode}
    )
    res = run_quiet(cfg)
    np.testing.assert_array_equal(res.q[0], start)
    np.testing.assert_array_equal(res.q_des[0], start)
    np.testing.assert_allclose(res.v_des[0], (np.asarray(DEFAULT_CONTACT_POINTS) - start) / 10.0, rtol=1e-15)


@pytest.mark.parametrize("t_end, log_every, n, t_last", [
    (1.001, 10, 102, 1.001),  # 1001 steps: 0, 10, ..., 1000, and the last one, 1001
    (1.0, 7, 1000 // 7 + 2, 1.0),  # the last sample is logged though not a multiple of 7
    (1.0, 1000, 2, 1.0),
    (1.0, 5000, 2, 1.0),  # t = 0 and the end
])
def test_log_length_when_steps_do_not_divide(t_end, log_every, n, t_last):
    res = run_quiet(gripcore.presets.paper_case2("pd").replace_many(
        {"sim.t_end": t_end, "sim.log_every": log_every}))
    steps = round(t_end / 1e-3)
    assert len(res) == n == steps // log_every + 1 + (steps % log_every != 0)
    assert res.t[-1] == pytest.approx(t_last, abs=1e-12)
