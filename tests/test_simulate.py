"""Physics tests of the paper A brake model (src/brakefiv/simulate): properties, not paper outcomes."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

from brakefiv.errors import ConfigError, InputDataError
from brakefiv.io import write_json
from brakefiv.laws import Friction
from brakefiv.simulate import adhesion as adh
from brakefiv.simulate import kernel as K
from brakefiv.simulate import runs, stability, sweep
from brakefiv.simulate.model import rig_model, train_model
from brakefiv.simulate.stage import load_friction, simulate_constant

REPO = Path(__file__).resolve().parents[1]

CFG = yaml.safe_load((REPO / "tests" / "config" / "test.yaml").read_text())["simulate"]
RIG_ATTRS = {"friction_radius": 0.13, "wheel_radius": 0.46, "pads": 2, "nominal_normal_force": 500.0}
# generated test parameters (strongly / weakly falling friction), not identified values
FALLING = Friction.of("stribeck", {"mu_s": 0.9, "mu_k": 0.4, "alpha": 1.0, "beta": 15.0})
FLAT = Friction.of("stribeck", {"mu_s": 0.4, "mu_k": 0.4, "alpha": 0.0, "beta": 50.0})
NUM = runs.Numerics(rtol=1e-8, atol=1e-8, h_max=1e-4, dt_out=1e-4)


@pytest.fixture
def train():
    return train_model(CFG["train"])


def test_static_deflection_constant_friction(train):
    """Constant friction, no excitation: the pad settles at Fb mu / k1."""
    m = train.replace(pad_damping=4000.0)  # well damped for a short test
    res = runs.run_constant(m, FLAT, 30.0, 0.5, NUM, perturbation=0.05)
    z_end = res["y"][-1, 0]
    vr0 = res["y"][0, 5] * m.friction_radius
    expected = m.clamp_force * 0.4 * np.tanh(50.0 * vr0) / m.pad_stiffness
    assert abs(z_end - expected) < 1e-6 * expected
    assert abs(res["y"][0, 0] + 0.0 - expected) < 1e-12 + 1e-9 * expected  # starts in equilibrium
    assert abs(res["y"][-1, 1]) < 1e-6


@pytest.mark.parametrize("speed", [3.0, 8.0, 30.0, 60.0])
@pytest.mark.parametrize("branch", ["adhesion", "sliding"])
def test_analytic_jacobian_matches_finite_differences(train, speed, branch):
    m = train.replace(branch=branch, k_mu=-0.5)
    a = stability.jacobian(m, FALLING, speed)
    fd = stability.jacobian_fd(m, FALLING, speed)
    scale = np.abs(a).max()
    assert np.allclose(a, fd, rtol=1e-5, atol=1e-6 * scale)
    ev = np.sort_complex(np.linalg.eigvals(a))
    ev_fd = np.sort_complex(np.linalg.eigvals(fd))
    assert np.allclose(ev, ev_fd, rtol=1e-4, atol=1e-4)


def test_jacobian_rig_held_flywheel():
    m = rig_model(CFG["rig"], RIG_ATTRS)
    a = stability.jacobian(m, FALLING, 8.0)
    assert a.shape == (4, 4)
    assert np.allclose(a, stability.jacobian_fd(m, FALLING, 8.0), rtol=1e-5, atol=1e-6 * np.abs(a).max())


def test_sliding_branch_adhesion_is_negative_damping(train):
    op_a = stability.operating_point(train, FLAT, 30.0)
    op_s = stability.operating_point(train.replace(branch="sliding", k_mu=-0.5), FLAT, 30.0)
    assert op_a["s0"] <= train.s_m < op_s["s0"]
    assert op_a["adhesion_damping"] < 0 < op_s["adhesion_damping"]


def _free(train, c1, c2):
    return train.replace(clamp_force=0.0, adhesion=False, pad_damping=c1, torsional_damping=c2)


def test_energy_conserved_without_friction_and_damping(train):
    m = _free(train, 0.0, 0.0)
    y0 = np.array([1e-4, 0.02, 1e-4, 0.5, -0.2, 20.0])
    p = m.to_array(FLAT)
    t, y, f, *_ = K.integrate(y0, p, 0.5, 1e-4, 1e-10, 1e-10 * runs.ATOL_SCALE, 1e-4)
    e = m.energy(y)
    assert e[0] > 0
    assert np.max(np.abs(e - e[0])) < 1e-7 * e[0]


def test_energy_decays_with_damping_without_friction(train):
    m = _free(train, 440.0, 240.0)
    y0 = np.array([1e-4, 0.02, 1e-4, 0.5, -0.2, 20.0])
    t, y, f, *_ = K.integrate(y0, m.to_array(FLAT), 0.5, 1e-4, 1e-10, 1e-10 * runs.ATOL_SCALE, 1e-4)
    e = m.energy(y)
    assert np.all(np.diff(e) <= 1e-12 * e[0])
    # rigid rotation w1 = w2 is undamped: what remains is its energy
    w_rigid = (m.disc_inertia * y0[3] + m.wheel_inertia * y0[4]) / (m.disc_inertia + m.wheel_inertia)
    e_rigid = 0.5 * (m.disc_inertia + m.wheel_inertia) * w_rigid**2
    assert e[-1] - e_rigid < 0.05 * (e[0] - e_rigid)


def test_adhesion_continuous_at_critical_slip():
    mu_m, s_m, k_mu = 0.25, 0.02, -0.1
    eps = 1e-12
    lo, hi = adh.adhesion_coefficient([s_m - eps, s_m + eps], mu_m, s_m, k_mu)
    assert lo == pytest.approx(mu_m, abs=1e-9) and hi == pytest.approx(mu_m, abs=1e-9)
    t = adh.adhesion_torque(np.array([s_m - eps, s_m, s_m + eps]), mu_m, s_m, k_mu, 137340.0, 0.46)
    assert np.ptp(t) < 1e-6
    # odd extension, saturation beyond |s| = 1
    assert adh.adhesion_coefficient(-0.01, mu_m, s_m, k_mu) == pytest.approx(
        -adh.adhesion_coefficient(0.01, mu_m, s_m, k_mu)
    )
    assert adh.adhesion_coefficient(1.5, mu_m, s_m, k_mu) == pytest.approx(
        adh.adhesion_coefficient(1.0, mu_m, s_m, k_mu)
    )


def test_dynamic_adhesion_torque_continuous_in_kernel(train):
    """T_w of eqs 17/18 is continuous where theta2' crosses omega_m - omega0."""
    y = train.equilibrium(30.0, FLAT)
    om0 = y[5]
    _, s0, _ = train.omega0(30.0, FLAT)
    w_m = (train.s_m - s0) / (1 - s0) * om0  # w2 where s = s_m
    p = train.to_array(FLAT)
    out = np.empty(6)
    vals = []
    for w2 in (-w_m * (1 - 1e-9), -w_m * (1 + 1e-9)):
        y2 = y.copy()
        y2[4] = w2
        K.rhs(0.0, y2, p, out)
        vals.append(out[4])
    assert abs(vals[0] - vals[1]) < 1e-3 * abs(vals[0])


