"""Reliability: every bad input gets a clear error, divergence is caught, runs
are reproducible, interruptible, thread-safe and bounded in memory.

The fuzz runs in-process on purpose: a crash of the native core (segfault, abort, Rust
panic across the FFI) kills pytest, which counts as a failure.

The defects this suite found are fixed; the tests named ``test_fixed_*`` keep each one
fixed.
"""

from __future__ import annotations

import math
import os
import re
import select
import signal
import subprocess
import sys
import textwrap
import threading
import time
import warnings

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, example, given, settings
from hypothesis import event as _hypothesis_event
from hypothesis.control import currently_in_test_context
from hypothesis import strategies as st

import gripcore
from conftest import ARRAY_KEYS, assert_results_identical

pytestmark = pytest.mark.filterwarnings("ignore::gripcore.GripcoreWarning")

NAN, INF = float("nan"), float("inf")
FMAX = sys.float_info.max

SECTIONS = (
    "gripper", "friction", "contact", "reference", "force", "controller", "observer",
    "disturbance", "noise", "sim",
)
QUANTITY_NAMES = {"q", "v", "z", "controller state", "tau", "f(h)"}

# Work cap for one fuzzed run: RK4 steps (continuous) or periods x substeps (sampled).
MAX_WORK = 5000

# ------------------------------------------------------------------------ checks


def _arrays(res):
    out = {k: getattr(res, k) for k in ARRAY_KEYS}
    out.update({f"tau_parts[{k!r}]": v for k, v in res.tau_parts.items()})
    return out


def event(name):
    """Hypothesis's event() inside a fuzz test; nothing in a plain test."""
    if currently_in_test_context():
        _hypothesis_event(name)


def assert_finite_result(res, what="result", allow_empty=False):
    assert isinstance(res, gripcore.Result), type(res)
    n = res.t.shape[0]
    assert n >= (0 if allow_empty else 1)
    for key, arr in _arrays(res).items():
        assert isinstance(arr, np.ndarray) and arr.dtype == np.float64, key
        assert arr.shape == ((n,) if key in ("t", "weights_norm") else (n, 6)), (key, arr.shape)
        bad = ~np.isfinite(arr)
        assert not bad.any(), (
            f"{what}: {key} has {int(bad.sum())} non-finite values, first at sample "
            f"{int(np.argwhere(bad)[0][0])} (t = {res.t[np.argwhere(bad)[0][0]]!r})"
        )


def _round_half_away(x: float) -> int:
    f = math.floor(x)
    return f + (1 if x - f >= 0.5 else 0)


def _expected_len(cfg: gripcore.Config) -> int:
    """The contract: ``t_end`` in whole steps (within 1e-9 of a whole number) or with one
    shorter last step; ``t = 0``, every ``log_every``-th step and always the last."""
    s = cfg.sim
    ratio = s.t_end * s.control_rate if s.mode == "sampled" else s.t_end / s.dt
    whole = _round_half_away(ratio)
    if whole >= 1 and abs(ratio - whole) <= 1e-9 * max(whole, 1):
        steps = whole
    else:
        steps = math.floor(ratio) + 1
    return steps // s.log_every + 1 + (steps % s.log_every != 0)


CONFIG_ERROR_NAMES_SOMETHING = re.compile(r"\b(" + "|".join(SECTIONS) + r"|config|configs)\b")


def check_outcome(call):
    """Run ``call()``; the reliability contract for its outcome. Any exception other than
    ConfigError / SimulationDiverged propagates and fails the test."""
    try:
        out = call()
    except gripcore.ConfigError as e:
        assert isinstance(e, ValueError)
        msg = str(e)
        assert CONFIG_ERROR_NAMES_SOMETHING.search(msg), f"ConfigError names no field: {msg!r}"
        event("ConfigError")
        return "config_error"
    except gripcore.SimulationDiverged as e:
        assert math.isfinite(e.t) and e.t >= 0, e.t
        assert 0 <= e.axis < 6 and e.quantity in QUANTITY_NAMES, (e.axis, e.quantity)
        assert "diverged" in str(e)
        assert e.result is not None
        # A run can stop at its first sample (a non-finite command at t = 0): empty.
        assert_finite_result(e.result, "SimulationDiverged.result", allow_empty=True)
        assert len(e.result.t) == 0 or e.result.t[-1] <= e.t
        event("SimulationDiverged")
        return "diverged"
    results = out if isinstance(out, list) else [out]
    event("ok")
    for r in results:
        assert_finite_result(r)
        assert r.divergence is None
        assert len(r.t) == _expected_len(r.config)
    return "ok"


