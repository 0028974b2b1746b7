"""Saving a result keeps what the user set up: a symbolic link stays a link (to the new
content), a 0600 file stays 0600, a legal long name can be written; and a damaged
``divergence`` member or a metric beyond float64 is a ``ResultFileError`` naming the
file. Each test failed before its fix."""

from __future__ import annotations

import json
import os
import stat

import numpy as np
import pytest

import gripcore
from conftest import assert_results_identical, run_quiet

pytestmark = pytest.mark.filterwarnings("ignore::gripcore.GripcoreWarning")


@pytest.fixture(scope="module")
def res():
    return run_quiet(gripcore.Config().replace_many({"controller.kind": "pd", "sim.t_end": 0.02}))


@pytest.fixture(scope="module")
def other():
    return run_quiet(gripcore.Config().replace_many({"controller.kind": "pd", "sim.t_end": 0.03}))


@pytest.mark.skipif(not hasattr(os, "symlink"), reason="no symbolic links")
def test_a_save_through_a_symlink_replaces_its_target(res, other, tmp_path):
    target = tmp_path / "data" / "run.npz"
    target.parent.mkdir()
    res.save(target)
    link = tmp_path / "latest.npz"
    link.symlink_to(target)
    other.save(link)
    assert link.is_symlink() and link.resolve() == target.resolve()
    assert_results_identical(gripcore.load(target), other)
    assert sorted(p.name for p in target.parent.iterdir()) == ["run.npz"]  # no temporary left


@pytest.mark.skipif(os.name != "posix", reason="POSIX permission bits")
def test_a_resave_keeps_the_files_permissions(res, other, tmp_path):
    path = res.save(tmp_path / "run.npz")
    os.chmod(path, 0o600)
    other.save(path)
    assert stat.S_IMODE(os.stat(path).st_mode) == 0o600
    assert_results_identical(gripcore.load(path), other)


def test_a_legal_long_name_is_saved(res, tmp_path):
    name = "r" * 251 + ".npz"  # 255 bytes, the longest most file systems take
    try:
        (tmp_path / name).write_bytes(b"")
        (tmp_path / name).unlink()
    except OSError:  # pragma: no cover - a file system with shorter names
        pytest.skip("this file system takes no 255-byte names")
    path = res.save(tmp_path / name)
    assert path.name == name
    assert_results_identical(gripcore.load(path), res)
    assert sorted(p.name for p in tmp_path.iterdir()) == [name]


def test_a_sweep_streams_to_a_long_name(tmp_path):
    pytest.importorskip("pandas")
    name = "s" * 251 + ".csv"
    try:
        (tmp_path / name).write_bytes(b"")
        (tmp_path / name).unlink()
    except OSError:  # pragma: no cover
        pytest.skip("this file system takes no 255-byte names")
    sw = gripcore.sweep(gripcore.Config().replace_many({"controller.kind": "pd",
                                                        "sim.t_end": 0.01}),
                        {"controller.Kv": [10.0, 20.0]}, progress=False, out=tmp_path / name)
    assert len(sw) == 2 and (tmp_path / name).exists()


# ---------------------------------------------------------------- damaged members


def _members(res, tmp_path):
    res.save(tmp_path / "good.npz")
    with np.load(tmp_path / "good.npz") as z:
        return {k: z[k] for k in z.files}


@pytest.mark.parametrize("divergence", [
    {"t": "soon", "axis": 0, "quantity": "position"},
    {"t": None, "axis": 0, "quantity": "position"},
    {"t": float("inf"), "axis": 0, "quantity": "position"},
    {"t": 10**400, "axis": 0, "quantity": "position"},
    {"t": 0.01, "axis": 0, "quantity": 3},
    {"t": 0.01, "axis": 0, "quantity": "position", "message": ["x"]},
])
def test_a_damaged_divergence_is_a_result_file_error(res, tmp_path, divergence):
    m = _members(res, tmp_path)
    m["divergence"] = np.array(json.dumps(divergence))
    path = tmp_path / "bad.npz"
    np.savez(path, **m)
    with pytest.raises(gripcore.ResultFileError) as info:
        gripcore.load(path)
    assert str(path) in str(info.value) and "divergence" in str(info.value)


@pytest.mark.parametrize("value", ["10" + "0" * 400, "[1, 2, 3, 4, 5, 1" + "0" * 400 + "]"])
def test_a_metric_beyond_float64_is_a_result_file_error(res, tmp_path, value):
    m = _members(res, tmp_path)
    metrics = json.loads(str(m["metrics"]))
    name = next(iter(metrics))
    metrics[name] = "BIG"
    text = json.dumps(metrics).replace('"BIG"', value, 1)
    m["metrics"] = np.array(text)
    path = tmp_path / "bad.npz"
    np.savez(path, **m)
    with pytest.raises(gripcore.ResultFileError) as info:
        gripcore.load(path)
    assert str(path) in str(info.value) and name in str(info.value)


@pytest.mark.skipif(not hasattr(os, "symlink"), reason="no symbolic links")
@pytest.mark.parametrize("suffix", [".csv", ".parquet"])
def test_a_sweeps_rows_through_a_symlink_replace_its_target(tmp_path, suffix):
    pytest.importorskip("pandas")
    if suffix == ".parquet":
        pytest.importorskip("pyarrow")
    target = tmp_path / "data" / f"rows{suffix}"
    target.parent.mkdir()
    target.write_bytes(b"old")
    link = tmp_path / f"latest{suffix}"
    link.symlink_to(target)
    base = gripcore.Config().replace_many({"controller.kind": "pd", "sim.t_end": 0.01})
    grid = {"controller.Kv": [10.0, 20.0]}
    sw = gripcore.sweep(base, grid, progress=False, out=link)
    assert link.is_symlink() and link.resolve() == target.resolve()
    again = gripcore.sweep(base, grid, progress=False, out=link, resume=True)
    assert len(again) == len(sw) == 2
    assert sorted(p.name for p in target.parent.iterdir()) == [target.name]
