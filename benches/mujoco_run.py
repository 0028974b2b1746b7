"""How long a 12 s paper Case 2 run takes in MuJoCo (target: about 1 s with RK4 at 1 ms
and a 1 kHz controller), and the agreement figures of ``gripcore.mujoco.compare`` over
both paper cases, pd, pid and the critic (observer), friction off and LuGre.

Run: ``python benches/mujoco_run.py [--agreement]`` (needs ``gripcore[mujoco]``; gripcore
built optimised).
"""

from __future__ import annotations

import argparse
import statistics
import time
import warnings

import gripcore
import gripcore.mujoco as gm

warnings.simplefilter("ignore", gripcore.GripcoreWarning)


def timing(repeats: int = 5) -> None:
    cfg = gripcore.presets.paper_case2(controller="critic").replace_many(
        {"sim.mode": "sampled", "controller.z_source": "observer"})
    for contact in ("limit", "native"):
        times = []
        for _ in range(repeats + 1):
            t0 = time.perf_counter()
            gm.simulate(cfg, contact=contact)
            times.append(time.perf_counter() - t0)
        print(f"12 s Case 2, critic, RK4 1 ms, contact {contact}: median "
              f"{statistics.median(times[1:]):.3f} s over {repeats} runs (min {min(times[1:]):.3f} s)")
    builtin = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        gripcore.simulate(cfg)
        builtin.append(time.perf_counter() - t0)
    print(f"the same run with gripcore's own plant: {statistics.median(builtin):.3f} s")


def agreement() -> None:
    print("case         law     friction  integrator  max|dq| m   final|dλ| N")
    for case in ("paper_case1", "paper_case2"):
        for kind in ("pd", "pid", "critic"):
            for friction in ("none", "lugre"):
                cfg = gripcore.presets.get(case, kind).replace_many(
                    {"controller.z_source": "observer", "friction.model": friction})
                for integrator in ("RK4", "Euler"):
                    a = gm.compare(cfg, integrator=integrator)
                    print(f"{case:12s} {kind:7s} {friction:9s} {integrator:10s}  "
                          f"{a.max_q_error:9.2e}  {a.final_force_error:9.2e}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--agreement", action="store_true", help="also the agreement table (~1 min)")
    args = ap.parse_args()
    timing()
    if args.agreement:
        agreement()


if __name__ == "__main__":
    main()