# ------------------------------------------------------------------------ strategies

SPECIAL_FLOATS = [
    NAN, INF, -INF, 0.0, -0.0, -1.0, -1e-300, 1e-300, 5e-324, 2.2250738585072014e-308,
    1e300, -1e300, 1e308, -1e308, FMAX,
]
MODERATE_SPECIAL = [NAN, INF, -INF, 0.0, -0.0, -1.0, -1e6, -1e-6, 1e-6, 1e6]


def _floats(moderate: bool):
    if moderate:  # finite values are 0 or of magnitude in [1e-6, 1e6]
        return st.one_of(
            st.sampled_from(MODERATE_SPECIAL),
            st.floats(-1e6, -1e-6),
            st.floats(1e-6, 1e6),
            st.floats(1e-6, 1e3),
        )
    return st.one_of(
        st.sampled_from(SPECIAL_FLOATS),
        st.floats(allow_nan=True, allow_infinity=True),
        st.floats(-1e3, 1e3),
        st.floats(1e-6, 1e3),
    )


def _junk(moderate: bool, huge_ints: bool):
    f = _floats(moderate)
    options = [
        st.text(max_size=6),
        st.none(),
        st.booleans(),
        st.binary(max_size=4),
        st.complex_numbers(max_magnitude=10, allow_nan=False),
        st.lists(f, max_size=9).filter(lambda v: len(v) != 6),
        st.lists(st.one_of(f, st.text(max_size=2), st.none(), st.lists(f, max_size=2)),
                 min_size=6, max_size=6),
        st.dictionaries(st.text(max_size=3), st.integers(-5, 5), max_size=2),
        st.just([[0.0] * 6]),
        st.just(np.zeros((2, 3))),
        st.just({"nested": {"junk": [1, [2, [3]]]}}),
        st.integers(-(10**6), 10**6),
    ]
    if huge_ints:  # ints beyond the float range (see test_fixed_int_beyond_float_range_...)
        options.append(st.integers(2**1024, 2**1100).map(lambda n: n * (-1) ** (n % 2)))
    return st.one_of(options)


