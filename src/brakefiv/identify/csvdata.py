"""Reading friction data from CSV files as users have them (``python -m brakefiv identify``).

Accepted:

* column names in any case, with surrounding blanks or quotes (``"velocity","mu"``),
  optionally with a unit in the header (``Velocity [m/s]``, ``friction_force (N)``);
* separator ``,``, ``;`` or tab, detected from the header line (or given);
* LF or CRLF line endings, a UTF-8 byte-order mark, blank lines;
* an optional units row directly below the header (``m/s,N``), or the units given by the
  caller (``--units``; a file that states other units is an error);
* linear data: velocity ``m/s`` (also ``m s-1``), ``mm/s``, ``km/h``; force ``N``, ``kN``;
  rotary data: velocity ``rad/s`` (``rad s-1``), ``deg/s``, ``rpm``; torque (column
  ``friction_torque``) ``N m`` (``N·m``, ``Nm``), ``mN m``, ``kN m``; ``mu`` dimensionless
  (``1``, ``-`` or empty). Values are converted to m/s or rad/s and N or N m.

Every defect is an :class:`~brakefiv.errors.InputDataError` naming the file, the line
(1-based, as an editor shows it) and the column; a value beyond any physical magnitude
(``|x| > 1e12`` after conversion, e.g. ``1e300``) is one. A million rows parse in about a
second: pandas' C parser reads the cells as text, numpy converts and checks them.
"""

from __future__ import annotations

import csv
import io
import math
import re
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from brakefiv.errors import InputDataError
from brakefiv.units import KMH_PER_MS

__all__ = ["MAX_MAGNITUDE", "SEPARATORS", "UNITS", "read_table"]

SEPARATORS = {",": "comma", ";": "semicolon", "\t": "tab"}
KNOWN = ("velocity", "mu", "friction_force", "friction_torque", "normal_force", "run")
MAX_MAGNITUDE = 1e12
"""Largest plausible magnitude of any value after conversion (m/s, rad/s, N, N m, 1)."""

#: unit spelling -> (column kind, factor to the internal unit); velocities also carry linear/rotary
UNITS: dict[str, tuple[str, float]] = {
    "m/s": ("velocity", 1.0),
    "m s-1": ("velocity", 1.0),
    "m s^-1": ("velocity", 1.0),
    "mm/s": ("velocity", 1e-3),
    "km/h": ("velocity", 1.0 / KMH_PER_MS),
    "kmh": ("velocity", 1.0 / KMH_PER_MS),
    "rad/s": ("velocity", 1.0),
    "rad s-1": ("velocity", 1.0),
    "deg/s": ("velocity", math.pi / 180.0),
    "°/s": ("velocity", math.pi / 180.0),
    "rpm": ("velocity", 2.0 * math.pi / 60.0),
    "n": ("force", 1.0),
    "kn": ("force", 1e3),
    "n m": ("torque", 1.0),
    "nm": ("torque", 1.0),
    "mn m": ("torque", 1e-3),
    "kn m": ("torque", 1e3),
    "1": ("mu", 1.0),
    "-": ("mu", 1.0),
    "": ("mu", 1.0),
}
ROTARY = {"rad/s", "rad s-1", "deg/s", "°/s", "rpm"}
_KIND = {
    "velocity": "velocity",
    "mu": "mu",
    "friction_force": "force",
    "friction_torque": "torque",
    "normal_force": "force",
}
_HEADER_UNIT = re.compile(r"^(?P<name>[^\[\(]*?)\s*[\[\(](?P<unit>[^\]\)]*)[\]\)]\s*$")


def unit_key(unit: str) -> str:
    """Normalised spelling of a unit (case, brackets, ``·`` / ``*`` / ``.`` between N and m)."""
    key = unit.strip().lower().replace("[", "").replace("]", "")
    key = re.sub(r"\s*[·*.]\s*", " ", key)
    return re.sub(r"\s+", " ", key)


