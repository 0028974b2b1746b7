"""gripcore.Plant applies the config's sensor noise and disturbance as simulate does:
a Controller + Plant loop is the sampled mode to the bit; PlantBatch rows are Plants."""

from __future__ import annotations

import numpy as np
import pytest

import gripcore

pytestmark = pytest.mark.filterwarnings("ignore::gripcore.GripcoreWarning")

ENVIRONMENTS = {
    "sensor noise": {"noise.position": 1e-6, "noise.velocity": 1e-5, "noise.force": 2e-3},
    "sine disturbance": {"disturbance.kind": "sine", "disturbance.amplitude": 0.05,
                         "disturbance.frequency": 7.0},
    "noise disturbance": {"disturbance.kind": "noise", "disturbance.amplitude": 0.02,
                          "noise.force": 1e-3},
    "constant disturbance": {"disturbance.kind": "constant", "disturbance.amplitude": 0.01},
}


def cfg_of(kind, env):
    base = {"sim.mode": "sampled", "sim.t_end": 1.2, "reference.duration": 1.0, "sim.seed": 11,
            "sim.log_every": 1}
    return gripcore.presets.paper_case2(controller=kind).replace_many({**base, **env})


@pytest.mark.parametrize("kind", ["pd", "critic"])
@pytest.mark.parametrize("env", list(ENVIRONMENTS))
def test_controller_and_plant_loop_with_noise_is_the_sampled_mode(kind, env):
    cfg = cfg_of(kind, ENVIRONMENTS[env])
    res = gripcore.simulate(cfg)
    ctl, plant = gripcore.Controller(cfg), gripcore.Plant(cfg)
    q, v, force = plant.reset()
    for k in range(len(res.t) - 1):
        z, friction = plant.internals()
        cmd = ctl.update(res.t[k], q, v, force, z=z if kind == "critic" else None,
                         friction=friction)
        assert np.array_equal(cmd.tau, res.tau[k]), (env, k)
        q, v, force = plant.step(cmd.tau, ctl.period)
        assert np.array_equal(plant.state["q"], res.q[k + 1]), (env, k)
    assert plant.time == pytest.approx(res.t[-1], abs=1e-12)


def test_the_noise_is_there_and_environment_false_leaves_it_out():
    cfg = cfg_of("pd", ENVIRONMENTS["sensor noise"])
    noisy, plain = gripcore.Plant(cfg), gripcore.Plant(cfg, environment=False)
    qn, _, fn = noisy.reset()
    qp, _, fp = plain.reset()
    assert noisy.environment and not plain.environment
    assert np.array_equal(qp, plain.state["q"]) and not np.array_equal(qn, qp)
    assert 0 < np.max(np.abs(qn - qp)) < 1e-5
    again = gripcore.Plant(cfg).reset()[0]
    other = gripcore.Plant(cfg).reset(seed=12)[0]
    assert np.array_equal(again, qn) and not np.array_equal(other, qn)


def test_simulate_refuses_a_plant_that_would_add_the_noise_twice():
    cfg = cfg_of("pd", ENVIRONMENTS["sensor noise"])
    with pytest.raises(ValueError, match="environment=False"):
        gripcore.simulate(cfg, plant=gripcore.Plant(cfg))
    quiet = cfg_of("pd", {})
    a = gripcore.simulate(quiet, plant=gripcore.Plant(quiet))  # nothing to add twice
    assert np.array_equal(a.q, gripcore.simulate(quiet).q)


def test_plant_batch_rows_are_plants():
    cfgs = [cfg_of("pd", ENVIRONMENTS["noise disturbance"]).replace("sim.seed", s)
            for s in range(5)]
    batch = gripcore.PlantBatch(cfgs, threads=2)
    plants = [gripcore.Plant(c) for c in cfgs]
    q, v, f = batch.reset()
    for i, p in enumerate(plants):
        assert np.array_equal(q[i], p.reset()[0])
    rng = np.random.default_rng(1)
    for _ in range(30):
        tau = rng.normal(0.0, 0.5, (5, 6))
        q, v, f = batch.step(tau, 1e-3)
        for i, p in enumerate(plants):
            qi, vi, fi = p.step(tau[i], 1e-3)
            assert np.array_equal(q[i], qi) and np.array_equal(f[i], fi)
    q2, _, _ = batch.reset([1, 3], [99, 98])
    assert np.array_equal(q2[1], gripcore.Plant(cfgs[1]).reset(seed=99)[0])
    assert np.array_equal(q2[0], q[0])
    with pytest.raises(ValueError, match=r"shape \(5, 6\)"):
        batch.step(np.zeros((4, 6)), 1e-3)
    with pytest.raises(ValueError, match="out of range"):
        batch.reset([7])
