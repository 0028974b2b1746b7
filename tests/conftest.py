"""Shared helpers for the gripcore test suite."""

from __future__ import annotations

import os
import warnings

os.environ.setdefault("MPLBACKEND", "Agg")

import numpy as np  # noqa: E402

import gripcore  # noqa: E402

ARRAY_KEYS = (
    "t", "q", "q_des", "v", "v_des", "z", "force", "force_des", "tau", "f_true", "f_hat",
    "weights_norm",
)


def run_quiet(cfg):
    """``gripcore.simulate`` with GripcoreWarning silenced (the paper's fs < fc warns)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", gripcore.GripcoreWarning)
        return gripcore.simulate(cfg)


def assert_results_identical(a, b):
    """Every logged array bit-identical, and the metrics too."""
    for key in ARRAY_KEYS:
        x, y = getattr(a, key), getattr(b, key)
        assert x.shape == y.shape, key
        np.testing.assert_array_equal(x, y, err_msg=key, strict=True)
    assert a.tau_parts.keys() == b.tau_parts.keys()
    for key in a.tau_parts:
        np.testing.assert_array_equal(a.tau_parts[key], b.tau_parts[key], err_msg=key, strict=True)
    assert a.metrics.keys() == b.metrics.keys()
    for key in a.metrics:
        np.testing.assert_array_equal(a.metrics[key], b.metrics[key], err_msg=key)
