"""The ``gripcore`` command line (entry point ``gripcore.cli:main``).

    gripcore run CONFIG.toml|PRESET [--controller KIND] [--set section.field=value ...]
                 [--plot FILE.png [--plot-kind KIND]] [--save FILE.npz]
    gripcore presets
    gripcore config PRESET [--controller KIND] [--set section.field=value ...]
    gripcore sweep CONFIG.toml|PRESET --grid section.field=v1,v2,... [--grid ...]
                   [--runs N] [--seed S] [--controller KIND] [--set ...] [--out FILE.csv|.parquet]
                   [--metrics NAME,...] [--threads N] [--processes N] [--no-progress]
    gripcore reproduce ...          (implemented in gripcore.reproduce)

``--set`` values are TOML values (``controller.Kv=30``, ``controller.kind="pd"``,
``contact.points=[0.1,0.1,0.1,0.1,0.1,0.1]``); a bare word is a string
(``controller.kind=pd``); ``--grid`` values are TOML values separated by commas outside
brackets and quotes (``--grid contact.ks=300,[100,200,300,300,300,300]``). Exit codes: 0
success (a sweep succeeds even when some of its runs diverged: they are rows), 1 the run
failed (diverged, plotting unavailable), 2 bad usage or configuration.
"""

from __future__ import annotations

import argparse
import math
import sys
import warnings
from pathlib import Path
from typing import TYPE_CHECKING, Any, Sequence, TextIO

from ._axes import AXES

if TYPE_CHECKING:  # pragma: no cover
    from .result import Result

try:
    import tomllib
except ModuleNotFoundError:  # pragma: no cover - Python < 3.11
    import tomli as tomllib  # type: ignore[no-redef]

__all__ = ["build_parser", "format_metrics", "format_sweep", "main", "parse_grid", "parse_set"]

_CONTROLLERS = ("critic", "pd", "pid", "exact")
_PLOT_KINDS = ("paths", "errors", "forces", "torques", "learning")


class _UsageError(Exception):
    """A command-line mistake that is not a ConfigError (exit code 2)."""


# ---------------------------------------------------------------------------- helpers


def parse_set(item: str) -> tuple[str, Any]:
    """``"section.field=value"`` -> ``("section.field", value)``, value parsed as TOML
    (a bare word that is not valid TOML is taken as a string)."""
    key, sep, raw = item.partition("=")
    key, raw = key.strip(), raw.strip()
    if not sep or "." not in key or not raw:
        raise _UsageError(f"--set expects section.field=value, got {item!r}")
    try:
        value = tomllib.loads(f"v = {raw}")["v"]
    except tomllib.TOMLDecodeError:
        value = raw
    return key, value


def _split_top_level(raw: str) -> list[str]:
    """Split at commas that are outside brackets, braces and quotes."""
    parts, depth, quote, start = [], 0, "", 0
    for i, ch in enumerate(raw):
        if quote:
            if ch == quote and raw[i - 1] != "\\":
                quote = ""
        elif ch in "\"'":
            quote = ch
        elif ch in "[{":
            depth += 1
        elif ch in "]}":
            depth -= 1
        elif ch == "," and depth == 0:
            parts.append(raw[start:i])
            start = i + 1
    parts.append(raw[start:])
    return [p.strip() for p in parts]


def parse_grid(item: str) -> tuple[str, list[Any]]:
    """``"section.field=v1,v2,..."`` -> ``("section.field", [v1, v2, ...])``, each value
    parsed as TOML (a bare word is a string); commas inside ``[...]`` or quotes do not
    split, so a per-axis value is one ``[a,b,c,d,e,f]``."""
    key, sep, raw = item.partition("=")
    key, raw = key.strip(), raw.strip()
    if not sep or "." not in key or not raw:
        raise _UsageError(f"--grid expects section.field=v1,v2,..., got {item!r}")
    values = []
    for part in _split_top_level(raw):
        if not part:
            raise _UsageError(f"--grid {key}: empty value in {raw!r}")
        values.append(parse_set(f"{key}={part}")[1])
    return key, values


def _load_config(source: str, controller: str | None, sets: Sequence[str]) -> Any:
    from . import presets
    from .config import Config

    if source in presets.PRESETS:
        cfg = presets.get(source, controller)
    elif Path(source).is_file():
        cfg = Config.from_toml(source)
        if controller is not None:
            cfg = cfg.replace("controller.kind", controller)
    else:
        raise _UsageError(
            f"{source!r} is neither a preset ({', '.join(presets.PRESETS)}) nor a TOML file"
        )
    if sets:
        cfg = cfg.replace_many(dict(parse_set(s) for s in sets))
    return cfg


