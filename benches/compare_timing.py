"""The bookkeeping of ``benches/compare.py``: a table row, median wall times, the deviation
from the reference run, and the scan of a tool's settings for the cheapest that meets the
tolerance."""

from __future__ import annotations

import statistics
import sys
import time
from dataclasses import dataclass
from typing import Callable, List, Optional, Sequence, Tuple

import numpy as np


def log(msg: str) -> None:
    print(msg, file=sys.stderr, flush=True)


def sci(x: float) -> str:
    return f"{x:.0e}".replace("e-0", "e-").replace("e+0", "e")


@dataclass
class Row:
    controller: str
    group: str  # rows of a group are compared with the group's gripcore row
    tool: str
    setting: str
    runs: int
    wall: float  # median, s
    dev: float  # max |q - q_ref|, m
    evals: str  # work done: steps or right-hand-side evaluations
    met: Optional[bool] = None  # None: the tolerance does not apply to this row
    baseline: bool = False


def timed(fn: Callable[[], object], runs: int, first: Optional[Tuple[float, object]] = None):
    """Median wall time of ``runs`` calls of ``fn`` and the last result. ``first``: a run
    already made (time, result), counted as one of the runs."""
    times, out = [], None
    if first is not None:
        times.append(first[0])
        out = first[1]
    while len(times) < runs:
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), out


def once(fn: Callable[[], object]) -> Tuple[float, object]:
    t0 = time.perf_counter()
    out = fn()
    return time.perf_counter() - t0, out


def deviation(q: np.ndarray, q_ref: np.ndarray) -> float:
    if q.shape != q_ref.shape:
        raise ValueError(f"log grids differ: {q.shape} vs {q_ref.shape}")
    return float(np.max(np.abs(q - q_ref)))


def cheapest(settings: Sequence, run: Callable, q_of: Callable, q_ref: np.ndarray, tol: float,
             name: str, ladder_log: List[str]):
    """Scan ``settings`` from the cheapest; return (setting, (time, result), dev, met) of the
    first whose deviation is <= tol, else of the last (most accurate) one."""
    tried = []
    for s in settings:
        first = once(lambda: run(s))
        dev = deviation(q_of(first[1]), q_ref)
        tried.append(f"{sci(s)}: {dev:.1e}")
        log(f"    {name} {sci(s)}: dev {dev:.2e}, {first[0]:.3f} s")
        if dev <= tol:
            ladder_log.append(f"{name}: " + ", ".join(tried) + "  -> " + sci(s))
            return s, first, dev, True
    ladder_log.append(f"{name}: " + ", ".join(tried) + "  -> none meets the tolerance")
    return s, first, dev, False
