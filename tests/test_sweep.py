"""gripcore.sweep (gripcore.study): grid order, exact agreement with gripcore.simulate, Monte Carlo seeds,
executors (local, process pool, Dask), divergence, export, and the ``sweep`` command."""

from __future__ import annotations

import concurrent.futures as cf
import importlib.util
import sys
import warnings

import numpy as np
import pytest

pd = pytest.importorskip("pandas")

import gripcore  # noqa: E402
from gripcore._axes import AXES  # noqa: E402
from gripcore.cli import main, parse_grid  # noqa: E402
from gripcore.study import RUN_COLUMNS, grid_points  # noqa: E402
from conftest import assert_results_identical, run_quiet  # noqa: E402

T_END = 1.0
# exact float parsing: the default in pandas 3 (where the option is deprecated), opt-in before
_CSV_EXACT = {} if int(pd.__version__.split(".")[0]) >= 3 else {"float_precision": "round_trip"}


def _base(controller="pd", **changes):
    cfg = gripcore.presets.paper_case2(controller).replace("sim.t_end", T_END)
    return cfg.replace_many(changes) if changes else cfg


def _sweep(*args, **kwargs):
    kwargs.setdefault("progress", False)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", gripcore.GripcoreWarning)
        return gripcore.sweep(*args, **kwargs)


def _diverges(cfg):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", gripcore.GripcoreWarning)
        with pytest.raises(gripcore.SimulationDiverged) as info:
            gripcore.simulate(cfg)
    return info.value


def _row_metrics(df, i, metrics):
    """Row i's metric columns regrouped as a Result.metrics-like dict."""
    row = df.iloc[i]
    out = {}
    for name, value in metrics.items():
        if np.ndim(value) == 1:
            out[name] = np.array([row[f"{name}_{ax}"] for ax in AXES], dtype=value.dtype)
        else:
            out[name] = row[name]
    return out


def _assert_row_equals_result(df, i, res):
    got = _row_metrics(df, i, res.metrics)
    assert not df["diverged"].iloc[i]
    for name, want in res.metrics.items():
        np.testing.assert_array_equal(got[name], want, err_msg=f"row {i} {name}")


GRID = {"controller.Kv": [10.0, 30.0], "controller.kind": ["pd", "critic"]}


@pytest.fixture(scope="module")
def grid_sweep():
    return _sweep(_base(), GRID, keep_results=True)


# ---------------------------------------------------------------------------- grid


def test_grid_points_order_last_key_fastest():
    pts = grid_points({"a.x": [1, 2], "b.y": ["p", "q", "r"]})
    assert pts == [
        {"a.x": 1, "b.y": "p"}, {"a.x": 1, "b.y": "q"}, {"a.x": 1, "b.y": "r"},
        {"a.x": 2, "b.y": "p"}, {"a.x": 2, "b.y": "q"}, {"a.x": 2, "b.y": "r"},
    ]
    assert grid_points({}) == [{}]


def test_2x2_grid_rows_equal_direct_simulate(grid_sweep):
    sw = grid_sweep
    df = sw.metrics
    assert len(df) == 4 and sw.fields == ("controller.Kv", "controller.kind")
    assert df["controller.Kv"].tolist() == [10.0, 10.0, 30.0, 30.0]
    assert df["controller.kind"].tolist() == ["pd", "critic", "pd", "critic"]
    assert df["point"].tolist() == [0, 1, 2, 3] and df["run"].tolist() == [0, 0, 0, 0]
    assert df["seed"].tolist() == [0, 0, 0, 0]  # runs=None: the config's own seed
    assert not df["diverged"].any() and sw.n_diverged == 0
    assert list(df.columns[:3]) == ["point", "controller.Kv", "controller.kind"]
    assert list(df.columns[3:3 + len(RUN_COLUMNS)]) == list(RUN_COLUMNS)
    base = _base()
    want = [(10.0, "pd"), (10.0, "critic"), (30.0, "pd"), (30.0, "critic")]
    for i, (kv, kind) in enumerate(want):
        cfg = base.replace_many({"controller.Kv": kv, "controller.kind": kind})
        assert sw.config(i) == cfg
        res = run_quiet(cfg)
        _assert_row_equals_result(df, i, res)
        assert_results_identical(sw.results[i], res)
    # every metric is a column; per-axis ones expanded to name_x1 ... name_y3
    res = sw.results[0]
    for name, value in res.metrics.items():
        cols = [f"{name}_{ax}" for ax in AXES] if np.ndim(value) == 1 else [name]
        assert set(cols) <= set(df.columns)
    assert df["contact_made_x1"].dtype == "boolean"
    assert df["rms_tracking_error"].dtype == np.float64
    # the four points do differ
    assert df["rms_tracking_error"].nunique() == 4


