"""The warnings a config gives when it runs: the paper's stiction below Coulomb friction, a
step too large for the as-printed mass, a start inside the object."""

from __future__ import annotations

import warnings

import pytest

import gripcore
from gripcore import GripcoreWarning


@pytest.fixture
def base():
    return gripcore.presets.paper_case2(controller="pd").replace("sim.t_end", 0.5)


def test_paper_preset_warns_fs_below_fc(base):
    with pytest.warns(GripcoreWarning, match=r"fs < friction\.fc") as rec:
        res = gripcore.simulate(base)
    assert any("stiction" in str(w.message) for w in rec)
    assert any("fs < friction.fc" in w for w in res.warnings)
    # the paper's own values warn from the presets' module, so that Python's default
    # filter shows it once per process rather than at every call (gripcore.simulate)
    assert rec[0].filename == gripcore.paper.presets.__file__
    # ... and not that the step is too large: dt = 1e-3 is fine for the reflected mass.
    assert not any("step" in str(w.message) for w in rec)


def test_no_stiction_warning_when_fs_exceeds_fc(base):
    with warnings.catch_warnings():
        warnings.simplefilter("error", GripcoreWarning)
        res = gripcore.simulate(base.replace("friction.fs", 0.3))
    assert res.warnings == ()


def test_as_printed_mass_with_large_step_warns(base):
    cfg = base.replace_many(
        {"gripper.mass_formula": "as-printed", "sim.t_end": 5e-3, "friction.fs": 0.3}
    )
    with pytest.warns(GripcoreWarning, match="step") as rec:
        with pytest.raises(gripcore.SimulationDiverged):
            gripcore.simulate(cfg)
    msgs = [str(w.message) for w in rec]
    assert any("1e-3" in m and "time constant" in m for m in msgs)


def test_as_printed_mass_with_tiny_step_does_not_warn_about_the_step(base):
    cfg = base.replace_many(
        {"gripper.mass_formula": "as-printed", "sim.t_end": 1e-4, "sim.dt": 1e-6}
    )
    with warnings.catch_warnings(record=True) as rec:
        warnings.simplefilter("always")
        gripcore.simulate(cfg)
    assert not any("step" in str(w.message) for w in rec)


def test_start_inside_object_warns(base):
    with pytest.warns(GripcoreWarning, match="inside the object"):
        gripcore.simulate(base.replace_many({"reference.start": 0.06, "friction.fs": 0.3}))
