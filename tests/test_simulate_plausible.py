"""Plausible parameter space of paper A sec. 4.2 and the claims engine (records + predicates)."""

from __future__ import annotations

import copy
import dataclasses
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import xarray as xr
import yaml

from brakefiv import laws
from brakefiv.errors import ConfigError, InputDataError
from brakefiv.simulate import batch as B
from brakefiv.simulate import claims as C
from brakefiv.simulate import plausible as P
from brakefiv.simulate import runs, stability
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
    assert (prim[-20.0].beta, alt[-20.0].beta) == (22.3361, 2.3361)
    assert (prim[20.0].beta, alt[20.0].beta) == (15.6, 15.62)
    assert prim[-20.0].mu_k == alt[-20.0].mu_k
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
        # every set with steady braking is integrated from both starts, and both decay early
        assert np.array_equal(ds["simulated"].values.astype(bool), ok)
        assert int(ds["sustained"].sum()) == 0 and int(ds["bistable"].sum()) == 0
        for s in P.STARTS:
            assert np.all(ds[f"stop_{s}"].values[ok] == 2), s  # decayed
            assert np.all(ds[f"run_time_{s}"].values[ok] < cfg["plausible"]["run"]["duration"]), s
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
        assert np.array_equal(a[v].values, b[v].values, equal_nan=a[v].dtype.kind == "f"), v
    ok = a["valid"].values.astype(bool)
    sus = a["sustained"].values.astype(bool)
    sp, ss = (a[f"sustained_{s}"].values.astype(bool) for s in P.STARTS)
    g = a["growth_rate"].values
    assert (ok & (g > 0)).any(), "the test box should contain linearly unstable sets at 8 km/h"
    assert np.array_equal(sus, sp | ss) and not np.any(sus & ~ok)
    # a small start of a linearly unstable set cannot decay; of a stable one it cannot grow
    assert np.all(sp[ok & (g > 0)]) and not np.any(sp[g < 0])
    # bistable: the starts disagree; here the stuck start finds subcritical cycles beside stable sliding
    bis = a["bistable"].values.astype(bool)
    assert np.array_equal(bis, ok & (sp != ss))
    assert (bis & ss & (g < 0)).any(), "no subcritical cycle from the stuck start in the test box"
    assert np.all(a["rms_pad"].values[sus] >= cfg["claims"]["rms_floor"]["pad"])
    assert np.all(a["rms_pad"].values[~sus] == 0.0)
    assert np.all(a["decay_ratio_stuck"].values[ss] >= cfg["plausible"]["run"]["sustain_ratio"])
    lock = a["wheel_lock"].values.astype(bool)
    assert not np.any(lock & sus) and not np.any(lock & ok)
    for v in ("sustained", "sustained_perturbed", "sustained_stuck", "bistable", "decay_ratio_stuck"):
        assert a[v].attrs["units"] and a[v].attrs["long_name"], v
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
    laws = {20.0: Friction(0.9, 0.40, 1.0, 15.0), -20.0: Friction(0.84, 0.42, 2.1, 2.3)}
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
    y[:, 4] = 21.4  # the wheelset spun up to 5.3 x its speed against the braked disc: left steady braking
    assert P.wheel_locked({"t": t, "y": y}, 0.5, 0.5)
    y[:, 4] = 2.0  # 40 % above: a spin at skid_fraction 0.7 (> 2 - 0.7), not at 0.5
    assert not P.wheel_locked({"t": t, "y": y}, 0.5, 0.5) and P.wheel_locked({"t": t, "y": y}, 0.5, 0.7)


# ----------------------------------------------------------------- sustained, batched runs, bistability
RULES = dict(
    duration=1.0,
    window=0.05,
    discard=0.5,
    converge_windows=2,
    converge_tolerance=0.05,
    sustain_ratio=0.9,
    grow=2.0,
    decay=0.5,
    skid_fraction=0.5,
)


def _record(amplitude, duration=1.0, f=170.0, dt=1e-4):
    """A pad record [z, z', q, w1, w2, omega0] whose acceleration is amplitude(t) sin(2 pi f t)."""
    t = np.arange(0.0, duration + dt / 2, dt)
    acc = amplitude(t) * np.sin(2 * np.pi * f * t)
    y = np.zeros((t.size, 6))
    y[:, 5] = 18.0
    y[:, 1] = -amplitude(t) * np.cos(2 * np.pi * f * t) / (2 * np.pi * f)
    fy = np.zeros_like(y)
    fy[:, 1] = acc
    return t, y, fy


def _judge_record(amplitude, small=False, stable=True, floor=0.01):
    rules = B.Rules(floor=floor, **RULES)
    t, y, fy = _record(amplitude)
    st = B.window_stats_of_record(t, y, fy, 0.245, rules.window, rules.n_windows, 0.01)[None]
    n = np.array([rules.n_windows])
    return B.judge(st, np.zeros(1, np.int8), n, rules, np.array([small]), np.array([stable]))


