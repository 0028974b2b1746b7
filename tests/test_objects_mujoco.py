"""A fixed frictionless disc in gripcore's plant and in MuJoCo (fingertip spheres on a
cylinder) agree, driven by the same controller with the normal setpoint."""

from __future__ import annotations

import numpy as np
import pytest

import gripcore

pytestmark = pytest.mark.filterwarnings("ignore::gripcore.GripcoreWarning")


def test_a_fixed_frictionless_disc_agrees_with_mujoco_within_1e5_m():
    pytest.importorskip("mujoco")
    import gripcore.mujoco as gm

    base = gripcore.presets.paper_case2("pd").replace_many({
        "sim.mode": "sampled", "sim.control_rate": 1000.0, "sim.substeps": 1,
        "sim.t_end": 10.3, "sim.log_every": 50})
    disc = base.replace_many({"object.shape": "disc", "object.radius": 0.03,
                              "force.setpoint": "normal"})
    ours = gripcore.simulate(disc)
    walls = base.replace_many({"force.desired": [float(x) for x in ours.force_des[0]]})
    theirs = gm.simulate(walls, contact="native")
    assert ours.metrics["grasp_made_at"] < 10.3  # the contact is part of the comparison
    np.testing.assert_allclose(ours.q, theirs.q, rtol=0, atol=1e-5)
    np.testing.assert_allclose(ours.force[-1], theirs.force[-1], rtol=0, atol=1e-3)
