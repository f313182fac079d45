"""Time-domain friction model of the diagnosis: the baseline law and the causes' terms.

Baseline: any friction law of the registry (:data:`brakefiv.laws.LAWS`) as identified by the
identification stage (``params.json``, read into a :class:`brakefiv.laws.Friction`), for
instance Wang et al. (2026) eq. (1), S(v) = (mu_k + (mu_s - mu_k) exp(-alpha |v|)) tanh(beta v),
with the sliding speed v [m s-1] at the friction radius.

Extensions are the terms of the friction causes (:class:`FrictionTerm`, implemented by the
cause objects of :mod:`brakefiv.diagnose.registry`); each enters at one *stage* of

    mu(t) = factor_terms[ dynamic_terms[ S(v(t)) + steady_terms(v(t)) ] ]

(``steady``: a term of the steady curve, e.g. viscous friction's c_v v; ``dynamic``: a
filter of the steady curve in time, e.g. a first-order lag; ``factor``: a multiplicative
factor, e.g. thermal fade). The model is evaluated on the window grid of the preprocessed
files and fitted by bounded least squares (:func:`scipy.optimize.least_squares`) to the runs
not held out, every run weighted equally.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np

from brakefiv.diagnose.series import Condition
from brakefiv.laws import LAWS, FrictionLaw, data_scale

__all__ = [
    "STAGES",
    "FitResult",
    "ExtendedLaw",
    "FrictionTerm",
    "Parameter",
    "fit_friction",
    "law_parameters",
    "level_scatter_estimate",
    "window_noise_variance",
]

#: the stages of the composition, in the order they are applied
STAGES = ("steady", "dynamic", "factor")


@dataclass(frozen=True)
class Parameter:
    """A fitted parameter: bounds, whether it is fitted on a log10 scale, units, start values."""

    name: str
    lower: float
    upper: float
    log: bool
    units: str
    starts: tuple[float, ...] = ()
    #: the value at which the term does nothing (a warm start from a model without it)
    neutral: float | None = None

    def clip(self, x: float) -> float:
        """``x`` inside the bounds."""
        return float(np.clip(x, self.lower, self.upper))


#: bounds of a baseline law's parameters by kind (:data:`brakefiv.laws.KINDS`) on the
#: friction-coefficient scale (the diagnosis fits mu(t)): (lower, upper, log scale)
KIND_BOUNDS: dict[str, tuple[float, float, bool]] = {
    "level": (0.02, 3.0, False),
    "viscous": (-1.0, 1.0, False),
    "inv_speed": (1e-3, 2000.0, True),
    "speed": (1e-4, 100.0, True),
    "shape": (0.2, 5.0, False),
}


def law_parameters(law: FrictionLaw) -> dict[str, Parameter]:
    """The fitted parameters of a baseline law (bounds by kind, units on the mu scale)."""
    units = law.units("mu")
    out = {}
    for p in law.params:
        lo, hi, log = KIND_BOUNDS[p.kind]
        out[p.name] = Parameter(p.name, lo, hi, log, units[p.name])
    return out


class FrictionTerm(Protocol):
    """What the model needs of a cause's term (the friction causes implement it)."""

    name: str
    stage: str

    def parameters(self, use_disc_temperature: bool) -> dict[str, Parameter]:
        """The term's parameters (names, bounds, start values)."""
        ...

    def apply(
        self, s: np.ndarray, params: Mapping[str, float], cond: Condition, use_disc_temperature: bool
    ) -> np.ndarray:
        """The prediction (run, t) with the term applied at its stage."""
        ...


def _stage_order(t: FrictionTerm) -> int:
    return STAGES.index(t.stage)


