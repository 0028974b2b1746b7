"""The command line's machine-readable output (--format json|csv), --quiet, the early
--metrics check, --plot-kind implying --plot, the sweep table's width, and `gripcore config`
(commented TOML of every field, validated --set, a file or stdin as the source)."""

from __future__ import annotations

import csv
import io
import json
import math
import subprocess
import sys

import numpy as np
import pytest

import gripcore
from gripcore.cli import main
from gripcore.config import _toml as tomllib
from gripcore.config._schema import FIELDS
from conftest import run_quiet

AXES = ("x1", "y1", "x2", "y2", "x3", "y3")
SHORT = ["--controller", "pd", "--set", "sim.t_end=0.5"]


def _strict_json(text):
    """json.loads that refuses NaN and Infinity (not JSON)."""
    def bad(name):
        raise ValueError(f"not strict JSON: {name}")
    return json.loads(text, parse_constant=bad)


def _expected(v):
    """A metric as --format json writes it."""
    if isinstance(v, np.ndarray):
        return {a: _expected(x) for a, x in zip(AXES, v)}
    if isinstance(v, (bool, np.bool_)):
        return bool(v)
    v = float(v)
    if math.isnan(v):
        return None
    return v if math.isfinite(v) else ("inf" if v > 0 else "-inf")


# ---------------------------------------------------------------- run


def test_run_json_is_one_object_with_the_runs_metrics(capsys):
    assert main(["run", "paper_case1", *SHORT, "--format", "json"]) == 0
    captured = capsys.readouterr()
    doc = _strict_json(captured.out)
    res = run_quiet(gripcore.presets.paper_case1("pd").replace("sim.t_end", 0.5))
    assert doc["source"] == "paper_case1" and doc["controller"] == "pd"
    assert doc["samples"] == len(res) and doc["diverged"] is None
    assert doc["axes"] == list(AXES)
    assert set(doc["metrics"]) == set(res.metrics)
    for name, value in res.metrics.items():
        assert doc["metrics"][name] == pytest.approx(_expected(value)), name
    # Per-axis metrics are named per-axis values.
    assert set(doc["metrics"]["contact_made"]) == set(AXES)
    assert doc["metrics"]["contact_made"]["x1"] is bool(res.metrics["contact_made"][0])
    # Warnings still go to stderr, never into the JSON.
    assert "stiction" in captured.err


def test_run_csv_has_every_metric_at_full_precision(capsys):
    assert main(["run", "paper_case1", *SHORT, "--format", "csv", "--quiet"]) == 0
    rows = list(csv.DictReader(io.StringIO(capsys.readouterr().out)))
    res = run_quiet(gripcore.presets.paper_case1("pd").replace("sim.t_end", 0.5))
    by_name = {r["metric"]: r for r in rows}
    assert list(by_name) == list(res.metrics)
    assert float(by_name["rms_tracking_error"]["all"]) == res.metrics["rms_tracking_error"]
    ks = [float(by_name["final_force_error"][a]) for a in AXES]
    assert ks == list(res.metrics["final_force_error"])
    assert by_name["contact_made"]["all"] == "" and by_name["contact_made"]["x1"] in ("true", "false")


def test_run_quiet_prints_no_warning(capsys):
    assert main(["run", "paper_case1", *SHORT, "--quiet"]) == 0
    captured = capsys.readouterr()
    assert captured.err == ""
    assert "rms_tracking_error" in captured.out


def test_run_json_of_a_diverged_run(capsys):
    code = main(["run", "paper_case2", "--controller", "pd", "--set", "sim.t_end=0.01",
                 "--set", "gripper.mass_formula=as-printed", "--format", "json"])
    assert code == 1
    captured = capsys.readouterr()
    doc = _strict_json(captured.out)
    assert doc["metrics"] is None
    assert doc["diverged"]["axis"] == "x1" and doc["diverged"]["t"] > 0
    assert "rms_tracking_error" in doc["partial_metrics"]
    assert "diverged" in captured.err


