"""Unit tests of the identification package (paper A sec. 3.2, Wang et al. 2026) on synthetic mu-v data."""

from __future__ import annotations

import numpy as np
import pytest

from brakefiv.errors import ConfigError
from brakefiv.identify import ga as G
from brakefiv.identify.api import IdentifySettings, fit, identify
from brakefiv.identify.compare import heldout_compare
from brakefiv.identify.de import run_de
from brakefiv.identify.identifiability import assess
from brakefiv.identify.models import MODELS, get_model, stribeck, stribeck_viscous, with_bounds
from brakefiv.identify.stats import describe, fit_measures, r2_pct, relative_error_pct

STRIBECK = MODELS["stribeck"]
VISCOUS = MODELS["stribeck_viscous"]
FAST = G.GAConfig(population=60, generations=300, stall_generations=0)


def synthetic(theta, runs=8, bins=25, noise=0.01, seed=0, sigma=0.0, v_min=0.01, v_max=6.5, run_scatter=0.0):
    """mu-v points like the preprocessed stop curves: geometric bins, several runs."""
    rng = np.random.default_rng(seed)
    v1 = np.geomspace(v_min, v_max, bins)
    v = np.tile(v1, runs)
    r = np.repeat(np.arange(1, runs + 1), bins)
    mu = stribeck(theta, v) + sigma * v + rng.normal(0, noise, v.size)
    mu += rng.normal(0, run_scatter, runs)[r - 1]
    return v, mu, r


# ------------------------------------------------------------------ model and measures
def test_stribeck_shapes_and_limits():
    th = [0.4, 0.9, 1.0, 15.0]
    v = np.array([0.0, 1e-4, 50.0])
    mu = stribeck(th, v)
    assert mu.shape == (3,)
    assert mu[0] == 0.0  # tanh(0) = 0
    assert mu[2] == pytest.approx(0.4, abs=1e-12)  # kinetic level at high speed
    pop = np.array([th, [0.3, 0.6, 2.0, 5.0]])
    assert stribeck(pop, v).shape == (2, 3)
    np.testing.assert_allclose(stribeck(pop, v)[0], mu)
    assert stribeck_viscous([*th, 0.01], v)[2] == pytest.approx(0.4 + 0.5, abs=1e-12)


def test_model_registry_and_bounds():
    assert set(MODELS) >= {"stribeck", "stribeck_viscous"}
    lo, hi = STRIBECK.bounds()
    np.testing.assert_allclose(lo, [0.3, 0.5, 0.1, 0.1])
    np.testing.assert_allclose(hi, [0.5, 2.0, 10.0, 30.0])
    lo2, hi2 = STRIBECK.bounds({"beta": (1.0, 50.0)})
    assert (lo2[3], hi2[3]) == (1.0, 50.0)
    with pytest.raises(ConfigError, match="unknown parameter 'gamma'"):
        STRIBECK.bounds({"gamma": (0, 1)})
    with pytest.raises(ConfigError, match="lower < upper"):
        STRIBECK.bounds({"beta": (5.0, 1.0)})
    with pytest.raises(ConfigError, match="unknown friction model"):
        get_model("coulomb")
    with pytest.raises(ConfigError, match="4 entries"):
        with_bounds(STRIBECK, [0.3, 0.5], [0.2, 1.5])


def test_fit_measures_definitions():
    y = np.array([1.0, 2.0, 4.0])
    yhat = np.array([1.1, 1.8, 4.0])
    assert relative_error_pct(y, yhat) == pytest.approx(100 * (0.1 / 1 + 0.2 / 2 + 0) / 3)
    sst = np.sum((y - y.mean()) ** 2)
    assert r2_pct(y, yhat) == pytest.approx(100 * (1 - 0.05 / sst))
    fm = fit_measures(y, yhat, k=2)
    assert fm["ssr"] == pytest.approx(0.05)
    assert fm["bic"] - fm["aic"] == pytest.approx(2 * (np.log(3) - 2))
    d = describe([1.0, 2.0, 3.0, np.nan], best=2.0)
    assert d == {"n": 3, "mean": 2.0, "std": 1.0, "min": 1.0, "max": 3.0, "best": 2.0}


# ------------------------------------------------------------------ GA operators
@pytest.mark.parametrize("n", [2, 10, 100])
def test_selection_probabilities_sum_to_one_and_ordered(n):
    p = G.rank_probabilities(n)
    assert p.sum() == pytest.approx(1.0, abs=1e-14)
    assert np.all(np.diff(p) < 0)  # rank 1 (best) most likely
    assert p[0] == pytest.approx(2.0 / (n + 1))


