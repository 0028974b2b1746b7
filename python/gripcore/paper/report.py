"""``report.md`` and the README's "What reproduces" section, written from the runs."""

from __future__ import annotations

import os
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping, Optional, Sequence

import numpy as np

from .._atomic import atomic_file
from ..config import Config
from ..provenance import provenance
from ..result import Result
from . import claims as _claims
from . import diagnosis, presets, search
from .jobs import Outcome
from .readings import (CASES, CONTROLLERS, DEFAULT_READING, READINGS, SENSITIVITY, VARIANTS, Reading,
                       Variant, config)
from .readings import runs as _runs

__all__ = ["Report", "closest", "readme_section", "update_readme", "write_report"]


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
        full, half = outcomes.get(f"step/{r.name}/dt"), outcomes.get(f"step/{r.name}/half")
        cfg = config("case2", "critic", r)
        lim, lim_c = diagnosis.rk4_limit(config("case2", "pd", r)), diagnosis.rk4_limit(cfg)
        if full is None or full.result is None or half is None or half.result is None:
            diff = "not run" if half is None else "diverged"
        else:
            a, b = full.result, half.result
            n = min(len(a.t), len(b.t))
            dq = float(np.max(np.abs(a.q[:n] - b.q[:n])))
            df = float(np.max(np.abs(a.force[:n] - b.force[:n])))
            diff = f"{a.t[-1]:.3g} s: max abs dq {dq * 1e9:.3g} nm, max abs d lambda {df:.2g} N"
        rows.append([r.name, f"{r.dt:g} (limit {lim:.2g})", f"{r.dt_critic:g} (limit {lim_c:.2g})", diff])
    return table(["reading", "dt PD, exact [s] (RK4 limit of the fastest pole)", "dt critic [s]",
                  "PD Case 2 at dt vs dt/2, over the first"], rows)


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


def _provenance_line(cfg: Any) -> str:
    """Where the report came from: gripcore's version, the time, and the fingerprint of
    the Case 1 critic config the runs start from (:mod:`gripcore.provenance`)."""
    p = provenance(cfg)
    return (f"Made with gripcore {p['gripcore_version']} at {p['created']}; "
            f"config sha256 {p['config_sha256']} (paper Case 1, critic: "
            "the SHA-256 of its canonical TOML, `Config.to_toml()`).")


def write_report(rep: Report, out: Path) -> str:
    cfg = presets.paper_case1("critic")
    parts = [
        "# gripcore reproduction of Jagannathan & Galan, Section IV",
        "",
        "Generated by `gripcore reproduce" + (" --quick" if rep.quick else "") + "`. Every number below "
        "was measured by this run; the verdicts follow thresholds fixed in "
        "`gripcore/paper/claims.py` before any run.",
        "",
        _provenance_line(cfg),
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
        f"Band: {_claims.BAND_PERCENT:g} % of the longest path; C1 factor over PD: {_claims.PD_FACTOR:g}; "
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
              "seconds of each part's runs (each run's wall time, summed: the parts share one pool, so "
              "their runs overlap, and on a loaded machine a run's wall time exceeds its CPU time):", "",
              table(["part", "seconds"], [[k, f"{v:.1f}"] for k, v in rep.timings.items()]), "",
              table(["runs of", "run seconds"], [[k, f"{v:.1f}"] for k, v in rep.cpu.items()]), ""]
    return "\n".join(parts) + "\n"


def readme_section(rep: Report) -> str:
    """The README's "What reproduces" section, from the report."""
    lines = [
        "## What reproduces",
        "<!-- --8<-- [start:reproduces] -->",
        "",
        "<!-- generated by `gripcore reproduce --readme README.md`: edit the generator "
        "(python/gripcore/paper/reproduce.py), not this text -->",
        "",
        "`gripcore reproduce` judges the paper's simulation claims against thresholds fixed in "
        "`python/gripcore/paper/claims.py`, each with its reason: the band is "
        f"{_claims.BAND_PERCENT:g} % of the longest path (0.97 mm); C1 asks the error after "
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
        seen: list[str] = []
        for c in rep.verdicts[r.name]:
            if c.key in ("C1", "C2", "C4", "C5") and c.measured not in seen:
                seen.append(c.measured)
        keys = {m: [c.key for c in rep.verdicts[r.name] if c.measured == m] for m in seen}
        lines.append(f"- `{r.name}`: " + "; ".join(f"{'/'.join(keys[m])}: {m}" for m in seen) + ".")
    lines += ["", f"No reading reproduces all five claims; closest: `{rep.best}`." if all(
        any(c.verdict != _claims.REPRODUCED for c in cl) for cl in rep.verdicts.values()) else
        f"Closest: `{rep.best}`.", ""]
    if rep.diag is not None:
        lines += diagnosis.summary_lines(rep.diag) + [""]
    if rep.found is not None:
        lines += search.summary_lines(rep.found) + [""]
    lines += ["The report (`report.md`) has every number, the errata rows with their runs, and the "
              "figures of the default reading and of the closest one.",
              "<!-- --8<-- [end:reproduces] -->", ""]
    return "\n".join(lines)


def update_readme(path: Path, section: str) -> None:
    text = path.read_text()
    pattern = re.compile(r"^## What reproduces\n.*?(?=^## )", re.S | re.M)
    if not pattern.search(text):
        raise SystemExit(f"{path}: no '## What reproduces' section")
    with atomic_file(path, "w") as f:
        f.write(pattern.sub(lambda _: section + "\n", text, count=1))


