"""The Python layer's cost, and the batch runner's scaling.

1. ``gripcore.simulate`` of the 10 s paper Case 2 with the critic (Config in, Result out,
   logging every 10th step) against the same run in the core with logging reduced to
   its first and last samples: the difference is everything Python, the log and the
   numpy hand-over add. (``cargo bench``'s ``closed_loop/continuous`` is the Rust-only
   run of 12 s without a log, for a cross-check.)
2. ``simulate_many`` of 16 configs, 2 threads against 1.

Run: ``python benches/python_api.py`` (gripcore built optimised: ``pip install .``).
"""

from __future__ import annotations

import statistics
import time
import warnings

import gripcore

warnings.simplefilter("ignore", gripcore.GripcoreWarning)


def median_time(fn, repeats: int = 15) -> float:
    fn()  # warm
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def main() -> None:
    cfg = gripcore.presets.paper_case2("critic").replace("sim.t_end", 10.0)
    core = cfg.to_core()
    t_sim = median_time(lambda: gripcore.simulate(cfg))
    t_core = median_time(lambda: gripcore._core.simulate(core))
    t_quiet = median_time(
        lambda: gripcore._core.simulate({**core, "sim": {**core["sim"], "log_every": 10**6}})
    )
    print("| what | median wall time |")
    print("|---|---|")
    print(f"| gripcore.simulate, 10 s Case 2 critic (log every 10 steps) | {t_sim * 1e3:.2f} ms |")
    print(f"| gripcore._core.simulate, same dict (no Config, no Result) | {t_core * 1e3:.2f} ms |")
    print(f"| gripcore._core.simulate, logging only t = 0 and the end | {t_quiet * 1e3:.2f} ms |")
    print(f"| Python layer over the core call | {100 * (t_sim / t_core - 1):.1f} % |")
    print(f"| logging and numpy hand-over over the quiet run | {100 * (t_core / t_quiet - 1):.1f} % |")

    configs = [gripcore.presets.paper_case2("critic").replace("controller.Kv", 15.0 + k) for k in range(16)]
    t1 = median_time(lambda: gripcore.simulate_many(configs, threads=1), repeats=5)
    t2 = median_time(lambda: gripcore.simulate_many(configs, threads=2), repeats=5)
    print(f"| simulate_many, 16 x 12 s Case 2 critic, 1 thread | {t1 * 1e3:.1f} ms |")
    print(f"| simulate_many, same, 2 threads | {t2 * 1e3:.1f} ms |")
    print(f"| speed-up, 2 threads over 1 | {t1 / t2:.2f} x |")


if __name__ == "__main__":
    main()