def test_configs_list_of_overrides_and_whole_configs():
    base = _base()
    other = gripcore.presets.paper_case1("pid").replace("sim.t_end", T_END)
    sw = _sweep(base, configs=[{"controller.Kv": 15.0}, {"controller.Kv": 25.0, "sim.dt": 5e-4},
                               other])
    assert len(sw) == 3
    assert sw.points == [base.replace("controller.Kv", 15.0),
                         base.replace_many({"controller.Kv": 25.0, "sim.dt": 5e-4}), other]
    assert {"controller.Kv", "sim.dt", "controller.kind", "force.gate"} <= set(sw.fields)
    assert sw.metrics["sim.dt"].tolist() == [1e-3, 5e-4, 1e-3]
    for i, cfg in enumerate(sw.points):
        _assert_row_equals_result(sw.metrics, i, run_quiet(cfg))


def test_bad_grid_values_raise_naming_the_field():
    with pytest.raises(gripcore.ConfigError, match="did you mean 'controller.Kv'"):
        _sweep(_base(), {"controller.Kvv": [1.0]})
    with pytest.raises(gripcore.ConfigError, match=r"sim\.dt=-1\.0.*sim\.dt must be > 0"):
        _sweep(_base(), {"sim.dt": [1e-3, -1.0]})
    with pytest.raises(gripcore.ConfigError, match="list of values"):
        _sweep(_base(), {"controller.kind": "pd"})
    with pytest.raises(ValueError, match="either grid= or configs="):
        _sweep(_base(), {"controller.Kv": [1.0]}, configs=[{"controller.Kv": 2.0}])
    with pytest.raises(ValueError, match="runs"):
        _sweep(_base(), runs=0)
    with pytest.raises(ValueError, match="sim.seed"):
        _sweep(_base(), {"sim.seed": [1, 2]}, runs=2, seed=0)


# ---------------------------------------------------------------------------- Monte Carlo

NOISY = {"noise.position": 1e-5}


def test_monte_carlo_runs_differ_and_reproduce():
    base = _base(**NOISY)
    grid = {"controller.Kv": [10.0, 30.0]}
    a = _sweep(base, grid, runs=3, seed=42)
    df = a.metrics
    assert len(df) == 6 and df["run"].tolist() == [0, 1, 2, 0, 1, 2]
    assert df["controller.Kv"].tolist() == [10.0] * 3 + [30.0] * 3
    # the documented seeds: SeedSequence(seed).spawn(runs)[k], the same at every point
    want = [int(c.generate_state(1, dtype=np.uint64)[0])
            for c in np.random.SeedSequence(42).spawn(3)]
    assert df["seed"].tolist() == want * 2 and df["seed"].dtype == np.uint64
    # noise: each run differs
    for p in (0, 1):
        block = df[df["point"] == p]
        assert block["rms_nn_error"].nunique() == 3
        assert block["rms_tracking_error"].nunique() == 3
    # each row is exactly a direct run of its config (with its seed)
    for i in (0, 4):
        cfg = a.config(i)
        assert cfg.sim.seed == want[i % 3] and cfg.controller.Kv == df["controller.Kv"][i]
        _assert_row_equals_result(df, i, run_quiet(cfg))
    # same seed -> identical DataFrame; another seed -> other seeds and metrics
    b = _sweep(base, grid, runs=3, seed=42)
    pd.testing.assert_frame_equal(a.metrics, b.metrics)
    c = _sweep(base, grid, runs=3, seed=43)
    assert set(c.metrics["seed"]).isdisjoint(set(df["seed"]))
    assert not np.array_equal(c.metrics["rms_nn_error"], df["rms_nn_error"])
    # seed=None draws fresh entropy, kept so the sweep can be redone
    d = _sweep(base, grid, runs=3)
    e = _sweep(base, grid, runs=3, seed=d.seed)
    pd.testing.assert_frame_equal(d.metrics, e.metrics)
    # the summary averages over the runs
    s = a.summary()
    assert s["runs"].tolist() == [3, 3] and s["diverged"].tolist() == [0, 0]
    assert s["rms_nn_error"].tolist() == pytest.approx(
        df.groupby("point")["rms_nn_error"].mean().tolist(), rel=1e-15)


