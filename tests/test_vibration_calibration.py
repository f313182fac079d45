"""Calibrated vibration baseline: identification on a generator of our own, the Welch kernel, the
predictive distribution and the stability boundary, bound checks, the diagnosis' decision, the
forced kernel against its reference, named errors, and the stage's place in the import graph."""

from __future__ import annotations

import ast
import copy
import json
import math
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml
from scipy.signal import cont2discrete, lfilter, ss2tf, welch

from brakefiv.calibrate import predict as P
from brakefiv.calibrate import spectra
from brakefiv.calibrate.condition import (
    FORMAT,
    calibrate_condition,
    central_mode,
    draw_modes,
    read_calibration,
)
from brakefiv.calibrate.forcing import Forcing, forcing_series
from brakefiv.calibrate.validate import validation
from brakefiv.errors import InputDataError
from brakefiv.io import write_json, write_netcdf
from brakefiv.laws import Friction
from brakefiv.simulate import calibrated as C
from brakefiv.simulate import kernel as K
from brakefiv.simulate import runs
from brakefiv.simulate.model import rhs_reference, rig_model

REPO = Path(__file__).resolve().parents[1]
TEST_CFG = yaml.safe_load((REPO / "tests" / "config" / "test.yaml").read_text())
SIM = TEST_CFG["simulate"]
CAL_CFG = {**TEST_CFG["calibrate"], "pad_mass": SIM["rig"]["pad_mass"]}
RIG_ATTRS = {"friction_radius": 0.15, "wheel_radius": 0.40, "pads": 2, "nominal_normal_force": 700.0}
FALLING = Friction.of("stribeck", {"mu_s": 0.9, "mu_k": 0.4, "alpha": 1.0, "beta": 15.0})
# friction of the synthetic campaign: flat above ~0.1 m/s (no self-excitation), so the
# structural damping equals the modal one and the forcing is the only source
FLAT = {"model": "stribeck", "params": {"mu_s": 0.45, "mu_k": 0.45, "alpha": 0.0, "beta": 60.0}}

# ground truth of the generator (an SDOF driven by amplitude-modulated white noise; it has
# no friction loop, no normal mode and no roughness table: it is not the virtual rig)
TRUTH = {"frequency": 1230.0, "damping_ratio": 0.035, "forcing_level": 2.0e-3, "speed_exponent": 0.8}
FS = 16000.0
V0 = 60.0  # km/h, start speed = reference speed of the forcing level


def _sdof_stop(rng: np.random.Generator, duration: float = 5.0, v_end: float = 4.0) -> tuple:
    """One synthetic stop: speed falls linearly from V0 to v_end; the acceleration of an SDOF
    (f_n, zeta) driven by white noise of one-sided PSD S0 (v/V0)^b (first-order hold)."""
    n = int(duration * FS)
    t = np.arange(n) / FS
    v = V0 + (v_end - V0) * t / duration
    wn = 2 * math.pi * TRUTH["frequency"]
    z = TRUTH["damping_ratio"]
    a_m = np.array([[0.0, 1.0], [-(wn**2), -2 * z * wn]])
    b_m = np.array([[0.0], [1.0]])
    c_m = np.array([[-(wn**2), -2 * z * wn]])
    # first-order hold: the zero-order hold leaves a spurious f^2 floor below the mode (x 28 at 60 Hz)
    ad, bd, cd, dd, _ = cont2discrete((a_m, b_m, c_m, np.array([[1.0]])), 1.0 / FS, method="foh")
    u = rng.standard_normal(n) * np.sqrt(TRUTH["forcing_level"] * FS / 2.0)
    u *= (v / V0) ** (0.5 * TRUTH["speed_exponent"])
    num, den = ss2tf(ad, bd, cd, dd)
    return t, v, lfilter(num[0], den, u)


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
        rms.append(runs.window_rms_bins(t, v, a, 0.1, centres))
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


@pytest.fixture(scope="module")
def calibrated(synthetic):
    return calibrate_condition(synthetic, FLAT, CAL_CFG, "synth")


