"""Resumed sweeps cannot lie or lose work: a resume is keyed by the sweep's stored
fingerprint (a mismatch is refused by name), seeds come back as uint64, a torn last row
or an empty file is handled, the resume never rewrites the file in place, a failed write
still carries the finished rows, and SIGTERM keeps every finished row of a Parquet file.
Each test failed before its fix."""

from __future__ import annotations

import errno
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

import gripcore
from gripcore.study.result import SweepResult
from gripcore.study import executors, output
from gripcore.study.grid import draw_seeds
from gripcore.study.resume import fingerprint_path

pd = pytest.importorskip("pandas")
pytestmark = pytest.mark.filterwarnings("ignore::gripcore.GripcoreWarning")

GRID = {"controller.Kv": [5.0, 10.0, 20.0]}


def _base(t_end=0.01):
    return gripcore.Config().replace_many({"controller.kind": "pd", "sim.t_end": t_end})


def _sweep(base=None, grid=GRID, **kw):
    kw.setdefault("runs", 2)
    kw.setdefault("seed", 3)
    return gripcore.sweep(_base() if base is None else base, grid, progress=False,
                          batch_size=2, **kw)


def _same(a, b):
    """The same rows, value for value (a text column's missing values are None in memory
    and NaN when read back from CSV: both missing)."""
    assert list(a.columns) == list(b.columns)
    for c in a.columns:
        x, y = a[c], b[c]
        assert x.isna().tolist() == y.isna().tolist(), c
        np.testing.assert_array_equal(x[~x.isna()].to_numpy(), y[~y.isna()].to_numpy(),
                                      err_msg=c)
    assert a["seed"].dtype == b["seed"].dtype == np.uint64


def _interrupted(monkeypatch, after, **kw):
    """A sweep stopped by Ctrl-C in its batch number ``after`` + 1."""
    real, calls = executors.run_configs, []

    def stop(*a, **k):
        calls.append(1)
        if len(calls) > after:
            raise KeyboardInterrupt
        return real(*a, **k)

    monkeypatch.setattr(executors, "run_configs", stop)
    with pytest.raises(KeyboardInterrupt) as info:
        _sweep(**kw)
    monkeypatch.undo()
    return info.value.sweep_result


# ---------------------------------------------------------------- the fingerprint


@pytest.mark.parametrize("change, named", [
    ({"grid": {"controller.Kv": [5.0, 10.0, 40.0]}}, "controller.Kv"),
    ({"seed": 4}, "seed"),
    ({"base": _base(t_end=0.02)}, "sim.t_end"),
    ({"runs": 3}, "runs"),
])
def test_a_resume_of_another_sweep_is_refused_naming_what_changed(tmp_path, change, named):
    out = tmp_path / "rows.csv"
    _sweep(out=out)
    before = out.read_bytes()
    with pytest.raises(ValueError, match=named) as info:
        _sweep(out=out, resume=True, **change)
    assert str(out) in str(info.value)
    assert out.read_bytes() == before  # nothing run, nothing rewritten


def test_rows_without_a_fingerprint_are_refused_and_a_new_sweep_replaces_both(tmp_path):
    out = tmp_path / "rows.csv"
    full = _sweep(out=out)
    fingerprint_path(out).unlink()
    with pytest.raises(ValueError, match="no fingerprint"):
        _sweep(out=out, resume=True)
    _sweep(out=out)  # a new sweep (no resume) writes both again
    again = _sweep(out=out, resume=True)
    _same(again.metrics, full.metrics)


def test_the_same_sweep_resumes_and_runs_nothing_more(tmp_path, monkeypatch):
    out = tmp_path / "rows.parquet"
    pytest.importorskip("pyarrow")
    full = _sweep(out=out)
    monkeypatch.setattr(executors, "run_configs", lambda *a, **k: pytest.fail("ran again"))
    again = _sweep(out=out, resume=True)
    _same(again.metrics, full.metrics)


# ---------------------------------------------------------------- seeds, torn and empty files


def _entropy_below_2_63(runs):
    for s in range(1000):
        seeds, _ = draw_seeds(runs, s)
        if all(x < 2**63 for x in seeds):
            return s
    pytest.skip("no small seed entropy found")  # pragma: no cover


