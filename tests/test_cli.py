"""The command line, through gripcore.cli.main and once as ``python -m gripcore``."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

import gripcore
from gripcore.cli import format_metrics, main, parse_set
from gripcore.config import _toml as tomllib
from conftest import assert_results_identical, run_quiet


def test_presets_lists_both(capsys):
    assert main(["presets"]) == 0
    out = capsys.readouterr().out
    lines = out.strip().splitlines()
    assert [line.split()[0] for line in lines] == ["paper_case1", "paper_case2"]


def test_python_dash_m_presets():
    proc = subprocess.run(
        [sys.executable, "-m", "gripcore", "presets"], capture_output=True, text=True, timeout=60
    )
    assert proc.returncode == 0, proc.stderr
    assert "paper_case1" in proc.stdout and "paper_case2" in proc.stdout


@pytest.mark.parametrize("argv, want", [
    (["config", "paper_case2"], gripcore.presets.paper_case2()),
    (["config", "paper_case1", "--controller", "pid"], gripcore.presets.paper_case1("pid")),
    (["config", "paper_case2", "--set", "controller.Kv=30", "--set", "contact.ks=[1,2,3,4,5,6]"],
     gripcore.presets.paper_case2().replace_many(
         {"controller.Kv": 30.0, "contact.ks": [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]})),
])
def test_config_prints_toml_that_parses_back(capsys, argv, want):
    assert main(argv) == 0
    out = capsys.readouterr().out
    data = tomllib.loads(out)
    assert set(data) >= {"gripper", "friction", "contact", "controller", "sim"}
    assert gripcore.Config.from_dict(data) == want
    assert gripcore.Config.from_toml_str(out) == want


def test_config_unknown_preset(capsys):
    assert main(["config", "paper_case3"]) == 2
    err = capsys.readouterr().err
    assert "paper_case3" in err and "paper_case2" in err


def test_run_prints_metrics_table(capsys):
    code = main(["run", "paper_case1", "--controller", "pd", "--set", "sim.t_end=1.0"])
    assert code == 0
    captured = capsys.readouterr()
    out = captured.out
    assert "rms_tracking_error" in out
    assert "controller pd" in out and "101 samples" in out
    # The table's value is the run's metric, to 4 significant digits.
    res = run_quiet(gripcore.presets.paper_case1("pd").replace("sim.t_end", 1.0))
    row = next(line for line in out.splitlines() if line.startswith("rms_tracking_error"))
    assert row.split()[1] == "m"  # the unit, from the core's metric schema
    assert float(row.split()[2]) == pytest.approx(res.metrics["rms_tracking_error"], rel=1e-3)
    for name in res.metrics:  # every metric but the NN's, which pd does not have
        assert (name in out) == (name != "rms_nn_error"), name
    assert out.strip().endswith(format_metrics(res.metrics, "pd").splitlines()[-1])
    # The paper's fs < fc warning goes to stderr.
    assert "warning:" in captured.err and "stiction" in captured.err


def test_run_from_toml_file_save_and_plot(capsys, tmp_path):
    cfg = gripcore.presets.paper_case2("pd").replace("sim.t_end", 0.5)
    toml = tmp_path / "c.toml"
    cfg.to_toml(toml)
    npz, png = tmp_path / "out.npz", tmp_path / "out.png"
    code = main(["run", str(toml), "--save", str(npz), "--plot", str(png), "--plot-kind", "forces"])
    assert code == 0
    out = capsys.readouterr().out
    assert f"saved {npz}" in out and f"wrote {png}" in out
    assert png.stat().st_size > 0
    saved = gripcore.load(npz)
    assert saved.config == cfg
    assert_results_identical(saved, run_quiet(cfg))


@pytest.mark.parametrize("setting, field, words", [
    ("sim.dt=fast", "sim.dt", ["number", "fast"]),
    ("sim.dt=-1", "sim.dt", ["> 0", "-1.0"]),
    ("controller.Kvv=3", "controller.Kvv", ["did you mean 'controller.Kv'"]),
    ("controller.kind=foo", "controller.kind", ["critic", "pd"]),
    ("contact.ks=[1,2,3]", "contact.ks", ["6"]),
])
def test_run_bad_set_value_exits_2_naming_the_field(capsys, setting, field, words):
    assert main(["run", "paper_case1", "--set", setting]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    assert captured.err.startswith("error: ")
    assert field in captured.err
    for w in words:
        assert w in captured.err


@pytest.mark.parametrize("argv", [
    ["run", "paper_case1", "--set", "sim.dt"],
    ["run", "no_such_preset_or_file"],
    ["run", "paper_case1", "--controller", "foo"],
    ["frobnicate"],
])
def test_usage_errors_exit_2(capsys, argv):
    assert main(argv) == 2
    assert capsys.readouterr().err


def test_run_diverged_exits_1_and_still_prints_partial_metrics(capsys):
    code = main(["run", "paper_case2", "--controller", "pd", "--set", "sim.t_end=0.01",
                 "--set", "gripper.mass_formula=as-printed"])
    assert code == 1
    captured = capsys.readouterr()
    assert "diverged" in captured.err and "x1" in captured.err
    # The partial metrics are on stderr, labelled: stdout holds no numbers that read as a
    # result (before: on stdout, unlabelled).
    assert "partial metrics" in captured.err and "rms_tracking_error" in captured.err
    assert "rms_tracking_error" not in captured.out
    assert "large against the loop's fastest time constant" in captured.err


def test_parse_set_values_are_toml():
    assert parse_set("controller.Kv=30") == ("controller.Kv", 30)
    assert parse_set("sim.dt=1e-4") == ("sim.dt", 1e-4)
    assert parse_set('controller.kind="pd"') == ("controller.kind", "pd")
    assert parse_set("controller.kind=pd") == ("controller.kind", "pd")
    key, value = parse_set("contact.points=[0.1,0.1,0.1,0.1,0.1,0.1]")
    assert key == "contact.points" and np.allclose(value, 0.1) and len(value) == 6


def test_version_and_help_exit_0(capsys):
    assert main(["--version"]) == 0
    assert gripcore.__version__ in capsys.readouterr().out
    assert main(["--help"]) == 0
    assert "run" in capsys.readouterr().out


@pytest.mark.parametrize("command", ["run", "presets", "config", "sweep", "reproduce"])
def test_every_subcommand_has_help(capsys, command):
    assert main([command, "--help"]) == 0
    out = capsys.readouterr().out
    assert out.startswith(f"usage: gripcore {command}")
    assert "--help" in out


def test_sweep_listed_in_top_level_help(capsys):
    assert main(["--help"]) == 0
    assert "sweep" in capsys.readouterr().out


def test_sweep_without_grid_is_one_point(capsys):
    code = main(["sweep", "paper_case1", "--controller", "pd", "--set", "sim.t_end=0.5",
                 "--metrics", "rms_tracking_error"])
    assert code == 0
    out = capsys.readouterr().out
    assert "1 grid point: 1 run, 0 diverged" in out
    res = run_quiet(gripcore.presets.paper_case1("pd").replace("sim.t_end", 0.5))
    last = out.strip().splitlines()[-1].split()
    assert last[:2] == ["0", "no"]
    assert float(last[2]) == pytest.approx(res.metrics["rms_tracking_error"], rel=1e-3)
