"""Load the transcribed tables of paper B (Hassan et al. 2016) from ``resources/``.

The CSV files ``resources/paperB_table1.csv`` ... ``paperB_table7.csv`` are reference
inputs transcribed from the paper (sources in ``resources/paperB_README.md``). Every
loader checks the columns and values it relies on and raises :class:`PaperBTableError`
naming the file and the column on bad input. Nothing computed by the pipeline is
ever read from these files except where a function says "reference value".
"""

from __future__ import annotations

import os
from dataclasses import dataclass

import numpy as np
import pandas as pd

from brakefiv.errors import InputDataError

__all__ = [
    "SPEEDS",
    "PaperBTableError",
    "load_ema",
    "load_speeds",
    "load_modes",
    "load_table4",
    "load_points",
    "PadParameters",
    "load_pad",
    "load_dynamometer",
]

#: the four rotational speeds of paper B (Table 2) in order
SPEEDS = ("R1", "R2", "R3", "R4")


class PaperBTableError(InputDataError):
    """A transcribed paper B table is missing a column or holds an invalid value."""

    def __init__(self, path: object, problem: str) -> None:
        self.path = str(path)
        super().__init__(f"{self.path}: {problem}")


def _read(path: str | os.PathLike[str], columns: dict[str, str]) -> pd.DataFrame:
    """Read a CSV and check that ``columns`` (name -> 'float'|'int'|'str') exist and parse."""
    try:
        df = pd.read_csv(path)
    except (OSError, pd.errors.ParserError, pd.errors.EmptyDataError) as exc:
        raise PaperBTableError(path, f"cannot read CSV ({exc})") from exc
    for col, kind in columns.items():
        if col not in df.columns:
            raise PaperBTableError(path, f"missing column {col!r} (has {list(df.columns)})")
        if kind in ("float", "int"):
            vals = pd.to_numeric(df[col], errors="coerce")
            if vals.isna().any():
                row = int(np.flatnonzero(vals.isna().to_numpy())[0])
                raise PaperBTableError(path, f"column {col!r} row {row}: not a number")
            df[col] = vals.astype(float if kind == "float" else int)
        else:
            df[col] = df[col].astype(str)
    return df


def load_ema(path: str | os.PathLike[str]) -> pd.DataFrame:
    """Table 1: EMA modes n, ``frequency_hz`` [Hz] and ``amplitude_m`` [m].

    Parameters
    ----------
    path : str or os.PathLike
        ``resources/paperB_table1.csv``.

    Returns
    -------
    pandas.DataFrame
        Columns ``n``, ``frequency_hz``, ``amplitude_m``.
    """
    df = _read(path, {"n": "int", "frequency_hz": "float", "amplitude_m": "float"})
    if (df["frequency_hz"] <= 0).any() or (df["amplitude_m"] <= 0).any():
        raise PaperBTableError(path, "columns 'frequency_hz' and 'amplitude_m' must be > 0")
    return df.sort_values("n").reset_index(drop=True)


def load_speeds(path: str | os.PathLike[str]) -> dict[str, float]:
    """Table 2: rotational frequencies R1..R4 [rad/s] as ``{name: omega}``.

    Parameters
    ----------
    path : str or os.PathLike
        ``resources/paperB_table2.csv``.

    Returns
    -------
    dict
        Speed name -> rotation [rad/s].
    """
    df = _read(path, {"speed": "str", "omega_rad_s": "float"})
    out = dict(zip(df["speed"], df["omega_rad_s"], strict=True))
    missing = [s for s in SPEEDS if s not in out]
    if missing:
        raise PaperBTableError(path, f"column 'speed' lacks {missing}")
    if any(v <= 0 for v in out.values()):
        raise PaperBTableError(path, "column 'omega_rad_s' must be > 0")
    return out


def load_modes(path: str | os.PathLike[str]) -> pd.DataFrame:
    """Table 3 (reference): n, disc mode order, waves, wavelength [m], wavenumber [rad/m]."""
    return _read(
        path,
        {
            "n": "int",
            "mode": "int",
            "waves": "float",
            "wavelength_m": "float",
            "wavenumber_rad_m": "float",
        },
    )


def load_table4(path: str | os.PathLike[str]) -> pd.DataFrame:
    """Table 4 (reference): the paper's simulated disc peak frequencies per speed [Hz]."""
    cols = {"n": "int", "ema_hz": "float"} | {f"{s}_hz": "float" for s in SPEEDS}
    return _read(path, cols)


def load_points(path: str | os.PathLike[str]) -> np.ndarray:
    """Table 5: the 18 points u [m] on the pad, sorted.

    Parameters
    ----------
    path : str or os.PathLike
        ``resources/paperB_table5.csv``.

    Returns
    -------
    numpy.ndarray
        Points u [m], sorted.
    """
    df = _read(path, {"point": "int", "u_m": "float"})
    u = df.sort_values("point")["u_m"].to_numpy()
    if np.any(np.diff(u) <= 0):
        raise PaperBTableError(path, "column 'u_m' must increase with 'point'")
    return u


@dataclass(frozen=True)
class PadParameters:
    """Pad constants of paper B Table 6 (SI units)."""

    x_a: float  #: piston point a [m]
    x_b: float  #: piston point b [m]
    pressure: float  #: brake pressure [Pa]
    piston_area: float  #: piston area [m2]
    k_p: float  #: pad (foundation) stiffness coefficient, used per unit length [N m-2]
    c_d: float  #: pad damping constant, used per unit length [N s m-2]
    length: float  #: pad length L [m]
    mass: float  #: stated pad mass [kg]
    density: float  #: rho [kg m-3]
    area: float  #: cross-section A_cs [m2]
    youngs_modulus: float  #: E [Pa]
    second_moment: float  #: I [m4]
    mu: float  #: friction coefficient [1]

    @property
    def rho_a(self) -> float:
        """Mass per unit length rho*A_cs [kg/m]."""
        return self.density * self.area

    @property
    def ei(self) -> float:
        """Bending stiffness E*I [N m2]."""
        return self.youngs_modulus * self.second_moment


def load_pad(path: str | os.PathLike[str]) -> PadParameters:
    """Table 6: pad parameters (keys as in :class:`PadParameters`).

    Parameters
    ----------
    path : str or os.PathLike
        ``resources/paperB_table6.csv``.

    Returns
    -------
    PadParameters
        The pad's parameters.
    """
    df = _read(path, {"key": "str", "value": "float"})
    vals = dict(zip(df["key"], df["value"], strict=True))
    names = list(PadParameters.__dataclass_fields__)
    missing = [k for k in names if k not in vals]
    if missing:
        raise PaperBTableError(path, f"column 'key' lacks {missing}")
    return PadParameters(**{k: float(vals[k]) for k in names})


def load_dynamometer(path: str | os.PathLike[str]) -> pd.DataFrame:
    """Table 7 (reference): experimental lines [Hz], the paper's predictions and errors.

    Parameters
    ----------
    path : str or os.PathLike
        ``resources/paperB_table7.csv``.

    Returns
    -------
    pandas.DataFrame
        Columns ``speed``, ``n``, ``experiment_hz``, ``prediction_hz``, the printed errors.
    """
    df = _read(
        path,
        {
            "speed": "str",
            "n": "int",
            "experiment_hz": "float",
            "prediction_hz": "float",
            "error_percent": "float",
            "average_percent_printed": "float",
        },
    )
    bad = sorted(set(df["speed"]) - set(SPEEDS))
    if bad:
        raise PaperBTableError(path, f"column 'speed' has unknown speeds {bad}")
    return df
