"""The adaptive critic controller through the Python API, and `gripcore reproduce`."""

from __future__ import annotations

import re

import numpy as np
import pytest

import gripcore
from gripcore.paper import claims, reproduce

pytestmark = pytest.mark.filterwarnings("ignore::gripcore.GripcoreWarning")


def quarter_rms(res: gripcore.Result) -> tuple[float, float]:
    err = res.f_true - res.f_hat
    q = len(res.t) // 4
    return float(np.sqrt((err[:q] ** 2).mean())), float(np.sqrt((err[-q:] ** 2).mean()))


def test_critic_tracks_case1_better_than_pd():
    # Measured with the presets: rms 0.783 mm (critic) against 1.17 mm (PD), a factor 1.49.
    critic = gripcore.simulate(gripcore.presets.paper_case1("critic"))
    pd = gripcore.simulate(gripcore.presets.paper_case1("pd"))
    ratio = pd.metrics["rms_tracking_error"] / critic.metrics["rms_tracking_error"]
    assert ratio > 1.3


def test_nn_learns_when_leakage_is_off():
    # With the paper's leakage (kappa = 1) W stays near phi s^T and f_hat is negligible;
    # with kappa = 0 and Gamma = 1e6 the NN's error falls from 1.35 N to 0.58 N (measured).
    cfg = gripcore.presets.paper_case1("critic").replace_many(
        {"controller.kappa": 0.0, "controller.Gamma": 1e6}
    )
    first, last = quarter_rms(gripcore.simulate(cfg))
    assert last < 0.6 * first


def test_critic_records_its_parts():
    res = gripcore.simulate(gripcore.presets.paper_case2("critic").replace("sim.t_end", 2.0))
    np.testing.assert_array_equal(res.tau_parts["nn"], -res.f_hat)
    assert np.abs(res.tau_parts["robust"]).max() > 0.0
    assert res.weights_norm[0] == 0.0 and res.weights_norm[-1] > 0.0
    err = np.sqrt(((res.f_true - res.f_hat) ** 2).mean())
    # rms_nn_error is taken over every step, the log over every 10th: close, not equal.
    assert res.metrics["rms_nn_error"] == pytest.approx(err, rel=0.05)


@pytest.mark.parametrize("z_source", ["true", "observer", "zero"])
def test_critic_runs_sampled_close_to_continuous(z_source):
    cfg = gripcore.presets.paper_case1("critic").replace_many(
        {"controller.z_source": z_source, "sim.t_end": 5.0}
    )
    cont = gripcore.simulate(cfg)
    samp = gripcore.simulate(cfg.replace_many({"sim.mode": "sampled", "sim.control_rate": 10000.0, "sim.log_every": 100}))
    assert samp.q.shape == cont.q.shape
    assert np.abs(samp.q - cont.q).max() < 1e-5


def test_reproduce_writes_figures_and_a_filled_report(tmp_path, capsys):
    assert reproduce.main(["--out", str(tmp_path), "--quick"]) == 0
    for k in range(3, 10):
        png = tmp_path / f"fig{k}.png"
        assert png.stat().st_size > 10_000
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    text = (tmp_path / "report.md").read_text()
    for key in ("C1", "C2", "C3", "C4", "C5"):
        row = next(line for line in text.splitlines() if line.startswith(f"| {key} |"))
        assert re.search(r"\*\*(reproduced|partly|not reproduced)\*\*", row), row
    assert "nan" not in text.lower().replace("nan-", "")
    assert "E2: printed friction sign" in text
    out = capsys.readouterr().out
    assert "wrote 7 figures" in out


def test_claims_follow_the_measurements():
    runs = {
        (case, ctrl): gripcore.simulate(getattr(gripcore.presets, f"paper_{case}")(ctrl))
        for case in ("case1", "case2")
        for ctrl in ("critic", "pd")
    }
    by_key = {c.key: c for c in claims.evaluate(runs)}
    pd2 = runs["case2", "pd"]
    assert (by_key["C5"].verdict == "reproduced") == (pd2.force.max() == 0.0)
    c1 = runs["case1", "critic"]
    e = claims.approach_error(c1)
    mask = (c1.t >= 1.0) & (c1.t < c1.metrics["contact_time"].min())
    assert e == np.abs(c1.q - c1.q_des)[mask].max()
    assert (by_key["C1"].verdict == "reproduced") == (e <= c1.metrics["settling_band"])
