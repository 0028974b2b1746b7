"""``gripcore run CONFIG.toml|PRESET``: run a simulation and print its metrics."""

from __future__ import annotations

import argparse
import warnings
from typing import TYPE_CHECKING, Any, TextIO

from .. import plot
from ..errors import SimulationDiverged
from ..simulate import simulate
from ._common import add_config_arguments, load_config, print_warnings
from ._tables import format_metrics

if TYPE_CHECKING:  # pragma: no cover
    from ..result import Result

__all__ = ["add_parser", "command"]


def add_parser(sub: Any) -> None:
    """Add ``run`` to the subparsers ``sub``."""
    p = sub.add_parser(
        "run",
        help="run a simulation and print its metrics",
        description="Run a simulation of a TOML config or a preset and print its metrics.",
    )
    add_config_arguments(p)
    p.add_argument("--plot", metavar="FILE.png", help="save a plot of the run (needs gripcore[plot])")
    p.add_argument("--plot-kind", choices=tuple(plot.KINDS), default="paths",
                   help="what --plot draws (default: paths)")
    p.add_argument("--save", metavar="FILE.npz", help="save the result (arrays, metrics, config)")
    p.set_defaults(func=command)


def command(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """Run it; exit code 0, or 1 if the run diverged or the plot cannot be drawn."""
    cfg = load_config(args.config, args.controller, args.set or [])
    code = 0
    res: Result | None
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            res = simulate(cfg)
        except SimulationDiverged as e:
            print(f"error: {e}", file=err)
            res, code = e.result, 1
    print_warnings(caught, err)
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
        plot._pyplot().close(fig)
        print(f"wrote {args.plot}", file=out)
    return code
