"""A sweep's rows in a file with where they came from, and read back:
:meth:`SweepResult.to_csv <gripcore.study.SweepResult.to_csv>`,
:meth:`~gripcore.study.SweepResult.to_parquet` and :func:`~gripcore.study.loading.load_sweep`.

The metadata (:func:`sweep_metadata`) is the provenance (:mod:`gripcore.provenance`: the
gripcore version, the first point's config fingerprint and the time written), each
point's config as TOML and its fingerprint, the swept fields, the grid, ``runs``,
``seed``, the warnings and each metric column's unit. Parquet holds it in the file's
schema metadata under the key ``gripcore``; CSV, which has no place for it, in a sidecar
``FILE.csv.meta.json`` written next to it (a CSV without one still loads, with its
points unknown).
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import TYPE_CHECKING, Any

from .. import _core
from .._atomic import atomic_file, atomic_path, beside
from ..provenance import fingerprint, provenance

if TYPE_CHECKING:  # pragma: no cover
    import pandas

    from .result import SweepResult

__all__ = ["META_KEY", "metric_units", "sidecar", "sweep_metadata", "write_csv",
           "write_parquet"]

META_KEY = b"gripcore"
"""The Parquet schema-metadata key of a sweep's metadata."""


def metric_units() -> dict[str, str]:
    """Each metric's unit, from the core (``_core.metrics_schema()``)."""
    return {m["name"]: m["unit"] for m in _core.metrics_schema()}


def sidecar(path: str | os.PathLike[str]) -> Path:
    """The metadata file next to a CSV: ``FILE.csv.meta.json`` (a name too long for that
    cut, as :func:`gripcore._atomic.beside` does)."""
    return beside(path, ".meta.json")


def _column_units(sw: SweepResult) -> dict[str, str]:
    units = metric_units()
    out = {"diverged_t": "s"}
    for c in sw.metric_names():
        base, _, axis = c.rpartition("_")
        name = c if c in units else base
        if name in units:
            out[c] = units[name]
    return out


def _plain(x: Any) -> Any:
    """``x`` with numpy scalars and tuples as JSON's own numbers and lists."""
    if isinstance(x, dict):
        return {str(k): _plain(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_plain(v) for v in x]
    return x.item() if hasattr(x, "item") and not isinstance(x, (str, bytes)) else x


def sweep_metadata(sw: SweepResult) -> dict[str, Any]:
    """What a saved sweep records besides its rows (see the module)."""
    meta = provenance(sw.points[0] if sw.points else None)
    meta.update({
        "fields": list(sw.fields),
        "grid": sw.grid,
        "runs": sw.runs,
        "seed": None if sw.seed is None else int(sw.seed),
        "warnings": list(sw.warnings),
        "units": _column_units(sw),
        "points": [p.to_toml() for p in sw.points],
        "points_sha256": [fingerprint(p) for p in sw.points],
        "samples": _plain(sw.samples),
    })
    return meta


def write_csv(sw: SweepResult, path: str | os.PathLike[str], **kwargs: Any) -> Path:
    """The rows as CSV (no index) and the metadata in the sidecar, each atomically."""
    path = Path(path)
    with atomic_path(path) as tmp:
        sw.metrics.to_csv(tmp, index=False, **kwargs)
    with atomic_file(sidecar(path), "w") as f:
        json.dump(sweep_metadata(sw), f, indent=1)
    return path


def write_parquet(sw: SweepResult, path: str | os.PathLike[str], **kwargs: Any) -> Path:
    """The rows as Parquet with the metadata in the file's schema, atomically."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    path = Path(path)
    table = pa.Table.from_pandas(sw.metrics, preserve_index=False)
    meta = dict(table.schema.metadata or {})
    meta[META_KEY] = json.dumps(sweep_metadata(sw)).encode("utf-8")
    table = table.replace_schema_metadata(meta)
    with atomic_path(path) as tmp:
        pq.write_table(table, tmp, **kwargs)
    return path


def _read(path: Path) -> tuple[pandas.DataFrame, dict[str, Any] | None]:
    import pandas as pd

    suffix = path.suffix.lower()
    if suffix == ".csv":
        df = pd.read_csv(path)
        meta_path = sidecar(path)
        meta = json.loads(meta_path.read_text(encoding="utf-8")) if meta_path.exists() else None
        return df, meta
    if suffix in (".parquet", ".pq"):
        import pyarrow.parquet as pq

        table = pq.read_table(path)
        raw = (table.schema.metadata or {}).get(META_KEY)
        return table.to_pandas(), None if raw is None else json.loads(raw.decode("utf-8"))
    raise ValueError(f"load_sweep: {str(path)!r} must end in .csv or .parquet")