def test_welch_gain_is_the_expected_welch_psd_of_a_narrow_mode():
    """The model's Welch gain against the exact convolution with the Hann window's kernel: a
    mode narrower than a bin is off by an order of magnitude at bin centres, not after it."""
    fs, nper, fn = 20000.0, 2048, 950.3
    df = fs / nper
    f = np.arange(80, 115) * df
    dk = np.linspace(-24, 24, 48 * 64 + 1)
    kk = spectra.window_kernel(dk)
    assert np.trapezoid(kk, dk) == pytest.approx(1.0, abs=1e-6)
    for z in (1e-3, 0.05):
        ff = np.arange(0, fs / 2, min(df / 200, z * fn / 20))
        g = spectra.sdof_gain(ff, fn, z)
        exact = []
        for fk in f:
            sel = np.abs(ff - fk) < 24 * df
            exact.append(np.trapezoid(g[sel] * np.interp((ff[sel] - fk) / df, dk, kk) / df, ff[sel]))
        model = spectra.welch_gain(f, fn, np.array([z]), df)[0]
        assert np.max(np.abs(model / np.array(exact) - 1)) < 0.01, z
    # at the narrow mode's bin centres the plain gain is far off (the smoothing matters)
    plain = spectra.sdof_gain(f, fn, 1e-3)
    assert np.max(np.abs(spectra.welch_gain(f, fn, np.array([1e-3]), df)[0] / plain - 1)) > 0.5


def test_calibration_recovers_known_mode_damping_and_forcing(calibrated):
    doc = calibrated
    t = doc["tangential"]
    assert doc["format"] == FORMAT and doc["status"] == "ok", doc["reasons"]
    assert doc["training_runs"] == [1, 3, 5, 7] and doc["heldout_runs"] == [2, 4, 6, 8]
    assert t["frequency"] == pytest.approx(TRUTH["frequency"], rel=0.005)
    # flat friction: the structural damping is the modal one
    assert t["structural_damping_ratio"] == pytest.approx(TRUTH["damping_ratio"], rel=0.15)
    # the forcing: white in frequency at the generator's level, its law in speed v^0.8, whatever
    # the family chosen (no exponent fixed in advance)
    fc = Forcing.from_document(doc["forcing"])
    assert float(fc.psd(np.array([TRUTH["frequency"]]), V0)[0]) == pytest.approx(
        TRUTH["forcing_level"], rel=0.15
    )
    for v in (20.0, 40.0):
        assert float(fc.law(v) / fc.law(V0)) == pytest.approx((v / V0) ** TRUTH["speed_exponent"], rel=0.15)
    lo, hi = (float(fc.psd(np.array([f]), V0)[0]) for f in (400.0, 4000.0))
    assert 0.5 < lo / hi < 2.0  # white: no decade of slope across the band
    # every family was fitted and scored on held-out folds; the chosen one scores best
    table = doc["selection"]["families"]
    assert set(table) == set(CAL_CFG["families"]) and doc["selection"]["folds"] == 2
    ll = {f: r["cv_log_likelihood"] for f, r in table.items() if not r["at_bound"]}
    assert t["family"] == max(ll, key=ll.get)
    # draws: the friction law's and the model's uncertainty, finite and around the fit
    x = np.array(doc["draws"]["x"])
    assert x.shape == (CAL_CFG["draws"], len(doc["draws"]["names"])) and np.isfinite(x).all()
    assert abs(np.median(x[:, 0]) - math.log(t["frequency"])) < 0.01
    assert t["stiffness"] == pytest.approx(CAL_CFG["pad_mass"] * (2 * math.pi * t["frequency"]) ** 2)


def test_calibration_is_deterministic_and_independent_of_the_heldout_runs(synthetic, calibrated, tmp_path):
    assert calibrate_condition(synthetic, FLAT, CAL_CFG, "synth", workers=2) == calibrated
    with xr.open_dataset(synthetic) as ds:
        ds = ds.load()
    ds["psd_acc_tangential"][1] *= 10.0  # run 2: held out
    ds["rms_acc_tangential"][1] *= 3.0
    write_netcdf(ds, tmp_path / "x.nc")
    c = calibrate_condition(tmp_path / "x.nc", FLAT, CAL_CFG, "synth")
    assert c["tangential"] == calibrated["tangential"] and c["draws"] == calibrated["draws"]


def test_damping_at_its_bound_is_a_failed_calibration(synthetic):
    cfg = copy.deepcopy(CAL_CFG)
    cfg["damping"].update(max=0.01, search_max=0.01)  # the generator's 0.035 is out of reach
    doc = calibrate_condition(synthetic, FLAT, cfg, "synth")
    assert doc["status"] == "failed"
    assert any("structural_damping" in r for r in doc["reasons"]), doc["reasons"]