def test_run_json_save_and_plot_go_into_the_object(capsys, tmp_path):
    npz = tmp_path / "r.npz"
    assert main(["run", "paper_case1", *SHORT, "--format", "json", "-q", "--save", str(npz)]) == 0
    captured = capsys.readouterr()
    doc = _strict_json(captured.out)
    assert doc["saved"] == str(npz) and npz.exists() and captured.err == ""


def test_plot_kind_implies_plot_with_a_default_file_name(tmp_path, capsys, monkeypatch):
    pytest.importorskip("matplotlib")
    import gripcore.result as result_mod

    kinds = []
    real = result_mod.Result.plot
    monkeypatch.setattr(result_mod.Result, "plot",
                        lambda self, kind="paths", **k: kinds.append(kind) or real(self, kind))
    monkeypatch.chdir(tmp_path)
    assert main(["run", "paper_case1", *SHORT, "--plot-kind", "forces"]) == 0
    out = capsys.readouterr().out
    png = tmp_path / "paper_case1-forces.png"
    assert kinds == ["forces"] and "wrote paper_case1-forces.png" in out
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    # a config file: its stem; JSON names the file written
    toml = tmp_path / "my run.toml"
    toml.write_text(gripcore.presets.paper_case2("pd").to_toml())
    assert main(["run", str(toml), *SHORT, "--plot-kind", "errors", "--format", "json", "-q"]) == 0
    doc = _strict_json(capsys.readouterr().out)
    assert doc["plot"] == "my run-errors.png" and (tmp_path / "my run-errors.png").stat().st_size
    # stdin
    monkeypatch.setattr("sys.stdin", io.StringIO(toml.read_text()))
    assert main(["run", "-", *SHORT, "--plot-kind", "paths", "-q"]) == 0
    assert (tmp_path / "stdin-paths.png").stat().st_size > 0 and kinds[-1] == "paths"
    # --plot FILE still names the file
    assert main(["run", "paper_case1", *SHORT, "-q", "--plot", "x.svg", "--plot-kind", "torques"]) == 0
    assert (tmp_path / "x.svg").read_text().lstrip().startswith("<?xml") and kinds[-1] == "torques"
    assert not (tmp_path / "paper_case1-torques.png").exists()


def test_plot_kind_default_is_paths(tmp_path, capsys, monkeypatch):
    pytest.importorskip("matplotlib")
    import gripcore.result as result_mod

    kinds = []
    real = result_mod.Result.plot
    monkeypatch.setattr(result_mod.Result, "plot",
                        lambda self, kind="paths", **k: kinds.append(kind) or real(self, kind))
    png = tmp_path / "p.png"
    assert main(["run", "paper_case1", *SHORT, "-q", "--plot", str(png)]) == 0
    assert kinds == ["paths"] and png.stat().st_size > 0


# ---------------------------------------------------------------- presets


def test_presets_json_and_csv(capsys):
    assert main(["presets", "--format", "json"]) == 0
    doc = _strict_json(capsys.readouterr().out)
    assert [p["name"] for p in doc] == ["paper_case1", "paper_case2"]
    assert doc[1]["description"] == gripcore.paper.presets.summary("paper_case2")
    assert main(["presets", "--format", "csv"]) == 0
    rows = list(csv.DictReader(io.StringIO(capsys.readouterr().out)))
    assert [r["name"] for r in rows] == ["paper_case1", "paper_case2"]
    assert rows[0]["description"] == gripcore.paper.presets.summary("paper_case1")


def test_a_closed_pipe_on_json_output_is_quiet():
    code = "import sys; from gripcore.cli import main; sys.exit(main(['presets', '--format', 'json']))"
    script = f'"{sys.executable}" -c "{code}" | head -c 1 >/dev/null'
    out = subprocess.run(["bash", "-o", "pipefail", "-c", script + "; echo rc=$?"],
                         capture_output=True, text=True, timeout=60)
    assert out.stderr == "" and "rc=0" in out.stdout


# ---------------------------------------------------------------- config


