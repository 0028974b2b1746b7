"""A diagnosis of the critic (3.20)-(3.29): the errata E9-E11 with the runs that show them,
and why the critic runs away under the as-printed mass (E1).

- **E1, the runaway**: the as-printed critic in Case 1 over its first
  :data:`SERIES_T_END` s at steps halved from 1e-6 s to 2.5e-7 s (:data:`SERIES_DT`): if
  the error at the end agrees across the halvings the integration has converged and the
  runaway is the equations' solution, not the step. The same screen with one change at a
  time (``K = 0``, ``Gamma = 0``, ``P = 0``, each switch) shows which term drives it.
- **E9**: the logistic ``sigma`` makes ``R = P/2`` at perfect tracking, so ``s > 0`` at
  rest and the robust term pushes away from the object: from the configured values, and
  the robust torque measured at the end of Case 1 (holding at the contact point).
- **E10**: ``rho' = -P sigma'(hbar) M^-1 Kv r`` integrates ``-r`` with no bound: ``rho``
  reconstructed from each reading's Case 1 log, with and without the leakage switch.
- **E11** and the bias input: what each switch does to the claims (from the search's
  single-switch runs).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Mapping, Optional

import numpy as np

from ..config import Config
from ..result import Result
from . import claims as _claims
from . import presets
from .jobs import Job, Outcome
from .screen import (SCREEN_DT, SCREEN_LOG, SCREEN_T_END, SEARCH_SCREEN_T_END, SERIES_DT, SERIES_T_END, STROKE,
                     screen_config, screen_text)

__all__ = ["Diagnosis", "SCREEN_T_END", "SERIES_DT", "SERIES_T_END", "analyse", "jobs", "rk4_limit"]

RK4_LIMIT = 2.785
"""RK4's stability limit on the real axis, ``|lambda dt|``."""

#: One change at a time to the as-printed critic in the screen.
CHANGES = (
    ("K = 0", {"controller.K": 0.0}, "no robust term"),
    ("Gamma = 0", {"controller.Gamma": 0.0}, "no NN learning (W stays 0)"),
    ("P = 0", {"controller.P": 0.0}, "no critic signal (R = 0)"),
    ("rho_sign = proof", {"controller.rho_sign": "proof"}, "E12: rho' with the sign (3.37) needs"),
)


def mass(cfg: Config) -> float:
    g = cfg.gripper
    j, m, gamma = (float(np.broadcast_to(np.asarray(x, float), 6)[0]) for x in (g.J_G, g.m, g.gamma))
    return {"reflected": j / gamma**2 + m, "as-printed": j / (gamma**2 + m), "unit": 1.0}[g.mass_formula]


def _axis0(x: object) -> float:
    return float(np.broadcast_to(np.asarray(x, dtype=float), 6)[0])


def rk4_limit(cfg: Config) -> float:
    """The largest stable RK4 step for the loop's fastest real pole off contact,
    ``(Kv + sigma1 [+ K/eps for the critic]) / M``, s."""
    c, f = cfg.controller, cfg.friction
    rate = _axis0(c.Kv) + _axis0(f.sigma1)
    if c.kind == "critic" and c.eps > 0:
        rate += _axis0(c.K) / c.eps
    return RK4_LIMIT * mass(cfg) / rate


def series_name(dt: float) -> str:
    return f"diag/dt/{dt:g}"


REST_T_END = {"reflected": 2.0, "unit": 2.0, "as-printed": SEARCH_SCREEN_T_END}
"""s: how long the critic is asked to hold still (E9)."""


def rest_config(reading: str, squash: str) -> Config:
    """Case 1 with a path that does not move (``reference.end = reference.start``): the
    critic is asked to hold still at perfect tracking, ``r = 0`` at ``t = 0``."""
    cfg = presets.paper_case1("critic")
    dt = SCREEN_DT if reading == "as-printed" else 1e-3
    over: dict[str, object] = {"gripper.mass_formula": reading, "sim.dt": dt, "sim.t_end": REST_T_END[reading],
                               "reference.end": cfg.reference.start, "controller.squash": squash}
    if reading == "as-printed":
        over["sim.log_every"] = max(1, int(round(SCREEN_LOG / dt)))
    return cfg.replace_many(over)


