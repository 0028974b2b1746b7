"""A sweep's labelled data (issue 14): per-axis swept values as one float column per axis
(in the DataFrame, CSV, Parquet and a resumed ``out=`` file), selection of metrics and
fields by name and axis without a regex, and ``SweepResult.to_xarray()`` over
``(grid..., run, axis)`` with its netCDF round trip."""

from __future__ import annotations

import importlib.util
import warnings

import numpy as np
import pytest

pd = pytest.importorskip("pandas")

import gripcore  # noqa: E402
from gripcore import AXES  # noqa: E402
from gripcore.config import Config  # noqa: E402
from gripcore.study import SweepResult  # noqa: E402

pytestmark = pytest.mark.filterwarnings("ignore::gripcore.GripcoreWarning")

CSV_EXACT = {} if int(pd.__version__.split(".")[0]) >= 3 else {"float_precision": "round_trip"}
PTS = [0.03, 0.031, 0.04, 0.01, 0.012, 0.04]
KS = [300.0, 310.0, 320.0, 330.0, 340.0, 350.0]
PER_AXIS_GRID = {"controller.Kv": [10.0, 20.0], "contact.points": [0.03, PTS]}


def _base():
    return gripcore.presets.paper_case2("pd").replace("sim.t_end", 0.05)


def _sweep(*args, **kwargs) -> SweepResult:
    kwargs.setdefault("progress", False)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", gripcore.GripcoreWarning)
        return gripcore.sweep(*args, **kwargs)


@pytest.fixture(scope="module")
def axis_sweep():
    return _sweep(_base(), PER_AXIS_GRID, runs=2, seed=3)


POINTS_COLS = [f"contact.points_{a}" for a in AXES]


# ---------------------------------------------------------------- per-axis columns


def test_per_axis_swept_value_is_one_float_column_per_axis(axis_sweep):
    df = axis_sweep.metrics
    assert list(df.columns[:9]) == ["point", "controller.Kv", *POINTS_COLS, "run"]
    assert "contact.points" not in df.columns
    for c in POINTS_COLS:
        assert df[c].dtype == np.float64
    # point order: Kv slowest; the scalar 0.03 broadcast to the six axes
    want = [[0.03] * 6] * 2 + [PTS] * 2
    np.testing.assert_array_equal(df[POINTS_COLS].to_numpy(), np.array(want * 2))
    assert df["controller.Kv"].tolist() == [10.0] * 4 + [20.0] * 4  # a scalar: one column
    assert axis_sweep.config(3).contact.points == tuple(PTS)
    # the swept columns are not metrics, and the summary keeps them per axis
    assert not set(POINTS_COLS) & set(axis_sweep.metric_names())
    s = axis_sweep.summary()
    assert list(s.columns[:8]) == ["point", "controller.Kv", *POINTS_COLS]
    np.testing.assert_array_equal(s["contact.points_y2"].to_numpy(), [0.03, 0.01, 0.03, 0.01])


def test_per_axis_columns_read_back_from_csv_and_parquet_as_numbers(axis_sweep, tmp_path):
    df = axis_sweep.metrics
    back = pd.read_csv(axis_sweep.to_csv(tmp_path / "s.csv"), **CSV_EXACT)
    assert list(back.columns) == list(df.columns)
    for c in ("controller.Kv", *POINTS_COLS):
        assert back[c].dtype == np.float64, c  # numbers, not "[0.03, ...]" strings
        np.testing.assert_array_equal(back[c].to_numpy(), df[c].to_numpy())
    pytest.importorskip("pyarrow")
    pd.testing.assert_frame_equal(pd.read_parquet(axis_sweep.to_parquet(tmp_path / "s.pq")), df)


