"""Pinned outputs: a hash of a few runs' logs, final states and metrics, taken before the
core was reorganised, so that no refactor changes a result unseen.

A change here is a change of behaviour: it needs its own commit that says why.

History: the project's own `exp` (rust/gripcore/src/math.rs, replacing the C library's)
changed four of the six digests; logs moved by at most 1e-15 relative (q not at all at these
runs' log points; tau 6e-17 N, f_true 9e-16 N, weights' norm 1e-16). The continuous loop's
critic weights carried through the RK4 stages as coefficients (control/weight_stages.rs:
the same RK4, rounded differently) changed the two continuous critic digests; logs moved
by at most 1.6e-15 relative (f_hat and tau_nn 1.6e-15, weights' norm 1e-15, v 5e-17, tau
9e-17; q and the metrics not at all). The sampled runs, whose weights step by forward
Euler, did not change.
"""

from __future__ import annotations

import hashlib

import numpy as np
import pytest

import gripcore

_ARRAYS = ("t", "q", "v", "z", "force", "tau", "f_hat", "f_true", "weights_norm")


def _digest(res: gripcore.Result) -> str:
    h = hashlib.sha256()
    for name in _ARRAYS:
        h.update(np.ascontiguousarray(getattr(res, name), dtype="<f8").tobytes())
    for part in ("pd", "nn", "robust", "force"):
        h.update(np.ascontiguousarray(res.tau_parts[part], dtype="<f8").tobytes())
    for key in sorted(res.metrics):
        h.update(key.encode())
        h.update(np.ascontiguousarray(res.metrics[key], dtype="<f8").tobytes())
    return h.hexdigest()[:32]


def _case(name: str) -> gripcore.Config:
    p = gripcore.presets
    short = {"sim.t_end": 11.0}
    cases = {
        "case1_critic": p.paper_case1("critic").replace(**short),
        "case2_pd": p.paper_case2("pd").replace(**short),
        "case2_exact_ignore": p.paper_case2("exact").replace(
            **short, **{"sim.switches": "ignore"}
        ),
        "case2_pid_sampled": p.paper_case2("pid").replace(
            **short, **{"sim.mode": "sampled", "sim.control_rate": 500.0, "sim.substeps": 4}
        ),
        "case2_critic_everything": p.paper_case2("critic").replace(
            **{
                "sim.t_end": 11.0,
                "controller.z_source": "observer",
                "controller.basis": "tanh",
                "controller.Gamma": 200.0,
                "controller.kappa": 0.1,
                "reference.kind": "min_jerk",
                "friction.sign": "as-printed",
                "friction.sigma0": [0.1, 0.2, 0.3, 0.4, 0.5, 0.6],
                "observer.sigma0": 0.15,
                "disturbance.kind": "sine",
                "disturbance.amplitude": 0.01,
                "disturbance.frequency": 2.0,
                "noise.position": 1e-6,
                "noise.force": 1e-3,
                "sim.seed": 7,
            }
        ),
        "case2_critic_sampled_noise": p.paper_case2("critic").replace(
            **{
                "sim.t_end": 11.0,
                "sim.mode": "sampled",
                "disturbance.kind": "noise",
                "disturbance.amplitude": 0.02,
                "noise.velocity": 1e-5,
                "sim.seed": 3,
            }
        ),
    }
    return cases[name]


PINNED = {
    "case1_critic": "f33d1c6f447f72e0a03b46d98e7fb968",
    "case2_pd": "c4d5c7b0c26644f62fd703bff6e68250",
    "case2_exact_ignore": "db1149c3c8cb3f3a27ecf7764bfab819",
    "case2_pid_sampled": "7e9e1a4bdb4113e9d05442263f16fe2b",
    "case2_critic_everything": "51cb83df6f3e8f5eab318da0cb2ee74a",
    "case2_critic_sampled_noise": "6dba5811cc275160b9e16e202ba970cb",
}


@pytest.mark.parametrize("name", sorted(PINNED))
def test_outputs_are_pinned(name: str) -> None:
    assert _digest(gripcore.simulate(_case(name))) == PINNED[name]
