"""Notebook and labelled-data use (issue 14): progress bars through ``tqdm.auto``, the
HTML reprs of Config, Result and SweepResult, ``gripcore.AXES`` and selection by axis
name, ``to_pandas(units="attrs")``, ``to_xarray`` and the plots' backend, units and
labels."""

from __future__ import annotations

import base64
import importlib.util
import re
import sys
import warnings

import numpy as np
import pytest

import gripcore
from gripcore.config import Config
from gripcore.result import QUANTITIES
from conftest import run_quiet

HAS_MPL = importlib.util.find_spec("matplotlib") is not None


@pytest.fixture(scope="module")
def res():
    return run_quiet(gripcore.presets.paper_case2("critic").replace("sim.t_end", 1.0))


# ------------------------------------------------------------------ axes


def test_axes_at_top_level_and_select_by_name(res):
    assert gripcore.AXES == ("x1", "y1", "x2", "y2", "x3", "y3")
    assert "AXES" in gripcore.__all__
    assert gripcore.AXES is gripcore.result.AXES
    for i, name in enumerate(gripcore.AXES):
        cols = res.axis(name)
        assert set(QUANTITIES) <= set(cols)
        np.testing.assert_array_equal(cols["q"], res.q[:, i])
        np.testing.assert_array_equal(cols["force_des"], res.force_des[:, i])
        np.testing.assert_array_equal(cols["tau_nn"], res.tau_parts["nn"][:, i])
        np.testing.assert_array_equal(cols["error"], res.q[:, i] - res.q_des[:, i])
        np.testing.assert_array_equal(cols["force_error"], res.force_des[:, i] - res.force[:, i])
        m = res.axis_metrics(name)
        assert m["final_force_error"] == float(res.metrics["final_force_error"][i])
        assert isinstance(m["contact_made"], bool)
        assert m["contact_made"] == bool(res.metrics["contact_made"][i])
        assert "rms_tracking_error" not in m  # a scalar metric: not per axis
        assert set(m) == {k for k, v in res.metrics.items() if np.ndim(v) == 1}
    with pytest.raises(ValueError, match="x1, y1, x2, y2, x3, y3"):
        res.axis("z1")
    with pytest.raises(ValueError, match="unknown axis"):
        res.axis_metrics("X1")


# ------------------------------------------------------------------ pandas


def test_to_pandas_units_in_attrs(res):
    pytest.importorskip("pandas")
    df = res.to_pandas(units="attrs")
    assert df.index.name == "t"
    assert "q_x1" in df.columns and "q_x1 [m]" not in df.columns
    assert all("[" not in c for c in df.columns)
    np.testing.assert_array_equal(df["force_y2"].to_numpy(), res.force[:, 3])
    np.testing.assert_array_equal(df.index.to_numpy(), res.t)
    units = df.attrs["units"]
    assert units["t"] == "s" and units["q_x1"] == "m" and units["v_y3"] == "m/s"
    assert units["tau_pd_x2"] == "N" and units["weights_norm"] == ""
    assert set(units) == {"t", *df.columns}
    # the default is unchanged: units in the column names
    wide = res.to_pandas()
    assert wide.index.name == "t [s]" and "q_x1 [m]" in wide.columns
    np.testing.assert_array_equal(wide["q_x1 [m]"].to_numpy(), df["q_x1"].to_numpy())
    assert list(wide.columns) == [
        c if c == "weights_norm" else f"{c} [{units[c]}]" for c in df.columns
    ]
    long = res.to_pandas("long", units="attrs")
    assert "unit" not in long.columns
    assert long.attrs["units"]["force"] == "N" and long.attrs["units"]["t"] == "s"
    sel = long[(long.quantity == "q") & (long.axis == "y1")]
    np.testing.assert_array_equal(sel["value"].to_numpy(), res.q[:, 1])
    with pytest.raises(ValueError, match="units"):
        res.to_pandas(units="names")


# ------------------------------------------------------------------ xarray


