"""The Python API: Result arrays, determinism, batches, sampled mode, divergence,
save/load, pandas, plots, and metrics against the logged arrays."""

from __future__ import annotations

import pickle
import warnings

import matplotlib

matplotlib.use("Agg")

import matplotlib.image  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

import gripcore  # noqa: E402
from gripcore.result import QUANTITIES  # noqa: E402
from conftest import ARRAY_KEYS, assert_results_identical, run_quiet  # noqa: E402


@pytest.fixture(scope="module")
def res_case2():
    """Case 2, pd, 11 s (through contact), every step logged."""
    cfg = gripcore.presets.paper_case2("pd").replace_many({"sim.t_end": 11.0, "sim.log_every": 1})
    return run_quiet(cfg)


@pytest.fixture(scope="module")
def res_critic():
    cfg = gripcore.presets.paper_case2("critic").replace_many(
        {"sim.t_end": 11.0, "sim.log_every": 1}
    )
    return run_quiet(cfg)


@pytest.fixture(scope="module")
def res_small():
    return run_quiet(gripcore.presets.paper_case2("critic").replace("sim.t_end", 1.0))


# ------------------------------------------------------------------ arrays


def test_result_arrays_are_float64_c_contiguous(res_small):
    res = res_small
    arrays = [getattr(res, k) for k in ARRAY_KEYS] + list(res.tau_parts.values())
    for arr in arrays:
        assert isinstance(arr, np.ndarray)
        assert arr.dtype == np.float64
        assert arr.flags["C_CONTIGUOUS"]
    assert isinstance(res, gripcore.Result)
    assert len(res) == res.t.shape[0] == 101
    np.testing.assert_array_equal(res.error, res.q - res.q_des)
    np.testing.assert_array_equal(res.force_error, res.force_des - res.force)
    assert res.divergence is None
    assert res.config == gripcore.presets.paper_case2("critic").replace("sim.t_end", 1.0)
    assert "critic" in repr(res) and "101 samples" in repr(res)


def test_metrics_types(res_small):
    m = res_small.metrics
    for key in ("rms_tracking_error", "max_tracking_error", "max_tracking_error_after_1s",
                "settling_time", "settling_band", "max_penetration", "rms_nn_error"):
        assert isinstance(m[key], float), key
    for key in ("contact_time", "final_force_error", "force_overshoot"):
        assert m[key].shape == (6,) and m[key].dtype == np.float64, key
    assert m["contact_made"].shape == (6,) and m["contact_made"].dtype == np.bool_


# ------------------------------------------------------------------ determinism


@pytest.mark.parametrize("controller", ["pd", "critic"])
def test_same_config_twice_is_bit_identical(controller):
    cfg = gripcore.presets.paper_case2(controller).replace("sim.t_end", 1.0)
    assert_results_identical(run_quiet(cfg), run_quiet(cfg))


def test_seeded_noise_is_reproducible():
    cfg = gripcore.presets.paper_case2("pd").replace_many(
        {"sim.t_end": 0.5, "noise.position": 1e-4, "disturbance.kind": "noise",
         "disturbance.amplitude": 0.1, "sim.seed": 7}
    )
    a, b = run_quiet(cfg), run_quiet(cfg)
    assert_results_identical(a, b)
    c = run_quiet(cfg.replace("sim.seed", 8))
    assert not np.array_equal(a.q, c.q)


# ------------------------------------------------------------------ batches


def test_simulate_many_equals_one_by_one_in_input_order():
    base = gripcore.presets.paper_case2("pd").replace("sim.t_end", 2.0)
    cfgs = [base.replace("controller.Kv", kv) for kv in (40.0, 10.0, 30.0, 20.0)]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", gripcore.GripcoreWarning)
        batch = gripcore.simulate_many(cfgs, threads=2)
        batch_default = gripcore.simulate_many(cfgs)
    assert len(batch) == 4
    singles = [run_quiet(c) for c in cfgs]
    for cfg, got, got2, want in zip(cfgs, batch, batch_default, singles):
        assert got.config == cfg
        assert got.config.controller.Kv == cfg.controller.Kv
        assert_results_identical(got, want)
        assert_results_identical(got2, want)
    # Different Kv, different runs.
    assert len({b.metrics["rms_tracking_error"] for b in batch}) == 4


