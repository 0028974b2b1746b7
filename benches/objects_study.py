"""Which controllers keep a grasp of a disc, with the paper's per-axis force setpoint and
with the setpoint along the normal: a table over disc sizes, offsets and surface friction.

    .venv/bin/python benches/objects_study.py [--t-end 16] [--markdown]

Every run is paper Case 2 (the paper's gains, lambda_d = 0.5 N) against a fixed disc;
"held" is the grasp metric ``grasp_held`` (all three fingers touch from the instant the
grasp is made to the end), "slip" the largest finger's slip distance along the surface.
"""

from __future__ import annotations

import argparse
import itertools

import numpy as np

import gripcore

CONTROLLERS = ("pd", "pid", "critic", "exact")
SETPOINTS = ("axes", "normal")
DISCS = ((0.03, 0.0, 0.0), (0.02, 0.0, 0.0), (0.04, 0.0, 0.0), (0.03, 0.005, 0.0),
         (0.03, 0.0, -0.005))
FRICTION = (0.0, 0.5)


def configs(t_end: float) -> list[tuple[tuple, gripcore.Config]]:
    out = []
    for (r, cx, cy), mu, setpoint, kind in itertools.product(DISCS, FRICTION, SETPOINTS,
                                                            CONTROLLERS):
        cfg = gripcore.presets.paper_case2(kind).replace_many({
            "object.shape": "disc", "object.radius": r, "object.centre_x": cx,
            "object.centre_y": cy, "object.mu": mu, "force.setpoint": setpoint,
            "sim.t_end": t_end, "sim.log_every": 20,
        })
        out.append(((r, cx, cy, mu, setpoint, kind), cfg))
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--t-end", type=float, default=16.0)
    ap.add_argument("--markdown", action="store_true")
    args = ap.parse_args()
    runs = configs(args.t_end)
    results = gripcore.simulate_many([c for _, c in runs], on_error="return")
    table: dict[tuple, dict[str, str]] = {}
    for (key, _), res in zip(runs, results):
        r, cx, cy, mu, setpoint, kind = key
        if res.divergence is not None:
            cell = "diverged"
        else:
            m = res.metrics
            slip = float(np.max(m["slip_distance"])) * 1e3
            cell = f"{'held' if m['grasp_held'] else 'lost'} ({slip:.1f})"
        table.setdefault((r, cx, cy, mu, setpoint), {})[kind] = cell
    head = ["disc r (mm)", "centre (mm)", "mu", "setpoint", *CONTROLLERS]
    rows = [[f"{r * 1e3:g}", f"({cx * 1e3:g}, {cy * 1e3:g})", f"{mu:g}", sp,
             *[cells[k] for k in CONTROLLERS]] for (r, cx, cy, mu, sp), cells in table.items()]
    if args.markdown:
        print("| " + " | ".join(head) + " |")
        print("|" + "---|" * len(head))
        for row in rows:
            print("| " + " | ".join(row) + " |")
    else:
        widths = [max(len(x) for x in col) for col in zip(head, *rows)]
        for row in [head, *rows]:
            print("  ".join(x.ljust(w) for x, w in zip(row, widths)))
    print(f"\nheld / lost: grasp_held at t_end = {args.t_end:g} s; in brackets the largest "
          "slip distance of a finger, mm")


if __name__ == "__main__":
    main()
