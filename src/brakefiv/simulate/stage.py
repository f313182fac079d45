"""Stage functions of the simulate rules: one call per rule script, no Snakemake here.

Each function takes input paths / config dicts and returns what the rule writes.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import xarray as xr

from brakefiv.errors import InputDataError
from brakefiv.io import read_json
from brakefiv.laws import Friction
from brakefiv.simulate import runs, stability, sweep
from brakefiv.simulate.model import train_model

__all__ = [
    "bifurcation",
    "claims_table",
    "load_friction",
    "load_identified",
    "onset_table",
    "regularisation",
    "simulate_constant",
    "simulate_stop",
    "stability_maps",
    "temperature_sweep",
]


def load_friction(path: str) -> Friction:
    """The identified law with its values from an identify ``params.json``.

    Any law of the registry (:meth:`brakefiv.laws.Friction.from_document`); the brake model
    needs a friction coefficient (``quantity`` ``mu``) of the sliding speed in m/s
    (``velocity`` ``linear``), with values inside the law's physical bounds
    (:meth:`brakefiv.laws.FrictionLaw.violations`; eq. (1): ``mu_k, mu_s, alpha >= 0``,
    ``beta > 0``).

    Raises
    ------
    InputDataError
        Naming ``path`` and the key: unreadable file, unknown law, missing or non-finite
        parameter, another quantity or velocity, or a value out of bounds.
    """
    try:
        data = read_json(path)
    except (OSError, ValueError) as exc:
        raise InputDataError(f"{path}: cannot read identification result ({exc})") from exc
    if not isinstance(data, dict):
        raise InputDataError(f"{path}: expected a JSON object")
    friction = Friction.from_document(data, path)
    if friction.quantity != "mu" or friction.velocity != "linear":
        raise InputDataError(
            f"{path}: the brake model needs a friction coefficient law (quantity 'mu') of the sliding "
            f"speed in m/s (velocity 'linear'), got quantity {friction.quantity!r}, velocity "
            f"{friction.velocity!r}"
        )
    bad = friction.law.violations(friction.values)
    if bad:
        raise InputDataError(
            f"{path}: params of law {friction.name!r} out of physical bounds: {', '.join(bad)}"
        )
    return friction


def load_identified(paths: dict[float, str]) -> dict[float, Friction]:
    """Temperature [degC] -> identified law (:func:`load_friction`) of each ``params.json``."""
    return {float(t): load_friction(p) for t, p in paths.items()}


def regularisation(cfg: dict[str, Any]) -> float:
    """``simulate.numerics.regularisation_velocity`` [m/s] of ``cfg`` (the ``simulate`` section).

    0 when absent (a config without the key, e.g. built before it existed): then only laws without a
    sign function can be simulated (:meth:`~brakefiv.simulate.model.BrakeModel.check_friction`).
    """
    return float(cfg["numerics"].get("regularisation_velocity", 0.0))


def _constant_measures(
    cfg: dict[str, Any],
    model: Any,
    friction: Friction,
    speed: float,
    duration: float | None = None,
    discard: float | None = None,
) -> tuple[dict, dict]:
    c = cfg["constant"]
    num = runs.Numerics.from_config(cfg["numerics"])
    res = runs.run_constant(model, friction, speed, duration or c["duration"], num, c["perturbation"])
    meas = runs.response_measures(
        model, res, c["discard"] if discard is None else discard, c["stick_tolerance"]
    )
    return res, meas


def simulate_constant(
    params_path: str, cfg: dict[str, Any], temp: float, speed: float, campaign: str
) -> xr.Dataset:
    """Constant-speed run of the train configuration (paper A Figs 12-15; rule simulate_constant).

    Parameters
    ----------
    params_path
        The identified law (``params.json``, any law of the registry, :func:`load_friction`).
    cfg
        The ``simulate`` config section.
    temp
        Ambient temperature of the identification [degC] (an attribute).
    speed
        Train speed [km/h].
    campaign
        Campaign name (an attribute).

    Returns
    -------
    xarray.Dataset
        :func:`brakefiv.simulate.runs.constant_dataset` with the response measures, the linear
        growth rate [1/s] and the friction slope [s/m] at steady sliding.
    """
    friction = load_friction(params_path)
    model = train_model(cfg["train"], regularisation(cfg))
    res, meas = _constant_measures(cfg, model, friction, speed)
    op = stability.operating_point(model, friction, speed)
    meas["growth_rate"] = stability.growth_rate(model, friction, speed)
    meas["friction_slope"] = op["slope"]
    return runs.constant_dataset(
        model,
        friction,
        speed,
        res,
        meas,
        {"campaign": campaign, "ambient_temperature": float(temp), "discard": cfg["constant"]["discard"]},
    )


def simulate_stop(*args: Any, **kwargs: Any) -> xr.Dataset:
    """Rule simulate_stop's stop: :func:`brakefiv.simulate.stop.simulate_stop` (the calibrated
    baseline's stops and drags live in :mod:`brakefiv.simulate.stop`)."""
    from brakefiv.simulate.stop import simulate_stop as run

    return run(*args, **kwargs)