def test_simulate_many_accepts_dicts_and_rejects_zero_threads():
    cfg = gripcore.presets.paper_case2("pd").replace("sim.t_end", 0.2)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", gripcore.GripcoreWarning)
        (a,) = gripcore.simulate_many([cfg.to_dict()], threads=1)
        assert gripcore.simulate_many([], threads=1) == []
        with pytest.raises(gripcore.ConfigError, match="threads"):
            gripcore.simulate_many([cfg], threads=0)
    assert_results_identical(a, run_quiet(cfg))


# ------------------------------------------------------------------ sampled mode


def test_sampled_mode_runs_and_is_close_to_continuous():
    base = gripcore.presets.paper_case2("pid").replace_many({"sim.t_end": 2.0, "sim.log_every": 1})
    cont = run_quiet(base)
    samp = run_quiet(base.replace("sim.mode", "sampled"))
    assert samp.config.sim.mode == "sampled"
    assert len(samp) == 2001
    np.testing.assert_allclose(samp.t, np.arange(2001) / 1000.0, rtol=0, atol=1e-12)
    assert not np.array_equal(samp.q, cont.q)  # a different integration scheme
    np.testing.assert_allclose(samp.q, cont.q, rtol=0, atol=1e-5)


def test_sampled_pid_integrates_by_forward_euler():
    # The controller state advances by forward Euler at the control rate: the PID's
    # integral of r at tick k is period * sum_{j<k} r_j (read back from tau_pd).
    cfg = gripcore.presets.paper_case2("pid").replace_many(
        {"sim.t_end": 1.0, "sim.log_every": 1, "sim.mode": "sampled", "sim.control_rate": 500.0,
         "sim.substeps": 4}
    )
    res = run_quiet(cfg)
    assert len(res) == 501
    r = (res.v - res.v_des) + 5.0 * (res.q - res.q_des)
    integral = np.vstack([np.zeros(6), np.cumsum(r / 500.0, axis=0)[:-1]])
    np.testing.assert_allclose(res.tau_parts["pd"], -20.0 * r - 10.0 * integral, rtol=0, atol=1e-14)


def test_sampled_decimation_and_rate():
    cfg = gripcore.presets.paper_case2("pd").replace_many(
        {"sim.t_end": 1.0, "sim.mode": "sampled", "sim.control_rate": 200.0, "sim.substeps": 3,
         "sim.log_every": 4}
    )
    res = run_quiet(cfg)
    assert len(res) == 200 // 4 + 1
    np.testing.assert_allclose(np.diff(res.t), 4 / 200.0, rtol=1e-12)


# ------------------------------------------------------------------ divergence


def _diverging():
    # The as-printed mass (6.1e-5 kg) with dt = 1e-3: plain RK4 is far outside its
    # stability region (Kv dt / M ~ 330). By experiment: |q| passes the 1e3 m bound at the
    # second step, t = 2e-3 s, first on axis 0 (x1).
    return gripcore.presets.paper_case2("pd").replace_many(
        {"gripper.mass_formula": "as-printed", "sim.t_end": 0.05, "sim.log_every": 1,
         "sim.switches": "ignore"}
    )


def test_simulation_diverged_carries_partial_result():
    with pytest.raises(gripcore.SimulationDiverged) as info:
        run_quiet(_diverging())
    e = info.value
    assert isinstance(e, RuntimeError)
    assert e.t == pytest.approx(2e-3, abs=1e-15)
    assert e.axis == 0
    assert e.quantity == "q"
    msg = str(e)
    assert "t=0.002" in msg and "axis 0" in msg and "x1" in msg
    res = e.result
    assert isinstance(res, gripcore.Result)
    assert res.divergence == {"t": e.t, "axis": 0, "quantity": "q", "message": msg}
    # Logged up to the last good state, every array finite.
    assert len(res) == 2
    np.testing.assert_allclose(res.t, [0.0, 1e-3], rtol=0, atol=1e-18)
    assert res.t[-1] < e.t
    for key in ARRAY_KEYS:
        assert np.isfinite(getattr(res, key)).all(), key
    for part in res.tau_parts.values():
        assert np.isfinite(part).all()
    assert np.abs(res.q[-1]).max() > 1.0  # already absurd, but below the bound
    assert np.abs(res.q).max() <= 1e3
    assert "DIVERGED" in repr(res)


