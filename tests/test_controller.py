"""gripcore.Controller and ControllerBatch: the core's SampledController, one tick at a time."""

from __future__ import annotations

import pickle

import numpy as np
import pytest

import gripcore

pytestmark = pytest.mark.filterwarnings("ignore::gripcore.GripcoreWarning")


def sampled(kind: str, **changes) -> gripcore.Config:
    cfg = gripcore.presets.paper_case2(controller=kind)
    base = {"sim.mode": "sampled", "sim.log_every": 1, "sim.t_end": 10.5, "reference.duration": 10.0}
    return cfg.replace_many({**base, **changes})


@pytest.fixture(scope="module")
def critic_run():
    cfg = sampled("critic", **{"controller.z_source": "observer"})
    return cfg, gripcore.simulate(cfg)


def drive(ctl, res, **extra):
    """Feed the controller the states of a run; the torques it gives."""
    taus = np.empty_like(res.tau)
    for k in range(len(res.t)):
        kw = {name: col[k] for name, col in extra.items()}
        taus[k] = ctl.update(res.t[k], res.q[k], res.v[k], res.force[k], **kw).tau
    return taus


@pytest.mark.parametrize("kind", ["pd", "pid"])
def test_the_controller_is_the_sampled_mode_to_the_last_bit(kind):
    cfg = sampled(kind)
    res = gripcore.simulate(cfg)
    assert res.metrics["contact_made"].all()
    assert np.array_equal(drive(gripcore.Controller(cfg), res), res.tau)


def test_the_critic_from_its_observer_is_the_sampled_mode_to_the_last_bit(critic_run):
    cfg, res = critic_run
    ctl = gripcore.Controller(cfg)
    assert ctl.kind == "critic" and ctl.z_source == "observer"
    assert np.array_equal(drive(ctl, res), res.tau)
    parts = ctl.update(res.t[-1] + 1e-3, res.q[-1], res.v[-1], res.force[-1])
    assert np.allclose(parts.pd + parts.nn + parts.robust + parts.force, parts.tau, atol=1e-15)


def test_the_critic_with_the_true_z_takes_it_from_z_and_else_from_its_observer():
    cfg = sampled("critic", **{"controller.z_source": "true", "sim.t_end": 3.0})
    res = gripcore.simulate(cfg)
    assert np.array_equal(drive(gripcore.Controller(cfg), res, z=res.z), res.tau)
    observer = gripcore.simulate(cfg.replace("controller.z_source", "observer"))
    ctl = gripcore.Controller(cfg)
    assert ctl.z_source == "observer"
    assert np.array_equal(drive(ctl, observer), observer.tau)


def test_z_is_refused_by_a_critic_that_does_not_use_it(critic_run):
    cfg, res = critic_run
    ctl = gripcore.Controller(cfg)
    with pytest.raises(ValueError, match="z= is used only by a critic with controller.z_source = 'true'"):
        ctl.update(0.0, res.q[0], res.v[0], res.force[0], z=np.zeros(6))
    assert ctl.t is None


def test_exact_needs_friction_and_says_so():
    ctl = gripcore.Controller(sampled("exact"))
    with pytest.raises(ValueError, match="needs the plant's friction force: pass friction="):
        ctl.update(0.0, np.zeros(6), np.zeros(6), np.zeros(6))
    ctl.update(0.0, np.zeros(6), np.zeros(6), np.zeros(6), friction=np.zeros(6))


def test_a_loop_of_controller_and_plant_is_the_sampled_mode_for_every_law():
    for kind in ["pd", "pid", "exact", "critic"]:
        cfg = sampled(kind, **{"sim.t_end": 3.0})
        res = gripcore.simulate(cfg)
        ctl, plant = gripcore.Controller(cfg), gripcore.Plant(cfg)
        q, v, force = plant.reset(cfg)
        for k in range(len(res.t) - 1):
            z, friction = plant.internals()
            cmd = ctl.update(res.t[k], q, v, force, z=z if kind == "critic" else None, friction=friction)
            assert np.array_equal(cmd.tau, res.tau[k]), (kind, k)
            q, v, force = plant.step(cmd.tau, ctl.period)
            assert np.array_equal(q, res.q[k + 1]) and np.array_equal(force, res.force[k + 1])


