#!/usr/bin/env python
"""gripcore against the tools a user would otherwise pick, on the same model and scenario.

Scenario: paper Case 2 (``gripcore.presets.paper_case2(controller=...)``, 12 s: the
straight-line path to the contact point, then 0.5 N per axis with the contact-gated force
loop), with the ``critic`` and the ``pd`` controllers. Every peer runs in this process, in
turn, on the parameters of the same ``Config`` (``Config.to_core()``); the peers' model is
``benches/numpy_model.py`` (written from docs/design.md section 2, not imported from tests/).

Rows, per controller:

1. continuous loop, same step ``dt = 1e-3`` (the preset's): gripcore against a NumPy
   fixed-step RK4 of the same equations. First the NumPy model is checked against
   gripcore's logged ``q`` (printed; expected ~1e-16).
2. continuous loop, equal accuracy: each tool at its cheapest setting whose largest
   deviation of ``q`` (over the 10 ms log grid and the six axes) from a tight reference
   run is at most ``--tol`` (1e-6 m). gripcore: the largest step of a ladder 1e-3 ...
   2e-5; NumPy RK4 at gripcore's step (equal work); ``scipy.integrate.solve_ivp`` RK45 and
   LSODA with a Python right-hand side, and python-control (``nlsys`` +
   ``input_output_response``, RK45 underneath) as one closed-loop ``nlsys`` and as plant
   and controller ``nlsys`` joined by ``interconnect``: the loosest ``rtol`` of 1e-3 ...
   1e-12 (``atol = 1e-2 rtol``, i.e. rtol relative to 1 cm). The reference is gripcore
   at ``dt = 1e-5``, cross-checked against SciPy DOP853 at ``rtol = 1e-12`` (printed).
   gripcore locates its switches (the contacts, the path's end) inside a step; SciPy gets
   two sets of rows: "no events" (one ``solve_ivp`` over the run, stepping across the
   switches as the error control finds them) and "+ events" (terminal ``events=`` at the
   contact surfaces and at ``t = T``, and a fresh ``solve_ivp`` from each located switch,
   as a user who handles the discontinuities writes it).
3. sampled-data loop: controller at 1 kHz, zero-order hold, controller state by forward
   Euler once per period. gripcore ``sim.mode = "sampled"``, ``substeps = 10``; SciPy
   ``solve_ivp`` restarted every control period (the loosest ``rtol`` that meets the
   tolerance). Reference: gripcore sampled with ``substeps = 100``.

Wall time is the median of several runs (``--repeats`` for the fast tools, ``--slow-repeats``
for the NumPy RK4 rows and the SciPy sampled loop; the table says how many). Every run
integrates the same simulated time, so the speed-up is the ratio of wall times: the
peer's time over gripcore's in the same group (> 1: gripcore is faster).

The peers here all have an interpreted right-hand side. The compiled peers (a ``numba.njit``
port, JAX, NumPy vectorised across runs) and the batches are in ``benches/compiled.py``.
python-control needs Python >= 3.10; without it its rows are skipped.

Usage::

    python benches/compare.py                       # both controllers, 12 s, ~4 min on 2 cores
    python benches/compare.py --quick               # 10.5 s runs, fewer repeats
    python benches/compare.py --controllers pd
"""

from __future__ import annotations

import argparse
import sys
import time
import warnings
from pathlib import Path
from typing import Callable, List, Optional, Sequence

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

try:
    import control as ct  # python-control 0.10 needs Python >= 3.10
except ImportError:
    ct = None
from scipy.integrate import solve_ivp  # noqa: E402

import gripcore  # noqa: E402
from numpy_model import PLANT, Model, N  # noqa: E402
from compare_timing import Row, cheapest, deviation, log, once, sci, timed  # noqa: E402