@dataclass(frozen=True, eq=False)
class ExtendedLaw:
    """A baseline law extended by the terms of a set of friction causes.

    ``law`` is the registry law of the baseline (its values live in the fit's parameters);
    ``terms`` the cause objects (any order: they are applied stage by stage);
    ``use_disc_temperature`` whether a recorded disc temperature drives the terms that use it.
    """

    law: FrictionLaw = field(default_factory=lambda: LAWS["stribeck"])
    terms: tuple[FrictionTerm, ...] = ()
    use_disc_temperature: bool = False

    def __post_init__(self) -> None:
        object.__setattr__(self, "terms", tuple(sorted(self.terms, key=_stage_order)))

    @property
    def names(self) -> frozenset[str]:
        """Names of the causes in the model."""
        return frozenset(t.name for t in self.terms)

    def baseline(self) -> ExtendedLaw:
        """The same baseline law without any cause term."""
        return ExtendedLaw(self.law, (), self.use_disc_temperature)

    def with_terms(self, terms: Sequence[FrictionTerm]) -> ExtendedLaw:
        """The same baseline law with ``terms``."""
        return ExtendedLaw(self.law, tuple(terms), self.use_disc_temperature)

    @property
    def parameters(self) -> dict[str, Parameter]:
        """Every fitted parameter: the law's, then each term's."""
        out = law_parameters(self.law)
        for t in self.terms:
            out.update(t.parameters(self.use_disc_temperature))
        return out

    @property
    def param_names(self) -> list[str]:
        return list(self.parameters)

    def steady_curve(self, params: Mapping[str, float], v: np.ndarray) -> np.ndarray:
        """The baseline law at sliding speed ``v`` [m s-1] (any shape): the steady curve S(v)."""
        theta = np.array([params[n] for n in self.law.names], dtype=float)
        vv = np.asarray(v, dtype=float)
        return np.asarray(self.law.func(theta, vv.ravel()), dtype=float).reshape(vv.shape)

    def steady_slope(self, params: Mapping[str, float], v: np.ndarray) -> np.ndarray:
        """d S / d v [s m-1] of the baseline law at ``v``."""
        theta = np.array([params[n] for n in self.law.names], dtype=float)
        vv = np.asarray(v, dtype=float)
        return np.asarray(self.law.slope(theta, vv.ravel()), dtype=float).reshape(vv.shape)

    def predict(self, params: Mapping[str, float], cond: Condition) -> np.ndarray:
        """Predicted mu (run, t) of every run of ``cond``."""
        s = self.steady_curve(params, cond.v_filled)
        for t in self.terms:
            s = t.apply(s, params, cond, self.use_disc_temperature)
        return s


@dataclass
class FitResult:
    """Least-squares fit of a :class:`ExtendedLaw` to the fit runs of one temperature."""

    model: ExtendedLaw
    params: dict[str, float]
    stderr: dict[str, float]
    cost: float
    n_points: int
    at_bound: list[str]

    def run_errors(
        self, conds: Sequence[Condition], heldout: bool, level_adjusted: bool = False
    ) -> list[dict]:
        """Mean squared mu error of every run (held out or not) of ``conds``.

        With ``level_adjusted`` the prediction of each run is first scaled by the one factor
        that matches its overall level (least squares, g = sum(p mu) / sum(p^2)): the
        run-to-run scatter of the friction level, which no model predicts, is then not part of
        the error, and what is compared is the shape of mu(t).
        """
        out = []
        for c in conds:
            sub = c.select(heldout)
            if sub.runs.size == 0:
                continue
            pred = self.model.predict(self.params, sub)
            for i, run in enumerate(sub.runs):
                m = sub.mask[i]
                if m.sum() == 0:
                    continue
                p = pred[i, m]
                if level_adjusted:
                    p = p * float(np.sum(p * sub.mu[i, m]) / max(float(np.sum(p * p)), 1e-300))
                r = p - sub.mu[i, m]
                out.append(
                    {
                        "condition": c.name,
                        "run": int(run),
                        "mse": float(np.mean(r**2)),
                        "n": int(m.sum()),
                        "nominal_force": float(sub.nominal_force[i]),
                    }
                )
        return out


class _Coordinates:
    """The fitted coordinates x of a model's parameters: log10 for log-scaled ones, and for
    every order constraint ``a > b`` of the baseline law (``FrictionLaw.greater``: for eq. (1)
    mu_s > mu_k) the difference a - b >= 0 instead of a, so that the law keeps its shape (a
    falling branch cannot turn into a rising one)."""

    def __init__(self, model: ExtendedLaw) -> None:
        self.pars = model.parameters
        self.names = list(self.pars)
        self.pairs = [
            (a, b)
            for a, b in model.law.greater
            if a in self.pars and b in self.pars and not self.pars[a].log and not self.pars[b].log
        ]

    def to_x(self, values: Mapping[str, float]) -> np.ndarray:
        v = dict(values)
        for a, b in self.pairs:
            v[a] = max(v[a] - v[b], 0.0)
        return np.array([np.log10(v[n]) if p.log else v[n] for n, p in self.pars.items()])

    def from_x(self, x: np.ndarray) -> dict[str, float]:
        v = {n: float(10**xi if p.log else xi) for (n, p), xi in zip(self.pars.items(), x, strict=True)}
        for a, b in self.pairs:
            v[a] = v[a] + v[b]
        return v

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        lo = {n: np.log10(p.lower) if p.log else p.lower for n, p in self.pars.items()}
        hi = {n: np.log10(p.upper) if p.log else p.upper for n, p in self.pars.items()}
        for a, b in self.pairs:
            lo[a], hi[a] = 0.0, self.pars[a].upper - self.pars[b].lower
        return np.array([lo[n] for n in self.names]), np.array([hi[n] for n in self.names])

    def jacobian(self, x: np.ndarray) -> np.ndarray:
        """d(parameter values) / dx at ``x`` (for the standard errors)."""
        vals = self.from_x(x)
        j = np.diag([vals[n] * np.log(10) if p.log else 1.0 for n, p in self.pars.items()])
        for a, b in self.pairs:
            j[self.names.index(a), self.names.index(b)] = 1.0
        return j


