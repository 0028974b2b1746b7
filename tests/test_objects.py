"""Shaped objects through Python: the [object] section in configs, TOML and the CLI, the
grasp metrics against hand computations, and the picture."""

from __future__ import annotations

import numpy as np
import pytest

import gripcore
from gripcore.cli import main
from gripcore.config import _toml as tomllib
from gripcore.grasp import epsilon, primitive_wrenches

pytestmark = pytest.mark.filterwarnings("ignore::gripcore.GripcoreWarning")


def _disc(**over):
    fields = {"object.shape": "disc", "object.radius": 0.03, "sim.t_end": 11.0,
              "sim.log_every": 20}
    fields.update(over)
    return gripcore.presets.paper_case2("pd").replace_many(fields)


def _three_contacts(mu):
    ang = np.radians([0.0, 120.0, 240.0])
    normals = np.stack([np.cos(ang), np.sin(ang)], axis=1)
    return primitive_wrenches(0.03 * normals, normals, mu, np.zeros(2))


def test_three_frictionless_contacts_on_a_disc_are_not_force_closure():
    # Three normals through the centre: no torque at all, the wrenches lie in a plane.
    assert epsilon(_three_contacts(0.0)) == 0.0


def test_three_contacts_at_120_degrees_with_friction_are_force_closure_of_epsilon_mu():
    # The three "+" cone edges all have torque +mu (tau / rho with rho = r), the "-" ones
    # -mu: the planes tau = +-mu are facets, at distance mu. The side facets are farther
    # for a small mu (their force cross-section is a hexagon of inradius about 1/2).
    assert epsilon(_three_contacts(0.2)) == pytest.approx(0.2, abs=1e-12)
    # Independently: the distance to the hull is the least support value over directions.
    w = _three_contacts(0.6)
    rng = np.random.default_rng(1)
    u = rng.normal(size=(200_000, 3))
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    support = np.max(u @ w.T, axis=1).min()
    eps = epsilon(w)
    assert 0.0 < eps <= support + 1e-12 and support - eps < 2e-3


def test_two_antipodal_contacts_are_planar_force_closure_with_friction_only():
    # Two contacts at 0 and 180 degrees: the cone edges give torques +-mu, forces along
    # +-x and +-mu y: four points round the origin (their centroid), closure for mu > 0.
    ang = np.radians([0.0, 180.0])
    n = np.stack([np.cos(ang), np.sin(ang)], axis=1)
    assert epsilon(primitive_wrenches(0.03 * n, n, 0.5, np.zeros(2))) > 0.0
    assert epsilon(primitive_wrenches(0.03 * n, n, 0.0, np.zeros(2))) == 0.0


def test_a_disc_run_has_grasp_metrics_and_the_walls_none():
    res = gripcore.simulate(_disc(**{"object.damping": 30.0, "force.setpoint": "normal"}))
    m = res.metrics
    assert 9.0 < m["grasp_made_at"] < 10.5
    assert m["grasp_held"] is True
    assert m["object_displacement"] == 0.0 and m["object_rotation"] == 0.0
    assert res.object_pose.shape == (len(res.t), 3)
    # Each finger's peak force: the pair's length, at least the normal force it settles at.
    f = res.force.reshape(len(res.t), 3, 2)
    peak = np.hypot(f[..., 0], f[..., 1]).max(axis=0)
    np.testing.assert_array_equal(m["peak_contact_force"], np.repeat(peak, 2))
    assert np.all(m["peak_contact_force"] > 0.45)
    assert np.all((m["contact_duration"] > 0.5) & (m["contact_duration"] < 2.0))
    assert m["force_closure"] is False and m["grasp_epsilon"] == 0.0  # frictionless
    walls = gripcore.simulate(gripcore.presets.paper_case2("pd").replace(**{"sim.t_end": 1.0}))
    assert walls.object_pose is None
    assert not {"grasp_held", "grasp_epsilon", "slip_distance"} & set(walls.metrics)


def test_friction_gives_force_closure_at_the_final_contacts():
    res = gripcore.simulate(_disc(**{"object.damping": 30.0, "object.mu": 0.5,
                                     "force.setpoint": "normal"}))
    assert res.metrics["force_closure"] is True
    assert res.metrics["grasp_epsilon"] > 0.1


@pytest.mark.parametrize("shape", ["ellipse", "box"])
def test_each_shape_runs_and_is_grasped(shape):
    res = gripcore.simulate(_disc(**{"object.shape": shape, "object.damping": 30.0,
                                     "object.orientation": 0.3}))
    assert np.isfinite(res.q).all()
    assert res.metrics["grasp_made_at"] < 11.0


@pytest.mark.parametrize("over, field", [
    ({"object.radius": -1.0}, "object.radius"),
    ({"object.centre_y": 0.5}, "object.shape"),
    ({"object.shape": "box", "object.corner_radius": 0.5}, "object.corner_radius"),
    ({"object.shape": "axes", "force.setpoint": "normal"}, "force.setpoint"),
    ({"object.shape": "sphere"}, "object.shape"),
])
def test_bad_objects_are_config_errors_naming_the_field(over, field):
    with pytest.raises(gripcore.ConfigError, match=field.replace(".", r"\.")):
        _disc(**over)


def test_config_prints_the_object_section_with_units_and_the_toml_takes_it(capsys, tmp_path):
    assert main(["config", "paper_case2", "--set", "object.shape=\"disc\""]) == 0
    out = capsys.readouterr().out
    section = out[out.index("[object]"):]
    assert "# slip_velocity [m/s]: regularising slip velocity" in section
    assert "# ks [N/m]: contact stiffness along the normal" in section
    data = tomllib.loads(out)
    assert data["object"]["shape"] == "disc"
    path = tmp_path / "disc.toml"
    path.write_text(out)
    assert gripcore.Config.from_toml(path).object.shape == "disc"


def test_plot_grasp_draws_the_outline_paths_and_forces():
    pytest.importorskip("matplotlib")
    from gripcore._plot_base import plain_figures

    res = gripcore.simulate(_disc(**{"object.shape": "box", "object.damping": 30.0}))
    with plain_figures():
        fig = res.plot("grasp")
    ax = fig.axes[0]
    assert len(ax.lines) == 2 + 3  # two outlines, three paths
    xy = ax.lines[1].get_xydata()
    assert np.abs(xy[:, 0]).max() == pytest.approx(30.0, abs=1e-9)  # half_x in mm


@pytest.mark.parametrize("fmt", ["table", "json"])
def test_cli_runs_a_disc_and_reports_the_grasp(capsys, fmt):
    argv = ["run", "paper_case2", "--set", "object.shape=\"disc\"", "--set", "object.mu=0.5",
            "--set", "force.setpoint=\"normal\"", "--set", "sim.t_end=11.0", "--format", fmt,
            "--quiet"]
    assert main(argv) == 0
    out = capsys.readouterr().out
    if fmt == "json":
        import json

        m = json.loads(out)["metrics"]
        assert m["grasp_held"] is True and m["force_closure"] is True
        assert set(m["slip_distance"]) == {"x1", "y1", "x2", "y2", "x3", "y3"}
    else:
        assert "grasp_held" in out and "grasp_epsilon" in out
