"""The model of ``benches/numpy_model.py`` (docs/design.md section 2, paper Case 2) as a
performance-minded user ports it to ``numba.njit``: scalar loops over the six axes, the
right-hand side writing into preallocated arrays, plain fixed-step RK4 on the flat state
(no switch location: compare with gripcore's ``sim.switches = "ignore"``).

Two kernels:

- :func:`run_one`: one run, RK4 at a fixed step, logging ``q`` at ``t = 0`` and every
  ``log_every``-th step (as gripcore logs).
- :func:`run_batch`: runs stepped in lockstep in blocks of ``BLOCK`` (32) runs, each
  block's state laid out across its runs (fewer per block when there are fewer than 32 runs
  per thread) (``y[state, run]``, so the innermost loops run
  over the runs and vectorise), ``numba.prange`` over the blocks (as many threads as
  ``numba.set_num_threads`` allows). The runs differ by ``Kv`` and ``lambda_d`` (one row
  of six per run); everything else is shared.

The numbers come from :class:`numpy_model.Model` (which reads ``Config.to_core()``, a plain
dict): nothing here imports gripcore. Controllers: ``pd`` and ``critic`` (identity basis,
true ``z``, dense ``B``). Flat state as in numpy_model: ``[q, v, z]`` (pd),
``[q, v, z, W (24 x 6 row-major), rho]`` (critic).
"""

from __future__ import annotations

from typing import Dict, Optional

import numba
import numpy as np

from numpy_model import INPUTS, N, PLANT, Model

BLOCK = 32  # runs stepped together in the batch kernel (at most; see block_width)
CRITIC, PD = 0, 1
NW = INPUTS * N  # 144 weights


class Params:
    """The model's numbers as flat float64 arrays (what the kernels take)."""

    def __init__(self, model: Model):
        six = lambda x: np.ascontiguousarray(np.broadcast_to(np.asarray(x, np.float64), (N,)))  # noqa: E731
        m = model
        self.kind = CRITIC if m.kind == "critic" else PD
        self.n_state = m.n_state
        # per-axis rows: inv_M sigma0 sigma1 fv fc fs vs ks qs q0 qf v_line Lam Kf P K
        self.axes = np.stack([six(x) for x in (
            m.inv_M, m.sigma0, m.sigma1, m.fv, m.fc, m.fs, m.vs, m.ks, m.qs, m.q0, m.qf,
            m.v_line, m.Lam, m.Kf,
            m.P if m.kind == "critic" else 0.0, m.K if m.kind == "critic" else 0.0)])
        self.T = float(m.T)
        crit = m.kind == "critic"
        self.scal = np.array([m.Gamma if crit else 0.0, m.kappa if crit else 0.0,
                              m.eps if crit else 0.0])
        self.B = np.ascontiguousarray(m.B if crit else np.zeros((N, INPUTS)))
        self.Kv = six(m.Kv)
        self.lambda_d = six(m.lambda_d)
        self.y0 = m.initial_state()


# ------------------------------------------------------------------ one run