LOG_DT = 0.01  # the log grid every tool is compared on, s
DT_LADDER = (1e-2, 5e-3, 2e-3, 1e-3, 5e-4, 2e-4, 1e-4, 5e-5, 2e-5)
RTOL_LADDER = tuple(10.0 ** -k for k in range(3, 13))
ATOL_SCALE = 1e-2  # atol = ATOL_SCALE * rtol (m-sized states: rtol relative to 1 cm)
REF_DT = 1e-5
RATE, SUBSTEPS, REF_SUBSTEPS = 1000.0, 10, 100


# ---------------------------------------------------------------------- the tools


def grip_run(cfg, dt: Optional[float] = None, **changes):
    ch = dict(changes)
    if dt is not None:
        ch.update({"sim.dt": dt, "sim.log_every": int(round(LOG_DT / dt))})
    c = cfg.replace_many(ch) if ch else cfg
    return lambda: gripcore.simulate(c)


def scipy_continuous(model: Model, t_eval: np.ndarray, method: str, rtol: float):
    y0 = model.initial_state()
    return lambda: solve_ivp(model.rhs, (0.0, t_eval[-1]), y0, method=method, rtol=rtol,
                             atol=ATOL_SCALE * rtol, t_eval=t_eval)


class _Surface:
    """An event function for ``solve_ivp``: ``fun(t, y)`` crosses zero at a switch."""

    def __init__(self, fun: Callable, direction: float):
        self.fun, self.terminal, self.direction = fun, True, direction

    def __call__(self, t, y):
        return self.fun(t, y)


def scipy_switched(model: Model, t_eval: np.ndarray, method: str, rtol: float):
    """``solve_ivp`` as a user handles the switches gripcore locates: terminal ``events=``
    at the path's end (``t = T``) and at each axis's contact surface (``q_i = qs_i``), and
    a fresh ``solve_ivp`` from the located state after each, so no step straddles a
    switch. After a crossing the next segment watches that surface in the other direction
    only (at its start the event function is zero)."""
    y0 = model.initial_state()
    t_end = float(t_eval[-1])
    atol = ATOL_SCALE * rtol

    def run():
        t, y = 0.0, y0
        # direction of each surface for the next segment: 0 (both) until crossed
        dirs = [0.0] * N
        path_open = model.T < t_end
        ts, ys, nfev = [], [], 0
        while True:
            events = [_Surface(lambda tt, yy, i=i: yy[i] - model.qs[i], dirs[i]) for i in range(N)]
            if path_open:
                events.append(_Surface(lambda tt, yy: tt - model.T, 1.0))
            te_mask = t_eval > t if t > 0.0 else t_eval >= t
            sol = solve_ivp(model.rhs, (t, t_end), y, method=method, rtol=rtol, atol=atol,
                            t_eval=t_eval[te_mask], events=events)
            nfev += sol.nfev
            if len(sol.t):
                ts.append(sol.t)
                ys.append(np.asarray(sol.y))
            if sol.status != 1:  # reached t_end (0) or failed (-1)
                break
            hit = [k for k, te in enumerate(sol.t_events) if len(te)]
            k = hit[0]
            t, y = float(sol.t_events[k][0]), sol.y_events[k][0]
            if k == N:
                path_open = False
            else:
                dirs[k] = -1.0 if y[N + k] > 0 else 1.0  # leaving: watch the way back
        q = np.concatenate(ys, axis=1)[:N].T
        return {"q": q, "nfev": nfev, "t": np.concatenate(ts)}

    return run


def scipy_sampled(model: Model, t_end: float, method: str, rtol: float):
    """The sampled-data loop as a SciPy user writes it: every control period the
    controller reads the state, its torque is held while ``solve_ivp`` integrates the plant
    over the period (a fresh call each period), its own state goes by forward Euler."""
    period = 1.0 / RATE
    periods = int(round(t_end * RATE))
    every = int(round(LOG_DT * RATE))
    atol = ATOL_SCALE * rtol

    def run():
        y = model.initial_state()
        yp, xc = y[:PLANT], y[PLANT:]
        qs, nfev = [yp[:N].copy()], 0
        for k in range(periods):
            t = k * period
            tau, xc_dot = model.control(t, np.concatenate((yp, xc)), model.contact(yp[:N]))
            sol = solve_ivp(model.plant_rhs, (t, t + period), yp, method=method, rtol=rtol,
                            atol=atol, args=(tau,))
            nfev += sol.nfev
            yp = sol.y[:, -1]
            xc = xc + period * xc_dot
            if (k + 1) % every == 0:
                qs.append(yp[:N].copy())
        return {"q": np.array(qs), "nfev": nfev}

    return run


