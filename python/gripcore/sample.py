"""Distributions over config fields, for Monte Carlo studies of unknown objects.

    from gripcore.sample import Uniform, LogUniform, Normal, Choice, Fixed
    spec = {
        "contact.ks": LogUniform(100.0, 1000.0),              # one value for every axis
        "friction.fc": Uniform(0.5, 1.5, relative=True),      # +-50 % of the config's own value
        "contact.points": Normal(0.0, 1e-3, relative=False, per_axis=True, lo=-0.005, hi=0.005,
                                 offset=True),                # each axis its own draw, added
        "controller.kind": Choice(["pd", "critic"]),
    }
    sw = gripcore.sweep(cfg, sample=spec, runs=64, seed=1)

Every distribution maps a number ``u`` in ``[0, 1)`` to a value through its inverse CDF
(:meth:`Distribution.ppf`), so a pseudo-random draw and a low-discrepancy design (Latin
hypercube, Sobol: :func:`draw`) go through the same code. A distribution over a per-axis
field draws one value that holds for every axis (shared, the default) or, with
``per_axis=True``, six independent values. ``relative=True`` multiplies the config's own
value by the draw, ``offset=True`` adds the draw to it; both keep per-axis base values.

Streams (bit-reproducible): run ``k`` of a study with entropy ``seed`` draws field ``f``
from ``numpy.random.default_rng([*seed, k, crc32(f)])``, so a run's values depend only on
the seed, the run index and the field, not on the other fields of the spec nor on the
number of runs. With ``design="lhs"`` or ``"sobol"`` the whole ``(runs, dims)`` design comes
from ``scipy.stats.qmc`` seeded from ``seed`` (needs scipy).

Bad bounds are a :class:`~gripcore.errors.ConfigError` when the distribution is built;
:func:`check_spec` then checks every field's extreme values against the config's rules
(through the core), naming the field, before any run.
"""

from __future__ import annotations

import math
import zlib
from statistics import NormalDist
from typing import Any, Mapping, Sequence

import numpy as np

from ._axes import N_AXES
from .errors import ConfigError, config_error, in_context, one_error

__all__ = [
    "Choice",
    "Distribution",
    "Fixed",
    "LogUniform",
    "Normal",
    "Uniform",
    "check_spec",
    "draw",
    "parse",
    "quantiles",
    "values",
]

DESIGNS = ("random", "lhs", "sobol")

TAIL = 40.0
"""How many sd from its mean a Normal's draw can land (the inverse CDF at 1e-300 is -37)."""


def _bad(what: str, rule: str, value: Any) -> ConfigError:
    return config_error(f"{what} {rule}, got {value!r}", one_error(what, rule, value))


def _finite(name: str, what: str, v: Any) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float, np.integer, np.floating)):
        raise _bad(f"{name}.{what}", "must be a number", v)
    v = float(v)
    if not math.isfinite(v):
        raise _bad(f"{name}.{what}", "must be finite", v)
    return v


