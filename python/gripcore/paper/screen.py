"""The screen of the as-printed critic: Case 1 under the as-printed mass at a fine step over
its first few ms, the runs the diagnosis and the search share, and the screen's verdict in
words (whether the run ran away, its error leaving the fingers' stroke)."""

from __future__ import annotations

from typing import Mapping

import numpy as np

from ..config import Config
from . import presets
from .jobs import Outcome

__all__ = ["SCREEN_DT", "SCREEN_T_END", "SEARCH_SCREEN_T_END", "SERIES_DT", "SERIES_T_END",
           "screen_config", "screen_text"]

SERIES_T_END = 0.05
"""s: the dt-halving series and the one-change screens."""
SCREEN_T_END = SERIES_T_END
"""s: the as-printed critic's runs in the readings table stop here (it has run away by then)."""
SEARCH_SCREEN_T_END = 0.025
"""s: the search's screen of each subset of switches under the as-printed mass: the printed
critic passes 0.1 m, twice the stroke, after 12 ms (the readings table), so 25 ms tell a runaway."""
SCREEN_LOG = 1e-4
"""s: the screens' log interval."""
SERIES_DT = (1e-6, 5e-7, 2.5e-7)
SCREEN_DT = 5e-7
STROKE = 0.05
"""m: the fingers' travel. In the screen a run "runs away" when its error exceeds it."""

def screen_config(over: Mapping[str, object], dt: float = SCREEN_DT, t_end: float = SERIES_T_END) -> Config:
    cfg = presets.paper_case1("critic")
    return cfg.replace_many({"gripper.mass_formula": "as-printed", "sim.dt": dt, "sim.t_end": t_end,
                             "sim.log_every": max(1, int(round(SCREEN_LOG / dt))), **over})


def screen_text(o: Outcome) -> tuple[str, bool]:
    """The screen's outcome in words, and whether it ran away (or diverged)."""
    if o.result is None:
        return f"diverged: {o.diverged}", True
    r = o.result
    e = r.q - r.q_des
    emax = float(np.abs(e).max())
    nn = float(np.abs(r.tau_parts["nn"]).max())
    return (f"e1({r.t[-1]:.3g} s) = {e[-1, 0]:.4g} m, max abs(e) {emax:.3g} m, max abs NN torque {nn:.3g} N",
            emax > STROKE)
