"""Calibrated vibration baseline in the workflow: Fig. 11 scored out of sample on the test build
(validation.json), and a null campaign of the second generator whose drags sit on both sides
of the stability boundary: nothing is "unexplained", and every drag is predicted within its
interval, the self-excited one as such."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml
from conftest import TEST_CONFIG, background, prebuilt, run_snakemake

sys.path.insert(0, str(Path(__file__).resolve().parent))
import second_rig  # noqa: E402

pytestmark = pytest.mark.workflow

CFG = yaml.safe_load(TEST_CONFIG.read_text())
TEMPS = [pytest.param(20.0, id="20"), pytest.param(-20.0, id="-20")]

# the second generator (tests/second_rig.py: its own friction law, rig dynamics and noise) with
# its pad mode held by the friction contact: at 15 degC the rational law's slope makes the mode
# self-excite between about 4 and 11 km/h (true effective damping -0.007 at 6 km/h, +0.003 at
# 12 km/h, +0.028 at 40 km/h), at -30 degC nowhere; the excitation is band-limited (100-2000 Hz),
# not a family of the calibration; no hidden effect. Truth (for this test only): pad mode
# 410 Hz, damping ratio 0.03, mass 1 kg (the experimenter's, given to the model in config).
FB_RIG = {
    "sample_rate": 8000,
    "dt_int": 0.001,
    "friction_radius": 0.15,
    "wheel_radius": 0.40,
    "pads": 2,
    "inertia": 15.0,
    "actuator_tau": 0.05,
    "preload": 5.0,
    "lead": 0.3,
    "modes": [[410.0, 0.03], [1150.0, 0.03]],
    "heat_capacity": 2500.0,
    "cooling": 8.0,
    "scatter": 0.03,
    "wander": 0.003,
    "record_disc_temperature": False,
    "feedback": {"mass": 1.0, "forcing": 4.0, "gain": 1.0, "substeps": 16, "second": 2.0e-4},
    "excitation": {"kind": "band", "low": 100.0, "high": 2000.0},
}
FB_TEMPS = [
    {"ambient": 15.0, "mu_0": 0.75, "mu_d": 0.40, "v_s": 1.2, "v_e": 0.01},
    {"ambient": -30.0, "mu_0": 0.62, "mu_d": 0.42, "v_s": 1.5, "v_e": 0.02},
]
FB_PROGRAMME = {
    "stops": {"runs": 4, "speed": 60, "normal_force": 1000},
    "drags": {"runs": 2, "speeds": [6, 12, 40], "duration": 2.0, "normal_force": 1000},
}


def _stops(built: Path, campaign: str) -> dict[float, xr.Dataset]:
    out = {}
    for p in sorted((built / "results" / campaign / "simulate").glob("T*/stop.nc")):
        with xr.open_dataset(p) as ds:
            out[float(ds.attrs["ambient_temperature"])] = ds.load()
    return out


@pytest.mark.parametrize("temp", TEMPS)
def test_fig11_is_scored_out_of_sample_against_every_null(built, temp):
    v = json.loads((built / "results" / "test" / "calibrate" / f"T{temp:g}" / "validation.json").read_text())
    assert v["schema"] == "brakefiv-validation/1" and v["source"] == "synthetic"
    assert v["friction"]["fitted_on"] == "training runs only" and v["calibration"]["status"] == "ok"
    train = json.loads(
        (built / "results" / "test" / "calibrate" / f"T{temp:g}" / "params_train.json").read_text()
    )
    assert train["training_runs"] == v["training_runs"] and not set(train["training_runs"]) & set(
        v["heldout_runs"]
    )
    crit = {c["id"]: c for c in v["criteria"]}
    head = crit["stop_rms_nrmse_range"]
    nulls = {n["name"]: n["value"] for n in head["nulls"]}
    assert set(nulls) == {"zero", "constant_mean", "training_mean_curve", "exponential_3p"}
    # the calibrated model beats the silent and the constant predictors on the held-out runs
    assert head["value"] < 0.5 * nulls["zero"] and head["value"] < nulls["constant_mean"], (head, nulls)
    assert "stop_rms_nrmse_mean" in crit and "stop_dominant_frequency" in crit
    assert any(k.startswith("stop_psd_band_") for k in crit)
    drags = [c for k, c in crit.items() if k.startswith("drag_level_v")]
    assert len(drags) == len(CFG["campaigns"]["test"]["drags"]["speeds"])
    for c in drags:
        assert c["exchangeable"] is False and c["p_self_excited"] is not None
        lo, hi = c["interval"]
        assert lo <= c["measured"] <= hi or c["value"] <= CFG["diagnose"]["unexplained_db"], c
    ds = _stops(built, "test")[temp]
    assert ds.attrs["prediction"] == "calibrated"
    # the published model is silent: it scores what the zero predictor scores
    assert ds.attrs["nrmse_range_percent_published_all"] == pytest.approx(
        ds.attrs["nrmse_range_percent_zero_all"], rel=0.02
    )
    lo, hi = ds["rms_acc_tangential_pred_lower"].values, ds["rms_acc_tangential_pred_upper"].values
    ok = np.isfinite(lo) & np.isfinite(hi)
    assert ok.sum() > 10 and np.all(lo[ok] <= hi[ok])
    assert ds["rms_acc_tangential_sim_runs"].sizes["sim_run"] == CFG["calibrate"]["stops"]


@pytest.mark.parametrize("temp", TEMPS)
def test_diagnosis_has_the_calibration_chain_and_nothing_unexplained(built, temp):
    doc = json.loads((built / "results" / "test" / "diagnosis" / "diagnosis.json").read_text())
    c = doc["calibration"][f"{temp:g}"]
    assert c["calibrated"] is True
    assert c["wrong"]["silence"]["level_difference_db"] > 20.0  # the published model is silent
    assert set(c["causes"]) == {"uncalibrated_modes", "missing_excitation"}
    g = c["gain"]
    assert g["calibrated"] < g["published"] and g["relative_reduction"] > 0.5
    vib = [
        u
        for u in doc["unexplained"]
        if "pad tangential" in u["quantity"] and float(u.get("ambient_temperature", temp)) == temp
    ]
    assert vib == [], vib


@pytest.fixture(scope="module")
def fb_build(tmp_path_factory):
    return prebuilt("fb_build", tmp_path_factory)


@background("fb_build", nice=5)
def _build_fb(work: Path) -> Path:
    truth = second_rig.write_campaign(work / "rigdata", FB_RIG, FB_TEMPS, FB_PROGRAMME, {}, 20261222)
    (work / "truth.json").write_text(json.dumps(truth))  # kept apart from the files
    cfg = yaml.safe_load(TEST_CONFIG.read_text())
    cfg["campaigns"] = {"fbnull": {"source": "files", "path": str(work / "rigdata")}}
    cfg["report"]["scorecard_campaign"] = "fbnull"
    cfg["simulate"]["rig"]["pad_mass"] = FB_RIG["feedback"]["mass"]  # the rig's, known to its user
    path = work / "config.yaml"
    path.write_text(yaml.safe_dump(cfg, sort_keys=False))
    run_snakemake(
        work,
        "results/fbnull/diagnosis/diagnosis.json",
        "results/fbnull/calibrate/T15/validation.json",
        "results/fbnull/calibrate/T-30/validation.json",
        config=path,
        cores=1,
    )
    return work


def test_null_campaign_near_the_stability_boundary_has_nothing_unexplained(fb_build):
    r = fb_build / "results" / "fbnull"
    for t in ("15", "-30"):
        cal = json.loads((r / "calibrate" / f"T{t}" / "vibration.json").read_text())
        assert cal["status"] == "ok", cal["reasons"]
        # the mode within 2 %, or within one bin of the campaign's Welch grid where that is coarser
        # (8 kHz records: 9.77 Hz, 2.4 % of 410 Hz; two training runs cannot place a peak inside a bin)
        with xr.open_dataset(r / "preprocessed" / f"T{t}" / "stop_v60.nc") as ds:
            df = float(np.diff(ds["frequency"].values[:2])[0])
        assert cal["tangential"]["frequency"] == pytest.approx(410.0, abs=max(0.02 * 410.0, df))
        assert cal["tangential"]["structural_damping_ratio"] == pytest.approx(0.03, rel=0.3)
    doc = json.loads((r / "diagnosis" / "diagnosis.json").read_text())
    vib = [u for u in doc["unexplained"] if "pad tangential" in u["quantity"]]
    assert vib == [], vib
    v15 = {
        c["id"]: c for c in json.loads((r / "calibrate" / "T15" / "validation.json").read_text())["criteria"]
    }
    v30 = {
        c["id"]: c for c in json.loads((r / "calibrate" / "T-30" / "validation.json").read_text())["criteria"]
    }
    # 6 km/h at 15 degC self-excites (a limit cycle far above the quiet drags) and is predicted so
    six = v15["drag_level_v6"]
    assert six["measured"] > v15["drag_level_v40"]["measured"] + 15.0
    assert six["p_self_excited"] >= 0.5 and "self-excited" in six["predicted"]
    assert six["interval"][0] <= six["measured"] <= six["interval"][1], six
    # every drag, on either side of the boundary, inside its branch's predictive interval
    for c in [*v15.values(), *v30.values()]:
        if c["id"].startswith("drag_level_v"):
            assert c["interval"][0] <= c["measured"] <= c["interval"][1], c
    # the stable side: quiet at -30 degC, and at 15 degC the mode's stability less certain at
    # 12 km/h (true effective damping +0.003) than at 40 km/h
    assert all(v30[f"drag_level_v{s}"]["p_self_excited"] < 0.5 for s in (6, 12, 40))
    assert v15["drag_level_v12"]["p_self_excited"] >= v15["drag_level_v40"]["p_self_excited"]
    assert v15["drag_level_v40"]["p_self_excited"] < 0.05
