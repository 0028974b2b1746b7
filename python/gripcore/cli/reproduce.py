"""``gripcore reproduce ...``: forwarded to :func:`gripcore.paper.reproduce.main`, which owns
its options (``--out DIR``, ``--quick``, ``--threads``, ``--help``)."""

from __future__ import annotations

from typing import Any, Sequence

__all__ = ["add_parser", "command"]


def add_parser(sub: Any) -> None:
    """List ``reproduce`` in the top-level help; :func:`gripcore.cli.main` forwards its
    arguments before parsing."""
    sub.add_parser(
        "reproduce",
        add_help=False,
        help="reproduce the paper's figures and report (gripcore reproduce --help)",
    )


def command(argv: Sequence[str]) -> int:
    """Run ``gripcore reproduce`` with ``argv`` (everything after the word)."""
    from ..paper import reproduce  # on use: it imports the plotting and report code

    try:
        return int(reproduce.main(list(argv)) or 0)
    except SystemExit as e:  # its argparse: --help, usage errors
        return int(e.code or 0) if not isinstance(e.code, str) else 2