def _detect_sep(header: str) -> str:
    counts = {s: header.count(s) for s in SEPARATORS}
    best = max(counts, key=lambda s: counts[s])
    return best if counts[best] > 0 else ","


def _split_header(raw: list[str]) -> tuple[list[str], dict[str, str]]:
    names, units = [], {}
    for h in raw:
        h = h.strip().strip('"').strip("'").strip()
        m = _HEADER_UNIT.match(h)
        if m:
            name = m.group("name").strip().lower()
            units[name] = m.group("unit").strip()
        else:
            name = h.lower()
        names.append(name)
    return names, units


def _unit_factor(path: Path, line: int | None, col: str, unit: str) -> float:
    key = unit_key(unit)
    where = f"line {line}, column '{col}'" if line else f"column '{col}'"
    if key not in UNITS:
        raise InputDataError(
            f"{path}: {where}: unknown unit {unit!r} (velocity: m/s, mm/s, km/h, rad/s, deg/s or rpm; "
            "force: N or kN; torque: N m, mN m or kN m; mu: 1)"
        )
    kind, factor = UNITS[key]
    if kind != _KIND[col] and not (key == "" and _KIND[col] == "mu"):
        hint = {
            "torque": "; a torque goes in column 'friction_torque'",
            "force": "; a force goes in column 'friction_force'",
        }
        raise InputDataError(
            f"{path}: {where}: unit {unit!r} is not a unit of {_KIND[col]}{hint.get(kind, '')}"
        )
    return factor


def _field_counts(text: str, sep: str) -> tuple[np.ndarray, np.ndarray]:
    """Fields per line and whether each line is blank (vectorised over the bytes of the text)."""
    if '"' in text or len(sep) != 1 or ord(sep) > 127:  # quoted fields: the csv module counts
        csv.field_size_limit(2**31 - 1)
        rows = list(csv.reader(io.StringIO(text), delimiter=sep))
        n = np.array([len(r) for r in rows], dtype=np.int64)
        blank = np.array([all(not c.strip() for c in r) for r in rows], dtype=bool)
        return n, blank
    b = np.frombuffer(text.encode("utf-8"), dtype=np.uint8)
    nl = np.flatnonzero(b == 10)
    ends = nl if (b.size == 0 or b[-1] == 10) else np.append(nl, b.size)
    starts = np.concatenate([[0], ends[:-1] + 1])
    s_b = ord(sep)
    n_lines = ends.size

    def per_line(mask: np.ndarray) -> np.ndarray:
        pos = np.flatnonzero(mask)
        return np.bincount(np.searchsorted(ends, pos), minlength=n_lines)[:n_lines]

    seps = per_line(b == s_b)
    blanks = per_line(np.isin(b, np.array([c for c in (32, 9, 13) if c != s_b], dtype=np.uint8)))
    return seps + 1, (ends - starts) == seps + blanks


def _fast_columns(
    text: str, sep: str, skip: int, usecols: list[int], n_rows: int
) -> dict[int, np.ndarray] | None:
    """All wanted columns as float64 with pandas' C parser, or ``None`` if any cell is not a finite number."""
    try:
        df = pd.read_csv(
            io.StringIO(text),
            sep=sep,
            header=None,
            skiprows=skip,
            usecols=usecols,
            dtype=np.float64,
            skip_blank_lines=True,
            engine="c",
        )
    except (ValueError, pd.errors.ParserError, pd.errors.EmptyDataError):
        return None
    if df.shape[0] != n_rows:
        return None
    out = {c: df[c].to_numpy(dtype=np.float64) for c in usecols}
    if not all(np.all(np.isfinite(x)) for x in out.values()):
        return None
    return out