class Distribution:
    """A distribution over one config field (see the module's doc). The keywords every
    distribution takes: ``per_axis`` (six independent draws for a per-axis field),
    ``relative`` (the config's value times the draw), ``offset`` (the value plus the draw)."""

    _args: tuple[str, ...] = ()

    def _flags(self, per_axis: bool, relative: bool, offset: bool) -> None:
        for name, v in (("per_axis", per_axis), ("relative", relative), ("offset", offset)):
            if not isinstance(v, bool):
                raise _bad(f"{type(self).__name__}.{name}", "must be True or False", v)
        if relative and offset:
            raise _bad(type(self).__name__, "cannot be both relative and offset", True)
        self.per_axis, self.relative, self.offset = per_axis, relative, offset

    def _numbers(self, what: str, vals: Sequence[Any]) -> None:
        """A relative or offset draw multiplies or adds: its values must be real numbers."""
        if not (self.relative or self.offset):
            return
        for v in vals:
            if isinstance(v, bool) or not isinstance(v, (int, float, np.integer, np.floating)):
                flag = "relative" if self.relative else "offset"
                raise _bad(f"{type(self).__name__}.{what}", f"must be numbers when {flag}=True", v)

    def _key(self) -> tuple[Any, ...]:
        return (type(self).__name__, *(getattr(self, a) for a in self._args),
                self.per_axis, self.relative, self.offset)

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Distribution) and self._key() == other._key()

    def __hash__(self) -> int:
        return hash(self._key())

    def __repr__(self) -> str:
        args = [repr(getattr(self, a)) for a in self._args]
        args += [f"{k}=True" for k in ("per_axis", "relative", "offset") if getattr(self, k)]
        return f"{type(self).__name__}({', '.join(args)})"

    def ppf(self, u: np.ndarray) -> list[Any]:  # pragma: no cover - abstract
        """The values at quantiles ``u`` (each in ``[0, 1)``)."""
        raise NotImplementedError

    def support(self) -> list[Any]:
        """The extreme values a draw can take (checked against the field's rule)."""
        return self.ppf(np.array([0.0, 1.0 - 2.0**-53]))

    def apply(self, drawn: list[Any], base: Any) -> Any:
        """The field's value for drawn value(s) ``drawn`` (one, or six) on ``base``."""
        if not (self.relative or self.offset):
            return drawn[0] if len(drawn) == 1 else list(drawn)
        b = np.asarray(base, dtype=np.float64)
        d = np.asarray(drawn[0] if len(drawn) == 1 else drawn, dtype=np.float64)
        out = b * d if self.relative else b + d
        return float(out) if out.ndim == 0 else [float(x) for x in out]

    @property
    def width(self) -> int:
        """How many numbers one draw takes: six per axis, else one."""
        return N_AXES if self.per_axis else 1


class Uniform(Distribution):
    """Uniform on ``[lo, hi]``."""

    _args = ("lo", "hi")

    def __init__(self, lo: float, hi: float, *, per_axis: bool = False, relative: bool = False, offset: bool = False) -> None:
        self._flags(per_axis, relative, offset)
        lo, hi = _finite("Uniform", "lo", lo), _finite("Uniform", "hi", hi)
        if not lo < hi:
            raise _bad("Uniform.hi", f"must be > lo = {lo!r}", hi)
        if not math.isfinite(hi - lo):
            raise _bad("Uniform.hi", f"must be within the largest float of lo = {lo!r} (hi - lo finite)", hi)
        self.lo, self.hi = lo, hi

    def ppf(self, u: np.ndarray) -> list[Any]:
        return [float(x) for x in self.lo + np.asarray(u) * (self.hi - self.lo)]


class LogUniform(Distribution):
    """Log-uniform on ``[lo, hi]`` (``lo > 0``): uniform in ``log``, for stiffnesses and gains."""

    _args = ("lo", "hi")

    def __init__(self, lo: float, hi: float, *, per_axis: bool = False, relative: bool = False, offset: bool = False) -> None:
        self._flags(per_axis, relative, offset)
        lo, hi = _finite("LogUniform", "lo", lo), _finite("LogUniform", "hi", hi)
        if not lo > 0:
            raise _bad("LogUniform.lo", "must be > 0", lo)
        if not lo < hi:
            raise _bad("LogUniform.hi", f"must be > lo = {lo!r}", hi)
        self.lo, self.hi = lo, hi

    def ppf(self, u: np.ndarray) -> list[Any]:
        a, b = math.log(self.lo), math.log(self.hi)
        return [float(min(max(math.exp(a + x * (b - a)), self.lo), self.hi)) for x in np.asarray(u)]