def _weights(conds: Sequence[Condition]) -> list[np.ndarray]:
    """Per-window weights: every run has total weight one."""
    out = []
    for c in conds:
        n = np.maximum(c.mask.sum(axis=1, keepdims=True), 1)
        out.append(np.where(c.mask, 1.0 / np.sqrt(n), 0.0))
    return out


def window_noise_variance(conds: Sequence[Condition]) -> float:
    """Variance of the window noise of mu(t) [1]: half the mean squared difference of
    neighbouring fitted windows, pooled over runs (insensitive to a smooth misfit)."""
    num, den = 0.0, 0
    for c in conds:
        both = c.mask[:, 1:] & c.mask[:, :-1]
        d = np.diff(c.mu_filled, axis=1)[both]
        num += float(np.sum(d**2))
        den += int(d.size)
    return num / (2.0 * den) if den else 1e-6


def level_scatter_estimate(conds: Sequence[Condition], floor: float) -> float:
    """Run-to-run scatter of the friction level, relative std [1], at least ``floor``.

    From the drag runs not held out: the relative sample std of the runs' mean mu within each
    drag condition, pooled over conditions (drags at one speed have the same history, so their
    levels differ only by the run-to-run scatter). ``floor`` when no drag condition has two runs.
    """
    ss, dof = 0.0, 0
    for c in conds:
        if c.mode != "drag":
            continue
        sub = c.select(False)
        means = [
            float(np.mean(sub.mu[i, sub.mask[i]])) for i in range(sub.runs.size) if sub.mask[i].sum() >= 5
        ]
        if len(means) >= 2:
            m = np.asarray(means)
            ss += float(np.sum((m / m.mean() - 1.0) ** 2))
            dof += m.size - 1
    return max(float(np.sqrt(ss / dof)) if dof else 0.0, floor)


def _law_starts(model: ExtendedLaw, fit: Sequence[Condition]) -> list[dict[str, float]]:
    """Start values of the baseline law from the fit data (the law's own data-derived starts)."""
    v = np.concatenate([c.v[c.mask] for c in fit])
    mu = np.concatenate([c.mu[c.mask] for c in fit])
    sc = data_scale(v, mu)
    return [dict(zip(model.law.names, x, strict=True)) for x in model.law.starts(v, mu, sc)]


def _start_point(
    pars: Mapping[str, Parameter], law: FrictionLaw, start: Mapping[str, float], combo: Mapping[str, float]
) -> dict[str, float]:
    """One start point: the law's values from ``start``, the terms' from ``combo``, inside the
    bounds and satisfying the law's order constraints (``greater``)."""
    p0 = {n: p.clip(start.get(n, combo.get(n, 0.5 * (p.lower + p.upper)))) for n, p in pars.items()}
    p0.update({n: pars[n].clip(x) for n, x in combo.items()})
    for a, b in law.greater:
        if p0[a] <= p0[b]:
            p0[a] = pars[a].clip(p0[b] + 0.05 * max(abs(p0[b]), 1.0))
    return p0


def _residual_function(
    model: ExtendedLaw, fit: Sequence[Condition], level_scatter: float | None
) -> Callable[[np.ndarray], np.ndarray]:
    """The weighted residuals of ``model`` on the fit runs, with the run levels profiled out as a
    random effect when ``level_scatter`` is given (see :func:`fit_friction`)."""
    weights = _weights(fit)
    coords = _Coordinates(model)
    lam = []
    if level_scatter is not None:
        var_e = window_noise_variance(fit)
        for c in fit:
            n = np.maximum(c.mask.sum(axis=1), 1)
            lam.append(var_e / (n * level_scatter**2))

    # what does not change between evaluations, once per condition
    ys = [np.where(c.mask, c.mu_filled, 0.0) for c in fit]
    w2s = [w**2 for w in weights]

    def levels(pred: np.ndarray, k: int) -> np.ndarray:
        """Penalised least-squares level g of every run of condition k (run, 1)."""
        c, w2, lam_c = fit[k], w2s[k], lam[k]
        q = np.where(c.mask, pred, 0.0)
        num = np.sum(w2 * q * ys[k], axis=1) + lam_c
        den = np.maximum(np.sum(w2 * q * q, axis=1) + lam_c, 1e-300)
        return (num / den)[:, None]

    def resid(x: np.ndarray) -> np.ndarray:
        p = coords.from_x(x)
        parts = []
        for k, (c, w) in enumerate(zip(fit, weights, strict=True)):
            pred = model.predict(p, c)
            if level_scatter is not None:
                g = levels(pred, k)
                pred = pred * g
            r = (pred - c.mu_filled) * w
            parts.append(r[c.mask])
            if level_scatter is not None:
                parts.append(np.sqrt(lam[k]) * (g[:, 0] - 1.0))
        return np.concatenate(parts)

    return resid


