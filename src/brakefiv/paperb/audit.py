"""Parameter audit of paper B Table 6 and the physically consistent pad variant.

Checks the printed pad constants (Hassan et al. 2016, Table 6) for internal consistency:
rho*A*L against the stated pad mass, the radius of gyration sqrt(I/A) against the pad
length, and the natural frequencies that E, I, rho and A imply (free-free flexural modes,
beta_n L = 4.730, 7.853, ...) and that the foundation k_p implies (heave on the
foundation, sqrt(k_p / (rho A))) against the measured range of Table 7.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pandas as pd

from brakefiv.paperb import greens
from brakefiv.paperb.pad import PadModel, PadModelError
from brakefiv.paperb.tables import PadParameters

__all__ = ["build_model", "audit", "audit_table"]


def build_model(
    table6: PadParameters, points: np.ndarray, variant: dict[str, Any], k_g: float, c_ds: float
) -> PadModel:
    """The pad model of one variant (config ``paperB.pad.variants.<name>``).

    ``cross_section``: ``table6`` (printed A and I) or ``rectangle`` (A = b h,
    I = b h^3 / 12 from ``width`` b and ``thickness`` h [m]).
    ``foundation``: ``per_length`` (k_p used as printed, N m-2) or ``per_area`` (k_p in
    N m-3 times the contact width b). ``damping``: ``per_length`` (c_d used as printed)
    or ``total`` (c_d [N s m-1] of the whole pad spread over its length, c_d / L).
    """
    cs = variant.get("cross_section", "table6")
    if cs == "table6":
        area, second = table6.area, table6.second_moment
    elif cs == "rectangle":
        b, h = float(variant["width"]), float(variant["thickness"])
        area, second = b * h, b * h**3 / 12.0
    else:
        raise PadModelError(f"paperB.pad.variants: unknown cross_section {cs!r}")
    found = variant.get("foundation", "per_length")
    if found == "per_length":
        k_p = table6.k_p
    elif found == "per_area":
        k_p = table6.k_p * float(variant["width"])
    else:
        raise PadModelError(f"paperB.pad.variants: unknown foundation {found!r}")
    damp = variant.get("damping", "per_length")
    if damp == "per_length":
        c_d = table6.c_d
    elif damp == "total":
        c_d = table6.c_d / table6.length
    else:
        raise PadModelError(f"paperB.pad.variants: unknown damping {damp!r}")
    return PadModel(
        length=table6.length,
        rho_a=table6.density * area,
        ei=table6.youngs_modulus * second,
        k_p=k_p,
        c_d=c_d,
        k_g=k_g,
        c_ds=c_ds,
        mu=table6.mu,
        x_a=table6.x_a,
        x_b=table6.x_b,
        piston_force=table6.pressure * table6.piston_area,
        points=tuple(float(v) for v in points),
    )


def audit(
    name: str, model: PadModel, table6: PadParameters, measured_hz: np.ndarray, n_modes: int = 3
) -> dict[str, Any]:
    """Consistency figures of one variant (all SI; frequencies in Hz)."""
    bl = greens.free_free_roots(n_modes)
    fflex = greens.natural_frequencies(bl, model.length, model.rho_a, model.ei) / (2 * np.pi)
    area = model.rho_a / table6.density
    second = model.ei / table6.youngs_modulus
    out: dict[str, Any] = {
        "variant": name,
        "rho_A_kg_per_m": model.rho_a,
        "EI_N_m2": model.ei,
        "area_m2": area,
        "second_moment_m4": second,
        "rho_A_L_kg": model.rho_a * model.length,
        "stated_mass_kg": table6.mass,
        "mass_ratio": model.rho_a * model.length / table6.mass,
        "area_implied_by_mass_m2": table6.mass / (table6.density * table6.length),
        "radius_of_gyration_m": float(np.sqrt(second / area)),
        "pad_length_m": model.length,
        "foundation_heave_hz": float(np.sqrt(model.k_p / model.rho_a) / (2 * np.pi)),
        "measured_min_hz": float(np.min(measured_hz)),
        "measured_max_hz": float(np.max(measured_hz)),
    }
    for i, f in enumerate(fflex, start=1):
        out[f"flexural_{i}_hz"] = float(f)
    out["flexural_in_measured_range"] = bool(
        np.any((fflex >= out["measured_min_hz"]) & (fflex <= out["measured_max_hz"]))
    )
    out["first_flexural_over_measured_max"] = float(fflex[0] / out["measured_max_hz"])
    return out


def audit_table(rows: list[dict[str, Any]]) -> pd.DataFrame:
    """One row per quantity, one column per variant."""
    df = pd.DataFrame(rows).set_index("variant").T
    df.index.name = "quantity"
    return df.reset_index()
