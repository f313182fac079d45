"""The ``brakefiv-rig/1`` rig data format (one NetCDF4 file per test run).

The format is specified in ``docs/rig-data-format.md``. In short, a file holds:

* coordinate ``time`` [s], strictly increasing and uniformly sampled;
* variables on ``time`` with these exact ``units`` strings: ``speed`` [km/h],
  ``normal_force`` [N] (clamp force on one pad, > 0), ``torque`` [N m],
  ``acc_tangential`` [m s-2], ``acc_normal`` [m s-2], ``sound_pressure`` [Pa] and the
  optional ``disc_temperature`` [degC];
* global attributes ``format`` (= ``"brakefiv-rig/1"``), ``ambient_temperature`` [degC],
  ``test_mode`` (``"stop"`` or ``"drag"``), ``nominal_speed`` [km/h],
  ``nominal_normal_force`` [N], ``run`` (integer >= 1), ``friction_radius`` [m],
  ``wheel_radius`` [m] and ``pads`` (number of pad faces).

Derived quantities used downstream (Wang et al. 2026, sec. 3.2):

* sliding speed at the friction radius ``v_r = speed / 3.6 * friction_radius / wheel_radius``
  [m s-1] -- the velocity of the Stribeck law, eq. (1);
* friction coefficient ``mu = torque / (pads * friction_radius * normal_force)``
  (paper: mu = T / (2 R F) with two pad faces).

Files are parsed as data only (netCDF4/HDF5 through xarray; no pickle, no eval). Every
defect raises :class:`brakefiv.errors.RigFormatError` naming the file and the variable or
attribute at fault; campaign-level inconsistencies raise
:class:`brakefiv.errors.CampaignError`.
"""

from __future__ import annotations

import logging
import math
import os
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from brakefiv.errors import CampaignError, RigFormatError
from brakefiv.io import atomic_path

log = logging.getLogger(__name__)

__all__ = [
    "ATTRIBUTES",
    "CAMPAIGN_CONSTANT",
    "ConditionKey",
    "FORMAT",
    "Inspector",
    "LONG_NAMES",
    "OPTIONAL_VARIABLES",
    "TEMPERATURE_TOLERANCE",
    "TEST_MODES",
    "TIME_UNITS",
    "UNIFORM_RTOL",
    "VARIABLES",
    "Listing",
    "NOMINAL_DIGITS",
    "RIG_SUFFIX",
    "check_campaign",
    "entry_fingerprints",
    "entry_problem",
    "file_digest",
    "list_rig_files",
    "nominal_value",
    "parse_attributes",
    "read_attributes",
    "read_rig",
    "sample_rate",
    "scan_directory",
    "scan_entries",
    "temperature_groups",
    "time_precision",
    "usable_rig_files",
    "validate_rig",
    "write_rig",
]

FORMAT = "brakefiv-rig/1"
"""Value of the global attribute ``format``."""

TIME_UNITS = "s"
"""Units of the ``time`` coordinate."""

VARIABLES: dict[str, str] = {
    "speed": "km/h",
    "normal_force": "N",
    "torque": "N m",
    "acc_tangential": "m s-2",
    "acc_normal": "m s-2",
    "sound_pressure": "Pa",
}
"""Required variables on ``time`` and their exact ``units`` strings."""

OPTIONAL_VARIABLES: dict[str, str] = {"disc_temperature": "degC"}
"""Optional variables on ``time`` and their exact ``units`` strings."""

LONG_NAMES: dict[str, str] = {
    "time": "time since start of record",
    "speed": "vehicle-equivalent speed (disc angular speed x wheel_radius)",
    "normal_force": "clamp force on one pad",
    "torque": "braking torque on the disc shaft",
    "acc_tangential": "pad tangential acceleration",
    "acc_normal": "pad normal acceleration",
    "sound_pressure": "microphone sound pressure",
    "disc_temperature": "disc surface temperature",
}

TEST_MODES = ("stop", "drag")

ATTRIBUTES = (
    "format",
    "ambient_temperature",
    "test_mode",
    "nominal_speed",
    "nominal_normal_force",
    "run",
    "friction_radius",
    "wheel_radius",
    "pads",
)
"""Required global attributes."""

CAMPAIGN_CONSTANT = ("friction_radius", "wheel_radius", "pads")
"""Attributes all runs of one campaign must share."""

UNIFORM_RTOL = 1e-3
"""Tolerance on the sampling interval: |dt_i - dt_median| <= UNIFORM_RTOL * dt_median."""


# ---------------------------------------------------------------- attributes
def _scalar(value: Any) -> Any:
    """Attribute value -> Python scalar (netCDF gives numpy scalars or 1-element arrays)."""
    if isinstance(value, np.ndarray):
        if value.size != 1:
            raise ValueError(f"has {value.size} values, expected one")
        value = value.reshape(()).item()
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, bytes):
        value = value.decode("utf-8", errors="replace")
    return value