def _decoded_text(path: Path) -> tuple[str, int]:
    """The file's text from its first non-blank line, with universal newlines, and the number
    of that line; an unreadable, non-UTF-8 or empty file raises InputDataError."""
    try:
        raw = path.read_bytes()
    except OSError as exc:
        raise InputDataError(f"{path}: cannot read input file ({exc.strerror})") from None
    try:
        text = raw.decode("utf-8-sig")  # a spreadsheet's byte-order mark is not a column name
    except UnicodeDecodeError as exc:
        raise InputDataError(
            f"{path}: not a UTF-8 text file (byte {exc.start}: {exc.object[exc.start : exc.start + 1]!r})"
        ) from None
    text = text.replace("\r\n", "\n").replace("\r", "\n")
    if not text.strip():
        raise InputDataError(f"{path}: empty file, expected a header line with column 'velocity'")
    # header = first non-blank line; leading blank lines keep their numbers
    lead = len(text) - len(text.lstrip("\n"))
    first_line = text[:lead].count("\n") + 1
    text = text[lead:]
    return text, first_line


def _read_header(path: Path, text: str, sep: str | None) -> tuple[list[str], dict[str, str], str, str]:
    """Header of the file: column names, units stated in the names, the separator and the
    measured quantity (``mu``, ``friction_force`` or ``friction_torque``); a missing or
    repeated column raises InputDataError."""
    header_line = text.split("\n", 1)[0]
    sep_used = sep if sep is not None else _detect_sep(header_line)
    if sep_used == "\\t":
        sep_used = "\t"
    csv.field_size_limit(2**31 - 1)  # a huge cell is named below, not a csv module error
    header, header_units = _split_header(next(csv.reader([header_line], delimiter=sep_used), [""]))
    found = [h for h in header]
    hint = ""
    if len(header) == 1 and any(s in header_line for s in SEPARATORS if s != sep_used):
        other = next(s for s in SEPARATORS if s in header_line and s != sep_used)
        hint = f"; the header looks {SEPARATORS[other]}-separated: try --sep {other!r}"
    if "velocity" not in header:
        raise InputDataError(
            f"{path}: missing column 'velocity' (found columns {found}; names are matched "
            f"case-insensitively, separator {SEPARATORS.get(sep_used, repr(sep_used))}{hint})"
        )
    quantity = next((q for q in ("mu", "friction_force", "friction_torque") if q in header), None)
    if quantity is None:
        raise InputDataError(
            f"{path}: missing column 'mu' or 'friction_force' (or 'friction_torque' [N m] for rotary data; "
            f"found columns {found}; names are matched case-insensitively{hint})"
        )
    dup = sorted({h for h in header if h in KNOWN and header.count(h) > 1})
    if dup:
        raise InputDataError(f"{path}: column {dup[0]!r} appears more than once in the header")
    return header, header_units, sep_used, quantity


def _stated_units(
    path: Path,
    text: str,
    header: list[str],
    header_units: dict[str, str],
    wanted: list[str],
    blank: np.ndarray,
    first_line: int,
    sep_used: str,
    units: dict[str, str] | None,
    quantity: str,
) -> tuple[dict[str, str | None], int | None, np.ndarray, int]:
    """Units of the wanted columns (header names, an optional units row below the header, the
    caller's ``units``; a contradiction raises InputDataError), the units row's line, the
    indices of the data lines and the number of lines before the data."""
    units_in_file = {c: header_units.get(c) for c in wanted}
    data_idx = np.flatnonzero(~blank)
    data_idx = data_idx[data_idx > 0]  # line 0 is the header
    # optional units row directly below the header: its velocity is not a number but a known unit
    unit_line = None
    skip = 1
    if data_idx.size and data_idx[0] == 1:
        row1 = next(csv.reader([text.split("\n", 2)[1]], delimiter=sep_used))
        cell = row1[header.index("velocity")].strip()
        if not _is_number(cell) and _looks_like_unit(cell):
            for c in wanted:
                units_in_file[c] = row1[header.index(c)].strip()
            unit_line = first_line + 1
            data_idx = data_idx[1:]
            skip = 2
    given = {"velocity": (units or {}).get("velocity")} if units else {}
    if units and units.get("y"):
        given[quantity] = units["y"]
    for c, u in given.items():
        if u is None:
            continue
        if units_in_file[c] is not None and unit_key(units_in_file[c]) != unit_key(u):
            raise InputDataError(
                f"{path}: column '{c}': --units says {u!r}, the file states {units_in_file[c]!r}"
            )
        units_in_file[c] = u
    return units_in_file, unit_line, data_idx, skip


