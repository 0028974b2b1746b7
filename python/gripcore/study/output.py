"""A sweep's rows streamed to a file as they finish (``sweep(..., out=PATH)``,
``gripcore sweep --out PATH``), so that an interrupted or failed sweep keeps every row
it finished.

* The path is checked before the first run: its directory must exist and take a new
  file, the path must not be a directory, and the name must end in ``.csv``,
  ``.parquet`` or ``.pq``.
* CSV: the header and then each finished batch's rows are appended and flushed as the
  batch finishes (in the order batches finish: with an executor, not the sweep's order;
  the ``point`` and ``run`` columns say which row each is).
* Parquet cannot be appended: the rows done so far are rewritten atomically (a
  temporary file renamed over the target) at most every :data:`PARQUET_EVERY` seconds,
  and on an interruption or error.
* When the sweep ends, the whole table, in the sweep's order, replaces the file
  atomically, with the sweep's metadata and provenance (:mod:`gripcore.study.saved`).

To resume an interrupted sweep, call :func:`~gripcore.sweep` again with the same
arguments (the same ``seed``: the rows' seeds come from it) and ``resume=True``: the rows
already in the file (by ``point`` and ``run``, with the same ``seed``) are kept, and only
the others run.
"""

from __future__ import annotations

import contextlib
import os
import time
from pathlib import Path
from typing import TYPE_CHECKING, Any

from .._atomic import _final, _replace, _temporary, atomic_path, check_writable

if TYPE_CHECKING:  # pragma: no cover
    import pandas

__all__ = ["PARQUET_EVERY", "RowWriter", "check_out", "write_table"]

PARQUET_EVERY = 2.0
"""Seconds between two rewrites of a streamed Parquet file."""

SUFFIXES = (".csv", ".parquet", ".pq")


def _kind(path: Path) -> str:
    suffix = path.suffix.lower()
    if suffix not in SUFFIXES:
        raise ValueError(f"cannot write {str(path)!r}: the name must end in .csv or .parquet")
    return "csv" if suffix == ".csv" else "parquet"


def check_out(path: str | os.PathLike[str]) -> Path:
    """``path`` checked for writing a sweep's rows before any run (see the module)."""
    p = Path(path)
    kind = _kind(p)
    if kind == "parquet":
        try:
            import pyarrow  # noqa: F401
        except ImportError as e:
            raise ImportError("writing Parquet needs pyarrow: pip install 'gripcore[sweep]'") from e
    return check_writable(p)


def write_table(df: pandas.DataFrame, path: str | os.PathLike[str], **kwargs: Any) -> Path:
    """Write ``df`` (no index) as CSV or Parquet by the name's suffix, atomically."""
    p = Path(path)
    kind = _kind(p)
    with atomic_path(p) as tmp:
        if kind == "csv":
            df.to_csv(tmp, index=False, **kwargs)
        else:
            df.to_parquet(tmp, index=False, **kwargs)
    return p


class RowWriter:
    """Streams a sweep's finished rows to ``path`` (see the module), its fingerprint
    (:mod:`gripcore.study.resume`) next to it.

    ``kept``: the rows a resume keeps. A new sweep first removes the old fingerprint and
    rows, then writes its own fingerprint; a resume keeps the fingerprint and rewrites the
    kept rows into a new file renamed over the old one (never truncating it in place: a
    write that fails half-way leaves the old rows as they were)."""

    def __init__(self, path: str | os.PathLike[str], fingerprint: dict | None = None,
                 kept: pandas.DataFrame | None = None) -> None:
        from .resume import fingerprint_path, write_fingerprint

        self.path = check_out(path)
        self.kind = _kind(self.path)
        self.columns: list[str] | None = None
        self.frames: list[pandas.DataFrame] = []
        self.written = 0.0
        self._file: Any = None
        if kept is not None and len(kept):
            self._start(kept)
        elif fingerprint is not None:
            # The rows' file through a link is its target (the link stays a link).
            for old in (fingerprint_path(self.path), _final(self.path)):
                with contextlib.suppress(FileNotFoundError):
                    old.unlink()
            write_fingerprint(self.path, fingerprint)

    def _start(self, kept: pandas.DataFrame) -> None:
        """A resume's rows: the kept ones, in a new file that replaces the old at once."""
        if self.kind != "csv":
            self.frames.append(kept)
            return
        self.columns = list(kept.columns)
        tmp, fd = _temporary(self.path)
        f = os.fdopen(fd, "w", newline="", encoding="utf-8")
        try:
            kept.to_csv(f, index=False)
            f.flush()
            os.fsync(f.fileno())
            _replace(tmp, self.path)
        except BaseException:
            f.close()
            with contextlib.suppress(OSError):
                os.unlink(tmp)
            raise
        self._file = f

    def add(self, rows: pandas.DataFrame) -> None:
        """Rows that just finished."""
        if self.kind == "csv":
            if self._file is None and self.columns is None:
                self.columns = list(rows.columns)
                self._file = open(self.path, "w", newline="", encoding="utf-8")
                rows.to_csv(self._file, index=False)
            else:
                rows.reindex(columns=self.columns).to_csv(self._file, index=False, header=False)
            self._file.flush()
        else:
            self.frames.append(rows)
            if time.monotonic() - self.written >= PARQUET_EVERY:
                self.flush()

    def flush(self) -> None:
        """Parquet: rewrite the rows so far (atomically)."""
        if self.kind == "parquet" and self.frames:
            import pandas as pd

            write_table(pd.concat(self.frames, ignore_index=True), self.path)
            self.written = time.monotonic()

    def abort(self) -> None:
        """The sweep stopped early: keep what is done."""
        self.close()
        self.flush()

    def finish(self, sw: Any) -> Path:
        """The sweep ended: the whole table, in order, with the sweep's metadata
        (:mod:`gripcore.study.saved`), replaces the file atomically."""
        self.close()
        return sw.save(self.path)

    def close(self) -> None:
        if self._file is not None:
            self._file.close()
            self._file = None
