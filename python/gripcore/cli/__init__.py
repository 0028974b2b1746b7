"""The ``gripcore`` command line (entry point ``gripcore.cli:main``).

    gripcore run CONFIG.toml|PRESET|- [--controller KIND] [--set section.field=value ...]
                 [--plot FILE.png] [--plot-kind KIND] [--save FILE.npz]
                 [--format table|json|csv] [--quiet]
    gripcore presets [--format table|json|csv]
    gripcore config PRESET|CONFIG.toml|- [--controller KIND] [--set section.field=value ...]
    gripcore sweep CONFIG.toml|PRESET|- --grid section.field=v1,v2,... [--grid ...]
                   [--runs N] [--seed S] [--controller KIND] [--set ...] [--out FILE.csv|.parquet]
                   [--metrics NAME,...] [--threads N] [--processes N] [--no-progress]
                   [--format table|json|csv] [--quiet]
    gripcore reproduce ...          (gripcore.paper.reproduce)
    gripcore mujoco CONFIG.toml|PRESET [--controller KIND] [--set ...] [--contact limit|native|native-free]
                    [--integrator RK4|Euler|implicit] [--timestep S] [--plot FILE.png]

A config source ``-`` is a TOML config read from stdin (``gripcore config paper_case2 |
gripcore run -``). ``--format json`` prints one strict JSON object (per-axis metrics as
``{"x1": ..., ..., "y3": ...}``, NaN and infinities as ``null``), ``--format csv`` every
value at full precision; ``--quiet`` leaves only errors on stderr (no warnings, progress
or notes). ``--plot-kind KIND`` implies ``--plot``: without ``--plot FILE`` the plot is
written to ``NAME-KIND.png`` in the current directory (NAME the preset or the config
file's name, ``stdin`` for ``-``). ``--metrics`` names are checked (with a did-you-mean)
before the sweep runs. Plots are drawn on plain matplotlib Figures and saved: no backend
is chosen and no window opened.

``--set`` values are TOML values (``controller.Kv=30``, ``controller.kind="pd"``,
``contact.points=[0.1,0.1,0.1,0.1,0.1,0.1]``); a bare word is a string
(``controller.kind=pd``); ``--grid`` values are TOML values separated by commas outside
brackets and quotes (``--grid contact.ks=300,[100,200,300,300,300,300]``). Exit codes: 0
success (a sweep succeeds even when some of its runs diverged: they are rows; a reader
that closes the pipe early, as ``| head``, is not an error either), 1 the run failed
(diverged, plotting unavailable), 2 bad usage, configuration or file (one ``error:`` line,
never a traceback), 130 interrupted (a sweep's finished rows are kept in ``--out``), 143 a
sweep terminated by SIGTERM (its finished rows kept as on Ctrl-C).

One module per subcommand (:mod:`~gripcore.cli.run`, :mod:`~gripcore.cli.presets` for
``presets`` and ``config``, :mod:`~gripcore.cli.sweep`, :mod:`~gripcore.cli.reproduce`,
:mod:`~gripcore.cli.mujoco`);
``--controller`` takes the core's words for ``controller.kind``, ``--plot-kind`` the names
of :data:`gripcore.plot.KINDS`.
"""

from __future__ import annotations

import argparse
import os
import sys
from typing import Sequence

from .._version import __version__
from ..errors import ConfigError
from . import mujoco, presets, reproduce, run, sweep, tune
from ._common import UsageError, parse_grid, parse_set
from ._tables import format_metrics, format_sweep

__all__ = ["build_parser", "format_metrics", "format_sweep", "main", "parse_grid", "parse_set"]


def build_parser() -> argparse.ArgumentParser:
    """The ``gripcore`` argument parser."""
    p = argparse.ArgumentParser(
        prog="gripcore",
        description="Simulate a three-finger gripper under grasping controllers "
        "(Jagannathan & Galan, adaptive critic NN).",
    )
    p.add_argument("--version", action="version", version=f"gripcore {__version__}")
    sub = p.add_subparsers(dest="command", metavar="COMMAND", required=True)
    run.add_parser(sub)
    presets.add_parsers(sub)
    sweep.add_parser(sub)
    tune.add_parser(sub)
    reproduce.add_parser(sub)
    mujoco.add_parser(sub)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit code."""
    argv = list(sys.argv[1:] if argv is None else argv)
    # A closed stderr (`2>&-`) drops the notes, never sends them to stdout; a closed
    # stdout is refused before any work.
    err = sys.stderr if sys.stderr is not None else open(os.devnull, "w", encoding="utf-8")
    out = sys.stdout
    if out is None:
        print("error: standard output is closed: nothing could be printed", file=err)
        return 2
    try:
        if argv and argv[0] == "reproduce":
            return reproduce.command(argv[1:])
        parser = build_parser()
        try:
            args = parser.parse_args(argv)
        except SystemExit as e:  # --help, --version, usage errors
            return int(e.code or 0) if not isinstance(e.code, str) else 2
        if args.command == "reproduce":
            return reproduce.command([])
        code = int(args.func(args, out, err))
        out.flush()  # a closed pipe shows here, not in Python's flush at exit
        return code
    except KeyboardInterrupt:
        # Ctrl-C (a sweep reports its kept rows itself): a line, no traceback.
        print("interrupted", file=err)
        return 130
    except BrokenPipeError:
        # The reader went away (`gripcore presets | head -1`): not an error of ours.
        # Point stdout at /dev/null so that Python's own flush at exit does not fail too.
        _silence_stdout()
        return 0
    except (ConfigError, UsageError, ValueError, OSError, RecursionError) as e:
        # Bad input of any kind (ConfigError is a ValueError; OSError covers files that
        # cannot be read or written): one line, no traceback.
        print(f"error: {e}", file=err)
        return 2


def _silence_stdout() -> None:
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        os.close(devnull)
    except (OSError, ValueError, AttributeError):  # pragma: no cover - no real stdout
        pass
