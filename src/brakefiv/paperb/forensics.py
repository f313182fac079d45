"""Forensics of paper B's printed disc and pad frequencies (Hassan et al. 2016, Tables 4 and 7).

The printed frequencies of Tables 4 and 7 are FFT bin centres: multiples of a resolution
``df = fs / n_fft`` [Hz], written with a fixed number of decimals. This module

* audits the grid: the bin index of every printed value, its distance from the bin
  centre [bins], and whether the print is the centre truncated or rounded
  (:func:`grid_audit`);
* reconstructs a "paper procedure" for Table 4 as a line model with two parameters,
  lines at ``scale x f_n -/+ order x f_rot`` (f_rot = w1 / 2 pi) aliased into
  [0, fs/2] (folded at 0 and at the Nyquist frequency) and quantised to the nearest bin
  (:func:`table4_lines`), whose parameters are searched on a grid from config
  (:func:`fit_table4`);
* reconstructs Table 7's predictions as an equally spaced comb ``offset + j x spacing`` per
  speed, quantised to a bin grid chosen per speed (:func:`fit_comb`, :func:`table7_forensics`);
* gives every fit a chance baseline: the same search on random printed values (uniform
  bins in the printed range, same count per speed), so that a count of matched values
  can be compared with what two free parameters buy by chance (:func:`null_counts`).

A printed value is **reproduced** by a model when its bin is one of the model's bins and
the print is that bin's centre to the printed precision (truncated or rounded); it is
**within one bin** when its (fractional) bin index is at most one bin from a model line.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd

from brakefiv.errors import InputDataError


def bin_index(values_hz: np.ndarray, resolution: float) -> np.ndarray:
    """Fractional bin index f / df of frequencies [Hz] on a grid of resolution df [Hz]."""
    return np.asarray(values_hz, dtype=float) / float(resolution)


def grid_audit(values_hz: np.ndarray, resolution: float, decimals: int, on_grid_bins: float) -> pd.DataFrame:
    """Bin audit of printed frequencies [Hz] against a grid of ``resolution`` [Hz].

    Columns: ``bin`` (nearest integer bin), ``bin_centre_hz``, ``deviation_bins`` (printed
    minus centre, in bins), ``on_grid`` (|deviation| <= ``on_grid_bins``), ``truncated`` and
    ``rounded`` (the print equals the centre truncated / rounded to ``decimals``).
    """
    v = np.asarray(values_hz, dtype=float)
    k = bin_index(v, resolution)
    kb = np.round(k)
    centre = kb * resolution
    scale = 10.0**decimals
    half_ulp = 0.5 / scale
    trunc = np.floor(centre * scale + 1e-9) / scale
    rnd = np.round(centre, decimals)
    return pd.DataFrame(
        {
            "printed_hz": v,
            "bin": kb.astype(int),
            "bin_centre_hz": centre,
            "deviation_bins": k - kb,
            "on_grid": np.abs(k - kb) <= on_grid_bins,
            "truncated": np.abs(trunc - v) < half_ulp,
            "rounded": np.abs(rnd - v) < half_ulp,
        }
    )


def _decimals(value: float, at_least: int) -> int:
    """Decimals of a printed value as transcribed (at least ``at_least``)."""
    text = np.format_float_positional(float(value), trim="-")
    return max(at_least, len(text.split(".")[1]) if "." in text else 0)


def digit_swap(value: float, resolution: float, decimals: int) -> bool:
    """Whether the print is off the grid but swapping two adjacent digits of it gives a bin
    centre truncated or rounded to ``decimals`` (a transcription slip such as 38.9648 ->
    38.9684)."""
    text = f"{float(value):.{decimals}f}"
    scale = 10.0**decimals

    def on_grid(v: float) -> bool:
        c = np.round(v / resolution) * resolution
        return bool(
            abs(np.floor(c * scale + 1e-9) / scale - v) < 0.5 / scale
            or abs(round(c, decimals) - v) < 0.5 / scale
        )

    if on_grid(float(value)):
        return False
    digits = [i for i, ch in enumerate(text) if ch.isdigit()]
    for i, j in zip(digits, digits[1:], strict=False):
        if j != i + 1 or text[i] == text[j]:
            continue
        swapped = text[:i] + text[j] + text[i] + text[j + 1 :]
        if on_grid(float(swapped)):
            return True
    return False


def fold(f_hz: np.ndarray, sample_rate: float) -> np.ndarray:
    """Alias frequencies [Hz] into [0, fs/2]: what an FFT at ``sample_rate`` shows (folded at
    0 Hz and at the Nyquist frequency)."""
    x = np.mod(np.asarray(f_hz, dtype=float), sample_rate)
    return np.where(x > sample_rate / 2.0, sample_rate - x, x)


def table4_lines(
    ema_hz: np.ndarray, f_rot_hz: float, scale: np.ndarray, order: np.ndarray, sample_rate: float
) -> np.ndarray:
    """Lines [Hz] of the reconstructed Table 4 procedure: fold(scale f_n -/+ order f_rot).

    ``scale`` and ``order`` broadcast against each other (parameter grids); the result has
    their broadcast shape plus a last axis of 2 x len(ema_hz) lines (lower then upper).
    """
    f = np.asarray(ema_hz, dtype=float)
    a = np.asarray(scale, dtype=float)[..., None]
    b = np.asarray(order, dtype=float)[..., None]
    lo = a * f - b * f_rot_hz
    hi = a * f + b * f_rot_hz
    return fold(np.concatenate(np.broadcast_arrays(lo, hi), axis=-1), sample_rate)


def match_counts(
    target_bins: np.ndarray, exact: np.ndarray, model_bins: np.ndarray
) -> tuple[np.ndarray, ...]:
    """How many targets a model's bins reproduce.

    ``target_bins`` (T,) fractional bin indices of the printed values, ``exact`` (T,) whether
    a print is a bin centre to its precision, ``model_bins`` (..., L) integer bins of the
    model lines. Returns (reproduced count, within-one-bin count, per-target distance to the
    nearest model line [bins] from the print's nearest bin, shape (..., T)).
    """
    from brakefiv.paperb.nearest import nearest_distance

    lines = np.asarray(model_bins, dtype=float)
    d = nearest_distance(
        np.ascontiguousarray(np.round(np.asarray(target_bins, dtype=float))),
        np.ascontiguousarray(lines.reshape(-1, lines.shape[-1])),
    ).reshape(lines.shape[:-1] + (np.shape(target_bins)[-1],))
    hit = (d == 0) & exact  # the nearest model bin is the printed value's bin
    return hit.sum(axis=-1), (d <= 1).sum(axis=-1), d


@dataclass(frozen=True)
class Fit:
    """Best parameters of a line-model search and what they reproduce."""

    params: dict[str, float]
    reproduced: int
    within_one_bin: int
    total: int
    distance_bins: np.ndarray  #: per target distance to the nearest model line [bins]


def _grid(spec: Sequence[float]) -> np.ndarray:
    lo, hi, step = (float(x) for x in spec)
    if step <= 0 or hi < lo:
        raise InputDataError(
            f"parameter grid [start, stop, step] = {list(spec)}: needs stop >= start, step > 0"
        )
    return lo + step * np.arange(int(np.floor((hi - lo) / step + 1e-9)) + 1)


def _best(
    counts: np.ndarray, near: np.ndarray, grids: Mapping[str, np.ndarray]
) -> tuple[dict[str, float], tuple[int, ...]]:
    """Arg-best of (reproduced, within one bin), first in grid order on ties."""
    key = counts.astype(float) * (near.max() + 1.0) + near
    idx = np.unravel_index(int(np.argmax(key)), key.shape)
    return {k: float(g[i]) for (k, g), i in zip(grids.items(), idx, strict=True)}, idx


def _table4_search(
    targets: np.ndarray,
    exact: np.ndarray,
    ema_hz: np.ndarray,
    f_rot: np.ndarray,
    scales: np.ndarray,
    orders: np.ndarray,
    sample_rate: float,
    resolution: float,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Counts over the grid (A, B) for targets (S, T) at speeds f_rot (S,)."""
    rep = np.zeros((scales.size, orders.size), dtype=int)
    near = np.zeros_like(rep)
    dist = []
    for s in range(f_rot.size):
        lines = table4_lines(ema_hz, float(f_rot[s]), scales[:, None], orders[None, :], sample_rate)
        r, w, d = match_counts(targets[s], exact[s], np.round(lines / resolution))
        rep += r
        near += w
        dist.append(d)
    return rep, near, np.stack(dist, axis=-2)  # (A, B, S, T)


def fit_table4(
    paper: np.ndarray,
    ema_hz: np.ndarray,
    f_rot_hz: np.ndarray,
    cfg: Mapping[str, object],
) -> Fit:
    """Search the Table 4 line model over the config grids.

    ``paper`` (S, T) printed values per speed (rows) and mode, ``f_rot_hz`` (S,) rotation
    frequencies. ``cfg``: ``sample_rate``, ``n_fft``, ``decimals``, ``on_grid_bins``,
    ``scale`` and ``order`` grids ``[start, stop, step]``.
    """
    fs, res = float(cfg["sample_rate"]), float(cfg["sample_rate"]) / int(cfg["n_fft"])
    p = np.asarray(paper, dtype=float)
    aud = grid_audit(p.ravel(), res, int(cfg["decimals"]), float(cfg["on_grid_bins"]))
    exact = (aud["on_grid"] & (aud["truncated"] | aud["rounded"])).to_numpy().reshape(p.shape)
    grids = {"scale": _grid(cfg["scale"]), "order": _grid(cfg["order"])}
    rep, near, dist = _table4_search(
        bin_index(p, res), exact, ema_hz, np.asarray(f_rot_hz, float), grids["scale"], grids["order"], fs, res
    )
    params, idx = _best(rep, near, grids)
    return Fit(params, int(rep[idx]), int(near[idx]), p.size, dist[idx])


def comb_lines(spacing: np.ndarray, offset: np.ndarray, fmax: float, j_max: int) -> np.ndarray:
    """Comb lines offset + j spacing [Hz], j = 1..j_max, broadcast over parameter grids; lines
    above ``fmax`` are set to -inf (never matched)."""
    j = np.arange(1, j_max + 1)
    lines = np.asarray(offset, float)[..., None] + np.asarray(spacing, float)[..., None] * j
    return np.where(lines <= fmax, lines, -np.inf)


def fit_comb(paper: Sequence[np.ndarray], cfg: Mapping[str, object]) -> Fit:
    """Search an equally spaced comb (one for all speeds) that best reproduces the printed
    predictions ``paper`` (one array per speed). ``cfg``: ``sample_rate``, ``n_fft``,
    ``decimals``, ``on_grid_bins``, ``spacing`` and ``offset`` grids, ``fmax`` [Hz]."""
    res = float(cfg["sample_rate"]) / int(cfg["n_fft"])
    grids = {"spacing": _grid(cfg["spacing"]), "offset": _grid(cfg["offset"])}
    fmax = float(cfg["fmax"])
    j_max = int(np.ceil(fmax / grids["spacing"].min())) + 1
    lines = np.round(comb_lines(grids["spacing"][:, None], grids["offset"][None, :], fmax, j_max) / res)
    allp = np.concatenate([np.asarray(x, float) for x in paper])
    aud = grid_audit(allp, res, int(cfg["decimals"]), float(cfg["on_grid_bins"]))
    exact = (aud["on_grid"] & (aud["truncated"] | aud["rounded"])).to_numpy()
    tb = bin_index(allp, res)
    rep, near, dist = match_counts(tb, exact, lines)
    params, idx = _best(rep, near, grids)
    return Fit(params, int(rep[idx]), int(near[idx]), tb.size, dist[idx])


def null_counts(
    fit: Callable[[np.ndarray], Fit],
    shape: tuple[int, ...],
    bin_range: tuple[int, int],
    n_draws: int,
    rng: np.random.Generator,
) -> np.ndarray:
    """Chance baseline of a fit: the reproduced count the same search reaches on random
    printed values, ``n_draws`` draws of integer bins uniform in ``bin_range`` (inclusive),
    sorted per speed (row), printed exactly. ``fit`` maps bins (shape) to a :class:`Fit`.
    Returns the counts, shape (n_draws,)."""
    out = np.empty(n_draws, dtype=int)
    for i in range(n_draws):
        b = np.sort(rng.integers(bin_range[0], bin_range[1] + 1, size=shape), axis=-1)
        out[i] = fit(b).reproduced
    return out


def _print_truncated(bins: np.ndarray, resolution: float, decimals: int) -> np.ndarray:
    scale = 10.0**decimals
    return np.floor(bins * resolution * scale + 1e-9) / scale


def table4_forensics(
    paper: pd.DataFrame, ema_hz: np.ndarray, omegas: Mapping[str, float], cfg: Mapping[str, object], seed_rng
) -> tuple[pd.DataFrame, dict[str, object]]:
    """The Table 4 "paper procedure": per printed value, its grid audit and the fitted line
    model's nearest line; and a summary (parameters, counts, chance baseline).

    ``paper`` is the transcribed Table 4 (columns ``n``, ``{speed}_hz``), ``omegas`` the
    rotation [rad/s] per speed (Table 2), ``seed_rng`` a :class:`numpy.random.Generator`.
    The slot rule assigns to mode n the model line nearest to its EMA frequency f_n.
    """
    speeds = list(omegas)
    p = np.stack([paper[f"{s}_hz"].to_numpy(float) for s in speeds])  # (S, T)
    f_rot = np.array([omegas[s] / (2.0 * np.pi) for s in speeds])
    fit = fit_table4(p, ema_hz, f_rot, cfg)
    fs, res, dec = (
        float(cfg["sample_rate"]),
        float(cfg["sample_rate"]) / int(cfg["n_fft"]),
        int(cfg["decimals"]),
    )
    aud = grid_audit(p.ravel(), res, dec, float(cfg["on_grid_bins"]))
    rows = []
    slot_hits = 0
    for si, s in enumerate(speeds):
        lines = table4_lines(ema_hz, float(f_rot[si]), fit.params["scale"], fit.params["order"], fs)
        mb = np.round(lines / res)
        for ti in range(p.shape[1]):
            a = aud.iloc[si * p.shape[1] + ti]
            k = p[si, ti] / res
            j = int(np.argmin(np.abs(mb - k)))
            slot = mb[int(np.argmin(np.abs(mb * res - ema_hz[ti])))]
            exact = bool(a["on_grid"] and (a["truncated"] or a["rounded"]))
            slot_ok = exact and int(slot) == int(a["bin"])
            slot_hits += slot_ok
            rows.append(
                {
                    "speed": s,
                    "n": ti + 1,
                    "ema_hz": ema_hz[ti],
                    "printed_hz": p[si, ti],
                    "bin": int(a["bin"]),
                    "deviation_bins": a["deviation_bins"],
                    "on_grid": bool(a["on_grid"]),
                    "truncated": bool(a["truncated"]),
                    "rounded": bool(a["rounded"]),
                    "model_line_hz": lines[j],
                    "model_bin": int(mb[j]),
                    "model_line_source": f"n{j % ema_hz.size + 1} {'-' if j < ema_hz.size else '+'}",
                    "distance_bins": float(fit.distance_bins[si, ti]),
                    "offset_bins": int(a["bin"]) - int(mb[j]),
                    "adjacent_digit_swap": digit_swap(p[si, ti], res, dec),
                    "bin_matched": bool(fit.distance_bins[si, ti] == 0 and a["on_grid"]),
                    "reproduced": bool(fit.distance_bins[si, ti] == 0 and exact),
                    "within_one_bin": bool(fit.distance_bins[si, ti] <= 1),
                    "slot_rule_reproduced": bool(slot_ok),
                }
            )
    table = pd.DataFrame(rows)
    kmin, kmax = int(aud["bin"].min()), int(aud["bin"].max())

    def refit(bins: np.ndarray) -> Fit:
        return fit_table4(_print_truncated(bins, res, dec), ema_hz, f_rot, cfg)

    null = null_counts(refit, p.shape, (kmin, kmax), int(cfg["n_null"]), seed_rng)
    summary = {
        "table": "Table 4",
        "procedure": "lines fold(scale f_n -/+ order f_rot) on the fs/n_fft grid, set match",
        "sample_rate_hz": fs,
        "n_fft": int(cfg["n_fft"]),
        "resolution_hz": res,
        **{f"param_{k}": v for k, v in fit.params.items()},
        "n_values": fit.total,
        "on_grid": int(aud["on_grid"].sum()),
        "on_grid_truncated": int((aud["on_grid"] & aud["truncated"]).sum()),
        "on_grid_rounded_only": int((aud["on_grid"] & aud["rounded"] & ~aud["truncated"]).sum()),
        "reproduced": fit.reproduced,
        "bin_matched": int(table["bin_matched"].sum()),
        "adjacent_digit_swaps": int(table["adjacent_digit_swap"].sum()),
        "within_one_bin": fit.within_one_bin,
        "slot_rule_reproduced": int(slot_hits),
        "null_draws": int(null.size),
        "null_mean_reproduced": float(null.mean()),
        "null_max_reproduced": int(null.max()),
        "null_fraction_ge": float(np.mean(null >= fit.reproduced)),
    }
    return table, summary


def _best_comb(values: np.ndarray, cfg: Mapping[str, object]) -> tuple[float, Fit]:
    """The best comb for one speed over the candidate grids ``cfg['sample_rates']``:
    (sample rate, fit), ranked by reproduced then within-one-bin count (first rate on ties)."""
    best: tuple[float, Fit] | None = None
    for fs in cfg["sample_rates"]:
        fit = fit_comb([values], {**cfg, "sample_rate": float(fs)})
        if best is None or (fit.reproduced, fit.within_one_bin) > (
            best[1].reproduced,
            best[1].within_one_bin,
        ):
            best = (float(fs), fit)
    assert best is not None
    return best


def table7_forensics(
    table7: pd.DataFrame, cfg: Mapping[str, object], seed_rng
) -> tuple[pd.DataFrame, dict[str, object]]:
    """Table 7 predictions traced to an equally spaced comb per speed, quantised to the bin grid
    sample_rate / n_fft with the sample rate chosen per speed among ``cfg['sample_rates']``.

    Returns the per-value table (grid audit on the chosen grid, comb distance, digit swaps) and
    a summary with the chance baseline (the same per-speed search on random prints drawn on the
    finest grid)."""
    dec, n_fft = int(cfg["decimals"]), int(cfg["n_fft"])
    groups = {s: g for s, g in table7.groupby("speed", sort=True)}
    parts, fits, desc = [], {}, []
    for s, g in groups.items():
        v = g["prediction_hz"].to_numpy(float)
        fs, fit = _best_comb(v, cfg)
        res = fs / n_fft
        fits[s] = fit
        aud = grid_audit(v, res, dec, float(cfg["on_grid_bins"])).drop(columns="printed_hz")
        t = pd.concat([g[["speed", "n", "prediction_hz"]].reset_index(drop=True), aud], axis=1)
        t["sample_rate_hz"] = fs
        t["comb_spacing_hz"] = fit.params["spacing"]
        t["comb_offset_hz"] = fit.params["offset"]
        t["comb_index"] = np.round((v - fit.params["offset"]) / fit.params["spacing"]).astype(int)
        t["comb_distance_bins"] = fit.distance_bins
        t["comb_bin_matched"] = (fit.distance_bins == 0) & t["on_grid"]
        t["comb_reproduced"] = t["comb_bin_matched"] & (t["truncated"] | t["rounded"])
        t["adjacent_digit_swap"] = [digit_swap(x, res, _decimals(x, dec)) for x in v]
        parts.append(t)
        desc.append(
            f"{s}: fs {fs:g} Hz, spacing {fit.params['spacing']:.4g} Hz, "
            f"offset {fit.params['offset']:.3g} Hz, {fit.reproduced}/{fit.total}"
        )
    table = pd.concat(parts, ignore_index=True)
    fine = min(float(x) for x in cfg["sample_rates"]) / n_fft
    kb = np.round(table["prediction_hz"].to_numpy(float) / fine)
    sizes = [g.shape[0] for g in groups.values()]

    def refit(bins: np.ndarray) -> Fit:
        vals = np.split(_print_truncated(bins.ravel(), fine, dec), np.cumsum(sizes)[:-1])
        fs = [_best_comb(x, cfg)[1] for x in vals]
        return Fit(
            {}, sum(f.reproduced for f in fs), sum(f.within_one_bin for f in fs), int(bins.size), np.array([])
        )

    rep = int(sum(f.reproduced for f in fits.values()))
    null = null_counts(
        refit, (1, int(table.shape[0])), (int(kb.min()), int(kb.max())), int(cfg["n_null"]), seed_rng
    )
    summary = {
        "table": "Table 7",
        "procedure": "one comb offset + j spacing per speed on the fs/n_fft grid; " + "; ".join(desc),
        "sample_rate_hz": min(float(x) for x in cfg["sample_rates"]),
        "n_fft": n_fft,
        "resolution_hz": fine,
        "n_values": int(table.shape[0]),
        "on_grid": int(table["on_grid"].sum()),
        "on_grid_truncated": int((table["on_grid"] & table["truncated"]).sum()),
        "on_grid_rounded_only": int((table["on_grid"] & table["rounded"] & ~table["truncated"]).sum()),
        "reproduced": rep,
        "bin_matched": int(table["comb_bin_matched"].sum()),
        "adjacent_digit_swaps": int(table["adjacent_digit_swap"].sum()),
        "within_one_bin": int(sum(f.within_one_bin for f in fits.values())),
        "slot_rule_reproduced": -1,
        "null_draws": int(null.size),
        "null_mean_reproduced": float(null.mean()),
        "null_max_reproduced": int(null.max()),
        "null_fraction_ge": float(np.mean(null >= rep)),
    }
    return table, summary