def test_resume_from_a_csv_with_per_axis_columns(tmp_path, monkeypatch):
    from gripcore.study import executors

    grid = {"contact.ks": [300.0, KS], "controller.Kv": [10.0, 20.0]}
    full = _sweep(_base(), grid, runs=2, seed=5, batch_size=2)
    real, calls = executors.run_configs, []

    def interrupted(*a, **k):
        calls.append(1)
        if len(calls) == 3:
            raise KeyboardInterrupt
        return real(*a, **k)

    monkeypatch.setattr(executors, "run_configs", interrupted)
    out = tmp_path / "rows.csv"
    with pytest.raises(KeyboardInterrupt) as info:
        _sweep(_base(), grid, runs=2, seed=5, batch_size=2, out=out)
    monkeypatch.undo()
    if importlib.util.find_spec("xarray") is not None:  # the rows not run are NaN there
        ds = info.value.sweep_result.to_xarray()
        assert ds["rms_tracking_error"].dims == ("contact.ks_index", "controller.Kv", "run")
        done = ds["rms_tracking_error"].values
        np.testing.assert_array_equal(done[0], full.metrics["rms_tracking_error"].to_numpy()[:4]
                                      .reshape(2, 2))
        assert np.isnan(done[1]).all() and np.isnan(ds["diverged"].values[1]).all()
        assert ds["diverged"].values[0].tolist() == [[0.0, 0.0], [0.0, 0.0]]
        np.testing.assert_array_equal(ds["seed"].values.reshape(-1), full.metrics["seed"])
    on_disk = pd.read_csv(out, **CSV_EXACT)
    assert len(on_disk) == 4 and on_disk["contact.ks_y3"].dtype == np.float64
    resumed = _sweep(_base(), grid, runs=2, seed=5, batch_size=2, out=out, resume=True)
    assert list(resumed.metrics.columns) == list(full.metrics.columns)
    ks_cols = [f"contact.ks_{a}" for a in AXES]
    for c in ("point", "run", "seed", "controller.Kv", *ks_cols, "rms_tracking_error",
              "final_force_error_x2"):
        np.testing.assert_array_equal(resumed.metrics[c].to_numpy(), full.metrics[c].to_numpy(),
                                      err_msg=c)
    np.testing.assert_array_equal(resumed.field("contact.ks").to_numpy()[4:6], [KS, KS])
    final = pd.read_csv(out, **CSV_EXACT)
    np.testing.assert_array_equal(final[ks_cols].to_numpy(), full.metrics[ks_cols].to_numpy())
    for i in range(len(full)):  # every row's config rebuilt from the rows is the run's
        assert resumed.config(i) == full.config(i)


def test_a_scalar_valued_per_axis_field_stays_one_column():
    sw = _sweep(_base(), {"contact.ks": [300.0, 400.0]})
    assert "contact.ks" in sw.metrics.columns and "contact.ks_x1" not in sw.metrics.columns
    assert sw.metrics["contact.ks"].tolist() == [300.0, 400.0]
    assert sw.field("contact.ks", axis="y3").tolist() == [300.0, 400.0]


# ---------------------------------------------------------------- selection by name


def test_metric_selection_by_name_and_axis(axis_sweep):
    df = axis_sweep.metrics
    s = axis_sweep.metric("settling_time")
    assert s.name == "settling_time"
    np.testing.assert_array_equal(s.to_numpy(), df["settling_time"].to_numpy())
    one = axis_sweep.metric("final_force_error", axis="y2")
    assert one.name == "final_force_error_y2"
    np.testing.assert_array_equal(one.to_numpy(), df["final_force_error_y2"].to_numpy())
    block = axis_sweep.metric("contact_time")
    assert list(block.columns) == list(AXES)
    np.testing.assert_array_equal(block["x3"].to_numpy(), df["contact_time_x3"].to_numpy())
    am = axis_sweep.axis_metrics("x2")
    assert list(am.columns) == ["contact_time", "contact_made", "final_force_error",
                                "force_overshoot"]
    np.testing.assert_array_equal(am["force_overshoot"].to_numpy(),
                                  df["force_overshoot_x2"].to_numpy())
    with pytest.raises(KeyError, match="settling_time"):
        axis_sweep.metric("settling")
    with pytest.raises(ValueError, match="scalar metric"):
        axis_sweep.metric("settling_time", axis="x1")
    with pytest.raises(ValueError, match="unknown axis"):
        axis_sweep.metric("contact_time", axis="z1")


def test_field_selection_by_name_and_axis(axis_sweep):
    df = axis_sweep.metrics
    pts = axis_sweep.field("contact.points")
    assert list(pts.columns) == list(AXES)
    np.testing.assert_array_equal(pts.to_numpy(), df[POINTS_COLS].to_numpy())
    y1 = axis_sweep.field("contact.points", axis="y1")
    assert y1.tolist() == [0.03, 0.03, 0.031, 0.031] * 2
    assert axis_sweep.field("controller.Kv").tolist() == df["controller.Kv"].tolist()
    with pytest.raises(KeyError, match="not swept"):
        axis_sweep.field("controller.Lambda")


# ---------------------------------------------------------------- xarray


