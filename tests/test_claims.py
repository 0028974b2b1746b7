"""The judges of gripcore.paper.claims on trajectories made by hand: for each, one that must
pass and ones that must fail, so a judge is checked against what the paper says and not
against what a run happens to give."""

from __future__ import annotations

import numpy as np
import pytest

from gripcore.paper import claims, search
from gripcore.paper.claims import NOT, ON_EDGE, PARTLY, REPRODUCED, Trajectory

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


# ---------------------------------------------------------------------------- C1a, C1b, C6

AXIS_BAND = claims.BAND_PERCENT / 100 * QS  # 0.2 mm: 2 % of each axis's 10 mm travel


def test_c1a_passes_an_error_in_every_axis_band_after_1_s():
    nn = traj(decaying(3e-3, 1e-4))  # 3 mm at t = 0, 0.1 mm after about 1 s
    c = claims.tracking_small(nn)
    assert c.verdict == REPRODUCED, c.measured
    assert claims.tracking_small(nn, "C6").key == "C6"


def test_c1a_judges_each_axis_against_its_own_travel():
    # 0.5 mm: inside 2 % of a 48 mm path (0.97 mm), outside 2 % of the axis's 10 mm travel.
    assert claims.tracking_small(traj(lambda t: -0.5e-3 + 0 * t)).verdict == PARTLY
    assert claims.tracking_small(traj(lambda t: -1.5e-3 + 0 * t)).verdict == NOT
    late = traj(decaying(3e-3, 1e-5, tau=1.0))  # 1.1 mm at t = 1 s
    assert claims.tracking_small(late).verdict == NOT


def test_c1b_asks_half_of_pds_error():
    pd = traj(lambda t: -3e-3 + 0 * t)
    assert claims.reduces_pd_error(traj(lambda t: -1e-3 + 0 * t), pd).verdict == REPRODUCED
    assert claims.reduces_pd_error(traj(lambda t: -2e-3 + 0 * t), pd).verdict == PARTLY
    c = claims.reduces_pd_error(traj(lambda t: -0.88e-3 + 0 * t), traj(lambda t: -0.05e-3 + 0 * t))
    assert c.verdict == NOT and "PD/NN = 0.0568" in c.measured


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
    assert c.verdict == NOT and "gap -50 um" in c.measured
    # Stop 10 um short: within the gap tolerance, on the edge, with the gap printed.
    edge = claims.stops_at_contact(traj(lambda t: -np.minimum(t / 10.0, 1.0) * 1e-5))
    assert edge.verdict == ON_EDGE and "gap -10 um" in edge.measured
    # Deep penetration: touches, damages.
    assert claims.stops_at_contact(traj(lambda t: np.where(t > 10.0, 2e-3, 0.0))).verdict == PARTLY


# ---------------------------------------------------------------------------- C3


def test_c3_passes_a_pd_that_lags_and_never_touches():
    c = claims.pd_fails(traj(lambda t: -3e-3 * np.minimum(t, 1.0)))
    assert c.verdict == REPRODUCED, c.measured


def test_c3_fails_a_pd_that_tracks_and_touches():
    assert claims.pd_fails(traj(lambda t: np.where(t > 10.0, 1e-4, 0.0))).verdict == NOT
    assert claims.pd_fails(traj(lambda t: -3e-3 + np.where(t > 9.0, 3.1e-3, 0.0))).verdict == PARTLY


def test_c3_on_the_edge_when_pd_lags_and_stops_within_the_gap_tolerance():
    # Lags 3 mm, then creeps up to 12.5 um short of the object: the as-printed PD's knife edge.
    c = claims.pd_fails(traj(lambda t: np.where(t < 9.0, -3e-3 * np.minimum(t, 1.0), -12.5e-6)))
    assert c.verdict == ON_EDGE and "gap -12.5 um" in c.measured
    assert claims.pd_fails(traj(lambda t: np.where(t < 9.0, -3e-3 * np.minimum(t, 1.0), -30e-6))).verdict == REPRODUCED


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


def test_c4_reads_the_horizon_it_is_given_and_states_it():
    # Settles at 20 s: not within a 12 s horizon, reproduced within 30 s, and the verdict says so.
    long = traj(force=settle_at(20.0, before=0.6), force_des=0.5, t_end=30.0)
    c = claims.force_reached(long)
    assert c.verdict == REPRODUCED and "20 s" in c.measured and "horizon 30 s" in c.measured
    assert claims.force_reached(claims.at_horizon(long, 12.0)).verdict == NOT
    out = {c.key: c for c in claims.evaluate({("case2", "critic"): long}, {"case2": 30.0})}
    assert out["C4"].verdict == REPRODUCED
    out = {c.key: c for c in claims.evaluate({("case2", "critic"): long}, {"case2": 40.0})}
    assert out["C4"].verdict == "n/a" and "shorter than the horizon" in out["C4"].measured


