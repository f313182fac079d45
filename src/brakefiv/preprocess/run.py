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


def preprocess_run(ds: xr.Dataset, settings: Settings, path: object = "<dataset>") -> xr.Dataset:
    """Preprocess one validated rig run.

    Parameters
    ----------
    ds:
        A Dataset in the ``brakefiv-rig/1`` format (as returned by
        :func:`brakefiv.rig.format.read_rig`).
    settings:
        Preprocessing parameters.
    path:
        Name of the source, used in error messages.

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
    s = settings
    time = np.asarray(ds["time"].values, dtype=np.float64)
    n = time.size
    fs = (n - 1) / (time[-1] - time[0])
    pads = int(_attr(ds, "pads"))
    radius = float(_attr(ds, "friction_radius"))
    wheel = float(_attr(ds, "wheel_radius"))
    f_nom = float(_attr(ds, "nominal_normal_force"))

    speed = np.asarray(ds["speed"].values, dtype=np.float64)
    force = np.asarray(ds["normal_force"].values, dtype=np.float64)
    torque = np.asarray(ds["torque"].values, dtype=np.float64)
    v_r = signals.sliding_speed(speed, radius, wheel)
    mu = signals.friction_coefficient(torque, force, pads, radius)
    power = torque * signals.disc_angular_speed(speed, wheel)

    # ---- analysis mask: brake applied, transient over, sliding
    onset = signals.brake_onset_index(force, s.onset_force_fraction * f_nom)
    if onset is None:
        raise RigFormatError(
            path,
            f"variable 'normal_force' never reaches the brake-onset threshold "
            f"{s.onset_force_fraction} x nominal_normal_force = {s.onset_force_fraction * f_nom:g} N "
            f"(max {force.max():g} N)",
        )
    start = onset + s.samples(s.transient, fs) if s.transient > 0 else onset
    idx = np.arange(n)
    mask = (idx >= start) & (force >= s.min_force_fraction * f_nom) & (v_r >= s.min_sliding_speed)
    if not mask.any():
        raise RigFormatError(
            path,
            f"no sample left to analyse after the brake onset at t = {time[onset]:g} s + "
            f"{s.transient:g} s transient with sliding speed >= {s.min_sliding_speed:g} m/s",
        )
    valid = np.flatnonzero(mask)
    seg = slice(int(valid[0]), int(valid[-1]) + 1)

    # ---- time grid (window means)
    nt = s.samples(s.time_window, fs)
    kt = signals.n_windows(n, nt)
    # rounded to 1 ns so that runs of different lengths share exactly the same grid values
    # (fs estimated from different record lengths differs in the last bits)
    t_grid = np.round((np.arange(kt) + 0.5) * nt / fs, 9)
    series: dict[str, xr.DataArray] = {
        "mu_t": _da(
            signals.masked_window_means(mu, mask, nt, s.min_valid_fraction),
            ("t",),
            "1",
            "friction coefficient T/(pads R F), window mean over analysed samples",
        ),
        "speed_t": _da(
            signals.window_means(speed, nt), ("t",), "km/h", "vehicle-equivalent speed, window mean"
        ),
        "sliding_speed_t": _da(
            signals.window_means(v_r, nt),
            ("t",),
            "m s-1",
            "disc-pad sliding speed at the friction radius, window mean",
        ),
        "normal_force_t": _da(
            signals.window_means(force, nt), ("t",), "N", "clamp force on one pad, window mean"
        ),
        "friction_power_t": _da(
            signals.window_means(power, nt),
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

    # ---- mu-v curve
    v_edges = s.sliding_speed_edges()
    mu_v, mu_n, mu_vmean = signals.binned_mean(mu, v_r, v_edges, s.mu_v_min_samples, weights_mask=mask)

    # ---- windowed RMS against speed
    nr = s.samples(s.rms_window, fs)
    s_edges = s.speed_edges()
    win_ok = signals.window_all(mask, nr)
    win_speed = signals.window_means(speed, nr)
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

    # ---- spectra
    npsd = s.samples(s.psd_segment, fs)
    if seg.stop - seg.start < npsd:
        raise RigFormatError(
            path,
            f"analysed part of the run ({(seg.stop - seg.start) / fs:.3g} s) is shorter than one PSD "
            f"segment ({s.psd_segment:g} s)",
        )
    psd_vars: dict[str, xr.DataArray] = {}
    freq = None
    for name, (units, long_name) in VIBRATION_SIGNALS.items():
        x = np.asarray(ds[name].values, dtype=np.float64)[seg]
        freq, p = signals.welch_psd(x, fs, npsd, s.psd_overlap, s.psd_window)
        psd_units = "m2 s-4 Hz-1" if units == "m s-2" else "Pa2 Hz-1"
        psd_vars[f"psd_{name}"] = _da(
            p, ("frequency",), psd_units, f"Welch power spectral density of {long_name}"
        )
    assert freq is not None
    acc_t = np.asarray(ds["acc_tangential"].values, dtype=np.float64)
    sf, st, sdb = signals.stft_power_db(
        acc_t,
        fs,
        s.samples(s.stft_segment, fs),
        s.samples(s.stft_hop, fs),
        s.stft_window,
        s.stft_max_frequency,
    )

    out = xr.Dataset(
        {
            **series,
            "mu_v": _da(mu_v, ("sliding_speed",), "1", "binned mean friction coefficient T/(pads R F)"),
            "mu_v_samples": _da(mu_n, ("sliding_speed",), "1", "number of samples in the sliding-speed bin"),
            "mu_v_sliding_speed": _da(
                mu_vmean, ("sliding_speed",), "m s-1", "mean sliding speed of the samples in the bin"
            ),
            **rms_vars,
            **psd_vars,
            "stft_acc_tangential": _da(
                sdb.astype(np.float32),
                ("stft_frequency", "stft_time"),
                "dB",
                "short-time power spectral density of pad tangential acceleration, dB re 1 m2 s-4 Hz-1",
            ),
            "brake_onset_time": _da(
                time[onset] - time[0], (), "s", "brake onset (clamp force threshold) since start of record"
            ),
            "analysis_start_time": _da(
                time[seg.start] - time[0], (), "s", "first analysed sample since start of record"
            ),
            "analysis_end_time": _da(
                time[seg.stop - 1] - time[0], (), "s", "last analysed sample since start of record"
            ),
            "sampling_rate": _da(fs, (), "Hz", "sampling rate of the rig record"),
        },
        coords={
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
            "speed_bin_upper": (
                "speed_bin",
                s_edges[1:],
                {"units": "km/h", "long_name": "speed bin upper edge"},
            ),
            "frequency": ("frequency", freq, {"units": "Hz", "long_name": "frequency"}),
            "stft_frequency": ("stft_frequency", sf, {"units": "Hz", "long_name": "STFT frequency"}),
            "stft_time": (
                "stft_time",
                st + 0.0,
                {"units": "s", "long_name": "time since start of record (STFT segment centre)"},
            ),
        },
    )
    out.attrs = {k: _attr(ds, k) for k in COPIED_ATTRS}
    out.attrs["format"] = FORMAT
    out.attrs["preprocess_settings"] = settings.to_json()
    return out


def preprocess_run_file(
    rig_path: str | os.PathLike[str], out_path: str | os.PathLike[str], settings: Settings, campaign: str
) -> xr.Dataset:
    """Read, validate and preprocess one rig file; write the result to ``out_path``.

    Reading goes through :func:`brakefiv.rig.format.read_rig` (raises
    :class:`RigFormatError` naming the file). Nothing is written on error.
    """
    from brakefiv.io import write_netcdf
    from brakefiv.rig.format import read_rig

    ds = read_rig(rig_path)
    out = preprocess_run(ds, settings, rig_path)
    ds.close()
    out.attrs["campaign"] = campaign
    write_netcdf(out, out_path)
    return out
