"""Type stub of the native module ``gripcore._core`` (the Rust core, via PyO3)."""

from typing import Any

__version__: str

class ConfigError(ValueError):
    """A configuration field has the wrong type or breaks a rule; the message names the
    dotted field, the value and the rule (``friction.sigma0 must be > 0, got -1.0``)."""

def simulate(cfg: dict[str, Any]) -> dict[str, Any]:
    """Run one simulation of a ``Config.to_core()`` dict.

    Returns a dict with ``"t"`` (n,), ``"q"``, ``"q_des"``, ``"v"``, ``"v_des"``, ``"z"``,
    ``"force"``, ``"force_des"``, ``"tau"``, ``"tau_pd"``, ``"tau_nn"``, ``"tau_robust"``,
    ``"tau_force"``, ``"f_true"``, ``"f_hat"`` (each (n, 6) float64), ``"weights_norm"``
    (n,), ``"metrics"`` (str -> float or (6,) array), ``"divergence"`` (``None`` or
    ``{"t": float, "axis": int, "quantity": str, "message": str}``), ``"steps"`` (int)
    and ``"warnings"`` (list of str). The GIL is released for the run; Ctrl-C raises
    ``KeyboardInterrupt``.

    Raises:
        ConfigError: invalid value or type, naming the field.
    """

def simulate_many(cfgs: list[dict[str, Any]], threads: int | None = None) -> list[dict[str, Any]]:
    """Run several simulations in parallel on ``threads`` worker threads (``None``: one
    per core), the GIL released; one output dict per input, in order, each identical to
    :func:`simulate` of the same config."""
