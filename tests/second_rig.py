"""A second, structurally different brake-rig data generator for the diagnosis tests.

It shares no physics code with ``brakefiv.rig`` (only the format helper
:func:`brakefiv.rig.format.write_rig`, which validates and writes ``brakefiv-rig/1`` files), so
that the hidden-effect matrix of the diagnosis is not tuned to the virtual rig. Differences from
the virtual rig, on purpose:

* friction law: a rational (Lorentzian) decay from the breakaway level ``mu_0`` to the sliding
  level ``mu_d`` with a creep regulariser, mu(v) = (mu_d + (mu_0 - mu_d) / (1 + (v / v_s)^2))
  (1 - exp(-v / v_e)), not the exponential Stribeck law the diagnosis uses as baseline;
* rig dynamics: the disc decelerates under its own friction torque (inertia ``inertia``), the
  clamp force rises through a first-order actuator (``actuator_tau``), drags are speed-held;
* pad: two modes of its own frequencies and dampings, excited by the friction-force
  fluctuation; the microphone hears both modes (radiation) plus room noise;
* noise: run-to-run level scatter drawn log-normally, an AR(1) wander of mu, coloured torque
  noise, white force noise, a quantised speed encoder;
* hidden effects: viscous friction (+ c_v v_r), thermal fade as an exponential factor
  exp(-gamma (T_disc - T_amb)) of a one-node disc with its own heat capacity and cooling, a
  first-order friction lag of time constant ``tau``; optional, off by default: a pad stiffness
  that changes with the ambient temperature (every pad mode's frequency scaled by
  sqrt(1 + coefficient (T_ref - T_amb))) and a disc runout (clamp force
  F (1 + A cos(n theta)) of the disc angle theta);
* optional rig option ``stick_slip`` (off by default): the pad's first tangential mode as a
  degree of freedom of its own, m x'' + c x' + k x = N mu(v_r - x'), driven by the friction at
  the relative sliding speed. Where N |d mu / d v| exceeds c the sliding is unstable and the
  pad stick-slips (a limit cycle, recorded in torque and acceleration); elsewhere it rides
  along.

Options (absent: off, the defaults others' tests rely on):

* ``feedback = {mass, forcing, gain, substeps}``: the first pad mode is a mass ``mass`` [kg]
  held by the friction contact, ``x'' + 2 zeta w x' + w^2 x = u + N (mu(v_r - x') - mu(v_r)) / m``
  (the friction law odd-extended through zero, so the pad can stick and slip): its negative
  slope de-damps the mode and self-excites it where ``N mu' / (2 m w) < -zeta``; ``u`` is the
  excitation below times ``forcing`` [m s-2], the recorded ``acc_tangential`` is ``gain x''``
  plus ``second`` (default 0.3) times the second mode and noise (``acc_normal``: 0.3 ``gain
  x''`` plus three times that of the second mode). Integrated by RK4 with ``substeps`` steps
  per sample;
* ``excitation = {kind: band, low, high}``: the excitation is white noise band-limited to
  ``low .. high`` [Hz] (a temporal, band-limited process) instead of the default white noise.

Ground truth is returned apart from the files (``truth`` dict); the analysis never sees it.
Everything is computed on a coarse integration grid ``dt_int`` and interpolated to the sample
rate, which keeps a 10 kHz campaign cheap.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from brakefiv.rig.format import write_rig

UNITS = {
    "speed": "km/h",
    "normal_force": "N",
    "torque": "N m",
    "acc_tangential": "m s-2",
    "acc_normal": "m s-2",
    "sound_pressure": "Pa",
    "disc_temperature": "degC",
}


def friction_law(v: np.ndarray, mu_0: float, mu_d: float, v_s: float, v_e: float) -> np.ndarray:
    """Steady friction coefficient [1] at sliding speed ``v`` [m s-1] (rational decay law)."""
    v = np.abs(np.asarray(v, float))
    return (mu_d + (mu_0 - mu_d) / (1.0 + (v / v_s) ** 2)) * (1.0 - np.exp(-v / v_e))


def _ar1(g: np.random.Generator, n: int, dt: float, sigma: float, tau: float) -> np.ndarray:
    """Stationary AR(1) sequence of std ``sigma`` and correlation time ``tau`` [s]."""
    from scipy.signal import lfilter

    a = math.exp(-dt / tau)
    e = g.normal(0.0, sigma * math.sqrt(1 - a * a), n)
    x, _ = lfilter([1.0], [1.0, -a], e, zi=[a * g.normal(0.0, sigma)])
    return x


def _mode(force: np.ndarray, fs: float, f0: float, zeta: float) -> np.ndarray:
    """Response of a damped oscillator (unit mass-normalised gain) to ``force``, exact recursion."""
    from scipy.signal import lfilter

    w = 2 * math.pi * f0
    wd = w * math.sqrt(1 - zeta * zeta)
    dt = 1.0 / fs
    r = math.exp(-zeta * w * dt)
    b = [0.0, r * math.sin(wd * dt) / wd * w * w]
    a = [1.0, -2 * r * math.cos(wd * dt), r * r]
    return lfilter(b, a, force)


def _stick_slip_kernel(v_r, nf, g_fac, eps, law, c_v, mass, stiff, damp, fs, substeps):
    """Pad tangential degree of freedom driven by friction at the relative sliding speed.

    m x'' + c x' + k x = F, F = N g (mu(v_r - x') + c_v (v_r - x')) (1 + eps) with the rational
    law (odd in the relative speed) and the friction fluctuation ``eps`` (per sample);
    semi-implicit Euler with ``substeps`` steps per sample.
    Returns the friction coefficient F / N and the pad acceleration [m s-2] at every sample.
    """
    mu_0, mu_d, v_s, v_e = law
    n = v_r.size
    mu_out = np.empty(n)
    acc_out = np.empty(n)
    h = 1.0 / fs / substeps
    x = 0.0
    xd = 0.0
    for i in range(n):
        f_sum = 0.0
        a_sum = 0.0
        for _ in range(substeps):
            vr = v_r[i] - xd
            av = abs(vr)
            mu = (mu_d + (mu_0 - mu_d) / (1.0 + (av / v_s) ** 2)) * (1.0 - math.exp(-av / v_e))
            mu = g_fac[i] * ((mu if vr >= 0.0 else -mu) + c_v * vr)
            f = nf[i] * mu * (1.0 + eps[i])
            a = (f - stiff * x - damp * xd) / mass
            xd += h * a
            x += h * xd
            f_sum += f
            a_sum += a
        mu_out[i] = f_sum / substeps / max(nf[i], 1e-9)
        acc_out[i] = a_sum / substeps
    return mu_out, acc_out


try:  # numba is in the locked environment; the kernel runs millions of substeps per run
    import numba

    _stick_slip = numba.njit(cache=False)(_stick_slip_kernel)
except ImportError:  # pragma: no cover
    _stick_slip = _stick_slip_kernel


@functools.cache
def _feedback_kernel():
    """The compiled RK4 loop of the ``feedback`` option (numba; built on first use)."""
    import numba

    @numba.njit(cache=False)
    def run(u, vr, nf, fs, f0, zeta, mass, mu_0, mu_d, v_s, v_e, level, sub):  # pragma: no cover - compiled
        w = 2.0 * math.pi * f0
        h = 1.0 / (fs * sub)
        n = u.size
        out = np.empty(n)
        x, v = 0.0, 0.0

        def mu(s):
            a = abs(s)
            m = (mu_d + (mu_0 - mu_d) / (1.0 + (a / v_s) ** 2)) * (1.0 - math.exp(-a / v_e)) * level
            return m if s >= 0.0 else -m

        for i in range(n):
            ui, vri, ki = u[i], vr[i], nf[i] / mass
            m0 = mu(vri)
            for _ in range(sub):
                a1 = -2.0 * zeta * w * v - w * w * x + ui + ki * (mu(vri - v) - m0)
                x2, v2 = x + 0.5 * h * v, v + 0.5 * h * a1
                a2 = -2.0 * zeta * w * v2 - w * w * x2 + ui + ki * (mu(vri - v2) - m0)
                x3, v3 = x + 0.5 * h * v2, v + 0.5 * h * a2
                a3 = -2.0 * zeta * w * v3 - w * w * x3 + ui + ki * (mu(vri - v3) - m0)
                x4, v4 = x + h * v3, v + h * a3
                a4 = -2.0 * zeta * w * v4 - w * w * x4 + ui + ki * (mu(vri - v4) - m0)
                x += h / 6.0 * (v + 2.0 * v2 + 2.0 * v3 + v4)
                v += h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4)
            out[i] = -2.0 * zeta * w * v - w * w * x + ui + ki * (mu(vri - v) - m0)
        return out

    return run


def simulate_run(
    rig: Mapping[str, Any],
    temp: Mapping[str, Any],
    mode: str,
    speed: float,
    force: float,
    effects: Mapping[str, Mapping[str, float]],
    seed: int,
    duration: float = 0.0,
) -> tuple[xr.Dataset, dict]:
    """One run: (``brakefiv-rig/1`` Dataset without the ``run`` attribute, its truth).

    ``rig``: sample_rate [Hz], friction_radius, wheel_radius [m], pads, inertia [kg m2],
    actuator_tau [s], preload [N], lead [s], modes [[f Hz, zeta], ...], heat_capacity [J K-1],
    cooling [W K-1], scatter (run level, relative), wander (relative), record_disc_temperature;
    optional ``stick_slip`` {mass [kg], frequency [Hz] and damping_ratio of the pad's tangential
    degree of freedom (default: the first mode's), substeps per sample, fluctuation (relative
    std of the friction force per sample, default 0.05), modes: test modes it applies to
    (default both)}: that degree of freedom is then the first mode of every channel, and the
    second mode is forced by the same friction-force fluctuation.
    ``effects`` may also hold ``pad_stiffness_temperature`` {coefficient [K-1],
    reference_temperature [degC], default 15} and ``disc_runout`` {order, amplitude}.
    ``temp``: ambient [degC] and the friction law's parameters. ``mode`` stop|drag at
    ``speed`` [km/h], clamp force ``force`` [N]; ``duration`` [s] of a drag.
    """
    g = np.random.default_rng(seed)
    fs = float(rig["sample_rate"])
    dt = float(rig["dt_int"])
    rf, rw, pads = float(rig["friction_radius"]), float(rig["wheel_radius"]), int(rig["pads"])
    amb = float(temp["ambient"])
    law = {k: float(temp[k]) for k in ("mu_0", "mu_d", "v_s", "v_e")}
    level = float(np.exp(g.normal(0.0, rig["scatter"])))
    lead = float(rig["lead"])
    t_max = lead + (duration if mode == "drag" else 600.0)
    n_max = int(t_max / dt) + 2
    wander = _ar1(g, n_max, dt, rig["wander"], 0.7)
    omega = speed / 3.6 / rw  # disc angular speed [rad s-1]
    n_act = 0.0
    mu_lag = None
    temp_disc = amb
    rows = []
    tau_m = effects.get("friction_memory", {}).get("tau")
    c_v = effects.get("viscous_friction", {}).get("c_v", 0.0)
    gamma = effects.get("thermal_fade", {}).get("gamma", 0.0)
    runout = effects.get("disc_runout")
    theta = 0.0
    modes = [(float(f), float(z)) for f, z in rig["modes"]]
    if "pad_stiffness_temperature" in effects:
        e = effects["pad_stiffness_temperature"]
        ratio = max(1.0 + e["coefficient"] * (e.get("reference_temperature", 15.0) - amb), 0.2)
        modes = [(f * math.sqrt(ratio), z) for f, z in modes]
    stick = rig.get("stick_slip")
    if stick and mode not in stick.get("modes", ("stop", "drag")):
        stick = None
    if stick and tau_m:
        raise ValueError("second rig: stick_slip does not model friction memory")
    for i in range(n_max):
        t = i * dt
        target = force if t >= lead else 0.0
        n_act += (target - n_act) * (1 - math.exp(-dt / rig["actuator_tau"]))
        nf = float(rig["preload"]) + n_act
        if runout:
            nf = float(rig["preload"]) + n_act * (
                1.0 + runout["amplitude"] * math.cos(int(runout["order"]) * theta)
            )
        v_r = omega * rf
        mu_ss = (law["mu_d"] + (law["mu_0"] - law["mu_d"]) / (1.0 + (v_r / law["v_s"]) ** 2)) * (
            1.0 - math.exp(-v_r / law["v_e"])
        ) + c_v * v_r
        if tau_m:
            mu_lag = (
                mu_ss
                if mu_lag is None or n_act < 0.05 * force
                else (mu_lag + (mu_ss - mu_lag) * (1 - math.exp(-dt / tau_m)))
            )
            mu = mu_lag
        else:
            mu = mu_ss
        g_fac = level * (1 + wander[i]) * math.exp(-gamma * (temp_disc - amb))
        mu = mu * level * (1 + wander[i]) * math.exp(-gamma * (temp_disc - amb))
        torque = pads * mu * nf * rf
        power = torque * omega
        temp_disc += dt * (power - rig["cooling"] * (temp_disc - amb)) / rig["heat_capacity"]
        theta += omega * dt
        rows.append((t, omega, nf, torque, temp_disc, mu, g_fac))
        if mode == "stop" and t > lead:
            omega = max(omega - dt * torque / rig["inertia"], 0.0)
            if omega * rw * 3.6 < 0.3:
                break
        if mode == "drag" and t >= t_max:
            break
    arr = np.array(rows)
    n = int(arr[-1, 0] * fs) + 1
    time = np.arange(n) / fs
    col = {
        k: np.interp(time, arr[:, 0], arr[:, j])
        for j, k in enumerate(("t", "w", "n", "T", "disc", "mu", "g"), 0)
    }
    acc_stick = None
    if stick:
        f_t, z_t = modes[0]
        f_t = float(stick.get("frequency", f_t))
        z_t = float(stick.get("damping_ratio", z_t))
        m_t = float(stick["mass"])
        w_t = 2 * math.pi * f_t
        law_v = np.array([law["mu_0"], law["mu_d"], law["v_s"], law["v_e"]])
        # friction without the level factors: they are applied inside the kernel (g)
        eps = np.random.default_rng(seed + 1).normal(0.0, float(stick.get("fluctuation", 0.05)), n)
        mu_i, acc_stick = _stick_slip(
            col["w"] * rf,
            col["n"],
            col["g"],
            eps,
            law_v,
            float(c_v),
            m_t,
            m_t * w_t * w_t,
            2 * z_t * m_t * w_t,
            fs,
            int(stick.get("substeps", 20)),
        )
        col["T"] = pads * mu_i * col["n"] * rf
    spd = col["w"] * rw * 3.6
    spd = np.round(spd / 0.02) * 0.02  # encoder quantisation, 0.02 km/h
    nf = col["n"] * (1 + g.normal(0, 0.004, n))
    nf = np.maximum(nf, 1.0)
    tq_noise = _ar1(g, n, 1 / fs, 0.02 * force * rf * 0.4, 0.002) + g.normal(0, 0.01 * force * rf * 0.4, n)
    tq = col["T"] + tq_noise
    # friction-force fluctuation drives the pad modes; more excitation at higher sliding speed
    white = g.normal(0, 1, n)
    exc = rig.get("excitation")
    if exc is not None and exc.get("kind") == "band":
        spec = np.fft.rfft(white)
        fr = np.fft.rfftfreq(n, 1.0 / fs)
        spec[(fr < float(exc["low"])) | (fr > float(exc["high"]))] = 0.0
        white = np.fft.irfft(spec, n) * math.sqrt(fs / 2.0 / max(float(exc["high"]) - float(exc["low"]), 1.0))
    excite = white * (0.2 + col["w"] * rf) * np.sqrt(np.maximum(col["n"], 0) / 1000)
    accs = [_mode(excite, fs, f, z) for f, z in modes]
    if acc_stick is not None:
        # the first tangential mode is the pad's degree of freedom (forced by the friction-force
        # fluctuation, self-excited where the sliding is unstable); the second mode is forced by
        # the same physical force, so that both are on one scale
        # (_mode's gain is per sample: / fs for the response to a force [N] on the mass m_t)
        force_fluct = mu_i * col["n"] * eps / (1.0 + eps)
        accs = [acc_stick, _mode(force_fluct / m_t, fs, *modes[1]) / fs]
    fb = rig.get("feedback")
    if fb is not None:
        f0, z0 = modes[0]
        kernel = _feedback_kernel()
        mode1 = kernel(
            np.ascontiguousarray(excite * float(fb["forcing"])),
            np.ascontiguousarray(col["w"] * rf),
            np.ascontiguousarray(np.maximum(col["n"], 0.0)),
            fs,
            float(f0),
            float(z0),
            float(fb["mass"]),
            law["mu_0"],
            law["mu_d"],
            law["v_s"],
            law["v_e"],
            level,
            int(fb.get("substeps", 16)),
        )
        acc_t = (
            float(fb.get("gain", 1.0)) * mode1 + float(fb.get("second", 0.3)) * accs[1] + g.normal(0, 0.05, n)
        )
    else:
        acc_t = 0.8 * accs[0] + 0.3 * accs[1] + g.normal(0, 0.05, n)
    if fb is not None:  # the normal channel sees the same first mode and three times the second
        acc_n = 0.3 * float(fb.get("gain", 1.0)) * mode1 + 3.0 * float(fb.get("second", 0.3)) * accs[1]
        acc_n = acc_n + g.normal(0, 0.05, n)
    else:
        acc_n = 0.3 * accs[0] + 0.9 * accs[1] + g.normal(0, 0.05, n)
    sound = 0.02 * (accs[0] + accs[1]) + g.normal(0, 0.002, n)
    data = {
        "speed": spd,
        "normal_force": nf,
        "torque": tq,
        "acc_tangential": acc_t,
        "acc_normal": acc_n,
        "sound_pressure": sound,
    }
    if rig["record_disc_temperature"]:
        # thermocouple: first-order lag of 0.3 s, 0.1 K noise
        from scipy.signal import lfilter

        a = 1 - math.exp(-1 / fs / 0.3)
        lag, _ = lfilter([a], [1, -(1 - a)], col["disc"], zi=[(1 - a) * col["disc"][0]])
        data["disc_temperature"] = lag + g.normal(0, 0.1, n)
    ds = xr.Dataset(
        {k: ("time", v.astype("f4"), {"units": UNITS[k], "long_name": k}) for k, v in data.items()},
        coords={"time": ("time", time, {"units": "s"})},
        attrs={
            "format": "brakefiv-rig/1",
            "ambient_temperature": amb,
            "test_mode": mode,
            "nominal_speed": float(speed),
            "nominal_normal_force": float(force),
            "friction_radius": rf,
            "wheel_radius": rw,
            "pads": pads,
            "source": "second test generator (tests/second_rig.py)",
        },
    )
    return ds, {"level": level, "max_disc_rise": float(col["disc"].max() - amb)}


def write_campaign(
    directory: Path,
    rig: Mapping[str, Any],
    temps: Sequence[Mapping[str, Any]],
    programme: Mapping[str, Any],
    effects: Mapping[str, Mapping[str, float]],
    seed: int,
) -> dict:
    """Write every run of the programme as ``brakefiv-rig/1`` files under ``directory``.

    ``programme``: stops {runs, speed, normal_force: [N, ...] alternating}, drags {runs,
    speeds, duration, normal_force}. Returns the truth (effects and per-run draws), which the
    caller keeps apart from the files.
    """
    directory.mkdir(parents=True, exist_ok=True)
    truth = {"effects": [{"name": k, "params": dict(v)} for k, v in effects.items()], "runs": []}
    k = 0
    for temp in temps:
        st = programme["stops"]
        forces = st["normal_force"] if isinstance(st["normal_force"], list) else [st["normal_force"]]
        jobs = [
            ("stop", float(st["speed"]), r, forces[(r - 1) % len(forces)], 0.0)
            for r in range(1, st["runs"] + 1)
        ]
        dr = programme["drags"]
        for v in dr["speeds"]:
            jobs += [
                ("drag", float(v), r, float(dr["normal_force"]), float(dr["duration"]))
                for r in range(1, dr["runs"] + 1)
            ]
        for mode, v, r, f, dur in jobs:
            k += 1
            ds, tr = simulate_run(rig, temp, mode, v, f, effects, seed * 7919 + k, dur)
            ds.attrs["run"] = r
            path = directory / f"T{temp['ambient']:g}" / f"{mode}_v{v:g}_run{r}.nc"
            write_rig(ds, path)
            truth["runs"].append({"file": str(path.relative_to(directory)), **tr})
    return truth
