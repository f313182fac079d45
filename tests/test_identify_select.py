"""The law selection: nested limits, noise model, gates (each shown to fail on a wrong law and to
pass on the right one), selection over generator families with known answers.

Records come from ``tests/identify_generators.py`` (curves written out there, not the registry's
evaluators; laws inside and outside the registry; white and AR(1) noise at a target R2;
one- and two-sided, dense and sparse profiles). Small records keep the module fast; the larger
measured matrix is ``benchmarks/identify_matrix.py`` (docs/identification.md).
"""

from __future__ import annotations

import math

import identify_generators as gen
import numpy as np
import pytest

from brakefiv.identify.candidates import Candidate, Scale, lattice, reduce
from brakefiv.identify.noise import NoiseModel, lack_of_fit, noise_model, runs_test
from brakefiv.identify.select import SelectSettings, fit_candidate, select_law
from brakefiv.laws import LAWS, Limit

QUICK = SelectSettings(folds=4, blocks=12)


def _white(n: int) -> NoiseModel:
    from brakefiv.identify.noise import groups

    return NoiseModel(0.0, 1.0, np.r_[True, np.zeros(n - 1, dtype=bool)], groups(np.arange(n)), 1.0, n, 0)


def _fit(name: str, held: dict | None, rec: gen.Record, nm: NoiseModel | None = None, **kw):
    cand = Candidate.of(name, held)
    nm = nm or noise_model(rec.v, rec.y)
    return fit_candidate(cand, rec.v, rec.y, nm, Scale.of(rec.v, rec.y), **kw), nm


# ------------------------------------------------------------------ limits are data on the laws
def _at_limit(law, lim: Limit, theta: np.ndarray) -> np.ndarray:
    th = theta.copy()
    i = law.names.index(lim.param)
    if lim.tie:
        th[i] = th[law.names.index(lim.at)]
    else:
        th[i] = 0.0 if lim.at == "0" else 1e9
        if lim.at == "0" and law.params[i].kind in ("inv_speed", "speed"):
            th[i] = 1e-9
    return th


@pytest.mark.parametrize(
    ("law", "lim"),
    [(n, lim) for n, law in LAWS.items() for lim in law.limits],
    ids=lambda x: getattr(x, "param", x),
)
def test_every_limit_is_its_reduced_form(law, lim):
    """The law at each of its limits is reproduced exactly by the reduced candidate the limit names."""
    lw = LAWS[law]
    v = np.concatenate([-np.geomspace(0.4, 2e-3, 60), np.geomspace(2e-3, 0.4, 60)])
    theta = {
        "stribeck": [0.4, 0.9, 1.1, 15.0],
        "stribeck_viscous": [0.35, 0.7, 2.0, 30.0, 0.03],
        "coulomb_viscous": [12.0, 150.0],
        "coulomb_viscous_asym": [30.0, 110.0, 30.0, 110.0],  # symmetric: the asymmetry limit holds
        "armstrong": [20.0, 32.0, 0.03, 1.0, 80.0],
    }[law]
    y = lw.func(_at_limit(lw, lim, np.array(theta, dtype=float)), v)
    red = reduce(Candidate.of(lw), lim)
    assert red.k < lw.k
    f = fit_candidate(red, v, y, _white(v.size), Scale.of(v, y))
    assert f.ssr <= 1e-12 * float(np.sum(y * y)), (red.name, f.ssr, f.params())


def test_lattice_holds_the_nested_forms_with_their_physics():
    by_name = {c.name: c for c in lattice()}
    # the limits: beta -> inf (the sign function), F_s -> F_c (no hump), F_v -> 0 (no viscous term)
    assert (
        reduce(Candidate.of("stribeck_viscous"), LAWS["stribeck_viscous"].limits[-1]).name
        == "armstrong[delta=1]"
    )
    assert reduce(Candidate.of("armstrong"), LAWS["armstrong"].limits[0]).name == "coulomb_viscous"
    assert {"coulomb_viscous[F_v=0]", "armstrong[F_v=0]", "stribeck[mu_s=mu_k, alpha=0]"} <= set(by_name)
    assert by_name["armstrong[delta=1]"].terms() == {"hump": True, "viscous": True, "regularisation": False}
    assert by_name["stribeck[mu_s=mu_k, alpha=0]"].terms()["hump"] is False
    assert by_name["coulomb_viscous[F_v=0]"].terms()["viscous"] is False
    assert all(c.k >= 1 for c in by_name.values())
    # a Stribeck hump is fitted as an excess >= 0 (eq. (1) with mu_k > mu_s is not a Stribeck law)
    coords = Candidate.of("stribeck").coords()
    assert [c.kind for c in coords if c.param == "mu_s"] == ["excess"]


