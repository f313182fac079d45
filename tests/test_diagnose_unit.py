"""Unit tests of the diagnosis on contract-conforming synthetic preprocessed data (no workflow)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml
from diagnose_synthetic import BASE, make_condition

from brakefiv.diagnose import FORMAT, VOCABULARY
from brakefiv.diagnose.document import diagnose_campaign
from brakefiv.diagnose.fade import energy_state
from brakefiv.diagnose.friction import ExtendedLaw, fit_friction
from brakefiv.diagnose.heldout import paired_gain
from brakefiv.diagnose.memory import first_order_lag
from brakefiv.diagnose.series import condition_from_dataset, nan_as_zero
from brakefiv.diagnose.viscous import VISCOUS
from brakefiv.errors import InputDataError
from brakefiv.io import write_json, write_netcdf
from brakefiv.laws import stribeck

_TEST_CONFIG = yaml.safe_load((Path(__file__).parent / "config" / "test.yaml").read_text())
#: the diagnose settings of the test config (one source of the numbers), bootstrap kept small
# the held-out split is the calibration's key (calibrate.heldout_every)
CFG = {
    **_TEST_CONFIG["diagnose"],
    "heldout_every": _TEST_CONFIG["calibrate"]["heldout_every"],
    "bootstrap": 500,
    "seed": 3,
}
#: the baseline model's settings (rig parameters, numerics) for the pad-model extension
MODEL = {k: _TEST_CONFIG["simulate"][k] for k in ("rig", "numerics")}


#: the output schema of issue 6 (docs/diagnosis.md), as JSON schema
OUTPUT_SCHEMA = {
    "type": "object",
    "required": ["format", "campaign", "findings"],
    "properties": {
        "format": {"const": "brakefiv-diagnosis/1"},
        "campaign": {"type": "string"},
        "findings": {
            "type": "array",
            "items": {
                "type": "object",
                "required": ["cause", "ambient_temperature", "estimate", "gain", "evidence"],
                "properties": {
                    "cause": {"enum": list(VOCABULARY)},
                    "ambient_temperature": {"type": ["number", "null"]},
                    "estimate": {"type": "object", "additionalProperties": {"type": ["number", "integer"]}},
                    "gain": {
                        "type": "object",
                        "required": ["metric", "baseline", "extended", "relative_reduction"],
                        "properties": {
                            "metric": {"type": "string"},
                            "baseline": {"type": "number"},
                            "extended": {"type": "number"},
                            "relative_reduction": {"type": "number", "minimum": 0, "maximum": 1},
                        },
                    },
                    "evidence": {"type": "object"},
                },
            },
        },
    },
}


def _campaign(tmp_path, effects, seed, stop_forces=(500.0, 1500.0)):
    """Stops at two clamp forces (deceleration rates) and drags at two speeds per temperature."""
    paths, params = [], []
    for temp in (20.0, -20.0):
        for mode, speed in (("stop", 70.0), ("drag", 8.0), ("drag", 30.0)):
            ds = make_condition(
                mode,
                speed,
                temp,
                runs=8 if mode == "stop" else 4,
                effects=effects,
                seed=seed,
                duration=3.0,
                normal_force=stop_forces if mode == "stop" else 500.0,
            )
            p = tmp_path / f"T{temp:g}_{mode}_v{speed:g}.nc"
            write_netcdf(ds, p)
            paths.append(p)
        pj = tmp_path / f"params_T{temp:g}.json"
        write_json(
            pj,
            {
                "model": "stribeck",
                "params": {"mu_k": 0.42, "mu_s": 0.78, "alpha": 1.1, "beta": 20.0},
                "temperature": temp,
            },
        )
        params.append(pj)
    return paths, params


def test_first_order_lag_and_energy_state_are_exact():
    dt = 0.01
    s = np.ones((1, 500))
    s[0, :100] = 0.0
    y = first_order_lag(s, dt, 0.2)
    # step response 1 - exp(-t/tau) after the step
    k = np.arange(400)
    assert np.allclose(y[0, 100:], 1 - np.exp(-(k + 1) * dt / 0.2), atol=1e-12)
    q = energy_state(np.full((1, 100), 1000.0), dt, 1e12)
    assert q[0, -1] == pytest.approx(1.0, rel=1e-6)  # 1 kW for 1 s = 1 kJ


def test_nan_as_zero_is_nan_to_num():
    """The fits' cheap NaN filling gives numpy's values, NaN, infinities and all; a finite array
    is passed through unchanged, and a NaN inside a run is read as zero by the energy state."""
    x = np.array([[1.0, np.nan, -np.inf, np.inf, 2.5]])
    assert np.array_equal(nan_as_zero(x), np.nan_to_num(x))
    y = np.arange(6.0).reshape(2, 3)
    assert nan_as_zero(y) is y
    p = np.full((1, 100), 1000.0)
    p[0, 50:] = np.nan
    assert energy_state(p, 0.01, 1e12)[0, -1] == pytest.approx(0.5, rel=1e-6)


def test_stribeck_limits():
    assert stribeck(np.array([1e6]), **BASE)[0] == pytest.approx(BASE["mu_k"])
    assert stribeck(np.array([0.0]), **BASE)[0] == 0.0


@pytest.mark.parametrize("c_v", [0.015, 0.03])
def test_viscous_term_is_recovered(c_v):
    conds = [
        condition_from_dataset(
            make_condition(m, s, 20.0, runs=6, effects={"viscous_friction": {"c_v": c_v}}),
            2,
            0.05,
            0.5,
        )
        for m, s in (("stop", 70.0), ("drag", 8.0), ("drag", 30.0))
    ]
    fit = fit_friction(ExtendedLaw(terms=(VISCOUS,)), conds, dict(BASE))
    assert fit.params["c_v"] == pytest.approx(c_v, abs=0.005)


def test_paired_gain_flags_only_real_improvement():
    b = np.array([1.0, 1.2, 0.9, 1.1, 1.0, 0.95])
    g = paired_gain(b, 0.5 * b, "m", 500, 1, "k", 0.03)
    assert g["relative_reduction"] == pytest.approx(1 - np.sqrt(0.5))
    assert g["significant"]
    g0 = paired_gain(b, b * np.array([1.02, 0.97, 1.01, 0.99, 1.03, 0.98]), "m", 500, 1, "k", 0.03)
    assert not g0["significant"]
    empty = paired_gain([], [], "m", 10, 1, "k", 0.0)  # nothing held out: no gain, no crash
    assert empty["heldout_runs"] == 0 and not empty["significant"]
    with pytest.raises(ValueError):
        paired_gain([1.0], [1.0, 2.0], "m", 10, 1, "k", 0.0)


def test_missing_variable_is_named(tmp_path):
    ds = make_condition("drag", 30.0, 20.0, runs=2).drop_vars("friction_power_t")
    with pytest.raises(InputDataError, match="friction_power_t"):
        condition_from_dataset(ds, 2, 0.05, 0.5, source="x.nc")


@pytest.mark.parametrize(
    ("effects", "expected"),
    [
        ({}, set()),
        ({"viscous_friction": {"c_v": 0.025}}, {"viscous_friction"}),
        ({"thermal_fade": {"gamma": 0.015}}, {"thermal_fade"}),
        ({"friction_memory": {"tau": 0.8}}, {"friction_memory"}),
        ({"sensor_hum": {"frequency": 50.0, "amplitude": 0.5}}, {"sensor_hum"}),
        ({"disc_runout": {"order": 3, "amplitude": 0.05}}, {"disc_runout"}),
        ({"pad_stiffness_temperature": {"coefficient": 0.008}}, {"pad_stiffness_temperature"}),
        (
            {
                "viscous_friction": {"c_v": 0.025},
                "sensor_hum": {"frequency": 60.0, "amplitude": 1.0},
            },
            {"viscous_friction", "sensor_hum"},
        ),
        (
            {
                "disc_runout": {"order": 2, "amplitude": 0.08},
                "pad_stiffness_temperature": {"coefficient": 0.01},
            },
            {"disc_runout", "pad_stiffness_temperature"},
        ),
    ],
)
def test_synthetic_campaign_names_hidden_cause(tmp_path, effects, expected):
    paths, params = _campaign(tmp_path, effects, seed=11)
    doc, resid, md = diagnose_campaign("synthetic", paths, params, {}, CFG, MODEL)
    assert doc["format"] == FORMAT
    named = {f["cause"] for f in doc["findings"]}
    assert named == expected
    assert set(doc["candidates"]) <= set(VOCABULARY)
    for f in doc["findings"]:
        assert 0 < f["gain"]["relative_reduction"] <= 1
        assert f["gain"]["extended"] < f["gain"]["baseline"]
    import jsonschema

    from brakefiv.io import read_json

    write_json(tmp_path / "diagnosis.json", doc)
    jsonschema.validate(read_json(tmp_path / "diagnosis.json"), OUTPUT_SCHEMA)
    assert "Discrepancy analysis" in md
    assert "mu_v_residual_mean" in resid
    est = {f["cause"]: f["estimate"] for f in doc["findings"]}
    if "sensor_hum" in est:
        assert est["sensor_hum"]["frequency"] == pytest.approx(effects["sensor_hum"]["frequency"], abs=1.5)
    if "disc_runout" in est:
        assert est["disc_runout"]["order"] == effects["disc_runout"]["order"]
        assert est["disc_runout"]["amplitude"] == pytest.approx(effects["disc_runout"]["amplitude"], rel=0.2)
        # the gain is that of paper A's pad model re-simulated with the runout forcing: its
        # torque ripple (quasi-static here, far below the rig's modes) matches the held-out runs
        (f,) = [f for f in doc["findings"] if f["cause"] == "disc_runout"]
        assert "pad model" in f["gain"]["metric"]
        rows = f["gain"]["pad_model"]
        assert {r["condition"] for r in rows} == {"drag_v8", "drag_v30"}
        for r in rows:
            assert r["predicted_power_ripple"] == pytest.approx(est["disc_runout"]["amplitude"], rel=0.02)
            assert r["measured_power_ripple_heldout"] == pytest.approx(
                [effects["disc_runout"]["amplitude"]] * len(r["measured_power_ripple_heldout"]), rel=0.2
            )
        assert f["gain"]["relative_reduction"] > 0.5
        assert f["evidence"]["clamp_force_gain"]["significant"]
    if "pad_stiffness_temperature" in est:
        ratio = 1 + effects["pad_stiffness_temperature"]["coefficient"] * 40.0
        assert est["pad_stiffness_temperature"]["stiffness_ratio"] == pytest.approx(ratio, rel=0.03)
    comb = doc["combined"]
    if len(expected) < 2:
        assert comb is None
    else:
        # every named cause's metric, with the gain of each extension alone and of all together
        assert set(comb["causes"]) == expected
        covered = {c for r in comb["metrics"] for c in r["of"]}
        assert covered == expected
        for r in comb["metrics"]:
            assert set(r["alone"]) == expected
            assert r["together"]["relative_reduction"] >= 0.05
            for c in expected - set(r["of"]):
                assert r["alone"][c]["relative_reduction"] == 0.0  # acts on another observable
        assert f"{sorted(expected)[0]} alone" in md


def test_figures_are_written(tmp_path):
    from brakefiv.figures.diagnosis import draw_all
    from brakefiv.io import write_text

    paths, params = _campaign(tmp_path, {"viscous_friction": {"c_v": 0.025}}, seed=5)
    doc, resid, md = diagnose_campaign("synthetic", paths, params, {}, CFG)
    write_json(tmp_path / "d.json", doc)
    write_netcdf(resid, tmp_path / "r.nc")
    write_text(tmp_path / "d.md", md)
    out = {n: str(tmp_path / f"{n}.png") for n in ("residuals_mu_v", "residuals_vibration", "gains")}
    draw_all(str(tmp_path / "d.json"), str(tmp_path / "r.nc"), out)
    for p in out.values():
        assert open(p, "rb").read(8) == b"\x89PNG\r\n\x1a\n"


def test_baseline_without_identification_is_a_refit(tmp_path):
    paths, _ = _campaign(tmp_path, {"viscous_friction": {"c_v": 0.025}}, seed=7)
    doc, _, _ = diagnose_campaign("synthetic", paths, [], {}, {**CFG, "baseline_from_identify": False})
    assert doc["baseline"]["source"] == "least-squares refit of fit runs"
    assert {f["cause"] for f in doc["findings"]} == {"viscous_friction"}


def test_memory_signature_uses_the_deceleration_rates(tmp_path):
    """Stops at two clamp forces: the memory signature is the shift of each stop's mu-v curve
    with its deceleration rate, whose slope estimates tau; with one force the signature falls
    back to the weaker drag-run offset (docs/diagnosis.md)."""
    paths, params = _campaign(tmp_path, {"friction_memory": {"tau": 0.8}}, seed=11, stop_forces=(500.0,))
    doc, _, _ = diagnose_campaign("synthetic", paths, params, {}, CFG)
    assert doc["candidates"]["friction_memory"]["signature"]["deceleration_rates"] is False
    paths2, params2 = _campaign(tmp_path / "two", {"friction_memory": {"tau": 0.8}}, seed=11)
    doc2, _, _ = diagnose_campaign("synthetic", paths2, params2, {}, CFG)
    (mem,) = [f for f in doc2["findings"] if f["cause"] == "friction_memory"]
    assert mem["estimate"]["tau"] == pytest.approx(0.8, rel=0.15)
    sig = doc2["candidates"]["friction_memory"]["signature"]
    assert sig["deceleration_rates"] is True
    assert sig["z"] >= CFG["signature_z"]
    assert sig["deceleration_rates_m_s2"][1] / sig["deceleration_rates_m_s2"][0] > 2.0
    assert sig["tau_from_slope_s"] == pytest.approx(0.8, rel=0.5)


def _sig(*tests):
    return {
        "tests": [
            {"name": n, "role": r, "z": z, "value": z, "testable": np.isfinite(z), "measures": n}
            for n, r, z in tests
        ]
    }


def test_judge_never_averages_a_contradiction_away():
    """Each test is judged alone: a strong indirect test cannot outvote a contradicting direct one."""
    from brakefiv.diagnose.candidates import judge

    cfg = {"signature_z": 3.0, "contradiction_z": 2.0, "min_response": 0.2}
    # the pattern: within-stop slope z 17.5, drag levels (direct) -0.6 -> not named
    v = judge(_sig(("drag_levels", "direct", -0.6), ("stop_slope", "indirect", 17.5)), cfg)
    assert not v["passed"] and v["verdict"] == "direct test not significant"
    # direct agrees but an indirect test contradicts beyond contradiction_z -> not named
    v = judge(_sig(("drag_levels", "direct", 5.0), ("stop_slope", "indirect", -2.5)), cfg)
    assert not v["passed"] and v["contradicted_by"] == ["stop_slope"]
    v = judge(_sig(("drag_levels", "direct", 5.0), ("stop_slope", "indirect", -1.5)), cfg)
    assert v["passed"]
    # the sign that supports a cause is the sign of its measured response on the programme
    v = judge(_sig(("drag_levels", "direct", -5.0)), cfg, {"drag_levels": -0.4})
    assert v["passed"] and v["direct_z"] == pytest.approx(5.0)
    # a direct test that hardly responds to its cause cannot name it
    v = judge(_sig(("drag_levels", "direct", 5.0)), cfg, {"drag_levels": 0.05})
    assert not v["passed"] and "does not respond" in v["verdict"]
    # no direct test possible (one deceleration rate) -> not named
    v = judge(_sig(("deceleration_shift", "direct", float("nan")), ("drag_offset", "indirect", 9.0)), cfg)
    assert not v["passed"] and v["verdict"] == "direct test not possible with these runs"


def test_registry_names_match_the_rig_catalogue_without_imports():
    """One registry: VOCABULARY is its names, equal to the rig's effect catalogue; neither
    package imports the other (the tie is this test)."""
    import ast

    from brakefiv.diagnose.candidates import Cause
    from brakefiv.diagnose.registry import REGISTRY, names
    from brakefiv.rig.effects import CATALOGUE

    assert VOCABULARY == tuple(REGISTRY)
    assert set(VOCABULARY) == set(CATALOGUE)
    assert set(names("friction")) == {"viscous_friction", "thermal_fade", "friction_memory"}
    for name, cause in REGISTRY.items():
        assert cause.name == name
        assert cause.kind in {"friction", "vibration", "artefact"}
        for method in ("signature", "extend", "gain", "finding"):
            assert getattr(type(cause), method) is not getattr(Cause, method), (name, method)
    src = Path(__file__).resolve().parents[1] / "src" / "brakefiv"
    for pkg, other in (("rig", "brakefiv.diagnose"), ("diagnose", "brakefiv.rig")):
        for f in (src / pkg).glob("*.py"):
            for node in ast.walk(ast.parse(f.read_text())):
                if isinstance(node, ast.ImportFrom) and node.module:
                    assert not node.module.startswith(other), f"{f} imports {node.module}"
                if isinstance(node, ast.Import):
                    assert not any(a.name.startswith(other) for a in node.names), f"{f} imports {other}"


def test_detection_limit_grows_with_run_to_run_scatter(tmp_path):
    """The detection limit comes from the campaign's own scatter: noisier runs, larger limit."""
    limits = []
    for k, noise in enumerate((0.002, 0.008)):
        paths = []
        for temp in (20.0,):
            for mode, speed in (("stop", 70.0), ("drag", 10.0), ("drag", 40.0)):
                ds = make_condition(mode, speed, temp, runs=6, effects={}, seed=11, noise=noise, duration=8.0)
                p = tmp_path / f"{k}_{mode}_{speed:g}.nc"
                write_netcdf(ds, p)
                paths.append(p)
        doc, _, _ = diagnose_campaign("s", paths, [], {}, {**CFG, "baseline_from_identify": False})
        limits.append(doc["detectability"]["thermal_fade"]["limit"])
        assert doc["findings"] == []
        for n in ("viscous_friction", "thermal_fade", "friction_memory"):
            assert n in doc["detectability"]
    assert 0 < limits[0] < limits[1]


