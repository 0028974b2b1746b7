"""Parameter sweeps and Monte Carlo runs: :func:`sweep` and :class:`SweepResult`.

    import gripcore
    sw = gripcore.sweep(
        gripcore.presets.paper_case2("pd").replace("sim.t_end", 2.0),
        grid={"controller.Kv": [10, 20, 40], "noise.position": [0.0, 1e-5]},
        runs=20, seed=1,
    )
    sw.metrics            # pandas DataFrame, one row per run
    sw.summary()          # one row per grid point, metrics averaged over the runs
    sw.to_parquet("sweep.parquet")

Order of the rows (deterministic):

* the grid points are the cartesian product of the grid's values, keys in the order the
  ``grid`` dict gives them, the **last key varying fastest** (as ``itertools.product`` or
  nested ``for`` loops); with ``configs=[...]`` the points are the list, in order;
* each point has ``runs`` rows (one when ``runs`` is None), run index ``0..runs-1``
  innermost: row ``i`` is point ``i // runs``, run ``i % runs``.

Seeds: with ``runs=N``, run ``k`` gets ``sim.seed`` =
``SeedSequence(seed).spawn(N)[k].generate_state(1, numpy.uint64)[0]``. The same ``N``
seeds are used at every grid point (common random numbers: two points differ by their
parameters, not by their noise draws), so the same ``seed`` gives the same sweep, a
different ``seed`` a different one, and adding a grid value does not change the other
points' rows. With ``runs=None`` each point runs once with its own ``sim.seed``.

Where the runs go: by default to the core's parallel batch runner
:func:`gripcore.simulate_many` (``threads`` workers) in chunks, so the progress bar moves;
given a :class:`concurrent.futures.Executor` (a ``ProcessPoolExecutor``, or Dask's
``client.get_executor()``), in batches, each task one ``simulate_many`` of a batch of
configs sent as plain dicts (``Config.to_dict()``), sending back only the metrics unless
``keep_results``. Every executor gives the same rows.

A run that diverges does not stop the sweep: its row has ``diverged=True``, the time,
axis and quantity of the divergence, and missing metrics (NaN; NA for the boolean ones).
Needs pandas (``pip install 'gripcore[sweep]'``); Dask needs
``pip install 'gripcore[dask]'``.
"""

from __future__ import annotations

import concurrent.futures as cf
import itertools
import math
import os
import re
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, Iterable, Mapping, Sequence

import numpy as np

from ._axes import AXES, N_AXES, axis_name
from .config import Config, coerce_config
from .errors import ConfigError, GripcoreWarning, SimulationDiverged

if TYPE_CHECKING:  # pragma: no cover
    import pandas

    from .result import Result

__all__ = ["SweepResult", "grid_points", "sweep"]

_SWEEP_EXTRA = "pip install 'gripcore[sweep]'"
_DASK_EXTRA = "pip install 'gripcore[dask]'"

#: Columns every sweep DataFrame has, after the swept fields (in this order).
RUN_COLUMNS: tuple[str, ...] = (
    "run",
    "seed",
    "diverged",
    "diverged_t",
    "diverged_axis",
    "diverged_quantity",
)


def _pandas() -> Any:
    try:
        import pandas as pd
    except ImportError as e:
        raise ImportError(f"gripcore.sweep needs pandas: {_SWEEP_EXTRA}") from e
    return pd


# ---------------------------------------------------------------------------- the runs
# Everything below `_run_batch` runs in the worker (another process, or a Dask worker)
# when an executor is given: it takes and returns plain, picklable data.


def _record(res: Result | None, div: Mapping[str, Any] | None, keep: bool) -> dict[str, Any]:
    rec: dict[str, Any] = {
        "metrics": None if div is not None or res is None else dict(res.metrics),
        "divergence": None if div is None else dict(div),
        "warnings": list(res.warnings) if res is not None else [],
    }
    if keep:
        rec["result"] = res
    return rec


