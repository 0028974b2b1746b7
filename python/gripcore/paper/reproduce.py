"""``gripcore reproduce --out DIR``: the paper's two simulation cases, end to end.

Runs Case 1 (object contact, no force loop) and Case 2 (grasping, with the force loop)
with the ``critic``, ``pd`` and ``exact`` controllers under each reading of the mass
(:data:`READINGS`), each with the integration step its dynamics need; judges the claims
of :mod:`gripcore.paper.claims` per reading; diagnoses the critic (:mod:`.diagnosis`:
the errata E9-E11 with the runs that show them, and why the as-printed critic runs away);
searches, beyond the paper, for the smallest set of the critic's switches under which it
beats PD (:mod:`.search`); and writes Figs. 3-9 and ``report.md``. Nothing is tuned: every
run uses the presets as documented, or the one documented change its row names.

Every run goes to one thread pool (:mod:`.jobs`), longest first, with a progress bar on
stderr; the report says how long each part took.
"""

from __future__ import annotations

import argparse
import os
import re
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Mapping, Optional, Sequence

import numpy as np

from ..config import Config
from ..result import Result
from . import claims as _claims
from . import diagnosis, figures, presets, search
from .jobs import Job, Outcome, run_jobs

__all__ = ["READINGS", "Reading", "SENSITIVITY", "VARIANTS", "Variant", "main", "readme_section"]

CASES = {"case1": presets.paper_case1, "case2": presets.paper_case2}
CONTROLLERS = ("critic", "pd", "exact")
LOG_INTERVAL = 0.01
"""s: every run logs every 10 ms (``log_every`` follows from its step)."""


@dataclass(frozen=True)
class Reading:
    """A reading of the mass (3.7a) and the steps its dynamics need.

    ``dt``: the RK4 step of PD and exact; ``dt_critic``: the critic's (its robust term
    adds a rate ``K / (eps M)``); ``critic_t_end``: ``None`` for the full run, or a
    shorter one when the critic runs away (judged by :data:`claims.RUNAWAY`)."""

    name: str
    formula: str
    text: str
    dt: float
    dt_critic: float
    critic_t_end: Optional[float] = None

    def overrides(self, controller: str) -> dict[str, object]:
        dt = self.dt_critic if controller == "critic" else self.dt
        over: dict[str, object] = {"gripper.mass_formula": self.formula, "sim.dt": dt,
                                   "sim.log_every": max(1, int(round(LOG_INTERVAL / dt)))}
        if controller == "critic" and self.critic_t_end is not None:
            over["sim.t_end"] = self.critic_t_end
            over["sim.log_every"] = max(1, int(round(1e-3 / dt)))
        return over


READINGS = (
    Reading("reflected", "reflected", "M = J_G/gamma^2 + m = 70.7 kg (gripcore's default)", 1e-3, 1e-3),
    Reading("as-printed", "as-printed", "M = J_G/(gamma^2 + m) = 6.1e-5 kg, as printed (E1)", 5e-6, 5e-7,
            critic_t_end=diagnosis.SCREEN_T_END),
    Reading("unit", "unit", "M = 1 kg: the mass for which Kv = 2 sqrt(Kp) is critical damping", 1e-3, 1e-3),
)
DEFAULT_READING = "reflected"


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

