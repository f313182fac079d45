"""The genetic algorithm of paper A (Wang et al. 2026, sec. 3.2, Fig. 7, eqs. 2-5).

Readings of the extracted text (argued in ``docs/identification.md``):

* initialisation, eq. (2): ``theta_i = L + U o R_i`` with ``R_i ~ U(0,1)^k``; the
  search box is ``[L, L + U]``;
* fitness ``f = 1 / SSR`` with SSR of eq. (3);
* the ``elites`` best individuals (paper: 5) pass unchanged to the next generation;
* the other ``N - elites`` children are produced one per parent pair. Each parent
  is drawn (with replacement) by rank-based roulette, eq. (4),
  ``P(k) = 2 (N - k + 1) / (N (N + 1))``, rank ``k = 1`` the fittest;
* arithmetic crossover, eq. (5), with probability ``Pc``:
  ``child = lam p1 + (1 - lam) p2`` with the fitness-proportional weight
  ``lam = f1 / (f1 + f2)``; without crossover the child is a copy of ``p1``;
* boundary mutation: each gene of a child, with probability ``Pm``, is set to its
  lower or its upper bound (each with probability 1/2);
* after mutation ``mu_s > mu_k`` is enforced: a violating ``mu_s`` is redrawn
  uniformly in ``(max(mu_k, lo_s), hi_s]`` (if that interval is empty, ``mu_k`` is
  redrawn in ``[lo_k, mu_s)``);
* stop after ``T`` generations or at the convergence criterion: the best SSR has
  improved by less than ``stall_rtol`` (relative) over the last
  ``stall_generations`` generations (0 disables it).

:func:`run_ga` runs the whole GA in one compiled loop (:func:`_ga_compiled`, numba): the
objective of every individual through the registry's compiled law
(:func:`brakefiv.laws.law_jit`), sorting, selection, crossover, mutation and repair, drawing
its uniforms from the caller's generator in the order of the loop below (numba's
``Generator.random`` is numpy's stream). :func:`run_ga_numpy` is the same GA vectorised over
the population in numpy (one ``(N, n)`` model evaluation per generation; also the path of a
model without a compiled law), :func:`run_ga_reference` the per-individual Python loop. All
three consume the same random numbers in the same order; they differ only in the rounding of
the objective (the compiled law's ``exp``/``tanh`` and a sequential sum instead of numpy's
pairwise one), so their trajectories agree until a near-tie of two individuals' SSR sorts
differently; a test ties them together and the benchmark (``benchmarks/bench_ga.py``)
compares their CPU times (docs/performance.md).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from typing import Any

import numba
import numpy as np
from numpy.typing import ArrayLike, NDArray

from brakefiv.errors import ConfigError
from brakefiv.identify.models import FrictionModel
from brakefiv.laws import KERNEL_CODES, LAWS, law_jit, stribeck_jit

__all__ = [
    "GAConfig",
    "GAResult",
    "boundary_mutation",
    "config_dict",
    "crossover",
    "population_ssr",
    "rank_probabilities",
    "repair_order",
    "run_ga",
    "run_ga_numpy",
    "run_ga_reference",
    "select",
]

Array = NDArray[np.float64]

_TINY = 1e-300


@dataclass(frozen=True)
class GAConfig:
    """GA settings; defaults are paper A's (N = 100, 5 elites, Pc = 0.8, Pm = 0.05, T = 2000)."""

    population: int = 100
    generations: int = 2000
    elites: int = 5
    crossover_rate: float = 0.8
    mutation_rate: float = 0.05
    stall_generations: int = 200
    stall_rtol: float = 1e-4

    def __post_init__(self) -> None:
        if self.population < 2:
            raise ConfigError(f"identify.ga.population must be >= 2, got {self.population}")
        if not 0 <= self.elites < self.population:
            raise ConfigError(
                f"identify.ga.elites must be in [0, population), got {self.elites} (N={self.population})"
            )
        if self.generations < 0:
            raise ConfigError(f"identify.ga.generations must be >= 0, got {self.generations}")
        for name in ("crossover_rate", "mutation_rate"):
            x = getattr(self, name)
            if not 0.0 <= x <= 1.0:
                raise ConfigError(f"identify.ga.{name} must be in [0, 1], got {x}")

    @classmethod
    def from_dict(cls, d: dict[str, Any] | None) -> GAConfig:
        known = set(cls.__dataclass_fields__)
        bad = set(d or {}) - known
        if bad:
            raise ConfigError(f"identify.ga: unknown keys {sorted(bad)}")
        return cls(**(d or {}))


