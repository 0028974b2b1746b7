"""The judges of gripcore.paper.claims on trajectories made by hand: for each, one that must
pass and ones that must fail, so a judge is checked against what the paper says and not
against what a run happens to give."""

from __future__ import annotations

import numpy as np
import pytest

from gripcore.paper import claims, search
from gripcore.paper.claims import NOT, PARTLY, REPRODUCED, Trajectory

QS = 0.01  # every axis's contact point, m
BAND = 0.97e-3
KS = 300.0


def traj(offset=lambda t: 0.0 * t, t_end=12.0, force=None, force_des=0.0, dt=0.01) -> Trajectory:
    """The line path to QS in 10 s, then holding; ``q = q_d + offset(t)`` on every axis."""
    t = np.arange(0.0, t_end + dt / 2, dt)
    qd = np.minimum(t / 10.0, 1.0)[:, None] * QS * np.ones(6)
    q = qd + np.asarray(offset(t), float).reshape(-1, 1) * np.ones(6)
    f = KS * np.maximum(q - QS, 0.0) if force is None else np.asarray(force(t), float).reshape(-1, 1) * np.ones(6)
    return Trajectory(t, q, qd, f, np.full_like(q, force_des), np.full(6, QS), 10.0, BAND)


def decaying(start, floor, tau=0.2):
    return lambda t: -(start - floor) * np.exp(-t / tau) - floor


# ---------------------------------------------------------------------------- C1


def test_c1_passes_when_the_error_is_in_the_band_after_1_s_and_half_of_pds():
    nn = traj(decaying(3e-3, 1e-4))  # 3 mm at t = 0, 0.1 mm after about 1 s
    pd = traj(lambda t: -3e-3 + 0 * t)
    c = claims.tracking_converges(nn, pd)
    assert c.verdict == REPRODUCED, c.measured


def test_c1_fails_a_constant_offset_inside_the_band_that_is_worse_than_pd():
    # The unit-mass critic: a 0.88 mm lag, inside the band, 17x PD's 0.05 mm.
    nn = traj(lambda t: -0.88e-3 + 0 * t)
    pd = traj(lambda t: -0.05e-3 + 0 * t)
    c = claims.tracking_converges(nn, pd)
    assert c.verdict == PARTLY, c.measured


def test_c1_fails_an_error_that_converges_only_after_1_s():
    nn = traj(decaying(3e-3, 1e-5, tau=1.0))  # 1.1 mm at t = 1 s
    nn_slow = traj(lambda t: np.where(t < 1.5, -2e-3, -1e-5))
    pd = traj(lambda t: -5e-3 + 0 * t)
    assert claims.tracking_converges(nn, pd).verdict == PARTLY  # 1.1 mm at 1 s: out of the band
    assert claims.tracking_converges(nn_slow, pd).verdict == PARTLY
    assert claims.tracking_converges(traj(lambda t: -4e-3 + 0 * t), pd).verdict == NOT


# ---------------------------------------------------------------------------- C2


def test_c2_passes_fingers_that_touch_and_stay():
    c = claims.stops_at_contact(traj(lambda t: np.where(t > 10.0, 3e-4, 0.0)))
    assert c.verdict == REPRODUCED, c.measured


def test_c2_fails_fingers_that_bounce_back_or_never_touch():
    # Touch at 10 s, then bounce back 1.7 mm (Fig. 4 of the default run).
    bounce = traj(lambda t: np.where(t > 10.0, 2e-4, 0.0) - np.where(t > 10.5, 1.9e-3, 0.0))
    assert claims.stops_at_contact(bounce).verdict == PARTLY
    # Stop 50 um short: no touch at all.
    short = traj(lambda t: -np.minimum(t / 10.0, 1.0) * 5e-5)
    c = claims.stops_at_contact(short)
    assert c.verdict == NOT and "-50 um" in c.measured
    # Deep penetration: touches, damages.
    assert claims.stops_at_contact(traj(lambda t: np.where(t > 10.0, 2e-3, 0.0))).verdict == PARTLY


# ---------------------------------------------------------------------------- C3


def test_c3_passes_a_pd_that_lags_and_never_touches():
    c = claims.pd_fails(traj(lambda t: -3e-3 * np.minimum(t, 1.0)))
    assert c.verdict == REPRODUCED, c.measured


def test_c3_fails_a_pd_that_tracks_and_touches():
    assert claims.pd_fails(traj(lambda t: np.where(t > 10.0, 1e-4, 0.0))).verdict == NOT
    assert claims.pd_fails(traj(lambda t: -3e-3 + np.where(t > 9.0, 3.1e-3, 0.0))).verdict == PARTLY


