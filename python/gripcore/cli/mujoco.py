"""``gripcore mujoco CONFIG.toml|PRESET``: run the config in MuJoCo, print its metrics and
how far it is from gripcore's own plant (needs ``gripcore[mujoco]``)."""

from __future__ import annotations

import argparse
import warnings
from typing import Any, TextIO

from .._atomic import atomic_path, check_writable
from .._axes import AXES
from ..errors import SimulationDiverged
from ..provenance import provenance
from ..result import result_path
from ..study.saved import metric_units
from ._common import (
    UsageError,
    add_config_arguments,
    add_output_arguments,
    dump_json,
    load_config,
    print_warnings,
)
from ._tables import format_metrics, metrics_csv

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
                   help="save both trajectories (needs gripcore[plot]): one line per distinct "
                        "axis, the note says which axes coincide")
    p.add_argument("--save", metavar="FILE.npz",
                   help="save the MuJoCo run (arrays, metrics, config; gripcore.load reads it)")
    add_output_arguments(p, "the metrics and the agreement")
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
    save_path = None
    if args.save:  # checked before the run
        try:
            save_path = check_writable(result_path(args.save))
        except ValueError as e:
            raise UsageError(f"--save {args.save}: {e}") from None
    if args.plot:
        check_writable(args.plot)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            a = gm.compare(cfg, contact=args.contact, integrator=args.integrator,
                           timestep=args.timestep)
        except SimulationDiverged as e:
            if not args.quiet:
                print_warnings(caught, err)
            print(f"error: {e}", file=err)
            return 1
    seen: set[str] = set()
    if not args.quiet:
        print_warnings([w for w in caught
                        if not (str(w.message) in seen or seen.add(str(w.message)))], err)
    p = a.mujoco.mujoco  # type: ignore[attr-defined]
    header = (f"{args.config}: controller {cfg.controller.kind}, MuJoCo "
              f"{gm.import_mujoco().__version__} {args.integrator} at {p.timestep:g} s, contact "
              f"{args.contact}, control {cfg.sim.control_rate:g} Hz, t_end {cfg.sim.t_end:g} s")
    note = out if args.format == "table" else (None if args.quiet else err)
    grasp = gm.grasp(a.mujoco) if args.contact != "limit" else None
    if args.format == "table":
        print(header, file=out)
        print(format_metrics(a.mujoco.metrics, cfg.controller.kind), file=out)
        print(a.summary(), file=out)
        for line in _grasp_lines(grasp):
            print(line, file=out)
    elif args.format == "csv":
        if note is not None:
            print(header, file=note)
        out.write(metrics_csv(a.mujoco.metrics))
    if save_path is not None:
        path = a.mujoco.save(save_path)
        if note is not None:
            print(f"saved {path}", file=note)
    if args.plot:
        try:
            fig = figure(a)
        except ImportError as e:
            print(f"error: {e}", file=err)
            return 1
        with atomic_path(args.plot) as tmp:
            fig.savefig(tmp, dpi=150, format=args.plot.rsplit(".", 1)[-1].lower())
        if note is not None:
            print(f"wrote {args.plot}", file=note)
    if args.format == "json":
        n = min(len(a.mujoco.t), len(a.gripcore.t))
        dump_json({
            "source": args.config, "controller": cfg.controller.kind,
            "contact": args.contact, "integrator": args.integrator, "timestep": p.timestep,
            "axes": list(AXES), "metrics": a.mujoco.metrics, "units": metric_units(),
            "agreement": {"summary": a.summary(),
                          "max_abs_dq": float(abs(a.mujoco.q[:n] - a.gripcore.q[:n]).max()),
                          "final_abs_dforce": float(abs(a.mujoco.force[n - 1]
                                                        - a.gripcore.force[n - 1]).max())},
            "grasp": grasp, "saved": None if save_path is None else str(save_path),
            "plot": args.plot, "provenance": provenance(a.mujoco.config),
        }, out)
    return 0


def _grasp_lines(g: Any) -> list[str]:
    """What the native contact did, a line per finger (none for the soft limit)."""
    if g is None:
        return []
    lines = [
        f"finger {i + 1}: contact {'made' if f['contact_made'] else 'never made'}, kept "
        f"{100 * f['contact_kept']:.0f}% after, final normal force "
        f"{f['final_normal_force']:.3f} N (axes {f['final_force'][0]:.3f}, "
        f"{f['final_force'][1]:.3f}; desired {f['force_des'][0]:.3f}, "
        f"{f['force_des'][1]:.3f}), slid {f['slide_deg']:.1f} deg"
        for i, f in enumerate(g["fingers"])
    ]
    if "object_drift" in g:
        lines.append(f"object drifted {1e3 * g['object_drift']:.2f} mm")
    return lines


def distinct_axes(q: Any) -> tuple[list[int], str]:
    """The axes whose trajectories differ (the first of each group of identical ones, to
    1e-12 of the largest value) and a note naming the ones left out because they repeat
    another (the symmetric geometry gives x1 = y1, x2 = y3, y2 = x3)."""
    import numpy as np

    scale = max(float(np.nanmax(np.abs(q))), 1e-300)
    keep: list[int] = []
    same: list[str] = []
    for j in range(len(AXES)):
        twin = next((k for k in keep if np.nanmax(np.abs(q[:, j] - q[:, k])) <= 1e-12 * scale), None)
        if twin is None:
            keep.append(j)
        else:
            same.append(f"{AXES[j]} = {AXES[twin]}")
    if not same:
        return keep, "all six axes drawn: every axis differs"
    return keep, (f"{len(keep)} axes drawn; the others repeat them (symmetric geometry): "
                  + ", ".join(same))


def figure(a: Any) -> Any:
    """Both runs' positions and forces against time, one line per distinct axis (the
    note under the figure names the axes left out as repeats), and their difference."""
    from .._plot_base import file_figure

    fig = file_figure(figsize=(7, 7.4))
    axes = fig.subplots(3, 1, sharex=True)
    drawn, why = distinct_axes(a.gripcore.q)
    for k, j in enumerate(drawn):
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
    fig.tight_layout(rect=(0, 0.04, 1, 1))
    fig.text(0.5, 0.012, why, ha="center", fontsize=8, style="italic")
    return fig