def test_to_xarray_dims_units_and_config(res):
    pytest.importorskip("xarray")
    ds = res.to_xarray()
    assert ds["q"].dims == ("time", "axis")
    assert tuple(ds["axis"].values) == gripcore.AXES
    np.testing.assert_array_equal(ds["time"].values, res.t)
    assert ds["time"].attrs["units"] == "s"
    for key, unit in QUANTITIES.items():
        assert ds[key].attrs["units"] == unit
        assert ds[key].shape == (len(res), 6)
    np.testing.assert_array_equal(ds["q"].sel(axis="x2").values, res.q[:, 2])
    np.testing.assert_array_equal(ds["tau_robust"].values, res.tau_parts["robust"])
    np.testing.assert_array_equal(ds["weights_norm"].values, res.weights_norm)
    assert ds["weights_norm"].dims == ("time",)
    assert ds.attrs["controller"] == "critic"
    assert Config.from_toml_str(ds.attrs["config"]) == res.config


def test_to_xarray_netcdf_round_trip(res, tmp_path):
    xr = pytest.importorskip("xarray")
    pytest.importorskip("h5netcdf")  # the xarray and test extras install it
    engine = "h5netcdf"
    ds = res.to_xarray()
    path = tmp_path / "run.nc"
    ds.to_netcdf(path, engine=engine)
    with xr.open_dataset(path, engine=engine) as back:
        back = back.load()
    xr.testing.assert_identical(back, ds)  # values, coordinates and every attribute
    for key, unit in QUANTITIES.items():
        np.testing.assert_array_equal(back[key].values, res._arrays()[key], err_msg=key)
        assert back[key].attrs["units"] == unit
    np.testing.assert_array_equal(back["q"].values, res.q)
    np.testing.assert_array_equal(back["weights_norm"].values, res.weights_norm)
    np.testing.assert_array_equal(back["time"].values, res.t)
    assert back["time"].attrs["units"] == "s"
    assert tuple(str(a) for a in back["axis"].values) == gripcore.AXES
    prov = {k: back.attrs[k] for k in ("gripcore_version", "config_sha256", "created")}
    assert back.attrs == {"controller": "critic", "mode": str(res.config.sim.mode),
                          "config": res.config.to_toml(), **prov}
    assert prov["config_sha256"] == gripcore.provenance.fingerprint(res.config)
    assert Config.from_toml_str(back.attrs["config"]) == res.config


def test_to_xarray_without_xarray_names_the_extra(res, monkeypatch):
    monkeypatch.setitem(sys.modules, "xarray", None)
    with pytest.raises(ImportError, match=r"gripcore\[xarray\]"):
        res.to_xarray()


# ------------------------------------------------------------------ reprs


def test_config_repr_always_names_the_controller():
    assert repr(Config()) == "Config(controller.kind='pd')"
    cfg = gripcore.presets.paper_case2("critic")
    assert repr(cfg).startswith("Config(controller.kind='critic'")
    assert repr(cfg).count("controller.kind") == 1
    cfg2 = Config().replace("controller.Kv", 33.0)
    assert repr(cfg2) == "Config(controller.kind='pd', controller.Kv=33.0)"


def test_config_html_sections_units_and_changes():
    from gripcore.config._schema import FIELDS, SCHEMA

    cfg = Config().replace_many({"controller.Kv": 33.0, "sim.dt": 2e-4})
    page = cfg._repr_html_()
    assert "controller <code>pd</code>" in page
    assert "2 fields changed" in page
    for section in FIELDS:
        assert f"<b>[{section}]</b>" in page
    changed = re.findall(r"<tr class='changed'[^>]*><td[^>]*>([^<]+)</td><td[^>]*>([^<]+)</td>", page)
    assert sorted(changed) == [("Kv", "33"), ("dt", "0.0002")]
    # every field is a row, with its unit and description from the core's schema
    assert page.count("<tr><td") + page.count("<tr class='changed'") == len(SCHEMA)
    dt = next(e for e in SCHEMA if e["path"] == "sim.dt")
    assert dt["unit"] and f"<td>{dt['unit']}</td>" in page
    assert dt["description"].split()[0] in page
    assert Config()._repr_html_().count("class='changed'") == 0
    critic = gripcore.presets.paper_case2("critic")._repr_html_()
    assert "controller <code>critic</code>" in critic