# ---------------------------------------------------------------------------- C4


def settle_at(t_in, ld=0.5, before=0.3):
    """Force 0 before contact at 10 s, ``before`` relative error until ``t_in``, exact after."""
    return lambda t: np.where(t < 10.0, 0.0, np.where(t < t_in, ld * (1 + before), ld))


def test_c4_passes_a_force_that_settles_a_second_before_the_horizon():
    c = claims.force_reached(traj(force=settle_at(10.5), force_des=0.5))
    assert c.verdict == REPRODUCED, c.measured
    assert claims.force_settling_time(traj(force=settle_at(10.5), force_des=0.5))[0] == pytest.approx(10.5)


def test_c4_fails_a_force_that_settles_late_rings_or_never_touches():
    late = traj(force=settle_at(11.5, before=0.2), force_des=0.5)
    assert claims.force_reached(late).verdict == PARTLY  # in contact, mean error 10 %: not settled
    ring = traj(force=lambda t: np.where(t < 10.0, 0.0, 0.5 + 0.25 * np.sin(2 * np.pi * 2.6 * t)), force_des=0.5)
    assert claims.force_reached(ring).verdict != REPRODUCED
    assert claims.force_reached(traj(force=lambda t: 0 * t, force_des=0.5)).verdict == NOT


def test_c4_reads_the_papers_horizon_only():
    # Settles at 20 s of a 30 s run: a longer run must not turn the verdict.
    long = traj(force=settle_at(20.0, before=0.6), force_des=0.5, t_end=30.0)
    assert claims.force_reached(long).verdict == NOT
    assert claims.force_reached(traj(force=settle_at(20.0, before=0.6), force_des=0.5, t_end=20.0)).verdict == NOT


# ---------------------------------------------------------------------------- C5


def test_c5_passes_zero_force_and_fails_any_force():
    assert claims.force_stays_zero(traj(lambda t: -1e-4 + 0 * t)).verdict == REPRODUCED
    touch = traj(lambda t: np.where(t > 10.0, 1e-6, -1e-4))
    c = claims.force_stays_zero(touch)
    assert c.verdict == NOT and "+1 um" in c.measured


# ---------------------------------------------------------------------------- evaluate


def test_a_run_that_ran_away_fails_and_a_short_one_is_not_judged():
    away = traj(lambda t: -2.0 * t, t_end=0.2)  # 0.1 m at 0.05 s
    good_pd = traj(lambda t: -3e-3 * np.minimum(t, 1.0))
    out = {c.key: c for c in claims.evaluate({("case1", "critic"): away, ("case1", "pd"): good_pd,
                                              ("case2", "critic"): traj(lambda t: -1e-3 + 0 * t, t_end=5.0),
                                              ("case2", "pd"): good_pd})}
    assert out["C1"].verdict == NOT and "ran away" in out["C1"].measured
    assert out["C2"].verdict == NOT
    assert out["C3"].verdict == REPRODUCED
    assert out["C4"].verdict == "n/a" and "shorter than the horizon" in out["C4"].measured
    assert claims.runaway(away) is not None and claims.runaway(good_pd) is None


def test_beats_pd_needs_every_claim_and_a_better_score():
    nn1 = traj(lambda t: decaying(3e-3, 1e-4)(t) + np.where(t > 10.0, 1.2e-4, 0.0))
    pd1 = traj(lambda t: -3e-3 * np.minimum(t, 1.0))
    f_nn = traj(force=settle_at(10.3), force_des=0.5)
    f_pd = traj(force=lambda t: 0 * t, force_des=0.5)
    runs = {("case1", "critic"): nn1, ("case1", "pd"): pd1, ("case2", "critic"): f_nn, ("case2", "pd"): f_pd}
    answer, why = search.beats_pd(runs)
    assert answer == "beats", why
    # PD also reaches the force, 0.4 s after the path's end; the critic in 0.3 s: a match, not a win.
    runs["case2", "pd"] = traj(force=settle_at(10.4), force_des=0.5)
    assert search.beats_pd(runs)[0] == "matches"
    runs["case2", "pd"] = traj(force=settle_at(10.7), force_des=0.5)
    assert search.beats_pd(runs)[0] == "beats"
    runs["case2", "critic"] = traj(force=settle_at(11.5), force_des=0.5)
    assert search.beats_pd(runs)[0] == "no"


def test_every_threshold_has_its_reason_in_the_module_doc():
    doc = claims.__doc__ or ""
    for name in ("BAND_PERCENT", "CONVERGED_BY", "PD_FACTOR", "FORCE_TOLERANCE", "HORIZON", "FORCE_DWELL", "RUNAWAY"):
        assert f":data:`{name}`" in doc, name