def test_bad_condition_file_is_named(synthetic, tmp_path):
    with xr.open_dataset(synthetic) as ds:
        ds = ds.load()
    write_netcdf(ds.drop_vars("psd_acc_tangential"), tmp_path / "a.nc")
    with pytest.raises(InputDataError, match=r"a\.nc.*psd_acc_tangential"):
        calibrate_condition(tmp_path / "a.nc", FLAT, CAL_CFG, "synth")
    d2 = ds.copy()
    d2.attrs = {k: v for k, v in ds.attrs.items() if k != "nominal_speed"}
    write_netcdf(d2, tmp_path / "b.nc")
    with pytest.raises(InputDataError, match="nominal_speed"):
        calibrate_condition(tmp_path / "b.nc", FLAT, CAL_CFG, "synth")
    write_json(tmp_path / "c.json", {"format": "other"})
    with pytest.raises(InputDataError, match="format"):
        read_calibration(tmp_path / "c.json")


def test_forcing_series_has_the_calibrated_psd():
    fc = Forcing("temporal", (1.0,), ((3.0e-3, 1.0),), 0.0, 1000.0, 50.0, (400.0, 2500.0))
    dt = 1e-4
    u = forcing_series(fc, np.full(2**18, 25.0), dt, np.random.default_rng(1))  # half v_ref: x 0.5
    f, p = welch(u, fs=1 / dt, nperseg=4096)
    band = (f > 600) & (f < 2000)
    expect = 0.5 * 3.0e-3 * (f[band] / 1000.0) ** -1.0
    assert np.median(p[band] / expect) == pytest.approx(1.0, rel=0.05)
    assert np.mean(p[(f > 100) & (f < 300)]) < 1e-3 * np.mean(expect)  # nothing outside the band
    # beyond the fitted speeds the law holds its end value (no extrapolation)
    held = Forcing(
        "temporal", (1.0,), ((3.0e-3, 4.0),), 0.0, 1000.0, 50.0, (400.0, 2500.0), None, (20.0, 60.0)
    )
    assert float(held.law(5.0)) == pytest.approx(float(held.law(20.0)))


def test_stability_branches_and_draws():
    unstable = np.array([False] * 60 + [True] * 40)
    pick = P.stratified_draws(unstable, 5, 0.05)
    assert sum(unstable[i] for i in pick) == 2 and len(pick) == 5
    # a rare branch still gets one run; an impossible one none
    rare = np.array([True] * 6 + [False] * 94)
    assert sum(rare[i] for i in P.stratified_draws(rare, 5, 0.05)) == 1
    assert P.stratified_draws(np.zeros(100, bool), 5, 0.05) == [0, 1, 2, 3, 4]
    assert P.branch_summary(0.4, 0.05) == "quiet or self-excited, P(self-excited) = 0.4"
    assert P.branch_summary(0.01, 0.05) == "quiet" and P.branch_summary(0.99, 0.05) == "self-excited"


def test_predicted_zeta_and_p_self_excited_follow_the_friction_draws(calibrated, synthetic):
    """The drag's stability under the draws: a law whose slope is made negative enough at
    a drag speed makes the mode self-excited there (P = 1), the flat law never (P = 0)."""
    from brakefiv.calibrate.data import geometry, read_condition

    cond = read_condition(synthetic, CAL_CFG)
    geom = geometry(cond, np.flatnonzero(cond.train_mask(2)), CAL_CFG["pad_mass"], 12)
    modes = draw_modes(calibrated, 20)
    an = P.analytic_drag(modes, geom, 10.0, 2.0, cond.f, cond.df, (50.0, 5000.0))
    assert np.all(an["zeta_eff"] > 0)
    n = len(calibrated["draws"]["x"])
    steep = calibrated | {"draws": {**calibrated["draws"], "friction": [[0.4, 0.9, 1.0, 60.0]] * n}}
    m = draw_modes(steep, 20)
    an2 = P.analytic_drag(m, geom, 2.0, 2.0, cond.f, cond.df, (50.0, 5000.0))
    z_expected = m[0].structural_damping_ratio + m[0].coupling(geom) * geom.slope_at(m[0].friction, 2.0)
    assert an2["zeta_eff"][0] == pytest.approx(z_expected)
    assert z_expected < 0 and float(np.mean(an2["zeta_eff"] < 0)) == 1.0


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
    y0 = model.equilibrium(30.0, FALLING)
    y0[1] += 1e-3
    num = runs.Numerics()
    a = K.integrate(y0, p, 0.05, 1e-4, 1e-6, num.atol_vector(), 1e-4)
    b = K.integrate_forced(y0, p, np.zeros(4000), 0.05, 1e-4, 1e-6, num.atol_vector(), 1e-4)
    c = K.integrate_forced(y0, p, np.empty(0), 0.05, 1e-4, 1e-6, num.atol_vector(), 1e-4)
    for x, y, z in zip(a[:3], b[:3], c[:3], strict=True):
        assert np.array_equal(x, y) and np.array_equal(x, z)
    res = runs.run_stop(model, FALLING, 30.0, 25.0, 5.0, num, forcing=(dt, u))
    assert np.isfinite(res["f"]).all() and np.abs(res["f"][:, 1]).max() > 1.0