def _sweep_measures(
    cfg: dict[str, Any], model: Any, fr: list[Friction], speeds: np.ndarray, names: list[str]
) -> tuple[dict[str, np.ndarray], np.ndarray]:
    """The constant-speed measures ``names`` and the linear growth rate [s-1] of every law of
    ``fr`` (one per temperature) at every speed [km/h]."""
    temps_n = len(fr)
    out = {n: np.full((temps_n, speeds.size), np.nan) for n in names}
    growth = np.full((temps_n, speeds.size), np.nan)
    for i, f in enumerate(fr):
        for j, v in enumerate(speeds):
            _, meas = _constant_measures(cfg, model, f, float(v))
            for n in names:
                out[n][i, j] = meas[n]
            growth[i, j] = stability.growth_rate(model, f, float(v))
    return out, growth


def _sweep_flags(
    ds: xr.Dataset,
    growth: np.ndarray,
    temps: np.ndarray,
    extrap: np.ndarray,
    clipped: np.ndarray,
    ident: dict[float, Any],
) -> None:
    """Adds the growth rate and the flags ``extrapolated``, ``clipped``, ``identified`` to the sweep."""
    ds["growth_rate"] = (
        ("temperature", "speed"),
        growth,
        {"units": "s-1", "long_name": "largest real part of the linear eigenvalues"},
    )
    ds["extrapolated"] = (
        "temperature",
        extrap.astype(np.int8),
        {"units": "1", "long_name": "1: friction parameters extrapolated beyond the identified temperatures"},
    )
    ds["clipped"] = (
        "temperature",
        clipped.astype(np.int8),
        {"units": "1", "long_name": "1: interpolated friction parameters clipped to physical bounds"},
    )
    ds["identified"] = (
        "temperature",
        np.isin(temps, list(ident)).astype(np.int8),
        {"units": "1", "long_name": "1: identified temperature"},
    )


def _law_variables(ds: xr.Dataset, fr: list[Friction]) -> None:
    """Adds the law's parameters against temperature (units of the law) to the sweep."""
    law = fr[0].law
    units = fr[0].units
    for k in law.table_names:
        ds[k] = (
            "temperature",
            np.array([f[k] for f in fr]),
            {"units": units[k], "long_name": f"{law.title} {k}"},
        )


