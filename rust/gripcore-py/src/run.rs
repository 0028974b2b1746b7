//! Running validated parameters in the core, with no Python object in sight (so it runs
//! with the GIL released and on rayon's threads).

use gripcore::closed_loop::{ClosedLoop, Outcome};
use gripcore::control::critic::Critic;
use gripcore::control::exact::Exact;
use gripcore::control::pd::Pd;
use gripcore::control::pid::Pid;
use gripcore::control::{Controller, ControllerKind};
use gripcore::log::Log;
use gripcore::Params;

/// A finished (or stopped) run: its log and how it ended.
pub struct Run {
    pub log: Log,
    pub outcome: Outcome,
}

fn run_with<C: Controller>(
    p: &Params,
    mut log: Log,
    controller: C,
    keep_going: impl FnMut() -> bool,
) -> Run {
    let mut sim = ClosedLoop::new(p, controller);
    let outcome = sim.run(&mut log, keep_going);
    Run { log, outcome }
}

/// Run the configured controller into a log preallocated for it.
pub fn run(p: &Params, log: Log, keep_going: impl FnMut() -> bool) -> Run {
    match p.controller().kind {
        ControllerKind::Pd => run_with(p, log, Pd::new(p), keep_going),
        ControllerKind::Pid => run_with(p, log, Pid::new(p), keep_going),
        ControllerKind::Exact => run_with(p, log, Exact::new(p), keep_going),
        ControllerKind::Critic => run_with(p, log, Critic::new(p), keep_going),
    }
}