def _fmt(v: Any) -> str:
    if type(v).__name__ in ("bool", "bool_"):
        return "yes" if v else "no"
    v = float(v)
    if math.isnan(v):
        return "nan"
    if math.isinf(v):
        return "inf" if v > 0 else "-inf"
    return f"{v:.4g}"


def format_metrics(metrics: dict[str, Any]) -> str:
    """The metrics as an aligned text table: scalars in column ``all``, per-axis metrics
    one column per axis."""
    header = ["metric", "all", *AXES]
    rows = []
    for name, value in metrics.items():
        if getattr(value, "ndim", 0) == 1 and len(value) == len(AXES):
            rows.append([name, "", *(_fmt(x) for x in value)])
        else:
            rows.append([name, _fmt(value), *([""] * len(AXES))])
    widths = [max(len(r[c]) for r in [header, *rows]) for c in range(len(header))]
    lines = []
    for r in [header, *rows]:
        cells = [r[0].ljust(widths[0])] + [r[c].rjust(widths[c]) for c in range(1, len(r))]
        lines.append("  ".join(cells).rstrip())
    lines.insert(1, "-" * len(lines[0]))
    return "\n".join(lines)


def _fmt_cell(v: Any) -> str:
    if isinstance(v, str):
        return v
    if v is None:
        return ""
    if getattr(v, "ndim", 0) == 1 or isinstance(v, (list, tuple)):
        return "[" + ",".join(_fmt(x) for x in v) + "]"
    try:
        return _fmt(v)
    except (TypeError, ValueError):
        return str(v)


def format_sweep(sw: Any, metrics: Sequence[str] | None = None) -> str:
    """A sweep's :meth:`~gripcore.sweep.SweepResult.summary` as an aligned text table, one
    line per grid point: the swept fields, ``runs`` (when more than one), ``diverged``,
    then the metrics (mean over the point's runs that did not diverge; per-axis metrics
    as ``name_count``, axes where true, or ``name_maxabs``, the largest magnitude).
    ``metrics``: the metric names to show (default: all)."""
    summary = sw.summary()
    fields = list(sw.fields)
    fixed = {"point", "runs", "diverged", *fields}
    metric_cols = [c for c in summary.columns if c not in fixed]
    if metrics:
        chosen = []
        for name in metrics:
            hits = [c for c in metric_cols if c == name or c in (f"{name}_count", f"{name}_maxabs")]
            if not hits:
                names = sorted({c.rsplit("_", 1)[0] if c.endswith(("_count", "_maxabs")) else c
                                for c in metric_cols})
                raise _UsageError(f"--metrics: no metric {name!r}; metrics are {', '.join(names)}")
            chosen += hits
        metric_cols = chosen
    many = (sw.runs or 1) > 1
    header = [*(fields or ["point"]), *(["runs"] if many else []), "diverged", *metric_cols]
    rows = []
    first = sw.metrics.groupby("point").head(1).set_index("point")
    for _, r in summary.iterrows():
        cells = [_fmt_cell(r[f]) for f in fields] if fields else [str(int(r["point"]))]
        if many:
            cells.append(str(int(r["runs"])))
            cells.append(str(int(r["diverged"])))
        elif int(r["diverged"]):
            d = first.loc[int(r["point"])]
            cells.append(f"at {_fmt(d['diverged_t'])} s, {d['diverged_axis']}")
        else:
            cells.append("no")
        for c in metric_cols:
            v = r[c]
            cells.append("-" if int(r["diverged"]) == int(r["runs"]) else _fmt_cell(v))
        rows.append(cells)
    widths = [max(len(row[c]) for row in [header, *rows]) for c in range(len(header))]
    nf = len(fields) or 1
    lines = []
    for row in [header, *rows]:
        cells = [row[c].ljust(widths[c]) if c < nf else row[c].rjust(widths[c])
                 for c in range(len(row))]
        lines.append("  ".join(cells).rstrip())
    lines.insert(1, "-" * max(len(line) for line in lines))
    return "\n".join(lines)


# ---------------------------------------------------------------------------- commands