def rest_name(reading: str, squash: str) -> str:
    return f"diag/rest/{reading}/{squash}"


E12_T_END = 1.0
"""s: the as-printed critic with the proof's sign of rho' (E12), Case 1: 80 times the 12 ms
by which the printed one has run past 0.1 m (a full 12 s run costs about 40 CPU seconds)."""
E12_NAME = "diag/e12/as-printed"


def jobs() -> list[Job]:
    out = [Job(series_name(dt), "diagnosis", screen_config({}, dt)) for dt in SERIES_DT]
    out.append(Job(E12_NAME, "diagnosis", screen_config({"controller.rho_sign": "proof"}, t_end=E12_T_END)))
    out += [Job(rest_name(r, q), "diagnosis", rest_config(r, q))
            for r in REST_T_END for q in ("logistic", "centered")]
    out += [Job(f"diag/change/{name}", "diagnosis", screen_config(over)) for name, over, _ in CHANGES]
    return out


def mechanism(d: "Diagnosis") -> str:
    """What the one-change screen says drives the runaway, in words (only what it shows)."""
    away = {a: x for a, _, _, x in d.changes}
    if not away.get("as printed", False):
        return "The printed critic does not run away within the screen."
    m = mass(screen_config({}))
    needs = [a for a in ("Gamma = 0", "P = 0") if away.get(a) is False]
    keeps = [a for a in ("K = 0", "squash = centered", "rho_leak = 5", "slope_of = r", "bias = 1", "rho_sign = proof") if away.get(a)]
    text = ""
    if len(needs) == 2:
        text = (f"The runaway needs both the NN's learning and the critic signal (Gamma = 0 or P = 0 stops "
                f"it): in s = r + M^-1 sigma'(hbar) P R the critic term has a gain of up to M^-1 P / 4 = "
                f"{0.25 / m:.2g} on R against 1 on r (M = {m:.2g} kg), so the weight update (3.26), "
                f"W' = Gamma phi s^T, follows R and not the tracking error, and the NN's torque grows to "
                f"thousands of newtons")
        finals = [f for _, f, _ in d.series if f is not None]
        text += (" while the finger goes away from the object (e1 < 0)." if finals and max(finals) < 0 else ".")
    if keeps:
        text += " It goes on with " + "; ".join(keeps) + "."
    return text.strip()


@dataclass
class Diagnosis:
    series: list[tuple[float, Optional[float], str]] = field(default_factory=list)
    converged: Optional[float] = None
    changes: list[tuple[str, str, str, bool]] = field(default_factory=list)
    e9: list[list[str]] = field(default_factory=list)
    e10: list[list[str]] = field(default_factory=list)
    e11: list[list[str]] = field(default_factory=list)
    e12: Optional[tuple[str, bool]] = None


def rho_from_log(res: Result) -> np.ndarray:
    """``rho`` reconstructed from the log by forward Euler on (3.29), with the run's
    ``rho_leak``, ``hbar = B h`` and squash: ``(n, 6)``."""
    c = res.config.controller
    m = mass(res.config)
    e, ed = res.q - res.q_des, res.v - res.v_des
    lam, kv = np.broadcast_to(np.asarray(c.Lambda, float), 6), np.broadcast_to(np.asarray(c.Kv, float), 6)
    p = np.broadcast_to(np.asarray(c.P, float), 6)
    r = ed + lam * e
    if c.slope_of == "r":
        arg = r
    else:
        z = res.z if c.z_source == "true" else np.zeros_like(res.z)
        h = np.concatenate([res.v, res.v_des, ed, z], axis=1)
        arg = h @ np.asarray(c.B, float).T
    if c.squash == "tanh":
        slope = 1.0 - np.tanh(arg) ** 2
    else:
        sg = 1.0 / (1.0 + np.exp(-arg))
        slope = sg * (1.0 - sg)
    rate = -p * slope * kv * r / m * (-1.0 if c.rho_sign == "proof" else 1.0)  # E12
    rho = np.zeros_like(r)
    dt = np.diff(res.t)
    for k in range(len(dt)):
        rho[k + 1] = rho[k] + dt[k] * (rate[k] - c.rho_leak * rho[k])
    return rho