class Normal(Distribution):
    """Normal ``N(mu, sd^2)`` truncated to ``[lo, hi]`` (default: unbounded), by inverse CDF."""

    _args = ("mu", "sd", "lo", "hi")

    def __init__(self, mu: float, sd: float, lo: float = -math.inf, hi: float = math.inf,
                 *, per_axis: bool = False, relative: bool = False, offset: bool = False) -> None:
        self._flags(per_axis, relative, offset)
        self.mu = _finite("Normal", "mu", mu)
        self.sd = _finite("Normal", "sd", sd)
        if not self.sd > 0:
            raise _bad("Normal.sd", "must be > 0", self.sd)
        if not (math.isfinite(self.mu - TAIL * self.sd) and math.isfinite(self.mu + TAIL * self.sd)):
            raise _bad("Normal.sd", f"must keep mu +- {TAIL:g} sd finite (a draw's reach)", self.sd)
        for what, v in (("lo", lo), ("hi", hi)):
            if isinstance(v, bool) or not isinstance(v, (int, float, np.integer, np.floating)) or math.isnan(v):
                raise _bad(f"Normal.{what}", "must be a number", v)
        self.lo, self.hi = float(lo), float(hi)
        if not self.lo < self.hi:
            raise _bad("Normal.hi", f"must be > lo = {self.lo!r}", self.hi)
        nd = NormalDist()
        if nd.cdf((self.hi - self.mu) / self.sd) - nd.cdf((self.lo - self.mu) / self.sd) < 1e-12:
            raise _bad("Normal.lo", "leaves no probability between lo and hi", (self.lo, self.hi))

    def ppf(self, u: np.ndarray) -> list[Any]:
        nd = NormalDist()
        a = nd.cdf((self.lo - self.mu) / self.sd)
        b = nd.cdf((self.hi - self.mu) / self.sd)
        out = []
        for x in np.asarray(u):
            p = min(max(a + float(x) * (b - a), 1e-300), 1.0 - 1e-16)
            out.append(float(min(max(self.mu + self.sd * nd.inv_cdf(p), self.lo), self.hi)))
        return out

    def support(self) -> list[Any]:
        return [v for v in (self.lo, self.hi) if math.isfinite(v)] or [self.mu]


class Choice(Distribution):
    """One of ``values``, each equally likely (numbers, words such as ``"pd"``, booleans)."""

    _args = ("values",)

    def __init__(self, values: Sequence[Any], *, per_axis: bool = False, relative: bool = False, offset: bool = False) -> None:
        self._flags(per_axis, relative, offset)
        if isinstance(values, (str, bytes)) or not isinstance(values, Sequence) or not values:
            raise _bad("Choice.values", "must be a non-empty list", values)
        self._numbers("values", values)
        self.values = tuple(values)

    def ppf(self, u: np.ndarray) -> list[Any]:
        k = len(self.values)
        return [self.values[min(int(float(x) * k), k - 1)] for x in np.asarray(u)]

    def support(self) -> list[Any]:
        return list(self.values)


class Fixed(Distribution):
    """Always ``value`` (to pin a field in a spec, or in a study's table)."""

    _args = ("value",)

    def __init__(self, value: Any, *, per_axis: bool = False, relative: bool = False, offset: bool = False) -> None:
        self._flags(per_axis, relative, offset)
        self._numbers("value", [value])
        self.value = value

    def ppf(self, u: np.ndarray) -> list[Any]:
        return [self.value for _ in np.asarray(u)]

    def support(self) -> list[Any]:
        return [self.value]


def _as_spec(spec: Mapping[str, Any]) -> dict[str, Distribution]:
    if not isinstance(spec, Mapping):
        raise TypeError(f"sample must be a dict of field -> distribution, got {type(spec).__name__}")
    out = {}
    for key, dist in spec.items():
        if not isinstance(key, str) or "." not in key:
            raise _bad("sample", "keys must be 'section.field'", key)
        if isinstance(dist, str):
            try:
                dist = parse(dist)
            except ConfigError as e:
                raise in_context(e, f"sample[{key!r}]") from None
        if not isinstance(dist, Distribution):
            dist = Fixed(dist)
        out[key] = dist
    return out


def check_spec(spec: Mapping[str, Any], base: Any) -> dict[str, Distribution]:
    """``spec`` as distributions (a string is :func:`parse`-d, any other value is
    :class:`Fixed`), each checked against ``base`` (a Config): its field must exist and its
    extreme values must pass the field's rule. Raises ConfigError naming the field."""
    out = _as_spec(spec)
    for key, dist in out.items():
        try:
            current = base.get(key)
        except ConfigError as e:
            raise in_context(e, "sample") from None
        for v in dist.support():
            value = dist.apply([v] * dist.width, current)
            try:
                base.replace(key, value)
            except ConfigError as e:
                raise in_context(e, f"sample[{key!r}] = {dist!r} can draw {value!r}") from None
    return out


def _entropy(seed: Any) -> list[int]:
    return [int(s) for s in seed] if isinstance(seed, (list, tuple)) else [int(seed)]


