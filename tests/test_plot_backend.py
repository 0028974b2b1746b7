"""Plots leave matplotlib's backend alone (issue 14): importing gripcore and plotting,
in a script, from the command line (``gripcore run --plot``) or for the paper's figures
(``gripcore reproduce``), neither selects a backend nor changes the one the user chose;
the code that only writes files draws on plain Figures (no pyplot figure is left open).
Each check runs in a fresh interpreter, without the suite's ``MPLBACKEND``."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

pytest.importorskip("matplotlib")


def _run(script: str) -> str:
    env = {k: v for k, v in os.environ.items() if k != "MPLBACKEND"}
    env.pop("DISPLAY", None)
    env.pop("WAYLAND_DISPLAY", None)
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                         env=env, timeout=300)
    assert out.returncode == 0, out.stderr
    return out.stdout.strip().splitlines()[-1]  # the script's last word (the CLI prints too)


def test_plots_leave_the_backend_to_matplotlib(tmp_path):
    script = f"""
import sys, warnings
import matplotlib
import gripcore
from matplotlib.figure import Figure
warnings.simplefilter("ignore")
res = gripcore.simulate(gripcore.presets.paper_case2("pd").replace("sim.t_end", 0.2))
for kind in gripcore.plot.KINDS:
    fig = res.plot(kind)
    assert type(fig) is Figure, type(fig)
fig.savefig({str(tmp_path / "f.png")!r})
assert "matplotlib.pyplot" not in sys.modules, "the plots imported pyplot"
get = getattr(matplotlib.rcParams, "_get_backend_or_none", None)
assert get is None or get() is None, "the plots chose a backend: " + str(get())
import matplotlib.pyplot as plt
fig = res.plot("errors")
assert plt.fignum_exists(fig.number), "with pyplot imported, plt.show() shows the figure"
print("ok")
"""
    assert _run(script) == "ok"
    assert (tmp_path / "f.png").stat().st_size > 0



# The command line's and the paper's figures, in one interpreter each: files written, the
# backend as it was.
_FILES = """
import sys, warnings
from pathlib import Path
warnings.simplefilter("ignore")
import gripcore
from gripcore.cli import main
from gripcore.paper import figures
out = Path({out!r})
assert main(["run", "paper_case2", "--controller", "pd", "--set", "sim.t_end=0.05", "-q",
             "--plot", str(out / "run.png"), "--plot-kind", "torques"]) == 0
assert main(["run", "paper_case1", "--controller", "pd", "--set", "sim.t_end=0.05", "-q",
             "--plot", str(out / "run.pdf")]) == 0
res = gripcore.simulate(gripcore.presets.paper_case1("critic").replace("sim.t_end", 0.05))
written = figures.write({{("case1", "critic"): res}}, out / "figs", names=["fig3", "fig4"])
assert [p.name for p in written] == ["fig3.png", "fig4.png"], written
for p in [out / "run.png", *written]:
    assert p.read_bytes()[:8] == b"\\x89PNG\\r\\n\\x1a\\n", p
assert (out / "run.pdf").read_bytes()[:5] == b"%PDF-"
"""


def test_cli_and_paper_figures_choose_no_backend(tmp_path):
    script = _FILES.format(out=str(tmp_path)) + """
import matplotlib
get = getattr(matplotlib.rcParams, "_get_backend_or_none", None)
assert get is None or get() is None, "a backend was chosen: " + str(get())
assert "matplotlib.pyplot" not in sys.modules, "pyplot was imported"
print("ok")
"""
    assert _run(script) == "ok"


@pytest.mark.parametrize("how", ["use", "rcParams", "pyplot"])
def test_cli_and_paper_figures_keep_the_users_backend(tmp_path, how):
    choose = {
        "use": "import matplotlib; matplotlib.use('svg')",
        "rcParams": "import matplotlib; matplotlib.rcParams['backend'] = 'pdf'",
        "pyplot": "import matplotlib; matplotlib.use('svg'); import matplotlib.pyplot as plt",
    }[how]
    script = choose + """
before = (matplotlib.get_backend(), matplotlib.rcParams["backend"])
""" + _FILES.format(out=str(tmp_path)) + """
after = (matplotlib.get_backend(), matplotlib.rcParams["backend"])
assert after == before, (before, after)
if "matplotlib.pyplot" in sys.modules:
    import matplotlib.pyplot as plt
    assert plt.get_fignums() == [], "figures left open in pyplot: " + str(plt.get_fignums())
print("ok", before[0])
"""
    want = "pdf" if how == "rcParams" else "svg"
    assert _run(script) == f"ok {want}"
