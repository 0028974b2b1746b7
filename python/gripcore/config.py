"""Configuration: :class:`Config`, one frozen dataclass per TOML section.

A :class:`Config` is built from defaults (``Config()``), a nested dict
(:meth:`Config.from_dict`) or a TOML file (:meth:`Config.from_toml`); it is immutable, and
:meth:`Config.replace` returns a changed copy. Python checks the *structure and types* only
(unknown keys, a string where a number belongs, six values per axis, ``B`` being 6x24);
the native core checks the *values* (signs, ranges, enum words) and raises the same
:class:`~gripcore.errors.ConfigError`, naming the field.

Per-axis fields take a scalar (the same value on all six axes, ordered
``x1, y1, x2, y2, x3, y3``) or a sequence of six numbers, stored as a float or a tuple of
six floats. :meth:`Config.to_core` expands everything into the dict the core reads.

Default geometry (used by the presets; the paper gives neither the object's size nor the
fingers' start): a disc object of radius ``OBJECT_RADIUS`` = 30 mm centred at the origin;
three fingers at ``FINGER_ANGLES_DEG`` = 45°, 165°, 285° start ``START_RADIUS`` = 80 mm
from the centre (50 mm outside the disc) and move radially inward. In each axis's own
frame the finger approaches its contact point in the + direction, starting at ``q = 0``;
the contact point is the distance travelled along that axis, so for the finger at angle θ

    qs_x = 0.05 |cos θ|,   qs_y = 0.05 |sin θ|        (m)

giving ``DEFAULT_CONTACT_POINTS`` for ``(x1, y1, x2, y2, x3, y3)``. A point ``q`` of finger
``i`` in its own frame sits in the world at
``(START_RADIUS cos θ - sgn(cos θ) q_x, START_RADIUS sin θ - sgn(sin θ) q_y)``.
"""

from __future__ import annotations

import dataclasses
import difflib
import json
import math
import numbers
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, ClassVar, Iterable, Mapping, Optional, Tuple, Union

try:
    import tomllib
except ModuleNotFoundError:  # pragma: no cover - Python < 3.11
    import tomli as tomllib  # type: ignore[no-redef]

from ._axes import AXES, N_AXES
from .errors import ConfigError

__all__ = [
    "DEFAULT_CONTACT_POINTS",
    "FINGER_ANGLES_DEG",
    "OBJECT_RADIUS",
    "START_RADIUS",
    "AxisValue",
    "Config",
    "ContactConfig",
    "ControllerConfig",
    "DisturbanceConfig",
    "ForceConfig",
    "FrictionConfig",
    "GripperConfig",
    "NoiseConfig",
    "ObserverConfig",
    "ReferenceConfig",
    "SimConfig",
    "coerce_config",
]

# --------------------------------------------------------------------------- geometry

FINGER_ANGLES_DEG: tuple[float, float, float] = (45.0, 165.0, 285.0)
"""Angular positions of fingers 1, 2, 3 around the object, degrees."""

OBJECT_RADIUS: float = 0.03
"""Radius of the default disc object, m."""

START_RADIUS: float = 0.08
"""Distance of the fingers' start from the object's centre, m."""


def _default_contact_points() -> tuple[float, ...]:
    travel = START_RADIUS - OBJECT_RADIUS  # 0.05 m, radially inward
    points: list[float] = []
    for deg in FINGER_ANGLES_DEG:
        theta = math.radians(deg)
        points += [travel * abs(math.cos(theta)), travel * abs(math.sin(theta))]
    return tuple(points)


DEFAULT_CONTACT_POINTS: tuple[float, ...] = _default_contact_points()
"""Contact point ``qs`` per axis (x1, y1, x2, y2, x3, y3), m, for the default geometry."""

# --------------------------------------------------------------------------- field kinds

AxisValue = Union[float, Tuple[float, ...]]
"""A per-axis value: one float for all six axes, or a tuple of six floats."""

Matrix = Tuple[Tuple[float, ...], ...]

