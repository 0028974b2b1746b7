"""The ``gripcore`` command line (entry point ``gripcore.cli:main``).

    gripcore run CONFIG.toml|PRESET [--controller KIND] [--set section.field=value ...]
                 [--plot FILE.png [--plot-kind KIND]] [--save FILE.npz]
    gripcore presets
    gripcore config PRESET [--controller KIND] [--set section.field=value ...]
    gripcore reproduce ...          (implemented in gripcore.reproduce)

``--set`` values are TOML values (``controller.Kv=30``, ``controller.kind="pd"``,
``contact.points=[0.1,0.1,0.1,0.1,0.1,0.1]``); a bare word is a string
(``controller.kind=pd``). Exit codes: 0 success, 1 the run failed (diverged, plotting
unavailable), 2 bad usage or configuration.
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

__all__ = ["build_parser", "format_metrics", "main", "parse_set"]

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
    return int(reproduce.main(list(argv)) or 0)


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
