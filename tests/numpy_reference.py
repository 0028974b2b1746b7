"""An independent plain-NumPy model of docs/design.md section 2, used to check the Rust core
value by value. Written from the equations only; it does not import gripcore.

Main case: the ``pd`` controller in continuous mode. Also: the ``pid`` baseline (its
integrator states join the RK4 state) and the ``sampled`` mode (controller at a fixed
rate, torque held, plant by RK4 substeps, controller state by forward Euler).

Per axis (every quantity a length-6 vector, products element-wise):

    M v' = tau - F - lambda - tau_d
    tau_d = 0 | amplitude | amplitude sin(2 pi frequency t)   ("none" | "constant" | "sine")
    F    = sigma0 z + sigma1 z' + fv v           (standard LuGre, opposes motion)
    F    = -(sigma0 - sigma1 |v|/g) z + (sigma1 + fv) v     (friction.sign = "as-printed")
    F    = 0, z' = 0                             (friction.model = "none")
    z'   = v - |v| z / g(v)
    g(v) = (fc + (fs - fc) exp(-(v/vs)^2)) / sigma0
    M    = J_G / gamma^2 + m                     (mass_formula = "reflected")
    M    = J_G / (gamma^2 + m)                   (mass_formula = "as-printed")
    lambda = ks (q - qs) if q > qs else 0
    q_d  = q0 + (qf - q0) t / T for t < T, else qf;  v_d = (qf - q0) / T, else 0;  a_d = 0
    e = q - q_d, r = e' + Lambda e, lambda_e = lambda_d - lambda
    gate = (lambda > 0) ("contact"), 1 ("always"), 0 ("off")
    pd:  tau = -Kv r + gate (lambda_d + Kf lambda_e)
    pid: tau = -Kv r - Ki I_r + gate (lambda_d + Kf lambda_e + Kfi I_f),
         I_r' = r, I_f' = gate lambda_e (the force integral runs only while in contact)

Continuous mode: classical RK4 on the joined state (q, v, z[, I_r, I_f]), the torque
re-evaluated at every stage with the reference taken at the stage time. The log holds
step 0 and every ``log_every``-th step: the state at that step and the torque computed
from it.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Dict

import numpy as np

N = 6
_PLANT = 3  # rows q, v, z of the joined state; rows 3, 4 are the PID integrals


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
    controller: str = "pd"
    Kv: object = 20.0
    Lambda: object = 5.0
    Kf: object = 64.0
    Ki: object = 10.0
    Kfi: object = 10.0
    disturbance: str = "none"
    amplitude: object = 0.0
    frequency: object = 1.0
    mode: str = "continuous"
    dt: float = 1e-3
    control_rate: float = 1000.0
    substeps: int = 10
    t_end: float = 12.0
    log_every: int = 10
    _arr: Dict[str, np.ndarray] = field(default_factory=dict, repr=False)

    def __post_init__(self) -> None:
        names = ("J_G", "m", "gamma", "sigma0", "sigma1", "fv", "fc", "fs", "vs", "ks",
                 "qs", "q0", "lambda_d", "Kv", "Lambda", "Kf", "Ki", "Kfi", "amplitude",
                 "frequency")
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
        assert self.controller in ("pd", "pid")
        assert self.disturbance in ("none", "constant", "sine")
        assert self.mode in ("continuous", "sampled")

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

    def tau_d(self, t: float) -> np.ndarray:
        a = self._arr
        if self.disturbance == "none":
            return np.zeros(N)
        if self.disturbance == "constant":
            return a["amplitude"].copy()
        return a["amplitude"] * np.sin(2.0 * np.pi * a["frequency"] * t)

    def contact(self, q: np.ndarray) -> np.ndarray:
        a = self._arr
        return np.where(q > a["qs"], a["ks"] * (q - a["qs"]), 0.0)

    def control(self, t: float, x: np.ndarray, lam: np.ndarray):
        """(tau, tau_pd, tau_force, controller-state derivative (2, 6)) at time t and
        joined state x = [q, v, z, I_r, I_f]."""
        a = self._arr
        q, v = x[0], x[1]
        q_d, v_d, _ = self.reference(t)
        e = q - q_d
        r = (v - v_d) + a["Lambda"] * e
        if self.gate == "contact":
            gate = (lam > 0.0).astype(np.float64)
        elif self.gate == "always":
            gate = np.ones(N)
        else:
            gate = np.zeros(N)
        lam_e = a["lambda_d"] - lam
        tau_pd = -a["Kv"] * r
        tau_force = gate * (a["lambda_d"] + a["Kf"] * lam_e)
        if self.controller == "pid":
            tau_pd = tau_pd - a["Ki"] * x[3]
            tau_force = tau_force + gate * a["Kfi"] * x[4]
            xc_dot = np.stack([r, gate * lam_e])
        else:
            xc_dot = np.zeros((2, N))
        return tau_pd + tau_force, tau_pd, tau_force, xc_dot

    def plant_rate(self, t: float, xp: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """Derivative of the plant state [q, v, z] under the torque tau."""
        q, v, z = xp
        F, z_dot = self.friction(v, z)
        lam = self.contact(q)
        v_dot = (tau - F - lam - self.tau_d(t)) / self.M
        return np.stack([v, v_dot, z_dot])

    def rate(self, t: float, x: np.ndarray) -> np.ndarray:
        """Derivative of the joined state [q, v, z, I_r, I_f] (shape (5, 6))."""
        lam = self.contact(x[0])
        tau, _, _, xc_dot = self.control(t, x, lam)
        return np.concatenate([self.plant_rate(t, x[:_PLANT], tau), xc_dot])

    def f_true(self, t: float, x: np.ndarray) -> np.ndarray:
        """f(h) = -F - M a_d + M Lambda e' (3.13)."""
        q, v, z = x[:_PLANT]
        F, _ = self.friction(v, z)
        _, v_d, a_d = self.reference(t)
        return -F - self.M * a_d + self.M * self._arr["Lambda"] * (v - v_d)

    # ---------------------------------------------------------------- run

    @staticmethod
    def _rk4(f, t: float, x: np.ndarray, h: float) -> np.ndarray:
        k1 = f(t, x)
        k2 = f(t + h / 2, x + (h / 2) * k1)
        k3 = f(t + h / 2, x + (h / 2) * k2)
        k4 = f(t + h, x + h * k3)
        return x + (h / 6) * (k1 + 2 * k2 + 2 * k3 + k4)

    def run(self) -> Dict[str, np.ndarray]:
        """Integrate and log; returns a dict of time-major arrays."""
        if self.mode == "continuous":
            steps, period = int(round(self.t_end / self.dt)), self.dt
        else:
            steps, period = int(round(self.t_end * self.control_rate)), 1.0 / self.control_rate
        x = np.zeros((5, N))
        x[0] = self._arr["q0"]
        keys = ("q", "q_des", "v", "v_des", "z", "force", "force_des", "tau", "tau_pd",
                "tau_force", "f_true")
        log: Dict[str, list] = {k: [] for k in keys}
        log["t"] = []
        for k in range(steps + 1):
            t = k * period
            lam = self.contact(x[0])
            tau, tau_pd, tau_force, xc_dot = self.control(t, x, lam)
            if k % self.log_every == 0:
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
            if self.mode == "continuous":
                x = self._rk4(self.rate, t, x, period)
            else:
                # Zero-order hold: tau fixed over the period, the plant by RK4 substeps,
                # the controller state by forward Euler.
                hs = period / self.substeps
                xp = x[:_PLANT]
                for j in range(self.substeps):
                    xp = self._rk4(lambda s, y: self.plant_rate(s, y, tau), t + j * hs, xp, hs)
                x = np.concatenate([xp, x[_PLANT:] + period * xc_dot])
            if not np.all(np.isfinite(x)):
                raise FloatingPointError(f"reference run diverged at step {k + 1}")
        return {k: np.array(v) for k, v in log.items()}