def test_result_html_metrics_table_and_figure(res):
    page = res._repr_html_()
    assert "controller critic" in page and "101 samples" in page
    for name in gripcore.AXES:
        assert f"<th>{name}</th>" in page
    row = re.search(r"<th[^>]*>final_force_error</th>((?:<td>[^<]*</td>){6})</tr>", page)
    assert row is not None
    cells = re.findall(r"<td>([^<]*)</td>", row.group(1))
    expected = [f"{v:.4g}" for v in res.metrics["final_force_error"]]
    assert cells == expected
    scalar = re.search(r"<th[^>]*>rms_tracking_error</th><td>([^<]*)</td></tr>", page)
    assert scalar.group(1) == f"{res.metrics['rms_tracking_error']:.4g}"
    made = re.search(r"<th[^>]*>contact_made</th>((?:<td>[^<]*</td>){6})</tr>", page)
    assert re.findall(r"<td>([^<]*)</td>", made.group(1)) == [
        "yes" if v else "no" for v in res.metrics["contact_made"]
    ]
    img = re.search(r"src='data:image/png;base64,([^']+)'", page)
    if HAS_MPL:
        assert img is not None
        assert base64.b64decode(img.group(1))[:8] == b"\x89PNG\r\n\x1a\n"
    else:  # pragma: no cover
        assert img is None


def test_result_html_without_matplotlib_has_no_figure(res, monkeypatch):
    monkeypatch.setitem(sys.modules, "matplotlib.figure", None)
    page = res._repr_html_()
    assert "data:image/png" not in page and "rms_tracking_error" in page


def _sweep(**kwargs):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", gripcore.GripcoreWarning)
        return gripcore.sweep(
            gripcore.presets.paper_case2("pd").replace("sim.t_end", 0.2),
            {"controller.Kv": [10.0, 20.0]}, **kwargs,
        )


def test_sweep_html_is_its_table():
    pytest.importorskip("pandas")
    sw = _sweep(progress=False)
    page = sw._repr_html_()
    assert repr(sw).replace("<", "&lt;").replace(">", "&gt;") in page
    assert sw.metrics._repr_html_() in page
    assert "controller.Kv" in page and "<table" in page


# ------------------------------------------------------------------ progress


class _Recorder:
    made: list = []

    def __init__(self, *args, **kwargs):
        type(self).made.append(kwargs)
        self.n = 0

    def update(self, k):
        self.n += k

    def close(self):
        pass


def test_sweep_progress_uses_tqdm_auto(monkeypatch):
    pytest.importorskip("pandas")
    tqdm_auto = pytest.importorskip("tqdm.auto")
    _Recorder.made = []
    monkeypatch.setattr(tqdm_auto, "tqdm", _Recorder)
    _sweep()  # progress on by default
    assert len(_Recorder.made) == 1
    kw = _Recorder.made[0]
    assert kw["total"] == 2 and kw["unit"] == "run"
    assert kw["file"] is sys.stderr and kw["disable"] is None  # a terminal's bar
    _Recorder.made = []
    _sweep(progress=False)
    assert _Recorder.made == []


def test_sweep_progress_in_a_notebook_is_always_shown(monkeypatch):
    pytest.importorskip("pandas")
    tqdm_auto = pytest.importorskip("tqdm.auto")
    notebook = pytest.importorskip("tqdm.notebook")

    class NotebookBar(notebook.tqdm):  # what tqdm.auto is in a Jupyter kernel
        made: list = []

        def __init__(self, *args, **kwargs):
            NotebookBar.made.append(kwargs)
            self.count = 0

        def update(self, k=1):
            self.count += k

        def close(self):
            pass

        def __del__(self):
            pass

    monkeypatch.setattr(tqdm_auto, "tqdm", NotebookBar)
    sw = _sweep()
    assert len(sw) == 2 and len(NotebookBar.made) == 1
    kw = NotebookBar.made[0]
    assert kw["total"] == 2 and "disable" not in kw and "file" not in kw


# ------------------------------------------------------------------ plots


def _plt():
    pytest.importorskip("matplotlib")
    import matplotlib.pyplot as plt

    return plt