class Counter:
    """Counts the calls of the python-control systems' update functions (python-control
    does not report solve_ivp's nfev); one increment per call, negligible next to a call."""

    def __init__(self):
        self.n = 0

    def wrap(self, f: Callable) -> Callable:
        def counted(t, x, u, p):
            self.n += 1
            return f(t, x, u, p)
        return counted


def pyctrl_closed(model: Model, calls: Counter):
    """The whole loop as one ``nlsys`` with no external input."""
    return ct.nlsys(calls.wrap(lambda t, x, u, p: model.rhs(t, x)), lambda t, x, u, p: x[:N],
                    inputs=0, outputs=[f"q[{i}]" for i in range(N)], states=model.n_state,
                    name="loop")


def pyctrl_interconnect(model: Model, calls: Counter):
    """Plant and controller as two ``nlsys``, joined by signal name with ``interconnect``."""
    sensed = [f"{s}[{i}]" for s in ("q", "v", "z", "lam") for i in range(N)]
    taus = [f"tau[{i}]" for i in range(N)]
    plant = ct.nlsys(calls.wrap(lambda t, x, u, p: model.plant_rhs(t, x, u)),
                     lambda t, x, u, p: np.concatenate((x, model.contact(x[:N]))),
                     inputs=taus, outputs=sensed, states=PLANT, name="plant")
    if model.n_ctrl == 0:
        ctrl = ct.nlsys(None, lambda t, x, u, p: model.control(t, u[:PLANT], u[PLANT:])[0],
                        inputs=sensed, outputs=taus, name="ctrl")
    else:
        def joined(u, x):
            return np.concatenate((u[:PLANT], x))
        ctrl = ct.nlsys(lambda t, x, u, p: model.control(t, joined(u, x), u[PLANT:])[1],
                        lambda t, x, u, p: model.control(t, joined(u, x), u[PLANT:])[0],
                        inputs=sensed, outputs=taus, states=model.n_ctrl, name="ctrl")
    return ct.interconnect([plant, ctrl], inplist=[], outlist=[f"q[{i}]" for i in range(N)],
                           name="loop")


def pyctrl_run(system, model: Model, t_eval: np.ndarray, rtol: float):
    y0 = model.initial_state()
    kw = {"rtol": rtol, "atol": ATOL_SCALE * rtol}
    return lambda: ct.input_output_response(system, t_eval, 0.0, y0, solve_ivp_method="RK45",
                                            solve_ivp_kwargs=kw)


# ---------------------------------------------------------------------- one controller


def sampled_rows(kind: str, cfg, model: Model, t_end: float, tol: float, repeats: int, slow: int,
                 ladder_log: List[str], q_ref: np.ndarray) -> List[Row]:
    """Group 3: the sampled-data loop (1 kHz ZOH)."""
    rows: List[Row] = []
    grp = "sampled, 1 kHz ZOH"
    log("  sampled reference: gripcore substeps = 100")
    sampled = {"sim.mode": "sampled", "sim.control_rate": RATE, "sim.log_every": int(LOG_DT * RATE)}
    q_sref = grip_run(cfg, **sampled, **{"sim.substeps": REF_SUBSTEPS})().q
    g_wall, g_res = timed(grip_run(cfg, **sampled, **{"sim.substeps": SUBSTEPS}), repeats)
    g_dev = deviation(g_res.q, q_sref)
    rows.append(Row(kind, grp, "gripcore", f"sampled, substeps = {SUBSTEPS} (RK4)", repeats,
                    g_wall, g_dev, f"{int(round(t_end * RATE))} periods x {SUBSTEPS} RK4 steps",
                    g_dev <= tol, baseline=True))
    for method in ("RK45", "LSODA"):
        log(f"  SciPy sampled {method} ladder")
        rtol, first, dev, met = cheapest(
            RTOL_LADDER, lambda r: scipy_sampled(model, t_end, method, r)(), lambda o: o["q"],
            q_sref, tol, f"{kind} sampled solve_ivp {method} rtol", ladder_log)
        wall, out = timed(scipy_sampled(model, t_end, method, rtol), slow, first)
        rows.append(Row(kind, grp, "SciPy solve_ivp per period", f"{method}, rtol = {sci(rtol)}",
                        slow, wall, dev, f"{out['nfev']} RHS evals", met))
    cont_vs_sampled = deviation(q_sref, q_ref)
    print(f"{kind}: sampled (1 kHz ZOH) vs continuous reference: max |dq| = "
          f"{cont_vs_sampled:.1e} m (the loops differ; each is compared with its own reference)")
    return rows


