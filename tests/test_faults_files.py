"""Issue 12, the files and the command line: finished work survives failed writes and
interrupted sweeps, damaged files are one clear error, and the command line prints one
``error:`` line (exit 2) instead of a traceback. Each test failed before its fix."""

from __future__ import annotations

import os
import subprocess
import sys
import zipfile

import numpy as np
import pytest

import gripcore
from gripcore.cli import main
from conftest import assert_results_identical, run_quiet

pytestmark = pytest.mark.filterwarnings("ignore::gripcore.GripcoreWarning")

SMALL = {"controller.kind": "pd", "sim.t_end": 0.02}


@pytest.fixture(scope="module")
def res():
    return run_quiet(gripcore.Config().replace_many(SMALL))


# ---------------------------------------------------------------- atomic writes


def test_a_save_that_fails_part_way_leaves_the_old_file(res, tmp_path, monkeypatch):
    path = res.save(tmp_path / "run.npz")

    def disk_full(f, **arrays):
        f.write(b"PK\x03\x04 half a zip")
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(np, "savez", disk_full)
    with pytest.raises(OSError, match="No space"):
        res.save(path)
    monkeypatch.undo()
    assert_results_identical(gripcore.load(path), res)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run.npz"]  # no temporary left


def test_sweep_tables_are_written_atomically(tmp_path, monkeypatch):
    pd = pytest.importorskip("pandas")
    sw = gripcore.sweep(gripcore.Config().replace_many(SMALL), {"controller.Kv": [10.0, 20.0]},
                        progress=False)
    path = sw.to_csv(tmp_path / "rows.csv")

    def fail(self, target, *a, **k):
        open(target, "w").write("point,contr")
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(pd.DataFrame, "to_csv", fail)
    with pytest.raises(OSError):
        sw.to_csv(path)
    monkeypatch.undo()
    assert len(pd.read_csv(path)) == 2


def test_save_and_load_agree_on_names(res, tmp_path):
    written = res.save(tmp_path / "run")
    assert written.name == "run.npz"
    assert_results_identical(gripcore.load(tmp_path / "run"), res)
    with pytest.raises(ValueError, match=r"\.npz"):
        res.save(tmp_path / "out.csv")
    assert not (tmp_path / "out.csv.npz").exists()


# ---------------------------------------------------------------- damaged result files


def _members(res, tmp_path):
    res.save(tmp_path / "good.npz")
    with np.load(tmp_path / "good.npz") as z:
        return {k: z[k] for k in z.files}


def _write(tmp_path, members, name="bad.npz"):
    path = tmp_path / name
    np.savez(path, **members)
    return path


@pytest.mark.parametrize("damage", [
    "truncated", "garbage", "text", "future_version", "complex", "nan_time", "bad_config",
    "bad_json", "missing_array", "object_config", "wrong_shape", "empty_zip",
])
def test_a_damaged_result_file_is_one_error_naming_the_file(res, tmp_path, damage):
    m = _members(res, tmp_path)
    path = tmp_path / "bad.npz"
    if damage == "truncated":
        path.write_bytes((tmp_path / "good.npz").read_bytes()[:300])
    elif damage == "garbage":
        path.write_bytes(os.urandom(2000))
    elif damage == "text":
        path.write_text("t = 1\n")
    elif damage == "empty_zip":
        zipfile.ZipFile(path, "w").close()
    else:
        if damage == "future_version":
            m["format_version"] = np.array(2)
        elif damage == "complex":
            m["q"] = m["q"] + 1j
        elif damage == "nan_time":
            m["t"] = m["t"].copy()
            m["t"][1] = np.nan
        elif damage == "bad_config":
            m["config"] = np.array("[controller]\nKv = -1.0\n")
        elif damage == "bad_json":
            m["metrics"] = np.array("{not json")
        elif damage == "missing_array":
            del m["f_hat"]
        elif damage == "object_config":
            m["config"] = np.array(3.0)
        elif damage == "wrong_shape":
            m["q"] = m["q"][:, :3]
        _write(tmp_path, m)
    with pytest.raises(gripcore.ResultFileError) as info:
        gripcore.load(path)
    assert isinstance(info.value, ValueError)
    assert str(path) in str(info.value) and info.value.problem


# ---------------------------------------------------------------- sweeps keep what is done