def _run_configs(
    configs: Sequence[Config], keep_results: bool, threads: int | None
) -> list[dict[str, Any]]:
    """Run ``configs`` with :func:`gripcore.simulate_many`; one record per config.

    A record is ``{"metrics": dict | None, "divergence": dict | None, "warnings": [...]}``
    (plus ``"result"`` if ``keep_results``). A ConfigError gives a single
    ``{"config_error": (index, message)}`` record instead of raising (the core's
    ConfigError does not pickle across processes).
    """
    from .simulate import simulate, simulate_many

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", GripcoreWarning)  # kept in each record instead
        try:
            results = simulate_many(configs, threads=threads)
            return [_record(r, None, keep_results) for r in results]
        except SimulationDiverged:
            pass  # simulate_many raises for the first diverged run: redo one by one
        except ConfigError as e:
            m = re.match(r"configs\[(\d+)\]: (.*)", str(e), re.S)
            index, msg = (int(m.group(1)), m.group(2)) if m else (0, str(e))
            return [{"config_error": (index, msg)}]
        records = []
        for cfg in configs:
            try:
                records.append(_record(simulate(cfg), None, keep_results))
            except SimulationDiverged as e:
                div = {"t": e.t, "axis": e.axis, "quantity": e.quantity, "message": str(e)}
                records.append(_record(e.result, div, keep_results))
        return records


def _run_batch(
    cfg_dicts: Sequence[Mapping[str, Any]], keep_results: bool, threads: int | None
) -> list[dict[str, Any]]:
    """An executor task: rebuild the configs from ``Config.to_dict()`` dicts and run them."""
    return _run_configs([Config.from_dict(d) for d in cfg_dicts], keep_results, threads)


# ---------------------------------------------------------------------------- points


def grid_points(grid: Mapping[str, Iterable[Any]]) -> list[dict[str, Any]]:
    """The cartesian product of ``grid`` (dotted field -> values) as a list of
    ``{field: value}`` dicts: keys in the grid's order, the last varying fastest.

    ``grid_points({"a.x": [1, 2], "b.y": [3, 4]})`` is
    ``[{"a.x": 1, "b.y": 3}, {"a.x": 1, "b.y": 4}, {"a.x": 2, "b.y": 3}, {"a.x": 2, "b.y": 4}]``.
    An empty grid has one point, ``{}``.
    """
    if not isinstance(grid, Mapping):
        raise TypeError(
            f"grid must be a dict of field -> list of values, got {type(grid).__name__}"
        )
    keys, values = [], []
    for key, vals in grid.items():
        if not isinstance(key, str) or "." not in key:
            raise ConfigError(f"grid keys must be 'section.field', got {key!r}")
        if isinstance(vals, (str, bytes, Mapping)) or not isinstance(vals, Iterable):
            raise ConfigError(f"grid[{key!r}] must be a list of values, got {vals!r}")
        vals = list(vals)
        if not vals:
            raise ConfigError(f"grid[{key!r}] has no values")
        keys.append(key)
        values.append(vals)
    return [dict(zip(keys, combo)) for combo in itertools.product(*values)]


def _column_value(v: Any) -> Any:
    """A config value as stored in a DataFrame cell: tuples become lists."""
    if isinstance(v, tuple):
        return [list(x) if isinstance(x, tuple) else x for x in v]
    return v


def _is_override(item: Any) -> bool:
    return (
        isinstance(item, Mapping)
        and not isinstance(item, Config)
        and len(item) > 0
        and all(isinstance(k, str) and "." in k for k in item)
    )


def _points(
    base: Any, grid: Mapping[str, Iterable[Any]] | None, configs: Sequence[Any] | None
) -> tuple[list[Config], list[str]]:
    """The grid points as Configs, and the swept fields (dotted names)."""
    if grid is not None and configs is not None:
        raise ValueError("give either grid= or configs=, not both")
    base_cfg = None if base is None else coerce_config(base)
    if configs is None:
        if base_cfg is None:
            raise ValueError("sweep needs a base config for a grid")
        overrides = grid_points(grid or {})
        fields = list(overrides[0])
        return [base_cfg.replace_many(o) if o else base_cfg for o in overrides], fields
    items = list(configs)
    if not items:
        raise ValueError("configs is empty")
    points = []
    for i, item in enumerate(items):
        if _is_override(item) or (base_cfg is not None and isinstance(item, Mapping) and not item):
            if base_cfg is None:
                raise ValueError(f"configs[{i}] is a dict of overrides but there is no base config")
            points.append(base_cfg.replace_many(item))
        else:
            points.append(coerce_config(item))
    ref = base_cfg if base_cfg is not None else points[0]
    changed: set[str] = set()
    for p in points:
        changed.update(p.diff(ref))
    order = [f"{s}.{f}" for s, sec in ref._sections() for f in sec.field_names()]
    return points, [f for f in order if f in changed]


