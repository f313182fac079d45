"""Simulation runs of the brake model: constant speed, free deceleration, and the
response measures used by paper A Figs 11-15 (RMS accelerations, stick-slip)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import xarray as xr

from brakefiv.laws import Friction
from brakefiv.simulate import kernel as K
from brakefiv.simulate.model import BrakeModel
from brakefiv.units import angular_speed

__all__ = [
    "ATOL_SCALE",
    "Numerics",
    "bin_rms",
    "constant_dataset",
    "friction_attrs",
    "response_measures",
    "run_constant",
    "run_stop",
    "sliding_speed",
    "window_rms_bins",
]

#: scale of each state used for its absolute tolerance: atol_i = atol * SCALE_i
#: (displacements/angles in units of 1 ms of the corresponding velocity)
ATOL_SCALE = np.array([1e-3, 1.0, 1e-3, 1.0, 1.0, 1.0])


@dataclass(frozen=True)
class Numerics:
    """Integrator settings (see :func:`brakefiv.simulate.kernel.integrate`)."""

    rtol: float = 1e-6
    atol: float = 1e-6
    h_max: float = 1e-4  # [s]
    dt_out: float = 1e-4  # [s]

    @classmethod
    def from_config(cls, cfg: dict[str, Any]) -> Numerics:
        """From ``simulate.numerics`` (``rtol``, ``atol``, ``max_step`` [s], ``output_step`` [s])."""
        return cls(rtol=cfg["rtol"], atol=cfg["atol"], h_max=cfg["max_step"], dt_out=cfg["output_step"])

    def atol_vector(self) -> np.ndarray:
        """Absolute tolerance of each state, ``atol * ATOL_SCALE``."""
        return self.atol * ATOL_SCALE


def _integrate(
    y0: np.ndarray,
    p: np.ndarray,
    duration: float,
    numerics: Numerics,
    forcing: tuple[float, np.ndarray] | None,
) -> tuple:
    """The compiled kernel from ``y0`` for ``duration`` [s]: unforced (``forcing`` None, exactly
    :func:`brakefiv.simulate.kernel.integrate`) or with the pad forcing ``(dt, u)`` (step capped
    at ``dt``). Returns ``(t, y, f, steps, rejected)``."""
    if forcing is None:
        return K.integrate(
            y0, p, float(duration), numerics.dt_out, numerics.rtol, numerics.atol_vector(), numerics.h_max
        )
    dt_f, u = float(forcing[0]), np.ascontiguousarray(forcing[1], dtype=float)
    p[K.P_FX_DT] = dt_f
    return K.integrate_forced(
        y0,
        p,
        u,
        float(duration),
        numerics.dt_out,
        numerics.rtol,
        numerics.atol_vector(),
        min(numerics.h_max, dt_f),
    )


def friction_attrs(friction: Friction) -> dict[str, Any]:
    """Dataset attributes of the friction law: ``friction_<parameter>`` in table order.

    A law other than eq. (1) also gets ``friction_law`` (its registry name); eq. (1), the
    default, has none, so that the files of an eq. (1) build keep their bytes.
    """
    out: dict[str, Any] = {} if friction.name == "stribeck" else {"friction_law": friction.name}
    out.update({f"friction_{k}": float(x) for k, x in friction.table().items()})
    return out


def run_constant(
    model: BrakeModel,
    friction: Friction,
    speed_kmh: float,
    duration: float,
    numerics: Numerics,
    perturbation: float = 1e-3,
    forcing: tuple[float, np.ndarray] | None = None,
) -> dict[str, Any]:
    """Constant-speed run from steady sliding with the pad velocity perturbed.

    Parameters
    ----------
    model
        The brake model (:func:`brakefiv.simulate.model.train_model` or ``rig_model``).
    friction
        The law with its values (any law of the registry; a friction coefficient of the sliding speed).
    speed_kmh
        Speed [km/h] (train; rig: disc speed x wheel radius).
    duration
        Length of the run [s].
    numerics
        Integrator settings.
    perturbation
        Offset of the initial pad velocity from steady sliding [m/s].
    forcing
        ``(dt, u)``: stochastic pad forcing as in :func:`run_stop` (None: unforced, exactly the
        run without forcing).

    Returns
    -------
    dict
        ``t`` [s], ``y`` (states ``z, z', q, w1, w2, omega0``), ``f`` (their derivatives), ``steps``,
        ``rejected``, mean slip ``s0``, ``wheel_slide`` and the initial state ``y0``.
    """
    y0 = model.equilibrium(speed_kmh, friction)
    y0[1] += perturbation
    p = model.to_array(friction)
    t, y, f, nsteps, nrej = _integrate(y0, p, duration, numerics, forcing)
    _, s0, slide = model.omega0(speed_kmh, friction)
    return {
        "t": t,
        "y": y,
        "f": f,
        "steps": int(nsteps),
        "rejected": int(nrej),
        "s0": s0,
        "wheel_slide": slide,
        "y0": y0,
    }


def run_stop(
    model: BrakeModel,
    friction: Friction,
    v_start_kmh: float,
    v_end_kmh: float,
    t_max: float,
    numerics: Numerics,
    perturbation: float = 1e-3,
    forcing: tuple[float, np.ndarray] | None = None,
) -> dict[str, Any]:
    """Free deceleration from ``v_start_kmh`` until ``v_end_kmh`` (or ``t_max`` [s]).

    Parameters
    ----------
    model
        The rig configuration (``rig_model``; a train deceleration raises ConfigError).
    friction
        The law with its values.
    v_start_kmh, v_end_kmh
        Start and end speed [km/h].
    t_max
        Safety limit of the run [s].
    numerics
        Integrator settings.
    perturbation
        Initial pad velocity [m/s].
    forcing
        ``(dt, u)``: stochastic pad forcing samples ``u`` [m s-2] every ``dt`` [s]
        (:func:`brakefiv.simulate.kernel.integrate_forced`; the step is capped at ``dt``);
        None: unforced (exactly the run without forcing).

    Returns
    -------
    dict
        ``t``, ``y``, ``f``, ``steps``, ``rejected``, ``y0`` as :func:`run_constant` (truncated
        at the end speed).
    """
    om_start = angular_speed(v_start_kmh, model.rolling_radius)
    om_end = angular_speed(v_end_kmh, model.rolling_radius)
    mu0 = float(model.mu(friction, om_start * model.friction_radius))
    jt = model.disc_inertia + model.wheel_inertia
    torque = model.faces * model.clamp_force * model.friction_radius * mu0
    y0 = np.array(
        [
            model.clamp_force * mu0 / model.pad_stiffness,
            perturbation,
            -torque * model.wheel_inertia / jt / model.torsional_stiffness,
            0.0,
            0.0,
            om_start,
        ]
    )
    p = model.to_array(friction, deceleration=True, omega_end=om_end)
    t, y, f, nsteps, nrej = _integrate(y0, p, t_max, numerics, forcing)
    return {"t": t, "y": y, "f": f, "steps": int(nsteps), "rejected": int(nrej), "y0": y0}


def sliding_speed(model: BrakeModel, y: np.ndarray) -> np.ndarray:
    """Disc-pad relative velocity v_r = (omega0 + w1) r - z' [m/s] (eq 7)."""
    return (y[:, 5] + y[:, 3]) * model.friction_radius - y[:, 1]


def response_measures(
    model: BrakeModel, res: dict[str, Any], discard: float, stick_tolerance: float
) -> dict[str, float]:
    """Response measures over t >= ``discard`` [s] of a constant-speed run.

    * ``rms_pad``: RMS of the pad tangential acceleration z'' [m s-2] (Fig 13/15, Z_wi'');
    * ``rms_disc``: RMS of the disc torsional acceleration theta1'' [rad s-2];
    * ``rms_wheel``: RMS of the wheelset torsional acceleration theta2'' [rad s-2];
    * ``p2p_pad_velocity``: peak-to-peak pad velocity z' [m/s] (bifurcation diagram);
    * ``slide_amplitude``: sliding-phase velocity amplitude = half the peak-to-peak of the
      pad velocity [m/s] (Fig 14);
    * ``stick_fraction``: fraction of time with |v_r| < ``stick_tolerance`` * v_r0.
    RMS values are taken about zero (the fluctuating motion has zero mean acceleration).
    """
    t, y, f = res["t"], res["y"], res["f"]
    sel = t >= discard
    if sel.sum() < 2:
        raise ValueError(f"analysis window t >= {discard} s is empty (run length {t[-1]:.3g} s)")
    zdd, w1d, w2d = f[sel, 1], f[sel, 3], f[sel, 4]
    zd = y[sel, 1]
    vr = sliding_speed(model, y[sel])
    vr0 = float(np.mean(y[sel, 5])) * model.friction_radius
    return {
        "rms_pad": float(np.sqrt(np.mean(zdd**2))),
        "rms_disc": float(np.sqrt(np.mean(w1d**2))),
        "rms_wheel": float(np.sqrt(np.mean(w2d**2))),
        "p2p_pad_velocity": float(zd.max() - zd.min()),
        "slide_amplitude": float(0.5 * (zd.max() - zd.min())),
        "stick_fraction": float(np.mean(np.abs(vr) < stick_tolerance * vr0)),
        "max_sliding_speed": float(vr.max()),
        "min_sliding_speed": float(vr.min()),
    }


def constant_dataset(
    model: BrakeModel,
    friction: Friction,
    speed_kmh: float,
    res: dict[str, Any],
    measures: dict[str, float],
    attrs: dict[str, Any],
) -> xr.Dataset:
    """NetCDF-ready dataset of a constant-speed run (paper A Figs 12-15).

    Parameters
    ----------
    model, friction, speed_kmh
        The model, the law and the speed [km/h] of the run.
    res
        Output of :func:`run_constant`.
    measures
        Output of :func:`response_measures` (written as attributes).
    attrs
        Further attributes (campaign, temperature, ...).

    Returns
    -------
    xarray.Dataset
        Time series with CF ``units``/``long_name``; attributes: the run, the law
        (:func:`friction_attrs`) and the measures.
    """
    t, y, f = res["t"], res["y"], res["f"]
    vr = sliding_speed(model, y)

    def v(data: np.ndarray, units: str, long_name: str) -> tuple:
        return ("time", np.asarray(data, dtype=float), {"units": units, "long_name": long_name})

    ds = xr.Dataset(
        {
            "pad_displacement": v(y[:, 0], "m", "pad tangential displacement z"),
            "pad_velocity": v(y[:, 1], "m s-1", "pad tangential velocity dz/dt"),
            "pad_acceleration": v(f[:, 1], "m s-2", "pad tangential acceleration d2z/dt2"),
            "twist": v(y[:, 2], "rad", "disc-wheelset twist theta1 - theta2 relative to static twist"),
            "disc_velocity": v(y[:, 3], "rad s-1", "fluctuating disc angular velocity dtheta1/dt"),
            "disc_acceleration": v(f[:, 3], "rad s-2", "disc torsional acceleration d2theta1/dt2"),
            "wheel_velocity": v(y[:, 4], "rad s-1", "fluctuating wheelset angular velocity dtheta2/dt"),
            "wheel_acceleration": v(f[:, 4], "rad s-2", "wheelset torsional acceleration d2theta2/dt2"),
            "sliding_speed": v(vr, "m s-1", "disc-pad relative velocity v_r"),
        },
        coords={"time": ("time", t, {"units": "s", "long_name": "time"})},
    )
    ds.attrs.update(attrs)
    ds.attrs.update(
        {
            "model": model.name,
            "speed": float(speed_kmh),
            "speed_units": "km/h",
            "mean_angular_velocity": float(y[0, 5]),
            "mean_slip": float(res.get("s0", 0.0)),
            "wheel_slide": int(bool(res.get("wheel_slide", False))),
            "integrator_steps": res["steps"],
            "integrator_rejected": res["rejected"],
            **friction_attrs(friction),
            **{k: float(x) for k, x in measures.items()},
        }
    )
    return ds


def window_rms_bins(
    t: np.ndarray, speed: np.ndarray, signal: np.ndarray, window: float, centres: np.ndarray
) -> np.ndarray:
    """Windowed RMS against speed as the preprocessing computes it (docs/preprocessing.md):
    non-overlapping windows of ``window`` [s], mean removed in each, placed in the speed bin
    (centres ``centres`` [km/h], edges at the midpoints) of their mean speed; bin value
    sqrt(mean of the windows' rms^2); empty bins NaN."""
    dt = float(t[1] - t[0])
    n = max(int(round(window / dt)), 2)
    k = t.size // n
    out = np.full(np.asarray(centres).size, np.nan)
    if k < 1:
        return out
    a = signal[: k * n].reshape(k, n)
    rms2 = np.mean((a - a.mean(axis=1, keepdims=True)) ** 2, axis=1)
    sp = speed[: k * n].reshape(k, n).mean(axis=1)
    return bin_rms(sp, np.sqrt(rms2), centres)


def bin_rms(speed: np.ndarray, signal: np.ndarray, centres: np.ndarray) -> np.ndarray:
    """RMS of ``signal`` in speed bins around ``centres`` (edges at the midpoints)."""
    centres = np.asarray(centres, dtype=float)
    order = np.argsort(centres)
    c = centres[order]
    if c.size > 1:
        mid = 0.5 * (c[1:] + c[:-1])
        edges = np.concatenate([[c[0] - (mid[0] - c[0])], mid, [c[-1] + (c[-1] - mid[-1])]])
    else:
        edges = np.array([c[0] - 0.5, c[0] + 0.5])
    idx = np.digitize(speed, edges) - 1
    out = np.full(c.size, np.nan)
    for i in range(c.size):
        m = idx == i
        if m.any():
            out[i] = np.sqrt(np.mean(signal[m] ** 2))
    res = np.empty_like(out)
    res[order] = out
    return res