def _base():
    return gripcore.Config().replace_many({**SMALL, "sim.t_end": 0.01})


def test_an_interrupted_sweep_keeps_its_finished_rows_and_resumes(tmp_path, monkeypatch):
    pd = pytest.importorskip("pandas")
    from gripcore.study import executors

    grid = {"controller.Kv": [5.0, 10.0, 20.0, 40.0]}
    full = gripcore.sweep(_base(), grid, runs=2, seed=3, progress=False, batch_size=2)
    real, calls = executors.run_configs, []

    def interrupted(*a, **k):
        calls.append(1)
        if len(calls) == 3:
            raise KeyboardInterrupt
        return real(*a, **k)

    monkeypatch.setattr(executors, "run_configs", interrupted)
    out = tmp_path / "rows.csv"
    with pytest.raises(KeyboardInterrupt) as info:
        gripcore.sweep(_base(), grid, runs=2, seed=3, progress=False, batch_size=2, out=out)
    partial = info.value.sweep_result
    assert len(partial) == 4 and list(partial.metrics["point"]) == [0, 0, 1, 1]
    assert len(pd.read_csv(out)) == 4
    monkeypatch.undo()
    resumed = gripcore.sweep(_base(), grid, runs=2, seed=3, progress=False, batch_size=2,
                             out=out, resume=True)
    assert len(resumed) == 8
    np.testing.assert_allclose(resumed.metrics["rms_tracking_error"],
                               full.metrics["rms_tracking_error"], rtol=1e-12)
    assert len(pd.read_csv(out)) == 8
    with pytest.raises(ValueError, match="seed"):
        gripcore.sweep(_base(), grid, runs=2, seed=4, progress=False, out=out, resume=True)


def test_a_sweep_that_fails_keeps_its_finished_rows(tmp_path, monkeypatch):
    pd = pytest.importorskip("pandas")
    from gripcore.study import executors

    real, calls = executors.run_configs, []

    def failing(*a, **k):
        calls.append(1)
        if len(calls) == 2:
            raise RuntimeError("a worker died")
        return real(*a, **k)

    monkeypatch.setattr(executors, "run_configs", failing)
    out = tmp_path / "rows.parquet"
    pytest.importorskip("pyarrow")
    with pytest.raises(RuntimeError) as info:
        gripcore.sweep(_base(), {"controller.Kv": [5.0, 10.0, 20.0]}, progress=False,
                       batch_size=1, out=out)
    assert len(info.value.sweep_result) == 1
    assert pd.read_parquet(out)["controller.Kv"].tolist() == [5.0]


@pytest.mark.parametrize("where", ["missing_dir", "a_directory", "read_only"])
def test_sweep_out_is_checked_before_any_run(tmp_path, monkeypatch, capsys, where):
    pytest.importorskip("pandas")
    if where == "missing_dir":
        out = tmp_path / "nope" / "x.csv"
    elif where == "a_directory":
        out = tmp_path / "x.csv"
        out.mkdir()
    else:
        if os.geteuid() == 0:
            pytest.skip("root writes in a read-only directory")
        ro = tmp_path / "ro"
        ro.mkdir()
        ro.chmod(0o500)
        out = ro / "x.csv"
    calls = []
    monkeypatch.setattr(gripcore._core, "simulate_many", lambda *a, **k: calls.append(a))
    code = main(["sweep", "paper_case2", "--controller", "pd", "--set", "sim.t_end=0.01",
                 "--grid", "controller.Kv=10,20", "--out", str(out), "--no-progress"])
    captured = capsys.readouterr()
    assert code == 2 and calls == []
    assert captured.err.startswith("error: --out") and "Traceback" not in captured.err
    with pytest.raises(OSError):
        gripcore.sweep(_base(), {"controller.Kv": [10.0]}, progress=False, out=out)
    assert calls == []


# ---------------------------------------------------------------- the command line


def _error_line(capsys, argv):
    code = main(argv)
    err = capsys.readouterr().err
    assert code == 2, err
    assert err.startswith("error: ") and "Traceback" not in err
    return err


def test_a_toml_file_that_is_not_utf8_is_an_error_line(tmp_path, capsys):
    p = tmp_path / "latin1.toml"
    p.write_bytes("[controller]\nkind = \"pd\" # caf\xe9\n".encode("latin-1"))
    assert "UTF-8" in _error_line(capsys, ["run", str(p)])


