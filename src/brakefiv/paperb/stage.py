"""Paper B stage entry points called by the thin rule scripts (no Snakemake here).

Each function takes file paths and a config mapping (the ``paperB`` section) and returns
data; writing is done by :func:`write_table` and :mod:`brakefiv.io`.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from typing import Any

import numpy as np
import pandas as pd
import xarray as xr

from brakefiv import io
from brakefiv.paperb import audit as audit_mod
from brakefiv.paperb import disc, forensics, greens, matching, pad, tables
from brakefiv.seeds import rng

__all__ = [
    "write_table",
    "run_disc",
    "disc_tables",
    "run_pad",
    "run_matching",
    "long_summary",
    "run_audit",
    "run_verification",
    "run_forensics",
]

Path = str | os.PathLike[str]


def write_table(df: pd.DataFrame, csv_path: Path, md_path: Path, title: str, notes: str = "") -> None:
    """Write a table as CSV and as Markdown (title, table, notes).

    Parameters
    ----------
    df : pandas.DataFrame
        The table.
    csv_path : pathlib.Path
        CSV to write.
    md_path : pathlib.Path
        Markdown to write.
    title : str
        Markdown title.
    notes : str
        Text below the table.
    """
    io.write_csv(df, csv_path)
    body = df.to_markdown(index=False, floatfmt=".6g")
    text = f"# {title}\n\n{body}\n"
    if notes:
        text += f"\n{notes.strip()}\n"
    io.write_text(md_path, text)


def _disc_inputs(ema_csv: Path, modes_csv: Path, diameter: float) -> tuple[np.ndarray, ...]:
    ema = tables.load_ema(ema_csv)
    modes = tables.load_modes(modes_csv)
    k = disc.wave_table(modes["mode"].to_numpy(), diameter)["wavenumber_rad_m"].to_numpy()
    return ema["frequency_hz"].to_numpy(), ema["amplitude_m"].to_numpy(), k


# ---------------------------------------------------------------- disc
def run_disc(
    ema_csv: Path, speeds_csv: Path, modes_csv: Path, speed: str, cfg: Mapping[str, Any]
) -> xr.Dataset:
    """Disc oscillation (eq. 5) at ``x_obs`` for one speed, its spectrum and peaks (Figs 2-3).

    Parameters
    ----------
    ema_csv : pathlib.Path
        Table 1.
    speeds_csv : pathlib.Path
        Table 2.
    modes_csv : pathlib.Path
        Table 3.
    speed : str
        R1 ... R4.
    cfg : Mapping
        The ``paperB`` config section.

    Returns
    -------
    xarray.Dataset
        Disc displacement at ``x_obs`` against time, its amplitude spectrum and peaks, the analytic lines.
    """
    c = cfg["disc"]
    f, a, k = _disc_inputs(ema_csv, modes_csv, c["diameter"])
    om1 = tables.load_speeds(speeds_csv)[speed]
    fs = float(c["sample_rate"])
    t = np.arange(int(round(c["duration"] * fs))) / fs
    w = disc.disc_response(float(c["x_obs"]), t, a, k, f, om1)
    freq, amp = disc.amplitude_spectrum(w, fs)
    pk = disc.spectral_peaks(freq, amp, c["peak_rel_height"], c["fmax"])
    lines = disc.analytic_lines(f, a, om1)
    keep = freq <= c["fmax"]
    return xr.Dataset(
        {
            "w_d": ("time", w, {"units": "m", "long_name": "disc displacement at x_obs (eq. 5)"}),
            "amplitude": (
                "frequency",
                amp[keep],
                {"units": "m", "long_name": "one-sided Hann amplitude spectrum of w_d"},
            ),
            "peak_frequency": (
                "peak",
                pk["frequency_hz"].to_numpy(),
                {"units": "Hz", "long_name": "spectral peak frequency"},
            ),
            "peak_amplitude": (
                "peak",
                pk["amplitude"].to_numpy(),
                {"units": "m", "long_name": "peak amplitude"},
            ),
            "line_frequency": (
                "line",
                lines["frequency_hz"].to_numpy(),
                {"units": "Hz", "long_name": "analytic line f_n -/+ w1/2pi"},
            ),
            "line_amplitude": (
                "line",
                lines["amplitude_m"].to_numpy(),
                {"units": "m", "long_name": "A_n / 2"},
            ),
        },
        coords={
            "time": ("time", t, {"units": "s", "long_name": "time"}),
            "frequency": ("frequency", freq[keep], {"units": "Hz", "long_name": "frequency"}),
        },
        attrs={
            "speed": speed,
            "omega1_rad_s": om1,
            "x_obs_m": float(c["x_obs"]),
            "source": "Hassan et al. 2016 eq. 5",
        },
    )


def disc_tables(
    ema_csv: Path, modes_csv: Path, table4_csv: Path, disc_files: Mapping[str, Path], cfg: Mapping[str, Any]
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Table 3 recomputed and the Table 4 analogue from the per-speed disc results.

    Parameters
    ----------
    ema_csv : pathlib.Path
        Table 1 (EMA modes).
    modes_csv : pathlib.Path
        Table 3 (nodal diameters).
    table4_csv : pathlib.Path
        Table 4 as printed.
    disc_files : Mapping[str, pathlib.Path]
        Speed -> disc result file.
    cfg : Mapping
        The ``paperB`` config section.

    Returns
    -------
    tuple of pandas.DataFrame
        Table 3 recomputed and the Table 4 analogue.
    """
    c = cfg["disc"]
    t3 = disc.table3_check(tables.load_modes(modes_csv), c["diameter"], c["pi_hand"])
    ema = tables.load_ema(ema_csv)
    peaks, omegas = {}, {}
    for s, p in disc_files.items():
        with xr.open_dataset(p) as ds:
            peaks[s] = ds["peak_frequency"].values.copy()
            omegas[s] = float(ds.attrs["omega1_rad_s"])
    t4 = disc.table4_analogue(ema["frequency_hz"].to_numpy(), peaks, omegas, tables.load_table4(table4_csv))
    return t3, t4


