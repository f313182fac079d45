"""The calibration's view of a preprocessed stop condition file (``brakefiv-preprocessed-condition/1``).

:func:`read_condition` reads what the calibration needs (named errors for what is missing),
:func:`stop_data` builds the data one estimate sees from a set of runs (the training runs, a
bootstrap resample or a fold of them).
"""

from __future__ import annotations

import json
import math
import os
import warnings
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
import xarray as xr

from brakefiv.calibrate.fit import StopData, octave_groups
from brakefiv.calibrate.model import StopGeometry, sub_speeds
from brakefiv.calibrate.modes import dominant_peak, fit_mode, tangential_peak
from brakefiv.errors import InputDataError
from brakefiv.split import heldout_split

__all__ = [
    "MODE_BAND_REFINEMENT",
    "Condition",
    "read_condition",
    "fit_band",
    "geometry",
    "normal_mode",
    "mode_band",
    "starts",
    "stop_data",
]

#: the PSD's bands are this many times finer inside the mode band (the mode's width is there)
MODE_BAND_REFINEMENT = 4.0


@dataclass
class Condition:
    """Arrays of one stop condition (all runs) and its rig numbers."""

    path: str
    runs: np.ndarray  # run numbers
    nominal_force: np.ndarray  # per run [N]
    f: np.ndarray  # Welch grid [Hz]
    psd: np.ndarray  # (run, f) acc_tangential [m2 s-4 Hz-1]
    psd_normal: np.ndarray | None  # (run, f) acc_normal
    rms: np.ndarray  # (run, bin) [m s-2], 0 where no window
    windows: np.ndarray  # (run, bin) RMS windows
    speed: np.ndarray  # bin centres [km/h]
    lower: np.ndarray
    upper: np.ndarray
    span: tuple[float, float]  # speeds the records cover [km/h]
    rms_window: float  # [s]
    psd_segment: float  # [s]
    psd_overlap: float
    psd_window: str
    friction_radius: float
    wheel_radius: float
    clamp_force: float
    nominal_speed: float
    sampling_rate: float
    ambient_temperature: float

    @property
    def df(self) -> float:
        """Welch bin width [Hz]."""
        return float(np.median(np.diff(self.f)))

    def train_mask(self, every: int) -> np.ndarray:
        held = heldout_split(self.runs, self.nominal_force, int(every))
        if held.all():
            raise InputDataError(
                f"{self.path}: no training run left after the held-out split "
                f"(calibrate.heldout_every={every})"
            )
        return ~held


def _settings(ds: xr.Dataset) -> dict[str, Any]:
    try:
        return json.loads(ds.attrs.get("preprocess_settings", "{}") or "{}")
    except ValueError:
        return {}


def _open_condition(src: str) -> xr.Dataset:
    """The condition file ``src``, loaded, after the check that it holds the variables and global
    attributes :func:`read_condition` reads (InputDataError naming the first one missing)."""
    try:
        with xr.open_dataset(src) as ds:
            ds = ds.load()
    except (OSError, ValueError) as exc:
        raise InputDataError(f"{src}: cannot read condition file ({exc})") from exc
    for var in ("psd_acc_tangential", "rms_acc_tangential", "rms_window_count", "sampling_rate"):
        if var not in ds:
            raise InputDataError(f"{src}: missing variable {var!r}")
    for key in (
        "friction_radius",
        "wheel_radius",
        "nominal_normal_force",
        "nominal_speed",
        "ambient_temperature",
    ):
        if key not in ds.attrs:
            raise InputDataError(f"{src}: missing global attribute {key!r}")
    return ds


def _speed_bins(ds: xr.Dataset, speed: np.ndarray) -> tuple[np.ndarray, np.ndarray, tuple[float, float]]:
    """The lower and upper edges of the speed bins (the file's, else halfway between the bin
    centres ``speed``) and the speed span of the stops (of ``speed_t`` where the file has it,
    else of the bin centres)."""
    if "speed_bin_lower" in ds.variables and "speed_bin_upper" in ds.variables:
        lower = np.asarray(ds["speed_bin_lower"].values, dtype=float)
        upper = np.asarray(ds["speed_bin_upper"].values, dtype=float)
    elif speed.size >= 2:
        mid = 0.5 * (speed[1:] + speed[:-1])
        lower = np.concatenate([[speed[0] - (mid[0] - speed[0])], mid])
        upper = np.concatenate([mid, [speed[-1] + (speed[-1] - mid[-1])]])
    else:
        lower, upper = speed.copy(), speed.copy()
    span = (float(np.min(speed)), float(np.max(speed)))
    if "speed_t" in ds:
        vt = np.asarray(ds["speed_t"].values, dtype=float)
        vt = vt[np.isfinite(vt)]
        if vt.size:
            span = (float(vt.min()), float(vt.max()))
    return lower, upper, span


