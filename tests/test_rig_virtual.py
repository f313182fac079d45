"""The virtual rig: physics, determinism, truth separation, kernel vs reference, calibration."""

from __future__ import annotations

import copy
import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml
from scipy.optimize import curve_fit
from test_laws import MU_LAWS

from brakefiv.errors import ConfigError
from brakefiv.laws import Friction, stribeck
from brakefiv.rig import format as rf
from brakefiv.rig import kernel
from brakefiv.rig.virtual import run_settings, simulate_run

REPO = Path(__file__).resolve().parents[1]
PAPER = yaml.safe_load((REPO / "config" / "config.yaml").read_text())["campaigns"]["paper"]
FS = 5000.0


def campaign(**changes: Any) -> dict[str, Any]:
    c = copy.deepcopy(PAPER)
    c["sample_rate"] = FS
    for k, v in changes.items():
        c[k] = v
    return c


def run(c: dict[str, Any], mode: str = "stop", speed: float = 70.0, temp: float = 20.0, r: int = 1):
    if mode == "drag" and speed not in c["drags"]["speeds"]:
        c = copy.deepcopy(c)
        c["drags"]["speeds"] = [speed]
    return simulate_run(run_settings(c, temp, mode, speed, r), mode, speed, r, "unit")


def mu_of(ds) -> np.ndarray:
    return ds.torque.values / (ds.attrs["pads"] * ds.attrs["friction_radius"] * ds.normal_force.values)


def vr_of(ds) -> np.ndarray:
    return ds.speed.values / 3.6 * ds.attrs["friction_radius"] / ds.attrs["wheel_radius"]


@pytest.fixture(scope="module")
def stops() -> dict[float, tuple]:
    c = campaign()
    return {t: run(c, temp=t) for t in (20.0, -20.0)}


