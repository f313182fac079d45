"""Linear stability of the virtual rig's pad tangential mode (rig/stability.py).

The criterion is checked against the rig's own kernel: a drag run at a speed where the
effective damping is negative grows into a limit cycle; one where it is positive decays.
"""

from __future__ import annotations

import copy
import math

import numpy as np
import pandas as pd
import pytest
from test_rig_virtual import PAPER

from brakefiv.errors import ConfigError
from brakefiv.laws import Friction, stribeck, stribeck_slope
from brakefiv.rig import kernel
from brakefiv.rig.stability import campaign_stability, pad_mode_stability, stability_summary

LAW = {"mu_s": 0.8367, "mu_k": 0.4223, "alpha": 2.1402, "beta": 22.3361}


def test_slope_is_the_derivative_of_eq1() -> None:
    v = np.linspace(0.01, 6.0, 500)
    h = 1e-6
    num = (stribeck(v + h, **LAW) - stribeck(v - h, **LAW)) / (2 * h)
    assert np.allclose(stribeck_slope(v, **LAW), num, rtol=1e-6, atol=1e-8)


def test_effective_damping_formula() -> None:
    rig = PAPER["rig"]
    tab = pad_mode_stability(rig, LAW, 500.0, [2.0, 30.0], friction_factor=1.1)
    m = rig["pad_tangential"]["mass"]
    k = m * (2 * math.pi * rig["pad_tangential"]["frequency"]) ** 2
    c = 2 * rig["pad_tangential"]["damping_ratio"] * math.sqrt(k * m)
    v = 2.0 / 3.6 * rig["friction_radius"] / rig["wheel_radius"]
    c_eff = c + 1.1 * 500.0 * float(stribeck_slope(v, **LAW))
    assert tab["zeta_eff"].iloc[0] == pytest.approx(c_eff / (2 * math.sqrt(k * m)), rel=1e-12)
    assert tab["growth_rate"].iloc[0] == pytest.approx(-c_eff / (2 * m), rel=1e-12)
    assert list(tab["stable"]) == [c_eff > 0, True]


def test_summary_margins() -> None:
    tab = pad_mode_stability(PAPER["rig"], LAW, 500.0, np.linspace(0.5, 70, 277))
    s = stability_summary(tab, 0.05, 0.035)
    assert 0.0 < s["zeta_eff_min"] < 0.01  # nearly neutral at ~2 km/h (adopted -20 degC law)
    assert s["g_crit"] == pytest.approx(1.0 / s["de_damping_max"])
    assert 0.1 < s["p_unstable_run"] < 0.5 and math.isnan(s["unstable_low"])
    # a weaker pad damping makes the law itself unstable over a speed range
    rig = copy.deepcopy(PAPER["rig"])
    rig["pad_tangential"]["damping_ratio"] = 0.03
    s2 = stability_summary(pad_mode_stability(rig, LAW, 500.0, np.linspace(0.5, 70, 277)), 0.03, 0.035)
    assert s2["zeta_eff_min"] < 0 and s2["unstable_low"] < s2["unstable_high"] < 10.0


def _drag_growth(zeta: float, speed: float) -> float:
    """Ratio of late to early tangential velocity amplitude of a noise-free drag run (kernel)."""
    rig = PAPER["rig"]
    m = rig["pad_tangential"]["mass"]
    k = m * (2 * math.pi * rig["pad_tangential"]["frequency"]) ** 2
    p = dict.fromkeys(kernel.P_NAMES, 0.0)
    p.update(
        dt=1 / 80000, substeps=8, drag=1.0, omega0=speed / 3.6 / rig["wheel_radius"],
        R=rig["friction_radius"], J=25.0, F_b=500.0, m_t=m, c_t=2 * zeta * math.sqrt(k * m), k_t=k,
        m_n=0.5, c_n=100.0, k_n=6e6, k_c=3.5e7, m_d=3.0, c_d=330.0, k_d=3.6e8, kappa=0.115, g=1.0,
        C_th=1500.0, h_th=15.0, T_amb=20.0, **kernel.friction_slots(Friction.of("stribeck", LAW)),
    )  # fmt: skip
    n = 4000  # 0.4 s at 10 kHz
    L = 1024
    drift = np.zeros(n)
    drift[:5] = 0.02  # a short kick of the friction level starts the free oscillation
    out = np.zeros((kernel.N_OUT, n * 8), np.float32)
    kernel.integrate(np.array([p[k] for k in kernel.P_NAMES]), n, np.zeros((2, L)), np.zeros((2, L)),
                     np.zeros(L), drift, out)  # fmt: skip
    a = out[0].astype(float)
    return float(np.std(a[-4000:]) / np.std(a[100:500]))  # last 50 ms against 1-6 ms after the kick


def test_kernel_confirms_the_criterion() -> None:
    """Negative effective damping grows in the kernel; positive decays."""
    rig = PAPER["rig"]
    for zeta, speed in ((0.03, 2.0), (0.05, 30.0)):
        rig_z = copy.deepcopy(rig)
        rig_z["pad_tangential"]["damping_ratio"] = zeta
        stable = bool(pad_mode_stability(rig_z, LAW, 500.0, [speed])["stable"].iloc[0])
        growth = _drag_growth(zeta, speed)
        assert (growth < 0.5) if stable else (growth > 2.0), (zeta, speed, growth)


def test_campaign_table_and_errors() -> None:
    tab = campaign_stability(PAPER, [1.0, 10.0, 30.0])
    assert isinstance(tab, pd.DataFrame) and set(tab["temperature"]) == {20.0, -20.0}
    assert len(tab) == 6 and tab["summary_zeta_t"].eq(0.05).all()
    bad = copy.deepcopy(PAPER["rig"])
    del bad["pad_tangential"]["frequency"]
    with pytest.raises(ConfigError, match="pad_tangential"):
        pad_mode_stability(bad, LAW, 500.0, [10.0])


def test_campaign_paper_cold_law_is_closer_to_self_excitation() -> None:
    """The adopted Table 1 reading: the cold law de-damps the pad more, near 2 km/h, and
    leaves it linearly stable at g = 1; a run friction factor a few per cent high crosses."""
    tab = campaign_stability(PAPER, np.linspace(0.5, 70.0, 277))
    first = tab.groupby("temperature").first()
    warm, cold = first.loc[20.0], first.loc[-20.0]
    assert 0.0 < cold["summary_zeta_eff_min"] < warm["summary_zeta_eff_min"]
    assert cold["summary_speed_at_min"] < 5.0 and cold["summary_g_crit"] < 1.0 + 3 * 0.035
    assert warm["summary_g_crit"] > 1.0 + 3 * 0.035  # no warm run crosses (3 sigma)
    # near 30 km/h the slope hardly matters: at least 90 % of the pad damping is left
    at30 = tab[np.isclose(tab["speed"], tab["speed"].iloc[(tab["speed"] - 30.0).abs().argmin()])]
    assert (at30["zeta_eff"] > 0.9 * PAPER["rig"]["pad_tangential"]["damping_ratio"]).all()