# Sensible (valid) values per field: kind, strategy. Kinds: "axis" (a number or 6),
# "float", "int", "word", "axis?" (None allowed), "matrix".
def _fields():
    pos = st.floats(1e-3, 1.0)
    words = st.sampled_from
    return {
        "gripper.J_G": ("axis", st.floats(1e-7, 1e-4)),
        "gripper.m": ("axis", st.floats(0.0, 1.0)),
        "gripper.gamma": ("axis", st.floats(1e-4, 1e-2)),
        "gripper.mass_formula": ("word", words(["reflected", "as-printed"])),
        "friction.model": ("word", words(["lugre", "none"])),
        "friction.sigma0": ("axis", pos),
        "friction.sigma1": ("axis", st.floats(0.0, 1.0)),
        "friction.fv": ("axis", st.floats(0.0, 1e-2)),
        "friction.fc": ("axis", pos),
        "friction.fs": ("axis", pos),
        "friction.vs": ("axis", st.floats(1e-3, 0.5)),
        "friction.sign": ("word", words(["standard", "as-printed"])),
        "contact.ks": ("axis", st.floats(0.0, 1e4)),
        "contact.points": ("axis", st.floats(-0.1, 0.1)),
        "reference.kind": ("word", words(["line", "min_jerk"])),
        "reference.start": ("axis", st.floats(-0.1, 0.1)),
        "reference.end": ("axis?", st.floats(-0.1, 0.1)),
        "reference.duration": ("float", st.floats(1e-3, 20.0)),
        "force.desired": ("axis", st.floats(0.0, 5.0)),
        "force.gate": ("word", words(["contact", "always", "off"])),
        "controller.kind": ("word", words(["critic", "pd", "pid", "exact"])),
        "controller.Kv": ("axis", st.floats(0.0, 100.0)),
        "controller.Lambda": ("axis", st.floats(0.0, 20.0)),
        "controller.Kf": ("axis", st.floats(0.0, 100.0)),
        "controller.Ki": ("axis", st.floats(0.0, 50.0)),
        "controller.Kfi": ("axis", st.floats(0.0, 50.0)),
        "controller.Gamma": ("float", st.floats(0.0, 100.0)),
        "controller.P": ("axis", st.floats(0.0, 10.0)),
        "controller.B": ("matrix", st.one_of(st.none(), st.lists(
            st.lists(st.floats(-1.0, 1.0), min_size=24, max_size=24), min_size=6, max_size=6))),
        "controller.K": ("axis", st.floats(0.0, 5.0)),
        "controller.eps": ("float", st.floats(0.0, 0.1)),
        "controller.kappa": ("float", st.floats(0.0, 10.0)),
        "controller.basis": ("word", words(["identity", "tanh", "sigmoid"])),
        "controller.z_source": ("word", words(["true", "observer", "zero"])),
        "observer.sigma0": ("axis?", pos),
        "observer.fc": ("axis?", pos),
        "observer.fs": ("axis?", pos),
        "observer.vs": ("axis?", st.floats(1e-3, 0.5)),
        "disturbance.kind": ("word", words(["none", "constant", "sine", "noise"])),
        "disturbance.amplitude": ("axis", st.floats(-1.0, 1.0)),
        "disturbance.frequency": ("axis", st.floats(0.0, 100.0)),
        "noise.position": ("axis", st.floats(0.0, 1e-3)),
        "noise.velocity": ("axis", st.floats(0.0, 1e-2)),
        "noise.force": ("axis", st.floats(0.0, 0.1)),
        "sim.t_end": ("float", st.floats(1e-4, 0.2)),
        "sim.dt": ("float", st.one_of(st.floats(1e-4, 0.05), st.just(0.2))),
        "sim.mode": ("word", words(["continuous", "sampled"])),
        "sim.control_rate": ("float", st.floats(10.0, 1e4)),
        "sim.substeps": ("int", st.integers(1, 20)),
        "sim.log_every": ("int", st.integers(1, 50)),
        "sim.seed": ("int", st.integers(0, 2**64 - 1)),
    }


FIELDS = _fields()


def _valid(kind, value):
    """A valid value of a field: scalar, or for per-axis fields sometimes six of them."""
    if kind in ("axis", "axis?"):
        six = st.lists(value, min_size=6, max_size=6)
        options = [value, value, six, six.map(tuple), six.map(np.array)]
        if kind == "axis?":
            options.append(st.none())
        return st.one_of(options)
    return value


def _bad_value(kind, value, moderate: bool, huge_ints: bool):
    """A (probably) invalid or extreme value of a field of this kind."""
    f = _floats(moderate)
    junk = _junk(moderate, huge_ints)
    if kind in ("axis", "axis?"):
        one_bad = st.tuples(st.lists(value, min_size=6, max_size=6), st.integers(0, 5), f).map(
            lambda t: [x if i != t[1] else t[2] for i, x in enumerate(t[0])]
        )
        return st.one_of(f, f, one_bad, one_bad, st.lists(f, min_size=6, max_size=6), junk)
    if kind == "float":
        return st.one_of(f, f, f, junk)
    if kind == "int":
        return st.one_of(
            st.sampled_from([0, -1, 2**32, 2**64, 10**30, 2.0, 1.5, NAN, INF, True, "3", None]),
            st.integers(-(2**70), 2**70),
            junk,
        )
    if kind == "word":
        return st.one_of(
            st.sampled_from(["", " pd", "PD", "Critic", "LINE", "nope", "none", "true",
                             "sampled", "continuous ", "min-jerk", "as_printed"]),
            st.text(max_size=8),
            junk,
        )
    assert kind == "matrix"
    return st.one_of(
        st.lists(st.lists(f, min_size=24, max_size=24), min_size=6, max_size=6),
        st.tuples(st.integers(0, 5), st.integers(0, 23), f).map(
            lambda t: [[t[2] if (i, j) == t[:2] else 0.0 for j in range(24)] for i in range(6)]),
        st.lists(st.lists(st.floats(-1, 1), min_size=23, max_size=25), min_size=5, max_size=7),
        st.lists(st.one_of(st.text(max_size=2), st.lists(f, max_size=3)), min_size=6,
                 max_size=6),
        junk,
    )


