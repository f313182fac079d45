"""Each effect of the catalogue changes what it should, and nothing else."""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.signal
from test_rig_virtual import FS, campaign, mu_of, run, vr_of

from brakefiv.errors import ConfigError
from brakefiv.rig.effects import CATALOGUE, build_effects

UNTOUCHED = ("torque", "normal_force", "sound_pressure", "speed")


def psd(x: np.ndarray, nperseg: int = 4096) -> tuple[np.ndarray, np.ndarray]:
    return scipy.signal.welch(np.asarray(x, float), fs=FS, nperseg=nperseg)


def line_ratio(f: np.ndarray, p_eff: np.ndarray, p_base: np.ndarray, f0: float) -> float:
    i = int(np.argmin(np.abs(f - f0)))
    return float(p_eff[i] / p_base[i])


def test_catalogue_names_are_the_vocabulary() -> None:
    assert set(CATALOGUE) == {
        "viscous_friction",
        "thermal_fade",
        "friction_memory",
        "pad_stiffness_temperature",
        "disc_runout",
        "sensor_hum",
    }
    for name, cls in CATALOGUE.items():
        assert cls.name == name and cls.signature and cls.kind
        for spec in cls.PARAMS.values():
            lo, hi = spec.detectable
            assert lo <= spec.default <= hi and spec.units and spec.meaning
    assert build_effects([]) == []
    with pytest.raises(ConfigError, match="must be an integer"):
        build_effects([{"name": "disc_runout", "order": 1.5}])


def test_effect_truth_goes_to_truth_file() -> None:
    ds, truth = run(campaign(effects=[{"name": "viscous_friction", "c_v": 0.02}]), "drag", 30.0)
    assert truth["effects"] == [{"name": "viscous_friction", "kind": "friction law", "params": {"c_v": 0.02}}]
    assert not any("viscous" in str(v) or "c_v" in str(k) for k, v in ds.attrs.items())


@pytest.mark.parametrize("freq", [50.0, 60.0])
def test_sensor_hum_only_in_accelerometers(freq: float) -> None:
    base, _ = run(campaign(), "drag", 50.0)
    hum, truth = run(
        campaign(effects=[{"name": "sensor_hum", "frequency": freq, "amplitude": 0.5}]), "drag", 50.0
    )
    for v in UNTOUCHED:
        np.testing.assert_array_equal(hum[v].values, base[v].values)
    for ch in ("acc_tangential", "acc_normal"):
        f, pb = psd(base[ch].values)
        _, ph = psd(hum[ch].values)
        assert line_ratio(f, ph, pb, freq) > 100, ch
        assert line_ratio(f, ph, pb, 2 * freq) > 10, ch
        assert line_ratio(f, ph, pb, 1.37 * freq) == pytest.approx(1.0, rel=0.05)  # no line elsewhere
        # the added signal is exactly the hum: amplitude A at f0
        d = hum[ch].values.astype(float) - base[ch].values.astype(float)
        t = hum.time.values
        a1 = 2 * abs(np.mean(d * np.exp(-2j * math.pi * freq * t)))
        assert a1 == pytest.approx(0.5, rel=0.02)
    assert len(truth["derived"]["hum_phases"][0]) == 3


def test_sensor_hum_independent_of_speed() -> None:
    amps = []
    for speed in (8.0, 30.0):
        base, _ = run(campaign(), "drag", speed)
        hum, _ = run(campaign(effects=[{"name": "sensor_hum"}]), "drag", speed)
        d = hum.acc_tangential.values.astype(float) - base.acc_tangential.values.astype(float)
        amps.append(2 * abs(np.mean(d * np.exp(-2j * math.pi * 50.0 * hum.time.values))))
    assert amps[0] == pytest.approx(amps[1], rel=0.02)


