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

__all__ = [
    "bin_index",
    "exact_prints",
    "grid_audit",
    "digit_swap",
    "fold",
    "table4_lines",
    "match_counts",
    "Fit",
    "Table4Search",
    "fit_table4",
    "comb_lines",
    "CombSearch",
    "fit_comb",
    "null_counts",
    "table4_forensics",
    "COMB_PARAMETERS",
    "table7_forensics",
]


def bin_index(values_hz: np.ndarray, resolution: float) -> np.ndarray:
    """Fractional bin index f / df of frequencies [Hz] on a grid of resolution df [Hz]."""
    return np.asarray(values_hz, dtype=float) / float(resolution)


def _audit_arrays(values_hz: np.ndarray, resolution: float, decimals: int) -> tuple[np.ndarray, ...]:
    """(fractional bin, nearest bin, truncated, rounded) of printed values on a grid."""
    v = np.asarray(values_hz, dtype=float)
    k = bin_index(v, resolution)
    kb = np.round(k)
    centre = kb * resolution
    scale = 10.0**decimals
    half_ulp = 0.5 / scale
    trunc = np.floor(centre * scale + 1e-9) / scale
    rnd = np.round(centre, decimals)
    return k, kb, np.abs(trunc - v) < half_ulp, np.abs(rnd - v) < half_ulp


def exact_prints(values_hz: np.ndarray, resolution: float, decimals: int, on_grid_bins: float) -> np.ndarray:
    """Whether each print is a bin centre to its printed precision: on the grid (within
    ``on_grid_bins``) and the centre truncated or rounded to ``decimals`` (as :func:`grid_audit`)."""
    k, kb, trunc, rnd = _audit_arrays(values_hz, resolution, decimals)
    return (np.abs(k - kb) <= on_grid_bins) & (trunc | rnd)