def test_sustained_fails_on_a_decaying_trace_and_passes_on_a_limit_cycle():
    # the start transient of issue 26's Fig. 12 set: a cycle-like 2860 m s-2 RMS that collapses at 29/s
    # within the judged half second; the former rule (RMS over t >= 0.5 s above the floor) called it
    # sustained: the RMS of its late half is still 100 x the floor
    amp = lambda t: 4000.0 * np.exp(-29.0 * np.maximum(t - 0.6, 0.0))  # noqa: E731
    t, _, fy = _record(amp)
    assert np.sqrt(np.mean(fy[t >= 0.5, 1] ** 2)) > 1000 * 0.01
    decaying = _judge_record(amp)
    assert decaying["rms_pad"][0] > 100 * 0.01
    assert not decaying["sustained"][0] and decaying["decay_ratio"][0] < 0.9
    cycle = _judge_record(lambda t: np.full_like(t, 2900.0))
    assert cycle["sustained"][0] and cycle["decay_ratio"][0] == pytest.approx(1.0, abs=0.01)
    assert cycle["rms_pad"][0] == pytest.approx(2900.0 / np.sqrt(2), rel=1e-3)
    # the same cycle below the floor: residue, not vibration
    assert not _judge_record(lambda t: np.full_like(t, 1e-3))["sustained"][0]
    # a slow decay passes the 0.9 rule between halves, but a small start must grow to be self-excited ...
    slow = lambda t: np.exp(-0.1 * t)  # noqa: E731
    assert _judge_record(slow, small=False)["sustained"][0]
    assert not _judge_record(slow, small=True, stable=True)["sustained"][0]
    # ... unless steady sliding is linearly unstable: it repels, the motion cannot decay onto it
    assert _judge_record(slow, small=True, stable=False)["sustained"][0]
    assert _judge_record(lambda t: 4000.0 * np.exp(-14.5 * t), stable=False)["sustained"][0]
    assert _judge_record(lambda t: np.exp(3.0 * t), small=True)["sustained"][0]


def _runs(cfg, name, temperature, speed, n=8):
    """Batched inputs of the first ``n`` sets with steady braking of reading ``name``."""
    pc = cfg["plausible"]
    rd = P.reading_by_name(pc, name)
    prm = P.sample_parameters(pc["ranges"], pc["samples"], pc["seed"])
    law = P.table1_laws(TABLE1, rd.split)[temperature]
    c = rd.factor(prm["rolling_radius"], prm["friction_radius"])
    op = P.batched_growth(prm, law, c, speed, 3, rd.branch)
    idx = np.flatnonzero(op["valid"])[:n]
    return rd, prm, law, c, op, idx


@pytest.mark.parametrize("start", ["perturbed", "stuck"])
def test_batched_kernel_matches_the_reference_kernel(start):
    """The batched kernel's window statistics equal those of the general kernel's dense record
    (the slow reference) from the same start, to the integration tolerance."""
    cfg = _cfg(samples=16)
    num = runs.Numerics.from_config(cfg["numerics"])
    rd, prm, law, c, op, idx = _runs(cfg, "primary-sliding_ms-adhesion", -20.0, 8.0)
    assert (op["growth"][idx] > 0).any() and (op["growth"][idx] < 0).any()
    offset = 1e-3 * np.ones(idx.size) if start == "perturbed" else op["vr0"][idx]
    par, code, lawp, y0 = P.cell_runs(prm, idx, op, law, c, 3, rd.branch, offset, False, 0.01, num.h_max, 1e9)
    window, nw = 0.05, 6
    # no early stop: floor 0, no converging band, no decay stop
    stats, status, nwin, steps = B.integrate_runs(
        par, code, lawp, y0, window, nw, num.rtol, num.atol_vector()[:5].copy(), 0.0, 0.0, 1, 1e9, 0.0, 0.0
    )
    assert np.all(status == 0) and np.all(nwin == nw)
    for j, i in enumerate(idx):
        model = P.model_of(prm, int(i), 3, rd.branch)
        f = P.scaled_law(law, float(c[i]))
        y = model.equilibrium(8.0, f)
        y[1] += offset[j]
        ref, nsteps = B.reference_windows(model.to_array(f), y, nw * window, num, window, 0.01)
        a_b, a_r = np.sqrt(stats[j, :, 0] / window), np.sqrt(ref[:, 0] / window)
        scale = max(a_r.max(), 1e-6)
        assert np.allclose(a_b, a_r, rtol=2e-3, atol=1e-3 * scale), (j, a_b, a_r)
        assert np.allclose(
            stats[j, :, 4:6], ref[:, 4:6], rtol=0, atol=2e-3 * max(1.0, np.abs(ref[:, 4:6]).max())
        )
        assert np.allclose(stats[j, :, 6], ref[:, 6], rtol=1e-4)  # mean wheelset speed ratio
        assert abs(int(steps[j, 0]) - nsteps) <= 0.02 * nsteps  # the same error control
    # with early stop: the decided runs stop before the end, and their verdicts hold at the end
    rules = B.Rules.from_config(cfg["plausible"]["run"], 0.01)
    stats2, status2, nwin2, _ = B.integrate(par, code, lawp, y0, rules, num.rtol, num.atol_vector())
    v = B.judge(stats2, status2, nwin2, rules, np.zeros(idx.size, bool), op["growth"][idx] < 0)
    full = B.judge(stats, status, nwin, dataclasses.replace(rules, duration=nw * window, discard=0.1),
                   np.zeros(idx.size, bool), op["growth"][idx] < 0)  # fmt: skip
    early = status2 > 0
    assert early.any()
    assert np.array_equal(v["sustained"][early], full["sustained"][early])


