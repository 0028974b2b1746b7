"""Write the pictures the README and the docs show that come from the library itself:
``python tools/docs_images.py`` (needs gripcore[plot]).

* ``docs/images/quickstart_forces.png``: the README's first example,
  ``res.plot("forces")`` of paper Case 2 with the critic;
* ``docs/images/grasp.gif``: ``res.animate(...)`` of the same run.

(The reproduction's figures, ``fig4_...`` and ``fig7_...``, come from ``gripcore
reproduce``; the MuJoCo one from ``gripcore mujoco paper_case2 --plot``.)
"""

from __future__ import annotations

import warnings
from pathlib import Path

import gripcore

OUT = Path(__file__).resolve().parent.parent / "docs" / "images"


def main() -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", gripcore.GripcoreWarning)  # the paper's fs < fc
        res = gripcore.simulate(gripcore.presets.paper_case2(controller="critic"))
    res.plot("forces").savefig(OUT / "quickstart_forces.png", dpi=80)
    res.animate(OUT / "grasp.gif", frames=48, fps=12, dpi=72)
    for name in ("quickstart_forces.png", "grasp.gif"):
        print(f"wrote docs/images/{name} ({(OUT / name).stat().st_size // 1024} KiB)")


if __name__ == "__main__":
    main()
