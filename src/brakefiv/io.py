"""Atomic, deterministic output helpers shared by all stages.

Every output is written to a temporary name in the destination directory and
renamed into place only when complete, so an interrupted job never leaves a file
that looks finished. Writers fix everything that would make bytes differ between
two builds of the same config (timestamps, host names, matplotlib metadata).
"""

from __future__ import annotations

import contextlib
import json
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike[str], suffix: str | None = None) -> Iterator[Path]:
    """Yield a temporary path next to ``path``; rename it to ``path`` on success.

    On any exception the temporary file is removed and ``path`` is left untouched.
    The temporary name keeps the final suffix so that writers that infer the format
    from the extension (matplotlib, pandas) keep working.
    """
    final = Path(path)
    final.parent.mkdir(parents=True, exist_ok=True)
    sfx = final.suffix if suffix is None else suffix
    fd, tmp = tempfile.mkstemp(prefix=f".{final.stem}.", suffix=f".tmp{sfx}", dir=final.parent)
    os.close(fd)
    tmp_path = Path(tmp)
    try:
        yield tmp_path
        # mkstemp creates 0600; give the result the permissions of a normally created file
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp_path, 0o666 & ~umask)
        os.replace(tmp_path, final)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            tmp_path.unlink()
        raise


def _json_default(obj: Any) -> Any:
    if isinstance(obj, np.integer):
        return int(obj)
    if isinstance(obj, np.floating):
        return float(obj)
    if isinstance(obj, np.bool_):
        return bool(obj)
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, Path):
        return str(obj)
    raise TypeError(f"object of type {type(obj).__name__} is not JSON serialisable")


def write_json(path: str | os.PathLike[str], data: Any) -> None:
    """Write ``data`` as sorted, indented JSON, atomically. NaN is written as ``null``."""

    def clean(x: Any) -> Any:
        if isinstance(x, dict):
            return {str(k): clean(v) for k, v in x.items()}
        if isinstance(x, list | tuple):
            return [clean(v) for v in x]
        if isinstance(x, float | np.floating) and not np.isfinite(x):
            return None
        return x

    with atomic_path(path) as tmp:
        tmp.write_text(json.dumps(clean(data), indent=2, sort_keys=True, default=_json_default) + "\n")


def read_json(path: str | os.PathLike[str]) -> Any:
    """Read a JSON file written by :func:`write_json`."""
    return json.loads(Path(path).read_text())


def write_netcdf(ds: Any, path: str | os.PathLike[str], compress: int = 0) -> None:
    """Write an xarray Dataset to NetCDF4 atomically and reproducibly.

    No ``history`` attribute is added; ``compress`` > 0 enables zlib on every data
    variable at that level. NetCDF4/HDF5 output of the same Dataset is bit-identical.
    """
    encoding = {}
    if compress:
        encoding = {v: {"zlib": True, "complevel": int(compress)} for v in ds.data_vars}
    ds.attrs.pop("history", None)
    with atomic_path(path) as tmp:
        ds.to_netcdf(tmp, engine="netcdf4", format="NETCDF4", encoding=encoding)


def write_csv(df: Any, path: str | os.PathLike[str], **kwargs: Any) -> None:
    """Write a pandas DataFrame to CSV atomically (``index=False`` unless given)."""
    kwargs.setdefault("index", False)
    kwargs.setdefault("float_format", "%.10g")
    with atomic_path(path) as tmp:
        df.to_csv(tmp, **kwargs)


def write_text(path: str | os.PathLike[str], text: str) -> None:
    """Write text atomically."""
    with atomic_path(path) as tmp:
        tmp.write_text(text)


def remove_stale_temporaries(root: str | os.PathLike[str]) -> list[Path]:
    """Delete temporary files of :func:`atomic_path` left under ``root`` by a killed run.

    A SIGKILL between ``mkstemp`` and the rename leaves ``.<stem>.<random>.tmp<suffix>``
    behind (never under the final name). The workflow calls this when it starts,
    while no job of it is running.
    """
    removed = []
    base = Path(root)
    if not base.is_dir():
        return removed
    for p in base.rglob(".*.tmp*"):
        if p.is_file():
            p.unlink()
            removed.append(p)
    return removed