def _seeds(runs: int, seed: Any) -> tuple[list[int], int | Sequence[int]]:
    ss = np.random.SeedSequence(seed)
    seeds = [int(child.generate_state(1, dtype=np.uint64)[0]) for child in ss.spawn(runs)]
    return seeds, ss.entropy


# ---------------------------------------------------------------------------- executors


def _resolve_executor(executor: Any) -> Any:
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
                raise ImportError(f"executor='dask' needs dask.distributed: {_DASK_EXTRA}") from e
            return distributed.get_client().get_executor()
        raise ValueError(f"executor must be None, 'local', 'dask' or an Executor, got {executor!r}")
    if hasattr(executor, "get_executor"):  # a dask.distributed.Client
        return executor.get_executor()
    raise TypeError(
        "executor must be None, a concurrent.futures.Executor (e.g. ProcessPoolExecutor, "
        f"dask client.get_executor()), a dask Client or 'dask'; got {type(executor).__name__}"
    )


def _progress_bar(total: int, progress: Any) -> Any:
    if not progress:
        return None
    try:
        from tqdm import tqdm
    except ImportError:  # no bar without tqdm; the sweep itself does not need it
        return None
    import sys

    # progress=True: on stderr, off when stderr is not a terminal (tqdm's disable=None).
    return tqdm(total=total, unit="run", desc="sweep", file=sys.stderr, disable=None, leave=False)


# ---------------------------------------------------------------------------- result


@dataclass
class SweepResult:
    """The rows of a :func:`sweep`.

    Attributes:
        metrics: DataFrame, one row per run, in the documented order (see
            :mod:`gripcore.sweep`): ``point`` (grid point index), the swept fields (dotted
            names), ``run`` (Monte Carlo index), ``seed`` (its ``sim.seed``), ``diverged``,
            ``diverged_t`` (s), ``diverged_axis`` (``"x1"`` ... ``"y3"``),
            ``diverged_quantity``, then every metric: scalars as one column, per-axis
            metrics as ``name_x1 ... name_y3``. A diverged row's metrics are NaN (NA for
            boolean ones).
        results: the :class:`~gripcore.result.Result` of every row (the partial one for a
            diverged row) when ``keep_results=True``, else None.
        fields: the swept fields.
        points: the Config of every grid point (before its runs' seeds).
        runs: Monte Carlo runs per point (None: one run with each point's own seed).
        seed: the entropy the seeds came from (reproduces the sweep even when ``seed``
            was None), or None when ``runs`` was None.
        warnings: the distinct warnings the runs gave.
    """

    metrics: pandas.DataFrame
    results: list[Result] | None
    fields: tuple[str, ...]
    points: list[Config]
    runs: int | None = None
    seed: Any = None
    warnings: tuple[str, ...] = field(default_factory=tuple)

    def __len__(self) -> int:
        return len(self.metrics)

    @property
    def n_diverged(self) -> int:
        """Number of rows whose run diverged."""
        return int(self.metrics["diverged"].sum())

    def config(self, row: int) -> Config:
        """The exact Config of row ``row`` (its point with its ``sim.seed``):
        ``gripcore.simulate(sw.config(i))`` reproduces that row."""
        r = self.metrics.iloc[row]
        cfg = self.points[int(r["point"])]
        return cfg if self.runs is None else cfg.replace("sim.seed", int(r["seed"]))

    def metric_names(self) -> list[str]:
        """The metric columns of :attr:`metrics`."""
        fixed = {"point", *self.fields, *RUN_COLUMNS}
        return [c for c in self.metrics.columns if c not in fixed]

    def summary(self, agg: str = "mean") -> pandas.DataFrame:
        """One row per grid point: ``point``, the swept fields, ``runs``, ``diverged``
        (count), then each metric aggregated by ``agg`` (a pandas aggregation name) over
        the point's runs that did not diverge. Per-axis metrics are reduced first:
        boolean ones to ``name_count`` (axes where true, of 6), numeric ones to
        ``name_maxabs`` (the largest magnitude over the axes)."""
        pd = _pandas()
        df = self.metrics
        cols: dict[str, Any] = {}
        done: set[str] = set()
        for c in self.metric_names():
            base = re.sub(r"_(%s)$" % "|".join(AXES), "", c)
            axis_cols = [f"{base}_{ax}" for ax in AXES]
            if base != c and all(a in df.columns for a in axis_cols):
                if base in done:
                    continue
                done.add(base)
                block = df[axis_cols]
                if all(pd.api.types.is_bool_dtype(df[a]) for a in axis_cols):
                    vals = block.astype("float64").sum(axis=1, min_count=N_AXES)
                    cols[f"{base}_count"] = vals
                else:
                    cols[f"{base}_maxabs"] = block.abs().max(axis=1, skipna=False)
            else:
                col = df[c]
                cols[c] = col.astype("float64") if pd.api.types.is_bool_dtype(col) else col
        reduced = pd.DataFrame(cols, index=df.index)
        ok = ~df["diverged"].to_numpy(dtype=bool)
        groups = df["point"]
        agg_metrics = reduced[ok].groupby(groups[ok]).agg(agg)
        n_points = len(self.points)
        out = pd.DataFrame({"point": np.arange(n_points)})
        first = df.groupby("point", sort=True).head(1).set_index("point")
        for f in self.fields:
            out[f] = first[f].reindex(out["point"]).to_numpy()
        out["runs"] = df.groupby("point").size().reindex(out["point"]).to_numpy()
        out["diverged"] = df.groupby("point")["diverged"].sum().reindex(out["point"]).to_numpy()
        agg_metrics = agg_metrics.reindex(out["point"])
        for c in agg_metrics.columns:
            out[c] = agg_metrics[c].to_numpy()
        return out

    def to_csv(self, path: str | os.PathLike[str], **kwargs: Any) -> Path:
        """Write :attr:`metrics` as CSV (no index); returns the path."""
        path = Path(path)
        self.metrics.to_csv(path, index=False, **kwargs)
        return path

    def to_parquet(self, path: str | os.PathLike[str], **kwargs: Any) -> Path:
        """Write :attr:`metrics` as Parquet (needs pyarrow); ``pandas.read_parquet`` reads
        it back equal. Returns the path."""
        try:
            import pyarrow  # noqa: F401
        except ImportError as e:
            raise ImportError(f"SweepResult.to_parquet needs pyarrow: {_SWEEP_EXTRA}") from e
        path = Path(path)
        self.metrics.to_parquet(path, index=False, **kwargs)
        return path

    def save(self, path: str | os.PathLike[str]) -> Path:
        """Write :attr:`metrics` by extension: ``.csv`` or ``.parquet`` / ``.pq``."""
        suffix = Path(path).suffix.lower()
        if suffix == ".csv":
            return self.to_csv(path)
        if suffix in (".parquet", ".pq"):
            return self.to_parquet(path)
        raise ValueError(f"cannot write {str(path)!r}: the name must end in .csv or .parquet")

    def __repr__(self) -> str:
        runs = "" if self.runs is None else f" x {self.runs} runs"
        fields = ", ".join(self.fields) or "no fields"
        return (
            f"<SweepResult {len(self.points)} points ({fields}){runs}: "
            f"{len(self)} rows, {self.n_diverged} diverged>"
        )