def config_dicts(moderate: bool = False, huge_ints: bool = True):
    """Random nested config dicts: a valid base (any subset of fields, every controller,
    mode, basis, z_source, ...) with up to three fields made extreme or invalid, and now
    and then an unknown key or a junk section. ``sim.t_end`` is always given (bounded)."""
    names = sorted(FIELDS)
    base = st.fixed_dictionaries(
        {"sim.t_end": FIELDS["sim.t_end"][1]},
        optional={n: _valid(*FIELDS[n]) for n in names if n != "sim.t_end"},
    )
    mutation = st.sampled_from(names).flatmap(
        lambda n: st.tuples(st.just(n), _bad_value(FIELDS[n][0], FIELDS[n][1], moderate, huge_ints))
    )
    mutations = st.one_of(
        st.just([]), st.lists(mutation, min_size=1, max_size=1),
        st.lists(mutation, min_size=1, max_size=3),
    )
    extra = st.one_of(
        [st.just({})] * 12 + [
            st.just({"bogus_section": {}}),
            st.just({"controller": {"Kp": 1.0}}),
            st.tuples(st.sampled_from(SECTIONS[:-1]), _junk(moderate, huge_ints)).map(
                lambda t: {t[0]: t[1]}),
        ]
    )

    def build(parts):
        flat, muts, more = parts
        flat = {**flat, **dict(muts)}
        d: dict = {}
        for path, v in flat.items():
            sec, name = path.split(".")
            d.setdefault(sec, {})[name] = v
        for sec, v in more.items():
            if isinstance(v, dict) and isinstance(d.get(sec), dict):
                d[sec] = {**d[sec], **v}
            else:
                d[sec] = v
        return d

    return st.tuples(base, mutations, extra).map(build)


def _as_float(v):
    try:
        if isinstance(v, (bool, str, bytes)) or v is None:
            return None
        x = float(v)
    except (TypeError, ValueError, OverflowError):
        return None
    return x


def bounded_work(d) -> bool:
    """Whether the config's run (if valid) takes at most MAX_WORK RK4 steps."""
    sim = d.get("sim", {})
    t_end = _as_float(sim.get("t_end", 12.0))
    if t_end is None or not (t_end > 0 and math.isfinite(t_end)):
        return True  # a ConfigError
    mode = sim.get("mode")
    sampled = isinstance(mode, str) and mode == "sampled"
    if sampled:
        rate = _as_float(sim.get("control_rate", 1000.0))
        sub = sim.get("substeps", 10)
        sub = sub if isinstance(sub, int) and not isinstance(sub, bool) else (
            int(sub) if isinstance(sub, float) and sub.is_integer() else 1)
        if rate is None or not (rate > 0 and math.isfinite(rate)):
            return True
        steps = t_end * rate
        work = _round_half_away(steps) * max(sub, 1) if math.isfinite(steps) else INF
    else:
        dt = _as_float(sim.get("dt", 1e-3))
        if dt is None or not (dt > 0 and math.isfinite(dt)):
            return True
        steps = t_end / dt
        work = _round_half_away(steps) if math.isfinite(steps) else INF
    return work <= MAX_WORK or not (steps <= 1e12)  # beyond 1e12 steps is a ConfigError


# GRIPCORE_FUZZ_EXAMPLES=5000 for a longer, random (not derandomized) exploration.
_EXPLORE = int(os.environ.get("GRIPCORE_FUZZ_EXAMPLES", "0"))
FUZZ = settings(
    max_examples=_EXPLORE or 100,
    deadline=None,
    derandomize=not _EXPLORE,
    database=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much,
                           HealthCheck.data_too_large],
)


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


# ------------------------------------------------------------------------ 2. validation

