"""An independent plain-NumPy model of DESIGN.md section 2 for the ``pd`` controller in
continuous mode, used to check the Rust core value by value.

Written from the equations only; it does not import gripcore.

Per axis (every quantity a length-6 vector, products element-wise):

    M v' = tau - F - lambda                      (no disturbance)
    F    = sigma0 z + sigma1 z' + fv v           (standard LuGre, opposes motion)
    F    = -(sigma0 - sigma1 |v|/g) z + (sigma1 + fv) v     (friction.sign = "as-printed")
    F    = 0, z' = 0                             (friction.model = "none")
    z'   = v - |v| z / g(v)
    g(v) = (fc + (fs - fc) exp(-(v/vs)^2)) / sigma0
    M    = J_G / gamma^2 + m                     (mass_formula = "reflected")
    M    = J_G / (gamma^2 + m)                   (mass_formula = "as-printed")
    lambda = ks (q - qs) if q > qs else 0
    q_d  = q0 + (qf - q0) t / T for t < T, else qf;  v_d = (qf - q0) / T, else 0
    e = q - q_d, r = e' + Lambda e
    tau  = -Kv r + gate (lambda_d + Kf (lambda_d - lambda))
    gate = (lambda > 0) ("contact"), 1 ("always"), 0 ("off")

Integration: classical RK4 on the joined state (q, v, z), the torque re-evaluated at
every stage with the reference taken at the stage time. The log holds step 0 and every
``log_every``-th step: the state at that step and the torque computed from it.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Dict

import numpy as np

N = 6


def _vec(x) -> np.ndarray:
    a = np.asarray(x, dtype=np.float64)
    if a.ndim == 0:
        a = np.full(N, float(a))
    assert a.shape == (N,), a.shape
    return a.copy()


@dataclass
class PdModel:
    """Parameters of the reference run (per-axis values as scalars or 6-sequences)."""

    J_G: object = 6.1e-6
    m: object = 0.10
    gamma: object = 0.294e-3
    mass_formula: str = "reflected"
    friction_model: str = "lugre"
    friction_sign: str = "standard"
    sigma0: object = 0.1
    sigma1: object = 0.2
    fv: object = 2.1e-3
    fc: object = 0.17
    fs: object = 0.02
    vs: object = 0.08
    ks: object = 300.0
    qs: object = 0.0
    q0: object = 0.0
    qf: object = None  # default: qs
    duration: float = 10.0
    lambda_d: object = 0.5
    gate: str = "contact"
    Kv: object = 20.0
    Lambda: object = 5.0
    Kf: object = 64.0
    dt: float = 1e-3
    t_end: float = 12.0
    log_every: int = 10
    _arr: Dict[str, np.ndarray] = field(default_factory=dict, repr=False)

    def __post_init__(self) -> None:
        names = ("J_G", "m", "gamma", "sigma0", "sigma1", "fv", "fc", "fs", "vs", "ks",
                 "qs", "q0", "lambda_d", "Kv", "Lambda", "Kf")
        for n in names:
            self._arr[n] = _vec(getattr(self, n))
        self._arr["qf"] = self._arr["qs"].copy() if self.qf is None else _vec(self.qf)
        a = self._arr
        if self.mass_formula == "reflected":
            self.M = a["J_G"] / a["gamma"] ** 2 + a["m"]
        elif self.mass_formula == "as-printed":
            self.M = a["J_G"] / (a["gamma"] ** 2 + a["m"])
        else:
            raise ValueError(self.mass_formula)
        assert self.friction_model in ("lugre", "none")
        assert self.friction_sign in ("standard", "as-printed")
        assert self.gate in ("contact", "always", "off")

    # ---------------------------------------------------------------- pieces

    def reference(self, t: float):
        """(q_d, v_d, a_d) at time t."""
        a = self._arr
        if t >= self.duration:
            return a["qf"].copy(), np.zeros(N), np.zeros(N)
        span = a["qf"] - a["q0"]
        return a["q0"] + span * (t / self.duration), span / self.duration, np.zeros(N)

    def friction(self, v: np.ndarray, z: np.ndarray):
        """(F, z')."""
        if self.friction_model == "none":
            return np.zeros(N), np.zeros(N)
        a = self._arr
        g = (a["fc"] + (a["fs"] - a["fc"]) * np.exp(-((v / a["vs"]) ** 2))) / a["sigma0"]
        z_dot = v - np.abs(v) * z / g
        if self.friction_sign == "standard":
            F = a["sigma0"] * z + a["sigma1"] * z_dot + a["fv"] * v
        else:
            F = -(a["sigma0"] - a["sigma1"] * np.abs(v) / g) * z + (a["sigma1"] + a["fv"]) * v
        return F, z_dot

    def contact(self, q: np.ndarray) -> np.ndarray:
        a = self._arr
        return np.where(q > a["qs"], a["ks"] * (q - a["qs"]), 0.0)

    def control(self, t: float, x: np.ndarray, lam: np.ndarray):
        """(tau, tau_pd, tau_force) at time t and state x = [q, v, z]."""
        a = self._arr
        q, v = x[0], x[1]
        q_d, v_d, _ = self.reference(t)
        e = q - q_d
        r = (v - v_d) + a["Lambda"] * e
        tau_pd = -a["Kv"] * r
        if self.gate == "contact":
            gate = (lam > 0.0).astype(np.float64)
        elif self.gate == "always":
            gate = np.ones(N)
        else:
            gate = np.zeros(N)
        tau_force = gate * (a["lambda_d"] + a["Kf"] * (a["lambda_d"] - lam))
        return tau_pd + tau_force, tau_pd, tau_force

    def rate(self, t: float, x: np.ndarray) -> np.ndarray:
        """Time derivative of the joined state x = [q, v, z] (shape (3, 6))."""
        q, v, z = x
        F, z_dot = self.friction(v, z)
        lam = self.contact(q)
        tau, _, _ = self.control(t, x, lam)
        v_dot = (tau - F - lam) / self.M
        return np.stack([v, v_dot, z_dot])

    def f_true(self, t: float, x: np.ndarray) -> np.ndarray:
        """f(h) = -F - M a_d + M Lambda e' (3.13)."""
        q, v, z = x
        F, _ = self.friction(v, z)
        _, v_d, a_d = self.reference(t)
        return -F - self.M * a_d + self.M * self._arr["Lambda"] * (v - v_d)

    # ---------------------------------------------------------------- run

    def run(self) -> Dict[str, np.ndarray]:
        """Integrate and log; returns a dict of time-major arrays."""
        steps = int(round(self.t_end / self.dt))
        h = self.dt
        x = np.stack([self._arr["q0"], np.zeros(N), np.zeros(N)])
        keys = ("q", "q_des", "v", "v_des", "z", "force", "force_des", "tau", "tau_pd",
                "tau_force", "f_true")
        log: Dict[str, list] = {k: [] for k in keys}
        log["t"] = []
        for k in range(steps + 1):
            t = k * h
            if k % self.log_every == 0:
                lam = self.contact(x[0])
                tau, tau_pd, tau_force = self.control(t, x, lam)
                q_d, v_d, _ = self.reference(t)
                log["t"].append(t)
                for name, val in (("q", x[0]), ("v", x[1]), ("z", x[2]), ("q_des", q_d),
                                  ("v_des", v_d), ("force", lam),
                                  ("force_des", self._arr["lambda_d"]), ("tau", tau),
                                  ("tau_pd", tau_pd), ("tau_force", tau_force),
                                  ("f_true", self.f_true(t, x))):
                    log[name].append(np.array(val, dtype=np.float64))
            if k == steps:
                break
            k1 = self.rate(t, x)
            k2 = self.rate(t + h / 2, x + (h / 2) * k1)
            k3 = self.rate(t + h / 2, x + (h / 2) * k2)
            k4 = self.rate(t + h, x + h * k3)
            x = x + (h / 6) * (k1 + 2 * k2 + 2 * k3 + k4)
            if not np.all(np.isfinite(x)):
                raise FloatingPointError(f"reference run diverged at step {k + 1}")
        return {k: np.array(v) for k, v in log.items()}
