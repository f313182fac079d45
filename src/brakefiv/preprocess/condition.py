"""Aggregation of the preprocessed runs of one condition (campaign, temperature, mode, speed).

Stacks the per-run results of :mod:`brakefiv.preprocess.run` along a new dimension
``run`` and adds the across-run statistics: for the mu-v curve and the RMS curves the
mean, the sample standard deviation (``ddof=1``; NaN with fewer than two runs) and the
number of runs with a value in the bin. The time series are put on a common grid ``t``
(NaN after a run ends). The STFT is kept for one representative run, the first one
(run 1 for a complete condition). This is the ``PRE_COND`` data contract of the workflow.
"""

from __future__ import annotations

import os
from collections.abc import Sequence

import numpy as np
import xarray as xr

from brakefiv.errors import CampaignError

FORMAT = "brakefiv-preprocessed-condition/1"
"""Value of the global attribute ``format`` of a ``PRE_COND`` file."""

__all__ = [
    "CONDITION_KEYS",
    "CURVES",
    "FORMAT",
    "MUST_AGREE",
    "PSDS",
    "TOTALS",
    "aggregate_condition_files",
    "aggregate_runs",
]

CURVES = ("mu_v", "rms_acc_tangential", "rms_acc_normal", "rms_sound_pressure")
"""Binned curves that get ``_mean``, ``_std`` and ``_count`` across runs."""

TOTALS = ("rms_total_acc_tangential", "rms_total_acc_normal", "rms_total_sound_pressure")
"""Per-run scalars that get ``_mean``, ``_std`` and ``_count`` across runs."""

PSDS = ("psd_acc_tangential", "psd_acc_normal", "psd_sound_pressure")
"""PSDs that get an across-run ``_mean``."""

MUST_AGREE = ("friction_radius", "wheel_radius", "pads")
"""Geometry attributes all runs must share (CampaignError otherwise)."""

CONDITION_KEYS = ("ambient_temperature", "test_mode", "nominal_speed")
"""Attributes that define the condition; all runs must share them."""


def _agree(runs: Sequence[xr.Dataset], names: Sequence[str], keys: Sequence[str]) -> None:
    ref = runs[0]
    for key in keys:
        for ds, name in zip(runs[1:], names[1:], strict=True):
            if key not in ds.attrs or key not in ref.attrs:
                raise CampaignError(f"attribute {key!r} missing in {names[0]} or {name}")
            a, b = ref.attrs[key], ds.attrs[key]
            if a != b:
                raise CampaignError(
                    f"runs of one condition disagree in {key!r}: {names[0]} has {a}, {name} has {b}"
                )


def _stats(da: xr.DataArray, name: str) -> dict[str, xr.DataArray]:
    count = da.notnull().sum("run")
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = da.mean("run", skipna=True)
        std = da.std("run", skipna=True, ddof=1)
    units = da.attrs.get("units", "1")
    long = da.attrs.get("long_name", name)
    mean = mean.where(count > 0)
    std = std.where(count > 1)
    mean.attrs = {"units": units, "long_name": f"across-run mean of {long}"}
    std.attrs = {"units": units, "long_name": f"across-run sample standard deviation (ddof=1) of {long}"}
    count = count.astype(np.int64)
    count.attrs = {"units": "1", "long_name": f"number of runs with a value of {name}"}
    return {f"{name}_mean": mean, f"{name}_std": std, f"{name}_count": count}


def _check_runs(runs: Sequence[xr.Dataset], names: Sequence[str], campaign: str) -> list[int]:
    """The run numbers of one condition's runs after the checks that they can be stacked: at least
    one run, shared geometry and condition, distinct run numbers, one sampling rate, the same bins
    and frequencies (CampaignError otherwise)."""
    if not runs:
        raise CampaignError(f"campaign {campaign!r}: a condition has no preprocessed runs")
    _agree(runs, names, MUST_AGREE)
    _agree(runs, names, CONDITION_KEYS)
    numbers = [int(ds.attrs["run"]) for ds in runs]
    if len(set(numbers)) != len(numbers):
        dup = sorted({n for n in numbers if numbers.count(n) > 1})
        raise CampaignError(f"campaign {campaign!r}: duplicate run numbers {dup} in {list(names)}")
    fs = [float(ds["sampling_rate"]) for ds in runs]
    for f, name in zip(fs, names, strict=True):
        if f != fs[0] and not np.isclose(f, fs[0], rtol=1e-9):
            raise CampaignError(
                f"runs of one condition differ in sampling rate: {names[0]} has {fs[0]:g} Hz, "
                f"{name} has {f:g} Hz"
            )
    for coord in ("sliding_speed", "speed_bin", "frequency"):
        for ds, name in zip(runs[1:], names[1:], strict=True):
            if ds[coord].size != runs[0][coord].size or not np.allclose(
                ds[coord].values, runs[0][coord].values
            ):
                raise CampaignError(f"coordinate {coord!r} of {name} differs from that of {names[0]}")
    return numbers


def _across_run(stacked: xr.Dataset) -> dict[str, xr.DataArray]:
    """The across-run ``_mean``/``_std``/``_count`` of :data:`CURVES` and :data:`TOTALS` and the
    across-run ``_mean`` of :data:`PSDS` of the stacked runs."""
    extra: dict[str, xr.DataArray] = {}
    for name in (*CURVES, *TOTALS):
        extra.update(_stats(stacked[name], name))
    for name in PSDS:
        m = stacked[name].mean("run")
        m.attrs = {
            "units": stacked[name].attrs["units"],
            "long_name": f"across-run mean of {stacked[name].attrs['long_name']}",
        }
        extra[f"{name}_mean"] = m
    return extra