def read_condition(path: str | os.PathLike[str], cfg: Mapping[str, Any]) -> Condition:
    """Read a stop condition file; InputDataError naming the file and the variable or attribute
    it lacks. ``cfg`` gives the RMS window and Welch segment of files without
    ``preprocess_settings``.

    Parameters
    ----------
    path : str or os.PathLike
        Per-condition preprocessed stop file.
    cfg : Mapping
        The ``calibrate:`` section (RMS window and Welch segment of older files).

    Returns
    -------
    Condition
        Runs, RMS and PSD per run, geometry and settings of the stop condition.
    """
    src = os.fspath(path)
    ds = _open_condition(src)
    runs = np.asarray(ds["run"].values, dtype=int)
    if "nominal_normal_force_run" in ds:
        fnom = np.asarray(ds["nominal_normal_force_run"].values, dtype=float)
    else:
        fnom = np.full(runs.size, float(ds.attrs["nominal_normal_force"]))
    f = np.asarray(ds["frequency"].values, dtype=float)
    speed = np.asarray(ds["speed_bin"].values, dtype=float)
    psd = np.asarray(ds["psd_acc_tangential"].transpose("run", "frequency").values, dtype=float)
    rms = np.asarray(ds["rms_acc_tangential"].transpose("run", "speed_bin").values, dtype=float)
    win = np.asarray(ds["rms_window_count"].transpose("run", "speed_bin").values, dtype=float)
    win = np.where(np.isfinite(win) & np.isfinite(rms), win, 0.0)
    rms = np.where(win > 0, rms, 0.0)
    lower, upper, span = _speed_bins(ds, speed)
    st = _settings(ds)
    pn = None
    if "psd_acc_normal" in ds:
        pn = np.asarray(ds["psd_acc_normal"].transpose("run", "frequency").values, dtype=float)
    fs = float(np.nanmedian(ds["sampling_rate"].values))
    if not (math.isfinite(fs) and fs > 0):
        raise InputDataError(f"{src}: variable 'sampling_rate' must be positive, got {fs!r}")
    return Condition(
        path=src,
        runs=runs,
        nominal_force=fnom,
        f=f,
        psd=psd,
        psd_normal=pn,
        rms=rms,
        windows=win,
        speed=speed,
        lower=lower,
        upper=upper,
        span=span,
        rms_window=float(st.get("rms_window", st.get("rms", {}).get("window", cfg["rms_window"]))),
        psd_segment=float(st.get("psd_segment", st.get("psd", {}).get("segment", cfg["psd_segment"]))),
        psd_overlap=float(st.get("psd_overlap", st.get("psd", {}).get("overlap", 0.5))),
        psd_window=str(st.get("psd_window", st.get("psd", {}).get("window", "hann"))),
        friction_radius=float(ds.attrs["friction_radius"]),
        wheel_radius=float(ds.attrs["wheel_radius"]),
        clamp_force=float(ds.attrs["nominal_normal_force"]),
        nominal_speed=float(ds.attrs["nominal_speed"]),
        sampling_rate=fs,
        ambient_temperature=float(ds.attrs["ambient_temperature"]),
    )


def fit_band(cond: Condition, cfg: Mapping[str, Any]) -> tuple[float, float]:
    """The fit and forcing band [Hz]: ``band.min_frequency`` .. ``band.max_fraction`` x sampling
    rate (below a rig's anti-alias filter), within the Welch grid."""
    lo = max(float(cfg["band"]["min_frequency"]), float(cond.f[1]) if cond.f.size > 1 else 0.0)
    hi = min(float(cfg["band"]["max_fraction"]) * cond.sampling_rate, float(cond.f[-1]))
    if hi <= 2.0 * lo:
        raise InputDataError(
            f"{cond.path}: fit band {lo:g}-{hi:g} Hz too narrow (calibrate.band: min_frequency and "
            f"max_fraction x sampling rate {cond.sampling_rate:g} Hz)"
        )
    return lo, hi


