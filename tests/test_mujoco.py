"""gripcore.mujoco: the paper's gripper in MuJoCo against gripcore's own plant.

Skipped when ``mujoco`` is not installed (``pip install 'gripcore[mujoco]'``; CI installs it)."""

from __future__ import annotations

import math
import sys

import numpy as np
import pytest

import gripcore

mujoco = pytest.importorskip("mujoco", reason="mujoco is not installed: pip install 'gripcore[mujoco]'")
gm = pytest.importorskip("gripcore.mujoco")

pytestmark = pytest.mark.filterwarnings("ignore::gripcore.GripcoreWarning")


def short(case: str, kind: str, friction: str) -> gripcore.Config:
    """The paper case on a 2 s path (3 s run): contact in Case 1, free motion in Case 2."""
    return gripcore.presets.get(case, kind).replace_many({
        "controller.z_source": "observer", "friction.model": friction,
        "reference.duration": 2.0, "sim.t_end": 3.0,
    })


@pytest.mark.parametrize("case", ["paper_case1", "paper_case2"])
@pytest.mark.parametrize("kind", ["pd", "pid", "critic"])
@pytest.mark.parametrize("friction", ["lugre", "none"])
def test_rk4_with_the_soft_limit_agrees_with_the_sampled_mode(case, kind, friction):
    a = gm.compare(short(case, kind, friction))
    assert a.mode == "sampled" and len(a.mujoco.t) == len(a.gripcore.t) == 3001
    assert a.max_q_error < 1e-6, a.summary()
    assert a.final_force_error < 1e-3, a.summary()
    if case == "paper_case1":
        assert (a.gripcore.force[-1] > 1.0).all()  # the contact was exercised


def test_euler_follows_the_continuous_mode():
    a = gm.compare(short("paper_case1", "pd", "lugre"), integrator="Euler")
    assert a.mode == "continuous" and a.max_q_error < 1e-5, a.summary()


def test_the_model_is_the_configured_gripper():
    cfg = gripcore.presets.paper_case2(controller="pd")
    m = mujoco.MjModel.from_xml_string(gm.model(cfg))
    assert m.nu == 6 and m.nv == 6 and list(m.opt.gravity) == [0, 0, 0]
    assert m.opt.integrator == mujoco.mjtIntegrator.mjINT_RK4 and m.opt.timestep == 1e-3
    reflected = 6.1e-6 / 0.294e-3**2
    assert np.allclose(m.dof_armature, reflected) and np.allclose(m.body_mass[1:], 0.1)
    qs = np.asarray(cfg.to_core()["contact"]["points"])
    assert np.allclose(m.jnt_range[:, 1], qs)
    for i, deg in enumerate(gripcore.config.geometry.FINGER_ANGLES_DEG):  # + points at the object
        th = math.radians(deg)
        x, y = m.jnt_axis[2 * i][:2], m.jnt_axis[2 * i + 1][:2]
        assert np.dot(x, [math.cos(th), 0]) < 0 and np.dot(y, [0, math.sin(th)]) < 0


@pytest.mark.parametrize("contact", gm.CONTACTS)
def test_springs_are_calibrated_to_ks(contact):
    p = gm.MujocoPlant(gripcore.presets.paper_case2(controller="pd"), contact=contact)
    cal = p.calibration
    assert np.allclose(cal["stiffness"], 300.0, rtol=1e-12)
    assert np.allclose(cal["raw"], 300.0, rtol=2e-4)  # k = ks A alone: 300.03 N/m
    assert np.allclose(cal["A"], 20.0 if contact == "native-free" else 10.0)


def test_the_force_sensor_reads_the_spring():
    cfg = gripcore.presets.paper_case2(controller="pd")
    raw = gm.MujocoPlant(cfg, sensor="constraint")
    spring = gm.MujocoPlant(cfg)
    qs = np.asarray(cfg.to_core()["contact"]["points"])
    for p in (raw, spring):
        p.reset()
        p._q[:] = qs + 1e-3
        p.step(np.full(6, 30.0), 1e-3)
    q, _, f = spring.read()
    assert np.allclose(f, 300.0 * (q - qs), rtol=1e-9)
    assert 0 < (raw.read()[2] - f).min() < 1e-5  # the soft constraint's leak of 30 N


def test_native_contact_is_judged_honestly():
    cfg = gripcore.presets.paper_case2(controller="pd").replace_many({"sim.log_every": 1})
    res = gm.simulate(cfg, contact="native")
    g = gm.grasp(res)
    first, second, third = g["fingers"]
    # the finger at 45 degrees can give lambda_d on both axes through a normal contact
    assert first["contact_kept"] == 1.0 and first["final_normal_force"] > 0.5
    # at 165 and 285 degrees it cannot: the fingers slide off the frictionless object
    for f in (second, third):
        assert f["contact_made"] and f["contact_kept"] < 0.5 and abs(f["slide_deg"]) > 20
    free = gm.grasp(gm.simulate(cfg, contact="native-free"))
    assert free["object_drift"] > 1e-3


def test_the_cli(capsys, tmp_path):
    from gripcore.cli import main

    png = tmp_path / "m.png"
    code = main(["mujoco", "paper_case1", "--controller", "pd", "--set", "sim.t_end=1.0",
                 "--set", "reference.duration=1.0", "--plot", str(png)])
    out = capsys.readouterr().out
    assert code == 0, out
    assert "MuJoCo vs gripcore (sampled): max |dq|" in out and "rms_tracking_error" in out
    # the plot: a plain Figure saved to the file, none left open in pyplot
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and f"wrote {png}" in out
    if "matplotlib.pyplot" in sys.modules:
        assert sys.modules["matplotlib.pyplot"].get_fignums() == []


def test_the_cli_json_quiet_and_save(capsys, tmp_path):
    import json

    from gripcore.cli import main

    npz = tmp_path / "m.npz"
    code = main(["mujoco", "paper_case1", "--controller", "pd", "--set", "sim.t_end=0.5",
                 "--set", "reference.duration=0.5", "--format", "json", "--quiet",
                 "--save", str(npz)])
    captured = capsys.readouterr()
    assert code == 0 and captured.err == ""
    doc = json.loads(captured.out)
    saved = gripcore.load(npz)  # the MuJoCo run, as gripcore.load reads it
    assert doc["saved"] == str(npz) and doc["units"]["rms_tracking_error"] == "m"
    assert doc["metrics"]["rms_tracking_error"] == pytest.approx(saved.metrics["rms_tracking_error"])
    assert 0 <= doc["agreement"]["max_abs_dq"] < 1e-6
    assert doc["provenance"]["config_sha256"] == gripcore.provenance.fingerprint(saved.config)
