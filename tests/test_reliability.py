"""Reliability under fuzzing: every bad input gets a clear error and nothing crashes the
interpreter. The fuzz runs in-process on purpose: a crash of the native core (segfault,
abort, Rust panic across the FFI) kills pytest, which counts as a failure.

The defects this suite found are fixed; the tests named ``test_fixed_*`` keep each one
fixed. Validation of each field is in ``test_reliability_validation.py``; reproducibility,
threads, Ctrl-C and memory in ``test_reliability_runs.py``.
"""

from __future__ import annotations

import subprocess
import sys
import textwrap

import pytest
from hypothesis import assume, example, given, settings
from hypothesis import strategies as st

import gripcore
from conftest import assert_results_identical
from reliability_checks import (
    _EXPLORE,
    CONFIG_ERROR_NAMES_SOMETHING,
    FUZZ,
    bounded_work,
    check_outcome,
    config_dicts,
    event,
)

pytestmark = pytest.mark.filterwarnings("ignore::gripcore.GripcoreWarning")


# ------------------------------------------------------------------------ 1. fuzz

# Configs that once triggered the defects of the test_fixed_* tests below: explicit
# examples of the full-range fuzz.
DEFECT_HUGE_INT = {"sim": {"t_end": 0.01, "dt": 10**400}}
DEFECT_NAN_TAU_BEFORE_DIVERGENCE = {"sim": {"t_end": 0.01}, "force": {"desired": 1e308}}
DEFECT_NAN_F_TRUE_NO_DIVERGENCE = {
    "sim": {"t_end": 0.01}, "reference": {"kind": "min_jerk", "duration": 1e-300},
}



@FUZZ
@example(DEFECT_HUGE_INT)
@example(DEFECT_NAN_TAU_BEFORE_DIVERGENCE)
@example(DEFECT_NAN_F_TRUE_NO_DIVERGENCE)
@given(config_dicts(moderate=False, huge_ints=True))
def test_fuzz_simulate_full_range(d):
    assume(bounded_work(d))
    check_outcome(lambda: gripcore.simulate(d))


@FUZZ
@given(config_dicts(moderate=False, huge_ints=False))
def test_fuzz_simulate_never_crashes_and_raises_only_documented_errors(d):
    """Full range of floats (1e308, subnormals, NaN, inf), junk types and words; only the
    exception types are checked here (finiteness of the arrays: the next two tests)."""
    assume(bounded_work(d))
    try:
        out = gripcore.simulate(d)
    except gripcore.ConfigError as e:
        assert isinstance(e, ValueError)
        assert CONFIG_ERROR_NAMES_SOMETHING.search(str(e)), str(e)
        event("ConfigError")
    except gripcore.SimulationDiverged as e:
        assert isinstance(e.result, gripcore.Result)
        event("SimulationDiverged")
    else:
        assert isinstance(out, gripcore.Result)
        event("ok")


@FUZZ
@given(config_dicts(moderate=True, huge_ints=False))
def test_fuzz_simulate_moderate_magnitudes(d):
    """The whole contract, with finite numbers of magnitude in [1e-6, 1e6] (or 0), and
    NaN, inf, negatives, junk types and words as before."""
    assume(bounded_work(d))
    check_outcome(lambda: gripcore.simulate(d))


@settings(FUZZ, max_examples=max(15, _EXPLORE // 4))
@given(
    st.lists(config_dicts(moderate=True, huge_ints=False), min_size=1, max_size=3),
    st.sampled_from([None, 1, 2]),
)
def test_fuzz_simulate_many(ds, threads):
    assume(all(bounded_work(d) for d in ds))
    kind = check_outcome(lambda: gripcore.simulate_many(ds, threads=threads))
    if kind == "ok":  # each result is the single run's, bit for bit
        for d, r in zip(ds, gripcore.simulate_many(ds, threads=threads)):
            assert_results_identical(r, gripcore.simulate(d))


@pytest.mark.parametrize(
    "top", [None, 5, 1.5, [1, 2], (), {"sim"}, b"x", object(), {"sim": None}, {"sim": 3}]
)
def test_top_level_junk_is_a_config_error(top):
    with pytest.raises(gripcore.ConfigError):
        gripcore.simulate(top)
    with pytest.raises(gripcore.ConfigError):
        gripcore.simulate_many([{"sim": {"t_end": 0.01}}, top])


def test_simulate_many_names_the_bad_config_and_rejects_zero_threads():
    ok = {"sim": {"t_end": 0.01}}
    with pytest.raises(gripcore.ConfigError, match=r"configs\[1\].*friction\.fc.*> 0"):
        gripcore.simulate_many([ok, {"sim": {"t_end": 0.01}, "friction": {"fc": -1.0}}])
    with pytest.raises(gripcore.ConfigError, match="threads"):
        gripcore.simulate_many([ok], threads=0)


# ------------------------------------------------------------------------ fixed defects


@pytest.mark.parametrize(
    "d",
    [
        {"sim": {"dt": 10**400}},
        {"controller": {"Kv": [1, 2, 3, 4, 5, -(10**400)]}},
        {"gripper": {"m": 10**400}},
    ],
)
def test_fixed_int_beyond_float_range_is_a_config_error(d):
    with pytest.raises(gripcore.ConfigError, match=r"(sim\.dt|controller\.Kv\[5\]|gripper\.m)"):
        gripcore.simulate(d)


@pytest.mark.parametrize(
    "d",
    [
        DEFECT_NAN_TAU_BEFORE_DIVERGENCE,
        {"sim": {"t_end": 0.01}, "controller": {"kind": "critic", "P": 1e300}},
        # moderate magnitudes only (found by a random search): z grows to ~1e304, still
        # "finite" for ClosedLoop::check, and f_true = -F overflows to NaN in the log
        {"gripper": {"gamma": 3.711466916773406e-4}, "friction": {"fc": 9.207073744293823e-05},
         "reference": {"start": 0.45990422371623696},
         "controller": {"kind": "exact", "Kf": 661570.7944662163},
         "sim": {"t_end": 0.2, "log_every": 1}},
    ],
    ids=["force.desired=1e308", "critic P=1e300", "moderate exact"],
)
def test_fixed_no_nan_in_the_partial_result_of_a_divergence(d):
    # Each of these once logged a NaN before the divergence check; now the run either
    # finishes finite (a shut force gate selects 0) or stops before the bad sample.
    assert check_outcome(lambda: gripcore.simulate(d)) in ("ok", "diverged")


def test_fixed_min_jerk_with_tiny_duration_gives_finite_arrays_or_an_error():
    check_outcome(lambda: gripcore.simulate(DEFECT_NAN_F_TRUE_NO_DIVERGENCE))


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="RLIMIT_AS, Linux")
def test_fixed_a_log_too_large_to_allocate_is_an_error_not_an_abort():
    code = textwrap.dedent(
        """
        import resource, gripcore
        resource.setrlimit(resource.RLIMIT_AS, (4 << 30, 4 << 30))
        try:
            gripcore.simulate({"sim": {"t_end": 1e5, "dt": 1e-6, "log_every": 1}})
        except (gripcore.ConfigError, MemoryError) as e:
            print(type(e).__name__, e)
        """
    )
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert p.returncode == 0, f"child died with {p.returncode}: {p.stderr[-300:]}"
    assert "ConfigError" in p.stdout or "MemoryError" in p.stdout
