"""Time-domain runs of the calibrated rig model: stops and drags with the calibrated forcing.

The calibrated model is paper A's rig configuration (Wang et al. 2026, eqs 6-9) with the pad
tangential mode of a calibration parameter set (:class:`brakefiv.calibrate.model.Mode`:
``k1 = m w_n^2``, ``c1 = 2 zeta_s m w_n``), the friction law identified on the training runs,
and the stochastic pad forcing of the calibrated family (:mod:`brakefiv.calibrate.forcing`);
the self-excitation comes from the model's own friction feedback ``F_b mu(v_r)``.

The forcing inside the mode band (``mode_band_low .. mode_band_high`` of the calibration) is
integrated with the model, at ``forcing_samples_per_period`` samples per period of the band's
top; the forcing outside it (the rest of the calibrated band, where the mode's response is
linear and far from resonance) passes through the mode's linear gain ``H_a`` in the frequency
domain and is added to the output, as is the measurement floor ``N_0``: the stops' spectra
then have the measured broadband content without integrating the model at 10 x 7 kHz. Each
run has its own forcing realisation (seeded from config, campaign, temperature and run).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from brakefiv.calibrate.forcing import forcing_series
from brakefiv.calibrate.model import Mode
from brakefiv.parallel import fork_map
from brakefiv.seeds import rng as make_rng
from brakefiv.simulate import runs
from brakefiv.simulate.model import BrakeModel
from brakefiv.units import speed_from_angular

__all__ = [
    "calibrated_model",
    "published_frequency",
    "mode_band",
    "forced_numerics",
    "outside_response",
    "simulate_stops",
    "simulate_drags",
]


def calibrated_model(
    model: BrakeModel, cal: Mapping[str, Any] | Mode, pad_mass: float | None = None
) -> BrakeModel:
    """``model`` with the calibrated pad tangential stiffness and structural damping: of a
    calibration document (its central set) or of a :class:`~brakefiv.calibrate.model.Mode`
    (then ``pad_mass`` [kg] is the calibration's).

    Parameters
    ----------
    model : BrakeModel
        The rig model.
    cal : Mapping or Mode
        A calibration document or one of its modes.
    pad_mass : float or None
        Pad mass [kg] of the calibration (with a Mode).

    Returns
    -------
    BrakeModel
        ``model`` with the calibrated pad stiffness and structural damping.
    """
    if isinstance(cal, Mode):
        m = float(pad_mass if pad_mass is not None else model.pad_mass)
        wn = cal.wn
        return model.replace(
            pad_stiffness=m * wn**2, pad_damping=2.0 * cal.structural_damping_ratio * m * wn, pad_mass=m
        )
    t = cal["tangential"]
    return model.replace(
        pad_stiffness=float(t["stiffness"]),
        pad_damping=float(t["structural_damping"]),
        pad_mass=float(cal["pad_mass"]),
    )


def published_frequency(model: BrakeModel) -> float:
    """Undamped pad tangential natural frequency sqrt(k1/m)/(2 pi) [Hz] of a model."""
    return math.sqrt(model.pad_stiffness / model.pad_mass) / (2.0 * math.pi)


def mode_band(cal: Mapping[str, Any]) -> tuple[float, float]:
    t = cal["tangential"]
    return float(t["mode_band_low"]), float(t["mode_band_high"])


def forced_numerics(
    cal: Mapping[str, Any], sampling_rate: float, cfg: Mapping[str, Any], numerics: runs.Numerics
) -> tuple[float, float, runs.Numerics]:
    """(forcing step, output step [s], integrator settings) of a calibrated run: the output at
    the data's rate, the forcing at ``forcing_samples_per_period`` samples per period of the
    mode band's top, the integrator step capped at the forcing's."""
    dt_out = 1.0 / float(sampling_rate)
    dt_f = min(dt_out, 1.0 / (float(cfg["forcing_samples_per_period"]) * mode_band(cal)[1]))
    num = runs.Numerics(
        rtol=numerics.rtol, atol=numerics.atol, h_max=min(numerics.h_max, dt_f), dt_out=dt_out
    )
    return dt_f, dt_out, num


def outside_response(
    mode: Mode, speed: np.ndarray, dt: float, inner: tuple[float, float], rng: np.random.Generator
) -> np.ndarray:
    """Pad acceleration [m s-2] from the forcing outside ``inner`` (the mode band) through the
    mode's linear gain ``H_a = r^2 / (r^2 - 1 - 2 i zeta_s r)``, plus the measurement floor
    ``N_0``, sampled every ``dt`` [s] along ``speed`` [km/h]."""
    fc = mode.forcing
    n = speed.size
    u = np.zeros(n)
    for band in ((fc.band[0], inner[0]), (inner[1], fc.band[1])):
        if band[1] > band[0]:
            u += forcing_series(fc, speed, dt, rng, band)
    nfft = 1 << int(math.ceil(math.log2(max(n, 2))))
    fr = np.fft.rfftfreq(nfft, dt)
    r = fr / mode.frequency
    h = r**2 / (r**2 - 1.0 - 2j * mode.structural_damping_ratio * r)
    out = np.fft.irfft(np.fft.rfft(u, nfft) * h, nfft)[:n]
    if fc.floor > 0:
        out += rng.standard_normal(n) * math.sqrt(fc.floor / (2.0 * dt))
    return out


def simulate_stops(
    model: BrakeModel,
    modes: Sequence[Mode],
    cal: Mapping[str, Any],
    v_start: float,
    v_end: float,
    t_max: float,
    numerics: runs.Numerics,
    perturbation: float,
    cfg: Mapping[str, Any],
    campaign: str,
    temp: float,
    sampling_rate: float,
    speed_history: tuple[np.ndarray, np.ndarray],
    workers: int = 1,
) -> list[dict[str, Any]]:
    """One calibrated stop per entry of ``modes`` (parameter sets), each with its forcing
    realisation; returns the :func:`brakefiv.simulate.runs.run_stop` results plus ``speed``
    [km/h] and ``acc`` (pad tangential acceleration [m s-2], with the out-of-band response).
    Only the first stop keeps its whole state (``y``, ``f``); the others keep ``t``, ``speed``,
    ``acc`` (bounded memory for long records).

    ``speed_history = (t [s], speed [km/h])``: the mean-motion speed along which the forcing
    envelope is laid (the unforced stop of the same rig, whose rigid-body deceleration the
    small vibration hardly changes); held at its last value beyond its end. ``workers``:
    processes (each stop has its own keyed stream, so the stops do not depend on it)."""
    dt_f, dt_out, num = forced_numerics(cal, sampling_rate, cfg, numerics)
    th, vh = (np.asarray(x, dtype=float) for x in speed_history)
    v_hist = np.interp(np.arange(int(math.ceil(th[-1] / dt_f)) + 2) * dt_f, th, vh)
    inner = mode_band(cal)
    m = float(cal["pad_mass"])

    def one(k: int) -> dict[str, Any]:
        mode = modes[k]
        cm = calibrated_model(model, mode, m)
        fr = mode.friction
        gen = make_rng(int(cfg["seed"]), "calibrated-stop", campaign, float(temp), k)
        u = forcing_series(mode.forcing, v_hist, dt_f, gen, inner)
        res = runs.run_stop(cm, fr, v_start, v_end, t_max, num, perturbation, forcing=(dt_f, u))
        res["speed"] = speed_from_angular(res["y"][:, 5], cm.rolling_radius)
        gen_o = make_rng(int(cfg["seed"]), "calibrated-stop-outside", campaign, float(temp), k)
        res["acc"] = res["f"][:, 1] + outside_response(mode, res["speed"], dt_out, inner, gen_o)
        if k > 0:
            res = {key: res[key] for key in ("t", "speed", "acc", "steps", "rejected")}
        return res

    return fork_map(one, range(len(modes)), workers)


def simulate_drags(
    model: BrakeModel,
    modes: Sequence[Mode],
    cal: Mapping[str, Any],
    speed_kmh: float,
    duration: float,
    settle: float,
    numerics: runs.Numerics,
    perturbation: float,
    cfg: Mapping[str, Any],
    campaign: str,
    temp: float,
    sampling_rate: float,
    workers: int = 1,
) -> list[dict[str, Any]]:
    """One calibrated drag at constant ``speed_kmh`` per entry of ``modes``, each with its own
    forcing realisation (seed: config, campaign, temperature, drag speed, drag number). Each
    lasts ``settle + duration`` [s]; the first ``settle`` seconds (the measured records'
    excluded transient) are dropped. Returns per drag ``t`` [s] and ``acc`` (pad tangential
    acceleration [m s-2]) sampled at ``sampling_rate``."""
    dt_f, dt_out, num = forced_numerics(cal, sampling_rate, cfg, numerics)
    total = float(settle) + float(duration)
    n_f = int(math.ceil(total / dt_f)) + 2
    inner = mode_band(cal)
    m = float(cal["pad_mass"])

    def one(k: int) -> dict[str, Any]:
        mode = modes[k]
        cm = calibrated_model(model, mode, m)
        gen = make_rng(int(cfg["seed"]), "calibrated-drag", campaign, float(temp), float(speed_kmh), k)
        u = forcing_series(mode.forcing, np.full(n_f, float(speed_kmh)), dt_f, gen, inner)
        res = runs.run_constant(cm, mode.friction, speed_kmh, total, num, perturbation, forcing=(dt_f, u))
        keep = res["t"] >= float(settle) - 0.5 * dt_out
        t = res["t"][keep] - res["t"][keep][0]
        gen_o = make_rng(
            int(cfg["seed"]), "calibrated-drag-outside", campaign, float(temp), float(speed_kmh), k
        )
        acc = res["f"][keep, 1] + outside_response(
            mode, np.full(t.size, float(speed_kmh)), dt_out, inner, gen_o
        )
        return {"t": t, "acc": acc}

    return fork_map(one, range(len(modes)), workers)