#: The as-printed friction sign (E2) at the default reading (E1 is a reading).
VARIANTS = (
    Variant("E2: printed friction sign", "+(sigma0 - sigma1|v|/g) z in the dynamics, pushing along the motion",
            {"friction.sign": "as-printed"}),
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


def config(case: str, controller: str, reading: Reading, over: Mapping[str, object] = {}) -> Config:
    """The preset of ``case`` with ``controller`` under ``reading``, then ``over``."""
    cfg = CASES[case](controller=controller)
    return cfg.replace_many({**reading.overrides(controller), **over})


def reading_jobs(readings: Sequence[Reading]) -> list[Job]:
    return [Job(f"reading/{r.name}/{case}/{ctrl}", "readings", config(case, ctrl, r))
            for r in readings for case in CASES for ctrl in CONTROLLERS]


def step_check_jobs(readings: Sequence[Reading]) -> list[Job]:
    """Per reading: Case 2 PD (contact and force: the hardest) at half the step."""
    out = []
    for r in readings:
        cfg = config("case2", "pd", r)
        half = float(cfg.sim.dt) / 2
        out.append(Job(f"step/{r.name}", "step check",
                       cfg.replace_many({"sim.dt": half, "sim.log_every": 2 * int(cfg.sim.log_every)})))
    return out


def variant_jobs(variants: Sequence[Variant], part: str, reading: Reading) -> list[Job]:
    out = []
    for v in variants:
        for case in CASES:
            for ctrl in v.controllers:
                over = dict(v.overrides)
                if ctrl == "critic":
                    over.update(v.critic_overrides)
                out.append(Job(f"{part}/{v.label}/{case}/{ctrl}", part, config(case, ctrl, reading, over)))
    return out


def _runs(outcomes: Mapping[str, Outcome], prefix: str) -> tuple[dict[tuple[str, str], Result], dict[tuple[str, str], str]]:
    res, div = {}, {}
    for case in CASES:
        for ctrl in CONTROLLERS:
            o = outcomes.get(f"{prefix}/{case}/{ctrl}")
            if o is None:
                continue
            if o.result is not None:
                res[case, ctrl] = o.result
            else:
                div[case, ctrl] = o.diverged or "diverged"
    return res, div


# ---------------------------------------------------------------------------- report


def _mm(x: Any) -> str:
    return "n/a" if not np.isfinite(x) else f"{x * 1e3:.3g}"


def _s(x: Any) -> str:
    return "never" if not np.isfinite(x) else f"{x:.3g}"


def table(header: Sequence[str], rows: Sequence[Sequence[str]]) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(lines)


def metrics_table(results: Mapping[tuple[str, str], Result], diverged: Mapping[tuple[str, str], str]) -> str:
    rows = []
    for case in CASES:
        for ctrl in CONTROLLERS:
            if (case, ctrl) in diverged:
                rows.append([case, ctrl, "diverged: " + diverged[case, ctrl]] + [""] * 8)
                continue
            if (case, ctrl) not in results:
                continue
            r = results[case, ctrl]
            m = r.metrics
            made = np.asarray(m["contact_made"], dtype=bool)
            ct = np.asarray(m["contact_time"])
            ts = _claims.force_settling_time(r)
            rows.append([
                case, ctrl, f"{r.t[-1]:.3g}" + (" (runaway screen)" if r.t[-1] < _claims.HORIZON - 1e-9 else ""),
                f"{float(r.config.sim.dt):g}",
                _mm(m["rms_tracking_error"]), _mm(_claims.approach_error(r)),
                f"{int(made.sum())}/6" + (f" ({ct[made].min():.2f}-{ct[made].max():.2f} s)" if made.any() else ""),
                f"{_claims.Trajectory.from_result(r).overshoot() * 1e6:+.3g}",
                _s(np.nanmax(ts)) if np.isfinite(ts).any() or np.isinf(ts).any() else "-",
                f"{np.abs(r.tau_parts['nn']).max():.3g}",
                f"{np.abs(r.tau_parts['pd']).max():.3g}",
            ])
    return table(["case", "controller", "t_end [s]", "dt [s]", "rms e [mm]", "max e after 1 s, approach [mm]",
                  "contact", "max(q - qs) [um]", "force in 5 % from [s]", "max abs NN torque [N]",
                  "max abs PD torque [N]"], rows)


def claims_table(cl: Sequence[_claims.Claim]) -> str:
    return table(["#", "claim", "measured", "verdict"], [[c.key, c.text, c.measured, f"**{c.verdict}**"] for c in cl])


def closest(verdicts: Mapping[str, Sequence[_claims.Claim]]) -> str:
    """The reading whose verdicts come closest to the paper: most reproduced, then most
    partly; ties go to the earlier reading."""
    def score(name: str) -> tuple[int, int, int]:
        cl = verdicts[name]
        order = [r.name for r in READINGS]
        return (sum(c.verdict == _claims.REPRODUCED for c in cl),
                sum(c.verdict == _claims.PARTLY for c in cl), -order.index(name))
    return max(verdicts, key=score)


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
        ["squash, rho_leak, slope_of, bias", f"{c.squash}, {c.rho_leak:g}, {c.slope_of}, {c.bias:g}",
         "the critic's open choices, as printed (E9-E11, no bias input)"],
        ["lambda_d (Case 2)", f"{presets.paper_case2().force.desired}", "desired force, N"],
        ["contact points", ", ".join(f"{q * 1e3:.2f}" for q in np.broadcast_to(cfg.contact.points, 6)) + " mm", "geometry"],
        ["start", f"{cfg.reference.start}", "fingers at rest at q = 0"],
    ]
    return table(["value", "preset", "meaning"], rows)


