"""The cost of one ``gripcore.Controller.update`` from Python (targets: a median of at most
3 us for PD and 4 us for the critic), and of a ``ControllerBatch`` row.

Each update is timed alone (``time.perf_counter_ns`` around the call) over a run's real
inputs (the states of a sampled paper Case 2 run, so the critic's weights and the contact
are exercised), after a warm-up; the median and the 99th percentile are reported. The
inputs are float64 arrays prepared beforehand, as a control loop holds them; ``out=`` is
timed too. The GIL is not released per update: the law itself is 16 ns (pd) to 246 ns
(critic) (``cargo bench``); the rest reads the arguments and builds the Command, under it.

Run: ``python benches/controller_tick.py`` (gripcore built optimised: ``pip install .`` or
``maturin develop --release``).
"""

from __future__ import annotations

import statistics
import time
import warnings

import numpy as np

import gripcore

warnings.simplefilter("ignore", gripcore.GripcoreWarning)


def per_update(kind: str, repeats: int = 3, out: bool = False) -> tuple[float, float]:
    cfg = gripcore.presets.paper_case2(controller=kind).replace_many(
        {"sim.mode": "sampled", "sim.log_every": 1, "controller.z_source": "observer"})
    res = gripcore.simulate(cfg)
    rows = [(float(t), np.ascontiguousarray(q), np.ascontiguousarray(v), np.ascontiguousarray(f))
            for t, q, v, f in zip(res.t, res.q, res.v, res.force)]
    buf = np.empty(6)
    clock = time.perf_counter_ns
    samples: list[int] = []
    for r in range(repeats + 1):
        ctl = gripcore.Controller(cfg)
        update = ctl.update
        for t, q, v, f in rows:
            if out:
                t0 = clock()
                update(t, q, v, f, out=buf)
                t1 = clock()
            else:
                t0 = clock()
                update(t, q, v, f)
                t1 = clock()
            if r:  # the first pass warms up
                samples.append(t1 - t0)
    samples.sort()
    return statistics.median(samples) / 1e3, samples[int(0.99 * len(samples))] / 1e3


def overhead() -> float:
    """The timer's own cost, us."""
    clock = time.perf_counter_ns
    s = []
    for _ in range(100_000):
        t0 = clock()
        t1 = clock()
        s.append(t1 - t0)
    return statistics.median(s) / 1e3


def batch(n: int = 64, steps: int = 2000) -> float:
    cfg = gripcore.presets.paper_case2(controller="critic").replace("controller.z_source", "observer")
    b = gripcore.ControllerBatch([cfg] * n)
    q, v, f = np.zeros((n, 6)), np.zeros((n, 6)), np.zeros((n, 6))
    out = np.empty((n, 6))
    t0 = time.perf_counter()
    for k in range(steps):
        b.update(k * 1e-3, q, v, f, out=out)
    return (time.perf_counter() - t0) / steps / n * 1e6


def main() -> None:
    print(f"timer overhead (included below): {overhead():.2f} us")
    for kind, target in (("pd", 3.0), ("pid", None), ("critic", 4.0)):
        med, p99 = per_update(kind)
        med_out, _ = per_update(kind, out=True)
        goal = f"  (target <= {target:g} us)" if target else ""
        print(f"{kind:7s} update: median {med:.2f} us, p99 {p99:.2f} us; with out=: "
              f"median {med_out:.2f} us{goal}")
    print(f"ControllerBatch of 64 critics: {batch():.2f} us per controller per update")


if __name__ == "__main__":
    main()