def _metric_columns(records: Sequence[Mapping[str, Any]]) -> dict[str, tuple[str, bool]]:
    """metric name -> (kind "scalar" | "axis", boolean?) in order of first appearance."""
    kinds: dict[str, tuple[str, bool]] = {}
    for rec in records:
        for name, v in (rec["metrics"] or {}).items():
            if name in kinds:
                continue
            arr = np.asarray(v)
            kind = "axis" if arr.ndim == 1 and arr.shape[0] == N_AXES else "scalar"
            kinds[name] = (kind, arr.dtype == np.bool_)
    return kinds


def _frame(
    points: Sequence[Config],
    fields: Sequence[str],
    runs: int | None,
    seeds: Sequence[int] | None,
    records: Sequence[Mapping[str, Any]],
) -> pandas.DataFrame:
    pd = _pandas()
    per = 1 if runs is None else runs
    n = len(records)
    point_idx = np.arange(n) // per
    cols: dict[str, Any] = {"point": point_idx}
    for f in fields:
        vals = [_column_value(points[p].get(f)) for p in point_idx]
        if any(isinstance(v, list) for v in vals):  # a per-axis field: lists throughout
            vals = [v if isinstance(v, list) else [v] * N_AXES for v in vals]
            cols[f] = pd.Series(vals, dtype=object)
        else:
            cols[f] = vals
    cols["run"] = np.arange(n) % per
    if seeds is None:
        cols["seed"] = np.array([points[p].sim.seed for p in point_idx], dtype=np.uint64)
    else:
        cols["seed"] = np.array([seeds[i % per] for i in range(n)], dtype=np.uint64)
    divs = [rec["divergence"] for rec in records]
    cols["diverged"] = np.array([d is not None for d in divs], dtype=bool)
    cols["diverged_t"] = np.array([np.nan if d is None else d["t"] for d in divs], dtype=float)
    # Text columns: pandas' own inference (str in pandas 3), so Parquet round-trips them.
    axes = [None if d is None else axis_name(int(d["axis"])) for d in divs]
    cols["diverged_axis"] = pd.Series(axes)
    cols["diverged_quantity"] = pd.Series([None if d is None else str(d["quantity"]) for d in divs])
    for name, (kind, is_bool) in _metric_columns(records).items():
        width = N_AXES if kind == "axis" else 1
        data = np.full((n, width), np.nan)
        present = np.zeros(n, dtype=bool)
        for i, rec in enumerate(records):
            m = rec["metrics"]
            if m is not None and name in m:
                data[i] = np.asarray(m[name], dtype=np.float64).reshape(width)
                present[i] = True
        names = [name] if kind == "scalar" else [f"{name}_{ax}" for ax in AXES]
        for j, col in enumerate(names):
            if is_bool:
                arr = pd.array(data[:, j].astype(bool), dtype="boolean")
                arr[~present] = pd.NA
                cols[col] = arr
            else:
                cols[col] = data[:, j]
    return pd.DataFrame(cols)


