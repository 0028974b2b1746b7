"""Exceptions and warnings raised by gripcore.

* :class:`ConfigError` (a :class:`ValueError`) is defined by the native core
  ``gripcore._core`` and re-exported here, so that Python-side structure/type checks and
  the core's value checks raise the same class. Its message names the dotted field, the
  value and the rule: ``friction.sigma0 must be > 0, got -1.0``.
* :class:`SimulationDiverged` says when, on which axis and in which quantity the state
  stopped being finite, and carries the partial :class:`~gripcore.result.Result`.
* :class:`GripcoreWarning` is the category of the core's warnings (e.g. ``fs < fc``: no
  stiction peak, erratum E4).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from ._axes import axis_name
from ._core import ConfigError

if TYPE_CHECKING:  # pragma: no cover
    from .result import Result

__all__ = ["ConfigError", "GripcoreWarning", "SimulationDiverged"]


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
    """

    def __init__(
        self,
        t: float,
        axis: int,
        quantity: str,
        result: Result | None = None,
        message: str | None = None,
    ) -> None:
        self.t = float(t)
        self.axis = int(axis)
        self.quantity = str(quantity)
        self.result = result
        self.message = message or (
            f"simulation diverged at t={self.t:g} s on axis {self.axis} "
            f"({axis_name(self.axis)}): {self.quantity} is not finite"
        )
        super().__init__(self.message)

    def __reduce__(self) -> tuple[Any, ...]:
        # Keep the attributes when pickled (e.g. across processes in a sweep).
        return (type(self), (self.t, self.axis, self.quantity, self.result, self.message))