def test_calibrated_stops_reproduce_the_synthetic_level(calibrated, synthetic):
    """The calibrated model, simulated, gives the generator's RMS within a dB where the
    friction is flat (linear forced response), and the dominant frequency within 1 %."""
    from brakefiv.calibrate.scores import dominant, level_difference_db, welch_psd

    model = rig_model(SIM["rig"], RIG_ATTRS)
    fr = Friction.of("stribeck", FLAT["params"])
    cfg = {**CAL_CFG, "stops": 2}
    pub = runs.run_stop(model, fr, V0, 20.0, 30.0, runs.Numerics(dt_out=1e-3))
    hist = (pub["t"], pub["y"][:, 5] * model.rolling_radius * 3.6)
    modes = [central_mode(calibrated)] * 2
    args = (model, modes, calibrated, V0, 20.0, 30.0, runs.Numerics(), 0.0, cfg, "synth", 5.0, FS, hist)
    sims = C.simulate_stops(*args)
    par = C.simulate_stops(*args, workers=2)
    for a, b in zip(sims, par, strict=True):
        for key in ("t", "speed", "acc"):
            np.testing.assert_array_equal(a[key], b[key])
    with xr.open_dataset(synthetic) as ds:
        ds = ds.load()
    centres = ds["speed_bin"].values
    sim_runs = np.array([runs.window_rms_bins(r["t"], r["speed"], r["acc"], 0.1, centres) for r in sims])
    lv = level_difference_db(ds["rms_acc_tangential"].values, sim_runs)
    assert lv["bins"] >= 5 and abs(lv["mean_db"]) < 1.0
    f = ds["frequency"].values
    psd = np.nanmean([welch_psd(r["t"], r["acc"], 0.1024, 0.5, f) for r in sims], axis=0)
    assert dominant(f, psd, 100.0, 5000.0) == pytest.approx(TRUTH["frequency"], rel=0.01)
    # the broadband content outside the mode band is there (the old forcing stopped at 2 f_n):
    # the simulated PSD at 4 kHz within a factor 2 of the measured one
    pm = np.nanmean(ds["psd_acc_tangential"].values, axis=0)
    i = int(np.argmin(np.abs(f - 4000.0)))
    assert 0.5 < psd[i] / pm[i] < 2.0


def _vib_files(tmp_path, gain_db, f_sim, second, interval=None, peaks=None):
    vb = np.arange(1.25, 75, 2.5)
    f = np.arange(0.0, 2500.0, 10.0)

    def mode(f0):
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
    attrs = {"prediction": "calibrated", "dominant_frequency_calibrated": f_sim}
    if interval is not None:
        attrs |= {"level_difference_db_interval_all": json.dumps(interval), "predictive_level": 0.9}
    if peaks is not None:
        attrs |= {
            "dominant_frequency_predicted": json.dumps(peaks),
            "predictive_branch_min_probability": 0.05,
        }
    sim = xr.Dataset(
        {"rms_acc_tangential_sim": ("speed_bin", rms[0] * 10 ** (-gain_db / 20))},
        coords={"speed_bin": vb},
        attrs=attrs,
    )
    write_netcdf(sim, tmp_path / "stop.nc")
    d = TEST_CFG["diagnose"]
    cfg = {
        "unexplained_db": d["unexplained_db"],
        "unexplained_frequency": d["unexplained_frequency"],
        "signature_z": d["signature_z"],
        "spectral": {"dominant_min_frequency": 100.0, "dominant_max_frequency": 5000.0},
    }
    return stop, cfg