_AXIS = "axis"  # per-axis float or 6 floats
_AXIS_OPT = "axis?"  # same, or None
_FLOAT = "float"
_INT = "int"
_STR = "str"
_MATRIX_OPT = "matrix?"  # None or 6 x 24 floats
_B_SHAPE = (N_AXES, 24)


def _f(kind: str, default: Any) -> Any:
    return field(default=default, metadata={"kind": kind})


def _is_number(v: Any) -> bool:
    return isinstance(v, numbers.Real) and not isinstance(v, bool)


def _unwrap0d(v: Any) -> Any:
    # A 0-d numpy array (or numpy scalar) -> Python scalar.
    if getattr(v, "ndim", None) == 0 and hasattr(v, "item"):
        return v.item()
    return v


def _to_float(path: str, v: Any) -> float:
    """``float(v)``, with an int beyond the float range reported against its field."""
    try:
        return float(v)
    except OverflowError:
        raise ConfigError(f"{path} must be finite, got an integer beyond the float range") from None


def _as_float(path: str, v: Any) -> float:
    v = _unwrap0d(v)
    if not _is_number(v):
        raise ConfigError(f"{path} must be a number, got {v!r}")
    return _to_float(path, v)


def _as_int(path: str, v: Any) -> int:
    v = _unwrap0d(v)
    if isinstance(v, numbers.Integral) and not isinstance(v, bool):
        return int(v)
    if _is_number(v) and float(v).is_integer():
        return int(v)
    raise ConfigError(f"{path} must be an integer, got {v!r}")


def _as_str(path: str, v: Any) -> str:
    if not isinstance(v, str):
        raise ConfigError(f"{path} must be a string, got {v!r}")
    return v


def _as_axis(path: str, v: Any) -> AxisValue:
    v = _unwrap0d(v)
    if _is_number(v):
        return _to_float(path, v)
    rule = f"a number or a sequence of {N_AXES} numbers (one per axis {', '.join(AXES)})"
    if isinstance(v, (str, bytes, Mapping)) or v is None:
        raise ConfigError(f"{path} must be {rule}, got {v!r}")
    try:
        items = list(v)
    except TypeError:
        raise ConfigError(f"{path} must be {rule}, got {v!r}") from None
    if len(items) != N_AXES:
        raise ConfigError(f"{path} must be {rule}, got {len(items)} values: {v!r}")
    out = []
    for i, item in enumerate(items):
        item = _unwrap0d(item)
        if not _is_number(item):
            raise ConfigError(f"{path}[{i}] ({AXES[i]}) must be a number, got {item!r}")
        out.append(_to_float(f"{path}[{i}]", item))
    return tuple(out)


def _as_matrix(path: str, v: Any) -> Matrix:
    rows_n, cols_n = _B_SHAPE
    rule = f"a {rows_n}x{cols_n} matrix ({rows_n} rows of {cols_n} numbers)"
    if isinstance(v, (str, bytes, Mapping)) or _is_number(_unwrap0d(v)):
        raise ConfigError(f"{path} must be {rule}, got {v!r}")
    try:
        rows = list(v)
    except TypeError:
        raise ConfigError(f"{path} must be {rule}, got {v!r}") from None
    if len(rows) != rows_n:
        raise ConfigError(f"{path} must be {rule}, got {len(rows)} rows")
    out = []
    for i, row in enumerate(rows):
        if isinstance(row, (str, bytes, Mapping)) or _is_number(_unwrap0d(row)):
            raise ConfigError(f"{path}[{i}] must be a row of {cols_n} numbers, got {row!r}")
        try:
            items = list(row)
        except TypeError:
            raise ConfigError(
                f"{path}[{i}] must be a row of {cols_n} numbers, got {row!r}"
            ) from None
        if len(items) != cols_n:
            raise ConfigError(f"{path}[{i}] must be a row of {cols_n} numbers, got {len(items)}")
        out.append(tuple(_as_float(f"{path}[{i}][{j}]", x) for j, x in enumerate(items)))
    return tuple(out)


