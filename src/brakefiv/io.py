"""Atomic, deterministic output helpers shared by all stages.

Every output is written to a temporary name in the destination directory and
renamed into place only when complete, so an interrupted job never leaves a file
that looks finished; the temporary names its writer, so that only the temporaries of
writers that are gone are ever removed. Writers fix everything that would make bytes
differ between two builds of the same config (timestamps, host names, matplotlib
metadata). A write refused for lack of space or by the file-size limit is a named error.
"""

from __future__ import annotations

import contextlib
import errno
import glob
import json
import os
import re
import resource
import socket
import tempfile
from collections.abc import Iterator, Mapping
from pathlib import Path
from typing import Any

import numpy as np

from brakefiv.errors import OutputWriteError

__all__ = [
    "LOW_SPACE",
    "atomic_path",
    "owner_alive",
    "read_json",
    "remove_output",
    "remove_stale_temporaries",
    "temporary_owner",
    "write_csv",
    "write_error",
    "write_json",
    "write_netcdf",
    "write_text",
]


# ---------------------------------------------------------------- temporaries and their owners
_TEMP = re.compile(
    r"^\.(?P<stem>.*)\.~(?P<host>[A-Za-z0-9-]+)~(?P<pid>\d+)~(?P<start>\d+)~\.[A-Za-z0-9_]+\.tmp(?P<suffix>.*)$"
)
"""Name of a temporary of :func:`atomic_path`: ``.<stem>.~<host>~<pid>~<start>~.<random>.tmp<suffix>``,
where ``<start>`` is the writer process's start time (clock ticks since boot, 0 if unknown)."""


def _process_start(pid: int) -> int:
    """Start time of a process (clock ticks since boot, ``/proc/<pid>/stat`` field 22), 0 if unknown."""
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
        return int(stat.rsplit(")", 1)[1].split()[19])
    except (OSError, IndexError, ValueError):
        return 0


def _host() -> str:
    """This machine's short host name as a name part (``[A-Za-z0-9-]``)."""
    name = socket.gethostname().split(".")[0]
    return re.sub(r"[^A-Za-z0-9-]", "-", name)[:40] or "host"


def temporary_owner(path: str | os.PathLike[str]) -> dict[str, Any] | None:
    """``{"host", "pid", "start", "stem", "suffix"}`` of a temporary of :func:`atomic_path`, or
    None for a name without an owner (a temporary of an older version, or another file)."""
    m = _TEMP.match(Path(path).name)
    if m is None:
        return None
    return {
        "host": m["host"],
        "pid": int(m["pid"]),
        "start": int(m["start"]),
        "stem": m["stem"],
        "suffix": m["suffix"],
    }


def owner_alive(owner: Mapping[str, Any]) -> bool | None:
    """Whether the process that made a temporary still runs: True, False, or None (it ran on
    another host: this one cannot tell)."""
    if owner["host"] != _host():
        return None
    pid = int(owner["pid"])
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        pass  # another user's process: alive
    start = int(owner["start"])
    return not (start and _process_start(pid) not in (0, start))  # a reused pid is another process


