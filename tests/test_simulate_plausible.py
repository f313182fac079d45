"""Plausible parameter space of paper A sec. 4.2 and the claims engine (records + predicates)."""

from __future__ import annotations

import copy
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import xarray as xr
import yaml

from brakefiv.errors import ConfigError, InputDataError
from brakefiv.simulate import claims as C
from brakefiv.simulate import plausible as P
from brakefiv.simulate import stability
from brakefiv.simulate.model import Friction

REPO = Path(__file__).resolve().parents[1]
SIM = yaml.safe_load((REPO / "tests" / "config" / "test.yaml").read_text())["simulate"]
TABLE1 = pd.read_csv(REPO / "resources" / "paperA_table1.csv")


def _cfg(**plausible) -> dict:
    cfg = copy.deepcopy(SIM)
    cfg["plausible"].update(plausible)
    return cfg


# ----------------------------------------------------------------- sampling and readings
def test_samples_in_range_reproducible_and_seeded():
    pc = SIM["plausible"]
    a = P.sample_parameters(pc["ranges"], 64, pc["seed"])
    b = P.sample_parameters(pc["ranges"], 64, pc["seed"])
    c = P.sample_parameters(pc["ranges"], 64, pc["seed"] + 1)
    for p in P.PARAMETERS:
        r = pc["ranges"][p]
        assert a[p].shape == (64,)
        assert np.all((a[p] >= r["low"]) & (a[p] <= r["high"])), p
        assert np.array_equal(a[p], b[p]), p  # bit-identical
        assert not np.array_equal(a[p], c[p]), p
    # log scale: uniform in the logarithm (median near the geometric mean)
    lo, hi = pc["ranges"]["pad_stiffness"]["low"], pc["ranges"]["pad_stiffness"]["high"]
    med = np.median(P.sample_parameters(pc["ranges"], 1024, 1)["pad_stiffness"])
    assert med == pytest.approx(np.sqrt(lo * hi), rel=0.1)


def test_bad_ranges_and_readings_are_named():
    pc = copy.deepcopy(SIM["plausible"])
    pc["ranges"]["pad_mass"] = {"low": 5.0, "high": 5.0, "scale": "linear"}
    with pytest.raises(ConfigError, match="pad_mass"):
        P.sample_parameters(pc["ranges"], 8, 1)
    del pc["ranges"]["k_mu"]
    with pytest.raises(ConfigError, match="k_mu"):
        P.sample_parameters(pc["ranges"], 8, 1)
    with pytest.raises(ConfigError, match="unknown reading"):
        P.reading_by_name(SIM["plausible"], "primary-nowhere-adhesion")
    with pytest.raises(InputDataError, match="beta"):
        P.table1_laws(TABLE1[TABLE1["reading"] == "primary"], "split_15.62_2.3361", "t1.csv")


def test_table1_beta_split_and_velocity_factor():
    prim = P.table1_laws(TABLE1, "primary")
    alt = P.table1_laws(TABLE1, "split_15.62_2.3361")
    assert (prim[-20.0]["beta"], alt[-20.0]["beta"]) == (22.3361, 2.3361)
    assert (prim[20.0]["beta"], alt[20.0]["beta"]) == (15.6, 15.62)
    assert prim[-20.0]["mu_k"] == alt[-20.0]["mu_k"]
    rd = P.Reading("primary", "vehicle_kmh", "vehicle", "km/h", "adhesion")
    c = rd.factor(np.array([0.46]), np.array([0.23]))
    assert c[0] == pytest.approx(7.2)
    law = P.scaled_law(prim[20.0], float(c[0]))
    v = np.linspace(0.1, 5.0, 7)
    assert np.allclose(law.mu(v), prim[20.0].mu(7.2 * v), rtol=0, atol=1e-15)


@pytest.mark.parametrize("branch", ["adhesion", "sliding"])
def test_batched_growth_matches_the_stability_module(branch):
    pc = SIM["plausible"]
    prm = P.sample_parameters(pc["ranges"], 32, pc["seed"])
    law = P.table1_laws(TABLE1, "primary")[20.0]
    c = np.full(32, 1.7)
    op = P.batched_growth(prm, law, c, 8.0, 3, branch)
    checked = 0
    for i in np.flatnonzero(op["valid"]):
        model = P.model_of(prm, int(i), 3, branch)
        f = P.scaled_law(law, 1.7)
        ref = stability.operating_point(model, f, 8.0)
        assert op["s0"][i] == pytest.approx(ref["s0"], rel=1e-9, abs=1e-15)
        assert op["slope"][i] == pytest.approx(ref["slope"], rel=1e-9, abs=1e-15)
        assert op["growth"][i] == pytest.approx(stability.growth_rate(model, f, 8.0), rel=1e-9, abs=1e-9)
        checked += 1
    assert checked >= 5


