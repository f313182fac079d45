"""Every friction law of the registry in the brake model: kernel vs reference, linearisation,
and the physics of laws with a sign function (stick-slip limit, energy balance, refinement)."""

from __future__ import annotations

import copy
from pathlib import Path

import numpy as np
import pytest
import yaml
from scipy.integrate import trapezoid
from test_laws import MU_LAWS

from brakefiv.errors import ConfigError
from brakefiv.laws import Friction
from brakefiv.simulate import kernel as K
from brakefiv.simulate import runs, stability
from brakefiv.simulate.model import rhs_reference, rig_model, train_model

REPO = Path(__file__).resolve().parents[1]
CFG = yaml.safe_load((REPO / "tests" / "config" / "test.yaml").read_text())["simulate"]
RIG_ATTRS = {"friction_radius": 0.13, "wheel_radius": 0.46, "pads": 2, "nominal_normal_force": 500.0}
V_E = 1e-3  # regularisation velocity of the sign [m/s] in the kernel comparisons


def _law(name: str) -> Friction:
    return Friction.of(name, MU_LAWS[name])


@pytest.mark.parametrize("name", sorted(MU_LAWS))
def test_compiled_rhs_equals_reference_for_every_law(name):
    """The compiled right-hand side and the pure-Python reference agree for every law,
    including states that slide backwards or stick (|v_r| ~ v_e, where the sign is regularised)."""
    f = _law(name)
    train = train_model(CFG["train"], V_E)
    rig = rig_model(CFG["rig"], RIG_ATTRS, regularisation_velocity=V_E)
    rng = np.random.default_rng(7)
    out = np.empty(K.NSTATE)
    for model, decel in ((train, False), (rig, False), (rig, True)):
        p = model.to_array(f, deceleration=decel)
        assert p[K.P_LAW_CODE] == f.kernel_code and p[K.P_VE] == V_E
        for _ in range(100):
            y = model.equilibrium(rng.uniform(2, 70), f)
            vr0 = y[5] * model.friction_radius
            # pad velocity around the disc speed: v_r from -3 v_e to +3 v_e, or a random offset
            y[1] = vr0 + rng.uniform(-3, 3) * V_E if rng.random() < 0.5 else rng.normal(0, 1.0)
            y[[0, 2, 3, 4]] += rng.normal(0, 1, 4) * np.array([1e-4, 1e-4, 2.0, 0.5])
            K.rhs(0.0, y, p, out)
            ref = rhs_reference(0.0, y, model, f, deceleration=decel)
            assert np.allclose(out, ref, rtol=1e-12, atol=1e-9)


@pytest.mark.parametrize("name", sorted(MU_LAWS))
def test_linearisation_slope_is_the_laws_slope(name):
    """At steady sliding the Jacobian's friction slope is the law's slope (the regularised sign
    adds nothing measurable at v_r >> v_e) and it matches finite differences of the kernel."""
    f = _law(name)
    train = train_model(CFG["train"], V_E)
    for speed in (8.0, 30.0):
        op = stability.operating_point(train, f, speed)
        assert op["slope"] == pytest.approx(float(f.slope(op["vr0"])), rel=1e-12, abs=1e-15)
        a = stability.jacobian(train, f, speed)
        fd = stability.jacobian_fd(train, f, speed)
        assert np.allclose(a, fd, rtol=1e-5, atol=1e-6 * np.abs(a).max())


def test_named_errors_for_laws_the_model_cannot_take():
    train = train_model(CFG["train"])  # no regularisation velocity
    with pytest.raises(ConfigError, match="regularisation_velocity"):
        train.to_array(_law("coulomb_viscous"))
    train.to_array(_law("stribeck"))  # eq. (1) needs none
    force = Friction.of("coulomb_viscous", [40.0, 2.0], quantity="force")
    with pytest.raises(ConfigError, match="quantity 'mu'"):
        train_model(CFG["train"], V_E).to_array(force)


# ------------------------------------------------------------------ the stick-slip limit
def _one_dof_rig(v_e: float):
    """The rig configuration with an immovable disc and no pad damping: a mass on a belt."""
    rig = rig_model(CFG["rig"], RIG_ATTRS, regularisation_velocity=v_e)
    return rig.replace(pad_damping=0.0, disc_inertia=1e9)


