"""Preprocessing outputs of the workflow (session fixture ``built``) and the files campaign."""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml
from conftest import TEST_CONFIG, files_config, run_snakemake

pytestmark = pytest.mark.workflow

CFG = yaml.safe_load(TEST_CONFIG.read_text())
CAMPAIGN = "test"


def _fmt(x: float) -> str:
    x = float(x)
    return str(int(x)) if x.is_integer() else repr(x)


def _conditions() -> list[tuple[str, str, str, int]]:
    c = CFG["campaigns"][CAMPAIGN]
    out = []
    for t in c["temperatures"]:
        if c["stops"]["runs"]:
            out.append((_fmt(t["ambient"]), "stop", _fmt(c["stops"]["speed"]), c["stops"]["runs"]))
        for v in c["drags"]["speeds"]:
            if c["drags"]["runs"]:
                out.append((_fmt(t["ambient"]), "drag", _fmt(v), c["drags"]["runs"]))
    return out


CONDITIONS = _conditions()
PER_RUN_DIMS = {
    "mu_v": ("sliding_speed",),
    "mu_v_samples": ("sliding_speed",),
    "mu_v_sliding_speed": ("sliding_speed",),
    "rms_acc_tangential": ("speed_bin",),
    "rms_acc_normal": ("speed_bin",),
    "rms_sound_pressure": ("speed_bin",),
    "mu_t": ("t",),
    "speed_t": ("t",),
    "sliding_speed_t": ("t",),
    "normal_force_t": ("t",),
    "friction_power_t": ("t",),
    "psd_acc_tangential": ("frequency",),
    "psd_acc_normal": ("frequency",),
    "psd_sound_pressure": ("frequency",),
}
UNITS = {
    "mu_v": "1",
    "rms_acc_tangential": "m s-2",
    "rms_acc_normal": "m s-2",
    "rms_sound_pressure": "Pa",
    "mu_t": "1",
    "speed_t": "km/h",
    "sliding_speed_t": "m s-1",
    "normal_force_t": "N",
    "friction_power_t": "W",
    "disc_temperature_t": "degC",
    "psd_acc_tangential": "m2 s-4 Hz-1",
    "psd_acc_normal": "m2 s-4 Hz-1",
    "psd_sound_pressure": "Pa2 Hz-1",
    "stft_acc_tangential": "dB",
    "sliding_speed": "m s-1",
    "speed_bin": "km/h",
    "t": "s",
    "frequency": "Hz",
    "stft_frequency": "Hz",
    "stft_time": "s",
}
ATTRS = (
    "ambient_temperature",
    "test_mode",
    "nominal_speed",
    "nominal_normal_force",
    "friction_radius",
    "wheel_radius",
    "pads",
    "campaign",
)


def _open(path: Path) -> xr.Dataset:
    with xr.open_dataset(path, engine="netcdf4") as ds:
        return ds.load()


def _cond_path(root: Path, campaign: str, t: str, mode: str, v: str) -> Path:
    return root / "results" / campaign / "preprocessed" / f"T{t}" / f"{mode}_v{v}.nc"


def _check_cf(ds: xr.Dataset, where: str) -> None:
    for name in [*ds.data_vars, *ds.coords]:
        attrs = ds[name].attrs
        assert attrs.get("units"), f"{where}: {name} has no units"
        assert attrs.get("long_name"), f"{where}: {name} has no long_name"
        if name in UNITS:
            assert attrs["units"] == UNITS[name], f"{where}: {name} units {attrs['units']!r}"


@pytest.mark.parametrize(("temp", "mode", "speed", "runs"), CONDITIONS)
def test_per_run_outputs(built: Path, temp: str, mode: str, speed: str, runs: int) -> None:
    for r in range(1, runs + 1):
        p = (
            built
            / "results"
            / CAMPAIGN
            / "preprocessed"
            / "runs"
            / f"T{temp}"
            / f"{mode}_v{speed}"
            / f"run{r}.nc"
        )
        ds = _open(p)
        for name, dims in PER_RUN_DIMS.items():
            assert ds[name].dims == dims, f"{p}: {name}"
        assert ds.stft_acc_tangential.dims == ("stft_frequency", "stft_time")
        _check_cf(ds, str(p))
        assert int(ds.attrs["run"]) == r
        assert float(ds.attrs["ambient_temperature"]) == float(temp)
        assert ds.attrs["test_mode"] == mode
        # mu is defined somewhere and physically plausible there
        mu = ds.mu_v.values[np.isfinite(ds.mu_v.values)]
        assert mu.size >= 1
        assert np.all((mu > 0.05) & (mu < 2.0))
        assert np.all(np.diff(ds.t.values) > 0)


@pytest.mark.parametrize(("temp", "mode", "speed", "runs"), CONDITIONS)
def test_condition_outputs(built: Path, temp: str, mode: str, speed: str, runs: int) -> None:
    p = _cond_path(built, CAMPAIGN, temp, mode, speed)
    ds = _open(p)
    assert ds.sizes["run"] == runs
    assert ds.run.values.tolist() == list(range(1, runs + 1))
    for name, dims in PER_RUN_DIMS.items():
        assert ds[name].dims == ("run", *dims), f"{p}: {name}"
    for name in ("mu_v", "rms_acc_tangential", "rms_acc_normal", "rms_sound_pressure"):
        dim = PER_RUN_DIMS[name]
        for stat in ("mean", "std", "count"):
            assert ds[f"{name}_{stat}"].dims == dim, f"{p}: {name}_{stat}"
        # mean and count are consistent with the per-run values
        vals = ds[name].values
        np.testing.assert_array_equal(ds[f"{name}_count"].values, np.isfinite(vals).sum(axis=0))
        ok = ds[f"{name}_count"].values > 0
        np.testing.assert_allclose(ds[f"{name}_mean"].values[ok], np.nanmean(vals[:, ok], axis=0))
    assert ds.stft_acc_tangential.dims == ("stft_frequency", "stft_time")
    _check_cf(ds, str(p))
    for key in ATTRS:
        assert key in ds.attrs, f"{p}: attribute {key}"
    assert ds.attrs["campaign"] == CAMPAIGN
    assert ds.attrs["test_mode"] == mode and float(ds.attrs["nominal_speed"]) == float(speed)
    # the time grid is common: every run is finite from its start and NaN only after its end
    sp = ds.speed_t.values
    for row in sp:
        finite = np.isfinite(row)
        assert finite[0]
        assert not np.any(np.diff(finite.astype(int)) > 0), "NaN inside a run"


