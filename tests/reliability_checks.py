"""The reliability suite's checks and strategies: what every outcome of a run must be (a
result with finite arrays of the planned length, or a documented error naming the field),
and hypothesis strategies of config dicts with junk and extreme values whose work is
bounded. Used by ``test_reliability*.py``."""

from __future__ import annotations

import math
import os
import re
import sys

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import event as _hypothesis_event
from hypothesis.control import currently_in_test_context
from hypothesis import strategies as st

import gripcore
from conftest import ARRAY_KEYS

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