def _stick_slip_cycle(model, law: Friction, v_b: float, num: runs.Numerics, level: float):
    """Run from a stuck start (pad moving with the disc) and measure the cycle after 5 ms:
    z max, z min and the period (upward crossings of z = ``level``)."""
    speed = v_b * 3.6 * model.rolling_radius / model.friction_radius
    res = runs.run_constant(model, law, speed, 0.02, num, perturbation=v_b)
    t, z = res["t"], res["y"][:, 0]
    sel = t > 0.005
    tt, zz = t[sel], z[sel]
    up = np.flatnonzero((zz[:-1] < level) & (zz[1:] >= level))
    tc = tt[up] + (level - zz[up]) / (zz[up + 1] - zz[up]) * (tt[up + 1] - tt[up])
    return zz.max(), zz.min(), float(np.mean(np.diff(tc))), res


def test_stick_slip_converges_to_the_static_kinetic_limit():
    """Armstrong's law with a short Stribeck velocity v_s and v_e = v_s / 20: as both shrink, the
    stick-slip cycle of a mass on a belt approaches the analytic cycle of static friction F_s and
    kinetic friction F_c (stick from 2 x_c - x_s to x_s at the belt speed, then a half swing about
    x_c, x = F_b F / k1): z_max = x_c + sqrt((x_s - x_c)^2 + (v_b / w)^2), z_min = 2 x_c - x_s,
    T = 2 (x_s - x_c) / v_b + (pi + 2 atan(v_b / (w (x_s - x_c)))) / w."""
    f_c, f_s, v_b = 0.4, 0.6, 0.01
    m0 = _one_dof_rig(1.0)
    k, fb = m0.pad_stiffness, m0.clamp_force
    x_c, x_s = fb * f_c / k, fb * f_s / k
    w = np.sqrt(k / m0.pad_mass)
    z_max = x_c + np.hypot(x_s - x_c, v_b / w)
    z_min = 2 * x_c - x_s
    period = 2 * (x_s - x_c) / v_b + (np.pi + 2 * np.arctan(v_b / (w * (x_s - x_c)))) / w
    num = runs.Numerics(1e-8, 1e-8, 1e-5, 1e-6)
    errs = []
    for v_s in (4e-3, 2e-3, 1e-3, 5e-4):
        law = Friction.of("armstrong", {"F_c": f_c, "F_s": f_s, "v_s": v_s, "delta": 2.0, "F_v": 0.0})
        hi, lo, per, _ = _stick_slip_cycle(_one_dof_rig(v_s / 20), law, v_b, num, x_c)
        errs.append([abs(hi / z_max - 1), abs(lo - z_min) / (x_s - x_c), abs(per / period - 1)])
    errs = np.array(errs)
    assert np.all(np.diff(errs, axis=0) < 0), errs  # every measure converges monotonically
    assert errs[-1, 0] < 0.005 and errs[-1, 2] < 0.01 and errs[-1, 1] < 0.06, errs[-1]


def test_stick_slip_converges_under_step_refinement():
    """The same cycle with the tolerances tightened 100x and the largest step halved."""
    law = Friction.of("armstrong", {"F_c": 0.4, "F_s": 0.6, "v_s": 2e-3, "delta": 2.0, "F_v": 0.0})
    model = _one_dof_rig(1e-4)
    level = model.clamp_force * 0.4 / model.pad_stiffness
    a = _stick_slip_cycle(model, law, 0.01, runs.Numerics(1e-7, 1e-7, 1e-5, 1e-6), level)
    b = _stick_slip_cycle(model, law, 0.01, runs.Numerics(1e-9, 1e-9, 5e-6, 1e-6), level)
    for x, y in zip(a[:3], b[:3], strict=True):
        assert x == pytest.approx(y, rel=1e-3)


