"""Brake-rig runs of our own for the channel and geometry plausibility checks (issue 30).

They share no physics with the virtual rig (``brakefiv.rig``) nor with ``tests/second_rig.py``:

* :func:`stick_slip_drag`: a one-degree-of-freedom pad (mass, stiffness, damping) held against a
  disc surface moving at the sliding speed, with a Stribeck law between breakaway and sliding
  friction; at low speed it sticks and slips, so torque, pad acceleration and sound are a
  relaxation oscillation with many harmonics (integrated at 100 kHz, recorded through an
  averaging anti-alias stage);
* :func:`squeal_stop`: a stop from ``speed`` at a constant deceleration with a pad mode that
  grows into a limit cycle (a logistic envelope) at a frequency that drifts with the disc's
  temperature, loud if asked (hundreds of m s-2, 120 dB and more);
* both go through a data-acquisition model: every channel quantised by a converter of
  ``bits`` bits over its full scale (clipping at the rails when the signal exceeds it), with
  sensor noise before the converter.

Each returns a ``brakefiv-rig/1`` Dataset (no file written) and is deterministic in ``seed``.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from brakefiv.rig import format as rf

FS = 20000.0
"""Acquisition rate [Hz]."""

FULL_SCALE = {
    "speed": 200.0,
    "normal_force": 5000.0,
    "torque": 1000.0,
    "acc_tangential": 2000.0,
    "acc_normal": 2000.0,
    "sound_pressure": 200.0,
}
"""Converter full scale (+-) of every channel, in its units: above any value of a valid run."""


def adc(x: np.ndarray, full_scale: float, bits: int = 16) -> np.ndarray:
    """A converter: clip at +-``full_scale`` and round to its step (2 full_scale / 2^bits), float32."""
    step = 2 * full_scale / 2**bits
    return (np.round(np.clip(x, -full_scale, full_scale - step) / step) * step).astype(np.float32)


def _dataset(
    t: np.ndarray,
    data: dict[str, np.ndarray],
    mode: str,
    speed: float,
    force: float,
    run: int,
    ambient: float,
    pads: int,
    full_scale: dict[str, float] | None,
    bits: int,
) -> xr.Dataset:
    fsc = dict(FULL_SCALE, **(full_scale or {}))
    return xr.Dataset(
        {k: ("time", adc(v, fsc[k], bits), {"units": rf.VARIABLES[k]}) for k, v in data.items()},
        coords={"time": ("time", t, {"units": "s"})},
        attrs={
            "format": rf.FORMAT,
            "ambient_temperature": float(ambient),
            "test_mode": mode,
            "nominal_speed": float(speed),
            "nominal_normal_force": float(force),
            "run": np.int32(run),
            "friction_radius": 0.13,
            "wheel_radius": 0.46,
            "pads": np.int32(pads),
        },
    )


def _clamp(t: np.ndarray, force: float, onset: float = 0.05, rise: float = 0.05) -> np.ndarray:
    return force * np.clip((t - onset) / rise, 0.0, 1.0)


def stick_slip_drag(
    run: int = 1,
    seed: int = 0,
    speed: float = 2.0,
    duration: float = 1.2,
    force: float = 500.0,
    mu_s: float = 0.6,
    mu_k: float = 0.4,
    v_s: float = 0.3,
    pads: int = 2,
    ambient: float = 20.0,
    full_scale: dict[str, float] | None = None,
    bits: int = 16,
) -> xr.Dataset:
    """A drag at ``speed`` km/h whose pad sticks and slips (see the module doc).

    Pad: 0.4 kg, 2e6 N m-1 (354 Hz), 2 % damping; the disc surface moves at the sliding speed
    ``v_r = speed / 3.6 x 0.13 / 0.46``. Friction ``mu_k + (mu_s - mu_k) exp(-|v_rel| / v_s)``
    while slipping, up to ``mu_s`` x clamp force while sticking.
    """
    g = np.random.default_rng(1000 * seed + run)
    m, k = 0.4, 2.0e6
    c = 2 * 0.02 * np.sqrt(k * m)
    v_r = speed / 3.6 * 0.13 / 0.46
    fi = 100_000.0
    dt = 1 / fi
    n_int = int(duration * fi)
    ti = np.arange(n_int) * dt
    nf = _clamp(ti, force) * (1 + 0.002 * g.standard_normal(n_int))
    x = v = 0.0
    xs = np.empty(n_int)
    acc = np.empty(n_int)
    ff = np.empty(n_int)
    stuck = False
    for i in range(n_int):
        n_i = nf[i]
        spring = -k * x - c * v
        if stuck:
            # the pad moves with the disc while the spring force stays below breakaway
            if abs(spring) <= mu_s * n_i or n_i <= 0:
                f = -spring
                a = 0.0
                v = v_r
            else:
                stuck = False
        if not stuck:
            rel = v_r - v
            # at breakaway (rel = 0) friction opposes the spring that pulls the pad back
            direction = np.sign(rel) if rel != 0 else np.sign(-spring)
            f = direction * (mu_k + (mu_s - mu_k) * np.exp(-abs(rel) / v_s)) * n_i
            a = (f + spring) / m
            v_new = v + a * dt
            if rel != 0 and (v_r - v_new) * rel <= 0 and n_i > 0:  # relative speed crosses zero: stick
                stuck = True
                v_new = v_r
            v = v_new
        x += v * dt
        xs[i], acc[i], ff[i] = x, a, f
    # record: average groups of 5 integration steps (anti-alias), 20 kHz
    r = int(fi / FS)
    n = n_int // r

    def rec(y: np.ndarray) -> np.ndarray:
        return y[: n * r].reshape(n, r).mean(axis=1)

    t = np.arange(n) / FS
    a_t = rec(acc) + 0.2 * g.standard_normal(n)
    data = {
        "speed": np.round((speed + 0.01 * g.standard_normal(n)) / 0.01) * 0.01,
        "normal_force": rec(nf) + 10.0 + 0.5 * g.standard_normal(n),
        "torque": pads * 0.13 * rec(ff) + 0.05 * g.standard_normal(n),
        "acc_tangential": a_t,
        "acc_normal": 0.3 * a_t + 0.5 * g.standard_normal(n),
        "sound_pressure": 0.004 * np.gradient(rec(acc), 1 / FS) / 2000 + 0.02 * g.standard_normal(n),
    }
    return _dataset(t, data, "drag", speed, force, run, ambient, pads, full_scale, bits)


def squeal_stop(
    run: int = 1,
    seed: int = 0,
    speed: float = 70.0,
    deceleration: float = 6.0,
    force: float = 500.0,
    mu_s: float = 0.84,
    mu_k: float = 0.42,
    alpha: float = 2.0,
    amplitude: float = 300.0,
    frequency: float = 2300.0,
    pads: int = 2,
    ambient: float = 20.0,
    full_scale: dict[str, float] | None = None,
    bits: int = 16,
    gravity: float = 0.0,
) -> xr.Dataset:
    """A stop from ``speed`` km/h at ``deceleration`` km/h per s with a squeal (module doc).

    Friction ``mu_k + (mu_s - mu_k) exp(-alpha v_r)`` (exponential Stribeck, v_r in m s-1); the
    squeal's acceleration envelope rises logistically to ``amplitude`` m s-2 in the middle of
    the stop and its microphone level is 0.1 Pa per m s-2. ``gravity`` [m s-2] is the static
    reading of a DC-coupled tangential accelerometer (0: AC-coupled).
    """
    g = np.random.default_rng(1000 * seed + run)
    duration = 0.15 + speed / deceleration + 0.1
    n = int(duration * FS)
    t = np.arange(n) / FS
    nf = _clamp(t, force)
    braking = np.clip(t - 0.1, 0.0, None)
    spd = np.clip(speed - deceleration * braking, 0.3, None)
    spd = np.where(t < 0.1, speed, spd)
    v_r = spd / 3.6 * 0.13 / 0.46
    mu = mu_k + (mu_s - mu_k) * np.exp(-alpha * v_r)
    mid = 0.1 + 0.5 * speed / deceleration
    env = amplitude / (1 + np.exp(-(t - mid) / 0.15)) * (t > 0.1) * (spd > 2.0)
    env *= 1 + 0.05 * np.sin(2 * np.pi * 3.1 * t + run)
    f_inst = frequency * (1 - 0.02 * t / duration)
    phase = 2 * np.pi * np.cumsum(f_inst) / FS + g.uniform(0, 2 * np.pi)
    tone = env * np.sin(phase)
    broadband = (2.0 + 0.5 * spd / speed) * g.standard_normal(n)
    data = {
        "speed": np.round((spd + 0.02 * g.standard_normal(n)) / 0.02) * 0.02,
        "normal_force": nf + 10.0 + 0.5 * g.standard_normal(n),
        "torque": pads * 0.13 * mu * nf + 0.1 * g.standard_normal(n),
        "acc_tangential": gravity + tone + broadband,
        "acc_normal": 0.6 * tone + 0.8 * broadband + 0.3 * g.standard_normal(n),
        "sound_pressure": 0.1 * np.roll(tone, 30) + 0.05 * g.standard_normal(n),
    }
    return _dataset(t, data, "stop", speed, force, run, ambient, pads, full_scale, bits)
