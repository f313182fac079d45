"""The law object: a registry law with its values, its compiled dispatch and its document form."""

import math

import numpy as np
import pytest

from brakefiv.errors import ConfigError, InputDataError
from brakefiv.laws import LAWS, Friction, law_jit, law_slope_jit, param_unit

VALUES = {
    "stribeck": ([0.40, 0.90, 1.1, 15.6], "mu"),
    "stribeck_viscous": ([0.40, 0.90, 1.1, 15.6, 0.02], "mu"),
    "coulomb_viscous": ([30.0, 100.0], "force"),
    "coulomb_viscous_asym": ([30.0, 100.0, 25.0, 90.0], "force"),
    "armstrong": ([35.0, 55.0, 0.02, 1.5, 120.0], "force"),
}


def test_every_law_has_values_for_this_test():
    assert set(VALUES) == set(LAWS)


@pytest.mark.parametrize("name", sorted(LAWS))
def test_compiled_dispatch_matches_numpy(name):
    theta, quantity = VALUES[name]
    f = Friction.of(name, theta, quantity=quantity)
    v = np.concatenate([np.linspace(-3.0, 3.0, 301), [0.0, 1e-9, -1e-9]])
    p = np.concatenate([[7.0, 7.0], f.kernel_vector()])  # the law at an offset, as in a kernel vector
    y = np.array([law_jit(f.kernel_code, x, p, 2) for x in v])
    s = np.array([law_slope_jit(f.kernel_code, x, p, 2) for x in v])
    np.testing.assert_allclose(y, f(v), rtol=1e-13, atol=1e-13)
    away = np.abs(v) > 1e-6  # the slope of the sign jump is not defined at 0
    np.testing.assert_allclose(s[away], f.slope(v)[away], rtol=1e-10, atol=1e-10)
    # the slope is the derivative of the law (central difference)
    h = 1e-6
    vv = v[np.abs(v) > 0.05]
    np.testing.assert_allclose(f.slope(vv), (f(vv + h) - f(vv - h)) / (2 * h), rtol=1e-5, atol=1e-5)


def test_stribeck_dispatch_is_bit_identical_to_the_former_kernel_call():
    from brakefiv.laws import stribeck_jit

    f = Friction.of("stribeck", {"mu_s": 0.8965, "mu_k": 0.4012, "alpha": 1.0803, "beta": 15.6})
    p = f.kernel_vector()
    for v in (0.01, 0.3, 2.7, 5.49, -1.0):
        assert law_jit(0, v, p, 0) == stribeck_jit(v, f["mu_k"], f["mu_s"], f["alpha"], f["beta"])


def test_document_round_trip_and_units():
    f = Friction.of("coulomb_viscous", {"F_c": 1.6, "F_v": 0.74}, quantity="torque", velocity="rotary")
    assert f.units == {"F_c": "N m", "F_v": "N m s rad-1"}
    g = Friction.from_document(f.to_document())
    assert g == f
    assert g.replace(F_v=0.0)(2.0) == pytest.approx(1.6)
    assert param_unit("viscous", "mu", "linear") == "s m-1"
    assert "F_v = 0.74 N m s rad-1" in f.describe()


def test_named_errors():
    with pytest.raises(ConfigError, match=r"missing \['beta'\]"):
        Friction.of("stribeck", {"mu_s": 0.9, "mu_k": 0.4, "alpha": 1.0})
    with pytest.raises(ConfigError, match=r"unknown \['sigma'\]"):
        Friction.of(
            "stribeck_viscous", {"mu_s": 0.9, "mu_k": 0.4, "alpha": 1.0, "beta": 9.0, "c_v": 0, "sigma": 0}
        )
    with pytest.raises(InputDataError, match=r"p\.json: params: .*'beta' must be a finite number"):
        Friction.from_document(
            {"model": "stribeck", "params": {"mu_s": 0.9, "mu_k": 0.4, "alpha": 1, "beta": math.inf}},
            "p.json",
        )
    with pytest.raises(InputDataError, match=r"q\.json: key 'model'"):
        Friction.from_document({"model": "dahl", "params": {}}, "q.json")
    with pytest.raises(KeyError, match="no parameter 'c_v'"):
        Friction.of("stribeck", [0.4, 0.9, 1.0, 9.0])["c_v"]
    with pytest.raises(ConfigError, match="unknown quantity"):
        Friction.of("stribeck", [0.4, 0.9, 1.0, 9.0], quantity="pressure")
