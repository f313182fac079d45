"""Preprocessing of one rig run (``brakefiv-rig/1``) into a small xarray Dataset.

One file in, one file out (``PRE_RUN``), so that memory is bounded by one run. The
output holds, for that run (Wang et al. 2026, sec. 3.1-3.2):

* ``mu_v(sliding_speed)``: friction coefficient ``mu = T/(pads R F)`` binned over the
  sliding speed ``v_r`` [m s-1] (Fig. 6 and the identification input);
* ``rms_<signal>(speed_bin)``: windowed RMS of ``acc_tangential``, ``acc_normal`` and
  ``sound_pressure`` binned over speed [km/h] (Figs 3 and 5);
* ``<quantity>_t(t)``: window means on the time grid ``t`` [s] (mu, speed, sliding
  speed, normal force, friction power, disc temperature if recorded);
* ``psd_<signal>(frequency)``: Welch power spectral densities;
* ``stft_acc_tangential(stft_frequency, stft_time)``: spectrogram in dB (Fig. 4).

Definitions and thresholds are in ``docs/preprocessing.md``; every number comes from
:class:`brakefiv.preprocess.settings.Settings`.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from typing import Any

import numpy as np
import xarray as xr

from brakefiv.errors import RigFormatError
from brakefiv.preprocess import signals
from brakefiv.preprocess.settings import Settings

VIBRATION_SIGNALS: dict[str, tuple[str, str]] = {
    "acc_tangential": ("m s-2", "pad tangential acceleration"),
    "acc_normal": ("m s-2", "pad normal acceleration"),
    "sound_pressure": ("Pa", "microphone sound pressure"),
}
"""Signals whose RMS and PSD are computed: name -> (units, long name)."""

COPIED_ATTRS = (
    "ambient_temperature",
    "test_mode",
    "nominal_speed",
    "nominal_normal_force",
    "run",
    "friction_radius",
    "wheel_radius",
    "pads",
)
"""Global attributes copied from the rig file."""

FORMAT = "brakefiv-preprocessed-run/1"
"""Value of the global attribute ``format`` of a ``PRE_RUN`` file."""

__all__ = [
    "COPIED_ATTRS",
    "FORMAT",
    "VIBRATION_SIGNALS",
    "Analysis",
    "Channels",
    "analysis_window",
    "channels",
    "preprocess_run",
    "preprocess_run_file",
]


def _attr(ds: xr.Dataset, name: str) -> Any:
    v = ds.attrs[name]
    if isinstance(v, np.ndarray):
        v = v.reshape(()).item() if v.size == 1 else v
    if isinstance(v, np.generic):
        v = v.item()
    return v


def _da(values: Any, dims: tuple[str, ...], units: str, long_name: str) -> xr.DataArray:
    """A DataArray with CF-style ``units`` and ``long_name``."""
    return xr.DataArray(np.asarray(values), dims=dims, attrs={"units": units, "long_name": long_name})


# ---------------------------------------------------------------- inputs
@dataclass(frozen=True)
class Channels:
    """The channels and attributes of one rig run in SI-consistent float64 arrays.

    ``time`` [s], ``fs`` [Hz], ``speed`` [km/h], ``force`` (clamp force per pad) [N],
    ``torque`` [N m], ``sliding_speed`` ``v_r`` [m s-1], ``mu`` [1], ``power`` (friction
    power) [W], ``nominal_normal_force`` [N].
    """

    time: np.ndarray
    fs: float
    speed: np.ndarray
    force: np.ndarray
    torque: np.ndarray
    sliding_speed: np.ndarray
    mu: np.ndarray
    power: np.ndarray
    nominal_normal_force: float


def channels(ds: xr.Dataset) -> Channels:
    """Derived channels of a validated rig run (Wang et al. 2026, sec. 3.2).

    Parameters
    ----------
    ds
        A ``brakefiv-rig/1`` Dataset (:func:`brakefiv.rig.format.read_rig`).

    Returns
    -------
    Channels
        Time [s] and sampling rate [Hz] (:func:`brakefiv.rig.format.sample_rate`), speed
        [km/h], clamp force [N], torque [N m], sliding speed ``v_r`` [m s-1], ``mu =
        T/(pads R F)`` [1] and friction power ``T omega`` [W].
    """
    from brakefiv.rig.format import sample_rate

    time = np.asarray(ds["time"].values, dtype=np.float64)
    pads = int(_attr(ds, "pads"))
    radius = float(_attr(ds, "friction_radius"))
    wheel = float(_attr(ds, "wheel_radius"))
    speed = np.asarray(ds["speed"].values, dtype=np.float64)
    force = np.asarray(ds["normal_force"].values, dtype=np.float64)
    torque = np.asarray(ds["torque"].values, dtype=np.float64)
    return Channels(
        time=time,
        fs=sample_rate(ds["time"].values),
        speed=speed,
        force=force,
        torque=torque,
        sliding_speed=signals.sliding_speed(speed, radius, wheel),
        mu=signals.friction_coefficient(torque, force, pads, radius),
        power=torque * signals.disc_angular_speed(speed, wheel),
        nominal_normal_force=float(_attr(ds, "nominal_normal_force")),
    )


@dataclass(frozen=True)
class Analysis:
    """The analysed part of a run: brake ``onset`` (sample index), boolean ``mask`` of the
    analysed samples and the contiguous ``segment`` from the first to the last of them."""

    onset: int
    mask: np.ndarray
    segment: slice


def analysis_window(ch: Channels, settings: Settings, path: object = "<dataset>") -> Analysis:
    """Select the analysed samples: brake applied, transient over, sliding.

    A sample is analysed if it lies ``settings.transient`` [s] or more after the brake
    onset (first sample with clamp force >= ``onset_force_fraction`` x nominal), its
    clamp force is >= ``min_force_fraction`` x nominal and its sliding speed is >=
    ``min_sliding_speed`` [m s-1] (``docs/preprocessing.md``).

    Parameters
    ----------
    ch
        Channels of the run (:func:`channels`).
    settings
        Preprocessing parameters.
    path
        Name of the source, used in error messages.

    Returns
    -------
    Analysis
        Onset index, mask and segment of the analysed samples.

    Raises
    ------
    RigFormatError
        If the clamp force never reaches the onset threshold or no sample is left.
    """
    s = settings
    f_nom = ch.nominal_normal_force
    onset = signals.brake_onset_index(ch.force, s.onset_force_fraction * f_nom)
    if onset is None:
        raise RigFormatError(
            path,
            f"variable 'normal_force' never reaches the brake-onset threshold "
            f"{s.onset_force_fraction} x nominal_normal_force = {s.onset_force_fraction * f_nom:g} N "
            f"(max {ch.force.max():g} N)",
        )
    start = onset + s.samples(s.transient, ch.fs) if s.transient > 0 else onset
    idx = np.arange(ch.time.size)
    mask = (
        (idx >= start)
        & (ch.force >= s.min_force_fraction * f_nom)
        & (ch.sliding_speed >= s.min_sliding_speed)
    )
    if not mask.any():
        raise RigFormatError(
            path,
            f"no sample left to analyse after the brake onset at t = {ch.time[onset] - ch.time[0]:g} s + "
            f"{s.transient:g} s transient with sliding speed >= {s.min_sliding_speed:g} m/s",
        )
    valid = np.flatnonzero(mask)
    return Analysis(onset=int(onset), mask=mask, segment=slice(int(valid[0]), int(valid[-1]) + 1))


# ---------------------------------------------------------------- quantities
def _time_series(ds: xr.Dataset, ch: Channels, an: Analysis, s: Settings) -> tuple[np.ndarray, dict]:
    """Window means on the time grid ``t`` [s] (mu over analysed samples only)."""
    nt = s.samples(s.time_window, ch.fs)
    kt = signals.n_windows(ch.time.size, nt)
    # rounded to 1 ns so that runs of different lengths share exactly the same grid values
    # (fs estimated from different record lengths differs in the last bits)
    t_grid = np.round((np.arange(kt) + 0.5) * nt / ch.fs, 9)
    series: dict[str, xr.DataArray] = {
        "mu_t": _da(
            signals.masked_window_means(ch.mu, an.mask, nt, s.min_valid_fraction),
            ("t",),
            "1",
            "friction coefficient T/(pads R F), window mean over analysed samples",
        ),
        "speed_t": _da(
            signals.window_means(ch.speed, nt), ("t",), "km/h", "vehicle-equivalent speed, window mean"
        ),
        "sliding_speed_t": _da(
            signals.window_means(ch.sliding_speed, nt),
            ("t",),
            "m s-1",
            "disc-pad sliding speed at the friction radius, window mean",
        ),
        "normal_force_t": _da(
            signals.window_means(ch.force, nt), ("t",), "N", "clamp force on one pad, window mean"
        ),
        "friction_power_t": _da(
            signals.window_means(ch.power, nt),
            ("t",),
            "W",
            "friction power torque x disc angular speed, window mean",
        ),
    }
    if "disc_temperature" in ds.data_vars:
        series["disc_temperature_t"] = _da(
            signals.window_means(ds["disc_temperature"].values, nt),
            ("t",),
            "degC",
            "disc surface temperature, window mean",
        )
    return t_grid, series


def _mu_v(ch: Channels, an: Analysis, s: Settings) -> tuple[np.ndarray, dict]:
    """The mu-v curve: mu binned over the sliding speed (analysed samples)."""
    v_edges = s.sliding_speed_edges()
    mu_v, mu_n, mu_vmean = signals.binned_mean(
        ch.mu, ch.sliding_speed, v_edges, s.mu_v_min_samples, weights_mask=an.mask
    )
    return v_edges, {
        "mu_v": _da(mu_v, ("sliding_speed",), "1", "binned mean friction coefficient T/(pads R F)"),
        "mu_v_samples": _da(mu_n, ("sliding_speed",), "1", "number of samples in the sliding-speed bin"),
        "mu_v_sliding_speed": _da(
            mu_vmean, ("sliding_speed",), "m s-1", "mean sliding speed of the samples in the bin"
        ),
    }


def _rms(ds: xr.Dataset, ch: Channels, an: Analysis, s: Settings, path: object) -> tuple[np.ndarray, dict]:
    """Windowed RMS of the vibration signals binned over speed, and per-run totals."""
    nr = s.samples(s.rms_window, ch.fs)
    s_edges = s.speed_edges()
    win_ok = signals.window_all(an.mask, nr)
    win_speed = signals.window_means(ch.speed, nr)
    win_speed[~win_ok] = np.nan
    if not win_ok.any():
        raise RigFormatError(
            path, f"analysed part of the run holds no complete RMS window of {s.rms_window:g} s"
        )
    rms_vars: dict[str, xr.DataArray] = {}
    win_count = None
    for name, (units, long_name) in VIBRATION_SIGNALS.items():
        x = np.asarray(ds[name].values, dtype=np.float64)
        r = signals.window_rms(x, nr)
        rb, win_count = signals.binned_rms(r, win_speed, s_edges)
        rms_vars[f"rms_{name}"] = _da(rb, ("speed_bin",), units, f"RMS of {long_name} in the speed bin")
        rms_vars[f"rms_total_{name}"] = _da(
            np.sqrt(np.mean(r[win_ok] ** 2)),
            (),
            units,
            f"RMS of {long_name} over the analysed part of the run",
        )
    assert win_count is not None
    rms_vars["rms_window_count"] = _da(
        win_count, ("speed_bin",), "1", "number of RMS windows in the speed bin"
    )
    return s_edges, rms_vars


def _spectra(
    ds: xr.Dataset, ch: Channels, an: Analysis, s: Settings, path: object
) -> tuple[np.ndarray, dict, tuple[np.ndarray, np.ndarray]]:
    """Welch PSDs over the analysed segment and the STFT of ``acc_tangential`` (dB)."""
    seg = an.segment
    npsd = s.samples(s.psd_segment, ch.fs)
    if seg.stop - seg.start < npsd:
        raise RigFormatError(
            path,
            f"analysed part of the run ({(seg.stop - seg.start) / ch.fs:.3g} s) is shorter than one PSD "
            f"segment ({s.psd_segment:g} s)",
        )
    psd_vars: dict[str, xr.DataArray] = {}
    freq = None
    for name, (units, long_name) in VIBRATION_SIGNALS.items():
        x = np.asarray(ds[name].values, dtype=np.float64)[seg]
        freq, p = signals.welch_psd(x, ch.fs, npsd, s.psd_overlap, s.psd_window)
        psd_units = "m2 s-4 Hz-1" if units == "m s-2" else "Pa2 Hz-1"
        psd_vars[f"psd_{name}"] = _da(
            p, ("frequency",), psd_units, f"Welch power spectral density of {long_name}"
        )
    assert freq is not None
    acc_t = np.asarray(ds["acc_tangential"].values, dtype=np.float64)
    sf, st, sdb = signals.stft_power_db(
        acc_t,
        ch.fs,
        s.samples(s.stft_segment, ch.fs),
        s.samples(s.stft_hop, ch.fs),
        s.stft_window,
        s.stft_max_frequency,
    )
    psd_vars["stft_acc_tangential"] = _da(
        sdb.astype(np.float32),
        ("stft_frequency", "stft_time"),
        "dB",
        "short-time power spectral density of pad tangential acceleration, dB re 1 m2 s-4 Hz-1",
    )
    return freq, psd_vars, (sf, st)


def _coords(
    t_grid: np.ndarray,
    v_edges: np.ndarray,
    s_edges: np.ndarray,
    freq: np.ndarray,
    stft: tuple[np.ndarray, np.ndarray],
) -> dict[str, tuple]:
    """The coordinates of a ``PRE_RUN`` Dataset with their units and long names."""
    sf, st = stft
    return {
        "t": ("t", t_grid, {"units": "s", "long_name": "time since start of record (window centre)"}),
        "sliding_speed": (
            "sliding_speed",
            signals.bin_centres(v_edges),
            {"units": "m s-1", "long_name": "sliding speed at the friction radius, bin centre"},
        ),
        "sliding_speed_lower": (
            "sliding_speed",
            v_edges[:-1],
            {"units": "m s-1", "long_name": "sliding-speed bin lower edge"},
        ),
        "sliding_speed_upper": (
            "sliding_speed",
            v_edges[1:],
            {"units": "m s-1", "long_name": "sliding-speed bin upper edge"},
        ),
        "speed_bin": (
            "speed_bin",
            signals.bin_centres(s_edges),
            {"units": "km/h", "long_name": "vehicle-equivalent speed, bin centre"},
        ),
        "speed_bin_lower": (
            "speed_bin",
            s_edges[:-1],
            {"units": "km/h", "long_name": "speed bin lower edge"},
        ),
        "speed_bin_upper": ("speed_bin", s_edges[1:], {"units": "km/h", "long_name": "speed bin upper edge"}),
        "frequency": ("frequency", freq, {"units": "Hz", "long_name": "frequency"}),
        "stft_frequency": ("stft_frequency", sf, {"units": "Hz", "long_name": "STFT frequency"}),
        "stft_time": (
            "stft_time",
            st + 0.0,
            {"units": "s", "long_name": "time since start of record (STFT segment centre)"},
        ),
    }


# ---------------------------------------------------------------- one run
def preprocess_run(
    ds: xr.Dataset,
    settings: Settings,
    path: object = "<dataset>",
    condition_temperature: float | None = None,
) -> xr.Dataset:
    """Preprocess one validated rig run.

    Parameters
    ----------
    ds
        A Dataset in the ``brakefiv-rig/1`` format (as returned by
        :func:`brakefiv.rig.format.read_rig`).
    settings
        Preprocessing parameters.
    path
        Name of the source, used in error messages.
    condition_temperature
        Nominal ambient temperature [degC] of the run's condition (the label of
        :func:`brakefiv.rig.format.temperature_groups`). When it differs from the file's
        measured ``ambient_temperature``, the output carries the nominal value as
        ``ambient_temperature`` and the measured one as ``measured_ambient_temperature``.

    Returns
    -------
    xr.Dataset
        Per-run results (see module docstring) with CF-style ``units``/``long_name``.

    Raises
    ------
    RigFormatError
        If the clamp force never reaches the brake-onset threshold, or the analysed
        part of the run is shorter than one PSD/RMS window.
    """
    ch = channels(ds)
    an = analysis_window(ch, settings, path)
    t_grid, series = _time_series(ds, ch, an, settings)
    v_edges, mu_vars = _mu_v(ch, an, settings)
    s_edges, rms_vars = _rms(ds, ch, an, settings, path)
    freq, spectra, stft = _spectra(ds, ch, an, settings, path)
    time, seg = ch.time, an.segment
    out = xr.Dataset(
        {
            **series,
            **mu_vars,
            **rms_vars,
            **spectra,
            "brake_onset_time": _da(
                time[an.onset] - time[0], (), "s", "brake onset (clamp force threshold) since start of record"
            ),
            "analysis_start_time": _da(
                time[seg.start] - time[0], (), "s", "first analysed sample since start of record"
            ),
            "analysis_end_time": _da(
                time[seg.stop - 1] - time[0], (), "s", "last analysed sample since start of record"
            ),
            "sampling_rate": _da(ch.fs, (), "Hz", "sampling rate of the rig record"),
        },
        coords=_coords(t_grid, v_edges, s_edges, freq, stft),
    )
    out.attrs = {k: _attr(ds, k) for k in COPIED_ATTRS}
    if condition_temperature is not None and float(condition_temperature) != float(
        out.attrs["ambient_temperature"]
    ):
        out.attrs["measured_ambient_temperature"] = out.attrs["ambient_temperature"]
        out.attrs["ambient_temperature"] = float(condition_temperature)
    out.attrs["format"] = FORMAT
    out.attrs["preprocess_settings"] = settings.to_json()
    return out


def preprocess_run_file(
    rig_path: str | os.PathLike[str],
    out_path: str | os.PathLike[str],
    settings: Settings,
    campaign: str,
    condition_temperature: float | None = None,
) -> xr.Dataset:
    """Read, validate and preprocess one rig file; write the result to ``out_path``.

    Parameters
    ----------
    rig_path
        The ``brakefiv-rig/1`` file of the run.
    out_path
        The ``PRE_RUN`` NetCDF file written (atomically).
    settings
        Preprocessing parameters.
    campaign
        Campaign name, stored as the ``campaign`` attribute.
    condition_temperature
        Nominal ambient temperature [degC] of the condition (see :func:`preprocess_run`).

    Returns
    -------
    xr.Dataset
        The Dataset written.

    Raises
    ------
    RigFormatError
        Reading goes through :func:`brakefiv.rig.format.read_rig` (names the file); the
        analysis errors of :func:`preprocess_run`. Nothing is written on error.
    """
    from brakefiv.io import write_netcdf
    from brakefiv.rig.format import read_rig

    ds = read_rig(rig_path)
    out = preprocess_run(ds, settings, rig_path, condition_temperature)
    ds.close()
    out.attrs["campaign"] = campaign
    write_netcdf(out, out_path)
    return out