# ----------------------------------------------------------------- known answers
def _stable_box() -> dict:
    """Heavy pad and torsional damping, adhesion branch: steady sliding stable in the whole box.

    c1 >= 2e4 N s/m against F_b |mu'| <= 2e4 x 0.2; c2 >= 5e3 against n F_b r^2 |mu'| <= 6 x 2e4 x
    0.068 x 0.2; the adhesion regime damps the wheelset.
    """
    cfg = _cfg(samples=32)
    cfg["plausible"]["ranges"]["pad_damping"] = {"low": 2.0e4, "high": 3.0e4, "scale": "linear"}
    cfg["plausible"]["ranges"]["torsional_damping"] = {"low": 5.0e3, "high": 8.0e3, "scale": "linear"}
    return cfg


def test_stable_box_engine_reports_no_sustained_vibration():
    cfg = _stable_box()
    dss = [P.evaluate_reading(TABLE1, cfg, r.name) for r in P.readings(cfg["plausible"])]
    for ds in dss:
        ok = ds["valid"].values.astype(bool)
        assert ok.any()
        assert np.all(ds["growth_rate"].values[ok] < 0)
        assert int(ds["simulated"].sum()) == 0 and int(ds["sustained"].sum()) == 0
    df = P.claim_fractions(dss, cfg)
    pooled = df[df["reading"] == "all"]
    vib = pooled[~pooled["id"].str.startswith("A5-1")]
    assert (vib["holds"] == 0).all()
    assert (vib["verdict"] == "not supported by the paper's own model").all()
    assert (vib["no_vibration"] == 1.0).all()
    assert vib["argument"].str.contains("no sustained vibration").all()


def test_unstable_sets_vibrate_and_fractions_are_bit_identical():
    cfg = _cfg(samples=16)
    name = P.readings(cfg["plausible"])[0].name
    a = P.evaluate_reading(TABLE1, cfg, name)
    b = P.evaluate_reading(TABLE1, cfg, name)
    for v in a.data_vars:
        assert np.array_equal(a[v].values, b[v].values), v
    sim = a["simulated"].values.astype(bool)
    sus = a["sustained"].values.astype(bool)
    assert sim.any(), "the test box should contain linearly unstable sets at 8 km/h"
    assert np.all(a["growth_rate"].values[sim] > 0)
    assert not np.any(sus & ~sim)
    assert np.all(a["rms_pad"].values[sus] >= cfg["claims"]["rms_floor"]["pad"])
    assert np.all(a["rms_pad"].values[~sus] == 0.0)
    lock = a["wheel_lock"].values.astype(bool)
    assert not np.any(lock & sus) and not np.any(lock & a["valid"].values.astype(bool))
    fa = P.claim_fractions([a], cfg)
    fb = P.claim_fractions([b], cfg)
    pd.testing.assert_frame_equal(fa, fb)
    assert P.best_set([a], cfg) == P.best_set([b], cfg)


def test_wilson_interval():
    lo, hi = P.wilson(0, 24, 0.95)
    z = 1.959963984540054
    assert lo == 0.0 and hi == pytest.approx(z * z / (24 + z * z), rel=1e-9)
    lo, hi = P.wilson(12, 24, 0.95)
    assert lo < 0.5 < hi and lo == pytest.approx(1 - hi)
    vc = {"supported": 0.9, "not_supported": 0.01}
    assert P.verdict(0.95, 1.0, 0.98, 49, vc) == "supported"
    assert P.verdict(0.0, 0.2, 0.0, 0, vc) == "not supported by the paper's own model"
    assert P.verdict(0.3, 0.5, 0.4, 8, vc) == "depends on the parameters (40.0 %)"


# ----------------------------------------------------------------- the claims engine on records
def _run(rms: float, stick: float = 0.0, amp: float = 0.0, growth: float = -1.0) -> xr.Dataset:
    ds = xr.Dataset()
    ds.attrs.update(
        rms_pad=rms,
        rms_disc=rms / 10,
        rms_wheel=rms / 100,
        stick_fraction=stick,
        slide_amplitude=amp,
        growth_rate=growth,
    )
    return ds


