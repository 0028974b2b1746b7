""":class:`GraspVectorEnv`: ``n`` grippers stepped in one core call each period.

The controllers are one :class:`gripcore.ControllerBatch`, the plants one
:class:`gripcore.PlantBatch` (the GIL released, the plants shared out over ``threads``):
row ``i`` is what a :class:`~gripcore.gym.GraspEnv` with the same episode config gives.
``reset()`` draws every sub-environment's object (``objects``) and noise seed; an episode
that ends is reset on the next ``step`` (Gymnasium's next-step autoreset), with the same
object and a fresh noise seed. The controllers get no true bristle state: a critic must
take ``z`` from its observer (``controller.z_source = "observer"``), and ``exact`` is not
offered.
"""

from __future__ import annotations

from typing import Any

import gymnasium
import numpy as np
from gymnasium import spaces
from gymnasium.vector import AutoresetMode
from gymnasium.vector.utils import batch_space

from .. import _core
from ._env import DAMAGE_DEPTH, episode_config, judge, prepare
from ._spaces import N_OBS, Scales, observe, stack

__all__ = ["GraspVectorEnv"]


class GraspVectorEnv(gymnasium.vector.VectorEnv):
    """``num_envs`` grasping environments in one (see the module's doc; the arguments are
    :class:`~gripcore.gym.GraspEnv`'s, and ``threads`` for the plants)."""

    metadata = {"render_modes": [], "autoreset_mode": AutoresetMode.NEXT_STEP}

    def __init__(self, num_envs: int = 64, config: Any = None, base: str | None = "pd",
                 objects: Any = None, action_scale: float | None = None,
                 damage_depth: float = DAMAGE_DEPTH, threads: int | None = None) -> None:
        if isinstance(num_envs, bool) or not isinstance(num_envs, int) or num_envs < 1:
            raise ValueError(f"num_envs must be a positive integer, got {num_envs!r}")
        self.config, self.steps, self.period = prepare(config, base)
        if self.config.get("controller.kind") == "exact" or (
            self.config.get("controller.kind") == "critic"
            and self.config.get("controller.z_source") == "true"
        ):
            raise ValueError(
                "the vector env gives its controllers no true bristle state or friction: use "
                "base='pd', 'pid', None, or a critic with controller.z_source = 'observer'"
            )
        self.num_envs, self.base, self.objects, self.threads = num_envs, base, objects, threads
        scale = (5.0 if base is not None else 50.0) if action_scale is None else float(action_scale)
        self.action_scale, self.damage_depth = scale, float(damage_depth)
        self.single_observation_space = spaces.Box(-np.inf, np.inf, (N_OBS,), np.float64)
        self.single_action_space = spaces.Box(-1.0, 1.0, (6,), np.float64)
        self.observation_space = batch_space(self.single_observation_space, num_envs)
        self.action_space = batch_space(self.single_action_space, num_envs)
        self.episodes: list[Any] = []

    def reset(self, *, seed: Any = None, options: dict[str, Any] | None = None) -> Any:
        super().reset(seed=seed)
        obj = (options or {}).get("object", self.objects)
        cfgs = [episode_config(self.config, obj, self.np_random) for _ in range(self.num_envs)]
        self.episodes = cfgs
        self.scales = stack([Scales.of(c) for c in cfgs])
        self.controllers = _core.ControllerBatch(cfgs)
        self.fresh = self.controllers.state
        self.plants = _core.PlantBatch(cfgs, threads=self.threads)
        self.q, self.v, self.force = self.plants.reset()
        self.k = np.zeros(self.num_envs, dtype=np.int64)
        self.done = np.zeros(self.num_envs, dtype=bool)
        return self._observe(), {"seed": np.array([c.sim.seed for c in cfgs], dtype=np.uint64)}

    def _setpoint(self) -> Any:
        return self.controllers.setpoint(self.k * self.period)

    def _observe(self) -> np.ndarray:
        sp = self._setpoint()
        return observe(self.scales, self.q, self.v, self.force, sp["q"], sp["lambda_d"])

    def _reset_done(self, idx: np.ndarray) -> None:
        """Sub-environments ``idx`` back at their start, a fresh noise seed each."""
        seeds = [int(self.np_random.integers(0, 2**63 - 1)) for _ in idx]
        state = self.controllers.state
        for i in idx:
            state[i] = self.fresh[i]
        self.controllers.state = state
        q, v, force = self.plants.reset([int(i) for i in idx], seeds)
        self.q[idx], self.v[idx], self.force[idx] = q[idx], v[idx], force[idx]
        self.k[idx] = 0

    def step(self, actions: Any) -> Any:
        if not self.episodes:
            raise RuntimeError("call reset() before step()")
        a = np.clip(np.asarray(actions, dtype=np.float64).reshape(self.num_envs, 6), -1.0, 1.0)
        # Every plant and controller steps in the one call; those whose episode ended at
        # the last step are then reset, and this step's outcome for them is that reset.
        t = self.k * self.period
        if self.base is not None:
            tau = self.controllers.update(t, self.q, self.v, self.force).tau
            tau = tau + self.action_scale * a if a.any() else tau
        else:
            tau = self.action_scale * a
        self.q, self.v, self.force = self.plants.step(tau, self.period)
        self.k += 1
        ended = np.flatnonzero(self.done)
        if len(ended):
            self._reset_done(ended)
        live = ~self.done
        obs = self._observe()
        q_d = self._setpoint()["q"]
        r, diverged, damaged = judge(self.scales, self.q, self.force, q_d, obs, self.period,
                                     self.damage_depth)
        terminated = (diverged | damaged) & live
        truncated = (self.k >= self.steps) & live & ~terminated
        self.done = terminated | truncated
        obs = np.nan_to_num(obs, nan=0.0, posinf=0.0, neginf=0.0)
        return obs, np.where(live, r, 0.0), terminated, truncated, {"diverged": diverged & live}
