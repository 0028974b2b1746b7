"""The runs of ``gripcore reproduce``, in parallel, with a progress bar on a terminal.

Every run is a :class:`Job`: a name (what the bar shows), the part of the report it
belongs to, and its config. :func:`run_jobs` runs them on a thread pool (the core
releases the GIL for a run, so threads run on every core), the longest first so that the
pool finishes together, and gives each job's :class:`Outcome`: the result or the
divergence, and the seconds it took. Identical configs run once.
"""

from __future__ import annotations

import os
import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor, as_completed
from dataclasses import dataclass
from typing import Any, Callable, Iterable, Optional, Sequence

from ..config import Config
from ..errors import SimulationDiverged
from ..result import Result
from ..simulate import run_many

__all__ = ["Job", "Outcome", "cost", "run_jobs"]


@dataclass(frozen=True)
class Job:
    """One run: ``name`` (unique), ``part`` (the report section it feeds), ``cfg``."""

    name: str
    part: str
    cfg: Config


@dataclass
class Outcome:
    """A job's result (``None`` if it diverged), the divergence's message, and its time."""

    job: Job
    result: Optional[Result]
    diverged: Optional[str]
    seconds: float


def cost(cfg: Config) -> float:
    """A run's expected cost in step units (a critic step costs about four PD steps)."""
    steps = float(cfg.sim.t_end) / float(cfg.sim.dt) if cfg.sim.mode == "continuous" else (
        float(cfg.sim.t_end) * float(cfg.sim.control_rate) * float(cfg.sim.substeps))
    return steps * (4.0 if cfg.controller.kind == "critic" else 1.0)


def _key(cfg: Config) -> str:
    return repr(sorted(cfg.to_core().items(), key=lambda kv: kv[0]))


class _Bar:
    """On a terminal, tqdm.auto on stderr (if installed); elsewhere (a log file) one line
    per stage: a part of the report, printed when its last run finishes."""

    def __init__(self, parts: Sequence[str], desc: str, enabled: bool, tty: Optional[bool] = None) -> None:
        self.total, self.done, self.enabled = len(parts), 0, enabled
        self.left: dict[str, int] = {}
        for p in parts:
            self.left[p] = self.left.get(p, 0) + 1
        self.runs = dict(self.left)
        self.start = time.perf_counter()
        self.bar: Any = None
        self.tty = sys.stderr.isatty() if tty is None else tty
        if enabled and self.tty:
            try:
                from tqdm.auto import tqdm
            except ImportError:  # pragma: no cover - tqdm is in the test and sweep extras
                tqdm = None
            if tqdm is not None:
                self.bar = tqdm(total=self.total, desc=desc, unit="run", file=sys.stderr,
                                dynamic_ncols=True, leave=True)

    def running(self, names: Iterable[str]) -> None:
        if self.bar is not None:
            self.bar.set_postfix_str(", ".join(sorted(names))[:80] or "-", refresh=True)

    def finished(self, name: str, part: str) -> None:
        self.done += 1
        self.left[part] -= 1
        if self.bar is not None:
            self.bar.update(1)
        elif self.enabled and self.left[part] == 0:
            print(f"[{self.done}/{self.total}] {part}: {self.runs[part]} runs done at "
                  f"{time.perf_counter() - self.start:.1f} s", file=sys.stderr, flush=True)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def quiet_simulate(cfg: Config) -> Result:
    """:func:`~gripcore.simulate` without raising its warnings (they stay on the Result's
    ``.warnings``) and without touching the process's warning filters, which are shared
    by every thread: a divergence is still a :class:`SimulationDiverged`."""
    res = run_many([cfg], threads=1)[0]
    if res.divergence is not None:
        d = res.divergence
        raise SimulationDiverged(d["t"], d["axis"], d["quantity"], result=res,
                                 message=d.get("message"))
    return res


def run_jobs(jobs: Sequence[Job], threads: Optional[int] = None, progress: bool = True,
             desc: str = "reproduce", run: Callable[[Config], Result] = quiet_simulate,
             early: Sequence[str] = (), on_early: Optional[Callable[[dict[str, Outcome]], None]] = None,
             tty: Optional[bool] = None) -> dict[str, Outcome]:
    """Run ``jobs`` on ``threads`` workers (default: every core); ``name -> Outcome``.
    ``progress``: a bar if stderr is a terminal (``tty``: None asks it), else one line per
    finished part.

    The jobs named in ``early`` run first; once they are done ``on_early`` is called with
    the outcomes so far, in the calling thread, while the pool goes on with the rest (the
    report draws its default figures there)."""
    names = [j.name for j in jobs]
    if len(set(names)) != len(names):
        raise ValueError("job names must be unique")
    groups: dict[str, list[Job]] = {}
    for j in jobs:
        groups.setdefault(_key(j.cfg), []).append(j)
    first = set(early)
    unique = sorted(groups.values(), key=lambda g: (not any(j.name in first for j in g), -cost(g[0].cfg)))
    bar = _Bar([g[0].part for g in unique], desc, progress, tty)
    lock = threading.Lock()
    running: set[str] = set()

    def one(group: list[Job]) -> tuple[list[Job], Optional[Result], Optional[str], float]:
        label = group[0].name
        with lock:
            running.add(label)
            bar.running(running)
        start = time.perf_counter()
        try:
            res, div = run(group[0].cfg), None
        except SimulationDiverged as e:
            res, div = None, str(e)
        seconds = time.perf_counter() - start
        with lock:
            running.discard(label)
            bar.finished(label, group[0].part)
            bar.running(running)
        return group, res, div, seconds

    out: dict[str, Outcome] = {}
    workers = threads or os.cpu_count() or 1
    # The core's warnings stay on each Result (run quietly: no global warning filter).
    with ThreadPoolExecutor(max_workers=workers) as pool:
        futures = [pool.submit(one, g) for g in unique]
        called = on_early is None
        try:
            for f in as_completed(futures):
                group, res, div, seconds = f.result()
                for j in group:
                    out[j.name] = Outcome(j, res, div, seconds if j is group[0] else 0.0)
                if not called and first <= set(out):
                    called = True
                    on_early(dict(out))  # type: ignore[misc]
        finally:
            bar.close()
    if on_early is not None and not called:
        on_early(dict(out))
    return out
