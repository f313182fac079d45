"""Numerical unit tests of the preprocessing stage on rig runs built here (no workflow)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from brakefiv.errors import CampaignError, ConfigError, RigFormatError
from brakefiv.preprocess import signals
from brakefiv.preprocess.condition import aggregate_condition_files, aggregate_runs
from brakefiv.preprocess.run import preprocess_run, preprocess_run_file
from brakefiv.preprocess.settings import Settings

R, RW, PADS = 0.13, 0.46, 2
UNITS = {
    "speed": "km/h",
    "normal_force": "N",
    "torque": "N m",
    "acc_tangential": "m s-2",
    "acc_normal": "m s-2",
    "sound_pressure": "Pa",
    "disc_temperature": "degC",
}


def stribeck(v, mu_s=0.9, mu_k=0.4, alpha=1.1, beta=15.0):
    return (mu_k + (mu_s - mu_k) * np.exp(-alpha * np.abs(v))) * np.tanh(beta * v)


def make_rig(
    *,
    mode: str = "stop",
    run: int = 1,
    temp: float = 20.0,
    fs: float = 4000.0,
    v0: float = 70.0,
    duration: float = 8.0,
    onset: float = 0.5,
    ramp: float = 0.1,
    force: float = 500.0,
    torque_noise: float = 0.0,
    seed: int = 0,
    disc_temperature: bool = True,
    pads: int = PADS,
    friction_radius: float = R,
    wheel_radius: float = RW,
) -> xr.Dataset:
    """A small ``brakefiv-rig/1`` run: linear deceleration (stop) or constant speed (drag),
    torque from a Stribeck law, a 500 Hz tangential and 1200 Hz normal sine whose
    amplitude grows at low speed, and a 800 Hz sound pressure tone."""
    rng = np.random.default_rng(seed)
    t = np.arange(int(round(duration * fs))) / fs
    f = np.where(t < onset, 5.0, force * np.clip((t - onset) / ramp, 0, 1))
    f = np.maximum(f, 5.0)
    if mode == "stop":
        t_stop = duration - 1.0
        speed = np.where(t < onset, v0, v0 * np.clip(1 - (t - onset) / (t_stop - onset), 0, 1))
    else:
        speed = np.full_like(t, v0)
    v_r = speed / 3.6 * friction_radius / wheel_radius
    mu = stribeck(v_r)
    torque = mu * pads * friction_radius * f + torque_noise * rng.standard_normal(t.size)
    amp = 1.0 + 4.0 * (speed < 30)
    data = {
        "speed": speed,
        "normal_force": f,
        "torque": torque,
        "acc_tangential": 0.3 + amp * np.sin(2 * np.pi * 500 * t),
        "acc_normal": -0.2 + 0.5 * amp * np.sin(2 * np.pi * 1200 * t),
        "sound_pressure": 0.2 * np.sin(2 * np.pi * 800 * t),
    }
    if disc_temperature:
        data["disc_temperature"] = temp + 0.1 * t
    ds = xr.Dataset(
        {k: ("time", v, {"units": UNITS[k]}) for k, v in data.items()},
        coords={"time": ("time", t, {"units": "s"})},
    )
    ds.attrs = {
        "format": "brakefiv-rig/1",
        "ambient_temperature": float(temp),
        "test_mode": mode,
        "nominal_speed": float(v0),
        "nominal_normal_force": float(force),
        "run": int(run),
        "friction_radius": float(friction_radius),
        "wheel_radius": float(wheel_radius),
        "pads": int(pads),
    }
    return ds


SETTINGS = Settings.from_config(
    {
        "transient": 0.2,
        "rms": {"window": 0.1, "speed_bins": {"min": 0, "max": 75, "width": 5}},
        "mu_v": {"min": 0.01, "max": 6.0, "bins": 25, "spacing": "geometric", "min_samples": 20},
        "psd": {"segment": 0.256, "overlap": 0.5, "window": "hann"},
        "stft": {"segment": 0.064, "hop": 0.05, "window": "hann", "max_frequency": 2000},
    }
)


# ---------------------------------------------------------------- primitives
def test_friction_coefficient_and_sliding_speed():
    assert signals.friction_coefficient(2 * 0.13 * 500 * 0.42, 500.0, 2, 0.13) == pytest.approx(0.42)
    # single pad face: mu doubles for the same torque
    assert signals.friction_coefficient(2 * 0.13 * 500 * 0.42, 500.0, 1, 0.13) == pytest.approx(0.84)
    assert signals.sliding_speed(36.0, 0.13, 0.46) == pytest.approx(10.0 * 0.13 / 0.46)
    assert signals.disc_angular_speed(36.0, 0.5) == pytest.approx(20.0)


def test_window_rms_of_sine_with_offset():
    fs, f0, a = 10000.0, 250.0, 2.0
    t = np.arange(10000) / fs
    x = 5.0 + a * np.sin(2 * np.pi * f0 * t)
    r = signals.window_rms(x, 400)  # 400 samples = 10 periods
    assert r.shape == (25,)
    np.testing.assert_allclose(r, a / np.sqrt(2), rtol=1e-10)
    np.testing.assert_allclose(signals.window_means(x, 400), 5.0, atol=1e-10)


def test_masked_window_means():
    x = np.arange(10, dtype=float)
    m = np.array([1, 1, 0, 0, 0, 1, 1, 1, 1, 1], dtype=bool)
    out = signals.masked_window_means(x, m, 5, min_fraction=0.5)
    assert np.isnan(out[0])  # 2 of 5 valid
    assert out[1] == pytest.approx(7.0)


def test_bin_edges_and_index():
    e = signals.bin_edges(0.01, 10.0, 3, "geometric")
    np.testing.assert_allclose(e, [0.01, 0.1, 1.0, 10.0])
    np.testing.assert_allclose(signals.bin_edges(0, 3, 3, "linear"), [0, 1, 2, 3])
    idx = signals.bin_index([-1, 0.0, 0.999, 1.0, 3.0, np.nan, 3.5], [0, 1, 2, 3])
    assert idx.tolist() == [-1, 0, 0, 1, 2, -1, -1]
    np.testing.assert_allclose(signals.width_edges(0, 75, 2.5)[[0, -1]], [0, 75])
    assert signals.width_edges(0, 74, 5).size == 16  # last edge 75 >= 74
    with pytest.raises(ValueError, match="positive lower edge"):
        signals.bin_edges(0.0, 1.0, 3, "geometric")


def test_binned_mean_and_rms():
    keys = np.array([0.5, 0.5, 1.5, 1.5, 1.5, 2.5])
    vals = np.array([1.0, 3.0, 2.0, 2.0, 5.0, 7.0])
    mean, count, kmean = signals.binned_mean(vals, keys, [0, 1, 2, 3], min_count=2)
    np.testing.assert_allclose(mean[:2], [2.0, 3.0])
    assert np.isnan(mean[2]) and count.tolist() == [2, 3, 1]
    np.testing.assert_allclose(kmean[:2], [0.5, 1.5])
    rms, n = signals.binned_rms([3.0, 4.0], [0.5, 0.5], [0, 1, 2])
    assert rms[0] == pytest.approx(np.sqrt(12.5)) and np.isnan(rms[1]) and n.tolist() == [2, 0]


def test_welch_peak_at_sine_frequency_and_parseval():
    fs, f0, a = 20000.0, 1234.0, 3.0
    rng = np.random.default_rng(1)
    t = np.arange(int(2 * fs)) / fs
    x = a * np.sin(2 * np.pi * f0 * t) + 0.1 * rng.standard_normal(t.size)
    f, p = signals.welch_psd(x, fs, 4096)
    df = f[1] - f[0]
    assert abs(f[np.argmax(p)] - f0) <= df
    # density scaling: integral of the PSD = variance
    assert np.sum(p) * df == pytest.approx(np.var(x), rel=0.02)


def test_stft_peak_follows_frequency():
    fs = 8000.0
    t = np.arange(int(2 * fs)) / fs
    x = np.where(t < 1, np.sin(2 * np.pi * 500 * t), np.sin(2 * np.pi * 1500 * t))
    f, tt, db = signals.stft_power_db(x, fs, 512, 400, max_frequency=3000)
    assert f.max() <= 3000
    peak = f[np.argmax(db, axis=0)]
    assert np.all(np.abs(peak[tt < 0.9] - 500) < 20)
    assert np.all(np.abs(peak[tt > 1.1] - 1500) < 20)


# ---------------------------------------------------------------- one run
def test_run_mu_matches_constructed_law():
    ds = make_rig()
    out = preprocess_run(ds, SETTINGS)
    good = np.isfinite(out.mu_v.values)
    assert good.sum() >= 15
    v = out.mu_v_sliding_speed.values[good]
    # noise-free torque: the binned mu is the bin average of the law
    np.testing.assert_allclose(out.mu_v.values[good], stribeck(v), rtol=0.02)
    mu_t = out.mu_t.values
    assert np.isnan(mu_t[out.t.values < 0.5]).all()  # before brake onset: undefined
    t_ok = np.isfinite(mu_t) & (out.sliding_speed_t.values > 0.05)  # not straddling the standstill
    vt = out.sliding_speed_t.values[t_ok]
    np.testing.assert_allclose(mu_t[t_ok], stribeck(vt), rtol=0.03)
    assert float(out.brake_onset_time) == pytest.approx(0.5 + 0.05, abs=1e-3)  # 50 % of the 0.1 s ramp
    assert float(out.analysis_start_time) == pytest.approx(0.75, abs=1e-3)


def test_run_rms_against_speed():
    out = preprocess_run(make_rig(), SETTINGS)
    sb = out.speed_bin.values
    rt = out.rms_acc_tangential.values
    hi = (sb > 35) & (sb < 65) & np.isfinite(rt)
    lo = (sb < 25) & np.isfinite(rt)
    assert hi.sum() >= 4 and lo.sum() >= 3
    np.testing.assert_allclose(rt[hi], 1 / np.sqrt(2), rtol=1e-3)
    np.testing.assert_allclose(rt[lo], 5 / np.sqrt(2), rtol=1e-3)
    rs = out.rms_sound_pressure.values
    np.testing.assert_allclose(rs[np.isfinite(rs)], 0.2 / np.sqrt(2), rtol=1e-3)
    assert np.isnan(rt[sb > 70]).all()


def test_run_psd_peaks():
    out = preprocess_run(make_rig(), SETTINGS)
    f = out.frequency.values
    df = f[1] - f[0]
    for name, f0 in (("acc_tangential", 500), ("acc_normal", 1200), ("sound_pressure", 800)):
        assert abs(f[int(np.argmax(out[f"psd_{name}"].values))] - f0) <= df
    stft = out.stft_acc_tangential
    assert stft.dims == ("stft_frequency", "stft_time")
    assert out.stft_frequency.values.max() <= 2000
    peak = out.stft_frequency.values[stft.argmax("stft_frequency").values]
    assert np.median(np.abs(peak - 500)) < 20


def test_run_units_and_attrs():
    out = preprocess_run(make_rig(), SETTINGS)
    for name in [*out.data_vars, *out.coords]:
        assert "units" in out[name].attrs, name
        assert "long_name" in out[name].attrs, name
    assert out.psd_acc_tangential.attrs["units"] == "m2 s-4 Hz-1"
    assert out.psd_sound_pressure.attrs["units"] == "Pa2 Hz-1"
    assert out.attrs["pads"] == 2 and out.attrs["test_mode"] == "stop"
    assert "disc_temperature_t" in out
    no_temp = preprocess_run(make_rig(disc_temperature=False), SETTINGS)
    assert "disc_temperature_t" not in no_temp


def test_drag_run_single_speed_bin():
    out = preprocess_run(make_rig(mode="drag", v0=8.0, duration=2.0), SETTINGS)
    assert np.isfinite(out.rms_acc_tangential.values).sum() == 1
    v8 = 8 / 3.6 * R / RW
    good = np.isfinite(out.mu_v.values)
    assert good.sum() == 1
    assert out.mu_v.values[good][0] == pytest.approx(stribeck(v8), rel=1e-6)


def test_no_brake_onset_is_named_error():
    ds = make_rig(force=500.0)
    ds.attrs["nominal_normal_force"] = 5000.0  # force never reaches 50 % of nominal
    with pytest.raises(RigFormatError, match="never reaches the brake-onset threshold") as exc:
        preprocess_run(ds, SETTINGS, "some/run.nc")
    assert "some/run.nc" in str(exc.value)


def test_settings_cross_checks():
    with pytest.raises(ConfigError, match="mu_v.max"):
        Settings.from_config({"mu_v": {"min": 1.0, "max": 0.5}})
    with pytest.raises(ConfigError, match="min_force_fraction"):
        Settings.from_config({"min_force_fraction": 0.8, "onset_force_fraction": 0.5})


# ---------------------------------------------------------------- condition
def _runs(n=3, **kw):
    return [
        preprocess_run(make_rig(run=i, seed=i, torque_noise=2.0, **kw), SETTINGS) for i in range(1, n + 1)
    ]


@pytest.mark.filterwarnings("ignore::RuntimeWarning")
def test_condition_stats_and_common_time_grid():
    runs = _runs(2) + [preprocess_run(make_rig(run=3, seed=3, torque_noise=2.0, duration=6.0), SETTINGS)]
    cond = aggregate_runs(runs[::-1], ["c", "b", "a"], "unit")
    assert cond.run.values.tolist() == [1, 2, 3]
    assert cond.mu_v.dims == ("run", "sliding_speed")
    assert cond.t.size == runs[0].t.size  # longest run
    assert np.isnan(cond.speed_t.sel(run=3).values[cond.t.values > 6.0]).all()
    m = cond.mu_v.values
    np.testing.assert_allclose(cond.mu_v_mean.values, np.nanmean(m, axis=0), equal_nan=True)
    ok = cond.mu_v_count.values >= 2
    np.testing.assert_allclose(cond.mu_v_std.values[ok], np.nanstd(m, axis=0, ddof=1)[ok])
    assert cond.mu_v_count.values.max() == 3
    assert cond.attrs["campaign"] == "unit" and cond.attrs["stft_run"] == 1
    assert cond.stft_acc_tangential.dims == ("stft_frequency", "stft_time")
    for name in [*cond.data_vars, *cond.coords]:
        assert "units" in cond[name].attrs and "long_name" in cond[name].attrs, name


def test_condition_rejects_inconsistent_geometry():
    runs = _runs(2)
    runs[1].attrs["friction_radius"] = 0.15
    with pytest.raises(CampaignError, match="friction_radius") as exc:
        aggregate_runs(runs, ["first.nc", "second.nc"], "unit")
    assert "first.nc" in str(exc.value) and "second.nc" in str(exc.value)
    runs = _runs(2)
    runs[1].attrs["run"] = 1
    with pytest.raises(CampaignError, match="duplicate run"):
        aggregate_runs(runs, ["a", "b"], "unit")


def test_files_roundtrip(tmp_path: Path):
    rig = pytest.importorskip("brakefiv.rig.format")
    paths = []
    for i in (1, 2):
        p = tmp_path / f"rig{i}.nc"
        rig.write_rig(make_rig(run=i, seed=i, torque_noise=1.0), p)
        paths.append(tmp_path / f"pre{i}.nc")
        preprocess_run_file(p, paths[-1], SETTINGS, "unit")
    cond = aggregate_condition_files(paths, tmp_path / "cond.nc", "unit")
    back = xr.open_dataset(tmp_path / "cond.nc")
    xr.testing.assert_identical(back.load(), cond)
    assert back.attrs["campaign"] == "unit"


def test_settings_defaults_equal_default_config():
    import yaml

    repo = Path(__file__).resolve().parents[1]
    cfg = yaml.safe_load((repo / "config" / "config.yaml").read_text())["preprocess"]
    assert Settings.from_config(cfg) == Settings()


def test_bad_rig_file_gives_named_error_and_no_output(tmp_path: Path):
    bad = tmp_path / "broken.nc"
    bad.write_bytes(b"CDF\x01 truncated")
    out = tmp_path / "out.nc"
    with pytest.raises(RigFormatError, match="broken.nc"):
        preprocess_run_file(bad, out, SETTINGS, "unit")
    assert not out.exists()
    assert list(tmp_path.iterdir()) == [bad]


@pytest.mark.parametrize("temps", [(20.0, -20.0), (20.0,)])
def test_experiment_figures(tmp_path: Path, temps):
    from brakefiv.figures.experiment import experiment_figure
    from brakefiv.io import write_netcdf

    paths = []
    for temp in temps:
        runs = [
            preprocess_run(make_rig(run=i, seed=i, temp=temp, torque_noise=2.0), SETTINGS) for i in (1, 2)
        ]
        p = tmp_path / f"cond{temp:g}.nc"
        write_netcdf(aggregate_runs(runs, ["a", "b"], "unit"), p)
        paths.append(p)
    figs = {"stft_max_frequency": 2000, "stft_db_range": 60, "fig6_min_runs": 2}
    for n in (3, 4, 5, 6):
        out = tmp_path / f"fig{n}.png"
        experiment_figure(n, paths, out, figs)
        assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    with pytest.raises(ValueError, match="3-6"):
        experiment_figure(7, paths, tmp_path / "x.png", figs)


def test_condition_rejects_mixed_sampling_rates():
    a = preprocess_run(make_rig(run=1, fs=4000.0), SETTINGS)
    b = preprocess_run(make_rig(run=2, fs=5000.0), SETTINGS)
    with pytest.raises(CampaignError, match="sampling rate") as exc:
        aggregate_runs([a, b], ["slow.nc", "fast.nc"], "unit")
    assert "slow.nc" in str(exc.value) and "fast.nc" in str(exc.value)


def test_regeneration_is_bit_identical(tmp_path: Path):
    rig = pytest.importorskip("brakefiv.rig.format")
    src = tmp_path / "rig.nc"
    rig.write_rig(make_rig(torque_noise=1.0), src)
    outs = [tmp_path / "a" / "run1.nc", tmp_path / "b" / "run1.nc"]
    for out in outs:
        preprocess_run_file(src, out, SETTINGS, "unit")
    assert outs[0].read_bytes() == outs[1].read_bytes()
    conds = [tmp_path / "a" / "cond.nc", tmp_path / "b" / "cond.nc"]
    for out, run in zip(conds, outs, strict=True):
        aggregate_condition_files([run], out, "unit")
    assert conds[0].read_bytes() == conds[1].read_bytes()


def test_common_time_grid_for_different_record_lengths():
    fs = 7000.0  # (n - 1) / span differs in the last bits for these record lengths
    runs = []
    for i, n in enumerate((38806, 37933, 40111), start=1):
        ds = make_rig(run=i, fs=fs, duration=n / fs, disc_temperature=False)
        runs.append(preprocess_run(ds, SETTINGS))
    cond = aggregate_runs(runs, ["a", "b", "c"], "unit")
    assert cond.t.size == max(r.t.size for r in runs)
    assert cond.frequency.size == runs[0].frequency.size  # no union of near-equal frequencies
    assert np.isfinite(cond.psd_acc_tangential.values).all()
    for r in runs:
        np.testing.assert_array_equal(cond.t.values[: r.t.size], r.t.values)
        row = cond.speed_t.sel(run=r.attrs["run"]).values
        assert np.isfinite(row[: r.t.size]).all() and np.isnan(row[r.t.size :]).all()
