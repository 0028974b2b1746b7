"""The reproduction's runs: every one logs its last sample (its steps are a whole number of
log intervals), every reading's step is inside RK4's stability limit of its fastest pole,
and the job runner runs each config once and reports divergence per run."""

from __future__ import annotations

import pytest

import gripcore
from gripcore.paper import diagnosis, readings, search
from gripcore.paper.jobs import Job, run_jobs

pytestmark = pytest.mark.filterwarnings("ignore::gripcore.GripcoreWarning")


def _all_jobs() -> list[Job]:
    default = readings.READINGS[0]
    return (readings.reading_jobs(readings.READINGS) + readings.step_check_jobs(readings.READINGS)
            + readings.variant_jobs(readings.SENSITIVITY, "sensitivity", default)
            + diagnosis.jobs() + search.jobs(readings.READINGS, readings.config))


@pytest.mark.parametrize("job", _all_jobs(), ids=lambda j: j.name)
def test_every_run_ends_on_a_logged_sample(job):
    steps = round(float(job.cfg.sim.t_end) / float(job.cfg.sim.dt))
    assert abs(steps * float(job.cfg.sim.dt) - float(job.cfg.sim.t_end)) < 1e-9
    assert steps % int(job.cfg.sim.log_every) == 0, (steps, job.cfg.sim.log_every)


@pytest.mark.parametrize("reading", readings.READINGS, ids=lambda r: r.name)
@pytest.mark.parametrize("controller", ["pd", "exact", "critic"])
def test_each_reading_steps_inside_the_rk4_limit(reading, controller):
    cfg = readings.config("case2", controller, reading)
    assert float(cfg.sim.dt) <= 0.75 * diagnosis.rk4_limit(cfg)


def test_the_unit_reading_is_one_kilogram():
    cfg = readings.config("case1", "pd", readings.READINGS[2])
    assert diagnosis.mass(cfg) == 1.0 and cfg.gripper.mass_formula == "unit"


def test_run_jobs_runs_identical_configs_once_and_keeps_divergence():
    cfg = gripcore.presets.paper_case1("pd").replace("sim.t_end", 0.5)
    bad = cfg.replace_many({"gripper.mass_formula": "as-printed", "sim.dt": 1e-4, "sim.t_end": 0.05})
    seen = []

    def run(c):
        seen.append(c)
        return gripcore.simulate(c)

    early = []
    out = run_jobs([Job("a", "p", cfg), Job("b", "p", cfg), Job("c", "q", bad)], threads=2, progress=False,
                   run=run, early=["a"], on_early=lambda done: early.append(sorted(done)))
    assert len(seen) == 2
    assert out["a"].result is out["b"].result and out["b"].seconds == 0.0
    assert out["c"].result is None and "diverged" in (out["c"].diverged or "").lower()
    assert early and "a" in early[0]