@dataclass
class GAResult:
    """Outcome of one GA run.

    ``history`` is the best SSR at every generation (index 0 = initial population),
    ``evaluations`` the number of SSR evaluations (model calls per individual).
    """

    params: Array
    ssr: float
    history: list[float]
    generations: int
    evaluations: int
    converged: bool
    population: Array = field(repr=False)
    population_ssr: Array = field(repr=False)

    def to_dict(self, model: FrictionModel) -> dict[str, Any]:
        return {
            "params": model.as_dict(self.params),
            "ssr": float(self.ssr),
            "generations": int(self.generations),
            "evaluations": int(self.evaluations),
            "converged": bool(self.converged),
            "history": [float(x) for x in self.history],
        }


# ------------------------------------------------------------------ operators
def rank_probabilities(n: int) -> Array:
    """Selection probabilities of paper A eq. (4) for ranks ``k = 1..n`` (best first)."""
    k = np.arange(1, n + 1, dtype=float)
    return 2.0 * (n - k + 1.0) / (n * (n + 1.0))


def select(u: ArrayLike, probs: ArrayLike) -> NDArray[np.intp]:
    """Roulette wheel: map uniforms ``u`` in [0, 1) to ranks (0-based) with ``probs``."""
    c = np.cumsum(np.asarray(probs, dtype=float))
    c[-1] = 1.0
    idx = np.searchsorted(c, np.asarray(u, dtype=float), side="right")
    return np.minimum(idx, c.size - 1)


def crossover(p1: ArrayLike, p2: ArrayLike, f1: ArrayLike, f2: ArrayLike, do: ArrayLike) -> Array:
    """Arithmetic crossover, eq. (5): ``lam p1 + (1 - lam) p2``, ``lam = f1/(f1+f2)``.

    ``do`` (bool per child) says whether crossover happens; otherwise the child is ``p1``.
    Works row-wise on ``(m, k)`` arrays or on single ``(k,)`` individuals.
    """
    p1 = np.asarray(p1, dtype=float)
    p2 = np.asarray(p2, dtype=float)
    f1 = np.asarray(f1, dtype=float)
    f2 = np.asarray(f2, dtype=float)
    lam = (f1 / (f1 + f2))[..., None] if p1.ndim > 1 else f1 / (f1 + f2)
    child = lam * p1 + (1.0 - lam) * p2
    do = np.asarray(do, dtype=bool)
    return np.where(do[..., None] if p1.ndim > 1 else do, child, p1)


def boundary_mutation(
    x: ArrayLike, lo: ArrayLike, hi: ArrayLike, u_mut: ArrayLike, u_side: ArrayLike, rate: float
) -> Array:
    """Boundary mutation: gene ``j`` with ``u_mut < rate`` becomes ``lo_j`` (``u_side < 0.5``) or ``hi_j``."""
    x = np.asarray(x, dtype=float)
    mut = np.asarray(u_mut) < rate
    side = np.where(np.asarray(u_side) < 0.5, np.asarray(lo, float), np.asarray(hi, float))
    return np.where(mut, side, x)


def repair_order(x: ArrayLike, lo: ArrayLike, hi: ArrayLike, model: FrictionModel, u: ArrayLike) -> Array:
    """Enforce the model's order constraints (``mu_s > mu_k``) after mutation.

    A violating greater parameter ``g`` is redrawn in ``(max(l, lo_g), hi_g]`` where
    ``l`` is the lesser parameter; if that interval is empty, ``l`` is redrawn in
    ``[lo_l, g)``. ``u`` holds one uniform in [0, 1) per individual.
    """
    x = np.array(x, dtype=float, copy=True)
    lo = np.asarray(lo, dtype=float)
    hi = np.asarray(hi, dtype=float)
    one = x.ndim == 1
    xx = x[None, :] if one else x
    uu = np.atleast_1d(np.asarray(u, dtype=float))
    w = 1.0 - uu  # in (0, 1]
    for gname, lname in model.greater:
        g, le = model.index(gname), model.index(lname)
        bad = xx[:, g] <= xx[:, le]
        if not np.any(bad):
            continue
        a = np.maximum(xx[:, le], lo[g])
        can = hi[g] > a
        fix_g = bad & can
        xx[fix_g, g] = a[fix_g] + (hi[g] - a[fix_g]) * w[fix_g]
        fix_l = bad & ~can
        if np.any(fix_l):
            b = np.minimum(xx[fix_l, g], hi[le])
            xx[fix_l, le] = lo[le] + (b - lo[le]) * (1.0 - w[fix_l])
    return xx[0] if one else xx