def test_config_lists_every_schema_field_with_its_unit_and_description(capsys):
    assert main(["config", "paper_case2"]) == 0
    text = capsys.readouterr().out
    lines = text.splitlines()
    for section, specs in FIELDS.items():
        start = lines.index(f"[{section}]")
        for e in specs:
            name = e["name"]
            # The field's line (or, when unset, its commented-out line) ...
            i = next(i for i in range(start, len(lines))
                     if lines[i].startswith((f"{name} = ", f"# {name} = ")))
            # ... follows a comment with its unit and description.
            comment = lines[i - 1]
            assert comment.startswith(f"# {name}"), comment
            if e["unit"] and e["unit"] != "-":
                assert f"[{e['unit']}]" in comment
            assert e["description"] in comment
    # The fields the old output left out are there.
    assert "# end = ...  (unset: same as contact.points)" in lines
    assert any(line == "B = [" for line in lines)
    assert "[observer]" in lines
    # And the text reads back as the preset.
    assert gripcore.Config.from_toml_str(text) == gripcore.presets.paper_case2()
    assert tomllib.loads(text)["controller"]["kind"] == "critic"


@pytest.mark.parametrize("setting, words", [
    ("controller.kind=bogus", ["controller.kind", "critic", "bogus"]),
    ("sim.dt=-1", ["sim.dt", "> 0"]),
    ("controller.B=3", ["controller.B", "6 x 24"]),
    ("controller.Kvv=1", ["did you mean 'controller.Kv'"]),
])
def test_config_validates_set(capsys, setting, words):
    assert main(["config", "paper_case2", "--set", setting]) == 2
    captured = capsys.readouterr()
    assert captured.out == "" and captured.err.startswith("error: ")
    for w in words:
        assert w in captured.err


def test_config_takes_a_file(capsys, tmp_path):
    cfg = gripcore.presets.paper_case1("pid").replace("controller.Kv", 33.0)
    path = tmp_path / "my.toml"
    cfg.to_toml(path)
    assert main(["config", str(path), "--set", "sim.t_end=2"]) == 0
    out = capsys.readouterr().out
    assert gripcore.Config.from_toml_str(out) == cfg.replace("sim.t_end", 2.0)


def test_config_unknown_preset_has_a_did_you_mean(capsys):
    assert main(["config", "paper_cas2"]) == 2
    assert "did you mean 'paper_case2'" in capsys.readouterr().err


def test_config_piped_into_run_runs_the_same_thing(capsys, monkeypatch):
    assert main(["config", "paper_case2", *SHORT]) == 0
    toml = capsys.readouterr().out
    monkeypatch.setattr(sys, "stdin", io.StringIO(toml))
    assert main(["run", "-", "--format", "json", "-q"]) == 0
    from_stdin = _strict_json(capsys.readouterr().out)
    assert main(["run", "paper_case2", *SHORT, "--format", "json", "-q"]) == 0
    direct = _strict_json(capsys.readouterr().out)
    assert from_stdin.pop("source") == "-" and direct.pop("source") == "paper_case2"
    assert from_stdin == direct


