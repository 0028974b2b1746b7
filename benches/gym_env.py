"""Steps per second of gripcore's Gymnasium environments (``pip install '.[gym]'``).

    python benches/gym_env.py [--seconds 3] [--envs 64] [--threads 2]

An env step is one control period: the base law's update and ``sim.substeps`` (10) RK4
steps of the plant. It times, on paper Case 2 (sampled mode, ``pd`` base, zero residual):

- ``GraspEnv``: ``env.step`` in a Python loop (target 50,000 steps/s);
- ``GraspVectorEnv(64)``: the 64-plant vector env, its plants on ``--threads`` threads
  (target 300,000 env-steps/s on a 2-core machine);
- the core alone for comparison: ``Plant.step`` (one plant period) and
  ``GraspBatch.step`` (64 closed loops, what the vector env calls).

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


def rate(fn, seconds: float, per_call: int) -> tuple[float, float]:
    """Best steps per wall second, and steps per CPU second of this process (all its
    threads: ``time.process_time``), over repeats of about ``seconds / 3`` each. On a
    loaded machine the CPU rate is the steadier figure: it is what an idle core gives."""
    best, best_cpu = 0.0, 0.0
    for _ in range(3):
        n, start, cpu = 0, time.perf_counter(), time.process_time()
        while (elapsed := time.perf_counter() - start) < seconds / 3:
            fn()
            n += 1
        used = max(time.process_time() - cpu, 1e-9)
        best, best_cpu = max(best, n * per_call / elapsed), max(best_cpu, n * per_call / used)
    return best, best_cpu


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
    batch = gripcore._core.GraspBatch([sampled] * args.envs, threads=args.threads)
    core_many = rate(lambda: batch.step(zeros, 0.0), args.seconds, args.envs)
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"machine: {os.cpu_count()} cores, load average {load:.1f} (shared: figures vary)")
    print("                                 per wall s   per CPU s   (steps)")
    rows = [
        ("GraspEnv.step [target 50,000]", one),
        (f"GraspVectorEnv({args.envs}) [300,000]", many),
        ("Plant.step (core, 10 RK4)", core_one),
        (f"GraspBatch({args.envs}).step (core)", core_many),
    ]
    for name, (wall, cpu) in rows:
        print(f"{name:32s} {wall:11,.0f} {cpu:11,.0f}")
    print(f"ratios (wall): GraspEnv / Plant.step {one[0] / core_one[0]:.2f}; vector env / "
          f"GraspBatch {many[0] / core_many[0]:.2f}; {args.threads} threads for the batches")


if __name__ == "__main__":
    main()