POSITIVE_AXIS = ["gripper.J_G", "gripper.gamma", "friction.sigma0", "friction.fc",
                 "friction.fs", "friction.vs"]
POSITIVE_SCALAR = ["reference.duration", "sim.dt", "sim.t_end", "sim.control_rate"]
GAIN_AXIS = ["controller.Kv", "controller.Lambda", "controller.Kf", "controller.Ki",
             "controller.Kfi", "controller.P", "controller.K"]
GAIN_SCALAR = ["controller.Gamma", "controller.eps", "controller.kappa"]
NON_NEGATIVE_AXIS = ["gripper.m", "friction.sigma1", "friction.fv", "contact.ks",
                     "force.desired", "noise.position", "noise.velocity", "noise.force",
                     "disturbance.frequency"]
FINITE_AXIS = ["contact.points", "reference.start", "reference.end", "disturbance.amplitude"]
OBSERVER_AXIS = ["observer.sigma0", "observer.fc", "observer.fs", "observer.vs"]
ALL_AXIS = POSITIVE_AXIS + GAIN_AXIS + NON_NEGATIVE_AXIS + FINITE_AXIS + OBSERVER_AXIS
ALL_SCALAR = POSITIVE_SCALAR + GAIN_SCALAR

SHORT = {"sim.t_end": 0.01}


def _bad(path, value, index=None):
    """The default config with one field changed: the ConfigError's text (raised at once,
    by replace(), and not first by simulate())."""
    cfg = gripcore.Config().replace_many(SHORT)
    if index is not None:
        base = cfg.get(path)
        if base is None:  # observer.* default to the plant's values, reference.end to
            base = cfg.get(  # the contact points
                "contact.points" if path == "reference.end" else "friction." + path.split(".")[1]
            )
        v = list(base) if isinstance(base, tuple) else [base] * 6
        v[index] = value
        value = v
    with pytest.raises(gripcore.ConfigError) as info:
        cfg.replace(path, value)
    assert isinstance(info.value, ValueError)
    return str(info.value)


@pytest.mark.parametrize("value", [0.0, -1.0, -2.5])
@pytest.mark.parametrize("path", POSITIVE_AXIS + POSITIVE_SCALAR + OBSERVER_AXIS)
def test_positive_fields_reject_zero_and_negative(path, value):
    msg = _bad(path, value)
    rule = ">= 1e-6 s" if path == "reference.duration" else "> 0"  # a_d goes as 1/duration^2
    assert path in msg and rule in msg and repr(value) in msg, msg


@pytest.mark.parametrize("path", POSITIVE_AXIS + OBSERVER_AXIS)
def test_per_axis_errors_name_the_index(path):
    msg = _bad(path, -1.0, index=3)
    assert f"{path}[3] (y2) must be > 0, got -1.0" in msg, msg


@pytest.mark.parametrize("path", GAIN_AXIS + GAIN_SCALAR + NON_NEGATIVE_AXIS)
def test_gains_and_non_negative_fields_reject_negative(path):
    msg = _bad(path, -0.5)
    assert path in msg and ">= 0" in msg and "-0.5" in msg, msg
    if path in GAIN_AXIS + NON_NEGATIVE_AXIS:
        msg = _bad(path, -0.5, index=5)
        assert f"{path}[5] (y3) must be >= 0, got -0.5" in msg, msg


@pytest.mark.parametrize("path", GAIN_AXIS + GAIN_SCALAR + ["gripper.m", "contact.ks"])
def test_zero_gains_are_allowed(path):
    gripcore.simulate(gripcore.Config().replace_many({**SHORT, path: 0.0}))


@pytest.mark.parametrize("value", [NAN, INF, -INF])
@pytest.mark.parametrize("path", ALL_AXIS + ALL_SCALAR)
def test_non_finite_numbers_are_rejected_naming_the_field(path, value):
    msg = _bad(path, value)
    assert path in msg and "must be finite" in msg, msg
    if path in ALL_AXIS:
        msg = _bad(path, value, index=2)
        assert f"{path}[2] (x2) must be finite" in msg, msg