def _values(
    path: Path,
    text: str,
    sep_used: str,
    skip: int,
    header: list[str],
    wanted: list[str],
    factors: dict[str, float],
    lines: np.ndarray,
    blank: np.ndarray,
) -> dict[str, np.ndarray]:
    """The wanted columns as SI floats (the fast reader, else a text read that names the first
    cell that is not a finite number)."""
    idx = sorted({header.index(c) for c in wanted})
    fast = _fast_columns(text, sep_used, skip, idx, lines.size)
    if fast is not None:
        cols = {c: fast[header.index(c)] * factors[c] for c in wanted}
    else:  # some cell is not a finite number: read as text and name the first defect
        try:
            df = pd.read_csv(
                io.StringIO(text),
                sep=sep_used,
                header=None,
                skiprows=skip,
                usecols=idx,
                dtype=str,
                na_filter=False,
                skip_blank_lines=False,
                engine="c",
            )
        except pd.errors.EmptyDataError:
            df = pd.DataFrame({i: pd.Series([], dtype=str) for i in idx})
        except (pd.errors.ParserError, ValueError) as exc:
            raise InputDataError(f"{path}: cannot parse the file: {exc}") from None
        df = df.iloc[: blank.size - skip][~blank[skip : skip + df.shape[0]]]
        cols = {
            c: _to_float(path, c, df[header.index(c)].astype(str).str.strip(), lines) * factors[c]
            for c in wanted
        }
    return cols


def _run_column(text: str, sep_used: str, skip: int, header: list[str]) -> np.ndarray | None:
    """The ``run`` column as stripped strings, or None without one."""
    runs = None
    if "run" in header:
        ri = header.index("run")
        rdf = pd.read_csv(
            io.StringIO(text),
            sep=sep_used,
            header=None,
            skiprows=skip,
            usecols=[ri],
            dtype=str,
            na_filter=False,
            skip_blank_lines=True,
            engine="c",
        )
        runs = rdf[ri].astype(str).str.strip().to_numpy()
    return runs


def _checked_friction(
    path: Path, cols: dict[str, np.ndarray], wanted: list[str], quantity: str, lines: np.ndarray
) -> tuple[np.ndarray, str]:
    """The friction values (``mu`` from force and normal force when both are given) after the
    magnitude and positive-normal-force checks, and their quantity."""
    for c in wanted:
        big = np.flatnonzero(~(np.abs(cols[c]) <= MAX_MAGNITUDE))
        if big.size:
            i = int(big[0])
            raise InputDataError(
                f"{path}: line {int(lines[i])}, column '{c}': value {cols[c][i]:.6g} is beyond any physical "
                f"magnitude (|x| <= {MAX_MAGNITUDE:g} in SI units)"
            )
    y = cols[quantity]
    if "normal_force" in cols:
        fn = cols["normal_force"]
        badn = np.flatnonzero(fn <= 0)
        if badn.size:
            raise InputDataError(
                f"{path}: line {int(lines[badn[0]])}, column 'normal_force': not positive ({fn[badn[0]]})"
            )
        y = y / fn
        quantity = "mu"
    return y, quantity