NOMINAL_DIGITS = 6
"""Resolution of the numeric global attributes: significant digits (float32 holds 7), so that
float noise (``30.100000381469727``, the float32 of 30.1 read as float64) is one value."""


def nominal_value(value: Any) -> float:
    """An attribute number at the format's resolution: the shortest decimal of its stored
    type (a float32 30.1 is 30.1, not 30.100000381469727), rounded to :data:`NOMINAL_DIGITS`
    significant digits."""
    if isinstance(value, np.floating) and value.dtype.itemsize < 8:
        value = float(np.format_float_positional(value, unique=True, trim="-"))
    value = float(value)
    if value == 0.0 or not math.isfinite(value):
        return value + 0.0
    return float(f"{value:.{NOMINAL_DIGITS}g}") + 0.0


def _number(
    path: object, attrs: Mapping[str, Any], name: str, *, positive: bool = False, nominal: bool = False
) -> float:
    try:
        raw = attrs[name]
        if isinstance(raw, np.ndarray) and raw.size == 1:
            raw = raw.reshape(())[()]
        value = raw if isinstance(raw, np.floating) else _scalar(raw)
    except KeyError:
        raise RigFormatError(path, f"missing global attribute {name!r}") from None
    except ValueError as exc:
        raise RigFormatError(path, f"global attribute {name!r} {exc}") from None
    if isinstance(value, bool | np.bool_) or not isinstance(value, int | float | np.floating):
        raise RigFormatError(path, f"global attribute {name!r} must be a number, got {value!r}")
    if not math.isfinite(float(value)):
        raise RigFormatError(path, f"global attribute {name!r} is not finite ({float(value)})")
    value = nominal_value(value) if nominal else float(value)
    if positive and value <= 0:
        raise RigFormatError(path, f"global attribute {name!r} must be > 0, got {value}")
    return value


def _integer(path: object, attrs: Mapping[str, Any], name: str, minimum: int) -> int:
    value = _number(path, attrs, name)
    if not value.is_integer() or value < minimum:
        raise RigFormatError(path, f"global attribute {name!r} must be an integer >= {minimum}, got {value}")
    return int(value)


def _string(path: object, attrs: Mapping[str, Any], name: str) -> str:
    try:
        value = _scalar(attrs[name])
    except KeyError:
        raise RigFormatError(path, f"missing global attribute {name!r}") from None
    except ValueError as exc:
        raise RigFormatError(path, f"global attribute {name!r} {exc}") from None
    if not isinstance(value, str):
        raise RigFormatError(path, f"global attribute {name!r} must be a string, got {value!r}")
    return value


def parse_attributes(attrs: Mapping[str, Any], path: object = "<dataset>") -> dict[str, Any]:
    """Validate the global attributes of a rig file and return them as Python values.

    Parameters
    ----------
    attrs
        Global attributes as read (NumPy scalars allowed).
    path
        File (or label) named in error messages.

    Returns
    -------
    ``format`` (str), ``ambient_temperature`` [degC], ``test_mode`` (str),
    ``nominal_speed`` [km/h], ``nominal_normal_force`` [N], ``run`` (int),
    ``friction_radius`` [m], ``wheel_radius`` [m], ``pads`` (int). The five real numbers
    are read at the format's resolution (:func:`nominal_value`: a float32 ``30.1`` is 30.1).

    Raises
    ------
    RigFormatError
        Naming the attribute on any defect.
    """
    fmt = _string(path, attrs, "format")
    if fmt != FORMAT:
        raise RigFormatError(path, f"global attribute 'format' is {fmt!r}, expected {FORMAT!r}")
    mode = _string(path, attrs, "test_mode")
    if mode not in TEST_MODES:
        raise RigFormatError(path, f"global attribute 'test_mode' is {mode!r}, expected one of {TEST_MODES}")
    return {
        "format": fmt,
        "ambient_temperature": _number(path, attrs, "ambient_temperature", nominal=True),
        "test_mode": mode,
        "nominal_speed": _number(path, attrs, "nominal_speed", positive=True, nominal=True),
        "nominal_normal_force": _number(path, attrs, "nominal_normal_force", positive=True, nominal=True),
        "run": _integer(path, attrs, "run", 1),
        "friction_radius": _number(path, attrs, "friction_radius", positive=True, nominal=True),
        "wheel_radius": _number(path, attrs, "wheel_radius", positive=True, nominal=True),
        "pads": _integer(path, attrs, "pads", 1),
    }


# ---------------------------------------------------------------- validation
def _check_units(path: object, name: str, da: xr.DataArray, expected: str) -> None:
    units = da.attrs.get("units", da.encoding.get("units"))
    if units is None:
        raise RigFormatError(path, f"variable {name!r} has no 'units' attribute (expected {expected!r})")
    if units != expected:
        raise RigFormatError(path, f"variable {name!r} has units {units!r}, expected {expected!r}")


