"""A hostile agent on the Gymnasium environments: actions of the wrong size or kind,
NaN and inf, huge values, stepping an ended episode, reset options that are not a dict,
bad constructor numbers. Each is an error naming the argument, never a NaN made zero."""

from __future__ import annotations

import numpy as np
import pytest

import gripcore

pytest.importorskip("gymnasium")
import gripcore.gym as ggym  # noqa: E402

CFG = gripcore.presets.paper_case2("pd").replace("sim.t_end", 0.01)


@pytest.fixture
def env():
    e = ggym.GraspEnv(config=CFG)
    e.reset(seed=0)
    return e


@pytest.mark.parametrize("action, rule", [
    (np.zeros(3), r"action must have shape \(6,\), got shape \(3,\)"),
    (None, "action must be real numbers"),
    ("abc", "action must be real numbers"),
    (["a"] * 6, "action must be real numbers"),
    (np.ones(6) * 1j, "action must be real numbers"),
    (np.full(6, np.nan), "action must be finite"),
    (np.array([0, 0, np.inf, 0, 0, 0]), "action must be finite"),
    ([0.0] * 5 + [float("-inf")], "action must be finite"),
])
def test_bad_actions_are_refused_by_name(env, action, rule):
    k = env.k
    with pytest.raises(ValueError, match=rule):
        env.step(action)
    assert env.k == k  # the plant did not step


def test_huge_actions_are_clipped_to_the_box(env):
    twin = ggym.GraspEnv(config=CFG)
    twin.reset(seed=0)
    _, r1, *_, i1 = env.step(np.full(6, 1e300))
    _, r2, *_, i2 = twin.step(np.ones(6))
    np.testing.assert_array_equal(i1["tau"], i2["tau"])
    assert r1 == r2


def test_other_real_dtypes_equal_float64(env):
    twin = ggym.GraspEnv(config=CFG)
    twin.reset(seed=0)
    out_i = env.step(np.array([1, 0, -1, 0, 1, 0], dtype=np.int8))
    out_f = twin.step(np.array([1.0, 0.0, -1.0, 0.0, 1.0, 0.0]))
    np.testing.assert_array_equal(out_i[0], out_f[0])


def test_step_after_the_episode_ended_is_refused():
    e = ggym.GraspEnv(config=CFG)
    e.reset(seed=1)
    for _ in range(e.steps):
        _, _, term, trunc, _ = e.step(np.zeros(6))
    assert trunc and not term
    with pytest.raises(RuntimeError, match=r"episode has ended \(truncated.*call reset"):
        e.step(np.zeros(6))
    e.reset(seed=1)  # a reset starts a new one
    e.step(np.zeros(6))


def test_step_after_damage_is_refused():
    e = ggym.GraspEnv(config=CFG.replace("sim.t_end", 1.0), base=None, damage_depth=1e-4)
    e.reset(seed=1)
    term = trunc = False
    while not (term or trunc):
        _, _, term, trunc, info = e.step(np.ones(6))
    assert term and info["damaged"]
    with pytest.raises(RuntimeError, match=r"episode has ended \(damaged"):
        e.step(np.ones(6))


@pytest.mark.parametrize("options", [[1], "object", 3])
def test_reset_options_that_are_not_a_dict(options):
    e = ggym.GraspEnv(config=CFG)
    with pytest.raises(TypeError, match=r"reset\(options=\.\.\.\) must be a dict"):
        e.reset(options=options)
    v = ggym.GraspVectorEnv(2, config=CFG)
    with pytest.raises(TypeError, match=r"reset\(options=\.\.\.\) must be a dict"):
        v.reset(options=options)


def test_reset_options_none_and_empty_are_the_default_object(env):
    a = env.reset(seed=4, options=None)[1]["config"]
    b = env.reset(seed=4, options={})[1]["config"]
    assert a.to_toml() == b.to_toml()


@pytest.mark.parametrize("kw, name", [
    ({"damage_depth": float("nan")}, "damage_depth"),
    ({"damage_depth": -1.0}, "damage_depth"),
    ({"damage_depth": 0.0}, "damage_depth"),
    ({"damage_depth": "deep"}, "damage_depth"),
    ({"action_scale": "big"}, "action_scale"),
    ({"action_scale": True}, "action_scale"),
    ({"action_scale": float("inf")}, "action_scale"),
])
def test_constructor_numbers_are_checked(kw, name):
    for cls in (ggym.GraspEnv, lambda **k: ggym.GraspVectorEnv(2, **k)):
        with pytest.raises(ValueError, match=f"{name} must be a finite number > 0"):
            cls(config=CFG, **kw)


def test_vector_env_refuses_bad_actions_by_name():
    v = ggym.GraspVectorEnv(2, config=CFG)
    v.reset(seed=0)
    with pytest.raises(ValueError, match=r"action must have shape \(2, 6\), got shape \(6,\)"):
        v.step(np.zeros(6))
    with pytest.raises(ValueError, match="action must be finite"):
        v.step(np.full((2, 6), np.nan))
    with pytest.raises(ValueError, match="action must be real numbers"):
        v.step("a")
    # A huge action is the box's edge, as in GraspEnv.
    twin = ggym.GraspVectorEnv(2, config=CFG)
    twin.reset(seed=0)
    np.testing.assert_array_equal(v.step(np.full((2, 6), -1e300))[0],
                                  twin.step(-np.ones((2, 6)))[0])


@pytest.mark.parametrize("objects, error, words", [
    (5, TypeError, "objects must be a sample spec or a dict of overrides"),
    ({"contact.nope": 1.0}, gripcore.ConfigError, "contact.nope"),
    ({"contact.ks": "uniform:1"}, gripcore.ConfigError, "contact.ks"),
])
def test_constructor_objects_are_checked_before_any_reset(objects, error, words):
    # Before: accepted, then refused at reset() as "options['object']".
    with pytest.raises(error, match=words):
        ggym.GraspEnv(config=CFG, objects=objects)
    with pytest.raises(error, match=words):
        ggym.GraspVectorEnv(2, config=CFG, objects=objects)