def read_table(
    path: str | Path, sep: str | None = None, units: dict[str, str] | None = None
) -> dict[str, Any]:
    """Read and validate an identification CSV.

    Parameters
    ----------
    path
        CSV file with ``velocity`` and ``mu``, ``friction_force`` or ``friction_torque``
        (optional ``normal_force`` with ``friction_force``, and ``run``).
    sep
        field separator; ``None`` detects ``,``, ``;`` or tab from the header.
    units
        units stated by the caller (``--units``): ``{"velocity": "rad/s", "y": "N m"}``; a file
        that states another unit for the column is an error.

    Returns
    -------
    ``{"velocity" [m/s or rad/s], "y", "runs", "quantity", "velocity_kind", "columns", "sep",
    "units", "stated", "lines"}`` with ``y`` = mu [1], friction force [N] or torque [N m],
    ``quantity`` ``"mu"``, ``"friction_force"`` or ``"friction_torque"``, ``velocity_kind``
    ``"linear"`` or ``"rotary"``, ``stated`` whether the file or the caller stated the velocity
    unit, and ``lines`` the file line of every row.

    Raises
    ------
    InputDataError
        naming the file, line and column of the first defect.
    """
    path = Path(path)
    text, first_line = _decoded_text(path)
    header, header_units, sep_used, quantity = _read_header(path, text, sep)
    n_fields, blank = _field_counts(text, sep_used)
    bad = np.flatnonzero((n_fields != len(header)) & ~blank)
    if bad.size:
        i = int(bad[0])
        raise InputDataError(
            f"{path}: line {i + first_line} has {int(n_fields[i])} fields, the header has {len(header)}"
        )
    wanted = ["velocity", quantity]
    if quantity == "friction_force" and "normal_force" in header:
        wanted.append("normal_force")
    units_in_file, unit_line, data_idx, skip = _stated_units(
        path, text, header, header_units, wanted, blank, first_line, sep_used, units, quantity
    )
    lines = data_idx + first_line
    factors = {
        c: (_unit_factor(path, unit_line, c, units_in_file[c]) if units_in_file[c] is not None else 1.0)
        for c in wanted
    }
    cols = _values(path, text, sep_used, skip, header, wanted, factors, lines, blank)
    runs = _run_column(text, sep_used, skip, header)
    v = cols["velocity"]
    y, quantity = _checked_friction(path, cols, wanted, quantity, lines)
    return {
        "velocity": v,
        "y": y,
        "runs": runs,
        "quantity": quantity,
        "columns": header,
        "sep": sep_used,
        "units": {c: (units_in_file[c] if units_in_file[c] is not None else "default") for c in wanted},
        "stated": units_in_file["velocity"] is not None,
        "velocity_kind": (
            "rotary"
            if units_in_file["velocity"] is not None and unit_key(units_in_file["velocity"]) in ROTARY
            else "linear"
        ),
        "lines": lines,
    }


def _is_number(s: str) -> bool:
    try:
        float(s)
    except ValueError:
        return False
    return True


def _looks_like_unit(s: str) -> bool:
    key = unit_key(s.strip("[]()"))
    return key in UNITS and key != ""


def _to_float(path: Path, col: str, cells: pd.Series, lines: np.ndarray) -> np.ndarray:
    """Cells -> float64; the first bad cell raises with its line and column."""
    x = pd.to_numeric(cells, errors="coerce").to_numpy(dtype=float)
    bad = ~np.isfinite(x)
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        raw = cells.iloc[i]
        where = f"{path}: line {int(lines[i])}, column '{col}'"
        low = raw.lower()
        if raw == "":
            raise InputDataError(f"{where}: missing value")
        if low in ("nan", "+nan", "-nan"):
            raise InputDataError(f"{where}: NaN")
        if low.lstrip("+-") in ("inf", "infinity"):
            raise InputDataError(f"{where}: infinite value")
        shown = repr(raw) if len(raw) <= 200 else f"{raw[:40]!r}... ({len(raw)} characters)"
        raise InputDataError(f"{where}: non-numeric value {shown}")
    return x
