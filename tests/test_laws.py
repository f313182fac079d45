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


#: a friction coefficient law of each registry entry (mu scale, v = sliding speed in m/s), for the
#: rig and brake-model tests: a falling eq. (1), Coulomb levels near paper A's mu_k
MU_LAWS = {
    "stribeck": [0.4012, 0.8965, 1.0803, 15.62],
    "stribeck_viscous": [0.4012, 0.8965, 1.0803, 15.62, 0.02],
    "coulomb_viscous": [0.45, 0.01],
    "coulomb_viscous_asym": [0.45, 0.01, 0.42, 0.012],
    "armstrong": [0.42, 0.6, 0.5, 1.2, 0.005],
}


def test_every_law_has_values_for_this_test():
    assert set(VALUES) == set(LAWS) == set(MU_LAWS)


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


def test_documents_of_the_pipelines_writers_are_read():
    """params.json and the truth file describe the velocity in words: the sliding speed in m/s."""
    for words in ("sliding speed at the friction radius, m/s", "sliding speed, m/s"):
        doc = {
            "model": "stribeck",
            "params": {"mu_s": 0.9, "mu_k": 0.4, "alpha": 1, "beta": 9},
            "velocity": words,
        }
        f = Friction.from_document(doc, "params.json")
        assert f.velocity == "linear" and f.quantity == "mu" and f["beta"] == 9.0
    assert "stribeck: mu_k = 0.4" in repr(f)
    with pytest.raises(InputDataError, match="unknown quantity 'mu' or velocity 'km/h'"):
        Friction.from_document({**doc, "velocity": "km/h"}, "params.json")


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


def test_the_config_schemas_know_every_law_and_parameter():
    """The campaign's friction block and the sweep's spaces name exactly the registry's laws and
    parameters, and each law's branch of the campaign schema takes exactly its own parameters."""
    from pathlib import Path

    import yaml

    schemas = Path(__file__).resolve().parents[1] / "workflow" / "schemas"
    camp = yaml.safe_load((schemas / "campaign.schema.yaml").read_text())
    fric = camp["else"]["properties"]["temperatures"]["items"]["properties"]["friction"]
    names = {n for law in LAWS.values() for n in law.names}
    assert set(fric["properties"]["law"]["enum"]) == set(LAWS)
    assert set(fric["properties"]) - {"law"} == names
    branches = {b["if"]["properties"]["law"]["const"]: b["then"] for b in fric["allOf"]}
    assert set(branches) == set(LAWS)
    for name, then in branches.items():
        assert set(then["required"]) == set(LAWS[name].names)
        assert set(then["propertyNames"]["enum"]) == set(LAWS[name].names) | {"law"}
    sim = yaml.safe_load((schemas / "simulate.schema.yaml").read_text())
    assert set(sim["properties"]["sweep"]["properties"]["space"]["properties"]) == names


def test_config_block_clip_and_bounds():
    f = Friction.from_config({"F_c": 0.45, "F_v": 0.01, "law": "coulomb_viscous"})
    assert f.name == "coulomb_viscous" and f["F_v"] == 0.01
    assert Friction.from_config({"mu_s": 0.9, "mu_k": 0.4, "alpha": 1.0, "beta": 9.0}).name == "stribeck"
    with pytest.raises(ConfigError, match=r"t\.friction\.law: unknown friction law 'dahl'"):
        Friction.from_config({"law": "dahl"}, where="t.friction")
    law = LAWS["stribeck"]  # mu_k >= 0, mu_s >= mu_k, alpha >= 0, beta >= 1e-6
    assert law.clip([-0.1, 0.3, -1.0, -2.0]) == (0.0, 0.3, 0.0, 1e-6)
    assert law.clip([0.5, 0.3, 1.0, 2.0]) == (0.5, 0.5, 1.0, 2.0)
    assert law.violations([0.4, 0.9, -1.0, 0.0]) == ["alpha = -1 < 0", "beta = 0 < 1e-06"]
    assert LAWS["coulomb_viscous"].violations([0.4, -0.2]) == []  # a viscous coefficient has any sign
    assert Friction.of("stribeck", [0.4, 0.9, 1.0, 9.0]).table() == {
        "mu_s": 0.9, "mu_k": 0.4, "alpha": 1.0, "beta": 9.0
    }  # fmt: skip


@pytest.mark.parametrize("name", sorted(LAWS))
def test_smoothed_sign_compiled_numpy_and_limits(name):
    """With v_e > 0 the compiled and numpy evaluators agree, the slope is the derivative, the law is
    unchanged away from v = 0 and continuous through it; v_e -> 0 gives the exact law."""
    from brakefiv.laws import law_smooth_jit, law_smooth_slope_jit

    theta, quantity = VALUES[name]
    f = Friction.of(name, theta, quantity=quantity)
    v_e = 1e-3
    v = np.concatenate([np.linspace(-0.05, 0.05, 401), [-3.0, -0.5, 0.5, 3.0]])
    p = f.kernel_vector()
    y = np.array([law_smooth_jit(f.kernel_code, x, p, 0, v_e) for x in v])
    s = np.array([law_smooth_slope_jit(f.kernel_code, x, p, 0, v_e) for x in v])
    np.testing.assert_allclose(y, f.smooth(v, v_e), rtol=1e-13, atol=1e-13)
    np.testing.assert_allclose(s, f.smooth_slope(v, v_e), rtol=1e-10, atol=1e-10)
    h = 1e-7
    np.testing.assert_allclose(
        f.smooth_slope(v, v_e), (f.smooth(v + h, v_e) - f.smooth(v - h, v_e)) / (2 * h), rtol=1e-5, atol=1e-4
    )
    far = np.abs(v) >= 0.04  # 40 v_e: tanh = 1 to 1e-34
    np.testing.assert_allclose(f.smooth(v[far], v_e), f(v[far]), rtol=1e-14)
    if LAWS[name].sign:
        assert f.smooth(0.0, v_e) == pytest.approx(0.0, abs=1e-12) or name == "coulomb_viscous_asym"
        assert np.max(np.abs(np.diff(f.smooth(np.linspace(-1e-4, 1e-4, 201), v_e)))) < 0.01 * np.abs(y).max()
        np.testing.assert_allclose(f.smooth(v, 0.0), f(v), rtol=0, atol=0)
    else:
        np.testing.assert_array_equal(f.smooth(v, v_e), f(v))  # eq. (1): untouched, bit for bit