# ---------------------------------------------------------------- pad
def _closed_loop_run(
    model: Any, system: Any, u: Any, a: Any, k: Any, f: Any, om1: float, c: Mapping[str, Any]
) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    """The closed-loop time simulation of the pad on the travelling-wave disc at rotation
    ``om1`` [rad/s] (Fig. 7): time [s], pad displacement at ``x_obs`` [m], ``x_obs`` and the
    sample rate [Hz]."""
    fs = float(c["sample_rate"])
    t = np.arange(int(round(c["duration"] * fs))) / fs
    wd = disc.disc_response(u, t, a, k, f, om1)
    wd_t = disc.disc_velocity(u, t, a, k, f, om1)
    x_obs = np.array([float(c["x_obs"])])
    shear = model.k_g > 0 or model.c_ds > 0
    wd_xx = _curv(u, t, a, k, f, om1) if shear else np.zeros_like(wd)
    wd_xxt = _curv_t(u, t, a, k, f, om1) if shear else np.zeros_like(wd)
    wb = pad.simulate(model, system, t, wd, wd_t, wd_xx, wd_xxt, x_obs)[0]
    return t, wb, x_obs, fs


def _forced_lines(model: Any, u: Any, a: Any, k: Any, f: Any, om1: float, x_obs: np.ndarray) -> tuple:
    """The steady forced lines f_n -/+ om1/2pi [Hz] and their amplitudes at ``x_obs`` [m] from the
    closed-form Green's function (the loop's fixed point), sorted by frequency."""
    # steady forced lines from the closed-form Green's function (the loop's fixed point)
    lines = pad.disc_line_amplitudes(u, a, k, f, om1)
    lf = np.array([ln[0] / (2 * np.pi) for ln in lines])
    la = np.array([abs(pad.line_response_full(model, ln[0], ln[2], ln[3], x_obs)[0]) for ln in lines])
    order = np.argsort(lf)
    return lf[order], la[order]


def _pad_attrs(
    speed: str, variant: str, om1: float, c: Mapping[str, Any], ev: np.ndarray, model: Any, system: Any
) -> dict:
    """Attributes of a pad run: the condition, the closed loop's largest growth rate and its
    frequency, stability and the pad's properties."""
    growth = ev.real.max()
    i_max = int(np.argmax(ev.real))
    return {
        "speed": speed,
        "variant": variant,
        "omega1_rad_s": om1,
        "x_obs_m": float(c["x_obs"]),
        "max_growth_rate_s-1": float(growth),
        "growth_frequency_hz": float(abs(ev[i_max].imag) / (2 * np.pi)),
        "stable": int(growth < 0),
        "rho_A_kg_per_m": model.rho_a,
        "EI_N_m2": model.ei,
        "k_p_N_per_m2": model.k_p,
        "c_d_N_s_per_m2": model.c_d,
        "n_modes": int(system.omegas.size),
    }