@pytest.mark.parametrize("value", [NAN, INF])
def test_non_finite_design_matrix_entry_is_rejected(value):
    b = [[0.0] * 24 for _ in range(6)]
    b[1][3] = value
    msg = _bad("controller.B", b)
    assert "controller.B" in msg and "must be finite" in msg, msg


@pytest.mark.parametrize("path", ["sim.substeps", "sim.log_every"])
def test_substeps_and_log_every_must_be_at_least_one(path):
    msg = _bad(path, 0)
    assert path in msg and ">= 1" in msg and "0" in msg, msg
    msg = _bad(path, -1)
    assert path in msg, msg


@pytest.mark.parametrize(
    "path, value, words",
    [
        ("controller.kind", "PD", "critic"),
        ("controller.basis", "relu", "tanh"),
        ("controller.z_source", "measured", "observer"),
        ("friction.model", "coulomb", "lugre"),
        ("friction.sign", "reversed", "as-printed"),
        ("gripper.mass_formula", "paper", "reflected"),
        ("reference.kind", "spline", "min_jerk"),
        ("force.gate", "never", "always"),
        ("disturbance.kind", "gaussian", "noise"),
        ("sim.mode", "discrete", "sampled"),
    ],
)
def test_unknown_words_name_the_field_and_the_choices(path, value, words):
    msg = _bad(path, value)
    assert path in msg and repr(value) in msg and words in msg, msg


@pytest.mark.parametrize(
    "d, path",
    [
        ({"sim": {"t_end": "1"}}, "sim.t_end"),
        ({"sim": {"t_end": 0.01, "dt": None}}, "sim.dt"),
        ({"sim": {"t_end": 0.01}, "controller": {"Kv": [1.0] * 5}}, "controller.Kv"),
        ({"sim": {"t_end": 0.01}, "controller": {"Kv": [1, 2, "x", 4, 5, 6]}}, "controller.Kv[2]"),
        ({"sim": {"t_end": 0.01}, "friction": {"fc": {"a": 1}}}, "friction.fc"),
        ({"sim": {"t_end": 0.01}, "controller": {"B": [[0.0] * 24] * 5}}, "controller.B"),
        ({"sim": {"t_end": 0.01, "substeps": 1.5}}, "sim.substeps"),
        ({"sim": {"t_end": 0.01, "seed": -1}}, "sim.seed"),
        ({"sim": {"t_end": 0.01, "seed": 2**64}}, "sim.seed"),
        ({"sim": {"t_end": 0.01}, "controller": {"kind": 3}}, "controller.kind"),
        ({"sim": {"t_end": 0.01}, "controler": {}}, "controler"),
        ({"sim": {"t_end": 0.01, "dtt": 1e-3}}, "sim.dtt"),
    ],
)
def test_wrong_types_and_keys_name_the_field(d, path):
    with pytest.raises(gripcore.ConfigError) as info:
        gripcore.simulate(d)
    assert path in str(info.value), str(info.value)


def test_too_many_steps_are_config_errors_and_a_short_t_end_one_step():
    with pytest.raises(gripcore.ConfigError, match=r"sim\.t_end"):
        gripcore.simulate({"sim": {"t_end": 1e9, "dt": 1e-4}})
    # A t_end shorter than one step is one shorter step ending at t_end.
    for sim in ({"t_end": 1e-6}, {"t_end": 1e-6, "mode": "sampled"}):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", gripcore.GripcoreWarning)
            res = gripcore.simulate({"sim": sim})
        assert res.t.tolist() == [0.0, 1e-6]


# ------------------------------------------------------------------------ 3. reproducibility


def _noisy(seed, controller="critic", **extra):
    return gripcore.Config().replace_many({
        "controller.kind": controller,
        "sim.t_end": 0.5, "sim.log_every": 1, "sim.seed": seed,
        "noise.position": 1e-5, "noise.velocity": 1e-4, "noise.force": 1e-2,
        "disturbance.kind": "noise", "disturbance.amplitude": 0.05,
        **extra,
    })