def bench_controller(kind: str, t_end: float, tol: float, repeats: int, slow: int,
                     ladder_log: List[str]) -> List[Row]:
    rows: List[Row] = []
    cfg = gripcore.presets.paper_case2(controller=kind).replace("sim.t_end", t_end)
    model = Model.from_core(cfg.to_core())
    n_log = int(round(t_end / LOG_DT))
    t_eval = np.arange(n_log + 1) * LOG_DT
    steps = lambda dt: int(round(t_end / dt))  # noqa: E731
    log(f"== {kind}: {t_end:g} s, {model.n_state} states")

    # 1. same step: NumPy RK4 against gripcore at dt = 1e-3, after checking they agree.
    dt0 = 1e-3
    g_wall, g_res = timed(grip_run(cfg, dt0), repeats)
    np_run = lambda dt: (lambda: model.run_rk4(t_end, dt, int(round(LOG_DT / dt))))  # noqa: E731
    n_wall, n_res = timed(np_run(dt0), slow)
    # The NumPy model is plain RK4: check it against gripcore's plain RK4 (switches not
    # located); gripcore's default locates the contacts and the path's end in a step.
    plain = grip_run(cfg, dt0, **{"sim.switches": "ignore"})()
    check = deviation(n_res["q"], plain.q)
    print(f"{kind}: NumPy RK4 vs gripcore plain RK4 at dt = 1e-3, max |q_numpy - q_gripcore| = "
          f"{check:.2e} m over {len(plain.t)} samples x 6 axes")
    if check > 1e-9:
        print("  WARNING: the NumPy model does not match gripcore (> 1e-9 m)")

    # The reference runs.
    log("  reference: gripcore dt = 1e-5")
    ref = grip_run(cfg, REF_DT)()
    q_ref = ref.q
    dop = solve_ivp(model.rhs, (0.0, t_eval[-1]), model.initial_state(), method="DOP853",
                    rtol=1e-12, atol=1e-14, t_eval=t_eval)
    ref_check = deviation(dop.y[:N].T, q_ref)
    print(f"{kind}: reference gripcore dt = 1e-5 vs SciPy DOP853 rtol = 1e-12: max |dq| = "
          f"{ref_check:.1e} m")
    g0_dev, n0_dev = deviation(g_res.q, q_ref), deviation(n_res["q"], q_ref)
    # Where the fixed-step error comes from: the right-hand side is smooth until the path
    # ends (v_d steps to 0 at t = T) and the first contact (the force gate steps tau).
    t_contact = float(np.min(ref.metrics["contact_time"]))
    t_smooth = min(t_contact, model.T)
    dq = np.abs(g_res.q - q_ref).max(axis=1)
    later = (f"{dq[ref.t < t_contact].max():.1e} m before the first contact "
             f"(t < {t_contact:.3f} s, past the path's end), " if t_contact > model.T else "")
    print(f"{kind}: gripcore dt = 1e-3 vs reference: max |dq| = {dq[ref.t < t_smooth].max():.1e} m "
          f"while the RHS is smooth (t < {t_smooth:.3f} s), {later}{g0_dev:.1e} m over the run")
    grp = "continuous, same step dt = 1e-3"
    rows.append(Row(kind, grp, "gripcore", "RK4, dt = 1e-3", repeats, g_wall, g0_dev,
                    f"{steps(dt0)} RK4 steps", g0_dev <= tol, baseline=True))
    rows.append(Row(kind, grp, "NumPy", "RK4, dt = 1e-3", slow, n_wall, n0_dev,
                    f"{steps(dt0)} RK4 steps", n0_dev <= tol))

    # 2. continuous loop, equal accuracy.
    grp = f"continuous, equal accuracy (<= {sci(tol)} m)"
    log("  gripcore ladder")
    dt, first, dev, met = cheapest(DT_LADDER, lambda d: grip_run(cfg, d)(), lambda r: r.q, q_ref,
                                   tol, f"{kind} gripcore dt", ladder_log)
    g_wall, g_res = timed(grip_run(cfg, dt), repeats, first)
    rows.append(Row(kind, grp, "gripcore", f"RK4, dt = {sci(dt)}", repeats, g_wall, dev,
                    f"{steps(dt)} RK4 steps", met, baseline=True))
    log(f"  NumPy RK4 at dt = {sci(dt)}")
    n_wall, n_res = timed(np_run(dt), slow)
    n_dev = deviation(n_res["q"], q_ref)
    same = deviation(n_res["q"], g_res.q)
    print(f"{kind}: NumPy RK4 vs gripcore at dt = {sci(dt)}, max |dq| = {same:.1e} m")
    rows.append(Row(kind, grp, "NumPy", f"RK4, dt = {sci(dt)}", slow, n_wall, n_dev,
                    f"{steps(dt)} RK4 steps", n_dev <= tol))
    for method in ("RK45", "LSODA"):
        log(f"  SciPy {method} ladder")
        rtol, first, dev, met = cheapest(
            RTOL_LADDER, lambda r: scipy_continuous(model, t_eval, method, r)(),
            lambda s: s.y[:N].T, q_ref, tol, f"{kind} solve_ivp {method} rtol", ladder_log)
        wall, sol = timed(scipy_continuous(model, t_eval, method, rtol), repeats, first)
        rows.append(Row(kind, grp, "SciPy solve_ivp (no events)", f"{method}, rtol = {sci(rtol)}", repeats,
                        wall, dev, f"{sol.nfev} RHS evals", met))
    for method in ("RK45", "LSODA"):
        log(f"  SciPy {method} + events ladder")
        rtol, first, dev, met = cheapest(
            RTOL_LADDER, lambda r: scipy_switched(model, t_eval, method, r)(),
            lambda o: o["q"], q_ref, tol, f"{kind} solve_ivp {method} + events rtol", ladder_log)
        wall, out = timed(scipy_switched(model, t_eval, method, rtol), repeats, first)
        rows.append(Row(kind, grp, "SciPy solve_ivp + events (restart at each switch)",
                        f"{method}, rtol = {sci(rtol)}", repeats, wall, dev,
                        f"{out['nfev']} RHS evals", met))
    if ct is None:
        log("  python-control: not installed (needs Python >= 3.10), its rows skipped")
        return rows + sampled_rows(kind, cfg, model, t_end, tol, repeats, slow, ladder_log, q_ref)
    for label, build in (("nlsys (closed loop)", pyctrl_closed),
                         ("nlsys plant + ctrl, interconnect", pyctrl_interconnect)):
        log(f"  python-control {label} ladder")
        calls = Counter()
        system = build(model, calls)
        rtol, first, dev, met = cheapest(
            RTOL_LADDER, lambda r: pyctrl_run(system, model, t_eval, r)(),
            lambda resp: resp.outputs.T, q_ref, tol, f"{kind} python-control {label} rtol",
            ladder_log)
        calls.n = 0
        wall, _ = timed(pyctrl_run(system, model, t_eval, rtol), repeats, first)
        rows.append(Row(kind, grp, f"python-control {label}", f"RK45, rtol = {sci(rtol)}",
                        repeats, wall, dev, f"{calls.n // (repeats - 1)} RHS evals"
                        if repeats > 1 else "", met))

    rows += sampled_rows(kind, cfg, model, t_end, tol, repeats, slow, ladder_log, q_ref)
    return rows