# ---------------------------------------------------------------------------- divergence

DIV_GRID = {
    "controller.Kv": [10.0, 30.0],
    "gripper.mass_formula": ["reflected", "as-printed"],  # as-printed with dt 1e-3 diverges
}


@pytest.fixture(scope="module")
def div_sweep():
    return _sweep(_base(), DIV_GRID, keep_results=True)


def test_diverged_run_is_a_row_and_the_others_run(div_sweep):
    df = div_sweep.metrics
    assert df["diverged"].tolist() == [False, True, False, True]
    assert div_sweep.n_diverged == 2
    base = _base()
    for i in (1, 3):
        cfg = base.replace_many({"controller.Kv": df["controller.Kv"][i],
                                 "gripper.mass_formula": "as-printed"})
        e = _diverges(cfg)
        assert df["diverged_t"][i] == e.t
        assert df["diverged_axis"][i] == AXES[e.axis]
        assert df["diverged_quantity"][i] == e.quantity
        assert np.isnan(df["rms_tracking_error"][i])
        assert df["contact_made_x1"].isna()[i]
        partial = div_sweep.results[i]  # the partial result is kept
        assert partial.divergence is not None and partial.divergence["t"] == e.t
    for i in (0, 2):
        assert np.isnan(df["diverged_t"][i]) and pd.isna(df["diverged_axis"][i])
        cfg = base.replace("controller.Kv", df["controller.Kv"][i])
        _assert_row_equals_result(df, i, run_quiet(cfg))
    s = div_sweep.summary()
    assert s["diverged"].tolist() == [0, 1, 0, 1]
    assert np.isnan(s["rms_tracking_error"][1]) and np.isfinite(s["rms_tracking_error"][0])


# ---------------------------------------------------------------------------- executors


def _executor_case():
    """A small grid with noise, runs and a diverging point."""
    return dict(base=_base(**NOISY),
                grid={"controller.kind": ["pd", "critic"],
                      "gripper.mass_formula": ["reflected", "as-printed"]},
                runs=2, seed=7)


@pytest.fixture(scope="module")
def local_executor_sweep():
    c = _executor_case()
    return _sweep(c["base"], c["grid"], runs=c["runs"], seed=c["seed"], batch_size=3)


def test_process_pool_equals_local(local_executor_sweep):
    c = _executor_case()
    with cf.ProcessPoolExecutor(2) as ex:
        sw = _sweep(c["base"], c["grid"], runs=c["runs"], seed=c["seed"], executor=ex,
                    batch_size=3, keep_results=True)
    assert len(sw) == 8 and sw.n_diverged == 4
    pd.testing.assert_frame_equal(sw.metrics, local_executor_sweep.metrics)
    assert_results_identical(sw.results[0], run_quiet(sw.config(0)))
    assert sw.results[1].config == sw.config(1)


@pytest.mark.skipif(importlib.util.find_spec("distributed") is None,
                    reason="needs dask.distributed (pip install 'gripcore[dask]')")
def test_dask_local_cluster_equals_local(local_executor_sweep):
    import logging

    from distributed import Client, LocalCluster

    c = _executor_case()
    logging.getLogger("distributed").setLevel(logging.ERROR)
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster, Client(cluster) as client:
        sw = _sweep(c["base"], c["grid"], runs=c["runs"], seed=c["seed"],
                    executor=client.get_executor())
    pd.testing.assert_frame_equal(sw.metrics, local_executor_sweep.metrics)