def test_any_registry_law_runs_in_the_batched_kernel():
    """The kernel's friction goes through the registry (laws.law_jit): eq. (1) + viscous with c_v = 0
    is eq. (1) bit for bit, and a law with no falling branch (Coulomb + viscous, F_v > 0) cannot
    self-excite: every small start decays where eq. (1) vibrates."""
    cfg = _cfg(samples=16)
    num = runs.Numerics.from_config(cfg["numerics"])
    rd, prm, law, c, op, idx = _runs(cfg, "primary-sliding_ms-adhesion", 20.0, 8.0)
    rules = B.Rules.from_config(cfg["plausible"]["run"], 0.01)
    atol = num.atol_vector()

    def run(f, small):
        offset = (1e-3 * np.ones(idx.size)) if small else op["vr0"][idx]
        par, code, lawp, y0 = P.cell_runs(prm, idx, op, f, c, 3, rd.branch, offset, small, 0.01, 5e-4, 0.8)
        par[B.F["stable"]] = 1.0
        out = B.integrate(par, code, lawp, y0, rules, num.rtol, atol)
        return out, B.judge(*out[:3], rules, np.full(idx.size, small), np.ones(idx.size, bool))

    f = P.friction_of(law)
    a, va = run(f, True)
    viscous = laws.Friction.of("stribeck_viscous", {**f.as_dict(), "c_v": 0.0})
    b, _ = run(viscous, True)
    assert np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1])
    assert va["sustained"].any(), "eq. (1) should vibrate at 8 km/h in some sets"
    coulomb = laws.Friction.of("coulomb_viscous", {"F_c": f["mu_k"], "F_v": 0.05})
    _, vc = run(coulomb, True)
    assert not vc["sustained"].any()


def test_figure_set_is_sustained_under_the_adopted_reading_and_titled_with_its_rank():
    cfg = _cfg(samples=16)
    dss = [P.evaluate_reading(TABLE1, cfg, r.name) for r in P.readings(cfg["plausible"])]
    best = P.best_set(dss, cfg)
    assert best["reading"] == P.adopted_reading(cfg) == "primary-sliding_ms-adhesion"
    ds = dss[[d.attrs["reading"] for d in dss].index(best["reading"])]
    ok = ds["valid"].values.astype(bool).all(axis=(1, 2))
    nsus = np.where(ok, ds["sustained"].values.sum(axis=(1, 2)), -1)
    i = best["sample"]
    assert ok[i] and nsus[i] == nsus.max() == best["conditions_sustained"]
    assert best["candidates"] == int((nsus == nsus.max()).sum()) and best["rank"] == 1
    h = P.claim_holds(ds, cfg)
    assert best["claims"]["A4.2-4"]["fraction"] == pytest.approx(h["A4.2-4"][ok].mean())
    runs_ = P.best_runs(TABLE1, cfg, best)
    # the figures' verdicts and measures are the reading's, and the drawn trace is the sustained start's
    sel = ds.sel(sample=i)
    assert np.array_equal(runs_["sustained"].values, sel["sustained"].values)
    assert np.array_equal(runs_["rms_pad"].values, sel["rms_pad"].values)
    from brakefiv.figures import dynamics as D

    fig = D.fig_time_signals(runs_, 8.0, "pad_acceleration", "pad acc. [m s-2]", "Fig. 12")
    assert "rank 1 of" in fig._suptitle.get_text() and "A4.2-4" in fig._suptitle.get_text()
    for ax, t in zip(fig.axes, sorted(runs_["temperature"].values), strict=True):
        if int(runs_["sustained"].sel(temperature=t, speed=8.0)):
            y = ax.lines[0].get_ydata()
            shown = float(ax.get_title().split("RMS ")[1].split(" ")[0])
            assert shown == pytest.approx(D.segment_rms(y), rel=5e-3)  # the title's RMS is the trace's
        else:
            assert not ax.lines and any("no sustained vibration" in x.get_text() for x in ax.texts)
    # a condition without sustained vibration is stated, not drawn
    quiet = runs_.copy()
    quiet["sustained"][:] = 0
    fig = D.fig_rms_vs_temperature(quiet, 30.0, D.FIGURE_CLAIMS["fig13"])
    assert all(not ax.patches for ax in fig.axes)
    assert all(any("no sustained" in x.get_text() for x in ax.texts) for ax in fig.axes)
