"""Resuming a sweep from its ``out=`` file (``sweep(..., out=PATH, resume=True)``).

A resume keeps only rows that are surely this sweep's:

* Next to the rows, ``PATH.sweep.json`` holds the sweep's fingerprint: one digest per
  config field over every point (so a changed grid, base, ``sim.t_end`` ... is named), the
  number of points and runs, and a digest of the runs' seeds. A resume whose fingerprint
  differs is refused with a ``ValueError`` naming what changed; rows without a fingerprint
  are refused too (nothing says which sweep wrote them).
* The seeds are read back as unsigned 64-bit integers, exactly.
* A CSV's last line without its newline (what a crash or a full disk leaves in the middle
  of a write) is dropped, not kept as a finished row; an empty file has no rows.
"""

from __future__ import annotations

import hashlib
import io
import json
import os
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from .._atomic import atomic_file, beside
from ..config import Config
from .frames import pandas_module
from .grid import column_value

__all__ = ["FINGERPRINT_FORMAT", "fingerprint", "fingerprint_path", "mismatch", "read_done",
           "write_fingerprint"]

FINGERPRINT_FORMAT = 1
"""The version of the fingerprint's layout."""

SUFFIX = ".sweep.json"
"""What the fingerprint's name adds to the rows' (a long name is cut to make room)."""


def fingerprint_path(out: str | os.PathLike[str]) -> Path:
    """Where the fingerprint of the sweep writing ``out`` is kept: ``out`` + ``.sweep.json``
    (for a name too long for that, the name cut and a digest of it in its place)."""
    return beside(out, SUFFIX)


def _digest(items: Sequence[Any]) -> str:
    h = hashlib.sha256()
    for item in items:
        h.update(repr(item).encode())
        h.update(b"\0")
    return h.hexdigest()[:32]


def fingerprint(points: Sequence[Config], runs: int | None, seeds: Sequence[int] | None) -> dict:
    """Everything that defines a sweep's rows: every config field's values over the points
    (one digest per dotted field), the number of points and runs, and the seeds."""
    ref = points[0]
    names = [f"{s}.{f}" for s, sec in ref._sections() for f in sec.field_names()]
    return {
        "format": FINGERPRINT_FORMAT,
        "points": len(points),
        "runs": runs,
        "seeds": None if seeds is None else _digest([int(s) for s in seeds]),
        "fields": {n: _digest([column_value(p.get(n)) for p in points]) for n in names},
    }


def mismatch(stored: Any, current: dict) -> list[str]:
    """What differs between a stored fingerprint and this sweep's, by name (empty: none)."""
    if not isinstance(stored, dict) or stored.get("format") != FINGERPRINT_FORMAT:
        return ["the fingerprint's format"]
    out = []
    for key, what in (("points", "the number of points"), ("runs", "runs"), ("seeds", "seed")):
        if stored.get(key) != current[key]:
            out.append(what)
    old = stored.get("fields")
    old = old if isinstance(old, dict) else {}
    out += [n for n, d in current["fields"].items() if old.get(n) != d]
    out += [n for n in old if n not in current["fields"]]
    return out


def write_fingerprint(out: str | os.PathLike[str], fp: dict) -> None:
    """The fingerprint next to ``out``, written atomically."""
    with atomic_file(fingerprint_path(out), "w") as f:
        json.dump(fp, f, indent=1, sort_keys=True)


def _read_fingerprint(out: Path) -> Any:
    p = fingerprint_path(out)
    try:
        return json.loads(p.read_text(encoding="utf-8"))
    except FileNotFoundError:
        return None
    except (OSError, ValueError) as e:
        raise ValueError(f"{p}: the sweep's fingerprint cannot be read ({e}): cannot resume "
                         f"from {out}; run without resume=True to start over") from None


def _complete_lines(data: bytes) -> bytes:
    """A CSV's bytes up to its last newline: a torn last row (no newline) is not a row."""
    end = data.rfind(b"\n")
    return data[: end + 1] if end >= 0 else b""


def _read_rows(p: Path) -> Any:
    """The rows in ``p`` (None: no file or no rows), seeds as uint64."""
    pd = pandas_module()
    if not p.exists() or p.stat().st_size == 0:
        return None
    if p.suffix.lower() != ".csv":
        try:
            df = pd.read_parquet(p)
        except Exception as e:  # pyarrow's errors for a damaged file are of many kinds
            raise ValueError(f"{p}: cannot be read as Parquet ({e}): cannot resume from it; "
                             "run without resume=True to start over") from None
        return df if len(df) else None
    data = _complete_lines(p.read_bytes())
    if data.count(b"\n") < 2:  # no header, or a header and no row
        return None
    # Read floats back exactly (pandas before 3 parses CSV floats to within an ulp).
    exact = {} if int(pd.__version__.split(".")[0]) >= 3 else {"float_precision": "round_trip"}
    dtypes = {"point": "int64", "run": "int64", "seed": "uint64"}
    try:
        return pd.read_csv(io.BytesIO(data), dtype=dtypes, **exact)
    except (ValueError, TypeError, pd.errors.ParserError) as e:
        raise ValueError(f"{p}: its rows cannot be read ({e}): cannot resume from it; run "
                         "without resume=True to start over") from None


def read_done(out: Any, runs: int | None, fp: dict) -> Any:
    """The rows already in ``out`` (none: ``None``), indexed by their sweep row. Rows of
    another sweep (a fingerprint that differs, or none) are a ``ValueError`` naming what
    changed."""
    pd = pandas_module()
    p = Path(out)
    df = _read_rows(p)
    if df is None:
        return None
    for col in ("point", "run", "seed"):
        if col not in df.columns:
            raise ValueError(f"{p}: not a sweep's rows (no {col!r} column): cannot resume from it")
    stored = _read_fingerprint(p)
    if stored is None:
        raise ValueError(
            f"{p}: no fingerprint ({fingerprint_path(p).name}) says which sweep wrote its rows: "
            "cannot resume from it; run without resume=True to start over"
        )
    changed = mismatch(stored, fp)
    if changed:
        raise ValueError(
            f"{p}: its rows are of another sweep: {', '.join(changed)} differ from this one's; "
            "resume with the same base, grid, runs and seed (seed= is the entropy the runs' "
            "seeds come from), or run without resume=True to start over"
        )
    df["seed"] = df["seed"].astype(np.uint64)
    per = 1 if runs is None else runs
    df = df.drop_duplicates(["point", "run"], keep="last")
    row = df["point"].to_numpy(dtype=np.int64) * per + df["run"].to_numpy(dtype=np.int64)
    keep = (row >= 0) & (row < fp["points"] * per) & (df["run"].to_numpy() < per)
    df = df[keep]
    return df.set_index(pd.Index(row[keep]))
