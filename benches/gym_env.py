"""Steps per second of gripcore's Gymnasium environments (``pip install '.[gym]'``).

    python benches/gym_env.py [--seconds 3] [--envs 64] [--threads 2]

An env step is one control period: the base law's update and ``sim.substeps`` (10) RK4
steps of the plant. It times, on paper Case 2 (sampled mode, ``pd`` base, zero residual):

- ``GraspEnv``: ``env.step`` in a Python loop (target 50,000 steps/s);
- ``GraspVectorEnv(64)``: the 64-plant vector env, its plants on ``--threads`` threads
  (target 300,000 env-steps/s on a 2-core machine);
- the core alone for comparison: ``Plant.step`` and ``PlantBatch.step``.

Timings depend on the machine's load: on a shared machine quote the ratios, and the best
of the repeats printed here.
"""

from __future__ import annotations

import argparse
import os
import time
import warnings

import numpy as np

import gripcore
import gripcore.gym


def rate(fn, seconds: float, per_call: int) -> float:
    """Best steps/s over repeats of about ``seconds / 3`` each."""
    best = 0.0
    for _ in range(3):
        n, start = 0, time.perf_counter()
        while (elapsed := time.perf_counter() - start) < seconds / 3:
            fn()
            n += 1
        best = max(best, n * per_call / elapsed)
    return best


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=3.0)
    ap.add_argument("--envs", type=int, default=64)
    ap.add_argument("--threads", type=int, default=2)
    args = ap.parse_args()
    warnings.simplefilter("ignore", gripcore.GripcoreWarning)
    cfg = gripcore.presets.paper_case2("pd").replace("sim.t_end", 1000.0)
    env = gripcore.gym.GraspEnv(cfg)
    env.reset(seed=0)
    zero = np.zeros(6)
    one = rate(lambda: env.step(zero), args.seconds, 1)
    vec = gripcore.gym.GraspVectorEnv(args.envs, config=cfg, threads=args.threads)
    vec.reset(seed=0)
    zeros = np.zeros((args.envs, 6))
    many = rate(lambda: vec.step(zeros), args.seconds, args.envs)
    sampled = cfg.replace("sim.mode", "sampled")
    plant = gripcore.Plant(sampled)
    plant.reset()
    core_one = rate(lambda: plant.step(zero, 1e-3), args.seconds, 1)
    batch = gripcore.PlantBatch([sampled] * args.envs, threads=args.threads)
    batch.reset()
    core_many = rate(lambda: batch.step(zeros, 1e-3), args.seconds, args.envs)
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"machine: {os.cpu_count()} cores, load average {load:.1f} (shared: figures vary)")
    print(f"GraspEnv.step:                 {one:12,.0f} steps/s      [target 50,000]")
    print(f"GraspVectorEnv({args.envs}).step:      {many:12,.0f} env-steps/s  [target 300,000]"
          f" ({args.threads} threads)")
    print(f"Plant.step (core, 10 RK4):     {core_one:12,.0f} steps/s")
    print(f"PlantBatch({args.envs}).step (core):   {core_many:12,.0f} plant-steps/s")


if __name__ == "__main__":
    main()