def _cmd_run(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    from .errors import SimulationDiverged
    from .simulate import simulate

    cfg = _load_config(args.config, args.controller, args.set or [])
    code = 0
    res: Result | None
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            res = simulate(cfg)
        except SimulationDiverged as e:
            print(f"error: {e}", file=err)
            res, code = e.result, 1
    for w in caught:
        print(f"warning: {w.message}", file=err)
    if res is None:
        return code
    sim = cfg.sim
    print(
        f"{args.config}: controller {cfg.controller.kind}, {sim.mode}, dt {sim.dt:g} s, "
        f"t_end {sim.t_end:g} s, {len(res)} samples",
        file=out,
    )
    print(format_metrics(res.metrics), file=out)
    if args.save:
        path = res.save(args.save)
        print(f"saved {path}", file=out)
    if args.plot:
        try:
            fig = res.plot(args.plot_kind)
        except ImportError as e:
            print(f"error: {e}", file=err)
            return 1
        fig.savefig(args.plot, dpi=150)
        import matplotlib.pyplot as plt

        plt.close(fig)
        print(f"wrote {args.plot}", file=out)
    return code


def _cmd_presets(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    from . import presets

    print(presets.describe(), file=out)
    return 0


def _cmd_config(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    from . import presets

    if args.preset not in presets.PRESETS:
        presets.get(args.preset)  # raises ConfigError with a did-you-mean
    cfg = _load_config(args.preset, args.controller, args.set or [])
    out.write(cfg.to_toml())
    return 0


def _cmd_sweep(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    from .sweep import sweep

    out_path = Path(args.out) if args.out else None
    if out_path is not None and out_path.suffix.lower() not in (".csv", ".parquet", ".pq"):
        raise _UsageError(f"--out {args.out}: the name must end in .csv or .parquet")
    for opt in ("runs", "threads", "processes"):
        value = getattr(args, opt)
        if value is not None and value < 1:
            raise _UsageError(f"--{opt} must be >= 1, got {value}")
    grid: dict[str, list[Any]] = {}
    for item in args.grid or []:
        key, values = parse_grid(item)
        if key in grid:
            raise _UsageError(f"--grid {key} given twice")
        grid[key] = values
    metrics = [m.strip() for m in args.metrics.split(",") if m.strip()] if args.metrics else None
    cfg = _load_config(args.config, args.controller, args.set or [])
    progress = not args.no_progress and err.isatty()
    executor = None
    if args.processes:
        import concurrent.futures

        executor = concurrent.futures.ProcessPoolExecutor(args.processes)
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            sw = sweep(cfg, grid, runs=args.runs, seed=args.seed, executor=executor,
                       progress=progress, threads=args.threads)
    except ImportError as e:  # pandas missing
        print(f"error: {e}", file=err)
        return 1
    finally:
        if executor is not None:
            executor.shutdown()
    for w in caught:
        print(f"warning: {w.message}", file=err)
    n_points, n = len(sw.points), len(sw)
    points = f"{n_points} grid point{'s' if n_points != 1 else ''}"
    runs = ""
    if sw.runs is not None:
        runs = f" x {sw.runs} run{'s' if sw.runs != 1 else ''} (seed {sw.seed})"
    try:
        saved = sw.save(out_path) if out_path is not None else None  # before a --metrics mistake
    except ImportError as e:  # pyarrow missing
        print(f"error: {e}", file=err)
        return 1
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
    if saved is not None:
        print(f"wrote {saved} ({n} rows)", file=out)
    return 0


# ---------------------------------------------------------------------------- reproduce
# >>> reproduce subcommand ------------------------------------------------------------
# `gripcore reproduce ...` lives in gripcore/reproduce.py (written separately). Contract:
# that module defines `main(argv: list[str]) -> int` and owns its own options (e.g.
# `--out DIR`, `--help`); everything after the word "reproduce" is forwarded unchanged.
# It is imported only when the subcommand runs, so this CLI works without it.


def _cmd_reproduce(argv: list[str], out: TextIO, err: TextIO) -> int:
    import importlib
    import importlib.util

    if importlib.util.find_spec(f"{__package__}.reproduce") is None:
        print("error: the reproduce command is not available in this build of gripcore", file=err)
        return 2
    reproduce = importlib.import_module(f"{__package__}.reproduce")
    try:
        return int(reproduce.main(list(argv)) or 0)
    except SystemExit as e:  # its argparse: --help, usage errors (main returns codes)
        return int(e.code or 0) if not isinstance(e.code, str) else 2


# <<< reproduce subcommand ------------------------------------------------------------


def build_parser() -> argparse.ArgumentParser:
    """The ``gripcore`` argument parser."""
    from . import __version__

    p = argparse.ArgumentParser(
        prog="gripcore",
        description="Simulate a three-finger gripper under grasping controllers "
        "(Jagannathan & Galan, adaptive critic NN).",
    )
    p.add_argument("--version", action="version", version=f"gripcore {__version__}")
    sub = p.add_subparsers(dest="command", metavar="COMMAND", required=True)

    set_help = (
        "change a field, as section.field=value with a TOML value "
        "(controller.Kv=30, controller.kind=pd, contact.points=[0.1,0.1,0.1,0.1,0.1,0.1]); "
        "repeatable"
    )
    ctrl_help = "controller kind (overrides the preset's or file's)"

    run = sub.add_parser(
        "run",
        help="run a simulation and print its metrics",
        description="Run a simulation of a TOML config or a preset and print its metrics.",
    )
    run.add_argument(
        "config", metavar="CONFIG.toml|PRESET", help="a TOML config file or a preset name"
    )
    run.add_argument("--controller", choices=_CONTROLLERS, help=ctrl_help)
    run.add_argument("--set", action="append", metavar="section.field=value", help=set_help)
    run.add_argument(
        "--plot", metavar="FILE.png", help="save a plot of the run (needs gripcore[plot])"
    )
    run.add_argument(
        "--plot-kind",
        choices=_PLOT_KINDS,
        default="paths",
        help="what --plot draws (default: paths)",
    )
    run.add_argument("--save", metavar="FILE.npz", help="save the result (arrays, metrics, config)")
    run.set_defaults(func=_cmd_run)

    pre = sub.add_parser(
        "presets", help="list the presets", description="List the presets, one a line."
    )
    pre.set_defaults(func=_cmd_presets)

    cfg = sub.add_parser(
        "config",
        help="print a preset as TOML",
        description="Print a preset's full configuration as TOML.",
    )
    cfg.add_argument("preset", metavar="PRESET", help="a preset name (see `gripcore presets`)")
    cfg.add_argument("--controller", choices=_CONTROLLERS, help=ctrl_help)
    cfg.add_argument("--set", action="append", metavar="section.field=value", help=set_help)
    cfg.set_defaults(func=_cmd_config)

    sw = sub.add_parser(
        "sweep",
        help="run a grid of configs (and Monte Carlo runs) and print a table of metrics",
        description="Run a config or preset over the cartesian product of --grid values "
        "(last --grid varying fastest), optionally --runs Monte Carlo runs per point with "
        "seeds drawn from --seed, and print one line of metrics per grid point (the mean "
        "over its runs; per-axis metrics as NAME_count, axes where true, or NAME_maxabs, "
        "the largest magnitude over the axes). Runs that diverge are counted, not fatal.",
    )
    sw.add_argument(
        "config", metavar="CONFIG.toml|PRESET", help="a TOML config file or a preset name"
    )
    sw.add_argument(
        "--grid",
        action="append",
        metavar="section.field=v1,v2,...",
        help="values of a field to sweep, TOML values separated by commas "
        "(controller.Kv=10,20,40; controller.kind=pd,critic; "
        "contact.ks=300,[100,200,300,300,300,300]); repeatable: the grid is the product",
    )
    sw.add_argument("--runs", type=int, metavar="N",
                    help="Monte Carlo runs per grid point, each with its own sim.seed")
    sw.add_argument("--seed", type=int, metavar="S",
                    help="entropy the runs' seeds are drawn from (default: fresh; "
                    "implies --runs 1)")
    sw.add_argument("--controller", choices=_CONTROLLERS, help=ctrl_help)
    sw.add_argument("--set", action="append", metavar="section.field=value", help=set_help)
    sw.add_argument("--out", metavar="FILE.csv|FILE.parquet",
                    help="write every run's row (fields, seed, diverged, metrics) as CSV "
                    "or Parquet")
    sw.add_argument("--metrics", metavar="NAME,...",
                    help="only these metrics in the table (default: all)")
    sw.add_argument("--threads", type=int, metavar="N", help="core threads (default: all cores)")
    sw.add_argument("--processes", type=int, metavar="N",
                    help="run in a pool of N worker processes instead of this one")
    sw.add_argument("--no-progress", action="store_true",
                    help="no progress bar (it is off anyway when stderr is not a terminal)")
    sw.set_defaults(func=_cmd_sweep)

    # reproduce: listed here for --help; main() forwards its arguments before parsing.
    sub.add_parser(
        "reproduce",
        add_help=False,
        help="reproduce the paper's figures and report (gripcore reproduce --help)",
    )
    return p


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit code."""
    argv = list(sys.argv[1:] if argv is None else argv)
    out, err = sys.stdout, sys.stderr
    from .errors import ConfigError

    try:
        if argv and argv[0] == "reproduce":
            return _cmd_reproduce(argv[1:], out, err)
        parser = build_parser()
        try:
            args = parser.parse_args(argv)
        except SystemExit as e:  # --help, --version, usage errors
            return int(e.code or 0) if not isinstance(e.code, str) else 2
        if args.command == "reproduce":
            return _cmd_reproduce([], out, err)
        return args.func(args, out, err)
    except (ConfigError, _UsageError, FileNotFoundError) as e:
        print(f"error: {e}", file=err)
        return 2


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
