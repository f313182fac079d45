"""The compiled kernel against the pure-Python reference, and integrator convergence."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml
from scipy.integrate import solve_ivp

from brakefiv.laws import Friction
from brakefiv.simulate import kernel as K
from brakefiv.simulate import runs
from brakefiv.simulate.model import rhs_reference, rig_model, train_model

REPO = Path(__file__).resolve().parents[1]
CFG = yaml.safe_load((REPO / "tests" / "config" / "test.yaml").read_text())["simulate"]
RIG_ATTRS = {"friction_radius": 0.13, "wheel_radius": 0.46, "pads": 2, "nominal_normal_force": 500.0}
FALLING = Friction.of("stribeck", {"mu_s": 0.9, "mu_k": 0.4, "alpha": 1.0, "beta": 15.0})


def _models():
    train = train_model(CFG["train"])
    rig = rig_model(CFG["rig"], RIG_ATTRS)
    return [
        (train, False),
        (train.replace(branch="sliding", k_mu=-0.5), False),
        (rig, False),
        (rig, True),
        (train.replace(adhesion=False), False),
    ]


@pytest.mark.parametrize("case", range(5))
def test_compiled_rhs_equals_reference(case):
    model, decel = _models()[case]
    rng = np.random.default_rng(case)
    p = model.to_array(FALLING, deceleration=decel)
    out = np.empty(K.NSTATE)
    for _ in range(200):
        y = model.equilibrium(rng.uniform(2, 70), FALLING)
        y[:5] += rng.normal(0, 1, 5) * np.array([1e-4, 1.0, 1e-4, 2.0, 0.5])
        K.rhs(0.0, y, p, out)
        ref = rhs_reference(0.0, y, model, FALLING, deceleration=decel)
        assert np.allclose(out, ref, rtol=1e-12, atol=1e-9)


@pytest.mark.parametrize("speed", [8.0, 30.0])
def test_integrator_matches_scipy_radau_on_reference(speed):
    """Compiled DOPRI5 vs scipy Radau with the pure-Python right-hand side (tight tolerances)."""
    model = train_model(CFG["train"])
    y0 = model.equilibrium(speed, FALLING)
    y0[1] += 1e-3
    t_end = 0.1
    res = runs.run_constant(
        model, FALLING, speed, t_end, runs.Numerics(1e-9, 1e-9, 1e-4, 1e-4), perturbation=1e-3
    )
    sol = solve_ivp(
        lambda t, y: rhs_reference(t, y, model, FALLING),
        (0, t_end),
        y0,
        method="Radau",
        rtol=1e-10,
        atol=1e-12,
        t_eval=res["t"],
    )
    assert sol.success
    scale = np.abs(sol.y[1]).max() + 1e-3
    assert np.max(np.abs(res["y"][:, 1] - sol.y[1])) < 1e-5 * scale
    assert np.max(np.abs(res["y"][:, 3] - sol.y[3])) < 1e-5 * (np.abs(sol.y[3]).max() + 1e-3)


def _stick_slip(rtol=1e-6, h_max=1e-4, beta=15.0, duration=1.0):
    model = train_model(CFG["train"])
    f = FALLING.replace(beta=beta)
    res = runs.run_constant(model, f, 8.0, duration, runs.Numerics(rtol, rtol, h_max, 1e-4))
    return res, runs.response_measures(model, res, 0.5, 0.01)


def test_stick_slip_converges_under_tolerance_and_step():
    base, m0 = _stick_slip()
    assert m0["stick_fraction"] > 0  # really a stick-slip case
    tight, m1 = _stick_slip(rtol=1e-9)
    half, m2 = _stick_slip(h_max=5e-5)
    for m in (m1, m2):
        assert m["rms_pad"] == pytest.approx(m0["rms_pad"], rel=1e-4)
        assert m["slide_amplitude"] == pytest.approx(m0["slide_amplitude"], rel=1e-4)
    rms_dv = np.sqrt(np.mean((base["y"][:, 1] - tight["y"][:, 1]) ** 2))
    assert rms_dv < 1e-4 * m0["slide_amplitude"]


def test_stick_slip_converges_as_beta_grows():
    """tanh(beta v) -> sign(v): the response approaches a limit as beta grows."""
    vals = [_stick_slip(beta=b, rtol=1e-7)[1]["slide_amplitude"] for b in (60.0, 120.0, 240.0, 480.0)]
    d = np.abs(np.diff(vals))
    assert np.all(d[1:] < d[:-1])  # successive changes shrink
    assert d[-1] < 0.01 * vals[-1]


def test_deceleration_ends_at_end_speed():
    rig = rig_model(CFG["rig"], RIG_ATTRS)
    res = runs.run_stop(rig, FALLING, 70.0, 5.0, 200.0, runs.Numerics(1e-6, 1e-6, 1e-4, 1e-3))
    v = res["y"][:, 5] * rig.rolling_radius * 3.6
    assert v[0] == pytest.approx(70.0)
    assert 4.5 < v[-1] < 5.1  # last output sample before the crossing
    assert np.all(np.diff(v) < 0)
    # rigid-body rotation is carried by omega0: the fluctuating momentum stays zero
    mom = rig.disc_inertia * res["y"][:, 3] + rig.wheel_inertia * res["y"][:, 4]
    assert np.max(np.abs(mom)) < 1e-6 * (rig.disc_inertia + rig.wheel_inertia) * res["y"][0, 5]
