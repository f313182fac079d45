"""The fit / held-out split of a condition's runs, shared by every stage that scores out of sample.

Held-out runs are chosen by run number only, so that the split is the same for a synthetic
campaign and for a ``source: files`` campaign of the same runs: within each group of runs of the
same nominal clamp force (one group when the condition has one force), sorted by run number,
every ``every``-th run is held out. With one force this is ``run % every == 0`` for runs numbered
1..n; with stops at several forces (deceleration rates) every force keeps runs for fitting and for
holding out.

A low-level module (it imports only numpy), so that the calibration and the diagnosis both use
the one definition without an import from a lower stage up to a higher one.
"""

from __future__ import annotations

import numpy as np

__all__ = ["heldout_split"]


def heldout_split(runs: np.ndarray, nominal_force: np.ndarray, every: int) -> np.ndarray:
    """Held-out flags: every ``every``-th run (by run number) within each nominal force.

    Parameters
    ----------
    runs
        Run numbers, shape ``(n,)``.
    nominal_force
        Nominal clamp force of each run [N], shape ``(n,)``.
    every
        Hold out every ``every``-th run of each force group (``every >= 1``).

    Returns
    -------
    numpy.ndarray
        Boolean flags, shape ``(n,)``: True = held out of every fit.
    """
    out = np.zeros(np.shape(runs), dtype=bool)
    for f in np.unique(nominal_force):
        idx = np.flatnonzero(nominal_force == f)
        idx = idx[np.argsort(runs[idx], kind="stable")]
        out[idx[every - 1 :: every]] = True
    return out
