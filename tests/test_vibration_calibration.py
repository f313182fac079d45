"""Calibrated vibration baseline (issue 13): identification on a generator of our own, the
forced kernel against its reference, zero forcing bit-identical, named errors."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml
from scipy.signal import cont2discrete, lfilter, welch

from brakefiv.errors import InputDataError
from brakefiv.identify import vibration as V
from brakefiv.io import write_json, write_netcdf
from brakefiv.simulate import calibrated as C
from brakefiv.simulate import kernel as K
from brakefiv.simulate import runs
from brakefiv.simulate.model import Friction, rhs_reference, rig_model

REPO = Path(__file__).resolve().parents[1]
TEST_CFG = yaml.safe_load((REPO / "tests" / "config" / "test.yaml").read_text())
SIM = TEST_CFG["simulate"]
CAL_CFG = {**SIM["calibration"], "pad_mass": SIM["rig"]["pad_mass"]}
RIG_ATTRS = {"friction_radius": 0.15, "wheel_radius": 0.40, "pads": 2, "nominal_normal_force": 700.0}
FALLING = Friction.of("stribeck", {"mu_s": 0.9, "mu_k": 0.4, "alpha": 1.0, "beta": 15.0})
# friction of the synthetic campaign: flat above ~0.1 m/s (no self-excitation), so the
# structural damping equals the modal one and the forcing is the only source
FLAT = {"mu_s": 0.45, "mu_k": 0.45, "alpha": 0.0, "beta": 60.0}

# ground truth of the generator (an SDOF driven by amplitude-modulated white noise; it has
# no friction loop, no normal mode and no roughness table: it is not the virtual rig)
TRUTH = {"frequency": 1230.0, "damping_ratio": 0.035, "forcing_level": 2.0e-3, "speed_exponent": 0.8}
FS = 16000.0
V0 = 60.0  # km/h, start speed = reference speed of the forcing level


def _sdof_stop(rng: np.random.Generator, duration: float = 5.0, v_end: float = 4.0) -> tuple:
    """One synthetic stop: speed falls linearly from V0 to v_end; the acceleration of an SDOF
    (f_n, zeta) driven by white noise of one-sided PSD S0 (v/V0)^b (zero-order hold)."""
    n = int(duration * FS)
    t = np.arange(n) / FS
    v = V0 + (v_end - V0) * t / duration
    wn = 2 * math.pi * TRUTH["frequency"]
    z = TRUTH["damping_ratio"]
    a_m = np.array([[0.0, 1.0], [-(wn**2), -2 * z * wn]])
    b_m = np.array([[0.0], [1.0]])
    c_m = np.array([[-(wn**2), -2 * z * wn]])
    ad, bd, cd, dd, _ = cont2discrete((a_m, b_m, c_m, np.array([[1.0]])), 1.0 / FS, method="zoh")
    u = rng.standard_normal(n) * np.sqrt(TRUTH["forcing_level"] * FS / 2.0)
    u *= (v / V0) ** (0.5 * TRUTH["speed_exponent"])
    # state-space recursion as a transfer function
    num, den = _ss2tf(ad, bd, cd, dd)
    return t, v, lfilter(num, den, u)


def _ss2tf(a, b, c, d):
    from scipy.signal import ss2tf

    num, den = ss2tf(a, b, c, d)
    return num[0], den


def _condition(tmp: Path, n_runs: int = 8, seed: int = 3) -> Path:
    """A preprocessed stop condition (docs/preprocessing.md definitions) of synthetic stops."""
    rng = np.random.default_rng(seed)
    centres = np.arange(1.25, 75, 2.5)
    seg = int(0.1024 * FS)
    psd, rms, cnt = [], [], []
    for _ in range(n_runs):
        t, v, a = _sdof_stop(rng)
        f, p = welch(a, fs=FS, nperseg=seg, noverlap=seg // 2, window="hann")
        psd.append(p)
        r = runs.window_rms_bins(t, v, a, 0.1, centres)
        rms.append(r)
        nw = int(0.1 * FS)
        k = t.size // nw
        vm = v[: k * nw].reshape(k, nw).mean(axis=1)
        edges = np.concatenate([[0.0], 0.5 * (centres[1:] + centres[:-1]), [76.25]])
        cnt.append(np.histogram(vm, edges)[0].astype(float))
    ds = xr.Dataset(
        {
            "psd_acc_tangential": (("run", "frequency"), np.array(psd)),
            "rms_acc_tangential": (("run", "speed_bin"), np.array(rms)),
            "rms_window_count": (("run", "speed_bin"), np.array(cnt)),
            "sampling_rate": ("run", np.full(n_runs, FS)),
            "rms_acc_tangential_mean": ("speed_bin", np.nanmean(np.array(rms), axis=0)),
            "rms_acc_tangential_std": ("speed_bin", np.nanstd(np.array(rms), axis=0, ddof=1)),
        },
        coords={"run": np.arange(1, n_runs + 1), "frequency": f, "speed_bin": centres},
        attrs={**RIG_ATTRS, "nominal_speed": V0, "ambient_temperature": 5.0},
    )
    path = tmp / "stop.nc"
    write_netcdf(ds, path)
    return path


@pytest.fixture(scope="module")
def synthetic(tmp_path_factory):
    return _condition(tmp_path_factory.mktemp("cal"))


def test_calibration_recovers_known_mode_damping_and_forcing(synthetic):
    doc = V.calibrate_condition(synthetic, FLAT, CAL_CFG, "synth", 2)
    t, u = doc["tangential"], doc["uncertainty"]
    assert doc["format"] == V.FORMAT
    assert doc["training_runs"] == [1, 3, 5, 7] and doc["heldout_runs"] == [2, 4, 6, 8]
    # Welch bins are 9.8 Hz wide: the fitted peak is far better than one bin
    assert t["frequency"] == pytest.approx(TRUTH["frequency"], rel=0.005)
    # half-power width ~ 86 Hz = 9 bins, Hann leakage broadens it a little
    assert t["damping_ratio"] == pytest.approx(TRUTH["damping_ratio"], rel=0.15)
    assert t["structural_damping_ratio"] == pytest.approx(t["damping_ratio"], rel=0.02)
    # the level is the in-band forcing that carries the whole measured RMS: the generator's
    # white forcing also has energy above the band (|H_a| -> 1 there), which it absorbs
    f = np.linspace(1.0, FS / 2, 400001)
    r = f / TRUTH["frequency"]
    g = r**4 / ((1 - r**2) ** 2 + (2 * TRUTH["damping_ratio"] * r) ** 2)
    inband = (f >= t["band_low"]) & (f <= t["band_high"])
    equivalent = TRUTH["forcing_level"] * np.trapezoid(g, f) / np.trapezoid(g[inband], f[inband])
    assert t["forcing_level"] == pytest.approx(equivalent, rel=0.05)
    assert t["speed_exponent"] == pytest.approx(TRUTH["speed_exponent"], abs=0.15)
    assert abs(t["gamma"]) < 0.3  # white forcing
    assert t["level_model"] == "power law"  # one mechanism: BIC keeps the single law
    # the bootstrap spread is a real, finite uncertainty, and the truth lies within a few of it
    for k in ("frequency", "damping_ratio", "forcing_level", "speed_exponent"):
        assert math.isfinite(u[k]) and u[k] > 0
    assert abs(t["frequency"] - TRUTH["frequency"]) < 5 * u["frequency"] + 2.0
    assert t["stiffness"] == pytest.approx(CAL_CFG["pad_mass"] * (2 * math.pi * t["frequency"]) ** 2)


def test_calibration_is_deterministic_and_independent_of_the_heldout_runs(synthetic, tmp_path):
    a = V.calibrate_condition(synthetic, FLAT, CAL_CFG, "synth", 2)
    b = V.calibrate_condition(synthetic, FLAT, CAL_CFG, "synth", 2)
    assert a == b
    # the bootstrap in two forked processes (the rule's threads) gives the same document
    assert a["bootstrap_samples"] >= 2
    assert V.calibrate_condition(synthetic, FLAT, CAL_CFG, "synth", 2, workers=2) == a
    # changing a held-out run's data leaves the calibration unchanged
    with xr.open_dataset(synthetic) as ds:
        ds = ds.load()
    ds["psd_acc_tangential"][1] *= 10.0
    ds["rms_acc_tangential"][1] *= 3.0
    write_netcdf(ds, tmp_path / "x.nc")
    c = V.calibrate_condition(tmp_path / "x.nc", FLAT, CAL_CFG, "synth", 2)
    assert c["tangential"] == a["tangential"]


def test_bad_condition_file_is_named(synthetic, tmp_path):
    with xr.open_dataset(synthetic) as ds:
        ds = ds.load()
    write_netcdf(ds.drop_vars("psd_acc_tangential"), tmp_path / "a.nc")
    with pytest.raises(InputDataError, match=r"a\.nc.*psd_acc_tangential"):
        V.calibrate_condition(tmp_path / "a.nc", FLAT, CAL_CFG, "synth", 2)
    d2 = ds.copy()
    d2.attrs = {k: v for k, v in ds.attrs.items() if k != "nominal_speed"}
    write_netcdf(d2, tmp_path / "b.nc")
    with pytest.raises(InputDataError, match="nominal_speed"):
        V.calibrate_condition(tmp_path / "b.nc", FLAT, CAL_CFG, "synth", 2)
    write_json(tmp_path / "c.json", {"format": "other"})
    with pytest.raises(InputDataError, match="format"):
        V.read_calibration(tmp_path / "c.json")


def test_forcing_series_has_the_calibrated_psd():
    cal = {
        "reference_speed": 50.0,
        "tangential": {
            "frequency": 1000.0,
            "gamma": 1.0,
            "band_low": 400.0,
            "band_high": 2500.0,
            "forcing_level": 3.0e-3,
            "speed_exponent": 1.0,
        },
    }
    dt = 1e-4
    v = np.full(2**18, 25.0)  # constant speed half the reference: level x 0.5
    u = V.forcing_series(cal, v, dt, np.random.default_rng(1))
    f, p = welch(u, fs=1 / dt, nperseg=4096)
    band = (f > 600) & (f < 2000)
    expect = 0.5 * 3.0e-3 * (f[band] / 1000.0) ** -1.0
    assert np.median(p[band] / expect) == pytest.approx(1.0, rel=0.05)
    assert np.mean(p[(f > 100) & (f < 300)]) < 1e-3 * np.mean(expect)  # nothing outside the band


def test_forced_kernel_matches_reference_and_zero_forcing_is_bit_identical():
    model = rig_model(SIM["rig"], RIG_ATTRS)
    p = model.to_array(FALLING, deceleration=True, omega_end=1.0)
    rng = np.random.default_rng(5)
    u = rng.normal(0, 50.0, 400)
    dt = 2.5e-5
    p[K.P_FX_DT] = dt
    out = np.empty(K.NSTATE)
    for _ in range(100):
        y = model.equilibrium(rng.uniform(5, 60), FALLING)
        y[:5] += rng.normal(0, 1, 5) * np.array([1e-6, 0.01, 1e-4, 0.5, 0.1])
        tt = rng.uniform(-1e-3, 0.012)
        K.rhs_forced(tt, y, p, u, out)
        ref = rhs_reference(tt, y, model, FALLING, deceleration=True, forcing=(dt, u))
        assert np.allclose(out, ref, rtol=1e-12, atol=1e-9)
    # zero forcing: integrate (empty u) and integrate_forced with zeros give the same bits
    y0 = model.equilibrium(30.0, FALLING)
    y0[1] += 1e-3
    num = runs.Numerics()
    a = K.integrate(y0, p, 0.05, 1e-4, 1e-6, num.atol_vector(), 1e-4)
    b = K.integrate_forced(y0, p, np.zeros(4000), 0.05, 1e-4, 1e-6, num.atol_vector(), 1e-4)
    c = K.integrate_forced(y0, p, np.empty(0), 0.05, 1e-4, 1e-6, num.atol_vector(), 1e-4)
    for x, y, z in zip(a[:3], b[:3], c[:3], strict=True):
        assert np.array_equal(x, y) and np.array_equal(x, z)
    # a forced stop differs and stays finite
    res = runs.run_stop(model, FALLING, 30.0, 25.0, 5.0, num, forcing=(dt, u))
    assert np.isfinite(res["f"]).all() and np.abs(res["f"][:, 1]).max() > 1.0


def test_calibrated_stops_reproduce_the_synthetic_level(synthetic, tmp_path):
    """The calibrated model, simulated, gives the generator's RMS within a dB where the
    friction is flat (linear forced response), and the dominant frequency within 1 %."""
    doc = V.calibrate_condition(synthetic, FLAT, CAL_CFG, "synth", 2)
    model = rig_model(SIM["rig"], RIG_ATTRS)
    fr = Friction.of("stribeck", FLAT)
    cfg = {**SIM["calibration"], "stops": 2}
    pub = runs.run_stop(model, fr, V0, 20.0, 30.0, runs.Numerics(dt_out=1e-3))
    hist = (pub["t"], pub["y"][:, 5] * model.rolling_radius * 3.6)
    args = (model, fr, doc, V0, 20.0, 30.0, runs.Numerics(), 0.0, cfg, "synth", 5.0, FS, hist)
    sims = C.simulate_stops(*args)
    # the stops in two forked processes (the rule's threads) are the same, bit for bit
    par = C.simulate_stops(*args, workers=2)
    assert [sorted(r) for r in par] == [sorted(r) for r in sims]
    for a, b in zip(sims, par, strict=True):
        for key in ("t", "speed", "acc"):
            np.testing.assert_array_equal(a[key], b[key])
    with xr.open_dataset(synthetic) as ds:
        ds = ds.load()
    centres = ds["speed_bin"].values
    sim_runs = np.array([runs.window_rms_bins(r["t"], r["speed"], r["acc"], 0.1, centres) for r in sims])
    lv = C.level_difference_db(ds["rms_acc_tangential"].values, sim_runs)
    assert lv["bins"] >= 5
    assert abs(lv["mean_db"]) < 1.0
    f = ds["frequency"].values
    psd = np.nanmean([C.welch_psd(r["t"], r["acc"], 0.1024, 0.5, f) for r in sims], axis=0)
    assert C.dominant(f, psd, 100.0, 5000.0) == pytest.approx(TRUTH["frequency"], rel=0.01)


@pytest.mark.parametrize(
    ("gain_db", "f_sim", "second", "sim_peaks", "flags"),
    [
        (1.0, 1000.0, 0.1, None, set()),
        (4.0, 1000.0, 0.1, None, {"RMS"}),
        (-4.0, 1000.0, 0.1, None, {"RMS"}),
        (0.0, 1060.0, 0.1, None, {"dominant"}),
        (0.0, 1500.0, 0.1, None, {"dominant"}),  # the measured peak at 1000 Hz is 10 dB higher
        (0.0, 1500.0, 0.97, None, set()),  # two peaks equally high within the run-to-run scatter
        (0.0, 1500.0, 0.1, 0.8, set()),  # the baseline has the 1000 Hz peak 1 dB below its maximum
        (0.0, 1500.0, 0.1, 0.2, {"dominant"}),  # ... 7 dB below: a real mismatch
    ],
)
def test_unexplained_vibration_criterion(tmp_path, gain_db, f_sim, second, sim_peaks, flags):
    """compare_vibration flags a level beyond unexplained_db and a frequency beyond
    unexplained_frequency (when the measured dominant peak is significantly the higher),
    and nothing inside them."""
    from brakefiv.diagnose.calibration import compare_vibration

    vb = np.arange(1.25, 75, 2.5)
    f = np.arange(0.0, 2500.0, 10.0)

    def mode(f0: float) -> np.ndarray:
        return 1.0 / ((1 - (f / f0) ** 2) ** 2 + (0.1 * f / f0) ** 2)

    rng = np.random.default_rng(2)
    n = 6  # peak heights scatter over runs by ~1.3 dB (lognormal 0.3)
    psd = np.array(
        [
            mode(1000.0) * rng.lognormal(0, 0.3) + second * mode(1500.0) * rng.lognormal(0, 0.3)
            for _ in range(n)
        ]
    )
    rms = np.tile(8.0 + 0.02 * vb, (n, 1))
    stop = xr.Dataset(
        {
            "rms_acc_tangential": (("run", "speed_bin"), rms),
            "psd_acc_tangential": (("run", "frequency"), psd),
        },
        coords={"run": np.arange(1, n + 1), "speed_bin": vb, "frequency": f},
    )
    sim = xr.Dataset(
        {"rms_acc_tangential_sim": ("speed_bin", rms[0] * 10 ** (-gain_db / 20))},
        coords={"speed_bin": vb},
        attrs={"prediction": "calibrated", "dominant_frequency_calibrated": f_sim},
    )
    if sim_peaks is not None:  # simulated mean PSD: peak at f_sim, a second one at 1000 Hz
        sim["psd_acc_tangential_sim"] = ("frequency", mode(f_sim) + sim_peaks * mode(1000.0))
        sim = sim.assign_coords(frequency=f)
    write_netcdf(sim, tmp_path / "stop.nc")
    d = TEST_CFG["diagnose"]
    cfg = {
        "unexplained_db": d["unexplained_db"],
        "unexplained_frequency": d["unexplained_frequency"],
        "signature_z": d["signature_z"],
        "spectral": {"dominant_min_frequency": 100.0, "dominant_max_frequency": 5000.0},
    }
    _, entry, unexplained = compare_vibration(stop, tmp_path / "stop.nc", 20.0, cfg)
    f_meas = entry["dominant_frequency"]["measured_hz"]
    assert f_meas == 1000.0
    assert entry["vibration_rms"]["mean_level_difference_db"] == pytest.approx(gain_db, abs=1e-9)
    assert entry["dominant_frequency"]["relative_difference"] == pytest.approx(1000.0 / f_sim - 1.0)
    assert {u["quantity"].split()[0] for u in unexplained} == flags
    for u in unexplained:
        assert u["label"] == "unexplained" and u["baseline_model"] == "calibrated" and u["criterion"]
    if f_sim == 1500.0:
        assert entry["dominant_frequency"]["ambiguous"] is (second > 0.5)


def test_normal_channel_seeing_the_tangential_mode_is_not_taken_for_a_second_mode(synthetic, tmp_path):
    """A rig whose normal accelerometer records the tangential mode: the plain fit is kept."""
    with xr.open_dataset(synthetic) as ds:
        ds = ds.load()
    ds["psd_acc_normal"] = 0.3 * ds["psd_acc_tangential"]
    write_netcdf(ds, tmp_path / "n.nc")
    t = V.calibrate_condition(tmp_path / "n.nc", FLAT, CAL_CFG, "synth", 2)["tangential"]
    assert t["frequency"] == pytest.approx(TRUTH["frequency"], rel=0.005)
    assert t["damping_ratio"] == pytest.approx(TRUTH["damping_ratio"], rel=0.15)
    assert t["normal_ratio"] == 0.0