# ---------------------------------------------------------------------------- export


def test_to_parquet_and_csv_round_trip(div_sweep, tmp_path):
    df = div_sweep.metrics
    path = div_sweep.to_parquet(tmp_path / "s.parquet")
    pd.testing.assert_frame_equal(pd.read_parquet(path), df)
    csv = div_sweep.to_csv(tmp_path / "s.csv")
    back = pd.read_csv(csv, **_CSV_EXACT)
    assert list(back.columns) == list(df.columns) and len(back) == 4
    np.testing.assert_array_equal(back["rms_tracking_error"], df["rms_tracking_error"])
    assert back["diverged"].tolist() == df["diverged"].tolist()
    assert back["gripper.mass_formula"].tolist() == df["gripper.mass_formula"].tolist()


def test_per_axis_grid_value_round_trips(tmp_path):
    pts = [0.03, 0.031, 0.04, 0.01, 0.012, 0.04]
    sw = _sweep(_base(), {"contact.points": [0.03, pts]})
    cols = [f"contact.points_{a}" for a in AXES]  # one float column per axis
    assert sw.metrics[cols].to_numpy().tolist() == [[0.03] * 6, pts]
    assert sw.config(1).contact.points == tuple(pts)
    back = pd.read_parquet(sw.to_parquet(tmp_path / "p.parquet"))
    pd.testing.assert_frame_equal(back, sw.metrics)


def test_result_to_pandas_has_units_and_save_load_round_trips(grid_sweep, tmp_path):
    res = grid_sweep.results[1]
    wide = res.to_pandas()
    assert wide.index.name == "t [s]"
    assert {"q_x1 [m]", "v_y3 [m/s]", "force_x2 [N]", "tau_y1 [N]"} <= set(wide.columns)
    np.testing.assert_array_equal(wide["q_x1 [m]"], res.q[:, 0])
    assert_results_identical(gripcore.load(res.save(tmp_path / "r.npz")), res)


def test_missing_pandas_and_distributed_name_the_extras(monkeypatch):
    monkeypatch.setitem(sys.modules, "distributed", None)
    with pytest.raises(ImportError, match=r"pip install 'gripcore\[dask\]'"):
        _sweep(_base(), executor="dask")
    monkeypatch.setitem(sys.modules, "pandas", None)
    with pytest.raises(ImportError, match=r"pip install 'gripcore\[sweep\]'"):
        _sweep(_base(), {"controller.Kv": [10.0]})


# ---------------------------------------------------------------------------- CLI


def test_parse_grid_splits_at_top_level_commas():
    assert parse_grid("controller.Kv=10,20.5") == ("controller.Kv", [10, 20.5])
    assert parse_grid("controller.kind=pd,critic") == ("controller.kind", ["pd", "critic"])
    key, vals = parse_grid("contact.ks=300,[1,2,3,4,5,6]")
    assert key == "contact.ks" and vals == [300, [1, 2, 3, 4, 5, 6]]
    assert parse_grid('reference.kind="line","min_jerk"')[1] == ["line", "min_jerk"]


def _table(out, first_header):
    lines = out.splitlines()
    h = next(i for i, line in enumerate(lines) if line.startswith(first_header))
    assert set(lines[h + 1]) == {"-"}
    body = []
    for line in lines[h + 2:]:
        if not line.strip() or line.startswith("wrote "):
            break
        body.append(line)
    return lines[h].split(), body


