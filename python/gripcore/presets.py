"""The paper's two simulation cases as ready :class:`~gripcore.config.Config` objects.

Values from the paper (Section IV): ``J_G = 6.1e-6``, ``m = 0.10``, ``gamma = 0.294e-3``,
LuGre ``sigma0 = 0.1``, ``sigma1 = 0.2``, ``fv = 2.1e-3``, ``fc = 0.17``, ``fs = 0.02``,
``vs = 0.08``, ``ks = 300``, ``Kv = 20``, ``Lambda = 5`` (so ``Kp = Kv Lambda = 100``),
``Kf = 64``, a straight-line path of 10 s.

Choices gripcore makes where the paper is silent (each documented here):

* geometry: a 30 mm disc at the origin, fingers at 45°, 165°, 285° starting 80 mm from
  its centre (see :mod:`gripcore.config`), so the path runs from ``q = 0`` to the contact
  point ``contact.points`` on every axis; the run lasts 12 s (2 s of holding after the path);
* critic: ``Gamma = 10``, ``P = 1``, ``B`` = default selection, ``K = 0.2``,
  ``eps = 1e-3``, ``kappa = 1`` (as (3.26)), identity basis, ``z_hat`` = true ``z``
  (as the paper's simulation has it);
* Case 2's desired force: ``lambda_d = 0.5 N`` on every axis;
* integration: continuous mode, RK4 with ``dt = 1e-3`` s, logging every 10 steps.
"""

from __future__ import annotations

from typing import Callable

from .config import DEFAULT_CONTACT_POINTS, Config, _did_you_mean
from .errors import ConfigError

__all__ = ["CONTROLLERS", "PRESETS", "describe", "get", "paper_case1", "paper_case2"]

CONTROLLERS: tuple[str, ...] = ("critic", "pd", "pid", "exact")
"""Controller kinds a preset can be built with."""


def _check_controller(controller: str) -> str:
    if controller not in CONTROLLERS:
        raise ConfigError(
            f"controller must be one of {', '.join(CONTROLLERS)}, got {controller!r}"
            + (_did_you_mean(controller, CONTROLLERS, None) if isinstance(controller, str) else "")
        )
    return controller


def _paper_base(controller: str) -> dict:
    """The settings shared by both cases (paper values plus gripcore's choices)."""
    return {
        "gripper": {"J_G": 6.1e-6, "m": 0.10, "gamma": 0.294e-3, "mass_formula": "reflected"},
        "friction": {
            "model": "lugre",
            "sigma0": 0.1,
            "sigma1": 0.2,
            "fv": 2.1e-3,
            "fc": 0.17,
            "fs": 0.02,
            "vs": 0.08,
            "sign": "standard",
        },
        "contact": {"ks": 300.0, "points": DEFAULT_CONTACT_POINTS},
        "reference": {"kind": "line", "start": 0.0, "duration": 10.0},
        "controller": {
            "kind": _check_controller(controller),
            "Kv": 20.0,
            "Lambda": 5.0,
            "Kf": 64.0,
            "Ki": 10.0,
            "Kfi": 10.0,
            "Gamma": 10.0,
            "P": 1.0,
            "K": 0.2,
            "eps": 1e-3,
            "kappa": 1.0,
            "basis": "identity",
            "z_source": "true",
        },
        "disturbance": {"kind": "none"},
        "sim": {"t_end": 12.0, "dt": 1e-3, "mode": "continuous", "log_every": 10, "seed": 0},
    }


def paper_case1(controller: str = "critic") -> Config:
    """Case 1, object contact (Figs. 3-6): follow the path to the contact point, no force
    loop (``force.gate = "off"``, ``lambda_d = 0``)."""
    d = _paper_base(controller)
    d["force"] = {"desired": 0.0, "gate": "off"}
    return Config.from_dict(d)


def paper_case2(controller: str = "critic") -> Config:
    """Case 2, grasping (Figs. 7-9): the path, then ``lambda_d = 0.5 N`` per axis, the
    force loop on while in contact (``force.gate = "contact"``)."""
    d = _paper_base(controller)
    d["force"] = {"desired": 0.5, "gate": "contact"}
    return Config.from_dict(d)


PRESETS: dict[str, Callable[..., Config]] = {
    "paper_case1": paper_case1,
    "paper_case2": paper_case2,
}
"""Preset name -> function ``(controller="critic") -> Config``."""

_SUMMARIES = {
    "paper_case1": "paper Case 1, object contact: path to the contact point, no force loop "
    "(Figs. 3-6)",
    "paper_case2": "paper Case 2, grasping: path, then 0.5 N per axis on contact (Figs. 7-9)",
}


def describe() -> str:
    """One line per preset: its name and what it runs."""
    width = max(map(len, PRESETS))
    return "\n".join(f"{name:<{width}}  {_SUMMARIES.get(name, '')}".rstrip() for name in PRESETS)


def get(name: str, controller: str | None = None) -> Config:
    """The preset ``name``, with ``controller`` (default: the preset's own, ``"critic"``)."""
    if name not in PRESETS:
        raise ConfigError(f"unknown preset {name!r}" + _did_you_mean(name, PRESETS, "presets are"))
    fn = PRESETS[name]
    return fn() if controller is None else fn(controller)