def _pad_dataset(
    t: np.ndarray,
    wb: np.ndarray,
    freq: np.ndarray,
    amp: np.ndarray,
    fmax: float,
    pk: pd.DataFrame,
    lines: tuple[np.ndarray, np.ndarray],
    ev: np.ndarray,
    attrs: dict[str, Any],
) -> xr.Dataset:
    """The dataset of one pad run: the displacement ``wb`` at x_obs over ``t``, its amplitude
    spectrum up to ``fmax`` and peaks ``pk``, the forced ``lines`` (frequencies, amplitudes) and
    the closed-loop eigenvalues ``ev``."""
    lf_sorted, la_sorted = lines
    keep = freq <= fmax
    return xr.Dataset(
        {
            "w_b": (
                "time",
                wb,
                {"units": "m", "long_name": "pad displacement at x_obs (closed loop, Fig. 7)"},
            ),
            "amplitude": (
                "frequency",
                amp[keep],
                {"units": "m", "long_name": "one-sided Hann amplitude spectrum of w_b"},
            ),
            "peak_frequency": (
                "peak",
                pk["frequency_hz"].to_numpy(),
                {"units": "Hz", "long_name": "FFT peak frequency"},
            ),
            "peak_amplitude": (
                "peak",
                pk["amplitude"].to_numpy(),
                {"units": "m", "long_name": "FFT peak amplitude"},
            ),
            "line_frequency": ("line", lf_sorted, {"units": "Hz", "long_name": "forced line f_n -/+ w1/2pi"}),
            "line_amplitude": (
                "line",
                la_sorted,
                {
                    "units": "m",
                    "long_name": "steady forced amplitude at x_obs from the closed-form Green's function",
                },
            ),
            "eig_real": (
                "mode",
                np.sort_complex(ev).real,
                {"units": "s-1", "long_name": "closed-loop eigenvalue real part"},
            ),
            "eig_imag": (
                "mode",
                np.sort_complex(ev).imag,
                {"units": "rad s-1", "long_name": "closed-loop eigenvalue imaginary part"},
            ),
        },
        coords={
            "time": ("time", t, {"units": "s", "long_name": "time"}),
            "frequency": ("frequency", freq[keep], {"units": "Hz", "long_name": "frequency"}),
        },
        attrs=attrs,
    )


def run_pad(
    ema_csv: Path,
    speeds_csv: Path,
    modes_csv: Path,
    points_csv: Path,
    pad_csv: Path,
    speed: str,
    variant: str,
    cfg: Mapping[str, Any],
) -> xr.Dataset:
    """Closed-loop time simulation (Fig. 7) of one variant at one speed, FFT and peaks (Fig. 9).

    Parameters
    ----------
    ema_csv : pathlib.Path
        Table 1.
    speeds_csv : pathlib.Path
        Table 2.
    modes_csv : pathlib.Path
        Table 3.
    points_csv : pathlib.Path
        Table 5.
    pad_csv : pathlib.Path
        Table 6.
    speed : str
        R1 ... R4.
    variant : str
        Pad variant (config ``paperB.pad.variants``).
    cfg : Mapping
        The ``paperB`` config section.

    Returns
    -------
    xarray.Dataset
        Pad displacement at ``x_obs``, its spectrum and peaks, the forced lines and the
        closed-loop eigenvalues.
    """
    c = cfg["pad"]
    f, a, k = _disc_inputs(ema_csv, modes_csv, cfg["disc"]["diameter"])
    om1 = tables.load_speeds(speeds_csv)[speed]
    u = tables.load_points(points_csv)
    t6 = tables.load_pad(pad_csv)
    model = audit_mod.build_model(t6, u, c["variants"][variant], c["shear_stiffness"], c["shear_damping"])
    system = pad.modal_system(model, int(c["n_flex_modes"]))
    ev = pad.closed_loop_eigenvalues(system)
    t, wb, x_obs, fs = _closed_loop_run(model, system, u, a, k, f, om1, c)
    freq, amp = disc.amplitude_spectrum(wb, fs)
    pk = disc.spectral_peaks(freq, amp, c["peak_rel_height"], c["fmax"])
    lf_sorted, la_sorted = _forced_lines(model, u, a, k, f, om1, x_obs)
    attrs = _pad_attrs(speed, variant, om1, c, ev, model, system)
    return _pad_dataset(t, wb, freq, amp, c["fmax"], pk, (lf_sorted, la_sorted), ev, attrs)