def test_torque_parts_each_on_their_own_scale(res):
    plt = _plt()
    fig = res.plot("torques")
    try:
        axs = fig.axes
        assert len(axs) == 15  # a row per term, a column per finger
        assert [axs[3 * r].get_ylabel() for r in range(5)] == [
            "torque tau [N]", "pd term tau_pd [N]", "nn term tau_nn [N]",
            "robust term tau_robust [N]", "force term tau_force [N]",
        ]
        parts = [res.tau] + [res.tau_parts[p] for p in ("pd", "nn", "robust", "force")]
        for r, values in enumerate(parts):
            row = axs[3 * r:3 * r + 3]
            for i, a in enumerate(row):  # finger i: its x axis solid, its y axis dashed
                data = [ln for ln in a.lines if len(ln.get_xdata()) == len(res)]
                assert [ln.get_linestyle() for ln in data] == ["-", "--"]
                np.testing.assert_array_equal(data[0].get_ydata(), values[:, 2 * i])
                np.testing.assert_array_equal(data[1].get_ydata(), values[:, 2 * i + 1])
            # each panel is scaled to its own term: its range covers its data, not more
            for i, a in enumerate(row):
                mine = values[:, 2 * i:2 * i + 2]
                lo, hi = a.get_ylim()
                span = np.nanmax(mine) - np.nanmin(mine)
                assert lo <= min(np.nanmin(mine), 0.0) and hi >= max(np.nanmax(mine), 0.0)
                assert (hi - lo <= max(1.5 * max(span, np.nanmax(np.abs(mine))), 1e-6)
                        or np.nanmax(np.abs(mine)) == 0)
        labels = [t.get_text() for t in axs[3].get_legend().get_texts()]
        assert labels == ["tau_pd x1", "tau_pd y1"]
        assert "robust" in axs[9].get_title() and "force" in axs[12].get_title()
    finally:
        plt.close(fig)
    fig, axs = plt.subplots(5, 3)
    assert res.plot("torques", ax=axs) is fig
    plt.close(fig)
    fig, axs = plt.subplots(5, 1)
    with pytest.raises(ValueError, match="15"):
        res.plot("torques", ax=axs)
    plt.close(fig)


def test_errors_and_paths_in_mm_with_named_quantities(res):
    plt = _plt()
    fig = res.plot("errors")
    try:
        a = fig.axes[0]
        assert len(fig.axes) == 3
        assert a.get_ylabel() == "tracking error q - q_des [mm]"
        assert a.get_xlabel() == "time t [s]"
        np.testing.assert_allclose(a.lines[0].get_ydata(), (res.q[:, 0] - res.q_des[:, 0]) * 1e3)
        assert [t.get_text() for t in a.get_legend().get_texts()] == ["error x1", "error y1"]
    finally:
        plt.close(fig)
    fig = res.plot("paths")
    try:
        a = fig.axes[0]
        assert a.get_xlabel() == "position x1 [mm]" and a.get_ylabel() == "position y1 [mm]"
        actual = next(ln for ln in a.lines if ln.get_label() == "position q")
        np.testing.assert_allclose(actual.get_xdata(), res.q[:, 0] * 1e3)
        np.testing.assert_allclose(actual.get_ydata(), res.q[:, 1] * 1e3)
    finally:
        plt.close(fig)
    fig = res.plot("forces")
    try:
        a = fig.axes[0]
        assert a.get_ylabel() == "contact force lambda [N]"
        assert [t.get_text() for t in a.get_legend().get_texts()][:2] == [
            "force lambda x1", "desired lambda_d x1"
        ]
    finally:
        plt.close(fig)


def test_compare_has_an_overall_title(res):
    plt = _plt()
    other = run_quiet(gripcore.presets.paper_case2("pd").replace("sim.t_end", 1.0))
    for quantity, words in (("error", "Tracking errors [mm]"), ("force", "Contact forces [N]"),
                            ("path", "Paths")):
        fig = gripcore.plot.compare([res, other], quantity=quantity)
        try:
            title = fig.get_suptitle() if hasattr(fig, "get_suptitle") else fig._suptitle.get_text()
            assert title.startswith(words) and title.endswith("critic vs pd"), title
        finally:
            plt.close(fig)
    fig = gripcore.plot.compare([res, other], labels=["a", "b"], title="mine")
    try:
        title = fig.get_suptitle() if hasattr(fig, "get_suptitle") else fig._suptitle.get_text()
        assert title == "mine"
        a = fig.axes[0]
        assert a.get_ylabel() == "tracking error q - q_des [mm]"
        np.testing.assert_allclose(a.lines[1].get_ydata(), (other.q[:, 0] - other.q_des[:, 0]) * 1e3)
        assert [t.get_text() for t in a.get_legend().get_texts()] == ["error (a)", "error (b)"]
    finally:
        plt.close(fig)