def test_stop_sliding_speed_range(built: Path) -> None:
    """A stop covers the sliding-speed bins from its start speed down to near standstill."""
    for temp, mode, speed, _ in CONDITIONS:
        if mode != "stop":
            continue
        ds = _open(_cond_path(built, CAMPAIGN, temp, mode, speed))
        vmax = float(speed) / 3.6 * float(ds.attrs["friction_radius"]) / float(ds.attrs["wheel_radius"])
        filled = ds.sliding_speed.values[ds.mu_v_count.values > 0]
        assert filled.max() > 0.6 * vmax
        assert filled.min() < 0.2
        assert (ds.mu_v_count.values > 0).sum() >= 15


def test_figures(built: Path) -> None:
    for n in (3, 4, 5, 6):
        p = built / "results" / CAMPAIGN / "figures" / f"paperA_fig{n}.png"
        data = p.read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n", p
        assert len(data) > 20_000, f"{p} looks empty"


@pytest.mark.filterwarnings("ignore:Mean of empty slice:RuntimeWarning")
def test_mu_matches_ground_truth(built: Path) -> None:
    """mu recovered from the synthetic stops follows the truth Stribeck law within the noise."""
    for temp, mode, speed, _runs in CONDITIONS:
        if mode != "stop":
            continue
        ds = _open(_cond_path(built, CAMPAIGN, temp, mode, speed))
        truth = json.loads(
            (
                built / "results" / CAMPAIGN / "truth" / f"T{temp}" / f"{mode}_v{speed}" / "run1.json"
            ).read_text()
        )
        p = truth["friction"]["params"]
        v = np.nanmean(ds.mu_v_sliding_speed.values, axis=0)
        law = (p["mu_k"] + (p["mu_s"] - p["mu_k"]) * np.exp(-p["alpha"] * np.abs(v))) * np.tanh(p["beta"] * v)
        mean = ds.mu_v_mean.values
        ok = np.isfinite(mean) & (v > 0.1)
        assert ok.sum() >= 8
        rel = np.abs(mean[ok] / law[ok] - 1)
        # run-to-run friction scatter and torque noise are a few per cent (docs/virtual-rig.md)
        assert np.median(rel) < 0.05, rel
        assert np.max(rel) < 0.15, rel


def test_files_campaign_matches_synthetic(built: Path, tmp_path: Path) -> None:
    """Preprocessing the virtual rig's files as a files campaign gives the synthetic results."""
    rig_dir = built / "results" / CAMPAIGN / "rig"
    config = files_config(tmp_path, rig_dir)
    work = tmp_path / "work"
    # one figure: the figure rules take a files campaign's stop conditions from its index (the
    # figures read only the condition files compared below, so the other three add nothing)
    targets = [str(_cond_path(Path("."), "lab", t, m, v)) for t, m, v, _ in CONDITIONS]
    targets.append("results/lab/figures/paperA_fig3.png")
    run_snakemake(work, *targets, config=config)
    for t, m, v, runs in CONDITIONS:
        a = _open(_cond_path(built, CAMPAIGN, t, m, v))
        b = _open(_cond_path(work, "lab", t, m, v))
        assert b.attrs["campaign"] == "lab"
        a.attrs.pop("campaign")
        b.attrs.pop("campaign")
        xr.testing.assert_identical(a, b)
        for r in range(1, runs + 1):
            rel = Path("preprocessed") / "runs" / f"T{t}" / f"{m}_v{v}" / f"run{r}.nc"
            ra = _open(built / "results" / CAMPAIGN / rel)
            rb = _open(work / "results" / "lab" / rel)
            ra.attrs.pop("campaign")
            rb.attrs.pop("campaign")
            xr.testing.assert_identical(ra, rb)
    fig = (work / targets[-1]).read_bytes()
    assert fig[:8] == b"\x89PNG\r\n\x1a\n" and len(fig) > 20_000
    # the synthetic campaign was not built in the second work directory
    assert not (work / "results" / CAMPAIGN).exists()


def test_figure_setting_reruns_only_that_figure(built: Path, tmp_path: Path) -> None:
    """Presentation is separate from computation: a Fig. 4 setting replans only Fig. 4."""
    cfg = yaml.safe_load(TEST_CONFIG.read_text())
    cfg["preprocess"]["figures"]["stft_db_range"] = cfg["preprocess"]["figures"]["stft_db_range"] + 5
    config = tmp_path / "fig.yaml"
    config.write_text(yaml.safe_dump(cfg, sort_keys=False))
    proc = run_snakemake(built, "-n", config=config)
    planned = set(re.findall(r"^(?:local)?rule (\S+):", proc.stdout, re.M))
    assert "fig_experiment_4" in planned, proc.stdout[-3000:]
    assert not {r for r in planned if r.startswith("condition_")}, planned
    assert not planned & {"fig_experiment_3", "fig_experiment_6"}, planned