def test_divergence_message_is_true_when_q_passes_the_bound_while_finite():
    import math

    from numpy_reference import PdModel

    pts = [0.05 * abs(f(math.radians(d))) for d in (45.0, 165.0, 285.0) for f in (math.cos, math.sin)]
    ref = PdModel(qs=pts, mass_formula="as-printed", dt=1e-3, t_end=2e-3, log_every=1).run()
    q_at_divergence = ref["q"][-1]
    assert np.isfinite(q_at_divergence).all() and np.abs(q_at_divergence).max() > 1e3
    with pytest.raises(gripcore.SimulationDiverged) as info:
        run_quiet(_diverging())
    msg = str(info.value)
    # The state was finite: the message must say it left the bound, not that it is non-finite.
    assert "beyond" in msg or "bound" in msg or "1000" in msg or "1e+03" in msg


def test_simulation_diverged_pickles_with_its_attributes():
    with pytest.raises(gripcore.SimulationDiverged) as info:
        run_quiet(_diverging())
    e2 = pickle.loads(pickle.dumps(info.value))
    assert (e2.t, e2.axis, e2.quantity) == (info.value.t, 0, "q")
    assert str(e2) == str(info.value)
    np.testing.assert_array_equal(e2.result.q, info.value.result.q)


def test_simulate_many_raises_for_the_diverged_run():
    good = gripcore.presets.paper_case2("pd").replace("sim.t_end", 0.05)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", gripcore.GripcoreWarning)
        with pytest.raises(gripcore.SimulationDiverged) as info:
            gripcore.simulate_many([good, _diverging(), good], threads=2)
    assert info.value.result.config == _diverging()
    assert info.value.t == pytest.approx(2e-3)


# ------------------------------------------------------------------ save / load


def test_save_load_round_trip_is_exact(res_small, tmp_path):
    path = res_small.save(tmp_path / "run")  # ".npz" appended
    assert path == tmp_path / "run.npz" and path.exists()
    back = gripcore.load(path)
    assert_results_identical(res_small, back)
    for key in ARRAY_KEYS:
        assert getattr(back, key).dtype == np.float64
    assert back.config == res_small.config
    assert back.metrics.keys() == res_small.metrics.keys()
    assert back.metrics["contact_made"].dtype == np.bool_
    assert back.warnings == res_small.warnings and back.warnings
    assert back.divergence is None
    assert back.metrics["settling_time"] == res_small.metrics["settling_time"]


def test_save_load_keeps_infinite_metrics_and_divergence(tmp_path):
    with pytest.raises(gripcore.SimulationDiverged) as info:
        run_quiet(_diverging())
    partial = info.value.result
    back = gripcore.load(partial.save(tmp_path / "partial.npz"))
    assert back.divergence == partial.divergence
    assert_results_identical(partial, back)
    # No contact in a run that never reached the object: inf contact times survive.
    short = run_quiet(gripcore.presets.paper_case1("pd").replace("sim.t_end", 0.1))
    back = gripcore.load(short.save(tmp_path / "short.npz"))
    assert np.isinf(back.metrics["contact_time"]).all()
    assert not back.metrics["contact_made"].any()


def test_load_rejects_foreign_npz(tmp_path):
    path = tmp_path / "other.npz"
    np.savez(path, x=np.zeros(3))
    with pytest.raises(ValueError, match="not a gripcore result"):
        gripcore.load(path)


# ------------------------------------------------------------------ pandas