def temperature_sweep(params_paths: dict[float, str], cfg: dict[str, Any], campaign: str) -> xr.Dataset:
    """RMS measures over a temperature grid x {high, low} speed (Figs 13, 15 as curves).

    Parameters
    ----------
    params_paths
        Identified temperature [degC] -> ``params.json`` (one law at every temperature).
    cfg
        The ``simulate`` config section (``sweep``, ``constant``, ``train``, ``numerics``).
    campaign
        Campaign name (an attribute).

    Returns
    -------
    xarray.Dataset
        Measures and growth rate on temperature x speed; the flags ``extrapolated``, ``clipped``,
        ``identified``; the law's parameters against temperature (units of the law).

    Raises
    ------
    ConfigError
        From :func:`brakefiv.simulate.sweep.interpolate_friction` (e.g. different laws).
    """
    ident = load_identified(params_paths)
    sw = cfg["sweep"]
    temps = np.union1d(sweep.sweep_temperatures(sw), np.array(sorted(ident)))
    fr, extrap, clipped = sweep.interpolate_friction(ident, temps, sw["space"], sw["extrapolation"])
    speeds = np.array([cfg["constant"]["high_speed"], cfg["constant"]["low_speed"]], dtype=float)
    model = train_model(cfg["train"], regularisation(cfg))
    names = ["rms_pad", "rms_disc", "rms_wheel", "slide_amplitude", "stick_fraction", "p2p_pad_velocity"]
    out, growth = _sweep_measures(cfg, model, fr, speeds, names)
    units = {
        "rms_pad": "m s-2",
        "rms_disc": "rad s-2",
        "rms_wheel": "rad s-2",
        "slide_amplitude": "m s-1",
        "stick_fraction": "1",
        "p2p_pad_velocity": "m s-1",
    }
    ds = xr.Dataset(
        {
            n: (("temperature", "speed"), out[n], {"units": units[n], "long_name": n.replace("_", " ")})
            for n in names
        },
        coords={
            "temperature": ("temperature", temps, {"units": "degC", "long_name": "ambient temperature"}),
            "speed": ("speed", speeds, {"units": "km/h", "long_name": "train speed"}),
        },
    )
    _sweep_flags(ds, growth, temps, extrap, clipped, ident)
    _law_variables(ds, fr)
    law = fr[0].law
    spaces = sweep.parameter_spaces(fr[0], sw["space"])
    ds.attrs.update(
        {
            "campaign": campaign,
            **({} if law.name == "stribeck" else {"friction_law": law.name}),
            "interpolation": str({k: spaces[k] for k in law.table_names}),
            "extrapolation": sw["extrapolation"],
        }
    )
    return ds


def stability_maps(params_paths: dict[float, str], cfg: dict[str, Any], campaign: str) -> xr.Dataset:
    """Eigenvalue maps: speed x temperature, and friction slope x pad damping (rule simulate_stability).

    Parameters
    ----------
    params_paths, cfg, campaign
        As :func:`temperature_sweep` (``cfg["stability"]`` gives the grids).

    Returns
    -------
    xarray.Dataset
        ``growth_rate`` and ``friction_slope`` (the law's slope d mu/d v_r at steady sliding) on
        speed x temperature, ``growth_rate_slope_damping`` on slope x damping, ``critical_slope``
        against damping.
    """
    ident = load_identified(params_paths)
    st = cfg["stability"]
    sw = cfg["sweep"]
    temps = np.union1d(sweep.sweep_temperatures(sw), np.array(sorted(ident)))
    fr, extrap, _ = sweep.interpolate_friction(ident, temps, sw["space"], sw["extrapolation"])
    speeds = np.linspace(st["speeds"]["start"], st["speeds"]["stop"], st["speeds"]["num"])
    model = train_model(cfg["train"], regularisation(cfg))
    grow = np.empty((speeds.size, temps.size))
    slope = np.empty_like(grow)
    for j, f in enumerate(fr):
        for i, v in enumerate(speeds):
            grow[i, j] = stability.growth_rate(model, f, float(v))
            slope[i, j] = stability.operating_point(model, f, float(v))["slope"]
    slopes = np.linspace(st["slopes"]["start"], st["slopes"]["stop"], st["slopes"]["num"])
    damps = np.linspace(st["dampings"]["start"], st["dampings"]["stop"], st["dampings"]["num"])
    # adhesion damping at the reference operating point (warmest identified temperature)
    tref = max(ident)
    gw = stability.operating_point(model, ident[tref], float(st["map_speed"]))["adhesion_damping"]
    sd = stability.slope_damping_map(model, slopes, damps, gw)
    crit = np.array([stability.critical_slope(model.replace(pad_damping=float(c)), gw) for c in damps])
    ds = xr.Dataset(
        {
            "growth_rate": (
                ("speed", "temperature"),
                grow,
                {"units": "s-1", "long_name": "largest real part of the eigenvalues"},
            ),
            "friction_slope": (
                ("speed", "temperature"),
                slope,
                {"units": "s m-1", "long_name": "d mu / d v_r at steady sliding"},
            ),
            "growth_rate_slope_damping": (
                ("slope", "damping"),
                sd,
                {"units": "s-1", "long_name": "largest real part of the eigenvalues"},
            ),
            "critical_slope": (
                "damping",
                crit,
                {"units": "s m-1", "long_name": "friction slope at the linear stability boundary"},
            ),
            "extrapolated": (
                "temperature",
                extrap.astype(np.int8),
                {"units": "1", "long_name": "1: extrapolated friction parameters"},
            ),
        },
        coords={
            "speed": ("speed", speeds, {"units": "km/h", "long_name": "train speed"}),
            "temperature": ("temperature", temps, {"units": "degC", "long_name": "ambient temperature"}),
            "slope": ("slope", slopes, {"units": "s m-1", "long_name": "friction slope d mu / d v_r"}),
            "damping": ("damping", damps, {"units": "N s m-1", "long_name": "pad damping c1"}),
        },
    )
    ds.attrs.update(
        {
            "campaign": campaign,
            "slope_damping_reference_temperature": float(tref),
            "slope_damping_speed": float(st["map_speed"]),
            "adhesion_damping": float(gw),
        }
    )
    return ds