@pytest.mark.parametrize(
    ("gain_db", "interval", "peaks", "flags"),
    [
        # no interval (the model as published or an older file): the fixed 3 dB criterion
        (4.0, None, None, {"RMS"}),
        (1.0, None, None, set()),
        # with the predictive interval, only outside it: a 4 dB residual inside a wide interval
        # is explained, a 1 dB residual outside a narrow one is not
        (4.0, [-6.0, 6.0], None, set()),
        (4.0, [-0.5, 0.5], None, {"RMS"}),
        # ... and a 1 dB residual outside a narrow one is within the model-form tolerance (3 dB)
        (1.0, [-0.5, 0.5], None, set()),
        # the dominant frequency: explained by any predicted peak of probability >= 0.05
        (
            0.0,
            [-1.0, 1.0],
            [{"frequency": 1500.0, "probability": 0.7}, {"frequency": 1000.0, "probability": 0.3}],
            set(),
        ),
        (
            0.0,
            [-1.0, 1.0],
            [{"frequency": 1500.0, "probability": 0.98}, {"frequency": 1000.0, "probability": 0.02}],
            {"dominant"},
        ),
    ],
)
def test_unexplained_only_outside_the_predictive_interval(tmp_path, gain_db, interval, peaks, flags):
    from brakefiv.diagnose.calibration import compare_vibration

    stop, cfg = _vib_files(tmp_path, gain_db, 1000.0 if peaks is None else 1500.0, 0.1, interval, peaks)
    _, entry, unexplained = compare_vibration(stop, tmp_path / "stop.nc", 20.0, cfg)
    assert entry["vibration_rms"]["mean_level_difference_db"] == pytest.approx(gain_db, abs=1e-9)
    assert {u["quantity"].split()[0] for u in unexplained} == flags
    for u in unexplained:
        assert u["label"] == "unexplained" and u["criterion"]


def test_drag_explained_by_either_plausible_branch(tmp_path):
    """A drag near the stability boundary: measured on the self-excited branch of probability
    0.4 is explained; the same level with the branch at probability 0.01 is not."""
    from brakefiv.diagnose.calibration import compare_drags

    f = np.arange(0.0, 2000.0, 10.0)
    meas = np.array([[1600.0, 1700.0, 1500.0]])

    def write(p_se, name):
        pred = {
            "12": {
                "p_self_excited": p_se,
                "summary": P.branch_summary(p_se, 0.05),
                "branches": {
                    "quiet": {
                        "probability": 1 - p_se,
                        "level_db": 30.0,
                        "interval_db": [27.0, 33.0],
                        "dominant_frequency": [{"frequency": 410.0, "probability": 1.0}],
                    },
                    "self-excited": {
                        "probability": p_se,
                        "level_db": 64.0,
                        "interval_db": [61.0, 67.0],
                        "dominant_frequency": [{"frequency": 410.0, "probability": 1.0}],
                    },
                },
            }
        }
        ds = xr.Dataset(
            {
                "rms_acc_tangential_exp_runs": (("drag_speed", "run_index"), meas),
                "level_difference_db": ("drag_speed", [34.0]),
                "dominant_frequency_exp": ("drag_speed", [410.0]),
                "dominant_frequency_sim": ("drag_speed", [410.0]),
                "psd_acc_tangential_sim": (("drag_speed", "frequency"), np.ones((1, f.size))),
            },
            coords={"drag_speed": [12.0], "frequency": f, "sim_run": [1, 2], "run_index": [1, 2, 3]},
            attrs={
                "predictions": json.dumps(pred),
                "predictive_branch_min_probability": 0.05,
                "predictive_level": 0.9,
            },
        )
        write_netcdf(ds, tmp_path / name)
        return tmp_path / name

    cfg = {"unexplained_db": 3.0, "unexplained_frequency": 0.05}
    out, unexplained = compare_drags(write(0.4, "a.nc"), 15.0, cfg)
    assert unexplained == [] and out["12"]["explained_by"] == "self-excited"
    _, unexplained = compare_drags(write(0.01, "b.nc"), 15.0, cfg)
    assert [u["quantity"].split()[0] for u in unexplained] == ["RMS"]