def geometry(cond: Condition, rows: np.ndarray, mass: float, subdivisions: int) -> StopGeometry:
    """The speed bins as the runs ``rows`` saw them: speeds per bin, time per run and fraction.

    Parameters
    ----------
    cond : Condition
        The stop condition (:func:`read_condition`).
    rows : numpy.ndarray
        Indices of the runs (usually the training runs).
    mass : float
        Pad mass [kg].
    subdivisions : int
        Speed points per bin.

    Returns
    -------
    StopGeometry
        Speeds per bin [km/h], time per run and fraction, for the runs ``rows``.
    """
    win = cond.windows[rows]
    n_runs = max(int(np.sum(np.any(win > 0, axis=1))), 1)
    total = np.sum(win, axis=0)
    return StopGeometry(
        v_bin=cond.speed,
        v_sub=sub_speeds(cond.lower, cond.upper, cond.span, int(subdivisions)),
        bin_time=total / n_runs * cond.rms_window,
        tau=total / max(float(np.sum(total)), 1.0),
        friction_radius=cond.friction_radius,
        wheel_radius=cond.wheel_radius,
        clamp_force=cond.clamp_force,
        mass=float(mass),
        v_ref=cond.nominal_speed,
    )


def _nanmean(x: np.ndarray, axis: int = 0) -> np.ndarray:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        return np.nanmean(x, axis=axis)


def normal_mode(
    cond: Condition, rows: np.ndarray, cfg: Mapping[str, Any], exclude: float | None = None
) -> tuple[float, float] | None:
    """``(f_nn, zeta_n)`` of the normal mode from the runs' mean ``acc_normal`` PSD (a single
    SDOF fit around its highest peak, or its highest peak more than 3 % from ``exclude`` [Hz]:
    a normal accelerometer also sees the tangential mode), None without a usable normal channel."""
    if cond.psd_normal is None:
        return None
    pn = _nanmean(cond.psd_normal[rows])
    if not (np.isfinite(pn).any() and np.nanmax(pn) > 0):
        return None
    pk = cfg["peak"]
    try:
        if exclude is None:
            fpn = dominant_peak(cond.f, pn, pk["min_frequency"], pk["max_frequency"])
        else:
            from scipy.signal import find_peaks

            sel = (cond.f >= pk["min_frequency"]) & (cond.f <= pk["max_frequency"]) & (pn > 0)
            ff, pp = cond.f[sel], 10.0 * np.log10(pn[sel])
            idx, _ = find_peaks(pp, prominence=float(pk["prominence_db"]))
            idx = [i for i in idx if abs(ff[i] - exclude) > 0.03 * exclude]
            if not idx:
                return None
            fpn = float(ff[max(idx, key=lambda i: pp[i])])
        band = mode_band(fpn, fpn, cfg, cond.sampling_rate)
        nfit = fit_mode(cond.f, pn, fpn, band)
    except InputDataError:
        return None
    return nfit["frequency"], nfit["damping_ratio"]


def mode_band(lo_f: float, hi_f: float, cfg: Mapping[str, Any], fs: float) -> tuple[float, float]:
    """The mode band [Hz]: ``mode_band.low x lo_f .. mode_band.high x hi_f`` below the cap."""
    mb = cfg["mode_band"]
    lo = float(mb["low"]) * lo_f
    hi = min(float(mb["high"]) * hi_f, float(cfg["band"]["max_fraction"]) * fs)
    if hi <= lo:
        raise InputDataError(f"peak {hi_f:g} Hz too close to the band cap for a mode fit")
    return lo, hi


def _start(
    cond: Condition, psd: np.ndarray, cfg: Mapping[str, Any], f_t: float, normal: tuple[float, float] | None
) -> dict[str, Any]:
    pk = cfg["peak"]
    f_dom = dominant_peak(cond.f, psd, pk["min_frequency"], pk["max_frequency"])
    lo_f = min(f_t, f_dom, normal[0]) if normal else min(f_t, f_dom)
    hi_f = max(f_t, f_dom, normal[0]) if normal else max(f_t, f_dom)
    mband = mode_band(lo_f, hi_f, cfg, cond.sampling_rate)
    single = fit_mode(cond.f, psd, f_t, mband, normal)
    return {
        "normal": normal,
        "frequency": single["frequency"],
        "damping_ratio": single["damping_ratio"],
        "ratio": single["ratio"] if normal else 0.0,
        "dominant_frequency": f_dom,
        "tangential_peak": f_t,
        "mode_band": mband,
        "single_sdof": single,
    }