def test_eq1_on_a_saturating_record_is_never_a_stribeck_law_with_mu_k_above_mu_s():
    """The issue's case: eq. (1) standing in for a viscous line (mu_k 92 > mu_s 18.6) is excluded by the
    law's semantics: the fit keeps mu_s >= mu_k, and a "hump" that tanh(beta v) never lets the curve
    reach (beta < alpha) is no Stribeck hump either; Coulomb + viscous is selected."""
    rec = gen.make_record("coulomb_viscous", "positioning", n=600, r2=0.99, seed=2)
    sel = select_law(rec.v, rec.y, settings=QUICK, laws=["stribeck", "coulomb_viscous"], quantity="force")
    f = sel.fits["stribeck"]
    p = f.params()
    assert p["mu_s"] >= p["mu_k"] - 1e-12
    ok = f.gates["failures"] == [] and f.gates["adequacy"]["adequate"]
    assert not ok or p["beta"] > p["alpha"]
    assert sel.selected == "coulomb_viscous"


# ------------------------------------------------------------------ noise model
@pytest.mark.parametrize("profile", ["sweep", "setpoints", "positioning", "stop"])
@pytest.mark.parametrize("phi", [0.0, 0.8])
def test_noise_model_recovers_ar1_without_a_law(profile, phi):
    rec = gen.make_record("exp_stribeck", profile, n=1200, r2=0.99, phi=phi, seed=3)
    nm = noise_model(rec.v, rec.y)
    assert nm.phi == pytest.approx(phi, abs=0.08)
    # the realised noise level; a single pass (stop) of strongly correlated noise has few
    # independent samples and its estimate follows phi's error (sigma^2 ~ 1 / (1 - phi^2))
    assert nm.sigma == pytest.approx(np.std(rec.y - rec.curve(rec.v)), rel=0.25 if profile == "stop" else 0.1)


# ------------------------------------------------------- adequacy: fails a wrong law, passes the right one
@pytest.mark.parametrize(
    ("curve", "profile", "phi", "right", "wrong"),
    [
        ("exp_stribeck", "sweep", 0.0, ("armstrong", {"delta": 1.0}), ("coulomb_viscous", None)),
        ("exp_stribeck", "sweep", 0.8, ("armstrong", {"delta": 1.0}), ("coulomb_viscous", None)),
        ("coulomb_viscous", "one_sided", 0.8, ("coulomb_viscous", None), ("coulomb_viscous", {"F_c": 0.0})),
        ("eq1", "stop", 0.0, ("stribeck", None), ("stribeck", {"mu_s": "mu_k", "alpha": 0.0})),
        ("exp_stribeck", "setpoints", 0.5, ("armstrong", {"delta": 1.0}), ("coulomb_viscous", None)),
    ],
    ids=["hump-white", "hump-ar1", "one-sided-ar1", "eq1-stop", "setpoints"],
)
def test_lack_of_fit_and_runs_fail_a_wrong_law_and_pass_the_right_one(curve, profile, phi, right, wrong):
    rec = gen.make_record(curve, profile, n=1200, r2=0.99, phi=phi, seed=4)
    nm = noise_model(rec.v, rec.y)
    good, _ = _fit(*right, rec, nm)
    bad, _ = _fit(*wrong, rec, nm)
    lof_good, lof_bad = lack_of_fit(nm, good.ssr_w, good.cand.k), lack_of_fit(nm, bad.ssr_w, bad.cand.k)
    w_good = nm.whiten(good.cand(good.z, rec.v) - rec.y)
    w_bad = nm.whiten(bad.cand(bad.z, rec.v) - rec.y)
    assert lof_good["p"] >= 0.01 and runs_test(rec.v, w_good)["p"] >= 0.01
    assert lof_bad["p"] < 0.01 or runs_test(rec.v, w_bad)["p"] < 0.01
    assert lof_bad["p"] < 1e-3  # the lack-of-fit test alone catches it


