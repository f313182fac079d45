"""Time-domain friction model of the diagnosis: the baseline Stribeck law and its extensions.

Baseline (Wang et al. 2026, eq. 1), sliding speed v [m s-1] at the friction radius::

    S(v) = (mu_k + (mu_s - mu_k) exp(-alpha |v|)) tanh(beta v)

Extensions, each switched on by the name of its cause (the fixed vocabulary):

* ``viscous_friction``: S(v) + c_v v, with c_v [s m-1];
* ``friction_memory``: mu relaxes to the steady curve with a first-order lag,
  d mu / dt = (S(v) - mu) / tau, tau [s], starting on the steady curve at the first window;
* ``thermal_fade``: mu * (1 - gamma (T_disc - T_amb)). Without a recorded disc temperature the
  temperature rise is replaced by the lumped thermal state of the disc,
  gamma (T_disc - T_amb) = kappa Q(t), dQ/dt = P(t) - Q / tau_thermal, Q(0) = 0, where P [W]
  is the measured friction power, kappa [kJ-1] the fade per dissipated energy (gamma / C for a
  disc of heat capacity C [J K-1]) and tau_thermal = C / h [s] the convective cooling time.

The composition is ``(1 - fade) * lag[S(v) + c_v v]``. The model is evaluated on the window
grid of the preprocessed files (exact discretisation of the linear filters with
:func:`scipy.signal.lfilter`) and fitted by bounded least squares
(:func:`scipy.optimize.least_squares`) to the runs not held out, every run weighted equally.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from brakefiv.diagnose.series import Condition
from brakefiv.laws import stribeck  # Wang et al. (2026) eq. (1), (v, mu_k, mu_s, alpha, beta)

FRICTION_CAUSES = ("viscous_friction", "thermal_fade", "friction_memory")

#: parameter -> (lower, upper, fitted on a log10 scale, units)
PARAMETERS: dict[str, tuple[float, float, bool, str]] = {
    "mu_k": (0.02, 2.0, False, "1"),
    "mu_s": (0.02, 3.0, False, "1"),
    "alpha": (1e-3, 50.0, False, "s m-1"),
    "beta": (0.05, 2000.0, True, "s m-1"),
    "c_v": (-0.2, 0.2, False, "s m-1"),
    "kappa": (-2.0, 2.0, False, "kJ-1"),
    "tau_thermal": (1.0, 1e5, True, "s"),
    "gamma": (-0.1, 0.1, False, "K-1"),
    "tau": (1e-3, 30.0, True, "s"),
}


def energy_state(power: np.ndarray, dt: float, tau_thermal: float) -> np.ndarray:
    """Lumped thermal state Q [kJ] of dQ/dt = P - Q/tau along axis 1 (P [W], NaN read as 0)."""
    from scipy.signal import lfilter

    p = np.nan_to_num(np.asarray(power, dtype=float)) * 1e-3
    decay = np.exp(-dt / tau_thermal)
    return lfilter([dt], [1.0, -decay], p, axis=-1)


def first_order_lag(s: np.ndarray, dt: float, tau: float) -> np.ndarray:
    """Exact first-order lag of ``s`` (run, t) with time constant tau [s], y(0) = s(0)."""
    from scipy.signal import lfilter

    s = np.nan_to_num(np.asarray(s, dtype=float))
    a = 1.0 - np.exp(-dt / tau)
    zi = (1.0 - a) * s[..., :1]
    y, _ = lfilter([a], [1.0, -(1.0 - a)], s, axis=-1, zi=zi)
    return y


@dataclass(frozen=True)
class FrictionModel:
    """Baseline Stribeck law extended by a set of friction-law causes."""

    terms: frozenset[str] = frozenset()
    use_disc_temperature: bool = False

    @property
    def param_names(self) -> list[str]:
        names = ["mu_k", "mu_s", "alpha", "beta"]
        if "viscous_friction" in self.terms:
            names.append("c_v")
        if "thermal_fade" in self.terms:
            names += ["gamma"] if self.use_disc_temperature else ["kappa", "tau_thermal"]
        if "friction_memory" in self.terms:
            names.append("tau")
        return names

    def predict(self, params: dict[str, float], cond: Condition) -> np.ndarray:
        """Predicted mu (run, t) of every run of ``cond``."""
        v = np.nan_to_num(cond.v)
        s = stribeck(v, params["mu_k"], params["mu_s"], params["alpha"], params["beta"])
        if "viscous_friction" in self.terms:
            s = s + params["c_v"] * v
        if "friction_memory" in self.terms:
            s = first_order_lag(s, cond.dt, params["tau"])
        if "thermal_fade" in self.terms:
            if self.use_disc_temperature and cond.disc_temperature is not None:
                rise = np.nan_to_num(cond.disc_temperature) - cond.ambient_temperature
                s = s * (1.0 - params["gamma"] * rise)
            else:
                s = s * (1.0 - params["kappa"] * energy_state(cond.power, cond.dt, params["tau_thermal"]))
        return s


@dataclass
class FitResult:
    """Least-squares fit of a :class:`FrictionModel` to the fit runs of one temperature."""

    model: FrictionModel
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


def _to_x(names: list[str], params: dict[str, float]) -> np.ndarray:
    return np.array([np.log10(params[n]) if PARAMETERS[n][2] else params[n] for n in names])


def _from_x(names: list[str], x: np.ndarray) -> dict[str, float]:
    return {n: float(10**xi if PARAMETERS[n][2] else xi) for n, xi in zip(names, x, strict=True)}


def _bounds(names: list[str]) -> tuple[np.ndarray, np.ndarray]:
    lo = [np.log10(PARAMETERS[n][0]) if PARAMETERS[n][2] else PARAMETERS[n][0] for n in names]
    hi = [np.log10(PARAMETERS[n][1]) if PARAMETERS[n][2] else PARAMETERS[n][1] for n in names]
    return np.array(lo), np.array(hi)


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
        d = np.diff(np.nan_to_num(c.mu), axis=1)[both]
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


#: start values of the extension parameters (several for the time constants)
STARTS: dict[str, Sequence[float]] = {
    "c_v": (0.0,),
    "kappa": (0.0,),
    "gamma": (0.0,),
    "tau_thermal": (1e2, 1e4),
    "tau": (0.05, 0.3, 1.5),
}


def fit_friction(
    model: FrictionModel,
    conds: Sequence[Condition],
    start: dict[str, float],
    max_nfev: int = 400,
    level_scatter: float | None = None,
) -> FitResult:
    """Fit ``model`` to the runs of ``conds`` that are not held out.

    ``start`` gives the Stribeck start values (e.g. the GA-identified baseline of the
    identification stage); extension parameters start from :data:`STARTS` (every
    combination of the listed values; the best local optimum is kept).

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

    fit = [c.select(False) for c in conds]
    fit = [c for c in fit if c.runs.size]
    weights = _weights(fit)
    names = model.param_names
    lo, hi = _bounds(names)

    lam = []
    if level_scatter is not None:
        var_e = window_noise_variance(fit)
        for c in fit:
            n = np.maximum(c.mask.sum(axis=1), 1)
            lam.append(var_e / (n * level_scatter**2))

    def levels(pred: np.ndarray, c: Condition, w: np.ndarray, lam_c: np.ndarray) -> np.ndarray:
        """Penalised least-squares level g of every run (run, 1)."""
        y = np.where(c.mask, np.nan_to_num(c.mu), 0.0)
        q = np.where(c.mask, pred, 0.0)
        num = np.sum(w**2 * q * y, axis=1) + lam_c
        den = np.maximum(np.sum(w**2 * q * q, axis=1) + lam_c, 1e-300)
        return (num / den)[:, None]

    def resid(x: np.ndarray) -> np.ndarray:
        p = _from_x(names, x)
        parts = []
        for k, (c, w) in enumerate(zip(fit, weights, strict=True)):
            pred = model.predict(p, c)
            if level_scatter is not None:
                g = levels(pred, c, w, lam[k])
                pred = pred * g
            r = (pred - np.nan_to_num(c.mu)) * w
            parts.append(r[c.mask])
            if level_scatter is not None:
                parts.append(np.sqrt(lam[k]) * (g[:, 0] - 1.0))
        return np.concatenate(parts)

    ext = [n for n in names if n in STARTS]
    grids = np.meshgrid(*[np.asarray(STARTS[n], dtype=float) for n in ext], indexing="ij") if ext else []
    combos = np.stack([g.ravel() for g in grids], axis=1) if ext else np.zeros((1, 0))
    best = None
    for combo in combos:
        p0 = {n: float(np.clip(start.get(n, 0.5), PARAMETERS[n][0], PARAMETERS[n][1])) for n in names}
        if p0["mu_s"] <= p0["mu_k"]:
            p0["mu_s"] = min(p0["mu_k"] + 0.05, PARAMETERS["mu_s"][1])
        p0.update(dict(zip(ext, combo, strict=True)))
        x0 = np.clip(_to_x(names, p0), lo + 1e-9, hi - 1e-9)
        sol = least_squares(resid, x0, bounds=(lo, hi), method="trf", x_scale="jac", max_nfev=max_nfev)
        if best is None or sol.cost < best.cost:
            best = sol
    assert best is not None
    n = best.fun.size
    dof = max(n - len(names), 1)
    s2 = 2.0 * best.cost / dof
    try:
        cov = np.linalg.pinv(best.jac.T @ best.jac) * s2
        sd_x = np.sqrt(np.clip(np.diag(cov), 0.0, None))
    except np.linalg.LinAlgError:
        sd_x = np.full(len(names), np.nan)
    params = _from_x(names, best.x)
    stderr = {}
    for i, nme in enumerate(names):
        # delta method for log-scaled parameters
        stderr[nme] = float(sd_x[i] * params[nme] * np.log(10)) if PARAMETERS[nme][2] else float(sd_x[i])
    span = hi - lo
    at_bound = [
        nme for i, nme in enumerate(names) if min(best.x[i] - lo[i], hi[i] - best.x[i]) < 1e-3 * span[i]
    ]
    return FitResult(model, params, stderr, float(best.cost), int(n), at_bound)