def test_heldout_headline_moves_with_heldout_runs_only(calibrated, synthetic, tmp_path):
    """validation.json scores the model on the held-out runs: changing a held-out run moves the
    headline; changing a training run (model and calibration unchanged) moves only the nulls."""
    d = tmp_path
    cal = calibrated
    write_json(d / "vibration.json", cal)
    write_json(d / "params_train.json", FLAT)
    with xr.open_dataset(synthetic) as ds:
        ds = ds.load()
    sim = xr.Dataset(
        {
            "rms_acc_tangential_sim": ("speed_bin", np.nanmean(ds["rms_acc_tangential"].values, axis=0)),
            "psd_acc_tangential_sim": ("frequency", np.nanmean(ds["psd_acc_tangential"].values, axis=0)),
        },
        coords={"speed_bin": ds["speed_bin"].values, "frequency": ds["frequency"].values},
        attrs={
            "published_pad_frequency": 950.0,
            "dominant_frequency_predicted": json.dumps([{"frequency": 1230.0, "probability": 1.0}]),
        },
    )
    write_netcdf(sim, d / "stop.nc")
    cfg = {**CAL_CFG, "rmse_threshold": 10.0}

    def headline(path):
        v = validation(
            read_calibration(d / "vibration.json"),
            str(d / "params_train.json"),
            str(path),
            str(d / "stop.nc"),
            None,
            cfg,
            "synth",
            "synthetic",
        )
        c = next(c for c in v["criteria"] if c["id"] == "stop_rms_nrmse_range")
        return c["value"], {n["name"]: n["value"] for n in c["nulls"]}, v

    base, nulls, doc = headline(synthetic)
    assert doc["schema"] == "brakefiv-validation/1" and doc["heldout_runs"] == [2, 4, 6, 8]
    assert set(nulls) == {"zero", "constant_mean", "training_mean_curve", "exponential_3p"}
    ids = {c["id"] for c in doc["criteria"]}
    assert {"stop_rms_nrmse_range", "stop_rms_nrmse_mean", "stop_dominant_frequency"} <= ids
    assert any(i.startswith("stop_psd_band_") for i in ids)
    for run, moves in ((1, False), (2, True)):  # run 1 trains, run 2 is held out
        mod = ds.copy(deep=True)
        mod["rms_acc_tangential"][run - 1] *= 1.5
        write_netcdf(mod, d / f"m{run}.nc")
        value, nl, _ = headline(d / f"m{run}.nc")
        assert (value != pytest.approx(base, rel=1e-9)) is moves
        assert nl["training_mean_curve"] != pytest.approx(nulls["training_mean_curve"], rel=1e-9)


STAGES = ["rig", "preprocess", "identify", "calibrate", "paperb", "simulate", "diagnose", "figures", "report"]


def test_no_import_runs_from_a_lower_stage_up_to_a_higher_one():
    """Every import of the package, module-level or inside a function, between the stages
    rig -> preprocess -> identify -> calibrate -> (paperb) -> simulate -> diagnose -> figures ->
    report goes down (paper B's models are below the simulate stage, which takes its
    travelling wave); the shared top-level modules (laws, split, io, units, ...) import no stage."""
    root = REPO / "src" / "brakefiv"

    def stage(mod: str) -> str | None:
        parts = mod.split(".")
        return parts[1] if len(parts) > 1 and parts[1] in STAGES else None

    up = []
    for path in root.rglob("*.py"):
        mod = ".".join(path.relative_to(root.parent).with_suffix("").parts).removesuffix(".__init__")
        src = stage(mod)
        for node in ast.walk(ast.parse(path.read_text())):
            names = []
            if isinstance(node, ast.ImportFrom) and node.module and not node.level:
                names = [node.module]
            elif isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            for name in names:
                dst = stage(name) if name.startswith("brakefiv") else None
                if dst is None or dst == src:
                    continue
                if src is None or STAGES.index(dst) > STAGES.index(src):
                    up.append((mod, name))
    assert up == []


def _mu_v_condition(path: Path, mu_of_run: dict, noise: float = 0.004, seed: int = 5) -> Path:
    """A condition file of mu_v(run, sliding_speed) only (both directions), each run its own law."""
    rng = np.random.default_rng(seed)
    half = np.geomspace(0.005, 0.4, 12)
    v = np.concatenate([-half[::-1], half])
    runs = sorted(mu_of_run)
    mu = np.array([mu_of_run[r](v) + rng.normal(0.0, noise, v.size) for r in runs])
    xr.Dataset(
        {"mu_v": (("run", "sliding_speed"), mu, {"units": "1"})},
        coords={"run": np.array(runs), "sliding_speed": v},
    ).to_netcdf(path)
    return path


