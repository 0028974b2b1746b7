"""The gripper model of docs/design.md section 2 written the way a NumPy user would write it:
one right-hand side over the flat state vector, vectorised over the six axes. Used by
``benches/compare.py`` for the NumPy fixed-step RK4 row and as the right-hand side handed
to SciPy's ``solve_ivp`` and to python-control's ``nlsys``.

It does not import gripcore: :meth:`Model.from_core` takes the plain dict that
``Config.to_core()`` returns, so every peer runs on exactly the same numbers.

Scope: Case 2 as the presets build it -- LuGre friction with the standard sign, the
reflected mass, the straight-line reference, the contact-gated force loop, no disturbance
or noise; the ``pd`` controller and the ``critic`` with identity basis and ``z_hat`` = the
true ``z``. Anything else raises ``NotImplementedError`` rather than silently differing.

Per axis (length-6 vectors, products element-wise)::

    M v' = tau - F - lambda,   F = sigma0 z + sigma1 z' + fv v,   z' = v - |v| z / g(v)
    g(v) = (fc + (fs - fc) exp(-(v/vs)^2)) / sigma0,   M = J_G / gamma^2 + m
    lambda = ks (q - qs) if q > qs else 0
    e = q - q_d, e' = v - v_d, r = e' + Lambda e
    tau_f = gate (lambda_d + Kf (lambda_d - lambda)),  gate = (lambda > 0)
    pd:     tau = -Kv r + tau_f
    critic: h = [v, v_d, e', z] (24), f_hat = W^T phi(h), phi(h) = h, hbar = B h,
            R = P sigma(r) + rho, s = M^-1 sigma'(hbar) P R + r,
            v_rob = -K s / (|s| + eps),  tau = -f_hat - Kv r + v_rob + tau_f,
            W' = Gamma (phi s^T - kappa W),  rho' = -P sigma'(hbar) M^-1 Kv r

Flat state: ``[q (6), v (6), z (6)]`` for ``pd``; ``[q, v, z, W (24 x 6, row-major),
rho (6)]`` (168 values) for ``critic``.
"""

from __future__ import annotations

from typing import Callable, Dict, Mapping, Tuple

import numpy as np

N = 6
PLANT = 3 * N  # q, v, z
INPUTS = 4 * N  # h = [v, v_d, e', z]


def logistic(x: np.ndarray) -> np.ndarray:
    """sigma(x) = 1 / (1 + exp(-x))."""
    return 1.0 / (1.0 + np.exp(-x))