def _check_time(path: object, ds: xr.Dataset) -> None:
    if "time" not in ds.variables:
        raise RigFormatError(path, "missing coordinate 'time'")
    t = ds["time"]
    if t.dims != ("time",):
        raise RigFormatError(path, f"coordinate 'time' has dims {t.dims}, expected ('time',)")
    _check_units(path, "time", t, TIME_UNITS)
    if not np.issubdtype(t.dtype, np.floating) and not np.issubdtype(t.dtype, np.integer):
        raise RigFormatError(path, f"coordinate 'time' has non-numeric dtype {t.dtype}")
    values = np.asarray(t.values, dtype=np.float64)
    if values.size < 2:
        raise RigFormatError(path, f"coordinate 'time' has {values.size} samples, need at least 2")
    if not np.all(np.isfinite(values)):
        raise RigFormatError(path, "coordinate 'time' contains NaN or Inf")
    dt = np.diff(values)
    if np.any(dt <= 0):
        i = int(np.argmax(dt <= 0))
        raise RigFormatError(
            path,
            f"coordinate 'time' is not strictly increasing (sample {i + 1}: {values[i]} -> {values[i + 1]})",
        )
    med = float(np.median(dt))
    dev = np.abs(dt - med)
    tol = UNIFORM_RTOL * med + time_precision(t.values)
    if np.any(dev > tol):
        i = int(np.argmax(dev))
        raise RigFormatError(
            path,
            f"coordinate 'time' is not uniformly sampled (interval {dt[i]:.6g} s at sample {i + 1}, "
            f"median {med:.6g} s)",
        )


def time_precision(time: Any) -> float:
    """Uncertainty [s] of one sampling interval from its stored values: two units in the
    last place of the largest time value in its own dtype (float32 axes, or an epoch
    offset such as 1.7e9 s, carry the interval to a few parts in 10^3 only)."""
    t = np.asarray(time)
    if not np.issubdtype(t.dtype, np.floating):
        return 0.0
    return 2.0 * float(np.spacing(np.max(np.abs(t)).astype(t.dtype)))


def sample_rate(time: Any) -> float:
    """Sampling rate [Hz] of a uniformly sampled ``time`` axis [s].

    ``(n - 1) / (t[-1] - t[0])``, rounded to the significant digits the stored values
    support (:func:`time_precision`), so that records of different lengths on a float32 or
    epoch-offset axis give the same rate. A float64 axis starting near 0 keeps full
    precision (no rounding).

    Parameters
    ----------
    time : array_like
        Uniform time axis [s].

    Returns
    -------
    float
        Sampling rate [Hz].
    """
    t = np.asarray(time)
    t64 = t.astype(np.float64)
    duration = float(t64[-1] - t64[0])
    fs = (t.size - 1) / duration
    rel = time_precision(t) / duration
    if rel > 1e-12:
        digits = max(int(np.floor(-np.log10(rel))), 1)
        fs = float(f"{fs:.{digits}g}")
    return fs


def _check_variable(path: object, ds: xr.Dataset, name: str, units: str) -> None:
    da = ds[name]
    if da.dims != ("time",):
        raise RigFormatError(path, f"variable {name!r} has dims {da.dims}, expected ('time',)")
    if not (np.issubdtype(da.dtype, np.floating) or np.issubdtype(da.dtype, np.integer)):
        raise RigFormatError(path, f"variable {name!r} has non-numeric dtype {da.dtype}")
    _check_units(path, name, da, units)
    values = np.asarray(da.values)
    finite = np.isfinite(values)
    if not np.all(finite):
        n_nan = int(np.count_nonzero(np.isnan(values)))
        n_inf = int(values.size - np.count_nonzero(finite) - n_nan)
        fill = _fill_hits(path, name, da)
        if fill is not None and fill[0] == n_nan and n_inf == 0:
            count, first, value, attr = fill
            raise RigFormatError(
                path,
                f"variable {name!r} has {count} sample(s) equal to its {attr} {value!r} (first at sample "
                f"{first}), which netCDF reads as missing; the format allows no missing values: if they "
                f"are measured samples, write the file without {attr} (as brakefiv.rig.format.write_rig "
                "does) or with one outside the data's range",
            )
        raise RigFormatError(path, f"variable {name!r} contains {n_nan} NaN and {n_inf} Inf values")


def _fill_hits(path: object, name: str, da: xr.DataArray) -> tuple[int, int, Any, str] | None:
    """``(count, first index, value, attribute)`` of the stored samples of ``name`` equal to its
    ``_FillValue`` or ``missing_value`` (which xarray decodes as NaN), read raw from the file;
    None if the variable has neither or ``path`` is not a readable file."""
    attr = next((a for a in ("_FillValue", "missing_value") if a in da.encoding or a in da.attrs), None)
    if attr is None or not isinstance(path, str | os.PathLike) or not os.path.isfile(path):
        return None
    import netCDF4

    try:
        with netCDF4.Dataset(os.fspath(path), "r") as nc:
            var = nc.variables[name]
            var.set_auto_maskandscale(False)
            raw = np.asarray(var[:])
            value = var.getncattr(attr)
    except Exception:  # noqa: BLE001 - only a better message is at stake
        return None
    hits = np.flatnonzero(np.isin(raw, np.atleast_1d(value)))
    if hits.size == 0:
        return None
    shown = _scalar(np.atleast_1d(value)[:1])
    return int(hits.size), int(hits[0]), shown, attr


