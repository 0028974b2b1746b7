"""gripcore as a Gymnasium environment (``pip install 'gripcore[gym]'``).

    import gymnasium, gripcore.gym
    from gripcore.sample import LogUniform
    env = gymnasium.make("gripcore/Grasp-v0", config="paper_case2", base="pd",
                         objects={"contact.ks": LogUniform(100, 1000)})
    obs, info = env.reset(seed=0)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
    vec = gripcore.gym.GraspVectorEnv(64, config="paper_case2")   # 64 plants, one core call

Spaces (:mod:`gripcore.gym._spaces` has the scales and the reward's formula):

- observation: 30 float64 numbers, ``q, v, force, q_d, lambda_d`` per axis, scaled by the
  longest path ``L`` (positions, from the path's start), ``L / duration`` (velocity) and
  the largest ``lambda_d`` (forces);
- action: ``[-1, 1]^6``, times ``action_scale`` N: a residual torque on the ``base``
  law's (``"pd"``, ``"critic"``, ``"pid"``, ``"exact"``) or, with ``base=None``, the torque;
  finite values beyond the box are clipped, NaN, inf or a wrong size is a ValueError;
- reward: ``-dt`` times the tracking error over the settling band, the force error over
  ``lambda_d`` and the penetration over the band (the paper's claims as running costs);
- ``terminated`` when the state diverges or a finger is ``damage_depth`` (10 mm) inside
  the object; ``truncated`` at ``sim.t_end``. An episode is ``t_end * control_rate`` steps
  of one control period each (a ``step`` after the episode ended is a RuntimeError until
  ``reset``); ``info["config"]`` (from ``reset``) is the episode's config:
  with a zero residual the episode is ``gripcore.simulate`` of it in sampled mode, bit for
  bit.
"""

from __future__ import annotations

try:
    import gymnasium
except ImportError as e:  # pragma: no cover - depends on the environment
    raise ImportError("gripcore.gym needs gymnasium: pip install 'gripcore[gym]'") from e

from ._env import BASES, DAMAGE_DEPTH, GraspEnv
from ._vector import GraspVectorEnv

__all__ = ["BASES", "DAMAGE_DEPTH", "ENV_ID", "GraspEnv", "GraspVectorEnv"]

ENV_ID = "gripcore/Grasp-v0"
"""The registered id: ``gymnasium.make(ENV_ID, config=..., base=...)``."""

if ENV_ID not in gymnasium.registry:
    gymnasium.register(
        id=ENV_ID,
        entry_point="gripcore.gym._env:GraspEnv",
        vector_entry_point="gripcore.gym._vector:GraspVectorEnv",
        disable_env_checker=False,
    )
