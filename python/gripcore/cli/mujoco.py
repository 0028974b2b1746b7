"""``gripcore mujoco CONFIG.toml|PRESET``: run the config in MuJoCo, print its metrics and
how far it is from gripcore's own plant (needs ``gripcore[mujoco]``)."""

from __future__ import annotations

import argparse
import warnings
from typing import Any, TextIO

from .._axes import AXES
from ..errors import SimulationDiverged
from ._common import add_config_arguments, load_config, print_warnings
from ._tables import format_metrics

__all__ = ["add_parser", "command"]


def add_parser(sub: Any) -> None:
    """Add ``mujoco`` to the subparsers ``sub``."""
    p = sub.add_parser(
        "mujoco",
        help="run in MuJoCo and compare with the built-in plant (needs gripcore[mujoco])",
        description="Run a TOML config or a preset with gripcore's controller against the "
        "gripper in MuJoCo; print the metrics and the agreement with gripcore's own plant "
        "(RK4: the sampled mode; Euler or implicit: the continuous mode).",
    )
    add_config_arguments(p)
    p.add_argument("--contact", choices=("limit", "native", "native-free"), default="limit",
                   help="contact model: a soft joint limit per axis (default), a fingertip "
                   "against a fixed cylinder, or against a free one")
    p.add_argument("--integrator", choices=("RK4", "Euler", "implicit", "implicitfast"),
                   default="RK4", help="MuJoCo's integrator (default RK4)")
    p.add_argument("--timestep", type=float, metavar="S",
                   help="MuJoCo's step, s (default: the control period)")
    p.add_argument("--plot", metavar="FILE.png",
                   help="save both trajectories (needs gripcore[plot])")
    p.set_defaults(func=command)


def command(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """Run it; exit code 0, 1 if MuJoCo is missing or a run diverged."""
    try:
        from .. import mujoco as gm

        gm.import_mujoco()
    except ImportError as e:
        print(f"error: {e}", file=err)
        return 1
    cfg = load_config(args.config, args.controller, args.set or [])
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            a = gm.compare(cfg, contact=args.contact, integrator=args.integrator,
                           timestep=args.timestep)
        except SimulationDiverged as e:
            print_warnings(caught, err)
            print(f"error: {e}", file=err)
            return 1
    seen: set[str] = set()
    print_warnings([w for w in caught if not (str(w.message) in seen or seen.add(str(w.message)))], err)
    p = a.mujoco.mujoco  # type: ignore[attr-defined]
    print(
        f"{args.config}: controller {cfg.controller.kind}, MuJoCo {gm.import_mujoco().__version__} "
        f"{args.integrator} at {p.timestep:g} s, contact {args.contact}, control "
        f"{cfg.sim.control_rate:g} Hz, t_end {cfg.sim.t_end:g} s",
        file=out,
    )
    print(format_metrics(a.mujoco.metrics), file=out)
    print(a.summary(), file=out)
    if args.contact != "limit":
        g = gm.grasp(a.mujoco)
        for i, f in enumerate(g["fingers"]):
            print(
                f"finger {i + 1}: contact {'made' if f['contact_made'] else 'never made'}, kept "
                f"{100 * f['contact_kept']:.0f}% after, final normal force "
                f"{f['final_normal_force']:.3f} N (axes {f['final_force'][0]:.3f}, "
                f"{f['final_force'][1]:.3f}; desired {f['force_des'][0]:.3f}, "
                f"{f['force_des'][1]:.3f}), slid {f['slide_deg']:.1f} deg",
                file=out,
            )
        if "object_drift" in g:
            print(f"object drifted {1e3 * g['object_drift']:.2f} mm", file=out)
    if args.plot:
        try:
            fig = figure(a)
        except ImportError as e:
            print(f"error: {e}", file=err)
            return 1
        fig.savefig(args.plot, dpi=150)
        print(f"wrote {args.plot}", file=out)
    return 0


def figure(a: Any) -> Any:
    """Both runs' positions and forces against time, and their difference."""
    from .._plot_base import file_figure

    fig = file_figure(figsize=(7, 7))
    axes = fig.subplots(3, 1, sharex=True)
    for k, j in enumerate((0, 2, 3)):  # finger 1's x, finger 2's x and y
        name = AXES[j]
        axes[0].plot(a.gripcore.t, 1e3 * a.gripcore.q[:, j], color=f"C{k}", label=f"{name} gripcore")
        axes[0].plot(a.mujoco.t, 1e3 * a.mujoco.q[:, j], "--", color=f"C{k}", label=f"{name} MuJoCo")
        axes[1].plot(a.gripcore.t, a.gripcore.force[:, j], color=f"C{k}")
        axes[1].plot(a.mujoco.t, a.mujoco.force[:, j], "--", color=f"C{k}")
    n = min(len(a.mujoco.t), len(a.gripcore.t))
    axes[2].semilogy(a.mujoco.t[:n], abs(a.mujoco.q[:n] - a.gripcore.q[:n]).max(axis=1) + 1e-18)
    axes[0].set_ylabel("q, mm")
    axes[0].legend(ncol=3, fontsize=7)
    axes[1].set_ylabel("force, N")
    axes[2].set_ylabel("max |dq|, m")
    axes[2].set_xlabel("t, s")
    axes[0].set_title(a.summary(), fontsize=9)
    fig.tight_layout()
    return fig