def bifurcation(params_paths: dict[float, str], cfg: dict[str, Any], campaign: str) -> xr.Dataset:
    """Nonlinear runs against speed at each identified temperature, from two starts.

    ``small``: steady sliding with the pad velocity perturbed by ``constant.perturbation``
    (finds supercritical onset, agrees with the linear boundary); ``large``: pad velocity
    offset ``bifurcation.large_perturbation`` x v_r0 (a pad moving with the disc, i.e. a
    stuck start) which can find stick-slip cycles that coexist with a linearly stable
    steady sliding (subcritical range). Also the linear growth rate at each speed.

    Parameters
    ----------
    params_paths : dict
        Identified temperature [degC] -> ``params.json``.
    cfg : dict
        The ``simulate`` config section (``bifurcation``, ``constant``, ``train``, ``numerics``).
    campaign : str
        Campaign name (an attribute).

    Returns
    -------
    xarray.Dataset
        Per temperature, speed and start the nonlinear measures, and the linear boundary.
    """
    ident = load_identified(params_paths)
    b = cfg["bifurcation"]
    speeds = np.linspace(b["speeds"]["start"], b["speeds"]["stop"], b["speeds"]["num"])
    temps = np.array(sorted(ident))
    model = train_model(cfg["train"], regularisation(cfg))
    num = runs.Numerics.from_config(cfg["numerics"])
    starts = ("small", "large")
    shape = (temps.size, len(starts), speeds.size)
    p2p, vmin, vmax = np.empty(shape), np.empty(shape), np.empty(shape)
    grow = np.empty((temps.size, speeds.size))
    sustained = np.zeros(shape, dtype=np.int8)
    for i, t in enumerate(temps):
        for j, v in enumerate(speeds):
            op = stability.operating_point(model, ident[t], float(v))
            grow[i, j] = stability.growth_rate(model, ident[t], float(v))
            for k, pert in enumerate((cfg["constant"]["perturbation"], b["large_perturbation"] * op["vr0"])):
                res = runs.run_constant(model, ident[t], float(v), b["duration"], num, pert)
                sel = res["t"] >= b["discard"]
                zd = res["y"][sel, 1]
                p2p[i, k, j] = zd.max() - zd.min()
                vmin[i, k, j], vmax[i, k, j] = zd.min(), zd.max()
                half = zd.size // 2
                early, late = np.ptp(zd[:half]), np.ptp(zd[half:])
                sustained[i, k, j] = late > 2.0 * cfg["constant"]["perturbation"] and late >= 0.9 * early
    data = {"p2p": p2p, "vmin": vmin, "vmax": vmax, "growth": grow, "sustained": sustained}
    return _bifurcation_dataset(data, temps, starts, speeds, cfg, campaign)