def test_dt_is_taken_from_t_and_a_bad_clock_is_refused_without_change():
    cfg = sampled("pid")
    ctl = gripcore.Controller(cfg)
    x = np.full(6, 0.01)
    ctl.update(100.0, x, x, x)  # a first update at any time integrates nothing
    first = ctl.state
    assert np.array_equal(first["integral_r"], np.zeros(6)) and first["t"] == 100.0
    with pytest.raises(ValueError, match="t must increase"):
        ctl.update(99.999, x, x, x)
    with pytest.raises(ValueError, match="t must increase"):
        ctl.update(100.0, x, x, x)
    with pytest.raises(ValueError, match="more than the 0.01 s"):
        ctl.update(100.5, x, x, x)
    with pytest.raises(ValueError, match="t must be finite"):
        ctl.update(float("nan"), x, x, x)
    assert _same(ctl.state, first)
    ctl.update(100.0017, x, x, x)  # jitter: integrated over the real gap
    expected = first["integral_r"] + (100.0017 - 100.0) * first["rate"]["integral_r"]
    assert np.array_equal(ctl.state["integral_r"], expected)
    loose = gripcore.Controller(cfg, max_gap=None)
    loose.update(0.0, x, x, x)
    loose.update(50.0, x, x, x)
    with pytest.raises(ValueError, match="max_gap must be >= 1"):
        gripcore.Controller(cfg, max_gap=0.5)


def _same(a, b):
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(_same(a[k], b[k]) for k in a)
    return np.array_equal(a, b) if a is not None else b is None


@pytest.mark.parametrize("arg", ["q", "v", "force"])
@pytest.mark.parametrize("bad, match", [
    (np.zeros(5), r"must be an array of shape \(6,\).*got \(5,\)"),
    (np.zeros((2, 3)), r"got \(2, 3\)"),
    ([0.0, 0, 0, float("nan"), 0, 0], r"\[3\] is NaN|\[3\] is nan"),
    (np.array([0, 0, np.inf, 0, 0, 0]), r"\[2\] is inf"),
    ("abc", "must be an array of shape"),
])
def test_bad_inputs_name_the_argument_and_change_nothing(critic_run, arg, bad, match):
    cfg, res = critic_run
    ctl = gripcore.Controller(cfg)
    ctl.update(0.0, res.q[0], res.v[0], res.force[0])
    before = ctl.state
    inputs = {"q": res.q[1], "v": res.v[1], "force": res.force[1], arg: bad}
    with pytest.raises(ValueError, match=rf"^{arg}"):
        ctl.update(1e-3, **inputs)
    with pytest.raises(ValueError, match=match):
        ctl.update(1e-3, **inputs)
    assert _same(ctl.state, before)
    assert np.array_equal(ctl.update(1e-3, res.q[1], res.v[1], res.force[1]).tau, res.tau[1])


def test_lists_ints_and_out(critic_run):
    cfg, res = critic_run
    a, b = gripcore.Controller(cfg), gripcore.Controller(cfg)
    out = np.empty(6)
    c = a.update(0.0, res.q[0].tolist(), np.zeros(6, dtype=np.int64), tuple(res.force[0]), out=out)
    assert np.array_equal(out, c.tau) and c.tau.dtype == np.float64
    assert np.array_equal(b.update(0.0, res.q[0], np.zeros(6), res.force[0]).tau, out)
    with pytest.raises(ValueError, match="out must be a writeable, C-contiguous float64 array"):
        a.update(1e-3, res.q[1], res.v[1], res.force[1], out=np.empty(6, dtype=np.float32))
    assert a.t == 0.0