@pytest.mark.parametrize("mode", ["continuous", "sampled"])
def test_same_seed_is_bit_identical_different_seed_differs(mode):
    extra = {"sim.mode": mode, "sim.substeps": 4}
    a, b = gripcore.simulate(_noisy(7, **extra)), gripcore.simulate(_noisy(7, **extra))
    assert_results_identical(a, b)
    c = gripcore.simulate(_noisy(8, **extra))
    assert not np.array_equal(a.q, c.q)
    assert not np.array_equal(a.tau, c.tau)
    # the noise is really there: a run without it differs too
    quiet = gripcore.simulate(_noisy(7, **extra).replace_many({
        "noise.position": 0.0, "noise.velocity": 0.0, "noise.force": 0.0,
        "disturbance.kind": "none"}))
    assert not np.array_equal(a.q, quiet.q)


def test_same_seed_is_bit_identical_inside_simulate_many():
    target = _noisy(7)
    others = [_noisy(s, c) for s, c in [(1, "pd"), (2, "pid"), (3, "exact"), (7, "pd")]]
    batch = gripcore.simulate_many([others[0], target, others[1], target, others[2],
                                    others[3]], threads=2)
    single = gripcore.simulate(target)
    assert_results_identical(batch[1], single)
    assert_results_identical(batch[3], single)
    for cfg, res in zip([others[0], others[1], others[2], others[3]],
                        [batch[0], batch[2], batch[4], batch[5]]):
        assert_results_identical(res, gripcore.simulate(cfg))
    different = gripcore.simulate_many([_noisy(8), target], threads=2)
    assert not np.array_equal(different[0].q, single.q)
    assert_results_identical(different[1], single)


# ------------------------------------------------------------------------ 4. threads


def test_eight_python_threads_match_serial_runs():
    kinds = ["critic", "pd", "pid", "exact"]
    cfgs = [
        _noisy(100 + i, kinds[i % 4]).replace_many({
            "sim.t_end": 2.0, "sim.log_every": 5,
            "sim.mode": "sampled" if i >= 4 else "continuous",
            "force.desired": 0.25 + 0.1 * i,
        })
        for i in range(8)
    ]
    serial = [gripcore.simulate(c) for c in cfgs]
    barrier = threading.Barrier(8)
    results: list = [None] * 8
    errors: list = []

    def work(i):
        try:
            barrier.wait(timeout=30)
            results[i] = gripcore.simulate(cfgs[i])
        except BaseException as e:  # noqa: BLE001 - reported below
            errors.append((i, e))

    for _ in range(2):
        threads = [threading.Thread(target=work, args=(i,)) for i in range(8)]
        for t in threads:
            t.start()
        for t in threads:
            t.join(timeout=120)
        assert not errors, errors
        for a, b in zip(serial, results):
            assert_results_identical(a, b)
        barrier.reset()