def test_stop_is_valid_and_realistic(stops) -> None:
    for temp, (ds, truth) in stops.items():
        attrs = rf.validate_rig(ds)
        assert attrs["ambient_temperature"] == temp and attrs["test_mode"] == "stop"
        assert 10.0 <= truth["duration"] <= 30.0, truth["duration"]
        assert ds.speed.values[0] == pytest.approx(70.0, abs=0.1)
        assert ds.speed.values[-1] < 1.0
        assert np.all(np.diff(ds.speed.values[:: int(FS) // 10]) <= 0.05)  # decelerating
        assert ds.sizes["time"] == truth["samples"]
        assert float(ds.time[1] - ds.time[0]) == pytest.approx(1 / FS)
        assert "disc_temperature" not in ds
        for name, units in rf.VARIABLES.items():
            assert ds[name].dtype == np.float32 and ds[name].attrs["units"] == units
            assert ds[name].attrs["long_name"]


def test_truth_only_in_truth(stops) -> None:
    ds, truth = stops[20.0]
    text = json.dumps({k: str(v) for k, v in ds.attrs.items()}) + json.dumps(
        {v: ds[v].attrs for v in ds.variables}
    )
    law = PAPER["temperatures"][0]["friction"]
    for secret in (
        *(str(law[k]) for k in ("mu_s", "mu_k", "alpha", "beta")),
        "mu_s",
        "friction_factor",
        "effects",
    ):
        assert secret not in text
    assert set(ds.attrs) == set(rf.ATTRIBUTES) | {"source"}
    assert truth["friction"]["params"] == {k: float(law[k]) for k in ("mu_s", "mu_k", "alpha", "beta")}
    assert truth["effects"] == []
    assert {"friction_factor", "clamp_force", "roughness_factor"} <= set(truth["draws"])


def test_mu_recovers_ground_truth(stops) -> None:
    """Binned mu(v_r) of one stop follows the truth law (x the run's friction factor) within the noise."""
    for ds, truth in stops.values():
        p = truth["friction"]["params"]
        g = truth["draws"]["friction_factor"]
        mu, vr = mu_of(ds), vr_of(ds)
        edges = np.linspace(0.3, 5.4, 18)
        for lo, hi in zip(edges[:-1], edges[1:], strict=True):
            m = (vr >= lo) & (vr < hi)
            expected = g * stribeck(vr[m], p["mu_k"], p["mu_s"], p["alpha"], p["beta"]).mean()
            assert mu[m].mean() == pytest.approx(expected, rel=0.08), (lo, hi)


def test_bit_identical_regeneration(tmp_path: Path) -> None:
    c = campaign(effects=[{"name": "sensor_hum"}, {"name": "thermal_fade"}], record_disc_temperature=True)
    a, ta = run(c, "drag", 30.0, r=2)
    b, tb = run(c, "drag", 30.0, r=2)
    rf.write_rig(a, tmp_path / "a.nc")
    rf.write_rig(b, tmp_path / "b.nc")
    assert (tmp_path / "a.nc").read_bytes() == (tmp_path / "b.nc").read_bytes()
    assert json.dumps(ta, sort_keys=True) == json.dumps(tb, sort_keys=True)
    other, _ = run(c, "drag", 30.0, r=3)
    assert not np.array_equal(other.torque.values, a.torque.values)
    assert "disc_temperature" in a and a.disc_temperature.attrs["units"] == "degC"


@pytest.mark.parametrize("name", sorted(MU_LAWS))
def test_kernel_matches_reference(name: str) -> None:
    """The numba kernel and the plain Python reference agree on a short run, for every law."""
    law = Friction.of(name, MU_LAWS[name])
    rng = np.random.default_rng(0)
    L = 4096
    p = dict.fromkeys(kernel.P_NAMES, 0.0)
    p.update(
        dt=1 / 80000, substeps=4, drag=0.0, omega0=40.0, omega_end=0.1, R=0.13, J=25.0, F_b=500.0,
        m_t=0.5, c_t=300.0, k_t=1.78e7, m_n=0.5, c_n=250.0, k_n=6e6, k_c=3.5e7, m_d=3.0, c_d=330.0,
        k_d=3.6e8, kappa=0.115, g=1.01, c_v=0.01, tau=0.05, gamma=0.004, C_th=1500.0, h_th=15.0,
        T_amb=20.0, v_e=0.01, **kernel.friction_slots(law),
    )  # fmt: skip
    pvec = np.array([p[k] for k in kernel.P_NAMES])
    surface = rng.normal(0, 3e-7, (2, L))
    mu_track = rng.normal(0, 0.02, (2, L))
    clamp = 0.05 * np.cos(2 * np.arange(L) * 2 * np.pi / L)
    drift = rng.normal(0, 0.01, 300)
    out_c = np.zeros((kernel.N_OUT, 1200), np.float32)
    out_r = np.zeros((kernel.N_OUT, 1200), np.float32)
    n_c = kernel.integrate(pvec, 300, surface, mu_track, clamp, drift, out_c)
    n_r = kernel.integrate_reference(pvec, 300, surface, mu_track, clamp, drift, out_r)
    assert n_c == n_r == 1200
    np.testing.assert_allclose(out_c, out_r, rtol=1e-5, atol=1e-6 * np.abs(out_r).max())
    assert np.ptp(out_c[0]) > 0  # something happened


def test_energy_balance_of_a_stop(stops) -> None:
    """Kinetic energy of the flywheel = friction work: J (w0^2 - w1^2)/2 = integral of torque x omega."""
    ds, truth = stops[20.0]
    J = PAPER["rig"]["inertia"]
    w = ds.speed.values.astype(float) / 3.6 / ds.attrs["wheel_radius"]
    work = np.sum(ds.torque.values.astype(float) * w) / FS
    assert work == pytest.approx(0.5 * J * (w[0] ** 2 - w[-1] ** 2), rel=0.02)


def test_paper_findings_where_physics_gives_them(stops) -> None:
    """Vibration rises at low speed at 20 degC (negative Stribeck slope); see docs/virtual-rig.md."""
    ds, _ = stops[20.0]
    v, a = ds.speed.values, ds.acc_tangential.values
    high = a[(v > 40) & (v < 60)].std()
    low = a[(v > 2) & (v < 8)].std()
    assert low > 1.3 * high


def _fit_stats(c: dict, temp: float, runs: int) -> tuple[float, float]:
    edges = np.geomspace(0.01, 6.5, 26)
    v_pts, mu_pts = [], []
    for r in range(1, runs + 1):
        ds, _ = run(c, temp=temp, r=r)
        mu, vr = mu_of(ds), vr_of(ds)
        idx = np.digitize(vr, edges)
        for b in range(1, len(edges)):
            m = idx == b
            if m.sum() >= 100:
                v_pts.append(vr[m].mean())
                mu_pts.append(mu[m].mean())
    v, y = np.array(v_pts), np.array(mu_pts)

    def f(v, mk, ms, a, b):
        return stribeck(v, mk, ms, a, b)

    popt, _ = curve_fit(f, v, y, p0=[0.4, 0.85, 1.5, 5.0], bounds=([0.3, 0.5, 0.1, 0.1], [0.5, 2.0, 10, 30]))
    fit = f(v, *popt)
    e = float(np.mean(np.abs(y - fit) / y))
    r2 = float(1 - np.sum((y - fit) ** 2) / np.sum((y - y.mean()) ** 2))
    return e, r2


@pytest.mark.slow
def test_scatter_calibrated_to_paper_fit_measures() -> None:
    """Fitting eq. (1) to binned mu-v data of several stops gives e ~ 3-4 % and a high R2
    (paper: e < 5 %, R2 > 90 %; the R2 reached depends on the binning, docs/virtual-rig.md)."""
    c = campaign()
    for temp in (20.0, -20.0):
        e, r2 = _fit_stats(c, temp, runs=8)
        assert 0.015 < e < 0.05, (temp, e)
        assert 0.90 < r2 < 0.995, (temp, r2)


def test_bad_settings_raise_config_error() -> None:
    with pytest.raises(ConfigError, match="integer multiple"):
        run(campaign(sample_rate=7000.0))
    with pytest.raises(ConfigError, match="unknown effect"):
        run(campaign(effects=[{"name": "squeal"}]))
    with pytest.raises(ConfigError, match="given twice"):
        run(campaign(effects=[{"name": "sensor_hum"}, {"name": "sensor_hum"}]))
    with pytest.raises(ConfigError, match="unknown parameter"):
        run(campaign(effects=[{"name": "viscous_friction", "cv": 0.1}]))
    with pytest.raises(ConfigError, match="below minimum"):
        run(campaign(effects=[{"name": "thermal_fade", "gamma": -1.0}]))
    with pytest.raises(ConfigError, match="schedules no drag"):
        run_settings(campaign(), 20.0, "drag", 12.0, 1)
    with pytest.raises(ConfigError, match="not run 99"):
        run_settings(campaign(), 20.0, "stop", 70.0, 99)
    with pytest.raises(ConfigError, match="temperature entries"):
        run_settings(campaign(), 0.0, "stop")


def test_run_settings_hold_only_that_branch() -> None:
    c = campaign()
    s = run_settings(c, -20.0, "stop")
    assert "temperatures" not in s and "stops" not in s and "drags" not in s
    assert s["temperature"]["ambient"] == -20 and s["test"] == c["stops"]
    c2 = copy.deepcopy(c)
    c2["temperatures"][0]["friction"]["mu_s"] = 0.9  # the 20 degC entry
    c2["drags"]["duration"] = 9.0
    assert run_settings(c2, -20.0, "stop") == s
