"""Shape normalisation of field values, before the core validates them.

Only shapes change here, never a rule: a number becomes a float (an integral one an int in
an ``"int"`` field), a sequence a tuple, a numpy 0-d array or scalar a Python scalar. A value
that cannot be put in shape is returned as it is, for the core to reject with the field's
name and rule.
"""

from __future__ import annotations

import decimal
import numbers
from typing import Any, Mapping

from ._schema import FieldSpec

__all__ = ["normalize", "plain"]


def _scalar(v: Any) -> Any:
    """A 0-d numpy array or numpy scalar -> the Python scalar; anything else unchanged."""
    if getattr(v, "ndim", None) == 0 and hasattr(v, "item"):
        return v.item()
    return v


def _is_number(v: Any) -> bool:
    """A real number: ``numbers.Real`` (int, float, Fraction, numpy's) or a ``Decimal``,
    which the ``numbers`` tower leaves out of ``Real``; not a bool."""
    return isinstance(v, (numbers.Real, decimal.Decimal)) and not isinstance(v, bool)


def _float(v: Any) -> Any:
    if type(v) is float:
        return v
    v = _scalar(v)
    if not _is_number(v):
        return v
    try:
        return float(v)
    except OverflowError:  # an int beyond the float range: the core names it
        return v


def _int(v: Any) -> Any:
    v = _scalar(v)
    if isinstance(v, numbers.Integral) and not isinstance(v, bool):
        return int(v)
    if isinstance(v, float) and v.is_integer():
        return int(v)
    if isinstance(v, decimal.Decimal) and v.is_finite() and v == v.to_integral_value():
        return int(v)
    return v


def _sequence(v: Any) -> tuple[Any, ...] | None:
    """``v`` as a tuple if it is a sequence of values (not a string, bytes or mapping)."""
    if isinstance(v, (str, bytes, Mapping)) or _is_number(v) or v is None:
        return None
    try:
        return tuple(v)
    except TypeError:
        return None


def _floats(items: tuple[Any, ...]) -> tuple[Any, ...]:
    if all(type(x) is float for x in items):
        return items
    return tuple(_float(x) for x in items)


def _axis(v: Any) -> Any:
    if type(v) is float:
        return v
    v = _scalar(v)
    if _is_number(v):
        return _float(v)
    items = _sequence(v)
    return v if items is None else _floats(items)


def _matrix(v: Any) -> Any:
    rows = _sequence(_scalar(v))
    if rows is None:
        return v
    out = []
    for row in rows:
        items = _sequence(row)
        out.append(row if items is None else _floats(items))
    return tuple(out)


_BY_KIND = {"float": _float, "int": _int, "axis": _axis, "matrix": _matrix}


def normalize(entry: FieldSpec | None, v: Any) -> Any:
    """``v`` put in the shape of the field ``entry`` (None: an unknown field, unchanged)."""
    if entry is None or v is None:
        return v
    fn = _BY_KIND.get(entry["kind"])
    return v if fn is None else fn(v)


def plain(v: Any) -> Any:
    """A stored value as the core reads it: tuples become lists (nested ones too)."""
    if isinstance(v, tuple):
        if any(isinstance(x, tuple) for x in v):
            return [plain(x) for x in v]
        return list(v)
    return v
