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
from typing import TYPE_CHECKING, Any, Callable, Mapping, Sequence

from ..config import Config
from ..simulate import run_many

if TYPE_CHECKING:  # pragma: no cover
    from ..result import Result

__all__ = ["progress_bar", "resolve_executor", "run_all", "run_batch", "run_configs"]

DASK_EXTRA = "pip install 'gripcore[dask]'"


def _record(res: Result, keep: bool) -> dict[str, Any]:
    """A run as plain data: its metrics (partial for a diverged run; the rows blank
    them), its divergence and its warnings (and the Result when kept)."""
    rec: dict[str, Any] = {
        "metrics": dict(res.metrics),
        "divergence": None if res.divergence is None else dict(res.divergence),
        "warnings": list(res.warnings),
    }
    if keep:
        rec["result"] = res
    return rec


def run_configs(
    configs: Sequence[Config], keep_results: bool, threads: int | None
) -> list[dict[str, Any]]:
    """Run ``configs`` in one core batch; one record per config,
    ``{"metrics": dict, "divergence": dict | None, "warnings": [...]}`` (plus
    ``"result"`` if ``keep_results``). A diverged run is a record, not an exception, and
    no warning is raised here (nor any warning filter touched, which is not thread-safe):
    each record keeps its run's warnings for the sweep to report."""
    return [_record(r, keep_results) for r in run_many(list(configs), threads=threads)]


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


def progress_bar(total: int, progress: Any, desc: str = "sweep") -> Any:
    """A ``tqdm.auto`` bar, or None (``progress`` false, or tqdm not installed).

    In a Jupyter kernel ``tqdm.auto`` is the notebook widget, always shown (a kernel's
    stderr is no terminal, so a plain bar would hide itself there); elsewhere a text bar
    on stderr, shown when stderr is a terminal (so logs and pipes get no bar lines)."""
    if not progress:
        return None
    try:
        from tqdm.auto import tqdm
    except ImportError:  # no bar without tqdm; the sweep itself does not need it
        return None
    if in_notebook(tqdm):
        return tqdm(total=total, unit="run", desc=desc, leave=False)
    return tqdm(total=total, unit="run", desc=desc, file=sys.stderr, disable=None, leave=False)


def in_notebook(cls: Any) -> bool:
    """Whether ``cls`` (``tqdm.auto.tqdm``) is tqdm's notebook bar: a Jupyter kernel with
    ipywidgets."""
    try:
        from tqdm.notebook import tqdm as notebook_tqdm
    except ImportError:  # pragma: no cover - tqdm.notebook imports without IPython
        return False
    return isinstance(cls, type) and issubclass(cls, notebook_tqdm)


def run_all(
    todo: Sequence[Config],
    pool: cf.Executor | None,
    keep_results: bool,
    threads: int | None,
    batch_size: int | None,
    progress: Any,
    records: list[dict[str, Any] | None] | None = None,
    on_done: Callable[[int, list[dict[str, Any]]], None] | None = None,
) -> list[dict[str, Any]]:
    """Run every config of ``todo`` in batches, here (``pool`` None: the core's threads) or
    on ``pool``; one record per config, in order.

    ``records`` (``[None] * len(todo)`` if given) is filled as batches finish, so a caller
    that is interrupted (Ctrl-C, an error in a batch) still has every finished record;
    ``on_done(start, batch_records)`` is called for each finished batch (streaming)."""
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
    if records is None:
        records = [None] * n

    def done(s: int, recs: list[dict[str, Any]]) -> None:
        records[s : s + len(recs)] = recs
        if on_done is not None:
            on_done(s, recs)
        if bar is not None:
            bar.update(len(recs))

    bar = progress_bar(n, progress)
    try:
        if pool is None:
            for s in starts:
                done(s, run_configs(todo[s : s + size], keep_results, threads))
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
                    done(futures[fut], fut.result())
            except BaseException:
                for fut in futures:
                    fut.cancel()
                raise
    finally:
        if bar is not None:
            bar.close()
    finished = [r for r in records if r is not None]
    if len(finished) != n:
        raise RuntimeError(f"a batch came back short: {len(finished)} of {n} runs")
    return finished