def starts(
    cond: Condition, rows: np.ndarray, cfg: Mapping[str, Any], psd: np.ndarray | None = None
) -> list[dict[str, Any]]:
    """The candidate assignments of the peaks to the pad's tangential mode and the normal mode's
    imprint, each with a single-SDOF start fit (the calibration keeps the one its first fit
    explains best, :func:`brakefiv.calibrate.condition.calibrate_condition`):

    1. the normal mode at the normal channel's highest peak, the tangential mode at the highest
       tangential peak of ``peak.prominence_db`` beside its imprint (or, without one, the
       tangential PSD's dominant peak and no imprint) — where the normal channel sees mostly
       the normal mode;
    2. the tangential mode at the tangential PSD's dominant peak, the normal mode at the normal
       channel's highest peak away from it — where the normal channel sees the tangential
       mode best (a self-exciting pad, say);
    3. the dominant peak and no imprint.
    """
    if psd is None:
        psd = _nanmean(cond.psd[rows])
    pk = cfg["peak"]
    f_dom = dominant_peak(cond.f, psd, pk["min_frequency"], pk["max_frequency"])
    out: list[dict[str, Any]] = []
    normal = normal_mode(cond, rows, cfg)
    f_peak = tangential_peak(
        cond.f, psd, pk["min_frequency"], pk["max_frequency"], normal, float(pk["prominence_db"])
    )
    if f_peak is not None and normal is not None:
        out.append(_start(cond, psd, cfg, f_peak, normal))
    other = normal_mode(cond, rows, cfg, exclude=f_dom)
    if other is not None:
        out.append(_start(cond, psd, cfg, f_dom, other))
    out.append(_start(cond, psd, cfg, f_dom, None))
    uniq: list[dict[str, Any]] = []
    for c in out:
        key = (round(c["tangential_peak"]), None if c["normal"] is None else round(c["normal"][0], -1))
        if all(
            key != (round(u["tangential_peak"]), None if u["normal"] is None else round(u["normal"][0], -1))
            for u in uniq
        ):
            uniq.append(c)
    return uniq


def stop_data(
    cond: Condition, rows: np.ndarray, cfg: Mapping[str, Any], start: dict[str, Any] | None = None
) -> tuple[StopData, dict[str, Any]]:
    """The data of one estimate from the runs ``rows`` (indices into ``cond.runs``, repeats allowed).

    ``start`` (one of :func:`starts`) fixes the peak decisions and the normal mode, so that
    every subset of runs fits the same model; default: the first of :func:`starts`.
    """
    band = fit_band(cond, cfg)
    sel = (cond.f >= band[0]) & (cond.f <= band[1])
    psd = _nanmean(cond.psd[rows])
    if not np.all(np.isfinite(psd[sel]) & (psd[sel] > 0)):
        bad = np.flatnonzero(~(np.isfinite(psd[sel]) & (psd[sel] > 0)))
        raise InputDataError(
            f"{cond.path}: psd_acc_tangential is not positive and finite at {cond.f[sel][bad[0]]:g} Hz "
            "(inside the fit band)"
        )
    win = cond.windows[rows]
    rms = cond.rms[rows]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        rms2 = np.nanmean(np.where(win > 0, rms**2, np.nan), axis=0)
    energy = np.nansum(rms**2 * win, axis=0)
    geom = geometry(cond, rows, cfg["pad_mass"], cfg["speed_subdivisions"])
    if start is None:
        start = starts(cond, rows, cfg, psd)[0]
    normal = start["normal"]
    return StopData(
        geom=geom,
        f=cond.f[sel],
        df=cond.df,
        window=cond.psd_window,
        band=band,
        log_psd=np.log(psd[sel]),
        groups=octave_groups(
            cond.f[sel], float(cfg["psd_bands_per_octave"]), tuple(start["mode_band"]), MODE_BAND_REFINEMENT
        ),
        rms2=rms2,
        energy=energy,
        normal=None if normal is None else (float(normal[0]), float(normal[1])),
        fn_start=float(start["frequency"]),
        zeta_start=float(start["damping_ratio"]),
        rho_start=max(float(start.get("ratio", 0.0)), 1e-4),
        rms_mask=None if start.get("rms_mask") is None else np.asarray(start["rms_mask"], dtype=bool),
    ), start
