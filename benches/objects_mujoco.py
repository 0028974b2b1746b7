"""gripcore's plant against a fixed frictionless disc, beside MuJoCo's fingertip spheres
against a cylinder (``gripcore.mujoco``'s ``contact="native"``, the same disc, the same
stiffness along the normal), each driven by the same controller in sampled mode.

    .venv/bin/python benches/objects_mujoco.py [--t-end 10.5]

The normal setpoint is used on both (MuJoCo's plant takes its per-axis components as
``force.desired``): with the paper's per-axis setpoint the fingers slide off the disc, an
unstable motion in which any two integrators part (see docs/objects.md).
"""

from __future__ import annotations

import argparse
import warnings

import numpy as np

import gripcore
import gripcore.mujoco as gm


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--t-end", type=float, default=10.5)
    args = ap.parse_args()
    warnings.simplefilter("ignore", gripcore.GripcoreWarning)
    print("| controller | max abs q difference (m) | final force difference (N) |")
    print("|---|---:|---:|")
    for kind in ("pd", "pid", "critic", "exact"):
        base = gripcore.presets.paper_case2(kind).replace_many({
            "sim.mode": "sampled", "sim.control_rate": 1000.0, "sim.substeps": 1,
            "sim.t_end": args.t_end, "sim.log_every": 10})
        disc = base.replace_many({"object.shape": "disc", "object.radius": 0.03,
                                  "force.setpoint": "normal"})
        ours = gripcore.simulate(disc)
        walls = base.replace_many({"force.desired": [float(x) for x in ours.force_des[0]]})
        theirs = gm.simulate(walls, contact="native")
        dq = float(np.abs(ours.q - theirs.q).max())
        df = float(np.abs(ours.force[-1] - theirs.force[-1]).max())
        print(f"| {kind} | {dq:.2e} | {df:.2e} |")


if __name__ == "__main__":
    main()