def _normalize(path: str, kind: str, v: Any) -> Any:
    if v is None and kind.endswith("?"):
        return None
    if kind in (_AXIS, _AXIS_OPT):
        return _as_axis(path, v)
    if kind == _FLOAT:
        return _as_float(path, v)
    if kind == _INT:
        return _as_int(path, v)
    if kind == _STR:
        return _as_str(path, v)
    if kind == _MATRIX_OPT:
        return _as_matrix(path, v)
    raise AssertionError(kind)  # pragma: no cover


def _expand(v: AxisValue) -> list[float]:
    return [float(v)] * N_AXES if isinstance(v, float) else [float(x) for x in v]


def _did_you_mean(key: str, candidates: Iterable[str], listing: str | None = "valid keys") -> str:
    """``"; did you mean 'x'?"`` for the closest candidate (case-insensitive); else
    ``"; <listing>: a, b, ..."`` (or ``""`` when ``listing`` is None)."""
    cands = list(candidates)
    lowered = {c.lower(): c for c in cands}
    close = difflib.get_close_matches(key.lower(), list(lowered), n=1, cutoff=0.6)
    if close:
        return f"; did you mean {lowered[close[0]]!r}?"
    return f"; {listing}: {', '.join(cands)}" if listing else ""


# --------------------------------------------------------------------------- sections


@dataclass(frozen=True)
class _Section:
    """Base of the section dataclasses: normalizes and type-checks every field."""

    _name: ClassVar[str] = ""

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            value = _normalize(f"{self._name}.{f.name}", f.metadata["kind"], getattr(self, f.name))
            object.__setattr__(self, f.name, value)

    @classmethod
    def field_names(cls) -> tuple[str, ...]:
        """The section's field names, in TOML order."""
        return tuple(f.name for f in dataclasses.fields(cls))

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> _Section:
        """Build the section from a mapping; missing fields take defaults."""
        if not isinstance(d, Mapping):
            raise ConfigError(f"[{cls._name}] must be a table of fields, got {d!r}")
        names = cls.field_names()
        for key in d:
            if key not in names:
                raise ConfigError(_unknown_field_message(cls._name, str(key)))
        return cls(**d)

    def to_dict(self) -> dict[str, Any]:
        """Plain dict of the section (tuples as lists), ``None`` fields omitted."""
        out: dict[str, Any] = {}
        for name in self.field_names():
            v = getattr(self, name)
            if v is None:
                continue
            if isinstance(v, tuple):
                v = [list(row) if isinstance(row, tuple) else row for row in v]
            out[name] = v
        return out

    def _core_dict(self) -> dict[str, Any]:
        out: dict[str, Any] = {}
        for f in dataclasses.fields(self):
            v, kind = getattr(self, f.name), f.metadata["kind"]
            if v is None:
                out[f.name] = None
            elif kind in (_AXIS, _AXIS_OPT):
                out[f.name] = _expand(v)
            elif kind == _MATRIX_OPT:
                out[f.name] = [[float(x) for x in row] for row in v]
            elif kind == _INT:
                out[f.name] = int(v)
            elif kind == _FLOAT:
                out[f.name] = float(v)
            else:
                out[f.name] = str(v)
        return out


@dataclass(frozen=True)
class GripperConfig(_Section):
    """``[gripper]``: finger dynamics (paper Section IV, (3.7a)).

    ``mass_formula``: ``"reflected"`` (``M = J_G/gamma^2 + m``) or ``"as-printed"``
    (``M = J_G/(gamma^2 + m)``, erratum E1).
    """

    _name: ClassVar[str] = "gripper"
    J_G: AxisValue = _f(_AXIS, 6.1e-6)  # kg m^2, pinion inertia
    m: AxisValue = _f(_AXIS, 0.10)  # kg, finger mass
    gamma: AxisValue = _f(_AXIS, 0.294e-3)  # m, pinion radius
    mass_formula: str = _f(_STR, "reflected")