def _bifurcation_dataset(
    data: dict[str, np.ndarray],
    temps: np.ndarray,
    starts: tuple[str, ...],
    speeds: np.ndarray,
    cfg: dict[str, Any],
    campaign: str,
) -> xr.Dataset:
    """The ``bifurcation.nc`` Dataset of :func:`bifurcation` from its arrays (``p2p``, ``vmin``,
    ``vmax``, ``sustained``: temperature x start x speed; ``growth``: temperature x speed)."""
    b = cfg["bifurcation"]
    p2p, vmin, vmax, grow, sustained = (data[k] for k in ("p2p", "vmin", "vmax", "growth", "sustained"))
    dims = ("temperature", "start", "speed")
    ds = xr.Dataset(
        {
            "p2p_pad_velocity": (
                dims,
                p2p,
                {"units": "m s-1", "long_name": "peak-to-peak pad velocity after discard"},
            ),
            "pad_velocity_min": (
                dims,
                vmin,
                {"units": "m s-1", "long_name": "minimum pad velocity after discard"},
            ),
            "pad_velocity_max": (
                dims,
                vmax,
                {"units": "m s-1", "long_name": "maximum pad velocity after discard"},
            ),
            "growth_rate": (
                ("temperature", "speed"),
                grow,
                {"units": "s-1", "long_name": "largest real part of the linear eigenvalues"},
            ),
            "self_excited": (
                dims,
                sustained,
                {
                    "units": "1",
                    "long_name": "1: oscillation after discard exceeds 2 x perturbation (peak-to-peak pad "
                    "velocity) and does not decay (second half >= 0.9 x first half)",
                },
            ),
        },
        coords={
            "temperature": (
                "temperature",
                temps,
                {"units": "degC", "long_name": "ambient temperature (identified)"},
            ),
            "start": ("start", list(starts), {"long_name": "initial condition: small or large perturbation"}),
            "speed": ("speed", speeds, {"units": "km/h", "long_name": "train speed"}),
        },
    )
    ds.attrs.update(
        {
            "campaign": campaign,
            "duration": float(b["duration"]),
            "discard": float(b["discard"]),
            "perturbation": float(cfg["constant"]["perturbation"]),
            "large_perturbation": float(b["large_perturbation"]),
        }
    )
    return ds


def onset_table(bif: xr.Dataset) -> list[dict[str, Any]]:
    """Where the linear stability boundary and the nonlinear onset agree, per temperature.

    Parameters
    ----------
    bif
        Output of :func:`bifurcation`.

    Returns
    -------
    list of dict
        Per temperature: ``agree_small`` (share of speeds where the small start's self-excitation
        matches the linear instability), the linearly unstable speeds, the disagreeing speeds, and the
        subcritical speeds (stable linearly, self-excited from the stuck start) [km/h].
    """
    out = []
    v = bif["speed"].values
    for t in bif["temperature"].values:
        b = bif.sel(temperature=t)
        lin = b["growth_rate"].values > 0
        small = b["self_excited"].sel(start="small").values.astype(bool)
        large = b["self_excited"].sel(start="large").values.astype(bool)
        out.append(
            {
                "temperature": float(t),
                "agree_small": float(np.mean(lin == small)),
                "linear_unstable_speeds": v[lin].tolist(),
                "disagree_small_speeds": v[lin != small].tolist(),
                "subcritical_speeds": v[~lin & large].tolist(),
            }
        )
    return out


def _open(path: str) -> xr.Dataset:
    with xr.open_dataset(path) as ds:
        ds.load()
    return ds


def claims_table(
    inputs: dict[str, Any], cfg: dict[str, Any], temps: list[float], stop_temps: list[float]
) -> tuple[Any, str]:
    """Claims table of paper A on this campaign (rule simulate_claims).

    Parameters
    ----------
    inputs
        The rule's named inputs: ``params`` / ``high`` / ``low`` (one per temperature in ``temps``),
        ``stops`` (one per temperature in ``stop_temps``), ``sweep`` and optionally ``bifurcation``.
    cfg
        The ``simulate`` config section.
    temps, stop_temps
        Identified temperatures and those with a stop simulation [degC].

    Returns
    -------
    (DataFrame, str)
        The claims table and its markdown.
    """
    from brakefiv.simulate.claims import build_claims, to_markdown

    def aslist(x: Any) -> list[str]:
        return [x] if isinstance(x, str) else list(x)

    ident = {t: load_friction(p) for t, p in zip(temps, aslist(inputs["params"]), strict=True)}
    hi, lo = float(cfg["constant"]["high_speed"]), float(cfg["constant"]["low_speed"])
    constant = {}
    for key, speed in (("high", hi), ("low", lo)):
        for t, p in zip(temps, aslist(inputs[key]), strict=True):
            constant[(t, speed)] = _open(p)
    stops = {t: _open(p) for t, p in zip(stop_temps, aslist(inputs.get("stops", [])), strict=True)}
    onset = onset_table(_open(inputs["bifurcation"])) if "bifurcation" in inputs else None
    df = build_claims(constant, stops, _open(inputs["sweep"]), ident, cfg, onset)
    return df, to_markdown(df)
