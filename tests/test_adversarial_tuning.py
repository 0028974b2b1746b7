"""A hostile user of gripcore.tune, its SQLite storage and compare_tuned: a storage that
is a directory, garbage, another program's database or no URL at all; a study where
every trial fails; a callable objective returning a string; a Normal without bounds in
the space; compare_tuned's counts of zero. Each is an error naming the argument and the
rule (the CLI: one line, no traceback), never the database layer's traceback."""

from __future__ import annotations

import sqlite3
import warnings

import numpy as np
import pytest

import gripcore

optuna = pytest.importorskip("optuna")
pytest.importorskip("pandas")

from gripcore.cli import main  # noqa: E402
from gripcore.sample import LogUniform, Normal  # noqa: E402
from gripcore.tuning import compare_tuned, tune  # noqa: E402

CFG = gripcore.presets.paper_case2("pd").replace("sim.t_end", 0.05)
SPACE = {"controller.Kv": LogUniform(5.0, 50.0)}


def quiet(fn, *a, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", gripcore.GripcoreWarning)
        return fn(*a, **kw)


def one(storage, **kw):
    return quiet(tune, CFG, SPACE, "tracking", trials=1, batch=1, storage=storage,
                 progress=False, **kw)


def test_storage_that_is_a_directory(tmp_path):
    with pytest.raises(ValueError, match="is a directory, not a SQLite file"):
        one(f"sqlite:///{tmp_path}")


def test_storage_in_a_missing_directory(tmp_path):
    with pytest.raises(ValueError, match="does not exist"):
        one(f"sqlite:///{tmp_path / 'no' / 'x.db'}")


def test_storage_that_is_not_a_database(tmp_path):
    bad = tmp_path / "bad.db"
    bad.write_bytes(b"not a database at all, just bytes" * 10)
    with pytest.raises(ValueError, match=r"storage .*bad\.db.* cannot hold an optuna study"):
        one(f"sqlite:///{bad}")
    assert bad.read_bytes().startswith(b"not a database")  # left as it was


def test_storage_of_another_program_is_left_alone(tmp_path):
    other = tmp_path / "app.db"
    con = sqlite3.connect(other)
    con.execute("CREATE TABLE customers (id INTEGER)")
    con.commit()
    con.close()
    with pytest.raises(ValueError, match=r"another program's database \(tables customers\)"):
        one(f"sqlite:///{other}")
    con = sqlite3.connect(other)
    tables = {r[0] for r in con.execute("SELECT name FROM sqlite_master WHERE type='table'")}
    con.close()
    assert tables == {"customers"}  # optuna wrote none of its tables into it


@pytest.mark.parametrize("storage", ["nosuch://x", 5])
def test_storage_that_is_no_url(storage):
    with pytest.raises(ValueError, match="storage"):
        one(storage)


def test_study_name_must_be_a_string(tmp_path):
    with pytest.raises(ValueError, match="study_name must be a non-empty string"):
        one(f"sqlite:///{tmp_path / 's.db'}", study_name="")


def test_an_earlier_tune_file_is_still_accepted(tmp_path):
    db = f"sqlite:///{tmp_path / 's.db'}"
    one(db)
    tr = quiet(tune, CFG, SPACE, "tracking", trials=2, batch=1, storage=db, progress=False)
    assert len(tr.study.trials) == 2


def test_a_study_where_every_trial_failed_says_why():
    # An objective that is NaN on every run fails every trial.
    tr = quiet(tune, CFG, SPACE, lambda r: float("nan"), trials=2, batch=2, progress=False)
    assert tr.n_failed == 2
    for attr in ("best_value", "best_params", "best_config"):
        with pytest.raises(ValueError, match=r"no completed trial: all 2 failed \(the first: 1 of 1 runs"):
            getattr(tr, attr)


@pytest.mark.parametrize("value", ["0.5", None, [0.1], {"a": 1}])
def test_callable_objective_must_return_a_number(value):
    with pytest.raises(TypeError, match=r"objective <lambda>\(result\) must return a real number"):
        quiet(tune, CFG, SPACE, lambda r: value, trials=1, batch=1, progress=False)


def test_callable_objective_returning_numpy_scalars_and_inf():
    tr = quiet(tune, CFG, SPACE, lambda r: np.float32(r.metrics["rms_tracking_error"]),
               trials=1, batch=1, progress=False)
    assert np.isfinite(tr.best_value)
    tr = quiet(tune, CFG, SPACE, lambda r: np.inf, trials=1, batch=1, progress=False)
    assert tr.n_failed == 1  # an infinite cost fails its trial, as NaN does


def test_unbounded_normal_in_the_space_is_refused_before_any_trial(tmp_path):
    db = tmp_path / "n.db"
    with pytest.raises(gripcore.ConfigError, match="needs finite lo and hi"):
        quiet(tune, CFG, {"controller.Kv": Normal(20.0, 5.0)}, "tracking", trials=1,
              storage=f"sqlite:///{db}", progress=False)
    assert not db.exists()  # refused before the study was made


@pytest.mark.parametrize("kw, name", [
    ({"trials": 0}, "trials"), ({"trials": -1}, "trials"), ({"train": 0}, "train"),
    ({"test": 0}, "test"), ({"seeds": 0}, "seeds"), ({"seeds": [-1]}, "seeds"),
    ({"seeds": [1.5]}, "seeds"), ({"seeds": "ab"}, "seeds"), ({"trials": 2.5}, "trials"),
])
def test_compare_tuned_counts(kw, name):
    with pytest.raises(ValueError, match=f"{name} must be"):
        compare_tuned(CFG, **kw)


@pytest.mark.parametrize("make, words", [
    (lambda p: p.mkdir(), "is a directory"),
    (lambda p: p.write_bytes(b"garbage" * 50), "cannot hold an optuna study"),
])
def test_cli_storage_errors_are_one_line(tmp_path, capsys, make, words):
    db = tmp_path / "s.db"
    make(db)
    rc = main(["tune", "paper_case2", "--set", "sim.t_end=0.05", "--objects", "1", "--trials",
               "1", "--no-progress", "--quiet", "--storage", str(db)])
    err = capsys.readouterr().err
    assert rc != 0 and words in err and "Traceback" not in err


def test_cli_every_trial_failed_is_a_clean_error(tmp_path, capsys):
    # "claims" needs a 1 s run (its after-1s error): on 0.05 s every trial fails.
    rc = main(["tune", "paper_case2", "--set", "sim.t_end=0.05", "--objects", "1", "--trials",
               "1", "--no-progress", "--quiet"])
    err = capsys.readouterr().err
    assert rc != 0 and "no completed trial" in err and "Record does not exist" not in err


@pytest.mark.parametrize("kw, rule", [
    ({"seed": -1}, "seed must be an integer >= 0"),
    ({"seed": 1.5}, "seed must be an integer >= 0"),
    ({"batch": 2.5}, "batch must be a positive integer"),
    ({"batch": "a"}, "batch must be a positive integer"),
    ({"trials": 0}, "trials must be a positive integer"),
    ({"trials": -5}, "trials must be a positive integer"),
])
def test_tune_counts_and_seed_are_checked(kw, rule):
    # Before: numpy's "expected non-negative integer", and batch=2.5 silently 2.
    args = {"trials": 1, **kw}
    with pytest.raises(ValueError, match=rule):
        quiet(tune, CFG, SPACE, "tracking", progress=False, **args)


@pytest.mark.parametrize("space", [{}, []])
def test_an_empty_space_is_refused(space):
    # Before: a study of identical trials, each the baseline.
    with pytest.raises(ValueError, match="space must name at least one field"):
        quiet(tune, CFG, space, "tracking", trials=1, progress=False)