@numba.njit(cache=True, inline="always")
def _rhs(t, y, out, kind, ax, T, sc, B, Kv, lamd, h, s, slope, r, tau_f, Fl):
    """Derivative of the joined state y into out (one run)."""
    Gamma, kappa, eps = sc[0], sc[1], sc[2]
    moving = t < T
    for i in range(N):
        q, v, z = y[i], y[N + i], y[2 * N + i]
        inv_M, sigma0, sigma1, fv = ax[0, i], ax[1, i], ax[2, i], ax[3, i]
        fc, fs, vs, ks, qs = ax[4, i], ax[5, i], ax[6, i], ax[7, i], ax[8, i]
        w = v / vs
        g = (fc + (fs - fc) * np.exp(-(w * w))) / sigma0
        z_dot = v - abs(v) * z / g
        F = sigma0 * z + sigma1 * z_dot + fv * v
        lam = ks * (q - qs) if q > qs else 0.0
        if moving:
            q_d = ax[9, i] + ax[11, i] * t
            v_d = ax[11, i]
        else:
            q_d = ax[10, i]
            v_d = 0.0
        e_dot = v - v_d
        ri = e_dot + ax[12, i] * (q - q_d)
        tf = lamd[i] + ax[13, i] * (lamd[i] - lam) if lam > 0.0 else 0.0
        out[i] = v
        out[2 * N + i] = z_dot
        if kind == PD:
            out[N + i] = (-Kv[i] * ri + tf - F - lam) * inv_M
        else:
            h[i], h[N + i], h[2 * N + i], h[3 * N + i] = v, v_d, e_dot, z
            r[i] = ri
            tau_f[i] = tf
            Fl[i] = F
            Fl[N + i] = lam
    if kind == PD:
        return
    # critic
    nrm = 0.0
    for j in range(N):
        hb = 0.0
        for k in range(INPUTS):
            hb += B[j, k] * h[k]
        sig = 1.0 / (1.0 + np.exp(-hb))
        slope[j] = sig * (1.0 - sig)
    for j in range(N):
        P, inv_M = ax[14, j], ax[0, j]
        R = P * (1.0 / (1.0 + np.exp(-r[j]))) + y[PLANT + NW + j]
        s[j] = slope[j] * inv_M * P * R + r[j]
        nrm += s[j] * s[j]
    nrm = np.sqrt(nrm)
    for j in range(N):
        f_hat = 0.0
        for k in range(INPUTS):
            f_hat += y[PLANT + k * N + j] * h[k]
        K, inv_M, P = ax[15, j], ax[0, j], ax[14, j]
        v_rob = -K * s[j] / (nrm + eps)
        tau = -f_hat - Kv[j] * r[j] + v_rob + tau_f[j]
        out[N + j] = (tau - Fl[j] - Fl[N + j]) * inv_M
        out[PLANT + NW + j] = -P * slope[j] * inv_M * Kv[j] * r[j]
    for k in range(INPUTS):
        for j in range(N):
            idx = PLANT + k * N + j
            out[idx] = Gamma * (h[k] * s[j] - kappa * y[idx])