def _fit_result(model: ExtendedLaw, sol: Any, lo: np.ndarray, hi: np.ndarray) -> FitResult:
    """Parameters, standard errors (delta method through the coordinates) and bounds hit."""
    coords = _Coordinates(model)
    n = sol.fun.size
    s2 = 2.0 * sol.cost / max(n - len(coords.names), 1)
    try:
        j = coords.jacobian(sol.x)
        cov = j @ np.linalg.pinv(sol.jac.T @ sol.jac) @ j.T * s2
        sd = np.sqrt(np.clip(np.diag(cov), 0.0, None))
    except np.linalg.LinAlgError:
        sd = np.full(len(coords.names), np.nan)
    params = coords.from_x(sol.x)
    stderr = {nme: float(sd[i]) for i, nme in enumerate(coords.names)}
    span = hi - lo
    at_bound = [
        nme for i, nme in enumerate(coords.names) if min(sol.x[i] - lo[i], hi[i] - sol.x[i]) < 1e-3 * span[i]
    ]
    return FitResult(model, params, stderr, float(sol.cost), int(n), at_bound)


def fit_friction(
    model: ExtendedLaw,
    conds: Sequence[Condition],
    start: Mapping[str, float] | None,
    max_nfev: int = 400,
    level_scatter: float | None = None,
    warm: Sequence[Mapping[str, float]] = (),
) -> FitResult:
    """Fit ``model`` to the runs of ``conds`` that are not held out.

    ``start`` gives the baseline law's start values (e.g. the identified law of the
    identification stage, or a previous fit); None: the law's data-derived starts
    (:meth:`brakefiv.laws.FrictionLaw.starts`, every one tried). The terms' parameters start
    from their ``starts`` (every combination of the listed values; the best local optimum is
    kept). ``warm``: further start points, e.g. the optimum of a model without one of the
    terms with that term at its ``neutral`` value, so that a nested extension fits at least as
    well as the model it extends.

    ``level_scatter`` treats every run's overall friction level as a random effect: the
    prediction of run i is g_i times the model, with a Gaussian prior g_i ~ N(1, level_scatter^2)
    (relative std). The g_i are profiled out in closed form (penalised least squares, the penalty
    weighted by the window-noise variance of the fit runs, :func:`window_noise_variance`, so that
    prior and data weigh as in the likelihood). A run's level can then follow the run-to-run
    scatter, which no model predicts and which otherwise pulls the shape parameters (a chance
    level difference between two groups of stops biases tau of friction memory by some 50 % in
    the hidden-effect tests), but a systematic offset many times that scatter (the stops of a
    fading disc against its cold drag runs) is still explained by the model. ``None``: levels
    fixed at one.
    """
    from scipy.optimize import least_squares

    fit = [c for c in (c.select(False) for c in conds) if c.runs.size]
    pars = model.parameters
    coords = _Coordinates(model)
    lo, hi = coords.bounds()
    resid = _residual_function(model, fit, level_scatter)
    ext = [n for n, p in pars.items() if p.starts]
    grids = np.meshgrid(*[np.asarray(pars[n].starts, dtype=float) for n in ext], indexing="ij") if ext else []
    combos = np.stack([g.ravel() for g in grids], axis=1) if ext else np.zeros((1, 0))
    law_starts = [dict(start)] if start is not None else _law_starts(model, fit)
    best = None
    for s0 in law_starts:
        for combo in combos:
            p0 = _start_point(pars, model.law, s0, dict(zip(ext, combo, strict=True)))
            x0 = np.clip(coords.to_x(p0), lo + 1e-9, hi - 1e-9)
            sol = least_squares(resid, x0, bounds=(lo, hi), method="trf", x_scale="jac", max_nfev=max_nfev)
            if best is None or sol.cost < best.cost:
                best = sol
    for w in warm:
        p0 = {
            n: p.clip(w[n]) if n in w else p.clip(p.neutral if p.neutral is not None else p.starts[0])
            for n, p in pars.items()
        }
        x0 = np.clip(coords.to_x(p0), lo + 1e-9, hi - 1e-9)
        sol = least_squares(resid, x0, bounds=(lo, hi), method="trf", x_scale="jac", max_nfev=max_nfev)
        if best is None or sol.cost < best.cost:
            best = sol
    assert best is not None
    return _fit_result(model, best, lo, hi)