def _curv(
    u: np.ndarray, t: np.ndarray, a: np.ndarray, k: np.ndarray, f: np.ndarray, om1: float
) -> np.ndarray:
    """Disc curvature w_d,xx = sum -k_n^2 A_n sin(...) cos(w1 t) at the points, shape (P, T)."""
    return disc.disc_response(u, t, -a * k**2, k, f, om1)


def _curv_t(
    u: np.ndarray, t: np.ndarray, a: np.ndarray, k: np.ndarray, f: np.ndarray, om1: float
) -> np.ndarray:
    return disc.disc_velocity(u, t, -a * k**2, k, f, om1)


# ---------------------------------------------------------------- matching
def _density_baselines(
    row: dict[str, Any],
    exp: np.ndarray,
    s: str,
    dens: Mapping[str, float],
    band: tuple[float, float],
    c: Mapping[str, Any],
    dists: dict[tuple[str, str], np.ndarray],
) -> None:
    """The null baselines of one speed at each line density ``dens`` (name -> spacing [Hz]):
    the best comb (harmonic and over offsets) and random lines; written into ``row``, the random
    draws into ``dists``."""
    width = band[1] - band[0]
    for name, spacing in dens.items():
        harm, mean_off, worst = matching.comb_baseline(exp, spacing, band, int(c["n_offsets"]))
        count = max(int(round(width / spacing)), 1)
        draws = matching.random_baseline(
            exp, count, band, int(c["n_random"]), rng(int(c["seed"]), "paperB", s, name)
        )
        dists[(name, s)] = draws
        row[f"{name}_density_spacing_hz"] = spacing
        row[f"{name}_density_count"] = count
        row[f"comb_{name}_harmonic_percent"] = harm
        row[f"comb_{name}_offset_mean_percent"] = mean_off
        row[f"random_{name}_mean_percent"] = float(draws.mean())
        row[f"random_{name}_p05_percent"] = float(np.percentile(draws, 5))
        row[f"random_{name}_p50_percent"] = float(np.percentile(draws, 50))
        row[f"random_{name}_p95_percent"] = float(np.percentile(draws, 95))


