"""Friction laws other than eq. (1) on the virtual rig: config, truth, physics of the sign laws."""

from __future__ import annotations

import copy
import math

import numpy as np
import pytest
from test_rig_virtual import PAPER, mu_of, vr_of

from brakefiv.errors import ConfigError
from brakefiv.laws import Friction
from brakefiv.rig import kernel
from brakefiv.rig.virtual import run_settings, simulate_run

COULOMB = {"law": "coulomb_viscous", "F_c": 0.45, "F_v": 0.01}
ARMSTRONG = {"law": "armstrong", "F_c": 0.42, "F_s": 0.6, "v_s": 0.5, "delta": 1.2, "F_v": 0.005}


def campaign(friction: dict, quiet: bool = False, **rig) -> dict:
    """Paper A's rig at 5 kHz with ``friction`` at 20 degC; ``quiet``: no run-to-run scatter, no drift,
    no friction fluctuation (the law alone)."""
    c = copy.deepcopy(PAPER)
    c["sample_rate"] = 5000.0
    c["temperatures"][0]["friction"] = dict(friction)
    c["rig"]["regularisation_velocity"] = 0.01
    c["rig"].update(rig)
    if quiet:
        c["scatter"] = dict.fromkeys(c["scatter"], 0.0) | {"friction_drift_time": 1.0}
        c["rig"]["friction_fluctuation"] = dict(c["rig"]["friction_fluctuation"], rms=0.0)
    return c


def run(c: dict, mode: str = "stop", speed: float = 70.0, r: int = 1):
    if mode == "drag":
        c = copy.deepcopy(c)
        c["drags"]["speeds"] = [speed]
    return simulate_run(run_settings(c, 20.0, mode, speed, r), mode, speed, r, "laws")


def test_truth_records_the_law_and_its_regularisation() -> None:
    _, truth = run(campaign(COULOMB), "drag", 30.0)
    fr = truth["friction"]
    assert fr["model"] == "coulomb_viscous" and fr["params"] == {"F_c": 0.45, "F_v": 0.01}
    assert fr["regularisation_velocity"] == 0.01
    assert Friction.of(fr["model"], fr["params"]) == Friction.of("coulomb_viscous", [0.45, 0.01])


def test_drag_mean_friction_is_the_law_at_its_sliding_speed() -> None:
    """Without scatter the mean friction coefficient of a drag is the law at the drag's sliding speed
    (the regularised sign is 1 to 1e-100 at 1.2 m/s and the law is linear there)."""
    for law in (COULOMB, ARMSTRONG):
        ds, truth = run(campaign(law, quiet=True), "drag", 30.0)
        f = Friction.from_config(law)
        ok = ds.time.values > 0.5
        vr = vr_of(ds)[ok]
        assert truth["draws"]["friction_factor"] == 1.0
        assert mu_of(ds)[ok].mean() == pytest.approx(float(f(vr.mean())), rel=1e-3), law["law"]


def test_armstrong_stop_follows_the_law_and_balances_energy() -> None:
    """A stop of an Armstrong campaign: the binned mu(v_r) follows the law (x the run factor) and the
    flywheel's kinetic energy equals the friction work, as for eq. (1) (tests/test_rig_virtual.py)."""
    ds, truth = run(campaign(ARMSTRONG))
    f = Friction.of(truth["friction"]["model"], truth["friction"]["params"])
    g = truth["draws"]["friction_factor"]
    mu, vr = mu_of(ds), vr_of(ds)
    edges = np.linspace(0.3, 5.4, 12)
    for lo, hi in zip(edges[:-1], edges[1:], strict=True):
        m = (vr >= lo) & (vr < hi)
        assert mu[m].mean() == pytest.approx(g * float(f(vr[m]).mean()), rel=0.08), (lo, hi)
    w = ds.speed.values.astype(float) / 3.6 / ds.attrs["wheel_radius"]
    work = np.sum(ds.torque.values.astype(float) * w) / 5000.0
    assert work == pytest.approx(0.5 * PAPER["rig"]["inertia"] * (w[0] ** 2 - w[-1] ** 2), rel=0.02)


