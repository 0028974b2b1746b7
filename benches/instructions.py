#!/usr/bin/env python
"""Instruction counts of gripcore's hot paths, through the Python API as a user runs it,
with ``valgrind --tool=callgrind``: counts do not depend on the machine's load, so a
regression shows however busy the machine is, and ``--check`` fails on one.

Each case runs a child Python (this interpreter, ``PYTHONHASHSEED=0``, one BLAS thread)
under callgrind twice, a long and a short version of the same work, and reads each run's
total instruction count; the difference divided by the steps (or control periods, or
updates) between them is the cost of one, free of the interpreter's start, the imports,
the config's conversion and the result's hand-over:

- ``continuous_critic``, ``continuous_pd``: ``gripcore.simulate`` of paper Case 2
  (``gripcore.presets.paper_case2(controller=...)``, dt = 1 ms, switches located, the
  default) with ``sim.log_every = 100000``: an 11 s run minus a 1 s run, over the 10,000
  steps between them;
- ``sampled_critic``: the same with ``sim.mode = "sampled"``, ``control_rate = 1000``,
  ``substeps = 10``: per control period (10 plant RK4 substeps);
- ``controller_update_critic``: ``gripcore.Controller(cfg).update(t, q, v, force, z=z)`` of
  the Case 2 critic, the inputs the states of an 11 s run (made by a pd run, in both
  children alike), 11,000 updates minus 1,000: per update, including the controller's
  state update (forward Euler of W and rho), the argument parsing and the Python loop.

Usage::

    python benches/instructions.py              # the table (about 2 minutes on 2 cores)
    python benches/instructions.py --check      # exit 1 naming every case over its budget
    python benches/instructions.py --cases continuous_pd --jobs 1
    python benches/instructions.py --set-budgets 5   # rewrite the budgets: counts + 5 %
    python benches/instructions.py --doc docs/speed.md  # the table into the page's markers

Budgets: ``benches/instruction_budgets.toml``. gripcore must be an optimised build (a wheel or
``pip install .``); a debug build counts many times more.
"""

from __future__ import annotations

import argparse
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Dict, List, Optional, Sequence, Tuple

from readme_section import write_between

try:
    import tomllib
except ImportError:  # Python < 3.11: tomli is a dependency of gripcore there
    import tomli as tomllib

HERE = Path(__file__).resolve().parent
BUDGETS = HERE / "instruction_budgets.toml"

# A case: (what one unit is, child code with @N@ the size, long size, short size).
SIM = """
import warnings, gripcore
warnings.simplefilter("ignore", gripcore.GripcoreWarning)
cfg = gripcore.presets.paper_case2(controller={kind!r}).replace_many({changes!r})
gripcore.simulate(cfg.replace("sim.t_end", @N@ / 1000))
"""
UPDATE = """
import warnings, numpy as np, gripcore
warnings.simplefilter("ignore", gripcore.GripcoreWarning)
prep = gripcore.presets.paper_case2(controller="pd").replace_many(
    {"sim.t_end": 11.0, "sim.log_every": 1})
res = gripcore.simulate(prep)
rows = [(float(t), np.ascontiguousarray(q), np.ascontiguousarray(v), np.ascontiguousarray(f),
         np.ascontiguousarray(z)) for t, q, v, f, z in zip(res.t, res.q, res.v, res.force, res.z)]
ctl = gripcore.Controller(gripcore.presets.paper_case2(controller="critic").replace_many(
    {"sim.mode": "sampled", "sim.control_rate": 1000.0}))
update = ctl.update
for t, q, v, f, z in rows[:@N@]:
    update(t, q, v, f, z=z)
"""
QUIET = {"sim.log_every": 100000}
CASES: Dict[str, Tuple[str, str, int, int]] = {
    "continuous_critic": ("step", SIM.format(kind="critic", changes=QUIET), 11000, 1000),
    "continuous_pd": ("step", SIM.format(kind="pd", changes=QUIET), 11000, 1000),
    "sampled_critic": ("control period", SIM.format(kind="critic", changes={
        **QUIET, "sim.mode": "sampled", "sim.control_rate": 1000.0, "sim.substeps": 10}),
        11000, 1000),
    "controller_update_critic": ("update", UPDATE, 11000, 1000),
}
START, END = "<!-- --8<-- [start:instructions] -->", "<!-- --8<-- [end:instructions] -->"
TARGETS = {"continuous_critic": 11000, "continuous_pd": 4000, "sampled_critic": 26000}  # issue 15
TOTAL = re.compile(r"^(?:summary|totals):\s*(\d+)", re.M)


def count(code: str, workdir: str, tag: str) -> int:
    """Instructions of one child Python running ``code`` under callgrind."""
    out = os.path.join(workdir, f"{tag}.callgrind")
    env = dict(os.environ, PYTHONHASHSEED="0", OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1",
               MKL_NUM_THREADS="1", PYTHONDONTWRITEBYTECODE="1")
    cmd = ["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}",
           "--dump-instr=no", "--compress-strings=no", sys.executable, "-c", code]
    proc = subprocess.run(cmd, env=env, capture_output=True, text=True)
    if proc.returncode != 0:
        raise SystemExit(f"{tag}: the child failed (exit {proc.returncode}):\n{proc.stderr[-3000:]}")
    m = TOTAL.search(Path(out).read_text())
    if not m:
        raise SystemExit(f"{tag}: no total in {out}")
    return int(m.group(1))


