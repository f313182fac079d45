"""Speed units in one place: train (vehicle) speed, disc angular speed, sliding speed.

The rig and the train model speak of a vehicle-equivalent speed ``V`` [km/h]
(``nominal_speed``, the rig's ``speed`` channel); the friction law of paper A
(Wang et al. 2026, eq. 1) takes the disc-pad sliding speed ``v_r`` [m/s] at the
friction radius ``R``. With the wheel (rolling) radius ``r_w``::

    V [m/s]   = V [km/h] / 3.6
    omega     = V [m/s] / r_w                 (disc angular speed, rad/s)
    v_r       = omega R = V [km/h] / 3.6 * R / r_w

Every conversion of the package goes through these functions, each written with
the same floating-point operation order as the formula above (so replacing an
inline expression by a call changes no result bit).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

__all__ = [
    "KMH_PER_MS",
    "angular_speed",
    "kmh_to_ms",
    "ms_to_kmh",
    "sliding_speed",
    "speed_from_angular",
]

KMH_PER_MS = 3.6
"""km/h in one m/s (exact)."""


def kmh_to_ms(speed_kmh):  # noqa: ANN001, ANN201 - scalars and arrays alike
    """Speed in km/h -> m/s (``speed / 3.6``); works on floats and numpy arrays.

    Parameters
    ----------
    speed_kmh : float or numpy.ndarray
        Speed [km/h].

    Returns
    -------
    float or numpy.ndarray
        Speed [m/s].
    """
    return speed_kmh / KMH_PER_MS


def ms_to_kmh(speed_ms):  # noqa: ANN001, ANN201
    """Speed in m/s -> km/h (``speed * 3.6``); works on floats and numpy arrays.

    Parameters
    ----------
    speed_ms : float or numpy.ndarray
        Speed [m/s].

    Returns
    -------
    float or numpy.ndarray
        Speed [km/h].
    """
    return speed_ms * KMH_PER_MS


def angular_speed(speed_kmh, wheel_radius):  # noqa: ANN001, ANN201
    """Disc angular speed ``omega = V / 3.6 / r_w`` [rad/s] from vehicle speed ``V`` [km/h].

    Parameters
    ----------
    speed_kmh
        vehicle-equivalent speed [km/h].
    wheel_radius
        wheel (rolling) radius ``r_w`` [m].

    Returns
    -------
    Angular speed [rad s-1], same shape as ``speed_kmh``.
    """
    return speed_kmh / KMH_PER_MS / wheel_radius


def speed_from_angular(omega, wheel_radius):  # noqa: ANN001, ANN201
    """Vehicle-equivalent speed ``V = omega r_w 3.6`` [km/h] from disc angular speed [rad/s].

    Parameters
    ----------
    omega : float or numpy.ndarray
        Disc angular speed [rad/s].
    wheel_radius : float
        Wheel radius [m].

    Returns
    -------
    float or numpy.ndarray
        Vehicle-equivalent speed [km/h].
    """
    return omega * wheel_radius * KMH_PER_MS


def sliding_speed(speed_kmh: ArrayLike, friction_radius: float, wheel_radius: float) -> np.ndarray:
    """Disc-pad sliding speed ``v_r = V / 3.6 * R / r_w`` [m/s] at the friction radius.

    Parameters
    ----------
    speed_kmh
        vehicle-equivalent speed ``V`` [km/h].
    friction_radius
        friction radius ``R`` [m].
    wheel_radius
        wheel radius ``r_w`` [m].

    Returns
    -------
    Sliding speed [m s-1] as a float64 array.
    """
    v = np.asarray(speed_kmh, dtype=np.float64)
    return v / KMH_PER_MS * float(friction_radius) / float(wheel_radius)
