"""Where an artifact came from: the gripcore version, the config's fingerprint and the
time it was made, written into every file gripcore saves.

* :meth:`Result.save <gripcore.result.Result.save>` (``.npz``): a ``provenance`` member
  (JSON);
* :meth:`Result.to_xarray <gripcore.result.Result.to_xarray>` and
  :meth:`SweepResult.to_xarray <gripcore.study.SweepResult.to_xarray>`: dataset attributes
  ``gripcore_version``, ``config_sha256``, ``created``;
* :meth:`SweepResult.to_parquet <gripcore.study.SweepResult.to_parquet>`: the Parquet
  schema's metadata under ``gripcore``; :meth:`SweepResult.to_csv
  <gripcore.study.SweepResult.to_csv>`: a sidecar ``FILE.csv.meta.json``; both hold the
  sweep's points (as TOML), fields, runs, seed and the metrics' units, so that
  :func:`gripcore.load_sweep` reads the sweep back;
* ``gripcore run --format json``: a ``provenance`` object; ``report.md``: a line at the top.

The fingerprint is the SHA-256 of the config's canonical TOML (:meth:`Config.to_toml
<gripcore.config.Config.to_toml>`: every field, in the schema's order), so two configs
have the same fingerprint exactly when they are equal.
"""

from __future__ import annotations

import datetime
import hashlib
from typing import TYPE_CHECKING, Any

from ._version import __version__

if TYPE_CHECKING:  # pragma: no cover
    from .config import Config

__all__ = ["fingerprint", "provenance"]


def fingerprint(config: Config) -> str:
    """SHA-256 (hex) of ``config.to_toml()``, its canonical TOML."""
    return hashlib.sha256(config.to_toml().encode("utf-8")).hexdigest()


def now() -> str:
    """The current time, UTC, as ISO 8601 to the second (``2026-12-17T22:15:03Z``)."""
    t = datetime.datetime.now(datetime.timezone.utc).replace(microsecond=0)
    return t.isoformat().replace("+00:00", "Z")


def provenance(config: Config | None = None) -> dict[str, Any]:
    """``{"gripcore_version", "config_sha256", "created"}`` for an artifact made now from
    ``config`` (``config_sha256`` is None without one)."""
    return {
        "gripcore_version": __version__,
        "config_sha256": None if config is None else fingerprint(config),
        "created": now(),
    }