def _quantiles(spec: Mapping[str, Distribution], runs: int, seed: Any, design: str) -> list[dict[str, np.ndarray]]:
    if design not in DESIGNS:
        raise _bad("design", f"must be one of {', '.join(map(repr, DESIGNS))}", design)
    ent = _entropy(seed)
    if design == "random":
        return [
            {f: np.random.default_rng([*ent, k, zlib.crc32(f.encode())]).random(d.width)
             for f, d in spec.items()}
            for k in range(runs)
        ]
    try:
        from scipy.stats import qmc
    except ImportError as e:
        raise ImportError(f"design={design!r} needs scipy: pip install scipy") from e
    dims = sum(d.width for d in spec.values())
    rng = np.random.default_rng(ent)
    sampler = qmc.LatinHypercube(dims, seed=rng) if design == "lhs" else qmc.Sobol(dims, seed=rng)
    u = sampler.random(runs)
    out, j = [], 0
    for k in range(runs):
        row, j = {}, 0
        for f, d in spec.items():
            row[f] = np.minimum(u[k, j:j + d.width], 1.0 - 2.0**-53)
            j += d.width
        out.append(row)
    return out


def quantiles(
    spec: Mapping[str, Distribution], runs: int, seed: Any, design: str = "random"
) -> list[dict[str, np.ndarray]]:
    """Each run's quantiles in ``[0, 1)``, ``[{field: array of width}, ...]``: the streams
    (or the design) of the module's doc, before any distribution is applied."""
    return _quantiles(spec, runs, seed, design)


def values(spec: Mapping[str, Distribution], base: Any, u: Mapping[str, np.ndarray]) -> dict[str, Any]:
    """One run's field values from its quantiles ``u`` over ``base`` (a Config)."""
    return {f: d.apply(d.ppf(u[f]), base.get(f)) for f, d in spec.items()}


def draw(
    spec: Mapping[str, Any], base: Any, runs: int, seed: Any, design: str = "random"
) -> list[dict[str, Any]]:
    """Each run's values, ``[{field: value}, ...]`` (``runs`` dicts), drawn from ``spec``
    over ``base`` (a Config) with entropy ``seed`` (see the module's doc for the streams)."""
    spec = check_spec(spec, base)
    return [values(spec, base, u) for u in _quantiles(spec, runs, seed, design)]


_WORDS = {"uniform": Uniform, "loguniform": LogUniform, "normal": Normal}


def parse(text: str) -> Distribution:
    """A distribution from the command line's words: ``uniform:LO:HI``,
    ``loguniform:LO:HI``, ``normal:MU:SD[:LO:HI]``, ``choice:A,B,...``, ``fixed:V``; then
    any of ``:axis`` (per axis), ``:rel`` (relative), ``:add`` (offset)."""
    parts = str(text).strip().split(":")
    kind, args = parts[0].lower(), parts[1:]
    flags = {"axis": False, "rel": False, "add": False}
    while args and args[-1].lower() in flags:
        flags[args.pop().lower()] = True
    kw = {"per_axis": flags["axis"], "relative": flags["rel"], "offset": flags["add"]}
    rule = "must be uniform:LO:HI, loguniform:LO:HI, normal:MU:SD[:LO:HI], choice:A,B or fixed:V"
    if kind == "choice" and len(args) == 1:
        words = [a.strip() for a in args[0].split(",")]
        if not all(words):
            raise _bad("sample", "choice:A,B,... must name no empty value", text)
        return Choice([_word(a) for a in words], **kw)
    if kind == "fixed" and len(args) == 1:
        return Fixed(_word(args[0]), **kw)
    n_ok = {"uniform": (2,), "loguniform": (2,), "normal": (2, 4)}.get(kind, ())
    if len(args) not in n_ok:
        raise _bad("sample", rule, text)
    try:
        nums = [float(a) for a in args]
    except ValueError:
        raise _bad("sample", rule, text) from None
    return _WORDS[kind](*nums, **kw)


def _word(a: str) -> Any:
    a = a.strip()
    for conv in (int, float):
        try:
            return conv(a)
        except ValueError:
            pass
    return {"true": True, "false": False}.get(a.lower(), a)
