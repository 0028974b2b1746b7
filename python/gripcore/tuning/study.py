""":func:`tune`: gains tuned with optuna over an object set, in batches, resumable."""

from __future__ import annotations

import hashlib
import sys
import warnings
from typing import Any

import numpy as np

from .._sources import coerce_config
from ..errors import ConfigError, GripcoreWarning
from ..study.executors import resolve_executor
from .objectives import aggregate as aggregate_costs
from .objectives import check_aggregate, resolve_objective
from .objects import object_set
from .result import TuneResult
from .scoring import score
from .space import resolve_space, suggest
from .storage import open_study

__all__ = ["optuna_module", "tune"]

TUNE_EXTRA = "pip install 'gripcore[tune]'"
INTERRUPTED = "gripcore_interrupted"


def optuna_module() -> Any:
    """``optuna``, or an ImportError that names the extra."""
    try:
        import optuna
    except ImportError as e:
        raise ImportError(f"gripcore.tune needs optuna: {TUNE_EXTRA}") from e
    return optuna


def _fingerprint(cfg: Any, space: Any, objective: str, objs: list[Any], how: Any) -> str:
    h = hashlib.sha256()
    for part in (cfg.to_toml(), repr(sorted(space.items())), objective, repr(how),
                 *(o.to_toml() for o in objs)):
        h.update(part.encode())
        h.update(b"\0")
    return h.hexdigest()[:16]


def _finished(study: Any) -> int:
    """Trials that ran to an end (complete or failed), not those cut by an interruption."""
    from optuna.trial import TrialState

    return sum(
        1 for t in study.get_trials(deepcopy=False)
        if t.state in (TrialState.COMPLETE, TrialState.FAIL) and INTERRUPTED not in t.user_attrs
    )


def _close_interrupted(study: Any) -> int:
    """Mark the trials a killed process left running as failed (and not counted): their
    runs never finished, so none ran twice. Returns how many."""
    from optuna.trial import TrialState

    n = 0
    for t in study.get_trials(deepcopy=False, states=(TrialState.RUNNING,)):
        study._storage.set_trial_user_attr(t._trial_id, INTERRUPTED, True)
        study._storage.set_trial_state_values(t._trial_id, TrialState.FAIL)
        n += 1
    return n