def _remove_leftovers(final: Path, stem: str, suffix: str) -> None:
    """Remove temporaries of ``final`` left by writers that ended without renaming them.

    Only one job writes an output at a time (Snakemake locks every output of a running job), so
    another temporary of the same final name belongs to an attempt that ended (killed, timed out
    on a cluster node), unless its owner is a live process on this host: that one is kept.
    """
    try:
        candidates = list(final.parent.glob(f".{glob.escape(stem)}.~*.tmp{glob.escape(suffix)}"))
    except OSError:
        return
    for p in candidates:
        owner = temporary_owner(p)
        if owner is None or owner["stem"] != stem or owner["suffix"] != suffix:
            continue
        if owner_alive(owner) is True:
            continue
        with contextlib.suppress(OSError):
            p.unlink()


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike[str], suffix: str | None = None) -> Iterator[Path]:
    """Yield a temporary path next to ``path``; rename it to ``path`` on success.

    On any exception the temporary file is removed and ``path`` is left untouched. The
    temporary name keeps the final suffix so that writers that infer the format from the
    extension (matplotlib, pandas), and names its owner (host, process id and start time), so
    that a second build in the same directory never removes a live writer's temporary
    (:func:`remove_stale_temporaries`). A failure for lack of space or by the file-size limit
    is an :class:`~brakefiv.errors.OutputWriteError` naming the file and the limit.

    Parameters
    ----------
    path : str or os.PathLike
        The final path.
    suffix : str or None
        Suffix of the temporary name (default: the final one).

    Returns
    -------
    Iterator[pathlib.Path]
        The temporary path, for the ``with`` block.
    """
    final = Path(path)
    final.parent.mkdir(parents=True, exist_ok=True)
    sfx = final.suffix if suffix is None else suffix
    _remove_leftovers(final, final.stem, f"{sfx}")
    owner = f"~{_host()}~{os.getpid()}~{_process_start(os.getpid())}~"
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{final.stem}.{owner}.", suffix=f".tmp{sfx}", dir=final.parent)
    except OSError as exc:
        named = write_error(final, None, exc)
        if named is None:
            raise
        raise named from None
    os.close(fd)
    tmp_path = Path(tmp)
    try:
        yield tmp_path
        # mkstemp creates 0600; give the result the permissions of a normally created file
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp_path, 0o666 & ~umask)
        os.replace(tmp_path, final)
    except BaseException as exc:
        named = write_error(final, tmp_path, exc) if isinstance(exc, Exception) else None
        with contextlib.suppress(FileNotFoundError):
            tmp_path.unlink()
        if named is not None:
            raise named from None
        raise


_NO_SPACE = {errno.ENOSPC, errno.EDQUOT}
LOW_SPACE = 1 << 20
"""Free bytes below which a failed write is put down to a full file system [B]."""


def _write_failure(exc: BaseException) -> bool:
    """An exception a writer raises when the operating system refused a write: an OSError of
    space or size, or the netCDF/HDF5 library's generic error (which hides the errno)."""
    if isinstance(exc, OSError) and exc.errno in (*_NO_SPACE, errno.EFBIG):
        return True
    text = str(exc)
    return isinstance(exc, (OSError, RuntimeError)) and ("HDF error" in text or "NetCDF: " in text)


def write_error(final: Path, tmp: Path | None, exc: BaseException) -> OutputWriteError | None:
    """The named error of a failed write, or None when it was not for lack of space or size.

    Checks, in order: the process's file-size limit (``RLIMIT_FSIZE``, ``ulimit -f``) against
    the size the temporary reached, the error number (ENOSPC, EDQUOT, EFBIG), and the free
    space of the file system holding ``final`` (below :data:`LOW_SPACE`).
    """
    if not _write_failure(exc):
        return None
    size = 0
    if tmp is not None:
        with contextlib.suppress(OSError):
            size = tmp.stat().st_size
    limit = resource.getrlimit(resource.RLIMIT_FSIZE)[0]
    code = getattr(exc, "errno", None)
    if limit != resource.RLIM_INFINITY and (code == errno.EFBIG or size >= limit - 65536):
        return OutputWriteError(
            f"{final}: cannot be written: it reached the file-size limit of this process ({limit} bytes, "
            f"`ulimit -f` = {limit // 1024} KiB; the file had {size} bytes); raise the limit or use a "
            "smaller config"
        )
    try:
        st = os.statvfs(final.parent)
        free = st.f_bavail * st.f_frsize
    except OSError:
        free = -1
    if code == errno.EDQUOT:
        return OutputWriteError(
            f"{final}: cannot be written: disk quota exceeded on the file system holding {final.parent} "
            f"({free} bytes free for this user)"
        )
    if code == errno.ENOSPC or 0 <= free < LOW_SPACE:
        return OutputWriteError(
            f"{final}: cannot be written: no space left on the file system holding {final.parent} "
            f"({free} bytes free, {size} bytes written); free space or write the results elsewhere"
        )
    return None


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
    """Write ``data`` as sorted, indented JSON, atomically. NaN is written as ``null``.

    Parameters
    ----------
    path : str or os.PathLike
        File to write.
    data : Any
        JSON-serialisable data (numpy scalars and arrays allowed).
    """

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
    """Read a JSON file written by :func:`write_json`.

    Parameters
    ----------
    path : str or os.PathLike
        JSON file.

    Returns
    -------
    Any
        The parsed document (``null`` as None).
    """
    return json.loads(Path(path).read_text())


