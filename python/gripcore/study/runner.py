"""The :func:`sweep` function (the rows' order, seeds and executors: :mod:`gripcore.study`)."""

from __future__ import annotations

import warnings
from typing import Any, Iterable, Mapping, Sequence

import numpy as np

from ..errors import GripcoreWarning
from .executors import resolve_executor, run_all
from .frames import frame, pandas_module
from .grid import build_points, draw_seeds
from .result import SweepResult

__all__ = ["sweep"]


def sweep(
    base: Any = None,
    grid: Mapping[str, Iterable[Any]] | None = None,
    *,
    configs: Sequence[Any] | None = None,
    runs: int | None = None,
    seed: int | Sequence[int] | None = None,
    executor: Any = None,
    progress: bool = True,
    keep_results: bool = False,
    threads: int | None = None,
    batch_size: int | None = None,
) -> SweepResult:
    """Run ``base`` over a grid of values (or a list of configs), optionally ``runs``
    Monte Carlo runs per point, and collect the metrics in a DataFrame.

    Args:
        base: the config the grid changes: a :class:`Config`, a nested dict, a TOML path
            or a preset name.
        grid: dotted field -> list of values, e.g. ``{"controller.Kv": [10, 20]}``; the
            points are the cartesian product, the last key varying fastest. ``None`` or
            ``{}``: base alone (a pure Monte Carlo study with ``runs``).
        configs: instead of ``grid``, the points themselves: each a dict of dotted
            overrides of ``base`` (``{"controller.Kv": 30, "sim.dt": 1e-4}``) or a whole
            config (Config, nested dict, TOML path, preset name). The swept fields are
            those that differ between the points (or from ``base``).
        runs: Monte Carlo runs per point, each with its own ``sim.seed`` drawn from
            ``numpy.random.SeedSequence(seed)`` (the same seeds at every point). None: one
            run per point with the point's own ``sim.seed``. ``seed`` without ``runs``
            means ``runs=1``.
        seed: entropy for the seeds (an int); None draws fresh entropy, kept in
            ``SweepResult.seed``.
        executor: None (the core's thread pool, in this process), a
            :class:`concurrent.futures.Executor` (``ProcessPoolExecutor``, Dask's
            ``client.get_executor()``), a ``dask.distributed.Client``, or ``"dask"`` for
            the current Dask client.
        progress: show a tqdm progress bar on stderr (off when stderr is not a terminal,
            or when tqdm is not installed).
        keep_results: keep every run's :class:`~gripcore.result.Result` in
            ``SweepResult.results`` (with an executor they are sent back: large).
        threads: core threads per ``simulate_many`` call (None: the core's default, all
            cores, when local; 1 per task with an executor, whose workers give the
            parallelism).
        batch_size: configs per ``simulate_many`` call / executor task (default: 4 per
            thread locally; about 64 tasks with an executor).

    Returns:
        a :class:`SweepResult`.

    Raises:
        ImportError: pandas is missing (``pip install 'gripcore[sweep]'``), or
            ``executor="dask"`` without dask.distributed (``pip install 'gripcore[dask]'``).
        ConfigError: a grid point is invalid (naming the point and its values), raised
            before any run starts.
    """
    pandas_module()
    points, fields = build_points(base, grid, configs)
    if seed is not None and runs is None:
        runs = 1
    if runs is not None:
        if isinstance(runs, bool) or not isinstance(runs, (int, np.integer)) or runs < 1:
            raise ValueError(f"runs must be a positive integer or None, got {runs!r}")
        runs = int(runs)
        if "sim.seed" in fields:
            if grid is not None and "sim.seed" in grid:
                raise ValueError("the grid sets sim.seed, which runs= draws: drop one of them")
            fields = [f for f in fields if f != "sim.seed"]
        seeds, entropy = draw_seeds(runs, seed)
        todo = [p.replace("sim.seed", s) for p in points for s in seeds]
    else:
        seeds, entropy = None, None
        todo = list(points)
    if threads is not None and (isinstance(threads, bool) or int(threads) < 1):
        raise ValueError(f"threads must be >= 1 or None, got {threads!r}")
    done = run_all(todo, resolve_executor(executor), keep_results, threads, batch_size, progress)
    seen: dict[str, None] = {}
    for rec in done:
        for w in rec["warnings"]:
            seen.setdefault(w, None)
    for w in seen:
        warnings.warn(w, GripcoreWarning, stacklevel=2)
    df = frame(points, fields, runs, seeds, done)
    results = [rec["result"] for rec in done] if keep_results else None
    return SweepResult(
        metrics=df,
        results=results,
        fields=tuple(fields),
        points=points,
        runs=runs,
        seed=entropy,
        warnings=tuple(seen),
    )
