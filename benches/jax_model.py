"""The model of ``benches/numpy_model.py`` (docs/design.md section 2, paper Case 2) in JAX as a
JAX user writes it: the same right-hand side in ``jax.numpy`` over the six axes, plain
fixed-step RK4 (no switch location: compare with gripcore's ``sim.switches = "ignore"``)
in a ``lax.scan``, ``jit``-compiled; batches by ``vmap`` over per-run ``Kv`` and
``lambda_d``. float64 throughout (``jax_enable_x64``, set on import).

The numbers come from :class:`numpy_model.Model` (which reads ``Config.to_core()``):
nothing here imports gripcore.
"""

from __future__ import annotations

from typing import Callable

import jax

jax.config.update("jax_enable_x64", True)

import jax.numpy as jnp  # noqa: E402
import numpy as np  # noqa: E402
from jax import lax  # noqa: E402

from numpy_model import INPUTS, N, PLANT, Model  # noqa: E402


def make_runner(model: Model, t_end: float, dt: float, log_every: int) -> Callable:
    """``run(Kv, lambda_d) -> q log (n_log, 6)``, not yet jitted; ``Kv``, ``lambda_d``:
    arrays of 6. ``jax.jit(run)`` for one run, ``jax.jit(jax.vmap(run))`` for a batch."""
    m = model
    f = lambda x: jnp.asarray(np.broadcast_to(np.asarray(x, np.float64), (N,)))  # noqa: E731
    inv_M, sigma0, sigma1, fv = f(m.inv_M), f(m.sigma0), f(m.sigma1), f(m.fv)
    fc, fs, vs, ks, qs = f(m.fc), f(m.fs), f(m.vs), f(m.ks), f(m.qs)
    q0, qf, v_line, T = f(m.q0), f(m.qf), f(m.v_line), float(m.T)
    Lam, Kf = f(m.Lam), f(m.Kf)
    critic = m.kind == "critic"
    if critic:
        Gamma, kappa, eps = m.Gamma, m.kappa, m.eps
        P, K, B = f(m.P), f(m.K), jnp.asarray(m.B)
    steps = int(round(t_end / dt))
    n_log = steps // log_every
    if n_log * log_every != steps:
        raise ValueError("t_end / dt must be a multiple of log_every")
    y0 = jnp.asarray(m.initial_state())
    logistic = lambda x: 1.0 / (1.0 + jnp.exp(-x))  # noqa: E731

    def rhs(t, y, Kv, lamd):
        q, v, z = y[:N], y[N:2 * N], y[2 * N:3 * N]
        g = (fc + (fs - fc) * jnp.exp(-((v / vs) ** 2))) / sigma0
        z_dot = v - jnp.abs(v) * z / g
        F = sigma0 * z + sigma1 * z_dot + fv * v
        lam = jnp.where(q > qs, ks * (q - qs), 0.0)
        moving = t < T
        q_d = jnp.where(moving, q0 + v_line * t, qf)
        v_d = jnp.where(moving, v_line, 0.0)
        e_dot = v - v_d
        r = e_dot + Lam * (q - q_d)
        tau_f = jnp.where(lam > 0.0, lamd + Kf * (lamd - lam), 0.0)
        if not critic:
            tau = -Kv * r + tau_f
            return jnp.concatenate((v, (tau - F - lam) * inv_M, z_dot))
        W = y[PLANT:PLANT + INPUTS * N].reshape(INPUTS, N)
        rho = y[PLANT + INPUTS * N:]
        h = jnp.concatenate((v, v_d, e_dot, z))
        f_hat = h @ W
        sig = logistic(B @ h)
        slope = sig * (1.0 - sig)
        R = P * logistic(r) + rho
        s = slope * inv_M * P * R + r
        v_rob = -K * s / (jnp.sqrt(jnp.sum(s * s)) + eps)
        tau = -f_hat - Kv * r + v_rob + tau_f
        W_dot = Gamma * (jnp.outer(h, s) - kappa * W)
        rho_dot = -P * slope * inv_M * Kv * r
        return jnp.concatenate((v, (tau - F - lam) * inv_M, z_dot, W_dot.ravel(), rho_dot))

    def run(Kv, lamd):
        def step(carry, _):
            y, k = carry
            t = k * dt
            k1 = rhs(t, y, Kv, lamd)
            k2 = rhs(t + 0.5 * dt, y + (0.5 * dt) * k1, Kv, lamd)
            k3 = rhs(t + 0.5 * dt, y + (0.5 * dt) * k2, Kv, lamd)
            k4 = rhs(t + dt, y + dt * k3, Kv, lamd)
            return (y + (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4), k + 1), None

        def logged(carry, _):
            carry, _ = lax.scan(step, carry, None, length=log_every)
            return carry, carry[0][:N]

        _, qs_ = lax.scan(logged, (y0, jnp.asarray(0, dtype=jnp.int64)), None, length=n_log)
        return jnp.concatenate((y0[None, :N], qs_))

    return run


def one(model: Model, t_end: float, dt: float, log_every: int) -> Callable[[], np.ndarray]:
    """A compiled one-run callable (model's own Kv and lambda_d) returning the q log."""
    run = jax.jit(make_runner(model, t_end, dt, log_every))
    Kv, lamd = jnp.asarray(np.broadcast_to(model.Kv, (N,))), jnp.asarray(
        np.broadcast_to(model.lambda_d, (N,)))
    return lambda: np.asarray(run(Kv, lamd).block_until_ready())


def batch(model: Model, Kv: np.ndarray, lambda_d: np.ndarray, t_end: float, dt: float,
          log_every: int) -> Callable[[], np.ndarray]:
    """A compiled batch callable (``vmap`` over the rows of Kv and lambda_d, (n, 6) each)
    returning the q logs (n, n_log, 6)."""
    run = jax.jit(jax.vmap(make_runner(model, t_end, dt, log_every)))
    Kv, lamd = jnp.asarray(Kv, dtype=jnp.float64), jnp.asarray(lambda_d, dtype=jnp.float64)
    return lambda: np.asarray(run(Kv, lamd).block_until_ready())