class Model:
    """Plant + controller of paper Case 2, vectorised over the six axes."""

    def __init__(self, p: Mapping[str, Mapping]):
        g, fr, ct, ref, fo, c = (p[k] for k in ("gripper", "friction", "contact", "reference",
                                                 "force", "controller"))
        a = lambda x: np.asarray(x, dtype=np.float64)  # noqa: E731
        unsupported = []
        if g["mass_formula"] != "reflected":
            unsupported.append("gripper.mass_formula")
        if fr["model"] != "lugre" or fr["sign"] != "standard":
            unsupported.append("friction.model/sign")
        if ref["kind"] != "line":
            unsupported.append("reference.kind")
        if fo["gate"] != "contact":
            unsupported.append("force.gate")
        if p["disturbance"]["kind"] != "none" or any(np.any(a(v)) for v in p["noise"].values()):
            unsupported.append("disturbance/noise")
        if c["kind"] not in ("pd", "critic"):
            unsupported.append("controller.kind")
        if c["kind"] == "critic" and (c["basis"] != "identity" or c["z_source"] != "true"):
            unsupported.append("controller.basis/z_source")
        if unsupported:
            raise NotImplementedError(", ".join(unsupported))

        self.kind = c["kind"]
        self.M = a(g["J_G"]) / a(g["gamma"]) ** 2 + a(g["m"])
        self.inv_M = 1.0 / self.M
        self.sigma0, self.sigma1, self.fv = a(fr["sigma0"]), a(fr["sigma1"]), a(fr["fv"])
        self.fc, self.fs, self.vs = a(fr["fc"]), a(fr["fs"]), a(fr["vs"])
        self.ks, self.qs = a(ct["ks"]), a(ct["points"])
        self.q0, self.qf, self.T = a(ref["start"]), a(ref["end"]), float(ref["duration"])
        self.v_line = (self.qf - self.q0) / self.T
        self.lambda_d = a(fo["desired"])
        self.Kv, self.Lam, self.Kf = a(c["Kv"]), a(c["Lambda"]), a(c["Kf"])
        if self.kind == "critic":
            self.Gamma, self.kappa, self.eps = float(c["Gamma"]), float(c["kappa"]), float(c["eps"])
            self.P, self.K = a(c["P"]), a(c["K"])
            B = c.get("B")
            if B is None:  # default: hbar = v, each axis's own velocity
                B = np.zeros((N, INPUTS))
                B[:, :N] = np.eye(N)
            self.B = a(B)
        self.n_ctrl = INPUTS * N + N if self.kind == "critic" else 0
        self.n_state = PLANT + self.n_ctrl

    @classmethod
    def from_core(cls, p: Mapping[str, Mapping]) -> "Model":
        """From ``gripcore.Config.to_core()`` (a plain nested dict)."""
        return cls(p)

    # ------------------------------------------------------------------ pieces

    def initial_state(self) -> np.ndarray:
        """At rest at the path's start; W = 0, rho = 0."""
        y = np.zeros(self.n_state)
        y[:N] = self.q0
        return y

    def reference(self, t: float) -> Tuple[np.ndarray, np.ndarray]:
        """(q_d, v_d) of the straight line; a_d = 0."""
        if t >= self.T:
            return self.qf, np.zeros(N)
        return self.q0 + self.v_line * t, self.v_line

    def friction(self, v: np.ndarray, z: np.ndarray) -> Tuple[np.ndarray, np.ndarray]:
        """LuGre force F and bristle rate z'."""
        g = (self.fc + (self.fs - self.fc) * np.exp(-((v / self.vs) ** 2))) / self.sigma0
        z_dot = v - np.abs(v) * z / g
        return self.sigma0 * z + self.sigma1 * z_dot + self.fv * v, z_dot

    def contact(self, q: np.ndarray) -> np.ndarray:
        """lambda = ks (q - qs) where q > qs, else 0."""
        return np.where(q > self.qs, self.ks * (q - self.qs), 0.0)

    def control(self, t: float, y: np.ndarray, lam: np.ndarray) -> Tuple[np.ndarray, np.ndarray]:
        """(tau, controller-state derivative, flat) from the sensed state."""
        q, v = y[:N], y[N:2 * N]
        q_d, v_d = self.reference(t)
        e_dot = v - v_d
        r = e_dot + self.Lam * (q - q_d)
        tau_f = np.where(lam > 0.0, self.lambda_d + self.Kf * (self.lambda_d - lam), 0.0)
        if self.kind == "pd":
            return -self.Kv * r + tau_f, np.empty(0)
        W = y[PLANT:PLANT + INPUTS * N].reshape(INPUTS, N)
        rho = y[PLANT + INPUTS * N:]
        h = np.concatenate((v, v_d, e_dot, y[2 * N:3 * N]))  # phi(h) = h (identity basis)
        f_hat = W.T @ h
        sig = logistic(self.B @ h)
        slope = sig * (1.0 - sig)  # sigma'(hbar)
        R = self.P * logistic(r) + rho
        s = slope * self.inv_M * self.P * R + r
        v_rob = -self.K * s / (np.linalg.norm(s) + self.eps)
        tau = -f_hat - self.Kv * r + v_rob + tau_f
        W_dot = self.Gamma * (np.outer(h, s) - self.kappa * W)
        rho_dot = -self.P * slope * self.inv_M * self.Kv * r
        return tau, np.concatenate((W_dot.ravel(), rho_dot))

    def plant_rhs(self, t: float, yp: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """Derivative of the plant state [q, v, z] under a given torque."""
        v, z = yp[N:2 * N], yp[2 * N:3 * N]
        F, z_dot = self.friction(v, z)
        lam = self.contact(yp[:N])
        return np.concatenate((v, (tau - F - lam) * self.inv_M, z_dot))

    def rhs(self, t: float, y: np.ndarray) -> np.ndarray:
        """Derivative of the joined state [plant; controller] (continuous loop)."""
        v, z = y[N:2 * N], y[2 * N:3 * N]
        F, z_dot = self.friction(v, z)
        lam = self.contact(y[:N])
        tau, xc_dot = self.control(t, y, lam)
        return np.concatenate((v, (tau - F - lam) * self.inv_M, z_dot, xc_dot))

    # ------------------------------------------------------------------ runs

    @staticmethod
    def rk4_step(f: Callable, t: float, y: np.ndarray, h: float) -> np.ndarray:
        k1 = f(t, y)
        k2 = f(t + 0.5 * h, y + (0.5 * h) * k1)
        k3 = f(t + 0.5 * h, y + (0.5 * h) * k2)
        k4 = f(t + h, y + h * k3)
        return y + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)

    def run_rk4(self, t_end: float, dt: float, log_every: int) -> Dict[str, np.ndarray]:
        """Continuous loop, fixed-step RK4 on the joined state; logs t = 0 and every
        ``log_every``-th step (as gripcore does)."""
        steps = int(round(t_end / dt))
        y = self.initial_state()
        ts, qs = [0.0], [y[:N].copy()]
        rk4, rhs = self.rk4_step, self.rhs
        for k in range(steps):
            y = rk4(rhs, k * dt, y, dt)
            if (k + 1) % log_every == 0:
                ts.append((k + 1) * dt)
                qs.append(y[:N].copy())
        return {"t": np.array(ts), "q": np.array(qs), "y": y}