def test_bad_law_config_is_named() -> None:
    with pytest.raises(
        ConfigError, match=r"temperatures\[ambient=20\]\.friction: law 'coulomb_viscous'.*F_v"
    ):
        run(campaign({"law": "coulomb_viscous", "F_c": 0.45}), "drag", 30.0)
    with pytest.raises(ConfigError, match=r"friction\.law: unknown friction law 'dahl'"):
        run(campaign({"law": "dahl", "sigma": 1.0}), "drag", 30.0)
    with pytest.raises(ConfigError, match="regularisation_velocity = 0.002 m/s is too small"):
        run(campaign(COULOMB, regularisation_velocity=0.002), "drag", 30.0)


# ------------------------------------------------------------------ stick-slip in the kernel
def _stick_slip_drag(
    f_int: float, v_e: float, law: Friction, v_b: float = 0.03
) -> tuple[float, float, float]:
    """Noise-free kernel drag at sliding speed ``v_b`` [m/s] on the falling branch of ``law``, kicked
    by a short friction-level pulse; over the last 0.1 s: peak and mean friction coefficient and RMS
    tangential acceleration [m s-2]."""
    m = 0.5
    k = m * (2 * math.pi * 950) ** 2
    sub = int(f_int / 10000)
    p = dict.fromkeys(kernel.P_NAMES, 0.0)
    p.update(
        dt=1 / f_int, substeps=sub, drag=1.0, omega0=v_b / 0.13, R=0.13, J=25.0, F_b=500.0, m_t=m,
        c_t=2 * 0.05 * math.sqrt(k * m), k_t=k, m_n=0.5, c_n=100.0, k_n=6e6, k_c=3.5e7, m_d=3.0,
        c_d=330.0, k_d=3.6e8, kappa=0.115, g=1.0, C_th=1500.0, h_th=15.0, T_amb=20.0, v_e=v_e,
        **kernel.friction_slots(law),
    )  # fmt: skip
    n, L = 2000, 1024  # 0.2 s at 10 kHz
    drift = np.zeros(n)
    drift[:5] = 0.5
    out = np.zeros((kernel.N_OUT, n * sub), np.float32)
    kernel.integrate(np.array([p[k] for k in kernel.P_NAMES]), n, np.zeros((2, L)), np.zeros((2, L)),
                     np.zeros(L), drift, out)  # fmt: skip
    late = slice(out.shape[1] // 2, None)
    mu = out[3, late].astype(float) / (2 * 0.13 * out[2, late].astype(float))
    return float(mu.max()), float(mu.mean()), float(np.sqrt(np.mean(out[0, late].astype(float) ** 2)))


STICK_LAW = Friction.of("armstrong", {"F_c": 0.4, "F_s": 0.6, "v_s": 0.05, "delta": 2.0, "F_v": 0.0})


def test_stick_slip_on_the_falling_branch_converges_under_step_refinement() -> None:
    """The self-excited stick-slip cycle of a drag on Armstrong's falling branch: mean friction and
    RMS acceleration converge at first order in the step (symplectic Euler) as the integration rate
    doubles; the peak friction is the regularised law's maximum at every rate."""
    res = np.array([_stick_slip_drag(f, 0.01, STICK_LAW) for f in (80000, 160000, 320000)])
    assert res[0, 2] > 50.0  # a limit cycle, not steady sliding
    d = np.abs(np.diff(res[:, 1:], axis=0))
    assert np.all(d[1] < 0.7 * d[0]) and np.all(d[1] < 0.01 * np.abs(res[-1, 1:]))
    v = np.linspace(1e-5, 0.05, 20001)
    assert np.allclose(res[:, 0], float(STICK_LAW.smooth(v, 0.01).max()), rtol=1e-5)


def test_stick_slip_peak_friction_approaches_the_static_level() -> None:
    """Halving v_e with the rate doubled (the step bound of the regularised sign): the peak friction
    coefficient of the cycle rises monotonically towards F_s = 0.6 (the stick-slip limit)."""
    peaks = [
        _stick_slip_drag(f, v_e, STICK_LAW)[0]
        for f, v_e in ((80000, 0.01), (160000, 0.005), (320000, 0.0025))
    ]
    assert peaks[0] < peaks[1] < peaks[2] < 0.6
    assert 0.6 - peaks[2] < 0.5 * (0.6 - peaks[1]) and 0.6 - peaks[2] < 0.015
