"""Beyond the paper: the smallest set of changes to the critic under which it beats PD.

The changes are the critic's switches (errata E9-E11 and a bias input), each with one
alternative value fixed here before any run, with its reason (:data:`SWITCHES`). The
search and its budget, fixed in advance:

- every subset of the four switches (16, the empty one being the printed critic), in
  order of size;
- at the ``reflected`` and ``unit`` readings: the critic in Case 1 and Case 2 over the
  full horizon (60 runs beside the readings' own), PD from the readings;
- at the ``as-printed`` reading the critic needs 5e-7 s steps (about 200 CPU seconds for
  one full run), outside the budget: each subset is screened over the first
  :data:`diagnosis.SERIES_T_END` s of Case 1 (15 runs), where the printed critic has
  already run away, and a subset that survives the screen is named as such, not judged;
- "beats PD" is :func:`claims.beats_pd`: C1 reproduced (in the band and at most 1/2 of
  PD's error), and on C2 and C4 the critic reproduced and PD, judged alike, worse.

The answer is the smallest size at which some subset beats PD at some reading, with every
subset of that size that does, or the statement that none of the 16 does.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from typing import Callable, Mapping, Sequence

from ..config import Config
from ..result import Result
from . import claims as _claims
from . import diagnosis
from .jobs import Job, Outcome

__all__ = ["SWITCHES", "Search", "analyse", "jobs", "subsets"]

#: (field, alternative value, label, reason): one alternative per switch, fixed in advance.
SWITCHES = (
    ("controller.squash", "centered", "squash = centered",
     "E9: R = 0 at r = 0 while the slope stays the printed logistic's"),
    ("controller.rho_leak", 5.0, "rho_leak = 5",
     "E10: rho forgets at Lambda = 5 1/s, the rate of the error filter r = e' + Lambda e"),
    ("controller.slope_of", "r", "slope_of = r", "E11: sigma'(r), the slope (3.33) differentiates R with"),
    ("controller.bias", 1.0, "bias = 1", "a unit constant input: the identity basis has no constant term"),
)
FULL_READINGS = ("reflected", "unit")


def subsets() -> list[tuple[int, ...]]:
    """Every subset of :data:`SWITCHES` as indices, smallest first."""
    n = len(SWITCHES)
    return [c for k in range(n + 1) for c in itertools.combinations(range(n), k)]


def label(sub: Sequence[int]) -> str:
    return " + ".join(SWITCHES[i][2] for i in sub) or "as printed"


def overrides(sub: Sequence[int]) -> dict[str, object]:
    return {SWITCHES[i][0]: SWITCHES[i][1] for i in sub}


def jobs(readings: Sequence, config: Callable[..., Config]) -> list[Job]:
    out = []
    by_name = {r.name: r for r in readings}
    for sub in subsets()[1:]:
        for name in FULL_READINGS:
            for case in ("case1", "case2"):
                out.append(Job(f"search/{name}/{label(sub)}/{case}", "search",
                               config(case, "critic", by_name[name], overrides(sub))))
        out.append(Job(f"search/as-printed/{label(sub)}/screen", "search", diagnosis.screen_config(overrides(sub))))
    return out


@dataclass
class Row:
    sub: tuple[int, ...]
    reading: str
    verdicts: dict[str, str]
    beats: bool
    why: str


@dataclass
class Search:
    rows: list[Row]
    winners: list[Row]
    size: int | None
    screen: list[tuple[tuple[int, ...], str, bool]]


def analyse(outcomes: Mapping[str, Outcome], readings: Sequence,
            reading_runs: Mapping[str, Mapping[tuple[str, str], Result]]) -> Search:
    rows: list[Row] = []
    for sub in subsets():
        for name in FULL_READINGS:
            base = reading_runs.get(name, {})
            runs = {k: v for k, v in base.items() if k[1] == "pd"}
            for case in ("case1", "case2"):
                if sub:
                    o = outcomes.get(f"search/{name}/{label(sub)}/{case}")
                    if o is not None and o.result is not None:
                        runs[case, "critic"] = o.result
                elif (case, "critic") in base:
                    runs[case, "critic"] = base[case, "critic"]
            cl = {c.key: c.verdict for c in _claims.evaluate(runs)}
            beats, why = _claims.beats_pd(runs)
            rows.append(Row(sub, name, cl, beats, why))
    screen = []
    for sub in subsets():
        key = f"search/as-printed/{label(sub)}/screen" if sub else diagnosis.series_name(diagnosis.SCREEN_DT)
        o = outcomes.get(key)
        if o is None:
            continue
        text, away = diagnosis.screen_text(o)
        screen.append((sub, text, away))
    winners = [r for r in rows if r.beats]
    size = min((len(r.sub) for r in winners), default=None)
    return Search(rows, [r for r in winners if len(r.sub) == size], size, screen)


def report_lines(s: Search) -> list[str]:
    lines = [
        "## Beyond the paper: the smallest change under which the critic beats PD",
        "",
        "**Not the paper's controller.** " + (__doc__ or "").split("\n\n", 1)[1].strip(),
        "",
        "The switches and their one alternative each:",
        "",
        "| switch | alternative | why |",
        "|---|---|---|",
    ]
    lines += [f"| `{f}` | `{v}` | {why} |" for f, v, _, why in SWITCHES]
    lines += ["", summary_lines(s)[0], "",
              "| changes | reading | C1 | C2 | C3 | C4 | C5 | beats PD on C1, C2, C4 | why |",
              "|---|---|---|---|---|---|---|---|---|"]
    for r in s.rows:
        v = r.verdicts
        lines.append(f"| {label(r.sub)} | {r.reading} | {v.get('C1')} | {v.get('C2')} | {v.get('C3')} | "
                     f"{v.get('C4')} | {v.get('C5')} | {'**yes**' if r.beats else 'no'} | {r.why} |")
    lines += ["", f"The as-printed reading, screened over the first {diagnosis.SERIES_T_END:g} s of Case 1 "
              f"(dt = {diagnosis.SCREEN_DT:g} s):", "", "| changes | screen | runs away |", "|---|---|---|"]
    lines += [f"| {label(sub)} | {text} | {'yes' if away else 'no'} |" for sub, text, away in s.screen]
    survivors = [label(sub) for sub, _, away in s.screen if not away]
    lines += ["", ("Survive the screen (a full run is outside the budget, so they are not judged): "
                   + ", ".join(survivors) + ".") if survivors else
              "Every subset runs away under the as-printed mass within the screen.", ""]
    return lines


def summary_lines(s: Search) -> list[str]:
    if s.size is None:
        n = len({r.sub for r in s.rows})
        first = (f"Beyond the paper: none of the {n} subsets of the critic's four switches makes the "
                 f"critic beat PD on C1, C2 and C4 at the reflected or unit reading (search and budget "
                 f"in report.md).")
    else:
        names = "; ".join(f"{label(r.sub)} ({r.reading})" for r in s.winners)
        first = (f"Beyond the paper: the smallest change under which the critic beats PD on C1, C2 and "
                 f"C4 has {s.size} switch(es): {names} (search and budget in report.md).")
    return [first]

