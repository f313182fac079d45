"""Identification on real-looking records: friction-law registry, data-scaled boxes, the paper path's
gates, CSV reading and the stage's box: data selection (the selection itself: test_identify_select.py).

Synthetic force records of both sliding directions (a sinusoidal velocity sweep, as a
linear axis or a reversing rig drives it) with white or AR(1) noise; a generator of its
own, independent of the virtual rig.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from brakefiv.__main__ import main as dispatch
from brakefiv.errors import ConfigError, InputDataError
from brakefiv.identify.csvdata import read_table
from brakefiv.identify.models import MODELS
from brakefiv.identify.quality import QualitySettings, binned_bias, gate_fit
from brakefiv.identify.select import contiguous_blocks
from brakefiv.laws import LAWS, data_scale, get_law, stribeck, stribeck_jit, stribeck_scalar
from brakefiv.units import angular_speed, kmh_to_ms, ms_to_kmh, sliding_speed, speed_from_angular

COULOMB = ("coulomb_viscous", [35.0, 0.0])
VISCOUS = ("coulomb_viscous", [4.0, 120.0])
STRIBECK = ("armstrong", [35.0, 55.0, 0.05, 1.0, 120.0])
FAST = ["--population", "30", "--generations", "60", "--bootstrap", "5", "--max-points", "1500"]


def record(law: str, theta, n=3000, noise=1.0, ar=0.0, seed=0, v_max=0.4, cycles=6):
    """Two-sided velocity sweep v(t) = v_max sin(...) and force with white (ar=0) or AR(1) noise."""
    rng = np.random.default_rng(seed)
    t = np.arange(n)
    v = v_max * np.sin(2 * np.pi * cycles * t / n + 0.1)
    w = rng.normal(0.0, noise * math.sqrt(1 - ar**2), n)
    e = np.empty(n)
    e[0] = rng.normal(0.0, noise)
    for i in range(1, n):
        e[i] = ar * e[i - 1] + w[i]
    return v, LAWS[law].func(theta, v) + e


def write_csv(path, header, cols, sep=",", eol="\n"):
    rows = [sep.join(header)] + [sep.join(f"{x:.8g}" for x in r) for r in zip(*cols, strict=True)]
    path.write_bytes((eol.join(rows) + eol).encode())
    return path


# ------------------------------------------------------------------ registry and units
def test_eq1_one_definition_three_forms_bit_identical():
    rng = np.random.default_rng(1)
    v = rng.uniform(-8, 8, 200)
    prm = (0.4, 0.9, 1.1, 15.0)  # mu_k, mu_s, alpha, beta: the one argument order
    vec = stribeck(v, *prm)
    # math/numba scalars and numpy's vectorised exp/tanh may differ in the last bit only
    np.testing.assert_allclose(np.array([stribeck_scalar(x, *prm) for x in v]), vec, rtol=1e-14, atol=0)
    np.testing.assert_allclose(np.array([stribeck_jit(x, *prm) for x in v]), vec, rtol=1e-14, atol=0)
    assert np.array_equal(vec, LAWS["stribeck"].func(np.array(prm), v))
    assert np.array_equal(vec, MODELS["stribeck"](np.array(prm), v))
    assert stribeck(50.0, *prm) == pytest.approx(0.4) and stribeck(0.0, *prm) == 0.0


@pytest.mark.parametrize("name", sorted(LAWS))
def test_every_law_slope_matches_finite_difference_and_shapes(name):
    law = get_law(name)
    v = np.concatenate([np.linspace(-0.4, -0.01, 20), np.linspace(0.01, 0.4, 20)])
    sc = data_scale(v, np.full(v.size, 50.0))
    theta = law.starts(v, 50.0 * np.sign(v) + 100 * v, sc)[0]
    h = 1e-6
    fd = (law.func(theta, v + h) - law.func(theta, v - h)) / (2 * h)
    np.testing.assert_allclose(law.slope(theta, v), fd, rtol=1e-4, atol=1e-6 * sc.y / sc.v)
    assert law.func(np.stack([theta, theta]), v).shape == (2, v.size)
    assert set(law.units("force").values()) <= {"N", "N s m-1", "s m-1", "m s-1", "1"}


def test_registry_units_and_unknown_law():
    assert LAWS["stribeck_viscous"].units("force")["c_v"] == "N s m-1"
    assert LAWS["stribeck_viscous"].units("mu")["c_v"] == "s m-1"
    assert LAWS["armstrong"].units("force")["F_s"] == "N" and LAWS["armstrong"].units()["v_s"] == "m s-1"
    with pytest.raises(ConfigError, match="unknown friction law 'dahl'"):
        get_law("dahl")


def test_speed_conversions_in_one_module():
    assert kmh_to_ms(72.0) == 20.0 and ms_to_kmh(20.0) == pytest.approx(72.0)
    assert angular_speed(72.0, 0.5) == pytest.approx(40.0)
    assert speed_from_angular(40.0, 0.5) == pytest.approx(72.0)
    assert float(sliding_speed(72.0, 0.25, 0.5)) == pytest.approx(10.0)
    # the same operation order as the former inline expressions (bit-identical)
    x = np.array([70.0, 33.3, 5.1])
    assert np.array_equal(angular_speed(x, 0.46), x / 3.6 / 0.46)
    assert np.array_equal(sliding_speed(x, 0.13, 0.46), x / 3.6 * 0.13 / 0.46)


def test_bounds_follow_the_data_scale():
    v, f = record(*VISCOUS)
    lo, hi = MODELS["stribeck_viscous"].data_bounds(v, f)
    ymax, vmax = np.abs(f).max(), np.abs(v).max()
    assert hi[0] == pytest.approx(3 * ymax) and hi[4] == pytest.approx(4 * ymax / vmax)
    assert lo[4] == pytest.approx(-ymax / vmax)
    lo_mu, hi_mu = MODELS["stribeck_viscous"].data_bounds(v, f / 1000.0)
    assert hi_mu[0] == pytest.approx(hi[0] / 1000) and hi_mu[4] == pytest.approx(hi[4] / 1000)
    with pytest.raises(ValueError, match="all zero"):
        data_scale(v, np.zeros_like(v))


# ------------------------------------------------------------------ gates
def test_gate_names_every_reason():
    q = QualitySettings(min_r2_pct=90.0)
    g = gate_fit(("a", "b"), [1.0, 0.5], ([0.0, 0.0], [1.0, 1.0]), 50.0, False, q, start=[1.0, 0.5])
    assert not g["passed"]
    text = " | ".join(g["reasons"])
    assert "a = 1 on its upper bound 1" in text and "R2 = 50 % below the threshold 90 %" in text
    assert "did not converge" in text and "did not move from its start" in text
    ok = gate_fit(("a",), [0.5], ([0.0], [1.0]), 99.0, True, q)
    assert ok["passed"] and ok["reasons"] == [] and ok["criteria"]["r2_pct"]["value"] == 99.0
    # the bias check needs 4 bins of 30 points; below that it is reported as not checked
    assert math.isnan(binned_bias(np.arange(100.0), np.ones(100), 20))
    v = np.linspace(-1, 1, 600)
    assert binned_bias(v, np.sign(v) + 0.01 * np.cos(50 * v), 20) > 0.9  # systematic
    nc = gate_fit(("a",), [0.5], ([0.0], [1.0]), 99.0, True, q, bias=float("nan"))
    assert nc["passed"] and nc["criteria"]["binned_bias_rmse"] == {
        "threshold": 1.0,
        "value": None,
        "checked": False,
    }
    with pytest.raises(ConfigError, match="min_r2_pct"):
        QualitySettings(min_r2_pct=120.0)
    with pytest.raises(ConfigError, match="unknown keys"):
        QualitySettings.from_dict({"r2": 1})


def test_contiguous_blocks_are_contiguous_and_equal():
    b = contiguous_blocks(103, 10)
    assert b[0] == 0 and b[-1] == 9 and np.all(np.diff(b) >= 0)
    assert np.bincount(b).min() >= 10


# ------------------------------------------------------------------ CSV as users have it
@pytest.mark.parametrize(
    ("sep", "eol", "header"),
    [
        (";", "\n", ["Velocity", "Friction_Force"]),
        ("\t", "\r\n", ["VELOCITY ", " mu"]),
        (",", "\r\n", ["velocity [m/s]", "friction_force (N)"]),
    ],
)
def test_csv_variants_parse(tmp_path, sep, eol, header):
    v, f = record(*COULOMB, n=50)
    y = f if "force" in header[1].lower() else f / 100.0
    t = read_table(write_csv(tmp_path / "x.csv", header, [v, y], sep=sep, eol=eol))
    np.testing.assert_allclose(t["velocity"], v, rtol=1e-7)
    np.testing.assert_allclose(t["y"], y, rtol=1e-7)
    assert t["sep"] == sep and t["lines"][0] == 2


def test_csv_units_row_converts_kmh_and_kn(tmp_path):
    p = tmp_path / "u.csv"
    p.write_text("velocity,friction_force\nkm/h,kN\n36,0.5\n-36,-0.5\n\n72,1.0\n")
    t = read_table(p)
    np.testing.assert_allclose(t["velocity"], [10.0, -10.0, 20.0])
    np.testing.assert_allclose(t["y"], [500.0, -500.0, 1000.0])
    assert t["lines"].tolist() == [3, 4, 6] and t["units"]["velocity"] == "km/h"
    p.write_text("velocity,mu\nm/s,%\n1,0.4\n")
    with pytest.raises(InputDataError, match=r"line 2, column 'mu': unknown unit '%'"):
        read_table(p)


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("velocity;mu\n0.1;0.4\n", None),  # detected
        ("speed;mu\n0.1;0.4\n", r"missing column 'velocity' \(found columns \['speed', 'mu'\]"),
        ("velocity,mu\n0.1,0.4\n0.2,abc\n", r"line 3, column 'mu': non-numeric value 'abc'"),
        ("velocity,mu\n0.1,0.4\n0.2\n", r"line 3 has 1 fields, the header has 2"),
        ("velocity,mu,velocity\n0.1,0.4,1\n", r"column 'velocity' appears more than once"),
    ],
)
def test_csv_defects_named(tmp_path, text, match):
    p = tmp_path / "d.csv"
    p.write_text(text)
    if match is None:
        assert read_table(p)["y"].tolist() == [0.4]
        return
    with pytest.raises(InputDataError, match=match) as exc:
        read_table(p)
    assert str(p) in str(exc.value)


def test_csv_wrong_sep_gives_hint_and_huge_field_is_named(tmp_path):
    p = tmp_path / "s.csv"
    p.write_text("velocity;mu\n0.1;0.4\n")
    with pytest.raises(InputDataError, match=r"semicolon-separated: try --sep ';'"):
        read_table(p, sep=",")
    p.write_text("velocity,mu\n0.1," + "9" * 10 + "x" * 140_000 + "\n")
    with pytest.raises(
        InputDataError, match=r"line 2, column 'mu': non-numeric value '9999999999x.*140010 characters"
    ):
        read_table(p)


def test_csv_million_rows_vectorised(tmp_path):
    n = 200_000  # the benchmark times 10^6 rows; here: correctness of the vectorised path at scale
    v = np.linspace(-0.4, 0.4, n)
    p = tmp_path / "big.csv"
    np.savetxt(
        p,
        np.column_stack([v, 30 * np.sign(v)]),
        delimiter=",",
        header="velocity,friction_force",
        comments="",
        fmt="%.6g",
    )
    t = read_table(p)
    assert t["velocity"].size == n and t["lines"][-1] == n + 1


# ------------------------------------------------------------------ CLI arguments and plausibility
@pytest.mark.parametrize(
    ("args", "match"),
    [
        (["--seed", "-5"], "--seed must be >= 0, got -5"),
        (["--population", "1"], "--population must be >= 2"),
        (["--max-points", "3"], "--max-points must be >= 50"),
        (["--sep", "x"], "--sep must be one of"),
        (["--alpha", "nan"], "--alpha must be in (0, 0.5)"),
    ],
)
def test_cli_bad_arguments_named_exit_2(tmp_path, capsys, args, match):
    v, f = record(*COULOMB, n=40)
    p = write_csv(tmp_path / "c.csv", ["velocity", "friction_force"], [v, f])
    assert dispatch(["identify", "--input", str(p), *args]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ConfigError: ") and match in err and "Traceback" not in err


def test_cli_all_zero_force_and_velocity_named(tmp_path, capsys):
    v = np.linspace(-0.4, 0.4, 30)
    p = write_csv(tmp_path / "z.csv", ["velocity", "friction_force"], [v, np.zeros_like(v)])
    assert dispatch(["identify", "--input", str(p)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: InputDataError:") and "column 'friction_force'" in err and "all zero" in err


# ------------------------------------------------------------------ the workflow stage on the same footing
def _two_sided_condition(path, mu_of_v, runs=3, bins=24, noise=0.005, seed=0, v_max=6.5):
    import xarray as xr

    rng = np.random.default_rng(seed)
    half = np.geomspace(0.005, v_max, bins // 2)
    centres = np.concatenate([-half[::-1], half])
    mu = mu_of_v(centres)[None, :] + rng.normal(0, noise, (runs, centres.size))
    ds = xr.Dataset(
        {"mu_v": (("run", "sliding_speed"), mu, {"units": "1"})},
        coords={"run": np.arange(1, runs + 1), "sliding_speed": centres},
    )
    ds.to_netcdf(path)
    return path


def _summary(path, cfg):
    from brakefiv.identify.stage import seed_job, summary_job

    seeds = [seed_job(path, cfg, "files", "20", 1)]
    de = {"params": seeds[0]["params"], "ssr": 1.0, "evaluations": 1, "iterations": 1, "success": True}
    cmp_ = {
        k: None
        for k in ("preferred", "aic_preferred", "bic_preferred", "heldout_rmse", "pairs", "unit", "folds")
    }
    return summary_job(path, seeds, [], de, cmp_, cfg, "files", "20")


def test_stage_writes_quality_into_params(tmp_path):
    import yaml

    from brakefiv.identify.stage import StageConfig

    d = yaml.safe_load((Path(__file__).parent / "config" / "test.yaml").read_text())["identify"]
    cfg = StageConfig.from_dict({**d, "uncertainty": {"bootstrap": 0, "profile_steps": 3}})
    good = _two_sided_condition(tmp_path / "good.nc", lambda v: stribeck(v, 0.4, 0.9, 1.1, 15.0))
    summary, params = _summary(good, cfg)
    assert params["quality"] == {"passed": True, "reasons": []}, params["quality"]
    assert summary["quality"]["criteria"]["r2_pct"]["threshold"] == cfg.quality.min_r2_pct
    # mostly viscous friction, both directions: paper A's box cannot hold it, and it says so
    visc = _two_sided_condition(tmp_path / "visc.nc", lambda v: 0.05 * np.sign(v) + 1.5 * v, v_max=0.4)
    _, params = _summary(visc, cfg)
    assert params["quality"]["passed"] is False and params["quality"]["reasons"]
    assert any("bound" in r or "R2" in r for r in params["quality"]["reasons"])


def test_stage_box_data_selects_the_law_and_params_carry_it(tmp_path):
    """identify.box: data: a campaign whose friction is Coulomb + viscous is fitted as such (a passed
    gate), and params.json carries the selected law as laws.Friction.to_document() gives it."""
    import yaml

    from brakefiv.identify.stage import StageConfig, compare_job, load_mu_v
    from brakefiv.laws import Friction

    d = yaml.safe_load((Path(__file__).parent / "config" / "test.yaml").read_text())["identify"]
    cfg = StageConfig.from_dict({**d, "box": "data", "uncertainty": {"bootstrap": 0, "profile_steps": 3}})
    visc = _two_sided_condition(tmp_path / "visc.nc", lambda v: 0.05 * np.sign(v) + 1.5 * v, v_max=0.4)
    data = load_mu_v(visc)
    lo, hi = cfg.search_box(cfg.model_obj(), data["v"], data["mu"])
    np.testing.assert_allclose((lo, hi), MODELS["stribeck"].data_bounds(data["v"], data["mu"]))
    cmp_ = compare_job(visc, cfg, "files", "20")
    assert cmp_["selected"] == "coulomb_viscous" and cmp_["heldout_unit"] == "run"
    from brakefiv.identify.stage import seed_job, summary_job

    seeds = [seed_job(visc, cfg, "files", "20", 1)]
    de = {"params": seeds[0]["params"], "ssr": 1.0, "evaluations": 1, "iterations": 1, "success": True}
    summary, params = summary_job(visc, seeds, [], de, cmp_, cfg, "files", "20")
    assert params["model"] == "coulomb_viscous" and params["quality"] == {"passed": True, "reasons": []}
    f = Friction.from_document(params, "params.json")
    assert f["F_v"] == pytest.approx(1.5, rel=0.05) and f["F_c"] == pytest.approx(0.05, rel=0.1)
    assert params["units"] == {"F_c": "1", "F_v": "s m-1"} and params["velocity"] == "linear"
    assert params["terms"] == {"hump": False, "viscous": True, "regularisation": False}
    assert summary["model_comparison"]["selected"] == "coulomb_viscous"
    # the same stage on eq. (1) data keeps a law with a hump
    good = _two_sided_condition(tmp_path / "good.nc", lambda v: stribeck(v, 0.4, 0.9, 1.1, 15.0))
    cmp2 = compare_job(good, cfg, "files", "20")
    assert cmp2["selected"] is not None and cmp2["terms"]["hump"], cmp2["verdict"]
    with pytest.raises(ConfigError, match="identify.box must be 'paper' or 'data'"):
        StageConfig.from_dict({**d, "box": "wide"})