def analyse(outcomes: Mapping[str, Outcome], reading_runs: Mapping[str, Mapping[tuple[str, str], Result]]) -> Diagnosis:
    d = Diagnosis()
    finals = []
    for dt in SERIES_DT:
        o = outcomes.get(series_name(dt))
        if o is None:
            continue
        text, _ = screen_text(o)
        final = None if o.result is None else float((o.result.q - o.result.q_des)[-1, 0])
        d.series.append((dt, final, text))
        if final is not None:
            finals.append(final)
    if len(finals) >= 2:
        a = np.asarray(finals[-2:])
        d.converged = float(abs(a[0] - a[1]) / max(abs(a[1]), 1e-300))
    base = outcomes.get(series_name(SCREEN_DT))
    if base is not None:
        text, away = screen_text(base)
        d.changes.append(("as printed", "", text, away))
    for name, _, why in CHANGES:
        o = outcomes.get(f"diag/change/{name}")
        if o is not None:
            text, away = screen_text(o)
            d.changes.append((name, why, text, away))
    if E12_NAME in outcomes:
        d.e12 = screen_text(outcomes[E12_NAME])
    from . import search  # the switches' single-change screens are the search's runs

    for i, (_, _, lab, why) in enumerate(search.SWITCHES):
        o = outcomes.get(f"search/as-printed/{search.label((i,))}/screen")
        if o is not None:
            text, away = screen_text(o)
            d.changes.append((lab, why, text, away))
    # E9: at rest, r = 0, rho = 0, hbar = 0 (default B): s = sigma'(0) M^-1 P (P sigma(0)).
    for name in REST_T_END:
        lo, ce = outcomes.get(rest_name(name, "logistic")), outcomes.get(rest_name(name, "centered"))
        if lo is None or ce is None:
            continue
        cfg = rest_config(name, "logistic")
        c = cfg.controller
        m = mass(cfg)
        p, k = _axis0(c.P), _axis0(c.K)
        s = 0.25 * p * p * 0.5 / m
        push = -k * s / (np.sqrt(6) * s + c.eps)

        def held(o: Outcome) -> str:
            if o.result is None:
                return f"diverged: {o.diverged}"
            r = o.result
            e = r.q - r.q_des
            return (f"robust {r.tau_parts['robust'][0, 0] + 0.0:.3g} N at t = 0; e1({r.t[-1]:.3g} s) = "
                    f"{e[-1, 0] * 1e3 + 0.0:.3g} mm")
        d.e9.append([name, f"{m:.3g}", f"{s:.3g}", f"{push:.3g}", held(lo), held(ce)])
    for name, runs in reading_runs.items():
        res = runs.get(("case1", "critic"))
        if res is None or res.t[-1] < _claims.HORIZON - 1e-9:
            continue
        rho = rho_from_log(res)
        r = (res.v - res.v_des) + np.broadcast_to(np.asarray(res.config.controller.Lambda, float), 6) * (res.q - res.q_des)
        leak = outcomes.get(f"search/{name}/rho_leak = 5/case1")
        rho_l = "n/a" if leak is None or leak.result is None else f"{np.abs(rho_from_log(leak.result)).max():.3g}"
        d.e10.append([name, f"{float(np.mean(r[res.t < res.config.reference.duration])):.3g}",
                      f"{np.abs(rho).max():.3g}", f"{rho[-1].min():.3g} .. {rho[-1].max():.3g}", rho_l])
    from . import search as _s

    for name, runs in reading_runs.items():
        if name not in _s.FULL_READINGS:
            continue
        for i, (_, _, lab, _) in enumerate(_s.SWITCHES):
            r1 = outcomes.get(f"search/{name}/{lab}/case1")
            r2 = outcomes.get(f"search/{name}/{lab}/case2")
            if r1 is None or r2 is None or r1.result is None or r2.result is None:
                d.e11.append([name, lab, "diverged", "", "", "", ""])
                continue
            cl = {c.key: c for c in _claims.evaluate({("case1", "critic"): r1.result, ("case1", "pd"): runs["case1", "pd"],
                                                      ("case2", "critic"): r2.result, ("case2", "pd"): runs["case2", "pd"]},
                                                     {"case2": float(r2.result.t[-1])})}
            d.e11.append([name, lab, cl["C1a"].verdict, cl["C1b"].verdict, cl["C2"].verdict, cl["C4"].verdict,
                          cl["C1b"].measured])
    return d