def test_to_pandas_wide(res_small):
    df = res_small.to_pandas()
    n = len(res_small)
    assert df.shape == (n, len(QUANTITIES) * 6 + 1) == (n, 85)
    assert df.index.name == "t [s]"
    np.testing.assert_array_equal(df.index.to_numpy(), res_small.t)
    assert "q_x1 [m]" in df.columns and "force_y2 [N]" in df.columns
    assert "tau_robust_x3 [N]" in df.columns and "weights_norm" in df.columns
    np.testing.assert_array_equal(df["force_y2 [N]"].to_numpy(), res_small.force[:, 3])
    np.testing.assert_array_equal(df["tau_nn_y3 [N]"].to_numpy(), res_small.tau_parts["nn"][:, 5])
    np.testing.assert_array_equal(df["weights_norm"].to_numpy(), res_small.weights_norm)
    assert res_small.to_pandas("wide").equals(df)


def test_to_pandas_long(res_small):
    df = res_small.to_pandas("long")
    n = len(res_small)
    assert list(df.columns) == ["t", "axis", "quantity", "unit", "value"]
    assert len(df) == len(QUANTITIES) * 6 * n + n
    assert set(df["quantity"]) == set(QUANTITIES) | {"weights_norm"}
    assert set(df["axis"]) == {"x1", "y1", "x2", "y2", "x3", "y3", ""}
    sel = df[(df["quantity"] == "q") & (df["axis"] == "y2")]
    assert len(sel) == n and (sel["unit"] == "m").all()
    np.testing.assert_array_equal(sel["t"].to_numpy(), res_small.t)
    np.testing.assert_array_equal(sel["value"].to_numpy(), res_small.q[:, 3])
    wn = df[df["quantity"] == "weights_norm"]
    np.testing.assert_array_equal(wn["value"].to_numpy(), res_small.weights_norm)
    with pytest.raises(ValueError, match="layout"):
        res_small.to_pandas("tall")


# ------------------------------------------------------------------ plots


@pytest.mark.parametrize("kind", ["paths", "errors", "forces", "force_errors", "torques", "learning"])
def test_plot_kinds_return_figures(res_small, kind, tmp_path):
    fig = res_small.plot(kind)
    try:
        assert isinstance(fig, Figure)
        assert fig.axes
        # Rendered with Agg to a PNG that decodes to a real, non-blank image.
        png = tmp_path / f"{kind}.png"
        fig.savefig(png, dpi=60)
        img = matplotlib.image.imread(png)
        assert img.ndim == 3 and img.shape[0] > 100 and img.shape[1] > 100
        assert img[..., :3].std() > 0.05, "the image is blank"
    finally:
        plt.close(fig)
    # the old spellings still draw the same kind, with a DeprecationWarning
    with pytest.warns(DeprecationWarning, match=rf"plot\({kind!r}\)"):
        fig = getattr(res_small, f"plot_{kind}")()
    assert isinstance(fig, Figure) and len(fig.axes) == len(res_small.plot(kind).axes)
    plt.close("all")
    with pytest.warns(DeprecationWarning, match="gripcore.plot.plot_"):
        fig = getattr(gripcore.plot, f"plot_{kind}")(res_small)
    assert isinstance(fig, Figure)
    plt.close(fig)


def test_plot_extras(res_small, tmp_path):
    fig = res_small.plot("paths", frame="world")
    assert isinstance(fig, Figure)
    fig.savefig(tmp_path / "world.png")
    assert (tmp_path / "world.png").stat().st_size > 0
    plt.close(fig)
    for quantity in ("error", "force", "path"):
        fig = gripcore.plot.compare([res_small, res_small], labels=["a", "b"], quantity=quantity)
        assert isinstance(fig, Figure)
        plt.close(fig)
    # Drawing into given axes returns their figure; the lines are the logged data.
    fig, axs = plt.subplots(1, 3)
    assert res_small.plot("errors", ax=axs) is fig
    np.testing.assert_array_equal(axs[0].lines[0].get_xdata(), res_small.t)
    # errors are drawn in mm
    np.testing.assert_allclose(axs[0].lines[0].get_ydata(), (res_small.q[:, 0] - res_small.q_des[:, 0]) * 1e3)
    fig2, axs = plt.subplots(1, 2)
    with pytest.raises(ValueError, match="3"):
        res_small.plot("forces", ax=axs)
    plt.close("all")
    with pytest.raises(ValueError, match="kind"):
        res_small.plot("nope")


