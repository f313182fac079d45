"""Nearest-peak matching of predicted lines to the dynamometer lines of paper B Table 7,
and the null baselines that say how good such a match is by chance.

The paper's rule (Hassan et al. 2016, Table 7 and text): every experimental line f_e is
paired with the closest predicted peak f_p and scored by |f_p - f_e| / f_e x 100 %;
the per-speed score is the mean over that speed's experimental lines.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from brakefiv.errors import InputDataError

__all__ = [
    "nearest_peak",
    "mean_error_batch",
    "comb",
    "comb_baseline",
    "random_baseline",
    "paper_comb_spacing",
    "match_table",
]


def nearest_peak(experiment_hz: np.ndarray, predicted_hz: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Nearest predicted line for every experimental line and its error [%].

    Returns (nearest prediction [Hz], error [%]) with shape of ``experiment_hz``.
    Raises :class:`InputDataError` if there are no predicted lines.
    """
    e = np.asarray(experiment_hz, dtype=float)
    p = np.sort(np.asarray(predicted_hz, dtype=float).ravel())
    if p.size == 0:
        raise InputDataError("nearest_peak: no predicted lines to match against")
    idx = np.clip(np.searchsorted(p, e), 1, max(p.size - 1, 1))
    lo = p[np.clip(idx - 1, 0, p.size - 1)]
    hi = p[np.clip(idx, 0, p.size - 1)]
    near = np.where(np.abs(e - lo) <= np.abs(hi - e), lo, hi)
    return near, np.abs(near - e) / e * 100.0


def mean_error_batch(experiment_hz: np.ndarray, predicted: np.ndarray) -> np.ndarray:
    """Mean nearest-peak error [%] for many predicted line sets at once.

    ``predicted`` shape (D, K) (D draws of K lines); returns shape (D,).
    """
    e = np.asarray(experiment_hz, dtype=float)
    p = np.asarray(predicted, dtype=float)
    d = np.abs(p[:, :, None] - e[None, None, :]).min(axis=1)  # (D, E)
    return (d / e[None, :] * 100.0).mean(axis=1)


def comb(spacing: float, band: tuple[float, float], offset: float) -> np.ndarray:
    """Equally spaced lines offset + j spacing inside ``band`` [Hz]."""
    lo, hi = band
    j0 = np.ceil((lo - offset) / spacing)
    j1 = np.floor((hi - offset) / spacing)
    return offset + spacing * np.arange(j0, j1 + 1)


def comb_baseline(
    experiment_hz: np.ndarray, spacing: float, band: tuple[float, float], n_offsets: int
) -> tuple[float, float, float]:
    """Mean nearest-peak error [%] of an equally spaced comb against the experiment.

    Returns (harmonic comb j*spacing, mean over ``n_offsets`` uniformly spaced offsets in
    [0, spacing), worst offset). The harmonic comb is what a pure harmonic series such
    as the paper's ~40 Hz family of predictions gets.
    """
    harm = comb(spacing, band, spacing)
    _, err = nearest_peak(experiment_hz, harm)
    offs = (np.arange(n_offsets) + 0.5) / n_offsets * spacing
    vals = np.array([nearest_peak(experiment_hz, comb(spacing, band, o))[1].mean() for o in offs])
    return float(err.mean()), float(vals.mean()), float(vals.max())


def random_baseline(
    experiment_hz: np.ndarray,
    count: int,
    band: tuple[float, float],
    n_draws: int,
    rng: np.random.Generator,
    chunk: int = 2000,
) -> np.ndarray:
    """Distribution of the mean nearest-peak error [%] of ``count`` uniform random lines in
    ``band``, ``n_draws`` draws (vectorised in chunks)."""
    if count < 1:
        raise InputDataError(f"random_baseline: count must be >= 1, got {count}")
    out = []
    left = n_draws
    while left > 0:
        n = min(chunk, left)
        lines = rng.uniform(band[0], band[1], size=(n, count))
        out.append(mean_error_batch(experiment_hz, lines))
        left -= n
    return np.concatenate(out)


def paper_comb_spacing(table7: pd.DataFrame) -> float:
    """Spacing [Hz] of the paper's own predictions: median gap between consecutive distinct
    predicted lines of a speed, pooled over the speeds (Table 7 'prediction' column)."""
    gaps = []
    for _, g in table7.groupby("speed"):
        p = np.unique(np.round(g["prediction_hz"].to_numpy(), 6))
        gaps.extend(np.diff(p).tolist())
    if not gaps:
        raise InputDataError("Table 7: fewer than two predicted lines per speed")
    return float(np.median(gaps))


def match_table(table7: pd.DataFrame, predicted: dict[str, np.ndarray], variant: str) -> pd.DataFrame:
    """Table 7 analogue for one model variant: every experimental line, our nearest peak
    and error beside the paper's prediction and printed error."""
    rows = []
    for s, g in table7.groupby("speed", sort=True):
        near, err = nearest_peak(g["experiment_hz"].to_numpy(), predicted[s])
        for (_, r), fn, er in zip(g.iterrows(), near, err, strict=True):
            rows.append(
                {
                    "variant": variant,
                    "speed": s,
                    "n": int(r["n"]),
                    "experiment_hz": r["experiment_hz"],
                    "ours_hz": fn,
                    "ours_error_percent": er,
                    "paper_prediction_hz": r["prediction_hz"],
                    "paper_error_percent": r["error_percent"],
                    "paper_error_recomputed_percent": abs(r["prediction_hz"] - r["experiment_hz"])
                    / r["experiment_hz"]
                    * 100.0,
                }
            )
    return pd.DataFrame(rows)
