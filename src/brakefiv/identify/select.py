"""Selection of a friction law as a system-identification tool does it (beyond paper A).

For a record ``(v, y)`` in file order (optional run labels), :func:`select_law`

1. estimates the noise once, without any law (:mod:`brakefiv.identify.noise`: AR(1) in file
   order from the deviations of a saturated model), so that every law meets the same noise;
2. fits every candidate of :func:`brakefiv.identify.candidates.lattice` (the registry's laws and
   the nested forms their limits give) by generalised least squares (whitened residuals) from
   several starts. **Convergence** is agreement: at least ``min_agree`` starts end within
   ``agree_deviance`` of the best whitened deviance (a fit found once is not confirmed);
3. tests every **limit** of a candidate's law with a likelihood-ratio test against the reduced
   form (``D = n ln(S_reduced / S)``, chi2 with the difference in free parameters; one degree of
   freedom on a boundary of the parameter space: half the chi2_1 tail). A reduction the data do
   not reject (``p >= alpha_limit``) is a **finding** ("F_s -> F_c: no Stribeck hump"), and the
   candidate is superseded by its reduced form. A parameter on a bound of its box is a finding
   when the bound is such a limit and the reduction is accepted, a physical bound (a level at
   0), or else a failure: a binding bound that is no physical limit, or a limit the data reject;
4. judges **adequacy** by the residual structure against the noise: the lack-of-fit F-test and
   the runs test of :mod:`brakefiv.identify.noise` at ``alpha_adequacy`` each. R2 is reported,
   it decides nothing;
5. among the candidates that pass (converged, identifiable, no failing bound, adequate, not
   superseded), takes the best held-out error over ``folds`` folds of whole runs (a ``run``
   column) or of ``blocks`` contiguous blocks (dealt to the folds in turn), and then the
   **simplest** candidate whose held-out error is within one standard error of the best's
   (``one_se = "fold"``: the standard error of the best law's held-out error from its spread over
   the folds, the classic rule; ``"paired"``: of each law's per-fold excess over the best, which
   cancels the noise the folds share and keeps small real terms more often); a tie in size goes
   to the lower held-out error. The other rule's choice is reported beside it, and AIC and BIC;
6. gives the selected law's profile-likelihood 95 % intervals (whitened deviance; the hump
   height and the hump parameter itself included) and one verdict line a user can paste.

Physical semantics come from the laws' limits: a ``hump`` limit at another parameter makes the
fit use the excess ``F_s - F_c >= 0`` (eq. (1) with ``mu_k > mu_s`` is not a Stribeck law), and
:meth:`Candidate.terms` says whether a hump, a viscous term and a tanh regularisation are in a form.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from brakefiv.errors import ConfigError
from brakefiv.identify.candidates import Candidate, Coord, Scale, lattice, reduce
from brakefiv.identify.noise import PRECISION, NoiseModel, lack_of_fit, noise_model, runs_test
from brakefiv.laws import LIMIT_TERMS, Friction, Limit, param_unit

__all__ = [
    "ONE_SE_RULE",
    "CandidateFit",
    "SelectSettings",
    "Selection",
    "contiguous_blocks",
    "fit_candidate",
    "select_law",
]

Array = NDArray[np.float64]

CHI2_1_95 = 3.841458820694124
SCREEN_POINTS = 400
"""Points of the subsample on which the starts of a candidate are screened (records > 800 points)."""
SCREEN_KEEP = 3
"""Best screened starts polished on all points (their agreement is the convergence check)."""
EXTRA_STARTS = 4
"""Starts drawn over the box when the best fit was reached from one start only."""


@dataclass(frozen=True)
class SelectSettings:
    """Settings of :func:`select_law` (CLI options and the ``identify.select`` config).

    ``folds``, ``blocks``: the held-out split; ``alpha_adequacy``: level of each adequacy test;
    ``alpha_limit``: level of the likelihood-ratio tests of the limits; ``agree_deviance``:
    starts whose whitened deviance is within this of the best agree; ``min_agree``: starts that
    must agree; ``bound_rtol``: a coordinate within this fraction of its box width of a bound is
    on it; ``profile_steps``: profile-likelihood steps per side; ``seed``: of the extra starts;
    ``one_se``: the standard error of the one-standard-error rule, ``"fold"`` (of the best law's
    held-out error, from its spread over the folds) or ``"paired"`` (of each law's per-fold
    excess over the best); ``bounds``: ``(parameter, low, high)`` boxes the user gives (``--bounds``, in the
    parameter's units) for every candidate with that parameter as a coordinate; a user bound is
    no physical limit, a fit that ends on it has failed.
    """

    folds: int = 5
    blocks: int = 20
    alpha_adequacy: float = 0.01
    alpha_limit: float = 0.05
    agree_deviance: float = 0.1
    min_agree: int = 2
    bound_rtol: float = 1e-4
    profile_steps: int = 30
    seed: int = 0
    one_se: str = "fold"
    bounds: tuple[tuple[str, float, float], ...] = ()

    def __post_init__(self) -> None:
        checks = [
            ("folds", self.folds >= 2, "an integer >= 2"),
            ("blocks", self.blocks >= 2, "an integer >= 2"),
            ("alpha_adequacy", 0.0 < self.alpha_adequacy < 0.5, "in (0, 0.5)"),
            ("alpha_limit", 0.0 < self.alpha_limit < 0.5, "in (0, 0.5)"),
            ("agree_deviance", self.agree_deviance > 0, "> 0"),
            ("min_agree", self.min_agree >= 1, ">= 1"),
            ("bound_rtol", 0.0 <= self.bound_rtol < 0.1, "in [0, 0.1)"),
            ("profile_steps", self.profile_steps >= 1, ">= 1"),
            ("one_se", self.one_se in ("fold", "paired"), "'fold' or 'paired'"),
        ]
        for name, ok, what in checks:
            if not ok:
                raise ConfigError(f"identify.select.{name} must be {what}, got {getattr(self, name)!r}")

    @classmethod
    def from_dict(cls, d: dict[str, Any] | None) -> SelectSettings:
        d = dict(d or {})
        bad = set(d) - set(cls.__dataclass_fields__)
        if bad:
            raise ConfigError(f"identify.select: unknown keys {sorted(bad)}")
        ints = ("folds", "blocks", "min_agree", "profile_steps", "seed")
        conv = {k: (int if k in ints else str if k == "one_se" else float) for k in d}
        return cls(**{k: conv[k](v) for k, v in d.items()})


def contiguous_blocks(n: int, n_blocks: int) -> NDArray[np.int64]:
    """Block index (0 .. n_blocks-1) of each of ``n`` samples in file order, equal sizes."""
    n_blocks = int(max(1, min(n_blocks, n)))
    return (np.arange(n) * n_blocks) // max(n, 1)


# ------------------------------------------------------------------ one candidate
@dataclass
class CandidateFit:
    """The fit of one candidate (whitened least squares from several starts)."""

    cand: Candidate
    z: Array
    theta: Array
    ssr_w: float
    ssr: float
    n: int
    starts: int
    agree: int
    success: bool
    at_bounds: list[tuple[Coord, str, float]]
    unsupported: list[str]
    jac: Array | None = None
    second: Array | None = None  # the best start that did not agree (for warm starts)
    eps: float = 0.0  # floor of the sums of squares (PRECISION at the data's scale)
    gates: dict[str, Any] = field(default_factory=dict)

    @property
    def deviance(self) -> float:
        return self.n * math.log(max(self.ssr_w, 1e-300) / self.n)

    @property
    def aic(self) -> float:
        return self.deviance + 2 * self.cand.k

    @property
    def bic(self) -> float:
        return self.deviance + self.cand.k * math.log(self.n)

    def params(self) -> dict[str, float]:
        return {n: float(x) for n, x in zip(self.cand.law.names, self.theta, strict=True)}


def _box(
    cand: Candidate, scale: Scale, coords: tuple[Coord, ...], s: SelectSettings
) -> tuple[Array, Array, set[str]]:
    """The candidate's box narrowed by the user's bounds (``SelectSettings.bounds``), and the
    coordinates the user bounded."""
    lo, hi = cand.box(scale, coords)
    user = set()
    for name, a, b in s.bounds:
        for i, c in enumerate(coords):
            if c.param == name and c.kind not in ("excess", "deficit"):
                lo[i], hi[i] = (math.log(max(a, 1e-300)), math.log(max(b, 1e-300))) if c.log else (a, b)
                user.add(name)
    return lo, hi, user


def _solve(cand: Candidate, coords, v, y, nm: NoiseModel, z0, lo, hi, max_nfev=None, fixed=None):
    from scipy.optimize import least_squares

    fixed = fixed or {}
    free = np.array([i for i in range(len(coords)) if i not in fixed], dtype=int)
    full = np.asarray(z0, dtype=float).copy()
    for i, x in fixed.items():
        full[i] = x

    def res(zf: Array) -> Array:
        z = full.copy()
        z[free] = zf
        return nm.whiten(cand(z, v, coords) - y)

    eps = 1e-9 * (hi - lo)
    x0 = np.clip(full[free], lo[free] + eps[free], hi[free] - eps[free])
    if free.size == 0:
        r = res(x0)
        return full, float(r @ r), None
    sol = least_squares(res, x0, bounds=(lo[free], hi[free]), method="trf", x_scale="jac", max_nfev=max_nfev)
    z = full.copy()
    z[free] = sol.x
    return z, float(sol.fun @ sol.fun), sol


def _screened_starts(
    cand: Candidate,
    coords: Any,
    v: Array,
    y: Array,
    nm: NoiseModel,
    z0s: list[Any],
    lo: Array,
    hi: Array,
    max_nfev: int | None,
) -> list[Any]:
    """With many starts and many points: the best ``SCREEN_KEEP`` starts by ordinary least
    squares on an evenly strided subsample (they are polished on all points, and their
    agreement is the convergence check); otherwise ``z0s``."""
    if len(z0s) > SCREEN_KEEP and v.size > 2 * SCREEN_POINTS:
        # screen the starts by ordinary least squares on an evenly strided subsample; polish the
        # best few on all points: their agreement is the convergence check
        idx = np.unique(np.linspace(0, v.size - 1, SCREEN_POINTS).round().astype(np.int64))
        flat = NoiseModel(0.0, nm.sigma, np.ones(idx.size, dtype=bool), nm.groups, nm.ss_sat, idx.size, 0)
        screened = sorted(
            (
                _solve(cand, coords, v[idx], y[idx], flat, z0, lo, hi, max_nfev=max_nfev)[:2][::-1]
                for z0 in z0s
            ),
            key=lambda t: t[0],
        )
        z0s = [z for _, z in screened[:SCREEN_KEEP]]
    return z0s


def _bounds_and_support(
    coords: Any,
    z_best: Array,
    lo: Array,
    hi: Array,
    user: Any,
    settings: SelectSettings,
    sol_best: Any,
) -> tuple[list[tuple[Any, str, float]], list[str], Array | None]:
    """The coordinates that end at a bound of the box (``user`` ones named so), the parameters
    the data do not support (a vanishing Jacobian column away from a bound) and the Jacobian."""
    width = hi - lo
    at = []
    for i, c in enumerate(coords):
        side = "user " if c.param in user else ""
        if z_best[i] - lo[i] <= settings.bound_rtol * width[i]:
            at.append((c, side + "lower", float(lo[i])))
        elif hi[i] - z_best[i] <= settings.bound_rtol * width[i]:
            at.append((c, side + "upper", float(hi[i])))
    unsupported = []
    jac = None
    if sol_best is not None:
        jac = np.asarray(sol_best.jac, dtype=float)
        norms = np.sqrt((jac * jac).sum(axis=0))
        top = float(norms.max()) if norms.size else 0.0
        bound_set = {c.param for c, _, _ in at}
        for i, c in enumerate(coords):
            if c.param not in bound_set and norms[i] <= 1e-7 * max(top, 1e-300):
                unsupported.append(c.param)
    return at, unsupported, jac


def fit_candidate(
    cand: Candidate,
    v: ArrayLike,
    y: ArrayLike,
    nm: NoiseModel,
    scale: Scale,
    settings: SelectSettings = SelectSettings(),
    starts: Sequence[ArrayLike] | None = None,
    max_nfev: int | None = None,
) -> CandidateFit:
    """Whitened least squares of ``cand`` from several starts; convergence by their agreement."""
    v = np.asarray(v, dtype=float)
    y = np.asarray(y, dtype=float)
    coords = cand.coords()
    lo, hi, user = _box(cand, scale, coords, settings)
    z0s = list(starts) if starts is not None else cand.starts(v, y, scale, seed=settings.seed)
    z0s = _screened_starts(cand, coords, v, y, nm, z0s, lo, hi, max_nfev)
    results = []
    for z0 in z0s:
        z, s, sol = _solve(cand, coords, v, y, nm, z0, lo, hi, max_nfev=max_nfev)
        results.append((s, z, sol))
    n = v.size

    eps = n * (PRECISION * scale.y) ** 2  # residuals at the precision of the data's scale

    def agreement() -> tuple[list[float], int]:
        results.sort(key=lambda t: t[0])
        s0 = results[0][0] + eps
        dev = [n * math.log((s + eps) / s0) for s, _, _ in results]
        return dev, sum(d <= settings.agree_deviance for d in dev)

    dev, agree = agreement()
    if agree < settings.min_agree and starts is None:
        # found once: more starts, drawn over the box, before the fit is called unconfirmed
        rng = np.random.default_rng(settings.seed + 7919)
        for _ in range(EXTRA_STARTS):
            z0 = lo + (hi - lo) * rng.uniform(0.05, 0.95, lo.size)
            for i, c in enumerate(coords):
                if not c.log:  # levels and slopes: within the data's scale, not the wide box
                    z0[i] = results[0][1][i] * rng.uniform(0.5, 1.5)
            z, s, sol = _solve(cand, coords, v, y, nm, z0, lo, hi, max_nfev=max_nfev)
            results.append((s, z, sol))
        dev, agree = agreement()
    s_best, z_best, sol_best = results[0]
    second = next((z for (s, z, _), d in zip(results, dev, strict=True) if d > settings.agree_deviance), None)
    at, unsupported, jac = _bounds_and_support(coords, z_best, lo, hi, user, settings, sol_best)
    theta = cand.theta(z_best, coords)
    raw = cand(z_best, v, coords) - y
    return CandidateFit(
        cand=cand,
        z=z_best,
        theta=theta,
        ssr_w=s_best,
        ssr=float(raw @ raw),
        n=n,
        starts=len(results),
        agree=agree,
        success=bool(sol_best is None or sol_best.status > 0),
        at_bounds=at,
        unsupported=unsupported,
        jac=jac,
        second=second,
        eps=eps,
    )


# ------------------------------------------------------------------ limits and gates
def _limit_text(lim: Limit) -> str:
    at = {"0": "0", "inf": "infinity"}.get(lim.at, lim.at)
    return f"{lim.param} -> {at}"


def _lr(full: CandidateFit, red: CandidateFit, lim: Limit) -> dict[str, Any]:
    from scipy.stats import chi2

    df = max(full.cand.k - red.cand.k, 1)
    d = full.n * math.log((red.ssr_w + full.eps) / (full.ssr_w + full.eps))
    d_eff = max(d, 0.0)
    p = float(chi2.sf(d_eff, df))
    boundary = df == 1
    if boundary:  # the limit is on the boundary of the parameter space: a 50:50 mixture
        p = 0.5 * p if d_eff > 0 else 1.0
    return {
        "limit": _limit_text(lim),
        "term": lim.term,
        "meaning": f"no {LIMIT_TERMS[lim.term]}",
        "reduced": red.cand.name,
        "lr": float(d),
        "df": int(df),
        "p": p,
        "boundary_mixture": bool(boundary),
    }


def _side_limit(c: Coord, side: str) -> Limit | str | None:
    if side.startswith("user"):
        return None  # a bound the user set is no physical limit
    return c.lower if side == "lower" else c.upper


def _gates(
    f: CandidateFit, fits: dict[str, CandidateFit], nm: NoiseModel, v: Array, y: Array, s: SelectSettings
):
    """Limits (LR tests), bounds, convergence, identifiability and adequacy of one fit."""
    reductions = []
    for lim in f.cand.applicable():
        red = reduce(f.cand, lim)
        if red.name not in fits or red.k == 0:
            continue
        t = _lr(f, fits[red.name], lim)
        t["accepted"] = bool(t["p"] >= s.alpha_limit)
        reductions.append(t)
    failures: list[str] = []
    findings: list[str] = []
    for c, side, b in f.at_bounds:
        what = _side_limit(c, side)
        prm = f.params()
        if c.kind == "excess":
            where = f"{c.param} - {c.base} = {prm[c.param] - prm[c.base]:.6g} on its {side} bound"  # type: ignore[index]
        else:
            where = f"{c.param} = {prm[c.param]:.6g} on its {side} bound"
        if isinstance(what, Limit):
            t = next((r for r in reductions if r["limit"] == _limit_text(what)), None)
            if t is None or t["accepted"]:
                findings.append(
                    f"{where}: the limit {_limit_text(what)} ({t['meaning'] if t else what.term})"
                )
            else:
                failures.append(
                    f"{where} (the limit {_limit_text(what)}), but the reduced form {t['reduced']} "
                    f"fits worse (LR {t['lr']:.3g}, p = {t['p']:.2g}): the box binds"
                )
        elif what == "physical":
            findings.append(f"{where}: the physical limit {c.param} >= 0")
        else:
            failures.append(
                f"{where} {math.exp(b) if c.log else b:.6g}, which is no physical limit"
                + (" (--bounds)" if side.startswith("user") else "")
            )
    hump = f.cand.hump()
    if hump is not None:
        prm = f.params()
        for a, b in hump.requires:
            if a in prm and b in prm and not prm[a] > prm[b]:
                failures.append(
                    f"not a Stribeck hump: {a} = {prm[a]:.4g} <= {b} = {prm[b]:.4g} (the law's hump needs "
                    f"{a} > {b}; {hump.param} is never approached)"
                )
    if f.agree < s.min_agree:
        failures.append(
            f"not converged: {f.agree} of {f.starts} starts reached the best fit (need {s.min_agree})"
        )
    if not f.success:
        failures.append("the optimiser did not converge")
    if f.unsupported:
        acc = [t for t in reductions if t["accepted"]]
        what = f"no sensitivity to {', '.join(f.unsupported)}"
        if acc:  # the fit went to a limit without reaching the box: it is its reduced form
            findings.append(f"{what}: the fit is its reduced form {acc[0]['reduced']} ({acc[0]['meaning']})")
        else:
            failures.append(f"not identifiable from these data: {what}")
    w = nm.whiten(f.cand(f.z, v) - y)
    lof = lack_of_fit(nm, f.ssr_w, f.cand.k)
    runs = runs_test(v, w)
    inadequate = []
    if lof["checked"] and lof["p"] < s.alpha_adequacy:
        inadequate.append(f"lack of fit: F = {lof['F']:.3g}, p = {lof['p']:.2g} < {s.alpha_adequacy:g}")
    if runs["checked"] and runs["p"] < s.alpha_adequacy:
        inadequate.append(
            f"residual runs: {runs['runs']} runs in velocity order, {runs['expected']:.1f} expected, "
            f"p = {runs['p']:.2g} < {s.alpha_adequacy:g}"
        )
    f.gates = {
        "reductions": reductions,
        "findings": findings,
        "failures": failures,
        "adequacy": {"lack_of_fit": lof, "runs": runs, "adequate": not inadequate, "reasons": inadequate},
        "sound": not failures,
    }


# ------------------------------------------------------------------ held-out error
def _units(n: int, runs: ArrayLike | None, blocks: int) -> tuple[NDArray[np.int64], str]:
    if runs is not None:
        labels, inv = np.unique(np.asarray(runs), return_inverse=True)
        if labels.size >= 2:
            return inv.astype(np.int64), "run"
    return contiguous_blocks(n, blocks), "contiguous block"


def _subset_noise(nm: NoiseModel, mask: NDArray[np.bool_]) -> NoiseModel:
    idx = np.flatnonzero(mask)
    starts = nm.starts[idx].copy()
    if idx.size:
        starts[0] = True
        starts[1:] |= np.diff(idx) != 1
    return NoiseModel(nm.phi, nm.sigma, starts, nm.groups, nm.ss_sat, int(idx.size), 0, nm.floor)


def _heldout(
    fits: list[CandidateFit],
    v: Array,
    y: Array,
    nm: NoiseModel,
    scale: Scale,
    unit: NDArray[np.int64],
    s: SelectSettings,
) -> dict[str, dict[str, Any]]:
    n_units = int(unit.max()) + 1
    k_folds = int(min(s.folds, n_units))
    fold = unit % k_folds
    out = {}
    for f in fits:
        per_fold = []
        sq = np.full(v.size, np.nan)
        for j in range(k_folds):
            tr, te = fold != j, fold == j
            if tr.sum() <= f.cand.k or not te.any():
                continue
            z0s = [f.z] + ([f.second] if f.second is not None else [])
            g = fit_candidate(f.cand, v[tr], y[tr], _subset_noise(nm, tr), scale, s, starts=z0s)
            r = f.cand(g.z, v[te]) - y[te]
            sq[te] = r * r
            per_fold.append(float(np.mean(r * r)))
        pf = np.array(per_fold)
        out[f.cand.name] = {
            "mse": float(np.nanmean(sq)),
            "fold_mse": [float(x) for x in pf],
            "se": float(np.std(pf, ddof=1) / math.sqrt(pf.size)) if pf.size > 1 else float("inf"),
        }
    return out


# ------------------------------------------------------------------ intervals
def _coord_se_at(
    cand: Candidate, coords, v: Array, y: Array, nm: NoiseModel, z: Array, ssr: float, n: int
) -> Array:
    """Gauss-Newton standard errors of the coordinates at ``z`` (whitened, central differences)."""
    k = len(coords)
    jac = np.empty((v.size, k))
    for i in range(k):
        h = 1e-6 * max(abs(z[i]), 1.0)
        zp, zm = z.copy(), z.copy()
        zp[i] += h
        zm[i] -= h
        jac[:, i] = (nm.whiten(cand(zp, v, coords)) - nm.whiten(cand(zm, v, coords))) / (2 * h)
    cov = np.linalg.pinv(jac.T @ jac) * ssr / max(n - k, 1)
    return np.sqrt(np.clip(np.diag(cov), 0.0, None))


def _profile_end(
    deviance: Any, z_opt: Array, j: int, lo: Array, hi: Array, step0: float, direction: int, steps: int
) -> tuple[float, bool]:
    """Where the profile deviance of coordinate ``j`` crosses chi2_1(0.95) in ``direction``
    (steps growing by 1.6 from ``step0``, the crossing bracketed and interpolated in sqrt(D));
    ``(box end, True)`` when it does not cross before the box or within ``steps``."""
    z = z_opt.copy()
    x, prev_x, prev_d, prev_z = float(z_opt[j]), float(z_opt[j]), 0.0, z_opt.copy()
    h, end, is_open = step0, (lo[j] if direction < 0 else hi[j]), True
    for _ in range(steps):
        x_new = x + direction * h
        hit = x_new <= lo[j] if direction < 0 else x_new >= hi[j]
        if hit:
            x_new = float(lo[j] if direction < 0 else hi[j])
        d, z = deviance(x_new, z)
        if d >= CHI2_1_95:
            # bracket the crossing more tightly, then interpolate sqrt(D) (linear near a
            # quadratic optimum; a linear interpolation of D across a long step falls short)
            for _ in range(4):
                if d <= 2.0 * CHI2_1_95:
                    break
                mid = 0.5 * (prev_x + x_new)
                dm, zm = deviance(mid, prev_z)
                if dm >= CHI2_1_95:
                    x_new, d = mid, dm
                else:
                    prev_x, prev_d, prev_z = mid, dm, zm
            a, b = math.sqrt(max(prev_d, 0.0)), math.sqrt(d)
            frac = (math.sqrt(CHI2_1_95) - a) / (b - a) if b > a else 1.0
            end, is_open = prev_x + frac * (x_new - prev_x), False
            break
        if hit:
            break
        prev_x, prev_d, prev_z, x = x_new, d, z.copy(), x_new
        h *= 1.6
    else:
        end, is_open = x, True
    return end, is_open


def profile_intervals(
    f: CandidateFit, v: Array, y: Array, nm: NoiseModel, scale: Scale, s: SelectSettings
) -> dict[str, dict[str, Any]]:
    """Profile-likelihood 95 % intervals of every free law parameter and of the hump height.

    Deviance ``n ln(S(c) / S_min)`` of the whitened fit with the parameter held at ``c``
    (others re-fitted), threshold chi2_1(0.95) = 3.84; an interval that reaches the box is
    open there (its end is the box's).
    """
    cand = f.cand
    out: dict[str, dict[str, Any]] = {}
    hump = cand.hump()
    jobs: list[tuple[str, tuple[Coord, ...], int]] = []
    base = cand.coords()
    for i, c in enumerate(base):
        label = f"{c.param} - {c.base}" if c.kind == "excess" else c.param
        jobs.append((label, base, i))
    if hump is not None:
        alt = cand.coords(primary=hump.param)
        jobs.append((hump.param, alt, next(i for i, c in enumerate(alt) if c.param == hump.param)))
    for label, coords, j in jobs:
        lo, hi, _ = _box(cand, scale, coords, s)
        z_opt = np.clip(cand.z_of(f.theta, coords), lo, hi)
        s_min = max(f.ssr_w, 1e-300)
        c = coords[j]
        width = hi[j] - lo[j]
        se = _coord_se_at(cand, coords, v, y, nm, z_opt, s_min, f.n)[j]
        step0 = float(np.clip(se, 1e-4 * width, 0.05 * width)) if se > 0 else 0.01 * width

        def deviance(
            x: float, z0: Array, coords=coords, j=j, lo=lo, hi=hi, s_min=s_min
        ) -> tuple[float, Array]:
            z0 = z0.copy()
            z0[j] = x
            z1, ss, _ = _solve(cand, coords, v, y, nm, z0, lo, hi, max_nfev=200, fixed={j: x})
            return f.n * math.log(max(ss, 1e-300) / s_min), z1

        ends = {
            direction: _profile_end(deviance, z_opt, j, lo, hi, step0, direction, s.profile_steps)
            for direction in (-1, 1)
        }

        def nat(zv: float, c: Coord = c) -> float:
            return math.exp(zv) if c.log else zv

        out[label] = {
            "value": nat(float(z_opt[j])) if c.kind != "excess" else float(z_opt[j]),
            "low": nat(ends[-1][0]),
            "high": nat(ends[1][0]),
            "open_low": bool(ends[-1][1]),
            "open_high": bool(ends[1][1]),
        }
    return out


# ------------------------------------------------------------------ the selection
@dataclass
class Selection:
    """Result of :func:`select_law`; ``to_dict()`` is its JSON, ``verdict`` its pasteable line."""

    fits: dict[str, CandidateFit]
    noise: NoiseModel
    heldout: dict[str, dict[str, Any]]
    unit: str
    n_units: int
    selected: str | None
    rule: dict[str, Any]
    intervals: dict[str, dict[str, Any]]
    quantity: str
    velocity: str
    r2_pct: float
    settings: SelectSettings

    @property
    def best(self) -> CandidateFit | None:
        return self.fits[self.selected] if self.selected else None

    def friction(self) -> Friction | None:
        """The selected law with its values and units (``params.json``'s law block)."""
        f = self.best
        if f is None:
            return None
        return Friction(f.cand.law, tuple(float(x) for x in f.theta), self.quantity, self.velocity)

    def units(self, cand: Candidate) -> dict[str, str]:
        return {p.name: param_unit(p.kind, self.quantity, self.velocity) for p in cand.law.params}

    @property
    def passed(self) -> bool:
        return self.selected is not None

    def verdict(
        self,
        fit: CandidateFit | None = None,
        intervals: dict[str, dict[str, Any]] | None = None,
        r2_pct: float | None = None,
        phi: float | None = None,
        note: str = "",
    ) -> str:
        """One line: law, parameters with 95 % intervals and units, hump, viscous, adequacy.

        ``fit``, ``intervals``, ``r2_pct``, ``phi``: those of a refit of the selected law on all
        rows (:func:`refit_all`) instead of the selection's; ``note`` is appended.
        """
        f = fit or self.best
        ivs_all = self.intervals if intervals is None else intervals
        if f is None:
            sound = [k for k, g in self.fits.items() if g.gates.get("sound")]
            best = min(sound or self.fits, key=lambda k: self.fits[k].ssr_w)
            g = self.fits[best].gates
            why = "; ".join(g["failures"] + g["adequacy"]["reasons"])
            return f"no adequate law: every candidate failed its gates; the closest is {best} ({why})"
        cand = f.cand
        u = self.units(cand)
        held = cand.held
        parts = []
        for name, x in f.params().items():
            unit = "" if u[name] == "1" else f" {u[name]}"
            if name in held:
                tie = held[name]
                if isinstance(tie, str):
                    continue
                parts.append(f"{name} = {x:.4g}{unit} (held)")
                continue
            iv = ivs_all.get(name)
            rng = ""
            if iv:
                lo = "..." if iv["open_low"] else f"{iv['low']:.4g}"
                hi = "..." if iv["open_high"] else f"{iv['high']:.4g}"
                rng = f" [{lo}, {hi}]"
            parts.append(f"{name} = {x:.4g}{rng}{unit}")
        terms = cand.terms()
        hump = cand.hump()
        if terms["hump"] and hump is not None:
            iv = ivs_all.get(f"{hump.param} - {hump.at}")
            h = f.params()[hump.param] - f.params()[hump.at]
            hu = u[hump.param]
            hump_txt = (
                f"hump present ({hump.param} - {hump.at} = {h:.4g}"
                + (f" [{iv['low']:.4g}, {iv['high']:.4g}]" if iv else "")
                + ("" if hu == "1" else f" {hu}")
                + ")"
            )
        else:
            hump_txt = "hump absent"
        visc = "viscous present" if terms["viscous"] else "viscous absent"
        ad = (self.best or f).gates["adequacy"]
        lof, runs = ad["lack_of_fit"], ad["runs"]
        lof_txt = f"lack of fit p = {lof['p']:.2g}" if lof["checked"] else "lack of fit not checked"
        runs_txt = f"runs p = {runs['p']:.2g}" if runs["checked"] else "runs not checked"
        return (
            f"{cand.name}: " + ", ".join(parts) + f"; {hump_txt}; {visc}; adequate ({lof_txt}, {runs_txt}, "
            f"AR(1) noise phi = {self.noise.phi if phi is None else phi:.2f}); "
            f"R2 = {self.r2_pct if r2_pct is None else r2_pct:.4g} %{note}"
        )

    def to_dict(self) -> dict[str, Any]:
        cands = {}
        for name, f in self.fits.items():
            cands[name] = {
                "law": f.cand.law.name,
                "held": f.cand.held,
                "k": f.cand.k,
                "params": f.params(),
                "units": self.units(f.cand),
                "terms": f.cand.terms(),
                "ssr": f.ssr,
                "ssr_whitened": f.ssr_w,
                "rmse": math.sqrt(f.ssr / f.n),
                "aic": f.aic,
                "bic": f.bic,
                "starts": f.starts,
                "starts_agreeing": f.agree,
                "heldout": self.heldout.get(name),
                **f.gates,
            }
        eligible = self.rule.get("eligible", [])
        doc: dict[str, Any] = {
            "selected": self.selected,
            "verdict": self.verdict(),
            "rule": self.rule,
            "noise": self.noise.to_dict(),
            "heldout_unit": self.unit,
            "n_units": self.n_units,
            "aic_preferred": min(eligible or self.fits, key=lambda k: self.fits[k].aic),
            "bic_preferred": min(eligible or self.fits, key=lambda k: self.fits[k].bic),
            "candidates": cands,
        }
        if self.best is not None:
            fr = self.friction()
            doc["friction"] = fr.to_document() if fr else None
            doc["intervals_95"] = self.intervals
            doc["terms"] = self.best.cand.terms()
        return doc


def _r2(y: Array, yhat: Array) -> float:
    sst = float(np.sum((y - y.mean()) ** 2))
    return float(100.0 * (1.0 - float(np.sum((y - yhat) ** 2)) / sst)) if sst > 0 else float("nan")


def _fit_lattice(
    v: Array,
    y: Array,
    nm: NoiseModel,
    scale: Scale,
    laws: list[str] | None,
    settings: SelectSettings,
    extra_starts: dict[str, list[ArrayLike]] | None,
) -> dict[str, CandidateFit]:
    """Every candidate of the lattice of ``laws`` with fewer parameters than points, fitted
    (with the further starting points of ``extra_starts`` for a law's own candidate)."""
    fits: dict[str, CandidateFit] = {}
    for cand in lattice(laws):
        if cand.k >= v.size:
            continue
        z0s = None
        if extra_starts and cand.law.name in extra_starts and not cand.fixed:
            lo, hi, _ = _box(cand, scale, cand.coords(), settings)
            eps = 1e-6 * (hi - lo)
            z0s = cand.starts(v, y, scale, seed=settings.seed) + [
                np.clip(cand.z_of(th), lo + eps, hi - eps) for th in extra_starts[cand.law.name]
            ]
        fits[cand.name] = fit_candidate(cand, v, y, nm, scale, settings, starts=z0s)
    return fits


def _superseded(fits: dict[str, CandidateFit]) -> dict[str, str]:
    """Candidate -> the simpler form it reduces to, when the reduction test accepts and the
    reduced form is sound and adequate (or itself superseded); smallest candidates first."""
    superseded: dict[str, str] = {}
    for name in sorted(fits, key=lambda k: fits[k].cand.k):
        f = fits[name]
        for t in f.gates["reductions"]:
            red = t["reduced"]
            ok = red in fits and fits[red].gates["sound"] and fits[red].gates["adequacy"]["adequate"]
            ok = ok or (red in superseded)
            if t["accepted"] and ok:
                superseded[name] = red
                f.gates["superseded_by"] = red
                break
    return superseded


def _one_se_selection(
    eligible: list[str],
    heldout: dict[str, dict[str, Any]],
    fits: dict[str, CandidateFit],
    settings: SelectSettings,
    rule: dict[str, Any],
) -> str:
    """The simplest eligible law whose held-out error is within one standard error of the
    best's (``settings.one_se``: per fold or paired), the simplest eligible law without two
    held-out units; records the rule's quantities in ``heldout`` and ``rule``."""
    ranked = [k for k in eligible if k in heldout] or eligible
    if heldout and all(k in heldout for k in ranked):
        best = min(ranked, key=lambda k: heldout[k]["mse"])
        fb = np.array(heldout[best]["fold_mse"])
        for k in ranked:
            d = np.array(heldout[k]["fold_mse"]) - fb
            se = float(np.std(d, ddof=1) / math.sqrt(d.size)) if d.size > 1 else float("inf")
            heldout[k] |= {"excess_over_best": float(np.mean(d)), "se_excess": se}
        within = {
            "fold": [k for k in ranked if heldout[k]["mse"] <= heldout[best]["mse"] + heldout[best]["se"]],
            "paired": [k for k in ranked if heldout[k]["excess_over_best"] <= heldout[k]["se_excess"]],
        }
        pick = {r: min(w, key=lambda k: (fits[k].cand.k, heldout[k]["mse"])) for r, w in within.items()}
        selected = pick[settings.one_se]
        other = "paired" if settings.one_se == "fold" else "fold"
        rule |= {
            "best_heldout": best,
            "standard_error": settings.one_se,
            "within_one_se": within[settings.one_se],
            "with_the_other_standard_error": {"standard_error": other, "selected": pick[other]},
        }
    else:
        selected = min(ranked, key=lambda k: (fits[k].cand.k, fits[k].ssr_w))
        rule |= {"note": "fewer than two held-out units: the simplest eligible law"}
    return selected


#: The selection rule, as the selection document states it.
ONE_SE_RULE = (
    "the simplest law (fewest free parameters) among those that converged, are identifiable, "
    "end on no binding non-physical bound, are adequate and reduce to no simpler form, whose "
    "held-out mean squared error is within one standard error of the best's (one_se: fold = the "
    "best law's spread over the folds; paired = the spread of each law's per-fold excess)"
)


def select_law(
    v: ArrayLike,
    y: ArrayLike,
    runs: ArrayLike | None = None,
    settings: SelectSettings = SelectSettings(),
    laws: list[str] | None = None,
    quantity: str = "mu",
    velocity: str = "linear",
    intervals: bool = True,
    extra_starts: dict[str, list[ArrayLike]] | None = None,
) -> Selection:
    """Select a friction law for ``(v, y)`` (module docstring).

    Parameters
    ----------
    v, y
        velocity [m s-1 or rad s-1] and friction (coefficient [1], force [N] or torque [N m]), in
        file (time) order.
    runs
        run label of each sample (held-out unit and noise segments), or ``None``.
    settings
        the selection's settings.
    laws
        registry laws to start the lattice from (default all).
    quantity, velocity
        what ``y`` and ``v`` are (:func:`brakefiv.laws.param_unit`): the units of the output.
    intervals
        compute the profile intervals of the selected law.
    extra_starts
        law name -> further starting points (law parameters in law order, e.g. a GA's best)
        of the law's own candidate (no parameter held).

    Returns
    -------
    Selection
        Every candidate's fit, the noise model, the held-out scores, the selected law (or
        ``None`` when no candidate is eligible), the rule with its timings and, with
        ``intervals``, the selected law's profile intervals.
    """
    import time

    clock = {"start": time.perf_counter()}
    v = np.asarray(v, dtype=float)
    y = np.asarray(y, dtype=float)
    nm = noise_model(v, y, runs)
    clock["noise"] = time.perf_counter()
    scale = Scale.of(v, y)
    fits = _fit_lattice(v, y, nm, scale, laws, settings, extra_starts)
    clock["fits"] = time.perf_counter()
    # gates in order of size: a reduced form is judged before the forms it reduces
    for name in sorted(fits, key=lambda k: fits[k].cand.k):
        _gates(fits[name], fits, nm, v, y, settings)
    superseded = _superseded(fits)
    eligible = [
        k
        for k, f in fits.items()
        if f.gates["sound"] and f.gates["adequacy"]["adequate"] and k not in superseded
    ]
    unit, unit_name = _units(v.size, runs, settings.blocks)
    n_units = int(unit.max()) + 1
    heldout = _heldout([fits[k] for k in eligible], v, y, nm, scale, unit, settings) if n_units >= 2 else {}
    clock["heldout"] = time.perf_counter()
    selected = None
    rule: dict[str, Any] = {
        "text": ONE_SE_RULE,
        "eligible": eligible,
        "superseded": superseded,
    }
    if eligible:
        selected = _one_se_selection(eligible, heldout, fits, settings, rule)
    ivs = {}
    r2 = float("nan")
    if selected is not None:
        f = fits[selected]
        r2 = _r2(y, f.cand(f.z, v))
        if intervals:
            ivs = profile_intervals(f, v, y, nm, scale, settings)
    clock["intervals"] = time.perf_counter()
    keys = list(clock)
    rule["seconds"] = {b: round(clock[b] - clock[a], 3) for a, b in zip(keys[:-1], keys[1:], strict=True)}
    return Selection(
        fits, nm, heldout, unit_name, n_units, selected, rule, ivs, quantity, velocity, r2, settings
    )


# ------------------------------------------------------------------ all rows, bootstrap
def _coord_se(f: CandidateFit) -> Array | None:
    if f.jac is None:
        return None
    cov = np.linalg.pinv(f.jac.T @ f.jac) * f.ssr_w / max(f.n - f.cand.k, 1)
    return np.sqrt(np.clip(np.diag(cov), 0.0, None))


def rows_phi(v: ArrayLike, y: ArrayLike, runs: ArrayLike | None, window: int, windows: int = 3) -> float:
    """AR(1) coefficient of the noise of consecutive rows of a large record: the median over
    ``windows`` contiguous windows of ``window`` rows (spread over the file) of
    :func:`brakefiv.identify.noise.noise_model`'s estimate (a strided subsample cannot see it)."""
    v = np.asarray(v, dtype=float)
    y = np.asarray(y, dtype=float)
    n = v.size
    window = int(min(window, n))
    phis = []
    for a in np.linspace(0, n - window, windows).round().astype(np.int64):
        sl = slice(int(a), int(a) + window)
        phis.append(noise_model(v[sl], y[sl], None if runs is None else np.asarray(runs)[sl]).phi)
    return float(np.median(phis))


def refit_all(
    sel: Selection, v: ArrayLike, y: ArrayLike, runs: ArrayLike | None, phi: float
) -> tuple[CandidateFit, dict[str, dict[str, Any]]]:
    """The selected law refitted on every row when the selection ran on an evenly strided
    subsample, with the AR(1) coefficient ``phi`` of consecutive rows (:func:`rows_phi`).

    The intervals of the subsample are rescaled about the new estimate by the ratio of the
    Gauss-Newton standard errors (all rows / subsample, both whitened) of each coordinate.
    """
    from brakefiv.identify.noise import run_starts

    f = sel.best
    assert f is not None
    v = np.asarray(v, dtype=float)
    y = np.asarray(y, dtype=float)
    nm = NoiseModel(
        phi, sel.noise.sigma, run_starts(v.size, runs), sel.noise.groups, sel.noise.ss_sat, v.size, 0
    )
    scale = Scale.of(v, y)
    g = fit_candidate(f.cand, v, y, nm, scale, sel.settings, starts=[f.z, f.z])
    se_sub, se_all = _coord_se(f), _coord_se(g)
    out: dict[str, dict[str, Any]] = {}
    coords = f.cand.coords()
    label_of = {(f"{c.param} - {c.base}" if c.kind == "excess" else c.param): i for i, c in enumerate(coords)}
    hump = f.cand.hump()
    if hump is not None:
        label_of[hump.param] = label_of.get(f"{hump.param} - {hump.at}", 0)
    prm_sub, prm_all = f.params(), g.params()
    for label, iv in sel.intervals.items():
        i = label_of.get(label)
        if i is None or se_sub is None or se_all is None or se_sub[i] <= 0:
            out[label] = dict(iv)
            continue
        c = coords[i]
        ratio = float(se_all[i] / se_sub[i])
        if " - " in label:
            a, b = label.split(" - ")
            x_sub, x_all = prm_sub[a] - prm_sub[b], prm_all[a] - prm_all[b]
        else:
            x_sub, x_all = prm_sub[label], prm_all[label]
        log = c.log and label in prm_sub
        tz = math.log if log else (lambda q: q)
        fz = math.exp if log else (lambda q: q)
        new = dict(iv)
        for key in ("low", "high"):
            new[key] = fz(tz(x_all) + ratio * (tz(max(iv[key], 1e-300) if log else iv[key]) - tz(x_sub)))
        new["value"] = x_all
        new["rescaled_by"] = ratio
        out[label] = new
    return g, out


def bootstrap_samples(
    sel: Selection, v: ArrayLike, y: ArrayLike, runs: ArrayLike | None, n_boot: int, rng: np.random.Generator
) -> NDArray[np.float64]:
    """The selected law's parameter vectors (n_boot, law parameters; held ones at their values)
    refitted on resampled runs or contiguous blocks (the held-out units; whole units keep their
    noise's correlation).

    Parameters
    ----------
    sel : Selection
        A selection with a selected law (:func:`select_law`).
    v, y : array_like
        The velocity and friction the selection was made on (units as in :func:`select_law`).
    runs : array_like or None
        Run label of each sample, or ``None`` (contiguous blocks of ``sel.settings.blocks``).
    n_boot : int
        Number of bootstrap samples (> 0).
    rng : numpy.random.Generator
        Random generator of the resampling.

    Returns
    -------
    numpy.ndarray
        Shape (n_boot, law parameters), in the law's parameter order and units
        (:meth:`Selection.units`).
    """
    f = sel.best
    assert f is not None and n_boot > 0
    v = np.asarray(v, dtype=float)
    y = np.asarray(y, dtype=float)
    unit, _ = _units(v.size, runs, sel.settings.blocks)
    groups = [np.flatnonzero(unit == u) for u in range(int(unit.max()) + 1)]
    scale = Scale.of(v, y)
    samples = []
    for _ in range(n_boot):
        pick = rng.integers(0, len(groups), len(groups))
        idx = np.concatenate([groups[i] for i in pick])
        starts = np.zeros(idx.size, dtype=bool)
        starts[np.cumsum([0] + [groups[i].size for i in pick[:-1]])] = True
        nm = NoiseModel(
            sel.noise.phi, sel.noise.sigma, starts, sel.noise.groups, sel.noise.ss_sat, idx.size, 0
        )
        g = fit_candidate(f.cand, v[idx], y[idx], nm, scale, sel.settings, starts=[f.z], max_nfev=200)
        samples.append(g.theta)
    return np.array(samples)


def bootstrap(
    sel: Selection, v: ArrayLike, y: ArrayLike, runs: ArrayLike | None, n_boot: int, rng: np.random.Generator
) -> dict[str, dict[str, float]]:
    """Percentile 95 % intervals of the selected law's parameters over resampled runs or contiguous
    blocks (:func:`bootstrap_samples`)."""
    arr = bootstrap_samples(sel, v, y, runs, n_boot, rng)
    f = sel.best
    assert f is not None
    held = f.cand.held
    return {
        name: {
            "q025": float(np.quantile(arr[:, j], 0.025)),
            "q975": float(np.quantile(arr[:, j], 0.975)),
            "std": float(np.std(arr[:, j], ddof=1)),
        }
        for j, name in enumerate(f.cand.law.names)
        if name not in held
    } | {"n_boot": n_boot}  # type: ignore[dict-item]