def test_state_round_trips_reset_and_pickles(critic_run):
    cfg, res = critic_run
    ctl = gripcore.Controller(cfg)
    drive(ctl, res)
    s = ctl.state
    assert s["W"].shape == (24, 6) and s["rho"].shape == (6,) and s["z_hat"].shape == (6,)
    assert np.linalg.norm(s["W"]) == pytest.approx(res.weights_norm[-1], rel=1e-12)
    again = pickle.loads(pickle.dumps(ctl))
    copy = gripcore.Controller(cfg)
    copy.state = pickle.loads(pickle.dumps(s))
    t = res.t[-1] + 1e-3
    want = ctl.update(t, res.q[-1], res.v[-1], res.force[-1]).tau
    assert np.array_equal(again.update(t, res.q[-1], res.v[-1], res.force[-1]).tau, want)
    assert np.array_equal(copy.update(t, res.q[-1], res.v[-1], res.force[-1]).tau, want)
    with pytest.raises(ValueError, match=r"state\['W'\] must have shape \[24, 6\]"):
        copy.state = {**s, "W": np.zeros((6, 24))}
    with pytest.raises(ValueError, match="state is missing 'rho'"):
        copy.state = {"W": s["W"]}
    ctl.reset()
    assert ctl.t is None and not ctl.state["W"].any()
    assert np.array_equal(ctl.update(0.0, res.q[0], res.v[0], res.force[0]).tau, res.tau[0])


def test_setpoint_is_the_reference_and_lambda_d():
    cfg = sampled("pd")
    res = gripcore.simulate(cfg)
    sp = gripcore.Controller(cfg).setpoint(res.t[1234])
    assert np.array_equal(sp["q"], res.q_des[1234]) and np.array_equal(sp["v"], res.v_des[1234])
    assert np.array_equal(sp["lambda_d"], res.force_des[1234]) and not sp["a"].any()


def test_a_batch_is_n_controllers(critic_run):
    cfg, res = critic_run
    cfgs = [cfg, sampled("pd"), sampled("pid")]
    batch = gripcore.ControllerBatch(cfgs)
    singles = [gripcore.Controller(c) for c in cfgs]
    assert len(batch) == 3
    out = np.empty((3, 6))
    for k in range(0, 300):
        rows = lambda a: np.stack([a[k], a[k] * 0.9, a[k] * 1.1])  # noqa: E731
        q, v, f = rows(res.q), rows(res.v), rows(res.force)
        cmd = batch.update(res.t[k], q, v, f, out=out)
        want = np.stack([c.update(res.t[k], q[i], v[i], f[i]).tau for i, c in enumerate(singles)])
        assert np.array_equal(cmd.tau, want) and np.array_equal(out, want)
    assert cmd.pd.shape == (3, 6)
    assert batch.setpoint(0.5)["q"].shape == (3, 6)
    state = batch.state
    with pytest.raises(ValueError, match=r"q must be an array of shape \(3, 6\)"):
        batch.update(1.0, np.zeros((2, 6)), v, f)
    with pytest.raises(ValueError, match=r"controller 1: t must increase"):
        batch.update(np.array([res.t[300], res.t[0], res.t[300]]), q, v, f)
    assert all(_same(a, b) for a, b in zip(batch.state, state))
    again = pickle.loads(pickle.dumps(batch))
    t = res.t[300]
    assert np.array_equal(again.update(t, q, v, f).tau, batch.update(t, q, v, f).tau)
    batch.reset()
    assert all(s["t"] is None for s in batch.state)


def test_any_config_source_and_config_errors(tmp_path):
    assert gripcore.Controller("paper_case1").kind == "critic"
    assert gripcore.Controller({"controller": {"kind": "pid"}}).kind == "pid"
    with pytest.raises(gripcore.ConfigError, match="controller.Kv"):
        gripcore.Controller({"controller": {"Kv": -1.0}})
    with pytest.raises(gripcore.ConfigError, match=r"configs\[1\]"):
        gripcore.ControllerBatch([{}, {"controller": {"Kv": -1.0}}])