def _run_variables(runs: Sequence[xr.Dataset]) -> tuple[np.ndarray, dict[str, xr.DataArray]]:
    """The per-run attributes kept as variables along ``run``: every run's nominal clamp force
    (also returned as an array) and, if any run has one, its measured ambient temperature."""
    out: dict[str, xr.DataArray] = {}
    # a condition may hold stops at several clamp forces (deceleration rates): every run's
    # nominal force is kept, and the attribute is their median (the common value when they agree)
    forces = np.array([float(ds.attrs["nominal_normal_force"]) for ds in runs])
    out["nominal_normal_force_run"] = xr.DataArray(
        forces,
        dims="run",
        attrs={"units": "N", "long_name": "nominal clamp force per pad of the run"},
    )
    if any("measured_ambient_temperature" in ds.attrs for ds in runs):
        # a files campaign groups measured chamber temperatures into one nominal condition
        out["measured_ambient_temperature_run"] = xr.DataArray(
            [
                float(ds.attrs.get("measured_ambient_temperature", ds.attrs["ambient_temperature"]))
                for ds in runs
            ],
            dims="run",
            attrs={"units": "degC", "long_name": "measured ambient (chamber) temperature of the run"},
        )
    return forces, out


def aggregate_runs(runs: Sequence[xr.Dataset], names: Sequence[str], campaign: str) -> xr.Dataset:
    """Stack per-run Datasets (same condition) into one condition Dataset.

    Parameters
    ----------
    runs
        ``PRE_RUN`` Datasets of one condition (:func:`brakefiv.preprocess.run.preprocess_run`).
    names
        Their sources, named in error messages.
    campaign
        Campaign name, stored as the ``campaign`` attribute.

    Returns
    -------
    xr.Dataset
        The ``PRE_COND`` Dataset: per-run variables along ``run`` and the across-run
        ``_mean`` / ``_std`` / ``_count`` of :data:`CURVES` and :data:`TOTALS` (units of the
        curve), the PSD means, the STFT of the first run, ``nominal_normal_force_run`` [N]
        and, for a files campaign with measured temperatures, ``measured_ambient_temperature_run``
        [degC].

    Raises
    ------
    CampaignError
        If there are no runs, two runs carry the same ``run`` number, the runs disagree in
        ``friction_radius``/``wheel_radius``/``pads``, in the condition attributes, in the
        sampling rate or in the bin/frequency coordinates.
    """
    numbers = _check_runs(runs, names, campaign)
    order = np.argsort(numbers, kind="stable")
    runs = [runs[i] for i in order]
    numbers = [numbers[i] for i in order]
    stft = runs[0][["stft_acc_tangential"]]
    # bins and frequencies were checked equal to within rounding: use the first run's values,
    # so that the outer join below aligns only the time grid
    shared = {c: runs[0][c] for c in ("sliding_speed", "speed_bin", "frequency")}
    body = [
        ds.drop_vars(["stft_acc_tangential", "stft_frequency", "stft_time"]).assign_coords(shared)
        for ds in runs
    ]
    stacked = xr.concat(
        body,
        dim=xr.DataArray(numbers, dims="run", name="run"),
        join="outer",
        combine_attrs="drop_conflicts",
        data_vars="all",
        coords="different",
        compat="equals",
    )
    stacked = stacked.sortby("t")
    stacked["run"].attrs = {"units": "1", "long_name": "run number within the condition"}
    out = stacked.assign(_across_run(stacked))
    out["stft_acc_tangential"] = stft["stft_acc_tangential"]
    out["stft_acc_tangential"].attrs["long_name"] += f" (representative run {numbers[0]})"
    forces, per_run = _run_variables(runs)
    for name, da in per_run.items():
        out[name] = da
    out.attrs = {k: runs[0].attrs[k] for k in (*CONDITION_KEYS, *MUST_AGREE)}
    out.attrs["nominal_normal_force"] = float(np.median(forces))
    out.attrs["campaign"] = campaign
    out.attrs["runs"] = len(runs)
    out.attrs["stft_run"] = numbers[0]
    out.attrs["format"] = FORMAT
    if "preprocess_settings" in runs[0].attrs:
        out.attrs["preprocess_settings"] = runs[0].attrs["preprocess_settings"]
    for name in ("t", "sliding_speed", "speed_bin", "frequency", "stft_frequency", "stft_time"):
        if name in runs[0].coords:
            out[name].attrs = dict(runs[0][name].attrs)
    return out


def aggregate_condition_files(
    paths: Sequence[str | os.PathLike[str]], out_path: str | os.PathLike[str], campaign: str
) -> xr.Dataset:
    """Read the per-run files of one condition, aggregate them, write ``out_path``.

    Parameters
    ----------
    paths
        The ``PRE_RUN`` files of the condition.
    out_path
        The ``PRE_COND`` file written (atomically; nothing on error).
    campaign
        Campaign name.

    Returns
    -------
    xr.Dataset
        The Dataset written (:func:`aggregate_runs`).
    """
    from brakefiv.io import write_netcdf

    runs = []
    for p in paths:
        with xr.open_dataset(p, engine="netcdf4") as ds:
            runs.append(ds.load())
    out = aggregate_runs(runs, [os.fspath(p) for p in paths], campaign)
    write_netcdf(out, out_path)
    return out
