"""Exceptions and warnings raised by gripcore.

* :class:`ConfigError` (a :class:`ValueError`) is defined by the native core
  ``gripcore._core``, which validates every config. ``ConfigError.errors`` lists every
  violation found, each a dict ``{"field", "index", "axis", "value", "rule"}``
  (``{"field": "controller.Kv", "index": 0, "axis": "x1", "value": -1.0,
  "rule": "must be >= 0"}``); the message names them (the first few, and how many more):
  ``controller.Kv[0] (x1) must be >= 0, got -1.0``.
* :class:`SimulationDiverged` says when, on which axis and in which quantity the state
  stopped being finite, and carries the partial :class:`~gripcore.result.Result`.
* :class:`GripcoreWarning` is the category of the core's warnings (e.g. ``fs < fc``: no
  stiction peak, erratum E4).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Iterable, Mapping

from ._axes import axis_name
from ._core import ConfigError

if TYPE_CHECKING:  # pragma: no cover
    from .result import Result

__all__ = ["ConfigError", "GripcoreWarning", "ResultFileError", "SimulationDiverged"]


def config_error(message: str, errors: Iterable[Mapping[str, Any]] = ()) -> ConfigError:
    """A :class:`ConfigError` with ``message`` and ``.errors`` (for the errors that Python
    finds: a file that is not TOML, an unknown preset, a path that is not 'section.field')."""
    e = ConfigError(message)
    e.errors = [dict(x) for x in errors]  # type: ignore[misc]
    return e


def in_context(e: ConfigError, where: str) -> ConfigError:
    """``e`` with ``where`` in front of its message (``"cfg.toml: ..."``), same ``.errors``."""
    return config_error(f"{where}: {e}", getattr(e, "errors", ()))


def one_error(field: str, rule: str, value: Any = None) -> list[dict[str, Any]]:
    """``.errors`` for a single violation without an index."""
    return [{"field": field, "index": None, "axis": None, "value": value, "rule": rule}]


class GripcoreWarning(UserWarning):
    """A legal but suspicious configuration or run (emitted by the core, shown once)."""


class SimulationDiverged(RuntimeError):
    """The closed loop's state stopped being finite.

    Attributes:
        t: time (s) of the first bad state.
        axis: 0-based axis index (0..5, ordered x1, y1, x2, y2, x3, y3).
        quantity: the quantity that went bad, as the core names it (``"q"``, ``"v"``,
            ``"z"``, ``"controller state"``).
        result: the partial :class:`~gripcore.result.Result`, logged up to the divergence
            (``None`` if none could be built).
        results: from :func:`~gripcore.simulate_many`, every run's Result in input order
            (the finished ones and the diverged ones), so nothing finished is lost;
            ``None`` from :func:`~gripcore.simulate`.
    """

    def __init__(
        self,
        t: float,
        axis: int,
        quantity: str,
        result: Result | None = None,
        message: str | None = None,
        results: list[Result] | None = None,
    ) -> None:
        self.t = float(t)
        self.axis = int(axis)
        self.quantity = str(quantity)
        self.result = result
        self.results = results
        self.message = message or (
            f"simulation diverged at t={self.t:g} s on axis {self.axis} "
            f"({axis_name(self.axis)}): {self.quantity} is not finite"
        )
        super().__init__(self.message)

    def __reduce__(self) -> tuple[Any, ...]:
        # Keep the attributes when pickled (e.g. across processes in a sweep).
        return (
            type(self),
            (self.t, self.axis, self.quantity, self.result, self.message, self.results),
        )


class ResultFileError(ValueError):
    """A result file that :func:`gripcore.load` cannot read back as written: damaged,
    truncated, not a gripcore file, from a newer gripcore, or holding values a
    :class:`~gripcore.result.Result` cannot have (complex or non-finite arrays, an
    invalid config). The message names the file and what is wrong.

    Attributes:
        path: the file.
        problem: what is wrong with it.
    """

    def __init__(self, path: Any, problem: str) -> None:
        self.path = str(path)
        self.problem = problem
        super().__init__(f"{self.path}: {problem}")

    def __reduce__(self) -> tuple[Any, ...]:
        return (type(self), (self.path, self.problem))