def write_netcdf(ds: Any, path: str | os.PathLike[str], compress: int = 0) -> None:
    """Write an xarray Dataset to NetCDF4 atomically and reproducibly.

    No ``history`` attribute is added; ``compress`` > 0 enables zlib on every data
    variable at that level. NetCDF4/HDF5 output of the same Dataset is bit-identical.

    Parameters
    ----------
    ds : xarray.Dataset
        The dataset.
    path : str or os.PathLike
        File to write.
    compress : int
        zlib level of every data variable (0: none).
    """
    encoding = {}
    if compress:
        encoding = {v: {"zlib": True, "complevel": int(compress)} for v in ds.data_vars}
    ds.attrs.pop("history", None)
    with atomic_path(path) as tmp:
        ds.to_netcdf(tmp, engine="netcdf4", format="NETCDF4", encoding=encoding)


def write_csv(df: Any, path: str | os.PathLike[str], **kwargs: Any) -> None:
    """Write a pandas DataFrame to CSV atomically (``index=False`` unless given).

    Parameters
    ----------
    df : pandas.DataFrame
        The table.
    path : str or os.PathLike
        CSV to write.
    **kwargs
        Passed to :meth:`pandas.DataFrame.to_csv`.
    """
    kwargs.setdefault("index", False)
    kwargs.setdefault("float_format", "%.10g")
    with atomic_path(path) as tmp:
        df.to_csv(tmp, **kwargs)


def write_text(path: str | os.PathLike[str], text: str) -> None:
    """Write text atomically.

    Parameters
    ----------
    path : str or os.PathLike
        File to write.
    text : str
        The text.
    """
    with atomic_path(path) as tmp:
        tmp.write_text(text)


def remove_output(path: str | os.PathLike[str]) -> None:
    """Remove an output of the workflow that no input stands for any more: a file, or a
    ``directory()`` output with its content. A missing path is no error.

    Parameters
    ----------
    path : str or os.PathLike
        File or directory to remove.
    """
    import shutil

    p = Path(path)
    if p.is_dir() and not p.is_symlink():
        shutil.rmtree(p)
    else:
        with contextlib.suppress(FileNotFoundError):
            p.unlink()


def remove_stale_temporaries(root: str | os.PathLike[str]) -> tuple[list[Path], list[Path]]:
    """Delete the temporaries of :func:`atomic_path` under ``root`` whose writer is gone.

    A SIGKILL between ``mkstemp`` and the rename leaves ``.<stem>.~<owner>~.<random>.tmp<suffix>``
    behind (never under the final name). A temporary is removed only when its owner, named in
    it, is provably gone: a process of this host that no longer runs (or whose process id now
    belongs to a process started later). A live writer's temporary (another build in the same
    directory), one made on another host (a cluster node) and one without an owner in its name
    are kept. The workflow calls this when a build starts its jobs.

    Returns
    -------
    (removed, kept)
        The temporaries removed and those kept.
    """
    removed: list[Path] = []
    kept: list[Path] = []
    base = Path(root)
    if not base.is_dir():
        return removed, kept
    for p in base.rglob(".*.tmp*"):
        if not p.is_file():
            continue
        owner = temporary_owner(p)
        if owner is not None and owner_alive(owner) is False:
            with contextlib.suppress(FileNotFoundError):
                p.unlink()
            removed.append(p)
        else:
            kept.append(p)
    return removed, kept
