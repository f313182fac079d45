"""Linear stability of the virtual rig's pad tangential mode over speed (truth side).

The kernel (:mod:`brakefiv.rig.kernel`) evaluates the friction at the sliding speed
``v_r = omega R - xdot``. Linearising ``F = g mu(v_r) N`` about steady sliding at
``v = omega R`` gives the pad tangential mode

    ``m_t xddot + (c_t + g N mu'(v)) xdot + k_t x = forcing``,

so a falling branch of the friction law (``mu' < 0``; for the default law, eq. (1) of Wang et
al. (2026), the whole Stribeck region) takes damping out of the mode. The law is the campaign's
(:class:`brakefiv.laws.Friction`); a law with a sign function is taken as the kernel integrates
it, with ``sgn(v) -> tanh(v / v_e)`` (``rig.regularisation_velocity``). The normal pad mode
and the disc mode do not feed back on the tangential motion in the rig's equations (one-way
coupling), and the flywheel's equivalent mass
``J / R^2`` (~1500 kg) is far above ``m_t``, so this one-degree-of-freedom criterion is
the rig's linear stability:

* effective damping ratio ``zeta_eff = (c_t + g N mu'(v)) / (2 sqrt(k_t m_t))``;
* growth rate of the free oscillation ``sigma = -(c_t + g N mu'(v)) / (2 m_t)`` [s-1];
* unstable (self-excited, a stick-slip limit cycle grows) where ``zeta_eff < 0``;
* critical friction factor ``g_crit = c_t / (N max(-mu'))``: a run whose friction factor
  exceeds it is unstable somewhere in the stop.

The friction law is the campaign's ground truth, so the result belongs to the truth side
(only tests and documentation read it). ``docs/virtual-rig.md`` has the numbers.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from typing import Any

import numpy as np
import pandas as pd

from brakefiv.errors import ConfigError
from brakefiv.laws import Friction
from brakefiv.units import sliding_speed

__all__ = [
    "campaign_stability",
    "pad_mode_stability",
    "stability_outputs",
    "stability_summary",
]


def _pad(rig: Mapping[str, Any]) -> tuple[float, float, float]:
    try:
        pad = rig["pad_tangential"]
        m = float(pad["mass"])
        k = m * (2.0 * math.pi * float(pad["frequency"])) ** 2
        c = 2.0 * float(pad["damping_ratio"]) * math.sqrt(k * m)
    except (KeyError, TypeError) as err:
        raise ConfigError(f"rig.pad_tangential: missing setting {err}") from None
    return m, k, c


def pad_mode_stability(
    rig: Mapping[str, Any],
    friction: Friction | Mapping[str, Any],
    normal_force: float,
    speeds: Iterable[float],
    friction_factor: float = 1.0,
) -> pd.DataFrame:
    """Effective damping of the pad tangential mode against vehicle speed.

    Parameters
    ----------
    rig
        Campaign ``rig`` settings (``friction_radius``, ``wheel_radius`` [m],
        ``pad_tangential: {mass [kg], frequency [Hz], damping_ratio [1]}``).
    friction
        The law with its values, or its config block ``{law: <name>, <parameter>: <value>}``
        (:meth:`brakefiv.laws.Friction.from_config`; default law eq. (1), ``mu_s, mu_k`` [1],
        ``alpha, beta`` [s m-1]). A friction coefficient of the sliding speed [m s-1].
    normal_force
        Clamp force per pad [N].
    speeds
        Vehicle speeds [km/h] (rig speed = disc speed x wheel radius).
    friction_factor
        Run friction factor ``g`` [1] (1 = the law itself).

    Returns
    -------
    One row per speed: ``speed`` [km/h], ``sliding_speed`` [m s-1], ``mu`` [1],
    ``slope`` [s m-1], ``friction_damping`` ``g N mu'`` [N s m-1], ``pad_damping`` ``c_t``
    [N s m-1], ``zeta_eff`` [1], ``growth_rate`` [s-1], ``stable`` [bool].
    """
    m, k, c = _pad(rig)
    R, rw = float(rig["friction_radius"]), float(rig["wheel_radius"])
    V = np.asarray(list(speeds), dtype=float)
    v = sliding_speed(V, R, rw)
    f = friction if isinstance(friction, Friction) else Friction.from_config(friction)
    v_e = float(rig.get("regularisation_velocity", 0.0))
    slope = np.asarray(f.smooth_slope(v, v_e))
    mu = np.asarray(f.smooth(v, v_e))
    fd = friction_factor * float(normal_force) * slope
    c_eff = c + fd
    return pd.DataFrame(
        {
            "speed": V,
            "sliding_speed": v,
            "mu": friction_factor * mu,
            "slope": slope,
            "friction_damping": fd,
            "pad_damping": np.full_like(V, c),
            "zeta_eff": c_eff / (2.0 * math.sqrt(k * m)),
            "growth_rate": -c_eff / (2.0 * m),
            "stable": c_eff > 0.0,
        }
    )


def stability_summary(table: pd.DataFrame, damping_ratio: float, friction_run: float) -> dict[str, float]:
    """Margins of one :func:`pad_mode_stability` table.

    Parameters
    ----------
    table
        Output of :func:`pad_mode_stability` (``friction_factor = 1``).
    damping_ratio
        The pad's own damping ratio ``zeta_t`` [1].
    friction_run
        Standard deviation of the run friction factor (campaign ``scatter.friction_run``) [1].

    Returns
    -------
    ``zeta_eff_min`` [1] and the ``speed_at_min`` [km/h]; ``de_damping_max`` =
    ``max(-g N mu') / c_t`` [1] (>= 1: unstable); ``g_crit`` [1], the friction factor above
    which a run is unstable; ``p_unstable_run`` [1], the chance ``P(g > g_crit)`` of a run
    with ``g ~ N(1, friction_run)``; ``unstable_low``/``unstable_high`` [km/h], the speed
    range where the law itself (``g = 1``) is unstable (NaN if nowhere).
    """
    i = int(np.argmin(table["zeta_eff"].to_numpy()))
    c = float(table["pad_damping"].iloc[0])
    de = float(max(0.0, -table["friction_damping"].min())) / c
    g_crit = 1.0 / de if de > 0 else math.inf
    p_un = (
        0.5 * math.erfc((g_crit - 1.0) / (friction_run * math.sqrt(2.0)))
        if friction_run > 0
        else float(g_crit < 1)
    )
    un = table.loc[~table["stable"], "speed"]
    return {
        "zeta_t": float(damping_ratio),
        "zeta_eff_min": float(table["zeta_eff"].iloc[i]),
        "speed_at_min": float(table["speed"].iloc[i]),
        "de_damping_max": de,
        "g_crit": g_crit,
        "p_unstable_run": p_un,
        "unstable_low": float(un.min()) if len(un) else float("nan"),
        "unstable_high": float(un.max()) if len(un) else float("nan"),
    }


def campaign_stability(campaign: Mapping[str, Any], speeds: Iterable[float]) -> pd.DataFrame:
    """:func:`pad_mode_stability` of every temperature of a synthetic campaign (truth side).

    Parameters
    ----------
    campaign
        A synthetic campaign with schema defaults filled (``rig``, ``stops``, ``scatter``,
        ``temperatures[].friction``).
    speeds
        Vehicle speeds [km/h].

    Returns
    -------
    The rows of every temperature (column ``temperature`` [degC] first) with the
    summary of :func:`stability_summary` repeated on each row (columns ``summary_*``).
    """
    rig = campaign["rig"]
    force = campaign["stops"]["normal_force"]
    force = float(min(force)) if isinstance(force, list | tuple) else float(force)
    speeds = list(speeds)
    out = []
    for t in campaign["temperatures"]:
        law = Friction.from_config(t["friction"], where=f"temperatures[ambient={t['ambient']}].friction")
        tab = pad_mode_stability(rig, law, force, speeds)
        summ = stability_summary(
            tab, float(rig["pad_tangential"]["damping_ratio"]), float(campaign["scatter"]["friction_run"])
        )
        tab.insert(0, "temperature", float(t["ambient"]))
        tab.insert(1, "normal_force", force)
        for k, v in summ.items():
            tab[f"summary_{k}"] = v
        out.append(tab)
    return pd.concat(out, ignore_index=True)


def stability_outputs(campaign: Mapping[str, Any], path: str, step: float = 0.25) -> None:
    """Write :func:`campaign_stability` from ``stops.end_speed`` to ``stops.speed`` in ``step`` [km/h].

    Rule ``rig_stability``; the table is written atomically as CSV to ``path``.

    Parameters
    ----------
    campaign : Mapping
        The campaign's config (``stops``, rig).
    path : str
        CSV to write.
    step : float
        Speed step [km/h].
    """
    from brakefiv.io import write_csv

    lo, hi = float(campaign["stops"]["end_speed"]), float(campaign["stops"]["speed"])
    if not 0 < lo < hi or step <= 0:
        raise ConfigError(f"stops: end_speed {lo} and speed {hi} km/h give no speed range")
    n = int(round((hi - lo) / step)) + 1
    write_csv(campaign_stability(campaign, np.linspace(lo, hi, n)), path)