def test_bad_toml_on_stdin_is_an_error_line(capsys, monkeypatch):
    monkeypatch.setattr(sys, "stdin", io.StringIO("[sim]\nt_end = = 1\n"))
    assert main(["run", "-"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: <stdin>: invalid TOML")


def test_config_pipe_into_run_in_a_shell():
    py = f'"{sys.executable}" -m gripcore'
    script = (f"{py} config paper_case1 --controller pd --set sim.t_end=0.3 | "
              f"{py} run - --format json --quiet")
    proc = subprocess.run(["bash", "-o", "pipefail", "-c", script],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    doc = _strict_json(proc.stdout)
    res = run_quiet(gripcore.presets.paper_case1("pd").replace("sim.t_end", 0.3))
    assert doc["metrics"]["rms_tracking_error"] == res.metrics["rms_tracking_error"]
    assert proc.stderr == ""


# ---------------------------------------------------------------- sweep


SWEEP = ["sweep", "paper_case1", *SHORT, "--grid", "controller.Kv=10,20", "--no-progress"]


def test_sweep_metrics_typo_is_caught_before_the_sweep(capsys, monkeypatch):
    pytest.importorskip("pandas")
    import gripcore.cli.sweep as cli_sweep

    calls = []
    monkeypatch.setattr(cli_sweep, "sweep", lambda *a, **k: calls.append(a))
    assert main([*SWEEP, "--metrics", "rms_tracking_eror"]) == 2
    err = capsys.readouterr().err
    assert calls == []
    assert err.startswith("error: --metrics: no metric 'rms_tracking_eror'")
    assert "did you mean 'rms_tracking_error'" in err


def test_sweep_metrics_take_reduced_names(capsys):
    pytest.importorskip("pandas")
    assert main([*SWEEP, "--metrics", "contact_made_count,final_force_error", "-q"]) == 0
    header = capsys.readouterr().out.splitlines()[1].split()
    assert header == ["controller.Kv", "diverged", "contact_made_count", "final_force_error_maxabs",
                      "[N]"]  # a count has no unit, the force error is in N


@pytest.mark.parametrize("columns", [60, 80, 120])
def test_sweep_table_fits_the_terminal(capsys, monkeypatch, columns):
    pytest.importorskip("pandas")
    monkeypatch.setenv("COLUMNS", str(columns))
    assert main(SWEEP) == 0
    captured = capsys.readouterr()
    table = captured.out.splitlines()[1:]
    assert max(map(len, table)) <= columns
    assert table[0].split()[:3] == ["controller.Kv", "diverged", "rms_tracking_error"]
    assert "more columns not shown" in captured.err and "--format csv" in captured.err


def test_sweep_table_shows_everything_on_a_wide_terminal(capsys, monkeypatch):
    pytest.importorskip("pandas")
    monkeypatch.setenv("COLUMNS", "1000")
    assert main(SWEEP) == 0
    captured = capsys.readouterr()
    header = captured.out.splitlines()[1].split()
    assert "settling_time" in header and "contact_made_count" in header
    assert "rms_nn_error" not in header  # pd has no NN: its NN error measures nothing
    assert "not shown" not in captured.err


def _sweep_df():
    base = gripcore.presets.paper_case1("pd").replace("sim.t_end", 0.5)
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return gripcore.sweep(base, {"controller.Kv": [10, 20]}, progress=False).metrics


def test_sweep_csv_is_every_column_of_every_run(capsys):
    pd = pytest.importorskip("pandas")
    assert main([*SWEEP, "--format", "csv", "--quiet"]) == 0
    captured = capsys.readouterr()
    assert captured.err == ""
    # Exact floats: pandas before 3 parses CSV floats to within an ulp by default.
    exact = {} if int(pd.__version__.split(".")[0]) >= 3 else {"float_precision": "round_trip"}
    got = pd.read_csv(io.StringIO(captured.out), **exact)
    want = _sweep_df()
    assert list(got.columns) == list(want.columns)
    assert len(got) == 2
    for c in ("controller.Kv", "rms_tracking_error", "final_force_error_y3"):
        np.testing.assert_array_equal(got[c].to_numpy(float), want[c].to_numpy(float))


def test_sweep_json_rows_with_per_axis_metrics(capsys):
    pytest.importorskip("pandas")
    assert main([*SWEEP, "--format", "json", "-q"]) == 0
    captured = capsys.readouterr()
    doc = _strict_json(captured.out)
    assert captured.err == ""
    assert doc["fields"] == ["controller.Kv"] and doc["n_runs"] == 2 and doc["n_diverged"] == 0
    want = _sweep_df()
    assert [r["controller.Kv"] for r in doc["rows"]] == [10.0, 20.0]
    for row, (_, w) in zip(doc["rows"], want.iterrows()):
        assert row["rms_tracking_error"] == w["rms_tracking_error"]
        assert row["final_force_error"] == {a: w[f"final_force_error_{a}"] for a in AXES}
        assert set(row["contact_made"]) == set(AXES)
        assert "final_force_error_x1" not in row


def test_sweep_quiet_table_has_no_stderr(capsys, monkeypatch):
    pytest.importorskip("pandas")
    monkeypatch.setenv("COLUMNS", "80")
    assert main([*SWEEP, "--quiet"]) == 0
    captured = capsys.readouterr()
    assert captured.err == "" and "controller.Kv" in captured.out