def test_stribeck_slope_matches_difference():
    v = np.linspace(-3, 3, 61) + 0.013
    h = 1e-6
    fd = (FALLING.mu(v + h) - FALLING.mu(v - h)) / (2 * h)
    assert np.allclose(FALLING.slope(v), fd, rtol=1e-6, atol=1e-7)


def test_linearly_unstable_case_grows_and_stable_case_decays(train):
    speed = 8.0
    lam_u = stability.growth_rate(train, FALLING, speed)
    lam_s = stability.growth_rate(train, FLAT, speed)
    assert lam_u > 0 > lam_s
    pert = 1e-4
    ru = runs.run_constant(train, FALLING, speed, 0.4, NUM, perturbation=pert)
    rs = runs.run_constant(train, FLAT, speed, 0.4, NUM, perturbation=pert)
    zd_u, zd_s, t = ru["y"][:, 1], rs["y"][:, 1], ru["t"]
    late = t > 0.3
    assert np.ptp(zd_u[late]) > 10 * 2 * pert
    assert np.ptp(zd_s[late]) < 0.1 * 2 * pert
    # early (linear) growth follows the leading eigenvalue
    e1 = (t > 0.02) & (t < 0.04)
    e2 = (t > 0.06) & (t < 0.08)
    rate = np.log(np.ptp(zd_u[e2]) / np.ptp(zd_u[e1])) / 0.04
    assert rate == pytest.approx(lam_u, rel=0.15)


def test_interpolation_knots_between_and_flags():
    ident = {
        20.0: Friction.of("stribeck", {"mu_s": 0.9, "mu_k": 0.4, "alpha": 1.0, "beta": 16.0}),
        -20.0: Friction.of("stribeck", {"mu_s": 0.8, "mu_k": 0.44, "alpha": 2.0, "beta": 4.0}),
    }
    temps = np.array([-40.0, -20.0, 0.0, 20.0, 30.0])
    sp = {"mu_s": "linear", "mu_k": "linear", "alpha": "log", "beta": "log"}
    fr, ext, clip = sweep.interpolate_friction(ident, temps, sp, "linear")
    assert list(ext) == [True, False, False, False, True]
    assert fr[1] == ident[-20.0] and fr[3] == ident[20.0]
    assert (
        fr[2]["mu_s"] == pytest.approx(0.85)
        and fr[2]["alpha"] == pytest.approx(np.sqrt(2.0))
        and fr[2]["beta"] == pytest.approx(8.0)
    )
    assert fr[0]["mu_k"] == pytest.approx(0.46) and fr[0]["beta"] == pytest.approx(2.0)
    fr_c, _, _ = sweep.interpolate_friction(ident, temps, sp, "constant")
    assert fr_c[0] == ident[-20.0] and fr_c[4] == ident[20.0]
    assert not clip.any()
    with pytest.raises(ConfigError, match="extrapolation"):
        sweep.interpolate_friction(ident, temps, sp, "cubic")


