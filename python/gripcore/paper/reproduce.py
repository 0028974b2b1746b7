"""``gripcore reproduce --out DIR``: the paper's two simulation cases, end to end.

Runs Case 1 (object contact, no force loop) and Case 2 (grasping, with the force loop)
with the ``critic``, ``pd`` and ``exact`` controllers, writes the analogues of the paper's
Figs. 3-9 and ``report.md``: a metrics table, the claims table of :mod:`gripcore.paper.claims`,
the as-printed variants (errata E1, E2) and a one-at-a-time sensitivity study of the
values the paper leaves open. Nothing is tuned: every run uses the presets as documented,
or the one documented change its row names.
"""

from __future__ import annotations

import argparse
import time
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np

from ..config import Config
from ..errors import SimulationDiverged
from ..plot import _pyplot
from ..result import Result
from ..simulate import simulate, simulate_many
from . import claims as _claims
from . import presets

__all__ = ["Variant", "VARIANTS", "SENSITIVITY", "main", "run_variant"]

CASES = {"case1": presets.paper_case1, "case2": presets.paper_case2}
CONTROLLERS = ("critic", "pd", "exact")


@dataclass(frozen=True)
class Variant:
    """A documented change applied to the presets: ``overrides`` to every controller,
    ``critic_overrides`` to the critic only."""

    label: str
    why: str
    overrides: Mapping[str, object] = field(default_factory=dict)
    critic_overrides: Mapping[str, object] = field(default_factory=dict)
    controllers: Sequence[str] = CONTROLLERS


BASE = Variant("gripcore defaults", "the presets as documented (reflected mass, standard LuGre)")

#: The as-printed errata (DESIGN.md section 2), as extra rows.
VARIANTS = (
    Variant(
        "E1: printed mass J_G/(gamma^2+m) = 6.1e-5 kg",
        "the loop is about 1e6 times stiffer: RK4 needs dt = 1e-6 s (PD, exact) and "
        "5e-7 s (critic, whose K/eps term is faster still)",
        {"gripper.mass_formula": "as-printed", "sim.dt": 1e-6, "sim.log_every": 1000},
        {"sim.dt": 5e-7, "sim.log_every": 2000},
    ),
    Variant(
        "E2: printed friction sign",
        "+(sigma0 - sigma1|v|/g) z in the dynamics, pushing along the motion",
        {"friction.sign": "as-printed"},
    ),
)

#: One documented change at a time of a value the paper does not give (critic only).
SENSITIVITY = (
    Variant("kappa = 0 (no leakage)", "the paper's -Gamma W term pins W near phi s^T", {}, {"controller.kappa": 0.0}),
    Variant("kappa = 0, Gamma = 1e6", "leakage off and a learning rate that moves W on the task's scale", {}, {"controller.kappa": 0.0, "controller.Gamma": 1e6}),
    Variant("Gamma = 1e4", "a faster learning rate with the paper's leakage; the leakage rate kappa Gamma = 1e4/s needs dt = 1e-4 s", {}, {"controller.Gamma": 1e4, "sim.dt": 1e-4, "sim.log_every": 100}),
    Variant("K = 0 (no robust term)", "the NN and critic alone", {}, {"controller.K": 0.0}),
    Variant("K = 2 N", "a robust gain ten times the friction bound", {}, {"controller.K": 2.0}),
    Variant("P = 0 (no critic signal)", "R = rho = 0", {}, {"controller.P": 0.0}),
    Variant("eps = 0 (printed switching law)", "v = -K s / norm(s) (E6)", {}, {"controller.eps": 0.0}),
    Variant("basis = tanh", "a saturating basis", {}, {"controller.basis": "tanh"}),
    Variant("z_source = observer", "z from a LuGre observer instead of the plant (E8)", {}, {"controller.z_source": "observer"}),
    Variant("reference = min_jerk", "a smooth path instead of the velocity step at t = 0", {"reference.kind": "min_jerk"}),
)


@dataclass
class Outcome:
    """The runs of one variant: results, and the diverged ones' messages."""

    variant: Variant
    results: dict[tuple[str, str], Result]
    diverged: dict[tuple[str, str], str]
    seconds: float