def test_roulette_frequencies_follow_rank_probabilities():
    p = G.rank_probabilities(10)
    u = np.random.default_rng(1).random(200_000)
    freq = np.bincount(G.select(u, p), minlength=10) / u.size
    np.testing.assert_allclose(freq, p, atol=3e-3)
    assert G.select(np.array([0.0, 0.999999999]), p).tolist() == [0, 9]


def test_crossover_is_fitness_weighted_and_optional():
    p1, p2 = np.array([[0.0, 0.0]]), np.array([[1.0, 2.0]])
    c = G.crossover(p1, p2, np.array([3.0]), np.array([1.0]), np.array([True]))
    np.testing.assert_allclose(c, [[0.25, 0.5]])  # lambda = 3/4 towards the fitter p1
    c = G.crossover(p1, p2, np.array([3.0]), np.array([1.0]), np.array([False]))
    np.testing.assert_allclose(c, p1)


def test_boundary_mutation_sets_genes_to_bounds():
    lo, hi = np.array([0.0, 10.0]), np.array([1.0, 20.0])
    x = np.array([[0.5, 15.0], [0.5, 15.0]])
    out = G.boundary_mutation(
        x, lo, hi, np.array([[0.01, 0.9], [0.01, 0.01]]), np.array([[0.2, 0.2], [0.7, 0.2]]), 0.05
    )
    np.testing.assert_allclose(out, [[0.0, 15.0], [1.0, 10.0]])


def test_mu_s_greater_than_mu_k_after_repair_and_bounds_respected():
    rng = np.random.default_rng(3)
    lo, hi = np.array([0.3, 0.2, 0.1, 0.1]), np.array([0.8, 1.0, 10.0, 30.0])  # overlapping boxes
    pop = lo + (hi - lo) * rng.random((5000, 4))
    pop[:10, 1] = pop[:10, 0]  # equality counts as a violation
    assert np.any(pop[:, 1] <= pop[:, 0])
    fixed = G.repair_order(pop, lo, hi, STRIBECK, rng.random(5000))
    assert np.all(fixed[:, 1] > fixed[:, 0])
    assert np.all(fixed >= lo) and np.all(fixed <= hi)
    ok = pop[:, 1] > pop[:, 0]
    np.testing.assert_array_equal(fixed[ok], pop[ok])  # valid individuals untouched


def test_ga_elitism_never_loses_best_and_keeps_bounds_and_order():
    v, mu, _ = synthetic([0.4, 0.9, 1.1, 15.0], runs=3)
    lo, hi = np.array([0.3, 0.3, 0.1, 0.1]), np.array([0.9, 2.0, 10.0, 30.0])
    cfg = G.GAConfig(population=30, generations=200, mutation_rate=0.3, stall_generations=0)
    res = G.run_ga(STRIBECK, v, mu, cfg, np.random.default_rng(7), (lo, hi))
    h = np.array(res.history)
    assert h.size == 201
    assert np.all(np.diff(h) <= 0)  # best SSR never increases
    assert res.ssr == h[-1] == res.population_ssr.min()
    assert np.all(res.population >= lo) and np.all(res.population <= hi)
    assert np.all(res.population[:, 1] > res.population[:, 0])
    assert res.evaluations == 30 + 200 * 25


def test_ga_without_elites_can_lose_best():
    """Control for the elitism test: with 0 elites and heavy mutation the best SSR does rise."""
    v, mu, _ = synthetic([0.4, 0.9, 1.1, 15.0], runs=3)
    cfg = G.GAConfig(population=20, generations=200, elites=0, mutation_rate=0.5, stall_generations=0)
    h = np.array(G.run_ga(STRIBECK, v, mu, cfg, np.random.default_rng(7)).history)
    assert np.any(np.diff(h) > 0)


def test_same_seed_same_result_and_reference_loop_agrees():
    v, mu, _ = synthetic([0.42, 0.85, 2.0, 5.0], runs=4)
    cfg = G.GAConfig(population=20, generations=60, stall_generations=0)
    a = G.run_ga(STRIBECK, v, mu, cfg, np.random.default_rng(11))
    b = G.run_ga(STRIBECK, v, mu, cfg, np.random.default_rng(11))
    np.testing.assert_array_equal(a.params, b.params)
    assert a.history == b.history
    c = G.run_ga(STRIBECK, v, mu, cfg, np.random.default_rng(12))
    assert not np.array_equal(a.params, c.params)
    ref = G.run_ga_reference(STRIBECK, v, mu, cfg, np.random.default_rng(11))
    np.testing.assert_allclose(ref.params, a.params, rtol=1e-12)
    np.testing.assert_allclose(ref.history, a.history, rtol=1e-12)


