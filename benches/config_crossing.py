#!/usr/bin/env python
"""What a config costs on its way into a run: ``Config.replace`` of one field, a preset, and
a preset plus a ``replace`` plus a one-step ``simulate`` (``sim.t_end = sim.dt``), the
medians of many calls in microseconds. The targets: a ``replace`` at most 20 us, the three
together at most 80 us.

Wall times depend on the machine's load: quote them with the load (printed) and compare
ratios on one machine.

Usage::

    python benches/config_crossing.py            # the table
    python benches/config_crossing.py --repeats 2000
"""

from __future__ import annotations

import argparse
import os
import statistics
import time
import warnings

import gripcore

TARGETS_US = {"replace one field": 20.0, "preset + replace + 1-step simulate": 80.0}


def median_us(fn, repeats: int) -> float:
    fn()  # warm: imports, interned keys, caches
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter_ns()
        fn()
        times.append(time.perf_counter_ns() - t0)
    return statistics.median(times) / 1e3


def cases() -> dict:
    base = gripcore.presets.paper_case2(controller="critic")
    one_step = {"sim.t_end": float(base.sim.dt)}

    def replace_one():
        base.replace("controller.Kv", 30.0)

    def preset():
        gripcore.presets.paper_case2(controller="critic")

    def the_way_in():
        cfg = gripcore.presets.paper_case2(controller="critic").replace_many({"controller.Kv": 30.0, **one_step})
        gripcore.simulate(cfg)

    return {"replace one field": replace_one, "preset": preset,
            "preset + replace + 1-step simulate": the_way_in}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeats", type=int, default=1000)
    args = ap.parse_args()
    warnings.simplefilter("ignore", gripcore.GripcoreWarning)
    load = "load average %.2f %.2f %.2f" % os.getloadavg()
    print(f"gripcore {gripcore.__version__}, {os.cpu_count()} cores, {load} (wall times: a shared machine inflates them)")
    print("| case | median (us) | target (us) |")
    print("|---|---|---|")
    for name, fn in cases().items():
        t = median_us(fn, args.repeats)
        target = TARGETS_US.get(name)
        mark = "" if target is None else f"{target:g} ({'met' if t <= target else 'not met'})"
        print(f"| {name} | {t:.1f} | {mark} |")


if __name__ == "__main__":
    main()