def test_a_toml_file_with_a_byte_order_mark_reads(tmp_path, capsys):
    p = tmp_path / "bom.toml"
    p.write_bytes("\ufeff[controller]\nkind = \"pd\"\n[sim]\nt_end = 0.01\n".encode("utf-8"))
    assert gripcore.Config.from_toml(p).controller.kind == "pd"
    assert main(["run", str(p)]) == 0


def test_deeply_nested_arrays_are_an_error_line(tmp_path, capsys):
    p = tmp_path / "deep.toml"
    p.write_text("[contact]\nks = " + "[" * 100_000 + "]" * 100_000 + "\n")
    _error_line(capsys, ["run", str(p)])
    _error_line(capsys, ["run", "paper_case2", "--set", "contact.ks=" + "[" * 100_000])


def test_sweep_seed_mistakes_are_error_lines(capsys):
    base = ["sweep", "paper_case2", "--set", "sim.t_end=0.01", "--no-progress"]
    assert "--seed" in _error_line(capsys, [*base, "--grid", "controller.Kv=10", "--seed", "-1"])
    err = _error_line(capsys, [*base, "--grid", "sim.seed=1,2", "--runs", "2"])
    assert "sim.seed" in err
    with pytest.raises(ValueError, match="non-negative"):
        gripcore.sweep(_base(), {"controller.Kv": [10.0]}, runs=1, seed=-1, progress=False)


def test_an_unknown_plot_extension_is_an_error_line_before_the_run(tmp_path, capsys, monkeypatch):
    pytest.importorskip("matplotlib")
    import gripcore.cli.run as cli_run

    calls = []
    monkeypatch.setattr(cli_run, "simulate", lambda *a: calls.append(a))
    err = _error_line(capsys, ["run", "paper_case2", "--plot", str(tmp_path / "x.foo")])
    assert "--plot" in err and ".png" in err and calls == []


def test_save_with_another_suffix_is_an_error_line_before_the_run(tmp_path, capsys, monkeypatch):
    import gripcore.cli.run as cli_run

    calls = []
    monkeypatch.setattr(cli_run, "simulate", lambda *a: calls.append(a))
    assert "--save" in _error_line(capsys, ["run", "paper_case2", "--save", str(tmp_path / "o.csv")])
    assert calls == [] and not (tmp_path / "o.csv.npz").exists()


def test_a_closed_pipe_is_not_a_traceback():
    code = "import sys; from gripcore.cli import main; sys.exit(main(['presets']))"
    # `true` has closed the pipe before Python, still importing, writes to it.
    script = f'"{sys.executable}" -c "{code}" | true'
    out = subprocess.run(["bash", "-o", "pipefail", "-c", script + "; echo rc=$?"],
                         capture_output=True, text=True, timeout=60)
    assert "Traceback" not in out.stderr and "BrokenPipe" not in out.stderr, out.stderr
    assert "rc=0" in out.stdout


def test_the_header_says_what_ran(capsys):
    assert main(["run", "paper_case2", "--controller", "pd", "--set", "sim.mode=sampled",
                 "--set", "sim.t_end=0.0105"]) == 0
    head = capsys.readouterr().out.splitlines()[0]
    assert "sampled at 1000 Hz" in head and "dt" not in head
    assert "the last one 0.0005 s" in head and "t_end 0.0105 s" in head


def test_ctrl_c_in_a_cli_sweep_keeps_the_finished_rows(tmp_path, monkeypatch, capsys):
    pd = pytest.importorskip("pandas")
    from gripcore.study import executors

    real, calls = executors.run_configs, []

    def interrupted(*a, **k):
        calls.append(1)
        if len(calls) == 2:
            raise KeyboardInterrupt
        return real(*a, **k)

    monkeypatch.setattr(executors, "run_configs", interrupted)
    out = tmp_path / "rows.csv"
    code = main(["sweep", "paper_case2", "--controller", "pd", "--set", "sim.t_end=0.01",
                 "--grid", "controller.Kv=10,20,30,40,50,60,70,80,90", "--threads", "1",
                 "--out", str(out), "--no-progress"])  # batches of 4: the second is stopped
    err = capsys.readouterr().err
    assert code == 130 and "4 finished rows kept" in err
    assert pd.read_csv(out)["controller.Kv"].tolist() == [10.0, 20.0, 30.0, 40.0]