def population_ssr(model: FrictionModel, pop: Array, v: Array, mu: Array) -> Array:
    """SSR of eq. (3) for every individual of ``pop`` (``(P, k)``) at once."""
    r = model(pop, v) - mu
    return np.sum(r * r, axis=1)


def _check_data(model: FrictionModel, v: ArrayLike, mu: ArrayLike) -> tuple[Array, Array]:
    v = np.ascontiguousarray(v, dtype=float).ravel()
    mu = np.ascontiguousarray(mu, dtype=float).ravel()
    if v.shape != mu.shape:
        raise ValueError(f"velocity and mu differ in length ({v.size} vs {mu.size})")
    if not (np.all(np.isfinite(v)) and np.all(np.isfinite(mu))):
        raise ValueError("velocity and mu must be finite")
    if v.size < model.k:
        raise ValueError(f"{v.size} data points are fewer than the {model.k} parameters of {model.name}")
    return v, mu


def _converged(history: list[float], cfg: GAConfig) -> bool:
    s = cfg.stall_generations
    if s <= 0 or len(history) <= s:
        return False
    old, new = history[-1 - s], history[-1]
    return old - new <= cfg.stall_rtol * max(old, _TINY)


# ------------------------------------------------------------------ GA
def run_ga(
    model: FrictionModel,
    v: ArrayLike,
    mu: ArrayLike,
    cfg: GAConfig,
    rng: np.random.Generator,
    bounds: tuple[ArrayLike, ArrayLike] | None = None,
) -> GAResult:
    """Paper A's GA in one compiled loop (module docstring); :func:`run_ga_numpy` for a model
    without a compiled law.

    Parameters
    ----------
    model
        friction law (``models.MODELS``).
    v, mu
        sliding speed [m s-1] and measured friction coefficient [1] (1-D, finite).
    cfg
        GA settings.
    rng
        random generator (``brakefiv.seeds.rng``); advanced as by :func:`run_ga_numpy`.
    bounds
        ``(lo, hi)``; default the model's ``[L, L + U]``.
    """
    code = compiled_code(model)
    if code is None:
        return run_ga_numpy(model, v, mu, cfg, rng, bounds)
    v, mu = _check_data(model, v, mu)
    lo, hi = (np.ascontiguousarray(b, dtype=float) for b in (bounds or model.bounds()))
    pairs = np.array([(model.index(g), model.index(le)) for g, le in model.greater], dtype=np.int64).reshape(
        -1, 2
    )
    pop, s, hist, gen, evals, conv = _ga_compiled(
        code,
        lo,
        hi,
        v,
        mu,
        rng,
        cfg.population,
        cfg.generations,
        cfg.elites,
        float(cfg.crossover_rate),
        float(cfg.mutation_rate),
        cfg.stall_generations,
        float(cfg.stall_rtol),
        pairs,
    )
    return GAResult(
        params=pop[0].copy(),
        ssr=float(s[0]),
        history=hist.tolist(),
        generations=int(gen),
        evaluations=int(evals),
        converged=bool(conv),
        population=pop,
        population_ssr=s,
    )


def compiled_code(model: FrictionModel) -> int | None:
    """The compiled-law code of ``model`` (:data:`brakefiv.laws.KERNEL_CODES`), or None when its
    function is not the registry law's (then only the numpy GA evaluates it)."""
    law = LAWS.get(model.name)
    if law is None or model.func is not law.func or model.name not in KERNEL_CODES:
        return None
    return KERNEL_CODES[model.name]


def run_ga_numpy(
    model: FrictionModel,
    v: ArrayLike,
    mu: ArrayLike,
    cfg: GAConfig,
    rng: np.random.Generator,
    bounds: tuple[ArrayLike, ArrayLike] | None = None,
) -> GAResult:
    """The same GA vectorised over the population in numpy (one ``(N, n)`` model evaluation
    per generation); parameters as :func:`run_ga`."""
    return _ga(model, v, mu, cfg, rng, bounds, vectorised=True)


def run_ga_reference(
    model: FrictionModel,
    v: ArrayLike,
    mu: ArrayLike,
    cfg: GAConfig,
    rng: np.random.Generator,
    bounds: tuple[ArrayLike, ArrayLike] | None = None,
) -> GAResult:
    """Same GA with a Python loop over individuals (slow reference for tests and benchmark)."""
    return _ga(model, v, mu, cfg, rng, bounds, vectorised=False)


