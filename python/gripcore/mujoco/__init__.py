"""The paper's gripper in MuJoCo, driven by gripcore's controller: an independent physics
engine that cross-checks the core (``pip install 'gripcore[mujoco]'``).

    import gripcore, gripcore.mujoco
    cfg = gripcore.presets.paper_case2(controller="critic").replace("controller.z_source", "observer")
    res = gripcore.mujoco.simulate(cfg)                      # a Result, like gripcore.simulate
    a = gripcore.mujoco.compare(cfg)                         # MuJoCo against the built-in plant
    a.max_q_error, a.final_force_error                       # m, N
    gripcore.mujoco.model(cfg)                               # the MJCF text

The loop is gripcore's (:func:`gripcore.simulate` with ``plant=``): every control period it
reads the sensors, updates the controller, then steps MuJoCo holding the torque, in that
order. In contact the force loop makes each axis a lightly damped spring (damping ratio
about 0.009 at the paper's gains); a zero-order hold halves that damping and one more tick
of force-sensor delay makes it unstable (checked with gripcore's own plant, Case 2, pd, 30
s: the x1 force oscillation decays from 0.84 N peak to peak at 12 s to 0.28 N at 27 s; with
the force read one tick late it grows into a bouncing cycle of 1.0 N), so the sensors are
read after the step, at the new state, never from the step before.

Like with like: MuJoCo's RK4 with the torque held over a step is the system of gripcore's
``sampled`` mode (:func:`compare` runs that); its Euler and implicit integrators
approximate the continuous loop (:func:`compare` then runs ``continuous`` with
``sim.dt`` = MuJoCo's step).
"""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np

from .._sources import ConfigLike, coerce_config
from ..result import Result
from ..simulate import simulate as _simulate
from ._model import CONTACTS, TIP_RADIUS, axes_of, check_timestep, model
from ._plant import SUPPORTED, MujocoPlant, import_mujoco

__all__ = [
    "CONTACTS", "SUPPORTED", "Agreement", "MujocoPlant", "TIP_RADIUS", "compare", "grasp",
    "import_mujoco", "model", "simulate",
]


def simulate(
    cfg: ConfigLike,
    contact: str = "limit",
    integrator: str = "RK4",
    timestep: float | None = None,
    **plant: Any,
) -> Result:
    """Run gripcore's controller against the configured gripper in MuJoCo; a
    :class:`~gripcore.result.Result` like :func:`gripcore.simulate` (``z`` is the bristle
    state this plant carries, ``f_true`` from the core's LuGre force). ``contact``: one of
    :data:`CONTACTS`; ``integrator``: MuJoCo's (``"RK4"``, ``"Euler"``, ``"implicit"``,
    ``"implicitfast"``); ``timestep``: MuJoCo's step (default: the control period).
    Further keywords go to :class:`MujocoPlant` (``angles``, ``object_mass``)."""
    cfg = coerce_config(cfg)
    p = MujocoPlant(cfg, contact=contact, integrator=integrator, timestep=timestep, **plant)
    res = _simulate(cfg, plant=p)
    res.mujoco = p  # type: ignore[attr-defined]
    return res


@dataclasses.dataclass
class Agreement:
    """MuJoCo against gripcore's own plant, sample by sample."""

    mujoco: Result
    gripcore: Result
    max_q_error: float
    """max over time and axes of ``|q_mujoco - q_gripcore|``, m."""
    final_force_error: float
    """max over axes of the final ``|lambda_mujoco - lambda_gripcore|``, N."""
    mode: str
    """The gripcore mode compared against (``sampled`` for RK4, else ``continuous``)."""

    def summary(self) -> str:
        """One line."""
        return (f"MuJoCo vs gripcore ({self.mode}): max |dq| {self.max_q_error:.3g} m, "
                f"final |d lambda| {self.final_force_error:.3g} N")


def compare(
    cfg: ConfigLike,
    contact: str = "limit",
    integrator: str = "RK4",
    timestep: float | None = None,
    **plant: Any,
) -> Agreement:
    """Run ``cfg`` in MuJoCo and with gripcore's plant, like with like (RK4: gripcore's
    ``sampled`` mode; Euler or implicit: ``continuous`` with ``sim.dt`` = MuJoCo's step),
    logging every sample, and measure how far they are apart."""
    cfg = coerce_config(cfg)
    period = 1.0 / cfg.sim.control_rate
    h = period if timestep is None else check_timestep(timestep, period)
    if integrator == "RK4":
        changes: dict[str, Any] = {"sim.mode": "sampled", "sim.log_every": 1}
    else:
        changes = {"sim.mode": "continuous", "sim.dt": h, "sim.log_every": 1}
    ours = _simulate(cfg.replace_many(changes))
    theirs = simulate(cfg.replace_many({"sim.mode": "sampled", "sim.log_every": 1}),
                      contact, integrator, timestep, **plant)
    n = min(len(ours.t), len(theirs.t))
    # continuous mode logs every dt, sampled every period: compare at common times
    stride = max(int(round(period / h)), 1) if integrator != "RK4" else 1
    q_ours = ours.q[::stride][:n]
    n = min(len(q_ours), len(theirs.t))
    dq = float(np.max(np.abs(theirs.q[:n] - q_ours[:n])))
    df = float(np.max(np.abs(theirs.force[-1] - ours.force[-1])))
    return Agreement(theirs, ours, dq, df, "sampled" if integrator == "RK4" else "continuous")


def grasp(res: Result, angles: Any = None) -> dict[str, Any]:
    """Judge a grasp honestly from a run (meant for the native contact): per finger whether
    contact was made and kept (the share of samples in contact after the first), the
    final normal force and its per-axis components against ``lambda_d``, how far the
    fingertip slid along the object (the angle between its final and first contact
    points), and, for a free object, how far the object drifted."""
    from ..config.geometry import FINGER_ANGLES_DEG, START_RADIUS

    angles = FINGER_ANGLES_DEG if angles is None else angles
    ax = axes_of(angles)
    force, q = np.asarray(res.force), np.asarray(res.q)
    fingers = []
    for i in range(len(angles)):
        j = [2 * i, 2 * i + 1]
        normal = np.hypot(force[:, j[0]], force[:, j[1]])
        on = normal > 0
        first = int(np.argmax(on)) if on.any() else None
        kept = float(on[first:].mean()) if first is not None else 0.0
        th = np.radians(angles[i])
        start = START_RADIUS * np.array([np.cos(th), np.sin(th)])
        world = start + q[:, j[0], None] * ax[j[0]] + q[:, j[1], None] * ax[j[1]]
        slide = 0.0
        if first is not None:
            a0 = np.arctan2(world[first, 1], world[first, 0])
            a1 = np.arctan2(world[-1, 1], world[-1, 0])
            slide = float(np.degrees(np.angle(np.exp(1j * (a1 - a0)))))
        fingers.append({
            "contact_made": first is not None,
            "contact_kept": kept,
            "final_normal_force": float(normal[-1]),
            "final_force": force[-1, j].tolist(),
            "force_des": np.asarray(res.force_des)[-1, j].tolist(),
            "slide_deg": slide,
        })
    out: dict[str, Any] = {"fingers": fingers}
    p = getattr(res, "mujoco", None)
    if p is not None and p.contact == "native-free":
        out["object_drift"] = float(np.hypot(*p.object_position()))
    return out
