"""Friction cause ``thermal_fade``: mu falls as the disc heats with the dissipated energy.

Term (stage ``factor``): mu * (1 - gamma (T_disc - T_amb)) with a recorded disc temperature
(gamma [K-1]). Without the channel the temperature rise is replaced by the lumped thermal state
of the disc, gamma (T_disc - T_amb) = kappa Q(t), dQ/dt = P(t) - Q / tau_thermal, Q(0) = 0, where
P [W] is the measured friction power, kappa [kJ-1] the fade per dissipated energy (gamma / C for
a disc of heat capacity C [J K-1]) and tau_thermal = C / h [s] the convective cooling time.

Test ``drift`` (direct): the relative drift of mu at constant speed (drag runs, after
``drift_skip``, not self-excited) against the recorded disc-temperature rise, or without the
channel against the dissipated energy. Only drag runs are tested: in a stop the disc
temperature is a smooth function of the falling speed, which a baseline curve of other
parameters largely absorbs.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from brakefiv.diagnose.candidates import FrictionCause, Programme, across_run_z, make_test, ols_slope
from brakefiv.diagnose.friction import Parameter
from brakefiv.diagnose.series import Condition, nan_as_zero

__all__ = ["FADE", "ThermalFadeCause", "energy_state"]


def energy_state(power: np.ndarray, dt: float, tau_thermal: float) -> np.ndarray:
    """Lumped thermal state Q [kJ] of dQ/dt = P - Q/tau along axis 1 (P [W], NaN read as 0)."""
    from scipy.signal import lfilter

    p = nan_as_zero(power) * 1e-3
    decay = np.exp(-dt / tau_thermal)
    return lfilter([dt], [1.0, -decay], p, axis=-1)


class ThermalFadeCause(FrictionCause):
    """mu drifts down at constant speed with the dissipated energy (or with disc temperature)."""

    stage = "factor"
    estimate_keys = ("gamma", "kappa", "tau_thermal")
    lookalikes: tuple[str, ...] = ()  # no indirect test: named by its direct test or by elimination
    free_levels = True
    probe = {"gamma": 0.005, "kappa": 0.005}

    def parameters(self, use_disc_temperature: bool) -> dict[str, Parameter]:
        if use_disc_temperature:
            return {"gamma": Parameter("gamma", -0.1, 0.1, False, "K-1", (0.0,))}
        return {
            "kappa": Parameter("kappa", -2.0, 2.0, False, "kJ-1", (0.0,)),
            "tau_thermal": Parameter("tau_thermal", 1.0, 1e5, True, "s", (1e2, 1e4)),
        }

    def apply(self, s, params, cond: Condition, use_disc_temperature: bool) -> np.ndarray:
        if use_disc_temperature and cond.disc_temperature is not None:
            rise = cond.disc_temperature_filled - cond.ambient_temperature
            return s * (1.0 - params["gamma"] * rise)
        return s * (1.0 - params["kappa"] * energy_state(cond.power_filled, cond.dt, params["tau_thermal"]))

    def probe_params(self, parameter: str, value: float, use_disc_temperature: bool) -> dict[str, float]:
        if use_disc_temperature:
            return {parameter: value}
        # the drift test integrates the dissipated energy without cooling
        return {parameter: value, "tau_thermal": 1e12}

    def separating_tests(self, programme: Programme) -> list[str]:
        out = [f"longer drag runs at constant speed (the longest here: {programme.drag_duration:.3g} s)"]
        if not programme.disc_temperature:
            out.append("recording disc_temperature")
        return out

    def signature(self, conds, base, cfg) -> dict:
        slopes, ses = [], []
        use_temp = all(c.disc_temperature is not None for cs in conds.values() for c in cs)
        used: dict[str, list[int]] = {}
        excluded: dict[str, list[int]] = {}
        for temp, cs in conds.items():
            for c in cs:
                if c.mode != "drag":
                    continue
                q = None if use_temp else energy_state(c.power, c.dt, 1e12)
                for i in range(c.runs.size):
                    key = f"{temp:g}/{c.name}"
                    if c.self_excited is not None and c.self_excited[i]:
                        excluded.setdefault(key, []).append(int(c.runs[i]))
                        continue
                    m = c.mask[i] & (c.t - c.t[0] >= cfg["drift_skip"])
                    if m.sum() < 5:
                        continue
                    x = c.disc_temperature[i, m] - c.ambient_temperature if use_temp else q[i, m]
                    y = c.mu[i, m] / np.mean(c.mu[i, m])
                    s, e = ols_slope(x, y)
                    slopes.append(s)
                    ses.append(e)
                    used.setdefault(key, []).append(int(c.runs[i]))
        mean, z, n = across_run_z(slopes, ses)
        zf = -z if np.isfinite(z) else z
        se = float(abs(mean / z)) if np.isfinite(z) and z != 0 else float("nan")
        runs: Mapping = {
            "used": used,
            "excluded": {k: f"runs {v}: self-excited" for k, v in excluded.items()},
        }
        return {
            "test": (
                "relative drift of mu at constant speed against the recorded disc temperature rise "
                "(drag runs)"
                if use_temp
                else "relative drift of mu at constant speed against dissipated energy (drag runs)"
            ),
            "slope": mean,
            "slope_se": se,
            "slope_units": "K-1" if use_temp else "kJ-1",
            "z": zf,
            "runs": n,
            "testable": n >= 2,
            "tests": [
                make_test(
                    "drift",
                    "direct",
                    zf if n >= 2 else float("nan"),
                    "drift of mu at constant speed with the disc temperature"
                    + (" (recorded channel)" if use_temp else " (dissipated energy)"),
                    -mean,
                    runs=runs,
                    reason="fewer than two drag runs free of self-excitation",
                )
            ],
            "statistic": {
                "value": -mean,
                "se": se,
                "units": "K-1" if use_temp else "kJ-1",
                "parameter": "gamma" if use_temp else "kappa",
            },
        }


#: the cause object of the registry
FADE = ThermalFadeCause(
    "thermal_fade",
    "friction",
    "mu falls with disc temperature, which rises with the dissipated friction energy",
    "longer drag runs at constant speed (mu drifts with energy), or recording disc_temperature",
)