def _ga(
    model: FrictionModel,
    v: ArrayLike,
    mu: ArrayLike,
    cfg: GAConfig,
    rng: np.random.Generator,
    bounds: tuple[ArrayLike, ArrayLike] | None,
    vectorised: bool,
) -> GAResult:
    v, mu = _check_data(model, v, mu)
    lo, hi = (np.asarray(b, dtype=float) for b in (bounds or model.bounds()))
    n_pop, k, n_el = cfg.population, model.k, cfg.elites
    m = n_pop - n_el
    probs = rank_probabilities(n_pop)

    def evaluate(pop: Array) -> Array:
        if vectorised:
            return population_ssr(model, pop, v, mu)
        out = np.empty(pop.shape[0])
        for i in range(pop.shape[0]):
            r = model(pop[i], v) - mu
            out[i] = np.sum(r * r)
        return out

    # eq. (2): theta_i = L + U o R_i
    pop = lo + (hi - lo) * rng.random((n_pop, k))
    pop = repair_order(pop, lo, hi, model, rng.random(n_pop))
    s = evaluate(pop)
    evals = n_pop
    history: list[float] = []
    converged = False
    gen = 0
    while True:
        order = np.argsort(s, kind="stable")
        pop, s = pop[order], s[order]
        history.append(float(s[0]))
        if gen >= cfg.generations:
            break
        if _converged(history, cfg):
            converged = True
            break
        gen += 1
        fit = 1.0 / np.maximum(s, _TINY)
        u_sel = rng.random((m, 2))
        u_x = rng.random(m)
        u_mut = rng.random((m, k))
        u_side = rng.random((m, k))
        u_rep = rng.random(m)
        if vectorised:
            idx = select(u_sel, probs)
            i1, i2 = idx[:, 0], idx[:, 1]
            child = crossover(pop[i1], pop[i2], fit[i1], fit[i2], u_x < cfg.crossover_rate)
            child = boundary_mutation(child, lo, hi, u_mut, u_side, cfg.mutation_rate)
            child = repair_order(child, lo, hi, model, u_rep)
        else:
            child = np.empty((m, k))
            for j in range(m):
                a, b = (int(q) for q in select(u_sel[j], probs))
                c = crossover(pop[a], pop[b], fit[a], fit[b], u_x[j] < cfg.crossover_rate)
                c = boundary_mutation(c, lo, hi, u_mut[j], u_side[j], cfg.mutation_rate)
                child[j] = repair_order(c, lo, hi, model, u_rep[j])
        s_child = evaluate(child)
        evals += m
        pop = np.concatenate([pop[:n_el], child])
        s = np.concatenate([s[:n_el], s_child])
    return GAResult(
        params=pop[0].copy(),
        ssr=float(s[0]),
        history=history,
        generations=gen,
        evaluations=evals,
        converged=converged,
        population=pop,
        population_ssr=s,
    )


@numba.njit(cache=True)
def _ssr_compiled(code, pop, v, mu, out, start):
    """SSR of eq. (3) of rows ``start:`` of ``pop`` into ``out`` (sequential sum over points; a
    NaN SSR counts as +inf, the worst rank)."""
    for i in range(start, pop.shape[0]):
        p = pop[i]
        acc = 0.0
        if code == 0 or code == 1:  # eq. (1) (+ c_v v): the law's dispatch hoisted out of the points
            mk, ms, a, b = p[0], p[1], p[2], p[3]
            cv = p[4] if code == 1 else 0.0
            for j in range(v.size):
                r = stribeck_jit(v[j], mk, ms, a, b) + cv * v[j] - mu[j]
                acc += r * r
        else:
            for j in range(v.size):
                r = law_jit(code, v[j], p, 0) - mu[j]
                acc += r * r
        out[i] = acc if acc == acc else np.inf


@numba.njit(cache=True)
def _repair_row(x, lo, hi, pairs, u):
    """:func:`repair_order` of one individual ``x`` (in place) with its uniform ``u``."""
    w = 1.0 - u
    for q in range(pairs.shape[0]):
        g, le = pairs[q, 0], pairs[q, 1]
        if x[g] > x[le]:
            continue
        a = max(x[le], lo[g])
        if hi[g] > a:
            x[g] = a + (hi[g] - a) * w
        else:
            b = min(x[g], hi[le])
            x[le] = lo[le] + (b - lo[le]) * (1.0 - w)