def validate_rig(ds: xr.Dataset, path: object = "<dataset>") -> dict[str, Any]:
    """Check an in-memory Dataset against ``brakefiv-rig/1``; return its parsed attributes.

    Checks, in order: global attributes (presence, type, ``format``, ``test_mode``,
    ``run`` >= 1, positive radii/speed/force, integer ``pads``), the ``time`` coordinate
    (units ``s``, finite, strictly increasing, uniform within :data:`UNIFORM_RTOL`), every
    required and present optional variable (dims ``(time,)``, numeric, exact units, no NaN
    or Inf) and a strictly positive ``normal_force``.

    Parameters
    ----------
    ds
        The Dataset.
    path
        File (or label) named in error messages.

    Returns
    -------
    The parsed global attributes (:func:`parse_attributes`).

    Raises
    ------
    RigFormatError
        Whose message starts with ``path`` and names the variable or attribute.
    """
    attrs = parse_attributes(ds.attrs, path)
    _check_time(path, ds)
    for name, units in VARIABLES.items():
        if name not in ds.variables:
            raise RigFormatError(path, f"missing variable {name!r}")
        _check_variable(path, ds, name, units)
    for name, units in OPTIONAL_VARIABLES.items():
        if name in ds.variables:
            _check_variable(path, ds, name, units)
    force = np.asarray(ds["normal_force"].values)
    if np.any(force <= 0):
        i = int(np.argmax(force <= 0))
        raise RigFormatError(
            path,
            f"variable 'normal_force' is not positive ({force[i]} N at sample {i}, "
            f"t = {float(ds.time[i])} s)",
        )
    return attrs


# ---------------------------------------------------------------- reading / writing
def _unreadable(p: Path) -> str | None:
    """Why this process may not read ``p`` (permissions), or None."""
    if os.access(p, os.R_OK):
        return None
    try:
        st = p.stat()
        who = f"mode {stat_mode(st.st_mode)}, owner uid {st.st_uid}"
    except OSError:
        who = "mode unknown"
    return f"cannot be read: permission denied ({who}; this process runs as uid {os.geteuid()})"


def stat_mode(mode: int) -> str:
    """``-rw-r-----`` of a file mode."""
    import stat

    return stat.filemode(mode)


def _open(path: str | os.PathLike[str]) -> xr.Dataset:
    p = Path(path)
    if not p.exists():
        raise RigFormatError(p, "file does not exist")
    if not p.is_file():
        raise RigFormatError(p, "not a regular file")
    problem = _unreadable(p)
    if problem is not None:
        raise RigFormatError(p, problem)
    try:
        with xr.open_dataset(
            p, engine="netcdf4", decode_times=False, decode_timedelta=False, cache=False
        ) as ds:
            return ds.load()
    except RigFormatError:
        raise
    except PermissionError as exc:
        raise RigFormatError(p, f"cannot be read: permission denied ({exc.strerror})") from None
    except Exception as exc:  # netCDF4/HDF5 raise OSError, RuntimeError, ValueError, ...
        raise RigFormatError(p, f"not a readable NetCDF4 file (truncated or wrong format): {exc}") from None


def read_rig(path: str | os.PathLike[str]) -> xr.Dataset:
    """Read one rig file into memory and validate it (see :func:`validate_rig`).

    Parameters
    ----------
    path
        A ``brakefiv-rig/1`` NetCDF4 file.

    Returns
    -------
    The Dataset with ``time`` [s] as coordinate and the data variables as stored
    (float32 or float64) in the units of :data:`VARIABLES`.

    Raises
    ------
    RigFormatError
        Naming the file on any defect, including a file that is missing, truncated or
        not NetCDF.
    """
    ds = _open(path)
    validate_rig(ds, path)
    return ds


def write_rig(ds: xr.Dataset, path: str | os.PathLike[str]) -> None:
    """Validate ``ds`` and write it as a ``brakefiv-rig/1`` NetCDF4 file, atomically.

    Deterministic: no ``history`` attribute, no ``_FillValue``, fixed variable order
    (time, the required variables, the optional ones, then any extras), so writing the
    same Dataset twice gives identical bytes.

    Parameters
    ----------
    ds
        A Dataset in the ``brakefiv-rig/1`` layout.
    path
        Output file.

    Raises
    ------
    RigFormatError
        If ``ds`` fails validation; nothing is written.
    """
    validate_rig(ds, path)
    order = [*VARIABLES, *(v for v in OPTIONAL_VARIABLES if v in ds.data_vars)]
    order += sorted(v for v in ds.data_vars if v not in order)
    out = ds[order].copy()
    out.attrs = {k: ds.attrs[k] for k in ATTRIBUTES} | {
        k: v for k, v in sorted(ds.attrs.items()) if k not in ATTRIBUTES and k != "history"
    }
    encoding: dict[str, dict[str, Any]] = {name: {"_FillValue": None} for name in [*order, "time"]}
    with atomic_path(path) as tmp:
        out.to_netcdf(tmp, engine="netcdf4", format="NETCDF4", encoding=encoding)