def grid_audit(values_hz: np.ndarray, resolution: float, decimals: int, on_grid_bins: float) -> pd.DataFrame:
    """Bin audit of printed frequencies [Hz] against a grid of ``resolution`` [Hz].

    Columns: ``bin`` (nearest integer bin), ``bin_centre_hz``, ``deviation_bins`` (printed
    minus centre, in bins), ``on_grid`` (|deviation| <= ``on_grid_bins``), ``truncated`` and
    ``rounded`` (the print equals the centre truncated / rounded to ``decimals``).
    """
    v = np.asarray(values_hz, dtype=float)
    k, kb, trunc, rnd = _audit_arrays(v, resolution, decimals)
    return pd.DataFrame(
        {
            "printed_hz": v,
            "bin": kb.astype(int),
            "bin_centre_hz": kb * resolution,
            "deviation_bins": k - kb,
            "on_grid": np.abs(k - kb) <= on_grid_bins,
            "truncated": trunc,
            "rounded": rnd,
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


def _sorted_counts(
    target_bins: np.ndarray, exact: np.ndarray, sorted_bins: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """(reproduced, within one bin) counts of :func:`match_counts` for model bins (G, L) sorted
    along each row (compiled binary search, no distance array)."""
    from brakefiv.paperb.nearest import sorted_match_counts

    tb = np.ascontiguousarray(np.round(np.asarray(target_bins, dtype=float)))
    return sorted_match_counts(tb, np.ascontiguousarray(np.asarray(exact, dtype=np.bool_)), sorted_bins)


def _distances(target_bins: np.ndarray, row: np.ndarray) -> np.ndarray:
    """Distances [bins] of the targets' nearest bins to the nearest line of one sorted row."""
    from brakefiv.paperb.nearest import nearest_distance_sorted

    tb = np.ascontiguousarray(np.round(np.asarray(target_bins, dtype=float)))
    return nearest_distance_sorted(tb, np.ascontiguousarray(row[None, :]))[0]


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


class Table4Search:
    """The Table 4 line-model search over the config grids with its model lines precomputed:
    per speed the bins of fold(scale f_n -/+ order f_rot) for every (scale, order), sorted along
    each grid point, so that the real table and every chance draw are searched on the same
    lines with a binary search (:func:`brakefiv.paperb.nearest.nearest_distance_sorted`).

    ``ema_hz`` (T,) EMA frequencies, ``f_rot_hz`` (S,) rotation frequencies, ``cfg`` as
    :func:`fit_table4`.
    """

    def __init__(self, ema_hz: np.ndarray, f_rot_hz: np.ndarray, cfg: Mapping[str, object]):
        self.fs = float(cfg["sample_rate"])
        self.res = self.fs / int(cfg["n_fft"])
        self.decimals = int(cfg["decimals"])
        self.on_grid = float(cfg["on_grid_bins"])
        self.grids = {"scale": _grid(cfg["scale"]), "order": _grid(cfg["order"])}
        self.shape = (self.grids["scale"].size, self.grids["order"].size)
        self.ema = np.asarray(ema_hz, dtype=float)
        self.f_rot = np.asarray(f_rot_hz, dtype=float)
        self.lines = []
        for fr in self.f_rot:
            lines = table4_lines(
                self.ema, float(fr), self.grids["scale"][:, None], self.grids["order"][None, :], self.fs
            )
            self.lines.append(
                np.ascontiguousarray(
                    np.sort(np.round(lines / self.res).reshape(-1, lines.shape[-1]), axis=-1)
                )
            )

    def fit(self, paper: np.ndarray, exact: np.ndarray | None = None) -> Fit:
        """Best (scale, order) for printed values ``paper`` (S, T) [Hz]; ``exact`` (S, T) whether
        each print is a bin centre to its digits (computed from the prints if not given)."""
        p = np.asarray(paper, dtype=float)
        if exact is None:
            exact = exact_prints(p.ravel(), self.res, self.decimals, self.on_grid).reshape(p.shape)
        tb = bin_index(p, self.res)
        rep = np.zeros(self.shape[0] * self.shape[1], dtype=np.int64)
        near = np.zeros_like(rep)
        for si in range(self.f_rot.size):
            r, w = _sorted_counts(tb[si], exact[si], self.lines[si])
            rep += r
            near += w
        rep, near = rep.reshape(self.shape), near.reshape(self.shape)
        params, idx = _best(rep, near, self.grids)
        flat = int(np.ravel_multi_index(idx, self.shape))
        d = np.stack([_distances(tb[si], self.lines[si][flat]) for si in range(self.f_rot.size)])
        return Fit(params, int(rep[idx]), int(near[idx]), p.size, d)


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
    return Table4Search(ema_hz, f_rot_hz, cfg).fit(paper)


def comb_lines(spacing: np.ndarray, offset: np.ndarray, fmax: float, j_max: int) -> np.ndarray:
    """Comb lines offset + j spacing [Hz], j = 1..j_max, broadcast over parameter grids; lines
    above ``fmax`` are set to -inf (never matched)."""
    j = np.arange(1, j_max + 1)
    lines = np.asarray(offset, float)[..., None] + np.asarray(spacing, float)[..., None] * j
    return np.where(lines <= fmax, lines, -np.inf)


class CombSearch:
    """The Table 7 comb search over the config grids with its lines precomputed: per candidate
    sample rate the bins of ``offset + j spacing`` (j = 1..j_max, lines above ``fmax`` at +inf)
    for every (spacing, offset), sorted along each grid point, shared by the real table and
    every chance draw. ``cfg``: ``sample_rates`` (or ``sample_rate``), ``n_fft``, ``decimals``,
    ``on_grid_bins``, ``spacing`` and ``offset`` grids, ``fmax`` [Hz]."""

    def __init__(self, cfg: Mapping[str, object]):
        rates = cfg.get("sample_rates", [cfg.get("sample_rate")])
        self.rates = [float(x) for x in rates]  # type: ignore[union-attr]
        self.n_fft = int(cfg["n_fft"])
        self.decimals = int(cfg["decimals"])
        self.on_grid = float(cfg["on_grid_bins"])
        self.grids = {"spacing": _grid(cfg["spacing"]), "offset": _grid(cfg["offset"])}
        self.shape = (self.grids["spacing"].size, self.grids["offset"].size)
        fmax = float(cfg["fmax"])
        j_max = int(np.ceil(fmax / self.grids["spacing"].min())) + 1
        lines = comb_lines(self.grids["spacing"][:, None], self.grids["offset"][None, :], fmax, j_max)
        lines = np.where(np.isfinite(lines), lines, np.inf).reshape(-1, j_max)  # sorted: +inf last
        self.bins = {fs: np.ascontiguousarray(np.round(lines / (fs / self.n_fft))) for fs in self.rates}

    def fit(self, values: np.ndarray, fs: float) -> Fit:
        """Best (spacing, offset) on the grid of sample rate ``fs`` for one set of prints [Hz]."""
        res = fs / self.n_fft
        v = np.asarray(values, dtype=float)
        exact = exact_prints(v, res, self.decimals, self.on_grid)
        tb = bin_index(v, res)
        rep, near = _sorted_counts(tb, exact, self.bins[fs])
        rep, near = rep.reshape(self.shape), near.reshape(self.shape)
        params, idx = _best(rep, near, self.grids)
        d = _distances(tb, self.bins[fs][int(np.ravel_multi_index(idx, self.shape))])
        return Fit(params, int(rep[idx]), int(near[idx]), v.size, d)

    def best(self, values: np.ndarray) -> tuple[float, Fit]:
        """The best comb over the candidate sample rates: (sample rate, fit), ranked by
        reproduced then within-one-bin count (first rate on ties)."""
        best: tuple[float, Fit] | None = None
        for fs in self.rates:
            fit = self.fit(values, fs)
            if best is None or (fit.reproduced, fit.within_one_bin) > (
                best[1].reproduced,
                best[1].within_one_bin,
            ):
                best = (fs, fit)
        assert best is not None
        return best


def fit_comb(paper: Sequence[np.ndarray], cfg: Mapping[str, object]) -> Fit:
    """Search an equally spaced comb (one for all speeds) that best reproduces the printed
    predictions ``paper`` (one array per speed). ``cfg``: ``sample_rate``, ``n_fft``,
    ``decimals``, ``on_grid_bins``, ``spacing`` and ``offset`` grids, ``fmax`` [Hz]."""
    allp = np.concatenate([np.asarray(x, float) for x in paper])
    return CombSearch({**cfg, "sample_rates": [float(cfg["sample_rate"])]}).fit(
        allp, float(cfg["sample_rate"])
    )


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


def _table4_rows(
    p: np.ndarray,
    speeds: list,
    f_rot: np.ndarray,
    ema_hz: np.ndarray,
    fit: Fit,
    aud: pd.DataFrame,
    res: float,
    fs: float,
    dec: int,
) -> tuple[list[dict[str, object]], int]:
    """Per printed value of Table 4: its grid audit, the fitted line model's nearest line and
    whether the slot rule (mode n takes the line nearest its EMA frequency) reproduces it;
    returns the rows and the slot rule's count."""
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
    return rows, slot_hits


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
    search = Table4Search(ema_hz, f_rot, cfg)
    fit = search.fit(p)
    fs, res, dec = (
        float(cfg["sample_rate"]),
        float(cfg["sample_rate"]) / int(cfg["n_fft"]),
        int(cfg["decimals"]),
    )
    aud = grid_audit(p.ravel(), res, dec, float(cfg["on_grid_bins"]))
    rows, slot_hits = _table4_rows(p, speeds, f_rot, ema_hz, fit, aud, res, fs, dec)
    table = pd.DataFrame(rows)
    kmin, kmax = int(aud["bin"].min()), int(aud["bin"].max())

    def refit(bins: np.ndarray) -> Fit:
        return search.fit(_print_truncated(bins, res, dec))

    null = null_counts(refit, p.shape, (kmin, kmax), int(cfg["n_null"]), seed_rng)
    summary = {
        "table": "Table 4",
        "procedure": "lines fold(scale f_n -/+ order f_rot) on the fs/n_fft grid, set match",
        "free_continuous": (
            f"scale (searched {', '.join(f'{x:g}' for x in cfg['scale'])}), order (searched "
            f"{', '.join(f'{x:g}' for x in cfg['order'])}) [start, stop, step]; the ranges were chosen after "
            "seeing the printed values"
        ),
        "free_discrete": (
            f"the grid fs/n_fft = {fs:g}/{int(cfg['n_fft'])} Hz; folding at 0 Hz and at fs/2; each print "
            f"the bin centre truncated or rounded; which {p.shape[1]} of the {2 * ema_hz.size} lines per "
            "speed are printed (set matching)"
        ),
        "n_parameters": 2,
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
        "null_hits_ge": int(np.sum(null >= fit.reproduced)),
        "null_fraction_ge": float(np.mean(null >= fit.reproduced)),
        "null_range_bins": f"{kmin}-{kmax}",
    }
    return table, summary


#: parameters of one speed's comb: a spacing, an offset (continuous) and its grid (a discrete choice)
COMB_PARAMETERS = 3


def _comb_speed(
    s: object, g: pd.DataFrame, search: CombSearch, dec: int, n_fft: int, cfg: Mapping[str, object]
):
    """One speed of Table 7: the best comb and grid (:class:`CombSearch`), the grid audit of its
    prints, the comb distance and digit swaps; returns the speed's rows, its fit and a line
    describing it."""
    v = g["prediction_hz"].to_numpy(float)
    fs, fit = search.best(v)
    res = fs / n_fft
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
    line = (
        f"{s}: fs {fs:g} Hz, spacing {fit.params['spacing']:.4g} Hz, "
        f"offset {fit.params['offset']:.3g} Hz, {fit.reproduced}/{fit.total}"
    )
    return t, fit, line


def _per_speed_null(
    seed_rng,
    speeds: list,
    sizes: dict,
    lo: int,
    hi: int,
    fine: float,
    dec: int,
    search: CombSearch,
    n_null: int,
) -> np.ndarray:
    """The chance baseline per speed: in each draw every speed gets as many random prints as it
    has (integer bins of the finest grid, uniform in the printed range, sorted, printed
    truncated), searched with the same freedom as the real one; reproduced counts per draw and speed."""
    null = np.empty((n_null, len(speeds)), dtype=int)
    for i in range(n_null):
        for j, s in enumerate(speeds):
            b = np.sort(seed_rng.integers(lo, hi + 1, size=sizes[s]))
            null[i, j] = search.best(_print_truncated(b, fine, dec))[1].reproduced
    return null


def _speed_summaries(
    speeds: list, sizes: dict, real: np.ndarray, inf: np.ndarray, null: np.ndarray
) -> dict[str, object]:
    """Per speed of Table 7: values, reproduced prints, parameters, whether it is informative,
    and its chance baseline."""
    summary: dict[str, object] = {}
    for j, s in enumerate(speeds):
        summary.update(
            {
                f"speed_{s}_values": sizes[s],
                f"speed_{s}_reproduced": int(real[j]),
                f"speed_{s}_parameters": COMB_PARAMETERS,
                f"speed_{s}_informative": bool(inf[j]),
                f"speed_{s}_null_mean": float(null[:, j].mean()),
                f"speed_{s}_null_max": int(null[:, j].max()),
                f"speed_{s}_null_hits_ge": int(np.sum(null[:, j] >= real[j])),
            }
        )
    return summary


def _table7_freedom(
    cfg: Mapping[str, object], search: CombSearch, n_fft: int, desc: list[str]
) -> dict[str, str]:
    """What the Table 7 procedure is and the freedom it spends (continuous and discrete)."""
    return {
        "procedure": "one comb offset + j spacing per speed on the fs/n_fft grid; " + "; ".join(desc),
        "free_continuous": (
            f"spacing (searched {', '.join(f'{x:g}' for x in cfg['spacing'])} Hz) and offset (searched "
            f"{', '.join(f'{x:g}' for x in cfg['offset'])} Hz) per speed [start, stop, step]; the ranges "
            "were chosen after seeing the printed values"
        ),
        "free_discrete": (
            "the grid per speed (fs among "
            + ", ".join(f"{x:g}" for x in search.rates)
            + f" Hz, n_fft {n_fft}); "
            "which comb lines are printed; each print the bin centre truncated or rounded"
        ),
    }


def table7_forensics(
    table7: pd.DataFrame, cfg: Mapping[str, object], seed_rng
) -> tuple[pd.DataFrame, dict[str, object]]:
    """Table 7 predictions traced to an equally spaced comb per speed, quantised to the bin grid
    sample_rate / n_fft with the sample rate chosen per speed among ``cfg['sample_rates']``.

    Returns the per-value table (grid audit on the chosen grid, comb distance, digit swaps) and
    a summary. Each speed spends :data:`COMB_PARAMETERS` parameters (spacing, offset, grid); a
    speed with no more printed values than that carries no information about a procedure
    (``speed_<s>_informative``). The chance baseline is drawn **per speed**: in each of
    ``n_null`` draws every speed gets as many random prints as it has, integer bins of the
    finest grid uniform in the printed range, sorted within the speed, printed truncated; each
    speed is searched with the same freedom as the real one (grid, spacing, offset). Reported
    per speed and pooled over the informative speeds (``null_hits_ge_informative``: draws whose
    pooled count reaches the real one)."""
    dec, n_fft = int(cfg["decimals"]), int(cfg["n_fft"])
    search = CombSearch(cfg)
    groups = {s: g for s, g in table7.groupby("speed", sort=True)}
    parts, fits, desc = [], {}, []
    for s, g in groups.items():
        t, fits[s], line = _comb_speed(s, g, search, dec, n_fft, cfg)
        parts.append(t)
        desc.append(line)
    table = pd.concat(parts, ignore_index=True)
    fine = min(search.rates) / n_fft
    kb = np.round(table["prediction_hz"].to_numpy(float) / fine)
    lo, hi = int(kb.min()), int(kb.max())
    speeds = list(groups)
    sizes = {s: int(g.shape[0]) for s, g in groups.items()}
    informative = [s for s in speeds if sizes[s] > COMB_PARAMETERS]
    n_null = int(cfg["n_null"])
    null = _per_speed_null(seed_rng, speeds, sizes, lo, hi, fine, dec, search, n_null)
    rep = int(sum(f.reproduced for f in fits.values()))
    real = np.array([fits[s].reproduced for s in speeds])
    inf = np.array([s in informative for s in speeds])
    total = null.sum(axis=1)
    pooled = null[:, inf].sum(axis=1)
    rep_inf = int(real[inf].sum())
    summary: dict[str, object] = {
        "table": "Table 7",
        **_table7_freedom(cfg, search, n_fft, desc),
        "n_parameters": COMB_PARAMETERS * len(speeds),
        "sample_rate_hz": min(search.rates),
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
        "null_draws": n_null,
        "null_mean_reproduced": float(total.mean()),
        "null_max_reproduced": int(total.max()),
        "null_hits_ge": int(np.sum(total >= rep)),
        "null_fraction_ge": float(np.mean(total >= rep)),
        "null_range_bins": f"{lo}-{hi}",
        "speeds": " ".join(speeds),
        "informative_speeds": " ".join(informative),
        "informative_values": int(sum(sizes[s] for s in informative)),
        "informative_reproduced": rep_inf,
        "informative_parameters": COMB_PARAMETERS * len(informative),
        "null_mean_informative": float(pooled.mean()) if inf.any() else float("nan"),
        "null_max_informative": int(pooled.max()) if inf.any() else -1,
        "null_hits_ge_informative": int(np.sum(pooled >= rep_inf)) if inf.any() else n_null,
    }
    summary.update(_speed_summaries(speeds, sizes, real, inf, null))
    return table, summary