@pytest.mark.parametrize("name", ["stribeck_viscous", "armstrong", "coulomb_viscous_asym"])
def test_compiled_ga_is_the_numpy_ga(name):
    """The compiled GA (any registry law through law_jit) draws the same uniforms as the numpy GA
    and follows the same trajectory up to the objective's rounding; an unchanged copy keeps its
    parent's SSR; a model whose function is not the registry's takes the numpy path."""
    v, mu, _ = synthetic([0.42, 0.85, 2.0, 5.0], runs=4, sigma=0.01)
    model = get_model(name)
    box = model.data_bounds(v, mu) if model.lower is None else model.bounds()
    cfg = G.GAConfig(population=30, generations=150, stall_generations=40, stall_rtol=1e-6)
    ra, rb = np.random.default_rng(5), np.random.default_rng(5)
    a = G.run_ga(model, v, mu, cfg, ra, box)
    b = G.run_ga_numpy(model, v, mu, cfg, rb, box)
    assert G.compiled_code(model) is not None
    assert ra.random() == rb.random()  # the same number of uniforms consumed
    assert (a.generations, a.evaluations, a.converged) == (b.generations, b.evaluations, b.converged)
    np.testing.assert_allclose(a.history, b.history, rtol=1e-10)
    np.testing.assert_allclose(a.params, b.params, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(a.population_ssr, G.population_ssr(model, a.population, v, mu), rtol=1e-10)
    other = with_bounds(VISCOUS, VISCOUS.lower, VISCOUS.span)
    assert G.compiled_code(other) is not None
    from dataclasses import replace

    assert G.compiled_code(replace(VISCOUS, func=lambda th, vv: VISCOUS.func(th, vv))) is None


def test_convergence_criterion_stops_early():
    v, mu, _ = synthetic([0.4, 0.9, 1.1, 15.0], runs=3)
    cfg = G.GAConfig(population=30, generations=5000, stall_generations=30, stall_rtol=1e-3)
    res = G.run_ga(STRIBECK, v, mu, cfg, np.random.default_rng(1))
    assert res.converged and res.generations < 5000
    h = res.history
    assert h[-31] - h[-1] <= 1e-3 * h[-31]


def test_ga_config_validation():
    with pytest.raises(ConfigError, match="elites"):
        G.GAConfig(population=5, elites=5)
    with pytest.raises(ConfigError, match="mutation_rate"):
        G.GAConfig(mutation_rate=1.5)
    with pytest.raises(ConfigError, match="unknown keys"):
        G.GAConfig.from_dict({"popsize": 3})


# ------------------------------------------------------------------ recovery
@pytest.mark.parametrize(
    ("theta", "weak"),
    [
        ([0.4012, 0.8965, 1.0803, 15.62], set()),  # paper A Table 1, 20 degC
        # paper A Table 1, -20 degC (primary beta reading): tanh rise and exp decay overlap,
        # mu_s and beta trade off (|corr| > 0.99) and must be flagged
        ([0.4223, 0.8367, 2.1402, 2.3361], {"mu_s", "beta"}),
        ([0.35, 0.70, 3.0, 8.0], set()),
        ([0.45, 1.20, 0.6, 25.0], set()),
        ([0.32, 0.55, 5.0, 20.0], set()),
    ],
)
def test_ga_plus_refinement_recovers_parameters(theta, weak):
    """Stated tolerances: mu_k within 0.01, mu_s within 5 %, alpha within 10 % (noise 0.01).

    A parameter the identifiability check flags is not held to the tolerance; its
    profile-likelihood interval must cover the truth instead, and the flags must be
    exactly the expected ones.
    """
    v, mu, r = synthetic(theta, runs=8, noise=0.01, seed=int(theta[2] * 100))
    out = identify(STRIBECK, v, mu, r, IdentifySettings(ga=FAST, bootstrap=0), np.random.default_rng(5))
    flagged = {p for p, f in out["identifiability"].items() if not f["identifiable"]}
    assert flagged == weak, out["identifiability"]
    got = out["refined"]["params"]
    tol = {"mu_k": ("abs", 0.01), "mu_s": ("rel", 0.05), "alpha": ("rel", 0.10)}
    for name, (kind, t) in tol.items():
        true = theta[STRIBECK.index(name)]
        if name in weak:
            pr = out["profile"][name]
            assert pr["low"] <= true <= pr["high"]
        elif kind == "abs":
            assert got[name] == pytest.approx(true, abs=t)
        else:
            assert got[name] == pytest.approx(true, rel=t)
    assert out["refined"]["order_constraints_hold"]
    # refinement never worse than the GA best
    assert out["refined"]["ssr"] <= out["ga"]["ssr"] + 1e-15


def test_identify_reports_uncertainty_covering_truth():
    theta = [0.40, 0.90, 1.1, 15.0]
    v, mu, r = synthetic(theta, runs=10, noise=0.015, seed=4)
    out = identify(STRIBECK, v, mu, r, IdentifySettings(ga=FAST, bootstrap=30), np.random.default_rng(2))
    for name, true in zip(STRIBECK.params, theta, strict=True):
        pr = out["profile"][name]
        assert pr["low"] < out["refined"]["params"][name] < pr["high"]
        assert pr["low"] - 3 * out["refined"]["se"][name] < true < pr["high"] + 3 * out["refined"]["se"][name]
        assert out["bootstrap"]["params"][name]["std"] > 0
        assert out["identifiability"][name]["identifiable"], out["identifiability"][name]
    assert out["bootstrap"]["unit"] == "run" and out["bootstrap"]["n_units"] == 10
    assert 90 < out["refined_fit"]["r2_pct"] <= 100
    assert out["refined_fit"]["e_pct"] < 5


def test_beta_flagged_when_no_data_below_one_over_beta():
    theta = [0.40, 0.90, 1.1, 15.0]  # 1/beta = 0.067 m/s
    v, mu, r = synthetic(theta, runs=6, noise=0.01, v_min=0.5, v_max=6.5)
    out = identify(STRIBECK, v, mu, r, IdentifySettings(ga=FAST, bootstrap=0), np.random.default_rng(2))
    flags = out["identifiability"]
    assert not flags["beta"]["identifiable"]
    assert any("1/beta" in s for s in flags["beta"]["reasons"])
    assert flags["mu_k"]["identifiable"]


def test_assess_flags_kinetic_level_not_reached():
    v = np.linspace(0.001, 0.05, 20)
    flags = assess(STRIBECK, v, [0.4, 0.9, 1.0, 100.0], None, None)
    assert not flags["mu_k"]["identifiable"] and not flags["alpha"]["identifiable"]


# ------------------------------------------------------------------ comparison
def test_heldout_prefers_viscous_only_with_viscous_term():
    theta = [0.40, 0.90, 1.1, 15.0]
    cfg = G.GAConfig(population=40, generations=150, stall_generations=0)
    for sigma, expected in ((0.0, "stribeck"), (0.03, "stribeck_viscous")):
        v, mu, r = synthetic(theta, runs=10, noise=0.015, seed=9, sigma=sigma)
        res = heldout_compare([STRIBECK, VISCOUS], v, mu, r, cfg, np.random.default_rng(1), folds=5)
        assert res["preferred"] == expected, res["pairs"]
        assert res["unit"] == "run" and res["n_units"] == 10
        if sigma:
            assert res["heldout_rmse"]["stribeck_viscous"] < res["heldout_rmse"]["stribeck"]
            assert res["full_fit"]["stribeck_viscous"]["params"]["c_v"] == pytest.approx(sigma, abs=0.005)
            assert res["bic_preferred"] == "stribeck_viscous"


def test_differential_evolution_reaches_ga_refined_optimum():
    theta = [0.40, 0.90, 1.1, 15.0]
    v, mu, _ = synthetic(theta, runs=4)
    _, ref = fit(STRIBECK, v, mu, FAST, np.random.default_rng(5), STRIBECK.bounds())
    de = run_de(STRIBECK, v, mu, STRIBECK.bounds(), seed=1, maxiter=300, popsize=15)
    assert de["ssr"] == pytest.approx(ref.ssr, rel=1e-3)
    assert de["evaluations"] >= de["iterations"] * 15 * 4
    a = run_de(STRIBECK, v, mu, STRIBECK.bounds(), seed=1, maxiter=50, popsize=10)
    b = run_de(STRIBECK, v, mu, STRIBECK.bounds(), seed=1, maxiter=50, popsize=10)
    assert a["params"] == b["params"]


def test_heldout_falls_back_to_point_blocks_with_one_run():
    v, mu, _ = synthetic([0.40, 0.90, 1.1, 15.0], runs=4)
    cfg = G.GAConfig(population=20, generations=30, stall_generations=0)
    res = heldout_compare(
        [STRIBECK, VISCOUS], v, mu, np.zeros(v.size), cfg, np.random.default_rng(1), folds=3
    )
    assert res["unit"] == "point block" and res["folds"] == 3
    assert all(np.isfinite(x) for x in res["heldout_mse"].values())