# ------------------------------------------------------------------ metrics vs arrays


def test_metrics_consistent_with_log(res_case2):
    res, m = res_case2, res_case2.metrics
    points = np.asarray(res.config.contact.points)
    e = res.q - res.q_des
    # log_every = 1: the log holds every step the metrics saw.
    assert len(res) == 11001
    assert m["max_penetration"] == np.maximum(res.q - points, 0.0).max()
    assert m["max_penetration"] > 0
    np.testing.assert_array_equal(m["contact_made"], (res.force > 0).any(axis=0))
    first = np.argmax(res.force > 0, axis=0)
    np.testing.assert_array_equal(m["contact_time"], res.t[first])
    # Contact force and penetration agree: lambda = ks (q - qs) where q > qs.
    np.testing.assert_allclose(res.force, 300.0 * np.maximum(res.q - points, 0.0), rtol=1e-12, atol=0)
    assert m["max_tracking_error"] == np.abs(e).max()
    assert m["max_tracking_error_after_1s"] == np.abs(e[res.t >= 1.0]).max()
    np.testing.assert_allclose(m["rms_tracking_error"], np.sqrt(np.mean(e**2)), rtol=1e-12)
    np.testing.assert_array_equal(m["final_force_error"], res.force_des[-1] - res.force[-1])
    np.testing.assert_array_equal(
        m["force_overshoot"], np.maximum((res.force - res.force_des).max(axis=0), 0.0)
    )
    assert m["settling_band"] == pytest.approx(0.02 * points.max(), rel=1e-12)
    # Settling: the first instant after the last one outside the band.
    outside = np.nonzero(np.abs(e).max(axis=1) > m["settling_band"])[0]
    want = 0.0 if outside.size == 0 else (np.inf if outside[-1] == len(res) - 1 else res.t[outside[-1] + 1])
    assert m["settling_time"] == want
    np.testing.assert_allclose(
        m["rms_nn_error"], np.sqrt(np.mean((res.f_true - res.f_hat) ** 2)), rtol=1e-12
    )


def test_metrics_consistent_with_log_critic(res_critic):
    res, m = res_critic, res_critic.metrics
    assert np.abs(res.f_hat).max() > 0
    np.testing.assert_allclose(
        m["rms_nn_error"], np.sqrt(np.mean((res.f_true - res.f_hat) ** 2)), rtol=1e-12
    )
    np.testing.assert_array_equal(m["contact_made"], (res.force > 0).any(axis=0))
    points = np.asarray(res.config.contact.points)
    assert m["max_penetration"] == np.maximum(res.q - points, 0.0).max()


def test_metrics_with_decimated_log(res_case2):
    # log_every = 10: the metrics see every step, the log every 10th; the logged maxima
    # are lower bounds and within one step's motion of the metric.
    cfg = res_case2.config.replace("sim.log_every", 10)
    res = run_quiet(cfg)
    m = res.metrics
    assert len(res) == 1101
    points = np.asarray(cfg.contact.points)
    logged = np.maximum(res.q - points, 0.0).max()
    assert logged <= m["max_penetration"] <= logged + 10 * 1e-3 * np.abs(res.v).max()
    assert m["max_penetration"] == res_case2.metrics["max_penetration"]
    for key in res_case2.metrics:  # decimation does not change the metrics at all
        np.testing.assert_array_equal(m[key], res_case2.metrics[key], err_msg=key)
    np.testing.assert_array_equal(res.q, res_case2.q[::10])
    np.testing.assert_array_equal(res.tau, res_case2.tau[::10])


def test_contact_metrics_without_contact():
    res = run_quiet(gripcore.presets.paper_case2("pd").replace_many({"sim.t_end": 1.0, "sim.log_every": 1}))
    m = res.metrics
    assert not (res.force > 0).any()
    assert not m["contact_made"].any()
    assert np.isinf(m["contact_time"]).all()
    assert m["max_penetration"] == 0.0
    np.testing.assert_array_equal(m["force_overshoot"], 0.0)
    np.testing.assert_array_equal(m["final_force_error"], 0.5)
