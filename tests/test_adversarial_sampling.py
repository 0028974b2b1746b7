"""A hostile user's distributions: spans past the largest float, a Normal whose draws
overflow, numpy bounds, words drawn relative to a number, an empty choice word. Each is
a ConfigError naming the distribution's argument and its rule, before any run."""

from __future__ import annotations

import math

import numpy as np
import pytest

import gripcore
from gripcore.errors import ConfigError
from gripcore.sample import Choice, Fixed, Normal, Uniform, draw, parse

BASE = gripcore.Config().replace("sim.t_end", 0.01)


def test_uniform_whose_span_overflows_is_refused():
    # hi - lo = 2e308 is inf: every draw would be inf (and 0 * inf NaN at u = 0).
    with pytest.raises(ConfigError, match=r"Uniform\.hi .*hi - lo finite"):
        Uniform(-1e308, 1e308)
    # The widest span that holds still draws finite values at both ends.
    u = Uniform(-8e307, 8e307)
    assert all(math.isfinite(x) for x in u.ppf(np.array([0.0, 0.5, 1.0 - 2.0**-53])))


def test_normal_whose_draws_overflow_is_refused():
    # mu + sd * inv_cdf(1e-300) = 1e308 * -37: -inf.
    with pytest.raises(ConfigError, match=r"Normal\.sd must keep mu \+- 40 sd finite"):
        Normal(0.0, 1e308)
    with pytest.raises(ConfigError, match=r"Normal\.sd"):
        Normal(1.7e308, 1e306)
    n = Normal(0.0, 1e306)
    assert all(math.isfinite(x) for x in n.ppf(np.array([0.0, 0.5, 1.0 - 2.0**-53])))


def test_normal_takes_numpy_bounds_as_its_mean_does():
    n = Normal(np.float32(0.0), 1.0, np.float32(-1.0), np.int64(1))
    assert (n.lo, n.hi) == (-1.0, 1.0)
    with pytest.raises(ConfigError, match=r"Normal\.lo must be a number"):
        Normal(0.0, 1.0, np.float64("nan"))


@pytest.mark.parametrize("dist", [
    lambda: Choice(["pd", "pid"], relative=True),
    lambda: Choice([1.0, "a"], offset=True),
    lambda: Fixed("x", relative=True),
    lambda: Choice([True, 2.0], relative=True),
])
def test_words_drawn_relative_or_offset_are_refused_when_built(dist):
    # Before: a raw "could not convert string to float" from numpy, inside sweep().
    with pytest.raises(ConfigError, match=r"(Choice\.values|Fixed\.value) must be numbers when (relative|offset)=True"):
        dist()


def test_numbers_drawn_relative_still_scale_the_base():
    ks = BASE.get("contact.ks")
    got = draw({"contact.ks": Choice([2, 3.0], relative=True)}, BASE, 8, 0)
    assert {round(g["contact.ks"] / ks, 12) for g in got} <= {2.0, 3.0}


def test_sweep_with_words_relative_names_the_distribution():
    with pytest.raises(ConfigError, match="Choice.values"):
        gripcore.sweep(BASE, sample={"controller.kind": Choice(["pd", "pid"], relative=True)},
                       runs=2, progress=False)


@pytest.mark.parametrize("text", ["choice:", "choice:a,,b", "choice: , pd"])
def test_cli_choice_with_an_empty_word_is_refused(text):
    with pytest.raises(ConfigError, match="no empty value"):
        parse(text)
    assert parse("choice:pd, pid").values == ("pd", "pid")


def test_cli_sample_with_an_overflowing_span_is_a_clean_error(capsys):
    from gripcore.cli import main

    rc = main(["sweep", "paper_case2", "--set", "sim.t_end=0.01", "--runs", "2",
               "--sample", "contact.ks=uniform:-1e308:1e308", "--no-progress"])
    err = capsys.readouterr().err
    assert rc != 0 and "Uniform.hi" in err and "Traceback" not in err


@pytest.mark.parametrize("design", ["lhs", "sobol"])
def test_a_design_without_a_sample_is_refused(design):
    # Before: accepted and ignored (the runs were plain seeds), as if the design held.
    with pytest.raises(ConfigError, match=r"design spreads sampled draws: it needs sample="):
        gripcore.sweep(BASE, runs=2, design=design, progress=False)
    with pytest.raises(ConfigError, match="design must be one of"):
        gripcore.sweep(BASE, runs=2, design="grid", progress=False)


def test_cli_design_without_a_sample_is_one_line(capsys):
    from gripcore.cli import main

    rc = main(["sweep", "paper_case2", "--set", "sim.t_end=0.01", "--runs", "2",
               "--design", "sobol", "--no-progress"])
    err = capsys.readouterr().err
    assert rc != 0 and "needs sample=" in err and "Traceback" not in err