def _table(header: list[str], rows: list[list[str]]) -> list[str]:
    return ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)] + [
        "| " + " | ".join(map(str, r)) + " |" for r in rows]


def report_lines(d: Diagnosis) -> list[str]:
    lines = ["## Errata of the critic, with the runs that show them", "",
             "| # | printed | default | switch | evidence (below) |", "|---|---|---|---|---|",
             "| E1 | (3.7a) `M = J_G / (gamma^2 + m)` = 6.1e-5 kg | reflected, 70.7 kg | `gripper.mass_formula` = "
             "`reflected` \\| `as-printed` \\| `unit` (1 kg, the critical-damping reading) | readings table; runaway series |",
             "| E9 | (3.20) `R = P sigma(r) + rho`, logistic `sigma`: `R = P/2` at `r = 0`, so `s > 0` at rest and the "
             "robust term pushes away from the object | as printed | `controller.squash` = `logistic` \\| `centered` \\| `tanh` | E9 table |",
             "| E10 | (3.29) `rho' = -P sigma'(hbar) M^-1 Kv r` integrates `-r` without bound: positive feedback while "
             "`r < 0`; the proof never bounds `R` | as printed | `controller.rho_leak` (1/s, 0 as printed) | E10 table |",
             "| E11 | (3.33) differentiates `R` with `sigma'(r)`; (3.26), (3.28), (3.29) use `sigma'(hbar)`; the proof's "
             "cancellation needs them equal, and no `B` makes `hbar = r` (`h` holds no `e`) | `sigma'(hbar)`, `B` selecting `v` | "
             "`controller.slope_of` = `hbar` \\| `r` | switch table |",
             "| E12 | (3.37) carries `R^T P sigma' [-M^-1 Kv r + ...]`; (3.38) rewrites it with the opposite sign, and "
             "(3.29) was chosen to cancel the rewritten one: the cancellation (3.37) needs is `rho' = + P sigma'(hbar) "
             "M^-1 Kv r`, so the windup of E10 is inherited from a sign slip. (3.38) also prints `sigma(hbar)` for "
             "`sigma'(hbar)` and `+ v` for `+ r` (typos) | as printed | `controller.rho_sign` = `as-printed` \\| `proof` | "
             "one-change screen; sensitivity table |",
             "| - | the identity basis `phi(h) = h` has no constant term: `f_hat = 0` whenever `h = 0` | no bias | "
             "`controller.bias` (0: none) | switch table |",
             ""]
    lines += ["### Why the as-printed critic runs away (E1)", "",
              f"Case 1, the as-printed mass, first {SERIES_T_END:g} s, the step halved:", ""]
    lines += _table(["dt [s]", "outcome"], [[f"{dt:g}", text] for dt, _, text in d.series])
    if d.converged is not None:
        verdict = ("the integration has converged: the runaway is the solution of the equations, not "
                   "the step" if d.converged < 0.01 else "the error still changes with the step")
        lines += ["", f"Between the two finest steps e1 at {SERIES_T_END:g} s changes by {d.converged:.2g} "
                  f"(relative): {verdict}."]
    lines += ["", f"One change at a time (dt = {SCREEN_DT:g} s; {SERIES_T_END:g} s, the switches over the "
              f"search's {SEARCH_SCREEN_T_END:g} s screen, the time is in each row; \"runs away\": abs(e) "
              f"> the {STROKE * 1e3:g} mm stroke):", ""]
    lines += _table(["change", "what it removes", "outcome", "runs away"],
                    [[a, b, c, "yes" if x else "**no**"] for a, b, c, x in d.changes])
    stop = [a for a, _, _, x in d.changes if not x]
    lines += ["", mechanism(d), ""]
    lines += [("Within the screen the runaway stops with: " + "; ".join(stop) + "." if stop else
                   "No single change stops the runaway.")
              + " A screen is not a verdict: an error below the stroke at its end may still grow.", ""]
    if d.e12 is not None:
        lines += [f"E12 over longer: the as-printed critic with `rho_sign = proof`, Case 1, first {E12_T_END:g} s "
                  f"(dt = {SCREEN_DT:g} s): {d.e12[0]}; " + ("it runs away." if d.e12[1] else
                  "it does not run away: the runaway of the printed critic rests on the sign of (3.29)."), ""]
    lines += ["### E9: the critic pushes at rest", "",
              "At perfect tracking at rest (`r = 0`, `rho = 0`, `hbar = 0` with the default `B`) the printed "
              "logistic gives `R = P/2` and `s = sigma'(0) M^-1 P R = P^2 / (8 M)` on every axis, so the robust "
              "term is `-K s / (norm(s) + eps)`: negative, away from the object. Measured: Case 1 with a path "
              "that does not move (`reference.end = reference.start`), so the critic starts at perfect "
              "tracking and is asked to hold still; the robust torque at t = 0 and where axis x1 has gone "
              "(negative: away from the object), as printed and with `squash = centered`.", ""]
    lines += _table(["reading", "M [kg]", "s at rest [m/s]", "robust at rest, predicted [N]",
                     "held still, logistic (printed)", "held still, centered"], d.e9)
    lines += ["", "### E10: rho winds up", "",
              "`rho` reconstructed from each reading's Case 1 log (forward Euler on (3.29) at the 10 ms log "
              "interval). A negative mean `r` (the finger lags) drives `rho` up without bound, which raises "
              "`R` and `s` and so the push of E9.", ""]
    lines += _table(["reading", "mean r on the path [m/s]", "max abs rho", "rho at the end", "max abs rho, rho_leak = 5"],
                    d.e10)
    lines += ["", "### E11 and the bias input: one switch at a time", "",
              "Each switch alone (the search's single-change runs) against the printed critic's verdicts in "
              "the readings table:", ""]
    lines += _table(["reading", "switch", "C1a", "C1b", "C2", "C4", "C1b measured"], d.e11)
    lines += [""]
    return lines


