"""Held-out gain of an extended model over the baseline, with its uncertainty.

Errors are given per held-out run (runs never used in any fit). The pooled error of a model is
the root of the mean per-run error (every run weighs the same); its uncertainty and that of the
relative reduction ``1 - error_extended / error_baseline`` come from a paired bootstrap over the
held-out runs (the same resampled runs for both models). A gain is *significant* when the
relative reduction is at least ``min_relative_reduction`` and the lower end of its two-sided
``confidence`` bootstrap interval is above zero.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from brakefiv.seeds import rng

__all__ = ["paired_gain"]


def _stratified_indices(g: np.random.Generator, strata: Sequence[object], n_boot: int) -> np.ndarray:
    """Bootstrap indices (``n_boot`` x runs) resampled within each stratum; strata of one run
    are pooled into one (a lone leftover run joins the largest stratum)."""
    labels = np.asarray([str(x) for x in strata], dtype=object)
    # a stratum of one run has no resampling variance: pool such runs into one stratum
    # (and a lone leftover run into the largest stratum)
    counts = {lab: int(np.sum(labels == lab)) for lab in set(labels.tolist())}
    small = [lab for lab, n in counts.items() if n < 2]
    labels = np.array(["<pooled>" if lab in small else lab for lab in labels], dtype=object)
    if np.sum(labels == "<pooled>") == 1:
        big = max((lab for lab in counts if lab not in small), key=lambda x: counts[x], default=None)
        labels[labels == "<pooled>"] = big if big is not None else "<pooled>"
    cols = []
    for lab in sorted(set(labels.tolist())):
        members = np.flatnonzero(labels == lab)
        cols.append(members[g.integers(0, members.size, size=(n_boot, members.size))])
    return np.concatenate(cols, axis=1)


def paired_gain(
    baseline: Sequence[float],
    extended: Sequence[float],
    metric: str,
    n_boot: int,
    seed: int,
    key: str,
    min_relative_reduction: float,
    confidence: float = 0.95,
    squared: bool = True,
    strata: Sequence[object] | None = None,
) -> dict:
    """Gain document (``metric``, ``baseline``, ``extended``, ``relative_reduction``, ...).

    ``baseline``/``extended`` are per-run errors of the same held-out runs; with ``squared``
    they are mean squared errors and the pooled error is sqrt(mean); otherwise absolute errors
    pooled by their mean. ``strata`` (one label per run, e.g. its condition) makes the
    bootstrap resample within each stratum, so that every resample keeps the design of the
    held-out set (as many stops and drag runs as it has).
    """
    b = np.asarray(baseline, dtype=float)
    e = np.asarray(extended, dtype=float)
    if b.shape != e.shape:
        raise ValueError("paired_gain needs the same set of held-out runs for both models")
    if b.size == 0:  # too few runs per condition to hold any out: no gain can be measured
        nan = float("nan")
        return {
            "metric": metric,
            **dict.fromkeys(("baseline", "extended", "relative_reduction"), nan),
            **dict.fromkeys(("baseline_std", "extended_std", "relative_reduction_std"), nan),
            "relative_reduction_ci": [nan, nan],
            "heldout_runs": 0,
            "bootstrap": "none: no held-out runs (too few runs per condition to split; see heldout_every)",
            "significant": False,
        }

    def pool(x: np.ndarray) -> np.ndarray:
        m = x.mean(axis=-1)
        return np.sqrt(m) if squared else m

    eb, ee = float(pool(b)), float(pool(e))
    rel = 1.0 - ee / eb if eb > 0 else 0.0
    g = rng(seed, "diagnose-bootstrap", key)
    if strata is None:
        idx = g.integers(0, b.size, size=(n_boot, b.size))
    else:
        idx = _stratified_indices(g, strata, n_boot)
    bb, be = pool(b[idx]), pool(e[idx])
    with np.errstate(invalid="ignore", divide="ignore"):
        rb = 1.0 - be / bb
    rb = rb[np.isfinite(rb)]
    strat = "stratified by condition" if strata is not None else "over runs"
    lo_q, hi_q = (1 - confidence) / 2, 1 - (1 - confidence) / 2
    lo, hi = np.quantile(rb, [lo_q, hi_q]) if rb.size else (np.nan, np.nan)
    significant = bool(rel >= min_relative_reduction and lo > 0)
    return {
        "metric": metric,
        "baseline": eb,
        "extended": ee,
        "relative_reduction": float(rel),
        "baseline_std": float(np.std(bb)),
        "extended_std": float(np.std(be)),
        "relative_reduction_std": float(np.std(rb)) if rb.size else float("nan"),
        "relative_reduction_ci": [float(lo), float(hi)],
        "heldout_runs": int(b.size),
        "bootstrap": f"paired, {n_boot} resamples, {strat}",
        "significant": significant,
    }