def tune(
    cfg: Any,
    space: Any = None,
    objective: Any = "claims",
    objects: Any = None,
    *,
    trials: int = 50,
    seed: int = 0,
    storage: str | None = None,
    study_name: str = "gripcore",
    aggregate: Any = "mean",
    n_objects: int | None = None,
    batch: int | None = None,
    threads: int | None = None,
    executor: Any = None,
    progress: bool | None = None,
) -> TuneResult:
    """Tune ``cfg``'s gains with optuna (``pip install 'gripcore[tune]'``).

    Args:
        cfg: the config to start from (its gains are the baseline): a Config, dict, TOML
            path or preset name.
        space: None (the law's default space, :data:`~gripcore.tuning.space.GAINS`), a
            list of fields (each with its schema range), or a dict of field ->
            :mod:`gripcore.sample` distribution (``LogUniform``: a log-scale float).
        objective: a built-in name (:data:`~gripcore.tuning.objectives.OBJECTIVES`:
            ``"claims"``, ``"tracking"``, ``"force"``, ``"damage"``, ``"grasp_held"``, ...),
            any metric's name, or ``f(result) -> float``; minimised.
        objects: the object set (:mod:`gripcore.tuning.objects`): None, an int, a sample
            spec (with ``n_objects``) or a list of configs / overrides.
        trials: the total number of trials the study should hold: resuming a stored study
            runs only the missing ones.
        seed: seeds the sampler (TPE) and the object draws: the same arguments give the
            same study.
        storage: an optuna storage URL, ``"sqlite:///study.db"``: every finished trial is
            written as it is told, so a study killed at any point resumes from the file.
        study_name: the study's name in ``storage``.
        aggregate: a trial's value over the objects: ``"mean"``, ``"worst"`` or a
            quantile in (0, 1).
        batch: trials asked at once and run in one ``simulate_many`` call (default 8).
        threads: core threads; executor: a concurrent.futures Executor or Dask, as in
            :func:`gripcore.sweep`.
        progress: a tqdm bar over the trials (None: when stderr is a terminal).

    A trial whose config is invalid, or any of whose runs diverges (or gives a non-finite
    cost), is told as failed and the study goes on.
    """
    optuna = optuna_module()
    from optuna.trial import TrialState

    base = coerce_config(cfg)
    dist = resolve_space(base, space)
    name, fn, needs_result = resolve_objective(objective)
    how = check_aggregate(aggregate)
    for what, n, low in (("trials", trials, 1), ("batch", 8 if batch is None else batch, 1),
                         ("seed", seed, 0)):
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < low:
            kind = "a positive integer" if low else "an integer >= 0"
            raise ValueError(f"{what} must be {kind}, got {n!r}")
    size = 8 if batch is None else int(batch)
    objs = object_set(base, objects, n_objects, seed)
    pool = resolve_executor(executor)
    key = _fingerprint(base, dist, name, objs, how)

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    study = open_study(optuna, storage, study_name)
    stored = study.user_attrs.get("gripcore_fingerprint")
    if stored is not None and stored != key:
        raise ValueError(
            f"study {study_name!r} in {storage} was made with another config, space, objective "
            "or object set: give another study_name or storage"
        )
    caught: dict[str, None] = {}
    if stored is None:
        study.set_user_attr("gripcore_fingerprint", key)
        costs, recs = score(objs, fn, needs_result, threads, pool)
        for r in recs:
            caught.update(dict.fromkeys(r["warnings"]))
        study.set_user_attr("baseline_costs", [float(c) for c in costs])
        study.set_user_attr("baseline_value", aggregate_costs(costs, how))
    _close_interrupted(study)
    done = _finished(study)
    # A sampler seeded from (seed, trials already held): a resumed study does not repeat
    # the first one's draws, and the same history resumes the same way.
    study.sampler = optuna.samplers.TPESampler(
        seed=int(np.random.SeedSequence([seed, len(study.trials)]).generate_state(1)[0]),
    )
    bar = _bar(trials, done, progress)
    try:
        while done < trials:
            n = min(size, trials - done)
            asked = [study.ask() for _ in range(n)]
            runs, plans = [], []
            for t in asked:
                values = suggest(t, dist)
                try:
                    cfgs = [o.replace_many(values) for o in objs]
                except ConfigError as e:
                    plans.append((t, None, str(e)))
                    continue
                plans.append((t, slice(len(runs), len(runs) + len(cfgs)), None))
                runs.extend(cfgs)
            costs, recs = score(runs, fn, needs_result, threads, pool) if runs else (np.array([]), [])
            for r in recs:
                caught.update(dict.fromkeys(r["warnings"]))
            for t, where, why in plans:
                if where is None:
                    t.set_user_attr("failed", why)
                    study.tell(t, state=TrialState.FAIL)
                    continue
                c = costs[where]
                value = aggregate_costs(c, how)
                t.set_user_attr("costs", [float(x) for x in c])
                if np.isnan(value):
                    t.set_user_attr("failed", f"{int(np.isnan(c).sum())} of {len(c)} runs diverged "
                                    "or gave a non-finite cost")
                    study.tell(t, state=TrialState.FAIL)
                else:
                    study.tell(t, value)
            done += n
            if bar is not None:
                bar.update(n)
    finally:
        if bar is not None:
            bar.close()
    for w in caught:
        warnings.warn(w, GripcoreWarning, stacklevel=2)
    return TuneResult(study=study, config=base, space=dist, objective=name, objects=objs,
                      aggregate=how, cost_fn=fn, needs_result=needs_result, threads=threads)


def _bar(total: int, initial: int, progress: bool | None) -> Any:
    if progress is False or (progress is None and not sys.stderr.isatty()):
        return None
    try:
        from tqdm.auto import tqdm
    except ImportError:
        if progress:
            raise ImportError("progress=True needs tqdm: pip install tqdm") from None
        return None
    return tqdm(total=total, initial=initial, unit="trial", desc="tune", leave=False)
