""":class:`GraspVectorEnv`: ``n`` grippers advanced in one core call each period.

Every sub-environment is a closed loop of the core's ``GraspBatch``: one call per step
has every controller read its plant's sensors and update, adds the action's residual,
and steps every plant, on ``threads`` threads with the GIL released. Row ``i`` is what a
:class:`~gripcore.gym.GraspEnv` with the same episode config gives, to the bit.
``reset()`` draws every sub-environment's object (``objects``) and noise seed; an episode
that ends is reset on the next ``step`` (Gymnasium's next-step autoreset), with the same
object and a fresh noise seed.
"""

from __future__ import annotations

from typing import Any

import gymnasium
import numpy as np
from gymnasium import spaces
from gymnasium.vector import AutoresetMode
from gymnasium.vector.utils import batch_space

from .. import _core
from ._checks import as_action, check_objects, object_option, positive
from ._env import DAMAGE_DEPTH, episode_config, judge, prepare
from ._spaces import N_OBS, Scales, stack

__all__ = ["GraspVectorEnv"]


class GraspVectorEnv(gymnasium.vector.VectorEnv):
    """``num_envs`` grasping environments in one (see the module's doc; the arguments are
    :class:`~gripcore.gym.GraspEnv`'s, and ``threads`` for the core's step)."""

    metadata = {"render_modes": [], "autoreset_mode": AutoresetMode.NEXT_STEP}

    def __init__(self, num_envs: int = 64, config: Any = None, base: str | None = "pd",
                 objects: Any = None, action_scale: float | None = None,
                 damage_depth: float = DAMAGE_DEPTH, threads: int | None = None) -> None:
        if isinstance(num_envs, bool) or not isinstance(num_envs, int) or num_envs < 1:
            raise ValueError(f"num_envs must be a positive integer, got {num_envs!r}")
        self.config, self.steps, self.period = prepare(config, base)
        self.num_envs, self.base, self.objects, self.threads = num_envs, base, objects, threads
        check_objects(self.config, objects)
        default = 5.0 if base is not None else 50.0
        self.action_scale = default if action_scale is None else positive("action_scale", action_scale)
        self.damage_depth = positive("damage_depth", damage_depth)
        self.single_observation_space = spaces.Box(-np.inf, np.inf, (N_OBS,), np.float64)
        self.single_action_space = spaces.Box(-1.0, 1.0, (6,), np.float64)
        self.observation_space = batch_space(self.single_observation_space, num_envs)
        self.action_space = batch_space(self.single_action_space, num_envs)
        self.episodes: list[Any] = []

    def reset(self, *, seed: Any = None, options: dict[str, Any] | None = None) -> Any:
        super().reset(seed=seed)
        obj = object_option(options, self.objects)
        cfgs = [episode_config(self.config, obj, self.np_random) for _ in range(self.num_envs)]
        if self.base is None:  # the torque is the action alone: a law of zero gains
            cfgs = [c.replace_many({"controller.kind": "pd", "controller.Kv": 0.0,
                                    "controller.Lambda": 0.0, "controller.Kf": 0.0,
                                    "force.gate": "off"}) for c in cfgs]
        self.episodes = cfgs
        self.scales = stack([Scales.of(c) for c in cfgs])
        self._offset, self._inv = self.scales.offset, self.scales.inv
        self.loops = _core.GraspBatch(cfgs, threads=self.threads)
        self.done = np.zeros(self.num_envs, dtype=bool)
        obs, _ = self._observe(self.loops.raw())
        return obs, {"seed": np.array([c.sim.seed for c in cfgs], dtype=np.uint64)}

    def _observe(self, raw: np.ndarray) -> Any:
        """The scaled observation from the core's ``(n, 30)`` raw rows (the layout of
        :func:`~gripcore.gym._spaces.observe`), and the views the reward reads."""
        return (raw - self._offset) * self._inv, (raw[:, :6], raw[:, 12:18], raw[:, 18:24])

    def step(self, actions: Any) -> Any:
        if not self.episodes:
            raise RuntimeError("call reset() before step()")
        a = as_action(actions, (self.num_envs, 6))
        # Every loop steps in the one call; those whose episode ended at the last step
        # are then reset, and this step's outcome for them is that reset.
        raw = self.loops.step(a, self.action_scale)
        ended = np.flatnonzero(self.done)
        if len(ended):
            seeds = [int(self.np_random.integers(0, 2**63 - 1)) for _ in ended]
            self.loops.reset([int(i) for i in ended], seeds)
            raw = self.loops.raw()
        live = ~self.done
        obs, (q, force, q_d) = self._observe(raw)
        r, diverged, damaged = judge(self.scales, q, force, q_d, obs, self.period,
                                     self.damage_depth)
        taken = np.asarray(self.loops.taken)
        terminated = (diverged | damaged) & live
        truncated = (taken >= self.steps) & live & ~terminated
        self.done = terminated | truncated
        if diverged.any():
            obs = np.nan_to_num(obs, nan=0.0, posinf=0.0, neginf=0.0)
        return obs, np.where(live, r, 0.0), terminated, truncated, {"diverged": diverged & live}