# ---------------------------------------------------------------------------- sweep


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
        ConfigError: a grid value is invalid (naming the field and the grid point).
    """
    _pandas()
    points, fields = _points(base, grid, configs)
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
        seeds, entropy = _seeds(runs, seed)
        todo = [p.replace("sim.seed", s) for p in points for s in seeds]
    else:
        seeds, entropy = None, None
        todo = list(points)
    if threads is not None and (isinstance(threads, bool) or int(threads) < 1):
        raise ValueError(f"threads must be >= 1 or None, got {threads!r}")
    pool = _resolve_executor(executor)
    n = len(todo)
    if batch_size is None:
        if pool is None:
            batch_size = 4 * (threads or os.cpu_count() or 1)
        else:
            batch_size = min(256, max(1, math.ceil(n / 64)))
    if int(batch_size) < 1:
        raise ValueError(f"batch_size must be >= 1, got {batch_size!r}")
    batch_size = int(batch_size)
    starts = list(range(0, n, batch_size))
    records: list[dict[str, Any] | None] = [None] * n
    bar = _progress_bar(n, progress)
    try:
        if pool is None:
            for s in starts:
                batch = todo[s : s + batch_size]
                _store(records, s, _run_configs(batch, keep_results, threads), todo, fields)
                if bar is not None:
                    bar.update(len(batch))
        else:
            task_threads = 1 if threads is None else threads
            futures = {
                pool.submit(
                    _run_batch, [c.to_dict() for c in todo[s : s + batch_size]], keep_results,
                    task_threads,
                ): s
                for s in starts
            }
            try:
                for fut in cf.as_completed(futures):
                    s = futures[fut]
                    recs = fut.result()
                    _store(records, s, recs, todo, fields)
                    if bar is not None:
                        bar.update(len(recs))
            except BaseException:
                for fut in futures:
                    fut.cancel()
                raise
    finally:
        if bar is not None:
            bar.close()
    done: list[dict[str, Any]] = [r for r in records if r is not None]
    assert len(done) == n, "a batch came back short"
    seen: dict[str, None] = {}
    for rec in done:
        for w in rec["warnings"]:
            seen.setdefault(w, None)
    for w in seen:
        warnings.warn(w, GripcoreWarning, stacklevel=2)
    df = _frame(points, fields, runs, seeds, done)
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


def _store(
    records: list[Any],
    start: int,
    recs: Sequence[dict[str, Any]],
    todo: Sequence[Config],
    fields: Sequence[str],
) -> None:
    if len(recs) == 1 and "config_error" in recs[0]:
        i, msg = recs[0]["config_error"]
        row = start + int(i)
        cfg = todo[row] if row < len(todo) else None
        where = ""
        if cfg is not None and fields:
            where = " (" + ", ".join(f"{f}={_column_value(cfg.get(f))!r}" for f in fields) + ")"
        raise ConfigError(f"sweep row {row}{where}: {msg}")
    records[start : start + len(recs)] = list(recs)