def run_matching(
    table7_csv: Path, pad_files: Mapping[tuple[str, str], Path], cfg: Mapping[str, Any]
) -> tuple[pd.DataFrame, pd.DataFrame, xr.Dataset]:
    """Table 7 analogue (rows), per-speed summary with null baselines, random-line distributions.

    ``pad_files`` maps (variant, speed) to the pad result files.

    Parameters
    ----------
    table7_csv : pathlib.Path
        Table 7.
    pad_files : Mapping[tuple[str, str], pathlib.Path]
        (variant, speed) -> pad result file.
    cfg : Mapping
        The ``paperB`` config section (``matching``).

    Returns
    -------
    tuple
        The Table 7 analogue (pandas.DataFrame), the per-speed summary with null baselines
        (pandas.DataFrame), the random-line distributions (xarray.Dataset).
    """
    c = cfg["matching"]
    band = (float(c["band"][0]), float(c["band"][1]))
    t7 = tables.load_dynamometer(table7_csv)
    variants = sorted({v for v, _ in pad_files})
    rows = []
    preds: dict[str, dict[str, np.ndarray]] = {}
    meta: dict[tuple[str, str], dict[str, Any]] = {}
    for (v, s), p in pad_files.items():
        with xr.open_dataset(p) as ds:
            pk = ds["peak_frequency"].values.copy()
            meta[(v, s)] = dict(ds.attrs)
        pk = pk[(pk >= band[0]) & (pk <= band[1])]
        preds.setdefault(v, {})[s] = pk
    for v in variants:
        rows.append(matching.match_table(t7, preds[v], v))
    match = pd.concat(rows, ignore_index=True)
    paper_spacing = matching.paper_comb_spacing(t7)
    width = band[1] - band[0]
    summary = []
    dists = {}
    for s, g in t7.groupby("speed", sort=True):
        exp = g["experiment_hz"].to_numpy()
        row: dict[str, Any] = {
            "speed": s,
            "n_experiment": exp.size,
            "paper_average_printed_percent": float(g["average_percent_printed"].iloc[0]),
            "paper_average_recomputed_percent": float(
                (np.abs(g["prediction_hz"] - g["experiment_hz"]) / g["experiment_hz"] * 100).mean()
            ),
        }
        for v in variants:
            m = match[(match["variant"] == v) & (match["speed"] == s)]
            row[f"{v}_average_percent"] = float(m["ours_error_percent"].mean())
            row[f"{v}_n_peaks"] = int(preds[v][s].size)
            row[f"{v}_stable"] = int(meta[(v, s)]["stable"])
        # baselines at the paper's density and at the density of each variant
        dens = {"paper": paper_spacing} | {v: width / max(preds[v][s].size, 1) for v in variants}
        _density_baselines(row, exp, s, dens, band, c, dists)
        row["random_paper_fraction_le_paper"] = float(
            np.mean(dists[("paper", s)] <= row["paper_average_recomputed_percent"])
        )
        for v in variants:
            row[f"random_{v}_fraction_le_{v}"] = float(np.mean(dists[(v, s)] <= row[f"{v}_average_percent"]))
        summary.append(row)
    summ = pd.DataFrame(summary)
    names = ["paper", *variants]
    speeds = sorted(t7["speed"].unique())
    arr = np.stack([np.stack([dists[(n, s)] for s in speeds]) for n in names])
    ds = xr.Dataset(
        {
            "mean_error": (
                ("density", "speed", "draw"),
                arr,
                {"units": "%", "long_name": "mean nearest-peak error of random lines"},
            )
        },
        coords={"density": names, "speed": speeds, "draw": np.arange(arr.shape[-1])},
        attrs={"band_hz": list(band), "paper_spacing_hz": paper_spacing},
    )
    return match, summ, ds


def long_summary(summ: pd.DataFrame, variants: list[str]) -> pd.DataFrame:
    """Compact per-speed table: ours beside the paper's and the baselines.

    Parameters
    ----------
    summ : pandas.DataFrame
        Per-speed summary of :func:`run_matching`.
    variants : list of str
        Pad variants.

    Returns
    -------
    pandas.DataFrame
        The compact columns that exist in ``summ``.
    """
    cols = ["speed", "paper_average_printed_percent", "paper_average_recomputed_percent"]
    cols += [f"{v}_average_percent" for v in variants]
    cols += [
        "comb_paper_harmonic_percent",
        "comb_paper_offset_mean_percent",
        "random_paper_mean_percent",
        "random_paper_p05_percent",
        "random_paper_fraction_le_paper",
    ]
    for v in variants:
        cols += [f"comb_{v}_offset_mean_percent", f"random_{v}_mean_percent", f"random_{v}_fraction_le_{v}"]
    return summ[[c for c in cols if c in summ.columns]]


# ---------------------------------------------------------------- audit and verification
def run_audit(pad_csv: Path, points_csv: Path, table7_csv: Path, cfg: Mapping[str, Any]) -> pd.DataFrame:
    """Parameter audit of Table 6 for every variant (rows = quantities).

    Parameters
    ----------
    pad_csv : pathlib.Path
        Table 6.
    points_csv : pathlib.Path
        Table 5.
    table7_csv : pathlib.Path
        Table 7 (measured lines).
    cfg : Mapping
        The ``paperB`` config section.

    Returns
    -------
    pandas.DataFrame
        One row per variant and audited quantity.
    """
    c = cfg["pad"]
    t6 = tables.load_pad(pad_csv)
    u = tables.load_points(points_csv)
    meas = tables.load_dynamometer(table7_csv)["experiment_hz"].to_numpy()
    rows = []
    for name, var in c["variants"].items():
        model = audit_mod.build_model(t6, u, var, c["shear_stiffness"], c["shear_damping"])
        rows.append(audit_mod.audit(name, model, t6, meas))
    return audit_mod.audit_table(rows)


