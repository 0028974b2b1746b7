"""Parameter sweeps and Monte Carlo runs: :func:`sweep` and :class:`SweepResult`.

    import gripcore
    sw = gripcore.sweep(
        gripcore.presets.paper_case2("pd").replace("sim.t_end", 2.0),
        grid={"controller.Kv": [10, 20, 40], "noise.position": [0.0, 1e-5]},
        runs=20, seed=1,
    )
    sw.metrics            # pandas DataFrame, one row per run
    sw.summary()          # one row per grid point, metrics averaged over the runs
    sw.to_parquet("sweep.parquet")
    sw.metric("final_force_error", axis="x1")   # a per-axis metric's column, by name
    sw.to_xarray()        # an xarray.Dataset over (grid..., run, axis)

Order of the rows (deterministic):

* the grid points are the cartesian product of the grid's values, keys in the order the
  ``grid`` dict gives them, the **last key varying fastest** (as ``itertools.product`` or
  nested ``for`` loops); with ``configs=[...]`` the points are the list, in order;
* each point has ``runs`` rows (one when ``runs`` is None), run index ``0..runs-1``
  innermost: row ``i`` is point ``i // runs``, run ``i % runs``.

Seeds: with ``runs=N``, run ``k`` gets ``sim.seed`` =
``SeedSequence(seed).spawn(N)[k].generate_state(1, numpy.uint64)[0]``. The same ``N``
seeds are used at every grid point (common random numbers: two points differ by their
parameters, not by their noise draws), so the same ``seed`` gives the same sweep, a
different ``seed`` a different one, and adding a grid value does not change the other
points' rows. With ``runs=None`` each point runs once with its own ``sim.seed``.

Where the runs go: by default to the core's parallel batch runner
:func:`gripcore.simulate_many` (``threads`` workers) in chunks, so the progress bar moves;
given a :class:`concurrent.futures.Executor` (a ``ProcessPoolExecutor``, or Dask's
``client.get_executor()``), in batches, each task one ``simulate_many`` of a batch of
configs sent as plain dicts (``Config.to_dict()``), sending back only the metrics unless
``keep_results``. Every executor gives the same rows.

A run that diverges does not stop the sweep: its row has ``diverged=True``, the time,
axis and quantity of the divergence, and missing metrics (NaN; NA for the boolean ones).
Needs pandas (``pip install 'gripcore[sweep]'``); Dask needs
``pip install 'gripcore[dask]'``.

Every grid point is built, and so validated, before the first run: an invalid point raises
a :class:`~gripcore.errors.ConfigError` naming the point and its values, and so does a
point whose logs would not fit in the memory available.

Nothing finished is lost: ``out=`` streams the rows to a CSV or Parquet file as their
batches finish (checked before the first run; :mod:`~gripcore.study.output`); on Ctrl-C
or an error the exception carries the rows done as a :class:`SweepResult` in
``.sweep_result``, and ``resume=True`` with the same ``seed`` runs only the rows the file
does not hold. No warning filter is touched: each run's warnings are kept with its row
and raised once, per distinct message, when the sweep ends.

The parts: :mod:`~gripcore.study.grid` (points and seeds), :mod:`~gripcore.study.executors`
(where the runs go), :mod:`~gripcore.study.frames` (the DataFrames),
:mod:`~gripcore.study.output` (rows streamed to a file),
:mod:`~gripcore.study.result` (:class:`SweepResult`), :mod:`~gripcore.study.saved`
(files with their provenance, :func:`load_sweep`), :mod:`~gripcore.study.labelled`
(``SweepResult.to_xarray``), :mod:`~gripcore.study.runner` (:func:`sweep`).
"""

from __future__ import annotations

from .frames import RUN_COLUMNS
from .grid import grid_points
from .result import SweepResult
from .runner import sweep
from .loading import load_sweep

__all__ = ["RUN_COLUMNS", "SweepResult", "grid_points", "load_sweep", "sweep"]