def summary_lines(d: Diagnosis) -> list[str]:
    out = []
    if d.series:
        text = ", ".join(f"{dt:g} s: e1 = {f:.4g} m" if f is not None else f"{dt:g} s: diverged" for dt, f, _ in d.series)
        out.append(f"- Under the as-printed mass the critic runs away at every step ({text} at "
                   f"{SERIES_T_END:g} s)" + (f"; the error agrees to {d.converged:.1g} over the finest halvings, so "
                                             "the runaway is the equations, not the step." if d.converged is not None
                                             and d.converged < 0.01 else "."))
    if d.changes:
        stop = [a for a, _, _, x in d.changes if not x]
        keep = [a for a, _, _, x in d.changes if x and a != "as printed"]
        why = mechanism(d)
        if why:
            out.append("- " + why)
        else:
            out.append(f"- One change at a time over the first {SERIES_T_END:g} s: " +
                       ("the runaway stops with " + "; ".join(stop) if stop else "no single change stops it") +
                       ("; it goes on with " + "; ".join(keep) if keep else "") + ".")
    if d.e12 is not None:
        out.append(f"- E12: with the sign of rho' that the proof's (3.37) needs, the as-printed critic "
                   + ("still runs away" if d.e12[1] else "no longer runs away")
                   + f" over the first {E12_T_END:g} s of Case 1 ({d.e12[0]}).")
    if d.e9:
        out.append("- E9: started at perfect tracking and asked to hold still, the printed critic pushes away "
                   "from the object (" + "; ".join(f"{row[0]}: {row[4]}" for row in d.e9) +
                   "); with `squash = centered` it stays put (" + "; ".join(f"{row[0]}: {row[5]}" for row in d.e9) + ").")
    return out