def _config(case: str, controller: str, variant: Variant) -> Config:
    cfg = CASES[case](controller=controller)
    over = dict(variant.overrides)
    if controller == "critic":
        over.update(variant.critic_overrides)
    return cfg.replace_many(over) if over else cfg


def run_variant(variant: Variant, base: Outcome | None = None, threads: int | None = None) -> Outcome:
    """Run every case and controller of a variant. Controllers the variant does not change
    are taken from ``base``."""
    start = time.perf_counter()
    todo = {}
    results: dict[tuple[str, str], Result] = {}
    for case in CASES:
        for ctrl in variant.controllers:
            cfg = _config(case, ctrl, variant)
            if base is not None and (case, ctrl) in base.results and base.results[case, ctrl].config == cfg:
                results[case, ctrl] = base.results[case, ctrl]
            else:
                todo[case, ctrl] = cfg
    diverged: dict[tuple[str, str], str] = {}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            results.update(zip(todo, simulate_many(list(todo.values()), threads=threads)))
        except SimulationDiverged:
            for key, cfg in todo.items():  # find which: run them one by one
                try:
                    results[key] = simulate(cfg)
                except SimulationDiverged as e:
                    diverged[key] = str(e)
    return Outcome(variant, results, diverged, time.perf_counter() - start)


# ---------------------------------------------------------------------------- figures

FIGURES = {
    "fig3": ("case1", "critic", "paths", "Fig. 3: paths, adaptive critic NN, Case 1"),
    "fig4": ("case1", "critic", "errors", "Fig. 4: tracking errors, adaptive critic NN, Case 1"),
    "fig5": ("case1", "pd", "paths", "Fig. 5: paths, PD, Case 1"),
    "fig6": ("case1", "pd", "errors", "Fig. 6: tracking errors, PD, Case 1"),
    "fig7": ("case2", "critic", "forces", "Fig. 7: forces, adaptive critic NN, Case 2"),
    "fig8": ("case2", "pd", "forces", "Fig. 8: forces, PD, Case 2"),
    "fig9": ("case2", "pd", "force_errors", "Fig. 9: force errors, PD, Case 2"),
}


def write_figures(outcome: Outcome, out: Path) -> list[Path]:
    plt = _pyplot()
    paths = []
    for name, (case, ctrl, kind, title) in FIGURES.items():
        fig = outcome.results[case, ctrl].plot(kind)
        fig.suptitle(title)
        path = out / f"{name}.png"
        fig.savefig(path, dpi=110)
        plt.close(fig)
        paths.append(path)
    return paths


# ---------------------------------------------------------------------------- report


def _mm(x: Any) -> str:
    return "n/a" if not np.isfinite(x) else f"{x * 1e3:.3g}"


def _s(x: Any) -> str:
    return "never" if not np.isfinite(x) else f"{x:.3g}"


def _table(header: Sequence[str], rows: Sequence[Sequence[str]]) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(lines)


def metrics_table(outcome: Outcome) -> str:
    rows = []
    for case in CASES:
        for ctrl in outcome.variant.controllers:
            if (case, ctrl) in outcome.diverged:
                rows.append([case, ctrl, "diverged: " + outcome.diverged[case, ctrl]] + [""] * 8)
                continue
            r = outcome.results[case, ctrl]
            m = r.metrics
            made = np.asarray(m["contact_made"], dtype=bool)
            ct = np.asarray(m["contact_time"])
            rows.append([
                case,
                ctrl,
                _mm(m["rms_tracking_error"]),
                _mm(_claims.approach_error(r)),
                _s(m["settling_time"]),
                f"{int(made.sum())}/6" + (f" ({ct[made].min():.2f}-{ct[made].max():.2f} s)" if made.any() else ""),
                _mm(m["max_penetration"]),
                f"{np.abs(m['final_force_error']).max():.3g}",
                f"{np.max(m['force_overshoot']):.3g}",
                f"{m['rms_nn_error']:.3g}",
                f"{r.weights_norm.max():.3g}",
            ])
    header = ["case", "controller", "rms e [mm]", "max e, approach [mm]", "settling [s]",
              "contact", "max penetration [mm]", "final force error [N]",
              "force overshoot [N]", "rms f - f_hat [N]", "max norm W"]
    return _table(header, rows)


