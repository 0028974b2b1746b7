"""Opening a tuning study's storage: a SQLite file that is a directory, not a database,
another program's database, or a URL of no known kind is a ValueError naming the storage,
not the database layer's traceback."""

from __future__ import annotations

import os
import sqlite3
from typing import Any

__all__ = ["open_study"]

SQLITE = "sqlite:///"


def _check_file(storage: str) -> None:
    """A ``sqlite:///PATH`` storage must name a file (or nothing yet) in a directory."""
    path = storage[len(SQLITE):]
    if not path or path == ":memory:":
        return
    if os.path.isdir(path):
        raise ValueError(f"storage {storage!r}: {path!r} is a directory, not a SQLite file")
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        raise ValueError(f"storage {storage!r}: the directory {folder!r} does not exist")
    if os.path.isfile(path) and os.path.getsize(path) > 0:
        tables = _tables(path)
        if tables and "studies" not in tables:
            raise ValueError(
                f"storage {storage!r}: {path!r} is another program's database (tables "
                f"{', '.join(sorted(tables)[:5])}), not an optuna study's: give another file"
            )


def _tables(path: str) -> set[str]:
    """The table names of the SQLite file ``path`` (read only; empty if it is not one:
    optuna then reports it)."""
    try:
        con = sqlite3.connect(f"file:{path}?mode=ro", uri=True)
        try:
            return {r[0] for r in con.execute("SELECT name FROM sqlite_master WHERE type = 'table'")}
        finally:
            con.close()
    except sqlite3.Error:
        return set()


def open_study(optuna: Any, storage: str | None, study_name: Any) -> Any:
    """``optuna.create_study(..., load_if_exists=True)`` minimising, or a ValueError."""
    if not isinstance(study_name, str) or not study_name:
        raise ValueError(f"study_name must be a non-empty string, got {study_name!r}")
    if storage is not None:
        if not isinstance(storage, str):
            raise ValueError(f"storage must be an optuna storage URL such as 'sqlite:///study.db', got {storage!r}")
        if storage.startswith(SQLITE):
            _check_file(storage)
    try:
        return optuna.create_study(storage=storage, study_name=study_name, direction="minimize",
                                   load_if_exists=True)
    except (ValueError, KeyboardInterrupt):
        raise
    except Exception as e:  # sqlalchemy's errors: not a database, a foreign schema, a bad URL
        first = str(e).splitlines()[0] if str(e) else type(e).__name__
        raise ValueError(
            f"storage {storage!r} cannot hold an optuna study ({type(e).__name__}: {first}): "
            "give a new file, or one an earlier `tune` wrote"
        ) from None
