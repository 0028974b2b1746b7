"""``gripcore sweep CONFIG.toml|PRESET --grid section.field=v1,v2,...``: a grid of configs
(and Monte Carlo runs), one line of metrics per grid point."""

from __future__ import annotations

import argparse
import concurrent.futures
import warnings
from typing import Any, TextIO

from ..study import sweep
from ..study.output import check_out
from ._common import UsageError, add_config_arguments, load_config, parse_grid, print_warnings
from ._tables import format_sweep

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
    p.add_argument("--runs", type=int, metavar="N",
                   help="Monte Carlo runs per grid point, each with its own sim.seed")
    p.add_argument("--seed", type=int, metavar="S",
                   help="entropy the runs' seeds are drawn from (default: fresh; "
                   "implies --runs 1)")
    p.add_argument("--out", metavar="FILE.csv|FILE.parquet",
                   help="write every run's row (fields, seed, diverged, metrics) as CSV "
                   "or Parquet")
    p.add_argument("--metrics", metavar="NAME,...",
                   help="only these metrics in the table (default: all)")
    p.add_argument("--threads", type=int, metavar="N", help="core threads (default: all cores)")
    p.add_argument("--processes", type=int, metavar="N",
                   help="run in a pool of N worker processes instead of this one")
    p.add_argument("--no-progress", action="store_true",
                   help="no progress bar (it is off anyway when stderr is not a terminal)")
    p.set_defaults(func=command)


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
    metrics = [m.strip() for m in args.metrics.split(",") if m.strip()] if args.metrics else None
    cfg = load_config(args.config, args.controller, args.set or [])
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
    progress = not args.no_progress and err.isatty()
    executor = None
    if args.processes:
        executor = concurrent.futures.ProcessPoolExecutor(args.processes)
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            sw = sweep(cfg, grid, runs=args.runs, seed=args.seed, executor=executor,
                       progress=progress, threads=args.threads, out=args.out)
    except ImportError as e:  # pandas missing
        print(f"error: {e}", file=err)
        return 1
    except KeyboardInterrupt as e:
        done = getattr(e, "sweep_result", None)
        kept = f"; {len(done)} finished rows kept in {args.out}" if done is not None and args.out else ""
        print(f"interrupted{kept}", file=err)
        return 130
    finally:
        if executor is not None:
            executor.shutdown()
    print_warnings(caught, err)
    n_points, n = len(sw.points), len(sw)
    points = f"{n_points} grid point{'s' if n_points != 1 else ''}"
    runs = ""
    if sw.runs is not None:
        runs = f" x {sw.runs} run{'s' if sw.runs != 1 else ''} (seed {sw.seed})"
    table = format_sweep(sw, metrics)
    ctrl = "" if "controller.kind" in sw.fields else f"controller {cfg.controller.kind}, "
    print(
        f"{args.config}: {ctrl}{points}{runs}: "
        f"{n} run{'s' if n != 1 else ''}, {sw.n_diverged} diverged",
        file=out,
    )
    print(table, file=out)
    if sw.n_diverged:
        print(f"warning: {sw.n_diverged} of {n} runs diverged (rows with diverged=True)", file=err)
    if args.out is not None:
        print(f"wrote {args.out} ({n} rows)", file=out)
    return 0
