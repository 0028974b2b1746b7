"""Where a sweep's runs go: the core's thread pool in this process, or any
:class:`concurrent.futures.Executor` (a process pool, Dask's ``client.get_executor()``).

Everything a task runs takes and returns plain, picklable data: the configs go out as
``Config.to_dict()`` dicts and come back as records (metrics, divergence, warnings, and the
:class:`~gripcore.result.Result` when asked for).
"""

from __future__ import annotations

import concurrent.futures as cf
import math
import os
import sys
import warnings
from typing import TYPE_CHECKING, Any, Mapping, Sequence

from ..config import Config
from ..errors import GripcoreWarning, SimulationDiverged
from ..simulate import simulate, simulate_many

if TYPE_CHECKING:  # pragma: no cover
    from ..result import Result

__all__ = ["progress_bar", "resolve_executor", "run_all", "run_batch", "run_configs"]

DASK_EXTRA = "pip install 'gripcore[dask]'"


def _record(res: Result | None, div: Mapping[str, Any] | None, keep: bool) -> dict[str, Any]:
    rec: dict[str, Any] = {
        "metrics": None if div is not None or res is None else dict(res.metrics),
        "divergence": None if div is None else dict(div),
        "warnings": list(res.warnings) if res is not None else [],
    }
    if keep:
        rec["result"] = res
    return rec


def run_configs(
    configs: Sequence[Config], keep_results: bool, threads: int | None
) -> list[dict[str, Any]]:
    """Run ``configs`` with :func:`gripcore.simulate_many`; one record per config,
    ``{"metrics": dict | None, "divergence": dict | None, "warnings": [...]}`` (plus
    ``"result"`` if ``keep_results``). A diverged run is a record, not an exception."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", GripcoreWarning)  # kept in each record instead
        try:
            results = simulate_many(configs, threads=threads)
            return [_record(r, None, keep_results) for r in results]
        except SimulationDiverged:
            pass  # simulate_many raises for the first diverged run: redo one by one
        records = []
        for cfg in configs:
            try:
                records.append(_record(simulate(cfg), None, keep_results))
            except SimulationDiverged as e:
                div = {"t": e.t, "axis": e.axis, "quantity": e.quantity, "message": str(e)}
                records.append(_record(e.result, div, keep_results))
        return records


def run_batch(
    cfg_dicts: Sequence[Mapping[str, Any]], keep_results: bool, threads: int | None
) -> list[dict[str, Any]]:
    """An executor task: rebuild the configs from ``Config.to_dict()`` dicts and run them."""
    return run_configs([Config.from_dict(d) for d in cfg_dicts], keep_results, threads)


def resolve_executor(executor: Any) -> Any:
    """None, a concurrent.futures.Executor, a dask Client or ``"dask"`` (the current
    Dask client) -> None or an Executor."""
    if executor is None or isinstance(executor, cf.Executor):
        return executor
    if isinstance(executor, str):
        if executor == "local":
            return None
        if executor == "dask":
            try:
                import distributed
            except ImportError as e:
                raise ImportError(f"executor='dask' needs dask.distributed: {DASK_EXTRA}") from e
            return distributed.get_client().get_executor()
        raise ValueError(f"executor must be None, 'local', 'dask' or an Executor, got {executor!r}")
    if hasattr(executor, "get_executor"):  # a dask.distributed.Client
        return executor.get_executor()
    raise TypeError(
        "executor must be None, a concurrent.futures.Executor (e.g. ProcessPoolExecutor, "
        f"dask client.get_executor()), a dask Client or 'dask'; got {type(executor).__name__}"
    )


def progress_bar(total: int, progress: Any) -> Any:
    """A tqdm bar on stderr (off when stderr is not a terminal), or None without tqdm."""
    if not progress:
        return None
    try:
        from tqdm import tqdm
    except ImportError:  # no bar without tqdm; the sweep itself does not need it
        return None
    return tqdm(total=total, unit="run", desc="sweep", file=sys.stderr, disable=None, leave=False)


def run_all(
    todo: Sequence[Config],
    pool: cf.Executor | None,
    keep_results: bool,
    threads: int | None,
    batch_size: int | None,
    progress: Any,
) -> list[dict[str, Any]]:
    """Run every config of ``todo`` in batches, here (``pool`` None: the core's threads) or
    on ``pool``; one record per config, in order."""
    n = len(todo)
    if batch_size is None:
        if pool is None:
            batch_size = 4 * (threads or os.cpu_count() or 1)
        else:
            batch_size = min(256, max(1, math.ceil(n / 64)))
    if int(batch_size) < 1:
        raise ValueError(f"batch_size must be >= 1, got {batch_size!r}")
    size = int(batch_size)
    starts = range(0, n, size)
    records: list[dict[str, Any] | None] = [None] * n
    bar = progress_bar(n, progress)
    try:
        if pool is None:
            for s in starts:
                batch = todo[s : s + size]
                records[s : s + len(batch)] = run_configs(batch, keep_results, threads)
                if bar is not None:
                    bar.update(len(batch))
        else:
            task_threads = 1 if threads is None else threads
            futures = {
                pool.submit(
                    run_batch, [c.to_dict() for c in todo[s : s + size]], keep_results, task_threads
                ): s
                for s in starts
            }
            try:
                for fut in cf.as_completed(futures):
                    s = futures[fut]
                    recs = fut.result()
                    records[s : s + len(recs)] = recs
                    if bar is not None:
                        bar.update(len(recs))
            except BaseException:
                for fut in futures:
                    fut.cancel()
                raise
    finally:
        if bar is not None:
            bar.close()
    done = [r for r in records if r is not None]
    if len(done) != n:
        raise RuntimeError(f"a batch came back short: {len(done)} of {n} runs")
    return done