@numba.njit(cache=True)
def run_one(kind, ax, T, sc, B, Kv, lamd, y0, steps, dt, log_every):
    """One run: RK4 at ``dt`` for ``steps`` steps; returns (q log (n_log, 6), final state)."""
    n = y0.shape[0]
    y = y0.copy()
    k1, k2, k3, k4, tmp = (np.empty(n), np.empty(n), np.empty(n), np.empty(n), np.empty(n))
    h, s, slope, r = np.empty(INPUTS), np.empty(N), np.empty(N), np.empty(N)
    tau_f, Fl = np.empty(N), np.empty(2 * N)
    n_log = steps // log_every + 1
    qlog = np.empty((n_log, N))
    qlog[0, :] = y[:N]
    half = 0.5 * dt
    for step in range(steps):
        t = step * dt
        _rhs(t, y, k1, kind, ax, T, sc, B, Kv, lamd, h, s, slope, r, tau_f, Fl)
        for i in range(n):
            tmp[i] = y[i] + half * k1[i]
        _rhs(t + half, tmp, k2, kind, ax, T, sc, B, Kv, lamd, h, s, slope, r, tau_f, Fl)
        for i in range(n):
            tmp[i] = y[i] + half * k2[i]
        _rhs(t + half, tmp, k3, kind, ax, T, sc, B, Kv, lamd, h, s, slope, r, tau_f, Fl)
        for i in range(n):
            tmp[i] = y[i] + dt * k3[i]
        _rhs(t + dt, tmp, k4, kind, ax, T, sc, B, Kv, lamd, h, s, slope, r, tau_f, Fl)
        for i in range(n):
            y[i] = y[i] + (dt / 6.0) * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
        if (step + 1) % log_every == 0:
            qlog[(step + 1) // log_every, :] = y[:N]
    return qlog, y


# ------------------------------------------------------------------ lockstep batch


@numba.njit(cache=True)
def _rhs_block(t, y, out, w, kind, ax, T, sc, B, Kv, lamd, h, s, slope, r, tau_f, nrm, Fl, acc):
    """Derivative of a block's state y[state, run] (runs 0..w) into out."""
    Gamma, kappa, eps = sc[0], sc[1], sc[2]
    moving = t < T
    for i in range(N):
        inv_M, sigma0, sigma1, fv = ax[0, i], ax[1, i], ax[2, i], ax[3, i]
        fc, fs, vs, ks, qs = ax[4, i], ax[5, i], ax[6, i], ax[7, i], ax[8, i]
        Lam, Kf = ax[12, i], ax[13, i]
        if moving:
            q_d = ax[9, i] + ax[11, i] * t
            v_d = ax[11, i]
        else:
            q_d = ax[10, i]
            v_d = 0.0
        for j in range(w):
            q, v, z = y[i, j], y[N + i, j], y[2 * N + i, j]
            wv = v / vs
            g = (fc + (fs - fc) * np.exp(-(wv * wv))) / sigma0
            z_dot = v - abs(v) * z / g
            F = sigma0 * z + sigma1 * z_dot + fv * v
            lam = ks * (q - qs) if q > qs else 0.0
            e_dot = v - v_d
            ri = e_dot + Lam * (q - q_d)
            ld = lamd[i, j]
            tf = ld + Kf * (ld - lam) if lam > 0.0 else 0.0
            out[i, j] = v
            out[2 * N + i, j] = z_dot
            if kind == PD:
                out[N + i, j] = (-Kv[i, j] * ri + tf - F - lam) * inv_M
            else:
                Fl[i, j] = F
                Fl[N + i, j] = lam
                h[i, j] = v
                h[N + i, j] = v_d
                h[2 * N + i, j] = e_dot
                h[3 * N + i, j] = z
                r[i, j] = ri
                tau_f[i, j] = tf
    if kind == PD:
        return
    for j in range(w):
        nrm[j] = 0.0
    for a in range(N):  # hbar = B h, the runs innermost
        for j in range(w):
            acc[j] = 0.0
        for k in range(INPUTS):
            b = B[a, k]
            for j in range(w):
                acc[j] += b * h[k, j]
        for j in range(w):
            sig = 1.0 / (1.0 + np.exp(-acc[j]))
            slope[a, j] = sig * (1.0 - sig)
    for a in range(N):
        P, inv_M = ax[14, a], ax[0, a]
        for j in range(w):
            R = P * (1.0 / (1.0 + np.exp(-r[a, j]))) + y[PLANT + NW + a, j]
            sa = slope[a, j] * inv_M * P * R + r[a, j]
            s[a, j] = sa
            nrm[j] += sa * sa
    for j in range(w):
        nrm[j] = np.sqrt(nrm[j])
    for a in range(N):
        K, inv_M, P = ax[15, a], ax[0, a], ax[14, a]
        for j in range(w):
            acc[j] = 0.0
        for k in range(INPUTS):  # f_hat = W^T h
            for j in range(w):
                acc[j] += y[PLANT + k * N + a, j] * h[k, j]
        for j in range(w):
            v_rob = -K * s[a, j] / (nrm[j] + eps)
            tau = -acc[j] - Kv[a, j] * r[a, j] + v_rob + tau_f[a, j]
            out[N + a, j] = (tau - Fl[a, j] - Fl[N + a, j]) * inv_M
            out[PLANT + NW + a, j] = -P * slope[a, j] * inv_M * Kv[a, j] * r[a, j]
    for k in range(INPUTS):
        for a in range(N):
            idx = PLANT + k * N + a
            for j in range(w):
                out[idx, j] = Gamma * (h[k, j] * s[a, j] - kappa * y[idx, j])


@numba.njit(cache=True, parallel=True)
def run_batch(kind, ax, T, sc, B, Kv, lamd, y0, steps, dt, log_every, width):
    """``Kv``, ``lamd``: (n_runs, 6); ``width``: runs per block (:func:`block_width`). Returns the q logs
    (n_runs, n_log, 6) and the final states (n_runs, n_state)."""
    n_runs = Kv.shape[0]
    n = y0.shape[0]
    n_log = steps // log_every + 1
    qlog = np.empty((n_runs, n_log, N))
    final = np.empty((n_runs, n))
    n_blocks = (n_runs + width - 1) // width
    half = 0.5 * dt
    for b in numba.prange(n_blocks):
        lo = b * width
        w = min(width, n_runs - lo)
        y = np.empty((n, width))
        k1, k2, k3, k4, tmp = (np.zeros((n, width)), np.zeros((n, width)), np.zeros((n, width)),
                               np.zeros((n, width)), np.zeros((n, width)))
        h = np.zeros((INPUTS, width))
        s, slope, r, tau_f = (np.zeros((N, width)), np.zeros((N, width)), np.zeros((N, width)),
                              np.zeros((N, width)))
        nrm = np.zeros(width)
        Fl = np.zeros((2 * N, width))
        acc = np.zeros(width)
        kv = np.zeros((N, width))
        ld = np.zeros((N, width))
        for j in range(w):
            for i in range(n):
                y[i, j] = y0[i]
            for i in range(N):
                kv[i, j] = Kv[lo + j, i]
                ld[i, j] = lamd[lo + j, i]
            for i in range(N):
                qlog[lo + j, 0, i] = y0[i]
        for step in range(steps):
            t = step * dt
            _rhs_block(t, y, k1, w, kind, ax, T, sc, B, kv, ld, h, s, slope, r, tau_f, nrm, Fl, acc)
            for i in range(n):
                for j in range(w):
                    tmp[i, j] = y[i, j] + half * k1[i, j]
            _rhs_block(t + half, tmp, k2, w, kind, ax, T, sc, B, kv, ld, h, s, slope, r, tau_f, nrm, Fl, acc)
            for i in range(n):
                for j in range(w):
                    tmp[i, j] = y[i, j] + half * k2[i, j]
            _rhs_block(t + half, tmp, k3, w, kind, ax, T, sc, B, kv, ld, h, s, slope, r, tau_f, nrm, Fl, acc)
            for i in range(n):
                for j in range(w):
                    tmp[i, j] = y[i, j] + dt * k3[i, j]
            _rhs_block(t + dt, tmp, k4, w, kind, ax, T, sc, B, kv, ld, h, s, slope, r, tau_f, nrm, Fl, acc)
            for i in range(n):
                for j in range(w):
                    y[i, j] = y[i, j] + (dt / 6.0) * (k1[i, j] + 2.0 * k2[i, j]
                                                      + 2.0 * k3[i, j] + k4[i, j])
            if (step + 1) % log_every == 0:
                row = (step + 1) // log_every
                for j in range(w):
                    for i in range(N):
                        qlog[lo + j, row, i] = y[i, j]
        for j in range(w):
            for i in range(n):
                final[lo + j, i] = y[i, j]
    return qlog, final


# ------------------------------------------------------------------ entry points


def one(model: Model, t_end: float, dt: float, log_every: int) -> Dict[str, np.ndarray]:
    """One run of ``model`` (RK4 at ``dt``): ``{"q": (n_log, 6), "y": final state}``."""
    p = Params(model)
    steps = int(round(t_end / dt))
    q, y = run_one(p.kind, p.axes, p.T, p.scal, p.B, p.Kv, p.lambda_d, p.y0, steps, dt,
                   log_every)
    return {"q": q, "y": y}


def block_width(n_runs: int, threads: int) -> int:
    """Runs per block: 32, or fewer when that leaves a thread without a block."""
    return max(1, min(BLOCK, -(-n_runs // max(threads, 1))))


def batch(model: Model, Kv: np.ndarray, lambda_d: Optional[np.ndarray], t_end: float,
          dt: float, log_every: int, threads: Optional[int] = None) -> Dict[str, np.ndarray]:
    """``len(Kv)`` runs of ``model`` with per-run ``Kv`` and ``lambda_d`` ((n, 6) each;
    ``lambda_d`` None: the model's): ``{"q": (n, n_log, 6), "y": (n, n_state)}``."""
    p = Params(model)
    Kv = np.ascontiguousarray(Kv, dtype=np.float64)
    lamd = (np.broadcast_to(p.lambda_d, Kv.shape) if lambda_d is None else lambda_d)
    lamd = np.ascontiguousarray(lamd, dtype=np.float64)
    steps = int(round(t_end / dt))
    bw = block_width(len(Kv), threads or numba.get_num_threads())
    q, y = run_batch(p.kind, p.axes, p.T, p.scal, p.B, Kv, lamd, p.y0, steps, dt, log_every, bw)
    return {"q": q, "y": y}