# ---------------------------------------------------------------- directories
def _inside(root: Path, path: Path) -> bool:
    try:
        path.resolve().relative_to(root)
    except (ValueError, OSError, RuntimeError):  # RuntimeError: symlink loop (Python < 3.13)
        return False
    return True


RIG_SUFFIX = ".nc"
"""Suffix of a rig file, compared without case (``RUN3.NC`` is a run)."""


@dataclass(frozen=True)
class Listing:
    """Every entry below a campaign directory, sorted: the candidate rig files and the
    entries not read, each with the reason.

    Attributes
    ----------
    files
        ``*.nc`` entries (any case of the suffix), as paths joined onto the directory as given;
        symlinks included even if they dangle, loop or leave the directory, so that
        :func:`check_campaign` can reject them by name.
    skipped
        ``(path, reason)`` of every other entry: hidden files and directories (names starting
        with ``.``), files that are not ``*.nc``, symlinked directories (not followed).
    unlistable
        ``(directory, reason)`` of directories that could not be listed (their runs would be
        missing).
    """

    files: list[str]
    skipped: list[tuple[str, str]]
    unlistable: list[tuple[str, str]]


SKIP_HIDDEN = (
    "hidden (the name starts with '.': a copy in progress, an editor's or the system's file): not read"
)
SKIP_SUFFIX = "not a rig file (*.nc): not read"
SKIP_LINKED_DIR = "a symlinked directory: not followed (its files may lie outside the campaign)"


def scan_entries(directory: str | os.PathLike[str]) -> Listing:
    """List every entry below ``directory`` (recursive) without opening any file.

    Only names and ``lstat`` are used. A missing directory gives an empty listing.
    """
    root = os.fspath(directory)
    files: list[str] = []
    skipped: list[tuple[str, str]] = []
    unlistable: list[tuple[str, str]] = []

    def onerror(exc: OSError) -> None:
        name = exc.filename if exc.filename is not None else root
        reason = "permission denied" if isinstance(exc, PermissionError) else (exc.strerror or str(exc))
        unlistable.append((os.fspath(name), f"cannot be listed: {reason}"))

    if not os.path.isdir(root):
        return Listing([], [], [])
    for here, dirs, names in os.walk(root, onerror=onerror, followlinks=False):
        for d in sorted(dirs):
            full = os.path.join(here, d)
            if d.startswith("."):
                skipped.append((full, SKIP_HIDDEN))
            elif os.path.islink(full):
                skipped.append((full, SKIP_LINKED_DIR))
        dirs[:] = sorted(
            d for d in dirs if not d.startswith(".") and not os.path.islink(os.path.join(here, d))
        )
        for n in sorted(names):
            full = os.path.join(here, n)
            if n.startswith("."):
                skipped.append((full, SKIP_HIDDEN))
            elif n.lower().endswith(RIG_SUFFIX):
                files.append(full)
            else:
                skipped.append((full, SKIP_SUFFIX))
    return Listing(sorted(files), sorted(skipped), sorted(unlistable))


def entry_fingerprints(directory: str | os.PathLike[str]) -> list[tuple[str, int, int, int]]:
    """``(path, size, mtime_ns, ctime_ns)`` of every entry of :func:`scan_entries` (read or
    skipped), from ``lstat`` only: what changes when a file is replaced, even by a copy with
    an older modification time (its change time is set by the system, not by the copy)."""
    listing = scan_entries(directory)
    out = []
    for p in [*listing.files, *(q for q, _ in listing.skipped), *(q for q, _ in listing.unlistable)]:
        try:
            st = os.lstat(p)
            out.append((p, st.st_size, st.st_mtime_ns, st.st_ctime_ns))
        except OSError:
            out.append((p, -1, 0, 0))
    return sorted(out)


def list_rig_files(directory: str | os.PathLike[str]) -> list[str]:
    """All ``*.nc`` entries (any case of the suffix) below ``directory`` (recursive), sorted,
    as paths joined onto ``directory`` as given (relative stays relative).

    Only lists (never opens or resolves): symlinks are listed even if they leave the
    directory, dangle or loop, so that :func:`check_campaign` can reject them by name.
    Hidden entries and symlinked directories are not listed (:func:`scan_entries` gives
    them with the reason). Returns ``[]`` if the directory does not exist or cannot be listed.
    """
    return scan_entries(directory).files


