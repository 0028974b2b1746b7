"""``gripcore sweep CONFIG.toml|PRESET --grid section.field=v1,v2,...``: a grid of configs
(and Monte Carlo runs), one line of metrics per grid point."""

from __future__ import annotations

import argparse
import concurrent.futures
import contextlib
import shutil
import signal
import threading
import warnings
from typing import Any, Iterator, Sequence, TextIO

from .._axes import AXES
from ..config import Config
from ..errors import ConfigError, SimulationDiverged, in_context
from ..simulate import simulate
from ..study import sweep
from ..study.frames import field_columns, field_value
from ..sample import parse as parse_sample
from ..study.output import check_out
from ..provenance import provenance
from ..study.saved import sweep_metadata
from ._common import (
    UsageError,
    add_config_arguments,
    add_output_arguments,
    check_names,
    dump_json,
    load_config,
    parse_grid,
    print_warnings,
)
from ._tables import sweep_table

__all__ = ["add_parser", "command"]


def add_parser(sub: Any) -> None:
    """Add ``sweep`` to the subparsers ``sub``."""
    p = sub.add_parser(
        "sweep",
        help="run a grid of configs (and Monte Carlo runs) and print a table of metrics",
        description="Run a config or preset over the cartesian product of --grid values "
        "(last --grid varying fastest), optionally --runs Monte Carlo runs per point with "
        "seeds drawn from --seed, and print one line of metrics per grid point (the mean "
        "over its runs; per-axis metrics as NAME_count, axes where true, or NAME_maxabs, "
        "the largest magnitude over the axes). Runs that diverge are counted, not fatal.",
    )
    add_config_arguments(p)
    p.add_argument(
        "--grid",
        action="append",
        metavar="section.field=v1,v2,...",
        help="values of a field to sweep, TOML values separated by commas "
        "(controller.Kv=10,20,40; controller.kind=pd,critic; "
        "contact.ks=300,[100,200,300,300,300,300]); repeatable: the grid is the product",
    )
    p.add_argument(
        "--sample",
        action="append",
        metavar="section.field=DIST",
        help="draw a field per run: uniform:LO:HI, loguniform:LO:HI, normal:MU:SD[:LO:HI], "
        "choice:A,B,..., fixed:V, then optionally :axis (six draws), :rel (times the "
        "config's value) or :add (plus it); e.g. contact.ks=loguniform:100:1000, "
        "friction.fc=uniform:0.5:1.5:rel; repeatable",
    )
    p.add_argument("--design", choices=("random", "lhs", "sobol"), default="random",
                   help="how the --sample values are drawn: each run its own stream "
                   "(default), a Latin hypercube or a scrambled Sobol design (needs scipy)")
    p.add_argument("--runs", type=int, metavar="N",
                   help="Monte Carlo runs per grid point, each with its own sim.seed")
    p.add_argument("--seed", type=int, metavar="S",
                   help="entropy the runs' seeds are drawn from (default: fresh; "
                   "implies --runs 1)")
    p.add_argument("--out", metavar="FILE.csv|FILE.parquet",
                   help="write every run's row (fields, seed, diverged, metrics) as CSV "
                   "or Parquet")
    p.add_argument("--metrics", metavar="NAME,...",
                   help="only these metrics in the table, checked before the first run "
                   "(default: as many as fit the terminal's width; --format csv or json "
                   "give them all)")
    p.add_argument("--threads", type=int, metavar="N", help="core threads (default: all cores)")
    p.add_argument("--processes", type=int, metavar="N",
                   help="run in a pool of N worker processes instead of this one")
    p.add_argument("--no-progress", action="store_true",
                   help="no progress bar (it is off anyway when stderr is not a terminal)")
    add_output_arguments(p, "the results (table: one line per grid point; json and csv: "
                         "every run)")
    p.set_defaults(func=command)


class Terminated(BaseException):
    """SIGTERM arrived during a sweep: it stops as on Ctrl-C, keeping its finished rows."""


