"""The diagnose rule in the small test build (campaign `test`: the paper's rig, no hidden effect)."""

from __future__ import annotations

import json

import pytest
import xarray as xr
from conftest import run_snakemake

from brakefiv.diagnose import FORMAT, VOCABULARY

pytestmark = pytest.mark.workflow


def _doc(built):
    return json.loads((built / "results" / "test" / "diagnosis" / "diagnosis.json").read_text())


def test_schema_and_no_cause_without_hidden_effect(built):
    doc = _doc(built)
    assert doc["format"] == FORMAT
    assert doc["campaign"] == "test"
    assert isinstance(doc["findings"], list)
    # the paper's rig carries no catalogue effect: nothing may be named
    assert doc["findings"] == []
    assert set(doc["candidates"]) == set(VOCABULARY)
    # issue 19: a detection limit for every cause, nothing unresolved without a hidden effect
    assert set(doc["detectability"]) == set(VOCABULARY)
    assert doc["unresolved"] == []
    # one deceleration rate: memory's direct test has no limit (and says why); the cause's limit
    # comes from its strongest test that can run (here the held-out gain, or none)
    mem = doc["detectability"]["friction_memory"]
    assert mem["direct_limit"] is None and "cannot be run" in mem["reason"]
    assert mem["limit"] is None or mem["limit_test"] in mem["limits"]
    for c in doc["candidates"].values():
        g = c["gain"]
        assert {"metric", "baseline", "extended", "relative_reduction"} <= set(g)


@pytest.mark.parametrize("temp", ["20", "-20"])
def test_vibration_compared_with_calibrated_baseline_leaves_nothing_unexplained(built, temp):
    doc = _doc(built)
    cfg = doc["settings"]
    for key in (temp,):
        b = doc["baseline"][key]
        # the comparison is carried with its size, against the calibrated stop simulation
        assert b["vibration_rms"]["baseline_model"] == "calibrated"
        assert b["vibration_rms"]["bins_compared"] > 10
        assert abs(b["vibration_rms"]["mean_level_difference_db"]) <= cfg["unexplained_db"]
        dom = b["dominant_frequency"]
        if "predicted_peaks" in dom:
            # a calibrated baseline predicts its dominant peaks with their probabilities: the
            # measured dominant frequency is explained by a plausible predicted peak within
            # unexplained_frequency, or the baseline has the measured peak within the level
            # criterion (two peaks of nearly equal height), with the sizes carried
            assert (
                dom["predicted_peak"] is not None
                or dom["baseline_level_at_measured_db"] >= -cfg["unexplained_db"]
            ), dom
        elif abs(dom["relative_difference"]) > cfg["unexplained_frequency"]:
            # two nearly equal measured peaks (tangential mode, normal-mode imprint): the dominant
            # frequency is ambiguous over runs and the baseline has the measured peak within the
            # level criterion (the documented rule of compare_vibration), with the sizes carried
            assert dom["ambiguous"] or dom["baseline_level_at_measured_db"] >= -cfg["unexplained_db"], dom
            assert abs(dom["baseline_level_at_measured_db"]) <= cfg["unexplained_db"], dom
    # the test campaign has no hidden effect: no unexplained vibration residual
    assert [
        u
        for u in doc["unexplained"]
        if "pad tangential" in u["quantity"] and f"{float(u.get('ambient_temperature', temp)):g}" == temp
    ] == []


def test_outputs_and_figures(built):
    d = built / "results" / "test" / "diagnosis"
    for name in ("residuals_mu_v", "residuals_vibration", "gains"):
        assert (d / f"{name}.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    md = (d / "diagnosis.md").read_text()
    assert "Discrepancy analysis" in md and "Candidate causes" in md
    with xr.open_dataset(d / "residuals.nc") as ds:
        assert ds["mu_v_residual_mean"].dims == ("ambient_temperature", "sliding_speed")
        assert ds["sliding_speed"].attrs["units"] == "m s-1"
        assert set(ds["ambient_temperature"].values.tolist()) == {20.0, -20.0}


def test_inputs_are_only_preprocessed_data_and_baseline_outputs(built):
    proc = run_snakemake(built, "--detailed-summary", "results/test/diagnosis/diagnosis.json")
    rows = [
        line.split("\t") for line in proc.stdout.splitlines() if line.startswith("results/test/diagnosis/")
    ]
    assert rows
    inputs = [p for r in rows for p in r[4].split(",") if p]
    data = [p for p in inputs if p.startswith("results/")]
    assert data
    for p in data:
        assert "/truth/" not in p and "/rig/" not in p, p
        assert "/preprocessed/" in p or "/identify/" in p or "/simulate/" in p or "/diagnosis/" in p, p