def entry_problem(
    path: str | os.PathLike[str], real_root: Path | None, root: str | None = None
) -> str | None:
    """Why a listed ``*.nc`` entry cannot be a run (``None`` if it can be read).

    Names: braces in the file name or in the name of a directory on its way below ``root``
    (the workflow cannot use such a path), a symlink loop, a dangling symlink, not a regular
    file, a path resolving outside ``real_root``, or a file this process may not read.
    """
    name = os.fspath(path)
    rel = os.path.relpath(name, root) if root is not None else os.path.basename(name)
    parts = Path(rel).parts
    if "{" in parts[-1] or "}" in parts[-1]:
        return "file name contains '{' or '}', which the workflow cannot use in a path; rename the file"
    for d in parts[:-1]:
        if "{" in d or "}" in d:
            return (
                f"the name of its directory {d!r} contains '{{' or '}}', which the workflow cannot use in a "
                "path; rename the directory"
            )
    p = Path(name)
    try:
        p.resolve(strict=True)
    except RuntimeError:
        return "is a symlink loop"
    except OSError as exc:
        if p.is_symlink():
            return "is a dangling symlink (its target does not exist)"
        return f"cannot be resolved ({exc.strerror or exc})"
    if not p.is_file():
        return "not a regular file"
    if real_root is not None and not _inside(real_root, p):
        return "resolves outside the campaign directory"
    return _unreadable(p)


def usable_rig_files(directory: str | os.PathLike[str]) -> list[str]:
    """The entries of :func:`list_rig_files` that can be read as runs (no
    :func:`entry_problem`): the input files of the ``rig_index`` job, which names the
    others in its error."""
    root = Path(directory)
    try:
        real_root = root.resolve()
    except (OSError, RuntimeError):
        return []
    return [p for p in list_rig_files(directory) if entry_problem(p, real_root, os.fspath(directory)) is None]


def read_attributes(path: str | os.PathLike[str]) -> dict[str, Any]:
    """Read and validate only the global attributes of a rig file (no data loaded).

    Parameters
    ----------
    path
        A ``brakefiv-rig/1`` NetCDF4 file.

    Returns
    -------
    The parsed attributes (:func:`parse_attributes`).

    Raises
    ------
    RigFormatError
        If the file is unreadable or an attribute is bad.
    """
    import netCDF4

    problem = _unreadable(Path(path))
    if problem is not None and Path(path).exists():
        raise RigFormatError(path, problem)
    try:
        with netCDF4.Dataset(os.fspath(path), "r") as nc:
            attrs = {k: nc.getncattr(k) for k in nc.ncattrs()}
    except Exception as exc:
        raise RigFormatError(
            path, f"not a readable NetCDF4 file (truncated or wrong format): {exc}"
        ) from None
    return parse_attributes(attrs, path)


ConditionKey = tuple[float, str, float]

TEMPERATURE_TOLERANCE = 1.0
"""Default half-width [K] of a condition's temperature (``preprocess.temperature_tolerance``)."""


def temperature_groups(
    values: Iterable[float], tolerance: float = TEMPERATURE_TOLERANCE
) -> tuple[dict[float, float], list[list[float]]]:
    """Group measured chamber temperatures [degC] into conditions.

    Sorted temperatures closer than ``tolerance`` [K] to their neighbour form one group,
    labelled by its nominal value: the group median rounded to the decade of
    ``tolerance`` (1 K -> whole degrees, so 19.96 / 20.02 / 20.04 give 20). Returns
    ``(label of each value, groups spanning more than 2 x tolerance)``; the second list is
    empty unless the temperatures do not separate into conditions within the tolerance.
    """
    vals = sorted({float(v) for v in values})
    groups: list[list[float]] = []
    for v in vals:
        if groups and v - groups[-1][-1] <= tolerance:
            groups[-1].append(v)
        else:
            groups.append([v])
    labels: dict[float, float] = {}
    wide = []
    for g in groups:
        if tolerance > 0:
            step = 10.0 ** math.floor(math.log10(tolerance))
            label = float(f"{round(float(np.median(g)) / step) * step:.12g}") + 0.0
        else:
            label = g[0]
        labels.update({v: label for v in g})
        if g[-1] - g[0] > 2 * tolerance:
            wide.append(g)
    return labels, wide