def test_training_friction_follows_the_selection_of_identify_box_data(tmp_path):
    """identify.box: data: the calibration's friction law is the law selected on the training runs
    only (Coulomb + viscous here, not eq. (1)), with its bootstrap over the training runs as the
    predictive draws; the held-out runs (here of another law) change nothing."""
    from brakefiv.calibrate.friction import friction_draws, identify_training

    d = yaml.safe_load((REPO / "tests" / "config" / "test.yaml").read_text())["identify"]
    cfg = {**d, "box": "data", "uncertainty": {"bootstrap": 12, "profile_steps": 3}}

    def visc(v):
        return 0.05 * np.sign(v) + 1.5 * v

    def hump(v):  # eq. (1)-like with a hump: what a peeking selection would see
        return np.sign(v) * (0.4 + 0.5 * np.exp(-np.abs(v) / 0.02))

    train = [1, 3, 5, 7]
    a = _mu_v_condition(tmp_path / "a.nc", {r: (visc if r in train else hump) for r in range(1, 9)})
    b = _mu_v_condition(tmp_path / "b.nc", {r: visc for r in range(1, 9)})
    doc = identify_training(a, train, cfg, 11, "t", 20.0)
    assert doc["model"] == "coulomb_viscous" and doc["form"] == "coulomb_viscous", doc.get("selection")
    assert doc["fitted_on"] == "training runs only" and doc["training_runs"] == train
    assert doc["params"]["F_v"] == pytest.approx(1.5, rel=0.05)
    assert doc["params"]["F_c"] == pytest.approx(0.05, rel=0.15)
    # the held-out runs never enter: another law in them gives the same document
    assert identify_training(b, train, cfg, 11, "t", 20.0)["params"] == doc["params"]
    law, draws = friction_draws(doc, 50, np.random.default_rng(0))
    assert law.law.name == "coulomb_viscous" and draws.shape == (50, 2)
    sd = np.std(draws, axis=0, ddof=1)
    assert np.all(sd > 0) and sd[list(law.names).index("F_v")] < 0.05


def test_parameter_draws_carry_the_training_means_run_level_scatter(synthetic, tmp_path):
    """A run's level scatters as a whole (a gain per run, common to every bin and band): the
    training mean's error is then common to every bin, the fit's residuals do not see it, and
    only the bootstrap over the training runs does. The draws' spread of the predicted log RMS
    is that of a mean of the training runs' gains (exact for the bootstrap: their s.d. / sqrt(n))."""
    from brakefiv.calibrate.data import geometry, read_condition

    with xr.open_dataset(synthetic) as ds:
        ds = ds.load()
    gain = np.exp(np.random.default_rng(4).normal(0.0, 0.25, ds.sizes["run"]))  # power, ~1.1 dB s.d.
    ds["psd_acc_tangential"] = ds["psd_acc_tangential"] * gain[:, None]
    ds["rms_acc_tangential"] = ds["rms_acc_tangential"] * np.sqrt(gain)[:, None]
    write_netcdf(ds, tmp_path / "gain.nc")
    cal = calibrate_condition(tmp_path / "gain.nc", FLAT, CAL_CFG, "synth")
    assert cal["draws"]["covariance_method"].startswith("bootstrap over the training runs")
    cond = read_condition(tmp_path / "gain.nc", CAL_CFG)
    rows = np.flatnonzero(np.isin(cond.runs, cal["training_runs"]))
    geom = geometry(cond, rows, cal["pad_mass"], int(CAL_CFG["speed_subdivisions"]))
    band = (cal["tangential"]["band_low"], cal["tangential"]["band_high"])
    an = P.analytic_stop(draw_modes(cal), geom, cond.f, cond.df, band, cond.psd_window)
    spread = np.nanmedian(np.std(np.log(an["rms"][:, 3:-3]), axis=0))
    expected = 0.5 * np.std(np.log(gain[rows])) / math.sqrt(rows.size)
    assert spread == pytest.approx(expected, rel=0.4), (spread, expected)
    # the fit's curvature alone gives a fraction of it
    names = cal["draws"]["names"]
    curv = np.array(cal["draws"]["curvature_covariance"])
    i = names.index("log_level_1")
    assert math.sqrt(curv[i, i]) < 0.7 * math.sqrt(np.array(cal["draws"]["covariance"])[i, i])