def test_vibration_causes_are_judged_against_the_calibrated_baseline(tmp_path):
    """With a calibrated baseline per temperature, the runout extension re-simulates the
    calibrated pad model and the stiffness evidence carries the calibrated modes."""
    from brakefiv.diagnose.document import _spectral_cfg
    from brakefiv.diagnose.registry import VibrationContext, evaluate_vibration
    from brakefiv.diagnose.series import condition_from_dataset, group_by_temperature

    effects = {
        "disc_runout": {"order": 2, "amplitude": 0.08},
        "pad_stiffness_temperature": {"coefficient": 0.01},
    }
    paths, _ = _campaign(tmp_path, effects, seed=11)
    conds = []
    for p in paths:
        with xr.open_dataset(p) as ds:
            ds = ds.load()
        conds.append(
            condition_from_dataset(
                ds, CFG["heldout_every"], CFG["min_sliding_speed"], CFG["min_force_fraction"], str(p)
            )
        )
    by_t = group_by_temperature(conds)
    friction = {t: {"mu_k": 0.42, "mu_s": 0.78, "alpha": 1.1, "beta": 20.0} for t in by_t}
    # calibrated baselines of a stiffer cold pad (identified modes 1000 / 1040 Hz, own damping)
    cal = {
        t: {
            "pad_mass": MODEL["rig"]["pad_mass"],
            "tangential": {
                "frequency": f,
                "stiffness": MODEL["rig"]["pad_mass"] * (2 * np.pi * f) ** 2,
                "structural_damping": 400.0,
            },
            "uncertainty": {"frequency": 0.5},
        }
        for t, f in ((20.0, 1000.0), (-20.0, 1040.0))
    }
    plain = evaluate_vibration(VibrationContext(by_t, _spectral_cfg(CFG), friction, MODEL))
    out = evaluate_vibration(VibrationContext(by_t, _spectral_cfg(CFG), friction, MODEL, calibration=cal))
    assert {f["cause"] for f in out["findings"]} == {"disc_runout", "pad_stiffness_temperature"}
    (run,) = [f for f in out["findings"] if f["cause"] == "disc_runout"]
    rows = run["gain"]["pad_model"]
    assert rows and {r["pad_model"] for r in rows} == {"calibrated"}
    (run0,) = [f for f in plain["findings"] if f["cause"] == "disc_runout"]
    assert {r["pad_model"] for r in run0["gain"]["pad_model"]} == {"published"}
    # the ripple is quasi-static (far below the pad modes): the calibrated pad model predicts
    # the same torque ripple to within 1 %, and the pad's own response at the order differs
    for a, b in zip(rows, run0["gain"]["pad_model"], strict=True):
        assert a["predicted_power_ripple"] == pytest.approx(b["predicted_power_ripple"], rel=0.01)
        assert a["predicted_pad_acceleration_m_s2"] != b["predicted_pad_acceleration_m_s2"]
    sig = out["candidates"]["pad_stiffness_temperature"]["signature"]["calibrated_baseline"]
    assert sig["modes"]["-20"]["frequency_hz"] == 1040.0 and sig["modes"]["20"]["std_hz"] == 0.5
    assert sig["stiffness_ratio"] == pytest.approx((1040.0 / 1000.0) ** 2)
    assert sig["relative_shift"] == pytest.approx(0.04)
    assert "calibrated_baseline" not in plain["candidates"]["pad_stiffness_temperature"]["signature"]