def test_runs_test_on_raw_ar1_residuals_rejects_the_right_law_whitened_it_does_not():
    """What a runs test does on autocorrelated noise: in time order it rejects the true law (the noise
    itself keeps its sign for ~(1 + phi) / (1 - phi) samples); on whitened residuals it does not."""
    rec = gen.make_record("coulomb_viscous", "sweep", n=1500, r2=0.95, phi=0.9, seed=5)
    r = rec.y - rec.curve(rec.v)
    assert runs_test(np.arange(r.size), r)["p"] < 1e-6
    nm = noise_model(rec.v, rec.y)
    assert runs_test(rec.v, nm.whiten(r))["p"] >= 0.01
    # at constant-speed set-points (long visits) the lack-of-fit test under a white-noise
    # assumption rejects the right law too: each set-point's mean carries the noise's long-run variance
    rec = gen.make_record("coulomb_viscous", "setpoints", n=1500, r2=0.95, phi=0.9, seed=5)
    r = rec.y - rec.curve(rec.v)
    nm = noise_model(rec.v, rec.y)
    from brakefiv.identify.noise import _design, _lstsq

    x = _design(rec.v, nm.groups)
    sat = float(np.sum((rec.y - x @ _lstsq(x, rec.y)) ** 2))
    white = NoiseModel(0.0, nm.sigma, nm.starts, nm.groups, sat, nm.n, 0)
    assert lack_of_fit(white, float(r @ r), 0)["p"] < 1e-3
    w = nm.whiten(r)
    assert lack_of_fit(nm, float(w @ w), 0)["p"] >= 0.01


# ------------------------------------------------------------------ convergence, bounds and limits
def test_convergence_is_agreement_of_starts_not_distance_from_one():
    """Coulomb + viscous starts at its least-squares optimum: it converges (every start agrees); a fit
    whose best was reached from one start only, with the others stopped early, is unconfirmed."""
    rec = gen.make_record("coulomb_viscous", "sweep", n=500, r2=0.99, seed=6)
    f, nm = _fit("coulomb_viscous", None, rec)
    assert f.agree >= 2 and f.success
    a = np.linalg.lstsq(np.column_stack([np.sign(rec.v), rec.v]), rec.y, rcond=None)[0]
    ols, _ = _fit("coulomb_viscous", None, rec, _white(rec.v.size))
    assert np.allclose(ols.theta, a, rtol=1e-6) and ols.agree >= 2  # the start is the optimum: fine
    cand = Candidate.of("armstrong", {"delta": 1.0})
    scale = Scale.of(rec.v, rec.y)
    good = cand.z_of([12.0, 12.5, 0.05, 1.0, 150.0])
    far = cand.z_of([100.0, 150.0, 0.3, 1.0, 0.0])
    g = fit_candidate(cand, rec.v, rec.y, nm, scale, starts=[good, far, far], max_nfev=3)
    assert g.agree == 1
    from brakefiv.identify.select import _gates

    _gates(g, {}, nm, rec.v, rec.y, SelectSettings())
    assert any("not converged: 1 of 3 starts" in x for x in g.gates["failures"])
    _gates(f, {}, nm, rec.v, rec.y, SelectSettings())
    assert f.gates["failures"] == []


def test_limits_are_findings_and_a_binding_bound_that_is_no_limit_fails():
    rec = gen.make_record("coulomb_viscous", "sweep", n=600, r2=0.99, seed=7)
    sel = select_law(rec.v, rec.y, settings=QUICK, laws=["armstrong", "stribeck_viscous"], quantity="force")
    assert sel.selected == "coulomb_viscous"
    arm = sel.fits["armstrong"].gates
    hump = next(t for t in arm["reductions"] if t["limit"] == "F_s -> F_c")
    assert hump["accepted"] and hump["meaning"] == "no Stribeck hump above the Coulomb level"
    assert sel.fits["armstrong"].gates.get("superseded_by") == "coulomb_viscous"
    sv = sel.fits["stribeck_viscous"].gates
    assert any(t["limit"] == "beta -> infinity" and t["accepted"] for t in sv["reductions"])
    # the same data with a viscous bound the user set below the truth: the bound binds and fails
    low = SelectSettings(folds=4, blocks=12, bounds=(("F_v", 0.0, 50.0),))
    f, nm = _fit("coulomb_viscous", None, rec, settings=low)
    from brakefiv.identify.select import _gates

    _gates(f, {}, nm, rec.v, rec.y, low)
    assert any("which is no physical limit (--bounds)" in x for x in f.gates["failures"])
    # on a record with a hump the reduction is rejected: the hump is present
    hump_rec = gen.make_record("exp_stribeck", "sweep", n=600, r2=0.999, seed=7)
    s2 = select_law(hump_rec.v, hump_rec.y, settings=QUICK, laws=["armstrong"], quantity="force")
    t = next(t for t in s2.fits["armstrong"].gates["reductions"] if t["limit"] == "F_s -> F_c")
    assert not t["accepted"] and t["p"] < 1e-6
    assert s2.best is not None and s2.best.cand.terms()["hump"]