@pytest.mark.parametrize("name", ["armstrong", "coulomb_viscous", "coulomb_viscous_asym"])
def test_energy_balance_with_a_sign_law(name):
    """Fluctuating energy of the 3-DOF rig model (held flywheel) = work of friction and damping,
    through stick and slip: E(T) - E(0) = integral of F_b mu (z' - n r w1) + n F_b r mu0 w1
    - c1 z'^2 - c2 (w1 - w2)^2."""
    law = {
        "armstrong": Friction.of(
            "armstrong", {"F_c": 0.4, "F_s": 0.6, "v_s": 2e-3, "delta": 2.0, "F_v": 0.0}
        ),
        "coulomb_viscous": Friction.of("coulomb_viscous", {"F_c": 0.4, "F_v": 0.05}),
        "coulomb_viscous_asym": Friction.of("coulomb_viscous_asym", [0.4, 0.05, 0.3, 0.02]),
    }[name]
    m = rig_model(CFG["rig"], RIG_ATTRS, regularisation_velocity=1e-4)
    v_b = 0.01
    speed = v_b * 3.6 * m.rolling_radius / m.friction_radius
    res = runs.run_constant(m, law, speed, 0.02, runs.Numerics(1e-9, 1e-9, 1e-5, 1e-6), perturbation=v_b)
    t, y = res["t"], res["y"]
    _, zd, _, w1, w2, om = y.T
    vr = (om + w1) * m.friction_radius - zd
    mu, mu0 = m.mu(law, vr), float(m.mu(law, om[0] * m.friction_radius))
    n, r, fb = m.faces, m.friction_radius, m.clamp_force
    power = fb * mu * (zd - n * r * w1) + n * fb * r * mu0 * w1 - m.pad_damping * zd**2
    power -= m.torsional_damping * (w1 - w2) ** 2
    e = m.energy(y)
    assert e[-1] - e[0] == pytest.approx(trapezoid(power, t), abs=1e-3 * trapezoid(np.abs(power), t))
    if name == "armstrong":  # the static level above the kinetic one makes it stick
        assert np.mean(np.abs(vr) < 0.05 * v_b) > 0.3


# ------------------------------------------------------------------ a campaign of another law, end to end
CAMPAIGN_LAWS = {
    "coulomb_viscous": {20.0: {"F_c": 0.45, "F_v": 0.01}, -20.0: {"F_c": 0.5, "F_v": 0.012}},
    "armstrong": {
        20.0: {"F_c": 0.42, "F_s": 0.6, "v_s": 0.5, "delta": 1.2, "F_v": 0.005},
        -20.0: {"F_c": 0.45, "F_s": 0.7, "v_s": 0.4, "delta": 1.5, "F_v": 0.006},
    },
}


@pytest.fixture(scope="module", params=sorted(CAMPAIGN_LAWS))
def law_campaign(request, tmp_path_factory):
    """A small virtual-rig campaign of a law other than eq. (1), generated and preprocessed in
    process (one 70 km/h stop at 20 degC, one 30 km/h drag per temperature, 2 kHz), and the
    params.json of each temperature written from its truth file (no identification)."""
    from snakemake.utils import validate

    from brakefiv.io import read_json, write_json
    from brakefiv.preprocess.job import RunFiles, condition_job
    from brakefiv.rig.settings import run_settings

    name = request.param
    tmp = tmp_path_factory.mktemp(name)
    full = yaml.safe_load((REPO / "tests" / "config" / "test.yaml").read_text())
    c = copy.deepcopy(full["campaigns"]["test"])
    c["sample_rate"] = 2000
    c["temperatures"] = [
        {"ambient": t, "friction": {"law": name, **v}} for t, v in CAMPAIGN_LAWS[name].items()
    ]
    c["stops"]["runs"] = 1
    c["drags"] = {"runs": 1, "speeds": [30], "duration": 1.0, "normal_force": 500}
    validate(c, str(REPO / "workflow" / "schemas" / "campaign.schema.yaml"))
    out = {"name": name, "dir": tmp, "params": {}, "cond": {}}
    for temp, mode, speed in ((20.0, "stop", 70.0), (20.0, "drag", 30.0), (-20.0, "drag", 30.0)):
        key = f"T{temp:g}_{mode}"
        rf = RunFiles(
            run=1,
            rig=str(tmp / f"{key}.nc"),
            pre=str(tmp / f"{key}_run1.nc"),
            truth=str(tmp / f"{key}.json"),
            settings=run_settings(c, temp, mode, speed, 1),
        )
        cond = tmp / f"{key}_cond.nc"
        condition_job([rf], cond, full["preprocess"], "laws", mode, speed, temp, True)
        out["cond"][(temp, mode)] = cond
        truth = read_json(rf.truth)
        law = Friction.of(truth["friction"]["model"], truth["friction"]["params"])
        params = tmp / f"params_T{temp:g}.json"
        write_json(params, law.to_document())
        out["params"][temp] = params
        out[("truth", temp, mode)] = truth
    return out