def judges_table() -> str:
    rows = [[k, _claims.TEXTS[k], _claims.RULES[k]] for k in _claims.TEXTS]
    return table(["#", "claim", "judged as"], rows)


def step_table(readings: Sequence[Reading], outcomes: Mapping[str, Outcome]) -> str:
    rows = []
    for r in readings:
        full = outcomes.get(f"reading/{r.name}/case2/pd")
        half = outcomes.get(f"step/{r.name}")
        cfg = config("case2", "critic", r)
        lim, lim_c = diagnosis.rk4_limit(config("case2", "pd", r)), diagnosis.rk4_limit(cfg)
        if full is None or full.result is None or half is None or half.result is None:
            diff = "not run" if half is None else "diverged"
        else:
            a, b = full.result, half.result
            d = [abs(_claims.approach_error(a) - _claims.approach_error(b)),
                 abs(_claims.Trajectory.from_result(a).overshoot() - _claims.Trajectory.from_result(b).overshoot())]
            df = float(np.max(np.abs(a.metrics["final_force_error"] - b.metrics["final_force_error"])))
            diff = f"{max(d) * 1e9:.3g} nm; final force {df:.2g} N"
        rows.append([r.name, f"{r.dt:g} (limit {lim:.2g})", f"{r.dt_critic:g} (limit {lim_c:.2g})", diff])
    return table(["reading", "dt PD, exact [s] (RK4 limit of the fastest pole)", "dt critic [s]",
                  "PD Case 2 at dt vs dt/2: approach error, max(q - qs)"], rows)


def sensitivity_table(rows_in: Sequence[tuple[Variant, Mapping[tuple[str, str], Result]]],
                      base: Mapping[tuple[str, str], Result]) -> str:
    rows = []
    for v, runs in rows_in:
        r1, r2 = runs.get(("case1", "critic")), runs.get(("case2", "critic"))
        if r1 is None or r2 is None:
            rows.append([v.label, v.why, "diverged"] + [""] * 5)
            continue
        same = (np.array_equal(r1.q, base["case1", "critic"].q) and np.array_equal(r2.force, base["case2", "critic"].force))
        ts = _claims.force_settling_time(r2)
        rows.append([
            v.label, v.why, _mm(_claims.approach_error(r1)),
            f"{int(np.asarray(r1.metrics['contact_made']).sum())}/6",
            _mm(np.nanmax(np.maximum(*_claims.stop_excursion(r1)[1:]))) if np.asarray(r1.metrics["contact_made"]).any() else "n/a",
            _s(np.nanmax(ts)), f"{np.abs(r1.tau_parts['nn']).max():.3g}",
            "yes" if same else "no",
        ])
    return table(["change (critic)", "why", "C1: max e after 1 s [mm]", "C2: contact",
                  "C2: worst excursion after touch [mm]", "C4: force in 5 % from [s]",
                  "max abs NN torque, Case 1 [N]", "identical to the default"], rows)


@dataclass
class Report:
    """Everything the report and the README section are written from."""

    quick: bool
    verdicts: dict[str, list[_claims.Claim]]
    outcomes: dict[str, Outcome]
    readings: Sequence[Reading]
    best: str
    diag: Optional[diagnosis.Diagnosis]
    found: Optional[search.Search]
    timings: dict[str, float]
    cpu: dict[str, float]
    figures: dict[str, list[Path]]
    threads: int


def _verdict_matrix(rep: Report) -> str:
    rows = []
    for r in rep.readings:
        cl = rep.verdicts[r.name]
        rows.append([f"{r.name}: {r.text}"] + [c.verdict for c in cl])
    return table(["reading", "C1 tracking", "C2 stops, no damage", "C3 PD fails", "C4 force reached",
                  "C5 PD force zero"], rows)


