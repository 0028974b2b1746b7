"""The library's pictures: every time plot keeps all six axes visible (a panel per finger,
x solid, y dashed, a note on the axes that coincide), one way in per plot kind, figures
that a Jupyter kernel shows as PNG without pyplot, and the MuJoCo plot's choice of axes."""

from __future__ import annotations

import importlib.util
import sys

import numpy as np
import pytest

import gripcore
from gripcore._plot_base import identical_axes_note
from conftest import run_quiet

pytest.importorskip("matplotlib")

TIME_KINDS = {
    "errors": lambda r: (r.q - r.q_des) * 1e3,
    "forces": lambda r: r.force,
    "force_errors": lambda r: r.force_des - r.force,
}


@pytest.fixture(autouse=True)
def _close_pyplot_figures():
    """Figures made while pyplot is imported (by another test file) are pyplot's: close
    the ones these tests made, so that no figure is left open for the tests after."""
    yield
    if "matplotlib.pyplot" in sys.modules:
        sys.modules["matplotlib.pyplot"].close("all")


@pytest.fixture(scope="module")
def res():
    return run_quiet(gripcore.presets.paper_case2("pd"))


def _data_lines(a, n):
    return [ln for ln in a.lines if len(ln.get_xdata()) == n and ln.get_linestyle() in ("-", "--")]


@pytest.mark.parametrize("kind", sorted(TIME_KINDS))
def test_every_axis_has_its_own_visible_line(res, kind):
    fig = res.plot(kind)
    values = TIME_KINDS[kind](res)
    axs = fig.axes
    assert len(axs) == 3
    seen = []
    for i, a in enumerate(axs):
        lines = _data_lines(a, len(res))
        assert [ln.get_linestyle() for ln in lines] == ["-", "--"], kind
        for j, ln in enumerate(lines):
            np.testing.assert_array_equal(ln.get_ydata(), values[:, 2 * i + j])
            seen.append(ln.get_label().split()[-1])
        assert a.get_title() == f"finger {i + 1}"
    assert seen == list(gripcore.AXES)  # all six, each once
    # the symmetric preset: the note under the panels names the coinciding pairs
    note = fig.get_supxlabel() if hasattr(fig, "get_supxlabel") else fig._supxlabel.get_text()
    assert "x1 = y1" in note and "x2 = y3" in note, note


def test_the_note_of_coinciding_axes():
    t = np.linspace(0.0, 1.0, 11)
    v = np.column_stack([t, t, 2 * t, 3 * t, 3 * t, 2 * t])
    assert identical_axes_note(v).endswith(
        "identical curves (symmetric geometry): x1 = y1, x2 = y3, y2 = x3; "
        "each is drawn in its own finger's panel")
    assert identical_axes_note(np.column_stack([t * k for k in range(1, 7)])).endswith(
        "every axis differs")


def test_plot_kinds_have_one_way_in(res):
    """``res.plot(kind)`` is the way; the old spellings warn and draw the same lines."""
    fig = res.plot("errors")
    with pytest.warns(DeprecationWarning):
        old = res.plot_errors()
    with pytest.warns(DeprecationWarning):
        older = gripcore.plot.plot_errors(res)
    for f in (old, older):
        np.testing.assert_array_equal(f.axes[1].lines[0].get_ydata(), fig.axes[1].lines[0].get_ydata())
    assert not [n for n in gripcore.plot.__all__ if n.startswith("plot_")]
    with pytest.raises(AttributeError):
        res.plot_nothing  # noqa: B018
    with pytest.raises(AttributeError):
        gripcore.plot.plot_nothing  # noqa: B018


def test_result_html_draws_the_three_finger_panels(res):
    html = res._repr_html_()
    assert "data:image/png;base64," in html


@pytest.mark.skipif(importlib.util.find_spec("nbclient") is None
                    or importlib.util.find_spec("ipykernel") is None,
                    reason="needs nbclient and ipykernel (the test and docs extras)")
def test_a_plot_shows_as_a_png_in_jupyter_without_pyplot():
    import nbformat
    from nbclient import NotebookClient

    nb = nbformat.v4.new_notebook()
    nb.cells = [
        nbformat.v4.new_code_cell(
            "import warnings, sys, gripcore\n"
            "warnings.simplefilter('ignore')\n"
            "res = gripcore.simulate(gripcore.presets.paper_case2('pd').replace('sim.t_end', 0.5))\n"
            "res.plot('forces')"),
        nbformat.v4.new_code_cell("print('matplotlib.pyplot' in sys.modules)"),
    ]
    NotebookClient(nb, timeout=120, kernel_name="python3").execute()
    shown = nb.cells[0].outputs
    assert any("image/png" in o.get("data", {}) for o in shown), shown
    png = next(o["data"]["image/png"] for o in shown if "image/png" in o.get("data", {}))
    assert len(png) > 1000  # a real picture (base64 PNG)
    assert nb.cells[1].outputs[0]["text"].strip() == "False"  # pyplot was never imported


def test_the_mujoco_plot_names_the_axes_it_leaves_out():
    from gripcore.cli.mujoco import distinct_axes

    t = np.linspace(0.0, 1.0, 5)[:, None]
    sym = np.hstack([t, t, 2 * t, 3 * t, 3 * t, 2 * t])
    keep, why = distinct_axes(sym)
    assert keep == [0, 2, 3]
    assert "y1 = x1" in why and "x3 = y2" in why and "y3 = x2" in why
    keep, why = distinct_axes(np.hstack([t * k for k in range(1, 7)]))
    assert keep == list(range(6)) and "every axis differs" in why