# ---------------------------------------------------------------------- output


def table(rows: List[Row], tol: float) -> str:
    head = ("| controller | loop | tool | setting | runs | wall time (s) | gripcore speed-up "
            "| max abs(q - q_ref) (m) | work |")
    out = [head, "|" + "---|" * 9]
    for r in rows:
        base = next(b for b in rows if b.controller == r.controller and b.group == r.group
                    and b.baseline)
        ratio = r.wall / base.wall
        speed = ("1 (baseline)" if r.baseline
                 else f"{ratio:.0f}x" if ratio >= 10 else f"{ratio:.2g}x")
        if r.met is False:
            dev = f"{r.dev:.1e} (> {sci(tol)})"
        else:
            dev = f"{r.dev:.1e}"
        out.append(f"| {r.controller} | {r.group} | {r.tool} | {r.setting} | {r.runs} | "
                   f"{r.wall:.3g} | {speed} | {dev} | {r.evals} |")
    return "\n".join(out)


def machine() -> str:
    import os
    import platform

    import scipy

    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as f:
            cpu = next(line.split(":", 1)[1].strip() for line in f if line.startswith("model name"))
    except (OSError, StopIteration):
        pass
    try:
        load = "load average %.2f %.2f %.2f" % os.getloadavg()
    except OSError:
        load = ""
    return (f"{cpu}, {os.cpu_count()} cores, {load}; Python {platform.python_version()}, "
            f"gripcore {getattr(gripcore, '__version__', '?')}, NumPy {np.__version__}, "
            f"SciPy {scipy.__version__}, python-control {ct.__version__ if ct else 'not installed'}")