def write_report(rep: Report, out: Path) -> str:
    cfg = presets.paper_case1("critic")
    parts = [
        "# gripcore reproduction of Jagannathan & Galan, Section IV",
        "",
        "Generated by `gripcore reproduce" + (" --quick" if rep.quick else "") + "`. Every number below "
        "was measured by this run; the verdicts follow thresholds fixed in "
        "`gripcore/paper/claims.py` before any run.",
        "",
        f"Case 1: object contact, force loop off. Case 2: grasping, force loop on contact. "
        f"Horizon {_claims.HORIZON:g} s, path {cfg.reference.duration:g} s, continuous RK4.",
        "",
    ]
    if rep.quick:
        parts += ["**Quick run**: the as-printed reading, its diagnosis and the search beyond the "
                  "paper were skipped (`gripcore reproduce` runs them).", ""]
    parts += [
        "## How the claims are judged",
        "",
        judges_table(),
        "",
        f"Band: {_claims.BAND_FRACTION:.0%} of the longest path; C1 factor over PD: {_claims.PD_FACTOR:g}; "
        f"force tolerance {_claims.FORCE_TOLERANCE:.0%} of lambda_d; horizon {_claims.HORIZON:g} s, force held "
        f"at least {_claims.FORCE_DWELL:g} s; a run whose error exceeds {_claims.RUNAWAY:g} m has run away "
        f"(the fingers' stroke is 50 mm) and fails every claim it enters. The reason for each is in "
        f"`claims.py`.",
        "",
        "## Verdicts per reading of the mass",
        "",
        _verdict_matrix(rep),
        "",
        f"Closest to the paper: **{rep.best}**"
        + (" (the default: its figures are the ones in this directory)" if rep.best == DEFAULT_READING
           else f"; its figures are in `{rep.best}/`, next to the default ones in this directory") + ".",
        "",
        "### Integration steps",
        "",
        step_table(rep.readings, rep.outcomes),
        "",
    ]
    for r in rep.readings:
        res, div = _runs(rep.outcomes, f"reading/{r.name}")
        parts += [f"### Reading `{r.name}`: {r.text}", "", claims_table(rep.verdicts[r.name]), "",
                  metrics_table(res, div), ""]
    if rep.diag is not None:
        parts += diagnosis.report_lines(rep.diag)
    if rep.found is not None:
        parts += search.report_lines(rep.found)
    default = _runs(rep.outcomes, f"reading/{DEFAULT_READING}")[0]
    parts += ["## The E2 variant and the values the paper leaves open (default reading)", "",
              open_values_table(cfg), ""]
    rows = []
    for v in VARIANTS:
        runs = _runs(rep.outcomes, f"variant/{v.label}")[0]
        rows.append([v.label] + [c.verdict for c in _claims.evaluate(runs)])
    parts += [table(["variant", "C1", "C2", "C3", "C4", "C5"], rows), ""]
    sens = [(v, _runs(rep.outcomes, f"sensitivity/{v.label}")[0]) for v in SENSITIVITY]
    parts += ["Each row changes one value of the critic (PD and exact unchanged).", "",
              sensitivity_table(sens, default), ""]
    parts += ["## Figures", ""]
    for where, paths in rep.figures.items():
        parts += [f"- {where}: " + ", ".join(f"`{p.relative_to(out)}`" for p in paths)]
    parts += ["", "## Time", "",
              f"{rep.threads} worker threads on {os.cpu_count()} cores. Wall time per part, and the "
              "CPU seconds of its runs (parts share one pool, so their runs overlap):", "",
              table(["part", "seconds"], [[k, f"{v:.1f}"] for k, v in rep.timings.items()]), "",
              table(["runs of", "CPU seconds"], [[k, f"{v:.1f}"] for k, v in rep.cpu.items()]), ""]
    return "\n".join(parts) + "\n"


def readme_section(rep: Report) -> str:
    """The README's "What reproduces" section, from the report."""
    lines = [
        "## What reproduces",
        "",
        "<!-- generated by `gripcore reproduce --readme README.md`: edit the generator "
        "(python/gripcore/paper/reproduce.py), not this text -->",
        "",
        "`gripcore reproduce` judges the paper's simulation claims against thresholds fixed in "
        "`python/gripcore/paper/claims.py`, each with its reason: the band is "
        f"{_claims.BAND_FRACTION:.0%} of the longest path (0.97 mm); C1 asks the error after "
        f"{_claims.CONVERGED_BY:g} s to stay in the band *and* be at most 1/{_claims.PD_FACTOR:g} of PD's; "
        "C2 asks every finger to touch and then stay within the band of its contact point; C4 asks "
        f"the force to enter {_claims.FORCE_TOLERANCE:.0%} of lambda_d and stay there for the last "
        f"{_claims.FORCE_DWELL:g} s of the {_claims.HORIZON:g} s horizon.",
        "",
        "Every reading of the mass (3.7a), each with the step its dynamics need:",
        "",
        _verdict_matrix(rep),
        "",
    ]
    for r in rep.readings:
        cl = rep.verdicts[r.name]
        lines.append(f"- `{r.name}`: " + "; ".join(f"{c.key} {c.measured}" for c in cl if c.key in ("C1", "C2", "C4")) + ".")
    lines += ["", f"No reading reproduces all five claims; closest: `{rep.best}`." if all(
        any(c.verdict != _claims.REPRODUCED for c in cl) for cl in rep.verdicts.values()) else
        f"Closest: `{rep.best}`.", ""]
    if rep.diag is not None:
        lines += diagnosis.summary_lines(rep.diag) + [""]
    if rep.found is not None:
        lines += search.summary_lines(rep.found) + [""]
    lines += ["The report (`report.md`) has every number, the errata rows with their runs, and the "
              "figures of the default reading and of the closest one.", ""]
    return "\n".join(lines)