def measure(name: str, workdir: str) -> Tuple[float, int, int]:
    unit, code, long_n, short_n = CASES[name]
    a = count(code.replace("@N@", str(long_n)), workdir, f"{name}-long")
    b = count(code.replace("@N@", str(short_n)), workdir, f"{name}-short")
    return (a - b) / (long_n - short_n), a, b


def load_budgets(path: Path) -> Dict[str, dict]:
    with open(path, "rb") as f:
        return tomllib.load(f)


def write_budgets(path: Path, counts: Dict[str, float], margin: float) -> None:
    """Rewrite the ``budget`` (and ``measured``) of the cases measured, keeping the rest
    of the file (its comments included) as it is."""
    text = path.read_text()
    for name, c in counts.items():
        budget = int(math.ceil(c * (1 + margin / 100) / 100.0) * 100)
        sec = re.compile(rf"(^\[{re.escape(name)}\]\n(?:(?!^\[).*\n)*)", re.M)
        m = sec.search(text)
        if not m:
            text += f"\n[{name}]\nbudget = {budget}\nmeasured = {round(c)}\n"
            continue
        body = m.group(1)
        body = re.sub(r"^budget = .*$", f"budget = {budget}", body, flags=re.M)
        body = re.sub(r"^measured = .*$", f"measured = {round(c)}", body, flags=re.M)
        text = text[:m.start()] + body + text[m.end():]
    path.write_text(text)


def write_doc(path: Path, section: str) -> None:
    write_between(path, START, END, section)


def doc_table(names: Sequence[str], results, budgets) -> str:
    rows = ["| case | per | instructions [target] | budget |", "|---|---|---:|---:|"]
    for name in names:
        per = results[name][0]
        target = f" [<= {TARGETS[name]:,}]" if name in TARGETS else ""
        budget = budgets.get(name, {}).get("budget")
        rows.append(f"| `{name}` | {CASES[name][0]} | {per:,.0f}{target} | "
                    f"{'-' if budget is None else f'{budget:,}'} |")
    return "\n".join(rows)


def main(argv: Optional[Sequence[str]] = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--check", action="store_true",
                    help="exit 1 when a count exceeds its budget in the budgets file")
    ap.add_argument("--cases", default=",".join(CASES), help="comma-separated: " + ", ".join(CASES))
    ap.add_argument("--jobs", type=int, default=2, help="children under valgrind at once")
    ap.add_argument("--budgets", default=str(BUDGETS), help="the budgets file (TOML)")
    ap.add_argument("--doc", "--readme", dest="doc", default=None, metavar="PATH",
                    help="write the table between the instructions markers of this file")
    ap.add_argument("--set-budgets", type=float, default=None, metavar="PERCENT",
                    help="write budget = count + PERCENT %% (rounded up to 100) into the file")
    args = ap.parse_args(argv)
    names = [c.strip() for c in args.cases.split(",") if c.strip()]
    for c in names:
        if c not in CASES:
            ap.error(f"--cases: {c!r} is not one of {', '.join(CASES)}")
    if shutil.which("valgrind") is None:
        print("instructions.py: valgrind is not installed (apt-get install valgrind)", file=sys.stderr)
        return 2
    budgets = load_budgets(Path(args.budgets))
    import gripcore  # only to say which build is counted

    start = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="gripcore-callgrind-") as wd:
        with ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
            results = dict(zip(names, pool.map(lambda n: measure(n, wd), names)))
    took = time.perf_counter() - start

    print(f"gripcore {gripcore.__version__} at {Path(gripcore.__file__).parent}; Python "
          f"{sys.version.split()[0]}; valgrind --tool=callgrind; {took:.0f} s")
    print()
    print("| case | per | instructions | budget | within |")
    print("|---|---|---:|---:|---|")
    over: List[str] = []
    for name in names:
        per, a, b = results[name]
        budget = budgets.get(name, {}).get("budget")
        ok = budget is None or per <= budget
        if not ok:
            over.append(name)
        print(f"| {name} | {CASES[name][0]} | {per:,.0f} | "
              f"{'-' if budget is None else f'{budget:,}'} | "
              f"{'no budget' if budget is None else 'yes' if ok else '**NO**'} |")
    if args.doc:
        vg = subprocess.run(["valgrind", "--version"], capture_output=True, text=True).stdout.strip()
        head = (f"Counted {time.strftime('%Y-%m-%d', time.gmtime())} with gripcore "
                f"{gripcore.__version__} and {vg} (`python benches/instructions.py --doc "
                f"docs/speed.md`; Python "
                f"{sys.version.split()[0]}; counts do not depend on the machine's load):")
        write_doc(Path(args.doc), head + "\n\n" + doc_table(names, results, budgets))
    if args.set_budgets is not None:
        write_budgets(Path(args.budgets), {n: results[n][0] for n in names}, args.set_budgets)
        print(f"\nwrote budgets (counts + {args.set_budgets:g} %) into {args.budgets}")
    if args.check and over:
        print(file=sys.stderr)
        for name in over:
            per = results[name][0]
            budget = budgets[name]["budget"]
            print(f"instructions.py --check: {name}: {per:,.0f} instructions per "
                  f"{CASES[name][0]}, over its budget of {budget:,} (+{per / budget - 1:.1%}); "
                  f"see {args.budgets}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
