"""``Result.animate`` and ``gripcore run --animate``: the top view's geometry (closed forms
of :mod:`gripcore.config.geometry`), a GIF with one frame per sample asked, and the clear
errors for a wrong name or an MP4 without ffmpeg."""

from __future__ import annotations

import math

import numpy as np
import pytest

import gripcore
from gripcore.animate import world_forces, world_positions
from gripcore.cli import main
from gripcore.config.geometry import (DEFAULT_CONTACT_POINTS, FINGER_ANGLES_DEG, OBJECT_RADIUS,
                                      START_RADIUS)
from conftest import run_quiet

pytest.importorskip("matplotlib")


@pytest.fixture(scope="module")
def res():
    return run_quiet(gripcore.presets.paper_case2("pd").replace("sim.t_end", 2.0))


def test_world_positions_start_on_the_circle_and_touch_the_disc():
    starts = world_positions(np.zeros(6))
    for (x, y), deg in zip(starts, FINGER_ANGLES_DEG):
        assert math.hypot(x, y) == pytest.approx(START_RADIUS)
        assert math.degrees(math.atan2(y, x)) % 360 == pytest.approx(deg)
    touch = world_positions(np.array(DEFAULT_CONTACT_POINTS))
    # the default contact points are where each finger meets the 30 mm disc
    np.testing.assert_allclose(np.hypot(touch[:, 0], touch[:, 1]), OBJECT_RADIUS, rtol=1e-12)
    # a force along + of an axis pushes toward the object's centre
    f = world_forces(np.ones(6))
    np.testing.assert_array_less(np.einsum("ij,ij->i", f, starts), 0.0)


def test_animate_writes_a_gif_of_the_frames_asked(res, tmp_path):
    from PIL import Image

    path = res.animate(tmp_path / "grasp.gif", frames=12, fps=10, dpi=40)
    assert path == tmp_path / "grasp.gif"
    with Image.open(path) as im:
        assert im.format == "GIF" and im.n_frames == 12
        im.seek(0)
        first = np.asarray(im.convert("RGB"), dtype=float)
        im.seek(11)
        last = np.asarray(im.convert("RGB"), dtype=float)
    assert first.std() > 5  # not blank
    assert np.abs(first - last).mean() > 0.1  # the fingers moved
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]  # no temporary left


def test_animate_names_its_errors(res, tmp_path, monkeypatch):
    with pytest.raises(ValueError, match=r"\.gif or \.mp4"):
        res.animate(tmp_path / "grasp.avi")
    with pytest.raises(ValueError, match="frames"):
        res.animate(tmp_path / "grasp.gif", frames=0)
    from matplotlib import animation

    monkeypatch.setattr(animation.FFMpegWriter, "isAvailable", classmethod(lambda cls: False))
    with pytest.raises(RuntimeError, match="ffmpeg"):
        res.animate(tmp_path / "grasp.mp4")
    assert not (tmp_path / "grasp.mp4").exists()


def test_cli_run_animate(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(["run", "paper_case2", "--set", "sim.t_end=0.5", "-q", "--animate", "g.gif"]) == 0
    assert (tmp_path / "g.gif").stat().st_size > 1000
    assert "wrote g.gif" in capsys.readouterr().out
    # a wrong name is an error line before the run, exit 2
    assert main(["run", "paper_case2", "--animate", "g.avi"]) == 2
    assert "--animate g.avi" in capsys.readouterr().err
