"""``gripcore tune PRESET --controller pd --trials 200 --objects 16 --storage study.db
--out best.toml``: gains tuned with optuna over drawn objects (``gripcore[tune]``)."""

from __future__ import annotations

import argparse
import warnings
from typing import Any, TextIO

from ..errors import ConfigError, in_context
from ..sample import parse as parse_sample
from ._common import UsageError, add_config_arguments, load_config, print_warnings

__all__ = ["add_parser", "command"]


def add_parser(sub: Any) -> None:
    """Add ``tune`` to the subparsers ``sub``."""
    p = sub.add_parser(
        "tune",
        help="tune a controller's gains with optuna over drawn objects (gripcore[tune])",
        description="Tune the gains of a config or preset (the law's default space, or "
        "--space) to minimise --objective over --objects drawn objects, and print the best "
        "value against the starting gains'. With --storage the study lives in a SQLite file: "
        "run the same command again to resume it up to --trials.",
    )
    add_config_arguments(p)
    p.add_argument("--trials", type=int, default=50, metavar="N",
                   help="total trials of the study (default 50)")
    p.add_argument("--objects", type=int, default=8, metavar="N",
                   help="objects drawn from the default object spec (default 8)")
    p.add_argument("--sample", action="append", metavar="section.field=DIST",
                   help="draw the objects from these distributions instead "
                   "(as `gripcore sweep --sample`)")
    p.add_argument("--space", action="append", metavar="section.field[=DIST]",
                   help="a field to tune (its schema range, or DIST such as "
                   "loguniform:1:100); repeatable; default: the law's gains")
    p.add_argument("--objective", default="claims",
                   help="claims (default), tracking, force, damage, overshoot, grasp_held, "
                   "or any metric's name")
    p.add_argument("--aggregate", default="mean",
                   help="over the objects: mean (default), worst, or a quantile such as 0.9")
    p.add_argument("--seed", type=int, default=0, metavar="S", help="seed (default 0)")
    p.add_argument("--batch", type=int, default=None, metavar="N",
                   help="trials run at once in one core batch (default 8)")
    p.add_argument("--storage", metavar="FILE.db|URL",
                   help="a SQLite file (or an optuna storage URL) that keeps the study")
    p.add_argument("--study-name", default="gripcore", help="the study's name in --storage")
    p.add_argument("--out", metavar="BEST.toml", help="write the best config as TOML")
    p.add_argument("--threads", type=int, metavar="N", help="core threads (default: all cores)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument("--quiet", action="store_true", help="no warnings on stderr")
    p.set_defaults(func=command)


def _specs(items: Any, what: str, default_none: bool) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for item in items or []:
        key, eq, text = item.partition("=")
        key = key.strip()
        if "." not in key or (not eq and not default_none):
            raise UsageError(f"--{what} {item!r}: must be section.field=DIST")
        if key in out:
            raise UsageError(f"--{what} {key} given twice")
        try:
            out[key] = parse_sample(text) if eq else None
        except ConfigError as e:
            raise in_context(e, f"--{what} {key}") from None
    return out


def command(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """Run (or resume) the study, print the best value and write ``--out``."""
    from ..tuning import tune

    for opt in ("trials", "objects", "threads", "batch"):
        value = getattr(args, opt)
        if value is not None and value < 1:
            raise UsageError(f"--{opt} must be >= 1, got {value}")
    try:
        how: Any = float(args.aggregate)
    except ValueError:
        how = args.aggregate
    cfg = load_config(args.config, args.controller, args.set or [])
    sample = _specs(args.sample, "sample", False)
    space = _specs(args.space, "space", True) or None
    storage = args.storage
    if storage is not None and "://" not in storage:
        storage = f"sqlite:///{storage}"
    objects: Any = sample if sample else args.objects
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            tr = tune(cfg, space, args.objective, objects, n_objects=args.objects,
                      trials=args.trials, seed=args.seed, storage=storage,
                      study_name=args.study_name, aggregate=how, batch=args.batch,
                      threads=args.threads, progress=False if args.no_progress else None)
    except ImportError as e:
        print(f"error: {e}", file=err)
        return 1
    except KeyboardInterrupt:
        kept = f"; the finished trials are kept in {args.storage}" if args.storage else ""
        print(f"interrupted{kept}", file=err)
        return 130
    if not args.quiet:
        print_warnings(caught, err)
    print(f"{args.config}: controller {cfg.controller.kind}, objective {tr.objective} "
          f"({tr.aggregate}) over {len(tr.objects)} objects, {len(tr.study.trials)} trials "
          f"({tr.n_failed} failed)", file=out)
    print(f"baseline {tr.baseline_value:.6g}  best {tr.best_value:.6g} "
          f"(trial {tr.study.best_trial.number})", file=out)
    for k, v in tr.best_params.items():
        print(f"  {k} = {v!r}", file=out)
    if args.out:
        tr.save(args.out)
        print(f"wrote {args.out}", file=out)
    return 0