@contextlib.contextmanager
def terminated_as_interrupt() -> Iterator[None]:
    """While the block runs (in the main thread), SIGTERM raises :class:`Terminated`, so
    that a sweep stops as on Ctrl-C and keeps every finished row in ``--out``."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def stop(signum: int, frame: Any) -> None:
        raise Terminated("terminated (SIGTERM)")

    old = signal.signal(signal.SIGTERM, stop)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, old)


def metric_names(cfg: Config) -> tuple[list[str], list[str]]:
    """The names of the metrics a run of ``cfg`` reports, and which of them are
    per-axis, from a run of a few steps (before the sweep, to check ``--metrics``)."""
    sim = cfg.sim
    step = float(sim.dt)
    if sim.mode == "sampled":
        step = max(step, 1.0 / float(sim.control_rate))
    probe = cfg.replace("sim.t_end", min(float(sim.t_end), 3 * step))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            metrics = simulate(probe).metrics
        except SimulationDiverged as e:
            metrics = e.result.metrics if e.result is not None else {}
    per_axis = [k for k, v in metrics.items() if getattr(v, "ndim", 0) == 1]
    return list(metrics), per_axis


def check_metrics(names: Sequence[str], cfg: Config) -> None:
    """``--metrics`` names, checked against the metrics a run reports (a per-axis one
    also as ``NAME_count`` or ``NAME_maxabs``), with a did-you-mean."""
    known, per_axis = metric_names(cfg)
    if not known:  # pragma: no cover - the probe gave nothing to check against
        return
    reduced = {f"{k}_{s}" for k in per_axis for s in ("count", "maxabs")}
    check_names("--metrics", [n for n in names if n not in reduced], known)


def _rows(sw: Any) -> list[dict[str, Any]]:
    """Every run's row of ``sw.metrics`` with its per-axis metrics, and its per-axis
    swept values, as one ``{"x1": ..., ..., "y3": ...}`` value each."""
    df = sw.metrics
    cols = list(df.columns)
    owner: dict[str, str] = {}  # column -> the name it is shown under
    for f in sw.fields:
        for c in field_columns(cols, f):
            owner[c] = f
    for name, group in sw._metrics_by_name().items():
        for c in group:
            owner[c] = name
    rows = []
    for rec in df.to_dict("records"):
        row: dict[str, Any] = {}
        for c in cols:
            name = owner.get(c, c)
            if name in row:
                continue
            if name in sw.fields:
                value = field_value(rec, name, cols)
                row[name] = dict(zip(AXES, value)) if isinstance(value, list) else value
            elif name != c:
                row[name] = {a: rec[f"{name}_{a}"] for a in AXES}
            else:
                row[c] = rec[c]
        rows.append(row)
    return rows


def command(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """Run the sweep and print its table; exit code 0 even when runs diverged (they are
    rows). Everything that can be checked is checked before the first run: the options,
    the grid, every point, and that ``--out`` can be written (its rows are streamed to it
    as they finish, and kept on Ctrl-C or an error)."""
    for opt in ("runs", "threads", "processes"):
        value = getattr(args, opt)
        if value is not None and value < 1:
            raise UsageError(f"--{opt} must be >= 1, got {value}")
    if args.seed is not None and args.seed < 0:
        raise UsageError(f"--seed must be a non-negative integer, got {args.seed}")
    grid: dict[str, list[Any]] = {}
    for item in args.grid or []:
        key, values = parse_grid(item)
        if key in grid:
            raise UsageError(f"--grid {key} given twice")
        grid[key] = values
    if "sim.seed" in grid and (args.runs is not None or args.seed is not None):
        raise UsageError(
            "--grid sim.seed=... sets the seeds that --runs / --seed draw: give one or the other"
        )
    sample: dict[str, Any] = {}
    for item in args.sample or []:
        key, eq, text = item.partition("=")
        key = key.strip()
        if not eq or "." not in key:
            raise UsageError(f"--sample {item!r}: must be section.field=DIST")
        if key in sample or key in grid:
            raise UsageError(f"--sample {key} given twice (or also in --grid)")
        try:
            sample[key] = parse_sample(text)
        except ConfigError as e:
            raise in_context(e, f"--sample {key}") from None
    metrics = [m.strip() for m in args.metrics.split(",") if m.strip()] if args.metrics else None
    cfg = load_config(args.config, args.controller, args.set or [])
    if metrics:
        check_metrics(metrics, cfg)
    if args.out is not None:
        try:
            check_out(args.out)
        except ValueError as e:
            raise UsageError(f"--out {args.out}: {e}") from None
        except ImportError as e:  # pyarrow missing
            print(f"error: {e}", file=err)
            return 1
        except OSError as e:
            raise UsageError(f"--out {args.out}: {e}") from None
    progress = not (args.no_progress or args.quiet) and err.isatty()
    executor = None
    if args.processes:
        executor = concurrent.futures.ProcessPoolExecutor(args.processes)
    try:
        with warnings.catch_warnings(record=True) as caught, terminated_as_interrupt():
            warnings.simplefilter("always")
            sw = sweep(cfg, grid, runs=args.runs, seed=args.seed, executor=executor,
                       progress=progress, threads=args.threads, out=args.out,
                       sample=sample or None, design=args.design)
    except ImportError as e:  # pandas missing
        print(f"error: {e}", file=err)
        return 1
    except (KeyboardInterrupt, Terminated) as e:
        done = getattr(e, "sweep_result", None)
        kept = f"; {len(done)} finished rows kept in {args.out}" if done is not None and args.out else ""
        print(f"{'terminated' if isinstance(e, Terminated) else 'interrupted'}{kept}", file=err)
        return 143 if isinstance(e, Terminated) else 130
    finally:
        if executor is not None:
            executor.shutdown()
    if not args.quiet:
        print_warnings(caught, err)
    n_points, n = len(sw.points), len(sw)
    points = f"{n_points} grid point{'s' if n_points != 1 else ''}"
    runs = ""
    if sw.runs is not None:
        runs = f" x {sw.runs} run{'s' if sw.runs != 1 else ''} (seed {sw.seed})"
    ctrl = "" if "controller.kind" in sw.fields else f"controller {cfg.controller.kind}, "
    header = (f"{args.config}: {ctrl}{points}{runs}: "
              f"{n} run{'s' if n != 1 else ''}, {sw.n_diverged} diverged")
    note = out if args.format == "table" else (None if args.quiet else err)
    if args.format == "table":
        width = None if metrics else shutil.get_terminal_size().columns
        table, left_out = sweep_table(sw, metrics, width)
        print(header, file=out)
        print(table, file=out)
        if left_out and not args.quiet:
            print(f"note: {len(left_out)} more column{'s' if len(left_out) != 1 else ''} "
                  f"not shown to fit {width} characters ({', '.join(left_out)}): pick them "
                  "with --metrics NAME,... or get every value with --format csv", file=err)
    elif args.format == "csv":
        if note is not None:
            print(header, file=note)
        out.write(sw.metrics.to_csv(index=False))
    else:
        dump_json({
            "source": args.config,
            "controller": cfg.controller.kind,
            "fields": list(sw.fields),
            "points": n_points,
            "runs": sw.runs,
            "seed": sw.seed,
            "n_runs": n,
            "n_diverged": sw.n_diverged,
            "axes": list(AXES),
            "out": args.out,
            "units": sweep_metadata(sw)["units"],
            "provenance": provenance(sw.points[0] if sw.points else cfg),
            "rows": _rows(sw),
        }, out)
    if sw.n_diverged and not args.quiet:
        print(f"warning: {sw.n_diverged} of {n} runs diverged (rows with diverged=True)", file=err)
    if args.out is not None and note is not None:
        print(f"wrote {args.out} ({n} rows)", file=note)
    return 0
