"""Calibrated vibration baseline in the workflow (issue 13): Fig. 11 on the test build beats
the zero predictor, and a null campaign with non-default geometry, pad modes and sample rate
leaves no unexplained vibration residual."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml
from conftest import TEST_CONFIG, background, prebuilt, run_snakemake

pytestmark = pytest.mark.workflow

CFG = yaml.safe_load(TEST_CONFIG.read_text())

# both temperatures: at -20 degC the adopted law (beta = 22.3361 s/m) takes the pad mode to the edge of
# self-excitation at 2-3 km/h, which the calibration must carry into the model without a limit cycle
TEMPS = [pytest.param(20.0, id="20"), pytest.param(-20.0, id="-20")]

# a null campaign (no hidden effect) on a rig unlike the default one: geometry, clamp force,
# start speed, pad modes and sample rate all differ from the defaults
NULL = {
    "source": "synthetic",
    "seed": 777,
    "sample_rate": 8000,
    "temperatures": [{"ambient": 5, "friction": {"mu_s": 0.75, "mu_k": 0.42, "alpha": 1.5, "beta": 8.0}}],
    "stops": {"runs": 4, "speed": 50, "normal_force": 700},
    "drags": {"runs": 2, "speeds": [20], "duration": 1.0, "normal_force": 700},
    "rig": {
        "friction_radius": 0.15,
        "wheel_radius": 0.40,
        "inertia": 15.0,
        "pad_tangential": {"frequency": 1250.0, "damping_ratio": 0.04},
        "pad_normal": {"frequency": 1900.0, "damping_ratio": 0.03},
    },
}


def _stops(built: Path, campaign: str) -> dict[float, xr.Dataset]:
    out = {}
    for p in sorted((built / "results" / campaign / "simulate").glob("T*/stop.nc")):
        with xr.open_dataset(p) as ds:
            out[float(ds.attrs["ambient_temperature"])] = ds.load()
    return out


@pytest.mark.parametrize("temp", TEMPS)
def test_fig11_calibrated_model_beats_zero_and_constant_predictors(built, temp):
    stops = _stops(built, "test")
    assert set(stops) == {20.0, -20.0}
    margin = CFG["simulate"]["claims"]["zero_margin"]
    for ds in (stops[temp],):
        a = ds.attrs
        assert a["prediction"] == "calibrated"
        # the published model is silent: it scores what the zero predictor scores
        assert a["nrmse_range_percent_published_all"] == pytest.approx(
            a["nrmse_range_percent_zero_all"], rel=0.02
        )
        assert a["nrmse_range_percent"] < margin * a["nrmse_range_percent_zero_all"], temp
        assert a["nrmse_range_percent_calibrated_heldout"] < margin * a["nrmse_range_percent_zero_heldout"], (
            temp
        )
        assert a["nrmse_range_percent"] < a["nrmse_range_percent_constant_all"], temp
        assert ds["rms_acc_tangential_sim_runs"].sizes["sim_run"] == CFG["simulate"]["calibration"]["stops"]
        assert ds["rms_acc_tangential_sim"].attrs["units"] == "m s-2"


@pytest.mark.parametrize("temp", TEMPS)
def test_calibrated_drags_predict_the_measured_drags(built, temp):
    # the calibration sees the stop condition only: every drag is a prediction at constant speed
    with xr.open_dataset(built / "results" / "test" / "simulate" / f"T{temp:g}" / "drags.nc") as ds:
        ds = ds.load()
    assert list(ds["drag_speed"].values) == sorted(CFG["campaigns"]["test"]["drags"]["speeds"])
    assert ds.sizes["sim_run"] == CFG["simulate"]["calibration"]["drags"]
    assert ds["rms_acc_tangential_sim_runs"].attrs["units"] == "m s-2"
    sim = ds["rms_acc_tangential_sim_runs"].values
    assert np.all(np.isfinite(sim)) and np.all(sim > 1.0)  # a forced response, not residue (m s-2)
    lev = ds["level_difference_db"].values
    assert np.all(np.abs(lev) <= 3.0), lev
    rel = np.abs(ds["dominant_frequency_exp"].values / ds["dominant_frequency_sim"].values - 1.0)
    assert np.all(rel <= 0.05), rel
    doc = json.loads((built / "results" / "test" / "diagnosis" / "diagnosis.json").read_text())
    dv = doc["baseline"][f"{temp:g}"]["drag_vibration"]
    assert set(dv) == {f"{v:g}" for v in CFG["campaigns"]["test"]["drags"]["speeds"]}
    assert [u for u in doc["unexplained"] if "drags" in u["quantity"]] == []


@pytest.mark.parametrize("temp", TEMPS)
def test_diagnosis_has_the_calibration_chain(built, temp):
    doc = json.loads((built / "results" / "test" / "diagnosis" / "diagnosis.json").read_text())
    cal = doc["calibration"]
    assert cal["chain"] == ["baseline", "wrong", "causes", "extension", "gain"]
    for key in (f"{temp:g}",):
        c = cal[key]
        assert c["calibrated"] is True
        assert c["wrong"]["silence"]["level_difference_db"] > 20.0  # the published model is silent
        assert set(c["causes"]) == {"uncalibrated_modes", "missing_excitation"}
        g = c["gain"]
        assert g["calibrated"] < g["published"] and g["relative_reduction"] > 0.5
        assert abs(g["level_difference_db"]["calibrated"]) < abs(g["level_difference_db"]["published"])
    # the test campaign has no hidden effect: nothing unexplained about the vibration
    vib = [
        u
        for u in doc["unexplained"]
        if "pad tangential" in u["quantity"] and float(u.get("ambient_temperature", temp)) == temp
    ]
    assert vib == [], vib


@pytest.fixture(scope="module")
def null_build(tmp_path_factory):
    return prebuilt("null_build", tmp_path_factory)


@background("null_build", nice=5)
def _build_null(work: Path) -> Path:
    cfg = yaml.safe_load(TEST_CONFIG.read_text())
    cfg["campaigns"] = {"nullgeo": NULL}
    cfg["report"]["scorecard_campaign"] = "nullgeo"
    path = work / "config.yaml"
    path.write_text(yaml.safe_dump(cfg, sort_keys=False))
    run_snakemake(
        work,
        "results/nullgeo/diagnosis/diagnosis.json",
        "results/nullgeo/identify/T5/vibration.json",
        config=path,
        cores=1,
    )
    return work


def test_null_campaign_with_other_rig_has_no_unexplained_vibration(null_build):
    r = null_build / "results" / "nullgeo"
    cal = json.loads((r / "identify" / "T5" / "vibration.json").read_text())
    # the identified modes are the rig's (truth known to the test only, never to the analysis)
    assert cal["tangential"]["frequency"] == pytest.approx(1250.0, rel=0.03)
    assert cal["tangential"]["normal_frequency"] == pytest.approx(1900.0, rel=0.03)
    # damping: profiled against the stop's PSD as the mixture of the speeds' spectra and its
    # RMS against speed (the friction feedback removed through the identified slope); the
    # forcing shape's slope trades off against the mode's width (measured: 0.051, +28 %)
    assert cal["tangential"]["structural_damping_ratio"] == pytest.approx(0.04, rel=0.3)
    assert cal["geometry"]["sampling_rate"] == 8000.0 and cal["geometry"]["friction_radius"] == 0.15
    doc = json.loads((r / "diagnosis" / "diagnosis.json").read_text())
    base = doc["baseline"]["5"]
    assert abs(base["vibration_rms"]["mean_level_difference_db"]) <= 3.0
    assert abs(base["dominant_frequency"]["relative_difference"]) <= 0.05
    assert [u for u in doc["unexplained"] if "pad tangential" in u["quantity"]] == []
    # the drags (20 km/h, never seen by the calibration) are predicted within the criterion too
    drag = base["drag_vibration"]["20"]
    assert abs(drag["level_difference_db"]) <= 3.0, drag
    assert abs(drag["dominant_frequency"]["relative_difference"]) <= 0.05, drag
    chain = doc["calibration"]["5"]
    assert chain["gain"]["calibrated"] < chain["gain"]["published"]
    assert abs(chain["wrong"]["frequency"]["relative_difference"]) > 0.05  # config mode 950 Hz is wrong here