def update_readme(path: Path, section: str) -> None:
    text = path.read_text()
    pattern = re.compile(r"^## What reproduces\n.*?(?=^## )", re.S | re.M)
    if not pattern.search(text):
        raise SystemExit(f"{path}: no '## What reproduces' section")
    path.write_text(pattern.sub(lambda _: section + "\n", text, count=1))


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(
        prog="gripcore reproduce",
        description="Reproduce the paper's Section IV under every reading of the mass: Case 1 "
        "and Case 2 with the critic, pd and exact controllers; the critic's diagnosis and a "
        "search beyond the paper; Figs. 3-9 and report.md.",
    )
    ap.add_argument("--out", default="figures", help="output directory (default: figures)")
    ap.add_argument("--quick", action="store_true",
                    help="skip the as-printed reading (microsecond steps), its diagnosis and the search")
    ap.add_argument("--threads", type=int, default=None, help="worker threads (default: all cores)")
    ap.add_argument("--no-progress", action="store_true", help="no progress bar on stderr")
    ap.add_argument("--readme", default=None, metavar="PATH",
                    help="also regenerate the 'What reproduces' section of this README")
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    readings = [r for r in READINGS if not (args.quick and r.name == "as-printed")]
    default = next(r for r in READINGS if r.name == DEFAULT_READING)
    jobs = reading_jobs(readings)
    jobs += step_check_jobs([r for r in readings if not args.quick])
    jobs += variant_jobs(VARIANTS, "variant", default)
    jobs += variant_jobs(SENSITIVITY, "sensitivity", default)
    if not args.quick:
        jobs += diagnosis.jobs()
        jobs += search.jobs(READINGS, config)
    threads = args.threads or os.cpu_count() or 1
    outcomes = run_jobs(jobs, threads=threads, progress=not args.no_progress)
    t_runs = time.perf_counter()
    cpu: dict[str, float] = {}
    for o in outcomes.values():
        cpu[o.job.part] = cpu.get(o.job.part, 0.0) + o.seconds
    verdicts = {r.name: _claims.evaluate(_runs(outcomes, f"reading/{r.name}")[0]) for r in readings}
    best = closest(verdicts)
    diag = None if args.quick else diagnosis.analyse(outcomes, {r.name: _runs(outcomes, f"reading/{r.name}")[0] for r in readings})
    found = None if args.quick else search.analyse(outcomes, READINGS,
                                                   {r.name: _runs(outcomes, f"reading/{r.name}")[0] for r in READINGS})
    t_analysis = time.perf_counter()
    figs = {"default reading (`reflected`)": figures.write(_runs(outcomes, f"reading/{DEFAULT_READING}")[0], out)}
    if best != DEFAULT_READING:
        figs[f"closest reading (`{best}`)"] = figures.write(
            _runs(outcomes, f"reading/{best}")[0], out / best, suffix=f" ({best} mass)")
    t_figs = time.perf_counter()
    timings = {"runs (one pool, all parts)": t_runs - t0, "judging and diagnosis": t_analysis - t_runs,
               "figures": t_figs - t_analysis}
    rep = Report(args.quick, verdicts, outcomes, readings, best, diag, found, timings, cpu, figs, threads)
    text = write_report(rep, out)
    timings["total"] = time.perf_counter() - t0
    text = write_report(rep, out)
    (out / "report.md").write_text(text)
    if args.readme:
        update_readme(Path(args.readme), readme_section(rep))
    for r in readings:
        print(f"[{r.name}] " + "  ".join(f"{c.key}: {c.verdict}" for c in verdicts[r.name]))
    if found is not None:
        print(search.summary_lines(found)[0])
    n = sum(len(p) for p in figs.values())
    print(f"wrote {n} figures and {out / 'report.md'} in {timings['total']:.1f} s")
    return 0
