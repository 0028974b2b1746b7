"""The per-run overhead of ``gripcore.simulate_many`` and its scaling from 1 to 2 threads.

Prints three tables (medians of interleaved rounds in one process, so the machine's drift
falls on both sides of every ratio):

1. fixed cost per run: a batch of runs of one control step each (``sim.t_end = sim.dt``),
   ``threads=1``, per run; beside it the time of one 2 s run of paper Case 2 (dt = 1 ms, the
   default log) through ``gripcore.simulate``, and the fixed cost as a share of it;
2. the main thread's CPU time per run of a batch (``time.thread_time``): the serial part
   under the GIL (conversion, validation, output arrays, ``Result``), which does not
   depend on how loaded the machine is;
3. the same batch of 2 s runs on 1 and on 2 threads: wall time per run and the speed-up;
   beside it (Linux) the speed-up the threads' own CPU times give, which another
   process's load changes much less: the 1-thread worker's CPU time over (half the two
   2-thread workers' together, plus one run's time for the last run of one of them, plus
   all of the calling thread's CPU, counted as if none of it overlapped the runs): a
   lower bound of the speed-up on two free cores.

    python benches/batch_overhead.py                  # 64 and 1,024 runs, pd and critic
    python benches/batch_overhead.py --runs 64 --rounds 5 --kinds pd

The load average is printed with the figures: on a shared machine a speed-up below 2 may
be the other work, not gripcore.
"""

from __future__ import annotations

import argparse
import inspect
import threading
import os
import statistics
import time
import warnings

import gripcore


def many(batch: list, threads: int) -> list:
    """``simulate_many`` without a progress bar (on versions that have one)."""
    if "progress" in inspect.signature(gripcore.simulate_many).parameters:
        return gripcore.simulate_many(batch, threads=threads, progress=False)
    return gripcore.simulate_many(batch, threads=threads)


class WorkerCPU:
    """CPU time of the batch's worker threads (named ``gripcore-run``), read from
    /proc/self/task/*/schedstat every 2 ms while a call runs (Linux; empty elsewhere)."""

    def __init__(self) -> None:
        self.ns: dict[str, int] = {}
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._watch, daemon=True)

    def _watch(self) -> None:
        while not self._stop.is_set():
            try:
                tids = os.listdir("/proc/self/task")
            except OSError:
                return
            for tid in tids:
                try:
                    with open(f"/proc/self/task/{tid}/comm") as f:
                        if f.read().strip() != "gripcore-run":
                            continue
                    with open(f"/proc/self/task/{tid}/schedstat") as f:
                        self.ns[tid] = int(f.read().split()[0])
                except (OSError, ValueError, IndexError):
                    pass
            time.sleep(0.002)

    def __enter__(self) -> WorkerCPU:
        self._thread.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self._stop.set()
        self._thread.join()


def cpu_speedup(batch: list, rounds: int) -> float | None:
    """The lower bound of the 2-thread speed-up from the threads' CPU times (median of
    ``rounds``), or None where the worker threads' times cannot be read."""
    est = []
    for _ in range(rounds):
        parts = {}
        for threads in (1, 2):
            with WorkerCPU() as w:
                c = time.thread_time()
                out = many(batch, threads)
                main = time.thread_time() - c
            del out
            parts[threads] = (sorted(w.ns.values()), main)
        (one, _), (two, main2) = parts[1], parts[2]
        if len(one) != 1 or len(two) != 2:
            return None
        # On two free cores the workers, each taking the next run when free, split the
        # work evenly but for the last run (at worst one run's time of one idle worker);
        # the calling thread's CPU is counted as if it never overlapped the runs.
        last = one[0] / len(batch)
        est.append(one[0] / (sum(two) / 2 + last + main2 * 1e9))
    return statistics.median(est)


def case2(kind: str, t_end: float = 2.0) -> gripcore.Config:
    return gripcore.presets.paper_case2(kind).replace("sim.t_end", t_end)


def timed(f) -> tuple[float, float]:
    """(wall, this thread's CPU) seconds of one call; the results are freed after the
    clock stops (freeing is the caller's cost, whenever it drops them)."""
    w, c = time.perf_counter(), time.thread_time()
    out = f()
    t = time.perf_counter() - w, time.thread_time() - c
    del out
    return t


def rounds_of(fns: dict[str, object], rounds: int) -> dict[str, list[tuple[float, float]]]:
    """Every function once per round, in turn (interleaved), after one warm-up round."""
    out: dict[str, list[tuple[float, float]]] = {k: [] for k in fns}
    for r in range(rounds + 1):
        for k, f in fns.items():
            t = timed(f)
            if r:
                out[k].append(t)
    return out


def med(xs: list[tuple[float, float]], i: int = 0) -> float:
    return statistics.median(x[i] for x in xs)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--runs", type=int, nargs="+", default=[64, 1024])
    ap.add_argument("--kinds", nargs="+", default=["pd", "critic"])
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--tiny", type=int, default=512, help="runs of the fixed-cost batch")
    args = ap.parse_args()
    warnings.simplefilter("ignore", gripcore.GripcoreWarning)
    print(f"gripcore {gripcore.__version__}, {os.cpu_count()} cores, "
          f"load average {os.getloadavg()[0]:.2f} at the start")

    print("\n1. fixed cost per run (batch of one-step runs, threads=1) against one 2 s run")
    print(f"{'kind':>7} {'fixed/run':>11} {'2 s run':>10} {'share':>7} {'main CPU/run':>13}")
    for kind in args.kinds:
        one = case2(kind)
        tiny = case2(kind, one.sim.dt)
        batch = [tiny] * args.tiny
        res = rounds_of({
            "tiny": lambda: many(batch, 1),
            "single": lambda: gripcore.simulate(one),
        }, max(args.rounds, 5))
        fixed = med(res["tiny"]) / args.tiny
        cpu = med(res["tiny"], 1) / args.tiny
        single = med(res["single"])
        print(f"{kind:>7} {fixed * 1e6:>8.1f} us {single * 1e3:>7.2f} ms {fixed / single:>6.1%} "
              f"{cpu * 1e6:>10.1f} us")

    print("\n2./3. batches of 2 s runs: per run, 1 and 2 threads (main thread's CPU per run)")
    print(f"{'kind':>7} {'runs':>6} {'1 thread':>10} {'2 threads':>10} {'speed-up':>9} "
          f"{'by CPU':>7} {'main CPU/run':>13} {'batch/single':>13} {'load':>5}")
    for kind in args.kinds:
        one = case2(kind)
        for n in args.runs:
            batch = [case2(kind).replace("controller.Kv", 10.0 + 20.0 * i / n) for i in range(n)]
            res = rounds_of({
                "1": lambda: many(batch, 1),
                "2": lambda: many(batch, 2),
                "single": lambda: gripcore.simulate(one),
            }, args.rounds)
            t1, t2 = med(res["1"]) / n, med(res["2"]) / n
            cpu = med(res["2"], 1) / n
            speedups = [a[0] / b[0] for a, b in zip(res["1"], res["2"])]
            single = med(res["single"])
            by_cpu = cpu_speedup(batch, args.rounds)
            shown = "-" if by_cpu is None else f"{by_cpu:.2f}x"
            print(f"{kind:>7} {n:>6} {t1 * 1e3:>7.3f} ms {t2 * 1e3:>7.3f} ms "
                  f"{statistics.median(speedups):>8.2f}x {shown:>7} {cpu * 1e6:>10.1f} us "
                  f"{t1 / single:>12.2f}x {os.getloadavg()[0]:>5.2f}")


if __name__ == "__main__":
    main()