def test_bad_identification_input_is_named(tmp_path):
    p = tmp_path / "params.json"
    write_json(p, {"model": "stribeck", "params": {"mu_s": 0.9, "mu_k": 0.4, "alpha": 1.0}})
    with pytest.raises(InputDataError, match=r"params\.json: params: .*missing \['beta'\]"):
        load_friction(str(p))
    write_json(p, {"model": "stribeck", "params": {"mu_s": 0.9, "mu_k": 0.4, "alpha": 1.0, "beta": 0.0}})
    with pytest.raises(InputDataError, match="out of physical bounds: beta = 0 < 1e-06"):
        load_friction(str(p))
    write_json(p, {"model": "coulomb_viscous", "params": {"F_c": 40.0, "F_v": 2.0}, "quantity": "force"})
    with pytest.raises(InputDataError, match="quantity 'force'"):
        load_friction(str(p))
    write_json(p, {"model": "coulomb", "params": {}})
    with pytest.raises(InputDataError, match="model"):
        load_friction(str(p))
    with pytest.raises(InputDataError, match="missing global attribute"):
        rig_model(CFG["rig"], {"friction_radius": 0.13}, "x.nc")


def test_reproducible_from_config(tmp_path):
    p = tmp_path / "params.json"
    write_json(p, {"model": "stribeck", "params": {"mu_s": 0.9, "mu_k": 0.4, "alpha": 1.0, "beta": 15.0}})
    a = simulate_constant(str(p), CFG, 20.0, 8.0, "test")
    b = simulate_constant(str(p), CFG, 20.0, 8.0, "test")
    for v in a.data_vars:
        assert np.array_equal(a[v].values, b[v].values)
    assert a.attrs == b.attrs
    assert a["pad_acceleration"].attrs["units"] == "m s-2"
    assert a.sizes["time"] == round(CFG["constant"]["duration"] / CFG["numerics"]["output_step"]) + 1


def test_bad_preprocessed_stop_is_named(tmp_path):
    import xarray as xr

    from brakefiv.io import write_netcdf
    from brakefiv.simulate.stage import simulate_stop

    p = tmp_path / "params.json"
    write_json(p, {"model": "stribeck", "params": {"mu_s": 0.9, "mu_k": 0.4, "alpha": 1.0, "beta": 15.0}})
    vb = np.arange(1.25, 75, 2.5)
    ok = {
        "rms_acc_tangential_mean": ("speed_bin", 10 + 0 * vb),
        "rms_acc_tangential_std": ("speed_bin", 0 * vb),
    }
    pre = xr.Dataset(
        {"rms_acc_tangential_mean": ok["rms_acc_tangential_mean"]}, coords={"speed_bin": vb}, attrs=RIG_ATTRS
    )
    write_netcdf(pre, tmp_path / "a.nc")
    with pytest.raises(InputDataError, match="rms_acc_tangential_std"):
        simulate_stop(str(p), str(tmp_path / "a.nc"), CFG, 20.0, "test")
    write_netcdf(xr.Dataset(ok, coords={"speed_bin": vb}, attrs=RIG_ATTRS), tmp_path / "b.nc")
    with pytest.raises(InputDataError, match="nominal_speed"):
        simulate_stop(str(p), str(tmp_path / "b.nc"), CFG, 20.0, "test")
    attrs = {**RIG_ATTRS, "nominal_speed": 30.0}
    write_netcdf(xr.Dataset(ok, coords={"speed_bin": vb}, attrs=attrs), tmp_path / "c.nc")
    ds = simulate_stop(str(p), str(tmp_path / "c.nc"), CFG, 20.0, "test")
    assert ds["speed"].values[0] == pytest.approx(30.0)
    assert ds.attrs["pads"] == 2 and ds.attrs["friction_radius"] == pytest.approx(0.13)


def test_locked_wheel_is_a_named_config_error(train):
    with pytest.raises(ConfigError, match="locks the wheel"):
        train.replace(branch="sliding", k_mu=-0.1).omega0(30.0, FLAT)


def test_stop_converges_under_tolerance():
    rig = rig_model(CFG["rig"], RIG_ATTRS)
    a = runs.run_stop(rig, FALLING, 20.0, 2.0, 60.0, runs.Numerics(1e-6, 1e-6, 1e-4, 2e-4))
    b = runs.run_stop(rig, FALLING, 20.0, 2.0, 60.0, runs.Numerics(1e-9, 1e-9, 5e-5, 2e-4))
    n = min(a["t"].size, b["t"].size)
    assert abs(a["t"][-1] - b["t"][-1]) <= 2e-4
    va, vb = a["y"][:n, 5], b["y"][:n, 5]
    assert np.max(np.abs(va - vb)) < 1e-6 * va[0]
    centres = np.arange(2.5, 20, 2.5)
    ra = runs.bin_rms(va * rig.rolling_radius * 3.6, a["f"][:n, 1], centres)
    rb = runs.bin_rms(vb * rig.rolling_radius * 3.6, b["f"][:n, 1], centres)
    assert np.allclose(ra, rb, rtol=1e-3, atol=1e-9)