@numba.njit(cache=True)
def _ga_compiled(code, lo, hi, v, mu, rng, n_pop, generations, n_el, pc, pm, stall, stall_rtol, pairs):
    """The loop of :func:`_ga` compiled, every individual through :func:`law_jit`; the uniforms
    are drawn from ``rng`` in the same order and shapes. A child that is its first parent bit
    for bit (no crossover, no effective mutation or repair: about a sixth of them with paper
    A's rates) takes its parent's SSR instead of a new evaluation: the same number, so the
    count ``evaluations`` keeps counting it as the other GAs do. Returns (sorted population,
    its SSR, history, generations, evaluations, converged)."""
    k = lo.size
    m = n_pop - n_el
    # eq. (4) as a cumulative table (select)
    c = np.empty(n_pop)
    acc = 0.0
    for r in range(n_pop):
        acc += 2.0 * (n_pop - (r + 1) + 1.0) / (n_pop * (n_pop + 1.0))
        c[r] = acc
    c[n_pop - 1] = 1.0
    # eq. (2)
    u0 = rng.random((n_pop, k))
    pop = np.empty((n_pop, k))
    for i in range(n_pop):
        for j in range(k):
            pop[i, j] = lo[j] + (hi[j] - lo[j]) * u0[i, j]
    u_rep0 = rng.random(n_pop)
    for i in range(n_pop):
        _repair_row(pop[i], lo, hi, pairs, u_rep0[i])
    s = np.empty(n_pop)
    _ssr_compiled(code, pop, v, mu, s, 0)
    evals = n_pop
    hist = np.empty(generations + 1)
    nh = 0
    converged = False
    gen = 0
    nxt = np.empty((n_pop, k))
    s_nxt = np.empty(n_pop)
    fit = np.empty(n_pop)
    work = np.empty((m, k))  # the children that need an evaluation
    s_work = np.empty(m)
    slot = np.empty(m, dtype=np.int64)
    while True:
        order = np.argsort(s, kind="mergesort")
        for i in range(n_pop):
            nxt[i] = pop[order[i]]
            s_nxt[i] = s[order[i]]
        pop, nxt = nxt, pop
        s, s_nxt = s_nxt, s
        hist[nh] = s[0]
        nh += 1
        if gen >= generations:
            break
        if stall > 0 and nh > stall:
            old, new = hist[nh - 1 - stall], hist[nh - 1]
            if old - new <= stall_rtol * max(old, _TINY):
                converged = True
                break
        gen += 1
        for i in range(n_pop):
            fit[i] = 1.0 / max(s[i], _TINY)
        u_sel = rng.random((m, 2))
        u_x = rng.random(m)
        u_mut = rng.random((m, k))
        u_side = rng.random((m, k))
        u_rep = rng.random(m)
        for i in range(n_el):
            nxt[i] = pop[i]
            s_nxt[i] = s[i]
        nnew = 0
        for jc in range(m):
            i1 = min(np.searchsorted(c, u_sel[jc, 0], side="right"), n_pop - 1)
            i2 = min(np.searchsorted(c, u_sel[jc, 1], side="right"), n_pop - 1)
            child = work[nnew]
            same = True  # the child is its first parent, bit for bit
            if u_x[jc] < pc:
                lam = fit[i1] / (fit[i1] + fit[i2])
                for j in range(k):
                    child[j] = lam * pop[i1, j] + (1.0 - lam) * pop[i2, j]
                    same = same and child[j] == pop[i1, j]
            else:
                for j in range(k):
                    child[j] = pop[i1, j]
            for j in range(k):
                if u_mut[jc, j] < pm:
                    child[j] = lo[j] if u_side[jc, j] < 0.5 else hi[j]
                    same = same and child[j] == pop[i1, j]
            _repair_row(child, lo, hi, pairs, u_rep[jc])
            for j in range(k):
                same = same and child[j] == pop[i1, j]
                nxt[n_el + jc, j] = child[j]
            if same:  # an unchanged copy keeps its parent's SSR (no evaluation: the same number)
                s_nxt[n_el + jc] = s[i1]
            else:
                slot[nnew] = n_el + jc
                nnew += 1
        _ssr_compiled(code, work[:nnew], v, mu, s_work, 0)
        for q in range(nnew):
            s_nxt[slot[q]] = s_work[q]
        evals += m
        pop, nxt = nxt, pop
        s, s_nxt = s_nxt, s
    return pop, s, hist[:nh].copy(), gen, evals, converged


def config_dict(cfg: GAConfig) -> dict[str, Any]:
    """GA settings as a plain dict (written next to results)."""
    return asdict(cfg)
