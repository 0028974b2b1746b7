"""gripcore.compare_tuned: the same budget and objects for every controller, held-out
scores that rerun exactly, cross-evaluated shared gains and the critic's ablations."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

import gripcore

pytest.importorskip("optuna")
pytest.importorskip("pandas")

from gripcore.tuning import OBJECTIVES, SHARED  # noqa: E402
from gripcore.tuning.compare import ABLATIONS  # noqa: E402

CFG = gripcore.presets.paper_case2("pd").replace("sim.t_end", 0.5)


@pytest.fixture(scope="module")
def cmp():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", gripcore.GripcoreWarning)
        return gripcore.compare_tuned(CFG, controllers=["pd", "critic"], trials=4, seeds=[0, 1],
                                      train=2, test=3, objective="tracking")


def test_rows_and_budget(cmp):
    df = cmp.runs
    variants = {"tuned", "paper gains", "shared gains of critic"}
    assert set(df[df.controller == "pd"].variant) == variants
    assert set(df[df.controller == "critic"].variant) == {
        "tuned", "paper gains", "shared gains of pd", *ABLATIONS}
    # Every (seed, controller, variant) is scored on the same three held-out objects.
    assert (df.groupby(["seed", "controller", "variant"]).size() == 3).all()
    assert set(cmp.params) == {(c, s) for c in ("pd", "critic") for s in (0, 1)}
    assert cmp.train[0] != cmp.train[1] and len(cmp.train[0]) == 2


def test_rows_rerun_exactly(cmp):
    df = cmp.runs.set_index(["seed", "controller", "variant", "object"])
    for key in [(1, "pd", "tuned", 2), (0, "pd", "shared gains of critic", 0),
                (1, "critic", "P = 0", 1), (0, "critic", "paper gains", 1)]:
        cfg = cmp.config(key[1], key[0], key[2], key[3])
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", gripcore.GripcoreWarning)
            res = gripcore.simulate(cfg)
        assert df.loc[key, "cost"] == OBJECTIVES["tracking"](res.metrics, cfg)
    crossed = cmp.config("pd", 0, "shared gains of critic")
    for f in SHARED:
        assert crossed.get(f) == cmp.params[("critic", 0)][f]
    assert crossed.get("controller.kind") == "pd"
    assert cmp.config("critic", 1, "Gamma = 0").get("controller.Gamma") == 0.0


def test_table_aggregates_over_seeds(cmp):
    t = cmp.table().set_index(["controller", "variant"])
    per = cmp.per_seed()
    tuned_pd = per[(per.controller == "pd") & (per.variant == "tuned")]["cost"]
    assert t.loc[("pd", "tuned"), "cost_mean"] == pytest.approx(tuned_pd.mean(), rel=1e-14)
    assert t.loc[("pd", "tuned"), "cost_sd"] == pytest.approx(tuned_pd.std(ddof=1), rel=1e-12)
    wins = t.xs("tuned", level="variant")["wins"]
    assert wins.sum() == 2  # one winner per seed
    paired = cmp.paired()
    assert list(paired["winner"]) == [
        "pd" if r.pd <= r.critic else "critic" for r in paired.itertuples()]
    md = cmp.to_markdown()
    assert md.splitlines()[0].startswith("| controller | variant |")
    assert len(md.splitlines()) == 2 + len(t)
    assert np.isfinite(t["cost_mean"]).all()


def test_bad_arguments():
    with pytest.raises(ValueError, match="test_seed"):
        gripcore.compare_tuned(CFG, seeds=[2**31 - 1])
    with pytest.raises(ValueError, match="distinct"):
        gripcore.compare_tuned(CFG, controllers=["pd", "pd"])
