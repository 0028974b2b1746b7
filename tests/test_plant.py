"""gripcore.Plant and gripcore.simulate(cfg, plant=...): gripcore's loop over any plant."""

from __future__ import annotations

import numpy as np
import pytest

import gripcore

pytestmark = pytest.mark.filterwarnings("ignore::gripcore.GripcoreWarning")

COLUMNS = ("t", "q", "v", "z", "force", "tau", "f_true", "f_hat", "weights_norm", "q_des",
           "force_des")


def cfg_of(kind: str, **changes) -> gripcore.Config:
    base = {"sim.mode": "sampled", "sim.t_end": 10.5, "reference.duration": 10.0}
    return gripcore.presets.paper_case2(controller=kind).replace_many({**base, **changes})


class Wrapped:
    """A plant that is not gripcore's type: the built-in one behind plain Python methods."""

    def __init__(self, cfg, internals=True):
        self.plant = gripcore.Plant(cfg, environment=False)  # the loop adds the noise
        if internals:
            self.internals = self.plant.internals

    def reset(self, cfg):
        assert isinstance(cfg, gripcore.Config)
        return self.plant.reset(cfg)

    def step(self, tau, dt):
        return self.plant.step(tau, dt)


@pytest.mark.parametrize("kind", ["pd", "pid", "exact", "critic"])
def test_simulate_with_the_built_in_plant_is_the_sampled_mode_bit_for_bit(kind):
    cfg = cfg_of(kind, **{"noise.force": 0.002})
    ours = gripcore.simulate(cfg)
    for plant in (gripcore.Plant(cfg, environment=False), Wrapped(cfg)):
        theirs = gripcore.simulate(cfg, plant=plant)
        for name in COLUMNS:
            assert np.array_equal(getattr(theirs, name), getattr(ours, name)), (kind, name)
        for part in ("pd", "nn", "robust", "force"):
            assert np.array_equal(theirs.tau_parts[part], ours.tau_parts[part]), (kind, part)
        assert theirs.metrics.keys() == ours.metrics.keys()
        for name, value in ours.metrics.items():
            assert np.array_equal(theirs.metrics[name], value), name


def test_a_plant_without_internals():
    cfg = cfg_of("critic", **{"sim.t_end": 2.0})
    with pytest.warns(gripcore.GripcoreWarning, match="takes z from its LuGre observer"):
        res = gripcore.simulate(cfg, plant=Wrapped(cfg, internals=False))
    observer = gripcore.simulate(cfg.replace("controller.z_source", "observer"))
    assert np.array_equal(res.tau, observer.tau) and np.array_equal(res.q, observer.q)
    assert np.isnan(res.z).all() and np.isnan(res.f_true).all()
    assert np.isnan(res.metrics["rms_nn_error"])
    with pytest.raises(ValueError, match="exact-model controller.*needs the plant's friction"):
        gripcore.simulate(cfg_of("exact"), plant=Wrapped(cfg, internals=False))


def test_a_plant_that_fails_or_goes_bad():
    cfg = cfg_of("pd", **{"sim.t_end": 1.0})

    class Raises(Wrapped):
        def step(self, tau, dt):
            if self.plant.state["q"][0] > 0.001:
                raise RuntimeError("the robot stopped")
            return super().step(tau, dt)

    with pytest.raises(RuntimeError, match="the robot stopped"):
        gripcore.simulate(cfg, plant=Raises(cfg))

    class Nan(Wrapped):
        def step(self, tau, dt):
            q, v, f = super().step(tau, dt)
            return (q, v * np.nan, f) if q[0] > 0.001 else (q, v, f)

    with pytest.raises(gripcore.SimulationDiverged) as info:
        gripcore.simulate(cfg, plant=Nan(cfg))
    assert info.value.quantity == "v" and 0 < info.value.t < 1.0
    assert len(info.value.result.t) > 10

    class Short(Wrapped):
        def step(self, tau, dt):
            return super().step(tau, dt)[:2]

    with pytest.raises(ValueError, match=r"plant.step\(tau, dt\) must return \(q, v, force\)"):
        gripcore.simulate(cfg, plant=Short(cfg))
    with pytest.raises(TypeError, match="plant must have reset"):
        gripcore.simulate(cfg, plant=object())


def test_the_plant_interface():
    cfg = cfg_of("pd")
    plant = gripcore.Plant(cfg)
    q, v, f = plant.reset()
    assert np.array_equal(q, gripcore.simulate(cfg).q[0]) and not v.any() and not f.any()
    q1, v1, f1 = plant.step(np.full(6, 1.0), 1e-3)
    assert (v1 > 0).all() and plant.substeps == 10
    assert plant.mass == pytest.approx(np.full(6, 6.1e-6 / 0.294e-3**2 + 0.1))
    with pytest.raises(ValueError, match="dt must be a finite number"):
        plant.step(np.zeros(6), 0.0)
    with pytest.raises(ValueError, match=r"^tau"):
        plant.step(np.zeros(3), 1e-3)
    z, friction = plant.internals()
    F, z_dot = gripcore.Friction(cfg)(v1, z)
    assert np.array_equal(F, friction)


def test_friction_for_plants_without_lugre():
    cfg = cfg_of("pd")
    friction = gripcore.Friction(cfg)
    v, z = np.linspace(-0.01, 0.01, 6), np.linspace(-1e-3, 1e-3, 6)
    F, z_dot = friction(v, z)
    z_in, out = z.copy(), np.empty(6)
    friction.apply(v, z_in, 1e-3, out)
    assert np.array_equal(out, -F) and np.array_equal(z_in, z + 1e-3 * z_dot)
    none = gripcore.Friction(cfg.replace("friction.model", "none"))
    assert not none(v, z)[0].any()