def run_rk4_batch(model: Model, Kv: np.ndarray, lambda_d: np.ndarray, t_end: float, dt: float,
                  log_every: int) -> Dict[str, np.ndarray]:
    """``len(Kv)`` runs of the continuous loop vectorised across runs, as a NumPy user
    batches them: the state is ``(n_runs, n_state)``, every operation of :meth:`Model.rhs`
    acts on all runs at once; the runs differ by ``Kv`` and ``lambda_d`` ((n_runs, 6)).
    Fixed-step RK4; logs ``q`` at t = 0 and every ``log_every``-th step:
    ``{"q": (n_runs, n_log, 6), "y": (n_runs, n_state)}``."""
    m = model
    Kv = np.asarray(Kv, dtype=np.float64)
    lamd = np.asarray(lambda_d, dtype=np.float64)
    n = Kv.shape[0]
    critic = m.kind == "critic"
    nw = INPUTS * N

    def rhs(t: float, Y: np.ndarray) -> np.ndarray:
        q, v, z = Y[:, :N], Y[:, N:2 * N], Y[:, 2 * N:PLANT]
        F, z_dot = m.friction(v, z)
        lam = m.contact(q)
        q_d, v_d = m.reference(t)
        e_dot = v - v_d
        r = e_dot + m.Lam * (q - q_d)
        tau_f = np.where(lam > 0.0, lamd + m.Kf * (lamd - lam), 0.0)
        out = np.empty_like(Y)
        out[:, :N] = v
        out[:, 2 * N:PLANT] = z_dot
        if not critic:
            tau = -Kv * r + tau_f
            out[:, N:2 * N] = (tau - F - lam) * m.inv_M
            return out
        W = Y[:, PLANT:PLANT + nw].reshape(n, INPUTS, N)
        rho = Y[:, PLANT + nw:]
        h = np.concatenate((v, np.broadcast_to(v_d, v.shape), e_dot, z), axis=1)  # (n, 24)
        f_hat = np.einsum("ni,nij->nj", h, W)
        sig = logistic(h @ m.B.T)
        slope = sig * (1.0 - sig)
        R = m.P * logistic(r) + rho
        s = slope * m.inv_M * m.P * R + r
        v_rob = -m.K * s / (np.sqrt(np.sum(s * s, axis=1, keepdims=True)) + m.eps)
        tau = -f_hat - Kv * r + v_rob + tau_f
        out[:, N:2 * N] = (tau - F - lam) * m.inv_M
        out[:, PLANT:PLANT + nw] = (m.Gamma * (h[:, :, None] * s[:, None, :] - m.kappa * W)
                                    ).reshape(n, nw)
        out[:, PLANT + nw:] = -m.P * slope * m.inv_M * Kv * r
        return out

    steps = int(round(t_end / dt))
    Y = np.tile(m.initial_state(), (n, 1))
    qs = [Y[:, :N].copy()]
    rk4 = Model.rk4_step
    for k in range(steps):
        Y = rk4(rhs, k * dt, Y, dt)
        if (k + 1) % log_every == 0:
            qs.append(Y[:, :N].copy())
    return {"q": np.stack(qs, axis=1), "y": Y}
