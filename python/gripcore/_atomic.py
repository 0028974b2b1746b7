"""Atomic file writes: the new content goes to a temporary file in the same directory,
which is renamed over the target only once it is complete. A write that fails part-way
(disk full, Ctrl-C, a crash) leaves the old file as it was, never a truncated one."""

from __future__ import annotations

import contextlib
import os
import secrets
from pathlib import Path
from typing import IO, Iterator

__all__ = ["atomic_file", "atomic_path", "check_writable"]


def _temporary(path: Path) -> tuple[Path, int]:
    """A new file next to ``path`` (same directory, so the rename is atomic), created
    with the permissions a plain ``open(path, "w")`` would give it (``0o666`` less the
    umask), and its descriptor."""
    for _ in range(100):
        tmp = path.with_name(f".{path.name}.{secrets.token_hex(4)}.tmp")
        try:
            fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)
        except FileExistsError:
            continue
        return tmp, fd
    raise FileExistsError(f"cannot create a temporary file next to {path}")  # pragma: no cover


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike[str]) -> Iterator[Path]:
    """Yield the path of an empty temporary file next to ``path``; when the block ends
    without an exception it is flushed to disk and renamed to ``path``; otherwise it is
    removed and ``path`` is untouched."""
    target = Path(path)
    tmp, fd = _temporary(target)
    os.close(fd)
    try:
        yield tmp
        with open(tmp, "rb+") as f:
            os.fsync(f.fileno())
        os.replace(tmp, target)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise


@contextlib.contextmanager
def atomic_file(path: str | os.PathLike[str], mode: str = "wb") -> Iterator[IO]:
    """:func:`atomic_path`, opened: yield a file object to write the whole content to."""
    with atomic_path(path) as tmp, open(tmp, mode) as f:
        yield f
        f.flush()


def check_writable(path: str | os.PathLike[str]) -> Path:
    """Check, before any work, that ``path`` can be written atomically: its directory
    exists and takes a new file, and ``path`` is not a directory. Raises ``OSError``
    subclasses with a message that names the path."""
    target = Path(path)
    parent = target.parent
    if target.is_dir():
        raise IsADirectoryError(f"{target} is a directory, not a file name")
    if not parent.is_dir():
        raise FileNotFoundError(f"the directory {str(parent)!r} of {target} does not exist")
    try:
        tmp, fd = _temporary(target)
    except OSError as e:
        raise PermissionError(f"cannot write in {str(parent)!r}: {e.strerror or e}") from None
    os.close(fd)
    os.unlink(tmp)
    return target