def claims_matrix(outcomes: Sequence[Outcome]) -> str:
    rows = [[o.variant.label] + [c.verdict for c in _claims.evaluate(o.results)] for o in outcomes]
    return _table(["variant", "C1 tracking", "C2 contact, no damage", "C3 PD fails",
                   "C4 force reached", "C5 PD force zero"], rows)


def sensitivity_table(outcomes: Sequence[Outcome]) -> str:
    rows = []
    for o in outcomes:
        r1, r2 = o.results.get(("case1", "critic")), o.results.get(("case2", "critic"))
        if r1 is None or r2 is None:
            rows.append([o.variant.label, o.variant.why, "diverged"] + [""] * 4)
            continue
        err = _claims.last_second_force_error(r2) / np.maximum(r2.force_des[-1], 1e-300)
        rows.append([
            o.variant.label,
            o.variant.why,
            _mm(_claims.approach_error(r1)),
            f"{int(np.asarray(r1.metrics['contact_made']).sum())}/6",
            _mm(r1.metrics["max_penetration"]),
            f"{100 * err.max():.3g}",
            f"{r1.metrics['rms_nn_error']:.3g}",
        ])
    return _table(["change (critic)", "why", "C1: max e, approach [mm]", "C2: contact",
                   "C2: max penetration [mm]", "C4: force error, last s [% of lambda_d]",
                   "rms f - f_hat, Case 1 [N]"], rows)


def open_values_table(cfg: Config) -> str:
    c = cfg.controller
    b = "default: hbar = v (B = [I 0 0 0])" if c.B == Config().controller.B else "given"
    rows = [
        ["Gamma", f"{c.Gamma:g}", "learning rate"],
        ["P", f"{c.P}", "critic gain"],
        ["B", b, "critic design matrix"],
        ["K", f"{c.K}", "robust gain, N"],
        ["eps", f"{c.eps:g}", "robust boundary layer, m/s"],
        ["kappa", f"{c.kappa:g}", "leakage (the paper's -Gamma W)"],
        ["basis", c.basis, "phi"],
        ["z_source", c.z_source, "z in h"],
        ["lambda_d (Case 2)", f"{presets.paper_case2().force.desired}", "desired force, N"],
        ["contact points", ", ".join(f"{q * 1e3:.2f}" for q in np.broadcast_to(cfg.contact.points, 6)) + " mm", "geometry"],
        ["start", f"{cfg.reference.start}", "fingers at rest at q = 0"],
    ]
    return _table(["value", "preset", "meaning"], rows)


def _axis0(x: object) -> float:
    return float(np.broadcast_to(np.asarray(x, dtype=float), 6)[0])


def reading(base: Outcome) -> list[str]:
    """What the linear parts of the loop predict, from the configured values, beside what
    the runs measured: the reasons behind the verdicts, in numbers."""
    r = base.results
    cfg = r["case1", "critic"].config
    g, c = cfg.gripper, cfg.controller
    j_g, m, gamma = _axis0(g.J_G), _axis0(g.m), _axis0(g.gamma)
    mass = j_g / gamma**2 + m if g.mass_formula == "reflected" else j_g / (gamma**2 + m)
    kv, lam, kf, ks = _axis0(c.Kv), _axis0(c.Lambda), _axis0(c.Kf), _axis0(cfg.contact.ks)
    stiff = ks * (1 + kf) + kv * lam
    ring = np.sqrt(stiff / mass) / (2 * np.pi)
    e_exact = _claims.approach_error(r["case1", "exact"])
    nn = np.abs(r["case1", "critic"].tau_parts["nn"]).max()
    pd = np.abs(r["case1", "critic"].tau_parts["pd"]).max()
    band = _claims.band(r["case1", "critic"])
    return [
        "## Reading the results",
        "",
        f"- Mass: M = {mass:.4g} kg per axis ({g.mass_formula}). Off contact the filtered "
        f"error of a perfect model decays as exp(-Kv t / M), time constant M / Kv = "
        f"{mass / kv:.3g} s. For comparison, the exact-model oracle's approach error after "
        f"1 s is {e_exact * 1e3:.3g} mm, {'within' if e_exact <= band else 'above'} the "
        f"{band * 1e3:.3g} mm band.",
        f"- In contact with the force loop the axis is a spring of ks (1 + Kf) + Kv Lambda = "
        f"{stiff:.4g} N/m on M. It rings at {ring:.3g} Hz; under PD it is damped only by "
        f"Kv / M = {kv / mass:.3g} 1/s, so the force takes seconds to settle.",
        f"- The NN's share: in Case 1 the critic's largest NN torque is {nn:.3g} N, against "
        f"{pd:.3g} N from its PD term (kappa = {c.kappa:g}, Gamma = {c.Gamma:g}). With the "
        "leakage -kappa Gamma W, W relaxes to phi(h) s^T, which is small at the task's speeds.",
        "",
    ]