def test_campaign_of_another_law_is_preprocessed_on_its_law(law_campaign):
    """The preprocessed mu-v curve of the stop follows the generating law (x the run factor)."""
    import xarray as xr

    truth = law_campaign[("truth", 20.0, "stop")]
    law = Friction.of(truth["friction"]["model"], truth["friction"]["params"])
    g = truth["draws"]["friction_factor"]
    with xr.open_dataset(law_campaign["cond"][(20.0, "stop")]) as ds:
        v = ds["mu_v_sliding_speed"].values.ravel()
        mu = ds["mu_v_mean"].values.ravel()
    ok = np.isfinite(mu) & np.isfinite(v) & (v > 0.2)
    assert ok.sum() >= 10
    np.testing.assert_allclose(mu[ok], g * law(v[ok]), rtol=0.06)


def test_campaign_of_another_law_is_simulated_on_its_law(law_campaign):
    """truth -> params.json -> simulate: the values survive the round trip, the mean friction of a
    stable constant-speed run is the law at its sliding speed, the stability map's slope is the
    law's slope, the sweep interpolates the law's parameters, and the rig-configuration stop lasts
    as long as the rig's (the same law brakes the same inertia)."""
    import xarray as xr

    from brakefiv.simulate import stage

    cfg = copy.deepcopy(CFG)
    cfg["sweep"] = {**cfg["sweep"], "start": -20, "stop": 20, "step": 20}
    params = {t: str(p) for t, p in law_campaign["params"].items()}
    blocks = {t: law_campaign[("truth", t, "drag")]["friction"] for t in params}
    truth = {t: Friction.of(b["model"], b["params"]) for t, b in blocks.items()}
    for t, p in params.items():
        assert stage.load_friction(p) == truth[t]  # the round trip keeps every value exactly

    ds = stage.simulate_constant(params[20.0], cfg, 20.0, 30.0, "laws")
    law = truth[20.0]
    assert ds.attrs["friction_law"] == law.name
    assert {k: ds.attrs[f"friction_{k}"] for k in law.names} == law.as_dict()
    assert ds.attrs["growth_rate"] < 0  # steady sliding is stable: the run settles on the law
    model = train_model(cfg["train"], stage.regularisation(cfg))
    late = ds["time"].values > cfg["constant"]["discard"]
    mu_mean = float(np.mean(model.mu(law, ds["sliding_speed"].values[late])))
    vr0 = ds.attrs["mean_angular_velocity"] * model.friction_radius
    assert mu_mean == pytest.approx(float(law(vr0)), rel=1e-6)
    assert float(ds["pad_displacement"][late].mean()) == pytest.approx(
        model.clamp_force * float(law(vr0)) / model.pad_stiffness, rel=1e-5
    )

    st = stage.stability_maps(params, cfg, "laws")
    for t in params:
        for speed in st["speed"].values[:: max(1, st.sizes["speed"] // 5)]:
            vr = model.omega0(float(speed), truth[t])[0] * model.friction_radius
            got = float(st["friction_slope"].sel(speed=speed, temperature=t))
            assert got == pytest.approx(float(truth[t].slope(vr)), rel=1e-9, abs=1e-12)

    sw = stage.temperature_sweep(params, cfg, "laws")
    assert sw.attrs["friction_law"] == law.name and list(sw["temperature"].values) == [-20.0, 0.0, 20.0]
    for k in law.names:
        mid = float(sw[k].sel(temperature=0.0))
        lo, hi = truth[-20.0][k], truth[20.0][k]
        expect = np.sqrt(lo * hi) if k in ("v_s",) else 0.5 * (lo + hi)  # speeds: log space by default
        assert mid == pytest.approx(expect, rel=1e-12), k
        assert sw[k].attrs["units"] == law.units[k]

    stop = stage.simulate_stop(params[20.0], str(law_campaign["cond"][(20.0, "stop")]), cfg, 20.0, "laws")
    rig_truth = law_campaign[("truth", 20.0, "stop")]
    assert stop.attrs["friction_law"] == law.name
    # the rig's stop ends at 0.5 km/h, the model's at simulate.stop.end_speed; both from 70 km/h
    assert stop.attrs["stop_duration"] == pytest.approx(rig_truth["duration"], rel=0.03)
    with xr.open_dataset(law_campaign["cond"][(20.0, "stop")]) as pre:
        assert pre.attrs["campaign"] == "laws"
