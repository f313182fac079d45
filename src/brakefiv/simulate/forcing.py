"""Paper B's travelling-wave disc excitation as the clamp-force forcing of paper A's model.

This joins the two papers' models (issue 7, ``disc_runout``): a runout / thickness-variation
wave of ``n`` nodal diameters, frozen in the disc and rotating with it, passes the pad as
paper B's travelling wave (Hassan et al. 2016, eqs 1-5; see
:func:`brakefiv.simulate.model.runout_wave`), ``w(t) = a cos(n omega0 t + phi)``. Through the
normal contact stiffness ``k_c`` it modulates the clamp force of paper A's pad model
(Wang et al. 2026, eqs 6-9)::

    F_b(t) = F_b (1 + A cos(n theta + phi)),   A = k_c a / F_b,   theta = omega0 t

(paper A's model has no normal degree of freedom, so the ripple is quasi-static in the
normal direction; ``A`` is the parameter the diagnosis estimates). The pad equation sees
``F_b(t) mu(v_r)``, the disc the fluctuating torque ``-n_f r (F_b(t) mu(v_r) - F_b mu(v_r0))``.

:func:`runout_response` simulates the model at constant speed (rig configuration: flywheel
speed held by the drive) with this forcing and fits the line at ``n f_rot`` in the friction
torque, friction power, shaft torque and pad tangential acceleration.
:func:`linear_response` gives the same quantities from the linearisation about steady
sliding (transfer function of the linear model, to first order in ``A``), and
:func:`line_fit` is the least-squares fit of one line.

Recommended numerics (docs/brake-model.md section 8): the caller's ``Numerics`` with
``max_step = output_step = 1e-4 s`` (rtol = atol = 1e-6) resolves the pad mode (~950 Hz on
the rig) and every forcing line below ~1 kHz; ``duration = discard + max(0.5 s, 2 forcing
periods)`` with ``discard = 0.3 s``. The run starts on the linear periodic solution, so the
transient (only the nonlinear correction) is small; one call takes a few ms to tens of ms.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from brakefiv.errors import ConfigError
from brakefiv.laws import Friction
from brakefiv.simulate import kernel as K
from brakefiv.simulate import stability
from brakefiv.simulate.model import BrakeModel, ForcingError, _check_runout
from brakefiv.simulate.runs import Numerics

__all__ = ["ForcingError", "line_fit", "linear_response", "runout_response"]


def _friction(friction: Mapping[str, Any] | Friction) -> Friction:
    """The law with its values, or from a config mapping ``{law: <name>, <parameter>: <value>}``
    (:meth:`brakefiv.laws.Friction.from_config`; without ``law``: eq. (1), the identify params
    ``mu_s, mu_k, alpha, beta``). Raises :class:`ForcingError` naming the parameter."""
    if isinstance(friction, Friction):
        return friction
    try:
        return Friction.from_config(friction, where="friction")
    except ConfigError as exc:
        raise ForcingError(str(exc)) from None


def _positive(name: str, v: Any, allow_zero: bool = False) -> float:
    if isinstance(v, bool) or not isinstance(v, int | float | np.floating | np.integer):
        raise ForcingError(f"{name} must be a number, got {v!r}")
    x = float(v)
    if not math.isfinite(x) or x < 0 or (x == 0 and not allow_zero):
        cond = ">= 0" if allow_zero else "> 0"
        raise ForcingError(f"{name} must be finite and {cond}, got {v!r}")
    return x


def line_fit(t: np.ndarray, y: np.ndarray, omega: float, phase: float = 0.0) -> tuple[float, complex]:
    """Least-squares fit ``y ~ c0 + Re(R exp(i (omega t + phase)))`` [units of y].

    ``t`` [s], ``omega`` [rad/s] the line's circular frequency, ``phase`` [rad] the phase of
    the reference (the forcing). Returns ``(c0, R)``: the mean and the complex amplitude;
    ``abs(R)`` is the line amplitude, ``angle(R)`` [rad] its phase relative to the reference
    (positive: the line leads the forcing).
    """
    psi = omega * np.asarray(t, dtype=float) + phase
    x = np.column_stack([np.ones_like(psi), np.cos(psi), np.sin(psi)])
    coef, *_ = np.linalg.lstsq(x, np.asarray(y, dtype=float), rcond=None)
    return float(coef[0]), complex(coef[1], -coef[2])


def _operating(model: BrakeModel, friction: Friction, speed_kmh: float) -> dict[str, float]:
    op = stability.operating_point(model, friction, speed_kmh)
    op["mu0"] = float(model.mu(friction, op["vr0"]))
    return op


def _linear(model: BrakeModel, friction: Friction, speed_kmh: float, order: int, amplitude: float) -> dict:
    """Complex steady-state response of the linearised model to A exp(i n omega0 t)."""
    op = _operating(model, friction, speed_kmh)
    om0, mu0, slope = op["omega0"], op["mu0"], op["slope"]
    jac = stability.jacobian_from_slope(model, slope, op["adhesion_damping"])
    nst = jac.shape[0]
    r, fb, nf = model.friction_radius, model.clamp_force, model.faces
    b = np.zeros(nst)
    b[1] = fb * mu0 / model.pad_mass
    b[3] = -nf * r * fb * mu0 / model.disc_inertia
    omega = order * om0
    x = np.linalg.solve(1j * omega * np.eye(nst) - jac, b * amplitude)
    zd, q, w1 = x[1], x[2], x[3]
    w2 = x[4] if nst > 4 else 0.0
    t0 = nf * r * fb * mu0
    torque = amplitude + slope / mu0 * (r * w1 - zd) if mu0 != 0 else complex(amplitude)
    ev = np.linalg.eigvals(jac)
    return {
        "op": op,
        "omega": omega,
        "state": x,
        "torque": complex(torque),
        "power": complex(torque + w1 / om0),
        "pad_acceleration": complex(1j * omega * zd),
        "shaft_torque": complex(-(model.torsional_stiffness * q + model.torsional_damping * (w1 - w2)) / t0),
        "mean_torque": t0,
        "growth_rate": float(ev.real.max()),
    }


def _check_common(speed_kmh: Any, order: Any, amplitude: Any, phase: Any) -> tuple[float, int, float, float]:
    speed = _positive("speed_kmh", speed_kmh)
    n, a, ph = _check_runout(order, amplitude, phase)
    return speed, n, a, ph


def linear_response(
    model: BrakeModel,
    friction: Mapping[str, float] | Friction,
    speed_kmh: float,
    order: int,
    amplitude: float,
) -> dict[str, float]:
    """Linear-model prediction of the runout line (transfer function, first order in A).

    Linearising paper A's eqs 6-9 about steady sliding (states of
    :func:`brakefiv.simulate.stability.jacobian_from_slope`) with the forcing
    ``u = A exp(i Omega t)``, ``Omega = n omega0``: ``x = (i Omega I - J)^-1 b A`` with
    ``b = F_b mu0 [0, 1/m, 0, -n_f r / J1 (, 0)]``. Then, relative to the means,
    torque ripple ``A + (mu'/mu0)(r W1 - Z')``, power ripple = torque ripple ``+ W1/omega0``,
    shaft torque ``-(k2 Q + c2 (W1 - W2)) / T0``, pad acceleration ``i Omega Z'`` [m s-2].

    Returns amplitudes (``*_ripple`` [1], ``pad_acceleration_amplitude`` [m s-2]) and phases
    (``*_phase`` [rad], relative to the forcing), ``frequency`` [Hz], ``growth_rate`` [1/s]
    (largest real part of the eigenvalues: > 0 means steady sliding is unstable and the
    forced line is not the whole response).
    """
    fr = _friction(friction)
    speed, n, a, _ = _check_common(speed_kmh, order, amplitude, 0.0)
    lin = _linear(model, fr, speed, n, a)
    out: dict[str, float] = {"frequency": lin["omega"] / (2 * math.pi), "growth_rate": lin["growth_rate"]}
    for key, name in (
        ("torque", "torque_ripple"),
        ("power", "power_ripple"),
        ("shaft_torque", "shaft_torque_ripple"),
        ("pad_acceleration", "pad_acceleration_amplitude"),
    ):
        c = lin[key]
        out[name] = float(abs(c))
        out[name.replace("_ripple", "").replace("_amplitude", "") + "_phase"] = float(np.angle(c))
    return out


def runout_response(
    model: BrakeModel,
    friction: Mapping[str, Any] | Friction,
    speed_kmh: float,
    order: int,
    amplitude: float,
    numerics: Numerics,
    duration: float,
    discard: float,
    phase: float = 0.0,
    *,
    series: bool = False,
) -> dict[str, Any]:
    """Simulate the model at constant speed with the clamp force ``F_b (1 + A cos(n omega0 t + phi))``.

    The run starts on the linear periodic solution (:func:`linear_response`), so only the
    nonlinear correction has to decay. The line is fitted (:func:`line_fit`) at Omega = n omega0
    over the largest whole number of forcing periods that ends at the last sample after
    ``discard``.

    Parameters
    ----------
    model : BrakeModel
        Normally :func:`brakefiv.simulate.model.rig_model` (the drive holds the flywheel speed).
    friction : Friction or mapping
        The law with its values (:class:`brakefiv.laws.Friction`, any law of the registry,
        velocity = sliding speed in m/s) or its config mapping (without ``law``: the Stribeck
        parameters ``mu_s, mu_k, alpha [s/m], beta [s/m]``).
    speed_kmh : float
        The vehicle-equivalent speed [km/h] (rig: omega0 = speed / 3.6 / wheel_radius).
    order : int
        n >= 1.
    amplitude : float
        A in [0, 1).
    numerics : Numerics
        The integrator settings.
    duration : float
        [s] of the run, of which the first ``discard`` [s] are dropped.
    discard : float
        [s], in [0, duration).
    phase : float
        phi [rad].
    series : bool
        Also return the time series (below).

    Returns
    -------
    dict
        Floats unless stated:

        * ``frequency`` n f_rot [Hz]; ``rotation_frequency`` f_rot [Hz]; ``omega0`` [rad/s];
          ``order`` (int), ``amplitude``, ``phase`` [rad] (the forcing);
        * ``torque_ripple`` [1], ``torque_phase`` [rad]: friction torque n_f r F_b(t) mu(v_r),
          line amplitude relative to its mean, phase relative to the forcing (positive: leads);
          ``mean_torque`` [N m];
        * ``power_ripple`` [1], ``power_phase`` [rad], ``mean_power`` [W]: friction power =
          friction torque x disc angular speed (omega0 + theta1'), the rig's definition;
        * ``shaft_torque_ripple`` [1], ``shaft_torque_phase`` [rad]: torque in the disc-flywheel
          shaft T0 - k2 q - c2 (w1 - w2) (q measured from the static twist -T0/k2), relative to
          the mean torque T0 (what a shaft torque transducer would record);
        * ``pad_acceleration_amplitude`` [m s-2], ``pad_acceleration_phase`` [rad]: pad
          tangential acceleration z'' (absolute);
        * ``quasi_static_ripple`` = A (ripple of every torque/power channel when the forcing is
          far below the modes); ``quasi_static_pad_acceleration`` = Omega^2 F_b mu0 A / k1
          [m s-2] (pad following the friction force statically);
        * ``linear_*``: the same eight amplitude/phase quantities from :func:`linear_response`;
        * ``growth_rate`` [1/s] and ``linearly_stable`` (bool): stability of steady sliding; if
          unstable, a self-excited oscillation adds to the forced line;
        * ``torque_residual`` [1]: RMS of the friction-torque residual after the line fit
          relative to the mean torque (non-sinusoidal content: harmonics, self-excitation);
        * ``periods`` (int), ``fit_span`` [s]: forcing periods and time used by the fit;
          ``steps``, ``rejected`` (int): integrator statistics;
        * with ``series=True`` also ``t`` [s], ``torque`` [N m], ``power`` [W],
          ``pad_acceleration`` [m s-2], ``clamp_force`` [N] (numpy arrays over the whole run).

    Raises
    ------
    ForcingError
        :class:`~brakefiv.simulate.model.ForcingError` (a ValueError and ConfigError) naming
        the input for order < 1, amplitude outside [0, 1), non-finite or non-positive speed,
        duration or numerics, ``discard`` outside [0, duration), fewer than one forcing period
        after ``discard``, or a missing friction key.
    """
    fr = _friction(friction)
    speed, n, a, ph = _check_common(speed_kmh, order, amplitude, phase)
    dur = _positive("duration", duration)
    disc = _positive("discard", discard, allow_zero=True)
    if disc >= dur:
        raise ForcingError(f"discard ({disc} s) must be smaller than duration ({dur} s)")
    for name in ("rtol", "atol", "h_max", "dt_out"):
        _positive(f"numerics.{name}", getattr(numerics, name))

    forced = model.with_runout(n, a, ph)
    lin = _linear(forced, fr, speed, n, a)
    omega = n * lin["op"]["omega0"]
    period = 2 * math.pi / omega
    n_per = int(math.floor((dur - disc) / period + 1e-9))
    if n_per < 1:
        raise ForcingError(
            f"duration - discard = {dur - disc:g} s is shorter than one forcing period "
            f"1/(n f_rot) = {period:g} s at {speed:g} km/h, order {n}; increase duration"
        )
    run = _forced_run(forced, fr, speed, lin, ph, numerics, dur)
    out = _fit_lines(forced, run, lin, n, a, ph, n_per, numerics.dt_out)
    if series:
        out.update(
            t=run["t"],
            torque=run["torque"],
            power=run["power"],
            pad_acceleration=run["f"][:, 1].copy(),
            clamp_force=run["clamp"],
        )
    return out


def _forced_run(
    forced: BrakeModel,
    fr: Friction,
    speed: float,
    lin: dict[str, Any],
    phase: float,
    numerics: Numerics,
    duration: float,
) -> dict[str, Any]:
    """Integrate the forced model from the linear periodic solution; the channels of the run.

    Returns ``t`` [s], ``y``, ``f`` (states and derivatives), ``steps``, ``rejected``, and the
    channels ``clamp`` [N], ``torque`` (friction torque n_f r F_b(t) mu(v_r)) [N m], ``power`` [W]
    and ``shaft`` (T0 - k2 q - c2 (w1 - w2)) [N m].
    """
    y0 = forced.equilibrium(speed, fr)
    x0 = np.real(lin["state"] * np.exp(1j * phase))
    y0[: x0.size] += x0
    p = forced.to_array(fr)
    t, y, f, nsteps, nrej = K.integrate(
        y0, p, duration, numerics.dt_out, numerics.rtol, numerics.atol_vector(), numerics.h_max
    )
    omega = forced.runout_order * lin["op"]["omega0"]
    r, nf, fb = forced.friction_radius, forced.faces, forced.clamp_force
    clamp = fb * (1.0 + forced.runout_amplitude * np.cos(omega * t + phase))
    vr = (y[:, 5] + y[:, 3]) * r - y[:, 1]
    torque = nf * r * clamp * forced.mu(fr, vr)
    power = torque * (y[:, 5] + y[:, 3])
    # the shaft carries the braking torque: T0 - k2 q - c2 (w1 - w2) (q about the static twist -T0/k2)
    t0 = lin["mean_torque"]
    shaft = t0 - forced.torsional_stiffness * y[:, 2] - forced.torsional_damping * (y[:, 3] - y[:, 4])
    return {
        "t": t,
        "y": y,
        "f": f,
        "steps": int(nsteps),
        "rejected": int(nrej),
        "clamp": clamp,
        "torque": torque,
        "power": power,
        "shaft": shaft,
    }


def _fit_lines(
    forced: BrakeModel,
    run: dict[str, Any],
    lin: dict[str, Any],
    order: int,
    amplitude: float,
    phase: float,
    n_per: int,
    dt_out: float,
) -> dict[str, Any]:
    """The line at n omega0 in every channel of ``run`` over its last ``n_per`` forcing periods,
    with the linear prediction ``lin`` beside it (the result of :func:`runout_response`)."""
    t, f = run["t"], run["f"]
    om0, mu0 = lin["op"]["omega0"], lin["op"]["mu0"]
    omega = order * om0
    period = 2 * math.pi / omega
    t_start = t[-1] - n_per * period
    sel = t >= t_start - 1e-9 * period
    # a whole number of periods on the sample grid: drop the first sample of a closed span
    if sel.sum() > 2 and abs(t[sel][0] - t_start) < 1e-6 * dt_out:
        sel[np.flatnonzero(sel)[0]] = False
    ts = t[sel]
    out: dict[str, Any] = {
        "frequency": omega / (2 * math.pi),
        "rotation_frequency": om0 / (2 * math.pi),
        "omega0": om0,
        "order": order,
        "amplitude": amplitude,
        "phase": phase,
    }
    for name, sig, relative in (
        ("torque", run["torque"], True),
        ("power", run["power"], True),
        ("shaft_torque", run["shaft"], True),
        ("pad_acceleration", f[:, 1], False),
    ):
        mean, amp = line_fit(ts, sig[sel], omega, phase)
        key = f"{name}_ripple" if relative else f"{name}_amplitude"
        out[key] = float(abs(amp) / abs(mean)) if relative else float(abs(amp))
        out[f"{name}_phase"] = float(np.angle(amp))
        if name == "torque":
            out["mean_torque"] = mean
            resid = sig[sel] - (mean + np.real(amp * np.exp(1j * (omega * ts + phase))))
            out["torque_residual"] = float(np.sqrt(np.mean(resid**2)) / abs(mean))
        elif name == "power":
            out["mean_power"] = mean
    out["quasi_static_ripple"] = amplitude
    out["quasi_static_pad_acceleration"] = float(
        omega**2 * forced.clamp_force * mu0 * amplitude / forced.pad_stiffness
    )
    for key in ("torque", "power", "shaft_torque"):
        out[f"linear_{key}_ripple"] = float(abs(lin[key]))
        out[f"linear_{key}_phase"] = float(np.angle(lin[key]))
    out["linear_pad_acceleration_amplitude"] = float(abs(lin["pad_acceleration"]))
    out["linear_pad_acceleration_phase"] = float(np.angle(lin["pad_acceleration"]))
    out["growth_rate"] = lin["growth_rate"]
    out["linearly_stable"] = bool(lin["growth_rate"] < 0.0)
    out["periods"] = n_per
    out["fit_span"] = float(ts[-1] - ts[0] + dt_out)
    out["steps"] = run["steps"]
    out["rejected"] = run["rejected"]
    return out
