"""The naming rules of the friction diagnosis on synthetic preprocessed conditions (issue 29).

In-process and small (one temperature, synthetic ``PRE_COND`` datasets of
``tests/diagnose_synthetic.py``): which runs a test can use (the Stribeck region of any law,
self-excited windows), direct evidence outranking a rival that cannot be tested, naming by
elimination, separating tests the campaign lacks, and a baseline of any law of the registry.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml
from diagnose_synthetic import make_condition

from brakefiv.diagnose.document import diagnose_campaign, load_baseline
from brakefiv.diagnose.friction import ExtendedLaw
from brakefiv.diagnose.runs import mark_self_excited, stribeck_region_end
from brakefiv.diagnose.series import condition_from_dataset, group_by_temperature
from brakefiv.errors import InputDataError
from brakefiv.io import write_json, write_netcdf
from brakefiv.laws import LAWS

_TEST_CONFIG = yaml.safe_load((Path(__file__).parent / "config" / "test.yaml").read_text())
#: the test config's diagnose settings; the held-out split is the calibration's key
CFG = {
    **_TEST_CONFIG["diagnose"],
    "heldout_every": _TEST_CONFIG["calibrate"]["heldout_every"],
    "bootstrap": 500,
}
STRIBECK = {"model": "stribeck", "params": {"mu_k": 0.42, "mu_s": 0.78, "alpha": 1.1, "beta": 20.0}}


def _campaign(tmp_path, effects, law=STRIBECK, record=False, drag_speeds=(8.0, 30.0), seed=11):
    """One temperature: 8 stops at two clamp forces, 4 drags of 10 s at each speed."""
    paths = []
    for mode, speed in (("stop", 70.0), *[("drag", v) for v in drag_speeds]):
        ds = make_condition(
            mode,
            speed,
            20.0,
            runs=8 if mode == "stop" else 4,
            effects=effects,
            seed=seed,
            duration=10.0,
            normal_force=(500.0, 1500.0) if mode == "stop" else 500.0,
            record_disc_temperature=record,
        )
        paths.append(tmp_path / f"{mode}_v{speed:g}.nc")
        write_netcdf(ds, paths[-1])
    pj = tmp_path / "params.json"
    write_json(pj, {**law, "temperature": 20.0})
    return paths, [pj]


def _named(doc):
    return {f["cause"]: f for f in doc["findings"]}


def test_stribeck_region_ends_where_the_falling_branch_has_decayed_for_any_law():
    model = ExtendedLaw(LAWS["stribeck"])
    v = np.geomspace(0.05, 20.0, 4000)
    for alpha in (0.6, 1.1, 2.1):
        p = {"mu_k": 0.4, "mu_s": 0.8, "alpha": alpha, "beta": 20.0}
        # eq. (1): exp(-alpha v) has decayed to exp(-k) of its drop k / alpha beyond the peak
        v_peak = v[np.argmax(model.steady_curve(p, v))]
        assert stribeck_region_end(model, p, 0.05, 20.0, 2.0) == pytest.approx(v_peak + 2.0 / alpha, rel=0.06)
    # a law without a falling branch has no Stribeck region
    cv = ExtendedLaw(LAWS["coulomb_viscous"])
    assert stribeck_region_end(cv, {"F_c": 0.4, "F_v": 0.01}, 0.05, 6.0, 2.0) == 0.05
    # a viscous term: the region ends before the curve's minimum, where it rises again
    sv = ExtendedLaw(LAWS["stribeck_viscous"])
    p = {"mu_k": 0.4, "mu_s": 0.8, "alpha": 1.1, "beta": 20.0, "c_v": 0.03}
    v_end = stribeck_region_end(sv, p, 0.05, 6.0, 2.0)
    v = np.geomspace(0.05, 6.0, 400)
    assert v_end < v[np.argmin(sv.steady_curve(p, v))]


def test_self_excited_windows_are_left_out_of_fits_and_tests():
    """A drag whose vibration stands 25 dB above stable sliding is self-excited: its windows
    leave the fitted mask, and the viscous drag-level test says why it cannot use it."""
    conds = []
    for mode, speed in (("stop", 70.0), ("drag", 30.0), ("drag", 50.0)):
        ds = make_condition(mode, speed, 20.0, runs=4, seed=3, duration=4.0)
        if mode == "drag" and speed == 50.0:
            ds["rms_acc_tangential"] = ds["rms_acc_tangential"] * 10 ** (25 / 20)
        conds.append(condition_from_dataset(ds, 2, 0.05, 0.5))
    by_t = group_by_temperature(conds)
    mark_self_excited(by_t, CFG["spectral"])
    stop, d30, d50 = by_t[20.0]
    assert d50.self_excited.all() and not d50.mask.any()
    assert not d30.self_excited.any() and d30.mask.any()
    assert d50.excitation["level_above_stops_db"][0] == pytest.approx(25.0, abs=3.0)
    # the synthetic stops' own low-speed rise (about 11 dB) is forced vibration, not a limit cycle
    assert not stop.self_excited.any()


def test_direct_evidence_outranks_a_rival_that_cannot_be_tested(tmp_path):
    """Strong thermal fade with the disc temperature recorded; the 8 km/h drags lie on the
    falling branch, so viscous friction's direct test cannot run. Viscous friction gains too
    (fade makes the stops' residual rise with speed) but cannot block fade, and no separating
    test asks for the channel the campaign has."""
    paths, params = _campaign(tmp_path, {"thermal_fade": {"gamma": 0.015}}, record=True)
    doc, _, _ = diagnose_campaign("s", paths, params, {}, CFG)
    named = _named(doc)
    assert set(named) == {"thermal_fade"}
    assert named["thermal_fade"]["evidence"]["named_by"] == "direct test"
    assert named["thermal_fade"]["estimate"]["gamma"] == pytest.approx(0.015, rel=0.2)
    visc = doc["candidates"]["viscous_friction"]
    assert visc["gain"]["significant"] and visc["status"] == "open"
    assert not visc["tests"]["direct_testable"]
    texts = [x["separating_test"] for x in doc["lookalikes"] + doc["unresolved"]]
    assert texts and not any("disc_temperature" in t for t in texts)
    assert doc["programme"]["disc_temperature"] is True


def test_viscous_named_by_elimination_with_a_confidence_from_its_tests(tmp_path):
    paths, params = _campaign(tmp_path, {"viscous_friction": {"c_v": 0.025}})
    doc, _, md = diagnose_campaign("s", paths, params, {}, CFG)
    (f,) = doc["findings"]
    ev = f["evidence"]
    assert f["cause"] == "viscous_friction" and ev["named_by"] == "elimination"
    assert ev["verdict"].startswith("by elimination; direct test")
    assert f["estimate"]["c_v"] == pytest.approx(0.025, rel=0.2)
    rivals = ev["elimination"]["rivals"]
    assert {"thermal_fade", "friction_memory", "baseline_shape"} <= set(rivals)
    assert all(r["eliminated"] and r["by"] for r in rivals.values())
    conf = ev["confidence"]
    assert conf["value"] == pytest.approx(1 - max(conf["p_values"].values()))
    assert conf["limited_by"] in conf["p_values"] and conf["value"] > 0.99
    det = doc["detectability"]["viscous_friction"]
    assert np.isnan(det["direct_limit"]) and det["limit"] < 0.025 and det["limit_test"] != "drag_levels"


def test_baseline_of_any_law_of_the_registry(tmp_path):
    """params.json of eq. (1) + viscous: viscous friction is part of the baseline, no discrepancy."""
    law = {"model": "stribeck_viscous", "params": {**STRIBECK["params"], "c_v": 0.02}}
    paths, params = _campaign(tmp_path, {"viscous_friction": {"c_v": 0.025}}, law=law)
    doc, resid, md = diagnose_campaign("s", paths, params, {}, CFG)
    assert doc["findings"] == []
    assert "stribeck_viscous" in doc["candidates"]["viscous_friction"]["in_baseline"]
    assert doc["baseline"]["20"]["law"] == "stribeck_viscous"
    assert doc["baseline"]["20"]["params"]["c_v"] == 0.02
    assert "stribeck_viscous" in md
    # the Armstrong map (force-scale names, a viscous term of its own) diagnoses fade as eq. (1) does
    law = {"model": "armstrong", "params": {"F_c": 0.42, "F_s": 0.75, "v_s": 1.0, "delta": 1.0, "F_v": 0.0}}
    paths, params = _campaign(tmp_path / "a", {"thermal_fade": {"gamma": 0.015}}, law=law, record=True)
    doc, _, _ = diagnose_campaign("s", paths, params, {}, CFG)
    assert set(_named(doc)) == {"thermal_fade"}


def test_baseline_law_must_be_a_friction_coefficient(tmp_path):
    p = tmp_path / "params.json"
    write_json(p, {"model": "coulomb_viscous", "params": {"F_c": 400.0, "F_v": 1.0}, "quantity": "force"})
    with pytest.raises(InputDataError, match="params.json.*quantity 'force'"):
        load_baseline(p)
    write_json(p, {"model": "nonsense", "params": {}})
    with pytest.raises(InputDataError, match="params.json.*'model'"):
        load_baseline(p)
    # the identification stage's description of its velocity is a linear sliding speed
    write_json(p, {**STRIBECK, "velocity": "sliding speed at the friction radius, m/s", "temperature": 5.0})
    temp, law, start, quality = load_baseline(p)
    assert temp == 5.0 and law.velocity == "linear" and start == law and quality is None


def test_a_new_friction_cause_needs_its_own_object_and_a_registry_entry_only(tmp_path, monkeypatch):
    """Issue 32: a friction cause is one self-contained object. A cause defined here (a constant
    offset of the drag runs' friction, with a direct test of its own) joins the fits, the
    tests, the detection limits and the naming through the registry alone."""
    from brakefiv.diagnose import registry
    from brakefiv.diagnose.candidates import FrictionCause, make_test
    from brakefiv.diagnose.friction import Parameter

    class DragOffset(FrictionCause):
        stage = "factor"
        estimate_keys = ("drag_offset",)
        probe = {"drag_offset": 0.02}

        def parameters(self, use_disc_temperature):
            return {"drag_offset": Parameter("drag_offset", -0.5, 0.5, False, "1", (0.0,))}

        def apply(self, s, params, cond, use_disc_temperature):
            return s * (1.0 + params["drag_offset"]) if cond.mode == "drag" else s

        def signature(self, conds, base, cfg):
            r = [
                float(np.nanmean(np.where(c.mask, c.mu - base[t].model.predict(base[t].params, c), np.nan)))
                for t, cs in conds.items()
                for c in cs
                if c.mode == "drag"
            ]
            z = float(np.mean(r) / (np.std(r, ddof=1) / np.sqrt(len(r))))
            return {
                "z": z,
                "testable": True,
                "tests": [make_test("drag_mean", "direct", z, "mean drag residual", float(np.mean(r)))],
                "statistic": {
                    "value": float(np.mean(r)),
                    "se": float(np.mean(r) / z),
                    "units": "1",
                    "parameter": "drag_offset",
                },
            }

    cause = DragOffset("drag_offset", "friction", "drag runs rub at another level", "more drag runs")
    monkeypatch.setitem(registry.FRICTION_REGISTRY, cause.name, cause)
    paths, params = _campaign(tmp_path, {})
    doc, _, _ = diagnose_campaign("s", paths, params, {}, CFG)
    row = doc["candidates"]["drag_offset"]
    assert {"gain", "signature", "tests", "status"} <= set(row)
    assert "drag_mean" in row["tests"]["z_oriented"] and "fitted_prediction" in row["tests"]["z_oriented"]
    assert np.isfinite(doc["detectability"]["drag_offset"]["response_per_unit"])
    assert doc["findings"] == []  # no effect hidden: nothing named