def scan_directory(
    directory: str | os.PathLike[str], temperature_tolerance: float = TEMPERATURE_TOLERANCE
) -> dict[ConditionKey, list[str]]:
    """Group the rig files of a campaign directory by test condition.

    Returns ``{(nominal ambient temperature [degC], test_mode, nominal_speed [km/h]):
    [paths]}`` with the paths of each condition sorted by the ``run`` attribute, then by
    path; temperatures are grouped by :func:`temperature_groups`, as
    :func:`check_campaign` groups them. A quick, tolerant look at a directory (library
    use and tests): entries that cannot be runs (:func:`entry_problem`: braces in the
    name, symlink loops, dangling links, escapes) and files whose attributes cannot be
    read are skipped, and nothing here raises; only the global attributes are read. A
    missing directory gives ``{}``. The workflow does not call it: it groups a files
    campaign with :func:`check_campaign` in its ``rig_index`` checkpoint, and parsing the
    workflow only lists the directory (:func:`usable_rig_files`), never opening a file.
    """
    found: list[tuple[float, str, float, int, str]] = []
    for p in usable_rig_files(directory):
        try:
            a = read_attributes(p)
        except RigFormatError as exc:
            log.warning("%s", exc)
            continue
        except Exception as exc:  # noqa: BLE001 -- a quick look never fails on one file
            log.warning("%s: %s", p, exc)
            continue
        found.append((a["ambient_temperature"], a["test_mode"], a["nominal_speed"], a["run"], p))
    labels, _ = temperature_groups((f[0] for f in found), temperature_tolerance)
    groups: dict[ConditionKey, list[tuple[int, str]]] = {}
    for temp, mode, speed, run, p in found:
        groups.setdefault((labels[temp], mode, speed), []).append((run, p))
    return {k: [p for _, p in sorted(v)] for k, v in sorted(groups.items())}


Inspector = Callable[[xr.Dataset, Mapping[str, Any], str], Mapping[str, Any]]
"""Per-file hook of :func:`check_campaign`: ``(dataset, parsed attributes, path) -> extra
entries of the run's index record`` (e.g. plausibility findings); may raise."""


def _campaign_files(
    source: str | os.PathLike[str] | Iterable[str | os.PathLike[str]],
) -> tuple[list[str], list[tuple[str, str]], Path | None, str | None, str]:
    """The rig files of a campaign directory (recursive scan) or file list, the directory's
    entries that are not read (with the reason), the resolved directory, its name as given and
    how messages name the campaign. CampaignError for a directory that is missing, not
    listable or holds no runs."""
    skipped: list[tuple[str, str]] = []
    root_name: str | None = None
    if isinstance(source, str | os.PathLike):
        root = Path(source)
        root_name = os.fspath(source)
        if not root.exists():
            raise CampaignError(f"campaign directory {root_name!r} does not exist")
        if not root.is_dir():
            raise CampaignError(f"campaign path {root_name!r} is not a directory")
        if not os.access(root, os.R_OK | os.X_OK):
            raise CampaignError(f"campaign directory {root_name!r} cannot be listed: permission denied")
        listing = scan_entries(source)
        if listing.unlistable:
            d, why = listing.unlistable[0]
            raise CampaignError(
                f"campaign directory {root_name!r}: {d} {why}; the runs it may hold would be left out "
                "(fix its permissions, or move it out of the campaign)"
            )
        files, skipped = listing.files, listing.skipped
        real_root: Path | None = root.resolve()
        where = f"campaign directory {root_name!r}"
    else:
        files = [os.fspath(p) for p in source]
        real_root = None
        where = "campaign file list"
    if not files:
        extra = f" ({len(skipped)} other entries, e.g. {skipped[0][0]}: {skipped[0][1]})" if skipped else ""
        raise CampaignError(f"{where} holds no rig runs (*.nc){extra}")
    return files, skipped, real_root, root_name, where


def _read_runs(
    files: list[str],
    source: Any,
    real_root: Path | None,
    root_name: str | None,
    inspect: Inspector | None,
    where: str,
) -> tuple[dict[str, Any], list[tuple[dict[str, Any], dict[str, Any]]]]:
    """Every file validated (:func:`read_rig`, one at a time), with the campaign's shared
    attributes (they must agree across files) and per file its attributes and record."""
    shared: dict[str, Any] = {}
    first: str | None = None
    found: list[tuple[dict[str, Any], dict[str, Any]]] = []
    for p in files:
        problem = entry_problem(p, real_root, root_name)
        if problem is not None:
            if problem.startswith("resolves outside"):
                problem = f"resolves outside the campaign directory {os.fspath(source)!r}"
            raise RigFormatError(p, problem)
        ds = read_rig(p)
        a = parse_attributes(ds.attrs, p)
        info = {
            "path": p,
            "file_sha256": file_digest(p),
            "run": a["run"],
            "samples": int(ds.sizes["time"]),
            "duration": float(ds.time[-1] - ds.time[0]),
            "sample_rate": sample_rate(ds["time"].values),
            "disc_temperature": "disc_temperature" in ds.data_vars,
        }
        if inspect is not None:
            info.update(inspect(ds, a, p))
        ds.close()
        del ds
        if first is None:
            first = p
            shared = {k: a[k] for k in CAMPAIGN_CONSTANT}
        else:
            for k in CAMPAIGN_CONSTANT:
                if a[k] != shared[k]:
                    raise CampaignError(
                        f"{where}: runs disagree in {k!r}: {first} has {shared[k]}, {p} has {a[k]}"
                    )
        found.append((a, info))
    return shared, found