def test_disc_runout_lines_track_speed() -> None:
    order, amp = 3, 0.05
    for speed in (30.0, 50.0):
        base, _ = run(campaign(), "drag", speed)
        ro, _ = run(
            campaign(effects=[{"name": "disc_runout", "order": order, "amplitude": amp}]), "drag", speed
        )
        f_rot = speed / 3.6 / ro.attrs["wheel_radius"] / (2 * math.pi)
        f_line = order * f_rot
        t = ro.time.values
        n = int(len(t) // (FS / f_rot) * (FS / f_rot))  # whole revolutions
        for ch, expected in (("normal_force", amp * 500.0), ("torque", None)):
            x = ro[ch].values[:n].astype(float)
            a = 2 * abs(np.mean((x - x.mean()) * np.exp(-2j * math.pi * f_line * t[:n])))
            xb = base[ch].values[:n].astype(float)
            ab = 2 * abs(np.mean((xb - xb.mean()) * np.exp(-2j * math.pi * f_line * t[:n])))
            assert a > 10 * ab, (speed, ch)
            if expected is not None:
                assert a == pytest.approx(expected, rel=0.15), (speed, ch)
        # mean friction unchanged (the modulation averages out)
        assert mu_of(ro).mean() == pytest.approx(mu_of(base).mean(), rel=0.01)


def test_viscous_friction_adds_cv_times_vr() -> None:
    c_v = 0.02
    for speed in (8.0, 50.0):
        base, _ = run(campaign(), "drag", speed)
        vis, _ = run(campaign(effects=[{"name": "viscous_friction", "c_v": c_v}]), "drag", speed)
        dmu = mu_of(vis).mean() - mu_of(base).mean()
        assert dmu == pytest.approx(c_v * vr_of(base).mean(), rel=0.05), speed
        np.testing.assert_allclose(vis.speed.values, base.speed.values)


def test_thermal_fade_drifts_mu_in_drags_and_records_temperature_on_request() -> None:
    gamma = 0.008
    base, _ = run(campaign(record_disc_temperature=True), "drag", 50.0)
    fade, truth = run(
        campaign(effects=[{"name": "thermal_fade", "gamma": gamma}], record_disc_temperature=True),
        "drag",
        50.0,
    )
    temp = fade.disc_temperature.values.astype(float)
    assert temp[-1] - temp[0] > 2.0  # the rubbing track heats at constant speed
    ratio = mu_of(fade) / mu_of(base)
    rise = base.disc_temperature.values.astype(float) - 20.0
    q = len(ratio) // 5
    expected_end = 1 - gamma * rise[-q:].mean()
    assert ratio[:q].mean() == pytest.approx(1 - gamma * rise[:q].mean(), abs=0.003)
    assert ratio[-q:].mean() == pytest.approx(expected_end, abs=0.003)
    assert ratio[-q:].mean() < ratio[:q].mean() - 0.01
    # the channel is recorded only when the campaign asks for it
    silent, _ = run(campaign(effects=[{"name": "thermal_fade", "gamma": gamma}]), "drag", 50.0)
    assert "disc_temperature" not in silent
    np.testing.assert_array_equal(silent.torque.values, fade.torque.values)


def test_thermal_fade_acts_in_stops() -> None:
    base, _ = run(campaign(), "stop")
    fade, _ = run(campaign(effects=[{"name": "thermal_fade", "gamma": 0.008}]), "stop")
    vb, vf = vr_of(base), vr_of(fade)
    hi_b = mu_of(base)[vb > 5.35].mean()
    hi_f = mu_of(fade)[vf > 5.35].mean()
    lo_b = mu_of(base)[(vb > 0.3) & (vb < 1.0)].mean()
    lo_f = mu_of(fade)[(vf > 0.3) & (vf < 1.0)].mean()
    assert hi_f / hi_b == pytest.approx(1.0, abs=0.012)  # cold disc at the start
    assert lo_f / lo_b < 0.95  # hot at the end of the stop


def test_friction_memory_lags_the_steady_curve() -> None:
    base, _ = run(campaign(), "stop")
    mem, _ = run(campaign(effects=[{"name": "friction_memory", "tau": 0.3}]), "stop")
    vb, vm = vr_of(base), vr_of(mem)
    # where mu rises steeply as v_r falls, the lagged mu stays below the steady value
    for lo, hi in ((0.2, 0.5), (0.5, 1.0)):
        assert mu_of(mem)[(vm > lo) & (vm < hi)].mean() < 0.97 * mu_of(base)[(vb > lo) & (vb < hi)].mean()
    # on the flat part of the curve it does not matter
    assert mu_of(mem)[vm > 4].mean() == pytest.approx(mu_of(base)[vb > 4].mean(), rel=0.01)
    # at constant speed the mean is the steady value, fluctuations are smoothed
    bd, _ = run(campaign(), "drag", 30.0)
    md, _ = run(campaign(effects=[{"name": "friction_memory", "tau": 0.3}]), "drag", 30.0)
    assert mu_of(md)[2000:].mean() == pytest.approx(mu_of(bd)[2000:].mean(), rel=0.01)


def test_pad_stiffness_temperature_shifts_mode_only_away_from_reference() -> None:
    eff = [{"name": "pad_stiffness_temperature", "coefficient": 0.008, "reference_temperature": 20.0}]
    b20, _ = run(campaign(), "drag", 50.0, temp=20.0)
    e20, t20 = run(campaign(effects=eff), "drag", 50.0, temp=20.0)
    for v in ("acc_tangential", "acc_normal", "torque"):
        np.testing.assert_array_equal(e20[v].values, b20[v].values)
    assert t20["derived"]["stiffness_ratio"] == 1.0
    bm, _ = run(campaign(), "drag", 50.0, temp=-20.0)
    em, tm = run(campaign(effects=eff), "drag", 50.0, temp=-20.0)
    ratio = tm["derived"]["stiffness_ratio"]
    assert ratio == pytest.approx(1.32)
    f, pb = psd(bm.acc_tangential.values)
    _, pe = psd(em.acc_tangential.values)
    band = f > 300
    shift = f[band][np.argmax(pe[band])] / f[band][np.argmax(pb[band])]
    assert shift == pytest.approx(tm["derived"]["frequency_ratio_normal"], rel=0.02)
    assert tm["derived"]["frequency_ratio_tangential"] == pytest.approx(math.sqrt(ratio))
    # at low speed the tangential pad mode dominates; it moves by sqrt(r)
    bl, _ = run(campaign(), "drag", 8.0, temp=-20.0)
    el, _ = run(campaign(effects=eff), "drag", 8.0, temp=-20.0)
    f, pb = psd(bl.acc_tangential.values)
    _, pe = psd(el.acc_tangential.values)
    band = (f > 700) & (f < 1400)
    shift = f[band][np.argmax(pe[band])] / f[band][np.argmax(pb[band])]
    assert shift == pytest.approx(math.sqrt(ratio), rel=0.03)
    # friction curve unchanged
    assert mu_of(em).mean() == pytest.approx(mu_of(bm).mean(), rel=0.01)


def test_effects_compose() -> None:
    effs = [{"name": "viscous_friction", "c_v": 0.02}, {"name": "sensor_hum"}, {"name": "disc_runout"}]
    ds, truth = run(campaign(effects=effs), "drag", 30.0)
    only_vis, _ = run(campaign(effects=effs[:1]), "drag", 30.0)
    assert [e["name"] for e in truth["effects"]] == ["viscous_friction", "sensor_hum", "disc_runout"]
    assert mu_of(ds).mean() == pytest.approx(mu_of(only_vis).mean(), rel=0.01)