def test_threads_running_simulate_many_concurrently_match_serial_runs():
    cfgs = [_noisy(200 + i, "critic" if i % 2 else "pid") for i in range(4)]
    serial = [gripcore.simulate(c) for c in cfgs]
    out: list = [None] * 3
    errors: list = []

    def work(i):
        try:
            out[i] = gripcore.simulate_many(cfgs, threads=2)
        except BaseException as e:  # noqa: BLE001
            errors.append(e)

    threads = [threading.Thread(target=work, args=(i,)) for i in range(3)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(timeout=120)
    assert not errors, errors
    for batch in out:
        for a, b in zip(serial, batch):
            assert_results_identical(a, b)


# ------------------------------------------------------------------------ 5. Ctrl-C

LONG_PD = {"controller": {"kind": "pd"},
           "sim": {"dt": 1e-4, "t_end": 1e4, "log_every": 100000}}  # 1e8 steps

CHILD = textwrap.dedent(
    """
    import sys, time, warnings
    import gripcore
    warnings.simplefilter("ignore")
    cfg = {cfg!r}
    print("started", flush=True)
    t0 = time.monotonic()
    try:
        {call}
    except KeyboardInterrupt:
        print("interrupted", time.monotonic() - t0, flush=True)
        sys.exit(0)
    print("finished", time.monotonic() - t0, flush=True)
    sys.exit(1)
    """
)

def _interrupt(cfg, call, wait=1.0, bound=5.0, timeout=8.0):
    """Start a child running ``call``, SIGINT it after ``wait`` s; returns the latency."""
    code = CHILD.format(cfg=cfg, call=call)
    p = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    try:
        assert p.stdout.readline().strip() == "started"
        time.sleep(wait)  # well inside the run (import is done, the call has begun)
        assert p.poll() is None, "the child ended before SIGINT"
        sent = time.monotonic()
        p.send_signal(signal.SIGINT)
        ready, _, _ = select.select([p.stdout], [], [], timeout)
        latency = time.monotonic() - sent
        assert ready, f"no answer {timeout} s after SIGINT"
        line = p.stdout.readline().split()
        rc = p.wait(timeout=30)
    finally:
        if p.poll() is None:
            p.kill()
            p.wait()
    assert line and line[0] == "interrupted", (line, p.stderr.read()[-500:])
    in_call = float(line[1])
    assert in_call >= wait * 0.9, f"SIGINT arrived before the call ({in_call} s)"
    assert rc == 0
    assert latency < bound, f"Ctrl-C took {latency:.2f} s"
    return latency


@pytest.mark.parametrize("kind", ["pd", "critic"])
def test_ctrl_c_interrupts_simulate(kind):
    lat = _interrupt({**LONG_PD, "controller": {"kind": kind}}, "gripcore.simulate(cfg)")
    print(f"\nCtrl-C latency, simulate ({kind}, continuous, 1e8 steps): {lat * 1000:.0f} ms")


def test_ctrl_c_interrupts_simulate_many():
    cfgs = [LONG_PD, {**LONG_PD, "controller": {"kind": "critic"}}]
    lat = _interrupt(cfgs, "gripcore.simulate_many(cfg, threads=2)")
    print(f"\nCtrl-C latency, simulate_many (pd + critic, threads=2): {lat * 1000:.0f} ms")


def test_fixed_ctrl_c_interrupts_a_sampled_run_with_many_substeps():
    cfg = {"sim": {"mode": "sampled", "control_rate": 10.0, "substeps": 100000,
                   "t_end": 1e6, "log_every": 100000}}
    _interrupt(cfg, "gripcore.simulate(cfg)", bound=5.0)


# ------------------------------------------------------------------------ 6. memory


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="ru_maxrss in KiB: Linux")
def test_long_run_has_bounded_peak_memory():
    """1e7 steps, 10001 samples logged (15 columns: about 7 MB): the peak RSS must not grow
    with the number of steps. The child is started through ``sh`` (which forks it): on Linux
    a process's ru_maxrss starts at its parent's RSS at fork (it survives execve), so a
    child forked by pytest directly would start at pytest's RSS and hide any growth."""
    code = textwrap.dedent(
        """
        import resource, warnings
        import gripcore
        warnings.simplefilter("ignore")
        def hwm():
            return int([l.split()[1] for l in open("/proc/self/status") if l.startswith("VmHWM")][0])
        base, base_hwm = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss, hwm()
        res = gripcore.simulate({"controller": {"kind": "pd"},
                                 "sim": {"dt": 1e-4, "t_end": 1000.0, "log_every": 1000}})
        peak, peak_hwm = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss, hwm()
        print(base, peak, base_hwm, peak_hwm, len(res.t))
        """
    )
    p = subprocess.run(["/bin/sh", "-c", '"$0" -c "$1"; rc=$?; exit $rc', sys.executable, code],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr[-500:]
    base, peak, base_hwm, peak_hwm, n = map(int, p.stdout.split())
    assert n == 10**7 // 1000 + 1
    growth_mb, hwm_growth_mb = (peak - base) / 1024, (peak_hwm - base_hwm) / 1024
    print(f"\npeak RSS (ru_maxrss) after import {base / 1024:.1f} MB, after 1e7 steps "
          f"{peak / 1024:.1f} MB: growth {growth_mb:.1f} MB (VmHWM: {hwm_growth_mb:.1f} MB)")
    assert base < 200 * 1024, "the baseline is not the child's own (ru_maxrss inherited?)"
    assert growth_mb < 50, f"peak RSS grew by {growth_mb:.1f} MB"
    assert hwm_growth_mb < 50, f"VmHWM grew by {hwm_growth_mb:.1f} MB"
