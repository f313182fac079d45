"""The virtual rig: a physical simulator of the bench of Wang et al. (2026), sec. 2.1-2.2.

One call of :func:`simulate_run` generates one test run (a stop from ``speed`` to rest,
or a drag run held at ``speed``) as a ``brakefiv-rig/1`` Dataset, plus its ground truth
(friction law, effects, every per-run random draw) as a separate dict that goes only to
the truth file. The model and every parameter are documented in ``docs/virtual-rig.md``;
the hot loop is :func:`brakefiv.rig.kernel.integrate`.

:func:`simulate_run` is a pipeline of one function per concern:

1. :func:`parse_run` -- config parsing and checks (:class:`RunConfig`, no random numbers);
2. :func:`draw_run` -- the per-run random draws in their fixed order (:class:`RunDraws`);
3. :func:`mechanics` -- kernel parameters from the config and the draws, then the effects
   (:func:`brakefiv.rig.effects.build_effects`) and the damping from the damping ratios;
4. :func:`integrate_run` -- the compiled kernel;
5. :func:`record` -- sensor filters, sampling and noise; :func:`to_dataset` and
   :func:`truth_record` -- the two outputs.

Settings (one campaign, one temperature, one test type; see
``workflow/schemas/campaign.schema.yaml``):

``settings = {"seed", "sample_rate", "record_disc_temperature", "effects", "rig", "sensors",
"scatter", "temperature": {...}, "test": {...}}``
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.signal
import xarray as xr

from brakefiv.errors import ConfigError
from brakefiv.laws import Friction
from brakefiv.rig import kernel
from brakefiv.rig.effects import Effect, RigSetup, build_effects
from brakefiv.rig.format import FORMAT, LONG_NAMES, OPTIONAL_VARIABLES, VARIABLES
from brakefiv.rig.settings import run_normal_force, run_settings
from brakefiv.seeds import rng as make_rng
from brakefiv.units import angular_speed, speed_from_angular

__all__ = [
    "TRUTH_FORMAT",
    "RunConfig",
    "check_friction_step",
    "RunDraws",
    "draw_run",
    "integrate_run",
    "mechanics",
    "parse_run",
    "record",
    "run_settings",
    "simulate_run",
    "to_dataset",
    "truth_friction",
    "truth_record",
]

TRUTH_FORMAT = "brakefiv-truth/1"


def _get(d: Mapping[str, Any], key: str, where: str) -> Any:
    try:
        return d[key]
    except (KeyError, TypeError):
        raise ConfigError(f"virtual rig setting '{where}.{key}' is missing") from None


def _track(
    rng: np.random.Generator,
    n: int,
    circumference: float,
    rms: float,
    lmin: float,
    lmax: float,
    exponent: float,
) -> np.ndarray:
    """Random periodic track (n points over one circumference [m]) with PSD ~ k^exponent
    between wavelengths ``lmin`` and ``lmax`` [m], scaled to ``rms``. Two independent rows."""
    k = np.fft.rfftfreq(n, d=circumference / n)  # cycles per metre
    band = (k >= 1.0 / lmax) & (k <= 1.0 / lmin)
    amp = np.zeros_like(k)
    amp[band] = k[band] ** (exponent / 2.0)
    out = np.empty((2, n))
    for i in range(2):
        phase = rng.uniform(0.0, 2 * math.pi, size=k.size)
        spec = amp * np.exp(1j * phase)
        x = np.fft.irfft(spec, n=n)
        s = float(np.std(x))
        out[i] = x * (rms / s) if s > 0 else 0.0
    return out


def _ou(rng: np.random.Generator, n: int, dt: float, sigma: float, tau: float) -> np.ndarray:
    """Ornstein-Uhlenbeck path (stationary std ``sigma``, correlation time ``tau`` [s])."""
    if sigma == 0.0 or n == 0:
        return np.zeros(n)
    a = math.exp(-dt / tau)
    w = rng.standard_normal(n) * sigma * math.sqrt(1.0 - a * a)
    w[0] = rng.standard_normal() * sigma
    return scipy.signal.lfilter([1.0], [1.0, -a], w)


@dataclass(frozen=True)
class RunConfig:
    """The parsed settings of one run (no random numbers).

    Attributes: ``mode`` ``"stop"``/``"drag"``; ``speed`` nominal speed [km/h]; ``run``
    (1-based); ``ambient`` [degC]; ``fs`` sample rate and ``f_int`` integration rate [Hz];
    ``sub`` internal steps per sample; ``R`` friction and ``rw`` wheel radius [m]; ``pads``;
    ``F_nom`` nominal clamp force per pad [N]; ``n_max`` most samples of the run;
    ``omega_end`` end of a stop [rad s-1]; ``L`` table points per revolution; ``friction``
    the ground-truth law with its values (:class:`brakefiv.laws.Friction`, a friction coefficient
    of the sliding speed [m s-1]); ``v_e`` the regularisation velocity of a law's sign function
    [m s-1]; and the setting blocks ``rig``, ``sens``, ``scat``, ``test``, ``effects``,
    ``record_temp``.
    """

    mode: str
    speed: float
    run: int
    ambient: float
    fs: float
    f_int: float
    sub: int
    R: float
    rw: float
    pads: int
    F_nom: float
    n_max: int
    omega_end: float
    L: int
    rig: Mapping[str, Any]
    sens: Mapping[str, Any]
    scat: Mapping[str, Any]
    test: Mapping[str, Any]
    friction: Friction
    v_e: float
    effects: list[Any]
    record_temp: bool

    @property
    def dt(self) -> float:
        """Internal time step [s]."""
        return 1.0 / self.f_int


@dataclass(frozen=True)
class RunDraws:
    """The per-run random draws (before the effects' own draws).

    ``g`` run friction factor [1]; ``f_dev`` relative clamp-force deviation [1];
    ``rough_factor`` excitation level factor [1]; ``surface`` (2, L) roughness height [m];
    ``mu_track`` (2, L) relative friction fluctuation [1]; ``drift`` (n_max,) slow friction
    drift [1].
    """

    g: float
    f_dev: float
    rough_factor: float
    surface: np.ndarray
    mu_track: np.ndarray
    drift: np.ndarray


def parse_run(settings: Mapping[str, Any], mode: str, speed: float, run: int) -> RunConfig:
    """Read and check the settings of one run.

    Parameters
    ----------
    settings
        Output of :func:`run_settings` (one campaign, temperature and test type).
    mode
        ``"stop"`` or ``"drag"``.
    speed
        Nominal speed [km/h].
    run
        Run number (1-based).

    Returns
    -------
    The :class:`RunConfig`.

    Raises
    ------
    ConfigError
        A missing setting (named), an unknown friction law or a bad value of it, an
        integration rate that is not an integer multiple of the sample rate, or a pad count
        other than 2.
    """
    rig = _get(settings, "rig", "campaign")
    sens = _get(settings, "sensors", "campaign")
    scat = _get(settings, "scatter", "campaign")
    temp = _get(settings, "temperature", "campaign")
    test = _get(settings, "test", "campaign")
    friction = Friction.from_config(
        _get(temp, "friction", "temperature"), where=f"temperatures[ambient={temp.get('ambient')}].friction"
    )
    fs = float(settings["sample_rate"])
    f_int = float(rig["integration_rate"])
    sub = int(round(f_int / fs))
    if sub < 1 or abs(sub * fs - f_int) > 1e-9 * f_int:
        raise ConfigError(
            f"rig.integration_rate ({f_int} Hz) must be an integer multiple of sample_rate ({fs} Hz)"
        )
    pads = int(rig["pads"])
    if pads != 2:
        raise ConfigError("rig.pads must be 2 (the virtual rig models two opposed pads)")
    rw = float(rig["wheel_radius"])
    if mode == "stop":
        n_max = int(math.ceil(float(test["max_duration"]) * fs))
        omega_end = angular_speed(float(test["end_speed"]), rw)
    else:
        n_max = int(round(float(test["duration"]) * fs))
        omega_end = 0.0
    return RunConfig(
        mode=mode,
        speed=float(speed),
        run=int(run),
        ambient=float(temp["ambient"]),
        fs=fs,
        f_int=f_int,
        sub=sub,
        R=float(rig["friction_radius"]),
        rw=rw,
        pads=pads,
        F_nom=run_normal_force(test, int(run)),
        n_max=n_max,
        omega_end=omega_end,
        L=int(rig["table_size"]),
        rig=rig,
        sens=sens,
        scat=scat,
        test=test,
        friction=friction,
        v_e=float(rig.get("regularisation_velocity", 0.0)),
        effects=list(settings.get("effects", [])),
        record_temp=bool(settings.get("record_disc_temperature", False)),
    )


def draw_run(rng: np.random.Generator, cfg: RunConfig) -> RunDraws:
    """The run's random draws, in the fixed order (never reorder: it changes every file).

    Parameters
    ----------
    rng
        The run's stream ``brakefiv.seeds.rng(seed, campaign, ambient, mode, speed, run)``.
    cfg
        The parsed run settings.

    Returns
    -------
    :class:`RunDraws`: run factor, clamp-force deviation, excitation level, the roughness
    and friction-fluctuation tracks over one revolution, the friction drift.
    """
    scat = cfg.scat
    g = 1.0 + float(scat["friction_run"]) * float(rng.standard_normal())
    f_dev = float(scat["normal_force_run"]) * float(rng.standard_normal())
    rough_factor = math.exp(float(scat["roughness_run"]) * float(rng.standard_normal()))
    circ = 2 * math.pi * cfg.R
    surf_cfg, mut_cfg = cfg.rig["roughness"], cfg.rig["friction_fluctuation"]
    surface = _track(
        rng,
        cfg.L,
        circ,
        float(surf_cfg["rms"]) * rough_factor,
        float(surf_cfg["min_wavelength"]),
        float(surf_cfg["max_wavelength"]),
        float(surf_cfg["exponent"]),
    )
    mu_track = _track(
        rng,
        cfg.L,
        circ,
        float(mut_cfg["rms"]) * rough_factor,
        float(mut_cfg["min_wavelength"]),
        float(mut_cfg["max_wavelength"]),
        float(mut_cfg["exponent"]),
    )
    drift = _ou(
        rng, cfg.n_max, 1.0 / cfg.fs, float(scat["friction_drift"]), float(scat["friction_drift_time"])
    )
    return RunDraws(g, f_dev, rough_factor, surface, mu_track, drift)


def _stiff(m: float, f: float) -> float:
    """Stiffness [N m-1] of mass ``m`` [kg] with natural frequency ``f`` [Hz]."""
    return m * (2 * math.pi * f) ** 2


def mechanics(
    cfg: RunConfig, draws: RunDraws, rng: np.random.Generator
) -> tuple[dict[str, float], RigSetup, list[Effect]]:
    """Kernel parameters of the run, with the effects injected.

    Parameters
    ----------
    cfg
        The parsed run settings.
    draws
        The run's draws (friction factor, clamp-force deviation).
    rng
        The run's stream, passed on to the effects (they draw after :func:`draw_run`).

    Returns
    -------
    ``(p, setup, effects)``: the kernel parameters by name
    (:data:`brakefiv.rig.kernel.P_NAMES`, SI units), the :class:`RigSetup` the effects
    modified (clamp modulation, derived truth values) and the effect objects.

    Raises
    ------
    ConfigError
        If the effects make the clamp force non-positive somewhere on the disc, or the friction
        law is too steep for the internal step (:func:`check_friction_step`).
    """
    rig = cfg.rig
    pad_t, pad_n, disc = rig["pad_tangential"], rig["pad_normal"], rig["disc_mode"]
    m_t, k_t = float(pad_t["mass"]), _stiff(float(pad_t["mass"]), float(pad_t["frequency"]))
    m_n = float(pad_n["mass"])
    k_ntot = _stiff(m_n, float(pad_n["frequency"]))
    k_c = float(pad_n["contact_share"]) * k_ntot
    k_n = k_ntot - k_c
    m_d, k_d = float(disc["mass"]), _stiff(float(disc["mass"]), float(disc["frequency"]))
    p = {
        "dt": cfg.dt,
        "substeps": float(cfg.sub),
        "drag": 1.0 if cfg.mode == "drag" else 0.0,
        "omega0": angular_speed(cfg.speed, cfg.rw),
        "omega_end": cfg.omega_end,
        "R": cfg.R,
        "J": float(rig["inertia"]),
        "F_b": cfg.F_nom * (1.0 + draws.f_dev),
        "m_t": m_t,
        "c_t": 0.0,
        "k_t": k_t,
        "m_n": m_n,
        "c_n": 0.0,
        "k_n": k_n,
        "k_c": k_c,
        "m_d": m_d,
        "c_d": 2 * float(disc["damping_ratio"]) * math.sqrt(k_d * m_d),
        "k_d": k_d,
        "kappa": float(disc["friction_coupling"]),
        **kernel.friction_slots(cfg.friction),
        "v_e": cfg.v_e,
        "g": draws.g,
        "c_v": 0.0,
        "tau": 0.0,
        "gamma": 0.0,
        "C_th": float(rig["thermal"]["heat_capacity"]),
        "h_th": float(rig["thermal"]["cooling"]),
        "T_amb": cfg.ambient,
    }
    angles = np.arange(cfg.L) * (2 * math.pi / cfg.L)
    setup = RigSetup(p=p, clamp_mod=np.zeros(cfg.L), ambient=cfg.ambient, rng=rng, angles=angles)
    effects = build_effects(cfg.effects)
    for eff in effects:
        eff.inject(setup)
    # damping from ratios, after effects may have changed stiffnesses
    p["c_t"] = 2 * float(pad_t["damping_ratio"]) * math.sqrt(p["k_t"] * m_t)
    p["c_n"] = 2 * float(pad_n["damping_ratio"]) * math.sqrt((p["k_c"] + p["k_n"]) * m_n)
    if np.any(1.0 + setup.clamp_mod <= 0):
        raise ConfigError("effects make the clamp force non-positive somewhere on the disc")
    check_friction_step(cfg, p, setup.clamp_mod)
    return p, setup, effects


def check_friction_step(cfg: RunConfig, p: Mapping[str, float], clamp_mod: np.ndarray) -> None:
    """Raise :class:`ConfigError` when a law's regularised sign function is too steep for the step.

    A law with a sign function (Coulomb + viscous, Armstrong) is integrated with
    ``sgn(v) -> tanh(v / v_e)`` (``rig.regularisation_velocity`` = ``v_e``). Linearised about
    ``v = 0`` this adds the damping ``g N_max y'(0)`` [N s m-1] (``y'(0) ~ F_c / v_e``) to the pad
    tangential mode; the kernel's explicit (symplectic Euler) step is stable while
    ``dt g N_max y'(0) / m_t <= 1`` (half the limit 2), with ``N_max = F_b (1 + max clamp_mod)``.
    Beyond it the pad chatters about ``v_r = 0``. Eq. (1) has its own ``tanh(beta v)`` (the law's
    value, not a numerical choice) and is not checked.
    """
    f = cfg.friction
    if not f.law.sign:
        return
    if not cfg.v_e > 0.0:
        raise ConfigError(
            f"friction law {f.name!r} has a sign function: set rig.regularisation_velocity > 0 [m/s] "
            "(docs/virtual-rig.md, 'Friction laws')"
        )
    steep = float(f.smooth_slope(0.0, cfg.v_e)) * abs(float(p["g"]))
    n_max = float(p["F_b"]) * (1.0 + float(np.max(clamp_mod, initial=0.0)))
    ratio = cfg.dt * steep * n_max / float(p["m_t"])
    if ratio > 1.0:
        raise ConfigError(
            f"rig.regularisation_velocity = {cfg.v_e:g} m/s is too small for rig.integration_rate = "
            f"{cfg.f_int:g} Hz with {f.describe()}: the regularised sign rises by {steep:.4g} s/m at v = 0, "
            f"a friction damping of {steep * n_max:.4g} N s/m on the {p['m_t']:g} kg pad that needs an "
            f"internal step below {cfg.dt / ratio:.3g} s; raise the velocity to >= {cfg.v_e * ratio:.3g} m/s "
            "or the integration rate"
        )


def truth_friction(cfg: RunConfig) -> dict[str, Any]:
    """The ground-truth law of a run for the truth file: ``{"model", "params", "velocity"}``.

    ``model`` is the registry name and ``params`` its values (``brakefiv.laws.Friction.of``
    reads them back); a law with a sign function also records ``regularisation_velocity``
    [m s-1], the ``v_e`` of ``tanh(v / v_e)`` the rig integrated.
    """
    out: dict[str, Any] = {
        "model": cfg.friction.name,
        "velocity": "sliding speed at the friction radius, m/s",
        "params": cfg.friction.as_dict(),
    }
    if cfg.friction.law.sign:
        out["regularisation_velocity"] = cfg.v_e
    return out


def integrate_run(
    cfg: RunConfig, p: Mapping[str, float], draws: RunDraws, clamp_mod: np.ndarray
) -> tuple[np.ndarray, int]:
    """Run the compiled kernel (:func:`brakefiv.rig.kernel.integrate`).

    Parameters
    ----------
    cfg
        The parsed run settings.
    p
        Kernel parameters by name (:func:`mechanics`).
    draws
        The run's tracks and drift.
    clamp_mod
        Relative clamp-force modulation over one revolution (L,) [1].

    Returns
    -------
    ``(out, n)``: the internal-rate channels (:data:`brakefiv.rig.kernel.OUT_NAMES`,
    shape ``(N_OUT, n * sub)``, float32) and the number of recorded samples ``n``.

    Raises
    ------
    ConfigError
        If a stop does not reach ``stops.end_speed`` within ``stops.max_duration``.
    """
    pvec = np.array([p[name] for name in kernel.P_NAMES], dtype=np.float64)
    out = np.zeros((kernel.N_OUT, cfg.n_max * cfg.sub), dtype=np.float32)
    steps = kernel.integrate(pvec, cfg.n_max, draws.surface, draws.mu_track, clamp_mod, draws.drift, out)
    n = steps // cfg.sub
    if cfg.mode == "stop" and n >= cfg.n_max:
        raise ConfigError(
            f"stop did not reach stops.end_speed within stops.max_duration = {cfg.test['max_duration']} s"
        )
    return out[:, : n * cfg.sub], n


#: recorded channels in the order their sensor noise is drawn (never reorder)
_NOISE_ORDER = (
    "speed",
    "normal_force",
    "torque",
    "acc_tangential",
    "acc_normal",
    "sound_pressure",
    "disc_temperature",
)


def record(
    cfg: RunConfig, out: np.ndarray, n: int, rng: np.random.Generator
) -> tuple[dict[str, np.ndarray], dict[str, np.ndarray]]:
    """Sensor models: filters at the internal rate, sampling, then white noise.

    Parameters
    ----------
    cfg
        The parsed run settings (``sens``: anti-alias filter, bandwidths, noise levels).
    out
        Internal-rate channels of :func:`integrate_run`.
    n
        Number of samples.
    rng
        The run's stream (noise is drawn channel by channel in :data:`_NOISE_ORDER`).

    Returns
    -------
    ``(signals, clean)``: the recorded channels with noise and without, each ``(n,)`` in
    the units of :data:`brakefiv.rig.format.VARIABLES` (speed in km/h).
    """
    sens, fs, f_int, sub = cfg.sens, cfg.fs, cfg.f_int, cfg.sub
    aa = scipy.signal.butter(
        int(sens["antialias_order"]), float(sens["antialias_cutoff"]) * fs, fs=f_int, output="sos"
    )

    def sample(x: np.ndarray, sos: np.ndarray | None) -> np.ndarray:
        y = np.asarray(x, dtype=np.float64)
        if sos is not None and y.size:
            # filter state at rest at the first value (no start-up transient)
            y, _ = scipy.signal.sosfilt(sos, y, zi=scipy.signal.sosfilt_zi(sos) * y[0])
        return y[::sub]

    def lowpass(bw: float) -> np.ndarray:
        return scipy.signal.butter(2, min(bw, float(sens["antialias_cutoff"]) * fs), fs=f_int, output="sos")

    acc_s, mic_s, tq_s, nf_s = sens["accelerometer"], sens["microphone"], sens["torque"], sens["normal_force"]
    clean = {
        "acc_tangential": sample(out[0], aa),
        "acc_normal": sample(out[1], aa),
        "normal_force": sample(out[2], lowpass(float(nf_s["bandwidth"]))),
        "torque": sample(out[3], lowpass(float(tq_s["bandwidth"]))),
        "sound_pressure": float(mic_s["radiation"]) * sample(out[4], aa),
        "speed": speed_from_angular(sample(out[5], None), cfg.rw),
        "disc_temperature": sample(out[6], None),
    }
    noise = {
        "acc_tangential": float(acc_s["noise"]),
        "acc_normal": float(acc_s["noise"]),
        "normal_force": float(nf_s["noise"]),
        "torque": float(tq_s["noise"]),
        "sound_pressure": float(mic_s["noise"]),
        "speed": float(sens["speed"]["noise"]),
        "disc_temperature": float(sens["disc_temperature"]["noise"]),
    }
    signals = {name: clean[name] + noise[name] * rng.standard_normal(n) for name in _NOISE_ORDER}
    signals["speed"] = np.maximum(signals["speed"], 0.0)
    return signals, clean


def to_dataset(cfg: RunConfig, signals: Mapping[str, np.ndarray], n: int) -> xr.Dataset:
    """The ``brakefiv-rig/1`` Dataset of the run: only what a real rig records.

    Parameters
    ----------
    cfg
        The parsed run settings.
    signals
        Recorded channels (:func:`record`, after the effects' post-processing).
    n
        Number of samples.

    Returns
    -------
    Dataset with the variables of :data:`brakefiv.rig.format.VARIABLES` (float32, CF
    ``units``/``long_name``), ``disc_temperature`` if recorded, and the rig attributes.
    """
    time = np.arange(n) / cfg.fs
    units = dict(VARIABLES) | (dict(OPTIONAL_VARIABLES) if cfg.record_temp else {})
    return xr.Dataset(
        {
            name: ("time", signals[name].astype(np.float32), {"units": u, "long_name": LONG_NAMES[name]})
            for name, u in units.items()
        },
        coords={"time": ("time", time, {"units": "s", "long_name": LONG_NAMES["time"]})},
        attrs={
            "format": FORMAT,
            "ambient_temperature": cfg.ambient,
            "test_mode": cfg.mode,
            "nominal_speed": cfg.speed,
            "nominal_normal_force": cfg.F_nom,
            "run": np.int32(cfg.run),
            "friction_radius": cfg.R,
            "wheel_radius": cfg.rw,
            "pads": np.int32(cfg.pads),
            "source": "brakefiv virtual rig",
        },
    )


def truth_record(
    cfg: RunConfig,
    campaign: str,
    draws: RunDraws,
    p: Mapping[str, float],
    setup: RigSetup,
    effects: list[Effect],
    clean: Mapping[str, np.ndarray],
    n: int,
) -> dict[str, Any]:
    """The run's ground truth (``brakefiv-truth/1``), kept apart from the data.

    Parameters
    ----------
    cfg, campaign, draws, p, setup, effects
        The run's settings, campaign name, draws, kernel parameters and effects.
    clean
        Noise-free channels (for the peak rubbing-track temperature).
    n
        Number of samples.

    Returns
    -------
    JSON-serialisable dict: friction law, effects, derived values, draws, modal
    stiffnesses [N m-1] and frequencies [Hz], duration [s], samples.
    """
    m_t, m_n = float(p["m_t"]), float(p["m_n"])
    return {
        "format": TRUTH_FORMAT,
        "campaign": campaign,
        "ambient_temperature": cfg.ambient,
        "test_mode": cfg.mode,
        "nominal_speed": cfg.speed,
        "run": cfg.run,
        "friction": truth_friction(cfg),
        "effects": [e.truth() for e in effects],
        "derived": dict(setup.derived),
        "draws": {
            "friction_factor": draws.g,
            "normal_force_deviation": draws.f_dev,
            "clamp_force": p["F_b"],
            "roughness_factor": draws.rough_factor,
        },
        "mechanics": {
            "stiffness_tangential": p["k_t"],
            "stiffness_contact": p["k_c"],
            "stiffness_caliper": p["k_n"],
            "frequency_tangential": math.sqrt(p["k_t"] / m_t) / (2 * math.pi),
            "frequency_normal": math.sqrt((p["k_c"] + p["k_n"]) / m_n) / (2 * math.pi),
            "frequency_disc": math.sqrt(p["k_d"] / p["m_d"]) / (2 * math.pi),
        },
        "duration": float(n / cfg.fs),
        "samples": int(n),
        "disc_temperature_max": float(np.max(clean["disc_temperature"])) if n else cfg.ambient,
    }


def simulate_run(
    settings: Mapping[str, Any], mode: str, speed: float, run: int, campaign: str
) -> tuple[xr.Dataset, dict[str, Any]]:
    """Generate one virtual-rig run.

    Parameters
    ----------
    settings
        Output of :func:`run_settings` (one campaign, temperature and test type).
    mode
        ``"stop"`` (free deceleration from ``speed``) or ``"drag"`` (held at ``speed``).
    speed
        Nominal speed [km/h].
    run
        Run number, >= 1.
    campaign
        Campaign name (part of the random stream's key).

    Returns
    -------
    ``(dataset, truth)``: the dataset holds only what a real rig records
    (``brakefiv-rig/1``, :func:`to_dataset`); ``truth`` the friction law, the effects and
    every per-run random draw (:func:`truth_record`). Random numbers come from
    ``brakefiv.seeds.rng(seed, campaign, ambient, mode, speed, run)``, in a fixed order,
    so the same settings give bit-identical output.

    Raises
    ------
    ConfigError
        Bad or missing settings (:func:`parse_run`, :func:`mechanics`) or a stop that does
        not end in time (:func:`integrate_run`).
    """
    cfg = parse_run(settings, mode, speed, run)
    rng = make_rng(int(settings["seed"]), campaign, cfg.ambient, mode, float(speed), int(run))
    draws = draw_run(rng, cfg)
    p, setup, effects = mechanics(cfg, draws, rng)
    out, n = integrate_run(cfg, p, draws, setup.clamp_mod)
    signals, clean = record(cfg, out, n, rng)
    del out
    time = np.arange(n) / cfg.fs
    for eff in effects:
        eff.post(signals, time, setup)
    return to_dataset(cfg, signals, n), truth_record(cfg, campaign, draws, p, setup, effects, clean, n)