def run_verification(pad_csv: Path, points_csv: Path, cfg: Mapping[str, Any]) -> pd.DataFrame:
    """Closed form vs modal sum, reciprocity, free-end and jump conditions, beta_n L, per variant.

    Parameters
    ----------
    pad_csv : pathlib.Path
        Table 6.
    points_csv : pathlib.Path
        Table 5.
    cfg : Mapping
        The ``paperB`` config section (``verification``).

    Returns
    -------
    pandas.DataFrame
        One row per variant with the verification measures.
    """
    c = cfg["verification"]
    t6 = tables.load_pad(pad_csv)
    u = tables.load_points(points_csv)
    rows = []
    bl = greens.free_free_roots(3)
    for name, var in cfg["pad"]["variants"].items():
        m = audit_mod.build_model(t6, u, var, 0.0, 0.0)
        wn = greens.natural_frequencies(bl, m.length, m.rho_a, m.ei)
        om = np.concatenate(
            [
                np.asarray(c["frequency_fractions"], dtype=float) * wn[0],
                2 * np.pi * np.asarray(c["band_frequencies_hz"], dtype=float),
            ]
        )
        g = greens.greens(u, u, om, m.length, m.rho_a, m.ei)
        gm = greens.greens_modal(u, u, om, m.length, m.rho_a, m.ei, n_flex=int(c["n_modal"]))
        rel = np.abs(g - gm).max(axis=(1, 2)) / np.abs(gm).max(axis=(1, 2))
        recip = np.abs(g - np.swapaxes(g, 1, 2)).max() / np.abs(g).max()
        ends = np.array([0.0, m.length])
        bc2 = np.abs(greens.greens(ends, u[1:-1], om, m.length, m.rho_a, m.ei, deriv=2)).max()
        bc3 = np.abs(greens.greens(ends, u[1:-1], om, m.length, m.rho_a, m.ei, deriv=3)).max()
        scale2 = np.abs(greens.greens(u, u, om, m.length, m.rho_a, m.ei, deriv=2)).max()
        eps = 1e-9 * m.length
        up = greens.greens(u[1:-1] + eps, u[1:-1], om, m.length, m.rho_a, m.ei, deriv=3)
        dn = greens.greens(u[1:-1] - eps, u[1:-1], om, m.length, m.rho_a, m.ei, deriv=3)
        jump = m.ei * (np.diagonal(up, axis1=1, axis2=2) - np.diagonal(dn, axis1=1, axis2=2))
        rows.append(
            {
                "variant": name,
                "first_flexural_hz": wn[0] / (2 * np.pi),
                "frequencies_hz": " ".join(f"{v / (2 * np.pi):.6g}" for v in om),
                "closed_vs_modal_max_rel": float(rel.max()),
                "reciprocity_max_rel": float(recip),
                "free_end_moment_max_rel": float(bc2 / scale2),
                "free_end_shear_max_abs_times_EI": float(bc3 * m.ei),
                "shear_jump_max_dev": float(np.abs(jump - 1.0).max()),
                "beta_L": " ".join(f"{b:.4f}" for b in bl),
            }
        )
    return pd.DataFrame(rows)


# ---------------------------------------------------------------- forensics of Tables 4 and 7
def run_forensics(
    table4_csv: Path, speeds_csv: Path, table7_csv: Path, cfg: Mapping[str, Any]
) -> tuple[pd.DataFrame, pd.DataFrame, pd.DataFrame]:
    """The "paper procedure" variants of Tables 4 and 7 (:mod:`brakefiv.paperb.forensics`).

    Returns (Table 4 per value, Table 7 per value, summary with one row per table).

    Parameters
    ----------
    table4_csv : pathlib.Path
        Table 4 as printed.
    speeds_csv : pathlib.Path
        Table 2.
    table7_csv : pathlib.Path
        Table 7.
    cfg : Mapping
        The ``paperB`` config section (``forensics``).

    Returns
    -------
    tuple of pandas.DataFrame
        Table 4 per value, Table 7 per value, the summary (one row per table).
    """
    c = cfg["forensics"]
    t4 = tables.load_table4(table4_csv)
    omegas = tables.load_speeds(speeds_csv)
    omegas = {s: omegas[s] for s in tables.SPEEDS}
    seed = int(c["seed"])
    v4, s4 = forensics.table4_forensics(
        t4, t4["ema_hz"].to_numpy(float), omegas, c["table4"], rng(seed, "paperB", "forensics", "table4")
    )
    v7, s7 = forensics.table7_forensics(
        tables.load_dynamometer(table7_csv), c["table7"], rng(seed, "paperB", "forensics", "table7")
    )
    return v4, v7, pd.DataFrame([s4, s7])