@dataclass(frozen=True)
class FrictionConfig(_Section):
    """``[friction]``: LuGre friction (3.2, 3.3). ``model``: ``"lugre"`` | ``"none"``;
    ``sign``: ``"standard"`` | ``"as-printed"`` (erratum E2)."""

    _name: ClassVar[str] = "friction"
    model: str = _f(_STR, "lugre")
    sigma0: AxisValue = _f(_AXIS, 0.1)
    sigma1: AxisValue = _f(_AXIS, 0.2)
    fv: AxisValue = _f(_AXIS, 2.1e-3)
    fc: AxisValue = _f(_AXIS, 0.17)
    fs: AxisValue = _f(_AXIS, 0.02)
    vs: AxisValue = _f(_AXIS, 0.08)
    sign: str = _f(_STR, "standard")


@dataclass(frozen=True)
class ContactConfig(_Section):
    """``[contact]``: sensor stiffness ``ks`` (N/m) and contact points ``points`` (m)."""

    _name: ClassVar[str] = "contact"
    ks: AxisValue = _f(_AXIS, 300.0)
    points: AxisValue = _f(_AXIS, DEFAULT_CONTACT_POINTS)


@dataclass(frozen=True)
class ReferenceConfig(_Section):
    """``[reference]``: ``kind`` ``"line"`` | ``"min_jerk"`` from ``start`` to ``end``
    (``None``: ``contact.points``) in ``duration`` s, then holding ``end``."""

    _name: ClassVar[str] = "reference"
    kind: str = _f(_STR, "line")
    start: AxisValue = _f(_AXIS, 0.0)
    end: Optional[AxisValue] = _f(_AXIS_OPT, None)
    duration: float = _f(_FLOAT, 10.0)


@dataclass(frozen=True)
class ForceConfig(_Section):
    """``[force]``: desired force ``lambda_d`` per axis (N) and the force loop's ``gate``:
    ``"contact"`` (on an axis while in contact), ``"always"`` (as (3.24) is printed) or
    ``"off"`` (no force loop; paper Case 1)."""

    _name: ClassVar[str] = "force"
    desired: AxisValue = _f(_AXIS, 0.5)
    gate: str = _f(_STR, "contact")


@dataclass(frozen=True)
class ControllerConfig(_Section):
    """``[controller]``: ``kind`` ``"critic"`` | ``"pd"`` | ``"pid"`` | ``"exact"``.

    ``Kv``, ``Lambda``, ``Kf``: all controllers; ``Ki``, ``Kfi``: pid only; ``Gamma``,
    ``P``, ``B`` (``None`` = default selection matrix, else 6x24), ``K``, ``eps``,
    ``kappa``, ``basis`` (``"identity"`` | ``"tanh"`` | ``"sigmoid"``), ``z_source``
    (``"true"`` | ``"observer"`` | ``"zero"``): critic only (3.20-3.29).
    """

    _name: ClassVar[str] = "controller"
    kind: str = _f(_STR, "pd")
    Kv: AxisValue = _f(_AXIS, 20.0)
    Lambda: AxisValue = _f(_AXIS, 5.0)
    Kf: AxisValue = _f(_AXIS, 64.0)
    Ki: AxisValue = _f(_AXIS, 10.0)
    Kfi: AxisValue = _f(_AXIS, 10.0)
    Gamma: float = _f(_FLOAT, 10.0)
    P: AxisValue = _f(_AXIS, 1.0)
    B: Optional[Matrix] = _f(_MATRIX_OPT, None)
    K: AxisValue = _f(_AXIS, 0.2)
    eps: float = _f(_FLOAT, 1e-3)
    kappa: float = _f(_FLOAT, 1.0)
    basis: str = _f(_STR, "identity")
    z_source: str = _f(_STR, "true")


@dataclass(frozen=True)
class ObserverConfig(_Section):
    """``[observer]``: nominal friction of the LuGre observer (``z_source = "observer"``);
    ``None`` means the plant's value."""

    _name: ClassVar[str] = "observer"
    sigma0: Optional[AxisValue] = _f(_AXIS_OPT, None)
    fc: Optional[AxisValue] = _f(_AXIS_OPT, None)
    fs: Optional[AxisValue] = _f(_AXIS_OPT, None)
    vs: Optional[AxisValue] = _f(_AXIS_OPT, None)