def report(base: Outcome, claims: list[_claims.Claim], variants: Sequence[Outcome],
           sensitivity: Sequence[Outcome], figures: Sequence[Path]) -> str:
    cfg = base.results["case1", "critic"].config
    seconds = base.seconds + sum(o.seconds for o in (*variants, *sensitivity))
    parts = [
        "# gripcore reproduction of Jagannathan & Galan, Section IV",
        "",
        "Generated by `gripcore reproduce`. Every number below was measured by this run; "
        "the verdicts follow thresholds fixed in `gripcore/paper/claims.py` before any run "
        "(tracking band and damage band: 2 % of the longest path; force: 5 % of lambda_d).",
        "",
        f"Case 1: object contact, force loop off. Case 2: grasping, force loop on contact. "
        f"{cfg.sim.t_end:g} s, path {cfg.reference.duration:g} s, RK4 dt = {cfg.sim.dt:g} s "
        f"(continuous mode). Total compute: {seconds:.1f} s.",
        "",
        "## Values the paper leaves open (presets)",
        "",
        open_values_table(cfg),
        "",
        "## Metrics (gripcore defaults)",
        "",
        "`max e, approach`: the largest abs(q - q_d) for t >= 1 s before the first contact.",
        "",
        metrics_table(base),
        "",
        "## Claims",
        "",
        _table(["#", "claim", "measured", "verdict"], [[c.key, c.text, c.measured, f"**{c.verdict}**"] for c in claims]),
        "",
        *reading(base),
        "## The claims under the as-printed errata and under one-at-a-time changes",
        "",
        claims_matrix([base, *variants, *sensitivity]),
        "",
    ]
    for o in variants:
        parts += [f"### {o.variant.label}", "", o.variant.why + ".", "", metrics_table(o), ""]
    parts += [
        "## Sensitivity of the critic to the values the paper does not give",
        "",
        "Each row changes one value of the critic (PD and exact unchanged); Case 1 unless noted.",
        "",
        sensitivity_table([base, *sensitivity]),
        "",
        "## Figures",
        "",
    ]
    parts += [f"- `{p.name}`: {FIGURES[p.stem][3]}" for p in figures]
    return "\n".join(parts) + "\n"


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(
        prog="gripcore reproduce",
        description="Reproduce the paper's Section IV: Case 1 and Case 2 with the critic, pd "
        "and exact controllers; write Figs. 3-9 and report.md.",
    )
    ap.add_argument("--out", default="figures", help="output directory (default: figures)")
    ap.add_argument("--quick", action="store_true",
                    help="skip the slow E1 variant (printed mass, microsecond steps)")
    ap.add_argument("--threads", type=int, default=None, help="worker threads (default: all cores)")
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)

    base = run_variant(BASE, threads=args.threads)
    claims = _claims.evaluate(base.results)
    chosen = [v for v in VARIANTS if not (args.quick and v.label.startswith("E1"))]
    variants = [run_variant(v, base, args.threads) for v in chosen]
    sensitivity = [run_variant(v, base, args.threads) for v in SENSITIVITY]
    figures = write_figures(base, out)
    text = report(base, claims, variants, sensitivity, figures)
    (out / "report.md").write_text(text)
    for c in claims:
        print(f"{c.key} {c.verdict:15s} {c.text}: {c.measured}")
    print(f"wrote {len(figures)} figures and {out / 'report.md'}")
    return 0