def main(argv: Optional[Sequence[str]] = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true",
                    help="10.5 s runs (still past contact and the path's end), fewer repeats")
    ap.add_argument("--controllers", default="critic,pd", help="comma-separated: critic,pd")
    ap.add_argument("--tol", type=float, default=1e-6, help="accuracy target on q, m")
    ap.add_argument("--repeats", type=int, default=None, help="runs of the fast tools (7; quick 3)")
    ap.add_argument("--slow-repeats", type=int, default=None,
                    help="runs of the slow peers (3; quick 1)")
    args = ap.parse_args(argv)
    t_end = 10.5 if args.quick else 12.0
    repeats = args.repeats or (3 if args.quick else 7)
    slow = args.slow_repeats or (1 if args.quick else 3)
    kinds = [k.strip() for k in args.controllers.split(",") if k.strip()]
    for k in kinds:
        if k not in ("critic", "pd"):
            ap.error(f"--controllers: {k!r} is not one of critic, pd")

    warnings.simplefilter("ignore", gripcore.GripcoreWarning)  # E4: fs < fc, the paper's values
    start = time.perf_counter()
    rows: List[Row] = []
    ladder_log: List[str] = []
    for k in kinds:
        rows += bench_controller(k, t_end, args.tol, repeats, slow, ladder_log)
    print()
    print(machine())
    print(f"paper Case 2, {t_end:g} s simulated per run; accuracy target max |q - q_ref| <= "
          f"{sci(args.tol)} m on the {LOG_DT * 1e3:g} ms log grid; atol = {ATOL_SCALE:g} rtol; "
          f"fast tools {repeats} runs, slow peers {slow} (median)")
    print()
    print(table(rows, args.tol))
    print()
    print("Ladders (setting: max |q - q_ref|):")
    for line in ladder_log:
        print(f"- {line}")
    print()
    print(f"total bench time {time.perf_counter() - start:.0f} s")


if __name__ == "__main__":
    main()