def test_heldout_mean_scatter_has_the_run_level_and_the_independent_part():
    """The held-out score's scatter term: a run level common to every bin (t with the runs'
    degrees of freedom) plus an independent part per bin, each from the training runs."""
    rng = np.random.default_rng(3)
    log_runs = rng.normal(0.0, 0.1, (6, 1)) + rng.normal(0.0, 0.04, (6, 40))
    z = P.heldout_mean_scatter(np.random.default_rng(0), 100_000, log_runs, 4)
    dev = log_runs - log_runs.mean(axis=0)
    level = dev.mean(axis=1)
    sd_level = np.std(level, ddof=1)
    sd_bin = np.sqrt(np.sum((dev - level[:, None]) ** 2, axis=0) / 5)
    common = z.mean(axis=1)  # the independent part averages out over 40 bins
    assert np.std(common) == pytest.approx(sd_level / 2.0 * math.sqrt(5 / 3), rel=0.05)
    # each bin: the level's t_5 variance plus its own independent part (chi2 scale with 195 dof)
    total = np.sqrt(sd_level**2 * 5 / 3 + sd_bin**2 * 195 / 193) / 2.0
    np.testing.assert_allclose(np.std(z, axis=0), total, rtol=0.03)
    assert P.independent_scatter(np.exp(log_runs)) == pytest.approx(P.pooled(sd_bin), rel=1e-12)
    # the fit's residual beyond the training mean's own scatter is the model's error
    cal = {"tangential": {"level_log_rms_residual": 0.1}}
    assert P.form_sd(cal, "rms") == pytest.approx(0.05)
    assert P.form_sd(cal, "rms", 0.03) == pytest.approx(0.04)
    assert P.form_sd(cal, "rms", 0.06) == 0.0
    assert P.form_sd(cal, "rms", float("nan")) == pytest.approx(0.05)


@pytest.mark.parametrize(
    "level_sd, bin_sd",
    [(0.1, 0.05), (0.0, 0.15)],
    ids=["run-level scatter dominates", "independent bins"],
)
def test_heldout_score_interval_covers_with_few_training_runs(level_sd, bin_sd):
    """The RMSE score's predictive interval (validate._synthetic_heldout's construction) on a
    Gaussian toy with 4 training and 4 held-out runs over 22 bins: within a few points of its
    nominal 90 % whether a run's level scatters as a whole or the bins independently. Neither
    earlier construction is: a bootstrap of the 4 training runs for the held-out means
    under-covers with a run level, and one multivariate-t scale for all bins over-covers with
    independent bins (the second generator's case: there the misses fell below the interval)."""
    rng = np.random.default_rng(1)
    nt = nh = 4
    k, trials = 2000, 300
    hits = dict.fromkeys(("bootstrap", "one t scale", "two-level"), 0)
    for _ in range(trials):
        runs = np.exp(
            rng.normal(0.0, level_sd, (nt + nh, 1))
            + rng.normal(0.0, bin_sd, (nt + nh, 22))
            + np.linspace(0, 1, 22)
        )
        tr, he = runs[:nt], runs[nt:]
        model = tr.mean(axis=0)  # the fit to the training mean
        value = np.sqrt(np.mean((model - he.mean(axis=0)) ** 2))
        base = np.log(tr[rng.integers(0, nt, (k, nt))].mean(axis=1)) - np.log(model)  # parameters' bootstrap
        lt = np.log(tr)
        r = (rng.standard_normal((k, nt)) @ (lt - lt.mean(axis=0))) / math.sqrt(nt - 1)
        eps = {
            "bootstrap": np.log(tr[rng.integers(0, nt, (k, nh))].mean(axis=1)) - np.log(model),
            "one t scale": r * np.sqrt((nt - 1) / rng.chisquare(nt - 1, (k, 1))) / math.sqrt(nh),
            "two-level": P.heldout_mean_scatter(rng, k, lt, nh),
        }
        for name, e in eps.items():
            d = np.sqrt(np.mean((model * (1.0 - np.exp(base + e))) ** 2, axis=1))
            lo, hi = P.interval(d, 0.9)
            hits[name] += bool(lo <= value <= hi)
    cover = {n: h / trials for n, h in hits.items()}
    assert 0.85 <= cover["two-level"] <= 0.97, cover
    if level_sd > 0:
        assert cover["bootstrap"] < 0.87, cover
    else:
        assert cover["one t scale"] > 0.98, cover