def test_seeds_below_2_63_come_back_exactly_and_resume_again(tmp_path, monkeypatch):
    seed = _entropy_below_2_63(2)
    out = tmp_path / "rows.csv"
    full = _sweep(seed=seed)
    _interrupted(monkeypatch, 1, out=out, seed=seed)
    resumed = _sweep(out=out, resume=True, seed=seed)
    assert resumed.metrics["seed"].dtype == np.uint64
    np.testing.assert_array_equal(resumed.metrics["seed"].to_numpy(), full.metrics["seed"])
    for i in range(len(full)):
        assert resumed.config(i) == full.config(i)
    again = _sweep(out=out, resume=True, seed=seed)  # the rewritten file is accepted
    _same(again.metrics, full.metrics)


def test_a_torn_last_row_is_run_again_not_kept(tmp_path):
    out = tmp_path / "rows.csv"
    full = _sweep(out=out)
    data = out.read_bytes()
    last = data.rstrip(b"\n").rfind(b"\n")
    out.write_bytes(data[: last + 1 + (len(data) - last) // 2])  # half the last row
    resumed = _sweep(out=out, resume=True)
    _same(resumed.metrics, full.metrics)
    assert out.read_bytes() == data  # the whole table again, as the first time


@pytest.mark.parametrize("content", [b"", b"point,controller.Kv,ru"])
def test_an_empty_or_header_only_file_resumes_from_nothing(tmp_path, content):
    out = tmp_path / "rows.csv"
    full = _sweep()
    out.write_bytes(content)
    resumed = _sweep(out=out, resume=True)
    _same(resumed.metrics, full.metrics)


# ---------------------------------------------------------------- writes that fail


def test_a_resume_that_fails_to_write_leaves_the_old_rows(tmp_path, monkeypatch):
    out = tmp_path / "rows.csv"
    _interrupted(monkeypatch, 2, out=out)
    before = out.read_bytes()
    assert before.count(b"\n") == 5  # the header and 4 rows

    def disk_full(fd):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(os, "fsync", disk_full)
    with pytest.raises(OSError, match="No space"):
        _sweep(out=out, resume=True)
    assert out.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["rows.csv", "rows.csv.sweep.json"]


def test_an_oserror_writing_the_rows_carries_the_finished_rows(tmp_path, monkeypatch):
    pytest.importorskip("pyarrow")
    out = tmp_path / "rows.parquet"

    def disk_full(df, path, **kw):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(output, "write_table", disk_full)
    with pytest.raises(OSError, match="No space") as info:
        _sweep(out=out)
    done = info.value.sweep_result
    assert isinstance(done, gripcore.study.SweepResult)
    assert len(done) == 2 and list(done.metrics["point"]) == [0, 0]


def test_an_oserror_in_the_last_rewrite_carries_every_row(tmp_path, monkeypatch):
    out = tmp_path / "rows.csv"
    real = SweepResult.save  # the last rewrite: the whole table with its metadata

    def disk_full(sw, path):
        if len(sw) == 6:
            raise OSError(errno.ENOSPC, "No space left on device")
        return real(sw, path)

    monkeypatch.setattr(SweepResult, "save", disk_full)
    with pytest.raises(OSError) as info:
        _sweep(out=out)
    assert len(info.value.sweep_result) == 6
    assert len(pd.read_csv(out)) == 6  # the streamed rows are all there


def test_sigterm_during_a_parquet_sweep_keeps_every_finished_row(tmp_path):
    pytest.importorskip("pyarrow")
    out = tmp_path / "rows.parquet"
    # No timed rewrite at all in the child: only the stop can write the finished rows.
    code = (
        "import sys, time; import gripcore.study.output as o\n"
        "o.PARQUET_EVERY = float('inf')\n"
        "from gripcore.cli import main\n"
        f"sys.exit(main(['sweep', 'paper_case2', '--controller', 'pd', '--set', "
        f"'sim.t_end=2', '--grid', 'controller.Kv=10,20', '--runs', '2000', '--seed', '1', "
        f"'--threads', '1', '--out', {str(out)!r}, '--quiet']))\n"
    )
    env = {**os.environ, "PYTHONWARNINGS": "ignore"}
    proc = subprocess.Popen([sys.executable, "-c", code], stderr=subprocess.PIPE,
                            stdout=subprocess.PIPE, env=env)
    deadline = time.monotonic() + 120  # the fingerprint is written as the runs start
    while not fingerprint_path(out).exists() and time.monotonic() < deadline:
        assert proc.poll() is None, proc.communicate()
        time.sleep(0.05)
    time.sleep(2.0)  # some batches finished
    assert proc.poll() is None, proc.communicate()
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 143, err.decode()
    kept = len(pd.read_parquet(out))
    assert kept > 0
    assert f"terminated; {kept} finished rows kept" in err.decode()
    assert b"Traceback" not in err
