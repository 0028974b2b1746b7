"""Atomic file writes: the new content goes to a temporary file in the same directory,
which is renamed over the target only once it is complete. A write that fails part-way
(disk full, Ctrl-C, a crash) leaves the old file as it was, never a truncated one.
Through a symbolic link the link's target is replaced (the link stays); the new file
keeps the permission bits of the one it replaces; a long name keeps working (the
temporary name is cut to fit)."""

from __future__ import annotations

import contextlib
import hashlib
import os
import secrets
import stat
from pathlib import Path
from typing import IO, Iterator

__all__ = ["NAME_MAX", "atomic_file", "atomic_path", "beside", "check_writable"]


NAME_MAX = 255
"""The longest file name most file systems take, bytes."""


def beside(path: str | os.PathLike[str], suffix: str) -> Path:
    """The file next to ``path`` named ``path``'s name + ``suffix``; for a name too long
    for that, the name cut and a digest of the whole name put in its place, so two long
    names never share it."""
    p = Path(path)
    name = p.name + suffix
    if len(name.encode("utf-8", "surrogateescape")) > NAME_MAX:
        tag = "~" + hashlib.sha256(p.name.encode("utf-8", "surrogateescape")).hexdigest()[:8]
        stem = p.name
        while len((stem + tag + suffix).encode("utf-8", "surrogateescape")) > NAME_MAX:
            stem = stem[:-1]
        name = stem + tag + suffix
    return p.with_name(name)


def _final(path: Path) -> Path:
    """The file a write to ``path`` replaces: through a symbolic link, its target (so that
    the link stays a link, to the new content)."""
    return Path(os.path.realpath(path)) if path.is_symlink() else path


def _temporary(path: Path) -> tuple[Path, int]:
    """A new file next to the file ``path`` names (same directory, so the rename is
    atomic; through a symbolic link, next to its target), created with the permissions a
    plain ``open(path, "w")`` would give it (``0o666`` less the umask), and its
    descriptor. The temporary name is cut to fit :data:`NAME_MAX`."""
    path = _final(path)
    room = NAME_MAX - len(".") - len(".01234567.tmp")
    name = path.name
    while len(name.encode("utf-8", "surrogateescape")) > room:
        name = name[:-1]
    for _ in range(100):
        tmp = path.with_name(f".{name}.{secrets.token_hex(4)}.tmp")
        try:
            fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)
        except FileExistsError:
            continue
        return tmp, fd
    raise FileExistsError(f"cannot create a temporary file next to {path}")  # pragma: no cover


def _replace(tmp: Path, path: Path) -> None:
    """Rename ``tmp`` over the file ``path`` names (through a link, its target), giving
    it the permission bits of the file it replaces (a 0600 file stays 0600)."""
    target = _final(path)
    with contextlib.suppress(FileNotFoundError):
        os.chmod(tmp, stat.S_IMODE(os.stat(target).st_mode))
    os.replace(tmp, target)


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
        _replace(tmp, target)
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