@dataclass(frozen=True)
class DisturbanceConfig(_Section):
    """``[disturbance]``: ``tau_d``; ``kind`` ``"none"`` | ``"constant"`` | ``"sine"`` |
    ``"noise"``, ``amplitude`` (N), ``frequency`` (Hz)."""

    _name: ClassVar[str] = "disturbance"
    kind: str = _f(_STR, "none")
    amplitude: AxisValue = _f(_AXIS, 0.0)
    frequency: AxisValue = _f(_AXIS, 1.0)


@dataclass(frozen=True)
class NoiseConfig(_Section):
    """``[noise]``: sensor noise standard deviations (m, m/s, N)."""

    _name: ClassVar[str] = "noise"
    position: AxisValue = _f(_AXIS, 0.0)
    velocity: AxisValue = _f(_AXIS, 0.0)
    force: AxisValue = _f(_AXIS, 0.0)


@dataclass(frozen=True)
class SimConfig(_Section):
    """``[sim]``: run length ``t_end`` (s), RK4 step ``dt`` (s), ``mode``
    ``"continuous"`` | ``"sampled"``, ``control_rate`` (Hz) and plant ``substeps`` per
    control period (sampled), ``log_every`` steps, random ``seed``, and ``switches``
    (continuous mode): ``"locate"`` freezes the contact and path sides over a step and
    meets each crossing, so RK4 keeps its order across contacts and the path's end;
    ``"ignore"`` is plain fixed-step RK4, first order at a switch."""

    _name: ClassVar[str] = "sim"
    t_end: float = _f(_FLOAT, 12.0)
    dt: float = _f(_FLOAT, 1e-3)
    mode: str = _f(_STR, "continuous")
    control_rate: float = _f(_FLOAT, 1000.0)
    substeps: int = _f(_INT, 10)
    log_every: int = _f(_INT, 10)
    seed: int = _f(_INT, 0)
    switches: str = _f(_STR, "locate")


_SECTIONS: dict[str, type[_Section]] = {
    cls._name: cls
    for cls in (
        GripperConfig,
        FrictionConfig,
        ContactConfig,
        ReferenceConfig,
        ForceConfig,
        ControllerConfig,
        ObserverConfig,
        DisturbanceConfig,
        NoiseConfig,
        SimConfig,
    )
}


def _unknown_section_message(key: str) -> str:
    return f"unknown key {key!r} in config" + _did_you_mean(key, _SECTIONS, "sections are")


def _unknown_field_message(section: str, key: str) -> str:
    path = f"{section}.{key}"
    names = _SECTIONS[section].field_names()
    lowered = {n.lower(): n for n in names}
    close = difflib.get_close_matches(key.lower(), list(lowered), n=1, cutoff=0.6)
    # The exact field in the wrong section (controller.ks -> contact.ks) beats a near miss.
    elsewhere = [
        f"{s}.{key}" for s, c in _SECTIONS.items() if s != section and key in c.field_names()
    ]
    if key.lower() in lowered:
        hint = f"; did you mean '{section}.{lowered[key.lower()]}'?"
    elif elsewhere:
        hint = f"; did you mean {elsewhere[0]!r}?"
    elif close:
        hint = f"; did you mean '{section}.{lowered[close[0]]}'?"
    else:
        hint = f"; [{section}] has: {', '.join(names)}"
    return f"unknown key {path!r} in config{hint}"


# --------------------------------------------------------------------------- TOML writer


def _toml_value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        return json.dumps(v, ensure_ascii=False).replace("\x7f", "\\u007f")
    if isinstance(v, (list, tuple)):
        if any(isinstance(x, (list, tuple)) for x in v):
            rows = "".join(f"    {_toml_value(x)},\n" for x in v)
            return f"[\n{rows}]"
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    raise TypeError(f"cannot write {v!r} as TOML")  # pragma: no cover


def _dumps_toml(d: Mapping[str, Mapping[str, Any]]) -> str:
    """A TOML writer for this two-level structure (tables of scalars and arrays)."""
    chunks = []
    for section, fields_ in d.items():
        lines = [f"[{section}]"] + [f"{k} = {_toml_value(v)}" for k, v in fields_.items()]
        chunks.append("\n".join(lines) + "\n")
    return "\n".join(chunks)