# ---------------------------------------------------------------------------- C5


def test_c5_passes_zero_force_and_fails_any_force():
    assert claims.force_stays_zero(traj(lambda t: -1e-4 + 0 * t)).verdict == REPRODUCED
    touch = traj(lambda t: np.where(t > 10.0, 1e-4, -1e-4))
    c = claims.force_stays_zero(touch)
    assert c.verdict == NOT and "gap +100 um" in c.measured
    edge = claims.force_stays_zero(traj(lambda t: np.where(t > 10.0, 1e-6, -1e-4)))
    assert edge.verdict == ON_EDGE and "gap +1 um" in edge.measured


# ---------------------------------------------------------------------------- R2, R3


def test_r2_passes_a_small_overshoot_and_fails_a_double_one():
    def peak(p):
        return traj(force=lambda t: np.where(t < 10.0, 0.0, np.where(t < 10.2, p, 0.5)), force_des=0.5)
    assert claims.peak_force(peak(0.55)).verdict == REPRODUCED
    assert claims.peak_force(peak(0.95)).verdict == PARTLY
    c = claims.peak_force(peak(1.2))
    assert c.verdict == NOT and "2.4 lambda_d" in c.measured
    assert claims.peak_force(traj(force=lambda t: 0 * t, force_des=0.5)).verdict == NOT


def _runs(nn1, pd1, nn2, pd2):
    return {("case1", "critic"): nn1, ("case1", "pd"): pd1, ("case2", "critic"): nn2, ("case2", "pd"): pd2}


def test_r3_needs_the_critic_to_reproduce_its_claims_where_pd_fails():
    good1 = traj(lambda t: decaying(3e-3, 1e-5)(t) + np.where(t > 10.0, 1e-4, 0.0))
    good2 = traj(lambda t: decaying(3e-3, 1e-5)(t), force=settle_at(10.3), force_des=0.5)
    bad1 = traj(lambda t: -3e-3 * np.minimum(t, 1.0))
    bad2 = traj(lambda t: -3e-3 * np.minimum(t, 1.0), force=lambda t: 0 * t, force_des=0.5)
    assert claims.tuning_avoided(good1, bad1, good2, bad2).verdict == REPRODUCED
    assert claims.tuning_avoided(good1, good1, good2, good2).verdict == NOT  # PD needs no tuning either
    assert claims.tuning_avoided(bad1, good1, bad2, good2).verdict == NOT
    assert claims.tuning_avoided(good1, bad1, bad2, bad2).verdict == PARTLY


# ---------------------------------------------------------------------------- evaluate


def test_a_run_that_ran_away_fails_and_a_short_one_is_not_judged():
    away = traj(lambda t: -2.0 * t, t_end=0.2)  # 0.1 m at 0.05 s
    good_pd = traj(lambda t: -3e-3 * np.minimum(t, 1.0))
    out = {c.key: c for c in claims.evaluate({("case1", "critic"): away, ("case1", "pd"): good_pd,
                                              ("case2", "critic"): traj(lambda t: -1e-3 + 0 * t, t_end=5.0),
                                              ("case2", "pd"): good_pd})}
    assert out["C1a"].verdict == NOT and "ran away" in out["C1a"].measured
    assert out["C2"].verdict == NOT
    assert out["C3"].verdict == REPRODUCED
    assert out["C4"].verdict == "n/a" and "shorter than the horizon" in out["C4"].measured
    assert claims.runaway(away) is not None and claims.runaway(good_pd) is None


def test_beats_pd_needs_every_claim_and_a_better_score():
    nn1 = traj(lambda t: decaying(3e-3, 1e-4)(t) + np.where(t > 10.0, 1.5e-4, 0.0))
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
    for name in ("BAND_PERCENT", "CONVERGED_BY", "PD_FACTOR", "GAP_TOLERANCE", "FORCE_TOLERANCE", "HORIZON",
                 "FORCE_DWELL", "RUNAWAY", "PEAK_OVERSHOOT"):
        assert f":data:`{name}`" in doc, name