def test_cli_sweep_prints_a_line_per_grid_point_and_writes_csv(capsys, tmp_path, div_sweep,
                                                              monkeypatch):
    monkeypatch.setenv("COLUMNS", "1000")  # a terminal wide enough for every column
    csv = tmp_path / "out.csv"
    code = main(["sweep", "paper_case2", "--controller", "pd", "--set", f"sim.t_end={T_END}",
                 "--grid", "controller.Kv=10,30", "--grid",
                 "gripper.mass_formula=reflected,as-printed", "--out", str(csv)])
    assert code == 0
    captured = capsys.readouterr()
    header, body = _table(captured.out, "controller.Kv")
    assert len(body) == 4
    assert header[:3] == ["controller.Kv", "gripper.mass_formula", "diverged"]
    assert "rms_tracking_error" in header and "contact_made_count" in header
    assert [b.split()[:2] for b in body] == [["10", "reflected"], ["10", "as-printed"],
                                            ["30", "reflected"], ["30", "as-printed"]]
    df = div_sweep.metrics
    col = header.index("rms_tracking_error")
    assert float(body[0].split()[col]) == pytest.approx(df["rms_tracking_error"][0], rel=1e-3)
    assert f"at {df['diverged_t'][1]:g} s, x1" in body[1] and body[0].split()[2] == "no"
    assert "2 of 4 runs diverged" in captured.err
    assert f"wrote {csv}" in captured.out
    back = pd.read_csv(csv, **_CSV_EXACT)
    assert list(back.columns) == list(df.columns)
    np.testing.assert_array_equal(back["rms_tracking_error"], df["rms_tracking_error"])
    assert back["diverged"].tolist() == [False, True, False, True]


def test_cli_sweep_runs_seed_parquet_and_metrics(capsys, tmp_path):
    pq = tmp_path / "out.parquet"
    code = main(["sweep", "paper_case2", "--controller", "pd", "--set", f"sim.t_end={T_END}",
                 "--set", "noise.position=1e-5", "--grid", "controller.Kv=10,20,30",
                 "--runs", "2", "--seed", "5", "--metrics", "rms_nn_error,contact_made",
                 "--out", str(pq), "--no-progress"])
    assert code == 0
    out = capsys.readouterr().out
    assert "3 grid points x 2 runs (seed 5): 6 runs, 0 diverged" in out
    header, body = _table(out, "controller.Kv")
    assert header == ["controller.Kv", "runs", "diverged", "rms_nn_error", "[N]",
                      "contact_made_count"]  # asked for, the NN error shows even for pd
    assert [b.split()[:3] for b in body] == [["10", "2", "0"], ["20", "2", "0"], ["30", "2", "0"]]
    want = _sweep(_base(**NOISY), {"controller.Kv": [10, 20, 30]}, runs=2, seed=5)
    pd.testing.assert_frame_equal(pd.read_parquet(pq), want.metrics)
    for b, m in zip(body, want.summary()["rms_nn_error"]):
        assert float(b.split()[3]) == pytest.approx(m, rel=1e-3)


@pytest.mark.parametrize("argv, words", [
    (["--grid", "controller.Kv"], ["--grid expects"]),
    (["--grid", "controller.Kvv=1,2"], ["controller.Kvv", "did you mean"]),
    (["--grid", "controller.Kv=1", "--grid", "controller.Kv=2"], ["given twice"]),
    (["--out", "x.txt"], [".csv or .parquet"]),
    (["--runs", "0"], ["--runs must be >= 1"]),
    (["--metrics", "nope"], ["no metric 'nope'", "rms_tracking_error"]),
])
def test_cli_sweep_usage_errors_exit_2(capsys, argv, words):
    assert main(["sweep", "paper_case1", "--set", "sim.t_end=0.1", *argv]) == 2
    err = capsys.readouterr().err
    for w in words:
        assert w in err


def test_progress_bar_stays_off_when_stderr_is_not_a_terminal(capsys):
    sw = _sweep(_base(), {"controller.Kv": [10.0, 20.0]}, progress=True, batch_size=1)
    assert len(sw) == 2
    assert capsys.readouterr().err == ""


def test_progress_bar_on_a_terminal_counts_runs(monkeypatch):
    import io

    import tqdm

    class FakeTTY(io.StringIO):
        def isatty(self):
            return True

    fake = FakeTTY()
    monkeypatch.setattr(sys, "stderr", fake)
    steps = []
    real_update = tqdm.tqdm.update

    def update(self, n=1):
        steps.append(n)
        return real_update(self, n)

    monkeypatch.setattr(tqdm.tqdm, "update", update)
    _sweep(_base(), {"controller.Kv": [10.0, 20.0, 30.0]}, progress=True, batch_size=2)
    assert "sweep:" in fake.getvalue() and "/3 " in fake.getvalue()
    assert steps == [2, 1]  # one update per batch