def _conditions(
    found: list[tuple[dict[str, Any], dict[str, Any]]], temperature_tolerance: float, where: str
) -> list[dict[str, Any]]:
    """The runs grouped into conditions (nominal temperature, mode, speed), runs ordered by
    number then path; CampaignError for temperatures that do not separate, duplicate run
    numbers in a condition, or stops at two speeds at one temperature."""
    labels, wide = temperature_groups((a["ambient_temperature"] for a, _ in found), temperature_tolerance)
    if wide:
        g = wide[0]
        raise CampaignError(
            f"{where}: measured ambient temperatures {g[0]:g} ... {g[-1]:g} degC chain into one group "
            f"wider than 2 x preprocess.temperature_tolerance ({temperature_tolerance:g} K): they do not "
            "separate into conditions; set the tolerance to the chamber's control accuracy"
        )
    groups: dict[ConditionKey, list[tuple[int, str, dict[str, Any]]]] = {}
    for a, info in found:
        key = (labels[a["ambient_temperature"]], a["test_mode"], a["nominal_speed"])
        record = info | {
            "nominal_normal_force": a["nominal_normal_force"],
            "measured_ambient_temperature": a["ambient_temperature"],
        }
        groups.setdefault(key, []).append((a["run"], info["path"], record))
    conditions = []
    stop_speeds: dict[float, list[float]] = {}
    for (temp, mode, speed), runs in sorted(groups.items()):
        runs.sort(key=lambda r: (r[0], r[1]))
        numbers = [r[0] for r in runs]
        dup = sorted({n for n in numbers if numbers.count(n) > 1})
        if dup:
            names = [r[1] for r in runs if r[0] in dup]
            raise CampaignError(
                f"{where}: condition T={temp} degC {mode} {speed} km/h has duplicate "
                f"run numbers {dup}: {names}"
            )
        if mode == "stop":
            stop_speeds.setdefault(temp, []).append(speed)
        conditions.append(
            {
                "ambient_temperature": temp,
                "test_mode": mode,
                "nominal_speed": speed,
                "runs": [r[2] for r in runs],
            }
        )
    for temp, speeds in stop_speeds.items():
        if len(speeds) > 1:
            examples = [
                f"{c['nominal_speed']:g} km/h (e.g. {c['runs'][0]['path']})"
                for c in conditions
                if c["ambient_temperature"] == temp and c["test_mode"] == "stop"
            ]
            raise CampaignError(
                f"{where}: T={temp:g} degC holds stops at {len(speeds)} nominal speeds "
                f"({', '.join(examples)}): identification and simulation take one stop condition "
                "per temperature, so all but one would be left out; put each stop speed in its own campaign"
            )
    return conditions


def check_campaign(
    source: str | os.PathLike[str] | Iterable[str | os.PathLike[str]],
    temperature_tolerance: float = TEMPERATURE_TOLERANCE,
    inspect: Inspector | None = None,
) -> dict[str, Any]:
    """Validate every file of a files campaign and the campaign's consistency.

    Parameters
    ----------
    source
        The campaign directory (read recursively for ``*.nc``) or an explicit list of files.
    temperature_tolerance
        Half-width [K] within which measured ambient temperatures form one condition
        (:func:`temperature_groups`).
    inspect
        Optional per-file hook (:data:`Inspector`) called on every validated file while it
        is in memory (one file at a time); its result is merged into the run's record.

    Returns
    -------
    dict
        The campaign index: shared attributes and, per condition (nominal temperature,
        mode, speed), the runs in the order the workflow numbers them (by ``run``
        attribute, then path; the workflow plans every job of a files campaign from this
        index), each with its ``measured_ambient_temperature`` and ``file_sha256`` (the
        digest of its bytes), and ``files``: the number of files read and every other entry
        of the directory with the reason it was not read (``skipped``).

    Raises
    ------
    RigFormatError
        For a defective file, or an entry that cannot be a run (:func:`entry_problem`:
        braces in the name, symlink loop, dangling link, escape from the directory).
    CampaignError
        If the directory does not exist, cannot be listed (or one of its subdirectories
        cannot), holds no runs, the runs disagree in
        ``friction_radius``, ``wheel_radius`` or ``pads``, two files of one condition carry
        the same ``run``, the temperatures do not separate into conditions within the
        tolerance, or one temperature holds stops at two nominal speeds (identification
        takes one stop condition per temperature; the second would be left out).
    """
    files, skipped, real_root, root_name, where = _campaign_files(source)
    shared, found = _read_runs(files, source, real_root, root_name, inspect, where)
    conditions = _conditions(found, temperature_tolerance, where)
    return {
        "format": "brakefiv-rig-index/1",
        **shared,
        "conditions": conditions,
        "files": {"read": len(found), "skipped": [{"path": p, "reason": r} for p, r in skipped]},
    }


def file_digest(path: str | os.PathLike[str]) -> str:
    """SHA-256 of a file's bytes: what identifies a rig file (not its modification time)."""
    import hashlib

    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()