def _ctx(runs: dict) -> C.RunContext:
    laws = {
        20.0: Friction.of("stribeck", {"mu_s": 0.9, "mu_k": 0.40, "alpha": 1.0, "beta": 15.0}),
        -20.0: Friction.of("stribeck", {"mu_s": 0.84, "mu_k": 0.42, "alpha": 2.1, "beta": 2.3}),
    }
    return C.RunContext(runs, {}, None, laws, SIM)


def test_residue_is_no_sustained_vibration_and_never_a_claim():
    # 30 km/h: residue at both temperatures, the cold one "larger"; 8 km/h: cold sustained only
    runs = {
        (20.0, 30.0): _run(1e-12),
        (-20.0, 30.0): _run(3e-9),
        (20.0, 8.0): _run(1e-11),
        (-20.0, 8.0): _run(400.0, 0.05, 0.7, growth=10.0),
    }
    df = C.evaluate(C.CLAIMS, _ctx(runs)).set_index("id")
    assert df.loc["A4.2-4", "holds"] == "no"
    assert "no sustained vibration at 30 km/h, 20, -20 degC" in df.loc["A4.2-4", "vibration"]
    assert df.loc["A4.2-9", "holds"] == "yes"
    assert "no sustained vibration at 8 km/h, 20 degC" in df.loc["A4.2-9", "vibration"]
    assert df.loc["A4.2-7@20", "holds"] == "no" and df.loc["A4.2-7@-20", "holds"] == "yes"
    # A5-1: at 20 degC both speeds silent -> no (a ratio of residues is no evidence) ...
    assert df.loc["A5-1@20", "holds"] == "no"
    # ... at -20 degC vibration at 8 and none at 30 km/h -> holds
    assert df.loc["A5-1@-20", "holds"] == "yes"
    assert df.loc["A5-2-alpha", "holds"] == "yes" and df.loc["A5-2-mu_s", "holds"] == "yes"
    assert list(df.reset_index().columns) == C.COLUMNS + ["vibration"]


def test_a_new_claim_is_one_record():
    runs = {
        (20.0, 30.0): _run(50.0, growth=1.0),
        (-20.0, 30.0): _run(20.0, growth=1.0),
        (20.0, 8.0): _run(1e-11),
        (-20.0, 8.0): _run(1e-11),
    }
    new = C.Claim(
        "X-1",
        "test",
        "Pad vibration at {hi:g} km/h is weaker at low temperature",
        "rms_pad@hi",
        "cold_lt_warm",
    )
    df = C.evaluate([new], _ctx(runs))
    assert len(df) == 1
    r = df.iloc[0]
    assert (r["id"], r["holds"], r["criterion"], r["value_warm"], r["value_cold"]) == (
        "X-1",
        "yes",
        "cold < warm",
        50.0,
        20.0,
    )
    assert r["claim"] == "Pad vibration at 30 km/h is weaker at low temperature"


def test_space_context_uses_the_same_records():
    cfg = _cfg(samples=16)
    ds = P.evaluate_reading(TABLE1, cfg, P.readings(cfg["plausible"])[0].name)
    h = P.claim_holds(ds, cfg)
    ids = {c.id for c in P.space_claims()}
    assert {"A4.2-4", "A4.2-9", "A5-1"} <= ids and "A4.2-1" not in ids
    pad = ds["rms_pad"]
    expect = (pad.sel(temperature=-20.0, speed=8.0) > pad.sel(temperature=20.0, speed=8.0)).values
    assert np.array_equal(h["A4.2-9"], expect)


def test_wheel_lock_is_detected_after_the_discard():
    t = np.linspace(0.0, 1.0, 11)
    y = np.zeros((11, 6))
    y[:, 5] = 5.0  # omega0
    y[:, 4] = np.where(t > 0.8, -5.0, -1.0)  # the wheelset stops at t = 0.9 s
    assert P.wheel_locked({"t": t, "y": y}, 0.5)
    y[:, 4] = np.where(t < 0.3, -6.0, -1.0)  # stopped only during the discarded start
    assert not P.wheel_locked({"t": t, "y": y}, 0.5)
    y[:, 4] = -4.99  # creeping at 0.2 % of the steady speed: a skid, though never at 0
    assert P.wheel_locked({"t": t, "y": y}, 0.5, 0.5)
    y[:, 4] = -2.0  # mean wheel speed 60 % of steady: not a skid at 0.5, a skid at 0.7
    assert not P.wheel_locked({"t": t, "y": y}, 0.5, 0.5) and P.wheel_locked({"t": t, "y": y}, 0.5, 0.7)
