"""Reliability of validation: every field's rule rejects what it must, naming the field,
the axis and the rule, and accepts its edge values."""

from __future__ import annotations

import warnings

import pytest

import gripcore
from reliability_checks import INF, NAN

pytestmark = pytest.mark.filterwarnings("ignore::gripcore.GripcoreWarning")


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