# ------------------------------------------------------------------ selection over generator families
MATRIX = [
    # curve, profile, phi, r2, n, rotary: accepted forms (simplest first)
    ("exp_stribeck", "sweep", 0.0, 0.9995, 800, False, {"armstrong[delta=1]"}),
    ("coulomb_viscous", "positioning", 0.7, 0.99, 800, False, {"coulomb_viscous"}),
    ("coulomb", "one_sided", 0.0, 0.9, 500, True, {"coulomb_viscous[F_v=0]"}),
    ("eq1", "stop", 0.0, 0.99, 600, False, {"stribeck"}),
    ("asym", "sweep", 0.5, 0.99, 800, False, {"coulomb_viscous_asym"}),
    ("coulomb_viscous", "setpoints", 0.3, 0.5, 800, True, {"coulomb_viscous"}),
]


@pytest.mark.parametrize(
    ("curve", "profile", "phi", "r2", "n", "rotary", "forms"), MATRIX, ids=[f"{m[0]}-{m[1]}" for m in MATRIX]
)
def test_selection_finds_the_right_law_with_intervals_covering_the_truth(
    curve, profile, phi, r2, n, rotary, forms
):
    rec = gen.make_record(curve, profile, n=n, r2=r2, phi=phi, seed=8, rotary=rotary)
    quantity = "mu" if rec.curve.quantity == "mu" else ("torque" if rotary else "force")
    sel = select_law(
        rec.v, rec.y, settings=QUICK, quantity=quantity, velocity="rotary" if rotary else "linear"
    )
    assert sel.selected in forms, sel.verdict()
    terms = sel.best.cand.terms()
    assert terms["hump"] == rec.curve.hump and terms["viscous"] == rec.curve.viscous
    for name, x in rec.curve.params.items():
        if name in sel.best.cand.held:
            continue
        iv = sel.intervals[name]
        assert iv["low"] <= x <= iv["high"], (name, x, iv)
    line = sel.verdict()
    assert (
        line.startswith(sel.selected + ":") and ("hump present" if rec.curve.hump else "hump absent") in line
    )
    if profile == "one_sided":  # the direction-dependent law has no data for v < 0: not identifiable
        asym = sel.fits["coulomb_viscous_asym"].gates
        assert any("no sensitivity to F_c_neg" in x for x in asym["failures"] + asym["findings"])
        assert "coulomb_viscous_asym" not in sel.rule["eligible"]
    if rotary:
        assert "N m s rad-1" in line or not terms["viscous"]


@pytest.mark.parametrize("curve", ["lugre_gauss", "offset_exp"])
def test_curves_outside_the_registry_get_the_physics_right_or_no_law(curve):
    """A Gaussian Stribeck curve (LuGre steady state) is a hump with viscous friction; a curve that rises
    to its sliding level has no hump: the selected form says so, or no law passes its adequacy tests."""
    rec = gen.make_record(curve, "sweep", n=1000, r2=0.99, phi=0.0, seed=9)
    sel = select_law(rec.v, rec.y, settings=QUICK, quantity="force")
    if sel.best is None:
        assert "no adequate law" in sel.verdict()
        return
    terms = sel.best.cand.terms()
    assert terms["hump"] == rec.curve.hump, sel.verdict()
    if curve == "lugre_gauss":  # the Gaussian hump is held by Armstrong-Helouvry's map (delta free or 1)
        assert terms["viscous"] and sel.best.cand.law.name == "armstrong"


def test_ar1_intervals_are_wider_than_white_noise_ones_and_cover():
    rec = gen.make_record("coulomb_viscous", "sweep", n=1200, r2=0.95, phi=0.8, seed=10)
    sel = select_law(rec.v, rec.y, settings=QUICK, laws=["coulomb_viscous"], quantity="force")
    iv = sel.intervals["F_v"]
    assert iv["low"] <= 150.0 <= iv["high"]
    # the white-noise Gauss-Newton half-width of ordinary least squares: too narrow by about
    # sqrt((1 + phi) / (1 - phi)) for a slowly varying regressor (measured 1.8 here: the sign
    # regressor's jumps at v = 0 keep part of the information)
    a = np.column_stack([np.sign(rec.v), rec.v])
    res = rec.y - a @ np.linalg.lstsq(a, rec.y, rcond=None)[0]
    se_white = math.sqrt(np.linalg.inv(a.T @ a)[1, 1] * float(res @ res) / (rec.v.size - 2))
    assert 0.5 * (iv["high"] - iv["low"]) > 1.5 * 1.96 * se_white