# --------------------------------------------------------------------------- Config


@dataclass(frozen=True, repr=False)
class Config:
    """A complete, immutable simulation configuration: one field per TOML section.

    ``Config()`` has every documented default; sections may also be given as dicts:
    ``Config(controller={"kind": "critic"})``.
    """

    gripper: GripperConfig = field(default_factory=GripperConfig)
    friction: FrictionConfig = field(default_factory=FrictionConfig)
    contact: ContactConfig = field(default_factory=ContactConfig)
    reference: ReferenceConfig = field(default_factory=ReferenceConfig)
    force: ForceConfig = field(default_factory=ForceConfig)
    controller: ControllerConfig = field(default_factory=ControllerConfig)
    observer: ObserverConfig = field(default_factory=ObserverConfig)
    disturbance: DisturbanceConfig = field(default_factory=DisturbanceConfig)
    noise: NoiseConfig = field(default_factory=NoiseConfig)
    sim: SimConfig = field(default_factory=SimConfig)

    def __post_init__(self) -> None:
        for name, cls in _SECTIONS.items():
            value = getattr(self, name)
            if isinstance(value, cls):
                continue
            if isinstance(value, Mapping):
                object.__setattr__(self, name, cls.from_dict(value))
            else:
                raise ConfigError(
                    f"{name} must be a {cls.__name__} or a table (dict) of fields, got {value!r}"
                )

    # ----------------------------------------------------------------- construction

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> Config:
        """Build from a nested dict ``{section: {field: value}}``.

        Missing sections and fields take their defaults; an unknown key raises
        :class:`ConfigError` with a did-you-mean suggestion.
        """
        if isinstance(d, Config):
            return d
        if not isinstance(d, Mapping):
            raise ConfigError(f"config must be a table (dict) of sections, got {d!r}")
        sections: dict[str, Any] = {}
        for key, value in d.items():
            if key not in _SECTIONS:
                raise ConfigError(_unknown_section_message(str(key)))
            sec_cls = _SECTIONS[key]
            sections[key] = value if isinstance(value, sec_cls) else sec_cls.from_dict(value)
        return cls(**sections)

    @classmethod
    def from_toml(cls, path: str | os.PathLike[str]) -> Config:
        """Read a TOML file. A syntax error names the file and the line."""
        path = Path(path)
        text = path.read_text(encoding="utf-8")
        try:
            data = tomllib.loads(text)
        except tomllib.TOMLDecodeError as e:
            raise ConfigError(f"{path}: invalid TOML: {e}") from None
        try:
            return cls.from_dict(data)
        except ConfigError as e:
            raise ConfigError(f"{path}: {e}") from None

    @classmethod
    def from_toml_str(cls, text: str) -> Config:
        """Parse a TOML document given as a string."""
        try:
            data = tomllib.loads(text)
        except tomllib.TOMLDecodeError as e:
            raise ConfigError(f"invalid TOML: {e}") from None
        return cls.from_dict(data)

    # ----------------------------------------------------------------- export

    def _sections(self) -> list[tuple[str, _Section]]:
        return [(name, getattr(self, name)) for name in _SECTIONS]

    def to_dict(self) -> dict[str, dict[str, Any]]:
        """Plain nested dict (tuples as lists); ``None`` fields are omitted."""
        return {name: sec.to_dict() for name, sec in self._sections()}

    def to_toml(self, path: str | os.PathLike[str] | None = None) -> str:
        """The config as TOML text; also written to ``path`` if given.

        ``Config.from_toml`` of the output gives back an equal Config (floats are
        written with ``repr``).
        """
        d = self.to_dict()
        try:
            import tomli_w
        except ImportError:
            text = _dumps_toml(d)
        else:
            text = tomli_w.dumps(d)
        if path is not None:
            Path(path).write_text(text, encoding="utf-8")
        return text

    def to_core(self) -> dict[str, dict[str, Any]]:
        """The dict handed to the native core.

        Every section and field is present; per-axis fields are lists of 6 floats;
        ``reference.end`` ``None`` becomes ``contact.points``; ``observer`` ``None`` values
        become the plant's friction values; ``B`` is ``None`` or a 6x24 list of lists;
        ``substeps``, ``log_every``, ``seed`` are ints, enum words strings, the rest floats.
        """
        out = {name: sec._core_dict() for name, sec in self._sections()}
        if out["reference"]["end"] is None:
            out["reference"]["end"] = list(out["contact"]["points"])
        for key, value in out["observer"].items():
            if value is None:
                out["observer"][key] = list(out["friction"][key])
        return out

    # ----------------------------------------------------------------- changes

    def replace(
        self, path: str | None = None, value: Any = dataclasses.MISSING, /, **changes: Any
    ) -> Config:
        """A copy with one field changed: ``cfg.replace("controller.Kv", 30.0)``.

        Keyword form for several: ``cfg.replace(**{"controller.Kv": 30, "sim.dt": 1e-4})``.
        An unknown path raises :class:`ConfigError` with a did-you-mean suggestion.
        """
        if path is not None:
            if value is dataclasses.MISSING:
                raise TypeError("replace(path, value): value is missing")
            changes = {path: value, **changes}
        return self.replace_many(changes)

    def replace_many(self, changes: Mapping[str, Any]) -> Config:
        """A copy with several fields changed: ``{"section.field": value, ...}``."""
        updated: dict[str, dict[str, Any]] = {}
        for path, value in changes.items():
            section, _, name = str(path).partition(".")
            if section not in _SECTIONS:
                raise ConfigError(_unknown_section_message(section))
            if not name or "." in name:
                raise ConfigError(f"config path must be 'section.field', got {path!r}")
            if name not in _SECTIONS[section].field_names():
                raise ConfigError(_unknown_field_message(section, name))
            updated.setdefault(section, {})[name] = value
        new_sections = {
            section: dataclasses.replace(getattr(self, section), **fields_)
            for section, fields_ in updated.items()
        }
        return dataclasses.replace(self, **new_sections)

    def get(self, path: str) -> Any:
        """The value at a dotted path: ``cfg.get("controller.Kv")``."""
        section, _, name = path.partition(".")
        if section not in _SECTIONS:
            raise ConfigError(_unknown_section_message(section))
        if name not in _SECTIONS[section].field_names():
            raise ConfigError(_unknown_field_message(section, name))
        return getattr(getattr(self, section), name)

    def diff(self, other: Config | None = None) -> dict[str, tuple[Any, Any]]:
        """Fields that differ from ``other`` (default: ``Config()``), as
        ``{"section.field": (self_value, other_value)}``."""
        other = Config() if other is None else other
        out = {}
        for name, sec in self._sections():
            osec = getattr(other, name)
            for f in sec.field_names():
                a, b = getattr(sec, f), getattr(osec, f)
                if a != b:
                    out[f"{name}.{f}"] = (a, b)
        return out

    def __repr__(self) -> str:
        changed = ", ".join(f"{k}={v[0]!r}" for k, v in self.diff().items())
        return f"Config({changed})"


# --------------------------------------------------------------------------- coercion


def coerce_config(x: Config | Mapping[str, Any] | str | os.PathLike[str]) -> Config:
    """A :class:`Config` from a Config, a nested dict, or a path to a TOML file.

    A string that is not an existing file but is a preset's name (``"paper_case2"``)
    gives that preset with its default controller.
    """
    if isinstance(x, Config):
        return x
    if isinstance(x, Mapping):
        return Config.from_dict(x)
    if isinstance(x, (str, os.PathLike)):
        p = Path(x)
        if not p.exists() and isinstance(x, str):
            from . import presets

            if x in presets.PRESETS:
                return presets.get(x)
        if not p.exists():
            raise FileNotFoundError(f"config file not found: {str(p)!r}")
        return Config.from_toml(p)
    raise ConfigError(
        f"config must be a Config, a dict or a path to a TOML file, got {type(x).__name__}"
    )
