"""Catalogue of switchable effects of the virtual rig (physical effects and artefacts).

One small object per effect, in the spirit of a library of candidate terms: each
:class:`Effect` knows its name (the fixed diagnosis vocabulary), its parameters with
units, defaults and detectable range, how it injects itself into the virtual rig, and the
signature it leaves in the data. A campaign switches effects on with
``effects: [{name: <name>, <param>: <value>, ...}]`` (an empty list = none); effects
compose, each acting on its own part of the rig.

Injection points (see :mod:`brakefiv.rig.kernel` for the equations):

* kernel parameters (``viscous_friction`` -> ``c_v``, ``friction_memory`` -> ``tau``,
  ``thermal_fade`` -> ``gamma``, ``pad_stiffness_temperature`` -> ``k_t``, ``k_c``);
* per-revolution tables (``disc_runout`` -> clamp-force modulation);
* recorded signals after the sensors (``sensor_hum`` -> accelerometer channels).

The truth of every effect (name, parameters, derived values) is returned by
:meth:`Effect.truth` and goes only to the run's truth file.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, ClassVar

import numpy as np

from brakefiv.errors import ConfigError

__all__ = [
    "CATALOGUE",
    "DiscRunout",
    "Effect",
    "FrictionMemory",
    "PadStiffnessTemperature",
    "EffectParam",
    "RigSetup",
    "SensorHum",
    "ThermalFade",
    "ViscousFriction",
    "build_effects",
]


@dataclass(frozen=True)
class EffectParam:
    """One effect parameter: default, units, meaning and the range the rig can show.

    Not to be confused with :class:`brakefiv.laws.LawParam` (a friction law's parameter, whose
    unit follows from its kind and the law's quantity, with no default).
    """

    default: float
    units: str
    meaning: str
    detectable: tuple[float, float]
    minimum: float | None = None
    maximum: float | None = None
    integer: bool = False


@dataclass
class RigSetup:
    """What an effect may modify before and after the kernel runs.

    ``p`` -- kernel scalar parameters by name (:data:`brakefiv.rig.kernel.P_NAMES`);
    ``clamp_mod`` -- relative clamp-force modulation over one revolution (L,);
    ``ambient`` -- ambient temperature [degC]; ``rng`` -- the run's random stream
    (effects draw from it in catalogue order, so runs stay reproducible);
    ``angles`` -- disc angle of each table entry [rad]; ``derived`` -- values for the truth
    file, filled by the effects.
    """

    p: dict[str, float]
    clamp_mod: np.ndarray
    ambient: float
    rng: np.random.Generator
    angles: np.ndarray
    derived: dict[str, Any] = field(default_factory=dict)


class Effect:
    """Base class: one physical effect or artefact of the catalogue."""

    name: ClassVar[str]
    kind: ClassVar[str]  # "friction law", "vibration", "measurement artefact"
    signature: ClassVar[str]
    PARAMS: ClassVar[dict[str, EffectParam]]

    def __init__(self, **params: Any) -> None:
        unknown = sorted(set(params) - set(self.PARAMS))
        if unknown:
            raise ConfigError(
                f"effect {self.name!r}: unknown parameter(s) {unknown}; allowed: {sorted(self.PARAMS)}"
            )
        values: dict[str, float] = {}
        for key, spec in self.PARAMS.items():
            v = params.get(key, spec.default)
            if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v):
                raise ConfigError(
                    f"effect {self.name!r}: parameter {key!r} must be a finite number, got {v!r}"
                )
            if spec.integer and float(v) != int(v):
                raise ConfigError(f"effect {self.name!r}: parameter {key!r} must be an integer, got {v!r}")
            if spec.minimum is not None and v < spec.minimum:
                raise ConfigError(
                    f"effect {self.name!r}: parameter {key!r} = {v} below minimum {spec.minimum}"
                )
            if spec.maximum is not None and v > spec.maximum:
                raise ConfigError(
                    f"effect {self.name!r}: parameter {key!r} = {v} above maximum {spec.maximum}"
                )
            values[key] = int(v) if spec.integer else float(v)
        self.params = values

    def inject(self, setup: RigSetup) -> None:
        """Modify the rig before the kernel runs (default: nothing)."""

    def post(self, signals: dict[str, np.ndarray], time: np.ndarray, setup: RigSetup) -> None:
        """Modify the recorded signals after the sensor models (default: nothing)."""

    def truth(self) -> dict[str, Any]:
        return {"name": self.name, "kind": self.kind, "params": dict(self.params)}

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.params})"


class ViscousFriction(Effect):
    """mu gains a term linear in the sliding speed: mu <- mu + c_v v_r."""

    name = "viscous_friction"
    kind = "friction law"
    signature = (
        "mu-v residual of a Stribeck fit growing linearly with sliding speed; drag runs at higher "
        "speed sit above the Stribeck curve by c_v v_r"
    )
    PARAMS = {
        "c_v": EffectParam(
            0.01,
            "s m-1",
            "viscous friction coefficient (mu increase per m/s of sliding speed)",
            (0.005, 0.03),
            minimum=0.0,
            maximum=0.2,
        ),
    }

    def inject(self, setup: RigSetup) -> None:
        setup.p["c_v"] += self.params["c_v"]


class ThermalFade(Effect):
    """mu <- mu (1 - gamma (T_d - T_amb)); T_d from the rubbing-track heat balance."""

    name = "thermal_fade"
    kind = "friction law"
    signature = (
        "mu falling with dissipated friction energy: drifting down over time in drag runs at constant "
        "speed (faster at higher speed), and a stop's mu-v curve below the cold curve at low speed"
    )
    PARAMS = {
        "gamma": EffectParam(
            0.004,
            "K-1",
            "relative loss of mu per kelvin of rubbing-track temperature rise",
            (0.002, 0.01),
            minimum=0.0,
            maximum=0.05,
        ),
    }

    def inject(self, setup: RigSetup) -> None:
        setup.p["gamma"] += self.params["gamma"]
        # truth in the units of the diagnosis without a disc-temperature channel: fade per
        # dissipated energy kappa = gamma / C [kJ-1] and the cooling time C / h [s]
        setup.derived["fade_per_energy_kJ"] = 1e3 * setup.p["gamma"] / setup.p["C_th"]
        h = setup.p["h_th"]
        setup.derived["cooling_time_s"] = setup.p["C_th"] / h if h > 0 else None


class FrictionMemory(Effect):
    """First-order lag: dmu/dt = (mu_ss(v_r) - mu) / tau (mu_ss includes the other friction terms)."""

    name = "friction_memory"
    kind = "friction law"
    signature = (
        "mu lagging the steady curve: during a stop (v_r falling) mu(v) sits below the steady Stribeck "
        "value where the curve rises steeply, a shift that grows with deceleration rate; fast friction "
        "fluctuations above 1/(2 pi tau) are smoothed"
    )
    PARAMS = {
        "tau": EffectParam(
            0.3,
            "s",
            "relaxation time of the friction state towards the steady Stribeck value",
            (0.1, 1.0),
            minimum=1e-4,
            maximum=10.0,
        ),
    }

    def inject(self, setup: RigSetup) -> None:
        setup.p["tau"] = self.params["tau"]


class PadStiffnessTemperature(Effect):
    """Pad and contact stiffness rise in the cold: k(T) = k_ref (1 + c (T_ref - T)), k >= 0.2 k_ref."""

    name = "pad_stiffness_temperature"
    kind = "vibration"
    signature = (
        "frequencies of the friction-excited pad modes shifted between temperatures (higher in the "
        "cold): tangential by sqrt(r), normal by sqrt(0.85 r + 0.15) with r = k(T)/k(T_ref) and the "
        "default contact share 0.85; the mu-v curve is unchanged"
    )
    PARAMS = {
        "coefficient": EffectParam(
            0.008,
            "K-1",
            "relative stiffness increase per kelvin below the reference",
            (0.003, 0.015),
            minimum=-0.02,
            maximum=0.05,
        ),
        "reference_temperature": EffectParam(
            20.0,
            "degC",
            "temperature at which the rig's stiffnesses hold",
            (-60.0, 60.0),
            minimum=-60.0,
            maximum=60.0,
        ),
    }

    def ratio(self, ambient: float) -> float:
        """Stiffness ratio k(T)/k(T_ref) at ambient temperature ``ambient`` [degC]."""
        r = 1.0 + self.params["coefficient"] * (self.params["reference_temperature"] - ambient)
        return max(r, 0.2)

    def inject(self, setup: RigSetup) -> None:
        r = self.ratio(setup.ambient)
        k_c, k_n = setup.p["k_c"], setup.p["k_n"]
        setup.p["k_t"] *= r
        setup.p["k_c"] *= r
        setup.derived["stiffness_ratio"] = r
        setup.derived["frequency_ratio_tangential"] = math.sqrt(r)
        # the normal mode has the (unchanged) calliper stiffness in parallel with the contact
        setup.derived["frequency_ratio_normal"] = math.sqrt((r * k_c + k_n) / (k_c + k_n))


class DiscRunout(Effect):
    """Clamp force modulated at an order of the disc rotation: F_b (1 + A cos(n theta + phi))."""

    name = "disc_runout"
    kind = "vibration"
    signature = (
        "lines at n x (rotation frequency) in normal force, torque and (weakly) accelerations, "
        "tracking speed (order tracking); torque ripple of relative amplitude A"
    )
    PARAMS = {
        "order": EffectParam(
            2,
            "1",
            "order n of the modulation (multiples of the disc rotation frequency)",
            (1, 8),
            minimum=1,
            maximum=32,
            integer=True,
        ),
        "amplitude": EffectParam(
            0.05,
            "1",
            "relative amplitude A of the clamp-force modulation",
            (0.02, 0.2),
            minimum=0.0,
            maximum=0.9,
        ),
        "phase": EffectParam(0.0, "rad", "phase phi of the modulation at disc angle 0", (0.0, 6.3)),
    }

    def inject(self, setup: RigSetup) -> None:
        n, a, phi = self.params["order"], self.params["amplitude"], self.params["phase"]
        setup.clamp_mod += a * np.cos(n * setup.angles + phi)


class SensorHum(Effect):
    """Mains hum on the accelerometer channels: sum_h A d^(h-1) sin(2 pi h f0 t + phi_h)."""

    name = "sensor_hum"
    kind = "measurement artefact"
    signature = (
        "fixed lines at f0, 2 f0, ... in acc_tangential and acc_normal only, independent of speed and "
        "temperature; absent from torque, normal force, sound"
    )
    PARAMS = {
        "frequency": EffectParam(
            50.0,
            "Hz",
            "fundamental frequency f0 (mains: 50 or 60 Hz)",
            (20.0, 400.0),
            minimum=1.0,
            maximum=5000.0,
        ),
        "amplitude": EffectParam(
            0.5,
            "m s-2",
            "amplitude A of the fundamental in each accelerometer channel",
            (0.1, 5.0),
            minimum=0.0,
            maximum=100.0,
        ),
        "harmonics": EffectParam(
            3, "1", "number of lines (fundamental included)", (1, 5), minimum=1, maximum=20, integer=True
        ),
        "decay": EffectParam(
            0.5, "1", "amplitude ratio of successive harmonics d", (0.0, 1.0), minimum=0.0, maximum=1.0
        ),
    }

    def post(self, signals: dict[str, np.ndarray], time: np.ndarray, setup: RigSetup) -> None:
        f0, a = self.params["frequency"], self.params["amplitude"]
        phases = setup.rng.uniform(0.0, 2 * math.pi, size=(2, self.params["harmonics"]))
        setup.derived["hum_phases"] = phases.tolist()
        for c, channel in enumerate(("acc_tangential", "acc_normal")):
            hum = np.zeros_like(time)
            for h in range(self.params["harmonics"]):
                hum += (
                    a * self.params["decay"] ** h * np.sin(2 * math.pi * (h + 1) * f0 * time + phases[c, h])
                )
            signals[channel] = signals[channel] + hum


CATALOGUE: dict[str, type[Effect]] = {
    cls.name: cls
    for cls in (ViscousFriction, ThermalFade, FrictionMemory, PadStiffnessTemperature, DiscRunout, SensorHum)
}
"""All effects by name (the fixed vocabulary of causes of the diagnosis)."""


def build_effects(specs: Sequence[Mapping[str, Any]] | None) -> list[Effect]:
    """Effect objects from a campaign's ``effects`` list.

    Parameters
    ----------
    specs
        ``[{name: ..., <param>: <value>, ...}]`` (parameters in the units of each effect's
        :class:`EffectParam`); ``None`` or ``[]`` for none.

    Returns
    -------
    The effects in the given order (they inject in this order).

    Raises
    ------
    ConfigError
        For an unknown name, a duplicate, or a bad parameter.
    """
    out: list[Effect] = []
    seen: set[str] = set()
    for i, spec in enumerate(specs or []):
        spec = dict(spec)
        name = spec.pop("name", None)
        if name not in CATALOGUE:
            raise ConfigError(f"effects[{i}]: unknown effect {name!r}; known: {sorted(CATALOGUE)}")
        if name in seen:
            raise ConfigError(f"effects[{i}]: effect {name!r} given twice")
        seen.add(name)
        out.append(CATALOGUE[name](**spec))
    return out