def test_sweep_to_xarray_dims_coords_values_and_attrs(axis_sweep):
    pytest.importorskip("xarray")
    sw, df = axis_sweep, axis_sweep.metrics
    ds = sw.to_xarray()
    assert ds["final_force_error"].dims == ("controller.Kv", "contact.points_index", "run", "axis")
    assert ds["settling_time"].dims == ("controller.Kv", "contact.points_index", "run")
    assert ds["controller.Kv"].values.tolist() == [10.0, 20.0]
    assert ds["contact.points"].dims == ("contact.points_index", "axis")
    np.testing.assert_array_equal(ds["contact.points"].values, [[0.03] * 6, PTS])
    assert ds["run"].values.tolist() == [0, 1] and tuple(ds["axis"].values) == AXES
    # every row's values in its cell: point p, run r -> (Kv index, points index, r)
    for _, row in df.iterrows():
        p, r = int(row["point"]), int(row["run"])
        cell = {"controller.Kv": p // 2, "contact.points_index": p % 2, "run": r}
        assert int(ds["point"].isel({k: v for k, v in cell.items() if k != "run"})) == p
        assert int(ds["seed"].isel(cell)) == int(row["seed"])
        assert float(ds["rms_tracking_error"].isel(cell)) == row["rms_tracking_error"]
        for a in AXES:
            assert float(ds["final_force_error"].isel(cell).sel(axis=a)) == row[f"final_force_error_{a}"]
            assert bool(ds["contact_made"].isel(cell).sel(axis=a)) == bool(row[f"contact_made_{a}"])
    sel = ds["rms_tracking_error"].sel({"controller.Kv": 20.0}).isel(run=1)
    np.testing.assert_array_equal(sel.values, df["rms_tracking_error"].to_numpy()[[5, 7]])
    assert ds["contact_made"].dtype == bool and ds["seed"].dtype == np.uint64
    assert ds["settling_time"].attrs["units"] == "s"
    assert ds["final_force_error"].attrs["units"] == "N"
    assert ds["rms_tracking_error"].attrs["units"] == "m"
    assert ds["diverged_t"].attrs["units"] == "s"
    assert ds.attrs["fields"] == "controller.Kv, contact.points" and ds.attrs["runs"] == 2
    assert ds.attrs["seed"] == "3" and ds.attrs["controller"] == "pd"
    assert Config.from_toml_str(ds.attrs["config"]) == sw.points[0]
    for p in range(4):
        toml = ds["config"].isel({"controller.Kv": p // 2, "contact.points_index": p % 2}).item()
        assert Config.from_toml_str(toml) == sw.points[p]


def test_sweep_to_xarray_diverged_runs_and_configs_points():
    pytest.importorskip("xarray")
    grid = {"controller.Kv": [10.0, 30.0], "gripper.mass_formula": ["reflected", "as-printed"]}
    sw = _sweep(_base(), grid)  # runs=None: one run per point, its own seed
    ds = sw.to_xarray()
    assert ds["diverged"].dims == ("controller.Kv", "gripper.mass_formula", "run")
    assert ds["diverged"].values[:, :, 0].tolist() == [[False, True], [False, True]]
    d = ds.isel(run=0).sel({"controller.Kv": 30.0, "gripper.mass_formula": "as-printed"})
    row = sw.metrics.iloc[3]
    assert float(d["diverged_t"]) == row["diverged_t"] and str(d["diverged_axis"].values) == row["diverged_axis"]
    assert np.isnan(float(d["rms_tracking_error"]))
    # a boolean metric with diverged runs: 1.0 / 0.0 with NaN
    made = ds["contact_made"].isel(run=0).sel({"gripper.mass_formula": "as-printed"})
    assert made.dtype == np.float64 and np.isnan(made.values).all()
    ok = ds["contact_made"].isel(run=0).sel({"gripper.mass_formula": "reflected"}).values
    np.testing.assert_array_equal(ok[0], sw.metrics.iloc[0][[f"contact_made_{a}" for a in AXES]]
                                  .to_numpy(dtype=float))
    assert str(ds["diverged_axis"].isel(run=0).values[0, 0]) == ""
    assert ds["seed"].values[:, :, 0].tolist() == [[0, 0], [0, 0]]  # the config's own sim.seed
    assert ds.attrs["runs"] == 0 and ds.attrs["controller"] == "pd"
    # configs=: the points are one dimension, the fields coordinates over it
    sw2 = _sweep(_base(), configs=[{"controller.Kv": 10.0}, {"contact.ks": KS}])
    ds2 = sw2.to_xarray()
    assert ds2["rms_tracking_error"].dims == ("point", "run")
    assert ds2["controller.Kv"].values.tolist() == [10.0, 20.0]
    np.testing.assert_array_equal(ds2["contact.ks"].values[1], KS)
    assert ds2["contact.ks"].dims == ("point", "axis")


def test_sweep_to_xarray_of_an_empty_grid_is_runs_by_axis():
    pytest.importorskip("xarray")
    sw = _sweep(_base(), None, runs=3, seed=1)
    ds = sw.to_xarray()
    assert ds["final_force_error"].dims == ("run", "axis")
    np.testing.assert_array_equal(ds["seed"].values, sw.metrics["seed"].to_numpy())
    np.testing.assert_array_equal(ds["final_force_error"].values,
                                  sw.metric("final_force_error").to_numpy())


def test_sweep_to_xarray_netcdf_round_trip(axis_sweep, tmp_path):
    xr = pytest.importorskip("xarray")
    pytest.importorskip("h5netcdf")  # the xarray extra's engine
    ds = axis_sweep.to_xarray()
    path = tmp_path / "sweep.nc"
    ds.to_netcdf(path, engine="h5netcdf")
    with xr.open_dataset(path, engine="h5netcdf") as back:
        back = back.load()
    xr.testing.assert_identical(back, ds)  # values, dims, coordinates and every attribute
    assert back["seed"].dtype == np.uint64 and back["contact_made"].dtype == bool
    assert back.attrs == ds.attrs and back["settling_time"].attrs["units"] == "s"
    assert Config.from_toml_str(back.attrs["config"]) == axis_sweep.points[0]


def test_sweep_to_xarray_without_xarray_names_the_extra(axis_sweep, monkeypatch):
    import sys

    monkeypatch.setitem(sys.modules, "xarray", None)
    with pytest.raises(ImportError, match=r"gripcore\[xarray\]"):
        axis_sweep.to_xarray()


# ---------------------------------------------------------------- the command line


def test_cli_sweep_per_axis_values_in_json_csv_and_the_table(capsys):
    import csv
    import io
    import json

    from gripcore.cli import main

    args = ["sweep", "paper_case2", "--controller", "pd", "--set", "sim.t_end=0.05",
            "--grid", "contact.ks=300,[300,310,320,330,340,350]", "-q"]
    assert main([*args, "--format", "json"]) == 0
    rows = json.loads(capsys.readouterr().out)["rows"]
    assert rows[0]["contact.ks"] == {a: 300.0 for a in AXES}
    assert rows[1]["contact.ks"] == dict(zip(AXES, KS))
    assert "contact.ks_x1" not in rows[1] and set(rows[1]["final_force_error"]) == set(AXES)
    assert main([*args, "--format", "csv"]) == 0
    table = list(csv.DictReader(io.StringIO(capsys.readouterr().out)))
    assert [float(table[1][f"contact.ks_{a}"]) for a in AXES] == KS
    assert "contact.ks" not in table[1]
    assert main([*args, "--metrics", "rms_tracking_error"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[1].split()[:2] == ["contact.ks", "diverged"]
    assert lines[4].split()[0] == "[300,310,320,330,340,350]"


def test_a_swept_matrix_is_one_column_per_entry():
    from gripcore.cli.sweep import _rows

    base = gripcore.Config().replace_many({"controller.kind": "critic", "sim.t_end": 0.02})
    b = np.array(base.controller.B)
    b2 = b.copy()
    b2[1, 7] = 0.5
    sw = _sweep(base, {"controller.B": [b.tolist(), b2.tolist()]})
    cols = [c for c in sw.metrics.columns if c.startswith("controller.B")]
    assert cols[:2] == ["controller.B_x1_0", "controller.B_x1_1"] and len(cols) == 6 * 24
    assert cols[24 + 7] == "controller.B_y1_7"
    assert sw.metrics["controller.B_y1_7"].tolist() == [0.0, 0.5]
    np.testing.assert_array_equal(sw.field("controller.B", axis="y1").to_numpy()[1], b2[1])
    assert _rows(sw)[1]["controller.B"]["y1"] == b2[1].tolist()
    assert sw.config(1).controller.B == tuple(map(tuple, b2))
    pytest.importorskip("xarray")
    with pytest.raises(ValueError, match="matrix"):
        sw.to_xarray()
